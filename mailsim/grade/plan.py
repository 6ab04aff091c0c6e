"""A grade as the sweep engine's plan: its targets and baselines (the controller axis) times its tests.

Each test of the rubric becomes one cell per controller that runs it: every target runs every test, and a
baseline runs the tests whose ``beats`` names it (a baseline that is also a target shares that target's cells).
The cells of one test share its seed key, the test's place in the rubric: episode ``e`` of test ``t`` has the
seed ``episode_seed(root, t, e)`` (``SeedSequence(root, spawn_key=(t, e))``, as a sweep's cells spawn theirs),
whichever controller runs it, so a target and its baseline meet the same episodes, pair by pair.
"""

from __future__ import annotations

import hashlib
import os
import shlex
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mailsim._version import __version__
from mailsim.config import Config, Setting, check_value, lookup
from mailsim.control.registry import check_planner
from mailsim.episode import check_targets
from mailsim.errors import ConfigError, MailsimError, OutputError, UsageError, param
from mailsim.files import check_output
from mailsim.frozen import frozen
from mailsim.grade.rubric import Rubric, TestSpec
from mailsim.grade.targets import Target
from mailsim.layers import layered_settings
from mailsim.messages import Event
from mailsim.sim import World
from mailsim.source import read_text
from mailsim.sweep.backends import check_dask, check_runners
from mailsim.sweep.grid import Grid, format_value, json_value
from mailsim.sweep.plan import BATCH_DEFAULT, Plan
from mailsim.sweep.table import SUFFIXES, TableFile
from mailsim.sweep.worker import CellJob, Job
from mailsim.task import RandomTargets
from mailsim.world.bundled import resolve_map

__all__ = ["LABELS", "Cell", "GradePlan", "plan_grade", "replay", "replay_command"]

LABELS = ("target", "test")
"""The label columns of a grade's table: which target (or baseline) ran the episode, in which test."""


@frozen
class Cell:
    """One cell of a grade: a controller on a test."""

    target: Target
    test: int
    """the test's index among those graded"""
    baseline: bool = False


@frozen(eq=False)
class PreparedTest:
    """A test with its map read and its config built."""

    spec: TestSpec
    world: World
    map_text: str
    map_sha256: str
    targets: tuple[int, ...] | RandomTargets
    config: Config
    settings: tuple[tuple[str, Any], ...]
    """the test's own settings, checked, as ``--set`` would give them to replay an episode"""


@frozen(eq=False)
class GradePlan:
    """A grade ready to run: the sweep engine's plan, and what each of its cells is."""

    plan: Plan
    rubric: Rubric
    tests: tuple[PreparedTest, ...]
    targets: tuple[Target, ...]
    baselines: tuple[Target, ...]
    cells: tuple[Cell, ...]
    temporary: Path | None
    """the folder of a table kept only while the grade runs (no ``table`` given), removed after"""

    def cell_of(self, target: str, test: int) -> int | None:
        """The cell of the target (or baseline) named ``target`` on test ``test``."""
        for index, cell in enumerate(self.cells):
            if cell.target.name == target and cell.test == test:
                return index
        return None


def plan_grade(
    *,
    rubric: Rubric,
    targets: Sequence[Target],
    baselines: Sequence[Target],
    table: str | Path | None,
    resume: bool = False,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    seed_secret: bool = False,
    isolated: bool = True,
    batch: int = BATCH_DEFAULT,
    python: str | None = None,
    record_failures: str | Path | None = None,
    log_line: Callable[[Event], str | None] | None = None,
) -> GradePlan:
    """Check every test of ``rubric`` (its map, targets and settings, with the rubric's lines) and build the plan;
    writes nothing."""
    n_workers = check_runners(backend, address, workers)
    if backend == "dask":
        check_dask()
    folder = None if record_failures is None else Path(record_failures)
    if folder is not None:
        from mailsim.record import check_record_folder

        check_record_folder(folder, param("record_failures"))
    if python is not None and os.sep in python:  # the workers run elsewhere
        python = os.path.abspath(python)
    tests = tuple(_prepare(test, i, python) for i, test in enumerate(rubric.tests))

    by_controller = {t.controller: t for t in targets}
    cells: list[Cell] = [Cell(target, i) for target in targets for i in range(len(tests))]
    for baseline in baselines:
        if baseline.controller in by_controller:
            continue  # a target's own cells serve
        for i, test in enumerate(tests):
            if baseline.name in test.spec.baselines:
                cells.append(Cell(baseline, i, baseline=True))

    temporary = None
    if table is None:
        if resume:
            raise UsageError(f"{param('resume')}: needs the episodes' table: give {param('out')} or {param('table')}")
        temporary = Path(tempfile.mkdtemp(prefix="mailsim-grade-"))
        table_path = temporary / "episodes.csv"
    else:
        table_path = Path(table)
        check_output(table_path, SUFFIXES, param("table"))
    table_file = TableFile(table_path, Grid(), ("targets",), LABELS)
    if table_file.exists() and not resume:
        raise OutputError(
            f"{param('table')} {table_path}: exists; pass {param('resume')} to continue the grade or remove it"
        )

    job = Job(
        map_text=tests[0].map_text,
        map_name=tests[0].spec.map,
        map_sha256=tests[0].map_sha256,
        targets=tests[0].targets,
        controller=cells[0].target.controller,
        configs=tuple(tests[c.test].config for c in cells),
        batch=batch,
        cells=tuple(
            CellJob(t.map_text, t.spec.map, t.map_sha256, t.targets, c.target.controller)
            for c in cells
            for t in [tests[c.test]]
        ),
        keep_going=True,
        targets_column=True,
        bare_folder=isolated,
        record_failures=None if folder is None else str(folder.resolve()),
        log_line=log_line,
    )
    spec_base = {
        "version": __version__,
        "grade": [_test_json(t) for t in tests],
        "targets": [_target_json(t) for t in targets],
        "baselines": [_target_json(t) for t in baselines],
    }
    plan = Plan(
        job=job,
        world=tests[0].world,
        grid=Grid(),
        episodes=max(t.spec.episodes for t in tests),
        table=table_file,
        backend=backend,
        workers=n_workers,
        address=address,
        plot=None,
        spec_base=spec_base,
        run_args=(),
        labels=tuple({"target": c.target.name, "test": tests[c.test].spec.name} for c in cells),
        cell_episodes=tuple(tests[c.test].spec.episodes for c in cells),
        seed_cells=tuple(tests[c.test].spec.key for c in cells),
        seed_secret=seed_secret,
        isolated=isolated,
    )
    return GradePlan(plan, rubric, tests, tuple(targets), tuple(baselines), tuple(cells), temporary)


def _prepare(test: TestSpec, index: int, python: str | None = None) -> PreparedTest:
    where = test.lines.get("map", test.where)
    try:
        source = resolve_map(test.map)
        text = read_text(source)
        world = World.from_text(text, str(source))
    except MailsimError as exc:
        raise ConfigError(f"{where}: tests[{index}].map: {exc}") from None
    try:
        targets = check_targets(world, test.targets)
    except MailsimError as exc:
        raise ConfigError(f"{test.lines.get('targets', test.where)}: tests[{index}].targets: {exc.message}") from None
    own: list[Setting] = list(test.settings)
    if test.start is not None:
        own.append(Setting("start.at", test.start, test.lines.get("start", test.where), f"tests[{index}].start"))
    if test.max_time is not None:
        own.append(Setting("sim.max_time", test.max_time, test.lines["max_time"], f"tests[{index}].max_time"))
    settings = layered_settings(noise=test.noise, settings=own)
    if python is not None:  # how nodes are started, not what they meet: no replay needs it
        settings.append(Setting("ros.python", python, param("python"), "ros.python"))
    config = world.config(settings)
    check_planner(config, [*world.spec.defaults, *settings])
    checked = tuple((s.key, check_value(lookup(s.key, s.origin), s.value, s.origin)) for s in test.settings)
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    return PreparedTest(test, world, text, digest, targets, config, checked)


def _test_json(test: PreparedTest) -> dict[str, Any]:
    spec = test.spec
    return {
        "name": spec.name,
        "map": {"path": spec.map, "sha256": test.map_sha256},
        "targets": str(test.targets) if isinstance(test.targets, RandomTargets) else list(test.targets),
        "episodes": spec.episodes,
        "noise": spec.noise,
        "settings": [[k, json_value(v)] for k, v in test.settings],
        "start": spec.start,
        "max_time": spec.max_time,
    }


def _target_json(target: Target) -> dict[str, Any]:
    from mailsim.control.registry import ControllerSpec

    try:
        digest = ControllerSpec.parse(target.controller).sha256()
    except (OSError, MailsimError):
        digest = None
    return {"target": target.name, "controller": target.controller, "sha256": digest}


def replay_command(target: Target, test: PreparedTest, seed: int) -> str:
    """The one-line command that replays the episode of ``target`` on ``test`` with ``seed``: ``mailsim ros ...``
    for a ROS target, ``mailsim run ...`` for a controller."""
    spec = test.spec
    return replay(
        target, map=spec.map, targets=test.targets, noise=spec.noise, settings=test.settings, start=spec.start,
        max_time=spec.max_time, seed=seed,
    )  # fmt: skip


def replay(
    target: Target,
    *,
    map: str,
    targets: tuple[int, ...] | RandomTargets,
    seed: int,
    noise: str | None = None,
    settings: Sequence[tuple[str, Any]] = (),
    start: float | str | None = None,
    max_time: float | None = None,
) -> str:
    """``mailsim ros ...`` or ``mailsim run ...``: the command that replays one episode of ``target``, recording it
    as ``seedN.mcap``."""
    deliver = [str(targets)] if isinstance(targets, RandomTargets) else [str(t) for t in targets]
    args = ["--map", map, "--deliver", *deliver]
    if noise:
        args += ["--noise", noise]
    for key, value in settings:
        args += ["--set", f"{key}={format_value(value)}"]
    if start is not None:
        args += ["--start", format_value(start)]
    if max_time is not None:
        args += ["--max-time", format_value(max_time)]
    args += ["--seed", str(seed)]
    args += ["--record", f"seed{seed}.mcap"]  # the replay recorded, for a viewer (docs/recording.md)
    if target.ros is not None:
        files, node_args = target.ros
        tail = ["--", *node_args] if node_args else []
        return shlex.join(["mailsim", "ros", *files, *args, *tail])
    if target.controller != "seed":
        head, _, attr = target.controller.rpartition(":")
        shown = f"{os.path.relpath(head)}:{attr}" if head.endswith(".py") and os.path.isabs(head) else target.controller
        args += ["--controller", shown]
    return shlex.join(["mailsim", "run", *args])
