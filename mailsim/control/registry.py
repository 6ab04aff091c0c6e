"""Finding controllers: built-in names, the ``mailsim.controllers`` entry-point group, ``module:Class``
or ``path/to/file.py:Class`` for user code, and schemes (``scheme:argument``) for controllers that are
made from an argument, such as a ROS node file.

A controller factory is anything that, called with no arguments, returns a
:class:`~mailsim.control.base.Controller` (a class with a no-argument constructor, or a function).
A :class:`ControllerSpec` is the one parsed form of a controller's name that ``run``, ``sweep`` (local
and Dask) and the library share::

    >>> ControllerSpec.parse("seed").kind, ControllerSpec.parse("pkg.mod:Cls").kind
    ('name', 'module')
    >>> spec = ControllerSpec.parse("nodes/my_node.py:Node")
    >>> spec.kind, spec.module, spec.attr
    ('file', 'nodes/my_node.py', 'Node')
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.util
import sys
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from mailsim.config import Config, Setting
from mailsim.control.base import Controller
from mailsim.errors import ControllerCrash, ControllerError, did_you_mean, param
from mailsim.frozen import frozen

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

    from mailsim.plan import Planner, PlanningContext

__all__ = [
    "ENTRY_POINT_GROUP",
    "ControllerSpec",
    "Scheme",
    "available",
    "check_planner",
    "load_controller",
    "load_planner",
    "make_controller",
    "register",
    "register_scheme",
]

ENTRY_POINT_GROUP = "mailsim.controllers"
SCHEME_GROUP = "mailsim.schemes"
"""Entry points naming ``scheme:argument`` makers (mailsim's own ``ros`` among them), registered on first use."""

Factory = Callable[[], Controller]

_REGISTRY: dict[str, str | Factory] = {"seed": "mailsim.control.seed:SeedController"}


@frozen
class Scheme:
    """Everything mailsim needs to know of a ``scheme:ARGUMENT`` controller, declared in one place.

    >>> from mailsim.control.seed import SeedController
    >>> echo = Scheme(lambda argument: SeedController)
    >>> echo.sections, echo.sources("x.py")
    ((), [])
    """

    make: Callable[[str], Factory]
    """the controller factory an argument names; raises :class:`~mailsim.errors.ControllerError`
    (``param="controller"``) for an argument it cannot use"""
    files: Callable[[str], Sequence[str]] | None = None
    """the files an argument runs, whose bytes a sweep's spec records (so that a resumed sweep refuses a
    changed file)"""
    early: Callable[[str, Sequence[str]], contextlib.AbstractContextManager[object]] | None = None
    """work to start as a command begins, before mailsim loads the simulator: given the argument and the
    command's ``--set`` settings, a context manager for the command's episode"""
    sections: tuple[str, ...] = ()
    """the config sections (``ros``) that only this scheme's controllers read: a result of another
    controller's leaves them out"""

    def sources(self, argument: str) -> list[str]:
        return [] if self.files is None else list(self.files(argument))

    def start_early(self, argument: str, settings: Sequence[str]) -> contextlib.AbstractContextManager[object]:
        return contextlib.nullcontext() if self.early is None else self.early(argument, settings)


_SCHEMES: dict[str, Scheme] = {}


def register(name: str, factory: str | Factory) -> None:
    """Make ``factory`` (or a ``module:Class`` string) available as ``--controller name``."""
    _REGISTRY[name] = factory


def register_scheme(scheme: str, spec: Scheme | Callable[[str], Factory]) -> None:
    """Make ``scheme:ARGUMENT`` name the controller the :class:`Scheme` ``spec`` makes from ARGUMENT (or
    that ``spec(ARGUMENT)`` returns, for a scheme that needs nothing else). A scheme wins over a module of
    the same name.
    """
    _SCHEMES[scheme] = spec if isinstance(spec, Scheme) else Scheme(spec)


Kind = Literal["name", "module", "file", "scheme"]


@frozen
class ControllerSpec:
    """A controller's name as given, parsed once: what it names and how to load it."""

    text: str
    """as given, e.g. ``seed``, ``pkg.mod:Cls``, ``path/to/file.py:Cls``, ``ros:node.py``"""
    kind: Kind
    module: str
    """the registered name, the module, the file's path, or the scheme"""
    attr: str
    """the class or function in the module or file; the argument after a scheme; empty for a name"""

    @classmethod
    def parse(cls, text: str) -> ControllerSpec:
        """Parse ``text``; whether a name exists is checked by :meth:`load`, not here.

        Raises:
            ControllerError: ``module:`` or ``:Class`` with a part missing.
        """
        head, sep, rest = text.partition(":")
        if sep and _scheme(head):
            return cls(text, "scheme", head, rest)
        if ":" not in text:
            return cls(text, "name", text, "")
        module, _, attr = text.rpartition(":")
        if not module or not attr:
            raise ControllerError("expected a name or module:Class", param="controller", value=text)
        kind: Kind = "file" if module.endswith(".py") or "/" in module else "module"
        return cls(text, kind, module, attr)

    def portable(self) -> ControllerSpec:
        """The same spec with a file's path made absolute, so that other processes find the same file."""
        if self.kind != "file":
            return self
        path = str(Path(self.module).resolve())
        return ControllerSpec(f"{path}:{self.attr}", "file", path, self.attr)

    @property
    def scheme(self) -> Scheme | None:
        """The scheme this spec names a controller of, or None."""
        return _SCHEMES[self.module] if self.kind == "scheme" else None

    def sha256(self) -> str | None:
        """The hash of the files the controller runs, which a sweep's spec records (so that a resumed sweep
        refuses a changed file): a controller file's bytes; for a scheme, the files it names
        (:attr:`Scheme.files`), one file's hash as it is, several hashed together. None for a registered
        name, a module or a scheme without files.
        """
        if self.kind == "file":
            paths = [self.module]
        elif self.kind == "scheme":
            paths = _SCHEMES[self.module].sources(self.attr)
        else:
            return None
        digests = [hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths]
        if len(digests) <= 1:
            return digests[0] if digests else None
        return hashlib.sha256(",".join(digests).encode()).hexdigest()

    def load(self) -> Factory:
        """The factory this spec names.

        Raises:
            ControllerError: (``param="controller"``) an unknown name, a module or file that cannot
                be imported, or no such attribute in it.
        """
        if self.kind == "scheme":
            return _SCHEMES[self.module].make(self.attr)
        if self.kind == "name":
            return _load_name(self.text)
        return _import(self.text, self.text)

    def make(self) -> Controller:
        """A new controller from :meth:`load`'s factory, checked to be one."""
        return make_controller(self.load(), self.text)

    def start_early(self, settings: Sequence[str]) -> contextlib.AbstractContextManager[object]:
        """What the controller starts as a command begins (:attr:`Scheme.early`), for the command's episode."""
        scheme = self.scheme
        return contextlib.nullcontext() if scheme is None else scheme.start_early(self.attr, settings)

    def sections(self) -> tuple[str, ...]:
        """The config sections only this controller's kind reads (:attr:`Scheme.sections`)."""
        scheme = self.scheme
        return () if scheme is None else scheme.sections

    @staticmethod
    def reusable(controller: Controller) -> bool:
        """Whether one ``controller`` made from this spec may run many episodes (``reusable = True``)."""
        return getattr(controller, "reusable", False) is True


def _entry_points(group: str) -> list[EntryPoint]:
    """The installed packages' entry points in ``group`` (importlib.metadata is imported only when asked:
    a built-in controller's run does not pay for it)."""
    from importlib.metadata import entry_points

    return list(entry_points(group=group))


def _scheme(name: str) -> bool:
    """Whether ``name`` is a scheme, registering it from the :data:`SCHEME_GROUP` entry points if need be."""
    if name not in _SCHEMES and name.isidentifier():  # a dotted module path is no scheme
        for ep in _entry_points(SCHEME_GROUP):
            if ep.name == name:
                register_scheme(name, ep.load())
                break
    return name in _SCHEMES


def available() -> dict[str, str]:
    """Every controller name, built-in or from an installed package, with where it comes from."""
    names = {name: f if isinstance(f, str) else f"{f.__module__}:{f.__qualname__}" for name, f in _REGISTRY.items()}
    for ep in _entry_points(ENTRY_POINT_GROUP):
        names.setdefault(ep.name, ep.value)
    return names


def load_controller(spec: str) -> Factory:
    """The factory named by ``spec``: a registered name, an entry point, ``module:Class``,
    ``file.py:Class`` or ``scheme:argument`` (see :class:`ControllerSpec`)."""
    return ControllerSpec.parse(spec).load()


def _load_name(spec: str) -> Factory:
    if spec in _REGISTRY:
        target = _REGISTRY[spec]
        return target if not isinstance(target, str) else _import(target, spec)
    for ep in _entry_points(ENTRY_POINT_GROUP):
        if ep.name == spec:
            try:
                return ep.load()  # type: ignore[no-any-return]
            except Exception as exc:  # a broken plug-in is the user's input, not a mailsim bug
                raise ControllerError(
                    f"entry point {ep.value} failed to load at {_where(exc)}: {_describe(exc)}",
                    param="controller",
                    value=spec,
                ) from None
    if spec.endswith(".py"):  # a file without its class
        if not Path(spec).is_file():
            raise ControllerError(f"no such file {spec!r}", param="controller", value=spec)
        names = _factories_in(Path(spec))
        which = f"{spec}:{names[0]}" if len(names) == 1 else f"{spec}:Name"
        found = f" (it defines {', '.join(names)})" if len(names) > 1 else ""
        raise ControllerError(
            f"a controller file needs the class or function that makes the controller: {which}{found}",
            param="controller",
            value=spec,
        )
    hint = did_you_mean(spec, available()) or f" Known: {', '.join(sorted(available()))}; or give module:Class."
    raise ControllerError(f"unknown controller {spec!r}.{hint}", param="controller", value=spec)


def _factories_in(path: Path) -> list[str]:
    """What the Python file ``path`` defines that may make a controller: its public top-level classes that
    define ``act`` or derive from a ``...Controller``, and its public functions."""
    import ast  # here: only a mistyped controller needs it

    try:
        tree = ast.parse(path.read_bytes())
    except (OSError, SyntaxError, ValueError):
        return []
    names = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            names.append(node.name)
        elif isinstance(node, ast.ClassDef):
            acts = any(isinstance(f, ast.FunctionDef) and f.name == "act" for f in node.body)
            if acts or any(ast.unparse(base).endswith("Controller") for base in node.bases):
                names.append(node.name)
    return [name for name in names if not name.startswith("_")]


def _import(target: str, spec: str, param: str = "controller") -> Factory:
    """The attribute ``target`` (``module:Class`` or ``file.py:Class``) names; ``spec`` as the user gave it."""
    parsed = ControllerSpec.parse(target)
    if parsed.kind not in ("module", "file"):
        raise ControllerError("expected a name or module:Class", param=param, value=spec)
    module_name, attr = parsed.module, parsed.attr
    try:
        module = _import_file(Path(module_name), spec, param) if parsed.kind == "file" else _import_module(module_name)
    except ControllerError:
        raise
    except ImportError as exc:  # the module itself missing, or an import inside it failing (say where)
        inside = _user_frame(exc)
        where = f"{inside}: " if inside else ""
        raise ControllerError(f"cannot import {module_name!r}: {where}{exc}", param=param, value=spec) from None
    except SyntaxError as exc:
        raise ControllerError(
            f"{exc.filename}:{exc.lineno}: syntax error: {exc.msg}", param=param, value=spec
        ) from None
    except Exception as exc:  # the user's module failed while loading: say where, in one line
        raise ControllerError(
            f"loading {module_name} failed at {_where(exc)}: {_describe(exc)}", param=param, value=spec
        ) from None
    factory = getattr(module, attr, None)
    if factory is not None and not callable(factory):
        raise ControllerError(
            f"{module_name}.{attr} is a {type(factory).__name__}, not a class or function; "
            f"expected a class, or a function returning a {param}",
            param=param,
            value=spec,
        )
    if factory is None:
        hint = did_you_mean(attr, [n for n in dir(module) if not n.startswith("_")])
        raise ControllerError(f"{module_name} has no {param} {attr!r}.{hint}", param=param, value=spec)
    return factory  # type: ignore[no-any-return]


def load_planner(spec: str) -> Callable[[PlanningContext], Planner]:
    """The planner factory ``spec`` names: a shipped planner (:data:`~mailsim.plan.PLANNERS`), or
    ``module:Class`` / ``path/to/file.py:Class`` of a class made as ``Class(ctx)``.

    Raises:
        ControllerError: (``param="planner"``) an unknown name, or a module, file or class that cannot
            be loaded.
    """
    from mailsim.plan import PLANNERS  # here: naming a controller (before a node's process starts) loads no numpy

    if spec in PLANNERS:
        return PLANNERS[spec]
    if ":" not in spec:
        hint = did_you_mean(spec, PLANNERS) or f" Known: {', '.join(PLANNERS)}; or give module:Class."
        raise ControllerError(f"unknown planner {spec!r}.{hint}", param="planner", value=spec)
    made = _import(spec, spec, param="planner")
    if isinstance(made, type):
        if _has(made, "act") and not _has(made, "decide"):
            raise ControllerError(
                f"{made.__name__} is a controller (it has act(reading, t), not decide(situation)): "
                f"run it as {param('controller')} {spec}",
                param="planner",
                value=spec,
            )
        if not _has(made, "decide"):
            raise ControllerError(
                f"{made.__name__} has no decide(situation); expected a planner class, made as {made.__name__}(ctx)",
                param="planner",
                value=spec,
            )
        # one made from settings of its own (LoopPlanner(confidence)) has from_context, as the shipped ones do
        made = getattr(made, "from_context", made)
    import inspect  # here: only a planner of a user's needs it

    try:
        inspect.signature(made).bind(None)
    except TypeError as exc:
        raise ControllerError(
            f"cannot be made from the planning context ({exc}); expected a class made as Class(ctx)",
            param="planner",
            value=spec,
        ) from None
    except ValueError:  # a builtin without a signature: left to the call itself
        pass
    return made  # type: ignore[return-value]


def check_planner(config: Config, settings: Sequence[Setting]) -> None:
    """Load ``config``'s planner, or raise naming where it was set: ``--planner``, or the ``--set``,
    ``--vary`` or map ``defaults:`` line among ``settings`` (the last one setting ``controller.planner``)."""
    try:
        load_planner(config.controller.planner)
    except ControllerError as exc:
        given = next((s for s in reversed(settings) if s.key == "controller.planner"), None)
        if given is None or given.where == param("planner"):  # the flag's own message says it
            raise
        raise ControllerError(f"{given.origin}: {exc.message}") from None


def make_controller(factory: Factory, spec: str) -> Controller:
    """Call ``factory`` and check that it made a controller (an object with ``reset`` and ``act``)."""
    if _is_planner(factory):  # made as Planner(ctx): calling it with nothing would fail for a reason beside the point
        name = getattr(factory, "__name__", spec)
        raise ControllerError(
            f"{name} is a planner (it has decide(situation), not act(reading, t)): "
            f"run it with the seed controller as {param('planner')} {spec}",
            param="controller",
            value=spec,
        )
    try:
        controller = factory()
    except SystemExit as exc:  # its own exit(): a crash of its code, not the command's status
        report = "".join(traceback.format_exception(exc)).rstrip("\n")
        raise ControllerCrash(f"{report}\nmailsim: making the controller {spec!r} called exit()") from None
    except Exception as exc:
        raise ControllerError(
            f"making the controller failed at {_user_frame(exc) or _defined_at(factory)}: {_describe(exc)}",
            param="controller",
            value=spec,
        ) from None
    if not (callable(getattr(controller, "reset", None)) and callable(getattr(controller, "act", None))):
        raise ControllerError(
            f"made a {type(controller).__name__}, not a controller; "
            "expected an object with reset(ctx) and act(reading, t)",
            param="controller",
            value=spec,
        )
    return controller


def _is_planner(factory: object) -> bool:
    """Whether ``factory`` is a planner class (``decide``, no ``act``), given where a controller goes."""
    return isinstance(factory, type) and _has(factory, "decide") and not _has(factory, "act")


def _has(cls: type, method: str) -> bool:
    return callable(getattr(cls, method, None))


def _where(exc: BaseException) -> str:
    """``file:line`` of the innermost frame of ``exc``'s traceback."""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    return f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}" if tb is not None else "?"


def _user_frame(exc: BaseException) -> str | None:
    """``file:line`` of the innermost frame of ``exc``'s traceback in the user's code (not the import
    machinery's, not this module's), or None when there is none: the module itself was not found."""
    machinery = str(Path(importlib.__file__).parent)
    found, tb = None, exc.__traceback__
    while tb is not None:
        name = tb.tb_frame.f_code.co_filename
        if not name.startswith(("<frozen", machinery)) and name != __file__:
            found = f"{name}:{tb.tb_lineno}"
        tb = tb.tb_next
    return found


def _defined_at(factory: object) -> str:
    """``file:line`` where ``factory`` is defined: where a call that failed as it was made (arguments it
    lacks) points the user."""
    import inspect  # here: only a controller that could not be made needs it

    try:
        return f"{inspect.getsourcefile(factory)}:{inspect.getsourcelines(factory)[1]}"  # type: ignore[arg-type]
    except (TypeError, OSError):
        return "?"


def _describe(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def _import_module(name: str) -> object:
    """Import ``name``; one not found among the installed modules is looked for in the current
    directory too, as ``python -m`` finds it (after them, so a file there cannot shadow a package)."""
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        here = str(Path.cwd())
        if exc.name != name.partition(".")[0] or here in sys.path:
            raise
        sys.path.append(here)
        return importlib.import_module(name)


def _import_file(path: Path, spec: str, param: str = "controller") -> object:
    """Import the file at ``path`` as a module; its directory goes on ``sys.path``, as ``python FILE``
    puts it, so that the file can import the modules beside it."""
    if not path.is_file():
        raise ControllerError(f"no such file {str(path)!r}", param=param, value=spec)
    folder = str(path.resolve().parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    name = f"mailsim_user_{path.stem}"
    module_spec = importlib.util.spec_from_file_location(name, path)
    if module_spec is None or module_spec.loader is None:
        raise ControllerError(f"cannot load {str(path)!r} as Python", param=param, value=spec)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module  # so dataclasses and pickling inside it work
    module_spec.loader.exec_module(module)
    return module
