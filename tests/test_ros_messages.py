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
