"""The synthetic downward camera: the seed's two camera topics computed from the floor raster.

The camera looks at a rectangle of floor ahead of the wheel axle (its footprint) and publishes what the
seed's instructor-provided nodes published: the mean RGB of the view (``camera_rgb``) and the horizontal
position of the line in a 640-column image (``line_idx``: 1 at the robot's left edge of view, 640 at its
right, 0 when no line is seen). The footprint is sampled on a fixed grid of points; one gather from the
floor table and one small matrix product give both topics, so a reading costs a handful of numpy calls.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from mailsim.config import CameraConfig
from mailsim.world.raster import Floor

__all__ = ["IMAGE_WIDTH", "Camera", "CameraReading"]

IMAGE_WIDTH = 640
"""Columns of the seed's camera image; ``line_idx`` is in these units (the seed's error is 320 - idx)."""

ROWS, COLS = 8, 48
"""Sample grid over the footprint: rows along the robot, columns across it (left to right)."""

LINE_MIN = 0.5
"""Least line coverage, in samples' worth, for the line to count as seen."""


class CameraReading(NamedTuple):
    """One frame of the two camera topics."""

    rgb: tuple[float, float, float]
    """Mean colour of the footprint, RGB units 0-255."""
    line_idx: int
    """Column of the line's centre, 1-640 from the robot's left; 0 = no line seen."""


class Camera:
    """Samples the floor under a footprint ``cfg.ahead`` metres in front of the axle.

    ``gaussian`` / ``uniform`` callables supply noise draws (see :mod:`mailsim.rng`); the noise-free
    reading is :meth:`sample`.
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
        # Pixel coordinates as complex numbers col + 1j*row: rotating the footprint by the heading is
        # one complex multiply. World (a, b) maps to pixel (a, -b)/res, hence the conjugate.
        self._grid = (np.conj(a + 1j * across) / res).ravel()
        self._z = np.empty_like(self._grid)
        n = ROWS * COLS
        self._weights = np.stack([np.full(n, 1.0 / n), col.ravel() / n]).astype(np.float32)
        self._table = floor.table
        self._width_px = floor.shape[1]
        self._inv_res = 1.0 / res
        self._n = n
        self.reach = cfg.ahead + math.hypot(cfg.length / 2, cfg.width / 2)
        """Farthest floor point the camera looks at, from the axle, metres."""

    def sample(self, x: float, y: float, theta: float) -> tuple[float, float, float, float]:
        """Noise-free (r, g, b, line column) at pose (x, y, theta); line column is -1 when unseen.

        The pose must keep the footprint on the floor raster (:class:`mailsim.sim.Simulation` checks).
        """
        z = self._z
        np.multiply(self._grid, complex(math.cos(theta), -math.sin(theta)), out=z)
        np.add(z, complex((x - self.floor.x0) * self._inv_res, (self.floor.y1 - y) * self._inv_res), out=z)
        flat = z.imag.astype(np.intp)
        flat *= self._width_px
        flat += z.real.astype(np.intp)
        (r, g, b, cover), (_, _, _, moment) = (self._weights @ self._table.take(flat, axis=0)).tolist()
        if cover * self._n < LINE_MIN:
            return r, g, b, -1.0
        return r, g, b, (moment / cover + 0.5) * (IMAGE_WIDTH / COLS)

    def read(
        self,
        x: float,
        y: float,
        theta: float,
        gaussian_rgb: Callable[[], float],
        gaussian_line: Callable[[], float],
        uniform_dropout: Callable[[], float],
    ) -> CameraReading:
        """One noisy frame at pose (x, y, theta)."""
        cfg = self.cfg
        r, g, b, col = self.sample(x, y, theta)
        if cfg.rgb_noise:
            s = cfg.rgb_noise
            r = min(max(r + s * gaussian_rgb(), 0.0), 255.0)
            g = min(max(g + s * gaussian_rgb(), 0.0), 255.0)
            b = min(max(b + s * gaussian_rgb(), 0.0), 255.0)
        if col < 0:
            idx = 0
        else:
            if cfg.line_noise:
                col += cfg.line_noise * gaussian_line()
            idx = min(max(round(col), 1), IMAGE_WIDTH)
            if cfg.line_dropout and uniform_dropout() < cfg.line_dropout:
                idx = 0
        return CameraReading((r, g, b), idx)
