"""How fast a ROS node runs under mailsim: the example nodes' real-time factors, ROS 1 and ROS 2, against the
built-in seed controller on the same episodes and against each other.

    python benchmarks/bench_ros.py [--repeat 5]

Runs the Galbraith demo (deliver 7 9 0, seeds 1..repeat) in this process, the map loaded once, with four
controllers in turn on each seed:

- the seed controller (built in);
- ``examples/ros/node_2020.py``, the report's 2020-style rospy node, its camera at rospy's 8 Hz;
- ``examples/ros/node_2022.py``, a rospy node with the same types and state machine as the ROS 2 example, its
  camera at 15 Hz: the ROS 2 node's twin;
- ``examples/ros2/final_project.py``, the course's 2026 rclpy node, its camera at rclpy's 15 Hz.

It prints each one's median real-time factor (simulated seconds per wall second, the node's start and shutdown
included) and three ratios of wall time on the same episode, each beside its goal: a node's against the seed
controller's (ROS 1 and ROS 2, goal <= 4x), and the ROS 2 node's against its ROS 1 twin's (goal <= 1.2x); and
the ROS 2 node's real-time factor against its goal of 200x on a free core. From the second episode of a node
on, its process has been started ahead, during the episode before (as in a sweep's worker); the same ROS 1
episodes are then run again with a process started ahead and without, interleaved, and the ratio of their
wall times printed, with how long a node's process takes to reach its first wait either way. A minimal node
of each client library (both camera topics, one line of steering), run for as long, says what the bridge
itself costs. A pure-Python loop run alone and two at once, first and last (``cores.py``), says whether the
cores were free.
"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING

import cores

if TYPE_CHECKING:
    from collections.abc import Callable

    from mailsim import Config, Controller, World

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"
NODE_2020 = ROOT / "examples" / "ros" / "node_2020.py"
NODE_2022 = ROOT / "examples" / "ros" / "node_2022.py"
FINAL_PROJECT = ROOT / "examples" / "ros2" / "final_project.py"

NODE_GOAL = 4.0
"""a node's wall time at most this many times the seed controller's on the same episode"""
TWIN_GOAL = 1.2
"""the ROS 2 node's wall time at most this many times its ROS 1 twin's"""
RTF_GOAL = 200.0
"""the ROS 2 node's real-time factor at least this on a free core"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat

    from mailsim import SeedController, World, run_episode
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    print(f"python {sys.version.split()[0]}, {cores.machine()}")
    print(cores.check().line())
    world = World.load(MAP)
    config = world.config()
    at_15 = dataclasses.replace(config, ros=dataclasses.replace(config.ros, camera_rate=15.0))
    run_episode(world, config, [7, 9, 0], 0, SeedController())  # warm-up: builds the floor table
    runs: dict[str, tuple[Config, Callable[[], Controller]]] = {
        "seed controller": (config, SeedController),
        "node_2020.py (rospy, 8 Hz)": (config, lambda: RosNodes([NodeRun.file(NODE_2020)])),
        "node_2022.py (rospy, 15 Hz)": (at_15, lambda: RosNodes([NodeRun.file(NODE_2022)])),
        "final_project.py (rclpy, 15 Hz)": (config, lambda: RosNodes([NodeRun.file(FINAL_PROJECT)])),
    }
    walls: dict[str, list[float]] = {name: [] for name in runs}
    rtfs: dict[str, list[float]] = {name: [] for name in runs}
    cpus: dict[str, list[float]] = {name: [] for name in runs}
    for seed in range(1, repeat + 1):
        line = []
        for name, (cfg, make) in runs.items():
            cpu = _cpu()
            result = run_episode(world, cfg, [7, 9, 0], seed, make(), controller_name=name, record_trajectory=False)
            cpus[name].append(_cpu() - cpu)
            walls[name].append(result.wall_time_s)
            rtfs[name].append(result.real_time_factor)
            line.append(
                f"{name.split(' ')[0]} {result.outcome} {result.sim_time_s:.1f} s {result.real_time_factor:.0f}x"
            )
        print(f"seed {seed}: " + "; ".join(line))
    cold: list[float] = []
    warm: list[float] = []  # interleaved: a process started with its episode, then one started ahead
    for seed in range(1, repeat + 1):
        for ahead, into in ((False, cold), (True, warm)):
            nodes = RosNodes([NodeRun.file(NODE_2020)], ahead=ahead)
            into.append(run_episode(world, config, [7, 9, 0], seed, nodes, controller_name="node_2020.py",
                                    record_trajectory=False).wall_time_s)  # fmt: skip
    minimal = {client: _minimal_node(world, config, repeat, source) for client, source in MINIMAL.items()}
    starts = [_node_start(ahead=False) for _ in range(3)]
    started_ahead = [_node_start(ahead=True) for _ in range(3)]

    seed_name, rclpy_name = "seed controller", "final_project.py (rclpy, 15 Hz)"
    print(f"{repeat} episodes of each, in turn on each seed; Gazebo runs a node at 1x")
    for name in runs:
        print(f"  {name:32s} real-time factor median {statistics.median(rtfs[name]):6.0f}x")
    for client, factors in minimal.items():
        print(f"  {'a minimal ' + client + ' node':32s} real-time factor median {statistics.median(factors):6.0f}x"
              "   (the bridge's own cost)")  # fmt: skip
    rtf = statistics.median(rtfs[rclpy_name])
    print(f"  the ROS 2 node's real-time factor: {rtf:.0f}x   (goal >= {RTF_GOAL:.0f}x on a free core: "
          f"{'met' if rtf >= RTF_GOAL else 'NOT met'})")  # fmt: skip
    for name in list(runs)[1:]:
        _ratio(f"{name.split(' ')[0]} / seed controller", walls[name], walls[seed_name], NODE_GOAL)
        _ratio("    CPU time (both processes)", cpus[name], cpus[seed_name], None)
    _ratio("final_project.py / node_2022.py (its twin)", walls[rclpy_name], walls["node_2022.py (rospy, 15 Hz)"],
           TWIN_GOAL)  # fmt: skip
    _ratio("node_2020.py started ahead / with its episode", warm, cold, None)
    print(
        f"  a node's process starting (to its first wait), median of 3: {statistics.median(starts):.2f} s; "
        f"started ahead {statistics.median(started_ahead):.2f} s"
    )
    print(cores.check().line())


def _ratio(what: str, walls: list[float], base: list[float], goal: float | None) -> None:
    """Print the median of the episodes' ratios of ``walls`` to ``base``, beside ``goal`` when there is one."""
    ratio = statistics.median(a / b for a, b in zip(walls, base, strict=True))
    verdict = "" if goal is None else f"   (goal <= {goal}x: {'met' if ratio <= goal else 'NOT met'})"
    print(f"  {what:48s} {ratio:5.2f}x{verdict}")


MINIMAL = {
    "rospy": """\
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String

rospy.init_node("minimal")
cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
twist = Twist()
twist.linear.x = 0.1


def on_line(msg):
    twist.angular.z = 0.005 * (320 - int(msg.data))
    cmd.publish(twist)


rospy.Subscriber("camera_rgb", String, lambda msg: None)
rospy.Subscriber("line_idx", String, on_line)
rospy.spin()
""",
    "rclpy": """\
import rclpy
from geometry_msgs.msg import TwistStamped
from std_msgs.msg import Float64MultiArray, UInt32

rclpy.init()
node = rclpy.create_node("minimal")
cmd = node.create_publisher(TwistStamped, "cmd_vel", 10)
twist = TwistStamped()
twist.twist.linear.x = 0.1


def on_line(msg):
    twist.twist.angular.z = 0.005 * (320 - msg.data)
    cmd.publish(twist)


node.create_subscription(Float64MultiArray, "mean_img_rgb", lambda msg: None, 1)
node.create_subscription(UInt32, "line_idx", on_line, 1)
rclpy.spin(node)
""",
}
"""Nodes that subscribe to both camera topics and steer on the line with one line of code, one per client
library: what is left of a node's run is the bridge (its process, its threads' turns, the pipe)."""


def _minimal_node(world: World, config: Config, repeat: int, source: str) -> list[float]:
    """Real-time factors of the node ``source`` on the demo's first ``repeat`` seeds, for as long as the demo
    takes (it delivers nothing, so it runs to that time limit)."""
    from mailsim import run_episode
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    limited = dataclasses.replace(config, sim=dataclasses.replace(config.sim, max_time=232.5))
    rtf = []
    with tempfile.TemporaryDirectory() as tmp:
        node = Path(tmp) / "minimal_node.py"
        node.write_text(source, encoding="utf-8")
        for seed in range(1, repeat + 1):
            result = run_episode(world, limited, [7, 9, 0], seed, RosNodes([NodeRun.file(node)]),
                                 controller_name="ros:minimal_node.py", record_trajectory=False)  # fmt: skip
            rtf.append(result.real_time_factor)
    return rtf


def _node_start(*, ahead: bool) -> float:
    """Wall seconds from asking for node_2020.py's process to its first answer (when all its threads wait),
    ``ahead``: taking the process started ahead for it (after a pause, as if an episode ran meanwhile)."""
    from mailsim.ros.launch import NodeRun
    from mailsim.ros.process import NodeProcess

    t = time.perf_counter()
    proc = NodeProcess(NodeRun.file(NODE_2020), sys.executable, 10.0, 0.02, ahead=ahead)
    proc.receive()
    elapsed = time.perf_counter() - t
    proc.close()
    if ahead:
        time.sleep(1.0)
    return elapsed


def _cpu() -> float:
    """User + system CPU seconds of this process and its finished children (the nodes' processes)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


if __name__ == "__main__":
    main()
