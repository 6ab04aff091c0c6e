"""Config layering: where every setting of a run or a sweep comes from, in the one order they apply.

Later layers win: the config's defaults, the map's ``defaults:`` (both applied by
:meth:`~mailsim.world.mapspec.MapSpec.config`), then what :func:`layered_settings` lists: the noise
preset or file, fallbacks that apply only where nothing later sets their key (a sweep's random start),
each user setting in order, the start and the time limit. ``mailsim run``, ``mailsim sweep`` and the
library all layer through this function, so a sweep row replays with ``mailsim run --seed``.

>>> [s.key for s in layered_settings(settings=["camera.rgb_noise=5"], start=2.5)]
['camera.rgb_noise', 'start.at']
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from mailsim.config import Setting, parse_setting
from mailsim.errors import ConfigError, param
from mailsim.presets import noise_settings

__all__ = ["layered_settings", "planner_setting"]


def planner_setting(planner: str | None) -> list[Setting]:
    """``controller.planner`` set to ``planner`` (given as the ``planner`` parameter), or nothing."""
    return [] if planner is None else [Setting("controller.planner", planner, param("planner"), "controller.planner")]


def layered_settings(
    *,
    noise: str | None = None,
    settings: Sequence[str | Setting] = (),
    start: float | str | None = None,
    max_time: float | None = None,
    fallbacks: Sequence[Setting] = (),
    given: Iterable[str] = (),
) -> list[Setting]:
    """The settings to apply over a map's config, in order.

    Args:
        noise: a preset name (``none``, ``default``, ``seed``, ``harsh``) or a YAML config file.
        settings: ``KEY=VALUE`` texts (read as YAML) or :class:`~mailsim.config.Setting` values.
        start: ``start.at``: a position in office units or ``"random"``.
        max_time: ``sim.max_time``, simulated seconds.
        fallbacks: settings applied only if no other layer sets their key, nor any key in ``given``
            (keys set later still, such as a sweep cell's varied values).
        given: keys that are set after these layers.

    Returns:
        The noise settings, the fallbacks that apply, ``settings``, then ``start`` and ``max_time``.

    Raises:
        ConfigError: an unknown preset, an unreadable noise file, a setting that is not ``KEY=VALUE``, or
            ``start`` or ``max_time`` given as a setting too.
    """
    head = noise_settings(noise) if noise else []
    user = [s if isinstance(s, Setting) else parse_setting(s) for s in settings]
    tail = []
    if start is not None:
        tail.append(Setting("start.at", start, param("start"), "start.at"))
    if max_time is not None:
        tail.append(Setting("sim.max_time", max_time, param("max_time"), "sim.max_time"))
    plain = param("settings")
    flags = [*tail, *(s for s in user if s.where != plain)]  # --start, --max-time, --planner, --python
    for flag in flags:  # the flag would win unseen over the --set: say which to keep
        also = next((s for s in user if s.key == flag.key and s.where == plain), None)
        if also is not None:
            raise ConfigError(f"{flag.where}: {flag.key} is also set by {also.where} {also.key}; give it in one place")
    keys = {s.key for s in (*head, *user, *tail)} | set(given)
    return [*head, *(s for s in fallbacks if s.key not in keys), *user, *tail]
