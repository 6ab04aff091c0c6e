"""The episode's observer: shown the start, every step, every event and every ROS message; changing nothing."""

from __future__ import annotations

from typing import Any

import pytest
from support import ROOT
from test_episode import comparable, configure

from mailsim.control.registry import ControllerSpec
from mailsim.control.seed import SeedController
from mailsim.episode import Episode, run_episode, step_together
from mailsim.messages import Action, CameraReading, Event, Pose
from mailsim.sim import Lockstep, World

NODE_2022 = ROOT / "examples" / "ros" / "node_2022.py"


class Watcher:
    """An observer that keeps what it is shown."""

    def __init__(self) -> None:
        self.steps: list[tuple[float, Pose, Action | None, CameraReading]] = []
        self.events: list[Event] = []
        self.messages: list[tuple[float, str, str, dict[str, Any]]] = []

    def stepped(self, t: float, pose: Pose, action: Action | None, reading: CameraReading) -> None:
        self.steps.append((t, pose, action, reading))

    def event(self, event: Event) -> None:
        self.events.append(event)

    def message(self, t: float, topic: str, type_name: str, msg: dict[str, Any]) -> None:
        self.messages.append((t, topic, type_name, msg))


def test_an_observer_is_shown_the_start_every_step_and_every_event(galbraith: World) -> None:
    config = configure(galbraith, "sim.max_time=40")
    watcher = Watcher()
    result = run_episode(galbraith, config, [7], 1, SeedController(), observer=watcher)
    assert len(watcher.steps) == result.steps + 1
    t0, pose0, action0, _ = watcher.steps[0]
    assert (t0, action0) == (0.0, None)
    assert [t for t, *_ in watcher.steps] == [k * config.sim.dt for k in range(result.steps + 1)]
    assert [tuple(pose) for _, pose, _, _ in watcher.steps] == [tuple(p) for p in result.trajectory.tolist()]
    assert pose0 == Pose(*result.trajectory[0])
    assert all(isinstance(action, Action) for _, _, action, _ in watcher.steps[1:])
    assert watcher.events == list(result.events)  # as recorded, the end last
    assert watcher.events[-1].kind == "end"
    assert watcher.messages == []  # the seed controller speaks no ROS


def test_the_controller_is_given_the_message_sink_only_when_observed(galbraith: World) -> None:
    config = configure(galbraith, "sim.max_time=1")
    assert Episode(galbraith, config, [7], 1).context.messages is None
    watcher = Watcher()
    assert Episode(galbraith, config, [7], 1, observer=watcher).context.messages == watcher.message


def test_an_observed_episode_is_the_episode_unobserved(galbraith: World) -> None:
    config = configure(galbraith, "sim.max_time=60")
    plain = run_episode(galbraith, config, [7], 3, SeedController())
    observed = run_episode(galbraith, config, [7], 3, SeedController(), observer=Watcher())
    assert comparable(observed) == comparable(plain)


def test_episodes_stepped_together_are_each_observed_as_alone(galbraith: World) -> None:
    config = configure(galbraith, "sim.max_time=8")
    alone = Watcher()
    run_episode(galbraith, config, [7], 5, SeedController(), observer=alone)
    lockstep = Lockstep(galbraith, config.sim.dt)
    watchers = [Watcher(), Watcher()]
    episodes = [
        Episode(galbraith, config, [7], seed, SeedController(), lockstep=lockstep, observer=w)
        for seed, w in zip((5, 6), watchers, strict=True)
    ]
    while not all(e.done for e in episodes):
        running = [e for e in episodes if not e.done]
        step_together(lockstep, running, [e.controller.act(e.reading, e.t) for e in running])
    assert watchers[0].steps == alone.steps
    assert watchers[1].steps != alone.steps


def test_a_ros_node_hands_what_it_receives_and_publishes_to_the_observer(galbraith: World) -> None:
    config = configure(galbraith, "sim.max_time=3")
    watcher = Watcher()
    nodes = ControllerSpec.parse(f"ros:{NODE_2022}").make()
    result = run_episode(galbraith, config, [7], 1, nodes, controller_name=f"ros:{NODE_2022}", observer=watcher)
    camera = [(t, topic, kind) for t, topic, kind, _ in watcher.messages if topic in ("/mean_img_rgb", "/line_idx")]
    rate = 8.0  # a rospy node's camera, the course's 2020-2022 rate (ros.camera_rate null)
    frames = sorted({t for t, _, _ in camera})
    assert frames[:3] == pytest.approx([0.0, 0.14, 0.26])  # each frame the first step at or after k / 8 s
    assert len(frames) == int(result.sim_time_s * rate) + (result.sim_time_s * rate % 1 > 0)
    assert {(topic, kind) for _, topic, kind in camera} == {
        ("/mean_img_rgb", "std_msgs/Float64MultiArray"),
        ("/line_idx", "std_msgs/UInt32"),
    }  # in the types node_2022.py subscribes with
    published = [(topic, kind, msg) for _, topic, kind, msg in watcher.messages if topic == "/cmd_vel"]
    assert published
    assert {kind for _, kind, _ in published} == {"geometry_msgs/Twist"}
    assert all(msg["_t"] == "geometry_msgs/Twist" and "linear" in msg for _, _, msg in published)
