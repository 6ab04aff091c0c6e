"""``mailsim/MailDelivery-v0``: the planner's problem, one office per step.

The seed controller does the line following, office detection, measuring, Bayes localization and the
delivery manoeuvre; the agent is its planner (:class:`~mailsim.gym.agent.AgentPlanner`). One step runs
the episode from one measured office to the next (or to its end): hundreds of physics steps, all of them
mailsim's own :class:`~mailsim.episode.Episode`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mailsim.control.seed import SeedController
from mailsim.episode import Episode, EpisodeResult
from mailsim.gym.agent import AgentAction, AgentPlanner, AwaitingAction
from mailsim.gym.common import RENDER_FPS, EpisodeSeeds, Frame, Setup, office_info, settings_of
from mailsim.messages import Direction
from mailsim.plan import PlanningContext, Situation
from mailsim.task import RandomTargets, targets_of

__all__ = ["MailDeliveryEnv"]

OPTIONS = ("start", "noise", "settings", "max_time", "targets")
"""what ``reset(options=...)`` may set for one episode; the map is fixed, as it sizes the spaces"""


class MailDeliveryEnv(gym.Env[Any, np.int64]):
    """Deliver mail with the seed controller, deciding at each office: drive on, turn around or deliver.

    Args:
        map: a bundled map's name or a map file.
        targets: office ids, or a number of targets drawn from each episode's seed (default 1).
        noise, settings, start, max_time: as ``mailsim run``'s flags; ``start="random"`` (the default)
            draws the start from the seed.
        belief: observe the controller's Bayes belief over offices.
        pending: observe which targets are still to be delivered.
        flatten: observe one ``Box`` instead of a ``Dict``.
        right_bonus: reward for a right delivery.
        wrong_penalty: reward taken off for a wrong one (larger than ``sim.max_time``, so that ending an
            episode early with a wrong delivery never pays).
        render_mode: None or ``"rgb_array"``.

    Observation (``Dict``), after each measured office:

    - ``colour``: ``Box(0, 1, (K,), float32)``, the colour just measured, one-hot over the map's K colours;
    - ``direction``: ``Discrete(2)``, 0 travelling forward (the map's office order), 1 back;
    - ``belief`` (optional): ``Box(0, 1, (N,), float32)``, the belief over the N offices;
    - ``pending`` (optional): ``MultiBinary(N)``, 1 for each target still to deliver.

    ``flatten=True`` concatenates them in that order (direction one-hot) into ``Box(0, 1, float32)``.
    Action: ``Discrete(3)``, :class:`~mailsim.gym.agent.AgentAction`. Reward: minus the simulated seconds
    the step took, plus ``right_bonus`` per right delivery, minus ``wrong_penalty`` per wrong one.
    Terminated when the controller has delivered everything or the robot left the map; truncated at
    ``sim.max_time``. ``info`` holds ground truth for evaluation, not for the agent: ``true_office`` (under
    the axle; :data:`~mailsim.gym.common.OFF_OFFICE`, -1, on no patch), ``on_office``, ``t``, ``targets``,
    ``right``, ``wrong``, ``seed``, ``episode_index``, each of one type at every step as a vector env needs,
    and ``outcome`` once the episode is over.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}  # noqa: RUF012 - as gym.Env

    def __init__(
        self,
        map: str = "galbraith",
        targets: int | tuple[int, ...] = 1,
        *,
        noise: str | None = None,
        settings: tuple[str, ...] = (),
        start: float | str | None = "random",
        max_time: float | None = None,
        belief: bool = True,
        pending: bool = True,
        flatten: bool = False,
        right_bonus: float = 100.0,
        wrong_penalty: float = 1000.0,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        self.render_mode = render_mode
        self.setup = Setup(map, noise, settings_of(settings), start, max_time)
        self.targets: tuple[int, ...] | RandomTargets = targets_of(targets)
        self.world, config = self.setup.resolve()
        spec = self.world.spec
        self.n_offices, self.n_colours = len(spec.offices), len(spec.colour_names)
        self.right_bonus, self.wrong_penalty = float(right_bonus), float(wrong_penalty)
        parts: dict[str, spaces.Space[Any]] = {
            "colour": spaces.Box(0.0, 1.0, (self.n_colours,), np.float32),
            "direction": spaces.Discrete(2),
        }
        if belief:
            parts["belief"] = spaces.Box(0.0, 1.0, (self.n_offices,), np.float32)
        if pending:
            parts["pending"] = spaces.MultiBinary(self.n_offices)
        self._parts = spaces.Dict(parts)
        self.flatten = flatten
        size = 2 + self.n_colours + self.n_offices * (belief + pending)  # the direction one-hot
        self.observation_space = spaces.Box(0.0, 1.0, (size,), np.float32) if flatten else self._parts
        self.action_space = spaces.Discrete(len(AgentAction))
        self._seeds = EpisodeSeeds()
        self._episode: Episode | None = None
        self._planner = AgentPlanner()
        self._controller = SeedController(planner=lambda ctx: self._planner)
        self._frame: Frame | None = None
        self._config = config

    # --- the Gymnasium API ---

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Start an episode and run it to the first measured office.

        ``options`` may set ``start``, ``noise``, ``settings``, ``max_time`` and ``targets`` for this episode.
        """
        super().reset(seed=seed)
        self._close_episode()
        setup = self.setup.with_options({k: v for k, v in (options or {}).items() if k != "targets"}, OPTIONS)
        targets = targets_of((options or {}).get("targets", self.targets))
        world, self._config = setup.resolve()
        self._planner = AgentPlanner()
        self._episode = Episode(
            world, self._config, targets, self._seeds.next(seed), self._controller, record_trajectory=False
        )
        self._advance()
        return self._observation(), self._info()

    def step(self, action: np.int64 | int) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Carry out ``action`` at this office and run the episode to the next measured office, or its end."""
        episode = self._episode
        if episode is None:
            raise RuntimeError("call reset() before step()")
        t0, made = episode.t, len(episode.task.deliveries)
        if not episode.done:
            self._planner.action = AgentAction(int(action))
            self._advance()
        new = episode.task.deliveries[made:]
        right = sum(d.correct for d in new)
        reward = -(episode.t - t0) + self.right_bonus * right - self.wrong_penalty * (len(new) - right)
        return self._observation(), float(reward), episode.terminated, episode.truncated, self._info()

    def render(self) -> np.ndarray | None:
        """The robot on the map as an RGB array, with the time, direction and deliveries in a caption."""
        if self.render_mode != "rgb_array" or self._episode is None:
            return None
        episode = self._episode
        if self._frame is None:
            self._frame = Frame(self.world, self._config)
        task = episode.task
        caption = (
            f"t = {episode.t:.1f} s  {self._controller.direction}  delivered {len(task.delivered)}/{len(task.targets)}"
        )
        return self._frame.draw(episode.sim.pose, caption)

    def close(self) -> None:
        """End the episode (closing its controller) and drop the picture; safe to call twice."""
        self._close_episode()
        self._frame = None

    # --- the library side ---

    def result(self) -> EpisodeResult:
        """The finished episode, scored as ``mailsim run`` scores it (for evaluation).

        Raises:
            RuntimeError: no episode, or one that is not over yet.
        """
        if self._episode is None:
            raise RuntimeError("call reset() first")
        return self._episode.result()

    @property
    def episode(self) -> Episode | None:
        """The episode being stepped (None before the first reset)."""
        return self._episode

    @property
    def planning_context(self) -> PlanningContext:
        """The map's offices and the config as this episode's planner is made from them (for planners
        run as agents).

        Raises:
            RuntimeError: no episode yet.
        """
        if self._episode is None:
            raise RuntimeError("call reset() first")
        return self._episode.context

    @property
    def situation(self) -> Situation | None:
        """What the planner was last told (the belief in full precision), for planners run as agents."""
        return self._planner.situation

    def _advance(self) -> None:
        """Step the episode until the planner asks for an action, or the episode ends."""
        episode = self._episode
        assert episode is not None
        act, step = self._controller.act, episode.step
        while not episode.done:
            try:
                action = act(episode.reading, episode.t)
            except AwaitingAction:
                return
            step(action)

    def _observation(self) -> Any:
        situation = self._planner.situation
        if situation is None:  # the episode ended before the first office: nothing measured yet
            return self.observe(-1, Direction.FORWARD, None, self._controller.pending)
        return self.observe(situation.colour, situation.direction, situation.belief, self._controller.pending)

    def observe(
        self, colour: int, direction: Direction, belief: Sequence[float] | np.ndarray | None, pending: Iterable[int]
    ) -> Any:
        """The observation of the colour measured (its index; -1: none yet), the direction of travel, the
        belief (None: uniform, nothing measured) and the pending targets: a Dict of the chosen parts, or
        their concatenation as one float32 Box when flattened."""
        n = self.n_offices
        one_hot = np.zeros(self.n_colours, np.float32)
        if colour >= 0:
            one_hot[colour] = 1.0
        beliefs = np.full(n, 1.0 / n, np.float32) if belief is None else np.asarray(belief, np.float32)
        targets = np.zeros(n, np.int8)
        targets[sorted(pending)] = 1
        back = int(direction is Direction.BACK)
        if not self.flatten:
            parts: dict[str, Any] = {
                "colour": one_hot,
                "direction": np.int64(back),
                "belief": beliefs,
                "pending": targets,
            }
            return {key: parts[key] for key in self._parts}
        arrays: dict[str, np.ndarray] = {
            "colour": one_hot,
            "direction": np.eye(2, dtype=np.float32)[back],
            "belief": beliefs,
            "pending": targets.astype(np.float32),
        }
        return np.concatenate([arrays[key] for key in self._parts], dtype=np.float32)

    def _info(self) -> dict[str, Any]:
        episode = self._episode
        assert episode is not None
        task, sim = episode.task, episode.sim
        right = sum(d.correct for d in task.deliveries)
        info: dict[str, Any] = {
            **office_info(sim.true_office()),
            "t": float(sim.t),
            "targets": tuple(task.targets),
            "right": int(right),
            "wrong": len(task.deliveries) - int(right),
            **self._seeds.info(),
        }
        if episode.done:
            info["outcome"] = str(episode.result().outcome)
        return info

    def _close_episode(self) -> None:
        if self._episode is not None:
            self._episode.close()
            self._episode = None
