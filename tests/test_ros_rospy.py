"""The simulated rospy refuses what rospy refuses (ros_comm's rospy and genpy, read), in their words; and what
mailsim says of a node's failures beyond its traceback: a module its interpreter lacks, numpy's removed
behaviours, a callback that raises again and again."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import CliResult

pytestmark = pytest.mark.xdist_group("ros")

REFUSALS = """\
import sys
import rospy
from geometry_msgs.msg import PoseWithCovariance, Twist, Vector3
from std_msgs.msg import String, UInt8


def attempt(what, call):
    try:
        call()
    except Exception as exc:
        print(what, "->", type(exc).__name__ + ":", str(exc).replace("\\n", "|"))
    else:
        print(what, "-> ok")


seen = []
early = rospy.Subscriber("line_idx", String, seen.append, queue_size=1)  # before init_node, as rospy allows
pub = rospy.Publisher("chatter", String, queue_size=1)
attempt("publish before init_node", lambda: pub.publish("hello"))
attempt("get_time before init_node", rospy.get_time)
attempt("Time.now before init_node", rospy.Time.now)
attempt("Rate before init_node", lambda: rospy.Rate(10))
attempt("spin before init_node", rospy.spin)
attempt("a ~name topic before init_node", lambda: rospy.Publisher("~x", String, queue_size=1))
attempt("a name with a namespace", lambda: rospy.init_node("/refusals"))
attempt("an empty name", lambda: rospy.init_node(""))
rospy.sleep(1.0)  # rospy sleeps on the wall clock before init_node
print("messages before init_node:", len(seen))
rospy.init_node("refusals")
attempt("init_node again, the same", lambda: rospy.init_node("refusals"))
attempt("init_node again, otherwise", lambda: rospy.init_node("other"))
attempt("data_class not a class", lambda: rospy.Publisher("x", 5, queue_size=1))
attempt("data_class not a message", lambda: rospy.Subscriber("x", dict))
attempt("no data_class", lambda: rospy.Publisher("x", None, queue_size=1))
attempt("an empty topic name", lambda: rospy.Publisher("", String, queue_size=1))
attempt("fewer positional fields", lambda: Vector3(0.1, 0))
attempt("more positional fields", lambda: String("a", "b"))
attempt("fields both ways", lambda: Vector3(1, y=2))
attempt("a field it lacks", lambda: Vector3(w=1))
cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
attempt("another message type", lambda: cmd.publish(String("x")))
attempt("publish fields both ways", lambda: cmd.publish(Vector3(), angular=Vector3()))
attempt("publish the first field's message", lambda: cmd.publish(Vector3(0.0, 0.0, 0.0)))
attempt("queue_size 0", lambda: rospy.Subscriber("x", String, queue_size=0))
attempt("queue_size not an int", lambda: rospy.Subscriber("x", String, queue_size=1.0))
attempt("buff_size not positive", lambda: rospy.Subscriber("x", String, buff_size=0))
attempt("a negative Time", lambda: rospy.Time(-1))
attempt("a float Time with nsecs", lambda: rospy.Time(1.5, 3))
small = rospy.Publisher("small", UInt8, queue_size=1)
rospy.Subscriber("small", UInt8, print)
attempt("uint8 out of range", lambda: small.publish(300))
poses = rospy.Publisher("pose", PoseWithCovariance, queue_size=1)
rospy.Subscriber("pose", PoseWithCovariance, print)
attempt("35 of 36 covariances", lambda: poses.publish(PoseWithCovariance(covariance=[0.0] * 35)))
pub.unregister()
attempt("publish after unregister", lambda: pub.publish("hello"))
attempt("a publisher without queue_size", lambda: rospy.Publisher("loud", String))
fired = []
rospy.Timer(0.5, fired.append)  # rospy's Timer takes a Duration
rospy.Timer(rospy.Duration(0.5), lambda event: fired.append(1 / 0))
rospy.sleep(2.0)
print("timer fired", len(fired), "times; messages since init_node:", len(seen) > 0)
"""

EXPECTED = [
    "publish before init_node -> ROSException: ROS node has not been initialized yet. Please call init_node() first",
    "get_time before init_node -> ROSInitException: time is not initialized. Have you called init_node()?",
    "Time.now before init_node -> ROSInitException: time is not initialized. Have you called init_node()?",
    "Rate before init_node -> ROSInitException: time is not initialized. Have you called init_node()?",
    "spin before init_node -> ROSInitException: client code must call rospy.init_node() first",
    "a ~name topic before init_node -> ValueError: ~name topics cannot be created before init_node() has been called",
    "a name with a namespace -> ValueError: namespaces are not allowed in node names",
    "an empty name -> ValueError: name must not be empty",
    "messages before init_node: 0",  # rospy registers its topics with the master in init_node
    "init_node again, the same -> ok",
    "init_node again, otherwise -> ROSException: rospy.init_node() has already been called with different "
    "arguments: ('refusals', ['{node}'], False, None, False, False)",
    "data_class not a class -> ValueError: data_class [5] is not a class",
    "data_class not a message -> ValueError: data_class [type] is not a message data class",  # rospy's words
    "no data_class -> ValueError: topic parameter 'data_class' is not initialized",
    "an empty topic name -> ValueError: topic name is not a non-empty string",
    "fewer positional fields -> TypeError: Invalid number of arguments, args should be ['x', 'y', 'z'] args "
    "are(0.1, 0)",
    "more positional fields -> TypeError: Invalid number of arguments, args should be ['data'] args are('a', 'b')",
    "fields both ways -> TypeError: Message constructor may only use args OR keywords, not both",
    "a field it lacks -> AttributeError: w is not an attribute of Vector3",
    "another message type -> TypeError: expected [geometry_msgs/Vector3] but got [std_msgs/String]",
    "publish fields both ways -> TypeError: publish() can be called with arguments or keywords, but not both.",
    "publish the first field's message -> TypeError: Invalid number of arguments, args should be ['linear', "
    "'angular'] args are(x: 0.0|y: 0.0|z: 0.0,)",
    "queue_size 0 -> ROSException: queue size may not be set to zero",
    "queue_size not an int -> ROSException: queue size must be an integer",
    "buff_size not positive -> ROSException: buffer size must be a positive integer",
    "a negative Time -> TypeError: time values must be positive",
    "a float Time with nsecs -> ValueError: if secs is a float, nsecs cannot be set",
    "uint8 out of range -> ROSSerializationException: std_msgs/UInt8 on /small: field data must be an integer "
    "from 0 to 255 (uint8), got 300",
    "35 of 36 covariances -> ROSSerializationException: geometry_msgs/PoseWithCovariance on /pose: field "
    "covariance must hold 36 items (float64[36]), got 35",
    "publish after unregister -> ROSException: publish() to an unregistered() handle",
    "a publisher without queue_size -> ok",
    "timer fired 0 times; messages since init_node: True",  # the float period's timer never; the other's raised
]

_RUN: dict[str, CliResult] = {}


def _run_refusals(cli: Callable[..., CliResult], tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, CliResult]:
    if "run" not in _RUN:
        node = tmp_path_factory.mktemp("refusals") / "refusals.py"
        node.write_text(REFUSALS, encoding="utf-8")
        _RUN["node"] = node  # type: ignore[assignment]
        _RUN["run"] = cli("ros", node, "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "5")
    return _RUN["node"], _RUN["run"]  # type: ignore[return-value]


@pytest.mark.parametrize("k", range(len(EXPECTED)), ids=[line.split(" -> ")[0] for line in EXPECTED])
def test_rospy_refuses_what_rospy_refuses(
    k: int, cli: Callable[..., CliResult], tmp_path_factory: pytest.TempPathFactory
) -> None:
    node, result = _run_refusals(cli, tmp_path_factory)
    said = [line for line in result.err.split("\n") if " -> " in line or line.startswith(("messages", "timer"))]
    assert said[k] == EXPECTED[k].format(node=node)


def test_rospy_s_timer_thread_ends_as_rospy_s_does_and_a_publisher_warns_of_no_queue_size(
    cli: Callable[..., CliResult], tmp_path_factory: pytest.TempPathFactory
) -> None:
    node, result = _run_refusals(cli, tmp_path_factory)
    err = result.err
    assert "Exception in thread timer:\nTraceback (most recent call last):" in err
    assert "AttributeError: 'float' object has no attribute 'to_sec'" in err
    assert "ZeroDivisionError: division by zero" in err
    assert (
        f"{node}:57: SyntaxWarning: The publisher should be created with an explicit keyword argument 'queue_size'"
        in err
    )


def _node(folder: Path, name: str, source: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(source, encoding="utf-8")
    return path


ARGS = ["--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "2"]


@pytest.fixture(scope="module")
def bare_python(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An interpreter without numpy, scipy, pandas, cv2 or matplotlib: a fresh venv's."""
    import venv

    env = tmp_path_factory.mktemp("bare") / "venv"
    venv.create(env, with_pip=False)
    return env / "bin" / "python"


def test_a_node_importing_a_module_its_interpreter_lacks_is_one_line_and_exit_2(
    cli: Callable[..., CliResult], tmp_path: Path, bare_python: Path
) -> None:
    node = _node(tmp_path, "camera.py", "import rospy\nimport math\nimport cv2\nrospy.init_node('camera')\n")
    result = cli("ros", node, *ARGS, "--python", bare_python)
    assert result.code == 2
    assert result.err == (
        f"mailsim: error: {node}:3 imports cv2, which {bare_python} lacks: pip install opencv-python-headless "
        "(or mailsim[ros]), or --python an interpreter that has it\n"
    )


def test_a_module_of_the_node_s_own_package_that_is_not_beside_it_is_one_line_and_exit_2(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    package = tmp_path / "mail_delivery"
    _node(package, "package.xml", "<package><name>mail_delivery</name></package>\n")
    _node(package / "src" / "mail_delivery", "__init__.py", "")
    _node(package / "src" / "mail_delivery", "bayes.py", "P = 0.88\n")
    node = _node(package / "scripts", "robot.py", "import rospy\nfrom mail_delivery.bayes import P\n")
    result = cli("ros", node, *ARGS)
    assert result.code == 2
    assert result.err == (
        f"mailsim: error: {node}:2 imports mail_delivery.bayes, a module of the node's own package that is not "
        f"beside it: it is {package / 'src' / 'mail_delivery'}; put its folder on the path, as catkin's devel space "
        f"does (PYTHONPATH={package / 'src'} mailsim ros ...), or move it beside the node\n"
    )


def test_a_module_nobody_has_in_a_callback_is_the_same_line(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    source = (
        "import rospy\nfrom std_msgs.msg import String\n\ndef on_line(msg):\n    import no_such_helper\n\n"
        "rospy.init_node('late')\nrospy.Subscriber('line_idx', String, on_line)\nrospy.spin()\n"
    )
    node = _node(tmp_path, "late.py", source)
    result = cli("ros", node, *ARGS)
    assert result.code == 2
    assert result.err == (
        f"mailsim: error: {node}:5 imports no_such_helper, which neither {sys.executable} nor the node's folder has: "
        "install the package that provides it, put no_such_helper.py beside the node, or --python an interpreter "
        "that has it\n"
    )


NUMPY_NODE = """\
import numpy as np
import rospy
from std_msgs.msg import String
rospy.init_node("old_numpy")
seen = np.array([1.0, 2.0, 3.0])


def on_line(msg):
    if seen != []:  # numpy before 1.25 said True, with a DeprecationWarning
        pass


rospy.Subscriber("line_idx", String, on_line, queue_size=1)
rospy.sleep(1)
{main}
"""


def test_numpy_s_removed_behaviours_are_said_and_repeated_callback_errors_summed_up(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "old_numpy.py", NUMPY_NODE.format(main="rospy.spin()"))
    result = cli("ros", node, *ARGS, "--json")
    logs = [(e["node"], e["level"], e["text"]) for e in json.loads(result.out)["events"] if e["kind"] == "log"]
    errors = [text for _, level, text in logs if level == "ERROR"]
    assert len(errors) == 16  # rospy's log of each, as rospy writes it: a frame every 0.125 s for 2 s
    assert all("ValueError: operands could not be broadcast together with shapes (3,) (0,)" in e for e in errors)
    mailsim = [text for node, _, text in logs if node == "mailsim"]
    import numpy

    assert mailsim[0] == (  # once, after the first traceback
        "this is numpy behaviour that numpy 1.25 removed (comparing arrays of different shapes with == or !=, which "
        f"returned one False or True before); {sys.executable} has numpy {numpy.__version__}: run the node under an "
        "interpreter with an older numpy, --python PATH (e.g. a venv made with pip install 'numpy<1.25')"
    )
    assert logs.index(("mailsim", "WARN", mailsim[0])) > logs.index(next(log for log in logs if log[1] == "ERROR"))
    assert mailsim[1] == (
        "old_numpy: callback on_line raised 16 times (first at 0.00 s: ValueError: operands could not be broadcast "
        f"together with shapes (3,) (0,), {node}:9)"
    )


def test_a_main_thread_that_fails_on_numpy_s_removed_behaviour_says_so_below_its_traceback(
    cli: Callable[..., CliResult], tmp_path: Path
) -> None:
    node = _node(tmp_path, "old_numpy.py", NUMPY_NODE.format(main="x = np.float(seen[0])"))
    result = cli("ros", node, *ARGS)
    assert result.code == 3
    lines = result.err.splitlines()
    assert "AttributeError: module 'numpy' has no attribute 'float'." in lines
    assert lines[-2].startswith("mailsim: this is numpy behaviour that numpy 1.24 removed (np.float); ")
    assert lines[-2].endswith("(e.g. a venv made with pip install 'numpy<1.24')")
    assert lines[-1] == "mailsim: error: the controller crashed (exit status 3)"


PACKAGES_NODE = """\
import cv2
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import rospy
from scipy.stats import norm
from std_msgs.msg import Float64MultiArray

rospy.init_node("packages")
rows = []
rospy.Subscriber("mean_img_rgb", Float64MultiArray, lambda msg: rows.append(list(msg.data)), queue_size=10)
rospy.sleep(1)
frame = pd.DataFrame(rows, columns=["r", "g", "b"])
hsv = cv2.cvtColor(np.uint8([[frame.iloc[0].tolist()]]), cv2.COLOR_RGB2HSV)
fig, ax = plt.subplots()
ax.plot(frame["r"])
fig.savefig("rgb.png")
rospy.loginfo("%d frames, saturation %d, p %.3f", len(frame), hsv[0, 0, 1], norm.pdf(0))
"""


def test_the_ros_extra_has_the_course_robot_s_packages(cli: Callable[..., CliResult], tmp_path: Path) -> None:
    # the test extra includes mailsim[ros]: numpy, scipy, pandas, OpenCV and matplotlib, as on the robot
    node = _node(tmp_path, "packages.py", PACKAGES_NODE)
    result = cli("ros", node, *ARGS, "--noise", "none", "--json")
    assert result.code == 1, result.err  # no delivery: it only looked
    logs = [e["text"] for e in json.loads(result.out)["events"] if e["kind"] == "log" and e["level"] == "INFO"]
    assert logs == ["[INFO] [1600000001.000000, 1600000001.000000]: 9 frames, saturation 0, p 0.399"]
    assert (tmp_path / "rgb.png").stat().st_size > 0  # drawn in the node's own folder, its working directory
