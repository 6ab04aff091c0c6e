"""Named random streams: one ``SeedSequence`` per episode, one child stream per noise source.

Each source draws only from its own stream, and the streams are spawned by name in a fixed order, so
switching one source off (or adding a new one at the end of :data:`STREAMS`) leaves every other
source's draws unchanged. Nothing here touches numpy's global RNG.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from functools import partial
from itertools import chain, repeat

import numpy as np

__all__ = ["STREAMS", "Gaussian", "Uniform", "fresh_seed", "seed_sequence", "stream", "streams"]

STREAMS = (
    "start",
    "start_noise",
    "motion_speed",
    "motion_turn",
    "motion_bias",
    "camera_rgb",
    "camera_line",
    "camera_dropout",
    "camera_gain",
    "camera_patch",
    "controller",
    "targets",
    "surrogate",
)
"""Stream names in spawn order. Append only: reordering would change every seeded result."""

SeedLike = int | np.random.SeedSequence


def seed_sequence(seed: SeedLike) -> np.random.SeedSequence:
    """``seed`` as a SeedSequence (an int is its entropy)."""
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer; got {seed!r}")
    return np.random.SeedSequence(seed)


def streams(seed: SeedLike) -> dict[str, np.random.Generator]:
    """One Generator per name of :data:`STREAMS`, derived from ``seed`` without mutating it."""
    ss = seed_sequence(seed)
    return {name: stream(ss, name) for name in STREAMS}


def stream(seed: SeedLike, name: str) -> np.random.Generator:
    """The one stream ``name`` of :data:`STREAMS` that :func:`streams` would give for ``seed``."""
    ss = seed_sequence(seed)
    i = STREAMS.index(name)
    return np.random.Generator(
        np.random.PCG64(np.random.SeedSequence(ss.entropy, spawn_key=(*ss.spawn_key, i), pool_size=ss.pool_size))
    )


def fresh_seed() -> int:
    """A new seed from the OS, small enough to read and type back (32 bits)."""
    return int.from_bytes(os.urandom(4), "little")


class _Buffered(partial[float]):
    """Draws from ``rng`` fetched ``block`` at a time. Calling one is ``next()`` on the chained blocks,
    all in C: a draw costs a fifth of what a Python-level ``__call__`` would, and the camera and the
    wheels draw several every step."""

    __slots__ = ()

    def __new__(cls, rng: np.random.Generator, block: int = 1024) -> _Buffered:
        fetch = cls._fetcher(rng)
        return super().__new__(cls, next, chain.from_iterable(map(fetch, repeat(block))))

    @staticmethod
    def _fetcher(rng: np.random.Generator) -> Callable[[int], list[float]]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class Gaussian(_Buffered):
    """Standard normal draws from ``rng``: the same sequence as ``rng.standard_normal()`` called again
    and again."""

    __slots__ = ()

    @staticmethod
    def _fetcher(rng: np.random.Generator) -> Callable[[int], list[float]]:
        return lambda n: rng.standard_normal(n).tolist()


class Uniform(_Buffered):
    """Uniform [0, 1) draws from ``rng``: the same sequence as ``rng.random()`` called again and again."""

    __slots__ = ()

    @staticmethod
    def _fetcher(rng: np.random.Generator) -> Callable[[int], list[float]]:
        return lambda n: rng.random(n).tolist()
