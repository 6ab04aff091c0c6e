"""Which colours the camera's noise can mistake for which, from the palette and the noise settings."""

from __future__ import annotations

import numpy as np
import pytest

from mailsim.config import CameraConfig
from mailsim.plan.colours import confusions
from mailsim.sim import World


def test_default_noise_misreads_no_colour_and_patch_light_mistakes_only_yellow_for_orange(galbraith: World) -> None:
    codes, names = tuple(galbraith.spec.palette.values()), galbraith.spec.colour_names
    assert np.array_equal(confusions(codes, CameraConfig()), np.eye(len(codes)))
    seed = confusions(codes, CameraConfig(patch_noise=30.0))
    assert seed.sum(axis=0) == pytest.approx(np.ones(len(codes)), abs=1e-12)
    yellow, orange, green = names.index("yellow"), names.index("orange"), names.index("green")
    assert 0.05 < seed[orange, yellow] < 0.15
    assert 0.05 < seed[yellow, orange] < 0.15
    others = seed.copy()
    np.fill_diagonal(others, 0.0)
    others[orange, yellow] = others[yellow, orange] = 0.0
    assert others.max() < 1e-3
    # More light on the patches, more misreadings, and other pairs begin to be mistaken.
    harsh = confusions(codes, CameraConfig(patch_noise=45.0, rgb_noise=3.0, gain_noise=0.02))
    assert harsh[orange, yellow] > seed[orange, yellow]
    assert harsh[yellow, green] > 1e-3
