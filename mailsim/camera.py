"""The synthetic downward camera: the seed's two camera topics computed from the floor raster.

The camera looks at a rectangle of floor ahead of the wheel axle (its footprint) and publishes what the
seed's instructor-provided nodes published: the mean RGB of the view (``camera_rgb``) and the horizontal
position of the line in a 640-column image (``line_idx``: 1 at the robot's left edge of view, 640 at its
right, 0 when no line is seen). The footprint is sampled on a fixed grid of points; one gather from the
floor table and one small matrix product give both topics, so a reading costs a handful of numpy calls.

Noise, in the order it is applied: each office patch's colour is offset at every visit
(``patch_noise``), the whole view is scaled by the episode's lighting gain (``gain_noise``), each channel
gets frame noise (``rgb_noise``) and is clipped to 0-255; the line position gets frame noise
(``line_noise``) and is sometimes lost (``line_dropout``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from functools import cache
from typing import Any

import numpy as np

from mailsim.config import CameraConfig
from mailsim.frozen import frozen
from mailsim.messages import CameraReading
from mailsim.rng import Gaussian, Uniform
from mailsim.world.raster import COVER_SCALE, Floor

try:  # the gather compiled (setup.py); without it, numpy gives the same sums to the bit
    from _mailsim_camera import Footprint as _Footprint  # type: ignore[import-not-found,unused-ignore]
except ImportError:  # pragma: no cover - installs without a C compiler
    _Footprint = None

_footprint_sums = _Footprint
"""What the cameras gather with: the compiled footprint's type, or None for numpy (tests set it to None)."""

COMPILED = _Footprint is not None
"""Whether the camera gathers with its compiled loop (one call a frame) rather than numpy (about ten)."""

__all__ = [
    "COMPILED",
    "IMAGE_WIDTH",
    "Camera",
    "CameraNoise",
    "CameraReading",
    "read_together",
    "single_threaded_blas",
    "stack_grids",
]

IMAGE_WIDTH = 640
"""Columns of the seed's camera image; ``line_idx`` is in these units (the seed's error is 320 - idx)."""

ROWS, COLS = 8, 48
"""Sample grid over the footprint: rows along the robot, columns across it (left to right)."""

LINE_MIN = 0.5
"""Least line coverage, in samples' worth, for the line to count as seen."""

_GRID_Q = 1024.0
"""Sample offsets are multiples of 1 / _GRID_Q pixel (see Camera.__init__)."""
_ROT_Q = float(2**30)
"""cos and sin of the heading are multiples of 1 / _ROT_Q."""

_COL_SCALE = 2 * ROWS
"""Columns are shifted row by row in steps of 1 / (2 ROWS) of a column: scaled by this, they are integers."""

_LEAST_COVER = LINE_MIN * COVER_SCALE
"""The summed line coverage below which no line is seen."""
_COLUMN_PX = IMAGE_WIDTH / COLS
"""Image columns per sample column."""

_reading = CameraReading._make
"""A CameraReading from its two fields, without the Python-level ``__new__`` (a frame is made every step)."""


@cache
def _threadpools() -> Any:
    """The process's BLAS and OpenMP pools, found once (finding them costs about a millisecond); None
    where threadpoolctl is missing (an environment installed before mailsim depended on it)."""
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:
        return None
    return ThreadpoolController()


@contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Run the block with BLAS on one thread, and give it back its threads afterwards.

    The camera's products are (2 x 384) @ (384 x 6 B): far too small to gain from BLAS threads,
    which only spin and, on a busy machine, steal the cores other episodes run on. The limit holds
    only inside the block, so a program using mailsim keeps its own numpy as it set it. Without
    threadpoolctl the block runs with BLAS as it is: the camera's sums are exact integers, so the
    results are the same to the bit, only slower on a busy machine.

    With the compiled gather the camera makes no products at all: the block runs as it is, without
    importing threadpoolctl or searching the process for its BLAS (some 10 ms of a command's start).
    """
    pools = None if _footprint_sums is not None else _threadpools()
    if pools is None:
        yield
        return
    with pools.limit(limits=1, user_api="blas"):
        yield


@frozen
class CameraNoise:
    """An episode's camera noise sources: the lighting gain and one stream per frame-noise kind."""

    gain: float
    rgb: Gaussian
    line: Gaussian
    dropout: Uniform
    patch: Gaussian


class Camera:
    """Samples the floor under a footprint ``cfg.ahead`` metres in front of the axle.

    :meth:`sample` is the noise-free view; :meth:`read` the noisy frame, once :meth:`reset` has given
    the episode's noise.
    """

    def __init__(self, floor: Floor, cfg: CameraConfig) -> None:
        self.floor, self.cfg = floor, cfg
        res = floor.resolution
        along = cfg.ahead + (np.arange(ROWS) + 0.5) / ROWS * cfg.length - cfg.length / 2
        # Each row's columns are shifted by a different fraction of the column spacing, so that together
        # the rows resolve the line's position eight times finer than one row would.
        shift = (np.arange(ROWS) + 0.5) / ROWS - 0.5
        col = np.arange(COLS)[None, :] + shift[:, None]  # (ROWS, COLS) column coordinate of each sample
        across = cfg.width / 2 - (col + 0.5) / COLS * cfg.width  # left positive
        a = np.broadcast_to(along[:, None], col.shape)
        # Each sample's offset in pixels for heading 0, as a complex number col + 1j*row: world (a, b)
        # is pixel (a, -b) / res. Rotating the footprint by the heading is then one complex multiply.
        # The offsets are rounded to 1/1024 pixel and the rotation to 2**-30, so that every product in
        # that multiply is exact: with or without fused multiply-adds (numpy uses them on some CPUs) the
        # result is the same to the bit.
        grid = (np.round(a / res * _GRID_Q) + 1j * np.round(-across / res * _GRID_Q)) / _GRID_Q
        self._grid = np.ascontiguousarray(grid.ravel())
        self._z = np.empty_like(self._grid)
        n = ROWS * COLS
        # Every table entry is an integer (see Floor.table) and so is every weight: 1, and the column
        # coordinate in sixteenths. The sums are then exact integers in double precision, whatever order
        # the matrix product adds them in, so readings are the same to the bit on any BLAS and CPU.
        self._weights = np.stack([np.ones(n), np.rint(col.ravel() * _COL_SCALE)]).astype(np.float64)
        self._columns = self._weights[1].astype(np.int64)  # the compiled gather's integer weights
        self._table = floor.table
        self._width_px = floor.shape[1]
        self._inv_res = 1.0 / res
        self._n = n
        # The compiled footprint holds the arrays and the floor's placement: a frame passes it the pose alone.
        self._sums: Callable[[float, float, float], tuple[Sequence[float], float]] | None = (
            None
            if _Footprint is None
            else _Footprint(
                self._grid, self._columns, self._table, self._width_px, floor.x0, floor.y1, self._inv_res
            ).sums
        )
        self.reach = cfg.reach
        """Farthest floor point the camera looks at, from the axle, metres."""
        self.noise: CameraNoise | None = None
        self._visit = -1  # office whose patch is in view, or -1
        self._offset = (0.0, 0.0, 0.0)  # that visit's colour offset

    def reset(self, noise: CameraNoise) -> None:
        """Start an episode with ``noise``."""
        self.noise = noise
        self._visit = -1
        self._offset = (0.0, 0.0, 0.0)
        # What a frame needs, bound once an episode: the frame then looks up nothing of the config or the noise.
        cfg = self.cfg
        self._rgb = (noise.gain, cfg.rgb_noise, noise.rgb)
        self._line = (cfg.line_noise, noise.line, cfg.line_dropout, noise.dropout)

    def _gather(self, x: float, y: float, theta: float) -> tuple[Sequence[float], float]:
        """The footprint's [r, g, b, line, office, office_id] sums over the samples, and the line's column
        moment (its coverage weighted by each sample's column, in sixteenths)."""
        if _footprint_sums is not None and self._sums is not None:
            return self._sums(x, y, theta)  # the same operations as below, in C (camera_kernel.c)
        q = _ROT_Q
        c, d = round(math.cos(theta) * q) / q, -round(math.sin(theta) * q) / q
        inv, floor = self._inv_res, self.floor
        ox, oy = (x - floor.x0) * inv, (floor.y1 - y) * inv
        z = self._z
        np.multiply(self._grid, complex(c, d), out=z)
        np.add(z, complex(ox, oy), out=z)
        flat = z.imag.astype(np.intp)
        flat *= self._width_px
        flat += z.real.astype(np.intp)
        totals, moments = (self._weights @ self._table.take(flat, axis=0)).tolist()
        return tuple(totals), moments[3]  # a tuple, as the compiled gather gives

    def _line_column(self, cover: float, moment: float) -> float:
        """The line's image column from the summed coverage (0-255 per sample) and its column moment;
        -1 when less than ``LINE_MIN`` samples' worth of line is in view."""
        if cover < _LEAST_COVER:
            return -1.0
        return (moment / (cover * _COL_SCALE) + 0.5) * _COLUMN_PX

    def sample(self, x: float, y: float, theta: float) -> tuple[float, float, float, float]:
        """Noise-free (r, g, b, line column) at pose (x, y, theta); line column is -1 when unseen.

        The pose must keep the footprint on the floor raster (:class:`mailsim.sim.Simulation` checks).
        """
        (r, g, b, cover, _, _), moment = self._gather(x, y, theta)
        n = self._n
        return r / n, g / n, b / n, self._line_column(cover, moment)

    def read(self, x: float, y: float, theta: float) -> CameraReading:
        """One noisy frame at pose (x, y, theta)."""
        sums, moment = self._gather(x, y, theta)
        return self.frame(sums, moment)

    def frame(self, sums: Sequence[float], moment: float) -> CameraReading:
        """The noisy frame of the footprint's ``sums`` and the line's column ``moment``, from a gather."""
        assert self.noise is not None, "Camera.reset() gives the episode's noise first"
        r, g, b, cover, office, office_id = sums
        n = self._n
        r, g, b = r / n, g / n, b / n
        if self.cfg.patch_noise:
            r, g, b = self._patched(r, g, b, office, office_id)
        gain, s, draw = self._rgb
        if s:
            r = gain * r + s * draw()
            g = gain * g + s * draw()
            b = gain * b + s * draw()
        else:
            r, g, b = gain * r, gain * g, gain * b
        # Clipped to 0-255 (most frames are inside: two comparisons each, no calls).
        rgb = (
            r if 0.0 <= r <= 255.0 else (0.0 if r < 0.0 else 255.0),
            g if 0.0 <= g <= 255.0 else (0.0 if g < 0.0 else 255.0),
            b if 0.0 <= b <= 255.0 else (0.0 if b < 0.0 else 255.0),
        )
        col = self._line_column(cover, moment)
        if col < 0:
            return _reading((rgb, 0))
        line_noise, line, dropout, lost = self._line
        if line_noise:
            col += line_noise * line()
        if dropout and lost() < dropout:
            return _reading((rgb, 0))
        idx = round(col)
        return _reading((rgb, idx if 1 <= idx <= IMAGE_WIDTH else (1 if idx < 1 else IMAGE_WIDTH)))

    def _patched(self, r: float, g: float, b: float, office: float, office_id: float) -> tuple[float, float, float]:
        """The mean colour with the visited patch's colour offset, for its share of the view."""
        if office <= 0.0:
            self._visit = -1
            return r, g, b
        visit = round(office_id / office) - 1  # one office in view at a time: an exact ratio
        if visit != self._visit:
            s, patch = self.cfg.patch_noise, self.noise.patch  # type: ignore[union-attr]
            self._visit, self._offset = visit, (s * patch(), s * patch(), s * patch())
        dr, dg, db = self._offset
        share = office / self._n  # the patch's share of the view
        return r + share * dr, g + share * dg, b + share * db


def stack_grids(cameras: Sequence[Camera]) -> np.ndarray:
    """The (samples, B) footprint offsets of ``cameras``, for :func:`read_together`."""
    return np.stack([c._grid for c in cameras], axis=1)  # cameras may differ in footprint, not in sample count


def read_together(
    cameras: Sequence[Camera], poses: Sequence[tuple[float, float, float]], grid: np.ndarray | None = None
) -> list[CameraReading]:
    """Each camera's noisy frame at its pose: with numpy, from one gather and one product for all of them.

    The cameras look at one floor; ``grid`` is their :func:`stack_grids`, when the caller keeps it.
    Every element of the footprints' rotation and every sum is the same operation on the same exact
    values as in :meth:`Camera.read`, so each frame is the one that camera would read alone, to the bit.
    The compiled gather (:data:`COMPILED`) reads each camera in one call, less than stacking them costs.
    """
    if not cameras:
        return []
    if _footprint_sums is not None:
        return [c.read(x, y, th) for c, (x, y, th) in zip(cameras, poses, strict=True)]
    first = cameras[0]
    floor, n = first.floor, first._n
    if grid is None:
        grid = stack_grids(cameras)
    rotation = np.array([complex(round(math.cos(th) * _ROT_Q), -round(math.sin(th) * _ROT_Q)) for _, _, th in poses])
    rotation /= _ROT_Q
    inv = first._inv_res
    offset = np.array([complex((x - floor.x0) * inv, (floor.y1 - y) * inv) for x, y, _ in poses])
    # Samples first, cameras second: the gathered rows are then one (n, 6 B) matrix and one product.
    z = grid * rotation
    z += offset
    flat = z.imag.astype(np.intp)
    flat *= first._width_px
    flat += z.real.astype(np.intp)
    gathered = first._table.take(flat, axis=0).reshape(n, -1)
    sums, moments = (first._weights @ gathered).tolist()
    return [c.frame(sums[6 * i : 6 * i + 6], moments[6 * i + 3]) for i, c in enumerate(cameras)]
