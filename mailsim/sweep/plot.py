"""``--plot``: success rate against each varied key, with 95% Wilson intervals as error bars.

One panel per varied key (one panel in all for a sweep without ``--vary``). In a grid of two keys each
panel draws one line per value of the other key. In a grid of three or more, each panel
**marginalises** over the others: the point at ``camera.rgb_noise = 4`` pools every episode of every
cell with that value, whatever the other keys were, and its interval is the Wilson interval of the
pooled counts. Numeric values are placed on a numeric axis; others (``random``, probability triples)
are evenly spaced and labelled.

matplotlib is the optional extra ``mailsim[plot]``; it is imported only here, with the Agg backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from mailsim.errors import OutputError, param
from mailsim.files import save_atomic
from mailsim.sweep.grid import Grid, format_value
from mailsim.sweep.stats import CellStats, wilson

__all__ = ["check_plot", "marginal", "plot_sweep", "series"]

Points = list[tuple[Any, int, int]]


def check_plot() -> None:
    """Refuse ``--plot`` early when matplotlib is not installed."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise OutputError(
            f"{param('plot')}: needs matplotlib, which is not installed; pip install 'mailsim[plot]'"
        ) from None


def marginal(grid: Grid, stats: Sequence[CellStats], axis: int, where: dict[int, Any] | None = None) -> Points:
    """(value, successes, n) of axis ``axis``'s values, pooled over the other axes (those cells only
    whose axis ``j`` has the value ``where[j]``, when given).

    >>> from mailsim.sweep.grid import parse_vary
    >>> grid = parse_vary(["camera.rgb_noise=2,4", "controller.confidence=0.8,0.9"])
    >>> cells = [CellStats(episodes=10, errors=0, successes=s, wrong=0) for s in (9, 8, 5, 4)]
    >>> marginal(grid, cells, 0)
    [(2.0, 17, 20), (4.0, 9, 20)]
    >>> marginal(grid, cells, 1)
    [(0.8, 14, 20), (0.9, 12, 20)]
    >>> marginal(grid, cells, 0, where={1: 0.9})
    [(2.0, 8, 10), (4.0, 4, 10)]
    """
    values = grid.axes[axis].values
    totals = {i: [0, 0] for i in range(len(values))}
    for cell, s in enumerate(stats):
        cell_values = grid.values(cell)
        if where and any(cell_values[j] != v for j, v in where.items()):
            continue
        i = values.index(cell_values[axis])
        totals[i][0] += s.successes
        totals[i][1] += s.n
    return [(values[i], k, n) for i, (k, n) in totals.items()]


def series(grid: Grid, stats: Sequence[CellStats], axis: int) -> list[tuple[str, Points]]:
    """The lines of axis ``axis``'s panel: one per value of the other key in a two-key grid, else one
    line pooled over the other keys. Each is (legend label, points); a lone line has no label.

    >>> from mailsim.sweep.grid import parse_vary
    >>> grid = parse_vary(["camera.rgb_noise=2,4", "controller.confidence=0.8,0.9"])
    >>> cells = [CellStats(episodes=10, errors=0, successes=s, wrong=0) for s in (9, 8, 5, 4)]
    >>> for label, points in series(grid, cells, 0):
    ...     print(label, points)
    controller.confidence = 0.8 [(2.0, 9, 10), (4.0, 5, 10)]
    controller.confidence = 0.9 [(2.0, 8, 10), (4.0, 4, 10)]
    """
    if len(grid.axes) != 2:
        return [("", marginal(grid, stats, axis))]
    other = 1 - axis
    key = grid.axes[other].key
    return [
        (f"{key} = {format_value(v)}", marginal(grid, stats, axis, where={other: v})) for v in grid.axes[other].values
    ]


def plot_sweep(path: Path, grid: Grid, stats: Sequence[CellStats], title: str = "") -> list[str]:
    """Draw the success-rate panels to ``path`` (PNG); returns the panels' titles, left to right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (
        [(axis.key, series(grid, stats, i)) for i, axis in enumerate(grid.axes)]
        if grid.axes
        else [("all episodes", [("", [("all", sum(s.successes for s in stats), sum(s.n for s in stats))])])]
    )
    fig, axes = plt.subplots(1, len(panels), figsize=(max(5.0, 4.2 * len(panels)), 4.4), squeeze=False, sharey=True)
    titles = []
    try:
        for ax, (key, lines) in zip(axes[0], panels, strict=True):
            draw_panel(ax, key, lines)
            titles.append(key)
        axes[0][0].set_ylabel("success rate (95% Wilson CI)")
        if title:
            fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        save_atomic(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100), param("plot"))
    finally:
        plt.close(fig)
    return titles


MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")


def shifts(count: int, span: float) -> list[float]:
    """Sideways offsets of ``count`` series over an x range ``span`` wide, centred on 0, so that series
    with the same values sit side by side instead of on top of each other (2% of the span apart).

    >>> shifts(1, 10.0), shifts(3, 10.0)
    ([0.0], [-0.2, 0.0, 0.2])
    """
    step = 0.02 * span
    return [round((k - (count - 1) / 2) * step, 12) for k in range(count)]


def draw_panel(ax: Any, key: str, lines: list[tuple[str, Points]]) -> None:
    """One key's panel: every series visible (shifted sideways, each with its own marker) and the
    legend below the plot, where it covers no point."""
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for _, pts in lines for v, _, _ in pts)
    xs = [float(v) for _, pts in lines for v, _, _ in pts] if numeric else [0.0, float(max(len(p) for _, p in lines))]
    span = (max(xs) - min(xs)) or 1.0
    for (label, points), shift, marker in zip(lines, shifts(len(lines), span), MARKERS * len(lines), strict=False):
        _draw_line(ax, points, label, shift, marker)
    if any(label for label, _ in lines):
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=min(3, len(lines)), frameon=False)
    ax.set_xlabel(key)
    ax.set_ylim(-0.04, 1.04)
    ax.grid(True, alpha=0.3)
    ax.set_title(key)


def _draw_line(ax: Any, points: Points, label: str, shift: float = 0.0, marker: str = "o") -> None:
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v, _, _ in points)
    xs = [float(v) + shift for v, _, _ in points] if numeric else [k + shift for k in range(len(points))]
    rates, lo_err, hi_err = [], [], []
    for _, k, n in points:
        rate = k / n if n else float("nan")
        lo, hi = wilson(k, n)
        rates.append(rate)
        lo_err.append(rate - lo if n else 0.0)
        hi_err.append(hi - rate if n else 0.0)
    ax.errorbar(xs, rates, yerr=[lo_err, hi_err], marker=marker, capsize=4, linestyle="-", label=label or None)
    if not numeric:
        ax.set_xticks(range(len(points)), [format_value(v) for v, _, _ in points])
