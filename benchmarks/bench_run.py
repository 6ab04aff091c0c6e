"""How fast one Galbraith demo episode runs: real-time factor, steps per second, start-up, memory.

    python benchmarks/bench_run.py [--repeat 15]

Prints the median over the repeats of the episode loop alone (headless, in-process, map already
loaded), and of the whole ``mailsim run --map maps/galbraith.yaml --deliver 7 9 0`` command in a fresh
process (start-up, imports, map loading included; the map cache warm), with the command's peak memory.

Then the ratios that hold from machine to machine, each measured in this run beside its goal:

- start-up overhead: the command's wall time minus its episode's own ``wall_time_s``, as a multiple
  of ``python -c "import numpy, pymunk"`` (goal: at most 1.3x);
- ``mailsim --help``, ``--version``, shell completion and an argument error, each as a multiple of that
  import (goal: at most 1.0x: none of them loads a numeric library);
- two demo episodes at once: each one's speed as a share of one run alone (medians of alternating
  rounds), next to the same share for a pure-Python loop, which says whether the two cores were free.

A pure-Python loop run alone and two at once, first and last (``cores.py``), says how loaded the machine was.
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import cores

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"


def episode_loop(repeat: int) -> None:
    from mailsim import SeedController, World, camera, run_episode

    world = World.load(MAP)
    config = world.config()
    run_episode(world, config, [7, 9, 0], 0, SeedController())  # warm-up: builds the floor table

    def walls(seeds: range) -> tuple[list[float], list[float], list[float]]:
        rtf, steps_per_s, wall = [], [], []
        for seed in seeds:
            result = run_episode(world, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
            assert result.success, result.outcome
            rtf.append(result.sim_time_s / result.wall_time_s)
            steps_per_s.append(result.steps / result.wall_time_s)
            wall.append(result.wall_time_s)
        return rtf, steps_per_s, wall

    gather = "compiled" if camera.COMPILED else "numpy (no compiled gather here)"
    rtf, steps_per_s, wall = walls(range(repeat))
    print(f"episode loop ({repeat} seeds, ~230 s simulated, ~11,540 steps each; camera gather: {gather}):")
    print(f"  real-time factor   median {statistics.median(rtf):8.0f}x   (min {min(rtf):.0f}x)")
    print(f"  steps per second   median {statistics.median(steps_per_s):8.0f}")
    print(f"  wall per episode   median {statistics.median(wall):8.3f} s")
    if camera.COMPILED:  # the same episodes with the numpy gather, interleaved with the compiled one
        compiled, with_numpy = [], []
        sums = camera._footprint_sums
        for seed in range(max(3, repeat // 3)):
            compiled += walls(range(seed, seed + 1))[2]
            camera._footprint_sums = None
            try:
                with_numpy += walls(range(seed, seed + 1))[2]
            finally:
                camera._footprint_sums = sums
        ratio = statistics.median(with_numpy) / statistics.median(compiled)
        print(f"  the same episodes with the numpy gather: {ratio:.2f}x the compiled gather's wall time")


MAILSIM = [sys.executable, "-m", "mailsim"]
DEMO = [*MAILSIM, "run", "--map", str(MAP), "--deliver", "7", "9", "0", "--seed", "1", "-q"]
IMPORT = [sys.executable, "-c", "import numpy, pymunk"]
COMPLETION = {"_MAILSIM_COMPLETE": "complete_bash", "COMP_WORDS": "mailsim run --map gal", "COMP_CWORD": "3"}
LIGHT = {  # what a user waits for before any work: each should cost no more than the import above
    "mailsim --help": ([*MAILSIM, "--help"], None, 0),
    "mailsim --version": ([*MAILSIM, "--version"], None, 0),
    "completion of --map gal": (MAILSIM, COMPLETION, 0),
    "an argument error (run --bogus)": ([*MAILSIM, "run", "--bogus"], None, 2),
}
STARTUP_GOAL, LIGHT_GOAL = 1.3, 1.0


def _timed(command: list[str], env: dict[str, str] | None = None, expect: int = 0) -> tuple[float, str, float]:
    """Wall seconds, stdout and peak resident memory (MB) of ``command`` in a fresh process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env=None if env is None else {**os.environ, **env},
    )
    assert proc.stdout is not None
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != expect:
        raise subprocess.CalledProcessError(proc.returncode, command)
    return wall, out, usage.ru_maxrss / 1024


def whole_command(repeat: int) -> None:
    # `pip install .` leaves mailsim's modules byte-compiled; a checkout run with PYTHONDONTWRITEBYTECODE
    # set would compile them at every start. Measure the installed case.
    compileall.compile_dir(ROOT / "mailsim", quiet=1)
    subprocess.run([*DEMO, "--json"], check=False, capture_output=True)  # warms the map cache
    walls, overheads, imports, peaks = [], [], [], []
    light: dict[str, list[float]] = {name: [] for name in LIGHT}
    for _ in range(repeat):  # interleaved, so that a change in the machine's load hits all alike
        wall, out, peak = _timed([*DEMO, "--json"])
        walls.append(wall)
        peaks.append(peak)
        overheads.append(wall - json.loads(out)["wall_time_s"])
        imports.append(_timed(IMPORT)[0])
        for name, (command, env, expect) in LIGHT.items():
            light[name].append(_timed(command, env, expect)[0])
    med = statistics.median
    print(f"whole `mailsim run` command ({repeat} runs, fresh process each, map cache warm, modules byte-compiled):")
    print(f"  wall               median {med(walls):8.3f} s   (min {min(walls):.3f} s)")
    print(f"  start-up overhead  median {med(overheads):8.3f} s   (wall minus the episode's wall_time_s)")
    print(f"  import numpy, pymunk median {med(imports):6.3f} s")
    ratio = med(overheads) / med(imports)
    goal = f"goal <= {STARTUP_GOAL}x: {_verdict(ratio, STARTUP_GOAL)}"
    print(f"  start-up overhead / import numpy, pymunk: {ratio:.2f}x   ({goal})")
    print(f"commands that do no work ({repeat} runs each, interleaved with the above), / import numpy, pymunk:")
    for name, times in light.items():
        ratio = med(times) / med(imports)
        goal = f"goal <= {LIGHT_GOAL}x: {_verdict(ratio, LIGHT_GOAL)}"
        print(f"  {name:32s} {med(times):6.3f} s  {ratio:5.2f}x   ({goal})")
    # every run's peak: one far above the others is a run that did more (rasterised its map, say)
    print(f"  peak memory        {max(peaks):8.1f} MB   (each run: {', '.join(f'{p:.1f}' for p in peaks)})")


def _verdict(ratio: float, goal: float) -> str:
    return "met" if ratio <= goal else "NOT met"


SPIN = cores.SPIN


def _episodes_child(episodes: int) -> float:
    """Seconds of episode wall time per simulated second over ``episodes`` demo episodes, in this process."""
    from mailsim import SeedController, World, run_episode

    world = World.load(MAP)
    config = world.config()
    run_episode(world, config, [7, 9, 0], 0, SeedController(), record_trajectory=False)  # warm-up
    wall = sim = 0.0
    for seed in range(1, episodes + 1):
        result = run_episode(world, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
        wall, sim = wall + result.wall_time_s, sim + result.sim_time_s
    return wall / sim


def _together(command: list[str], n: int) -> list[float]:
    procs = [subprocess.Popen(command, stdout=subprocess.PIPE, text=True) for _ in range(n)]
    return [float(p.communicate()[0].strip().splitlines()[-1]) for p in procs]


def two_at_once(episodes: int, rounds: int) -> None:
    """Each of two simultaneous demo loops' speed as a share of one alone; and the same for pure Python.

    Alone and in pairs alternate for ``rounds`` rounds and the medians are compared, so that a change in
    the machine's load during the measurement hits both alike.
    """
    spin = [sys.executable, "-c", SPIN]
    loop = [sys.executable, __file__, "--episodes-child", str(episodes)]
    spin_alone, spin_pair, alone, pair = [], [], [], []
    for _ in range(rounds):
        spin_alone.append(_together(spin, 1)[0])
        spin_pair.append(max(_together(spin, 2)))
        alone.append(_together(loop, 1)[0])
        pair.append(max(_together(loop, 2)))
    med = statistics.median
    print(f"two at once ({episodes} demo episodes each, {rounds} rounds; speed of each vs one alone, medians):")
    print(f"  pure-Python loop    {med(spin_alone) / med(spin_pair):5.2f}x   (1.00x: the two cores were free)")
    print(f"  demo episodes       {med(alone) / med(pair):5.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--pair-episodes", type=int, default=5, help="episodes of each of the two loops at once")
    parser.add_argument("--pair-rounds", type=int, default=3, help="rounds of alone-then-together, for medians")
    parser.add_argument("--episodes-child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.episodes_child:
        print(_episodes_child(args.episodes_child))
        return
    print(f"python {sys.version.split()[0]} on {sys.platform}; {cores.machine()}")
    print(cores.check().line())
    episode_loop(args.repeat)
    whole_command(max(3, args.repeat // 3))
    two_at_once(args.pair_episodes, args.pair_rounds)
    print(cores.check().line())


if __name__ == "__main__":
    main()
