"""The simulated rclpy behaves as Jazzy's does where a node depends on it: executors, queues, QoS, timers, the
clock, parameters, Ctrl-C, threads. Most tests drive a node's process alone (:mod:`rosnode`), a message at a
time; the rest run it on the robot through ``mailsim ros``."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from rosnode import NodeAlone, line
from support import CliResult

from mailsim.config import Setting
from mailsim.ros.sim._mailsim_ros.protocol import State

pytestmark = pytest.mark.xdist_group("ros")

HEAD = """\
import time
import rclpy
from rclpy.node import Node
from std_msgs.msg import UInt32
"""


@pytest.fixture
def run(tmp_path: Path) -> Iterator[Callable[..., NodeAlone]]:
    started: list[NodeAlone] = []

    def start(source: str, *args: str) -> NodeAlone:
        path = tmp_path / f"node{len(started)}.py"
        path.write_text(HEAD + source, encoding="utf-8")
        started.append(NodeAlone(path, list(args)))
        return started[-1]

    yield start
    for node in started:
        node.close()


def test_timers_come_before_subscriptions_and_a_wait_takes_one_message_per_subscription(
    run: Callable[..., NodeAlone],
) -> None:
    node = run("""
rclpy.init()
node = Node("order")
log = node.get_logger()
node.create_subscription(UInt32, "line_idx", lambda m: log.info(f"a {m.data}"), 10)
node.create_subscription(UInt32, "line_idx", lambda m: log.info(f"b {m.data}"), 10)
node.create_timer(0.5, lambda: log.info("timer"))
time.sleep(0.6)  # nothing spins: the messages wait, the timer is due
while True:
    rclpy.spin_once(node)
""")
    node.advance(0.0, 0.0, [line(1), line(2)])
    node.advance(0.6, 0.6)
    assert node.lines() == [(0.6, "timer"), (0.6, "a 1"), (0.6, "b 1"), (0.6, "a 2"), (0.6, "b 2")]


def test_a_callback_that_blocks_sees_only_the_newest_depth_messages(run: Callable[..., NodeAlone]) -> None:
    source = """
import sys
rclpy.init()
node = Node("depth")
def on_line(msg):
    node.get_logger().info(f"{msg.data}")
    if msg.data == 0:
        time.sleep(1.0)  # the single-threaded executor runs nothing else meanwhile
node.create_subscription(UInt32, "line_idx", on_line, int(sys.argv[1]))
rclpy.spin(node)
"""
    for depth, seen in (("1", ["0", "5"]), ("3", ["0", "3", "4", "5"])):
        node = run(source, depth)
        node.advance(0.0, 0.0, [line(0)])
        for k in range(1, 6):
            node.advance(0.1 * k, 0.1 * k, [line(k)])
        node.advance(1.0, 1.0)
        assert [text for _, text in node.lines()] == seen


def test_a_best_effort_publisher_never_reaches_a_reliable_subscription_and_both_are_told(
    run: Callable[..., NodeAlone],
) -> None:
    node = run("""
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
rclpy.init()
node = Node("qos")
node.create_subscription(UInt32, "x", lambda m: node.get_logger().info("reliable got it"), 10)
node.create_subscription(UInt32, "x", lambda m: node.get_logger().info("best effort got it"), qos_profile_sensor_data)
pub = node.create_publisher(UInt32, "x", QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
pub.publish(UInt32(data=1))
rclpy.spin_once(node, timeout_sec=0.1)
rclpy.spin_once(node, timeout_sec=0.1)
""")
    node.advance(0.0, 1.0)
    texts = [text for _, text in node.lines()]
    assert texts == [
        "New subscription discovered on topic '/x', requesting incompatible QoS. No messages will be sent to it. "
        "Last incompatible policy: RELIABILITY",
        "New publisher discovered on topic '/x', offering incompatible QoS. No messages will be received from it. "
        "Last incompatible policy: RELIABILITY",
        "best effort got it",
    ]


def test_a_timer_first_fires_a_period_after_it_starts_and_skips_what_it_missed(run: Callable[..., NodeAlone]) -> None:
    node = run("""
rclpy.init()
node = Node("timer")
calls = []
def tick():
    calls.append(node.get_clock().now().nanoseconds)
    node.get_logger().info(f"tick {len(calls)}")
    if len(calls) == 2:
        time.sleep(0.75)  # late: the periods it spans are skipped, on the timer's phase
node.create_timer(0.25, tick)
rclpy.spin(node)
""")
    node.advance(0.0, 2.1)
    assert node.lines() == [(0.25, "tick 1"), (0.5, "tick 2"), (1.25, "tick 3"), (1.5, "tick 4"), (1.75, "tick 5"),
                            (2.0, "tick 6")]  # fmt: skip


def test_the_node_s_clock_is_the_robot_s_wall_clock_and_time_follows_simulated_time(
    run: Callable[..., NodeAlone],
) -> None:
    node = run("""
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
rclpy.init()
node = Node("clock")
start = node.get_clock().now()
time.sleep(1.5)
now = node.get_clock().now()
steady = Clock(clock_type=ClockType.STEADY_TIME).now()
node.get_logger().info(f"{start.seconds_nanoseconds()} {(now - start).nanoseconds} {now.clock_type.name} "
                       f"{time.time():.2f} {time.monotonic():.2f} {steady.nanoseconds} {now - Duration(seconds=1)}")
""")
    node.advance(0.0, 2.0)
    expected = "(1600000000, 0) 1500000000 ROS_TIME 1600000001.50 1.50 1500000000 "
    assert node.lines() == [(1.5, expected + "Time(nanoseconds=1600000000500000000, clock_type=ROS_TIME)")]


def test_parameters_take_their_type_from_the_default_and_the_command_line_overrides_them(
    run: Callable[..., NodeAlone],
) -> None:
    source = """
rclpy.init()
node = Node("params")
node.declare_parameter("speed", 0.1)
node.declare_parameter("name", "office")
node.get_logger().info(f"{node.get_parameter('speed').value} {node.get_parameter('name').value} "
                       f"{node.get_parameter('use_sim_time').value}")
"""
    node = run(source, "--ros-args", "-p", "speed:=0.2", "-p", "name:=mail")
    node.advance(0.0, 0.1)
    assert node.lines() == [(0.0, "0.2 mail False")]
    wrong = run(source, "--ros-args", "-p", "speed:=1")  # an int where the default is a float: refused as rclpy does
    reply = wrong.advance(0.0, 0.1)
    assert reply.state is State.CRASHED
    assert reply.failure is not None
    assert reply.failure.text.rstrip().endswith(
        "InvalidParameterTypeException: Trying to set parameter 'speed' to '1' of type 'INTEGER', "
        "expecting type 'DOUBLE': speed"
    )


def test_ctrl_c_with_rclpy_s_handler_shuts_the_context_down_and_without_it_the_finally_can_publish(
    run: Callable[..., NodeAlone],
) -> None:
    source = """
import sys
from geometry_msgs.msg import TwistStamped
from rclpy.signals import SignalHandlerOptions
options = SignalHandlerOptions.NO if sys.argv[1] == "no" else SignalHandlerOptions.ALL
rclpy.init(signal_handler_options=options)
node = Node("stopper")
pub = node.create_publisher(TwistStamped, "cmd_vel", 10)
try:
    rclpy.spin(node)
except KeyboardInterrupt:
    node.get_logger().info(f"KeyboardInterrupt; ok {rclpy.ok()}")
finally:
    try:
        pub.publish(TwistStamped())
        node.get_logger().info("stop published")
    except Exception as exc:
        node.get_logger().info(f"{type(exc).__name__}: {exc}")
    try:
        rclpy.shutdown()
        node.get_logger().info("shut down")
    except Exception as exc:
        node.get_logger().info(f"{type(exc).__name__}: {exc}")
"""
    results = {}
    for options in ("no", "all"):
        node = run(source, options)
        node.advance(0.0, 1.0)
        node.signal(2.0)
        results[options] = [text for _, text in node.lines()]
    assert results["no"] == ["KeyboardInterrupt; ok True", "stop published", "shut down"]
    assert results["all"] == [
        "KeyboardInterrupt; ok False",
        "RCLError: Failed to publish: publisher's context is invalid",
        "RCLError: failed to shutdown: rcl_shutdown already called on the given context",
    ]


def test_a_spin_in_another_thread_ends_with_external_shutdown_and_the_main_thread_sleeps_on_a_rate(
    run: Callable[..., NodeAlone],
) -> None:
    node = run("""
import threading
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
rclpy.init()
node = Node("threads")
ends = []
def spin():
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except ExternalShutdownException:
        ends.append("ExternalShutdownException")
spinner = threading.Thread(target=spin)
spinner.start()
rate = node.create_rate(4)
try:
    while rclpy.ok():
        node.get_logger().info("loop")
        rate.sleep()
except KeyboardInterrupt:
    spinner.join()
    node.get_logger().info(f"ended: {ends}")
""")
    node.advance(0.0, 0.6)
    node.signal(1.0)
    # SIGINT comes as the clock stands, at the last thing that happened before 0.6
    assert node.lines() == [(0.0, "loop"), (0.25, "loop"), (0.5, "loop"), (0.5, "ended: ['ExternalShutdownException']")]


def test_reentrant_callbacks_overlap_under_a_multi_threaded_executor_and_exclusive_ones_do_not(
    run: Callable[..., NodeAlone],
) -> None:
    source = """
import sys
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
rclpy.init()
node = Node("mt")
group = ReentrantCallbackGroup() if sys.argv[1] == "reentrant" else MutuallyExclusiveCallbackGroup()
def slow(msg):
    node.get_logger().info(f"start {msg.data}")
    time.sleep(0.3)
    node.get_logger().info(f"end {msg.data}")
node.create_subscription(UInt32, "line_idx", slow, 10, callback_group=group)
executor = MultiThreadedExecutor()
executor.add_node(node)
executor.spin()
"""
    seen = {}
    for kind in ("reentrant", "exclusive"):
        node = run(source, kind)
        node.advance(0.0, 0.1, [line(1)])
        node.advance(0.1, 1.0, [line(2)])
        seen[kind] = node.lines()
    assert seen["reentrant"] == [(0.0, "start 1"), (0.1, "start 2"), (0.3, "end 1"), (0.4, "end 2")]
    assert seen["exclusive"] == [(0.0, "start 1"), (0.3, "end 1"), (0.3, "start 2"), (0.6, "end 2")]


def test_a_callback_s_exception_ends_the_spin_and_the_node(run: Callable[..., NodeAlone]) -> None:
    node = run("""
rclpy.init()
node = Node("raiser")
def on_line(msg):
    raise ValueError(f"bad reading {msg.data}")
node.create_subscription(UInt32, "line_idx", on_line, 1)
rclpy.spin(node)
""")
    reply = node.advance(0.0, 0.1, [line(7)])
    assert reply.state is State.CRASHED
    assert reply.failure is not None
    assert reply.failure.text.rstrip().endswith("ValueError: bad reading 7")


def test_rate_sleep_in_a_single_threaded_callback_stops_the_node_in_one_line(run: Callable[..., NodeAlone]) -> None:
    node = run("""
rclpy.init()
node = Node("rater")
rate = node.create_rate(10)
node.create_subscription(UInt32, "line_idx", lambda msg: rate.sleep(), 1)
rclpy.spin(node)
""")
    reply = node.advance(0.0, 0.5, [line(1)])
    assert reply.state is State.CRASHED
    assert reply.failure is not None
    path = node.path
    assert reply.failure.text == (
        f"{path}:9: rate.sleep() in a callback of the single-threaded executor that must run the rate's timer: it "
        "would wait for ever (on the robot the node hangs here); sleep with time.sleep, or spin the node in another "
        "thread (rclpy.spin in a thread of its own, or a MultiThreadedExecutor) and sleep there"
    )


def test_logs_are_rclpy_s_format_with_throttle_once_and_skip_first(run: Callable[..., NodeAlone]) -> None:
    node = run("""
rclpy.init()
node = Node("logger", namespace="robot")
log = node.get_logger()
for i in range(6):
    log.info(f"throttled {i}", throttle_duration_sec=0.25)
    log.warning(f"once {i}", once=True)
    log.error(f"skip first {i}", skip_first=True) if i < 2 else None
    log.debug("not shown")
    time.sleep(0.1)
""")
    node.advance(0.0, 1.0)
    raw = [record.line for reply in node.replies for record in reply.out if hasattr(record, "line")]
    assert raw == [
        "[INFO] [1600000000.000000000] [robot.logger]: throttled 0",
        "[WARN] [1600000000.000000000] [robot.logger]: once 0",
        "[ERROR] [1600000000.100000000] [robot.logger]: skip first 1",
        "[INFO] [1600000000.300000000] [robot.logger]: throttled 3",
    ]


def test_init_twice_a_node_before_init_and_a_wrong_qos_fail_as_rclpy_fails(run: Callable[..., NodeAlone]) -> None:
    node = run("""
from std_msgs.msg import String
for attempt in (
    lambda: Node("early"),
    lambda: (rclpy.init(), rclpy.init()),
    lambda: Node("qos").create_publisher(String, "x", "10"),
    lambda: Node("bad name"),
):
    try:
        attempt()
    except Exception as exc:
        print(type(exc).__name__, str(exc).splitlines()[0])
""")
    node.advance(0.0, 0.1)
    assert [text for _, text in node.lines()] == [
        "NotInitializedException rclpy.init() has not been called. msg:cannot create node",
        "RuntimeError Context.init() must only be called once",
        "TypeError Expected QoSProfile or int, but received <class 'str'>",
        "InvalidNodeNameException Invalid node name: node name must not contain characters other than alphanumerics "
        "or '_':",
    ]


TWIST_NODE = """\
import rclpy
from geometry_msgs.msg import Twist
from rclpy.node import Node

rclpy.init()
node = Node("twister")
pub = node.create_publisher(Twist, "cmd_vel", 10)
def drive():
    msg = Twist()
    msg.linear.x = 0.1
    pub.publish(msg)
node.create_timer(0.1, drive)
rclpy.spin(node)
"""


def test_a_twist_on_jazzy_moves_nothing_and_says_so(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = tmp_path / "twister.py"
    node.write_text(TWIST_NODE, encoding="utf-8")
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2", "--json")
    data = json.loads(result.out)
    logs = [(e["node"], e["text"]) for e in data["events"] if e["kind"] == "log"]
    assert ("twister", "[WARN] [1600000000.000000000] [twister]: Incompatible type on topic '/cmd_vel', no messages "
            "will be sent to it.") in logs  # fmt: skip
    hints = [text for who, text in logs if who == "mailsim"]
    assert hints == [
        "twister publishes cmd_vel as geometry_msgs/msg/Twist; the TurtleBot3 on Jazzy takes "
        "geometry_msgs/msg/TwistStamped (enable_stamped_cmd_vel), so the robot does not move: publish a TwistStamped, "
        "its twist the Twist and header.stamp the node's clock's now().to_msg()"
    ]
    assert data["outcome"] == "timeout"


def test_a_twist_on_jazzy_leaves_the_robot_where_it_started(tmp_path: Path) -> None:
    from support import GALBRAITH

    from mailsim import World, run_episode
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    node = tmp_path / "twister.py"
    node.write_text(TWIST_NODE, encoding="utf-8")
    world = World.load(GALBRAITH)
    config = world.config([Setting("sim.max_time", 2.0, "test")])
    result = run_episode(world, config, [7], 1, RosNodes([NodeRun.file(node)]), controller_name="ros:twister.py")
    assert len(result.trajectory) > 90
    assert (result.trajectory == result.trajectory[0]).all()


EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "ros2"
QUICK = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "140", "--json"]


@pytest.mark.parametrize("example", ["final_project.py", "sleepy_callbacks.py", "multithreaded.py"])
def test_each_ros2_example_delivers_at_the_right_office(example: str, cli: Callable[..., CliResult]) -> None:
    result = cli("ros", EXAMPLES / example, *QUICK)
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["outcome"] == "success"
    assert [(d["target"], d["office"]) for d in data["deliveries"]] == [(7, 7)]
    assert any(e["kind"] == "log" and "[INFO] [16000000" in e["text"] for e in data["events"])


def test_a_ros2_example_gives_the_same_json_twice_and_under_load(cli: Callable[..., CliResult]) -> None:
    import subprocess
    import sys

    runs = []
    for loaded in (False, True):
        burner = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if loaded else None
        try:
            data = json.loads(cli("ros", EXAMPLES / "multithreaded.py", *QUICK).out)
        finally:
            if burner is not None:
                burner.kill()
                burner.wait()
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
    assert runs[0] == runs[1]


ODOM_NODE = """\
import rclpy
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

rclpy.init()
node = Node("odometer", parameter_overrides=[rclpy.Parameter("use_sim_time", value=True)])
pub = node.create_publisher(TwistStamped, "cmd_vel", 10)
clocks = []
def on_odom(msg):
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    node.get_logger().info(f"{msg.header.stamp.sec}.{msg.header.stamp.nanosec:09d} {p.x:.4f} {p.y:.4f} {q.w:.4f} "
                           f"{msg.twist.twist.linear.x} {msg.header.frame_id} {msg.child_frame_id} "
                           f"{node.get_clock().now().nanoseconds} {clocks[-1] if clocks else None}")
node.create_subscription(Clock, "/clock", lambda m: clocks.append(m.clock.sec * 10**9 + m.clock.nanosec), 10)
node.create_subscription(Odometry, "odom", on_odom, 10)
def drive():
    msg = TwistStamped()
    msg.twist.linear.x = 0.1
    pub.publish(msg)
node.create_timer(0.1, drive)
rclpy.spin(node)
"""


def test_odom_is_the_wheels_odometry_and_clock_gazebo_s_to_a_ros2_node_that_subscribes(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = tmp_path / "odometer.py"
    node.write_text(ODOM_NODE, encoding="utf-8")
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2", "--json")
    lines = [e["text"].split("]: ", 1)[1] for e in json.loads(result.out)["events"] if e.get("node") == "odometer"]
    assert len(lines) == 30  # 15 Hz, the course's camera rate for rclpy nodes
    first, last = lines[0].split(), lines[-1].split()
    assert first == ["1600000000.000000000", "0.0000", "0.0000", "1.0000", "0.0", "odom", "base_footprint",
                     "33600000000", "33600000000"]  # fmt: skip
    # the robot drove straight at 0.1 m/s from its start; the node's sim time is Gazebo's, as /clock is
    assert last[0] == "1600000001.940000000"
    assert 0.17 < float(last[1]) < 0.20
    assert abs(float(last[2])) < 1e-3
    assert last[4] == "0.1"
    assert int(last[7]) == 33_600_000_000 + 1_940_000_000 == int(last[8])
