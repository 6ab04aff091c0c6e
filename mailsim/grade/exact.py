"""Exact binomial figures for grading rules, from the standard library alone (``math.comb``, ``fractions``).

A grade's claims are about a node's true success rate from a few dozen episodes, where normal approximations
are off by more than the margins being judged. Everything here is an exact sum of binomial terms, done in
rational arithmetic and rounded once at the end, so that a verdict does not hang on floating-point error.

>>> float(binomial_tail(18, 20, "0.8"))  # a node that succeeds 80% of the time passes "18 of 20"
0.2060847189484739
>>> sign_test(7, 0)  # 7 discordant pairs, all one way: one-sided p = 1/128
0.0078125
>>> episodes_to_show(0.9)  # a flawless run's Wilson lower bound reaches 90% from 35 episodes on
35
"""

from __future__ import annotations

import math
from fractions import Fraction

from mailsim.sweep.stats import Z95, wilson

__all__ = ["binomial_tail", "episodes_to_show", "median", "pass_chance", "passing_successes", "sign_test", "wilson"]

Rational = Fraction | int | str


def _rational(p: Rational | float) -> Fraction:
    """``p`` as an exact fraction: a float is read as the decimal it prints as (0.8 is 4/5, not its binary value)."""
    if isinstance(p, float):
        return Fraction(repr(p))
    return Fraction(p)


def binomial_tail(k: int, n: int, p: Rational | float) -> Fraction:
    """P(X >= k) for X ~ Binomial(n, p), exactly.

    >>> binomial_tail(0, 5, "0.3"), binomial_tail(6, 5, "0.3")
    (Fraction(1, 1), Fraction(0, 1))
    >>> binomial_tail(2, 2, Fraction(1, 2))
    Fraction(1, 4)
    """
    if n < 0:
        raise ValueError(f"n must be >= 0; got {n}")
    q = _rational(p)
    if not 0 <= q <= 1:
        raise ValueError(f"p must be in [0, 1]; got {p}")
    k = max(k, 0)
    return sum((math.comb(n, i) * q**i * (1 - q) ** (n - i) for i in range(k, n + 1)), Fraction(0))


def sign_test(wins: int, losses: int) -> float:
    """One-sided p-value that ``wins`` of ``wins + losses`` untied pairs favour one side by chance alone: P(X >=
    wins) for X ~ Binomial(wins + losses, 1/2). McNemar's exact test is this on the discordant pairs (one side
    succeeded, the other failed); the sign test on times is this on the pairs whose times differ.

    >>> sign_test(0, 0)  # no evidence either way
    1.0
    >>> sign_test(3, 1)  # (1 + 4) / 16
    0.3125
    """
    n = wins + losses
    return float(Fraction(sum(math.comb(n, i) for i in range(wins, n + 1)), 2**n))


def passing_successes(rule: str, p: float, n: int, confidence: float = 0.95) -> int | None:
    """The fewest successes of ``n`` episodes that pass "success rate >= ``p``" under ``rule`` (None: none do).

    >>> [passing_successes(rule, 0.9, 20) for rule in ("rate", "proven", "plausible")]
    [18, None, 16]
    """
    for k in range(n + 1):
        if passes(rule, k, n, p, confidence):
            return k
    return None


def passes(rule: str, k: int, n: int, p: float, confidence: float = 0.95) -> bool:
    """Whether ``k`` successes of ``n`` pass "success rate >= ``p``" under ``rule``:

    - ``rate``: k/n >= p;
    - ``proven``: the Wilson interval's lower bound >= p (the rate is shown to be at least p);
    - ``plausible``: the upper bound >= p (fail only when the rate is shown to be below p).
    """
    if rule == "rate":
        return n > 0 and Fraction(k, n) >= _rational(p)
    lo, hi = wilson(k, n, z_of(confidence))
    if rule == "proven":
        return n > 0 and lo >= p
    if rule == "plausible":
        return hi >= p
    raise ValueError(f"unknown rule {rule!r}")


def z_of(confidence: float) -> float:
    """The two-sided interval's normal quantile for ``confidence`` (1.96 for 95%)."""
    if confidence == 0.95:
        return Z95
    from statistics import NormalDist

    return NormalDist().inv_cdf(0.5 + confidence / 2)


def pass_chance(rule: str, p: float, n: int, true_rate: Rational | float, confidence: float = 0.95) -> Fraction:
    """The chance that a node whose true success rate is ``true_rate`` passes the rule in ``n`` episodes.

    >>> float(pass_chance("rate", 0.9, 20, "0.8"))
    0.2060847189484739
    """
    k = passing_successes(rule, p, n, confidence)
    return Fraction(0) if k is None else binomial_tail(k, n, true_rate)


def episodes_to_show(p: float, confidence: float = 0.95, limit: int = 100_000) -> int | None:
    """The fewest episodes whose flawless run passes ``proven`` at ``p``: the Wilson lower bound of n of n is
    n / (n + z²), so n >= z² p / (1 - p)."""
    z2 = z_of(confidence) ** 2
    n = max(1, math.ceil(z2 * p / (1 - p))) if p < 1 else None
    while n is not None and n <= limit:
        if passes("proven", n, n, p, confidence):
            return n
        n += 1
    return None


def median(values: list[float]) -> float:
    """The median; ``math.inf`` among the values counts as longer than any time (an episode that never finished).

    >>> median([3.0, 1.0, 2.0]), median([1.0, 2.0, math.inf, math.inf]), median([1.0, 3.0])
    (2.0, inf, 2.0)
    """
    if not values:
        raise ValueError("median of no values")
    xs = sorted(values)
    mid = len(xs) // 2
    if len(xs) % 2:
        return xs[mid]
    a, b = xs[mid - 1], xs[mid]
    return math.inf if math.isinf(b) else (a + b) / 2
