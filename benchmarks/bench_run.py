"""How fast one Galbraith demo episode runs: real-time factor, steps per second, start-up, memory.

    python benchmarks/bench_run.py [--repeat 15]

Prints the median over the repeats of the episode loop alone (headless, in-process, map already
loaded), and of the whole ``mailsim run --map maps/galbraith.yaml --deliver 7 9 0`` command in a fresh
process (start-up, imports, map loading and rasterising included), with the command's peak memory.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"


def episode_loop(repeat: int) -> None:
    from mailsim import SeedController, World, run_episode

    world = World.load(MAP)
    config = world.config()
    run_episode(world, config, [7, 9, 0], 0, SeedController())  # warm-up: builds the floor table
    rtf, steps_per_s, walls = [], [], []
    sim_time = steps = 0.0
    for seed in range(repeat):
        result = run_episode(world, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
        assert result.success, result.outcome
        rtf.append(result.sim_time_s / result.wall_time_s)
        steps_per_s.append(result.steps / result.wall_time_s)
        walls.append(result.wall_time_s)
        sim_time, steps = result.sim_time_s, result.steps
    print(f"episode loop ({repeat} seeds, ~{sim_time:.0f} s simulated, ~{steps:.0f} steps each):")
    print(f"  real-time factor   median {statistics.median(rtf):8.0f}x   (min {min(rtf):.0f}x)")
    print(f"  steps per second   median {statistics.median(steps_per_s):8.0f}")
    print(f"  wall per episode   median {statistics.median(walls):8.3f} s")


def whole_command(repeat: int) -> None:
    command = [
        sys.executable,
        "-m",
        "mailsim",
        "run",
        "--map",
        str(MAP),
        "--deliver",
        "7",
        "9",
        "0",
        "--seed",
        "1",
        "-q",
    ]
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        walls.append(time.perf_counter() - t0)
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"whole `mailsim run` command ({repeat} runs, fresh process each):")
    print(f"  wall               median {statistics.median(walls):8.3f} s   (min {min(walls):.3f} s)")
    print(f"  peak memory        {peak_mb:8.1f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    episode_loop(args.repeat)
    whole_command(max(3, args.repeat // 3))


if __name__ == "__main__":
    main()
