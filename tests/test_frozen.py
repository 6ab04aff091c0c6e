"""``@frozen`` behaves as ``@dataclass(frozen=True)``: the same signature, fields, printing, equality,
hashing, immutability, copies and refusals, for classes mailsim defines and for a subclass of one."""

from __future__ import annotations

import copy
import dataclasses
import inspect
import pickle
from dataclasses import dataclass, field
from typing import Any, ClassVar

import pytest

from mailsim.config import Config, Number
from mailsim.frozen import frozen
from mailsim.messages import Event


def _body() -> dict[str, Any]:
    """A class body with fields of every kind mailsim uses: plain, defaulted, a factory, one neither
    compared nor shown."""
    return {
        "__annotations__": {"a": "int", "b": "float", "c": "list[int]", "d": "str"},
        "__module__": __name__,
        "__qualname__": "Body",
        "b": 1.5,
        "c": field(default_factory=list, metadata={"unit": "m"}),
        "d": field(default="x", compare=False, repr=False),
    }


def _twins(eq: bool) -> tuple[Any, Any]:
    """The same class made by the standard decorator and by ``@frozen``."""
    return dataclass(frozen=True, eq=eq)(type("Body", (), _body())), frozen(eq=eq)(type("Body", (), _body()))


@pytest.mark.parametrize("eq", [True, False])
def test_the_class_reads_as_the_standard_one(eq: bool) -> None:
    standard, ours = _twins(eq)
    assert str(inspect.signature(ours)) == str(inspect.signature(standard))
    assert [(f.name, f.default, f.metadata) for f in dataclasses.fields(ours)] == [
        (f.name, f.default, f.metadata) for f in dataclasses.fields(standard)
    ]
    assert ours.__match_args__ == standard.__match_args__
    assert repr(ours.__dataclass_params__) == repr(standard.__dataclass_params__)
    assert repr(ours(1, c=[2])) == repr(standard(1, c=[2])) == "Body(a=1, b=1.5, c=[2])"
    assert dataclasses.asdict(ours(1)) == dataclasses.asdict(standard(1))


def test_equality_and_hash_are_the_standard_ones() -> None:
    standard, ours = _twins(eq=True)
    nan = float("nan")
    for args in [(1, 1.5, ()), (1, nan, ()), (2, 0.5, (3,))]:  # (a list is not hashable, here as there)
        assert hash(ours(*args)) == hash(standard(*args))
    assert ours(1) == ours(1, d="y")  # d is not compared
    assert ours(1) != ours(2)
    assert ours(1) != standard(1)  # another class
    assert ours(nan) != ours(float("nan"))  # compared as tuples, as the standard one does
    same = ours(nan)
    assert same == same


def test_by_identity_with_eq_false() -> None:
    _, ours = _twins(eq=False)
    one = ours(1)
    assert one != ours(1)
    assert one == one
    assert ours.__hash__ is object.__hash__


def test_instances_are_frozen_and_copy_as_before() -> None:
    _, ours = _twins(eq=True)
    globals()["Body"] = ours  # pickled by reference to its module's name
    try:
        one = ours(1, c=[2])
        with pytest.raises(dataclasses.FrozenInstanceError, match="cannot assign to field 'a'"):
            one.a = 2
        with pytest.raises(dataclasses.FrozenInstanceError, match="cannot delete field 'b'"):
            del one.b
        assert pickle.loads(pickle.dumps(one)) == copy.deepcopy(one) == dataclasses.replace(one, b=1.5) == one
        assert dataclasses.replace(one, a=3).a == 3
    finally:
        del globals()["Body"]


def test_a_subclass_made_either_way_stays_frozen() -> None:
    @dataclass(frozen=True)
    class Standard(Config):
        extra: int = 0

    @frozen
    class Ours(Config):
        extra: int = 0

    for cls in (Standard, Ours):
        made = cls(extra=2)
        assert made.sim == Config().sim
        assert made.extra == 2
        with pytest.raises(dataclasses.FrozenInstanceError):
            made.extra = 3  # type: ignore[misc]


def test_hash_none_in_the_body_is_kept_as_the_standard_one_keeps_it() -> None:
    body = {"__annotations__": {"a": "int"}, "__module__": __name__, "__hash__": None}
    for cls in (dataclass(frozen=True)(type("NoHash", (), dict(body))), frozen(type("NoHash", (), dict(body)))):
        with pytest.raises(TypeError, match="unhashable"):
            hash(cls(1))


def test_init_is_compiled_only_when_first_used() -> None:
    cls = frozen(type("Lazy", (), {**_body(), "__doc__": "documented, so no signature is made for it"}))
    assert not inspect.isfunction(cls.__dict__["__init__"])  # not compiled as the class was made
    assert cls(1).a == 1
    assert inspect.isfunction(cls.__dict__["__init__"])  # compiled, and in its place


def test_post_init_runs_and_mailsim_values_work() -> None:
    assert Event(1.0, "end").kind.value == "end"  # __post_init__ makes the member
    assert Config() == Config()
    assert hash(Config()) == hash(Config())
    assert Number(lo=0.0) == Number(0.0)
    assert repr(Number(hi=1.0)) == "Number(lo=None, hi=1.0, lo_open=False, optional=False)"


@pytest.mark.parametrize(
    ("body", "error", "standard_too"),
    [
        ({"__annotations__": {"a": "int", "b": "int"}, "a": 1}, "non-default argument 'b' follows", True),
        ({"__annotations__": {"a": "list[int]"}, "a": []}, "mutable default", True),
        ({"__annotations__": {"a": "int"}, "__setattr__": object.__setattr__}, "Cannot overwrite attribute", True),
        # what the standard decorator allows and mailsim does not use
        ({"__annotations__": {"a": "int"}, "a": field(default=1, kw_only=True)}, "kw_only or init=False", False),
        ({"__annotations__": {"a": ClassVar[int]}, "a": 1}, "ClassVar and InitVar", False),
    ],
)
def test_what_it_refuses(body: dict[str, Any], error: str, standard_too: bool) -> None:
    if standard_too:
        with pytest.raises((TypeError, ValueError), match=error):
            dataclass(frozen=True)(type("Bad", (), dict(body)))
    with pytest.raises((TypeError, ValueError), match=error):
        frozen(type("Bad", (), body))


def test_a_frozen_subclass_of_a_mutable_dataclass_is_refused_as_the_standard_one_refuses_it() -> None:
    mutable = dataclass(type("Mutable", (), {"__annotations__": {"a": "int"}, "__module__": __name__}))
    for make in (dataclass(frozen=True), frozen):
        with pytest.raises(TypeError, match="cannot inherit frozen dataclass from a non-frozen one"):
            make(type("Sub", (mutable,), {"__annotations__": {"b": "int"}, "__module__": __name__}))
