"""Recordings read back: each format with rosbags' own reader, the ROS 2 bag also with the mcap package's.

The demo episode is recorded once into both formats; every check reads the files back, so each would fail
if the recording lost a topic, a type, a message, a stamp or an event.
"""

from __future__ import annotations

import itertools
import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore
from test_episode import configure

from mailsim.cli.logs import event_line
from mailsim.control.seed import SeedController
from mailsim.episode import EpisodeResult, run_episode
from mailsim.messages import EventKind
from mailsim.record import Recording, write_record
from mailsim.sim import World

RATE = 8.0
"""frames a second of a built-in controller's recording (ros.camera_rate null: the bridge's camera without a
client library, rospy's 8 Hz)"""
EPOCH = 1_600_000_000 * 10**9
"""the recording's time 0, the wall clock of a ROS node's process at simulated time 0, nanoseconds"""

TYPES = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/odom": "nav_msgs/msg/Odometry",
    "/mean_img_rgb": "std_msgs/msg/Float64MultiArray",
    "/line_idx": "std_msgs/msg/UInt32",
    "/mailsim/belief": "std_msgs/msg/Float64MultiArray",
    "/mailsim/state": "std_msgs/msg/String",
    "/mailsim/ground_truth": "geometry_msgs/msg/PoseStamped",
    "/mailsim/events": "std_msgs/msg/String",
    "/mailsim/map": "visualization_msgs/msg/MarkerArray",
    "/mailsim/camera_view": "visualization_msgs/msg/MarkerArray",
    "/mailsim/trail": "visualization_msgs/msg/MarkerArray",
    "/mailsim/deliveries": "visualization_msgs/msg/MarkerArray",
}
"""every topic of a built-in controller's recording, and its type in both ROS"""
BY_FORMAT = {
    "mcap": {"/cmd_vel": "geometry_msgs/msg/TwistStamped", "/rosout": "rcl_interfaces/msg/Log"},
    "bag": {"/cmd_vel": "geometry_msgs/msg/Twist", "/rosout": "rosgraph_msgs/msg/Log"},
}
FRAMED = ["/clock", "/tf", "/odom", "/mean_img_rgb", "/line_idx", "/cmd_vel", "/mailsim/ground_truth"]
FRAMED += ["/mailsim/camera_view"]
"""the topics with a message at every camera frame"""

Stream = dict[str, tuple[str, list[tuple[int, Any]]]]


def read(path: Path) -> Stream:
    """Each topic's type and its (bag time, message) list, as rosbags reads ``path``."""
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        topics: Stream = {c.topic: (c.msgtype, []) for c in reader.connections}
        for connection, t, raw in reader.messages():
            topics[connection.topic][1].append((t, reader.deserialize(raw, connection.msgtype)))
    return topics


def stamp(msg: Any) -> int:
    """A message's ``builtin_interfaces/Time`` (its header's, or its own), nanoseconds."""
    time = msg.header.stamp if hasattr(msg, "header") else msg.stamp if hasattr(msg, "stamp") else msg.clock
    return time.sec * 10**9 + time.nanosec


def frame_steps(result: EpisodeResult, rate: float) -> list[int]:
    """The steps the camera's frames fall on (the first at or after each k / rate s), and the last step."""
    steps, k = [], 0
    while (step := math.ceil(k / rate / result.dt - 1e-6)) <= result.steps:
        steps.append(step)
        k += 1
    return steps if steps[-1] == result.steps else [*steps, result.steps]


@pytest.fixture(scope="module")
def demo(galbraith: World, tmp_path_factory: pytest.TempPathFactory) -> tuple[EpisodeResult, dict[str, Path]]:
    recording = Recording(galbraith, galbraith.config(), log_line=event_line)
    result = run_episode(galbraith, galbraith.config(), [7, 9, 0], 1, SeedController(), observer=recording)
    folder = tmp_path_factory.mktemp("demo")
    written = {fmt: write_record(recording, folder / f"demo.{fmt}").path for fmt in ("mcap", "bag")}
    return result, written


@pytest.fixture(scope="module")
def streams(demo: tuple[EpisodeResult, dict[str, Path]]) -> dict[str, Stream]:
    return {fmt: read(path) for fmt, path in demo[1].items()}


def test_a_ros2_recording_is_a_bag_folder_of_the_mcap_and_its_metadata(demo: Any) -> None:
    result, paths = demo
    folder = paths["mcap"]
    assert folder.name == "demo"
    assert folder.is_dir()
    assert sorted(p.name for p in folder.iterdir()) == ["demo.mcap", "metadata.yaml"]
    info = yaml.safe_load((folder / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert (info["version"], info["storage_identifier"], info["relative_file_paths"]) == (9, "mcap", ["demo.mcap"])
    assert info["starting_time"]["nanoseconds_since_epoch"] == EPOCH
    assert info["duration"]["nanoseconds"] == round(result.sim_time_s * 1e9)
    counted = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert sum(counted.values()) == info["message_count"]
    assert paths["bag"].is_file()
    assert paths["bag"].name == "demo.bag"


@pytest.mark.parametrize("fmt", ["mcap", "bag"])
def test_every_topic_reads_back_in_its_type_and_count(demo: Any, streams: dict[str, Stream], fmt: str) -> None:
    result, _ = demo
    stream = streams[fmt]
    assert {topic: kind for topic, (kind, _) in stream.items()} == {**TYPES, **BY_FORMAT[fmt]}
    counts = {topic: len(messages) for topic, (_, messages) in stream.items()}
    frames = len(frame_steps(result, RATE))
    assert {topic: counts[topic] for topic in FRAMED} == dict.fromkeys(FRAMED, frames)
    kinds = Counter(str(e.kind) for e in result.events)
    assert counts["/mailsim/events"] == len(result.events)
    assert counts["/mailsim/belief"] == len(result.measurements) == 11
    assert counts["/mailsim/state"] == kinds["state"]
    assert counts["/rosout"] == sum(event_line(e) is not None for e in result.events)
    assert counts["/mailsim/deliveries"] == len(result.deliveries) == 3
    assert (counts["/tf_static"], counts["/mailsim/map"]) == (1, 1)


@pytest.mark.parametrize("fmt", ["mcap", "bag"])
def test_stamps_are_simulated_times(demo: Any, streams: dict[str, Stream], fmt: str) -> None:
    result, _ = demo
    stream = streams[fmt]
    steps = frame_steps(result, RATE)
    clock = [t for t, _ in stream["/clock"][1]]
    assert clock == [EPOCH + round(step * result.dt * 1e9) for step in steps]
    assert (clock[0], clock[-1]) == (EPOCH, EPOCH + round(result.sim_time_s * 1e9))
    for topic, (_, messages) in stream.items():
        for t, msg in messages:
            if topic in ("/tf", "/tf_static"):
                assert {stamp(transform) for transform in msg.transforms} == {t}
            elif topic.startswith("/mailsim/") and msg.__msgtype__.endswith("MarkerArray"):
                assert {stamp(marker) for marker in msg.markers} == {t}
            elif hasattr(msg, "header") or hasattr(msg, "stamp") or hasattr(msg, "clock"):
                assert stamp(msg) == t, topic
    events = stream["/mailsim/events"][1]
    assert [t for t, _ in events] == [EPOCH + round(e.t * 1e9) for e in result.events]


@pytest.mark.parametrize("fmt", ["mcap", "bag"])
def test_each_delivery_is_in_the_events_at_its_time(demo: Any, streams: dict[str, Stream], fmt: str) -> None:
    result, _ = demo
    delivered = [(t, json.loads(msg.data)) for t, msg in streams[fmt]["/mailsim/events"][1]]
    delivered = [(t, e) for t, e in delivered if e["kind"] == "delivered"]
    assert [(t, e["t"], e["target"], e["office"], e["correct"]) for t, e in delivered] == [
        (EPOCH + round(d.t * 1e9), round(d.t, 6), d.target, d.office, True) for d in result.deliveries
    ]
    assert [e["target"] for _, e in delivered] == [7, 9, 0]
    flags = streams[fmt]["/mailsim/deliveries"][1][-1][1].markers
    assert [m.text for m in flags if m.text] == ["7 right", "9 right", "0 right"]
    end = json.loads(streams[fmt]["/mailsim/events"][1][-1][1].data)
    assert (end["kind"], end["outcome"]) == ("end", "success")


def test_odom_tf_and_the_ground_truth_are_the_robot_s_pose(demo: Any, streams: dict[str, Stream]) -> None:
    result, _ = demo
    stream = streams["mcap"]
    steps = frame_steps(result, RATE)
    x0, y0, theta0 = result.trajectory[0]
    (start, camera) = stream["/tf_static"][1][0][1].transforms
    assert [(f.header.frame_id, f.child_frame_id) for f in (start, camera)] == [
        ("map", "odom"),
        ("base_footprint", "camera"),
    ]
    assert (start.transform.translation.x, start.transform.translation.y) == (x0, y0)  # where the robot started
    assert heading(start.transform.rotation) == pytest.approx(theta0, abs=1e-12)
    assert camera.transform.translation.x == result.config.camera.ahead
    for (_, odom), (_, tf), (_, truth), step in zip(
        stream["/odom"][1], stream["/tf"][1], stream["/mailsim/ground_truth"][1], steps, strict=True
    ):
        x, y, theta = result.trajectory[step]
        (transform,) = tf.transforms
        assert (odom.header.frame_id, odom.child_frame_id) == ("odom", "base_footprint")
        assert (transform.header.frame_id, transform.child_frame_id) == ("odom", "base_footprint")
        assert truth.header.frame_id == "map"
        assert (truth.pose.position.x, truth.pose.position.y) == (x, y)
        assert math.remainder(heading(truth.pose.orientation) - theta, math.tau) == pytest.approx(0, abs=1e-9)
        # the odometry: the pose from the start, which map -> odom puts back where the robot is
        ahead, left = odom.pose.pose.position.x, odom.pose.pose.position.y
        mapped = (
            x0 + ahead * math.cos(theta0) - left * math.sin(theta0),
            y0 + ahead * math.sin(theta0) + left * math.cos(theta0),
        )
        assert mapped == pytest.approx((x, y), abs=1e-12)
        assert math.remainder(heading(odom.pose.pose.orientation) + theta0 - theta, math.tau) == pytest.approx(
            0, abs=1e-9
        )
        assert (transform.transform.translation.x, transform.transform.translation.y) == (ahead, left)
    speeds = sorted(odom.twist.twist.linear.x for _, odom in stream["/odom"][1])
    assert speeds[len(speeds) // 2] == pytest.approx(0.10, rel=0.03)  # the seed's 0.1 m/s, driven with noise


def heading(q: Any) -> float:
    """The yaw of a quaternion about the vertical."""
    return 2 * math.atan2(q.z, q.w)


def test_the_camera_topics_are_what_the_controller_read(galbraith: World, demo: Any, streams: Any) -> None:
    result, _ = demo
    readings = []

    class Readings:
        def stepped(self, t: float, pose: Any, action: Any, reading: Any) -> None:
            readings.append((reading, action))

        def event(self, event: Any) -> None:
            pass

        def message(self, *args: Any) -> None:
            pass

    run_episode(galbraith, galbraith.config(), [7, 9, 0], 1, SeedController(), observer=Readings())
    steps = frame_steps(result, RATE)
    stream = streams["mcap"]
    assert [list(msg.data) for _, msg in stream["/mean_img_rgb"][1]] == [list(readings[s][0].rgb) for s in steps]
    assert [msg.data for _, msg in stream["/line_idx"][1]] == [readings[s][0].line_idx for s in steps]
    commands = [(msg.twist.linear.x, msg.twist.angular.z) for _, msg in stream["/cmd_vel"][1]]
    assert commands[1:] == [tuple(readings[s][1][:2]) for s in steps[1:]]
    assert min(min(msg.data) for _, msg in stream["/mean_img_rgb"][1]) <= 210  # offices seen


def test_the_log_and_the_belief(demo: Any, streams: dict[str, Stream]) -> None:
    result, _ = demo
    for fmt, info in {"mcap": 20, "bag": 2}.items():  # INFO, in ROS 2 and in ROS 1
        rosout = [msg for _, msg in streams[fmt]["/rosout"][1]]
        lines = [event_line(e) for e in result.events if event_line(e) is not None]
        assert [m.msg for m in rosout] == [line.split("] ", 1)[1] for line in lines]  # without the stamp
        assert {(m.name, m.level) for m in rosout} == {("mailsim", info)}
        assert rosout[-1].msg == "episode ended: success"
    beliefs = [list(msg.data) for _, msg in streams["mcap"]["/mailsim/belief"][1]]
    assert beliefs == [m.data["belief"] for m in result.measurements]
    (dim,) = streams["mcap"]["/mailsim/belief"][1][0][1].layout.dim
    assert (dim.label, dim.size) == ("office", 11)


def test_the_map_and_the_markers(galbraith: World, streams: dict[str, Stream]) -> None:
    stream = streams["mcap"]
    markers = stream["/mailsim/map"][1][0][1].markers
    by_ns = Counter(m.ns for m in markers)
    assert by_ns == {"floor": 1, "line": 1, "offices": 11, "office_ids": 11}
    patches = [m for m in markers if m.ns == "offices"]
    spec = galbraith.spec
    assert [(round(m.color.r * 255), round(m.color.g * 255), round(m.color.b * 255)) for m in patches] == [
        spec.palette[o.colour] for o in spec.offices
    ]
    assert [m.text for m in markers if m.ns == "office_ids"] == [str(o.id) for o in spec.offices]
    assert all(len(m.points) % 3 == 0 and m.points for m in patches)  # triangle lists
    views = [msg.markers[0] for _, msg in stream["/mailsim/camera_view"][1]]
    assert {(v.header.frame_id, v.frame_locked) for v in views} == {("camera", True)}
    rgb = [list(msg.data) for _, msg in stream["/mean_img_rgb"][1]]
    tints = [(v.color.r, v.color.g, v.color.b) for v in views]
    assert tints == [pytest.approx([min(c / 255, 1) for c in x], abs=1e-6) for x in rgb]  # float32
    trail = stream["/mailsim/trail"][1]
    times = [t for t, _ in trail]
    assert all(1e9 <= b - a < 1.2e9 for a, b in itertools.pairwise(times))  # about one a second
    lengths = [len(msg.markers[0].points) for _, msg in trail]
    assert lengths == sorted(lengths)
    assert lengths[-1] > 100


def test_the_mcap_reads_back_with_the_mcap_package(demo: Any, streams: dict[str, Stream]) -> None:
    result, paths = demo
    counts: Counter[str] = Counter()
    schemas: dict[str, str] = {}
    with (paths["mcap"] / "demo.mcap").open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] += 1
            schemas[channel.topic] = schema.name
            assert message.log_time == message.publish_time
            if channel.topic == "/odom":
                assert decoded.header.stamp.sec * 10**9 + decoded.header.stamp.nanosec == message.log_time
    assert header.profile == "ros2"
    assert summary is not None
    assert summary.statistics is not None
    assert (summary.statistics.message_start_time, summary.statistics.message_end_time) == (
        EPOCH,
        EPOCH + round(result.sim_time_s * 1e9),
    )
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    rosbags = streams["mcap"]
    assert schemas == {topic: kind for topic, (kind, _) in rosbags.items()}
    assert dict(counts) == {topic: len(messages) for topic, (_, messages) in rosbags.items()}
    embedded = yaml.safe_load(metadata["rosbag2"]["serialized_metadata"])  # what a bare .mcap tells ros2 bag
    assert embedded["message_count"] == sum(counts.values())


def test_the_same_seed_gives_the_same_stream_and_the_same_bytes(galbraith: World, tmp_path: Path) -> None:
    config = configure(galbraith, "sim.max_time=30")
    files: dict[tuple[int, int], dict[str, bytes]] = {}
    decoded: dict[tuple[int, int], list[tuple[str, int, str]]] = {}
    for run, seed in ((0, 4), (1, 4), (2, 5)):
        recording = Recording(galbraith, config, log_line=event_line)
        run_episode(galbraith, config, [7], seed, SeedController(), observer=recording)
        folder = tmp_path / str(run)
        folder.mkdir()
        for fmt in ("mcap", "bag"):
            path = write_record(recording, folder / f"ep.{fmt}").path
            inside = sorted(path.iterdir()) if path.is_dir() else [path]
            files.setdefault((run, seed), {}).update({f"{fmt}/{p.name}": p.read_bytes() for p in inside})
            decoded[run, seed] = [
                (topic, t, repr(msg)) for topic, (_, messages) in read(path).items() for t, msg in messages
            ]
    assert decoded[0, 4] == decoded[1, 4] != decoded[2, 5]
    assert files[0, 4] == files[1, 4]
    assert set(files[0, 4]) == {"mcap/ep.mcap", "mcap/metadata.yaml", "bag/ep.bag"}
    assert files[0, 4]["mcap/ep.mcap"] != files[2, 5]["mcap/ep.mcap"]


def test_a_recording_of_an_episode_that_crashed_ends_with_the_error(galbraith: World, tmp_path: Path) -> None:
    class Crashing(SeedController):
        def act(self, reading: Any, t: float) -> Any:
            if t >= 2.0:
                raise RuntimeError("the controller broke")
            return super().act(reading, t)

    recording = Recording(galbraith, galbraith.config(), log_line=event_line)
    with pytest.raises(RuntimeError):
        run_episode(galbraith, galbraith.config(), [7], 1, Crashing(), observer=recording)
    recording.crashed(RuntimeError("the controller broke"))
    stream = read(write_record(recording, tmp_path / "crash.mcap").path)
    t, last = stream["/mailsim/events"][1][-1]
    assert json.loads(last.data) == {"t": 2.0, "kind": "error", "error": "RuntimeError: the controller broke"}
    assert t == stream["/clock"][1][-1][0] == EPOCH + round(2.0 * 1e9)  # the last step driven
    fatal = stream["/rosout"][1][-1][1]
    assert (fatal.level, fatal.msg) == (50, "RuntimeError: the controller broke")
    assert EventKind.END not in {json.loads(m.data)["kind"] for _, m in stream["/mailsim/events"][1]}
