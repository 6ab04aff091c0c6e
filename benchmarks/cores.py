"""Whether this machine's two cores are free: a pure-Python loop run alone and twice at once.

On a machine shared with other work, a ratio measured while something else runs on a core says more
about that something than about mailsim. The check runs ``SPIN`` (2M additions) alone and then two at
once, ``rounds`` times alternately; with both cores free the pair takes no longer than one alone (a
ratio of 1.00x), with one core busy about 2x. The benchmarks print it beside their figures.

    python benchmarks/cores.py          # the check alone
"""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
from typing import NamedTuple

SPIN = "import time; t = time.perf_counter(); s = 0\nfor i in range(2_000_000): s += i\nprint(time.perf_counter() - t)"

FREE = 1.15
"""The pair's slowdown under which both cores count as free (timing jitter on an idle VM is a few per cent)."""


class Cores(NamedTuple):
    alone_s: float
    """median seconds of the loop alone"""
    pair_s: float
    """median seconds of the slower of two loops run at once"""
    cpus: int

    @property
    def slowdown(self) -> float:
        return self.pair_s / self.alone_s

    @property
    def free(self) -> bool:
        return self.cpus >= 2 and self.slowdown <= FREE

    def line(self) -> str:
        verdict = "both cores free" if self.free else "NOT free: another process shares a core"
        return (
            f"cores check ({self.cpus} CPUs): pure-Python loop of 2M additions {self.alone_s:.3f} s alone, "
            f"{self.pair_s:.3f} s two at once: {self.slowdown:.2f}x ({verdict}; free means <= {FREE:.2f}x)"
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


def check(rounds: int = 3) -> Cores:
    """Time the loop alone and two at once, ``rounds`` times alternately; the medians."""
    alone, pair = [], []
    for _ in range(rounds):
        alone.append(_spin(1)[0])
        pair.append(max(_spin(2)))
    return Cores(statistics.median(alone), statistics.median(pair), os.cpu_count() or 1)


if __name__ == "__main__":
    print(check().line())
