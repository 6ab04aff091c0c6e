"""What a grade's TARGET names: a controller, a ROS node, package or launch file, or a submission folder.

A target is resolved to the controller spec the sweep engine runs (``seed``, ``module:Class``,
``/abs/file.py:Class``, ``ros:...``):

- anything ``--controller`` takes: a name (``seed``), ``module:Class``, ``file.py:Class``, ``ros:A.py,B.py``;
- a ROS node file (``NODE.py`` importing rospy or rclpy), a Python launch file (``*launch.py``), or an
  ament_python package folder (``PACKAGE_DIR[:EXE]``), as ``mailsim ros`` takes them;
- a submission folder, by the first of these rules that finds anything in it (build, install, log and hidden
  folders left out):

  1. its Python launch files (``*.launch.py``): the one there is;
  2. its ament_python packages (a ``package.xml`` beside a ``setup.py`` or ``setup.cfg``): the one there is, with
     its one executable;
  3. its ROS node files (Python files importing rospy or rclpy that run as a script, ``if __name__ ==
     "__main__"``): the one there is;
  4. its controller classes (a public top-level class with an ``act`` method or a base named ``...Controller``,
     such as ``SeedController``, in a Python file): the one there is.

  Two or more at the rule that decides are refused in one line that lists them and says how to pick one: name
  it instead of the folder (or join node files to run together: ``ros:A.py,B.py``).
"""

from __future__ import annotations

import ast
import os
from pathlib import Path

from mailsim.control.registry import ControllerSpec
from mailsim.errors import ControllerError, UsageError, did_you_mean
from mailsim.frozen import frozen

__all__ = ["Target", "resolve_target"]

SKIPPED = ("build", "install", "log", "__pycache__")


@frozen
class Target:
    """A target as given and what it runs."""

    name: str
    """as given on the command line (or in the rubric, for a baseline)"""
    controller: str
    """the controller spec: a name, ``module:Class``, an absolute ``file.py:Class`` or ``ros:...`` with absolute
    paths"""
    ros: tuple[tuple[str, ...], tuple[str, ...]] | None = None
    """a ROS target's files as ``mailsim ros`` takes them and its nodes' arguments; None for a controller"""
    folder: Path | None = None
    """the submission's folder (where its nodes run), when it has one"""


def resolve_target(text: str) -> Target:
    """The :class:`Target` ``text`` names.

    Raises:
        UsageError: nothing that can be graded, or several candidates in a folder (naming the target).
        ControllerError: a ROS target that ``mailsim ros`` would refuse, with its message.
    """
    path = Path(text)
    if text.startswith("ros:") and not path.exists():  # node files run together, as --controller takes them
        from mailsim.ros.bridge import parse_node_spec

        files, args = parse_node_spec(text.removeprefix("ros:"))
        return _ros(text, files, Path(files[0]).parent if files else None, args)
    if path.is_dir() and not _is_package(path):
        return _folder(text, path)
    if _is_package(path) or _package_exe(text):
        return _ros(text, [text], path if path.is_dir() else Path(text.rpartition(":")[0]))
    if text.endswith(".py") and path.is_file():
        from mailsim.ros.launch import is_launch_file

        if is_launch_file(path) or _ros_client(path):
            return _ros(text, [text], path.parent)
        names = _controller_classes(path)
        hint = f": {text}:{names[0]}" if len(names) == 1 else " as FILE.py:Class"
        raise UsageError(
            f"{text}: neither a ROS node (it imports no rospy or rclpy) nor a launch file; name a controller in "
            f"it{hint}"
        )
    if text.endswith(".py") and not path.exists():
        raise UsageError(f"{text}: no such file")
    spec = ControllerSpec.parse(text)
    if spec.kind == "file":
        if not Path(spec.module).is_file():
            raise UsageError(f"{text}: no such file {spec.module!r}")
        defined = _top_level_names(Path(spec.module))
        if defined is not None and spec.attr not in defined:  # a file that does not compile is graded: it fails
            hint = did_you_mean(spec.attr, sorted(defined))
            raise UsageError(f"{text}: {spec.module} defines no {spec.attr!r}.{hint}")
    else:
        spec.load()  # an unknown name or module is refused now
    folder = Path(spec.module).resolve().parent if spec.kind == "file" else None
    return Target(text, spec.portable().text, folder=folder)


def _ros(text: str, files: list[str], folder: Path | None, args: list[str] | None = None) -> Target:
    from mailsim.ros.bridge import node_spec
    from mailsim.ros.launch import resolve

    resolve(files, args or [])  # refused now, in mailsim ros's words, if mailsim ros would refuse it
    absolute = [_absolute(f) for f in files]
    return Target(
        text,
        node_spec(absolute, args or []),
        ros=(tuple(files), tuple(args or ())),
        folder=None if folder is None else folder.resolve(),
    )


def _absolute(target: str) -> str:
    """A ROS target (``PACKAGE_DIR[:EXE]`` too) with its path made absolute, so that any process finds it."""
    head, colon, exe = target.rpartition(":")
    if colon and head and Path(head).is_dir():
        return f"{os.path.abspath(head)}:{exe}"
    return os.path.abspath(target)


def _is_package(path: Path) -> bool:
    return (
        path.is_dir()
        and (path / "package.xml").is_file()
        and any((path / f).is_file() for f in ("setup.py", "setup.cfg"))
    )


def _package_exe(text: str) -> bool:
    head, colon, exe = text.rpartition(":")
    return bool(colon and head and exe) and _is_package(Path(head))


def _folder(text: str, folder: Path) -> Target:
    files = _python_files(folder)
    from mailsim.ros.launch import is_launch_file

    rules: list[tuple[str, list[str]]] = [
        ("launch files", [str(p) for p in files if is_launch_file(p)]),
        ("ROS packages", [str(p) for p in _packages(folder)]),
        ("ROS node files", [str(p) for p in files if _ros_client(p) and _runs_as_script(p)]),
        ("controller classes", [f"{p}:{name}" for p in files for name in _controller_classes(p)]),
    ]
    for what, found in rules:
        if len(found) == 1:
            return _ros(text, found, folder) if what != "controller classes" else _controller(text, found[0], folder)
        if found:
            shown = ", ".join(os.path.relpath(f) for f in found[:4]) + (", ..." if len(found) > 4 else "")
            together = " (or run node files together: ros:A.py,B.py)" if what == "ROS node files" else ""
            raise UsageError(
                f"{text}: a submission folder with {len(found)} {what} ({shown}); name the one to grade instead of the "
                f"folder, e.g. mailsim grade {os.path.relpath(found[0])}{together}"
            )
    raise UsageError(
        f"{text}: nothing to grade in this folder: no launch file, ROS package, ROS node file (importing rospy or "
        "rclpy, run as a script) or controller class (a class with an act method, or a ...Controller's subclass)"
    )


def _controller(text: str, spec: str, folder: Path) -> Target:
    parsed = ControllerSpec.parse(spec)
    return Target(text, parsed.portable().text, folder=folder.resolve())


def _python_files(folder: Path) -> list[Path]:
    found = []
    for root, dirs, files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d not in SKIPPED)
        found += [Path(root) / f for f in sorted(files) if f.endswith(".py") and f != "setup.py"]
    return found


def _packages(folder: Path) -> list[Path]:
    found = []
    for root, dirs, _files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d not in SKIPPED)
        if _is_package(Path(root)):
            found.append(Path(root))
            dirs[:] = []
    return found


def _tree(path: Path) -> ast.Module | None:
    try:
        return ast.parse(path.read_bytes())
    except (OSError, SyntaxError, ValueError):
        return None


def _top_level_names(path: Path) -> set[str] | None:
    """The names a Python file defines at its top level, or None when it does not compile."""
    tree = _tree(path)
    if tree is None:
        return None
    names: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign | ast.Import | ast.ImportFrom):
            names.update(n.id for n in ast.walk(node) if isinstance(n, ast.Name))
            if isinstance(node, ast.Import | ast.ImportFrom):
                names.update((a.asname or a.name).split(".")[0] for a in node.names)
    return names


def _ros_client(path: Path) -> bool:
    """Whether the file imports rospy or rclpy (anywhere in it)."""
    tree = _tree(path)
    if tree is None:
        return False
    for node in ast.walk(tree):
        if isinstance(node, ast.Import) and any(a.name.split(".")[0] in ("rospy", "rclpy") for a in node.names):
            return True
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] in ("rospy", "rclpy"):
            return True
    return False


def _runs_as_script(path: Path) -> bool:
    """Whether the file has an ``if __name__ == "__main__":`` block (a node's own module in a package has none)."""
    tree = _tree(path)
    return tree is not None and any(
        isinstance(node, ast.If) and "__main__" in ast.unparse(node.test) for node in tree.body
    )


def _controller_classes(path: Path) -> list[str]:
    """The public top-level classes of the file that define ``act`` or derive from a ``...Controller``."""
    tree = _tree(path)
    if tree is None or _ros_client(path):
        return []
    return [
        node.name
        for node in tree.body
        if isinstance(node, ast.ClassDef)
        and not node.name.startswith("_")
        and (
            any(isinstance(f, ast.FunctionDef) and f.name == "act" for f in node.body)
            or any(ast.unparse(base).endswith("Controller") for base in node.bases)
        )
    ]


def check_distinct(targets: list[Target]) -> None:
    """Refuse the same target given twice (its rows would be one submission's under two names)."""
    seen: dict[str, str] = {}
    for target in targets:
        if target.controller in seen:
            raise ControllerError(f"{target.name}: the same target as {seen[target.controller]}; give it once")
        seen[target.controller] = target.name
