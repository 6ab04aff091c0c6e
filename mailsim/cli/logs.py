"""Log lines in the spirit of the seed's ``rospy.loginfo`` output, and the run summary."""

from __future__ import annotations

import math

from mailsim.cli.common import counted
from mailsim.episode import DeliveryRecord, EpisodeResult, Event
from mailsim.ros.launch import prefixed


def event_line(event: Event) -> str | None:
    """The log line for ``event``, or None for events not worth a line."""
    d = event.data
    stamp = f"[{event.t:8.2f} s]"
    if event.kind == "detected":
        return f"{stamp} colour detected, stopping line following"
    if event.kind == "measured":
        r, g, b = d["rgb"]
        return (
            f"{stamp} measured {d['colour']:<7} ({r:5.1f}, {g:5.1f}, {b:5.1f})"
            f"  most likely office {d['office']}, p = {d['confidence']:.3f}"
        )
    if event.kind == "delivered":
        if d["believed"] is None:
            return f"{stamp} delivery manoeuvre (turned {d.get('turn', '?')} and back): mail for office {d['target']}"
        p = "?" if d["confidence"] is None else f"{d['confidence']:.3f}"
        return f"{stamp} delivering mail for office {d['target']} (believed {d['believed']}, p = {p})"
    if event.kind == "log":
        if d["node"] == "mailsim":
            return f"{stamp} mailsim: {d['text']}"
        return prefixed(str(d["text"]), d.get("process"))
    if event.kind == "turned":
        return f"{stamp} turned around: now travelling {d['direction']} along the loop"
    if event.kind == "line_lost":
        return f"{stamp} line lost: no line seen for {d['distance_m']:.2f} m driven since {d['since']:.2f} s"
    if event.kind == "end":
        return f"{stamp} episode ended: {d['outcome']}"
    return None


IMPLIED = {"timeout": "time_limit", "left_map": "left_map"}
"""The end reason an outcome implies (any other outcome implies ``done``)."""

REASONS = {
    "done": "the controller said done",
    "time_limit": "the controller never said done, so the episode ran to sim.max_time",
    "left_map": "the robot drove off the map",
}


def end_reason(result: EpisodeResult) -> str:
    """Why the episode stopped, in words, where the verdict does not already say it; else empty."""
    reason = str(result.ended)
    words = f"; {REASONS[reason]}" if reason != IMPLIED.get(str(result.outcome), "done") else ""
    if result.finish_time_s is not None and result.finish_time_s != result.sim_time_s:
        words += f"; finished at its last delivery, {result.finish_time_s:.1f} s"
    lost = [e for e in result.events if e.kind == "line_lost"]
    if lost and lost[-1].data["found_at"] is None and not result.success:
        words += f"; the line was lost at {lost[-1].t:.1f} s (last seen at {lost[-1].data['since']:.1f} s)"
    return words


def repeats(result: EpisodeResult) -> list[str]:
    """A note for each target delivered on consecutive steps: each step's deliver is one delivery."""
    notes, made, i = [], result.deliveries, 0
    while i < len(made):
        j = i
        while (
            j + 1 < len(made) and made[j + 1].target == made[i].target and made[j + 1].t < made[j].t + 1.5 * result.dt
        ):
            j += 1
        if j > i:
            notes.append(
                f"note: office {made[i].target}'s mail was delivered on {j - i + 1} consecutive steps; each step's "
                "deliver is one delivery, so send it on one step only"
            )
        i = j + 1
    return notes


VERDICTS = {
    "success": "success: all {targets} delivered at the right offices",
    "wrong_delivery": "FAILED: mail delivered at the wrong office",
    "missed": "FAILED: the controller finished with mail left",
    "timeout": "FAILED: time ran out (sim.max_time = {max_time:g} s) with mail left",
    "left_map": "FAILED: the robot drove off the map",
}
"""The summary's last line for each of :data:`~mailsim.episode.OUTCOMES`."""


def _believed(d: DeliveryRecord) -> str:
    """The believed office and its confidence, or dashes for a controller that does not say (a ROS node)."""
    if d.believed is None or d.confidence is None:
        return f"{'-':>8}  {'-':>5}"
    return f"{d.believed:>8}  {d.confidence:5.3f}"


def summary_lines(result: EpisodeResult) -> list[str]:
    """A plain-text summary: one row per target, then the verdict."""
    rows = [f"{'target':>6}  {'delivered at':>12}  {'believed':>8}  {'p':>5}  {'t (s)':>7}  result"]
    by_target = {t: [d for d in result.deliveries if d.target == t] for t in result.targets}
    for target in result.targets:
        made = by_target[target]
        if not made:
            rows.append(f"{target:>6}  {'-':>12}  {'-':>8}  {'-':>5}  {'-':>7}  missed")
        for d in made:
            office = "none" if d.office is None else str(d.office)
            verdict = "right office" if d.correct else "WRONG office"
            rows.append(f"{target:>6}  {office:>12}  {_believed(d)}  {d.t:7.2f}  {verdict}")
    for d in result.deliveries:
        if d.target not in result.targets:
            rows.append(f"{d.target:>6}  {d.office!s:>12}  {_believed(d)}  {d.t:7.2f}  not a target")
    if result.outcome == "success" and len(result.targets) == 1:
        verdict = "success: delivered at the right office"
    else:
        verdict = VERDICTS[result.outcome].format(targets=len(result.targets), max_time=result.config.sim.max_time)
    rows.extend(repeats(result))
    rows.append("")
    rows.append(
        f"{verdict}{end_reason(result)}; {_seconds(result.sim_time_s)} s simulated in {result.wall_time_s:.2f} s"
        f"{_speed(result)}, {counted(result.steps, 'step')}"
        + (f", {result.measurements_correct}/{n} colours measured right" if (n := len(result.measurements)) else "")
    )
    return rows


def _seconds(t: float) -> str:
    """Simulated seconds to a tenth, or two figures under a second (0.02 s, not 0.0 s).

    >>> _seconds(230.86), _seconds(0.02), _seconds(0.0)
    ('230.9', '0.02', '0')
    """
    return f"{t:.1f}" if t >= 0.95 else f"{t:.2g}"


def _speed(result: EpisodeResult) -> str:
    """`` (795x real time)``, two figures under ten; nothing for an episode that simulated no time or ran too
    quickly to time, whose factor would say nothing (0x, or infinite)."""
    factor = result.real_time_factor
    if not result.sim_time_s or not math.isfinite(factor):
        return ""
    return f" ({factor:,.0f}x real time)" if factor >= 10 else f" ({factor:.2g}x real time)"
