"""What ``mailsim ros`` runs: the node processes a command line names, resolved in one place.

A target is what a student starts, and :func:`resolve` turns targets, with the words given after ``--``, into
a :class:`LaunchPlan`: one :class:`NodeRun` per node process, each saying what the process runs (a node file
as ``__main__``, or a package's entry point), with which arguments, in which folder, and how its output is
named. The bridge (:mod:`mailsim.ros.bridge`) runs a plan's processes together as one controller; a sweep
hashes the files of :attr:`LaunchPlan.sources`.

- ``NODE.py``: a node file, run as ``python3 NODE.py ARGS`` or ``rosrun`` runs it, its arguments the words
  after ``--``; it runs in its own folder.
- ``PACKAGE_DIR[:EXE]``: an ament_python package's executable (:mod:`mailsim.ros.package`; ``EXE`` may be left
  out when the package has one), run as ``ros2 run PKG EXE ARGS`` runs it: its ``console_scripts`` function
  called with no arguments, its module imported from the package (so relative imports work), its exit status
  what the function returns; it runs in the package's folder. All of the package's modules are the node's
  own files.
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from pathlib import Path

from mailsim.errors import ControllerError, did_you_mean
from mailsim.frozen import frozen
from mailsim.ros.package import Executable, Package, read_package

__all__ = ["LaunchPlan", "NodeRun", "check_node_file", "prefixed", "resolve"]


@frozen
class NodeRun:
    """One node's process: what it runs, with which arguments, where, and how its output is named."""

    program: Path
    """the file the process runs (absolute): as ``__main__``, or the module of :attr:`entry`"""
    argv: tuple[str, ...] = ()
    """the node's arguments (``sys.argv[1:]``)"""
    name: str = ""
    """what mailsim calls the node before it names itself: the file's stem, the executable's name"""
    entry: str | None = None
    """``module:function`` of a package's entry point, called as ``ros2 run`` calls a console script; None: the
    program runs as ``__main__``"""
    root: Path | None = None
    """the folder the entry point's module is imported from, first on ``sys.path`` (the package's)"""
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
    """The plan of the ``targets`` (node files and packages) run with ``args`` (the words after ``--``).

    Raises:
        ControllerError: a target that is missing or not one mailsim can run, in one line naming it.
    """
    runs: list[NodeRun] = []
    sources: list[str] = []
    for target in targets:
        folder, executable = _package_target(target)
        if folder is None:
            check_node_file(Path(target))
            runs.append(NodeRun.file(Path(target), args))
            sources.append(target)
            continue
        package = read_package(folder)
        run = package_run(package, package.executable(executable, target), args)
        runs.append(run)
        sources += [str(p) for p in (*package.setup, *run.files)]
    return LaunchPlan(tuple(runs), tuple(sources))


def _package_target(target: str) -> tuple[Path | None, str | None]:
    """``PACKAGE_DIR[:EXE]``'s folder and executable (None: the package's only one), or (None, None) for a file."""
    path = Path(target)
    if path.is_dir():
        return path, None
    head, colon, executable = target.rpartition(":")
    if colon and head and not Path(head).exists() and not path.exists() and not target.endswith(".py"):
        folder = Path(head)
        siblings = [p.name for p in folder.parent.iterdir() if p.is_dir()] if folder.parent.is_dir() else []
        raise ControllerError(f"{head}: no such package directory.{did_you_mean(folder.name, siblings)}".rstrip("."))
    if not colon or not head or not Path(head).is_dir():
        return None, None
    if not executable:
        raise ControllerError(f"{target}: expected PACKAGE_DIR:EXECUTABLE, the executable's name after the colon")
    return Path(head), executable


def package_run(package: Package, executable: Executable, argv: Sequence[str]) -> NodeRun:
    """The process of ``executable`` of ``package``, run with ``argv`` as ``ros2 run`` runs it.

    Raises:
        ControllerError: its module is not in the package, defines no such function, or one of the package's
            modules does not compile.
    """
    module = package.module_file(executable.module)
    if module is None:
        expected = package.root.joinpath(*executable.module.split(".")).with_suffix(".py")
        raise ControllerError(
            f"{executable.where}: {executable.name} = {executable.entry}: no module {executable.module} in "
            f"package {package.name} (expected {expected})"
        )
    for path in package.modules(executable.module):
        check_node_file(path)
    _check_defines(module, executable)
    files = [module, *(p for p in package.modules(executable.module) if p != module)]
    return NodeRun(
        program=module,
        argv=tuple(argv),
        name=executable.name,
        entry=executable.entry,
        root=package.root,
        cwd=package.path,
        sources=tuple(files),
    )


def _check_defines(module: Path, executable: Executable) -> None:
    """Refuse an entry point whose module has no top-level name of its function (which ``ros2 run`` would meet
    only as it started, as an AttributeError); a module that may define it in ways not read here passes."""
    tree = ast.parse(module.read_bytes())
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            names.update(t.id for target in targets for t in ast.walk(target) if isinstance(t, ast.Name))
        elif isinstance(node, ast.Import | ast.ImportFrom):
            if any(alias.name == "*" for alias in node.names):
                return
            names.update((alias.asname or alias.name).split(".")[0] for alias in node.names)
        elif not isinstance(node, ast.Expr):  # if, try, with: names bound in ways not followed here
            return
    wanted = executable.attr.split(".")[0]
    if wanted not in names:
        hint = did_you_mean(wanted, sorted(n for n in names if not n.startswith("_")))
        raise ControllerError(
            f"{module}: defines no {wanted}(), which {executable.where} names ({executable.name} = "
            f"{executable.entry}).{hint}"
        )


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


def prefixed(text: str, process: str | None) -> str:
    """``text`` with each line prefixed by its process's name, as ``ros2 launch`` shows its processes' output.

    >>> print(prefixed("[INFO] [1600000001.000000000] [driver]: at office 3\\nnext", "driver-2"))
    [driver-2] [INFO] [1600000001.000000000] [driver]: at office 3
    [driver-2] next
    """
    if process is None:
        return text
    return "\n".join(f"[{process}] {line}" for line in text.split("\n"))
