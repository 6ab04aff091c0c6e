"""Frozen dataclasses that compile no code when their class is made.

``@frozen`` is ``@dataclass(frozen=True)``: the same fields, defaults and metadata, so that
:func:`dataclasses.fields`, :func:`dataclasses.replace`, :func:`dataclasses.asdict`, pickling and
``__match_args__`` work as before, instances are immutable (:class:`dataclasses.FrozenInstanceError`),
and they compare, hash and print as the standard ones do (``eq=False``: by identity).

Why not the standard decorator: on Python 3.11 it writes six methods as source text and compiles each one
as the class is made, about 2 ms a class, and mailsim defines some thirty such classes that every command
imports. Here ``__repr__``, ``__eq__``, ``__hash__``, ``__setattr__`` and ``__delattr__`` are plain
functions over the class's field names, made without compiling anything, and ``__init__`` (which must be
compiled, to keep its real signature and its speed) is compiled when the class is first instantiated or
its ``__init__`` first looked up. Only what the standard decorator supports and mailsim uses is offered:
fields with or without defaults or default factories, and ``__post_init__``; anything else
(``ClassVar``/``InitVar`` pseudo-fields, ``kw_only``, ``init=False`` fields) is refused as the class is
made.

>>> @frozen
... class Pose:
...     x: float
...     y: float = 0.0
>>> p = Pose(1.0)
>>> p, p == Pose(1.0, 0.0), hash(p) == hash(Pose(1.0)), dataclasses.replace(p, y=2.0)
(Pose(x=1.0, y=0.0), True, True, Pose(x=1.0, y=2.0))
>>> p.x = 3.0
Traceback (most recent call last):
...
dataclasses.FrozenInstanceError: cannot assign to field 'x'
"""

from __future__ import annotations

import dataclasses
import inspect
import operator
import reprlib
from collections.abc import Callable
from typing import Any, TypeVar, dataclass_transform, overload

__all__ = ["frozen"]

T = TypeVar("T", bound=type)


@overload
def frozen(cls: T, /) -> T: ...
@overload
def frozen(*, eq: bool = True) -> Callable[[T], T]: ...
@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses.field, dataclasses.Field))
def frozen(cls: T | None = None, /, *, eq: bool = True) -> T | Callable[[T], T]:
    """Make ``cls`` a frozen dataclass, as ``@dataclass(frozen=True, eq=eq)`` would."""

    def wrap(cls: T) -> T:
        return _make_frozen(cls, eq)

    return wrap if cls is None else wrap(cls)


def _make_frozen(cls: T, eq: bool) -> T:
    documented = bool(cls.__dict__.get("__doc__"))
    params_of = (getattr(b, "__dataclass_params__", None) for b in cls.__mro__[1:])
    bases = [params.frozen for params in params_of if params is not None]
    if not all(bases):  # the standard decorator's rule
        raise TypeError("cannot inherit frozen dataclass from a non-frozen one")
    frozen_base = bool(bases)  # then the standard decorator adds its own __setattr__ and __delattr__, below
    class_hash = cls.__dict__.get("__hash__", dataclasses.MISSING)  # as the body wrote it, before __eq__ is added
    own_hash = not (class_hash is dataclasses.MISSING or (class_hash is None and "__eq__" in cls.__dict__))
    # the fields, their defaults on the class, __match_args__, and the checks of a mutable default
    dataclasses.dataclass(cls, init=False, repr=False, eq=False, frozen=frozen_base)
    fields = dataclasses.fields(cls)
    if len(fields) != len(cls.__dataclass_fields__):  # type: ignore[attr-defined]
        raise TypeError(f"{cls.__qualname__}: ClassVar and InitVar fields need @dataclasses.dataclass")
    for f in fields:
        if f.kw_only is True or not f.init:
            raise TypeError(f"{cls.__qualname__}.{f.name}: kw_only or init=False needs @dataclasses.dataclass")
    defaulted = False
    for f in fields:  # the standard decorator's check, made here since __init__ is compiled later
        has_default = f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
        if defaulted and not has_default:
            raise TypeError(f"non-default argument {f.name!r} follows default argument")
        defaulted = defaulted or has_default
    params = cls.__dataclass_params__  # type: ignore[attr-defined]
    params.init = params.repr = params.frozen = True  # what the class is, for dataclasses' own checks
    params.eq = eq
    names = tuple(f.name for f in fields)
    _add(cls, "__init__", _LazyInit(cls))
    _add(cls, "__repr__", _repr(tuple(f.name for f in fields if f.repr)))
    if eq:
        compared = _values([f.name for f in fields if f.compare])
        _add(cls, "__eq__", _eq(compared))
        if not own_hash:  # the standard decorator's rule for a frozen class compared by value
            hashed = _values([f.name for f in fields if (f.compare if f.hash is None else f.hash)])
            cls.__hash__ = _hash(cls, hashed)  # type: ignore[method-assign,assignment]
    if not frozen_base:
        for name, method in (("__setattr__", _setattr), ("__delattr__", _delattr)):
            if name in cls.__dict__:  # the standard decorator's rule for a frozen class
                raise TypeError(f"Cannot overwrite attribute {name} in class {cls.__name__}")
            _add(cls, name, method(cls, frozenset(names)))
    if not documented:  # the standard decorator's docstring: the class's signature (which compiles __init__)
        cls.__doc__ = cls.__name__ + str(inspect.signature(cls)).replace(" -> None", "")
    return cls


def _add(cls: type, name: str, value: Any) -> None:
    """Set ``cls.name`` unless the class body defines it, as the standard decorator does."""
    if name in cls.__dict__:
        return
    if callable(value) and hasattr(value, "__qualname__"):
        value.__qualname__ = f"{cls.__qualname__}.{name}"
    setattr(cls, name, value)


def _values(names: list[str]) -> Callable[[Any], tuple[Any, ...]]:
    """A function from an instance to the tuple of its ``names`` (the standard methods compare tuples)."""
    if len(names) >= 2:
        return operator.attrgetter(*names)
    if names:
        name = names[0]
        return lambda obj: (getattr(obj, name),)
    return lambda obj: ()


def _repr(names: tuple[str, ...]) -> Callable[[Any], str]:
    @reprlib.recursive_repr()
    def __repr__(self: Any) -> str:
        return f"{self.__class__.__qualname__}({', '.join(f'{n}={getattr(self, n)!r}' for n in names)})"

    return __repr__


def _eq(values: Callable[[Any], tuple[Any, ...]]) -> Callable[[Any, Any], Any]:
    def __eq__(self: Any, other: Any) -> Any:
        if other.__class__ is self.__class__:
            return values(self) == values(other)
        return NotImplemented

    return __eq__


def _hash(cls: type, values: Callable[[Any], tuple[Any, ...]]) -> Callable[[Any], int]:
    def __hash__(self: Any) -> int:
        return hash(values(self))

    __hash__.__qualname__ = f"{cls.__qualname__}.__hash__"
    return __hash__


def _setattr(owner: type[Any], names: frozenset[str]) -> Callable[[Any, str, Any], None]:
    def __setattr__(self: object, name: str, value: Any) -> None:
        if type(self) is owner or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")
        super(owner, self).__setattr__(name, value)

    return __setattr__


def _delattr(owner: type[Any], names: frozenset[str]) -> Callable[[Any, str], None]:
    def __delattr__(self: object, name: str) -> None:
        if type(self) is owner or name in names:
            raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")
        super(owner, self).__delattr__(name)

    return __delattr__


class _Factory:
    """The default of a field with a default factory, in ``__init__``'s signature."""

    def __repr__(self) -> str:
        return "<factory>"


_HAS_FACTORY = _Factory()


class _LazyInit:
    """``cls.__init__`` until first looked up: then compiled, put in its place and returned."""

    def __init__(self, cls: type) -> None:
        self.cls = cls

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        init = _compile_init(self.cls)
        type.__setattr__(self.cls, "__init__", init)
        return init if obj is None else init.__get__(obj, owner)


def _compile_init(cls: type) -> Callable[..., None]:
    """The ``__init__`` the standard decorator writes for a frozen class: each field set through
    ``object.__setattr__``, default factories called for fields not given, then ``__post_init__``."""
    fields = dataclasses.fields(cls)
    env: dict[str, Any] = {"__object_setattr": object.__setattr__, "_HAS_FACTORY": _HAS_FACTORY}
    args, body = [], []
    for f in fields:
        value = f.name
        if f.default is not dataclasses.MISSING:
            env[f"_dflt_{f.name}"] = f.default
            args.append(f"{f.name}=_dflt_{f.name}")
        elif f.default_factory is not dataclasses.MISSING:
            env[f"_factory_{f.name}"] = f.default_factory
            args.append(f"{f.name}=_HAS_FACTORY")
            value = f"_factory_{f.name}() if {f.name} is _HAS_FACTORY else {f.name}"
        else:
            args.append(f.name)
        body.append(f"__object_setattr(self, {f.name!r}, {value})")
    if hasattr(cls, "__post_init__"):
        body.append("self.__post_init__()")
    source = f"def __init__(self, {', '.join(args)}):\n    " + "\n    ".join(body or ["pass"]) + "\n"
    exec(source, env)
    init: Callable[..., None] = env["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    init.__annotations__ = {**{f.name: f.type for f in fields}, "return": None}
    return init
