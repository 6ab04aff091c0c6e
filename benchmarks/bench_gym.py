"""Steps per second of the Gymnasium environments: single, and vectorised over 2 workers (sync, async).

    python benchmarks/bench_gym.py                 # the README's figures
    python benchmarks/bench_gym.py --seconds 3     # a quicker look

Each environment takes random actions for about ``--seconds`` of wall time per form. The baseline, measured
in the same run on the same machine, is mailsim itself without Gymnasium: ``Episode.step`` driven with a
fixed command (for LineFollow-v0) and ``run_episode`` with the seed controller (for MailDelivery-v0, whose
one step is one office). Printed: steps per second, physics steps per second, and the ratio of physics
steps per second to the baseline's (1.00x = no overhead; the vectorised forms can exceed it by using both
cores). The surrogate (``MailDeliverySurrogate-v0``, which simulates no physics) is measured single, its
steps per second as a ratio to ``MailDelivery-v0``'s single steps per second in the same run.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import gymnasium as gym
import numpy as np

import mailsim.gym  # noqa: F401 - registers the environments
from mailsim.control.seed import SeedController
from mailsim.episode import Episode, run_episode
from mailsim.gym.common import world
from mailsim.layers import layered_settings
from mailsim.messages import Action
from mailsim.task import RandomTargets

KWARGS = {"mailsim/LineFollow-v0": {"max_time": 60.0}, "mailsim/MailDelivery-v0": {}}


def baseline_line(seconds: float) -> float:
    """Physics steps per second of a bare Episode driven straight on (the LineFollow-v0 work)."""
    galbraith = world("galbraith")
    config = galbraith.config(layered_settings(start="random", max_time=60.0))
    steps, k, t0 = 0, 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        episode = Episode(galbraith, config, (0,), seed=k, record_trajectory=False)
        while not episode.done:
            episode.step(Action(0.1, 0.0))
            steps += 1
        k += 1
    return steps / (time.perf_counter() - t0)


def baseline_delivery(seconds: float) -> float:
    """Physics steps per second of ``run_episode`` with the seed controller (the MailDelivery-v0 work)."""
    galbraith = world("galbraith")
    config = galbraith.config(layered_settings(start="random"))
    steps, k, t0 = 0, 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        result = run_episode(galbraith, config, RandomTargets(1), k, SeedController(), record_trajectory=False)
        steps += result.steps
        k += 1
    return steps / (time.perf_counter() - t0)


def single(env_id: str, seconds: float) -> tuple[float, float]:
    """(env steps, physics steps) per second of one environment."""
    env = gym.make(env_id, **KWARGS[env_id])
    env.action_space.seed(0)
    env.reset(seed=0)
    steps = physics = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        before = env.unwrapped.episode.sim.steps  # type: ignore[attr-defined]
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        physics += env.unwrapped.episode.sim.steps - before  # type: ignore[attr-defined]
        steps += 1
        if terminated or truncated:
            env.reset()
    wall = time.perf_counter() - t0
    env.close()
    return steps / wall, physics / wall


def surrogate(seconds: float) -> float:
    """Steps per second of one surrogate environment with random actions."""
    env = gym.make("mailsim/MailDeliverySurrogate-v0")
    env.action_space.seed(0)
    env.reset(seed=0)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        steps += 1
        if terminated or truncated:
            env.reset()
    wall = time.perf_counter() - t0
    env.close()
    return steps / wall


def vector(env_id: str, mode: str, seconds: float, workers: int) -> tuple[float, float]:
    """(env steps, physics steps) per second, summed over ``workers`` sub-environments."""
    envs = gym.make_vec(env_id, num_envs=workers, vectorization_mode=mode, **KWARGS[env_id])
    envs.action_space.seed(0)
    _, info = envs.reset(seed=list(range(workers)))
    steps = physics = 0
    last_t = np.asarray(info["t"], dtype=float)
    dt = 0.02
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        *_, info = envs.step(envs.action_space.sample())
        t = np.asarray(info["t"], dtype=float)
        # Simulated time advanced is physics steps x dt; a finished episode's step ran to its end, and the
        # next step (next-step autoreset) resets it without moving.
        physics += round(float(np.clip(t - last_t, 0.0, None).sum()) / dt)
        last_t = t
        steps += workers
    wall = time.perf_counter() - t0
    envs.close()
    return steps / wall, physics / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="wall seconds per measurement")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(
        f"{os.cpu_count()} cores, {sys.platform}, {args.seconds:g} s a measurement, {args.workers} workers, "
        f"load average {load()} at the start"
    )
    baselines = {
        "mailsim/LineFollow-v0": baseline_line(args.seconds),
        "mailsim/MailDelivery-v0": baseline_delivery(args.seconds),
    }
    print(f"{'environment':26s} {'form':12s} {'steps/s':>10s} {'physics/s':>10s} {'vs mailsim':>10s}")
    single_steps = {}
    for env_id, base in baselines.items():
        print(f"{env_id:26s} {'baseline':12s} {'':>10s} {base:10.0f} {1.0:9.2f}x")
        rows = [("single", single(env_id, args.seconds))]
        single_steps[env_id] = rows[0][1][0]
        rows += [
            (f"{mode} x{args.workers}", vector(env_id, mode, args.seconds, args.workers)) for mode in ("sync", "async")
        ]
        for form, (steps, physics) in rows:
            print(f"{env_id:26s} {form:12s} {steps:10.1f} {physics:10.0f} {physics / base:9.2f}x")
    full = single_steps["mailsim/MailDelivery-v0"]
    fast = surrogate(args.seconds)
    print(
        f"mailsim/MailDeliverySurrogate-v0 single: {fast:.0f} steps/s, {fast / full:.0f}x MailDelivery-v0's {full:.1f}"
    )
    print(f"load average {load()} at the end (other work on the machine shifts the ratios)")


def load() -> str:
    """The machine's 1-minute load average, or ``?`` where the OS does not say."""
    return f"{os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else "?"


if __name__ == "__main__":
    main()
