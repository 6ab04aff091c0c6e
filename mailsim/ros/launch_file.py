"""A Python launch file's node processes, as ``ros2 launch`` would start them.

The launch file is user code: it is evaluated in a process of its own (``python -m _mailsim_launch``, under
mailsim's interpreter), against the simulated ``launch``, ``launch_ros`` and ``ament_index_python``, which
record what it describes instead of launching it. Its packages are those of the workspace around it
(:func:`mailsim.ros.package.workspace_of`). Each ``launch_ros.actions.Node`` becomes a :class:`NodeRun` of its
package's executable, its command line the one launch_ros builds::

    ARGUMENTS... [--ros-args ROS_ARGUMENTS...] --ros-args -r __node:=NAME -r __ns:=/NS
        --params-file FILE... -p NAME:=VALUE... -r FROM:=TO...

a dict of parameters written, as launch_ros writes it, to a parameters file of its own
(``launch_params_...``, in a folder of the user's under the temporary folder, named by its content so that
the same launch gives the same command line), and its output prefixed with its process's name
(``driver-2``: the executable, or ``exec_name``, and the count of processes started). What the launch itself
logs (``LogInfo``, launch_ros's warnings) goes into the episode's log before the nodes start.

Anything the launch file does that is not simulated, an exception it raises, a package it names that is not
in the workspace, is one line naming the launch file's line (exit 2).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from mailsim.errors import ControllerError, did_you_mean
from mailsim.frozen import frozen
from mailsim.ros.launch import NodeRun, check_node_file, package_run
from mailsim.ros.package import find_packages, read_package, workspace_of
from mailsim.ros.sim import CLIENTS
from mailsim.ros.sim import PATH as SIM_PATH

__all__ = ["Launched", "evaluate", "in_workspace"]

TIMEOUT = 60.0
"""Wall seconds a launch file's evaluation may take (one that waits for input, or loops, is stopped)."""


@frozen
class Launched:
    """What a launch file starts: its node processes, the files it read, what it said, the files written for it."""

    runs: tuple[NodeRun, ...]
    sources: tuple[str, ...]
    remarks: tuple[tuple[str, str, str], ...]
    written: tuple[str, ...]


def in_workspace(run: NodeRun, folder: Path) -> NodeRun:
    """``run`` with the packages of the workspace around ``folder`` (for the node's ``ament_index_python``)."""
    root = workspace_of(folder)
    try:
        packages = find_packages(root)
    except ControllerError:
        return run  # two packages of a name: said if a launch file needs one; a node run alone goes on
    return dataclasses.replace(run, workspace=root, packages=tuple((n, str(p)) for n, p in sorted(packages.items())))


def evaluate(path: Path, args: Sequence[str], *, count: int = 0) -> Launched:
    """The node processes the launch file ``path`` starts with the launch arguments ``args`` (``name:=value``),
    its processes counted on from ``count`` (those started before it).

    Raises:
        ControllerError: the launch file cannot be evaluated, or describes what is not simulated.
    """
    check_node_file(path, "launch file")
    pairs = []
    for word in args:
        name, sep, value = word.partition(":=")
        if not sep or not name:
            raise ControllerError(
                f"{path}: malformed launch argument {word!r}, expected format '<name>:=<value>' (a launch file's "
                "arguments after --, as ros2 launch takes them)"
            )
        pairs.append((name, value))
    root = workspace_of(path)
    packages = find_packages(root)
    workspace = {"root": str(root), "packages": {name: str(folder) for name, folder in packages.items()}}
    answer = _evaluated(path, pairs, workspace)
    if "error" in answer:
        raise ControllerError(f"{answer.get('where') or path}: {answer['error']}")
    remarks = [("launch", "INFO", f"[INFO] [{who}]: {text}") for who, text in answer["logs"]]
    sources = [str(p) for p in answer["files"]]
    given = {name for name, _ in pairs}
    for name in sorted(given - set(answer["declared"])):
        hint = did_you_mean(name, answer["declared"])
        remarks.append(("mailsim", "WARN", f"{path}: launch argument {name!r} is not declared by the launch.{hint}"))
    runs, written = [], []
    listed = tuple((name, str(folder)) for name, folder in sorted(packages.items()))
    for node in answer["nodes"]:
        where = node["where"] or str(path)
        folder = packages.get(node["package"])
        if folder is None:
            names = ", ".join(sorted(packages)) or "none"
            hint = did_you_mean(node["package"], packages)
            if node["package"].startswith("turtlebot3"):
                hint = " The TurtleBot3's own nodes are what mailsim simulates: launch your nodes only."
            raise ControllerError(
                f"{where}: package {node['package']!r} is not in the workspace {root} (its packages: {names}).{hint}"
            )
        package = read_package(folder)
        executable = package.executable(node["executable"], where)
        argv, files, warnings = _command_line(node)
        count += 1
        run = package_run(package, executable, argv)
        label = f"{node['exec_name'] or executable.name}-{count}"
        runs.append(dataclasses.replace(run, label=label, workspace=root, packages=listed))
        remarks += warnings
        sources += [str(p) for p in (*package.setup, *run.files)]
        sources += [f for f in files if not _is_ours(f)]
        written += [f for f in files if _is_ours(f)]
    return Launched(tuple(runs), tuple(dict.fromkeys(sources)), tuple(remarks), tuple(written))


def _evaluated(path: Path, args: list[tuple[str, str]], workspace: dict[str, Any]) -> dict[str, Any]:
    """The answer of the launch file's evaluation (see ``_mailsim_launch``)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(SIM_PATH), str(CLIENTS["rclpy"]), *filter(None, [env.get("PYTHONPATH")])])
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env.setdefault("PYTHONHASHSEED", "0")  # a launch file iterating a set of strings: the same nodes in the same order
    env.pop("PYTHONSTARTUP", None)
    request = json.dumps({"args": args, "workspace": workspace})
    try:
        done = subprocess.run(
            [sys.executable, "-m", "_mailsim_launch", str(path.resolve())],
            input=request,
            stdout=subprocess.PIPE,
            stderr=_stderr(),
            stdin=None,
            env=env,
            text=True,
            timeout=TIMEOUT,
            check=False,
        )
    except subprocess.TimeoutExpired:
        raise ControllerError(f"{path}: evaluating the launch file took more than {TIMEOUT:g} s") from None
    try:
        answer: dict[str, Any] = json.loads(done.stdout)
    except ValueError:
        raise ControllerError(
            f"{path}: evaluating the launch file ended without an answer (exit status {done.returncode})"
        ) from None
    return answer


def _stderr() -> int | None:
    """Where the launch file's own output goes: mailsim's stderr, or nowhere if it has no file."""
    try:
        sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        return subprocess.DEVNULL
    return None


def _command_line(node: dict[str, Any]) -> tuple[list[str], list[str], list[tuple[str, str, str]]]:
    """The node's arguments as launch_ros builds them, the parameters files they name, and launch_ros's warnings."""
    argv = [*node["arguments"]]
    if node["ros_arguments"] is not None:
        argv += ["--ros-args", *node["ros_arguments"]]
    argv.append("--ros-args")
    name, namespace = node["name"], node["namespace"]
    if name is not None:
        argv += ["-r", f"__node:={name}"]
    if namespace is not None:
        argv += ["-r", f"__ns:={namespace}"]
    files, warnings = [], []
    for kind, value in node["parameters"]:
        if kind == "rule":
            argv += ["-p", value]
            continue
        if kind == "dict":
            fully = name is not None and namespace is not None
            key = (namespace.rstrip("/") + "/" + name) if fully else "/**"
            file = _parameters_file({key: {"ros__parameters": value}})
        else:
            file = os.path.abspath(value)
            if not os.path.isfile(file):
                text = f"[WARNING] [launch_ros.actions.node]: Parameter file path is not a file: {file}"
                warnings.append(("launch", "WARN", text))
                continue
        files.append(file)
        argv += ["--params-file", file]
    for source, target in node["remappings"]:
        argv += ["-r", f"{source}:={target}"]
    return argv, files, warnings


def _folder() -> Path:
    """The user's folder for the parameters files of launches, under the temporary folder (made if need be)."""
    folder = Path(tempfile.gettempdir()) / f"mailsim-launch-{os.getuid()}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        st = os.lstat(folder)
        if st.st_uid == os.getuid() and not os.path.islink(folder) and (st.st_mode & 0o077) == 0:
            return folder
    except OSError:
        pass
    return Path(tempfile.mkdtemp(prefix="mailsim-launch-"))  # someone else's, or a link: one of our own


def _is_ours(file: str) -> bool:
    return Path(file).name.startswith("launch_params_") and Path(file).parent.name.startswith("mailsim-launch-")


def _parameters_file(content: dict[str, Any]) -> str:
    """A parameters file with ``content``, as launch_ros writes a node's dict of parameters."""
    import yaml

    text = yaml.dump(content, default_flow_style=False)
    path = _folder() / f"launch_params_{hashlib.sha256(text.encode()).hexdigest()[:16]}"
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        fd, tmp = tempfile.mkstemp(prefix=".launch_params_", dir=path.parent)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    return str(path)
