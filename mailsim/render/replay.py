"""A top-down replay of a finished episode as a GIF (or an MP4 with the ``video`` extra).

The map and the panel's fixed parts are drawn once into a base picture; each frame is a copy of it
with the moment's overlays: the trail so far, the robot and its camera's footprint, and the panel's
time, state, belief bars and events. Frames share one palette made from the base and the overlay
colours, so the GIF needs no per-frame palette and stays small.
"""

from __future__ import annotations

import importlib
import importlib.util
import math
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from mailsim.episode import EpisodeResult
from mailsim.errors import OutputError
from mailsim.files import check_output, save_atomic
from mailsim.render.mapimage import XY, MapView
from mailsim.render.marks import (
    BODY,
    BODY_EDGE,
    CAMERA,
    HEADING,
    OVERLAY_COLOURS,
    TRAIL,
    camera_outline,
    end_mark,
    heading_mark,
    map_badges,
    robot_outline,
)
from mailsim.render.panel import Bar, BeliefPanel
from mailsim.render.timeline import Timeline, frame_times
from mailsim.sim import World

__all__ = ["Replay", "render_gif", "require_video_writer", "video_writer_available"]

PANEL_WIDTH = 400
MIN_HEIGHT = 600
TRAIL_STEP = 1.5
"""pixels of path between the trail's points"""
CAPTURE = 11.0
"""RGB distance within which a fitted palette colour could take pixels of an exact one: twice the
reach (3 * sqrt(3)) of Pillow's 4x4x4 palette-lookup cells, plus rounding"""
HOLD_LAST = 2.0
"""seconds the GIF rests on its last frame before looping"""


class Replay:
    """Frames of ``result`` on ``world``: :meth:`frame_at` draws the episode as it was at time ``t``.

    The map is ``map_size`` pixels along the loop's longer side, the panel beside it. ``speedup`` is
    shown in the panel when given; ``frame_step`` (simulated seconds between frames) sets how many
    decimals the clock shows, so that consecutive frames always differ.
    """

    def __init__(
        self,
        result: EpisodeResult,
        world: World,
        *,
        map_size: int = 600,
        speedup: float | None = None,
        frame_step: float = 0.1,
    ) -> None:
        self.result, self.world = result, world
        self.timeline = Timeline(result, len(world.spec.offices))
        self.view = MapView.fit(world, map_size)
        w, h = self.view.size
        self.size = (w + PANEL_WIDTH, max(h, MIN_HEIGHT))
        targets = " ".join(map(str, result.targets))
        seed = "" if result.seed is None else f", seed {result.seed}"
        self.panel = BeliefPanel(
            world,
            (w, 0, self.size[0], self.size[1]),
            title=f"{result.map_name}{seed}: deliver {targets}",
            threshold=result.delivery_confidence,
            speedup=speedup,
            time_decimals=min(3, max(1, math.ceil(-math.log10(frame_step) - 1e-9))) if frame_step > 0 else 3,
        )
        path = self.view.points(result.trajectory[:, :2])
        travelled = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
        bucket = np.floor(travelled / TRAIL_STEP)
        self._trail_idx = np.flatnonzero(np.diff(bucket, prepend=-1.0) > 0)
        self._trail_xy: list[XY] = [(float(c), float(r)) for c, r in path[self._trail_idx]]
        self._path = path
        self._base: Image.Image | None = None

    @property
    def base(self) -> Image.Image:
        """The static picture: the map with office ids, and the panel's fixed parts."""
        if self._base is None:
            image = Image.new("RGB", self.size, (255, 255, 255))
            image.paste(self.view.base(), (0, 0))
            self.panel.draw_static(ImageDraw.Draw(image))
            self._base = image
        return self._base

    def robot_pixel(self, t: float) -> XY:
        """Image (column, row) of the robot's axle at time ``t``."""
        x, y, _ = self.timeline.pose(t)
        return self.view.to_image(x, y)

    def bars(self, t: float) -> list[Bar]:
        """The belief bars as drawn at time ``t``."""
        return self.panel.bars(self.timeline.belief(t))

    def frame_at(self, t: float) -> Image.Image:
        """The episode at simulated time ``t``, as an RGB image of :attr:`size`."""
        image = self.base.copy()
        # The map's overlays go on the map alone, so a robot past its edge never covers the panel.
        scene = image.crop((0, 0, *self.view.size))
        draw = ImageDraw.Draw(scene)
        tl, view = self.timeline, self.view
        k = tl.index(t)
        trail = self._trail_xy[: int(np.searchsorted(self._trail_idx, k, side="right"))]
        here = (float(self._path[k, 0]), float(self._path[k, 1]))
        if trail:
            draw.line([*trail, here], fill=TRAIL, width=3, joint="curve")
        targets = tl.targets(t)
        map_badges(draw, view, targets)
        pose = tl.pose(t)
        ended = t >= tl.duration
        if ended:  # under the robot, which stays visible on its last frame
            end_mark(draw, view, pose, self.result.outcome, self.result.success)
        draw.polygon(view.polygon(camera_outline(pose, self.result.config.camera)), outline=CAMERA, width=2)
        draw.polygon(view.polygon(robot_outline(pose)), fill=BODY, outline=BODY_EDGE, width=1)
        draw.polygon(view.polygon(heading_mark(pose)), fill=HEADING)
        image.paste(scene, (0, 0))
        self.panel.draw(
            ImageDraw.Draw(image),
            t=t,
            state=f"ended: {self.result.outcome.replace('_', ' ')}" if ended else tl.state(t),
            outcome=self.result.success if ended else None,
            direction=tl.direction(t) if tl.turns else None,
            belief=tl.belief(t),
            robot_office=self.world.office_under(pose.x, pose.y),
            targets=targets,
            log=tl.log(t),
        )
        return image

    def frames(self, times: Iterable[float]) -> Iterator[Image.Image]:
        """:meth:`frame_at` for each of ``times``."""
        for t in times:
            yield self.frame_at(t)

    def palette(self, samples: Sequence[Image.Image]) -> Image.Image:
        """A palette image for :meth:`PIL.Image.Image.quantize` that keeps the drawn colours exact.

        It holds every overlay colour and the map's own colours, and fills the rest of its 256 entries
        with colours fitted to ``samples`` (anti-aliased edges and text). Pillow maps a pixel to the
        palette entry nearest its 4x4x4 cell rather than to the pixel itself, so fitted colours that
        close to an exact one are left out: they would capture it.
        """
        spec = self.world.spec
        named = [*OVERLAY_COLOURS, spec.floor, spec.line_colour, *spec.palette.values()]
        exact = np.array(list(dict.fromkeys((int(r), int(g), int(b)) for r, g, b in named)), dtype=float)
        strip = Image.new("RGB", (sum(s.width for s in samples), max(s.height for s in samples)))
        x = 0
        for s in samples:
            strip.paste(s, (x, 0))
            x += s.width
        fitted = strip.quantize(256 - len(exact), method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
        extra = np.array(fitted.getpalette() or [], dtype=float).reshape(-1, 3)[: 256 - len(exact)]
        clear = np.linalg.norm(extra[:, None, :] - exact[None, :, :], axis=2).min(axis=1) > CAPTURE
        colours = np.concatenate([exact, extra[clear]]).astype(int).ravel().tolist()
        pal = Image.new("P", (1, 1))
        pal.putpalette(colours + [0] * (768 - len(colours)))
        return pal


def render_gif(result: EpisodeResult, world: World, path: str | Path, *, fps: float = 10, speedup: float = 20) -> int:
    """Write a replay of ``result`` to ``path`` (``.gif``, or ``.mp4`` with the ``video`` extra).

    Frame k shows simulated time ``k * speedup / fps`` and a last frame shows the end, so there are
    ``ceil(sim_time_s * fps / speedup) + 1`` frames (see :func:`~mailsim.render.timeline.frame_times`);
    they play at ``fps``. Returns the number of frames.
    """
    path = Path(path)
    suffix = check_output(path, (".gif", ".mp4"))
    require_video_writer(path)
    times = frame_times(result.sim_time_s, fps, speedup)
    replay = Replay(result, world, speedup=speedup, frame_step=speedup / fps)
    if suffix == ".mp4":
        _write_mp4(replay, times, path, fps)
        return len(times)
    middle = replay.frame_at(times[len(times) // 2])
    palette = replay.palette([replay.frame_at(0.0), middle, replay.frame_at(times[-1])])
    frames = (f.quantize(palette=palette, dither=Image.Dither.NONE) for f in replay.frames(times))
    first = next(frames)
    durations = [1000.0 / fps] * len(times)
    durations[-1] = max(durations[-1], HOLD_LAST * 1000.0)
    # optimize=True lets Pillow write unchanged pixels as transparent: a third of the size, for a little time.
    save_atomic(
        path,
        lambda tmp: first.save(
            tmp, format="GIF", save_all=True, append_images=frames, duration=durations, loop=0, optimize=True
        ),
    )
    return len(times)


def video_writer_available() -> bool:
    """Whether imageio and its ffmpeg plugin (the ``video`` extra) are installed."""
    return all(importlib.util.find_spec(name) is not None for name in ("imageio", "imageio_ffmpeg"))


def require_video_writer(path: str | Path, what: str = "") -> None:
    """Refuse, before any work, an ``.mp4`` output when the ``video`` extra is missing."""
    path = Path(path)
    if path.suffix.lower() == ".mp4" and not video_writer_available():
        name = f"{what} {path}" if what else str(path)
        raise OutputError(f"{name}: writing .mp4 needs the 'video' extra: pip install 'mailsim[video]'")


def _write_mp4(replay: Replay, times: list[float], path: Path, fps: float) -> None:
    require_video_writer(path)
    imageio = importlib.import_module("imageio.v2")
    w, h = replay.size
    pad_w, pad_h = -w % 16, -h % 16  # H.264 works in 16-pixel blocks

    def write(tmp: Path) -> None:
        with imageio.get_writer(tmp, format="FFMPEG", fps=fps, codec="libx264", quality=7) as writer:
            for frame in replay.frames(times):
                a = np.asarray(frame)
                if pad_w or pad_h:
                    a = np.pad(a, ((0, pad_h), (0, pad_w), (0, 0)), constant_values=255)
                writer.append_data(a)

    save_atomic(path, write)
