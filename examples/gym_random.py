"""A random agent on both Gymnasium environments: the smallest complete use of them.

    pip install "mailsim[gym]"
    python examples/gym_random.py              # 3 episodes of each, seed 0; --help for the options

It prints each episode's return, length and outcome; ``info`` holds the ground truth (the office truly
under the robot, the deliveries scored), which an agent must not look at but an evaluation may.
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import mailsim.gym  # noqa: F401 - registers mailsim/LineFollow-v0 and mailsim/MailDelivery-v0


def run(env_id: str, episodes: int, seed: int, **kwargs: object) -> list[tuple[float, int, dict[str, object]]]:
    """(return, steps, last info) of ``episodes`` random-action episodes, seeded from ``seed``."""
    env = gym.make(env_id, **kwargs)
    env.action_space.seed(seed)
    out = []
    for k in range(episodes):
        _, info = env.reset(seed=seed if k == 0 else None)  # later resets continue the seed's sequence
        total, steps, done = 0.0, 0, False
        while not done:
            _, reward, terminated, truncated, info = env.step(env.action_space.sample())
            total, steps, done = total + float(reward), steps + 1, terminated or truncated
        out.append((total, steps, info))
    env.close()
    return out


def parser() -> argparse.ArgumentParser:
    """The command line: the module docstring's first paragraph, and the options with their defaults."""
    summary = " ".join(__doc__.split("\n\n")[0].split())
    out = argparse.ArgumentParser(
        prog="gym_random.py", description=summary, formatter_class=argparse.ArgumentDefaultsHelpFormatter
    )
    out.add_argument("--episodes", type=int, default=3, metavar="N", help="episodes of each environment")
    out.add_argument("--seed", type=int, default=0, help="seed of the first episode and of the random actions")
    return out


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_args(argv)
    for total, steps, info in run("mailsim/MailDelivery-v0", episodes=args.episodes, seed=args.seed):
        print(
            f"MailDelivery-v0: return {total:9.1f} in {steps:2d} offices, {info['t']:6.1f} s simulated, "
            f"targets {info['targets']}: {info['outcome']}"
        )
    for total, steps, info in run("mailsim/LineFollow-v0", episodes=args.episodes, seed=args.seed, max_time=20.0):
        print(f"LineFollow-v0:   return {total:9.1f} in {steps} steps, {info['s']:.2f} m along the line at the end")


if __name__ == "__main__":
    main()
