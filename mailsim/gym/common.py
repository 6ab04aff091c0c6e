"""What both environments share: the map, the layered config, the episode seeds, the picture.

A map is loaded and rasterised once per process (:func:`world`), however many environments use it.
Seeds follow Gymnasium's contract with mailsim's streams: ``reset(seed=s)`` runs the episode
``mailsim run --seed s`` would, and each later ``reset()`` the next child of ``SeedSequence(s)``, so a
sequence of resets replays from its first seed. Nothing draws from numpy's global RNG.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from PIL import ImageDraw

from mailsim.config import Config, Setting
from mailsim.errors import UsageError, param
from mailsim.frozen import frozen
from mailsim.layers import layered_settings
from mailsim.render.mapimage import MapView, font
from mailsim.render.marks import BODY, BODY_EDGE, CAMERA, HEADING, INK, camera_outline, heading_mark, robot_outline
from mailsim.rng import fresh_seed
from mailsim.robot import Pose
from mailsim.sim import World
from mailsim.world.bundled import resolve_map

__all__ = ["OFF_OFFICE", "EpisodeSeeds", "Frame", "Setup", "office_info", "world"]

RENDER_FPS = 50
"""frames per simulated second of ``render_mode="rgb_array"``: the seed's 50 Hz control loop"""

OFF_OFFICE = -1
"""``info["true_office"]`` where the robot is on no office patch (``info["on_office"]`` is False then)"""


def office_info(office: int | None) -> dict[str, Any]:
    """The ``true_office`` and ``on_office`` of an info dict, for ``office`` (None: on no patch).

    One type each at every step, so that a vector env can batch them: Gymnasium makes an info key's array
    from its first value, and an int there cannot take a None.

    >>> office_info(3), office_info(None)
    ({'true_office': 3, 'on_office': True}, {'true_office': -1, 'on_office': False})
    """
    return {"true_office": OFF_OFFICE if office is None else int(office), "on_office": office is not None}


@lru_cache(maxsize=16)
def _load(path: Path) -> World:
    return World.load(path)


def world(ref: str | Path) -> World:
    """The bundled map named ``ref`` (``"galbraith"``) or the map file at ``ref``, loaded once per process.

    Raises:
        MapError: a map that cannot be read or is not valid; UsageError: a name that is neither.
    """
    return _load(resolve_map(ref).resolve())


@frozen
class Setup:
    """The episode settings an environment is made with, and that ``reset(options=...)`` may change.

    ``noise``, ``settings``, ``start`` and ``max_time`` are ``mailsim run``'s ``--noise``, ``--set``,
    ``--start`` and ``--max-time``, layered in the same order (:func:`mailsim.layers.layered_settings`).
    """

    map: str | Path = "galbraith"
    noise: str | None = None
    settings: tuple[str, ...] = ()
    start: float | str | None = "random"
    max_time: float | None = None
    """simulated seconds before an episode is truncated (``sim.max_time``)"""
    defaults: tuple[tuple[str, Any], ...] = (("start", "random"),)
    """the environment's own values of ``start`` (and ``max_time``): as these, they give way to ``start.at``
    (``sim.max_time``) set by ``noise`` or ``settings``, as the map's defaults do"""

    def with_options(self, options: Mapping[str, Any] | None, allowed: Sequence[str]) -> Setup:
        """This setup with the fields ``options`` names replaced, for one episode.

        Raises:
            UsageError: (``param="options"``) a key that is not one of ``allowed``.
        """
        if not options:
            return self
        for key in options:
            if key not in allowed:
                raise UsageError(f"unknown option {key!r}; expected one of {', '.join(allowed)}", param="options")
        changes = dict(options)
        if "settings" in changes:
            changes["settings"] = settings_of(changes["settings"])
        return replace(self, **changes)

    def resolve(self) -> tuple[World, Config]:
        """The map, and the config layered over its defaults.

        Raises:
            MapError, ConfigError, UsageError: as ``mailsim run`` would for the same flags.
        """
        w = world(self.map)
        own = {name: value for name, value in self.defaults if getattr(self, name) == value}  # left as they were
        fallbacks = [Setting(key, own[name], param(name), key) for name, key in OWN_KEYS if name in own]
        start = None if "start" in own else self.start
        max_time = None if "max_time" in own else self.max_time
        layers = layered_settings(
            noise=self.noise, settings=self.settings, start=start, max_time=max_time, fallbacks=fallbacks
        )
        return w, w.config(layers)


def settings_of(value: str | Sequence[str]) -> tuple[str, ...]:
    """``KEY=VALUE`` texts as given: one text alone is one setting (not its characters)."""
    return (value,) if isinstance(value, str) else tuple(value)


OWN_KEYS = (("start", "start.at"), ("max_time", "sim.max_time"))
"""The config key each of :class:`Setup`'s own fields sets."""


class EpisodeSeeds:
    """The seed of each episode: ``reset(seed=s)`` gives ``s``, each ``reset()`` after it the next child
    of ``SeedSequence(s)``; before any seed is given, the first one is drawn from the OS (and reported)."""

    def __init__(self) -> None:
        self.root: int | None = None
        self.index = 0
        """0 for the episode run with the root seed itself, k for its k-th spawned child"""
        self._sequence: np.random.SeedSequence | None = None

    def next(self, seed: int | None) -> int | np.random.SeedSequence:
        """The seed of the episode a ``reset(seed=seed)`` starts."""
        if seed is not None or self._sequence is None:
            self.root = fresh_seed() if seed is None else seed
            self._sequence = np.random.SeedSequence(self.root)
            self.index = 0
            return self.root
        self.index += 1
        (child,) = self._sequence.spawn(1)
        return child

    def info(self) -> dict[str, int]:
        return {"seed": int(self.root or 0), "episode_index": int(self.index)}


class Frame:
    """The ``rgb_array`` picture of the robot on its map, drawn with mailsim's map view and marks."""

    def __init__(self, world: World, config: Config, longest: int = 400) -> None:
        self.view = MapView.fit(world, longest)
        self.base = self.view.base()
        self.camera = config.camera

    def draw(self, pose: Pose, caption: str) -> np.ndarray:
        """(height, width, 3) uint8: the map, the camera's footprint, the robot, and ``caption``."""
        image = self.base.copy()
        draw, view = ImageDraw.Draw(image), self.view
        draw.polygon(view.polygon(camera_outline(pose, self.camera)), outline=CAMERA, width=2)
        draw.polygon(view.polygon(robot_outline(pose)), fill=BODY, outline=BODY_EDGE, width=1)
        draw.polygon(view.polygon(heading_mark(pose)), fill=HEADING)
        draw.text((6, 6), caption, fill=INK, font=font(14))
        return np.asarray(image, dtype=np.uint8).copy()
