"""Reading the camera's colour: is this an office, and which colour is it.

Both are the seed's rules (report, Methodology 2b and 2c): an office when any channel is at or below a
threshold (210), and the colour is the palette code nearest in Euclidean RGB distance.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["is_office", "nearest_colour"]


def is_office(rgb: Sequence[float], threshold: float) -> bool:
    """True when any channel of ``rgb`` is at or below ``threshold``: the view is not the grey line.

    >>> is_office((223.0, 223.0, 223.0), 210.0), is_office((255.0, 174.0, 0.0), 210.0)
    (False, True)
    """
    r, g, b = rgb
    return r <= threshold or g <= threshold or b <= threshold


def nearest_colour(rgb: Sequence[float], codes: Sequence[Sequence[int]]) -> int:
    """Index of the code nearest ``rgb``; on a tie the later code wins, as in the seed's loop.

    >>> nearest_colour((250.0, 180.0, 10.0), [(72, 255, 72), (255, 174, 0), (255, 255, 0)])
    1
    """
    r, g, b = rgb
    best, best_d = 0, float("inf")
    for i, (cr, cg, cb) in enumerate(codes):
        d = (cr - r) ** 2 + (cg - g) ** 2 + (cb - b) ** 2
        if d <= best_d:
            best, best_d = i, d
    return best
