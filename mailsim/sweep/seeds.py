"""Seeds of a sweep's episodes: one ``SeedSequence`` child per (cell, episode) of the root seed.

The child of episode ``e`` in cell ``c`` is ``SeedSequence(root, spawn_key=(c, e))``, the same as
``SeedSequence(root).spawn(...)[c].spawn(...)[e]``, so a cell's episodes depend neither on how many
cells the grid has nor on which worker runs them. The episode's seed is a 63-bit integer drawn from
that child; :func:`mailsim.episode.run_episode` and ``mailsim run --seed`` take it as they take any
seed, which is what lets one row of a sweep be replayed on its own.

>>> root = np.random.SeedSequence(7)
>>> spawned = root.spawn(3)[2].spawn(5)[4]
>>> spawned.generate_state(2).tolist() == episode_sequence(7, 2, 4).generate_state(2).tolist()
True
>>> episode_seed(7, 2, 4) == episode_seed(7, 2, 4) != episode_seed(7, 4, 2)
True
>>> 0 <= episode_seed(0, 0, 0) < 2**63
True
"""

from __future__ import annotations

import numpy as np

__all__ = ["episode_seed", "episode_sequence"]


def episode_sequence(root: int, cell: int, episode: int) -> np.random.SeedSequence:
    """The ``SeedSequence`` child of episode ``episode`` of cell ``cell``."""
    return np.random.SeedSequence(root, spawn_key=(cell, episode))


def episode_seed(root: int, cell: int, episode: int) -> int:
    """The integer seed of episode ``episode`` of cell ``cell``: 63 bits of its child's state."""
    hi, lo = episode_sequence(root, cell, episode).generate_state(2, dtype=np.uint32).tolist()
    return ((int(hi) << 32) | int(lo)) >> 1
