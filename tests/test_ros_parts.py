"""The ROS bridge's parts: recognising a manoeuvre, scoring it, the camera's payloads and remapped names."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import CliResult

from mailsim.messages import Action, Delivery, Pose
from mailsim.ros.manoeuvre import ManoeuvreDetector
from mailsim.sim import World

DT = 0.02


def _detect(commands: list[tuple[float, float, float]]) -> list[tuple[float, str, int]]:
    """(v, w, seconds) segments through a detector with the default keys; the (at, side, end in degrees) of each
    manoeuvre it recognised."""
    detector = ManoeuvreDetector(stand_speed=0.01, min_turn=math.pi / 4, back_turn=math.pi / 4, back_within=math.pi / 3)
    found, t = [], 0.0
    for v, w, seconds in commands:
        for _ in range(round(seconds / DT)):
            m = detector.update(t, v, w, DT)
            if m is not None:
                found.append((round(m.at, 6), m.side, round(math.degrees(m.end))))
            t += DT
    return found


QUARTER = math.pi / 12  # the report's 6 s quarter turns


@pytest.mark.parametrize(
    ("commands", "found"),
    [
        # the report's: 90 deg in and back, then on along the line
        ([(0.1, 0, 2), (0, QUARTER, 6), (0, -QUARTER, 6), (0.1, 0, 2)], [(8.0, "left", 0)]),
        ([(0.1, 0, 2), (0, -QUARTER, 6), (0, QUARTER, 6), (0.1, 0, 2)], [(8.0, "right", 0)]),  # away from the doors
        # a 2022-style turn: -pi/8 for 4 s held 2 s more (-135 deg), +pi/8 for 4.35 s (+98 deg), 37 deg off
        ([(0.1, 0, 2), (0, -math.pi / 8, 6), (0, math.pi / 8, 4.36), (0.1, 0.2, 2)], [(8.0, "right", -37)]),
        # the last delivery, after which the node stands still: the turn back ended when the turning stopped
        ([(0, QUARTER, 6), (0, -QUARTER, 6), (0, 0, 10)], [(6.0, "left", 0)]),
        # turned back past the heading it stood with, by less than back_within
        ([(0, QUARTER, 6), (0, -QUARTER, 8), (0.1, 0, 1)], [(6.0, "left", -30)]),
    ],
)
def test_a_turn_in_place_and_back_to_near_the_line_is_a_delivery(
    commands: list[tuple[float, float, float]], found: list[tuple[float, str, int]]
) -> None:
    assert _detect(commands) == found


@pytest.mark.parametrize(
    "commands",
    [
        [(0, math.pi / 4, 4), (0.1, 0, 2)],  # a U-turn: half a turn, then driving off the other way
        [(0, math.pi / 4, 4), (0, -math.pi / 24, 2), (0.1, 0, 2)],  # a U-turn, squared up by 15 deg
        [(0, math.pi / 4, 60)],  # spinning in place for ever
        [(0, QUARTER, 2), (0, -QUARTER, 2), (0.1, 0, 1)] * 3,  # wiggles of 30 deg
        [(0.1, QUARTER, 6), (0.1, -QUARTER, 6)],  # a turn while driving, not standing
        [(0, QUARTER, 6), (0, -QUARTER, 2), (0.1, 0, 2)],  # 90 deg in, 30 back (less than back_turn), 60 off
        [(0, -math.pi / 8, 6), (0, math.pi / 8, 3), (0.1, 0, 2)],  # -135 deg, 68 back, but 68 off (past back_within)
    ],
)
def test_a_u_turn_a_spin_a_wiggle_or_a_turn_while_driving_is_none(commands: list[tuple[float, float, float]]) -> None:
    assert _detect(commands) == []


def test_the_footprint_names_the_office_it_covers_most(galbraith: World) -> None:
    office = galbraith.spec.offices[7]
    x, y, heading = galbraith.spec.loop.at(office.s)
    assert galbraith.footprint_office(Pose(x, y, heading)) == 7
    # the axle 0.27 m past the patch's centre (0.02 m beyond its end): the body still stands mostly on it
    ahead = 0.27
    assert galbraith.office_under(x + ahead * math.cos(heading), y + ahead * math.sin(heading)) is None
    assert galbraith.footprint_office(Pose(x + ahead * math.cos(heading), y + ahead * math.sin(heading), heading)) == 7
    assert galbraith.footprint_office(Pose(2.3, 2.3, 0.0)) is None  # the middle of the loop


def test_a_claim_without_target_goes_to_the_nearest_pending_one(galbraith: World) -> None:
    from mailsim.episode import Episode

    with Episode(galbraith, galbraith.config(), [7, 1], seed=1) as episode:  # starts between offices 0 and 1
        episode.step(Action(0.0, 0.0))
        episode.step(Action(0.0, 0.0, deliver=Delivery(None, None, None, at=0.0, turn="left")))
    [record] = episode.task.deliveries
    assert (record.target, record.office, record.correct, record.turn) == (1, None, False, "left")


REMAP_NODE = """\
import rospy
from std_msgs.msg import String, UInt32
got = {}
def keep(msg, name):
    got.setdefault(name, msg.data)
rospy.init_node("remap")
rospy.Subscriber("my_colour", String, keep, callback_args="colour")
rospy.Subscriber("line_idx", UInt32, keep, callback_args="line")
rospy.sleep(0.1)
rospy.loginfo("%s %s %s", got["colour"], got["line"], rospy.myargv())
rospy.spin()
"""


def test_a_remapped_name_gets_the_camera_in_the_node_s_types(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = tmp_path / "remap.py"
    node.write_text(REMAP_NODE, encoding="utf-8")
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "0.5", "--noise", "none", "--json"]
    # an empty side is ignored and a second := refused, as rosgraph does: line_idx keeps its name
    result = cli("ros", node, *args, "--", "my_colour:=camera_rgb", "plain", "line_idx:= ", "a:=b:=c")
    logs = [e["text"] for e in json.loads(result.out)["events"] if e["kind"] == "log"]
    assert logs.pop(0) == "ERROR: Invalid remapping argument 'a:=b:=c'"
    # on the line at the start, with no noise: the line's grey as 'r:R, g:G, b:B', the line mid-view as an int
    found = re.fullmatch(
        r"\[INFO\] \[1600000000\.100000, 1600000000\.100000\]: r:([\d.]+), g:([\d.]+), b:([\d.]+) (\d+) (.*)", logs[0]
    )
    assert found is not None, logs[0]
    r, g, b, line, argv = found.groups()
    assert float(r) == float(g) == float(b)
    assert 222 < float(r) < 224
    assert 300 < int(line) < 340
    assert argv == f"['{node}', 'plain']"  # myargv() without the remapping


def test_processes_started_ahead_are_few_and_ended_at_the_end(tmp_path: Path) -> None:
    from mailsim.ros.launch import NodeRun
    from mailsim.ros.process import _Launch, _Spares

    spares = _Spares()
    launches = []
    for i in range(spares.LIMIT + 1):
        node = tmp_path / f"n{i}.py"
        node.write_text("import rospy\n", encoding="utf-8")
        launches.append(_Launch.of(NodeRun.file(node), sys.executable))
        spares.prepare(launches[-1])
    first = spares.take(launches[0])
    assert first is None  # the oldest was ended to keep the limit
    waiting = [spares.waiting[launch][0] for launch in launches[1:]]
    assert len(spares.waiting) == spares.LIMIT
    spares.close()
    assert spares.waiting == {}
    assert all(proc.poll() is not None for proc in waiting)  # ended, not left behind


def test_a_node_run_with_ahead_false_leaves_the_process_started_ahead_waiting(tmp_path: Path) -> None:
    import dataclasses

    from support import ROOT

    from mailsim import run_episode
    from mailsim.ros import process
    from mailsim.ros.bridge import RosNodes
    from mailsim.ros.launch import NodeRun

    node = tmp_path / "idle.py"
    node.write_text("import random\nimport rospy\nrospy.init_node('idle')\nrospy.loginfo('%r', random.random())\n"
                    "rospy.spin()\n", encoding="utf-8")  # fmt: skip
    world = World.load(ROOT / "maps" / "galbraith.yaml")
    config = world.config()
    config = dataclasses.replace(config, sim=dataclasses.replace(config.sim, max_time=0.1))

    def run(ahead: bool) -> tuple[object, list[object]]:
        result = run_episode(
            world, config, [7], 1, RosNodes([NodeRun.file(node)], ahead=ahead), controller_name="ros:idle.py"
        )
        waiting = [started[0] for launch, started in process._SPARES.waiting.items() if launch.run.program == node]
        data = result.to_json()
        del data["wall_time_s"]
        return data, waiting

    first, _ = run(True)
    second, [spare] = run(True)  # run twice: the next one is started ahead
    third, [still] = run(False)
    fourth, [after] = run(True)
    assert still is spare  # not taken by the run that starts its own
    assert after is not spare  # taken by the next run that may
    assert first == second == third == fourth


def test_a_forked_child_forgets_the_processes_started_ahead_and_leaves_them_to_the_parent(tmp_path: Path) -> None:
    import os

    from mailsim.ros import process
    from mailsim.ros.launch import NodeRun

    node = tmp_path / "n.py"
    node.write_text("import rospy\n", encoding="utf-8")
    launch = process._Launch.of(NodeRun.file(node), sys.executable)
    process._SPARES.prepare(launch)
    pid = os.fork()
    if pid == 0:  # the child: none of them is its own, and ending at exit touches none
        os._exit(0 if launch not in process._SPARES.waiting else 1)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    spare = process._SPARES.take(launch)  # still the parent's, and alive
    assert spare is not None
    process._discard(spare)


READERS = """
import sys
if sys.argv[1] == "no-yaml":
    sys.modules["yaml"] = None  # as under an interpreter without PyYAML
sys.path[:0] = sys.argv[2:]
import rospy
from launch.utilities import yaml_value as launch_value
from rclpy.parameter import yaml_value as rclpy_value
texts = ["1", "-2", "0.5", "true", " False ", "x", "[1, 2]"]
print(repr([[read(t) for t in texts] for read in (rospy._param_value, rclpy_value, launch_value)]))
"""


@pytest.mark.parametrize(
    ("yaml", "values"),
    [
        ("yaml", [1, -2, 0.5, True, False, "x", [1, 2]]),
        ("no-yaml", [1, -2, 0.5, True, False, "x", "[1, 2]"]),  # numbers and true/false alone; the rest as text
    ],
)
def test_rospy_rclpy_and_launch_read_a_command_line_s_values_alike(yaml: str, values: list[object]) -> None:
    from mailsim.ros.sim import CLIENTS, PATH

    paths = [str(PATH), str(CLIENTS["rospy"]), str(CLIENTS["rclpy"])]
    done = subprocess.run([sys.executable, "-c", READERS, yaml, *paths], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == repr([values] * 3)
