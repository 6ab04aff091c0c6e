"""``--record`` on ``run`` and ``ros``, ``--record-failures`` on ``sweep``: what they write, and what they refuse."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from support import GALBRAITH, ROOT, CliResult
from test_record import EPOCH, read

import mailsim.record

Cli = Callable[..., CliResult]
RUN = ("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1")
PAIR = [ROOT / "examples" / "ros" / "pair_driver.py", ROOT / "examples" / "ros" / "pair_localizer.py"]


@pytest.mark.parametrize(
    ("name", "made", "kind"), [("ep.mcap", "ep", "ROS 2 bag folder"), ("ep.bag", "ep.bag", "ROS 1 bag")]
)
def test_run_records_the_episode(cli: Cli, tmp_path: Path, name: str, made: str, kind: str) -> None:
    result = cli(*RUN, "--max-time", "20", "-q", "--record", tmp_path / name)
    assert result.code == 1  # 20 s is too short to deliver
    slash = "/" if kind.startswith("ROS 2") else ""
    [line] = [line for line in result.err.splitlines() if "wrote" in line]
    assert line.startswith(f"mailsim: wrote {tmp_path / made}{slash} ({kind}: ")
    stream = read(tmp_path / made)
    assert stream["/clock"][1][-1][0] == EPOCH + 20 * 10**9
    assert json.loads(stream["/mailsim/events"][1][-1][1].data) == {"t": 20.0, "kind": "end", "outcome": "timeout"}
    if slash:
        assert sorted(p.name for p in (tmp_path / made).iterdir()) == ["ep.mcap", "metadata.yaml"]


def test_a_recording_replaces_an_earlier_one(cli: Cli, tmp_path: Path) -> None:
    assert cli(*RUN, "--max-time", "2", "-q", "--record", tmp_path / "ep.mcap").code == 1
    assert cli(*RUN, "--max-time", "3", "-q", "--record", tmp_path / "ep.mcap").code == 1
    assert read(tmp_path / "ep")["/clock"][1][-1][0] == EPOCH + 3 * 10**9
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ep"]  # nothing left of the writing


REFUSED = {
    "ep.txt": "--record {p}: unsupported extension '.txt'; expected .mcap (a ROS 2 bag) or .bag (a ROS 1 bag)",
    "no/ep.bag": "--record {p}: folder '{d}' does not exist",
    "file": "--record {p}: {d}/ep is a file; a ROS 2 bag is a folder of that name",
    "folder": "--record {p}: folder '{d}/ep' holds more than a recording (notes.txt); record elsewhere or remove it",
}


@pytest.mark.parametrize(
    ("name", "prepare", "message"),
    [
        ("ep.txt", None, REFUSED["ep.txt"]),
        ("no/ep.bag", None, REFUSED["no/ep.bag"]),
        ("ep.mcap", "file", REFUSED["file"]),
        ("ep.mcap", "folder", REFUSED["folder"]),
    ],
)
def test_record_refuses_a_bad_path_before_the_episode(
    cli: Cli, tmp_path: Path, name: str, prepare: str | None, message: str
) -> None:
    if prepare == "file":
        (tmp_path / "ep").write_text("mine")
    elif prepare == "folder":
        (tmp_path / "ep").mkdir()
        (tmp_path / "ep" / "notes.txt").write_text("mine")
    out = tmp_path / name
    result = cli(*RUN, "--record", out)
    assert (result.code, result.out) == (2, "")
    assert result.err == f"mailsim: error: {message.format(p=out, d=tmp_path if prepare else out.parent)}\n"


def test_record_without_rosbags_names_the_extra(cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(mailsim.record, "recorder_available", lambda: False)
    out = tmp_path / "ep.mcap"
    result = cli(*RUN, "--record", out)
    assert (result.code, result.out) == (2, "")  # refused before the episode: no log, no summary
    assert result.err == (
        f"mailsim: error: --record {out}: writing a recording needs the 'record' extra: pip install 'mailsim[record]'\n"
    )
    sweep = cli(*SWEEP, "--out", tmp_path / "t.csv", "--record-failures", tmp_path / "failed")
    assert (sweep.code, sweep.err) == (
        2,
        f"mailsim: error: --record-failures {tmp_path / 'failed'}: writing a recording needs the 'record' extra: "
        "pip install 'mailsim[record]'\n",
    )
    assert list(tmp_path.iterdir()) == []


def crashy(tmp_path: Path, when: str) -> Path:
    """A module whose ``Crashy`` is the seed controller raising ``ValueError('oops')`` once ``when`` holds."""
    module = tmp_path / "crashy.py"
    module.write_text(
        "from mailsim import SeedController\n"
        "class Crashy(SeedController):\n"
        "    def act(self, reading, t):\n"
        f"        if {when}:\n"
        "            raise ValueError('oops')\n"
        "        return super().act(reading, t)\n"
    )
    return module


def test_a_crash_is_recorded_up_to_it(cli: Cli, tmp_path: Path) -> None:
    module = crashy(tmp_path, "t > 1")
    result = cli(*RUN, "-q", "--controller", f"{module}:Crashy", "--record", tmp_path / "crash.bag")
    assert result.code == 3
    assert f"mailsim: wrote {tmp_path / 'crash.bag'} (ROS 1 bag, up to the crash: " in result.err
    events = [json.loads(msg.data) for _, msg in read(tmp_path / "crash.bag")["/mailsim/events"][1]]
    assert events[-1] == {"t": 1.02, "kind": "error", "error": "ValueError: oops"}


def test_a_ros1_node_pair_s_recording_carries_their_own_topics(cli: Cli, tmp_path: Path) -> None:
    """The pair of examples/ros: topics between the two nodes, the camera in each one's types, their logs."""
    for name in ("pair.bag", "pair.mcap"):
        result = cli("ros", *PAIR, "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--max-time", "20",
                     "-q", "--record", tmp_path / name)  # fmt: skip
        assert result.code == 1, result.err
    ros1, ros2 = read(tmp_path / "pair.bag"), read(tmp_path / "pair")
    for stream in (ros1, ros2):
        types = {topic: kind for topic, (kind, _) in stream.items()}
        assert {topic: types[topic] for topic in ("/driver/at_office", "/localizer/decision", "/cmd_vel")} == {
            "/driver/at_office": "std_msgs/msg/String",
            "/localizer/decision": "std_msgs/msg/String",
            "/cmd_vel": "geometry_msgs/msg/Twist",  # as the driver publishes it, in either format
        }
        assert {topic: types[topic] for topic in ("/mean_img_rgb", "/line_idx", "/camera_rgb")} == {
            "/mean_img_rgb": "std_msgs/msg/Float64MultiArray",  # the driver's
            "/line_idx": "std_msgs/msg/UInt32",
            "/camera_rgb": "std_msgs/msg/String",  # the localizer's
        }
        [(asked, at_office)] = stream["/driver/at_office"][1]
        [(answered, decision)] = stream["/localizer/decision"][1]
        assert (at_office.data, decision.data) == ("measure", "drive")
        assert EPOCH + 12 * 10**9 < asked <= answered < EPOCH + 14 * 10**9  # after 3 s rolling and 3 s standing
        rosout = [(msg.name, msg.msg) for t, msg in stream["/rosout"][1]]
        assert ("localizer", "colour 1: office 8, p = 0.297") in rosout  # the node's own line, its prefix cut
        camera = stream["/camera_rgb"][1]
        assert camera[0][1].data.startswith("r:")
        assert len(camera) == len(stream["/line_idx"][1])
    assert ros1["/rosout"][1]
    assert ros1["/rosout"][0] == "rosgraph_msgs/msg/Log"


SWEEP = ("sweep", "--map", GALBRAITH, "--deliver", "7", "--episodes", "3", "--seed", "5", "-q")


def rows(path: Path) -> list[dict[str, Any]]:
    with path.open() as f:
        return [{k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(f)]


@pytest.mark.parametrize("options", [("--workers", "1"), ("--workers", "2", "--batch", "2")])
def test_a_sweep_records_exactly_the_episodes_that_did_not_succeed(
    cli: Cli, tmp_path: Path, options: tuple[str, ...]
) -> None:
    failed = tmp_path / "failed"
    args = [*SWEEP, "--vary", "sim.max_time=40,200", *options]
    recorded = cli(*args, "--out", tmp_path / "with.csv", "--record-failures", failed)
    assert recorded.code == 0, recorded.err
    plain = cli(*args, "--out", tmp_path / "without.csv")
    table = rows(tmp_path / "with.csv")
    assert table == rows(tmp_path / "without.csv")  # recording changes no row
    not_succeeded = {f"cell{r['cell']}-seed{r['seed']}" for r in table if r["success"] != "true"}
    assert len(not_succeeded) == 4  # all three of 40 s, one of 200 s
    assert {p.name for p in failed.iterdir()} == not_succeeded
    for row in table:
        name = f"cell{row['cell']}-seed{row['seed']}"
        if name in not_succeeded:
            end = json.loads(read(failed / name)["/mailsim/events"][1][-1][1].data)
            assert end == {"t": float(row["sim_time_s"]), "kind": "end", "outcome": row["outcome"]}
    assert f"each episode run now that did not succeed is recorded in {failed}/cellC-seedS/" in recorded.err
    assert plain.code == 0


def test_a_sweep_records_a_crashed_episode(cli: Cli, tmp_path: Path) -> None:
    module = crashy(tmp_path, "t > 1 and self.ctx.rng.random() < 0.01")  # each episode at its own time
    failed = tmp_path / "failed"
    result = cli(*SWEEP, "--max-time", "30", "--workers", "1", "--controller", f"{module}:Crashy",
                 "--out", tmp_path / "t.csv", "--record-failures", failed)  # fmt: skip
    assert result.code == 0
    table = rows(tmp_path / "t.csv")
    errors = [r for r in table if r["outcome"] == "error"]
    assert errors  # the controller's own stream makes it crash early in each episode
    for row in errors:
        last = json.loads(read(failed / f"cell{row['cell']}-seed{row['seed']}")["/mailsim/events"][1][-1][1].data)
        assert (last["kind"], last["error"]) == ("error", "ValueError: oops")
    assert len(list(failed.iterdir())) == len(table)  # the others timed out: not succeeded either


def test_record_failures_refuses_a_file(cli: Cli, tmp_path: Path) -> None:
    (tmp_path / "failed").write_text("mine")
    result = cli(*SWEEP, "--out", tmp_path / "t.csv", "--record-failures", tmp_path / "failed")
    assert (result.code, result.err) == (
        2,
        f"mailsim: error: --record-failures {tmp_path / 'failed'}: is a file; expected a folder for the recordings\n",
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["failed"]


ROS2_NODE = """\
import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from std_msgs.msg import Float64, Float64MultiArray, String, UInt32


class Follower(Node):
    def __init__(self):
        super().__init__("follower")
        self.cmd = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.state_pub = self.create_publisher(String, "state", 10)
        self.error_pub = self.create_publisher(Float64, "error", 10)
        self.create_subscription(Float64MultiArray, "mean_img_rgb", self.on_rgb, 1)
        self.create_subscription(UInt32, "line_idx", self.on_line, 1)
        self.rgb, self.state = None, None

    def on_rgb(self, msg):
        self.rgb = list(msg.data)

    def on_line(self, msg):
        state = "office" if self.rgb is not None and min(self.rgb) <= 210 else "line"
        if state != self.state:
            self.state = state
            self.state_pub.publish(String(data=state))
            self.get_logger().info(f"state: {state}")
        error = 320.0 - msg.data
        self.error_pub.publish(Float64(data=error))
        out = TwistStamped()
        out.header.stamp = self.get_clock().now().to_msg()
        out.twist.linear.x = 0.1
        out.twist.angular.z = 0.0055 * error
        self.cmd.publish(out)


def main():
    rclpy.init()
    node = Follower()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


main()
"""


def test_a_ros2_node_s_recording_carries_its_own_topics_stamped_by_its_own_clock(cli: Cli, tmp_path: Path) -> None:
    node = tmp_path / "follower.py"
    node.write_text(ROS2_NODE)
    for name in ("f.mcap", "f.bag"):
        result = cli("ros", node, "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--max-time", "10", "-q",
                     "--record", tmp_path / name)  # fmt: skip
        assert result.code == 1, result.err
    for stream, info in ((read(tmp_path / "f"), 20), (read(tmp_path / "f.bag"), 2)):
        types = {topic: kind for topic, (kind, _) in stream.items()}
        assert {t: types[t] for t in ("/state", "/error", "/cmd_vel", "/mean_img_rgb", "/line_idx")} == {
            "/state": "std_msgs/msg/String",
            "/error": "std_msgs/msg/Float64",
            "/cmd_vel": "geometry_msgs/msg/TwistStamped",
            "/mean_img_rgb": "std_msgs/msg/Float64MultiArray",
            "/line_idx": "std_msgs/msg/UInt32",
        }
        states = [(t, msg.data) for t, msg in stream["/state"][1]]
        assert [s for _, s in states][:2] == ["line", "office"]
        assert EPOCH + 6 * 10**9 < states[1][0] < EPOCH + 7 * 10**9  # the first office, at 6.6 s
        lines = [t for t, _ in stream["/line_idx"][1]]
        assert len(lines) == len(stream["/error"][1]) == len(stream["/cmd_vel"][1]) == 150  # 15 Hz for 10 s
        assert [t for t, _ in stream["/tf"][1]] == [*lines, EPOCH + 10 * 10**9]  # its camera frames, the end
        stamps = [(t, m.header.stamp.sec * 10**9 + m.header.stamp.nanosec) for t, m in stream["/cmd_vel"][1]]
        assert all(t == stamp for t, stamp in stamps)  # the node's clock and the recording's agree
        rosout = [(m.name, m.level, m.msg) for _, m in stream["/rosout"][1]]
        assert ("follower", info, "state: line") in rosout
        assert ("follower", info, "state: office") in rosout
