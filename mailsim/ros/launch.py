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
- ``LAUNCH.launch.py``: a Python launch file, evaluated as ``ros2 launch`` evaluates it
  (:mod:`mailsim.ros.launch_file`), the words after ``--`` its ``name:=value`` launch arguments: each
  ``launch_ros.actions.Node`` it describes is a package's executable (found in the workspace around the
  launch file) run with the command line ``ros2 launch`` gives it, its output prefixed with its process's name.

A plan is resolved once per command line and kept while the files it read are unchanged, so that the process
started as a command begins, the sweep's hash and the controller see the same plan.
"""

from __future__ import annotations

import ast
import os
from collections.abc import Sequence
from pathlib import Path

from mailsim.errors import ControllerError, did_you_mean
from mailsim.frozen import frozen
from mailsim.ros.package import Executable, Package, read_package

__all__ = ["PACKAGES_ENV", "LaunchPlan", "NodeRun", "check_node_file", "is_launch_file", "prefixed", "resolve"]

PACKAGES_ENV = "MAILSIM_ROS_PACKAGES"
"""The environment variable a node's (or a launch file's) process finds its workspace's packages in, as the
simulated ``ament_index_python`` reads it: JSON, ``{"root": FOLDER, "packages": {NAME: FOLDER}}``."""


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
    workspace: Path | None = None
    """the folder of the workspace the node's packages are found in (``ament_index_python``), if any"""
    packages: tuple[tuple[str, str], ...] = ()
    """the workspace's packages: (name, folder)"""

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
    remarks: tuple[tuple[str, str, str], ...] = ()
    """what the launch says before its nodes start, for the episode's log: (who, level, text)"""
    written: tuple[str, ...] = ()
    """the files written for the nodes (parameters files), which must still be there for the plan to be used"""


_PLANS: dict[tuple[tuple[str, ...], tuple[str, ...], str], tuple[LaunchPlan, list[tuple[int, int] | None]]] = {}
"""The plans resolved in this process, with the files' stamps when they were read."""


def resolve(targets: Sequence[str], args: Sequence[str] = ()) -> LaunchPlan:
    """The plan of the ``targets`` (node files, packages, launch files) run with ``args`` (the words after ``--``).

    Raises:
        ControllerError: a target that is missing or not one mailsim can run, in one line naming it.
    """
    key = (tuple(targets), tuple(args), os.getcwd())
    kept = _PLANS.get(key)
    if kept is not None and _stamps(kept[0]) == kept[1]:
        return kept[0]
    plan = _resolve(targets, args)
    _PLANS[key] = (plan, _stamps(plan))
    return plan


def _stamps(plan: LaunchPlan) -> list[tuple[int, int] | None]:
    stamps: list[tuple[int, int] | None] = []
    for name in (*plan.sources, *plan.written):
        try:
            st = os.stat(name)
        except OSError:
            stamps.append(None)
            continue
        stamps.append((st.st_mtime_ns, st.st_size))
    return stamps


def _resolve(targets: Sequence[str], args: Sequence[str]) -> LaunchPlan:
    from mailsim.ros import launch_file  # here: a command line of node files evaluates no launch file

    runs: list[NodeRun] = []
    sources: list[str] = []
    remarks: list[tuple[str, str, str]] = []
    written: list[str] = []
    for target in targets:
        folder, executable = _package_target(target)
        if folder is not None:
            package = read_package(folder)
            run = package_run(package, package.executable(executable, target), args)
            runs.append(launch_file.in_workspace(run, package.path))
            sources += [str(p) for p in (*package.setup, *run.files)]
        elif not Path(target).exists() and (hint := _found_in_workspace(target)):
            raise ControllerError(f"{target}: no such file; {hint}")
        elif is_launch_file(Path(target)):
            launched = launch_file.evaluate(Path(target), args, count=len([r for r in runs if r.label]))
            runs += launched.runs
            sources += launched.sources
            remarks += launched.remarks
            written += launched.written
        else:
            check_node_file(Path(target))
            runs.append(NodeRun.file(Path(target), args))
            sources.append(target)
    return LaunchPlan(tuple(runs), tuple(sources), tuple(remarks), tuple(written))


def _found_in_workspace(target: str) -> str | None:
    """What ``target``, a name as ``ros2 run`` or ``ros2 launch`` takes it (a package, a launch file's name), is in
    the workspace of the current folder (one holding ``src/``, or inside one), said as ``mailsim ros`` takes it."""
    if os.sep in target:
        return None
    here = Path.cwd()
    if not (here / "src").is_dir() and "src" not in here.parts:
        return None  # not a workspace: nothing is searched
    from mailsim.ros.package import find_packages, workspace_of

    try:
        packages = find_packages(here / "src" if (here / "src").is_dir() else workspace_of(here))
    except ControllerError:
        return None
    for name, folder in sorted(packages.items()):
        shown = os.path.relpath(folder)
        if target == name:
            return (
                f"{name} is a package of the workspace, which mailsim ros takes by its folder: {shown}:EXE, as "
                f"ros2 run {name} EXE, or {shown}/launch/FILE.launch.py, as ros2 launch {name} FILE.launch.py"
            )
        found = sorted(folder.glob(f"**/{target}"))
        if found and target.endswith(".py"):
            return f"mailsim ros takes a launch file by its path, as in {os.path.relpath(found[0])}"
    return None


def is_launch_file(path: Path) -> bool:
    """Whether ``path`` is a Python launch file: named ``*launch.py``, or defining ``generate_launch_description``."""
    if path.name.endswith("launch.py"):
        return True
    if path.suffix != ".py" or not path.is_file():
        return False
    try:
        tree = ast.parse(path.read_bytes())
    except (OSError, SyntaxError, ValueError):
        return False
    return any(isinstance(node, ast.FunctionDef) and node.name == "generate_launch_description" for node in tree.body)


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


def check_node_file(path: Path, what: str = "node file") -> None:
    """Refuse, in one line, a node file (or a launch file: ``what``) that is missing, not Python or does not
    compile.

    Raises:
        ControllerError: naming the file (and line).
    """
    if not path.is_file():
        raise ControllerError(f"{path}: no such {what}" if not path.exists() else f"{path}: not a regular file")
    if path.suffix != ".py":
        raise ControllerError(f"{path}: expected a Python {what} ({'NODE.py' if what == 'node file' else 'LAUNCH.py'})")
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
