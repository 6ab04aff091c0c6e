"""The seed controller on every bundled map from every start, and what each map's comment promises.

``tests/test_acceptance.py`` does this for the Galbraith map with ten seeds per start; here every other
bundled map gets one seed per start (a different one at each), delivering to two offices, with the
default noise (see ``every_start.failures``). Where a map's comment says what the report's perception
does on it, that is checked too.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from every_start import episode, failures

from mailsim.control.perception import nearest_colour
from mailsim.sim import World
from mailsim.source import parse_yaml
from mailsim.world.bundled import bundled_maps
from mailsim.world.mapspec import load_map, map_from_document

OTHER_MAPS = [name for name in bundled_maps() if name != "galbraith"]


@pytest.mark.parametrize("name", OTHER_MAPS)
def test_the_seed_controller_delivers_on_every_bundled_map_from_every_start(name: str) -> None:
    path = bundled_maps()[name]
    assert failures(path.read_text(encoding="utf-8"), str(path)) == []


# --- lab-2022: what its comment says the report's perception does on the 2022 starter's colours -------


def _classified_right(codes: list[tuple[int, int, int]], sigma: float, draws: int = 4000) -> float:
    """Fraction of patches, offset by Gaussian light of ``sigma`` per channel, that the classifier names right."""
    rng = np.random.default_rng(np.random.SeedSequence(2022))
    right = 0
    for index, code in enumerate(codes):
        rgb = np.clip(np.asarray(code, dtype=float) + rng.normal(0.0, sigma, (draws, 3)), 0, 255)
        right += sum(nearest_colour(tuple(row), codes) == index for row in rgb.tolist())
    return right / (draws * len(codes))


@pytest.mark.parametrize(
    ("name", "documented"), [("lab-2022", (0.88, 0.66, 0.54)), ("galbraith", (1.00, 0.99, 0.96))], ids=str
)
def test_the_classifier_on_light_that_changes_between_visits_is_as_the_lab_map_says(
    name: str, documented: tuple[float, float, float]
) -> None:
    codes = list(load_map(name).palette.values())
    measured = tuple(_classified_right(codes, sigma) for sigma in (10, 20, 30))
    assert measured == pytest.approx(documented, abs=0.01)
    text = bundled_maps()["lab-2022"].read_text(encoding="utf-8")
    quoted = "88%, 66% and 54%" if name == "lab-2022" else "100%, 99%, 96%"
    assert quoted in re.sub(r"\s*\n#\s*", " ", text)


def test_the_lab_map_on_the_real_labs_grey_floor_fails_as_its_comment_says() -> None:
    text = bundled_maps()["lab-2022"].read_text(encoding="utf-8")
    assert "set floor: [171, 171, 171]" in re.sub(r"\s*\n#\s*", " ", text)
    grey = text.replace("\nfloor: [255, 255, 255]", "\nfloor: [171, 171, 171]")
    world = World.from_spec(map_from_document(parse_yaml(grey, "lab-2022-grey.yaml")))
    # maps check warns along the whole line: a phantom office on every stretch between offices
    assert len(world.phantom_offices()) >= len(world.spec.offices)
    result = episode(world, 0.5, [7, 9], seed=1)
    detections = [e.t for e in result.events if e.kind == "detected"]
    assert detections[:3] == [0.0, 13.0, 26.0]  # "detects an office" at once, then every 13 s, anywhere
    on_the_line = [e.data["colour"] for e in result.measurements if e.data["true_office"] is None]
    assert on_the_line[:2] == ["red", "red"]  # the bare line measured as red (the bare floor, later, as blue)
    assert result.outcome == "left_map"
    assert len(result.deliveries) == 0
