"""``--plot``: against each varied key, the success rate (95% Wilson intervals) and, below it, the time to
finish (the mean over the successes, with its 95% interval): what a noise sweep and a planner race compare.

One column of two panels per varied key (one column in all for a sweep without ``--vary``). In a grid of
two keys each panel draws one series per value of the other key. In a grid of three or more, each panel
**marginalises** over the others: the point at ``camera.rgb_noise = 4`` pools every episode of every
cell with that value, whatever the other keys were, and its interval is the Wilson interval of the
pooled counts. Numeric values are lines on a numeric axis; others (planners, ``random``, probability
triples) are bars side by side, one per series. Episodes that crashed are left out of the rates, as in the
summary, and said on the panel: a point whose episodes all crashed is a red cross at the foot of the axis.

matplotlib is the optional extra ``mailsim[plot]``; it is imported only here, with the Agg backend.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from mailsim.errors import OutputError, param
from mailsim.files import save_atomic
from mailsim.frozen import frozen
from mailsim.sweep.grid import Grid, format_value
from mailsim.sweep.stats import Z95, CellStats, wilson

__all__ = ["Point", "check_plot", "marginal", "plot_sweep", "series"]


@frozen
class Point:
    """The episodes of one value of a key (pooled over the other keys, or of one cell): what a panel draws."""

    value: Any
    successes: int
    n: int
    """episodes that ran to an outcome: the denominator of the rate"""
    errors: int = 0
    """episodes that crashed"""
    time_mean_s: float | None = None
    """the mean time to finish over the successes"""
    time_ci_s: float | None = None
    """the half-width of its 95% interval (normal), None under two successes"""

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else math.nan


Points = list[Point]


def check_plot() -> None:
    """Refuse ``--plot`` early when matplotlib is not installed."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise OutputError(
            f"{param('plot')}: needs matplotlib, which is not installed; pip install 'mailsim[plot]'"
        ) from None


def pooled(value: Any, cells: Sequence[CellStats]) -> Point:
    """The :class:`Point` of ``cells`` together: counts summed, the successes' times pooled exactly.

    >>> a = CellStats(episodes=3, errors=1, successes=2, wrong=0, sim_time_mean_s=100.0, sim_time_sd_s=10.0)
    >>> b = CellStats(episodes=2, errors=0, successes=2, wrong=0, sim_time_mean_s=120.0, sim_time_sd_s=10.0)
    >>> p = pooled("loop", [a, b])
    >>> p.successes, p.n, p.errors, p.time_mean_s, round(p.time_ci_s, 3)
    (4, 4, 1, 110.0, 13.859)
    """
    k = sum(c.successes for c in cells)
    timed = [c for c in cells if c.successes and c.sim_time_mean_s is not None]
    mean = math.fsum(c.successes * c.sim_time_mean_s for c in timed) / k if timed else None  # type: ignore[operator]
    half = None
    if mean is not None and k > 1:
        within = math.fsum((c.successes - 1) * (c.sim_time_sd_s or 0.0) ** 2 for c in timed)
        between = math.fsum(c.successes * (c.sim_time_mean_s - mean) ** 2 for c in timed)  # type: ignore[operator]
        half = Z95 * math.sqrt((within + between) / (k - 1) / k)
    return Point(value, k, sum(c.n for c in cells), sum(c.errors for c in cells), mean, half)


def marginal(grid: Grid, stats: Sequence[CellStats], axis: int, where: dict[int, Any] | None = None) -> Points:
    """The :class:`Point` of each of axis ``axis``'s values, pooled over the other axes (those cells only
    whose axis ``j`` has the value ``where[j]``, when given).

    >>> from mailsim.sweep.grid import parse_vary
    >>> grid = parse_vary(["camera.rgb_noise=2,4", "controller.confidence=0.8,0.9"])
    >>> cells = [CellStats(episodes=10, errors=0, successes=s, wrong=0) for s in (9, 8, 5, 4)]
    >>> [(p.value, p.successes, p.n) for p in marginal(grid, cells, 0)]
    [(2.0, 17, 20), (4.0, 9, 20)]
    >>> [(p.value, p.successes, p.n) for p in marginal(grid, cells, 1)]
    [(0.8, 14, 20), (0.9, 12, 20)]
    >>> [(p.value, p.successes, p.n) for p in marginal(grid, cells, 0, where={1: 0.9})]
    [(2.0, 8, 10), (4.0, 4, 10)]
    """
    values = grid.axes[axis].values
    members: dict[int, list[CellStats]] = {i: [] for i in range(len(values))}
    for cell, s in enumerate(stats):
        cell_values = grid.values(cell)
        if where and any(cell_values[j] != v for j, v in where.items()):
            continue
        members[values.index(cell_values[axis])].append(s)
    return [pooled(values[i], cells) for i, cells in members.items()]


def series(grid: Grid, stats: Sequence[CellStats], axis: int) -> tuple[str, list[tuple[str, Points]]]:
    """The series of axis ``axis``'s panels, and the key that tells them apart: one series per value of the
    other key in a two-key grid (labelled by that value), else one pooled over the other keys (unlabelled,
    and no key).

    >>> from mailsim.sweep.grid import parse_vary
    >>> grid = parse_vary(["camera.rgb_noise=2,4", "controller.confidence=0.8,0.9"])
    >>> cells = [CellStats(episodes=10, errors=0, successes=s, wrong=0) for s in (9, 8, 5, 4)]
    >>> key, lines = series(grid, cells, 0)
    >>> for label, points in lines:
    ...     print(key, label, [(p.value, p.successes, p.n) for p in points])
    controller.confidence 0.8 [(2.0, 9, 10), (4.0, 5, 10)]
    controller.confidence 0.9 [(2.0, 8, 10), (4.0, 4, 10)]
    """
    if len(grid.axes) != 2:
        return "", [("", marginal(grid, stats, axis))]
    other = 1 - axis
    values = grid.axes[other].values
    return grid.axes[other].key, [(_tick(v), marginal(grid, stats, axis, where={other: v})) for v in values]


def plot_sweep(path: Path, grid: Grid, stats: Sequence[CellStats], title: str = "") -> list[str]:
    """Draw the panels to ``path`` (PNG), success above time to finish; returns the columns' keys, left to right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (
        [(axis.key, *series(grid, stats, i)) for i, axis in enumerate(grid.axes)]
        if grid.axes
        else [("all episodes", "", [("", [pooled("all", stats)])])]
    )
    fig, axes = plt.subplots(
        2, len(panels), figsize=(max(5.0, 4.2 * len(panels)), 7.6), squeeze=False, sharey="row", sharex="col"
    )
    titles = []
    try:
        for column, (key, by, lines) in enumerate(panels):
            draw_panel(axes[0][column], key, lines)
            draw_time_panel(axes[1][column], key, lines, legend=by)
            titles.append(key)
        axes[0][0].set_ylabel("success rate (95% Wilson CI)")
        axes[1][0].set_ylabel("time to finish, s (mean of successes, 95% CI)")
        if title:
            fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        save_atomic(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100), param("plot"))
    finally:
        plt.close(fig)
    return titles


MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
CRASHED = "#c62828"
HALO = {"boxstyle": "round", "fc": "white", "ec": "none", "alpha": 0.8}
"""behind a note over a bar"""


def shifts(count: int, span: float) -> list[float]:
    """Sideways offsets of ``count`` series over an x range ``span`` wide, centred on 0, so that series
    with the same values sit side by side instead of on top of each other (2% of the span apart).

    >>> shifts(1, 10.0), shifts(3, 10.0)
    ([0.0], [-0.2, 0.0, 0.2])
    """
    step = 0.02 * span
    return [round((k - (count - 1) / 2) * step, 12) for k in range(count)]


def _numeric(lines: list[tuple[str, Points]]) -> bool:
    return all(isinstance(p.value, int | float) and not isinstance(p.value, bool) for _, pts in lines for p in pts)


def _positions(lines: list[tuple[str, Points]]) -> list[list[float]]:
    """Each series' x positions: numeric values shifted apart, or bars side by side around 0, 1, 2..."""
    if _numeric(lines):
        xs = [float(p.value) for _, pts in lines for p in pts]
        offsets = shifts(len(lines), (max(xs) - min(xs)) or 1.0)
        return [[float(p.value) + d for p in pts] for (_, pts), d in zip(lines, offsets, strict=True)]
    width = _bar_width(lines)
    return [[k + (j - (len(lines) - 1) / 2) * width for k in range(len(pts))] for j, (_, pts) in enumerate(lines)]


def _bar_width(lines: list[tuple[str, Points]]) -> float:
    return 0.8 / len(lines)


def draw_panel(ax: Any, key: str, lines: list[tuple[str, Points]]) -> None:
    """One key's success rates: every series visible (lines shifted sideways, each with its own marker, or
    bars side by side), and where episodes crashed, how many."""
    positions = _positions(lines)
    for j, ((label, points), xs) in enumerate(zip(lines, positions, strict=True)):
        rates = [p.rate for p in points]
        bounds = [wilson(p.successes, p.n) if p.n else (math.nan, math.nan) for p in points]
        yerr = [
            [r - lo if p.n else 0.0 for r, (lo, _), p in zip(rates, bounds, points, strict=True)],
            [hi - r if p.n else 0.0 for r, (_, hi), p in zip(rates, bounds, points, strict=True)],
        ]
        _draw_series(ax, lines, j, xs, rates, yerr, label)
        _mark_crashes(ax, points, xs, 0.0)
    _finish(ax, lines)
    ax.set_ylim(-0.04, 1.04)
    ax.set_title(key)


def draw_time_panel(ax: Any, key: str, lines: list[tuple[str, Points]], legend: str = "") -> None:
    """One key's time to finish: the mean over each point's successes with its 95% interval; the series'
    legend, titled ``legend`` (the key that tells them apart), goes under it."""
    positions = _positions(lines)
    for j, ((label, points), xs) in enumerate(zip(lines, positions, strict=True)):
        means = [math.nan if p.time_mean_s is None else p.time_mean_s for p in points]
        half = [p.time_ci_s or 0.0 for p in points]
        _draw_series(ax, lines, j, xs, means, [half, half], label)
        _mark_crashes(ax, points, xs, 0.0)
        for x, p in zip(xs, points, strict=True):  # an empty bar says so; a line's gap sits under a 0% success
            if p.n and not p.successes and not _numeric(lines):
                ax.annotate("none\nfinished", (x, 0.0), xytext=(0, 10), textcoords="offset points", ha="center",
                            va="bottom", fontsize=8, color="grey")  # fmt: skip
    _finish(ax, lines, legend=legend)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel(key)


def _draw_series(
    ax: Any, lines: list[tuple[str, Points]], j: int, xs: list[float], ys: list[float], yerr: Any, label: str
) -> None:
    colour = f"C{j % 10}"
    if _numeric(lines):
        marker = MARKERS[j % len(MARKERS)]
        ax.errorbar(xs, ys, yerr=yerr, marker=marker, capsize=4, linestyle="-", color=colour, label=label or None)
    else:
        heights = [0.0 if math.isnan(y) else y for y in ys]
        ax.bar(xs, heights, width=_bar_width(lines) * 0.92, color=colour, alpha=0.75, label=label or None)
        ax.errorbar(xs, heights, yerr=yerr, fmt="none", ecolor="black", capsize=3, linewidth=1)


def _mark_crashes(ax: Any, points: Points, xs: list[float], foot: float) -> None:
    """A red cross at the foot of the axis where every episode crashed, and how many crashed wherever any did."""
    for x, p in zip(xs, points, strict=True):
        if not p.errors:
            continue
        if not p.n:
            ax.plot([x], [foot], marker="x", markersize=11, markeredgewidth=2.5, color=CRASHED, linestyle="none",
                    clip_on=False, zorder=5)  # fmt: skip
        said = f"all {p.errors}\ncrashed" if not p.n else f"{p.errors}\ncrashed"
        ax.annotate(said, (x, foot), xytext=(0, 10), textcoords="offset points", ha="center", va="bottom",
                    fontsize=8, color=CRASHED, bbox=HALO)  # fmt: skip


def _finish(ax: Any, lines: list[tuple[str, Points]], legend: str | None = None) -> None:
    """Ticks (the values, at bars), the grid and, under the lower panel, the legend where it covers nothing."""
    if not _numeric(lines):
        points = lines[0][1]
        ax.set_xticks(range(len(points)), [_tick(p.value) for p in points])
        if _long(points):
            ax.tick_params(axis="x", labelrotation=20)
            for tick in ax.get_xticklabels():
                tick.set_horizontalalignment("right")
        ax.set_xlim(-0.6, len(points) - 0.4)
    ax.grid(True, axis="y" if not _numeric(lines) else "both", alpha=0.3)
    if legend is not None and any(label for label, _ in lines):
        columns = min(len(lines), max(1, 36 // max(len(label) + 6 for label, _ in lines)))
        ax.legend(fontsize=8, title=legend or None, title_fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.22),
                  ncol=columns, frameon=False)  # fmt: skip


def _tick(value: Any) -> str:
    """A value as a tick label: a planner or controller file by its file's name and class, not its folders."""
    text = format_value(value)
    return text.rsplit("/", 1)[-1] if isinstance(value, str) and ":" in text else text


def _long(points: Points) -> bool:
    return sum(len(_tick(p.value)) for p in points) > 36
