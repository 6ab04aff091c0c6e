"""Running the seed controller from every start of a map: what the map tests share.

The episodes run on two worker processes (this machine's cores), started once for the test session;
each worker builds a map's world from its text once, and an episode is the same in a worker as in this
process, seed for seed.
"""

from __future__ import annotations

import atexit
import multiprocessing
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor

from mailsim.config import apply_settings, parse_setting
from mailsim.control.seed import SeedController
from mailsim.episode import EpisodeResult, run_episode
from mailsim.sim import World
from mailsim.source import parse_yaml
from mailsim.world.mapspec import map_from_document

__all__ = ["episode", "failures"]

Failure = tuple[float, int, str, list[tuple[int, int | None]]]

_worlds: dict[str, World] = {}  # in a worker: the maps it has built, by their text
_pool: list[ProcessPoolExecutor] = []


def episode(world: World, start: float, targets: list[int], seed: int) -> EpisodeResult:
    """One episode of the seed controller from ``start`` with the default noise."""
    config = apply_settings(world.config(), [parse_setting(f"start.at={start}")])
    return run_episode(world, config, targets, seed, SeedController(), record_trajectory=False)


def _from_start(text: str, name: str, k: int) -> Failure | None:
    if text not in _worlds:
        _worlds[text] = World.from_spec(map_from_document(parse_yaml(text, name)))
    world = _worlds[text]
    n = len(world.spec.offices)
    result = episode(world, k + 0.5, [(k + 5) % n, (k + 8) % n], k)
    if result.success:
        return None
    return (k + 0.5, k, result.outcome, [(d.target, d.office) for d in result.deliveries])


def _workers() -> ProcessPoolExecutor:
    if not _pool:
        _pool.append(ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")))
        atexit.register(_pool[0].shutdown)
    return _pool[0]


def failures(text: str, name: str = "map.yaml", starts: Iterable[int] | None = None) -> list[Failure]:
    """Episodes from every start between offices (or from k + 0.5 for k in ``starts``) that did not
    succeed: (start, seed, outcome, deliveries).

    ``text`` is the map's YAML. From start k + 0.5 (seed k) the targets are offices k + 5 and k + 8, a few
    offices past where the report's filter has become sure: each episode ends within a lap, and every
    office is a target from some start.
    """
    ks = list(range(len(map_from_document(parse_yaml(text, name)).offices)) if starts is None else starts)
    done = _workers().map(_from_start, [text] * len(ks), [name] * len(ks), ks)
    return [failure for failure in done if failure is not None]
