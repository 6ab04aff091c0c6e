"""``mailsim/MailDeliverySurrogate-v0``: ``MailDelivery-v0`` replayed from outcomes sampled in the full simulation.

One step of ``MailDelivery-v0`` costs hundreds of physics steps; a learner that needs tens of thousands of
episodes cannot afford them. The surrogate keeps the same spaces, rewards, ends and ``info``, and replaces
the physics between two decisions by a draw from a table of what the full simulation did from the same
place (:class:`Transitions`):

- **a move** (drive on, or turn around and drive on) from office ``o`` travelling ``d``: the physics steps
  the full simulation took to the next decision, the true office there (or none: a patch measured off an
  office), and the colour the seed controller measured there;
- **a delivery** at office ``o``: the steps of the delivery manoeuvre;
- **a start**: the steps from a random start to the first measured office, that office and its colour.

The belief is then the seed controller's own Bayes filter (:class:`~mailsim.localize.BayesLocalizer`, the
config's models) fed the drawn colours and moves, so the agent sees what it would see in the full
simulation, as far as one decision's outcome depends only on the office, the direction and the action.
What that leaves out (where on the patch the robot stopped, the line follower's swing) is what the
fidelity figures in docs/gym.md measure. The table for Galbraith at ``default`` noise ships with mailsim;
:func:`sample_transitions` makes one for any map and noise from full-simulation episodes.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from mailsim.config import check_value, lookup
from mailsim.episode import Episode, draw_targets
from mailsim.errors import MailsimError, UsageError
from mailsim.frozen import frozen
from mailsim.gym.agent import AgentAction
from mailsim.gym.common import OFF_OFFICE, office_info, world
from mailsim.gym.delivery import MailDeliveryEnv
from mailsim.localize import BayesLocalizer
from mailsim.messages import Direction, Outcome
from mailsim.plan import PlanningContext, Situation
from mailsim.rng import SeedLike, stream
from mailsim.task import targets_of
from mailsim.world.mapspec import MapSpec

__all__ = [
    "OFF_OFFICE",
    "SurrogateDeliveryEnv",
    "Transition",
    "Transitions",
    "bundled_transitions",
    "sample_transitions",
]

ENDED = -2
"""the office of an outcome in which the episode ended before the next decision (the robot left the map)"""

_MIX = (0.70, 0.25, 0.05)
"""the sampling policy's chances of drive on, turn around, deliver: mostly moves, so that an episode
yields many of them before its delivery ends it"""


@frozen
class Transition:
    """What the full simulation did between one decision and the next."""

    steps: int
    """physics steps (of ``sim.dt``) the step took"""
    office: int
    """the true office at the next decision; :data:`OFF_OFFICE` or :data:`ENDED`"""
    colour: int
    """the palette index the seed controller measured there (-1 with :data:`ENDED`)"""


Key = tuple[int, int, int]
"""(true office at the decision or OFF_OFFICE, direction 0 forward / 1 back, action)"""


@dataclass
class Transitions:
    """The table a surrogate replays: outcomes of the full simulation, by where they started.

    ``moves[(office, direction, action)]`` holds the outcomes of ``DRIVE_ON`` and ``TURN_AROUND`` (after
    which the direction is the other one), ``moves[(office, direction, DELIVER)]`` the delivery manoeuvre's.
    """

    map: str
    noise: str | None
    dt: float
    """seconds of one physics step"""
    n_offices: int
    n_colours: int
    layout: str | None = None
    """:func:`layout` of the map the outcomes were recorded on (None in a table saved without it: then the
    layout of :attr:`map`, if that names a map that can be loaded)"""
    starts: list[Transition] = field(default_factory=list)
    moves: dict[Key, list[Transition]] = field(default_factory=dict)
    source: dict[str, Any] = field(default_factory=dict)
    """how the table was made: episodes, seed, sampling mix"""

    def made_on(self) -> str | None:
        """The :func:`layout` of the map the outcomes were recorded on, or None when it cannot be known."""
        if self.layout is not None:
            return self.layout
        try:
            return layout(world(self.map).spec)  # (the environments' own loader: loaded once a process)
        except MailsimError:  # a map file that has moved or gone: only its office and colour counts are known
            return None

    def add(self, key: Key, outcome: Transition) -> None:
        self.moves.setdefault(key, []).append(outcome)

    def draw(self, rng: np.random.Generator, key: Key) -> Transition:
        """One of the outcomes recorded from ``key``; when ``key`` was never seen (a rare start, such as a
        measurement off every office), from the same office and action in the other direction, and for a
        delivery from any office.

        Raises:
            UsageError: nothing recorded from that office for that action either.
        """
        options = self.moves.get(key) or self.moves.get((key[0], 1 - key[1], key[2]))
        if not options and key[2] == AgentAction.DELIVER:  # the manoeuvre is the same at every office
            options = [o for k, os in self.moves.items() if k[2] == AgentAction.DELIVER for o in os]
        if not options:
            raise UsageError(
                f"the surrogate's table has no outcome from office {key[0]}, action {key[2]}", param="outcomes"
            )
        return options[int(rng.integers(len(options)))]

    # --- figures of the table itself (compared with the full simulation in docs/gym.md) ---

    def colour_correct(self, office_colours: tuple[int, ...]) -> float:
        """The fraction of measurements (starts and moves) on an office that read that office's colour."""
        moved = [o for k, os in self.moves.items() if k[2] != AgentAction.DELIVER for o in os]
        on = [o for o in self.starts + moved if o.office >= 0]
        return sum(office_colours[o.office] == o.colour for o in on) / max(1, len(on))

    def mean_seconds(self, action: AgentAction) -> float:
        """The mean simulated seconds of ``action``'s outcomes (episodes that ended mid-step left out)."""
        steps = [o.steps for k, os in self.moves.items() if k[2] == action for o in os if o.office != ENDED]
        return float(np.mean(steps)) * self.dt if steps else float("nan")

    def count(self, action: AgentAction | None = None) -> int:
        """How many outcomes the table holds (of ``action``; starts when None)."""
        if action is None:
            return len(self.starts)
        return sum(len(os) for k, os in self.moves.items() if k[2] == action)

    # --- files ---

    def to_json(self) -> dict[str, Any]:
        rows = [[*key, o.steps, o.office, o.colour] for key, os in sorted(self.moves.items()) for o in os]
        return {
            "map": self.map,
            "noise": self.noise,
            "dt": self.dt,
            "n_offices": self.n_offices,
            "n_colours": self.n_colours,
            "layout": self.layout,
            "source": self.source,
            "starts": [[o.steps, o.office, o.colour] for o in self.starts],
            "moves_columns": ["office", "direction", "action", "steps", "next_office", "colour"],
            "moves": rows,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Transitions:
        table = cls(data["map"], data["noise"], float(data["dt"]), int(data["n_offices"]), int(data["n_colours"]))
        table.layout = data.get("layout")
        table.source = dict(data.get("source", {}))
        table.starts = [Transition(int(s), int(o), int(c)) for s, o, c in data["starts"]]
        for office, direction, action, steps, nxt, colour in data["moves"]:
            table.add((int(office), int(direction), int(action)), Transition(int(steps), int(nxt), int(colour)))
        return table

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_json(), separators=(",", ":")) + "\n", encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> Transitions:
        return cls.from_json(json.loads(Path(path).read_text(encoding="utf-8")))


def layout(spec: MapSpec) -> str:
    """A digest of what of a map a table's outcomes depend on: its loop, its patches and their colours, not its
    name or file. Two maps with the same number of offices and colours can still lay them out differently."""
    parts = (spec.path, spec.doors, spec.line_width, spec.corner_radius, spec.line_colour, spec.floor,
             tuple(spec.palette.items()), spec.offices)  # fmt: skip
    return hashlib.sha256(repr(parts).encode("utf-8")).hexdigest()[:20]


def bundled_transitions() -> Transitions:
    """The table shipped with mailsim: Galbraith, ``default`` noise (how it was made: its ``source``)."""
    text = resources.files("mailsim.gym").joinpath("data/galbraith-default.json").read_text(encoding="utf-8")
    return Transitions.from_json(json.loads(text))


def sample_transitions(
    episodes: int, seed: SeedLike, *, map: str = "galbraith", noise: str | None = "default"
) -> Transitions:
    """A table from ``episodes`` full-simulation episodes of ``MailDelivery-v0`` (one random target, random
    starts), the episodes seeded as ``reset(seed=seed)`` and the resets after it give them, acting at
    random (mostly moving: :data:`_MIX`) with draws from ``seed``'s ``surrogate`` stream.

    Each episode gives one start and one outcome per decision (a delivery ends it). Minutes of work for
    a few hundred episodes: the physics of every step is simulated.
    """
    env = MailDeliveryEnv(map, targets=1, noise=noise)
    rng = stream(seed, "surrogate")
    table = Transitions(str(map), noise, env._config.sim.dt, env.n_offices, env.n_colours, layout(env.world.spec))
    table.source = {"episodes": episodes, "seed": int(seed) if isinstance(seed, int) else None, "mix": list(_MIX)}
    dt = table.dt

    def here(obs: Any, info: Mapping[str, Any]) -> tuple[int, int]:
        colour = int(np.argmax(obs["colour"])) if obs["colour"].any() else -1
        return int(info["true_office"]), colour  # OFF_OFFICE off every patch

    for k in range(episodes):
        obs, info = env.reset(seed=seed if k == 0 else None)  # type: ignore[arg-type]
        office, colour = here(obs, info)
        if not obs["colour"].any():  # ended before any office: nothing to learn from
            continue
        table.starts.append(Transition(round(info["t"] / dt), office, colour))
        done = False
        while not done:
            direction = int(obs["direction"])
            action = int(rng.choice(3, p=_MIX))
            t0 = info["t"]
            obs, _, terminated, truncated, info = env.step(action)
            steps = round((info["t"] - t0) / dt)
            done = terminated or truncated
            if truncated:  # the clock, not the outcome, ended this step: not a sample of the step
                break
            if action == AgentAction.DELIVER:
                table.add((office, direction, action), Transition(steps, office, colour))
                continue
            if terminated:  # ended mid-move: the robot left the map
                table.add((office, direction, action), Transition(steps, ENDED, -1))
                break
            nxt, colour = here(obs, info)
            table.add((office, direction, action), Transition(steps, nxt, colour))
            office = nxt
    env.close()
    return table


class SurrogateDeliveryEnv(MailDeliveryEnv):
    """``MailDelivery-v0``'s task, spaces and rewards, each step drawn from an :class:`Transitions` table.

    Args:
        outcomes: the table (default: the bundled Galbraith ``default`` table); a path to a saved one.
        everything else: as :class:`~mailsim.gym.delivery.MailDeliveryEnv` (``map`` must be the table's;
            ``noise`` is the table's, as the noise was simulated when it was sampled).

    ``reset(seed=s)`` draws the targets as ``MailDelivery-v0`` does for ``s`` (the same targets) and the
    start and every outcome from ``s``'s ``surrogate`` stream. ``info`` holds the same keys;
    ``true_office`` is the table's (:data:`OFF_OFFICE` off every office). ``render()`` returns None.
    """

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": MailDeliveryEnv.metadata["render_fps"]}  # noqa: RUF012

    def __init__(
        self,
        map: str = "galbraith",
        targets: int | tuple[int, ...] = 1,
        *,
        outcomes: Transitions | str | Path | None = None,
        **kwargs: Any,
    ) -> None:
        table = bundled_transitions() if outcomes is None else outcomes
        self.outcomes = table if isinstance(table, Transitions) else Transitions.load(table)
        if kwargs.get("render_mode") is not None:
            raise ValueError("the surrogate draws no pictures: render_mode must be None")
        kwargs.setdefault("noise", self.outcomes.noise)
        super().__init__(map, targets, **kwargs)
        spec = self.world.spec
        counts = (self.n_offices, self.n_colours) == (self.outcomes.n_offices, self.outcomes.n_colours)
        made_on = self.outcomes.made_on()
        if not counts or made_on not in (None, layout(spec)):
            what = "other offices" if not counts else "its offices laid out or coloured otherwise"
            raise UsageError(
                f"the outcomes table is for map {self.outcomes.map!r} ({self.outcomes.n_offices} offices, "
                f"{self.outcomes.n_colours} colours); map {map!r} has {what}: record a table on it with "
                "sample_transitions",
                param="map",
            )
        self._office_colours = tuple(spec.office_colours)
        self._sur: _State | None = None
        self._context: PlanningContext | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Start an episode at a drawn first office. ``options`` may set ``targets`` and ``max_time``."""
        gym.Env.reset(self, seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"targets", "max_time"}
        if unknown:
            raise UsageError(f"unknown option {sorted(unknown)[0]!r}; expected targets or max_time", param="options")
        targets = targets_of(options.get("targets", self.targets))
        max_time = self._config.sim.max_time
        if "max_time" in options:  # checked as the full environment's is, by the key's own rule
            max_time = float(check_value(lookup("sim.max_time", "max_time"), options["max_time"], "max_time"))
        episode_seed = self._seeds.next(seed)
        state = _State(
            rng=stream(episode_seed, "surrogate"),
            localizer=BayesLocalizer(self._config.localizer, self._office_colours, self.n_colours),
            targets=draw_targets(self.world, targets, episode_seed),
            max_time=max_time,
        )
        state.pending = set(state.targets)
        self._sur = state
        start = self.outcomes.starts[int(state.rng.integers(len(self.outcomes.starts)))]
        if self._clock(start.steps):
            self._arrive(start)
        return self._observation(), self._info()

    def step(self, action: np.int64 | int) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        state = self._sur
        if state is None:
            raise RuntimeError("call reset() before step()")
        if state.done:
            return self._observation(), 0.0, state.terminated, state.truncated, self._info()
        act = AgentAction(int(action))
        t0, right0, wrong0 = state.t, state.right, state.wrong
        key = (state.place, int(state.direction is Direction.BACK), int(act))
        outcome = self.outcomes.draw(state.rng, key)
        if act is AgentAction.DELIVER:
            belief = state.localizer.belief
            target = max(sorted(state.pending), key=lambda office: belief[office])
            if self._clock(outcome.steps):
                state.pending.discard(target)
                if state.office == target:
                    state.right += 1
                else:
                    state.wrong += 1
                state.terminated = not state.pending
        else:
            if act is AgentAction.TURN_AROUND:
                state.direction = state.direction.reverse
            if self._clock(outcome.steps):
                self._arrive(outcome)
        right, wrong = state.right - right0, state.wrong - wrong0
        reward = -(state.t - t0) + self.right_bonus * right - self.wrong_penalty * wrong
        return self._observation(), float(reward), state.terminated, state.truncated, self._info()

    def render(self) -> None:
        return None

    def close(self) -> None:
        self._sur = None

    def result(self) -> Any:
        raise RuntimeError("the surrogate simulates no episode to report; see info['outcome']")

    @property
    def situation(self) -> Situation | None:
        """What the seed controller's planner would be told here (None before the first reset)."""
        state = self._sur
        if state is None or state.belief is None:
            return None
        return Situation(state.belief.copy(), set(state.pending), state.direction, state.t, state.colour)

    @property
    def planning_context(self) -> PlanningContext:
        """The map's offices and the config, as a planner is made from them."""
        if self._context is None:  # one episode's context, made once: it depends on the map and config only
            probe = Episode(self.world, self._config, (0,), 0, record_trajectory=False)
            self._context = probe.context
            probe.close()
        return self._context

    # --- the replay ---

    def _clock(self, steps: int) -> bool:
        """Advance the clock by ``steps``; False (and truncated) if the time limit falls first."""
        state = self._sur
        assert state is not None
        t = state.t + steps * self.outcomes.dt
        if t > state.max_time:
            state.t, state.truncated = state.max_time, True
            return False
        state.t = t
        return True

    def _arrive(self, outcome: Transition) -> None:
        """Measure at the outcome's office, as the seed controller does: predict by the move, update.

        A measurement off every office patch (the robot stopped with its axle short of or past the patch)
        is placed at the office it was driving to (the neighbour in the direction of travel; after a start,
        one of the offices of the colour measured, drawn), so that the next step draws from there; a
        delivery there is wrong, as the full simulation scores it.
        """
        state = self._sur
        assert state is not None
        if outcome.office == ENDED:
            state.terminated = True
            return
        state.office, state.colour = outcome.office, outcome.colour
        if outcome.office >= 0:
            state.place = outcome.office
        elif state.place >= 0:
            state.place = (state.place + state.direction.sign) % self.n_offices
        else:
            alike = [i for i, c in enumerate(self._office_colours) if c == outcome.colour]
            alike = alike or list(range(self.n_offices))
            state.place = alike[int(state.rng.integers(len(alike)))]
        state.belief = state.localizer.step(state.direction.value, outcome.colour)

    def _observation(self) -> Any:
        state = self._sur
        assert state is not None
        return self.observe(state.colour, state.direction, state.belief, state.pending)

    def _info(self) -> dict[str, Any]:
        state = self._sur
        assert state is not None
        info: dict[str, Any] = {
            **office_info(None if state.office < 0 else state.office),
            "t": float(state.t),
            "targets": tuple(state.targets),
            "right": int(state.right),
            "wrong": int(state.wrong),
            **self._seeds.info(),
        }
        if state.done:
            info["outcome"] = state.outcome
        return info


@dataclass
class _State:
    """One surrogate episode."""

    rng: np.random.Generator
    localizer: BayesLocalizer
    targets: tuple[int, ...]
    max_time: float
    t: float = 0.0
    office: int = OFF_OFFICE
    """the true office (as the table recorded it), or OFF_OFFICE"""
    place: int = OFF_OFFICE
    """the office whose outcomes the next step draws from: the true office, or the one nearest by"""
    colour: int = -1
    direction: Direction = Direction.FORWARD
    belief: np.ndarray | None = None
    pending: set[int] = field(default_factory=set)
    right: int = 0
    wrong: int = 0
    terminated: bool = False
    truncated: bool = False

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated

    @property
    def outcome(self) -> str:
        """As ``mailsim run`` names it (:meth:`mailsim.task.DeliveryTask.outcome`'s order)."""
        if self.wrong:
            return str(Outcome.WRONG_DELIVERY)
        if not self.pending:
            return str(Outcome.SUCCESS)
        return str(Outcome.LEFT_MAP if self.terminated else Outcome.TIMEOUT)
