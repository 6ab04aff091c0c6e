"""What ``mailsim ros`` runs: the node processes a command line names, resolved in one place.

A target is what a student starts, and :func:`resolve` turns targets, with the words given after ``--``, into
a :class:`LaunchPlan`: one :class:`NodeRun` per node process, each saying what the process runs (a node file
as ``__main__``), with which arguments, in which folder, and how its output is named. The bridge
(:mod:`mailsim.ros.bridge`) runs a plan's processes together as one controller; a sweep hashes the files of
:attr:`LaunchPlan.sources`.

- ``NODE.py``: a node file, run as ``python3 NODE.py ARGS`` or ``rosrun`` runs it, its arguments the words
  after ``--``.
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from pathlib import Path

from mailsim.errors import ControllerError
from mailsim.frozen import frozen

__all__ = ["LaunchPlan", "NodeRun", "check_node_file", "resolve"]


@frozen
class NodeRun:
    """One node's process: what it runs, with which arguments, where, and how its output is named."""

    program: Path
    """the file the process runs as ``__main__`` (absolute)"""
    argv: tuple[str, ...] = ()
    """the node's arguments (``sys.argv[1:]``)"""
    name: str = ""
    """what mailsim calls the node before it names itself: the file's stem"""
    cwd: Path | None = None
    """the process's working directory; None: the program's folder"""
    label: str | None = None
    """the process's name in the prefix of each line of its output, as ``ros2 launch`` names its processes
    (``driver-2``); None: its lines are shown as they are"""
    sources: tuple[Path, ...] = ()
    """the node's own Python files: where its tracebacks and errors point, whose imports choose its client
    library; empty: the program alone"""

    @classmethod
    def file(cls, path: Path, argv: Sequence[str] = ()) -> NodeRun:
        """The node file ``path`` run with ``argv`` (its path made absolute)."""
        program = Path(path).resolve()
        return cls(program, tuple(argv), program.stem)

    @property
    def folder(self) -> Path:
        """The process's working directory."""
        return self.cwd if self.cwd is not None else self.program.parent

    @property
    def files(self) -> tuple[Path, ...]:
        """The node's own Python files, the program first."""
        return self.sources or (self.program,)


@frozen
class LaunchPlan:
    """The node processes a command line names, and every file they run."""

    runs: tuple[NodeRun, ...]
    sources: tuple[str, ...]
    """every file the targets run, as given or found, whose bytes a sweep's spec records (so that a resumed
    sweep refuses a changed file)"""


def resolve(targets: Sequence[str], args: Sequence[str] = ()) -> LaunchPlan:
    """The plan of the ``targets`` (node files) run with ``args`` (the words after ``--``).

    Raises:
        ControllerError: a target that is missing or not one mailsim can run, in one line naming it.
    """
    runs = []
    for target in targets:
        check_node_file(Path(target))
        runs.append(NodeRun.file(Path(target), args))
    return LaunchPlan(tuple(runs), tuple(targets))


def check_node_file(path: Path) -> None:
    """Refuse, in one line, a node file that is missing, not Python or does not compile.

    Raises:
        ControllerError: naming the file (and line).
    """
    if not path.is_file():
        raise ControllerError(f"{path}: no such node file" if not path.exists() else f"{path}: not a regular file")
    if path.suffix != ".py":
        raise ControllerError(f"{path}: expected a Python node file (NODE.py)")
    try:
        source = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ControllerError(f"{path}: not Python source: byte {exc.start} is not UTF-8 text") from None
    try:
        ast.parse(source, filename=str(path))
    except SyntaxError as exc:
        raise ControllerError(f"{path}:{exc.lineno}: syntax error: {exc.msg}") from None
