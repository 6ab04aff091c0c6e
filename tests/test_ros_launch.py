"""Starting ROS 2 nodes as students do: an ament_python package's executable as ``ros2 run`` runs it, and a
Python launch file's nodes as ``ros2 launch`` starts them."""

from __future__ import annotations

import json
import re
import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest
from support import ROOT, CliResult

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


def test_a_ros2_node_s_misspelt_topics_are_remapped_with_ros_args(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    typo = FOLLOWER.replace('"line_idx"', '"line_ixd"').replace('"cmd_vel"', '"cmd_vl"')
    package = write_package(tmp_path, modules={"follower.py": typo, "logic.py": LOGIC})
    logs = _logs(cli("ros", package, *SHORT))  # its finally destroys the node: the warnings still come
    assert logs[-2].endswith("(remap it: --ros-args -r line_ixd:=line_idx, after -- on the command line)")
    assert logs[-1].endswith(
        "follower publishes cmd_vl as geometry_msgs/msg/TwistStamped, which nothing subscribes to; mailsim drives "
        "the robot from cmd_vel (remap it: --ros-args -r cmd_vl:=cmd_vel, after -- on the command line)"
    )


def test_a_namespaced_ros2_node_s_topics_are_remapped_by_their_full_names(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    package = write_package(tmp_path)
    logs = _logs(cli("ros", package, *SHORT, "--", "--ros-args", "-r", "__ns:=/robot"))
    assert logs[-2].endswith("(remap it: --ros-args -r /robot/line_idx:=/line_idx, after -- on the command line)")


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


REPORTER = """\
import sys

import rclpy
from rclpy.node import Node
from std_msgs.msg import String


def main(args=None):
    rclpy.init(args=args)
    node = Node("reporter", automatically_declare_parameters_from_overrides=True)
    params = {name: p.value for name, p in sorted(node.get_parameters_by_prefix("").items())}
    argv = rclpy.utilities.remove_ros_args(sys.argv)[1:]
    node.get_logger().info(f"I am {node.get_fully_qualified_name()} with {params} and {argv}")
    node.create_subscription(String, "heard", lambda msg: node.get_logger().info(f"heard {msg.data}", once=True), 10)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        rclpy.try_shutdown()
"""

TALKER_NODE = """\
import rclpy
from ament_index_python.packages import get_package_share_directory
from std_msgs.msg import String


def main():
    rclpy.init()
    node = rclpy.create_node("talker")
    pub = node.create_publisher(String, "chatter", 10)
    node.create_timer(0.1, lambda: pub.publish(String(data="hello")))
    print("talking\\non chatter")
    print(get_package_share_directory("chat"))
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
"""

LAUNCH = """\
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, GroupAction, IncludeLaunchDescription, LogInfo, OpaqueFunction
from launch.conditions import IfCondition, UnlessCondition
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution, ThisLaunchFileDir
from launch_ros.actions import Node, PushRosNamespace, SetParameter
from launch_ros.substitutions import FindPackageShare


def more(context):
    if LaunchConfiguration("extra").perform(context) == "yes":
        return [Node(package="chat", executable="reporter", name="extra", namespace="opaque")]
    return []


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument("gain", default_value="0.5"),
        DeclareLaunchArgument("extra", default_value="no"),
        LogInfo(msg=["gain is ", LaunchConfiguration("gain")]),
        GroupAction([
            PushRosNamespace("robot"),
            SetParameter(name="everywhere", value=True),
            Node(
                package="chat",
                executable="reporter",
                name="listener",
                namespace="ears",
                parameters=[
                    PathJoinSubstitution([FindPackageShare("chat"), "config", "reporter.yaml"]),
                    {"gain": LaunchConfiguration("gain"), "targets": [7, 9, 0], "nested": {"mode": "fast"}},
                ],
                remappings=[("heard", "/chatter")],
                arguments=["--verbose"],
                output="screen",
            ),
        ]),
        Node(package="chat", executable="talker", condition=UnlessCondition(LaunchConfiguration("q", default="0"))),
        Node(package="chat", executable="reporter", name="never", condition=IfCondition("false")),
        IncludeLaunchDescription(
            PythonLaunchDescriptionSource(PathJoinSubstitution([ThisLaunchFileDir(), "other.launch.py"])),
            launch_arguments={"who": "included"}.items(),
        ),
        OpaqueFunction(function=more),
    ])
"""

OTHER = """\
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    return LaunchDescription([
        DeclareLaunchArgument("who"),
        Node(package="chat", executable="reporter", exec_name="second", name=LaunchConfiguration("who")),
    ])
"""


def write_workspace(tmp_path: Path) -> Path:
    """A workspace (``ws/src``) with a package ``chat`` of two executables, a parameters file and two launch files;
    the main launch file's path."""
    scripts = {"reporter": "chat.reporter:main", "talker": "chat.talker:main"}
    package = write_package(
        tmp_path / "ws" / "src", "chat", scripts, {"reporter.py": REPORTER, "talker.py": TALKER_NODE}
    )
    (package / "config").mkdir()
    (package / "config" / "reporter.yaml").write_text(
        "/**:\n  ros__parameters:\n    from_file: 3\n    gain: 0.1\n", encoding="utf-8"
    )
    (package / "launch").mkdir()
    (package / "launch" / "other.launch.py").write_text(OTHER, encoding="utf-8")
    launch = package / "launch" / "chat.launch.py"
    launch.write_text(LAUNCH, encoding="utf-8")
    return launch


def test_a_launch_file_s_nodes_get_their_names_namespaces_parameters_remaps_and_arguments(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    launch = write_workspace(tmp_path)
    result = cli("ros", launch, *SHORT, "--", "gain:=0.25", "extra:=yes")
    assert result.code == 1, result.err  # nothing delivered: the nodes do not drive
    data = json.loads(result.out)
    assert data["controller"] == f"ros:{launch} gain:=0.25 extra:=yes"
    logs = [(e.get("process"), e["text"]) for e in data["events"] if e["kind"] == "log"]
    said = [(process, text.split("]: ", 1)[1]) for process, text in logs if "]: " in text]
    assert logs[0] == (None, "[INFO] [launch.user]: gain is 0.25")  # LogInfo, as ros2 launch logs it
    # pushed namespace + own; the YAML file, then the dict (gain from the launch argument), then SetParameter's
    assert (
        "reporter-1",
        "I am /robot/ears/listener with {'everywhere': True, 'from_file': 3, 'gain': 0.25, 'nested.mode': 'fast', "
        "'targets': [7, 9, 0], 'use_sim_time': False} and ['--verbose']",
    ) in said
    assert ("reporter-1", "heard hello") in said  # its heard, remapped to the talker's /chatter
    plain = "{'use_sim_time': False} and []"
    assert ("second-3", f"I am /included with {plain}") in said  # an included launch file, its argument given
    assert ("reporter-4", f"I am /opaque/extra with {plain}") in said  # an OpaqueFunction's node
    share = str(launch.parent.parent)  # the package's own folder, as its share folder
    assert [t for p, t in logs if p == "talker-2"] == ["talking", "on chatter", share]
    assert not any("never" in text for _, text in said)  # its condition was false
    # its heard, in the opaque namespace, has no publisher: remapped in the launch file, not after --
    assert logs[-2][1].startswith("opaque/extra subscribes to opaque/heard, which nothing published; mailsim publishes")
    assert logs[-2][1].endswith("(remap it in the launch file: remappings=[('NAME', 'camera_rgb')])")


def test_the_printed_log_prefixes_each_launched_process_s_lines_as_ros2_launch_does(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    launch = write_workspace(tmp_path)
    result = cli("ros", launch, *SHORT[:-1])
    assert result.code == 1
    lines = (result.out + result.err).splitlines()
    assert "[INFO] [launch.user]: gain is 0.5" in lines  # the launch's own line, unprefixed
    assert "[talker-2] talking" in lines
    assert "[talker-2] on chatter" in lines
    heard = r"\[reporter-1\] \[INFO\] \[1600000000\.1\d*\] \[robot\.ears\.listener\]: heard hello"
    assert any(re.fullmatch(heard, line) for line in lines)


LAUNCH_HEAD = """\
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, LogInfo
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
"""

BROKEN_LAUNCHES = {
    "raises": ("    return LaunchDescription([1 / 0])\n", "{f}:8: ZeroDivisionError: division by zero"),
    "ExecuteProcess": (
        "    return LaunchDescription([\n        ExecuteProcess(cmd=['ros2', 'bag', 'record', '-a']),\n    ])\n",
        "{f}:9: launch.actions.ExecuteProcess is not simulated by mailsim (mailsim starts the launch_ros.actions.Node "
        "actions of a launch file, and no other processes)",
    ),
    "a package not in the workspace": (
        "    return LaunchDescription([Node(package='chatt', executable='talker')])\n",
        "{f}:8: package 'chatt' is not in the workspace {ws} (its packages: chat). Did you mean 'chat'?",
    ),
    "the robot's own node": (
        "    return LaunchDescription([Node(package='turtlebot3_node', executable='turtlebot3_ros')])\n",
        "{f}:8: package 'turtlebot3_node' is not in the workspace {ws} (its packages: chat). The TurtleBot3's own "
        "nodes are what mailsim simulates: launch your nodes only.",
    ),
    "the robot's own launch": (
        "    from launch_ros.substitutions import FindPackageShare\n"
        "    return LaunchDescription([LogInfo(msg=FindPackageShare('turtlebot3_bringup'))])\n",
        "{f}:9: package 'turtlebot3_bringup' not found, searching: ['{ws}']; the TurtleBot3's own launch (its "
        "bringup, its camera) is what mailsim simulates: launch your nodes only",
    ),
    "no such executable": (
        "    return LaunchDescription([Node(package='chat', executable='talkr')])\n",
        "{f}:8: no executable 'talkr' in package chat (it has reporter, talker). Did you mean 'talker'?",
    ),
    "a required argument not given": (
        "    return LaunchDescription([\n        DeclareLaunchArgument('rate'),\n"
        "        Node(package='chat', executable='talker', parameters=[{'rate': LaunchConfiguration('rate')}]),\n"
        "    ])\n",
        "{f}:9: Included launch description missing required argument 'rate' (description: 'no description given'), "
        "given: []",
    ),
    "a misspelt keyword": (
        "    return LaunchDescription([Node(package='chat', executable='talker', remapings=[])])\n",
        "{f}:8: Node.__init__() got an unexpected keyword argument 'remapings'. Did you mean 'remappings'?",
    ),
    "no launch description": (
        "    return [Node(package='chat', executable='talker')]\n",
        "{f}: generate_launch_description() of '{f}' returned a list, expected a launch.LaunchDescription",
    ),
    "an unsimulated module": (
        "    from launch.event_handlers import OnProcessExit\n",
        "{f}:8: import launch.event_handlers is not simulated by mailsim (a launch file's events and their handlers "
        "are not simulated: mailsim starts every node as the launch begins)",
    ),
}  # fmt: skip
"""Launch files broken as students break them: (the body of generate_launch_description, the message)."""


@pytest.mark.parametrize("case", BROKEN_LAUNCHES)
def test_a_launch_file_mailsim_cannot_start_is_one_line(
    cli: Callable[..., CliResult], tmp_path: Path, case: str
) -> None:
    body, message = BROKEN_LAUNCHES[case]
    launch = write_workspace(tmp_path).with_name("broken.launch.py")
    launch.write_text(LAUNCH_HEAD + body, encoding="utf-8")
    result = cli("ros", launch, *SHORT)
    assert (result.code, result.out) == (2, "")
    assert result.err == f"mailsim: error: {message.format(f=launch, ws=tmp_path / 'ws' / 'src')}\n"


def test_a_package_or_launch_file_named_as_ros2_takes_it_is_pointed_to_by_its_path(
    cli: Callable[..., CliResult], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    write_workspace(tmp_path)
    monkeypatch.chdir(tmp_path / "ws")  # where students run ros2 launch from
    result = cli("ros", "chat", "chat.launch.py", *SHORT)
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        "mailsim: error: chat: no such file; chat is a package of the workspace, which mailsim ros takes by its "
        "folder: src/chat:EXE, as ros2 run chat EXE, or src/chat/launch/FILE.launch.py, as ros2 launch chat "
        "FILE.launch.py\n"
    )
    result = cli("ros", "chat.launch.py", *SHORT)
    assert result.err == (
        "mailsim: error: chat.launch.py: no such file; mailsim ros takes a launch file by its path, as in "
        "src/chat/launch/chat.launch.py\n"
    )


def test_a_launch_file_s_arguments_are_name_value(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    launch = write_workspace(tmp_path)
    result = cli("ros", launch, *SHORT, "--", "--ros-args", "-p", "gain:=1")
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        f"mailsim: error: {launch}: malformed launch argument '--ros-args', expected format '<name>:=<value>' (a "
        "launch file's arguments after --, as ros2 launch takes them)\n"
    )


def test_a_launch_argument_no_launch_file_declares_is_warned_of(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    launch = write_workspace(tmp_path)
    logs = _logs(cli("ros", launch, *SHORT, "--", "gian:=2"))
    assert f"{launch}: launch argument 'gian' is not declared by the launch. Did you mean 'gain'?" in logs


def test_run_and_a_sweep_take_a_launch_file_as_their_controller(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    launch = write_workspace(tmp_path)
    controller = f"ros:{launch} gain:=0.75"
    result = cli("run", "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", "--json",
                 "--controller", controller)  # fmt: skip
    data = json.loads(result.out)
    assert data["controller"] == controller
    assert any(e.get("process") == "reporter-1" and "'gain': 0.75" in e["text"] for e in data["events"])
    out = tmp_path / "sweep.csv"
    result = cli("sweep", "--map", "galbraith", "--deliver", "7", "--episodes", "2", "--max-time", "1", "--seed", "3",
                 "--workers", "1", "--controller", controller, "--out", out)  # fmt: skip
    assert result.code == 0, result.err
    rows = out.read_text(encoding="utf-8").splitlines()[1:]
    assert [row.split(",")[4] for row in rows] == ["timeout", "timeout"]  # both episodes ran, no error row
    spec = json.loads(out.with_name(out.name + ".spec.json").read_text(encoding="utf-8"))["spec"]
    assert spec["controller"]["spec"] == controller
    (launch.parent.parent / "chat" / "reporter.py").write_text(REPORTER + "\n# edited\n", encoding="utf-8")
    result = cli("sweep", "--map", "galbraith", "--deliver", "7", "--episodes", "2", "--max-time", "1", "--seed", "3",
                 "--workers", "1", "--controller", controller, "--out", out, "--resume")  # fmt: skip
    assert result.code == 2  # the spec hashes the package's modules: an edited node is not mixed into the table
    assert "controller" in result.err


def test_a_launch_gives_the_same_command_lines_each_time(tmp_path: Path) -> None:
    from mailsim.ros import launch

    target = str(write_workspace(tmp_path))
    first = launch.resolve([target], ["gain:=0.3"])
    launch._PLANS.clear()
    again = launch.resolve([target], ["gain:=0.3"])
    assert again is not first
    assert [run.argv for run in again.runs] == [run.argv for run in first.runs]  # parameters files named by content
    listener, talker, second = first.runs
    params = listener.argv[11]
    assert listener.argv == (
        "--verbose", "--ros-args", "-r", "__node:=listener", "-r", "__ns:=/robot/ears", "-p", "everywhere:=True",
        "--params-file", str(Path(target).parent.parent / "config" / "reporter.yaml"), "--params-file", params,
        "-r", "heard:=/chatter",
    )  # fmt: skip
    assert Path(params).read_text(encoding="utf-8") == (
        "/robot/ears/listener:\n  ros__parameters:\n    gain: 0.3\n    nested.mode: fast\n    targets:\n    - 7\n"
        "    - 9\n    - 0\n"
    )  # as launch_ros writes a dict of parameters for a node with a name and a namespace
    assert (talker.argv, second.argv) == (("--ros-args",), ("--ros-args", "-r", "__node:=included"))
    assert [run.label for run in first.runs] == ["reporter-1", "talker-2", "second-3"]
    assert launch.resolve([target], ["gain:=0.3"]) is again  # kept while its files are unchanged


def test_the_workspace_variable_is_the_one_the_simulated_ament_index_reads() -> None:
    from mailsim.ros.launch import PACKAGES_ENV
    from mailsim.ros.sim.ros2.ament_index_python import packages

    assert packages.PACKAGES_ENV == PACKAGES_ENV


@pytest.mark.parametrize("kind", ["package", "launch file"])
def test_a_package_s_or_a_launch_file_s_node_processes_are_started_ahead_as_a_node_file_s_are(
    cli: Callable[..., CliResult], tmp_path: Path, kind: str
) -> None:
    from mailsim.ros import process

    target = write_package(tmp_path) if kind == "package" else write_workspace(tmp_path)
    root = target if kind == "package" else target.parent.parent
    runs, ahead = [], []
    for _ in range(3):
        data = json.loads(cli("ros", target, *SHORT).out)
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
        waiting = process._SPARES.waiting.items()
        ahead.append(
            [started[0] for spare, started in waiting if spare.run.root == root and spare.run.name != "reporter"]
        )
    assert ahead[0] == []  # run once: nothing started ahead
    [second], [third] = ahead[1], ahead[2]
    assert third is not second  # the third run took the one started during the second
    assert runs[0] == runs[1] == runs[2]


EXAMPLE = ROOT / "examples" / "ros2" / "mail_delivery" / "launch" / "delivery.launch.py"
"""Example (c): a package with two nodes, a localizer publishing ``state`` and a driver delivering on it."""


@pytest.mark.parametrize(("targets", "args"), [(["7", "9", "0"], []), (["3"], [])])
def test_the_example_package_s_launch_file_delivers_at_the_right_offices(
    cli: Callable[..., CliResult], targets: list[str], args: list[str]
) -> None:
    result = cli("ros", EXAMPLE, "--map", "galbraith", "--deliver", *targets, "--seed", "1", "--json", *args)
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert [(d["target"], d["office"], d["turn"]) for d in data["deliveries"]] == [
        (int(t), int(t), "left") for t in targets
    ]
    logs = [e for e in data["events"] if e["kind"] == "log"]
    assert {e["process"] for e in logs if e["node"] != "mailsim"} == {"localizer-1", "driver-2"}
    assert any("[localizer]: measured colour" in e["text"] for e in logs)  # its colour, remapped from mean_img_rgb


def test_the_example_package_s_launch_gives_the_same_json_twice(cli: Callable[..., CliResult]) -> None:
    runs = []
    for _ in range(2):
        result = cli("ros", EXAMPLE, "--map", "galbraith", "--deliver", "7", "--seed", "2", "--max-time", "115",
                     "--json")  # fmt: skip
        data = json.loads(result.out)
        assert data["outcome"] == "success"
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
    assert runs[0] == runs[1]


def test_a_node_that_fails_as_it_starts_leaves_the_others_to_end_as_nodes_do(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    crash, ok = tmp_path / "crash.py", tmp_path / "ok.py"
    crash.write_text('raise RuntimeError("broken at start")\n', encoding="utf-8")
    ok.write_text(
        "import rclpy\nfrom rclpy.signals import SignalHandlerOptions\n"
        "rclpy.init(signal_handler_options=SignalHandlerOptions.NO)\nnode = rclpy.create_node('ok')\n"
        "node.get_logger().info('up')\ntry:\n    rclpy.spin(node)\nexcept KeyboardInterrupt:\n"
        "    node.get_logger().info('interrupted')\n",
        encoding="utf-8",
    )
    result = cli("ros", crash, ok, *SHORT[:-1])
    assert result.code == 3
    said = [line.split("]: ")[-1] for line in result.err.splitlines() if "[ok]" in line]
    assert said == ["up", "interrupted"]  # it began, and ended at Ctrl-C
    assert "had not exited" not in result.err
    assert result.err.rstrip().endswith(
        "RuntimeError: broken at start\nmailsim: error: the controller crashed (exit status 3)"
    )
