"""Throughput and memory of ``mailsim sweep`` on the Galbraith demo (deliver 7 9 0, random starts).

First, in one process: one worker's sweep throughput divided by the throughput of the very same episodes
run one by one with ``run_episode``: with the compiled camera gather (which steps a worker's episodes one by
one), then with numpy's for the default batch and each of ``--batches``: the gain of batching, as a ratio that
holds from machine to machine. Then the peak resident memory of a one-worker sweep of N and 4 N episodes, each
in a fresh process (flat memory: about equal). With ``--scaling``, also episodes per second with 1 and 2
workers, the speed-up of the second worker beside its goal (1.8x), the parent's and the workers' CPU time, and
the speed-up that two bare ``run_episode`` loops get on this machine, the bound for it; a pure-Python loop run
alone and two at once, before and after, says whether the two cores were free (``cores.py``).

    python benchmarks/bench_sweep.py                         # 400 episodes; memory at 100 and 400
    python benchmarks/bench_sweep.py --episodes 60 --batches 1,8,32 --small 30   # a quick look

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

import cores

SCALING_GOAL = 1.8
"""Two workers should get through a sweep at least this many times as fast as one, with both cores free."""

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


def one(episodes: int, workers: int, batch: int | None = None, *, memory_too: bool = True) -> dict[str, Any]:
    """Run one sweep in this process; returns its figures (the peak memory only when ``memory_too``:
    its sampling thread takes the GIL every 50 ms, which would slow the sweep it measures)."""
    from mailsim.sweep import BATCH_DEFAULT, run_sweep

    memory = TreeMemory() if memory_too else None
    own0, kids0 = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        result = run_sweep(
            map_path=MAP,
            targets=(7, 9, 0),
            episodes=episodes,
            seed=2024,
            workers=workers,
            out=Path(tmp) / "t.csv",
            batch=BATCH_DEFAULT if batch is None else batch,
        )
        wall = time.perf_counter() - t0
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    peak, how = memory.stop() if memory is not None else (0, "not measured")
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
        "parent_cpu_s": own.ru_utime + own.ru_stime - own0.ru_utime - own0.ru_stime,
        "workers_cpu_s": kids.ru_utime + kids.ru_stime - kids0.ru_utime - kids0.ru_stime,
    }


def batching_ratio(episodes: int, batches: list[int], gather: str) -> None:
    """One worker's sweep throughput over that of the same episodes one by one, all in this process, with
    the compiled camera gather (``gather="compiled"``: a worker steps episodes one by one, whatever the batch)
    or with numpy's (each batch size)."""
    from mailsim import camera
    from mailsim.config import Setting, apply_settings
    from mailsim.control.registry import load_controller
    from mailsim.episode import run_episode
    from mailsim.sim import World
    from mailsim.sweep import BATCH_DEFAULT
    from mailsim.sweep.seeds import episode_seed

    if gather == "compiled" and not camera.COMPILED:
        print("(no compiled camera gather here)")
        return
    kept = camera._footprint_sums
    if gather == "numpy":
        camera._footprint_sums = None
    try:
        world, factory = World.load(MAP), load_controller("seed")
        config = apply_settings(world.config(), [Setting("start.at", "random", "bench")])
        t0 = time.perf_counter()
        for e in range(episodes):  # the sweep's own episodes: cell 0, its seeds
            run_episode(world, config, (7, 9, 0), episode_seed(2024, 0, e), factory(), record_trajectory=False)
        alone = episodes / (time.perf_counter() - t0)
        print(f"{episodes} random-start episodes one by one with run_episode, {gather} gather: {alone:.2f} episodes/s")
        for batch in dict.fromkeys([BATCH_DEFAULT, *batches]) if gather == "numpy" else [BATCH_DEFAULT]:
            figures = one(episodes, 1, batch, memory_too=False)
            mark = " (the default)" if batch == BATCH_DEFAULT else ""
            what = f"batch {batch:>3}{mark}" if gather == "numpy" else "one by one, as always with this gather"
            print(
                f"  sweep, 1 worker, {what}: {figures['episodes_per_s']:.2f} episodes/s, "
                f"{figures['episodes_per_s'] / alone:.2f}x the one-by-one throughput",
                flush=True,
            )
    finally:
        camera._footprint_sums = kept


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


def _line(figures: dict[str, Any]) -> str:
    return (
        f"{figures['episodes']:>5} episodes, {figures['workers']} worker(s): {figures['wall_s']:7.1f} s, "
        f"{figures['episodes_per_s']:5.2f} episodes/s, peak RSS {figures['peak_rss_mb']:6.1f} MB "
        f"({figures['memory']}), success {figures['success_rate']:.3f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=400, help="episodes of the batching ratio (default 400)")
    parser.add_argument("--batches", default="1,4,64", help="batch sizes to compare with the default (default 1,4,64)")
    parser.add_argument("--small", type=int, default=100, help="memory: a sweep of this many and 4 times as many")
    parser.add_argument("--scaling", action="store_true", help="also 1 against 2 workers, and this machine's bound")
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
    print(f"python {sys.version.split()[0]}, {cores.machine()}")
    batches = [int(b) for b in args.batches.split(",") if b]
    batching_ratio(args.episodes, batches, "compiled")
    batching_ratio(args.episodes, batches, "numpy")
    small, large = run_child(args.small, 1), run_child(4 * args.small, 1)
    print(_line(small))
    print(_line(large))
    print(f"peak RSS, 1 worker: {large['peak_rss_mb'] / small['peak_rss_mb']:.2f}x at 4 times the episodes")
    if args.scaling:
        before = cores.check()
        print(before.line())
        one_w, two_w = run_child(args.episodes, 1), run_child(args.episodes, 2)
        print(_line(one_w))
        print(_line(two_w))
        speedup = two_w["episodes_per_s"] / one_w["episodes_per_s"]
        verdict = "met" if speedup >= SCALING_GOAL else "NOT met"
        goal = f"goal >= {SCALING_GOAL}x with both cores free: {verdict}"
        print(f"speed-up of the second worker: {speedup:.2f}x   ({goal})")
        for figures in (one_w, two_w):
            per = figures["episodes"]
            print(
                f"  {figures['workers']} worker(s): parent {figures['parent_cpu_s']:.2f} s CPU "
                f"({figures['parent_cpu_s'] / figures['wall_s']:.0%} of a core over the sweep), worker processes "
                f"{figures['workers_cpu_s']:.2f} s CPU ({1e3 * figures['workers_cpu_s'] / per:.0f} ms an episode)"
            )
        scaling = machine_scaling(args.baseline)
        print(f"this machine's own 2-process scaling (bare run_episode loops, no sweep): {scaling:.2f}x")
        print(cores.check().line())
    print(f"benchmark total: {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
