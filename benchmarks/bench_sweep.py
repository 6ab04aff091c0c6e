"""Throughput and memory of ``mailsim sweep`` on the Galbraith demo (deliver 7 9 0, random starts).

Runs each configuration in a fresh Python process, so that peak memory is that run's alone, and
prints episodes per second for 1 and 2 workers, the speed-up of the second worker (next to the
speed-up that two bare ``run_episode`` loops get on this machine, the bound for it), and the peak
resident memory of the sweep's process tree at 250 and 1,000 episodes (flat memory means the two
peaks are about equal).

    python benchmarks/bench_sweep.py               # 1,000 episodes with 1 and 2 workers, 250 with 2
    python benchmarks/bench_sweep.py --episodes 100 --small 50   # a quick look

Memory is sampled every 50 ms with psutil (parent plus every child) when it is installed; without
it, the parent's and the largest child's peak RSS from ``getrusage`` are added.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"


class TreeMemory:
    """Peak summed RSS of this process and its children, sampled in a background thread."""

    def __init__(self, period_s: float = 0.05) -> None:
        self.peak = 0
        self._stop = threading.Event()
        try:
            import psutil
        except ImportError:
            self._proc = None
            return
        self._proc = psutil.Process()
        self._thread = threading.Thread(target=self._sample, args=(period_s,), daemon=True)
        self._thread.start()

    def _sample(self, period_s: float) -> None:
        import psutil

        assert self._proc is not None
        while not self._stop.is_set():
            total = 0
            with contextlib.suppress(psutil.Error):
                for p in [self._proc, *self._proc.children(recursive=True)]:
                    with contextlib.suppress(psutil.Error):  # a child may exit between the two calls
                        total += p.memory_info().rss
            self.peak = max(self.peak, total)
            self._stop.wait(period_s)

    def stop(self) -> tuple[int, str]:
        """Peak bytes and how they were measured."""
        if self._proc is not None:
            self._stop.set()
            self._thread.join()
            return self.peak, "psutil, parent + children"
        own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        return (own + kids) * 1024, "getrusage, parent + largest child"


def one(episodes: int, workers: int) -> dict[str, Any]:
    """Run one sweep in this process; returns its figures."""
    from mailsim.sweep import run_sweep

    memory = TreeMemory()
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        result = run_sweep(
            map_path=MAP, targets=(7, 9, 0), episodes=episodes, seed=2024, workers=workers, out=Path(tmp) / "t.csv"
        )
        wall = time.perf_counter() - t0
    peak, how = memory.stop()
    stats = result.cells[0].stats
    return {
        "episodes": episodes,
        "workers": workers,
        "wall_s": wall,
        "episodes_per_s": episodes / wall,
        "peak_rss_mb": peak / 2**20,
        "memory": how,
        "success_rate": stats.success_rate,
        "errors": result.errors,
    }


def raw_episodes(episodes: int) -> float:
    """Seconds for ``episodes`` bare ``run_episode`` calls in this process (no sweep machinery)."""
    from mailsim.config import Setting, apply_settings
    from mailsim.control.registry import load_controller
    from mailsim.episode import run_episode
    from mailsim.sim import World

    world, factory = World.load(MAP), load_controller("seed")
    config = apply_settings(world.config(), [Setting("start.at", "random", "bench")])
    t0 = time.perf_counter()
    for seed in range(episodes):
        run_episode(world, config, (7, 9, 0), seed, factory(), record_trajectory=False)
    return time.perf_counter() - t0


def machine_scaling(episodes: int) -> float:
    """How much faster two bare processes get through episodes than one: the bound for 2 workers."""
    solo = float(_child(["--raw", str(episodes)]))
    procs = [_popen(["--raw", str(episodes)]) for _ in range(2)]
    pair = max(float(p.communicate()[0].strip().splitlines()[-1]) for p in procs)
    return 2 * solo / pair


def _popen(args: list[str]) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, __file__, *args], stdout=subprocess.PIPE, text=True)


def _child(args: list[str]) -> str:
    out = subprocess.run([sys.executable, __file__, *args], check=True, capture_output=True, text=True)
    return out.stdout.strip().splitlines()[-1]


def run_child(episodes: int, workers: int) -> dict[str, Any]:
    out = subprocess.run(
        [sys.executable, __file__, "--one", str(episodes), str(workers)],
        check=True,
        capture_output=True,
        text=True,
    )
    figures: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=1000, help="episodes of the speed runs (default 1000)")
    parser.add_argument("--small", type=int, default=250, help="episodes of the memory comparison (default 250)")
    parser.add_argument("--baseline", type=int, default=40, help="episodes of the bare scaling check (default 40)")
    parser.add_argument("--one", nargs=2, type=int, metavar=("EPISODES", "WORKERS"), help=argparse.SUPPRESS)
    parser.add_argument("--raw", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(*args.one)))
        return
    if args.raw:
        print(raw_episodes(args.raw))
        return

    t0 = time.perf_counter()
    runs = []
    for episodes, workers in [(args.episodes, 1), (args.episodes, 2), (args.small, 2)]:
        figures = run_child(episodes, workers)
        runs.append(figures)
        print(
            f"{figures['episodes']:>5} episodes, {figures['workers']} worker(s): {figures['wall_s']:7.1f} s, "
            f"{figures['episodes_per_s']:5.2f} episodes/s, peak RSS {figures['peak_rss_mb']:6.1f} MB "
            f"({figures['memory']}), success {figures['success_rate']:.3f}",
            flush=True,
        )
    one_w, two_w, small = runs
    print(f"speed-up of the second worker: {two_w['episodes_per_s'] / one_w['episodes_per_s']:.2f}x")
    if args.baseline:
        scaling = machine_scaling(args.baseline)
        print(f"this machine's own 2-process scaling (bare run_episode loops, no sweep): {scaling:.2f}x")
    print(
        f"peak RSS with 2 workers: {small['peak_rss_mb']:.1f} MB at {small['episodes']} episodes, "
        f"{two_w['peak_rss_mb']:.1f} MB at {two_w['episodes']} ({two_w['peak_rss_mb'] / small['peak_rss_mb']:.2f}x)"
    )
    print(f"benchmark total: {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
