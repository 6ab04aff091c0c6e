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

import mailsim.ros.sim
from mailsim.ros import msggen

SIM = mailsim.ros.sim.PATH
"""the simulated ROS of the installed mailsim"""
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
from _mailsim_ros.message import checked_wire, from_wire, get, to_wire, wrong_field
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
    if checked_wire(msg) != to_wire(msg):
        problems.append(f"{name}: checked {checked_wire(msg)!r}")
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
            str(String("hi")), repr(Twist(Vector3(0.1, 0, 0), Vector3())), str(Float64MultiArray(data=[1.0])),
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


def test_ros1_a_publish_s_check_and_wire_form_in_one_pass_are_the_two_apart() -> None:
    got = _run(
        "ros1",
        """
        import json
        import numpy as np
        from std_msgs.msg import Float64MultiArray, Header, String, UInt8
        from geometry_msgs.msg import PoseWithCovariance, Twist, TwistStamped, Vector3
        from _mailsim_ros.message import checked_wire, to_wire, wrong_field
        class Mine(Vector3):  # a subclass of the field's class: the field checked as any other
            pass
        cases = [
            Twist(), Twist(Vector3(0.1, 0, 0), Vector3(0, 0, np.float64(0.2))), Twist(Mine(1.0, 2, 3), Vector3()),
            TwistStamped(), UInt8(255), UInt8(True), String(b"x"), Float64MultiArray(data=(1.0, 2)),
            Twist(linear=0.1), Twist(Vector3("a", 0, 0), Vector3()), UInt8(256), String(1),
            Float64MultiArray(data="ab"), PoseWithCovariance(covariance=[0.0] * 35), Header(stamp=1),
        ]
        same = [checked_wire(m) == (None if wrong_field(m) else to_wire(m)) for m in cases]
        print(json.dumps([[wrong_field(m), ok] for m, ok in zip(cases, same)]))
        """,
    )
    assert [same for _, same in got] == [True] * 15
    assert [problem is None for problem, _ in got] == [True] * 8 + [False] * 7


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


# ROS 2: rosidl_generator_py's classes

ROS2_EVERY_CLASS = """
import array, importlib, json
from _mailsim_ros.idl import from_wire, get, to_wire, wrong_field
from _mailsim_ros.msgdefs_ros2 import DEFINITIONS
problems = []
for name in DEFINITIONS:
    package, _, short = name.split("/")
    cls = getattr(importlib.import_module(package + ".msg"), short)
    if cls is not get(name):
        problems.append(f"{name}: another class in {package}.msg")
    msg = cls()
    if not repr(msg).startswith(f"{package}.msg.{short}(") or cls.__name__ != short:
        problems.append(f"{name}: {msg!r}")
    fields = cls.get_fields_and_field_types()
    if cls.__slots__ != ["_" + f for f in fields] + ["_check_fields"] or len(cls.SLOT_TYPES) != len(fields):
        problems.append(f"{name}: {cls.__slots__} for {fields}")
    back = from_wire(json.loads(json.dumps(to_wire(msg))))
    if type(back) is not cls or back != msg or repr(back) != repr(msg) or wrong_field(msg) is not None:
        problems.append(f"{name}: {back!r} came back for {msg!r}")
    for field, kind in fields.items():
        value = getattr(back, field)
        numeric = kind.startswith("sequence<") and kind[9:].split(",")[0].rstrip(">") in (
            "float", "double", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64")
        if numeric != isinstance(value, array.array):
            problems.append(f"{name}.{field}: {kind} received as {type(value).__name__}")
    if cls(**{f: getattr(msg, f) for f in fields}) != msg:
        problems.append(f"{name}: keyword fields")
print(json.dumps(problems))
"""


def test_ros2_every_class_constructs_compares_and_crosses_the_wire() -> None:
    assert _run("ros2", ROS2_EVERY_CLASS) == []


def test_ros2_fields_and_their_types_are_rosidl_s() -> None:
    got = _run(
        "ros2",
        """
        import json
        from std_msgs.msg import Bool, Byte, Char, ColorRGBA, Empty, Float64MultiArray, Header, String
        from geometry_msgs.msg import PoseWithCovariance
        from rcl_interfaces.msg import ParameterDescriptor
        from sensor_msgs.msg import CameraInfo, Image
        print(json.dumps([c.get_fields_and_field_types() for c in (
            Float64MultiArray, Header, PoseWithCovariance, ParameterDescriptor, Image, CameraInfo, Bool, Byte, Char,
            ColorRGBA, String, Empty)]))
        """,
    )
    assert got == [
        {"layout": "std_msgs/MultiArrayLayout", "data": "sequence<double>"},
        {"stamp": "builtin_interfaces/Time", "frame_id": "string"},
        {"pose": "geometry_msgs/Pose", "covariance": "double[36]"},
        {
            "name": "string",
            "type": "uint8",
            "description": "string",
            "additional_constraints": "string",
            "read_only": "boolean",
            "dynamic_typing": "boolean",
            "floating_point_range": "sequence<rcl_interfaces/FloatingPointRange, 1>",
            "integer_range": "sequence<rcl_interfaces/IntegerRange, 1>",
        },
        {
            "header": "std_msgs/Header",
            "height": "uint32",
            "width": "uint32",
            "encoding": "string",
            "is_bigendian": "uint8",
            "step": "uint32",
            "data": "sequence<uint8>",
        },
        {
            "header": "std_msgs/Header",
            "height": "uint32",
            "width": "uint32",
            "distortion_model": "string",
            "d": "sequence<double>",
            "k": "double[9]",
            "r": "double[9]",
            "p": "double[12]",
            "binning_x": "uint32",
            "binning_y": "uint32",
            "roi": "sensor_msgs/RegionOfInterest",
        },
        {"data": "boolean"},
        {"data": "octet"},
        {"data": "uint8"},  # ROS 2's char is a uint8
        {"r": "float", "g": "float", "b": "float", "a": "float"},
        {"data": "string"},
        {},
    ]


def test_ros2_slot_types_are_rosidl_parser_s_definitions() -> None:
    got = _run(
        "ros2",
        """
        import json
        from _mailsim_ros import idl
        from std_msgs.msg import Float64MultiArray
        from rcl_interfaces.msg import ParameterDescriptor
        from geometry_msgs.msg import PoseWithCovariance
        print(json.dumps([
            Float64MultiArray.SLOT_TYPES == (
                idl.NamespacedType(["std_msgs", "msg"], "MultiArrayLayout"),
                idl.UnboundedSequence(idl.BasicType("double")),
            ),
            PoseWithCovariance.SLOT_TYPES[1] == idl.Array(idl.BasicType("double"), 36),
            PoseWithCovariance.SLOT_TYPES[1] == idl.Array(idl.BasicType("double"), 9),
            ParameterDescriptor.SLOT_TYPES[0] == idl.UnboundedString(),
            ParameterDescriptor.SLOT_TYPES[6] == idl.BoundedSequence(
                idl.NamespacedType(["rcl_interfaces", "msg"], "FloatingPointRange"), 1),
            isinstance(ParameterDescriptor.SLOT_TYPES[6], idl.AbstractSequence),
        ]))
        """,
    )
    assert got == [True, True, False, True, True, True]


def test_ros2_repr_construction_and_equality_are_rosidl_s() -> None:
    got = _run(
        "ros2",
        """
        import json
        from std_msgs.msg import Float64MultiArray, String
        from geometry_msgs.msg import PoseWithCovariance, Quaternion, TwistStamped
        from builtin_interfaces.msg import Time
        try:
            String("x")
        except TypeError as exc:
            positional = str(exc)
        a, b = PoseWithCovariance(), PoseWithCovariance()
        b.covariance[0] = 1.0
        c = PoseWithCovariance(covariance=[1.0] * 36)
        print(json.dumps([
            repr(String(data="x")), repr(Float64MultiArray(data=[1, 2.5])), repr(Float64MultiArray()),
            repr(Time(sec=3)),
            repr(TwistStamped().twist), repr(Quaternion()), Quaternion.W__DEFAULT, positional,
            String(data="x") == String(data="x"), String(data="x") == String(data="y"), String() == "",
            a == b, a == c,  # numpy arrays compare as rosidl's __eq__ has them: unequal only where all elements differ
            type(String).__name__, String.__module__, TwistStamped.__module__, Float64MultiArray.__module__,
            String.__doc__, type(String).__doc__,
        ]))
        """,
    )
    assert got == [
        "std_msgs.msg.String(data='x')",
        "std_msgs.msg.Float64MultiArray(layout=std_msgs.msg.MultiArrayLayout(dim=[], data_offset=0), data=[1.0, 2.5])",
        "std_msgs.msg.Float64MultiArray(layout=std_msgs.msg.MultiArrayLayout(dim=[], data_offset=0), data=[])",
        "builtin_interfaces.msg.Time(sec=3, nanosec=0)",
        "geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=0.0, y=0.0, z=0.0), "
        "angular=geometry_msgs.msg.Vector3(x=0.0, y=0.0, z=0.0))",
        "geometry_msgs.msg.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)",
        1.0,
        "String.__init__() takes 1 positional argument but 2 were given",
        True,
        False,
        False,
        True,
        False,
        "Metaclass_String",
        "std_msgs.msg._string",
        "geometry_msgs.msg._twist_stamped",
        "std_msgs.msg._float64_multi_array",
        "Message class 'String'.",
        "Metaclass of message 'String'.",
    ]


def test_ros2_module_names_are_rosidl_s_camel_case_to_lower_case() -> None:
    names = [name.split("/")[2] for name in _table(msggen.Stores.ROS2_JAZZY)]
    code = f"import json\nfrom _mailsim_ros.idl import _module_name as m\nprint(json.dumps([m(n) for n in {names!r}]))"
    got = _run("ros2", code)

    def rosidl(value: str) -> str:  # rosidl_pycommon.convert_camel_case_to_lower_case_underscore
        value = re.sub("(.)([A-Z][a-z]+)", "\\1_\\2", value)
        return "_" + re.sub("([a-z0-9])([A-Z])", "\\1_\\2", value).lower()

    assert got == [rosidl(name) for name in names]
    assert {"_u_int32", "_tf_message", "_float64_multi_array"} <= set(got)


def test_ros2_constants_are_read_only_attributes_of_the_class() -> None:
    got = _run(
        "ros2",
        """
        import json
        from rcl_interfaces.msg import Log, ParameterType
        from visualization_msgs.msg import Marker
        from sensor_msgs.msg import NavSatStatus
        try:
            ParameterType.PARAMETER_DOUBLE = 9
        except AttributeError:
            refused = True
        print(json.dumps([
            ParameterType.PARAMETER_DOUBLE, ParameterType().PARAMETER_STRING_ARRAY, Log.INFO, Log.FATAL, Marker.ARROW,
            Marker.DELETEALL, NavSatStatus().status, NavSatStatus.STATUS_UNKNOWN, refused,
            ParameterType.get_fields_and_field_types(), ParameterType.__doc__.split()[:5],
        ]))
        """,
    )
    assert got == [
        3,
        9,
        20,
        50,
        0,
        3,
        -2,
        -2,
        True,
        {},
        ["Message", "class", "'ParameterType'.", "Constants:", "PARAMETER_NOT_SET"],
    ]


FIELD_CHECKS = """
import json
from std_msgs.msg import Float64MultiArray, String, UInt8
from geometry_msgs.msg import PoseWithCovariance, Twist, Vector3
results = []
def attempt(what):
    try:
        what()
        results.append("ok")
    except AssertionError as exc:
        results.append(str(exc))
def assign(msg, field, value):
    return lambda: setattr(msg, field, value)
attempt(lambda: String(foo=1))
attempt(lambda: Vector3(x=1))
attempt(assign(Twist(), "linear", 0.1))
attempt(assign(UInt8(), "data", 256))
attempt(assign(Float64MultiArray(), "data", [1, 2]))
attempt(assign(PoseWithCovariance(), "covariance", [0.0] * 9))
print(json.dumps([String().__slots__, String()._check_fields, results]))
"""


def test_ros2_field_checks_are_off_by_default() -> None:
    got = _run("ros2", FIELD_CHECKS)
    assert got == [["_data", "_check_fields"], False, ["ok", "ok", "ok", "ok", "ok", "ok"]]


def test_ros2_field_checks_on_with_the_environment_give_rosidl_s_assertions() -> None:
    got = _run("ros2", FIELD_CHECKS, env={"ROS_PYTHON_CHECK_FIELDS": "1"})
    assert got[1] is True
    assert got[2][:5] == [
        "Invalid arguments passed to constructor: foo",
        "The 'x' field must be of type 'float'",
        "The 'linear' field must be a sub message of type 'Vector3'",
        "The 'data' field must be an unsigned integer in [0, 255]",
        "The 'data' field must be a set or sequence and each value of type 'float' and each double in "
        f"[{-1.7976931348623157e308:f}, {1.7976931348623157e308:f}]",
    ]
    assert got[2][5] == (
        "The 'covariance' field must be a set or sequence with length 36 and each value of type 'float' and each "
        f"double in [{-1.7976931348623157e308:f}, {1.7976931348623157e308:f}]"
    )


def test_ros2_field_checks_follow_the_keyword_and_the_environment_as_the_package_is_imported() -> None:
    got = _run(
        "ros2",
        """
        import json, os
        import std_msgs.msg
        os.environ["ROS_PYTHON_CHECK_FIELDS"] = "1"
        import geometry_msgs.msg
        from std_msgs.msg import Float32
        from geometry_msgs.msg import Point
        def tried(what):
            try:
                what()
            except AssertionError as exc:
                return str(exc)
            return "ok"
        print(json.dumps([
            Float32()._check_fields, Point()._check_fields, tried(lambda: Float32(data=1)), tried(lambda: Point(x=1)),
            tried(lambda: Float32(data=1, check_fields=True)), tried(lambda: Point(x=1, check_fields=False)),
            tried(lambda: Float32(data=3.5e38, check_fields=True)),
        ]))
        """,
    )
    assert got == [
        False,
        True,
        "ok",
        "The 'x' field must be of type 'float'",
        "The 'data' field must be of type 'float'",
        "ok",
        "The 'data' field must be a float in [-3.402823466e+38, 3.402823466e+38]",
    ]


def test_ros2_numeric_sequences_are_arrays_and_fixed_arrays_numpy_s() -> None:
    got = _run(
        "ros2",
        """
        import array, json
        from std_msgs.msg import Float64MultiArray, UInt8MultiArray
        from sensor_msgs.msg import Image
        from geometry_msgs.msg import PoseWithCovariance
        from _mailsim_ros.idl import from_wire, to_wire
        camera = {"_t": "std_msgs/msg/Float64MultiArray", "data": [223.5, 223.5, 0.25],
                  "layout": {"_t": "std_msgs/msg/MultiArrayLayout", "dim": [], "data_offset": 0}}
        got = from_wire(camera)
        m = Float64MultiArray()
        m.data = [1, 2]
        pose = PoseWithCovariance()
        pose.covariance[35] = 2.0
        back = from_wire(json.loads(json.dumps(to_wire(pose))))
        print(json.dumps([
            repr(got.data), got.data == array.array("d", [223.5, 223.5, 0.25]), repr(m.data),
            repr(UInt8MultiArray(data=[1, 2]).data), Image().data.typecode, to_wire(got) == camera,
            type(pose.covariance).__module__, str(pose.covariance.dtype), pose.covariance.shape[0],
            type(back.covariance).__name__, float(back.covariance[35]),
        ]))
        """,
    )
    assert got == [
        "array('d', [223.5, 223.5, 0.25])",  # what a node's callback gets for the camera's colour
        True,
        "array('d', [1.0, 2.0])",
        "array('B', [1, 2])",
        "B",
        True,
        "numpy",
        "float64",
        36,
        "ndarray",
        2.0,
    ]


def test_ros2_a_received_message_has_its_fields_types() -> None:
    got = _run(
        "ros2",
        """
        import json
        from std_msgs.msg import Byte, ByteMultiArray
        from _mailsim_ros.idl import from_wire, to_wire
        vector = from_wire({"_t": "geometry_msgs/msg/Vector3", "x": 1, "y": 0.5, "z": 0})
        octets = ByteMultiArray(data=[b"\\x01", b"\\xff"])
        back = from_wire(json.loads(json.dumps(to_wire(octets))))
        print(json.dumps([
            [type(vector.x).__name__, vector.x], to_wire(Byte(data=b"\\x07")),
            repr(from_wire(to_wire(Byte(data=b"\\x07")))),
            to_wire(octets)["data"], repr(back.data), back == octets,
        ]))
        """,
    )
    assert got == [
        ["float", 1.0],
        {"_t": "std_msgs/msg/Byte", "data": 7},
        "std_msgs.msg.Byte(data=b'\\x07')",
        [1, 255],
        "[b'\\x01', b'\\xff']",
        True,
    ]


def test_ros2_a_field_rclpy_could_not_convert_is_named() -> None:
    got = _run(
        "ros2",
        """
        import json
        from geometry_msgs.msg import PoseArray, Pose, TwistStamped
        from std_msgs.msg import Bool, String
        from _mailsim_ros.idl import wrong_field
        drive = TwistStamped()
        drive.twist.linear.x = 1
        poses = PoseArray(poses=[Pose(), 3])
        print(json.dumps([
            wrong_field(drive), wrong_field(poses), wrong_field(Bool(data=1)), wrong_field(String(data=b"x")),
            wrong_field(TwistStamped()),
        ]))
        """,
    )
    assert got == [
        "field twist.linear.x must be a float, got int 1",
        "field poses[1] must be a geometry_msgs.msg.Pose, got int 3",
        "field data must be a bool, got int 1",
        "field data must be a str, got bytes b'x'",
        None,
    ]


def test_ros2_type_support_copy_and_pickle() -> None:
    got = _run(
        "ros2",
        """
        import copy, json, pickle
        from geometry_msgs.msg import PoseWithCovarianceStamped
        from std_msgs.msg import String
        from _mailsim_ros.idl import is_message_class, type_name_of
        before = type(String)._TYPE_SUPPORT
        type(String).__import_type_support__()
        pose = PoseWithCovarianceStamped()
        pose.pose.covariance[3] = 4.0
        pose.header.frame_id = "odom"
        deep = copy.deepcopy(pose)
        deep.pose.covariance[3] = 5.0
        again = pickle.loads(pickle.dumps(pose))
        print(json.dumps([
            before, type(String)._TYPE_SUPPORT, hasattr(String(), "_TYPE_SUPPORT"), is_message_class(String),
            is_message_class(String()), is_message_class(str), type_name_of(PoseWithCovarianceStamped),
            float(pose.pose.covariance[3]), again.header.frame_id, float(again.pose.covariance[3]),
            copy.copy(pose).pose is pose.pose,
        ]))
        """,
    )
    assert got == [
        None,
        "std_msgs/msg/String",
        False,
        True,
        False,
        False,
        "geometry_msgs/msg/PoseWithCovarianceStamped",
        4.0,
        "odom",
        4.0,
        True,
    ]


def test_ros2_packages_make_their_classes_when_first_used() -> None:
    got = _run(
        "ros2",
        """
        import json, sys
        import std_msgs.msg, sensor_msgs.msg
        from _mailsim_ros.unsupported import Unsupported
        made = sorted(n for n in vars(std_msgs.msg) if not n.startswith("_"))
        from std_msgs.msg import String
        try:
            std_msgs.msg.Time  # ROS 1's, not ROS 2's
        except Unsupported as exc:
            said = str(exc)
        try:
            std_msgs.msg.Strng
        except AttributeError as exc:
            typo = str(exc)
        print(json.dumps([made, sorted(n for n in vars(std_msgs.msg) if not n.startswith("_")), said, typo,
                          "Image" in dir(sensor_msgs.msg), "numpy" in sys.modules]))
        """,
    )
    assert got[:2] == [[], ["String"]]
    assert got[2].startswith("std_msgs.msg.Time is not simulated by mailsim (mailsim simulates rclpy, std_msgs, ")
    assert got[3].startswith("module 'std_msgs.msg' has no attribute 'Strng'")
    assert got[4:] == [True, False]  # numpy waits for a class with a numeric fixed-size array


def test_ros2_a_class_with_a_numeric_array_needs_numpy(tmp_path: Path) -> None:
    (tmp_path / "numpy.py").write_text("raise ImportError('no numpy here')\n", encoding="utf-8")
    got = _run(
        "ros2",
        """
        import json
        from std_msgs.msg import Float64MultiArray
        from nav_msgs.msg import Odometry  # its own fields are not numpy's: its pose's covariance is
        Float64MultiArray(data=[1.0])
        try:
            Odometry()
        except ModuleNotFoundError as exc:
            print(json.dumps([exc.name, str(exc)]))
        """,
        path=(tmp_path,),
    )
    assert got == [
        "numpy",
        "No module named 'numpy': geometry_msgs.msg.PoseWithCovariance holds a numeric fixed-size array, which "
        "rosidl's classes keep in numpy arrays; install numpy for the node's Python",
    ]


@pytest.mark.parametrize("package", ROS2_PACKAGES)
def test_ros2_each_package_has_a_module_on_the_node_s_path(package: str) -> None:
    assert (SIM / "ros2" / package / "__init__.py").is_file()
    assert "_package(__name__, globals())" in (SIM / "ros2" / package / "msg" / "__init__.py").read_text(
        encoding="utf-8"
    )
