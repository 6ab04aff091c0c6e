"""``mailsim ros NODE.py|PACKAGE_DIR[:EXE]|LAUNCH.launch.py ... [-- ARGS]``: a student's ROS nodes, unmodified,
as the robot's controller.

The same episode, output, JSON and exit statuses as ``mailsim run --controller ros:NODE.py``, which is what
this command runs: the nodes and their arguments become that controller's name (see
:mod:`mailsim.ros.launch` for what each target runs).
"""

import shlex
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any

import typer

from mailsim.cli import run as run_cmd
from mailsim.cli.common import (
    DeliverOption,
    FpsOption,
    JsonOption,
    MapOption,
    MaxTimeOption,
    NoiseOption,
    QuietOption,
    RecordOption,
    RenderOption,
    SeedOption,
    SetOption,
    SpeedupOption,
    StartOption,
)
from mailsim.config import check_value, lookup, setting_key
from mailsim.errors import ConfigError, UsageError
from mailsim.ros.bridge import node_spec

NODE_ARGS = "--node-args"
"""The hidden option that carries what followed ``--`` (see :func:`split_node_args`)."""


def split_node_args(args: Sequence[str]) -> list[str]:
    """``ros a.py --map m -- x:=y _p:=1`` -> ``ros a.py --map m --node-args 'x:=y _p:=1'``: click would
    mix what follows ``--`` into the node files.

    >>> split_node_args(["ros", "a.py", "--", "camera_rgb:=colour", "_rate:=5"])
    ['ros', 'a.py', '--node-args', 'camera_rgb:=colour _rate:=5']
    """
    args = list(args)
    if not args or args[0] != "ros" or "--" not in args:
        return args
    cut = args.index("--")
    return [*args[:cut], NODE_ARGS, shlex.join(args[cut + 1 :])]


def ros(
    nodes: Annotated[
        list[Path],
        typer.Argument(
            metavar="NODE.py|PACKAGE_DIR[:EXE]|LAUNCH.launch.py...",
            help="Node files, ament_python packages' executables (as ros2 run runs them) or Python launch files "
            "(as ros2 launch starts their nodes), run together.",
            show_default=False,
        ),
    ],
    map_path: MapOption,
    deliver: DeliverOption,
    seed: SeedOption = None,
    start: StartOption = None,
    noise: NoiseOption = None,
    sets: SetOption = None,
    json_out: JsonOption = False,
    max_time: MaxTimeOption = None,
    python: Annotated[
        str | None,
        typer.Option(
            "--python",
            metavar="PATH",
            help="Run the nodes under this interpreter (sets ros.python), e.g. an old venv's.",
        ),
    ] = None,
    render: RenderOption = None,
    fps: FpsOption = None,
    speedup: SpeedupOption = None,
    quiet: QuietOption = False,
    record: RecordOption = None,
    node_args: Annotated[str, typer.Option(NODE_ARGS, hidden=True)] = "",
) -> int:
    """Run ROS nodes against the simulator; everything after -- is the nodes' own arguments (rospy's
    name:=value remappings and _param:=value parameters, rclpy's --ros-args -p NAME:=VALUE -r FROM:=TO), or a
    launch file's name:=value launch arguments. Exit 0 if every delivery was right, else 1."""
    for node in nodes:
        if ":=" in node.name and not node.exists():  # a node's own argument, given before the '--'
            raise UsageError(
                f"{node}: no such node file; the nodes' own arguments go after --: mailsim ros NODE.py ... -- {node}"
            )
    if python is not None:  # checked here too, so that the message names the option given
        check_value(lookup("ros.python", "--python"), python, "--python: ros.python")
    if python is not None and any(setting_key(text) == "ros.python" for text in sets or ()):
        raise ConfigError("--python: ros.python is also set by --set ros.python; give it in one place")
    # as a YAML single-quoted string, so that the path is the value whatever it holds (" #", "yes", ": ")
    quoted = None if python is None else "'" + python.replace("'", "''") + "'"
    settings = [*(sets or ()), *([f"ros.python={quoted}"] if quoted is not None else [])]
    return run_cmd.run(
        map_path,
        deliver,
        seed=seed,
        start=start,
        noise=noise,
        sets=settings,
        json_out=json_out,
        max_time=max_time,
        controller=node_spec([str(n) for n in nodes], shlex.split(node_args)),
        render=render,
        fps=fps,
        speedup=speedup,
        quiet=quiet,
        record=record,
    )


class _Command(typer.core.TyperCommand):
    """``ros`` with its nodes' own arguments in the usage line: they follow ``--`` and no option names them."""

    def collect_usage_pieces(self, ctx: Any) -> list[str]:  # click's Context: Typer's own since it vendored click
        return [*super().collect_usage_pieces(ctx), "[-- ARGS]"]


def register(app: typer.Typer) -> None:
    app.command("ros", cls=_Command)(ros)
