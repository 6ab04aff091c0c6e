"""The exceptions mailsim raises for input a user can fix.

Every one of them carries a single line that names where the problem is (file and line, key path or
command-line option), what is wrong and what was expected. The command line prints that line and exits
with status 2; anything that is not a :class:`MailsimError` is a bug and keeps its traceback.

::

    MailsimError
     ├── MapError          a map file that cannot be read or does not describe a valid loop
     ├── ConfigError       an unknown config key or a value of the wrong type or range
     ├── UsageError        command-line input the map or config cannot satisfy (office ids, starts)
     ├── ControllerError   a controller that cannot be found or loaded
     └── OutputError       an output file that cannot be written
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = [
    "ConfigError",
    "ControllerError",
    "MailsimError",
    "MapError",
    "OutputError",
    "UsageError",
    "closest",
    "did_you_mean",
]


class MailsimError(Exception):
    """Input a user can fix; ``str(error)`` is one line that says where, what and what was expected."""


class MapError(MailsimError):
    """A map file that cannot be read, parsed or validated."""


class ConfigError(MailsimError):
    """A config key that does not exist or a value that does not fit it."""


class UsageError(MailsimError):
    """Command-line input that the chosen map or config cannot satisfy."""


class ControllerError(MailsimError):
    """A controller name or ``module:Class`` spec that cannot be resolved."""


class OutputError(MailsimError):
    """An output path that cannot be written."""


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
