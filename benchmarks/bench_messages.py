"""What the simulated message classes cost a node's process: importing them, and carrying a message.

    python benchmarks/bench_messages.py [--against DIR] [--repeat 25]

Import: the median time a fresh node's process takes to import ``rospy`` and the names a course node
imports (``String``, ``Float64MultiArray``, ``UInt32``, ``Twist``, ``TwistStamped``), with the modules
byte-compiled (as ``pip install .`` leaves them) and from source (a checkout run with
PYTHONDONTWRITEBYTECODE, as CI's is); for ROS 2, the same message names. ``--against`` names another
checkout's ``mailsim/ros/sim`` (``git archive main mailsim/ros/sim | tar -x -C DIR`` makes one) to time
beside this one, the runs interleaved, and the ratio printed.

Wire: the round trip of a message through ``to_wire`` and ``from_wire`` (what crosses the pipe between the
node's process and mailsim, each way, every camera frame and command), best of five, in microseconds:
a ``Float64MultiArray`` of three doubles (the camera's colour) and a ``TwistStamped``.
"""

from __future__ import annotations

import argparse
import compileall
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

SIM = Path(__file__).resolve().parent.parent / "mailsim" / "ros" / "sim"

MESSAGES = """\
from std_msgs.msg import String, Float64MultiArray, UInt32
from geometry_msgs.msg import Twist, TwistStamped
"""
IMPORTS = {"ros1": "import rospy\n" + MESSAGES, "ros2": MESSAGES}

TIMED = "import time\nt0 = time.perf_counter()\n{imports}print(time.perf_counter() - t0)\n"

WIRE = """\
import timeit
from std_msgs.msg import Float64MultiArray
from geometry_msgs.msg import TwistStamped
from _mailsim_ros.{module} import from_wire, to_wire
colour = Float64MultiArray(data=[223.5, 223.5, 0.25])
drive = TwistStamped()
drive.twist.linear.x, drive.twist.angular.z = 0.1, 0.5
for name, msg in (("Float64MultiArray", colour), ("TwistStamped", drive)):
    best = min(timeit.repeat(lambda: from_wire(to_wire(msg)), number=20000, repeat=5)) / 20000
    assert from_wire(to_wire(msg)) == msg
    print(name, best * 1e6)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="another checkout's mailsim/ros/sim (or a folder holding it)")
    parser.add_argument("--repeat", type=int, default=25)
    args = parser.parse_args()
    trees = {"this": SIM}
    if args.against is not None:
        other = args.against
        trees["against"] = other if (other / "_mailsim_ros").is_dir() else other / "mailsim" / "ros" / "sim"
    print(f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, {platform.python_implementation()} "
          f"{platform.python_version()}, {platform.processor() or platform.machine()}")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        copies = {}
        for label, tree in trees.items():
            for compiled in (True, False):
                copy = Path(tmp) / f"{label}-{'pyc' if compiled else 'source'}"
                shutil.copytree(tree, copy, ignore=shutil.ignore_patterns("__pycache__"))
                if compiled:
                    compileall.compile_dir(copy, quiet=1)
                copies[label, compiled] = copy
        for client in ("ros1", "ros2"):
            if not (SIM / client / "std_msgs").is_dir():
                continue
            for compiled in (True, False):
                times: dict[str, list[float]] = {label: [] for label in trees}
                for _ in range(args.repeat):
                    for label in trees:
                        if (copies[label, compiled] / client / "std_msgs").is_dir():
                            times[label].append(_import_time(copies[label, compiled], client, compiled))
                medians = {label: statistics.median(t) * 1e3 for label, t in times.items() if t}
                shown = ", ".join(f"{label} {ms:.1f} ms" for label, ms in medians.items())
                ratio = f"  (this / against {medians['this'] / medians['against']:.2f})" if len(medians) == 2 else ""
                kind = "byte-compiled" if compiled else "from source"
                print(f"{client} import, {kind:13}: median of {args.repeat}: {shown}{ratio}")
        for client, module in (("ros1", "message"), ("ros2", "idl")):
            if (SIM / client / "std_msgs").is_dir():
                out = _run(copies["this", True], client, WIRE.format(module=module), compiled=True)
                for line in out.splitlines():
                    name, micros = line.split()
                    print(f"{client} wire round trip, {name:17}: {float(micros):5.2f} us")


def _import_time(sim: Path, client: str, compiled: bool) -> float:
    return float(_run(sim, client, TIMED.format(imports=IMPORTS[client]), compiled=compiled))


def _run(sim: Path, client: str, code: str, *, compiled: bool) -> str:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(sim), str(sim / client)]))
    if compiled:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return done.stdout.strip()


if __name__ == "__main__":
    main()
