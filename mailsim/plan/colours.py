"""Which colours the camera's noise can mistake for which: what a calibration of the camera would measure.

The seed's colour reading is the palette code nearest the view's mean RGB
(:func:`mailsim.control.perception.nearest_colour`). The camera's noise moves that mean: each patch's
colour is offset at every visit (``camera.patch_noise``), the view is scaled by the lighting gain
(``camera.gain_noise``) and each frame gets noise of its own (``camera.rgb_noise``), clipped to 0-255.
:func:`confusions` integrates that noise over the palette, taking every channel's offsets as one
Gaussian of the summed variance and the patch as filling the view (the worst case: a share of floor
in the view dilutes the patch's offset). On the Galbraith palette, yellow (255, 255, 0) and orange
(255, 174, 0) are 81 apart in green only, so the seed preset's 30 RGB units of patch light mistake
one for the other 8% of the time and any other pair under 0.1%; mailsim's default 2 units of frame
noise mistake none. The localizer's model (``localizer.p_correct``) knows none of this: it shares
every misreading equally among the other colours.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import numpy as np

from mailsim.config import CameraConfig

__all__ = ["confusions"]

_SPAN = 5.0
"""the quadrature covers +-5 sigma on each channel: a misreading rarer than about 3e-7 is none"""


def confusions(codes: Sequence[Sequence[int]], camera: CameraConfig, points: int = 41) -> np.ndarray:
    """(K, K): P(reading palette colour c | the patch is palette colour t) at ``[c, t]``; columns sum to 1.

    A midpoint rule over ``points`` offsets a channel, from -5 to +5 sigma, weighted by the normal
    density; deterministic, and the same for the same palette and camera noise.

    >>> from mailsim.config import CameraConfig
    >>> codes = [(72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0)]
    >>> confusions(codes, CameraConfig()).round(3).tolist()[1]  # orange read, by true colour
    [0.0, 1.0, 0.0, 0.0]
    >>> seed = confusions(codes, CameraConfig(patch_noise=30.0))  # yellow -> orange, back, purple -> green
    >>> print(f"{seed[1, 3]:.3f} {seed[3, 1]:.3f} {seed[0, 2]:.3f}")
    0.084 0.084 0.000
    """
    key = tuple(tuple(int(c) for c in code) for code in codes)
    return _confusions(key, camera.patch_noise, camera.rgb_noise, camera.gain_noise, points).copy()


@cache
def _confusions(codes: tuple[tuple[int, ...], ...], patch: float, frame: float, gain: float, points: int) -> np.ndarray:
    palette = np.asarray(codes, dtype=float)  # (K, 3)
    k = len(palette)
    z = np.linspace(-_SPAN, _SPAN, points)
    w = np.exp(-0.5 * z**2)
    w /= w.sum()
    grid = np.stack(np.meshgrid(z, z, z, indexing="ij"), axis=-1).reshape(-1, 3)  # (points^3, 3) in sigmas
    weight = (w[:, None, None] * w[None, :, None] * w[None, None, :]).reshape(-1)
    out = np.zeros((k, k))
    for t, code in enumerate(palette):
        sigma = np.sqrt(patch**2 + frame**2 + (gain * code) ** 2)  # (3,) RGB units a channel
        rgb = np.clip(code + grid * sigma, 0.0, 255.0)
        d = ((rgb[:, None, :] - palette[None, :, :]) ** 2).sum(axis=2)  # (points^3, K)
        read = k - 1 - np.argmin(d[:, ::-1], axis=1)  # on a tie the later code, as nearest_colour
        out[:, t] = np.bincount(read, weights=weight, minlength=k)
    return out
