"""Summaries of a sweep's cells: success rate with its Wilson interval, wrong deliveries, times.

Pure functions over rows (dicts with the columns of :mod:`mailsim.sweep.table`). Rates are taken
over the episodes that ran to an outcome: an episode whose controller or simulation crashed (an
``error`` row) says nothing about the robot, so it is counted in ``errors`` and left out of ``n``.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import field
from typing import Any

from mailsim.frozen import frozen

__all__ = ["Z95", "CellStats", "cell_stats", "quantile", "wilson"]

Z95 = 1.959963984540054
"""The standard normal's 97.5th percentile: a two-sided 95% interval."""


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion ``successes / n`` (95% by default).

    Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or n successes.

    >>> [round(x, 4) for x in wilson(81, 100)]
    [0.7222, 0.8749]
    >>> [round(x, 4) for x in wilson(0, 10)]
    [0.0, 0.2775]
    >>> wilson(10, 10)[1]
    1.0
    >>> wilson(0, 0)
    (0.0, 1.0)
    """
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be in [0, n]; got {successes} of {n}")
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    z2 = z * z
    denom = 1 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


def quantile(values: Sequence[float], q: float) -> float:
    """The ``q`` quantile of ``values`` by linear interpolation (numpy's default method).

    >>> quantile([1.0, 2.0, 3.0, 4.0, 10.0], 0.95)
    8.8
    >>> quantile([3.0], 0.95)
    3.0
    """
    if not values:
        raise ValueError("quantile of no values")
    if not 0 <= q <= 1:
        raise ValueError(f"q must be in [0, 1]; got {q}")
    xs = sorted(values)
    pos = q * (len(xs) - 1)
    i = math.floor(pos)
    if i + 1 >= len(xs):
        return xs[-1]
    return round(xs[i] + (pos - i) * (xs[i + 1] - xs[i]), 12)


@frozen
class CellStats:
    """What one cell's episodes add up to; times are simulated seconds over successful episodes."""

    episodes: int
    """rows in the cell, errors included"""
    errors: int
    """episodes that crashed"""
    successes: int
    wrong: int
    """episodes with at least one delivery at the wrong office"""
    outcomes: dict[str, int] = field(default_factory=dict)
    sim_time_mean_s: float | None = None
    sim_time_p95_s: float | None = None
    sim_time_sd_s: float | None = None
    """the sample standard deviation of the successes' times (None under two), for intervals of the mean"""

    @property
    def n(self) -> int:
        """Episodes that ran to an outcome: the denominator of the rates."""
        return self.episodes - self.errors

    @property
    def success_rate(self) -> float | None:
        return self.successes / self.n if self.n else None

    @property
    def success_ci(self) -> tuple[float, float] | None:
        """95% Wilson interval of the success rate."""
        return wilson(self.successes, self.n) if self.n else None

    @property
    def wrong_rate(self) -> float | None:
        return self.wrong / self.n if self.n else None

    def to_json(self) -> dict[str, Any]:
        ci = self.success_ci
        return {
            "episodes": self.episodes,
            "errors": self.errors,
            "n": self.n,
            "successes": self.successes,
            "success_rate": self.success_rate,
            "success_ci95": list(ci) if ci else None,
            "wrong": self.wrong,
            "wrong_rate": self.wrong_rate,
            "sim_time_mean_s": self.sim_time_mean_s,
            "sim_time_p95_s": self.sim_time_p95_s,
            "outcomes": dict(self.outcomes),
        }


def cell_stats(rows: Iterable[Mapping[str, Any]]) -> CellStats:
    """The :class:`CellStats` of one cell's rows.

    >>> rows = [
    ...     {"outcome": "success", "success": True, "wrong": 0, "sim_time_s": 200.0, "error": ""},
    ...     {"outcome": "success", "success": True, "wrong": 0, "sim_time_s": 300.0, "error": ""},
    ...     {"outcome": "wrong_delivery", "success": False, "wrong": 1, "sim_time_s": 250.0, "error": ""},
    ...     {"outcome": "error", "success": False, "wrong": None, "sim_time_s": None, "error": "boom"},
    ... ]
    >>> s = cell_stats(rows)
    >>> s.episodes, s.errors, s.n, s.success_rate, s.wrong_rate, s.sim_time_mean_s, s.sim_time_p95_s
    (4, 1, 3, 0.6666666666666666, 0.3333333333333333, 250.0, 295.0)
    >>> s.sim_time_sd_s  # of the two successes' 200 s and 300 s
    70.710678119
    """
    episodes = errors = successes = wrong = 0
    outcomes: Counter[str] = Counter()
    times: list[float] = []
    for row in rows:
        episodes += 1
        outcomes[str(row["outcome"])] += 1
        if row["error"]:
            errors += 1
            continue
        if row["wrong"]:
            wrong += 1
        if row["success"]:
            successes += 1
            times.append(float(row["sim_time_s"]))
    return CellStats(
        episodes=episodes,
        errors=errors,
        successes=successes,
        wrong=wrong,
        outcomes=dict(sorted(outcomes.items())),
        sim_time_mean_s=round(math.fsum(times) / len(times), 9) if times else None,
        sim_time_p95_s=quantile(times, 0.95) if times else None,
        sim_time_sd_s=round(statistics.stdev(times), 9) if len(times) > 1 else None,
    )
