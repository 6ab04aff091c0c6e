"""Starting ROS 2 nodes as students do: an ament_python package's executable as ``ros2 run`` runs it."""

from __future__ import annotations

import json
import re
import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest
from support import CliResult

from mailsim.episode import Event
from mailsim.sim import World

pytestmark = pytest.mark.xdist_group("ros")

SHORT = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", "--json"]

MANIFEST = """\
<?xml version="1.0"?>
<package format="3">
  <name>{name}</name>
  <version>0.0.0</version>
  <description>A course package</description>
  <maintainer email="team@example.com">team</maintainer>
  <license>MIT</license>
  <exec_depend>rclpy</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
"""

SETUP = """\
from setuptools import find_packages, setup

package_name = '{name}'

setup(
    name=package_name,
    version='0.0.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    entry_points={{
        'console_scripts': [
{scripts}
        ],
    }},
)
"""

LOGIC = """\
def steer(line, gain):
    return gain * (320 - line) if line else 0.0
"""

FOLLOWER = """\
import os
import sys

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import UInt32

from .logic import steer


class Follower(Node):
    def __init__(self):
        super().__init__("follower")
        self.gain = self.declare_parameter("gain", 0.0055).value
        self.create_subscription(UInt32, "line_idx", self.on_line, 1)
        self.pub = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.get_logger().info(
            f"{self.get_fully_qualified_name()} gain {self.gain} argv {rclpy.utilities.remove_ros_args(sys.argv)} "
            f"cwd {os.getcwd()} module {__name__}"
        )

    def on_line(self, msg):
        t = TwistStamped()
        t.header.stamp = self.get_clock().now().to_msg()
        t.twist.linear.x = 0.1
        t.twist.angular.z = steer(msg.data, self.gain)
        self.pub.publish(t)


def main(args=None):
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = Follower()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        for _ in range(3):
            node.pub.publish(TwistStamped())
        node.destroy_node()
        rclpy.try_shutdown()
"""

FAILING = """\
import rclpy


def main():
    rclpy.init()
    rclpy.create_node("failing").get_logger().error("giving up")
    rclpy.try_shutdown()
    return 4
"""


def write_package(
    parent: Path,
    name: str = "line_follow",
    scripts: dict[str, str] | None = None,
    modules: dict[str, str] | None = None,
) -> Path:
    """An ament_python package as ``ros2 pkg create --build-type ament_python`` lays it out, in ``parent``."""
    scripts = {"follower": f"{name}.follower:main"} if scripts is None else scripts
    modules = {"follower.py": FOLLOWER, "logic.py": LOGIC} if modules is None else modules
    folder = parent / name
    (folder / name).mkdir(parents=True)
    (folder / "resource").mkdir()
    (folder / "resource" / name).write_text("", encoding="utf-8")
    (folder / name / "__init__.py").write_text("", encoding="utf-8")
    (folder / "package.xml").write_text(MANIFEST.format(name=name), encoding="utf-8")
    lines = "\n".join(f"            '{exe} = {target}'," for exe, target in scripts.items())
    (folder / "setup.py").write_text(SETUP.format(name=name, scripts=lines), encoding="utf-8")
    (folder / "setup.cfg").write_text(f"[develop]\nscript_dir=$base/lib/{name}\n", encoding="utf-8")
    for file, text in modules.items():
        (folder / name / file).write_text(textwrap.dedent(text), encoding="utf-8")
    return folder


def _logs(result: CliResult) -> list[str]:
    assert result.code in (0, 1), result.err
    return [e["text"] for e in json.loads(result.out)["events"] if e["kind"] == "log"]


def test_a_package_s_executable_runs_as_ros2_run_runs_it(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    package = write_package(tmp_path, scripts={"follower": "line_follow.follower:main", "other": "line_follow.logic:x"})
    ros_args = ["--ros-args", "-p", "gain:=0.006", "-r", "__node:=renamed"]
    result = cli("ros", f"{package}:follower", *SHORT, "--", "extra", *ros_args)
    data = json.loads(result.out)
    first = _logs(result)[0]
    # its module imported from the package (a relative import, __name__ its own), main() called with its arguments
    program = package / "line_follow" / "follower.py"
    assert first.endswith(
        f"[renamed]: /renamed gain 0.006 argv ['{program}', 'extra'] cwd {package} module line_follow.follower"
    )
    assert data["controller"] == f"ros:{package}:follower extra {' '.join(ros_args)}"
    assert not any("no node published on cmd_vel" in line for line in _logs(result))  # it steered with logic.steer


def test_a_package_with_one_executable_runs_without_naming_it(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    package = write_package(tmp_path)
    [first, *_] = _logs(cli("ros", package, *SHORT))
    assert "[follower]: /follower gain 0.0055 argv [" in first


def test_a_package_s_node_s_exit_status_is_what_its_function_returns(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    package = write_package(tmp_path, scripts={"failing": "line_follow.failing:main"}, modules={"failing.py": FAILING})
    logs = _logs(cli("ros", package, *SHORT))
    assert logs[0].endswith("[failing]: giving up")
    assert "mailsim: failing exited with status 4" in [f"mailsim: {line}" for line in logs[1:]]


def _broken(package: Path, file: str, old: str, new: str) -> None:
    path = package / file
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new), encoding="utf-8")


BROKEN = {
    "no such executable": (":folower", None, "{p}:folower: no executable 'folower' in package line_follow (it has "
                           "follower). Did you mean 'follower'?"),
    "no such module": (":follower", ("setup.py", "follower:main", "folower:main"), "{p}/setup.py:17: follower = "
                       "line_follow.folower:main: no module line_follow.folower in package line_follow (expected "
                       "{p}/line_follow/folower.py)"),
    "no such function": (":follower", ("setup.py", "follower:main", "follower:mian"), "{p}/line_follow/follower.py: "
                         "defines no mian(), which {p}/setup.py:17 names (follower = line_follow.follower:mian). Did "
                         "you mean 'main'?"),
    "no executables": ("", ("setup.py", "'follower = line_follow.follower:main',", ""), "{p}: package line_follow has "
                       "no executables: ros2 run runs the console_scripts of setup.py's entry_points, e.g. "
                       "entry_points={{'console_scripts': ['driver = line_follow.driver:main']}}"),
    "a call in setup.py": ("", ("setup.py", "'follower = line_follow", "'follower = ' + name() + '"), "{p}/setup.py:"
                           "17: mailsim reads setup.py without running it and cannot read 'name()'; it reads strings, "
                           "names assigned at the top of setup.py, +, f-strings, str.format and %"),
    "a syntax error": ("", ("line_follow/logic.py", "return", "return ("), "{p}/line_follow/logic.py:2: syntax error: "
                       "'(' was never closed"),
    "broken XML": ("", ("package.xml", "</package>", "</packag>"), "{p}/package.xml:12: not well-formed XML: "
                   "mismatched tag"),
    "ament_cmake": ("", ("package.xml", "ament_python", "ament_cmake"), "{p}/package.xml: line_follow is an "
                    "ament_cmake package; mailsim runs the Python nodes of ament_python packages"),
    "no package.xml": ("/line_follow", None, "{p}/line_follow: not a ROS package: no package.xml (an ament_python "
                       "package holds package.xml, setup.py and its Python package)"),
    "no such package": ("x:follower", None, "{p}x: no such package directory. Did you mean 'line_follow'?"),
    "no executable after the colon": (":", None, "{p}:: expected PACKAGE_DIR:EXECUTABLE, the executable's name after "
                                      "the colon"),
}  # fmt: skip
"""A package broken as students break them: (what follows the package's folder, (file, old, new), the message)."""


@pytest.mark.parametrize("case", BROKEN)
def test_a_package_mailsim_cannot_run_is_one_line(cli: Callable[..., CliResult], tmp_path: Path, case: str) -> None:
    target, change, message = BROKEN[case]
    package = write_package(tmp_path)
    if change is not None:
        _broken(package, *change)
    result = cli("ros", f"{package}{target}", *SHORT)
    assert (result.code, result.out) == (2, "")
    assert result.err == f"mailsim: error: {message.format(p=package)}\n"


def test_a_package_s_node_process_is_started_ahead_as_a_node_file_s_is(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    from mailsim.ros import process

    package = write_package(tmp_path)
    runs, ahead = [], []
    for _ in range(3):
        data = json.loads(cli("ros", package, *SHORT).out)
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
        ahead.append([started[0] for launch, started in process._SPARES.waiting.items() if launch.run.root == package])
    assert ahead[0] == []
    [second], [third] = ahead[1], ahead[2]
    assert third is not second  # the third run took the one started during the second
    assert runs[0] == runs[1] == runs[2]


def test_a_module_of_the_package_is_where_its_error_is_placed(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    broken = FOLLOWER.replace("from .logic import steer", "from .logic import steer\nimport cv_bridge")
    package = write_package(tmp_path, modules={"follower.py": broken, "logic.py": LOGIC})
    result = cli("ros", package, *SHORT)
    assert result.code == 2
    where = f"{package}/line_follow/follower.py:11"
    assert re.match(rf"mailsim: error: {where}: import cv_bridge is not simulated by mailsim", result.err)


TALKER = """\
import rclpy

rclpy.init()
node = rclpy.create_node("talker")
node.get_logger().info("hello")
print("two\\nlines")
raise RuntimeError("out of words")
"""


def test_a_launched_process_s_lines_are_prefixed_with_its_name_and_its_json_names_it(
    galbraith: World, tmp_path: Path
) -> None:
    import dataclasses

    from mailsim import run_episode
    from mailsim.cli.logs import event_line
    from mailsim.errors import ControllerCrash
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    node = tmp_path / "talker.py"
    node.write_text(TALKER, encoding="utf-8")
    plain = NodeRun.file(node)
    config = galbraith.config()
    events: list[Event] = []
    with pytest.raises(ControllerCrash) as crash:
        run_episode(galbraith, config, [7], 1, RosNodes([dataclasses.replace(plain, label="talker-1")]),
                    on_event=events.append)  # fmt: skip
    logged = [e for e in events if e.kind == "log"]
    assert [e.data["process"] for e in logged] == ["talker-1"] * 3
    assert [e.data["text"] for e in logged][1:] == ["two", "lines"]  # the raw text, as the node wrote it
    assert re.fullmatch(r"\[talker-1\] \[INFO\] \[1600000000\.0+\] \[talker\]: hello", event_line(logged[0]) or "")
    report = crash.value.report.splitlines()
    assert report[0] == "[talker-1] Traceback (most recent call last):"
    assert report[-1] == "[talker-1] RuntimeError: out of words"
    with pytest.raises(ControllerCrash) as crash:  # a process with no name shows its lines as they are
        run_episode(galbraith, config, [7], 1, RosNodes([plain]), on_event=events.append)
    assert crash.value.report.splitlines()[-1] == "RuntimeError: out of words"
    assert "process" not in events[-1].data
