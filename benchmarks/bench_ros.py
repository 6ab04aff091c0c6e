"""How fast a ROS node runs under mailsim: the 2020-style example node's real-time factor, and its cost
against the built-in seed controller on the same episodes.

    python benchmarks/bench_ros.py [--repeat 5]

Runs the Galbraith demo (deliver 7 9 0, seeds 1..repeat) alternately with ``ros:examples/ros/node_2020.py``
and with the seed controller, in this process with the map loaded once, and prints each one's median
real-time factor (simulated seconds per wall second, the node's start and shutdown included) and the ratio
of the node's wall time to the seed controller's. Gazebo runs the same node at 1x. From the third episode
on, the node's process has been started ahead, during the episode before (as in a sweep's worker); the
same episodes are then run again, with a process started ahead and without, interleaved, and the ratio of
their wall times printed, with how long the node's process takes to reach its first wait either way (numpy
imported). A minimal node (both camera topics, one line of steering) run for
as long says what the bridge itself costs. Last, a pure-Python loop of 2M additions, timed before and
after (about 0.14 s on a free core of the 2-core Xeon the figures in docs/ros.md come from), so that runs
on a loaded machine can be told apart.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import resource
import statistics
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mailsim import Config, World

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"
NODE = ROOT / "examples" / "ros" / "node_2020.py"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat

    from mailsim import SeedController, World, run_episode
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    node = NodeRun.file(NODE)
    spin_before = _spin()
    world = World.load(MAP)
    config = world.config()
    run_episode(world, config, [7, 9, 0], 0, SeedController())  # warm-up: builds the floor table
    node_rtf, seed_rtf, ratios, cpu_ratios = [], [], [], []
    for seed in range(1, repeat + 1):
        ahead = _waiting_for(NODE)
        cpu0 = _cpu()
        ros = run_episode(world, config, [7, 9, 0], seed, RosNodes([node]), controller_name="ros:node_2020.py",
                          record_trajectory=False)  # fmt: skip
        cpu1 = _cpu()
        base = run_episode(world, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
        cpu2 = _cpu()
        node_rtf.append(ros.real_time_factor)
        seed_rtf.append(base.real_time_factor)
        ratios.append(ros.wall_time_s / base.wall_time_s)
        cpu_ratios.append((cpu1 - cpu0) / (cpu2 - cpu1))
        print(
            f"seed {seed}: node {ros.outcome} {ros.sim_time_s:.1f} s in {ros.wall_time_s:.2f} s "
            f"({ros.real_time_factor:.0f}x{', started ahead' if ahead else ''}); seed controller "
            f"{base.outcome} {base.sim_time_s:.1f} s in {base.wall_time_s:.2f} s ({base.real_time_factor:.0f}x)"
        )
    cold, warm = [], []  # interleaved: a process started with its episode, then one started ahead
    for seed in range(1, repeat + 1):
        for nodes, walls in ((RosNodes([node], ahead=False), cold), (RosNodes([node]), warm)):
            walls.append(run_episode(world, config, [7, 9, 0], seed, nodes, controller_name="ros:node_2020.py",
                                     record_trajectory=False).wall_time_s)  # fmt: skip
    minimal = _minimal_node(world, config, repeat)
    starts = [_node_start(ahead=False) for _ in range(3)]
    ahead = [_node_start(ahead=True) for _ in range(3)] if repeat > 2 else [math.nan]
    spin_after = _spin()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{repeat} episodes each, alternating; {os.cpu_count()} cores, load {load:.1f}, {platform.system().lower()}")
    print(f"  2020-style node     real-time factor median {statistics.median(node_rtf):6.0f}x   (Gazebo: 1x)")
    print(
        f"    with its process started ahead / started with the episode, wall time: "
        f"{statistics.median(warm) / statistics.median(cold):.2f}x ({repeat} of each, interleaved)"
    )
    print(f"  seed controller     real-time factor median {statistics.median(seed_rtf):6.0f}x")
    print(f"  a minimal node      real-time factor median {statistics.median(minimal):6.0f}x   (the bridge's own cost)")
    print(f"  node / seed controller wall time, median {statistics.median(ratios):.2f}x")
    print(f"  node / seed controller CPU time (both processes), median {statistics.median(cpu_ratios):.2f}x")
    print(
        f"  the node's process starting (to its first wait), median of 3 {statistics.median(starts):.2f} s; "
        f"started ahead {statistics.median(ahead):.2f} s"
    )
    print(f"  pure-Python loop of 2M additions: {spin_before:.2f} s before, {spin_after:.2f} s after")


def _spin() -> float:
    """Seconds for a pure-Python loop of 2M additions: how much of a core this process gets."""
    t = time.perf_counter()
    s = 0
    for i in range(2_000_000):
        s += i
    return time.perf_counter() - t


MINIMAL_NODE = """\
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
"""
"""A node that subscribes to both camera topics and steers on the line with one line of code: what is left of
a node's run is the bridge (its process, its threads' turns, the pipe)."""


def _minimal_node(world: World, config: Config, repeat: int) -> list[float]:
    """Real-time factors of :data:`MINIMAL_NODE` on the demo's first ``repeat`` seeds, for as long as the demo
    takes (it delivers nothing, so it runs to that time limit)."""
    import dataclasses
    import tempfile

    from mailsim import run_episode
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    limited = dataclasses.replace(config, sim=dataclasses.replace(config.sim, max_time=232.5))
    rtf = []
    with tempfile.TemporaryDirectory() as tmp:
        node = Path(tmp) / "minimal_node.py"
        node.write_text(MINIMAL_NODE, encoding="utf-8")
        for seed in range(1, repeat + 1):
            result = run_episode(world, limited, [7, 9, 0], seed, RosNodes([NodeRun.file(node)]),
                                 controller_name="ros:minimal_node.py", record_trajectory=False)  # fmt: skip
            rtf.append(result.real_time_factor)
    return rtf


def _waiting_for(node: Path) -> bool:
    """Whether a process started ahead waits for ``node``'s next episode."""
    from mailsim.ros import process

    return any(launch.run.program == node for launch in process._SPARES.waiting)


def _node_start(*, ahead: bool) -> float:
    """Wall seconds from asking for the node's process to its first answer (when all its threads wait),
    ``ahead``: taking the process started ahead for it (after a pause, as if an episode ran meanwhile)."""
    from mailsim.ros.launch import NodeRun
    from mailsim.ros.process import NodeProcess

    t = time.perf_counter()
    proc = NodeProcess(NodeRun.file(NODE), sys.executable, 10.0, 0.02, ahead=ahead)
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
