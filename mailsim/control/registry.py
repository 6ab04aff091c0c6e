"""Finding controllers by name: built-ins, the ``mailsim.controllers`` entry-point group, and
``module:Class`` or ``path/to/file.py:Class`` specs for user code.

A controller factory is anything that, called with no arguments, returns a
:class:`~mailsim.control.base.Controller` (a class with a no-argument constructor, or a function).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path

from mailsim.control.base import Controller
from mailsim.errors import ControllerError, did_you_mean

__all__ = ["ENTRY_POINT_GROUP", "available", "load_controller", "make_controller", "register"]

ENTRY_POINT_GROUP = "mailsim.controllers"

Factory = Callable[[], Controller]

_REGISTRY: dict[str, str | Factory] = {"seed": "mailsim.control.seed:SeedController"}


def register(name: str, factory: str | Factory) -> None:
    """Make ``factory`` (or a ``module:Class`` string) available as ``--controller name``."""
    _REGISTRY[name] = factory


def available() -> dict[str, str]:
    """Every controller name, built-in or from an installed package, with where it comes from."""
    names = {name: f if isinstance(f, str) else f"{f.__module__}:{f.__qualname__}" for name, f in _REGISTRY.items()}
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        names.setdefault(ep.name, ep.value)
    return names


def load_controller(spec: str) -> Factory:
    """The factory named by ``spec``: a registered name, an entry point, or ``module:Class``."""
    if spec in _REGISTRY:
        target = _REGISTRY[spec]
        return target if not isinstance(target, str) else _import(target, spec)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name == spec:
            try:
                return ep.load()  # type: ignore[no-any-return]
            except Exception as exc:  # a broken plug-in is the user's input, not a mailsim bug
                raise ControllerError(
                    f"--controller {spec}: entry point {ep.value} failed to load at {_where(exc)}: {_describe(exc)}"
                ) from None
    if ":" in spec:
        return _import(spec, spec)
    hint = did_you_mean(spec, available()) or f" Known: {', '.join(sorted(available()))}; or give module:Class."
    raise ControllerError(f"--controller {spec}: unknown controller {spec!r}.{hint}")


def _import(target: str, spec: str) -> Factory:
    module_name, _, attr = target.rpartition(":")
    if not module_name or not attr:
        raise ControllerError(f"--controller {spec}: expected a name or module:Class")
    try:
        if module_name.endswith(".py") or "/" in module_name:
            module = _import_file(Path(module_name), spec)
        else:
            module = importlib.import_module(module_name)
    except ControllerError:
        raise
    except ImportError as exc:
        raise ControllerError(f"--controller {spec}: cannot import {module_name!r}: {exc}") from None
    except SyntaxError as exc:
        raise ControllerError(f"--controller {spec}: {exc.filename}:{exc.lineno}: syntax error: {exc.msg}") from None
    except Exception as exc:  # the user's module failed while loading: say where, in one line
        raise ControllerError(
            f"--controller {spec}: loading {module_name} failed at {_where(exc)}: {_describe(exc)}"
        ) from None
    factory = getattr(module, attr, None)
    if not callable(factory):
        hint = did_you_mean(attr, [n for n in dir(module) if not n.startswith("_")])
        raise ControllerError(f"--controller {spec}: {module_name} has no controller {attr!r}.{hint}")
    return factory  # type: ignore[no-any-return]


def make_controller(factory: Factory, spec: str) -> Controller:
    """Call ``factory`` and check that it made a controller (an object with ``reset`` and ``act``)."""
    try:
        controller = factory()
    except Exception as exc:
        raise ControllerError(
            f"--controller {spec}: making the controller failed at {_where(exc)}: {_describe(exc)}"
        ) from None
    if not (callable(getattr(controller, "reset", None)) and callable(getattr(controller, "act", None))):
        raise ControllerError(
            f"--controller {spec}: made a {type(controller).__name__}, not a controller; "
            "expected an object with reset(ctx) and act(reading, t)"
        )
    return controller


def _where(exc: BaseException) -> str:
    """``file:line`` of the innermost frame of ``exc``'s traceback."""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    return f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}" if tb is not None else "?"


def _describe(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def _import_file(path: Path, spec: str) -> object:
    if not path.is_file():
        raise ControllerError(f"--controller {spec}: no such file {str(path)!r}")
    name = f"mailsim_user_{path.stem}"
    module_spec = importlib.util.spec_from_file_location(name, path)
    if module_spec is None or module_spec.loader is None:
        raise ControllerError(f"--controller {spec}: cannot load {str(path)!r} as Python")
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module  # so dataclasses and pickling inside it work
    module_spec.loader.exec_module(module)
    return module
