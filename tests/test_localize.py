"""The discrete Bayes filter against the seed report's Appendix B and its own invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mailsim.config import LocalizerConfig
from mailsim.errors import ContractError
from mailsim.localize import BayesLocalizer, likelihood, most_likely, predict, update

# The seed's color_maps and the colour sequence of its Appendix B run (0 green, 1 orange, 2 purple,
# 3 yellow), with the position and probability it printed after each measurement.
COLOR_MAPS = (3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3)
APPENDIX_B = [
    (1, 9, 0.297297297297),
    (0, 10, 0.472766437583),
    (3, 11, 0.496902966849),
    (1, 5, 0.947776001153),
    (2, 6, 0.994972921793),
    (0, 7, 0.995389894178),
    (2, 8, 0.997261654386),
]


def test_reproduces_the_seed_reports_appendix_b_run() -> None:
    loc = BayesLocalizer(LocalizerConfig(), COLOR_MAPS, n_colours=4)
    for colour, printed_position, printed_p in APPENDIX_B:
        office, p = most_likely(loc.step("forward", colour))
        # The seed printed maxIndex + 1 and Python 2's 12-significant-digit str(float).
        assert office + 1 == printed_position
        assert p == pytest.approx(printed_p, abs=5e-13)


def _seed_state_predict(p: np.ndarray, forward: int) -> np.ndarray:
    """The seed's statePredict loop, transcribed, as an independent oracle."""
    out = np.zeros(len(p))
    n = len(p)
    for i in range(n):
        if forward == 1:
            out[(i + 1) % n] += 0.95 * p[i]
            out[i] += 0.05 * p[i]
        elif forward == 0:
            out[(i + 1) % n] += 0.05 * p[i]
            out[i] += 0.9 * p[i]
            out[(i - 1) % n] += 0.05 * p[i]
        else:
            out[(i + 1) % n] += 0.05 * p[i]
            out[i] += 0.1 * p[i]
            out[(i - 1) % n] += 0.85 * p[i]
    return out


beliefs = st.lists(st.floats(0.0, 1.0), min_size=3, max_size=15).filter(lambda v: sum(v) > 1e-3)


@settings(max_examples=60, deadline=None)
@given(beliefs)
def test_predict_matches_the_seeds_motion_model_and_keeps_mass(values: list[float]) -> None:
    p = np.asarray(values) / sum(values)
    cfg = LocalizerConfig()
    for move, forward in (("forward", 1), ("stay", 0), ("back", -1)):
        predicted = predict(p, getattr(cfg, move))
        np.testing.assert_allclose(predicted, _seed_state_predict(p, forward), atol=1e-15)
        assert predicted.sum() == pytest.approx(1.0)


@settings(max_examples=60, deadline=None)
@given(beliefs, st.integers(0, 3), st.floats(0.3, 1.0))
def test_update_is_a_normalised_product(values: list[float], colour: int, p_correct: float) -> None:
    p = np.asarray(values) / sum(values)
    colours = np.arange(len(p)) % 4
    weights = likelihood(colours, colour, p_correct, 4)
    post = update(p, weights)
    assert post.sum() == pytest.approx(1.0)
    assert np.all(post >= 0)
    product = [float(x) for x in p * weights]
    if sum(product) > 0:
        np.testing.assert_allclose(post, [x / math.fsum(product) for x in product])


def test_update_of_a_belief_all_but_ruled_out_is_its_normalised_product() -> None:
    # the office the measurement leaves holds a subnormal share: 1 / total overflows a double
    belief = np.array([0.0, 0.0, 1.0, 5e-323, 0.0, 0.0, 0.0, 0.0, 0.0])
    weights = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    assert update(belief, weights).tolist() == [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    assert update(belief, weights * 0.5).tolist() == [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]


def test_likelihood_is_the_seeds_measurement_model() -> None:
    weights = likelihood(np.asarray(COLOR_MAPS), 1, 0.88, 4)
    assert weights.tolist() == [0.04, 0.88, 0.04, 0.04, 0.88, 0.04, 0.04, 0.04, 0.88, 0.04, 0.04]


def test_update_that_rules_out_every_office_starts_over_uniform() -> None:
    p = np.array([1.0, 0.0, 0.0])
    post = update(p, np.array([0.0, 1.0, 1.0]))
    np.testing.assert_allclose(post, [1 / 3, 1 / 3, 1 / 3])


def test_most_likely_breaks_ties_towards_the_last_office_as_the_seed() -> None:
    assert most_likely([0.2, 0.4, 0.4]) == (2, 0.4)
    assert most_likely([0.5, 0.25, 0.25]) == (0, 0.5)


def test_reset_returns_to_uniform() -> None:
    loc = BayesLocalizer(LocalizerConfig(), COLOR_MAPS, 4)
    loc.step("forward", 1)
    loc.reset()
    np.testing.assert_allclose(loc.belief, np.full(11, 1 / 11))


def test_backward_move_shifts_belief_back() -> None:
    loc = BayesLocalizer(LocalizerConfig(p_correct=0.999), COLOR_MAPS, 4)
    for colour in (1, 0, 3, 1, 2):  # offices 1..5: now sure to be at 5
        loc.step("forward", colour)
    office, _ = most_likely(loc.belief)
    assert office == 5
    office, p = most_likely(loc.step("back", COLOR_MAPS[4]))
    assert office == 4
    assert p > 0.9


@pytest.mark.parametrize(
    ("move", "colour", "message"),
    [
        ("forwards", 1, "move 'forwards'; expected one of forward, stay, back"),
        ("p_correct", 1, "move 'p_correct'; expected one of forward, stay, back"),
        ("forward", "orange", "colour 'orange'; expected a palette index, 0-3"),
        ("forward", 4, "colour 4; expected a palette index, 0-3"),
        ("forward", -1, "colour -1; expected a palette index, 0-3"),
        ("forward", 1.5, "colour 1.5; expected a palette index, 0-3"),
    ],
)
def test_a_move_or_colour_the_filter_cannot_use_is_refused(move: str, colour: object, message: str) -> None:
    loc = BayesLocalizer(LocalizerConfig(), COLOR_MAPS, 4)
    with pytest.raises(ContractError, match=message):
        loc.step(move, colour)  # type: ignore[arg-type]
    assert loc.step("forward", np.int64(1)).sum() == pytest.approx(1.0)  # numpy's integers are indices
