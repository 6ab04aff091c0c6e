"""The discrete Bayes filter over offices (seed report, ``statePredict`` / ``stateUpdate``).

The belief is one probability per office, in map order. :func:`predict` moves it by the motion model,
:func:`update` weighs it by the measurement model and normalises. Both are pure functions over numpy
arrays; :class:`BayesLocalizer` keeps a belief between calls for a controller.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from typing import Literal, Protocol

import numpy as np

from mailsim.config import LocalizerConfig
from mailsim.errors import ContractError

__all__ = ["MOVES", "BayesLocalizer", "Localizer", "Move", "likelihood", "most_likely", "predict", "update"]

Move = Literal["forward", "stay", "back"]
MOVES: dict[str, Move] = {"+": "forward", "=": "stay", "-": "back"}
"""Prefixes of ``mailsim localize`` observations and the move each stands for."""
_MOVE_NAMES = tuple(MOVES.values())


def predict(belief: np.ndarray, probs: Sequence[float]) -> np.ndarray:
    """The belief after a move whose outcome is (previous, same, next) with ``probs``.

    Office ``i``'s mass goes to ``i-1``, ``i`` and ``i+1`` (cyclically) in those proportions.
    """
    p_prev, p_same, p_next = probs
    moved: np.ndarray = p_next * np.roll(belief, 1) + p_same * belief + p_prev * np.roll(belief, -1)
    return moved


def likelihood(office_colours: np.ndarray, colour: int, p_correct: float, n_colours: int) -> np.ndarray:
    """P(measuring ``colour`` | at office i) for every office: ``p_correct`` if the office is that
    colour, else the rest shared equally by the other ``n_colours - 1`` colours (0.88 / 0.04 in the seed)."""
    wrong = (1.0 - p_correct) / (n_colours - 1)
    weights: np.ndarray = np.where(office_colours == colour, p_correct, wrong)
    return weights


def update(belief: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The normalised product of ``belief`` and ``weights``.

    When the measurement rules out every office the filter has nothing left to believe, and starts
    over from a uniform belief rather than dividing by zero.
    """
    post: np.ndarray = belief * weights
    total = math.fsum(post.tolist())  # correctly rounded: the same on every machine
    if total <= 0.0:
        return np.full(len(belief), 1.0 / len(belief))
    if total < _SMALLEST_NORMAL:  # all but ruled out: numpy 1.26 overflows dividing by a subnormal total
        post = post * _TWO_TO_THE_1000  # exact, as is the sum: the quotients are those of the unscaled values
        total = math.fsum(post.tolist())
    normalised: np.ndarray = post / total
    return normalised


_SMALLEST_NORMAL = 2.0**-1022
_TWO_TO_THE_1000 = 2.0**1000


def most_likely(belief: Sequence[float] | np.ndarray) -> tuple[int, float]:
    """(office, probability) of the belief's maximum; ties go to the highest index, as in the seed."""
    values = np.asarray(belief)
    office = len(values) - 1 - int(np.argmax(values[::-1]))
    return office, float(values[office])


class Localizer(Protocol):
    """Keeps a belief over offices from the moves made and the colours measured."""

    def reset(self) -> None:
        """Forget everything: start from the prior."""

    def step(self, move: Move, colour: int) -> np.ndarray:
        """Account for ``move`` and the measured ``colour`` (a palette index); return the belief."""
        ...


class BayesLocalizer:
    """The seed's localizer: a belief over offices, predicted and updated at every office seen."""

    def __init__(self, cfg: LocalizerConfig, office_colours: Sequence[int], n_colours: int) -> None:
        self.cfg = cfg
        self.office_colours = np.asarray(office_colours)
        self.n_colours = n_colours
        self.reset()

    def reset(self) -> None:
        """Back to the uniform belief: the robot could be anywhere."""
        n = len(self.office_colours)
        self.belief = np.full(n, 1.0 / n)

    def step(self, move: Move, colour: int) -> np.ndarray:
        """Predict by ``move``, then update by the measured ``colour`` (a palette index).

        Raises:
            ContractError: a move that is not ``forward``, ``stay`` or ``back``, or a colour that is not an index
                of the map's palette (a colour's name, say: ``ctx.colour_names.index(name)`` is its index).
        """
        if move not in _MOVE_NAMES:
            raise ContractError(f"BayesLocalizer.step: move {move!r}; expected one of {', '.join(_MOVE_NAMES)}")
        try:
            index = -1 if isinstance(colour, bool) else operator.index(colour)
        except TypeError:
            index = -1
        if not 0 <= index < self.n_colours:
            raise ContractError(
                f"BayesLocalizer.step: colour {colour!r}; expected a palette index, 0-{self.n_colours - 1} "
                "(ctx.colour_names.index(name) is a colour name's)"
            )
        probs = getattr(self.cfg, move)
        weights = likelihood(self.office_colours, colour, self.cfg.p_correct, self.n_colours)
        self.belief = update(predict(self.belief, probs), weights)
        return self.belief
