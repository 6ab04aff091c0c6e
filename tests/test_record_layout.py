"""docs/recording/layout.json: a Foxglove / Lichtblick layout of the documented form, whose paths a recording fills.

The form checked is the layout file Foxglove and Lichtblick import and export (Lichtblick's ``LayoutData``:
``configById``, ``layout``, ``globalVariables``, ``playbackConfig``, ``userNodes``), with each panel's config as
its type declares it: the 3D panel's ``RendererConfig`` and ``CameraState``, the Plot panel's ``PlotConfig`` and
``PlotPath``, the State Transitions panel's ``StateTransitionConfig``, the Log panel's config (panel type
``RosOut``) and the Raw Messages panel's. Every message path is then resolved against a recording.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from support import ROOT
from test_record import read

from mailsim.cli.logs import event_line
from mailsim.config import apply_settings, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import run_episode
from mailsim.record import Recording, write_record
from mailsim.sim import World

LAYOUT = ROOT / "docs" / "recording" / "layout.json"
PANELS = {"3D", "Plot", "StateTransitions", "RosOut", "RawMessages"}
CAMERA_STATE = {"distance", "perspective", "phi", "target", "targetOffset", "targetOrientation", "thetaOffset"}
CAMERA_STATE |= {"fovy", "near", "far"}
PUBLISH = {"type", "poseTopic", "pointTopic", "poseEstimateTopic", "poseEstimateXDeviation"}
PUBLISH |= {"poseEstimateYDeviation", "poseEstimateThetaDeviation"}
PLOT = {
    "paths": list,
    "showLegend": bool,
    "legendDisplay": str,
    "showPlotValuesInLegend": bool,
    "showXAxisLabels": bool,
    "showYAxisLabels": bool,
    "isSynced": bool,
    "xAxisVal": str,
    "sidebarDimension": (int, float),
}
"""PlotConfig's required fields and their types"""
ONLY_WITH_A_NODE = {"/state"}
"""topics the layout shows that only a ROS node's recording has (a node's own ``state``)"""


@pytest.fixture(scope="module")
def layout() -> dict[str, Any]:
    return json.loads(LAYOUT.read_text(encoding="utf-8"))


def panels(node: Any) -> Iterator[str]:
    """The panel ids of a layout tree (a mosaic: a panel id, or a split of two)."""
    if isinstance(node, str):
        yield node
        return
    assert set(node) == {"direction", "first", "second", "splitPercentage"}
    assert node["direction"] in ("row", "column")
    assert 0 < node["splitPercentage"] < 100
    yield from panels(node["first"])
    yield from panels(node["second"])


def test_the_layout_is_a_layout_file_of_known_panels(layout: dict[str, Any]) -> None:
    assert set(layout) == {"configById", "layout", "globalVariables", "playbackConfig", "userNodes"}
    assert layout["playbackConfig"] == {"speed": 1}
    shown = list(panels(layout["layout"]))
    assert sorted(shown) == sorted(layout["configById"])  # each panel shown once, and configured
    assert {panel.split("!")[0] for panel in shown} == PANELS
    assert all(re.fullmatch(r"[A-Za-z0-9]+![a-z0-9]+", panel) for panel in shown)


def test_each_panel_s_config_has_the_fields_its_type_declares(layout: dict[str, Any]) -> None:
    for panel, config in layout["configById"].items():
        kind = panel.split("!")[0]
        if kind == "3D":
            assert set(config["cameraState"]) == CAMERA_STATE
            assert config["followMode"] in ("follow-pose", "follow-position", "follow-none")
            assert config["followTf"] == "base_footprint"  # the robot: a frame the recording's /tf has
            assert set(config["publish"]) == PUBLISH
            assert all(set(settings) == {"visible"} for settings in config["topics"].values())
            assert all(isinstance(config[k], dict) for k in ("scene", "transforms", "topics", "layers", "imageMode"))
        elif kind == "Plot":
            assert all(isinstance(config[key], kind_) for key, kind_ in PLOT.items()), panel
            assert config["legendDisplay"] in ("floating", "top", "left", "none")
            assert config["xAxisVal"] in ("timestamp", "index", "custom", "currentCustom")
            for path in config["paths"]:
                assert {"value", "enabled", "timestampMethod"} <= set(path)
                assert path["timestampMethod"] in ("receiveTime", "headerStamp")
        elif kind == "StateTransitions":
            assert isinstance(config["isSynced"], bool)
            assert all(p["timestampMethod"] in ("receiveTime", "headerStamp") for p in config["paths"])
        elif kind == "RosOut":
            assert (config["searchTerms"], config["topicToRender"]) == ([], "/rosout")
            assert isinstance(config["minLogLevel"], int)
        elif kind == "RawMessages":
            assert config["diffMethod"] in ("custom", "previous message")
            assert isinstance(config["topicPath"], str)


def message_paths(layout: dict[str, Any]) -> list[str]:
    """Every message path the layout reads (a plot's number, its reference line, is none)."""
    found = []
    for config in layout["configById"].values():
        found += [p["value"] for p in config.get("paths", []) if not re.fullmatch(r"[0-9.]+", p["value"])]
        found += [config[k] for k in ("topicPath",) if k in config]
    return found


def resolve(message: Any, fields: str) -> Any:
    """``fields`` (``.data[0]``, ``.data[:]``, ``.data``) of a decoded message."""
    value = message
    for name, index in re.findall(r"\.(\w+)|\[([0-9:]+)\]", fields):
        value = getattr(value, name) if name else (list(value) if index == ":" else value[int(index)])
    return value


def test_every_path_the_layout_reads_is_in_a_recording(galbraith: World, tmp_path: Path, layout: Any) -> None:
    config = apply_settings(galbraith.config(), [parse_setting("sim.max_time=125")])  # office 7 delivered
    recording = Recording(galbraith, config, log_line=event_line)
    run_episode(galbraith, config, [7], 1, SeedController(), observer=recording)
    stream = read(write_record(recording, tmp_path / "ep.mcap").path)
    topics = {**dict.fromkeys(ONLY_WITH_A_NODE, ""), **{t: kind for t, (kind, _) in stream.items()}}
    for config_ in layout["configById"].values():
        assert set(config_.get("topics", {})) <= set(topics)
        assert config_.get("topicToRender", "/rosout") in topics
    for path in message_paths(layout):
        topic = max((t for t in topics if path.startswith(t + ".")), key=len)
        if topic in ONLY_WITH_A_NODE:
            continue
        values = [resolve(msg, path[len(topic) :]) for _, msg in stream[topic][1]]
        assert values, path
        leaf = values[-1]
        assert isinstance(leaf, (int, float, str, list)), (path, leaf)
        if path == "/mailsim/belief.data[:]":
            assert len(leaf) == len(galbraith.spec.offices)
