"""``mailsim ros``: course-style rospy nodes run unmodified, scored, deterministic; their mistakes reported."""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import ROOT, CliResult

EXAMPLES = ROOT / "examples" / "ros"

# One worker runs them all, so that the tests looking at the same quick run share it (see _QUICK_RUNS).
pytestmark = pytest.mark.xdist_group("ros")

NODES = {
    "2020": [EXAMPLES / "node_2020.py"],
    "2021": [EXAMPLES / "node_2021.py"],
    "2022": [EXAMPLES / "node_2022.py"],
    "pair": [EXAMPLES / "pair_localizer.py", EXAMPLES / "pair_driver.py"],
}
"""The examples of each era; office 7 is the fourth office after the start, so one target is quick."""

QUICK = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "140", "--json"]


def _log_texts(data: dict[str, object]) -> list[str]:
    return [e["text"] for e in data["events"] if e["kind"] == "log"]  # type: ignore[attr-defined, index]


_QUICK_RUNS: dict[str, CliResult] = {}
"""Each era's quick run, made once: the delivery test and the same-JSON test look at the same run."""


def _quick_run(era: str, cli: Callable[..., CliResult]) -> CliResult:
    if era not in _QUICK_RUNS:
        _QUICK_RUNS[era] = cli("ros", *NODES[era], *QUICK)
    return _QUICK_RUNS[era]


@pytest.mark.parametrize("era", NODES)
def test_each_era_s_node_delivers_at_the_right_office(era: str, cli: Callable[..., CliResult]) -> None:
    result = _quick_run(era, cli)
    assert result.code == 0, result.err
    data = json.loads(result.out)  # stdout holds exactly the one JSON object
    assert data["outcome"] == "success"
    assert [(d["target"], d["office"], d["turn"]) for d in data["deliveries"]] == [(7, 7, "left")]
    # the episode ends ros.settle_time after the last delivery; the node finished at that delivery
    assert data["end_reason"] == "done"
    assert data["finish_time_s"] == data["deliveries"][-1]["t"]
    assert data["sim_time_s"] == pytest.approx(data["finish_time_s"] + 2.0, abs=0.03)
    assert data["controller"].startswith("ros:")
    assert data["config"]["ros"]["camera_rate"] is None  # the course's rate for the client library: 8 Hz for rospy
    logs = _log_texts(data)
    assert any(line.startswith("[INFO] [") for line in logs)  # rospy's own format, with simulated time
    if era == "2020":  # Ctrl-C typed at its terminal ended the termios loop; the finally block ran
        assert any(line.endswith("]: Finished!") for line in logs)
        assert any("Final belief" in line for line in logs)


def test_the_same_node_and_seed_give_the_same_json(cli: Callable[..., CliResult]) -> None:
    runs = []
    for result in (_quick_run("2020", cli), cli("ros", *NODES["2020"], *QUICK)):
        data = json.loads(result.out)
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
    assert runs[0] == runs[1]


@pytest.mark.parametrize(("clock", "first"), [("robot", 1600000006.64), ("gazebo", 40.24)])
def test_ros_time_is_the_robot_s_clock_or_gazebo_s_and_the_report_s_cool_down_measures_the_first_office(
    clock: str, first: float, cli: Callable[..., CliResult]
) -> None:
    # node_2020 starts with the report's `coolDown = 0` and measures only when `get_time() - coolDown >= 13`:
    # with ROS time counted from 0 it drove past its first office unmeasured
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "70", "--json"]
    data = json.loads(cli("ros", NODES["2020"][0], *args, "--set", f"ros.clock={clock}").out)
    logs = _log_texts(data)
    stamps = [re.match(r"\[INFO\] \[([\d.]+), ([\d.]+)\]", line).groups() for line in logs[:1]]  # type: ignore[union-attr]
    assert [(float(wall), float(ros)) for wall, ros in stamps] == [(1600000006.64, first)]
    beliefs = [line.rsplit("p = ", 1)[1] for line in logs if "Most likely office" in line]
    assert beliefs == ["0.297", "0.473", "0.497", "0.948"]  # the report's Appendix B, from its first office on
    assert data["config"]["ros"]["clock"] == clock


THREADS_NODE = """\
import queue
import threading
import time
import rospy
from std_msgs.msg import String

rospy.init_node("threads")
got = queue.Queue()
rospy.Subscriber("line_idx", String, lambda msg: got.put(rospy.get_time() - START))
START = rospy.get_time()
lock = threading.Lock()
done = threading.Event()
seen = []

def worker():
    while not done.is_set():
        try:
            t = got.get(timeout=0.5)  # waits in simulated time, giving up the turn
        except queue.Empty:
            continue
        with lock:
            seen.append(round(t, 2))

threading.Thread(target=worker, name="worker", daemon=True).start()
timer = threading.Timer(0.3, lambda: rospy.loginfo("timer at %.2f", rospy.get_time() - START))
timer.start()
time.sleep(0.9)
done.set()
helper = threading.Thread(target=lambda: time.sleep(0.2), name="helper")
helper.start()
helper.join()
rospy.loginfo("seen %s; helper alive %s at %.2f", seen, helper.is_alive(), rospy.get_time() - START)
"""


def test_threads_the_node_starts_take_turns_in_simulated_time(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "threads.py", THREADS_NODE)
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2", "--json"]
    runs = [cli("ros", node, *args) for _ in range(2)]
    logs = [_log_texts(json.loads(run.out)) for run in runs]
    assert logs[0] == logs[1]  # the same to the bit: the threads take turns in a fixed order
    texts = [line.split("]: ", 1)[1] for line in logs[0] if line.startswith("[INFO]")]
    # frames at 8 Hz fall on 0, 0.14, 0.26, 0.38, ...: the worker takes each as it comes, in simulated time, and
    # the one at 1.0 too, which it was waiting for when its loop was told to stop at 0.9
    seen = "[0.0, 0.14, 0.26, 0.38, 0.5, 0.64, 0.76, 0.88, 1.0]"
    assert texts == ["timer at 0.30", f"seen {seen}; helper alive False at 1.10"]


QUEUE_NODE = """\
import sys
import time
import rospy
from std_msgs.msg import String

size = None if sys.argv[1] == "none" else int(sys.argv[1])
got = []

def on_line(msg):
    got.append(rospy.get_time() - START)
    if len(got) == 1:
        rospy.sleep(1.0)  # blocks this subscriber's thread; its messages wait

rospy.init_node("queue")
START = rospy.get_time()  # the robot's wall clock: about 1.6e9 s
rospy.Subscriber("line_idx", String, on_line, queue_size=size)
t0 = rospy.get_time()
while rospy.get_time() - t0 < 1.5:  # busy-polling ROS time must let the clock move
    pass
rospy.loginfo("got %s; time.time %.3f", [round(t, 3) for t in got], time.time() - 1600000000.0)
rospy.spin()
"""


@pytest.mark.parametrize(
    ("size", "times"),
    [
        # 8 Hz frames fall on 0.02 s steps: 0, 0.14, 0.26, 0.38, ... ; a sleeping callback's queue keeps
        ("none", [0.0, *[1.0] * 8, 1.14, 1.26, 1.38, 1.5]),  # everything, handled at once when it wakes
        ("2", [0.0, 1.0, 1.0, 1.14, 1.26, 1.38, 1.5]),  # the newest two
    ],
)
def test_queue_size_decides_what_waits_for_a_sleeping_callback(
    size: str, times: list[float], cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = tmp_path / "queue.py"
    node.write_text(QUEUE_NODE, encoding="utf-8")
    result = cli(
        "ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2", "--json", "--", size
    )
    assert result.code == 1  # nothing delivered
    [line] = [t for t in _log_texts(json.loads(result.out)) if "got" in t]
    assert line == f"[INFO] [1600000001.500000, 1600000001.500000]: got {times}; time.time 1.500"


def _node(tmp_path: Path, name: str, source: str) -> Path:
    path = tmp_path / name
    path.write_text(source, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("name", "source", "message"),
    [
        ("missing.py", None, "missing.py: no such node file"),
        ("typo.py", "import rospy\ndef main(:\n", "typo.py:2: syntax error: invalid syntax"),
        ("notes.txt", "hello", "notes.txt: expected a Python node file (NODE.py)"),
        (
            "camera.py",
            "import rospy\nfrom sensor_msgs.msg import Image\n",
            "camera.py:2: import sensor_msgs is not simulated by mailsim (no camera images are simulated;",
        ),
        (  # a module of a simulated package that mailsim does not have
            "srv.py",
            "import rospy\nfrom std_msgs.srv import Trigger\n",
            "srv.py:2: import std_msgs.srv is not simulated by mailsim (services are not simulated;",
        ),
        (
            "numpy_msg.py",
            "import rospy\nfrom rospy.numpy_msg import numpy_msg\n",
            "numpy_msg.py:2: import rospy.numpy_msg is not simulated by mailsim (no camera images are simulated;",
        ),
        (
            "service.py",
            "import rospy\nrospy.init_node('s')\nrospy.ServiceProxy('add', None)\n",
            "service.py:3: rospy.ServiceProxy is not simulated by mailsim (services are not simulated; use topics)",
        ),
        (
            "wrongtype.py",
            "import rospy\nfrom std_msgs.msg import Int32\nrospy.init_node('w')\n"
            "rospy.Subscriber('camera_rgb', Int32, print)\nrospy.spin()\n",
            "wrongtype.py:4: subscribes to camera_rgb as std_msgs/Int32; mailsim publishes camera_rgb as String,",
        ),
        (  # a Twist is what the node publishes, not a form the camera comes in
            "twist.py",
            "import rospy\nfrom geometry_msgs.msg import Twist\nrospy.init_node('w')\n\n"
            "rospy.Subscriber('camera_rgb', Twist, print)\nrospy.spin()\n",
            "twist.py:5: subscribes to camera_rgb as geometry_msgs/Twist; mailsim publishes camera_rgb as String,",
        ),
    ],
)
def test_a_node_mailsim_cannot_run_is_one_line_and_exit_2(
    name: str, source: str | None, message: str, cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    path = tmp_path / name if source is None else _node(tmp_path, name, source)
    # no --seed: the drawn seed's line is for runs that ran, not for refused input
    result = cli("ros", path, "--map", "galbraith", "--deliver", "7", "--max-time", "2", "--json")
    assert result.code == 2
    assert result.out == ""
    [line] = result.err.splitlines()
    assert line.startswith("mailsim: error: ")
    assert message in line
    assert str(tmp_path) in line


def test_a_missing_interpreter_is_refused_before_any_episode(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    missing = tmp_path / "no-venv" / "bin" / "python"
    ros = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--python", missing)
    out = tmp_path / "sweep.csv"
    args = ["--deliver", "7", "--episodes", "2", "--seed", "3", "--workers", "1", "--out", out]
    sweep = cli("sweep", "--map", "galbraith", *args, "--controller", f"ros:{node}", "--set", f"ros.python={missing}")
    assert (ros.code, sweep.code) == (2, 2)
    expected = "expected 'current' or the path of an executable Python interpreter"
    assert ros.err == f"mailsim: error: --python: ros.python: no such interpreter: '{missing}'; {expected}\n"
    assert sweep.err.startswith(f"mailsim: error: --set: ros.python: no such interpreter: '{missing}';")
    assert sweep.err.count("\n") == 1
    assert list(tmp_path.iterdir()) == [node]


def test_an_interpreter_path_is_taken_as_it_is_written(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    folder = tmp_path / "my #env's yes"  # a YAML comment, a quote and a boolean word in one path
    folder.mkdir()
    (folder / "python").symlink_to(sys.executable)
    node = _node(tmp_path, "idle.py", "import sys\nimport rospy\nrospy.init_node('idle')\n"
                 "rospy.loginfo(sys.executable)\nrospy.spin()\n")  # fmt: skip
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "0.1", "--json"]
    result = cli("ros", node, *args, "--python", folder / "python")
    data = json.loads(result.out)
    assert data["config"]["ros"]["python"] == str(folder / "python")
    assert _log_texts(data)[0].endswith(f"]: {folder / 'python'}")


def test_a_node_that_raises_shows_its_traceback_and_exits_3(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(
        tmp_path, "boom.py", "import rospy\nrospy.init_node('b')\n\ndef f():\n    raise ValueError('no mail')\n\nf()\n"
    )
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2")
    assert result.code == 3
    lines = result.err.splitlines()
    assert lines[0] == "Traceback (most recent call last):"  # as Python prints it, from the node's own frames
    assert lines[1] == f'  File "{node}", line 7, in <module>'
    assert "ValueError: no mail" in lines
    assert "_mailsim_ros" not in result.err


def test_a_busy_loop_is_stopped_by_the_wall_guard_naming_where(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "busy.py", "import rospy\nrospy.init_node('busy')\nx = 0\nwhile True:\n    x += 1\n")
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--set", "ros.wall_guard=1")
    assert result.code == 3
    # where the loop was caught: its test (line 4) or its body (line 5)
    assert re.search(
        f"thread 'MainThread' ran 1 s without waiting, at {re.escape(str(node))}:[45] in <module>", result.err
    )


CALLBACK_NODE = """\
import rospy
from std_msgs.msg import String
seen = []
def on_line(msg):
    seen.append(msg.data)
    if len(seen) == 1:
        raise RuntimeError("first frame")
    if len(seen) == 3:
        rospy.loginfo("still going")
rospy.init_node("cb")
rospy.Subscriber("line_idx", String, on_line)
rospy.Subscriber("camera_rbg", String, on_line)
rospy.spin()
"""


def test_a_callback_that_raises_is_logged_and_a_silent_topic_named(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "cb.py", CALLBACK_NODE)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", "--json")
    logs = [e for e in json.loads(result.out)["events"] if e["kind"] == "log"]
    assert logs[0]["level"] == "ERROR"
    # named without its memory address, so that the log is the same run to run
    assert logs[0]["text"].startswith(
        "[ERROR] [1600000000.000000, 1600000000.000000]: bad callback: <function on_line>\n"
    )
    assert "RuntimeError: first frame" in logs[0]["text"]
    assert logs[1]["text"] == "[INFO] [1600000000.260000, 1600000000.260000]: still going"
    assert logs[-2]["node"] == logs[-1]["node"] == "mailsim"
    assert "cb subscribes to camera_rbg, which nothing published" in logs[-2]["text"]
    assert "(remap it: camera_rbg:=camera_rgb, after -- on the command line)" in logs[-2]["text"]
    assert logs[-1]["text"].startswith("no node published on cmd_vel, so the robot never moved")


RANDOM_NODE = """\
import random
import numpy as np
import rospy
rospy.init_node("dice")
rospy.loginfo("%r %r %r %s", random.random(), np.random.rand(), np.random.default_rng().random() < 2,
              list({"north", "east", "south", "west"}))
rospy.spin()
"""


def test_a_node_s_random_numbers_follow_the_episode_s_seed(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "dice.py", RANDOM_NODE)

    def drawn(seed: str) -> str:
        result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", seed, "--max-time", "0.1", "--json")
        [line] = [t for t in _log_texts(json.loads(result.out)) if "True" in t]
        return line

    first = drawn("1")
    assert drawn("1") == first  # random, numpy's global state and the order of a set of strings
    assert drawn("2") != first


def test_a_process_started_ahead_runs_the_node_as_one_started_for_its_episode(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    from mailsim.ros import process

    node = _node(tmp_path, "dice.py", RANDOM_NODE)  # it imports numpy, which a process started ahead imports early
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "3", "--max-time", "0.5", "--json"]
    runs, ahead = [], []
    for _ in range(3):
        data = json.loads(cli("ros", node, *args).out)
        del data["wall_time_s"]
        runs.append(json.dumps(data, sort_keys=True))
        ahead.append([started[0] for launch, started in process._SPARES.waiting.items() if launch.run.program == node])
    assert ahead[0] == []  # a node run once: nothing started ahead
    [second], [third] = ahead[1], ahead[2]  # from the second run on, one waits for the next
    assert third is not second  # the third run took the process started during the second
    assert runs[0] == runs[1] == runs[2]


TAKEN = """\
import dataclasses
import sys
from mailsim.cli import main
from mailsim.ros import bridge, process

if sys.argv[1] == "cold":  # no process started before the episode asks for one
    bridge.scheme = dataclasses.replace(bridge.scheme, early=None)
take = process._Spares.take
taken = []
process._Spares.take = lambda self, launch: taken.append(take(self, launch)) or taken[-1]
code = main(sys.argv[2:])
print("taken", [started is not None for started in taken], "left", len(process._SPARES.waiting), file=sys.stderr)
sys.exit(code)
"""
"""``mailsim ARGS...`` in a fresh process (``early`` or ``cold``), saying whether each node process its episode
asked for had been started already, and how many were left unused."""


@pytest.mark.parametrize("python", [[], ["--python", sys.executable]])
def test_the_command_starts_its_node_processes_before_it_loads_the_simulator(tmp_path: Path, python: list[str]) -> None:
    import subprocess

    node = _node(tmp_path, "dice.py", RANDOM_NODE)  # it imports numpy: its process's start is mostly that
    args = ["ros", str(node), *python, "--map", "galbraith", "--deliver", "7", "--seed", "3", "--max-time", "0.5"]
    runs = {}
    for start in ("early", "cold"):
        proc = subprocess.run([sys.executable, "-c", TAKEN, start, *args, "--json"], capture_output=True, text=True)
        assert proc.returncode == 1, proc.stderr  # the time ran out with the mail left
        runs[start] = json.loads(proc.stdout)
        del runs[start]["wall_time_s"]
        assert f"taken [{start == 'early'}] left 0" in proc.stderr
    assert runs["early"] == runs["cold"]  # the same episode, to the bit: only its start was sooner
    assert _log_texts(runs["early"])  # the node ran and logged


def test_a_process_started_early_that_its_episode_does_not_take_is_ended_with_the_command(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    from mailsim.ros import process

    node = _node(tmp_path, "dice.py", RANDOM_NODE)
    other = tmp_path / "python"  # the same interpreter under another name: another launch than mailsim's own
    other.symlink_to(sys.executable)
    noise = tmp_path / "noise.yaml"
    noise.write_text(f"ros:\n  python: {other}\n", encoding="utf-8")  # known only once the config is
    args = ["--map", "galbraith", "--seed", "3", "--max-time", "0.5", "-q"]
    for extra, code in ((["--deliver", "7", "--noise", noise], 1), (["--deliver", "77"], 2)):  # an error after it
        assert cli("ros", node, *args, *extra).code == code
        assert [launch for launch in process._SPARES.waiting if launch.run.program == node] == []


def test_an_interpreter_the_system_cannot_run_is_refused_in_one_line(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    fake = tmp_path / "fakepy"
    fake.write_text("not a program\n", encoding="utf-8")
    fake.chmod(0o755)  # executable, but neither a binary nor a script with #!
    node = _node(tmp_path, "dice.py", RANDOM_NODE)
    result = cli("ros", node, "--python", fake, "--map", "galbraith", "--deliver", "7", "--max-time", "0.5")
    assert result.code == 2
    assert (
        result.err
        == f"mailsim: error: ros.python {fake}: cannot run it: Exec format error; expected a Python interpreter\n"
    )


def test_an_interpreter_that_fails_to_start_the_node_says_so_once(tmp_path: Path) -> None:
    import subprocess

    node = _node(tmp_path, "dice.py", RANDOM_NODE)
    args = ["ros", node, "--python", "/bin/sh", "--map", "galbraith", "--deliver", "7", "--max-time", "0.5"]
    proc = subprocess.run([sys.executable, "-m", "mailsim", *args], capture_output=True, text=True)
    assert proc.returncode == 2  # bad input: an interpreter that does not run the node
    assert proc.stderr.splitlines()[-1] == (
        "mailsim: error: ros.python /bin/sh: the node's process ended before it began (exit status 2); "
        "expected a Python 3.8 or newer interpreter, which imports mailsim's simulated rospy"
    )
    assert proc.stderr.count("_mailsim_ros") == 1, proc.stderr  # sh's own complaint: one process, started early


GEOMETRY_NODE = """\
import rospy
import service  # the node's own module beside it, not a ROS one
from rospy.exceptions import ROSInterruptException
from rospy.timer import Rate
from rospy.core import is_shutdown_requested
from geometry_msgs.msg import Point32, Polygon, PoseWithCovarianceStamped, TransformStamped
rospy.init_node("shapes")
got = []
rospy.Subscriber("outline", Polygon, got.append)
rospy.Publisher("outline", Polygon, queue_size=1).publish(Polygon([Point32(1, 2, 3), Point32()]))
rospy.Publisher("pose", PoseWithCovarianceStamped, queue_size=1).publish(PoseWithCovarianceStamped())
Rate(10).sleep()
pose = PoseWithCovarianceStamped()
rospy.loginfo("%s %s %s %s %s %s", got[0].points[0], len(pose.pose.covariance), TransformStamped().child_frame_id == "",
              ROSInterruptException is rospy.ROSInterruptException,  # as import rospy makes rospy.core:
              (rospy.core.is_initialized(), rospy.rostime.get_time(), rospy.resolve_name("~x")),
              (rospy.remap_name("outline"), rospy.remap_name("/outline"), is_shutdown_requested()))
"""


def test_rospy_s_own_modules_and_the_rest_of_geometry_msgs(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "shapes.py", GEOMETRY_NODE)
    _node(tmp_path, "service.py", "NAME = 'service'\n")
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "0.5", "--json"]
    result = cli("ros", node, *args, "--", "outline:=shape")  # both ends of the topic remapped alike
    [line] = [t for t in _log_texts(json.loads(result.out)) if "True" in t]
    # the polygon crossed a topic as genpy would carry it; a covariance is 36 zeros by default
    assert line.endswith(
        "]: x: 1\ny: 2\nz: 3 36 True True (True, 1600000000.1, '/shapes/x') ('/shape', '/outline', False)"
    )


DRIVER_TYPO = """\
import rospy
from geometry_msgs.msg import Twist
rospy.init_node("driver")
rospy.Publisher("cmd_vl", Twist, queue_size=1).publish(Twist())
rospy.Publisher("relay", Twist, queue_size=1).publish(Twist())
rospy.spin()
"""


def test_velocities_on_a_topic_nobody_reads_are_named_at_the_end(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    driver = _node(tmp_path, "driver.py", DRIVER_TYPO)
    relay = _node(tmp_path, "relay.py", "import rospy\nfrom geometry_msgs.msg import Twist\nrospy.init_node('r')\n"
                  "rospy.Subscriber('relay', Twist, print)\nrospy.spin()\n")  # fmt: skip
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "0.5", "--json"]
    result = cli("ros", driver, relay, *args)
    warnings = [e["text"] for e in json.loads(result.out)["events"] if e["kind"] == "log" and e["level"] == "WARN"]
    # relay has a reader; cmd_vl has none, and nothing drives the robot
    assert warnings == [
        "driver publishes cmd_vl as geometry_msgs/Twist, which nothing subscribes to; mailsim drives the robot "
        "from cmd_vel (remap the name with cmd_vl:=cmd_vel)"
    ]


def test_a_busy_node_s_log_up_to_the_stop_is_printed(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    source = "import rospy\nrospy.init_node('busy')\nrospy.loginfo('waiting')\nprint('hello')\nwhile True:\n    pass\n"
    node = _node(tmp_path, "busy.py", source)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--set", "ros.wall_guard=1")
    assert result.code == 3
    lines = result.err.splitlines()
    assert lines[:2] == ["[INFO] [1600000000.000000, 1600000000.000000]: waiting", "hello"]
    assert lines[-2].startswith("mailsim: stopped node busy: thread 'MainThread' ran 1 s without waiting")


def test_a_node_that_crashes_later_leaves_its_log_up_to_the_crash(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    source = (
        "import rospy\nrospy.init_node('late')\nrospy.sleep(2)\nrospy.loginfo('about to fail')\n"
        "raise ValueError('late')\n"
    )
    result = cli("ros", _node(tmp_path, "late.py", source), "--map", "galbraith", "--deliver", "7", "--seed", "1")
    assert result.code == 3
    lines = result.err.splitlines()
    assert lines[0] == "mailsim: galbraith deliver 7 from 0.5, seed 1"
    assert lines[1] == "[INFO] [1600000002.000000, 1600000002.000000]: about to fail"
    assert lines[2] == "Traceback (most recent call last):"


@pytest.mark.parametrize(
    ("publish", "problem"),
    [
        ("t = Twist()\nt.linear = 0.1\npub.publish(t)", "field linear must be a geometry_msgs/Vector3, got float 0.1"),
        ("pub.publish(0.1, 0.0)", "field linear must be a geometry_msgs/Vector3, got float 0.1"),
        ("t = Twist()\nt.linear.x = '0.1'\npub.publish(t)", "field linear.x must be a float, got str '0.1'"),
    ],
)
def test_a_twist_genpy_could_not_serialise_raises_in_the_node_s_publish(
    publish: str, problem: str, cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    source = (
        "import rospy\nfrom geometry_msgs.msg import Twist\nrospy.init_node('drive')\n"
        f"pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)\n{publish}\n"
    )
    node = _node(tmp_path, "drive.py", source)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2")
    assert result.code == 3
    assert f"rospy.ROSSerializationException: geometry_msgs/Twist on /cmd_vel: {problem}" in result.err
    assert f'File "{node}", line' in result.err
    assert "mailsim/ros/" not in result.err.replace("mailsim/ros/sim/ros1/rospy", "")  # the node's error, not mailsim's


def test_a_node_in_a_folder_with_a_space_runs_and_its_name_replays(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    folder = tmp_path / "ROS project"
    folder.mkdir()
    node = _node(folder, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    first = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", "--json")
    assert first.code == 1, first.err
    name = json.loads(first.out)["controller"]
    assert name == f"ros:'{node}'"
    again = cli("run", "--controller", name, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1")
    assert again.code == 1, again.err


def test_a_resumed_sweep_refuses_a_node_file_that_changed(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    out = tmp_path / "sweep.csv"
    args = ["sweep", "--map", "galbraith", "--deliver", "7", "--seed", "3", "--max-time", "1", "--workers", "1"]
    args += ["--controller", f"ros:{node}", "--out", out, "-q"]
    assert cli(*args, "--episodes", "1").code == 0
    node.write_text(node.read_text(encoding="utf-8") + "# edited\n", encoding="utf-8")
    result = cli(*args, "--episodes", "2", "--resume")
    assert result.code == 2
    assert "was started by a different sweep: controller.sha256 was " in result.err


@pytest.mark.parametrize(
    ("source", "error"),
    [
        ("rospy.logingo('x')", "AttributeError: module 'rospy' has no attribute 'logingo'. Did you mean: 'loginfo'?"),
        (
            "from std_msgs.msg import Strng",
            "ImportError: cannot import name 'Strng' from 'std_msgs.msg'. Did you mean: 'String'?",
        ),
    ],
)
def test_a_typo_of_a_simulated_name_is_python_s_own_error(
    source: str, error: str, cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "typo.py", f"import rospy\nrospy.init_node('typo')\n{source}\n")
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1")
    assert result.code == 3
    assert error in result.err.splitlines()


def test_bad_input_found_late_in_an_episode_is_its_one_line(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    source = "import rospy\nrospy.init_node('late')\nrospy.sleep(2)\nrospy.loginfo('now')\nrospy.get_master()\n"
    node = _node(tmp_path, "late.py", source)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1")
    assert result.code == 2
    assert result.err == f"mailsim: error: {node}:5: rospy.get_master is not simulated by mailsim " + (
        "(mailsim simulates rospy, std_msgs.msg, geometry_msgs.msg and roslib)\n"
    )


def test_python_given_by_its_flag_and_by_set_is_refused(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    args = ["--map", "galbraith", "--deliver", "7", "--python", sys.executable, "--set", f"ros.python={sys.executable}"]
    result = cli("ros", node, *args)
    assert result.code == 2
    assert result.err == "mailsim: error: --python: ros.python is also set by --set ros.python; give it in one place\n"


def test_private_parameters_are_read_as_yaml_as_rospy_reads_them(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    source = "import rospy\nrospy.init_node('p')\nfor k in 'abcd':\n    print(k, repr(rospy.get_param('~' + k)))\n"
    node = _node(tmp_path, "params.py", source)
    args = ["--", "_a:=[1, 2]", "_b:=0.5", "_c:=hello", "_d:=true"]
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", *args)
    assert result.err.splitlines()[1:5] == ["a [1, 2]", "b 0.5", "c 'hello'", "d True"]


def test_a_node_that_exits_with_a_status_is_said_to(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(
        tmp_path, "quits.py", "import rospy, sys\nrospy.init_node('quits')\nrospy.sleep(1)\nsys.exit('bad config')\n"
    )
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1")
    assert result.code == 1
    lines = result.err.splitlines()
    assert lines[1:3] == ["bad config", "[    1.00 s] mailsim: quits exited with status 1"]


def test_a_sweep_refuses_a_node_mailsim_cannot_run_leaving_no_table(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "camera.py", "import rospy\nfrom sensor_msgs.msg import Image\n")
    out = tmp_path / "sweep.csv"
    for workers in ("1", "2"):  # in this process, and from a pool's worker
        args = ["--deliver", "7", "--episodes", "2", "--max-time", "1", "--workers", workers, "--out", out]
        result = cli("sweep", "--map", "galbraith", *args, "--controller", f"ros:{node}")  # no -q, no --seed
        assert result.code == 2
        assert result.out == ""
        assert len(result.err.splitlines()) == 1, result.err  # no bar, no seed, no crashed episodes
        [line] = result.err.splitlines()
        assert line.startswith(f"mailsim: error: {node}:2: import sensor_msgs is not simulated by mailsim")
        assert list(tmp_path.iterdir()) == [node]


def test_a_sweep_runs_a_node_as_its_controller(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    out = tmp_path / "sweep.jsonl"
    args = ["--deliver", "7", "--episodes", "2", "--seed", "3", "--max-time", "1", "--workers", "1"]
    result = cli("sweep", "--map", "galbraith", *args, "--controller", f"ros:{node}", "--out", out, "-q")
    assert result.code == 0, result.err
    rows = [json.loads(line) for line in out.read_text(encoding="utf-8").splitlines()]
    assert [row["outcome"] for row in rows] == ["timeout", "timeout"]


def test_ros_takes_run_s_replay_options(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    from PIL import Image

    node = _node(tmp_path, "stand.py", "import rospy\nrospy.init_node('stand')\nrospy.spin()\n")
    out = tmp_path / "stand.gif"
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2", "-q"]
    result = cli("ros", node, *args, "--render", out, "--fps", "5", "--speedup", "4")
    assert result.code == 1, result.err  # the time ran out with the mail left
    assert f"mailsim: wrote {out} (4 frames at 5 fps, 4x)" in result.err
    with Image.open(out) as gif:
        assert gif.info["duration"] == 200  # 5 fps
    refused = cli("ros", node, *args, "--fps", "5")
    assert refused.code == 2
    assert refused.err == "mailsim: error: --fps 5: only used with --render OUT.gif or OUT.mp4 (a replay)\n"


TARGETS_NODE = """\
import rospy
rospy.init_node("targets")
targets = rospy.get_param("/targets")
targets.remove(targets[0])  # a copy, as rospy's comes from the parameter server each time
rospy.loginfo("%r %r %r", rospy.get_param("/targets"), rospy.get_param("targets"), rospy.get_param_names())
"""


@pytest.mark.parametrize("deliver", [["7", "9", "0"], ["random:2"]])
def test_the_targets_are_the_global_parameter_targets(
    deliver: list[str], cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "targets.py", TARGETS_NODE)
    args = ["--map", "galbraith", "--deliver", *deliver, "--seed", "1", "--max-time", "0.1", "--json"]
    data = json.loads(cli("ros", node, *args).out)
    targets = data["targets"]
    assert targets == [7, 9, 0] if deliver[0] == "7" else len(targets) == 2  # random:2: two drawn from the seed
    [line] = [t for t in _log_texts(data) if t.startswith("[INFO]")]
    assert line.endswith(f"]: {targets!r} {targets!r} ['/targets']")


def test_a_delivery_at_an_office_that_is_not_a_target_is_warned_of(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    source = (EXAMPLES / "node_2021.py").read_text(encoding="utf-8")
    hard_coded = source.replace('rospy.get_param("/targets")', "[7, 9, 0]")  # as students wrote it
    assert hard_coded != source
    node = _node(tmp_path, "hard_coded.py", hard_coded)
    args = ["--map", "galbraith", "--deliver", "9", "--seed", "1", "--max-time", "135", "--json"]
    result = cli("ros", node, *args)
    assert result.code == 1
    data = json.loads(result.out)
    assert [(d["target"], d["office"], d["correct"]) for d in data["deliveries"]] == [(9, 7, False)]
    warnings = [e["text"] for e in data["events"] if e["kind"] == "log" and e["level"] == "WARN"]
    assert warnings == [
        "mail_robot_2021 delivered at office 7, which is not a target (9); mailsim gives the nodes the targets as "
        "the global parameter /targets (rospy.get_param('/targets'))"
    ]


PING = """\
import rospy
from std_msgs.msg import Int32
rospy.init_node("{name}")
pub = rospy.Publisher("{out}", Int32, queue_size=10)
rospy.Subscriber("{into}", Int32, lambda msg: pub.publish(msg.data + 1))
rospy.sleep(0.5)
if "{name}" == "ping":
    pub.publish(0)
rospy.spin()
"""


def test_nodes_answering_each_other_at_one_instant_are_stopped_in_one_line(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    ping = _node(tmp_path, "ping.py", PING.format(name="ping", out="ping", into="pong"))
    pong = _node(tmp_path, "pong.py", PING.format(name="pong", out="pong", into="ping"))
    result = cli("ros", ping, pong, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "5")
    assert result.code == 3
    assert result.err.splitlines()[-2:-1] == [
        "mailsim: stopped nodes ping and pong: they published to each other 1000 times at 0.50 s without waiting "
        "on ROS time, so simulated time could not move: ping (ping -> pong), pong (pong -> ping)"
    ]
    assert "no node published on cmd_vel" not in result.err  # the stop says why


ECHO = """\
import rospy
from std_msgs.msg import Int32
rospy.init_node("echo")
ping = rospy.Publisher("ping", Int32, queue_size=10)
pong = rospy.Publisher("pong", Int32, queue_size=10)
rospy.Subscriber("ping", Int32, lambda msg: pong.publish(msg.data + 1))
rospy.Subscriber("pong", Int32, lambda msg: ping.publish(msg.data + 1))
rospy.sleep(0.5)
ping.publish(0)
rospy.spin()
"""


def test_callbacks_answering_each_other_in_one_node_are_stopped(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    node = _node(tmp_path, "echo.py", ECHO)
    args = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "5", "--set", "ros.wall_guard=1"]
    result = cli("ros", node, *args)
    assert result.code == 3
    assert re.search(
        r"mailsim: stopped node echo: its threads \(callback /ping, callback /pong\) ran 1 s at 0\.50 s handing each "
        r"other the turn without waiting on ROS time \(a callback answering another's messages with its own\?\)\n",
        result.err,
    ), result.err


@pytest.mark.parametrize(
    ("twist", "field"),
    [("Twist(Vector3(0.1, 0, 0), Vector3(0, 0, w))", "angular.z = nan"),
     ("TwistStamped(twist=Twist(Vector3(float('inf'), 0, 0), Vector3()))", "twist.linear.x = inf")],
)  # fmt: skip
def test_a_velocity_that_is_not_a_number_names_the_publish_call(
    twist: str, field: str, cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    source = (
        "import rospy\nfrom geometry_msgs.msg import Twist, TwistStamped, Vector3\nrospy.init_node('drive')\n"
        f"pub = rospy.Publisher('cmd_vel', {twist.split('(')[0]}, queue_size=1)\nw = float('nan')\nrospy.sleep(1)\n"
        f"pub.publish({twist})\nrospy.spin()\n"
    )
    node = _node(tmp_path, "drive.py", source)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "3")
    assert result.code == 3
    assert result.err.splitlines()[-1] == (
        f"mailsim: error: {node}:7: drive published cmd_vel with {field}; mailsim drives the robot with finite "
        "numbers, linear.x in m/s and angular.z in rad/s (exit status 3)"
    )


@pytest.mark.parametrize(("read", "what"), [("input('Which office? ')", "input()"), ("sys.stdin.readline()", None)])
def test_a_node_waiting_for_keyboard_input_is_told_nobody_will_type(
    read: str, what: str | None, cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    source = (
        f"import sys\nimport rospy\nrospy.init_node('ask')\nrospy.sleep(1)\nanswer = {read}\nprint('got', answer)\n"
    )
    node = _node(tmp_path, "ask.py", source)
    result = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "3", "--json")
    assert result.code == 1  # it waited, in simulated time, while the episode ran out; it was never stopped
    warnings = [e["text"] for e in json.loads(result.out)["events"] if e["kind"] == "log" and e["level"] == "WARN"]
    assert warnings[0] == (
        f"ask: thread 'MainThread' waits for keyboard input at {node}:5 ({what or read}), which nobody will type: "
        "a node's stdin under mailsim is a terminal nobody types at, but for the Ctrl-C that ends the episode (read "
        "keys with select and a timeout, as the course's nodes do)"
    )
    assert "ask had not exited 5 s after Ctrl-C and SIGINT; ended it" in warnings  # as on a terminal, Ctrl-C is no line
    assert "ran 10 s without waiting" not in result.err


TWIN = """\
import rospy
rospy.sleep({delay})
rospy.init_node("driver")
rate = rospy.Rate(1)
while not rospy.is_shutdown():
    rospy.loginfo("{who} still here")
    rate.sleep()
"""


def test_a_second_node_of_the_same_name_shuts_the_first_down_as_ros_s_master_does(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    first = _node(tmp_path, "first.py", TWIN.format(delay=0, who="first"))
    second = _node(tmp_path, "second.py", TWIN.format(delay=1.5, who="second"))
    result = cli(
        "ros", first, second, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "4", "--json"
    )
    logs = [
        (e["t"], e["text"]) for e in json.loads(result.out)["events"] if e["kind"] == "log" and e["node"] == "driver"
    ]
    said = [(t, text.rsplit("]: ", 1)[-1]) for t, text in logs]
    assert said == [
        (0.0, "first still here"),
        (1.0, "first still here"),
        (1.5, "shutdown request: [/driver] Reason: new node registered with same name"),  # rospy prints it
        (1.5, "second still here"),
        (2.5, "second still here"),
        (3.5, "second still here"),
    ]
