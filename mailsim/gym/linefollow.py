"""``mailsim/LineFollow-v0``: the low level, from camera topics to wheel commands.

The agent sees what the seed's line follower saw, the camera's mean RGB and the line's column, and
commands (v, w) itself; the episode is mailsim's :class:`~mailsim.episode.Episode` stepped with those
commands, so the physics, the camera and the noise are those of ``mailsim run``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mailsim.camera import CameraReading
from mailsim.config import Config
from mailsim.episode import Episode
from mailsim.gym.common import RENDER_FPS, EpisodeSeeds, Frame, Setup, office_info, settings_of
from mailsim.messages import Action

__all__ = ["LineFollowEnv"]

OPTIONS = ("map", "start", "noise", "settings", "max_time")
"""what ``reset(options=...)`` may set for one episode"""

LINE_MAX = 640
"""the camera's line index: 1-640 across the view (1 the robot's left edge), 0 when no line is seen"""


class LineFollowEnv(gym.Env[np.ndarray, np.ndarray]):
    """Follow the line around the loop, as fast as the robot can without losing it.

    Args:
        map: a bundled map's name or a map file.
        noise, settings, start, max_time: as ``mailsim run``'s flags; ``start="random"`` (the default)
            draws the start from the seed; ``max_time`` defaults to 60 simulated seconds here.
        history: how many readings the observation holds, the newest last.
        frame_skip: physics steps (of ``sim.dt``, 0.02 s) each action is held for.
        lost_penalty: reward taken off for a step that ends with no line in view off the office patches
            (which hide the line).
        render_mode: None or ``"rgb_array"``.

    Observation: ``Box(float32, (4 * history,))``, each reading ``(r, g, b, line_idx)`` with r, g, b in
    0-255 and line_idx in 0-640. Action: ``Box(-1, 1, (2,), float32)``, (v, w) as fractions of the
    Waffle Pi's limits (``robot.max_speed`` 0.26 m/s, ``robot.max_turn`` 1.82 rad/s); values outside are
    clipped. Reward: the step's progress along the line in the map's direction of travel (its office order),
    in units of the distance at top speed (so at most about 1 a step), minus ``lost_penalty`` when the line is lost.
    Terminated when the robot leaves the map; truncated at ``sim.max_time``. ``info`` holds ground truth
    for evaluation: ``s`` (arc length along the line, m), ``offset`` (signed distance from it, m, left
    positive), ``true_office`` (:data:`~mailsim.gym.common.OFF_OFFICE`, -1, on no patch), ``on_office``,
    ``t``, ``seed``, ``episode_index``: each of one type at every step, as a vector env needs.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}  # noqa: RUF012 - as gym.Env

    def __init__(
        self,
        map: str = "galbraith",
        *,
        noise: str | None = None,
        settings: Sequence[str] = (),
        start: float | str | None = "random",
        max_time: float | None = 60.0,
        history: int = 1,
        frame_skip: int = 1,
        lost_penalty: float = 1.0,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        if history < 1 or frame_skip < 1:
            raise ValueError(f"history and frame_skip must be >= 1; got {history} and {frame_skip}")
        self.render_mode = render_mode
        self.setup = Setup(
            map, noise, settings_of(settings), start, max_time, (("start", "random"), ("max_time", 60.0))
        )
        self.history, self.frame_skip, self.lost_penalty = history, frame_skip, float(lost_penalty)
        low = np.tile(np.array([0, 0, 0, 0], np.float32), history)
        high = np.tile(np.array([255, 255, 255, LINE_MAX], np.float32), history)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self._seeds = EpisodeSeeds()
        self._episode: Episode | None = None
        self._readings: deque[CameraReading] = deque(maxlen=history)
        self._frame: Frame | None = None
        self._frame_key: tuple[int, int] | None = None
        self.world, self._config = self.setup.resolve()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Place the robot; ``options`` may set ``map``, ``start``, ``noise``, ``settings``, ``max_time``."""
        super().reset(seed=seed)
        self._close_episode()
        self.world, self._config = self.setup.with_options(options, OPTIONS).resolve()
        # The task's targets do not matter here: the agent never delivers.
        self._episode = episode = Episode(
            self.world, self._config, (0,), self._seeds.next(seed), record_trajectory=False
        )
        self._readings.clear()
        self._readings.extend([episode.reading] * self.history)
        self._s, offset = self._place()
        return self._observation(), self._info(self._s, offset)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Hold (v, w) for ``frame_skip`` physics steps (fewer if the episode ends)."""
        episode = self._episode
        if episode is None:
            raise RuntimeError("call reset() before step()")
        robot = self._config.robot
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        command = Action(float(a[0]) * robot.max_speed, float(a[1]) * robot.max_turn)
        steps = 0
        while steps < self.frame_skip and not episode.done:
            episode.step(command)
            steps += 1
        self._readings.append(episode.reading)
        (s, offset), length = self._place(), self.world.spec.loop.length
        progress = (s - self._s + length / 2) % length - length / 2  # wrapped: the loop is closed
        self._s = s
        reward = progress / (robot.max_speed * self._config.sim.dt * self.frame_skip)
        if episode.reading.line_idx == 0 and episode.sim.camera_office() is None:
            reward -= self.lost_penalty
        return self._observation(), float(reward), episode.terminated, episode.truncated, self._info(s, offset)

    def render(self) -> np.ndarray | None:
        """The robot and its camera's footprint on the map, as an RGB array."""
        if self.render_mode != "rgb_array" or self._episode is None:
            return None
        if self._frame is None or self._frame_key != (id(self.world), id(self._config)):
            self._frame, self._frame_key = Frame(self.world, self._config), (id(self.world), id(self._config))
        reading = self._episode.reading
        return self._frame.draw(self._episode.sim.pose, f"t = {self._episode.t:.2f} s  line {reading.line_idx}")

    def close(self) -> None:
        """End the episode and drop the picture; safe to call twice."""
        self._close_episode()
        self._frame = None

    @property
    def episode(self) -> Episode | None:
        """The episode being stepped (None before the first reset)."""
        return self._episode

    @property
    def config(self) -> Config:
        """The config of the current episode."""
        return self._config

    def _close_episode(self) -> None:
        if self._episode is not None:
            self._episode.close()
            self._episode = None

    def _place(self) -> tuple[float, float]:
        """(arc length along the line, signed offset from it) of the axle, metres: ground truth."""
        assert self._episode is not None
        x, y, _ = self._episode.sim.pose
        s, offset, _ = self.world.spec.loop.project(x, y)
        return s, offset

    def _observation(self) -> np.ndarray:
        return np.array([(*r.rgb, r.line_idx) for r in self._readings], dtype=np.float32).reshape(-1)

    def _info(self, s: float, offset: float) -> dict[str, Any]:
        episode = self._episode
        assert episode is not None
        return {
            "s": float(s),
            "offset": float(offset),
            **office_info(self.world.spec.office_at(s, offset)),  # as sim.true_office(), without projecting again
            "t": float(episode.t),
            **self._seeds.info(),
        }
