"""Tabular Q-learning of the planner, numpy only: trained on ``mailsim/MailDeliverySurrogate-v0``, evaluated
in the full simulation (``mailsim/MailDelivery-v0``).

    pip install "mailsim[gym,plot]"
    python examples/gym_tabular.py            # train 20,000 episodes, evaluate 50 a policy
    python examples/gym_tabular.py --quick    # 2,000 and 10
    python examples/gym_tabular.py --eval 200 --plot docs/images/gym_tabular.png   # the README's figures
    python examples/gym_tabular.py --train-in full --episodes 1000 --eval 0        # training, in full

The task: Galbraith, `default` noise, one random target and a random start per episode. The agent's state
is a small summary of what the environment shows it: how many offices ahead the target is from the office
the belief holds most likely (counted in the direction of travel), how sure that belief is (five bands),
and the direction: 11 x 5 x 2 = 110 states, 3 actions, never two U-turns in a row. The reward is the
environment's: minus the simulated seconds, +100 for the right delivery, -1000 for a wrong one.

Training runs in the surrogate, which replays office-to-office transitions sampled from the full
simulation (about a millisecond an episode, where the full simulation takes a tenth of a second or more).
Then the greedy policy, the loop rule and the `expected` planner are each run on the same evaluation
episodes (the same seeds: starts, targets and noise) in the full simulation; the planners answer through
the environment's ``situation``, which gives their ``mailsim run`` episodes to the bit. The three are also
run in the surrogate, on as many episodes, to show how close the surrogate is.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import textwrap
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import mailsim.gym  # noqa: F401 - registers the environments
from mailsim.gym import AgentAction, MailDeliveryEnv, SurrogateDeliveryEnv
from mailsim.messages import DecisionKind
from mailsim.plan import PLANNERS

BANDS = np.array([0.5, 0.75, 0.92, 0.99])
"""edges of the belief's confidence bands; 0.92 is the seed's delivery threshold"""
N_OFFICES = 11
N_STATES = N_OFFICES * (len(BANDS) + 1) * 2

ALL = np.arange(len(AgentAction))
NO_SECOND_TURN = np.array([AgentAction.DRIVE_ON, AgentAction.DELIVER])


def allowed_after(action: int) -> np.ndarray:
    """The actions the agent may take after ``action``: never two U-turns in a row. In the full simulation
    a second U-turn takes the robot back to the office it turned at, whose colour reads as it did and
    agrees with the belief that made it turn, so a wrong belief can send it back and forth until the time
    limit; the surrogate draws each measurement afresh and would not teach that."""
    return NO_SECOND_TURN if action == AgentAction.TURN_AROUND else ALL


def best(values: np.ndarray, allowed: np.ndarray) -> int:
    """The allowed action of the highest value (ties: the lowest)."""
    return int(allowed[np.argmax(values[allowed])])


Policy = Callable[[Any, Any, bool], int]
"""(observation, the unwrapped environment, first step of an episode) -> action"""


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


TRAINING_ENVS = {
    "surrogate": ("mailsim/MailDeliverySurrogate-v0", {"targets": 1}),
    "full": ("mailsim/MailDelivery-v0", {"targets": 1, "noise": "default"}),
}
"""Where training may run: the surrogate, or the full simulation it replays (the same task and noise)."""


def train(
    episodes: int, seed: int, *, epsilon: float = 0.3, optimism: float = 100.0, where: str = "surrogate"
) -> tuple[np.ndarray, list[float], list[bool], float]:
    """Q-learning in the surrogate, or ``where="full"`` in the full simulation (undiscounted; epsilon-greedy
    with epsilon falling to 0.01 over the first 80% of the episodes; each pair's step size 1/n^0.6 after its
    n-th visit, at least 0.02); the table, each training episode's simulated time and success, and the wall
    seconds it took."""
    env_id, kwargs = TRAINING_ENVS[where]
    env = gym.make(env_id, **kwargs)
    rng = np.random.default_rng(seed)
    # Every value starts at the right delivery's bonus, more than any episode can earn after paying its
    # seconds: untried actions look best until tried, which explores.
    q = np.full((N_STATES, len(AgentAction)), optimism)
    visits = np.zeros_like(q)
    times, wins = [], []
    wall = time.perf_counter()
    for k in range(episodes):
        obs, _ = env.reset(seed=seed if k == 0 else None)
        s, allowed = state(obs), ALL
        eps = max(0.01, epsilon * (1 - k / (0.8 * episodes)))
        done = False
        while not done:
            a = int(rng.choice(allowed)) if rng.random() < eps else best(q[s], allowed)
            obs, reward, terminated, truncated, info = env.step(a)
            s2, allowed = state(obs), allowed_after(a)
            target = reward + (0.0 if terminated else q[s2, allowed].max())
            visits[s, a] += 1
            q[s, a] += max(0.02, visits[s, a] ** -0.6) * (target - q[s, a])
            s, done = s2, terminated or truncated
        times.append(info["t"])
        wins.append(info["outcome"] == "success")
    env.close()
    return q, times, wins, time.perf_counter() - wall


def greedy(q: np.ndarray) -> Policy:
    last = [0]  # the action before this one

    def act(obs: Any, env: Any, first: bool) -> int:
        allowed = ALL if first else allowed_after(last[0])
        last[0] = best(q[state(obs)], allowed)
        return last[0]

    return act


def planner(name: str) -> Policy:
    """A shipped planner as an agent: its decision at the situation the environment stopped at."""
    made: list[Any] = [None]  # the planner, made afresh for each episode from the environment's context
    kinds = {DecisionKind.DRIVE_ON: AgentAction.DRIVE_ON, DecisionKind.TURN_AROUND: AgentAction.TURN_AROUND}

    def act(obs: Any, env: Any, first: bool) -> int:
        if first:
            made[0] = PLANNERS[name](env.planning_context)
        decision = made[0].decide(env.situation)
        return int(kinds.get(decision.kind, AgentAction.DELIVER))

    return act


def run(policy: Policy, env: Any, episodes: int, seed: int) -> dict[str, Any]:
    """Each episode's simulated time and outcome, over ``episodes`` seeded from ``seed`` (reset(seed), then reset())."""
    times, outcomes = [], []
    for k in range(episodes):
        obs, info = env.reset(seed=seed if k == 0 else None)
        done, first = False, True
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs, env, first))
            done, first = terminated or truncated, False
        times.append(float(info["t"]))
        outcomes.append(info["outcome"])
    env.close()
    return {"times": times, "outcomes": outcomes}


def baselines(episodes: int, seed: int, path: str | None) -> tuple[dict[str, Any], dict[str, float]]:
    """The loop rule's and the `expected` planner's full-simulation runs on the evaluation episodes, and
    their wall seconds; read from ``path`` when it holds these episodes' runs, else run (and kept there).
    They do not depend on the training, and cost most of the evaluation's time."""
    if path and Path(path).exists():
        kept = json.loads(Path(path).read_text(encoding="utf-8"))
        if kept["episodes"] == episodes and kept["seed"] == seed:
            return kept["runs"], kept["walls"]
    runs, walls = {}, {}
    for name in ("loop", "expected"):
        t0 = time.perf_counter()
        runs[name] = run(planner(name), MailDeliveryEnv(targets=1, noise="default"), episodes, seed)
        walls[name] = time.perf_counter() - t0
    if path:
        kept = {"episodes": episodes, "seed": seed, "runs": runs, "walls": walls}
        Path(path).write_text(json.dumps(kept), encoding="utf-8")
    return runs, walls


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a proportion k/n (95% by default)."""
    if n == 0:
        return 0.0, 1.0
    p, z2 = k / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return centre - half, centre + half


def summary(r: dict[str, Any], loop: dict[str, Any] | None) -> dict[str, Any]:
    """Mean time (with a 95% interval), success (Wilson 95%), wrong deliveries, timeouts; and the paired
    difference from the loop rule on the same episodes."""
    t = np.asarray(r["times"])
    n = len(t)
    wins = r["outcomes"].count("success")
    out: dict[str, Any] = {
        "episodes": n,
        "mean_s": float(t.mean()),
        "mean_ci": 1.96 * float(t.std(ddof=1)) / math.sqrt(n) if n > 1 else float("nan"),
        "success": wins / n,
        "success_wilson": wilson(wins, n),
        "wrong": r["outcomes"].count("wrong_delivery"),
        "timeout": r["outcomes"].count("timeout"),
    }
    if loop is not None and len(loop["times"]) == n:
        d = t - np.asarray(loop["times"])
        out["vs_loop"] = float(t.mean() / np.mean(loop["times"]))
        out["paired_diff_s"] = float(d.mean())
        out["paired_diff_ci"] = 1.96 * float(d.std(ddof=1)) / math.sqrt(n) if n > 1 else float("nan")
    return out


def plot(
    times: list[float], wins: list[bool], lines: dict[str, float], path: str, where: str = "the surrogate"
) -> None:
    """The training curve (in ``where``): time to finish and success rate (moving means), with the
    full-simulation evaluation means."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    window = max(1, len(times) // 50)
    x = np.arange(window, len(times) + 1)
    smooth = np.convolve(times, np.ones(window) / window, mode="valid")
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 5.5), dpi=110, sharex=True)
    ax.plot(x, smooth, color="C0", label=f"Q-learning while training in {where} (mean of {window})")
    styles = {"q-learning": ("C0", "--"), "loop": ("k", ":"), "expected": ("grey", "-.")}
    for name, value in lines.items():
        colour, style = styles.get(name, ("C3", "-"))
        ax.axhline(value, linestyle=style, color=colour, label=f"{name}, evaluated in the full simulation")
    ax.set_ylabel("simulated s per episode")
    ax.set_ylim(0, max([400.0, *lines.values()]) * 1.1)
    ax.set_title("MailDelivery, Galbraith, one random target, default noise")
    ax.legend(fontsize=7, loc="upper right")
    bx.plot(x, np.convolve(np.asarray(wins, float), np.ones(window) / window, mode="valid"), color="C0")
    bx.set_ylabel("success rate (training)")
    bx.set_xlabel("training episode (exploring: epsilon falls from 0.3 to 0.01 over the first 80%)")
    fig.tight_layout()
    fig.savefig(path)


QUICK = {"episodes": 2000, "eval": 10}
"""``--quick``: enough training to see the table learn, enough evaluation to see it run."""
TIMED = {
    "load": "load average 2-3",
    "runs": {"default": "52 s", "quick": "7 s", "readme": "2 minutes", "full": "3 minutes (20,000: about an hour)"},
}
"""How long the examples below took (wall time), and how busy the machine was."""


class _Help(argparse.RawDescriptionHelpFormatter):
    """The description and the examples as written; each option's default after its help, where it has one."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if action.default is not None and action.default is not False and action.default != argparse.SUPPRESS:
            text += " (default: %(default)s)"
        return text


EXAMPLES = """\
examples (times on a shared 2-core AMD EPYC virtual machine, {load}):
  python examples/gym_tabular.py
      train 20,000 episodes, evaluate 50 a policy: {default}
  python examples/gym_tabular.py --quick
      2,000 and 10: {quick}
  python examples/gym_tabular.py --eval 200 --plot docs/images/gym_tabular.png
      the README's figures: {readme}
  python examples/gym_tabular.py --train-in full --episodes 1000 --eval 0
      training in the full simulation instead, timed: {full}"""


def parser() -> argparse.ArgumentParser:
    """The command line: the module docstring's first paragraph, the options with their defaults, examples."""
    width = min(shutil.get_terminal_size().columns, 100) - 2
    summary = textwrap.fill(" ".join(__doc__.split("\n\n")[0].replace("``", "").split()), width)
    examples = EXAMPLES.format(load=TIMED["load"], **TIMED["runs"])
    out = argparse.ArgumentParser(prog="gym_tabular.py", description=summary, epilog=examples, formatter_class=_Help)
    out.add_argument("--episodes", type=int, default=20000, metavar="N", help="training episodes")
    out.add_argument("--eval", type=int, default=50, metavar="N", help="evaluation episodes a policy (0: none)")
    out.add_argument("--quick", action="store_true", help=f"train {QUICK['episodes']:,} and evaluate {QUICK['eval']}")
    out.add_argument("--train-in", choices=list(TRAINING_ENVS), default="surrogate", help="where training runs")
    out.add_argument("--seed", type=int, default=0, help="training seed (evaluation: seed + 1's sequence)")
    out.add_argument("--plot", metavar="PNG", help="write the learning curve to this PNG (needs matplotlib)")
    out.add_argument("--json", metavar="FILE", help="write the figures to this JSON file")
    out.add_argument(
        "--baselines",
        metavar="FILE",
        help="keep the loop rule's and expected's evaluation runs in FILE, and reuse them",
    )
    return out


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_args(argv)
    if args.quick:
        args.episodes, args.eval = QUICK["episodes"], QUICK["eval"]

    q, times, wins, wall = train(args.episodes, args.seed, where=args.train_in)
    where = "the surrogate" if args.train_in == "surrogate" else "the full simulation"
    print(
        f"trained {args.episodes} episodes in {where} in {wall:.1f} s wall "
        f"({1000 * wall / args.episodes:.2f} ms an episode)"
    )
    if args.eval < 1:  # training alone
        if args.plot:
            plot(times, wins, {}, args.plot, where)
        if args.json:
            with open(args.json, "w", encoding="utf-8") as f:
                json.dump({"train_wall_s": wall, "train_times": times, "train_success": wins, "q": q.tolist()}, f)
        return
    eval_seed = args.seed + 1  # a different root: evaluation episodes are not training episodes
    runs, walls = baselines(args.eval, eval_seed, args.baselines)
    t0 = time.perf_counter()
    runs = {"q-learning": run(greedy(q), MailDeliveryEnv(targets=1, noise="default"), args.eval, eval_seed), **runs}
    walls["q-learning"] = time.perf_counter() - t0
    # the surrogate's own figures on the same seeds (its starts and outcomes are drawn, not simulated)
    surrogate = {
        name: run(policy, SurrogateDeliveryEnv(targets=1), args.eval, eval_seed)
        for name, policy in (("q-learning", greedy(q)), ("loop", planner("loop")), ("expected", planner("expected")))
    }
    results = {name: summary(r, runs["loop"]) for name, r in runs.items()}
    in_surrogate = {name: summary(r, surrogate["loop"]) for name, r in surrogate.items()}
    print(f"evaluated on the same {args.eval} episodes (seeds of SeedSequence({eval_seed})), full simulation:")
    print(
        f"{'policy':11s} {'mean s':>14s} {'vs loop':>8s} {'paired diff s':>15s} "
        f"{'success (Wilson 95%)':>24s} wrong timeout wall"
    )
    for name, r in results.items():
        lo, hi = r["success_wilson"]
        diff = f"{r['paired_diff_s']:+7.1f} ± {r['paired_diff_ci']:4.1f}"
        print(
            f"{name:11s} {r['mean_s']:7.1f} ± {r['mean_ci']:4.1f} {r['vs_loop']:7.2f}x {diff:>15s} "
            f"{r['success']:7.1%} [{lo:.1%}, {hi:.1%}] {r['wrong']:5d} {r['timeout']:7d} {walls[name]:4.0f}s"
        )
    print("the same policies in the surrogate (same seeds):")
    for name, r in in_surrogate.items():
        lo, hi = r["success_wilson"]
        print(
            f"{name:11s} {r['mean_s']:7.1f} ± {r['mean_ci']:4.1f} {r['vs_loop']:7.2f}x  "
            f"success {r['success']:.1%} [{lo:.1%}, {hi:.1%}]"
        )
    if args.plot:
        plot(times, wins, {name: r["mean_s"] for name, r in results.items()}, args.plot, where)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(
                {
                    "train_wall_s": wall,
                    "train_times": times,
                    "train_success": wins,
                    "eval": results,
                    "surrogate": in_surrogate,
                    "q": q.tolist(),
                },
                f,
            )


if __name__ == "__main__":
    main()
