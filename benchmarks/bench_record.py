"""What recording an episode costs: time against the same episode unrecorded, in one run, and the files' sizes.

    python benchmarks/bench_record.py [--repeat 7] [--ros] [--rate HZ]

Each round runs the Galbraith demo (seed 1) three ways, in turn: unrecorded, then recorded and written as
a ROS 2 bag (``.mcap``), then as a ROS 1 bag (``.bag``). It prints the medians of CPU time (the process's,
which a busy machine changes less than wall time) and of wall time, the ratio of each recorded run to the
unrecorded one, what the recording's parts cost (keeping the frames during the episode; making the
messages, serialising them and writing the bag after it), and the sizes. The first write in a process also
imports rosbags' typestore, once: that is measured apart. ``--ros`` does the same for a ROS node's episode
(examples/ros/node_2022.py), whose recording carries its own messages. ``--rate`` records at another camera
rate than the default 8 Hz (``ros.camera_rate``; a ROS node's camera then runs at it too).

The machine: its CPU model and core count, and the load average before and after.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "maps" / "galbraith.yaml"
NODE = ROOT / "examples" / "ros" / "node_2022.py"


def machine() -> str:
    model = "unknown CPU"
    with Path("/proc/cpuinfo").open() as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return f"{model}, {os.cpu_count()} cores, load average {load} (1, 5, 15 min)"


def clocked(run: Callable[[], Any]) -> tuple[float, float, Any]:
    """CPU seconds, wall seconds and result of ``run()``."""
    cpu0, wall0 = time.process_time(), time.perf_counter()
    out = run()
    return time.process_time() - cpu0, time.perf_counter() - wall0, out


def typestore_import() -> float:
    """Seconds a fresh process takes to import rosbags' two typestores, beyond importing mailsim.record."""
    code = "import time, mailsim.record; t = time.perf_counter(); from mailsim.record.store import Store; "
    code += "Store(True); Store(False); print(time.perf_counter() - t)"
    return float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)


def rounds(repeat: int, ros: bool, rate: float | None) -> None:
    from mailsim import SeedController, World
    from mailsim.cli.logs import event_line
    from mailsim.config import parse_setting
    from mailsim.control.registry import ControllerSpec
    from mailsim.episode import run_episode
    from mailsim.record import Recording, write_record

    world = World.load(MAP)
    config = world.config([parse_setting(f"ros.camera_rate={rate}")] if rate else [])
    folder = Path(tempfile.mkdtemp(prefix="bench_record."))

    def controller() -> Any:
        return ControllerSpec.parse(f"ros:{NODE}").make() if ros else SeedController()

    name = f"ros:{NODE}" if ros else "seed"

    def plain() -> Any:
        return run_episode(world, config, [7, 9, 0], 1, controller(), controller_name=name, record_trajectory=False)

    def recorded(suffix: str) -> Callable[[], Any]:
        def run() -> Any:
            recording = Recording(world, config, log_line=event_line)
            cpu, wall, result = clocked(
                lambda: run_episode(
                    world,
                    config,
                    [7, 9, 0],
                    1,
                    controller(),
                    controller_name=name,
                    record_trajectory=False,
                    observer=recording,
                )
            )
            wcpu, wwall, written = clocked(lambda: write_record(recording, folder / f"demo{suffix}"))
            return cpu, wall, wcpu, wwall, written, result

        return run

    write_record(_short(world, config, Recording), folder / "warm.mcap")  # the typestores imported
    write_record(_short(world, config, Recording), folder / "warm.bag")
    times: dict[str, list[tuple[float, float]]] = {k: [] for k in ("plain", ".mcap", ".bag")}
    parts: dict[str, list[tuple[float, float]]] = {".mcap": [], ".bag": []}
    written: dict[str, Any] = {}
    for _ in range(repeat):
        cpu, wall, result = clocked(plain)
        times["plain"].append((cpu, wall))
        for suffix in (".mcap", ".bag"):
            cpu, wall, out = clocked(recorded(suffix))
            times[suffix].append((cpu, wall))
            parts[suffix].append((out[0], out[2]))
            written[suffix] = out[4]
    who = "a ROS node (examples/ros/node_2022.py)" if ros else "the seed controller"
    print(
        f"{who}: the demo, seed 1, frames at {rate or 'the camera rate of'} {'Hz' if rate else 'its client library'}, "
        f"{result.sim_time_s:.1f} s simulated, "
        f"{result.steps} steps, {repeat} rounds (medians)"
    )
    base_cpu = statistics.median(c for c, _ in times["plain"])
    base_wall = statistics.median(w for _, w in times["plain"])
    print(f"  unrecorded                 CPU {base_cpu:6.3f} s   wall {base_wall:6.3f} s")
    for suffix in (".mcap", ".bag"):
        cpu = statistics.median(c for c, _ in times[suffix])
        wall = statistics.median(w for _, w in times[suffix])
        episode = statistics.median(e for e, _ in parts[suffix])
        write = statistics.median(w for _, w in parts[suffix])
        w = written[suffix]
        print(
            f"  recorded {suffix:<5}           CPU {cpu:6.3f} s   wall {wall:6.3f} s   = {cpu / base_cpu:.2f}x CPU, "
            f"{wall / base_wall:.2f}x wall  (episode observed {episode:.3f} s CPU, written in {write:.3f} s CPU; "
            f"{w.messages} messages on {w.topics} topics, {w.bytes / 1e6:.2f} MB)"
        )
    _sizes(folder / "demo.mcap")
    shutil.rmtree(folder, ignore_errors=True)


def _short(world: Any, config: Any, recording_type: Any) -> Any:
    from mailsim import SeedController
    from mailsim.config import apply_settings, parse_setting
    from mailsim.episode import run_episode

    short = apply_settings(config, [parse_setting("sim.max_time=2")])
    recording = recording_type(world, short)
    run_episode(world, short, [7], 1, SeedController(), observer=recording)
    return recording


def _sizes(bag: Path) -> None:
    """The share of each topic in the ROS 2 bag."""
    from rosbags.highlevel import AnyReader

    sizes: Counter[str] = Counter()
    with AnyReader([bag.with_suffix("")]) as reader:
        for connection, _, raw in reader.messages():
            sizes[connection.topic] += len(raw)
    total = sum(sizes.values())
    print("  the ROS 2 bag's messages by topic: " + ", ".join(f"{t} {s / total:.0%}" for t, s in sizes.most_common(6)))


def commands(repeat: int) -> None:
    """The whole command, in fresh processes, alternating: unrecorded and recorded."""
    folder = Path(tempfile.mkdtemp(prefix="bench_record."))
    base = [sys.executable, "-m", "mailsim", "run", "--map", str(MAP), "--deliver", "7", "9", "0", "--seed", "1", "-q"]
    walls: dict[str, list[float]] = {"plain": [], ".mcap": [], ".bag": []}
    for _ in range(repeat):
        for key, extra in (
            ("plain", []),
            (".mcap", ["--record", str(folder / "c.mcap")]),
            (".bag", ["--record", str(folder / "c.bag")]),
        ):
            t0 = time.perf_counter()
            subprocess.run([*base, *extra], capture_output=True, check=False)
            walls[key].append(time.perf_counter() - t0)
    plain = statistics.median(walls["plain"])
    print(f"the whole command, {repeat} fresh processes each (medians): mailsim run {plain:.2f} s; "
          + "; ".join(f"--record {k}: {statistics.median(walls[k]):.2f} s ({statistics.median(walls[k]) / plain:.2f}x)"
                      for k in (".mcap", ".bag")))  # fmt: skip
    print(f"  rosbags' typestores imported in a fresh process: {typestore_import():.2f} s (once per command)")
    shutil.rmtree(folder, ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--ros", action="store_true", help="also a ROS node's episode")
    parser.add_argument("--rate", type=float, default=None, help="ros.camera_rate, Hz (default: the config's, 8)")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    rounds(args.repeat, ros=False, rate=args.rate)
    if args.ros:
        rounds(max(3, args.repeat // 2), ros=True, rate=args.rate)
    commands(max(3, args.repeat // 2))
    print(f"machine after: {machine()}")


if __name__ == "__main__":
    main()
