"""The frame topics' packed messages are the bytes rosbags' own serialiser gives for the same messages.

Each check makes a message the ordinary way (its typestore's classes, then rosbags' ``serialize_cdr`` or
``serialize_ros1``) and the packed way (:class:`mailsim.record.wire.Packer`) from the same values, for every
topic of a frame, in both ROS, at stamps, poses, colours and trail lengths drawn by Hypothesis; so it fails if a
packed field were out of place, misaligned or of another width.
"""

from __future__ import annotations

import math
import struct
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mailsim.messages import Pose
from mailsim.record import markers
from mailsim.record.store import Store
from mailsim.record.topics import BASE, CAMERA, MAP, ODOM, _FramePackers, _Make
from mailsim.record.wire import Packer
from mailsim.sim import World

STORES = {ros2: Store(ros2) for ros2 in (True, False)}
NS = st.integers(0, 10**6 * 10**9)
REAL = st.floats(-50.0, 50.0, allow_nan=False)
UNIT = st.floats(0.0, 1.0)


@pytest.fixture(scope="module")
def camera(galbraith: World) -> Any:
    return galbraith.config().camera


def serialized(make: _Make, type_name: str, message: object) -> bytes:
    return bytes(make.store.serialize(type_name, message))


@pytest.mark.parametrize("ros2", [True, False], ids=["ros2", "ros1"])
@settings(max_examples=30, deadline=None)
@given(ns=NS, x=REAL, y=REAL, theta=REAL, v=REAL, w=REAL)
def test_the_robot_s_topics_are_rosbags_bytes(camera: Any, ros2: bool, ns: int, **values: float) -> None:
    make = _Make(STORES[ros2])
    pack, types = _FramePackers(make, camera), make.types
    x, y, theta, v, w = values["x"], values["y"], values["theta"], values["v"], values["w"]
    stamp, h = divmod(ns, 10**9), theta / 2
    pose = (x, y, 0.0, 0.0, 0.0, math.sin(h), math.cos(h))
    twist = (v, 0.0, 0.0, 0.0, 0.0, w)
    in_odom = make.header(ns, ODOM)
    PoseCov, TwistCov = types["geometry_msgs/msg/PoseWithCovariance"], types["geometry_msgs/msg/TwistWithCovariance"]
    odometry = types["nav_msgs/msg/Odometry"](
        in_odom, BASE, PoseCov(make.pose(Pose(x, y, theta)), make.zeros), TwistCov(make.twist(v, w), make.zeros)
    )
    expected = {
        "rosgraph_msgs/msg/Clock": (pack.clock.pack(stamp), types["rosgraph_msgs/msg/Clock"](in_odom.stamp)),
        "tf2_msgs/msg/TFMessage": (
            pack.tf.pack(stamp, pose),
            make.tf(make.transform(in_odom, BASE, x, y, theta)),
        ),
        "nav_msgs/msg/Odometry": (pack.odom.pack(stamp, pose, twist), odometry),
        "geometry_msgs/msg/PoseStamped": (
            pack.truth.pack(stamp, pose),
            types["geometry_msgs/msg/PoseStamped"](make.header(ns, MAP), make.pose(Pose(x, y, theta))),
        ),
    }
    if ros2:
        command = types["geometry_msgs/msg/TwistStamped"](make.header(ns, BASE), make.twist(v, w))
        expected["geometry_msgs/msg/TwistStamped"] = (pack.cmd_vel.pack(stamp, twist), command)
    else:
        expected["geometry_msgs/msg/Twist"] = (pack.cmd_vel.pack(twist[:3], twist[3:]), make.twist(v, w))
    for type_name, (packed, message) in expected.items():
        assert packed == serialized(make, type_name, message), type_name


@pytest.mark.parametrize("ros2", [True, False], ids=["ros2", "ros1"])
@settings(max_examples=30, deadline=None)
@given(ns=NS, rgb=st.tuples(*[st.floats(-10.0, 300.0)] * 3), line=st.integers(0, 640))
def test_the_camera_s_topics_are_rosbags_bytes(
    camera: Any, ros2: bool, ns: int, rgb: tuple[float, float, float], line: int
) -> None:
    make = _Make(STORES[ros2])
    pack, types, stamp = _FramePackers(make, camera), make.types, divmod(ns, 10**9)
    tint = (*(min(max(c / 255.0, 0.0), 1.0) for c in rgb), markers.VIEW_ALPHA)
    view = markers.camera_view(make.header_dict(ns, CAMERA), camera.length, camera.width, rgb)
    assert pack.view.pack(stamp, tint) == serialized(make, "visualization_msgs/msg/MarkerArray", make.markers(view))
    array = make.store.build("std_msgs/msg/Float64MultiArray", {"data": list(rgb)})
    assert pack.rgb.pack(pack.rgb_item.pack(*rgb)) == serialized(make, "std_msgs/msg/Float64MultiArray", array)
    uint = types["std_msgs/msg/UInt32"](line)
    assert pack.line.pack((line,)) == serialized(make, "std_msgs/msg/UInt32", uint)


@pytest.mark.parametrize("ros2", [True, False], ids=["ros2", "ros1"])
@settings(max_examples=20, deadline=None)
@given(ns=NS, points=st.lists(st.tuples(REAL, REAL), min_size=1, max_size=300))
def test_the_trail_is_rosbags_bytes(camera: Any, ros2: bool, ns: int, points: list[tuple[float, float]]) -> None:
    make = _Make(STORES[ros2])
    pack = _FramePackers(make, camera)
    trail = markers.trail(make.header_dict(ns, MAP), [Pose(x, y, 0.0) for x, y in points])
    items = b"".join(pack.point.pack(x, y, markers.TRAIL_HEIGHT) for x, y in points)
    assert pack.trail.pack(divmod(ns, 10**9), items) == serialized(
        make, "visualization_msgs/msg/MarkerArray", make.markers(trail)
    )


def test_a_packer_refuses_what_it_cannot_pack() -> None:
    store = STORES[True]
    log = store.build("rcl_interfaces/msg/Log", {"name": "mailsim"})
    with pytest.raises(ValueError, match="name: a varying field holds a string"):
        Packer(store, "rcl_interfaces/msg/Log", log, ["name"])
    with pytest.raises(ValueError, match=r"has no field stamp\.secs"):
        Packer(store, "rcl_interfaces/msg/Log", log, ["stamp.secs"])
    empty = store.build("visualization_msgs/msg/Marker", {})
    with pytest.raises(ValueError, match="points: the sample's sequence is empty"):
        Packer(store, "visualization_msgs/msg/Marker", empty, ["points"])
    image = store.build("sensor_msgs/msg/CompressedImage", {"data": [1]})
    with pytest.raises(ValueError, match="data: items of 1 bytes would move the alignment"):
        Packer(store, "sensor_msgs/msg/CompressedImage", image, ["data"])
    uint = Packer(store, "std_msgs/msg/UInt32", store.build("std_msgs/msg/UInt32", {}), ["data"])
    with pytest.raises(struct.error):
        uint.pack((-1,))
