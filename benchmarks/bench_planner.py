"""The shipped planners raced on the same episodes: time to finish, success, wrong deliveries, timeouts.

Every planner runs the very same episodes (common random numbers): for each number of targets and noise
preset, ``--episodes`` seeds are spawned from one ``SeedSequence``; each seed draws the episode's random
start and its random targets, so the planners meet identical starts, targets and noise. Decision time is
measured around every ``decide`` call. Episodes run on ``--workers`` processes.

    python benchmarks/bench_planner.py                      # 300 episodes a cell: the README's table
    python benchmarks/bench_planner.py --episodes 40 --noise default   # a quick look
    python benchmarks/bench_planner.py --json out.json --plot planners.png

Prints one row per (noise, targets, planner): mean and 90th-percentile time to finish (simulated seconds,
over the episodes that succeeded), success rate with its 95% Wilson interval, wrong-delivery rate,
timeouts, decision time (median and max, ms), the real-time factor, and each planner's mean time as a
ratio of the loop rule's.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from mailsim.control.base import ControllerContext
from mailsim.control.registry import load_planner
from mailsim.control.seed import SeedController
from mailsim.episode import run_episode
from mailsim.layers import layered_settings
from mailsim.plan import Planner, Situation
from mailsim.sim import World
from mailsim.sweep.stats import wilson
from mailsim.task import RandomTargets

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"
PLANNERS = ("loop", "likely", "expected")
NOISES = ("none", "default", "seed")

_world: World | None = None


class Timed:
    """A planner whose every decision is timed."""

    def __init__(self, planner: Planner, times: list[float]) -> None:
        self.planner, self.times = planner, times

    def decide(self, situation: Situation) -> Any:
        t0 = time.perf_counter()
        decision = self.planner.decide(situation)
        self.times.append(time.perf_counter() - t0)
        return decision


def run_one(task: tuple[str, str, int, np.random.SeedSequence]) -> dict[str, Any]:
    """One episode: (noise, planner, targets, seed) -> its numbers."""
    global _world
    noise, planner, k, seed = task
    if _world is None:
        _world = World.load(MAP)
    world = _world
    settings = layered_settings(noise=noise, settings=[f"controller.planner={planner}"], start="random")
    config = world.config(settings)
    times: list[float] = []
    make = load_planner(planner)

    def timed(ctx: ControllerContext) -> Planner:
        return Timed(make(ctx), times)

    result = run_episode(world, config, RandomTargets(k), seed, SeedController(planner=timed), record_trajectory=False)
    finish = max((d.t for d in result.deliveries if d.correct), default=None)
    return {
        "outcome": str(result.outcome),
        "finish_s": finish if result.success else None,
        "sim_time_s": result.sim_time_s,
        "wall_time_s": result.wall_time_s,
        "wrong": result.wrong,
        "decisions_s": times,
    }


def _noise_key(noise: str) -> list[int]:
    """The part of a cell's seed that names its noise: a cell's episodes do not depend on the others run."""
    return [NOISES.index(noise)] if noise in NOISES else list(noise.encode())


def summarise(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    finishes = [r["finish_s"] for r in rows if r["finish_s"] is not None]
    successes = sum(r["outcome"] == "success" for r in rows)
    lo, hi = wilson(successes, n)
    decisions = [t for r in rows for t in r["decisions_s"]]
    return {
        "episodes": n,
        "mean_s": statistics.fmean(finishes) if finishes else None,
        "p90_s": float(np.percentile(finishes, 90)) if finishes else None,
        "success": successes / n,
        "success_95": [lo, hi],
        "wrong_rate": sum(r["wrong"] > 0 for r in rows) / n,
        "timeouts": sum(r["outcome"] == "timeout" for r in rows),
        "decision_median_ms": 1e3 * statistics.median(decisions) if decisions else None,
        "decision_max_ms": 1e3 * max(decisions) if decisions else None,
        "real_time_factor": sum(r["sim_time_s"] for r in rows) / sum(r["wall_time_s"] for r in rows),
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=300, help="episodes a cell (default 300)")
    parser.add_argument("--targets", type=int, nargs="+", default=[1, 3])
    parser.add_argument("--noise", nargs="+", default=list(NOISES))
    parser.add_argument("--planners", nargs="+", default=list(PLANNERS))
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--seed", type=int, default=2020)
    parser.add_argument("--json", type=Path, help="write every cell's numbers here")
    parser.add_argument("--plot", type=Path, help="a PNG of mean time to finish per planner (needs matplotlib)")
    args = parser.parse_args(argv)

    cells: dict[tuple[str, int, str], dict[str, Any]] = {}
    print(f"{args.episodes} episodes a cell, {args.workers} workers, {os.cpu_count()} cores, {sys.platform}")
    header = (
        f"{'noise':<8} {'targets':>7} {'planner':<9} {'mean s':>7} {'p90 s':>7} {'vs loop':>7} "
        f"{'success (95% CI)':>22} {'wrong':>6} {'timeouts':>8} {'decide ms (med/max)':>20} {'x real time':>11}"
    )
    print(header)
    with ProcessPoolExecutor(args.workers) as pool:
        for noise in args.noise:
            for k in args.targets:
                root = np.random.SeedSequence([args.seed, k, *_noise_key(noise)])
                seeds = root.spawn(args.episodes)
                for planner in args.planners:
                    rows = list(pool.map(run_one, [(noise, planner, k, s) for s in seeds], chunksize=8))
                    cell = cells[noise, k, planner] = summarise(rows)
                    base = cells.get((noise, k, "loop"))
                    ratio = cell["mean_s"] / base["mean_s"] if base and base["mean_s"] and cell["mean_s"] else None
                    lo, hi = cell["success_95"]
                    print(
                        f"{noise:<8} {k:>7} {planner:<9} {_f(cell['mean_s'])} {_f(cell['p90_s'])} "
                        f"{'' if ratio is None else f'{ratio:.2f}x':>7} "
                        f"{cell['success']:>7.1%} [{lo:.3f}, {hi:.3f}] {cell['wrong_rate']:>6.1%} "
                        f"{cell['timeouts']:>8} {cell['decision_median_ms']:>9.2f} / {cell['decision_max_ms']:<8.1f} "
                        f"{cell['real_time_factor']:>10.0f}x",
                        flush=True,
                    )
    if args.json:
        args.json.write_text(
            json.dumps([{"noise": n, "targets": k, "planner": p, **c} for (n, k, p), c in cells.items()], indent=1)
        )
    if args.plot:
        plot(cells, args, args.plot)
    return 0


def _f(x: float | None) -> str:
    return f"{'-':>7}" if x is None else f"{x:7.1f}"


def plot(cells: dict[tuple[str, int, str], dict[str, Any]], args: argparse.Namespace, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(args.targets), figsize=(5 * len(args.targets), 3.6), squeeze=False)
    width = 0.8 / len(args.planners)
    for ax, k in zip(axes[0], args.targets, strict=True):
        for j, planner in enumerate(args.planners):
            xs = [i + (j - (len(args.planners) - 1) / 2) * width for i in range(len(args.noise))]
            means = [cells[n, k, planner]["mean_s"] or 0.0 for n in args.noise]
            p90 = [cells[n, k, planner]["p90_s"] or 0.0 for n in args.noise]
            ax.bar(xs, means, width, label=planner)
            ax.scatter(xs, p90, marker="_", color="black", s=120, zorder=3)
        ax.set_xticks(range(len(args.noise)), args.noise)
        ax.set_xlabel("noise preset")
        ax.set_ylabel("time to finish, s (bar: mean, tick: 90th pct)")
        ax.set_title(f"{k} random target{'s' if k > 1 else ''}, {args.episodes} episodes")
        ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    sys.exit(main())
