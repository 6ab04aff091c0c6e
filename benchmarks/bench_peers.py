"""mailsim's demo episode against IR-SIM's bare diff-drive robot: real-time factors, and their ratio.

    pip install -r benchmarks/requirements-peers.txt     # IR-SIM; this script installs nothing itself
    python benchmarks/bench_peers.py [--rounds 5]

IR-SIM (https://github.com/hanruihua/ir-sim) is the closest peer: a lightweight 2D robot simulator in
Python. Here it runs what costs it least: a world with one differential-drive robot, no obstacles, no
sensor, headless (no figure is made), with the robot shape and kinematics of its own example
``usage/02robot_world/robot_world.yaml``. It is stepped with the very commands (v, w) the seed
controller gave in the mailsim episode, from the same start pose, for the same number of steps of the
same length (0.02 s), so both simulate the same time.

mailsim runs the whole Galbraith demo (deliver 7 9 0) in this process, the map loaded once: physics,
camera, noise, the seed controller with its Bayes localizer and planner, scoring. The two alternate for
``--rounds`` rounds, one seed a round, so that a change in the machine's load hits both alike; each
round's ratio of real-time factors is printed, and their median beside the goal. A pure-Python loop
run alone and two at once says whether the cores were free (``cores.py``).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import cores

GOAL = 10.0
"""mailsim's demo episode should run at least this many times IR-SIM's bare robot's real-time factor."""

WORLD = """\
world:
  height: {size}
  width: {size}
  step_time: {dt}
  sample_time: {dt}
  offset: [{x0}, {y0}]
  control_mode: auto
  collision_mode: stop

robot:
  kinematics: {{name: diff}}
  shape: {{name: circle, radius: 0.2}}
  state: [{x}, {y}, {theta}]
"""
"""IR-SIM's world file: its robot_world.yaml's diff-drive robot, without goal, behaviour or plot keys."""


def mailsim_episode(seed: int) -> tuple[float, list[tuple[float, float]], tuple[float, float, float], float]:
    """One demo episode: its real-time factor, the commands it drove, its start pose and its time step."""
    from mailsim import SeedController, World, run_episode

    world = World.load("galbraith")
    controller = SeedController()
    commands: list[tuple[float, float]] = []
    act = controller.act

    def recorded(reading, t):  # type: ignore[no-untyped-def]
        action = act(reading, t)
        commands.append((action.v, action.w))
        return action

    # The commands are recorded in a warm-up run of the same seed, so the timed run is the demo as it is.
    controller.act = recorded  # type: ignore[method-assign]
    first = run_episode(world, world.config(), [7, 9, 0], seed, controller, record_trajectory=True)
    del controller.act
    result = run_episode(world, world.config(), [7, 9, 0], seed, SeedController(), record_trajectory=False)
    assert result.success, result.outcome
    x, y, theta = (float(v) for v in first.trajectory[0])
    return result.sim_time_s / result.wall_time_s, commands[: result.steps], (x, y, theta), result.dt


def irsim_robot(world_file: Path, commands: list[tuple[float, float]], dt: float) -> float:
    """IR-SIM's bare robot driven by ``commands``, one step each: its real-time factor."""
    import irsim

    env = irsim.make(str(world_file), headless=True, log_level="WARNING")
    step = env.step
    t0 = time.perf_counter()
    for v, w in commands:
        step([v, w])
    wall = time.perf_counter() - t0
    env.end(0)
    return len(commands) * dt / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="rounds of mailsim then IR-SIM, one seed each")
    args = parser.parse_args()
    os.environ.setdefault("MPLBACKEND", "Agg")  # IR-SIM imports matplotlib; headless, no GUI backend to try
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # the GUI backends it tried and could not use, headless
            import irsim
    except ImportError:
        print("IR-SIM is not installed here; to compare with it:")
        print(f"  pip install -r {Path(__file__).with_name('requirements-peers.txt')}")
        return
    from importlib.metadata import version

    print(f"python {sys.version.split()[0]}, {cores.machine()}")
    print(f"IR-SIM {version('ir-sim')} ({Path(irsim.__file__).parent})")
    print(cores.check().line())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, args.rounds + 1):
            ours, commands, (x, y, theta), dt = mailsim_episode(seed)
            world_file = Path(tmp) / f"world{seed}.yaml"
            world_file.write_text(WORLD.format(size=8.0, dt=dt, x0=-1.5, y0=-1.5, x=x, y=y, theta=theta))
            theirs = irsim_robot(world_file, commands, dt)
            rows.append((ours, theirs))
            print(
                f"  round {seed}: mailsim demo episode {ours:7.0f}x real time, IR-SIM bare robot {theirs:5.0f}x "
                f"({len(commands)} steps of {dt} s): {ours / theirs:5.2f}x",
                flush=True,
            )
    ratio = statistics.median(ours / theirs for ours, theirs in rows)
    print(
        f"mailsim demo episode / IR-SIM bare robot, real-time factors: median {ratio:.2f}x "
        f"(goal >= {GOAL:.0f}x: {'met' if ratio >= GOAL else 'NOT met'})"
    )
    print(cores.check().line())


if __name__ == "__main__":
    main()
