"""Tabular Q-learning of the planner on ``mailsim/MailDelivery-v0``, numpy only, trained and evaluated in
the full simulation.

    pip install "mailsim[gym,plot]"
    python examples/gym_tabular.py                        # 1000 training episodes, 150 to evaluate
    python examples/gym_tabular.py --episodes 100 --eval 20 --plot curve.png

The task: Galbraith, the seed controller's `default` noise, one random target and a random start per
episode. The agent's state is a small summary of what the environment shows it: how many offices ahead
the target is from the office the belief holds most likely (counted in the direction of travel), how sure
that belief is (four bands), and the direction. That is 11 x 4 x 2 = 88 states and 3 actions. The reward
is the environment's: minus the simulated seconds, +100 for the right delivery, -1000 for a wrong one.

After training, the greedy policy, the loop rule and the `expected` planner are each run on the same
evaluation episodes (the same seeds: the same starts, targets and noise), all in the full simulation; the
planners answer through the same environment (its ``situation``), which gives their ``mailsim run``
episodes to the bit. It prints the training time, the mean episode time and the success rate of each.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import mailsim.gym  # noqa: F401 - registers the environments
from mailsim.gym import AgentAction, MailDeliveryEnv
from mailsim.messages import DecisionKind
from mailsim.plan import PLANNERS

BANDS = np.array([0.5, 0.8, 0.92])
"""edges of the belief's confidence bands; 0.92 is the seed's delivery threshold"""
N_OFFICES = 11
N_STATES = N_OFFICES * (len(BANDS) + 1) * 2

Policy = Callable[[Any, MailDeliveryEnv], int]


def state(obs: dict[str, np.ndarray]) -> int:
    """The table row of an observation."""
    belief = obs["belief"]
    office = int(np.argmax(belief))
    pending = np.flatnonzero(obs["pending"])
    target = int(pending[0]) if len(pending) else office
    direction = int(obs["direction"])
    ahead = (target - office) * (1 if direction == 0 else -1) % N_OFFICES
    band = int(np.searchsorted(BANDS, belief[office], side="right"))
    return (ahead * (len(BANDS) + 1) + band) * 2 + direction


def train(
    episodes: int, seed: int, *, alpha: float = 0.1, epsilon: float = 0.2, **env_kwargs: Any
) -> tuple[np.ndarray, list[float], list[bool], float]:
    """Q-learning (undiscounted, epsilon-greedy with epsilon falling to 0.02); the table, each training
    episode's simulated time and success, and the wall seconds it took. ``env_kwargs`` go to ``gym.make``."""
    env = gym.make("mailsim/MailDelivery-v0", targets=1, noise="default", **env_kwargs)
    rng = np.random.default_rng(seed)
    q = np.zeros((N_STATES, len(AgentAction)))  # 0 is optimistic: every reward but a delivery's is negative
    times, wins = [], []
    wall = time.perf_counter()
    for k in range(episodes):
        obs, _ = env.reset(seed=seed if k == 0 else None)
        s = state(obs)
        eps = max(0.02, epsilon * (1 - k / (0.8 * episodes)))
        done = False
        while not done:
            a = int(rng.integers(len(AgentAction))) if rng.random() < eps else int(np.argmax(q[s]))
            obs, reward, terminated, truncated, info = env.step(a)
            s2 = state(obs)
            target = reward + (0.0 if terminated else q[s2].max())
            q[s, a] += alpha * (target - q[s, a])
            s, done = s2, terminated or truncated
        times.append(info["t"])
        wins.append(info["outcome"] == "success")
    env.close()
    return q, times, wins, time.perf_counter() - wall


def greedy(q: np.ndarray) -> Policy:
    return lambda obs, env: int(np.argmax(q[state(obs)]))


def planner(name: str) -> Policy:
    """A shipped planner as an agent: its decision at the situation the environment was stopped at."""
    made: list[Any] = [None, None]  # the episode, and the planner made for it
    kinds = {DecisionKind.DRIVE_ON: AgentAction.DRIVE_ON, DecisionKind.TURN_AROUND: AgentAction.TURN_AROUND}

    def act(obs: Any, env: MailDeliveryEnv) -> int:
        episode = env.episode
        assert episode is not None
        assert env.situation is not None
        if made[0] is not episode:  # a planner is made once per episode, from its context
            made[:] = [episode, PLANNERS[name](episode.context)]
        decision = made[1].decide(env.situation)
        return int(kinds.get(decision.kind, AgentAction.DELIVER))

    return act


def evaluate(policy: Policy, episodes: int, seed: int) -> dict[str, float]:
    """Mean simulated time, success rate and wrong-delivery rate over ``episodes`` seeded from ``seed``."""
    env = MailDeliveryEnv(targets=1, noise="default")
    times, wins, wrong = [], 0, 0
    for k in range(episodes):
        obs, info = env.reset(seed=seed if k == 0 else None)
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs, env))
            done = terminated or truncated
        times.append(info["t"])
        wins += info["outcome"] == "success"
        wrong += info["wrong"] > 0
    env.close()
    return {"mean_s": float(np.mean(times)), "success": wins / episodes, "wrong": wrong / episodes}


def plot(times: list[float], wins: list[bool], lines: dict[str, float], path: str) -> None:
    """The training curve: time to finish and success rate (moving means), with the evaluated means."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    window = max(1, len(times) // 20)
    x = np.arange(window, len(times) + 1)
    smooth = np.convolve(times, np.ones(window) / window, mode="valid")
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 5), dpi=110, sharex=True)
    ax.plot(x, smooth, label=f"Q-learning, training episodes (mean of {window})")
    for (name, value), style in zip(lines.items(), ("--", ":", "-."), strict=False):
        ax.axhline(value, linestyle=style, color="k" if name.startswith("loop") else "grey", label=name)
    ax.set_ylabel("simulated s per episode")
    ax.set_title("MailDelivery-v0, Galbraith, one random target, default noise")
    ax.legend(fontsize=8)
    bx.plot(x, np.convolve(np.asarray(wins, float), np.ones(window) / window, mode="valid"))
    bx.set_ylabel("success rate")
    bx.set_xlabel("training episode (exploring; short early episodes are wrong deliveries)")
    fig.tight_layout()
    fig.savefig(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--episodes", type=int, default=1000, help="training episodes")
    parser.add_argument("--eval", type=int, default=150, help="evaluation episodes per policy")
    parser.add_argument("--seed", type=int, default=0, help="training seed (evaluation uses seed + 1's sequence)")
    parser.add_argument("--plot", help="write the learning curve to this PNG (needs matplotlib)")
    parser.add_argument("--json", help="write the figures to this JSON file")
    args = parser.parse_args()

    q, times, wins, wall = train(args.episodes, args.seed)
    print(f"trained {args.episodes} episodes in {wall:.0f} s wall ({wall / args.episodes:.2f} s an episode)")
    eval_seed = args.seed + 1  # a different root: evaluation episodes are not training episodes
    results = {
        "q-learning": evaluate(greedy(q), args.eval, eval_seed),
        "loop": evaluate(planner("loop"), args.eval, eval_seed),
        "expected": evaluate(planner("expected"), args.eval, eval_seed),
    }
    loop = results["loop"]["mean_s"]
    for name, r in results.items():
        print(
            f"{name:11s} mean {r['mean_s']:6.1f} s  ({r['mean_s'] / loop:.2f}x loop)  "
            f"success {r['success']:.1%}  wrong {r['wrong']:.1%}   over {args.eval} episodes"
        )
    if args.plot:
        plot(times, wins, {f"{name}, evaluated": r["mean_s"] for name, r in results.items()}, args.plot)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"train_wall_s": wall, "train_times": times, "train_success": wins, "eval": results}, f)


if __name__ == "__main__":
    main()
