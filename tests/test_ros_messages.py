"""The simulated ROS's messages: the definitions table, generated from rosbags' typestores; ROS 1's classes as
genpy makes them and ROS 2's as rosidl_generator_py does (Jazzy), both made from it; and their wire form.

The classes live on a node's ``sys.path`` only, so each test runs its code in a Python of its own with the
runtime and one client library's packages on its path, as a node's process has them."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path
from types import ModuleType

import pytest
from support import ROOT

from mailsim.ros import msggen

SIM = ROOT / "mailsim" / "ros" / "sim"
ROS2_PACKAGES = (
    "std_msgs", "geometry_msgs", "builtin_interfaces", "nav_msgs", "sensor_msgs", "rosgraph_msgs", "rcl_interfaces",
    "visualization_msgs", "tf2_msgs",
)  # fmt: skip


def _run(client: str, code: str, *, path: tuple[Path, ...] = (), env: dict[str, str] | None = None) -> object:
    """The JSON value ``code`` prints last, run with the runtime and ``client``'s packages (``ros1``, ``ros2``)
    first on its path, as a node's process has them."""
    environ = {k: v for k, v in os.environ.items() if k != "ROS_PYTHON_CHECK_FIELDS"}
    environ["PYTHONPATH"] = os.pathsep.join([str(SIM), str(SIM / client), *map(str, path)])
    environ.update(env or {})
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], env=environ, capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def _table(store: msggen.Stores) -> dict[str, str]:
    spec = importlib.util.spec_from_file_location("table", msggen.TABLES[store])
    assert spec is not None
    assert spec.loader is not None
    module = ModuleType(spec.name)
    spec.loader.exec_module(module)
    definitions: dict[str, str] = module.DEFINITIONS
    return definitions


# The table


@pytest.mark.parametrize("store", list(msggen.TABLES), ids=lambda store: store.value)
def test_the_table_is_what_the_typestore_gives(store: msggen.Stores) -> None:
    written = msggen.TABLES[store].read_text(encoding="utf-8")
    assert written == msggen.render(store), f"{msggen.TABLES[store].name} is stale: run python -m mailsim.ros.msggen"


def test_the_check_says_whether_the_tables_are_up_to_date(capsys: pytest.CaptureFixture[str]) -> None:
    assert msggen.main(["--check"]) == 0
    assert capsys.readouterr().out.count("up to date") == 2


@pytest.mark.parametrize("store", list(msggen.TABLES), ids=lambda store: store.value)
def test_the_table_holds_its_packages_and_every_type_they_use(store: msggen.Stores) -> None:
    table = _table(store)
    ros1 = store is msggen.Stores.ROS1_NOETIC
    packages = {name.split("/")[0] for name in table}
    wanted = {"std_msgs", "geometry_msgs", "nav_msgs", "sensor_msgs", "rosgraph_msgs", "visualization_msgs"}
    assert packages >= wanted | (set() if ros1 else {"builtin_interfaces", "rcl_interfaces", "tf2_msgs"})
    msg = "" if ros1 else "msg/"
    for name in ("std_msgs/Header", "nav_msgs/Odometry", "sensor_msgs/Image", "visualization_msgs/MarkerArray"):
        package, short = name.split("/")
        assert f"{package}/{msg}{short}" in table
    used = set()
    for text in table.values():
        for line in filter(None, text.split("\n")):
            kind, _, rest = line.partition(" ")
            if "=" not in rest.split(" ")[0]:
                used.add(re.sub(r"(<=\d+)?(\[.*\])?$", "", kind))
    primitives = {"bool", "byte", "char", "string", "float32", "float64", "time", "duration"}
    primitives |= {f"{u}int{n}" for u in ("", "u") for n in (8, 16, 32, 64)}
    assert used - primitives <= set(table)  # every message type a field has is in the table too


def test_a_default_the_table_adds_is_of_a_field_the_typestore_has() -> None:
    fielddefs = msggen.get_typestore(msggen.Stores.ROS2_JAZZY).fielddefs
    for name, defaults in msggen.DEFAULTS.items():
        assert set(defaults) <= {field for field, _ in fielddefs[name][1]}, name
    table = _table(msggen.Stores.ROS2_JAZZY)
    assert "float64 w 1.0" in table["geometry_msgs/msg/Quaternion"].split("\n")


# ROS 1: genpy's classes

ROS1_EVERY_CLASS = """
import json
from _mailsim_ros.message import from_wire, get, to_wire, wrong_field
from _mailsim_ros.msgdefs_ros1 import DEFINITIONS
problems = []
for name in DEFINITIONS:
    cls = get(name)
    msg = cls()
    if cls._type != name or cls.__name__ != name.split("/")[1] or cls.__module__ != name.split("/")[0] + ".msg":
        problems.append(f"{name}: named {cls._type} {cls.__module__}.{cls.__name__}")
    if len(cls.__slots__) != len(cls._slot_types):
        problems.append(f"{name}: {cls.__slots__} for {cls._slot_types}")
    back = from_wire(json.loads(json.dumps(to_wire(msg))))
    if type(back) is not cls or back != msg or wrong_field(msg) is not None:
        problems.append(f"{name}: {back!r} came back for {msg!r}, {wrong_field(msg)}")
    if cls(*[getattr(msg, slot) for slot in cls.__slots__]) != msg:
        problems.append(f"{name}: positional fields")
print(json.dumps(problems))
"""


def test_ros1_every_class_constructs_compares_and_crosses_the_wire() -> None:
    assert _run("ros1", ROS1_EVERY_CLASS) == []


def test_ros1_classes_are_genpy_s() -> None:
    got = _run(
        "ros1",
        """
        import json
        from std_msgs.msg import Float64MultiArray, Header, String
        from geometry_msgs.msg import PoseWithCovariance, Twist, TwistStamped, Vector3
        from _mailsim_ros.message import get, wrong_field
        stamped = TwistStamped()
        print(json.dumps([
            TwistStamped.__slots__, TwistStamped._slot_types, TwistStamped._has_header, Twist._has_header,
            Header._slot_types, PoseWithCovariance._slot_types, len(PoseWithCovariance().covariance),
            str(String("hi")), repr(Twist(Vector3(0.1, 0, 0))), str(Float64MultiArray(data=[1.0])),
            String("a") == String(data="a"), String("a") != String("b"), Header().stamp.to_nsec(),
            wrong_field(Twist(linear=0.1)), get("visualization_msgs/Marker").ARROW, get("rosgraph_msgs/Log").ERROR,
        ]))
        """,
    )
    assert got == [
        ["header", "twist"],
        ["std_msgs/Header", "geometry_msgs/Twist"],
        True,
        False,
        ["uint32", "time", "string"],
        ["geometry_msgs/Pose", "float64[36]"],
        36,
        'data: "hi"',
        "linear: \n  x: 0.1\n  y: 0\n  z: 0\nangular: \n  x: 0.0\n  y: 0.0\n  z: 0.0",
        "layout: \n  dim: []\n  data_offset: 0\ndata: [1.0]",
        True,
        True,
        0,
        "field linear must be a geometry_msgs/Vector3, got float 0.1",  # Vector3's class not yet made
        0,
        8,
    ]


def test_ros1_packages_make_their_classes_when_first_used_and_list_them_all() -> None:
    got = _run(
        "ros1",
        """
        import json, sys
        import std_msgs.msg, geometry_msgs.msg
        before = sorted(n for n in vars(geometry_msgs.msg) if not n.startswith("_"))
        from geometry_msgs.msg import *
        print(json.dumps([before, "Twist" in vars(geometry_msgs.msg), "Inertia" in dir(geometry_msgs.msg),
                          len(std_msgs.msg.__all__), Twist is geometry_msgs.msg.Twist, "numpy" in sys.modules]))
        """,
    )
    assert got == [[], True, True, 32, True, False]


def test_ros1_a_name_a_package_lacks_stops_the_node() -> None:
    got = _run(
        "ros1",
        """
        import json
        import geometry_msgs.msg
        from _mailsim_ros.unsupported import Unsupported
        try:
            geometry_msgs.msg.Odometry
        except Unsupported as exc:
            said = str(exc)
        try:
            geometry_msgs.msg.Twst
        except AttributeError as exc:
            typo = str(exc)
        print(json.dumps([said, typo]))
        """,
    )
    assert got[0].startswith("geometry_msgs.msg.Odometry is not simulated by mailsim (mailsim simulates rospy, ")
    assert got[1].startswith("module 'geometry_msgs.msg' has no attribute 'Twst'")
