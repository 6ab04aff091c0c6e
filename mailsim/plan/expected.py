"""Plan by expected time: the report's "minimise the expected length of the path" over a belief tree.

At every measured office the planner looks ``depth`` moves ahead. A move is driving on, or turning
around and then driving; its outcome is the colour measured at the office it reaches, one branch per
colour, weighted by the probability of measuring it under the predicted belief (the localizer's own
motion and measurement models). Delivering is allowed in the tree exactly where the controller may
deliver: at the most likely office, when it is pending and believed with at least
``controller.confidence``. A branch ends at the depth limit, when everything is delivered, or when its
probability falls below ``tolerance`` (the report's "tolerance below which probabilities are ignored");
there it is valued as the expected least time to finish of a robot that knew where it was
(:meth:`~mailsim.plan.model.LoopModel.known`, averaged over the belief). Costs are simulated seconds:
travel between patches at cruising speed, the stand at every office, U-turns and deliveries.

The planner delivers whenever it may (delivering later costs the same manoeuvre and more travel), and
otherwise picks the move of least expected time; a turn must beat driving on by ``margin`` seconds,
so that near-ties do not make it turn back and forth. The leaf values know where the robot is, so they
undervalue what new offices tell: a robot unsure between two places could shuttle between two offices
it has seen, learning nothing. So turning is considered only once the most likely office has at least
``turn_confidence`` (below it the robot drives on and sees new offices, as the loop rule does), and at
most ``max_turns`` times between two deliveries. A robot that has become lost (no office above
``lost_confidence``) while travelling back, where the report's back model (0.85 previous) rebuilds
belief slowly, turns to travel forward again.

Back over offices it measured on the way out, the robot reads the same patches again. Their colours
agree with the belief that made it turn, whether that belief is right or rests on one misread colour,
and the localizer, whose model (``localizer.p_correct``, 0.88, the rest shared by the other colours)
makes a misread rare, grows surer either way: on the seed report's loop, green-yellow-orange with the
orange misread is offices 9, 10, 0 to it (0.86), and turned back, yellow and green again take it to
0.94, so a planner going by the localizer alone delivers at the wrong office. So once the robot is
back at a place it has measured, it delivers only if a second belief over the same readings, a
:class:`WaryBelief`, also puts it at that office with at least ``controller.confidence``; otherwise it
drives on, towards offices it has not measured, which tell the places apart. The second belief's
model is the localizer's with the camera's own misreadings added
(:func:`~mailsim.plan.colours.confusions`, the palette under the configured camera noise): under the
``seed`` preset yellow and orange are mistaken for each other 9% of the time, so a yellow read as
orange stays possible until an office not read before settles it, while a green or a purple counts
as the localizer counts it. Where the camera mistakes no colour (mailsim's default noise, and
``none``) there is nothing to wait for: no second belief is kept, and the localizer decides alone.
A refused delivery gives back one turn, and a robot out of turns while travelling back turns to
travel forward, as the loop rule does. ``wary=True`` (:class:`WaryExpectedPlanner`) keeps the second
belief whatever the noise, allowing an outlier of any colour in every reading by ``1 - p_correct``;
``wary=False`` keeps none.

With M moves (2) and K colours a decision evaluates at most (M K)^depth beliefs, each O(n) for n
offices: 512 at the default depth 3 with the report's four colours, fewer once low-probability branches
are cut, and none while the robot is unsure.
"""

from __future__ import annotations

from collections.abc import Set

import numpy as np

from mailsim.config import LocalizerConfig
from mailsim.localize import likelihood, most_likely, predict, update
from mailsim.messages import Decision, Direction
from mailsim.plan.base import PlanningContext, Situation
from mailsim.plan.colours import confusions
from mailsim.plan.model import LoopModel

__all__ = ["ExpectedPlanner", "WaryBelief", "WaryExpectedPlanner"]


class WaryBelief:
    """The localizer's belief, kept again with a measurement model that allows for more misreadings.

    ``model`` is that measurement model, (K, n): P(measuring colour c | at office i). Without one, each
    reading is taken to be, with probability ``1 - p_correct``, an outlier of any colour, and
    otherwise a reading by the localizer's own model; a reading of the office's colour then has
    probability ``p_correct**2 + (1 - p_correct) / K`` (0.80 for the report's 0.88 and four colours,
    against the localizer's 0.88), so one misread colour no longer outweighs everything else. It also
    counts the places measured (each office measured is one on from the last in the direction of
    travel): :attr:`again` says whether the robot has been back at a place it had measured.

    >>> from mailsim.config import LocalizerConfig
    >>> from mailsim.localize import BayesLocalizer
    >>> colours, cfg = (0, 1, 0, 2), LocalizerConfig()
    >>> localizer, wary = BayesLocalizer(cfg, colours, 3), WaryBelief(cfg, colours, 3)
    >>> for direction, colour in [(Direction.FORWARD, 1), (Direction.FORWARD, 0), (Direction.BACK, 1)]:
    ...     belief = localizer.step(direction.value, colour)
    ...     print(belief.round(3).tolist(), wary.saw(direction, colour).round(3).tolist(), wary.again)
    [0.057, 0.83, 0.057, 0.057] [0.085, 0.745, 0.085, 0.085] False
    [0.066, 0.008, 0.922, 0.004] [0.104, 0.016, 0.868, 0.012] False
    [0.001, 0.982, 0.008, 0.009] [0.004, 0.962, 0.014, 0.02] True
    """

    def __init__(
        self,
        cfg: LocalizerConfig,
        office_colours: tuple[int, ...],
        n_colours: int,
        model: np.ndarray | None = None,
    ) -> None:
        self.cfg, self.n_colours = cfg, n_colours
        colours = np.asarray(office_colours)
        n = len(office_colours)
        if model is None:
            p = cfg.p_correct**2 + (1.0 - cfg.p_correct) / n_colours
            model = np.stack([likelihood(colours, c, p, n_colours) for c in range(n_colours)])
        self.model = model
        """(K, n): P(measuring colour c | at office i) as this belief takes it"""
        self.belief = np.full(n, 1.0 / n)
        self.place: int | None = None
        """the place measured last, counted in offices along the map's order from the first"""
        self.seen = (0, -1)
        """the places measured so far, lowest to highest: the line is travelled to and fro, so an interval"""
        self.again = False
        """whether the robot has been back at a place it had measured"""

    def saw(self, direction: Direction, colour: int) -> np.ndarray:
        """Account for measuring ``colour`` at the next office in ``direction``."""
        place = 0 if self.place is None else self.place + direction.sign
        lo, hi = self.seen
        self.again = self.again or lo <= place <= hi
        self.place, self.seen = place, ((min(lo, place), max(hi, place)) if hi >= lo else (place, place))
        self.belief = update(predict(self.belief, getattr(self.cfg, direction.value)), self.model[colour])
        return self.belief


class ExpectedPlanner:
    """Minimise the expected time to finish over a belief tree of moves and colour outcomes."""

    def __init__(
        self,
        ctx: PlanningContext,
        depth: int = 3,
        tolerance: float = 1e-3,
        margin: float = 1.0,
        turn_confidence: float = 0.75,
        max_turns: int = 2,
        lost_confidence: float = 0.5,
        wary: bool | None = None,
    ) -> None:
        self.model = LoopModel.from_context(ctx)
        self.depth, self.tolerance, self.margin = depth, tolerance, margin
        self.turn_confidence, self.max_turns, self.lost_confidence = turn_confidence, max_turns, lost_confidence
        self.turns = 0
        cfg = ctx.config
        self.confidence = cfg.controller.confidence
        n, k = len(ctx.office_colours), len(ctx.colour_names)
        colours = np.asarray(ctx.office_colours)
        wrong = (1.0 - cfg.localizer.p_correct) / (k - 1)
        self.likelihood = np.where(colours[None, :] == np.arange(k)[:, None], cfg.localizer.p_correct, wrong)
        """(K, n): P(measuring colour c | at office i)"""
        self.motion = {d: _transition(n, getattr(cfg.localizer, d.value)) for d in Direction}
        """(n, n) per direction: the localizer's prediction as a matrix, belief_next = M @ belief"""
        self.wary = self._second_opinion(ctx, wary)
        """the second opinion a delivery after a turn needs, or None: deliveries are the localizer's alone"""
        self._spared = False
        """whether a refused delivery has given back a turn since the last delivery"""
        self._asked: tuple[Direction, int, np.ndarray] | None = None

    def decide(self, situation: Situation) -> Decision:
        belief, pending, d = np.asarray(situation.belief, dtype=float), situation.pending, situation.direction
        asked = (d, situation.colour, belief)
        if self.wary is not None and not _same(self._asked, asked):
            # a new office (asked again after delivering there, the situation is the same one)
            self.wary.saw(d, situation.colour)
            self._asked = (d, situation.colour, belief.copy())
        office, p = most_likely(belief)
        if office in pending and p >= self.confidence:
            if not self._confirmed(office):
                # Sure only by counting the offices seen twice: drive on to offices that tell more, and
                # may come back here once more even if the turns are spent (rather than drive the loop).
                if not self._spared:
                    self.turns, self._spared = min(self.turns, self.max_turns - 1), True
                return Decision.drive_on()
            self.turns, self._spared = 0, False
            return Decision.deliver(office)
        if p < self.lost_confidence and d is Direction.BACK:
            # Lost while travelling back, where the report's back model (0.85 previous) rebuilds belief
            # slowly: travel forward again, as the loop rule does.
            return Decision.turn_around()
        if p < self.turn_confidence:
            return Decision.drive_on()
        if self.turns >= self.max_turns:
            # Out of turns, a planner with a second opinion travels forward, as the loop rule does: travelling
            # back, the report's back model (0.10 same) cannot tell two offices of one colour side by side apart.
            return Decision.turn_around() if self.wary is not None and d is Direction.BACK else Decision.drive_on()
        on = self._move(belief, d, pending, self.depth, 1.0)
        turned = self.model.timings.uturn + self._move(belief, d.reverse, pending, self.depth, 1.0)
        if turned + self.margin < on:
            self.turns += 1
            return Decision.turn_around()
        return Decision.drive_on()

    def _second_opinion(self, ctx: PlanningContext, wary: bool | None) -> WaryBelief | None:
        """The camera's own misreadings on top of the localizer's model (None: the camera misreads none),
        an outlier of any colour in every reading (``wary=True``), or none (``wary=False``)."""
        cfg, k = ctx.config, len(ctx.colour_names)
        if wary is not None:
            return WaryBelief(cfg.localizer, tuple(ctx.office_colours), k) if wary else None
        confused = confusions(ctx.colour_codes, cfg.camera)
        misread = confused - np.diag(np.diag(confused))  # [c, t]: reading c off a patch of colour t != c
        if not misread.any():
            return None
        colours = np.asarray(ctx.office_colours)
        model = self.likelihood + misread[:, colours]
        return WaryBelief(cfg.localizer, tuple(ctx.office_colours), k, model / model.sum(axis=0))

    def _confirmed(self, office: int) -> bool:
        """Whether the robot may deliver at ``office``: before it is back at a place it measured, when the
        localizer is sure; after, only if the wary belief puts it there with the same confidence too."""
        if self.wary is None or not self.wary.again:
            return True
        wary_office, p = most_likely(self.wary.belief)
        return wary_office == office and p >= self.confidence

    def _value(self, belief: np.ndarray, d: Direction, pending: Set[int], depth: int, weight: float) -> float:
        """Expected least time to finish, standing measured at an office with ``belief``, facing ``d``."""
        if not pending:
            return 0.0
        if depth == 0 or weight < self.tolerance:
            return float(belief @ self.model.known(pending, d))
        office, p = most_likely(belief)
        if office in pending and p >= self.confidence:
            return self.model.timings.deliver + self._value(belief, d, pending - {office}, depth, weight)
        on = self._move(belief, d, pending, depth, weight)
        if p < self.turn_confidence:
            return on
        return min(on, self.model.timings.uturn + self._move(belief, d.reverse, pending, depth, weight))

    def _move(self, belief: np.ndarray, d: Direction, pending: Set[int], depth: int, weight: float) -> float:
        """Expected time of driving on in ``d`` to the next office, then finishing from there."""
        travel = float(belief @ self.model.move_time[d])
        joint = self.likelihood * (self.motion[d] @ belief)  # (K, n): P(colour, office)
        chances = joint.sum(axis=1)
        rest = 0.0
        for colour in range(len(chances)):
            chance = float(chances[colour])
            if chance <= 0.0:
                continue
            rest += chance * self._value(joint[colour] / chance, d, pending, depth - 1, weight * chance)
        return travel + rest


class WaryExpectedPlanner(ExpectedPlanner):
    """:class:`ExpectedPlanner` that, once back at a place it measured, delivers only when a
    :class:`WaryBelief` agrees (``--planner mailsim.plan.expected:WaryExpectedPlanner``)."""

    def __init__(self, ctx: PlanningContext) -> None:
        super().__init__(ctx, wary=True)


def _same(a: tuple[Direction, int, np.ndarray] | None, b: tuple[Direction, int, np.ndarray]) -> bool:
    return a is not None and a[0] is b[0] and a[1] == b[1] and np.array_equal(a[2], b[2])


def _transition(n: int, probs: tuple[float, float, float]) -> np.ndarray:
    """The matrix of :func:`mailsim.localize.predict` with (previous, same, next) ``probs``."""
    p_prev, p_same, p_next = probs
    m = np.zeros((n, n))
    for i in range(n):
        m[(i - 1) % n, i] += p_prev
        m[i, i] += p_same
        m[(i + 1) % n, i] += p_next
    return m
