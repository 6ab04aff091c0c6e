"""Draw docs/images/delivery_turn.png: the worked example of docs/ros.md's delivery rule, from an episode.

    python docs/images/delivery_turn.py [OUT.png]

It runs examples/ros/node_2022_right.py on the demo (Galbraith, 7 9 0, seed 1) and draws its first delivery:
on the left the robot on the floor around office 7 as it stood, at its largest turn and where the turn back
ended, with its path; on the right its heading against the heading it stood with, over the manoeuvre, with
the rule's thresholds (ros.deliver_turn, ros.back_turn, ros.back_within). Needs matplotlib (the plot extra).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Polygon

from mailsim import World, run_episode
from mailsim.render.mapimage import MapView
from mailsim.render.marks import robot_outline
from mailsim.robot import Pose
from mailsim.ros.bridge import RosNodes

ROOT = Path(__file__).resolve().parents[2]
NODE = ROOT / "examples" / "ros" / "node_2022_right.py"


def main(out: Path) -> None:
    world = World.load(ROOT / "maps" / "galbraith.yaml")
    config = world.config()
    result = run_episode(world, config, [7, 9, 0], 1, RosNodes([NODE]), controller_name=f"ros:{NODE.name}")
    first = result.deliveries[0]
    poses, dt = result.trajectory, result.dt
    t = np.arange(len(poses)) * dt
    speed = np.hypot(*np.diff(poses[:, :2], axis=0).T) / dt
    k_end = round(first.t / dt)
    k_stand = k_end
    while k_stand > 0 and speed[k_stand - 1] < config.ros.stand_speed:  # back to where the robot began to stand
        k_stand -= 1
    heading = np.degrees(np.unwrap(poses[:, 2]) - np.unwrap(poses[:, 2])[k_stand])
    window = slice(k_stand, k_end + 1)
    k_peak = k_stand + int(np.argmax(np.abs(heading[window])))
    k_drive = min(k_end + round(8 / dt), len(poses) - 1)

    fig, (ax_map, ax_turn) = plt.subplots(1, 2, figsize=(10.5, 4.2), gridspec_kw={"width_ratios": [1, 1.35]})
    view = MapView.fit(world, longest=900)
    x, y, _ = poses[k_peak]
    half = 0.6
    corner = view.to_image(x - half, y + half)
    far = view.to_image(x + half, y - half)
    ax_map.imshow(np.asarray(view.base()))
    path = view.points(poses[k_stand - round(6 / dt) : k_drive, :2])
    ax_map.plot(path[:, 0], path[:, 1], color="#1f5fbf", lw=1.5, label="path")
    for k, colour, label in (
        (k_stand, "#777777", f"stands, {t[k_stand]:.1f} s"),
        (k_peak, "#d62728", f"largest turn, {heading[k_peak]:+.0f}°"),
        (k_end, "#2ca02c", f"turn back ends, {heading[k_end]:+.0f}°"),
    ):
        outline = view.polygon(robot_outline(Pose(*poses[k])))
        ax_map.add_patch(Polygon(outline, closed=True, fill=False, ec=colour, lw=2, label=label))
    ax_map.set_xlim(corner[0], far[0])
    ax_map.set_ylim(far[1], corner[1])
    ax_map.set_xticks([])
    ax_map.set_yticks([])
    ax_map.legend(loc="lower right", fontsize=8, framealpha=0.9)
    ax_map.set_title(f"office {first.office} from above; the robot came from the right", fontsize=10)

    ros = config.ros
    shown = slice(k_stand - round(2 / dt), k_drive)
    ax_turn.plot(t[shown], heading[shown], color="#1f5fbf", lw=2, label="heading from where it stood")
    turn, back, within = (math.degrees(v) for v in (ros.deliver_turn, ros.back_turn, ros.back_within))
    ax_turn.axhspan(-within, within, color="#2ca02c", alpha=0.12, label=f"ros.back_within: ends within ±{within:.0f}°")
    ax_turn.axhline(-turn, color="#d62728", ls="--", lw=1, label=f"ros.deliver_turn: at least {turn:.0f}° to a side")
    ax_turn.annotate(
        "",
        xy=(t[k_end], heading[k_end]),
        xytext=(t[k_end], heading[k_peak]),
        arrowprops={"arrowstyle": "->", "color": "#2ca02c", "lw": 1.5},
    )
    ax_turn.text(
        t[k_end] + 0.3,
        (heading[k_end] + heading[k_peak]) / 2,
        f"back {heading[k_end] - heading[k_peak]:+.0f}°\n(ros.back_turn: at least {back:.0f}°)",
        fontsize=8,
        color="#2ca02c",
    )
    ax_turn.plot([t[k_peak]], [heading[k_peak]], "o", color="#d62728")
    ax_turn.axvline(first.t, color="#555555", lw=1, ls=":")
    ax_turn.text(first.t + 0.2, 40, "recognised:\ndelivery", fontsize=8, color="#555555")
    ax_turn.set_xlabel("simulated time, s")
    ax_turn.set_ylabel("turn, degrees (left +)")
    ax_turn.set_ylim(-160, 80)
    ax_turn.legend(loc="lower right", fontsize=8, framealpha=0.9)
    ax_turn.set_title("-135° right, then +98° back: 37° off the line, found again", fontsize=10)
    fig.suptitle(
        f"{NODE.name} at office {first.office}: a delivery (mailsim ros ... --deliver 7 9 0 --seed 1)", fontsize=11
    )
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_suffix(".png"))
