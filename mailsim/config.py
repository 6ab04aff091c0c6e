"""One typed config tree for everything an episode can be tuned by.

Every key has a dotted name (``camera.rgb_noise``), a type with its allowed range, a unit and a one-line
description. The same keys are set from three places, later ones winning: the defaults below (the seed
report's constants), a map's ``defaults:`` block, and ``--set KEY=VALUE`` / ``--vary KEY=V1,V2`` on the
command line. Values are checked where they are given, so a bad one is reported with its origin::

    galbraith.yaml:52: defaults.camera.rgb_noise: expected a number >= 0; got -1
    --set camera.rgb_nois=3: unknown key 'camera.rgb_nois'. Did you mean 'camera.rgb_noise'?
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
import shutil
from collections.abc import Collection, Iterable, Iterator, Mapping
from dataclasses import field
from typing import Any

from mailsim.errors import ConfigError, closest, param
from mailsim.frozen import frozen
from mailsim.source import parse_value

__all__ = [
    "CameraConfig",
    "Config",
    "ControllerConfig",
    "LocalizerConfig",
    "MotionConfig",
    "RobotConfig",
    "RosConfig",
    "Setting",
    "SimConfig",
    "StartConfig",
    "Timings",
    "apply_settings",
    "config_keys",
    "get_value",
    "parse_setting",
    "to_dict",
]


# --- value kinds ---------------------------------------------------------------------------------------


@frozen
class Number:
    """A real number in a range; ``optional`` admits ``null`` (meaning "no limit")."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    optional: bool = False

    @property
    def expect(self) -> str:
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {_fmt(self.lo)}")
        if self.hi is not None:
            parts.append(f"<= {_fmt(self.hi)}")
        text = "a number" + (" " + " and ".join(parts) if parts else "")
        return text + (" or null" if self.optional else "")

    def parse(self, raw: Any) -> float | None:
        if raw is None and self.optional:
            return None
        if isinstance(raw, bool) or not isinstance(raw, int | float) or not math.isfinite(raw):
            raise ValueError
        value = float(raw)
        if self.lo is not None and (value < self.lo or (self.lo_open and value == self.lo)):
            raise ValueError
        if self.hi is not None and value > self.hi:
            raise ValueError
        return value


@frozen
class Position:
    """A place along the loop in office units (``3.5`` is midway between office 3 and 4), ``random`` (anywhere),
    or ``between`` (anywhere the camera sees no office patch: between the patches)."""

    expect = "a position >= 0 in office units, 'random' or 'between'"

    def parse(self, raw: Any) -> float | str:
        if raw in ("random", "between"):
            return str(raw)
        value = Number(lo=0.0).parse(raw)
        assert value is not None
        return value


@frozen
class Moves:
    """Probabilities of ending one office back, at the same office and one office on; they sum to 1."""

    expect = "three probabilities (previous, same, next) that sum to 1, e.g. 0,0.05,0.95"

    def parse(self, raw: Any) -> tuple[float, float, float]:
        if isinstance(raw, str):
            raw = [parse_value(part) for part in raw.split(",")]
        if not isinstance(raw, list | tuple) or len(raw) != 3:
            raise ValueError
        probs = tuple(Number(lo=0.0, hi=1.0).parse(p) for p in raw)
        if abs(sum(p for p in probs if p is not None) - 1.0) > 1e-9:
            raise ValueError
        return probs  # type: ignore[return-value]


@frozen
class Name:
    """A name or ``module:Class`` spec (a planner); whether it names something is checked where it is used."""

    expect = "a name such as 'loop', or module:Class"

    def parse(self, raw: Any) -> str:
        if not isinstance(raw, str) or not raw.strip() or raw != raw.strip():
            raise ValueError
        return raw


@frozen
class Choice:
    """One of a few words.

    >>> Choice(("robot", "gazebo")).parse("gazebo")
    'gazebo'
    """

    words: tuple[str, ...]

    @property
    def expect(self) -> str:
        return " or ".join(repr(w) for w in self.words)

    def parse(self, raw: Any) -> str:
        if raw not in self.words:
            raise ValueError
        return str(raw)


class Refused(ValueError):
    """A value of the right form that is still refused; the reason goes into the message."""


@frozen
class Interpreter:
    """``current`` (mailsim's own Python) or a Python interpreter to run ROS nodes under: a path, or a
    name found on ``PATH``. It is checked where it is given, so that a missing one is refused before any
    node starts under it."""

    expect = "'current' or the path of an executable Python interpreter"

    def parse(self, raw: Any) -> str:
        name = Name().parse(raw)
        if name == "current":
            return name
        if os.sep not in name:
            if shutil.which(name) is None:
                raise Refused("no such interpreter on PATH")
            return name
        if not os.path.exists(name):
            raise Refused("no such interpreter")
        if os.path.isdir(name) or not os.access(name, os.X_OK):
            raise Refused("not an executable file")
        return name


Kind = Number | Position | Moves | Name | Interpreter | Choice


def _fmt(x: float) -> str:
    return f"{x:g}"


def _key(default: Any, kind: Kind, doc: str, unit: str = "") -> Any:
    return field(default=default, metadata={"kind": kind, "doc": doc, "unit": unit})


# --- the tree -------------------------------------------------------------------------------------------


@frozen
class SimConfig:
    """The clock."""

    dt: float = _key(0.02, Number(lo=0.001, hi=0.1), "simulation and control step; the seed ran at rospy.Rate(50)", "s")
    max_time: float = _key(
        900.0, Number(lo=0.0, lo_open=True), "an episode that has not finished by then times out", "s"
    )


@frozen
class RobotConfig:
    """The TurtleBot3 Waffle Pi's limits (ROBOTIS e-Manual specifications)."""

    max_speed: float = _key(0.26, Number(lo=0.0, lo_open=True), "linear speed limit", "m/s")
    max_turn: float = _key(1.82, Number(lo=0.0, lo_open=True), "angular speed limit", "rad/s")
    max_accel: float | None = _key(
        None,
        Number(lo=0.0, lo_open=True, optional=True),
        "linear acceleration limit; null = none, as the seed's velocity steps",
        "m/s^2",
    )
    max_turn_accel: float | None = _key(
        None, Number(lo=0.0, lo_open=True, optional=True), "angular acceleration limit; null = none", "rad/s^2"
    )


@frozen
class CameraConfig:
    """The synthetic downward camera: where it looks and how noisy its two topics are."""

    ahead: float = _key(
        0.15, Number(lo=0.0), "distance from the wheel axle to the centre of the camera's footprint", "m"
    )
    width: float = _key(
        0.24, Number(lo=0.0, lo_open=True), "footprint width across the robot; spans image columns 0-640", "m"
    )
    length: float = _key(0.10, Number(lo=0.0, lo_open=True), "footprint length along the robot", "m")
    rgb_noise: float = _key(
        2.0, Number(lo=0.0), "sigma of the Gaussian noise on each channel of the mean RGB", "RGB units"
    )
    line_noise: float = _key(1.0, Number(lo=0.0), "sigma of the Gaussian noise on the line position", "px")
    line_dropout: float = _key(0.0, Number(lo=0.0, hi=1.0), "probability that a frame reports no line (0)")
    gain_noise: float = _key(
        0.0, Number(lo=0.0), "relative sigma of the lighting gain on the whole view, drawn once per episode"
    )
    patch_noise: float = _key(
        0.0,
        Number(lo=0.0),
        "sigma of the colour offset of an office patch, drawn anew at every visit (light and shadow)",
        "RGB units",
    )

    @property
    def reach(self) -> float:
        """How far from the wheel axle the footprint's farthest corner is, m."""
        return self.ahead + math.hypot(self.length / 2, self.width / 2)


@frozen
class MotionConfig:
    """Actuation noise: the wheels do not do exactly what they are told."""

    speed_noise: float = _key(0.02, Number(lo=0.0), "relative sigma of the linear speed, drawn every step")
    turn_noise: float = _key(0.02, Number(lo=0.0), "relative sigma of the angular speed, drawn every step")
    speed_bias: float = _key(
        0.0, Number(lo=0.0), "relative sigma of a constant speed error (wheel calibration), drawn once per episode"
    )
    turn_bias: float = _key(0.0, Number(lo=0.0), "relative sigma of a constant turn-rate error, drawn once per episode")


@frozen
class StartConfig:
    """Where the robot starts."""

    at: float | str = _key(
        0.5,
        Position(),
        "position along the loop in office units (3.5 = midway between office 3 and 4); 'random' anywhere; "
        "'between' anywhere the camera sees no office patch",
    )
    offset: float = _key(0.0, Number(), "lateral offset from the line, positive to the robot's left", "m")
    heading: float = _key(
        0.0, Number(lo=-math.pi, hi=math.pi), "heading error from the line's direction, CCW positive", "rad"
    )
    offset_noise: float = _key(0.0, Number(lo=0.0), "sigma of a random lateral offset added per episode", "m")
    heading_noise: float = _key(0.0, Number(lo=0.0), "sigma of a random heading error added per episode", "rad")


@frozen
class LocalizerConfig:
    """The discrete Bayes filter's models (seed report, measurement_model and statePredict)."""

    p_correct: float = _key(
        0.88,
        Number(lo=0.0, hi=1.0, lo_open=True),
        "probability that a measured colour is right; the rest is shared by the other colours",
    )
    forward: tuple[float, float, float] = _key(
        (0.0, 0.05, 0.95), Moves(), "after moving forward one office: P(previous), P(same), P(next)"
    )
    stay: tuple[float, float, float] = _key((0.05, 0.90, 0.05), Moves(), "after staying: P(previous), P(same), P(next)")
    back: tuple[float, float, float] = _key(
        (0.85, 0.10, 0.05), Moves(), "after moving back one office: P(previous), P(same), P(next)"
    )


@frozen
class ControllerConfig:
    """The seed controller's constants (seed report, Appendix A)."""

    speed: float = _key(0.10, Number(lo=0.0, lo_open=True), "forward speed while following and crossing offices", "m/s")
    kp: float = _key(0.0055, Number(), "PID proportional gain on 320 - line_idx", "rad/s/px")
    ki: float = _key(0.001, Number(), "PID integral gain", "rad/s/px")
    kd: float = _key(0.017, Number(), "PID derivative gain on the per-step change of the error", "rad/s/px")
    integral_weight: float = _key(0.15, Number(lo=0.0), "weight of each step's error in the integral (the seed's h)")
    office_threshold: float = _key(
        210.0, Number(lo=0.0, hi=255.0), "an office is seen when any RGB channel is at or below this", "RGB units"
    )
    straight_time: float = _key(
        9.0, Number(lo=0.0), "drive straight, without PID, this long after detecting an office", "s"
    )
    detect_interval: float = _key(13.0, Number(lo=0.0), "no new office detection until this long after the last", "s")
    roll_time: float = _key(3.0, Number(lo=0.0), "keep driving into the office this long before stopping", "s")
    measure_time: float = _key(3.0, Number(lo=0.0), "stand still this long, then measure the colour", "s")
    turn_rate: float = _key(math.pi / 12, Number(lo=0.0, lo_open=True), "angular speed of the delivery turn", "rad/s")
    turn_time: float = _key(6.0, Number(lo=0.0), "duration of the turn inwards and of the turn back", "s")
    deliver_pause: float = _key(0.0, Number(lo=0.0), "pause facing the door between the two turns", "s")
    confidence: float = _key(
        0.92, Number(lo=0.0, hi=1.0), "deliver at a pending target when the belief in it is at least this"
    )
    uturn_rate: float = _key(
        math.pi / 4,
        Number(lo=0.0, lo_open=True),
        "angular speed of a U-turn in place on the line (pi/4: 4 s, well inside the Waffle Pi's 1.82 rad/s)",
        "rad/s",
    )
    planner: str = _key(
        "loop",
        Name(),
        "what to do at each measured office: loop (the report's rule), likely, expected, or module:Class",
    )


@frozen
class RosConfig:
    """The ROS bridge: how a ROS node's world behaves (``ros:NODE.py`` controllers only)."""

    camera_rate: float | None = _key(
        None,
        Number(lo=0.0, lo_open=True, hi=50.0, optional=True),
        "how often the camera topics are published; null: as the course's camera nodes published for the node's "
        "client library, 8 Hz to rospy nodes (2020: a Python pass per frame), 15 Hz to rclpy nodes (2026)",
        "Hz",
    )
    cmd_timeout: float | None = _key(
        None,
        Number(lo=0.0, lo_open=True, optional=True),
        "stop the robot when no cmd_vel came for this long; null = hold the last one, as Gazebo does",
        "s",
    )
    stand_speed: float = _key(0.01, Number(lo=0.0), "a delivery manoeuvre is made standing: |v| at most this", "m/s")
    deliver_turn: float = _key(
        math.pi / 4,
        Number(lo=0.0, lo_open=True),
        "a delivery turns in place at least this far to one side, then back",
        "rad",
    )
    back_turn: float = _key(
        math.pi / 4,
        Number(lo=0.0, lo_open=True),
        "a delivery's turn back, from its largest turn, is at least this",
        "rad",
    )
    # The course's 2022-style nodes turn -135 deg and back +98 deg, ending 37 deg off the line, and re-find it.
    back_within: float = _key(
        math.pi / 3,
        Number(lo=0.0),
        "a delivery's turn back ends within this of the heading the robot stood with (then it re-finds the line)",
        "rad",
    )
    settle_time: float = _key(
        2.0, Number(lo=0.0), "after the last target's delivery, end the episode once this has passed", "s"
    )
    grace: float = _key(
        5.0, Number(lo=0.0), "simulated time a node gets to shut down (finally blocks, hooks) before it is ended", "s"
    )
    wall_guard: float = _key(
        10.0,
        Number(lo=0.1),
        "wall-clock seconds a node thread may run without waiting on ROS time, a queue or the keyboard",
        "s",
    )
    python: str = _key(
        "current", Interpreter(), "interpreter that runs the nodes: 'current' (mailsim's own) or a path to a python"
    )
    clock: str = _key(
        "robot",
        Choice(("robot", "gazebo")),
        "where ROS time starts: 'robot', the wall clock (about 1.6e9 s); 'gazebo', the simulated Gazebo's clock, "
        "which had run ros.launch_delay when the node started",
    )
    # The report's Appendix B log sees its first office at 40.209 s of Gazebo time; its node, from the report's
    # start, reaches that office 6.64 s after it starts.
    launch_delay: float = _key(
        33.6,
        Number(lo=0.0),
        "how long the simulated Gazebo has run when the node starts (roslaunch, then rosrun); its /clock",
        "s",
    )


@frozen
class Timings:
    """What the seed controller's moves cost in simulated time, as a planner prices a plan.

    >>> t = Timings.from_config(ControllerConfig())
    >>> t.deliver, t.uturn
    (12.0, 4.0)
    """

    speed: float
    """cruising speed along the line and through offices, m/s"""
    stop: float
    """standing still at each detected office before its colour is measured, s"""
    roll: float
    """driving on into an office after detecting it, before the stop, s"""
    deliver: float
    """the delivery manoeuvre: turn towards the doors, pause, turn back, s"""
    uturn: float
    """turning around in place on the line, s"""

    @classmethod
    def from_config(cls, cfg: ControllerConfig) -> Timings:
        return cls(
            speed=cfg.speed,
            stop=cfg.measure_time,
            roll=cfg.roll_time,
            deliver=2 * cfg.turn_time + cfg.deliver_pause,
            uturn=math.pi / cfg.uturn_rate,
        )


@frozen
class Config:
    """The whole tree; ``Config()`` is the seed report's system with mailsim's default noise."""

    sim: SimConfig = field(default_factory=SimConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    motion: MotionConfig = field(default_factory=MotionConfig)
    start: StartConfig = field(default_factory=StartConfig)
    localizer: LocalizerConfig = field(default_factory=LocalizerConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    ros: RosConfig = field(default_factory=RosConfig, metadata={"owned": True})
    """read by the ``ros:`` scheme's controllers only"""


OWNED_SECTIONS = frozenset(f.name for f in dataclasses.fields(Config) if f.metadata.get("owned"))
"""Sections that only some controllers read (those of a scheme that declares them its own): a result's
config lists such a section only when its controller reads it, so other results stay as they were."""


# --- reading and writing keys ---------------------------------------------------------------------------


@frozen
class KeyInfo:
    """What one dotted key is: its section, field name, kind, unit and description."""

    key: str
    section: str
    name: str
    kind: Kind
    doc: str
    unit: str
    default: Any


@functools.cache
def config_keys() -> Mapping[str, KeyInfo]:
    """Every dotted key of :class:`Config`, in tree order."""
    keys: dict[str, KeyInfo] = {}
    for section in dataclasses.fields(Config):
        cls = section.default_factory
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            key = f"{section.name}.{f.name}"
            meta = f.metadata
            keys[key] = KeyInfo(key, section.name, f.name, meta["kind"], meta["doc"], meta["unit"], f.default)
    return keys


@frozen
class Setting:
    """One ``key = value`` to apply.

    ``where`` says where it was written (``"galbraith.yaml:52"``, or the parameter it was passed as,
    written with :func:`~mailsim.errors.param` so that a front end can name it its own way) and
    ``label`` how the key was spelled there (``"defaults.camera.rgb_noise"``); both only shape error
    messages.
    """

    key: str
    value: Any
    where: str
    label: str = ""

    @property
    def origin(self) -> str:
        return f"{self.where}: {self.label or self.key}"


def setting_key(text: str) -> str:
    """The key of a ``KEY=VALUE`` text, as :func:`parse_setting` reads it, without reading the value."""
    return text.partition("=")[0].strip()


def parse_setting(text: str, where: str = param("settings")) -> Setting:
    """``"camera.rgb_noise=5"`` -> ``Setting("camera.rgb_noise", 5, where)``; the value is read as YAML.

    Raises:
        ConfigError: ``text`` is not ``KEY=VALUE``.
    """
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"{where} {text}: expected KEY=VALUE, e.g. camera.rgb_noise=5")
    return Setting(setting_key(text), parse_value(raw) if raw.strip() else None, where)


def lookup(key: str, origin: str) -> KeyInfo:
    """The :class:`KeyInfo` of ``key``, or a :class:`ConfigError` with a "did you mean" hint."""
    keys = config_keys()
    if key in keys:
        return keys[key]
    section, _, name = key.partition(".")
    same = [k for k in keys if k.startswith(section + ".")]
    if same:  # a known section: compare field names, not the shared prefix
        match = closest(name, [k.split(".", 1)[1] for k in same])
        hint = f" Did you mean '{section}.{match}'?" if match else f" Keys of {section!r}: {', '.join(same)}."
    else:
        match = closest(key, keys)
        sections = sorted({k.split(".")[0] for k in keys})
        hint = f" Did you mean {match!r}?" if match else f" Sections: {', '.join(sections)}."
    raise ConfigError(f"{origin}: unknown key {key!r}.{hint}")


def check_value(info: KeyInfo, value: Any, origin: str) -> Any:
    """``value`` converted to the key's type, or a :class:`ConfigError` saying what was expected."""
    try:
        return info.kind.parse(value)
    except Refused as exc:
        raise ConfigError(f"{origin}: {exc}: {_written(value)}; expected {info.kind.expect}") from None
    except (ValueError, TypeError):
        raise ConfigError(f"{origin}: expected {info.kind.expect}; got {_written(value)}") from None


def _written(value: Any) -> str:
    """``value`` as it was written, for a message."""
    return "null" if value is None else repr(value)


def apply_settings(config: Config, settings: Iterable[Setting]) -> Config:
    """A copy of ``config`` with ``settings`` applied in order; every key and value is checked."""
    sections = {s.name: getattr(config, s.name) for s in dataclasses.fields(config)}
    for setting in settings:
        info = lookup(setting.key, setting.origin)
        value = check_value(info, setting.value, setting.origin)
        sections[info.section] = dataclasses.replace(sections[info.section], **{info.name: value})
    return Config(**sections)


def flatten(tree: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """``{"camera": {"rgb_noise": 5}}`` -> ``("camera.rgb_noise", 5)``; non-mapping leaves end a key."""
    for name, value in tree.items():
        key = f"{prefix}{name}"
        if isinstance(value, Mapping):
            yield from flatten(value, key + ".")
        else:
            yield key, value


def get_value(config: Config, key: str) -> Any:
    """The value of dotted ``key`` in ``config``."""
    info = lookup(key, key)
    return getattr(getattr(config, info.section), info.name)


def to_dict(config: Config, reads: Collection[str] | None = None) -> dict[str, dict[str, Any]]:
    """The tree as nested plain dicts (tuples become lists), for JSON; given the :data:`OWNED_SECTIONS` that
    the result's controller ``reads``, without the others."""
    out: dict[str, dict[str, Any]] = {}
    for section in dataclasses.fields(config):
        if reads is not None and section.name in OWNED_SECTIONS and section.name not in reads:
            continue
        values = dataclasses.asdict(getattr(config, section.name))
        out[section.name] = {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}
    return out
