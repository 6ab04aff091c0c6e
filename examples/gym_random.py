"""A random agent on both Gymnasium environments: the smallest complete use of them.

    pip install "mailsim[gym]"
    python examples/gym_random.py

It prints each episode's return, length and outcome; ``info`` holds the ground truth (the office truly
under the robot, the deliveries scored), which an agent must not look at but an evaluation may.
"""

from __future__ import annotations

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


def main() -> None:
    for total, steps, info in run("mailsim/MailDelivery-v0", episodes=3, seed=0):
        print(
            f"MailDelivery-v0: return {total:9.1f} in {steps:2d} offices, {info['t']:6.1f} s simulated, "
            f"targets {info['targets']}: {info['outcome']}"
        )
    for total, steps, info in run("mailsim/LineFollow-v0", episodes=3, seed=0, max_time=20.0):
        print(f"LineFollow-v0:   return {total:9.1f} in {steps} steps, {info['s']:.2f} m along the line at the end")


if __name__ == "__main__":
    main()
