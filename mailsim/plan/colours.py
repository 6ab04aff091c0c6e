"""Which colours the camera's noise can mistake for which: what a calibration of the camera would measure.

The seed's colour reading is the palette code nearest the view's mean RGB
(:func:`mailsim.control.perception.nearest_colour`). The camera's noise moves that mean: each patch's
colour is offset at every visit (``camera.patch_noise``), the view is scaled by the lighting gain
(``camera.gain_noise``) and each frame gets noise of its own (``camera.rgb_noise``). :func:`confusions`
takes every channel's offsets as one Gaussian of the summed variance, the patch as filling the view
(the worst case: floor in the view dilutes the patch's offset), and a colour as misread for another
when the mean crosses the plane halfway between their codes. On the Galbraith palette, yellow
(255, 255, 0) and orange (255, 174, 0) are 81 apart in green only, so the seed preset's 30 RGB units
of patch light mistake one for the other 9% of the time and any other pair under 0.1%; mailsim's
default 2 units of frame noise mistake none. The localizer's model (``localizer.p_correct``) knows
none of this: it shares every misreading equally among the other colours.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from mailsim.config import CameraConfig

__all__ = ["confusions"]

RARE = 1e-6
"""a misreading rarer than this is taken as none"""


def confusions(codes: Sequence[Sequence[int]], camera: CameraConfig) -> np.ndarray:
    """(K, K): P(reading palette colour c | the patch is palette colour t) at ``[c, t]``; columns sum to 1.

    Each pair is priced on its own (the chance of crossing the halfway plane), which for a palette of
    well-separated colours is the chance of that misreading; clipping to 0-255 is left out.

    >>> from mailsim.config import CameraConfig
    >>> codes = [(72, 255, 72), (255, 174, 0), (145, 145, 255), (255, 255, 0)]
    >>> confusions(codes, CameraConfig()).tolist()[1]  # orange read, by true colour
    [0.0, 1.0, 0.0, 0.0]
    >>> seed = confusions(codes, CameraConfig(patch_noise=30.0))  # yellow -> orange, back, purple -> green
    >>> print(f"{seed[1, 3]:.3f} {seed[3, 1]:.3f} {seed[0, 2]:.3f}")
    0.089 0.089 0.000
    """
    palette = np.asarray(codes, dtype=float)  # (K, 3)
    k = len(palette)
    out = np.zeros((k, k))
    for t, code in enumerate(palette):
        var = camera.patch_noise**2 + camera.rgb_noise**2 + (camera.gain_noise * code) ** 2  # (3,) a channel
        for c, other in enumerate(palette):
            step = other - code
            gap = float(np.sqrt(step @ step))
            if c == t or gap == 0.0:
                continue
            sigma = math.sqrt(float((step / gap) ** 2 @ var))  # the noise along the line to the other code
            p = 0.5 * math.erfc(gap / 2 / (sigma * math.sqrt(2))) if sigma > 0 else 0.0
            out[c, t] = p if p >= RARE else 0.0
        out[t, t] = 1.0 - out[:, t].sum()
    return out
