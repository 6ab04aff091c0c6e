"""Criteria judged from a grade's table: pure functions over its rows, never over wall time.

Every episode counts. An episode whose controller crashed, hung (stopped by ``ros.wall_guard``), broke the
contract or could not run at all is a failed episode with its reason, not one left out: a grade is about the
submission, and a submission that crashes has failed. (A sweep, which studies the robot, leaves them out.)
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

from mailsim.frozen import frozen
from mailsim.grade.exact import median, passes, sign_test, wilson, z_of
from mailsim.grade.rubric import Beats, Criterion, MedianTime, Success, WrongDeliveries

__all__ = ["CriterionResult", "Failure", "judge", "reason"]

Row = Mapping[str, Any]

REASON_CHARS = 240
"""The longest reason shown for a failed episode; the table's ``error`` column has it whole."""


@frozen
class Failure:
    """An episode that counts against a criterion, and why."""

    episode: int
    seed: int
    reason: str


@frozen
class CriterionResult:
    """One criterion of one test, judged."""

    criterion: Criterion
    passed: bool
    summary: str
    """the figures it was judged on, in one line: ``18/20 = 90.0% (95% CI 69.9-97.2%), needs >= 95%``"""
    failures: tuple[Failure, ...]
    """the episodes that count against it (each with its seed and reason), in episode order"""
    figures: Mapping[str, Any]
    """the same figures as numbers, for JSON"""


def reason(row: Row) -> str:
    """Why an episode did not succeed, in one line.

    >>> reason({"outcome": "timeout", "error": "", "wrong": 0, "missed": 2})
    'timed out with 2 targets not delivered'
    >>> reason({"outcome": "error", "error": "ControllerCrash: mailsim: stopped node drive: thread 'cb' ran 1 s "
    ...         "without waiting, at drive.py:9 in cb (using 0.9 s of CPU)"})
    'hung: stopped node drive: it ran 1 s (ros.wall_guard) without waiting on ROS time'
    """
    outcome = str(row["outcome"])
    if outcome == "error":
        return _crash(str(row["error"]))
    missed = row.get("missed") or 0
    wrong = row.get("wrong") or 0
    parts = []
    if wrong:
        parts.append(f"{wrong} delivered at a wrong office")
    if missed:
        parts.append(f"{missed} target{'s' if missed != 1 else ''} not delivered")
    text = {
        "wrong_delivery": "delivered at a wrong office",
        "missed": "ended with targets not delivered",
        "timeout": "timed out",
        "left_map": "left the map",
    }.get(outcome, outcome)
    if outcome == "wrong_delivery" and missed:
        text = f"{text}; {parts[-1]}"
    elif outcome in ("timeout", "missed", "left_map") and parts:
        text = f"{text} with {', '.join(parts)}"
    return text


_STOPPED = re.compile(r"mailsim: stopped node (\S+): (?:thread .*? ran|its threads .*? ran) ([\d.]+) s ")
"""The guard's report of a node it stopped (the thread, the place and the CPU it used follow)."""
_FRAME = re.compile(r'File "([^"]+)", line (\d+), in \S+')


def _crash(error: str) -> str:
    kind, _, message = error.partition(": ")
    stopped = _STOPPED.match(message) if kind == "ControllerCrash" else None
    if stopped is not None:  # which thread and where the guard found it move with the machine: not said here
        return f"hung: stopped node {stopped[1]}: it ran {stopped[2]} s (ros.wall_guard) without waiting on ROS time"
    if kind == "ControllerCrash" and message.startswith("mailsim: stopped node"):
        return _cut("hung: " + message.removeprefix("mailsim: "))
    if kind == "ControllerCrash" and "Traceback" in message:
        frames = list(_FRAME.finditer(message))
        last = frames[-1] if frames else None
        tail = message[last.end() :] if last else message
        # after the last frame: its source line, then the exception (``Name: message``, or a bare ``Name``)
        found = re.search(r"([A-Za-z_][\w.]*(?:Error|Exception|Interrupt|Exit|Warning)\b.*)$", tail)
        what = found.group(1) if found else tail.strip()
        at = f" at {last.group(1).rsplit('/', 1)[-1]}:{last.group(2)}" if last else ""
        return _cut(f"crashed{at}: {what}")
    if kind == "ControllerCrash":
        return _cut(f"crashed: {message}")
    if kind == "ContractError":
        return _cut(f"broke the contract: {message}")
    if kind in ("ControllerError", "UsageError", "ConfigError"):
        return _cut(f"cannot run: {message}")
    return _cut(f"crashed: {error}")


def _cut(text: str) -> str:
    return text if len(text) <= REASON_CHARS else text[: REASON_CHARS - 3] + "..."


def _time(row: Row) -> float:
    """The time to finish: a success's ``sim_time_s``, or never (an episode that did not succeed)."""
    return float(row["sim_time_s"]) if row["success"] is True else math.inf


def _failure(row: Row, why: str | None = None) -> Failure:
    return Failure(int(row["episode"]), int(row["seed"]), why or reason(row))


def _pct(x: float) -> str:
    return f"{x * 100:.1f}%"


def judge(criterion: Criterion, rows: Sequence[Row], baseline: Sequence[Row] | None = None) -> CriterionResult:
    """Judge ``criterion`` over a test's ``rows`` (in episode order); ``baseline``: the same test's rows of the
    baseline a ``beats`` names, on the same seeds."""
    n = len(rows)
    if isinstance(criterion, Success):
        k = sum(1 for r in rows if r["success"] is True)
        lo, hi = wilson(k, n, z_of(criterion.confidence))
        ok = passes(criterion.rule, k, n, criterion.at_least, criterion.confidence)
        level = f"{criterion.confidence:.0%}"
        bound = {"rate": "", "proven": f", lower bound {_pct(lo)}", "plausible": f", upper bound {_pct(hi)}"}
        summary = (
            f"{k}/{n} = {_pct(k / n if n else 0.0)} ({level} CI {_pct(lo)}-{_pct(hi)}){bound[criterion.rule]}, "
            f"needs >= {_pct(criterion.at_least)} ({criterion.rule})"
        )
        fails = tuple(_failure(r) for r in rows if r["success"] is not True)
        figures = {"successes": k, "episodes": n, "rate": k / n if n else None, "ci": [lo, hi]}
        return CriterionResult(criterion, ok, summary, fails, figures)
    if isinstance(criterion, WrongDeliveries):
        wrong = sum(int(r["wrong"] or 0) for r in rows)
        hit = [r for r in rows if r["wrong"]]
        summary = f"{wrong} wrong deliveries in {len(hit)} of {n} episodes, needs <= {criterion.at_most}"
        fails = tuple(_failure(r, f"{r['wrong']} delivered at a wrong office") for r in hit)
        ended = sum(1 for r in rows if r["outcome"] != "error")
        if not ended:  # no episode shows where the target delivers: no wrong delivery is not shown, but assumed
            summary = f"no episode of {n} ran to its end (each ended in an error), needs <= {criterion.at_most}"
            fails = tuple(_failure(r) for r in rows)
        ok = wrong <= criterion.at_most and ended > 0
        return CriterionResult(criterion, ok, summary, fails, {"wrong": wrong, "episodes": n, "ended": ended})
    if isinstance(criterion, MedianTime):
        times = [_time(r) for r in rows]
        mid = median(times) if times else math.inf
        ok = mid <= criterion.at_most_s
        shown = "never (most episodes did not succeed)" if math.isinf(mid) else f"{mid:.1f} s"
        summary = f"median time to finish {shown} over {n} episodes, needs <= {criterion.at_most_s:g} s"
        fails = tuple(
            _failure(r, None if r["success"] is not True else f"finished at {float(r['sim_time_s']):.1f} s")
            for r in rows
            if _time(r) > criterion.at_most_s
        )
        return CriterionResult(criterion, ok, summary, fails, {"median_s": None if math.isinf(mid) else mid})
    return _beats(criterion, rows, baseline or ())


def _beats(criterion: Beats, rows: Sequence[Row], baseline: Sequence[Row]) -> CriterionResult:
    theirs = {int(r["seed"]): r for r in baseline}
    pairs = [(r, theirs[int(r["seed"])]) for r in rows if int(r["seed"]) in theirs]
    fails: list[Failure] = []
    if criterion.by == "success":
        wins = sum(1 for a, b in pairs if a["success"] is True and b["success"] is not True)
        losses = sum(1 for a, b in pairs if a["success"] is not True and b["success"] is True)
        p = sign_test(wins, losses)
        fails = [_failure(a, f"{reason(a)}; {criterion.baseline} succeeded") for a, b in pairs
                 if a["success"] is not True and b["success"] is True]  # fmt: skip
        what = f"succeeded where {criterion.baseline} failed in {wins}, failed where it succeeded in {losses}"
        test = "McNemar's exact test"
    else:
        wins = sum(1 for a, b in pairs if _time(a) < _time(b))
        losses = sum(1 for a, b in pairs if _time(a) > _time(b))
        p = sign_test(wins, losses)
        for a, b in pairs:
            if _time(a) > _time(b):
                mine = "did not finish" if math.isinf(_time(a)) else f"{_time(a):.1f} s"
                fails.append(_failure(a, f"{mine}, {criterion.baseline} {_time(b):.1f} s"))
        what = f"faster than {criterion.baseline} in {wins} of {len(pairs)} paired episodes, slower in {losses}"
        test = "sign test"
    ok = p <= criterion.alpha
    summary = f"{what}: one-sided p = {p:.4g} ({test}), needs <= {criterion.alpha:g}"
    figures = {"pairs": len(pairs), "wins": wins, "losses": losses, "p": p}
    return CriterionResult(criterion, ok, summary, tuple(fails), figures)
