"""The loop as a planner prices it: office-to-office moves, their times, and the best a robot that
knew where it was could do.

The robot stands measured at an office, facing one of the two directions. It can deliver there (if the
office is pending), drive on to the next office in its direction (travel the gap between the patches'
centres at cruising speed, then stand to measure), or turn around in place. :meth:`LoopModel.known`
is the least time to deliver everything from a known office: a shortest path over
(office, direction, pending set) states, computed for one pending set at a time (a Dijkstra search of
the 2n office-direction states, seeded by the deliveries, whose values come from the smaller sets),
memoised, so that all subsets of a K-target task cost O(2^K n log n) once per episode.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence, Set

import numpy as np

from mailsim.messages import Direction, OfficeSpot
from mailsim.plan.base import PlanningContext, Timings

__all__ = ["LoopModel"]


class LoopModel:
    """Move times along the loop and full-information values, from a planner's context.

    >>> from mailsim.plan.base import Timings
    >>> from mailsim.config import ControllerConfig
    >>> from mailsim.messages import OfficeSpot
    >>> model = LoopModel([OfficeSpot(0.0, 0.5, 0), OfficeSpot(1.0, 0.5, 1), OfficeSpot(3.0, 0.5, 0)], 4.0,
    ...                   Timings.from_config(ControllerConfig()))
    >>> model.move_time[Direction.FORWARD].tolist(), model.move_time[Direction.BACK].tolist()
    ([13.0, 23.0, 13.0], [13.0, 13.0, 23.0])
    >>> model.known({2}, Direction.FORWARD).tolist()  # from each office, heading forward, to deliver at 2
    [29.0, 35.0, 12.0]
    """

    def __init__(self, offices: Sequence[OfficeSpot], loop_length: float, timings: Timings) -> None:
        self.n = n = len(offices)
        self.timings = timings
        s = [o.s for o in offices]
        gap = [(s[(i + 1) % n] - s[i]) % loop_length or loop_length for i in range(n)]
        fwd = np.array([g / timings.speed + timings.stop for g in gap])
        self.move_time = {Direction.FORWARD: fwd, Direction.BACK: np.roll(fwd, 1)}
        """seconds from standing measured at office i to standing measured at the next one each way"""
        self._known: dict[frozenset[int], dict[Direction, np.ndarray]] = {frozenset(): _zeros(n)}

    @classmethod
    def from_context(cls, ctx: PlanningContext) -> LoopModel:
        return cls(ctx.offices, ctx.loop_length, ctx.timings)

    def next_office(self, office: int, direction: Direction) -> int:
        return (office + direction.sign) % self.n

    def known(self, pending: Set[int], direction: Direction) -> np.ndarray:
        """Least time to deliver all of ``pending`` from each office, facing ``direction``, knowing where."""
        key = frozenset(pending)
        values = self._known.get(key)
        if values is None:
            values = self._known[key] = self._solve(key)
        return values[direction]

    def _solve(self, pending: frozenset[int]) -> dict[Direction, np.ndarray]:
        n, t = self.n, self.timings
        best = {d: [math.inf] * n for d in Direction}
        heap: list[tuple[float, int, int, Direction]] = []
        for office in pending:
            rest = pending - {office}
            for d in Direction:
                value = t.deliver + float(self.known(rest, d)[office])
                heap.append((value, office, 0, d))
        heapq.heapify(heap)
        order = 1
        while heap:  # Dijkstra on reversed edges: a state's value reaches the states that lead to it
            value, office, _, d = heapq.heappop(heap)
            if value >= best[d][office]:
                continue
            best[d][office] = value
            behind = self.next_office(office, d.reverse)  # driving on from there arrives here
            heapq.heappush(heap, (value + float(self.move_time[d][behind]), behind, order, d))
            heapq.heappush(heap, (value + t.uturn, office, order + 1, d.reverse))  # turning there leads here
            order += 2
        return {d: np.array(best[d]) for d in Direction}


def _zeros(n: int) -> dict[Direction, np.ndarray]:
    return {d: np.zeros(n) for d in Direction}
