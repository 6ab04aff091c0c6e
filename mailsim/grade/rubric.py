"""Rubrics: the tests a grade runs and the criteria each must meet, read from YAML with the line of every key.

A rubric file::

    seed: 2026                  # the root seed of every test's episodes (--seed-file replaces it)
    episodes: 20                # episodes of a test that does not say
    tests:
      - name: demo
        map: galbraith          # a bundled map or a file (relative to the rubric)
        targets: [7, 9, 0]      # or random:3, drawn from each episode's seed
        noise: default          # a preset or a noise file; settings: {KEY: VALUE} on top
        start: random           # start.at: random, between or a position in office units
        episodes: 35
        weight: 2
        criteria:
          success: {at_least: 0.9, rule: proven}
          wrong_deliveries: 0
          median_time: 300
          beats: seed

Every problem is one :class:`~mailsim.errors.ConfigError` line, ``rubric.yaml:7: tests[0].criteria.sucess:
unknown key 'sucess'. Did you mean 'success'?``, as a map's are. :data:`DEFAULT` is the rubric of a grade
given none: the demo and a random-target test on every bundled map.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import field
from pathlib import Path
from typing import Any

from mailsim.config import Setting, flatten
from mailsim.errors import ConfigError, MailsimError, did_you_mean
from mailsim.frozen import frozen
from mailsim.source import Document, KeyPath, format_path, load_yaml, parse_yaml
from mailsim.task import RandomTargets

__all__ = [
    "RULES",
    "VISIBILITIES",
    "Beats",
    "Criterion",
    "MedianTime",
    "Rubric",
    "Success",
    "TestSpec",
    "WrongDeliveries",
    "default_rubric",
    "load_rubric",
    "parse_rubric",
]

RULES = ("rate", "proven", "plausible")
"""How a success rate is judged against its bound: k/n >= p; the Wilson lower bound >= p; the upper bound >= p."""
VISIBILITIES = ("visible", "hidden", "after_due_date", "after_published")
"""Gradescope's visibility of a test's results to the student."""
BY = ("success", "time")
"""What ``beats`` compares (``by``; not ``on``, which YAML reads as true)."""

_TOP = ("seed", "episodes", "criteria", "tests")
_TEST = (
    "name",
    "map",
    "targets",
    "noise",
    "settings",
    "start",
    "max_time",
    "episodes",
    "weight",
    "visibility",
    "criteria",
)
_CRITERIA = ("success", "wrong_deliveries", "median_time", "beats")
_SUCCESS = ("at_least", "rule", "confidence")
_BEATS = ("baseline", "by", "alpha")

EPISODES_DEFAULT = 20


@frozen
class Success:
    """The success rate is at least ``at_least``, judged by ``rule`` (see :data:`RULES`)."""

    at_least: float
    rule: str = "rate"
    confidence: float = 0.95

    def describe(self) -> str:
        how = "" if self.rule == "rate" else f", {self.rule} at {self.confidence:.0%}"
        return f"success rate >= {_pct(self.at_least)}{how}"


@frozen
class WrongDeliveries:
    """At most ``at_most`` deliveries at a wrong office over all the test's episodes."""

    at_most: int

    def describe(self) -> str:
        return f"wrong deliveries <= {self.at_most}"


@frozen
class MedianTime:
    """The median time to finish is at most ``at_most_s`` simulated seconds; an episode that did not succeed counts
    as never finishing."""

    at_most_s: float

    def describe(self) -> str:
        return f"median time to finish <= {self.at_most_s:g} s"


@frozen
class Beats:
    """Better than ``baseline`` on the same seeds, one-sided at level ``alpha``: by ``success``, McNemar's exact test
    (the episodes where one succeeded and the other did not); by ``time``, the sign test over the episodes whose
    times differ (an episode that did not succeed counts as never finishing)."""

    baseline: str
    """a controller or ROS target, as ``mailsim grade`` takes its targets"""
    by: str = "success"
    alpha: float = 0.05

    def describe(self) -> str:
        return f"beats {self.baseline} by {self.by} (p <= {self.alpha:g})"


Criterion = Success | WrongDeliveries | MedianTime | Beats


@frozen
class TestSpec:
    """One test of a rubric: the episodes it runs and the criteria they must meet."""

    __test__ = False  # not a pytest test class

    name: str
    map: str
    """a bundled map's name or a file's path (made relative to where the command runs)"""
    targets: tuple[int, ...] | RandomTargets
    episodes: int
    criteria: tuple[Criterion, ...]
    weight: float = 1.0
    noise: str | None = None
    settings: tuple[Setting, ...] = ()
    start: float | str = "random"
    max_time: float | None = None
    visibility: str = "visible"
    where: str = ""
    """``rubric.yaml:12``: where the test is written, for messages"""
    lines: Mapping[str, str] = field(default_factory=dict)
    """``file:line`` of each of its keys"""
    key: int = 0
    """its seed key: its place among the rubric's tests (the hidden ones after them), which a test chosen alone
    (``--test``) keeps, so that it meets the same episodes"""

    @property
    def baselines(self) -> tuple[str, ...]:
        return tuple(c.baseline for c in self.criteria if isinstance(c, Beats))


@frozen
class Rubric:
    """A rubric: a root seed and its tests, in order (a test's index keys its episodes' seeds)."""

    seed: int
    tests: tuple[TestSpec, ...]
    source: str = "the default rubric"
    """the rubric's file, or what it is"""


def load_rubric(path: str | Path, *, hidden: bool = False) -> Rubric:
    """Read and check the rubric at ``path``; ``hidden``: its tests' results are shown to a student only once the
    grades are published, unless they say otherwise.

    Raises:
        ConfigError: the rubric's file, line, key and what was expected.
    """
    try:
        doc = load_yaml(path)
    except MailsimError as exc:
        raise ConfigError(str(exc)) from None
    return _Reader(doc, Path(path).parent, hidden).rubric()


def parse_rubric(text: str, name: str = "<rubric>", folder: str | Path = ".") -> Rubric:
    """The rubric of YAML ``text`` (its files relative to ``folder``)."""
    try:
        doc = parse_yaml(text, name)
    except MailsimError as exc:
        raise ConfigError(str(exc)) from None
    return _Reader(doc, Path(folder), False).rubric()


class _Reader:
    def __init__(self, doc: Document, folder: Path, hidden: bool) -> None:
        self.doc, self.folder, self.hidden = doc, folder, hidden

    def fail(self, path: KeyPath, message: str) -> ConfigError:
        error = self.doc.error(path, message, ConfigError)
        assert isinstance(error, ConfigError)
        return error

    def mapping(self, value: Any, path: KeyPath, allowed: Sequence[str], what: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected {what}; got {_show(value)}")
        for key in value:
            if key not in allowed:
                hint = did_you_mean(key, allowed) or f" Expected one of: {', '.join(allowed)}."
                raise self.fail((*path, key), f"unknown key {key!r}.{hint}")
        return value

    def number(self, value: Any, path: KeyPath, *, lo: float, hi: float = math.inf, what: str) -> float:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        if not ok or not lo <= value <= hi:
            raise self.fail(path, f"expected {what}; got {_show(value)}")
        return float(value)

    def whole(self, value: Any, path: KeyPath, *, lo: int, what: str) -> int:
        if not isinstance(value, int) or isinstance(value, bool) or value < lo:
            raise self.fail(path, f"expected {what}; got {_show(value)}")
        return value

    def text(self, value: Any, path: KeyPath, what: str) -> str:
        if not isinstance(value, str) or not value.strip():
            raise self.fail(path, f"expected {what}; got {_show(value)}")
        return value

    def rubric(self) -> Rubric:
        data = self.doc.data
        if data is None:
            raise self.fail((), "the file is empty; expected a rubric with tests")
        top = self.mapping(data, (), _TOP, "a rubric: a mapping with tests")
        if "tests" not in top:
            raise self.fail((), "missing key 'tests' at the top level; expected the list of tests")
        seed = self.whole(top.get("seed", 0), ("seed",), lo=0, what="a non-negative integer")
        episodes = self.whole(top.get("episodes", EPISODES_DEFAULT), ("episodes",), lo=1, what="at least 1 episode")
        criteria = None
        if "criteria" in top:
            criteria = self.criteria(top["criteria"], ("criteria",))
        tests = top["tests"]
        if not isinstance(tests, list) or not tests:
            raise self.fail(("tests",), f"expected a list of tests, at least one; got {_show(tests)}")
        read = [self.test(t, ("tests", i), episodes, criteria) for i, t in enumerate(tests)]
        seen: dict[str, int] = {}
        for i, test in enumerate(read):
            if test.name in seen:
                raise self.fail(("tests", i, "name"), f"test name {test.name!r} is also test {seen[test.name]}'s")
            seen[test.name] = i
        return Rubric(seed, tuple(read), self.doc.name)

    def test(self, value: Any, path: KeyPath, episodes: int, criteria: tuple[Criterion, ...] | None) -> TestSpec:
        test = self.mapping(value, path, _TEST, "a test: a mapping with name, map and targets")
        for key in ("name", "map", "targets"):
            if key not in test:
                raise self.fail(path, f"missing key {key!r}")
        name = self.text(test["name"], (*path, "name"), "a name")
        map_ref = self.text(test["map"], (*path, "map"), "a bundled map's name or a map file")
        if not Path(map_ref).is_absolute() and (self.folder / map_ref).exists():
            map_ref = str(self.folder / map_ref)
        targets = self.targets(test["targets"], (*path, "targets"))
        noise = None
        if "noise" in test:
            noise = self.text(test["noise"], (*path, "noise"), "a noise preset or a noise file")
            if (self.folder / noise).is_file():
                noise = str(self.folder / noise)
        settings = self.settings(test.get("settings", {}), (*path, "settings"))
        start = test.get("start", "random")
        if not (isinstance(start, str) or (isinstance(start, int | float) and not isinstance(start, bool))):
            raise self.fail((*path, "start"), f"expected random, between or a position in office units; got {start!r}")
        if any(s.key == "start.at" for s in settings):
            raise self.fail((*path, "settings", "start"), "start.at is also given by start; give it in one place")
        if "max_time" in test and any(s.key == "sim.max_time" for s in settings):
            raise self.fail((*path, "max_time"), "sim.max_time is also given in settings; give it in one place")
        max_time = None
        if "max_time" in test:
            max_time = self.number(test["max_time"], (*path, "max_time"), lo=1e-9, what="simulated seconds above 0")
        count = self.whole(test.get("episodes", episodes), (*path, "episodes"), lo=1, what="at least 1 episode")
        weight = self.number(test.get("weight", 1.0), (*path, "weight"), lo=0.0, what="a weight >= 0")
        default_visibility = "after_published" if self.hidden else "visible"
        visibility = test.get("visibility", default_visibility)
        if visibility not in VISIBILITIES:
            hint = did_you_mean(str(visibility), VISIBILITIES) or f" Expected one of: {', '.join(VISIBILITIES)}."
            raise self.fail((*path, "visibility"), f"unknown visibility {visibility!r}.{hint}")
        if "criteria" in test:
            own = self.criteria(test["criteria"], (*path, "criteria"))
        elif criteria is not None:
            own = criteria
        else:
            raise self.fail(path, "missing key 'criteria' (and the rubric gives none for every test)")
        return TestSpec(
            name=name,
            map=map_ref,
            targets=targets,
            episodes=count,
            criteria=own,
            weight=weight,
            noise=noise,
            settings=settings,
            start=start,
            max_time=max_time,
            visibility=visibility,
            where=self.doc.where(path),
            lines={key: self.doc.where((*path, key)) for key in test},
            key=int(path[1]),
        )

    def targets(self, value: Any, path: KeyPath) -> tuple[int, ...] | RandomTargets:
        if isinstance(value, str) and value.startswith("random:"):
            count = value.removeprefix("random:")
            if count.isdigit() and int(count) >= 1:
                return RandomTargets(int(count))
        ok = isinstance(value, list) and value and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        if not ok:
            raise self.fail(path, f"expected office ids (e.g. [7, 9, 0]) or random:K; got {_show(value)}")
        return tuple(value)

    def settings(self, value: Any, path: KeyPath) -> tuple[Setting, ...]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping of config keys (see 'mailsim config'); got {_show(value)}")
        out = []
        for key, raw in flatten(value):
            key_path: KeyPath = (*path, *key.split("."))
            out.append(Setting(key, raw, self.doc.where(key_path), format_path(key_path)))
        return tuple(out)

    def criteria(self, value: Any, path: KeyPath) -> tuple[Criterion, ...]:
        found = self.mapping(value, path, _CRITERIA, "criteria: a mapping of success, wrong_deliveries, ...")
        if not found:
            raise self.fail(path, "expected at least one criterion")
        out: list[Criterion] = []
        for key, raw in found.items():
            at = (*path, key)
            if key == "success":
                out.append(self.success(raw, at))
            elif key == "wrong_deliveries":
                out.append(WrongDeliveries(self.whole(raw, at, lo=0, what="a number of deliveries >= 0")))
            elif key == "median_time":
                out.append(MedianTime(self.number(raw, at, lo=0.0, what="simulated seconds >= 0")))
            else:
                out.append(self.beats(raw, at))
        return tuple(out)

    def success(self, value: Any, path: KeyPath) -> Success:
        if not isinstance(value, dict):
            return Success(self.number(value, path, lo=0.0, hi=1.0, what="a success rate in [0, 1], e.g. 0.9"))
        spec = self.mapping(value, path, _SUCCESS, "at_least, rule and confidence")
        if "at_least" not in spec:
            raise self.fail(path, "missing key 'at_least'")
        at_least = self.number(spec["at_least"], (*path, "at_least"), lo=0.0, hi=1.0, what="a success rate in [0, 1]")
        rule = spec.get("rule", "rate")
        if rule not in RULES:
            hint = did_you_mean(str(rule), RULES) or f" Expected one of: {', '.join(RULES)}."
            raise self.fail((*path, "rule"), f"unknown rule {rule!r}.{hint}")
        confidence = self.number(
            spec.get("confidence", 0.95), (*path, "confidence"), lo=0.5, hi=0.9999, what="a confidence in [0.5, 1)"
        )
        return Success(at_least, rule, confidence)

    def beats(self, value: Any, path: KeyPath) -> Beats:
        if isinstance(value, str):
            return Beats(self.text(value, path, "a baseline: a controller or ROS target"))
        spec = self.mapping(value, path, _BEATS, "a baseline, or baseline, by and alpha")
        if "baseline" not in spec:
            raise self.fail(path, "missing key 'baseline'")
        baseline = self.text(spec["baseline"], (*path, "baseline"), "a baseline: a controller or ROS target")
        by = spec.get("by", "success")
        if by not in BY:
            hint = did_you_mean(str(by), BY) or f" Expected one of: {', '.join(BY)}."
            raise self.fail((*path, "by"), f"unknown comparison {by!r}.{hint}")
        alpha = self.number(spec.get("alpha", 0.05), (*path, "alpha"), lo=1e-9, hi=0.5, what="a level in (0, 0.5]")
        return Beats(baseline, by, alpha)


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _pct(x: float) -> str:
    return f"{x * 100:g}%"


DEFAULT_TEXT = """\
# mailsim's default rubric: the report's demo, and three random targets on every bundled map, each episode started
# on the line between two offices and given 600 simulated seconds (of 40 three-target episodes from random starts on
# each map, the seed controller's slowest took 402 s, on l-building).
seed: 0
tests:
  - name: demo
    map: galbraith
    targets: [7, 9, 0]
    start: between
    max_time: 600
    episodes: 20
    weight: 2
    criteria:
      success: 0.9
      wrong_deliveries: 1
"""


def default_rubric() -> Rubric:
    """:data:`DEFAULT`, with a random-target test on each map bundled now."""
    from mailsim.world.bundled import bundled_maps

    text = DEFAULT_TEXT
    for name in bundled_maps():
        text += (
            f"  - name: {name} random\n    map: {name}\n    targets: random:3\n    start: between\n"
            "    max_time: 600\n    episodes: 10\n    criteria:\n      success: 0.8\n"
        )
    rubric = parse_rubric(text, "the default rubric")
    return Rubric(rubric.seed, rubric.tests, "the default rubric")


def __getattr__(name: str) -> Any:
    """``DEFAULT``, the default rubric, built on first use (PEP 562): it lists the bundled maps."""
    if name == "DEFAULT":
        return default_rubric()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
