"""Whether this machine's two cores are free: a pure-Python loop run alone and twice at once.

On a machine shared with other work, a ratio measured while something else runs on a core says more
about that something than about mailsim. The check runs ``SPIN`` (2M additions) alone and then two at
once, ``rounds`` times alternately; with both cores free the pair takes no longer than one alone (a
ratio of 1.00x), with one core busy about 2x. A machine loaded by many processes (or a host that takes the
cores for other machines) slows one loop as much as two, so the check also reads how much of the CPU time
other processes used in the second before it, and how much the host took (/proc/stat, on Linux). The
benchmarks print it beside their figures.

    python benchmarks/cores.py          # the check alone
"""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import time
from typing import NamedTuple

SPIN = "import time; t = time.perf_counter(); s = 0\nfor i in range(2_000_000): s += i\nprint(time.perf_counter() - t)"

FREE = 1.15
"""The pair's slowdown under which both cores count as free (timing jitter on an idle VM is a few per cent)."""

OTHERS = 0.10
"""The share of the machine's CPU time other processes may use with the cores still counted free: a machine
loaded by many processes slows one loop as much as two, which the pair's slowdown cannot see either."""

STEAL = 0.05
"""The share of CPU time a virtual machine's host may take for others with the cores still counted free: a
host that takes more slows a loop alone as much as two at once, which the pair's slowdown cannot see."""


class Cores(NamedTuple):
    alone_s: float
    """median seconds of the loop alone"""
    pair_s: float
    """median seconds of the slower of two loops run at once"""
    cpus: int
    steal: float | None = None
    """share of the CPU time the virtual machine's host took for others during the check (Linux), or None"""
    others: float | None = None
    """share of the machine's CPU time other processes used in the second before the check (Linux), or None"""

    @property
    def slowdown(self) -> float:
        return self.pair_s / self.alone_s

    @property
    def free(self) -> bool:
        stolen = self.steal is not None and self.steal > STEAL
        busy = self.others is not None and self.others > OTHERS
        return self.cpus >= 2 and self.slowdown <= FREE and not stolen and not busy

    def line(self) -> str:
        if self.free:
            verdict = "both cores free"
        elif self.steal is not None and self.steal > STEAL:
            verdict = "NOT free: the host takes the cores for other machines"
        elif self.others is not None and self.others > OTHERS:
            verdict = "NOT free: other processes keep the cores busy"
        else:
            verdict = "NOT free: another process shares a core"
        steal = "" if self.steal is None else f", host steal {self.steal:.0%} of the CPU time"
        if self.others is not None:
            steal += f", other processes {self.others:.0%} of it in the second before"
        return (
            f"cores check ({self.cpus} CPUs): pure-Python loop of 2M additions {self.alone_s:.3f} s alone, "
            f"{self.pair_s:.3f} s two at once: {self.slowdown:.2f}x{steal} ({verdict}; free means <= {FREE:.2f}x"
            f", steal <= {STEAL:.0%}, others <= {OTHERS:.0%})"
        )


def machine() -> str:
    """The CPU, its count and the load average: what a figure was measured on."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            cpu = next(line.split(":", 1)[1].strip() for line in info if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "unknown"
    return f"{cpu}, {os.cpu_count()} CPUs, load average {load}"


def _spin(n: int) -> list[float]:
    procs = [subprocess.Popen([sys.executable, "-c", SPIN], stdout=subprocess.PIPE, text=True) for _ in range(n)]
    return [float(p.communicate()[0].strip()) for p in procs]


def _cpu_times() -> list[int] | None:
    """The machine's CPU time counters (/proc/stat: user, nice, system, idle, iowait, irq, softirq, steal)."""
    try:
        with open("/proc/stat", encoding="utf-8") as stat:
            return [int(x) for x in stat.readline().split()[1:9]]
    except (OSError, ValueError):
        return None


def check(rounds: int = 3) -> Cores:
    """Time the loop alone and two at once, ``rounds`` times alternately; the medians."""
    alone, pair = [], []
    before = _cpu_times()
    time.sleep(1.0)  # this process idle: what the others use
    start = _cpu_times()
    for _ in range(rounds):
        alone.append(_spin(1)[0])
        pair.append(max(_spin(2)))
    end = _cpu_times()
    others = None
    if before is not None and start is not None and sum(start) > sum(before):
        idle = (start[3] + start[4]) - (before[3] + before[4])
        others = 1.0 - idle / (sum(start) - sum(before))
    steal = None
    if start is not None and end is not None and len(start) == len(end) == 8 and sum(end) > sum(start):
        steal = (end[7] - start[7]) / (sum(end) - sum(start))
    return Cores(statistics.median(alone), statistics.median(pair), os.cpu_count() or 1, steal, others)


if __name__ == "__main__":
    print(check().line())
