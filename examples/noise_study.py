"""Success rate of the demo as the camera's colour noise grows, with the library API.

    python examples/noise_study.py [episodes per level]

For grids of settings, thousands of episodes and several workers, use ``mailsim sweep``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from mailsim import SeedController, World, apply_settings, parse_setting, run_episode

MAP = Path(__file__).resolve().parent.parent / "maps" / "galbraith.yaml"


def main(episodes: int) -> None:
    world = World.load(MAP)
    print(f"{'patch_noise':>11}  {'success':>7}  {'colours right':>13}")
    for noise in (0, 30, 60, 90):
        config = apply_settings(
            world.config(), [parse_setting("start.at=random"), parse_setting(f"camera.patch_noise={noise}")]
        )
        results = [
            run_episode(world, config, [7, 9, 0], seed, SeedController(), record_trajectory=False)
            for seed in range(episodes)
        ]
        measured = sum(len(r.measurements) for r in results)
        right = sum(r.measurements_correct for r in results) / max(measured, 1)
        success = sum(r.success for r in results) / episodes
        print(f"{noise:>11}  {success:>7.0%}  {right:>13.0%}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
