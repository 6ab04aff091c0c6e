"""The exceptions mailsim raises for input a user can fix.

Every one of them carries a single line that names where the problem is (file and line, key path or
the parameter that was given), what is wrong and what was expected. The command line prints that line and
exits with status 2; anything that is not a :class:`MailsimError` is a bug and keeps its traceback.

An error about a value passed in (rather than read from a file) names the library parameter it came
from, ``param``, and the value as given; ``str(error)`` speaks in those names, and a front end renders it
in its own (the command line names its flags)::

    >>> error = UsageError("office 12 is not in galbraith.yaml", param="targets", value=12)
    >>> str(error)
    'targets 12: office 12 is not in galbraith.yaml'
    >>> error.render({"targets": "--deliver"})
    '--deliver 12: office 12 is not in galbraith.yaml'

A hint inside the message that names another parameter is written with :func:`param`, so that it is
rendered the same way: ``f"exists; pass {param('resume')} to continue it"``.

::

    MailsimError
     ├── MapError          a map file that cannot be read or does not describe a valid loop
     ├── ConfigError       an unknown config key or a value of the wrong type or range
     ├── UsageError        command-line input the map or config cannot satisfy (office ids, starts)
     ├── ControllerError   a controller that cannot be found or loaded
     │    └── ContractError    a running controller that broke the contract (a wrong answer to a call)
     └── OutputError       an output file that cannot be written

:class:`MailsimWarning` (a ``UserWarning``) says what mailsim did without, and why: a map cache folder it
would not trust. The command line prints it as one line, ``mailsim: warning: ...``.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable, Mapping

__all__ = [
    "ConfigError",
    "ContractError",
    "ControllerCrash",
    "ControllerError",
    "MailsimError",
    "MailsimWarning",
    "MapError",
    "OutputError",
    "UsageError",
    "closest",
    "did_you_mean",
    "param",
]


_PARAM = re.compile("\x1f([A-Za-z_][A-Za-z0-9_]*)\x1f")


def param(name: str) -> str:
    """A reference to parameter ``name`` inside an error message, rendered by :meth:`MailsimError.render`."""
    return f"\x1f{name}\x1f"


class MailsimError(Exception):
    """Input a user can fix; ``str(error)`` is one line that says where, what and what was expected.

    Args:
        message: what is wrong and what was expected, after the place it is about.
        param: the library parameter the bad value was passed as (``"targets"``, ``"controller"``), when
            the problem is about a value given rather than a file's content.
        value: that value as given, shown after the parameter's name.
    """

    problems: tuple[MailsimError, ...] = ()
    """every problem found, this one first, when a check goes on past the first (a map's parts);
    empty when only this one is known"""

    def __init__(self, message: str, *, param: str | None = None, value: object = None) -> None:
        super().__init__(message)
        self.message, self.param, self.value = message, param, value

    def render(self, names: Mapping[str, str] | None = None) -> str:
        """The one-line message, each parameter spelt as ``names`` has it (default: its own name)."""
        names = names or {}
        message = _PARAM.sub(lambda m: names.get(m[1], m[1]), self.message)
        if self.param is None:
            return message
        head = names.get(self.param, self.param)
        if self.value is not None and self.value != "":
            head = f"{head} {self.value}"
        return f"{head}: {message}"

    def __str__(self) -> str:
        return self.render()

    def __reduce__(self) -> tuple[object, ...]:  # keep param and value across processes (Dask, pools)
        return _rebuild, (type(self), self.message, self.param, self.value)


def _rebuild(cls: type[MailsimError], message: str, param: str | None, value: object) -> MailsimError:
    return cls(message, param=param, value=value)


class MapError(MailsimError):
    """A map file that cannot be read, parsed or validated."""


class ConfigError(MailsimError):
    """A config key that does not exist or a value that does not fit it."""


class UsageError(MailsimError):
    """Input that the chosen map or config cannot satisfy (office ids, starts, sweep options)."""


class ControllerError(MailsimError):
    """A controller name or ``module:Class`` spec that cannot be resolved."""


class ContractError(ControllerError):
    """A running controller (or planner) that answered a call with something the contract does not allow.

    The message names the controller, the call and what was expected. Unlike the other errors it is
    not bad input to the command line but a fault of the code being run: the command line reports it
    in one line and exits with status 3, as for a controller that raised.
    """


class ControllerCrash(Exception):
    """A controller's own code failed while it ran: not bad input, not a mailsim bug.

    ``report`` is what to show in place of mailsim's traceback: a ROS node's traceback as Python
    printed it, or what stopped the node. The command line prints it and exits with status 3.
    """

    def __init__(self, report: str) -> None:
        super().__init__(report)
        self.report = report


class OutputError(MailsimError):
    """An output path that cannot be written."""


class MailsimWarning(UserWarning):
    """Something mailsim went on without, and said so once (a map cache folder it would not use)."""


def closest(word: str, choices: Iterable[str]) -> str | None:
    """The choice closest to ``word``, or None when none is close enough to be a misspelling."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest of ``choices``, or ``""`` when none is close.

    >>> did_you_mean("yelow", ["yellow", "green"])
    " Did you mean 'yellow'?"
    >>> did_you_mean("zzz", ["yellow", "green"])
    ''
    """
    match = closest(word, choices)
    return f" Did you mean {match!r}?" if match else ""
