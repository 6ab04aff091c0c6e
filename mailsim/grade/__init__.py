"""Grading: controllers and ROS nodes judged by a rubric's criteria over seeded episodes, on the sweep engine.

:func:`grade` is what ``mailsim grade`` calls. The data flow, one module each::

    rubric.yaml ──rubric──▶ tests and criteria      TARGET... ──targets──▶ controller specs
        ──plan──▶ the sweep engine's plan: (targets + baselines) by tests, a test's seeds shared by its controllers
        ──mailsim.sweep.run_plan──▶ the episodes' table (workers, Dask, resume)
        ──verdict──▶ each criterion judged from the table ──report──▶ table, JUnit, Markdown, Gradescope, JSON, CSV

The verdict depends on the rubric, the targets and the seeds alone: not on the machine, its load, the number of
workers or interruptions (every episode is simulated time, deterministic, and seeded by its test and index).
``mailsim grade`` is not a sandbox: a submission's code runs with the grader's rights (see docs/grading.md).
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from mailsim.errors import ConfigError, MailsimError, UsageError, did_you_mean, param
from mailsim.frozen import frozen
from mailsim.grade.plan import GradePlan, PreparedTest, plan_grade, replay_command
from mailsim.grade.rubric import Rubric, TestSpec, default_rubric, load_rubric
from mailsim.grade.targets import Target, check_distinct, resolve_target
from mailsim.grade.verdict import CriterionResult, judge
from mailsim.messages import Event
from mailsim.sweep import SweepProgress, run_plan

__all__ = ["CriterionResult", "GradeResult", "TargetGrade", "TestGrade", "grade", "read_seed_file"]


@frozen
class TestGrade:
    """One target's result on one test."""

    __test__ = False  # not a pytest test class

    test: PreparedTest
    index: int
    episodes: int
    criteria: tuple[CriterionResult, ...]
    replays: dict[int, str]
    """the replay command of each seed that counts against a criterion"""

    @property
    def spec(self) -> TestSpec:
        return self.test.spec

    @property
    def max_score(self) -> float:
        return self.spec.weight

    @property
    def share(self) -> float:
        """What one criterion is worth: an equal share of the test's weight."""
        return self.spec.weight / len(self.criteria)

    @property
    def score(self) -> float:
        return round(sum(self.share for c in self.criteria if c.passed), 9)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)


@frozen
class TargetGrade:
    """One target's results on every test."""

    target: Target
    tests: tuple[TestGrade, ...]

    @property
    def score(self) -> float:
        return round(sum(t.score for t in self.tests), 9)

    @property
    def max_score(self) -> float:
        return round(sum(t.max_score for t in self.tests), 9)

    @property
    def passed(self) -> bool:
        return all(t.passed for t in self.tests)


@frozen
class GradeResult:
    """A finished grade: every target's grade, and what it ran."""

    rubric: Rubric
    grades: tuple[TargetGrade, ...]
    seed: int | None
    """the root seed, or None when it is a secret (from a seed file)"""
    table: Path | None
    """the episodes' table, when it is kept"""
    episodes: int
    ran: int
    resumed: int
    wall_time_s: float

    @property
    def passed(self) -> bool:
        return all(g.passed for g in self.grades)


def read_seed_file(path: str | Path) -> int:
    """The root seed held in ``path``: its first word that is not in a ``#`` comment, a whole number >= 0.

    Raises:
        ConfigError: no such file, or no such number in it (naming its line).
    """
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{param('seed_file')} {name}: cannot read it ({exc})") from None
    for number, line in enumerate(text.splitlines(), start=1):
        word = line.partition("#")[0].strip()
        if not word:
            continue
        if not word.isdigit():  # not echoed: it may be most of the secret
            raise ConfigError(f"{name}:{number}: expected the root seed, a whole number >= 0")
        return int(word)
    raise ConfigError(f"{name}: holds no root seed; expected a whole number >= 0 on a line of its own")


def grade(
    targets: Sequence[str],
    *,
    rubric: Rubric | str | Path | None = None,
    hidden: str | Path | None = None,
    seed: int | None = None,
    seed_file: str | Path | None = None,
    episodes: int | None = None,
    only: Sequence[str] = (),
    table: str | Path | None = None,
    resume: bool = False,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    isolated: bool = True,
    python: str | None = None,
    record_failures: str | Path | None = None,
    log_line: Callable[[Event], str | None] | None = None,
    progress: Callable[[SweepProgress], None] | None = None,
) -> GradeResult:
    """Grade each of ``targets`` by ``rubric`` (default: :func:`~mailsim.grade.rubric.default_rubric`).

    Args:
        targets: controllers, ROS nodes, packages, launch files or submission folders (see
            :mod:`mailsim.grade.targets`).
        rubric: a rubric, or its file.
        hidden: a rubric file of further tests, whose results a student sees only once grades are published.
        seed: the root seed, in place of the rubric's.
        seed_file: a file holding the root seed in place of the rubric's, kept secret: no output names it.
        episodes: every test's episodes, in place of the rubric's.
        only: the names of the tests to run (default: all); each meets the episodes it meets among all.
        table: the episodes' table (``.csv``, ``.jsonl``, ``.parquet``), kept for ``resume``; None: a temporary one.
        resume: continue the grade whose table is ``table``.
        backend, workers, address: where the episodes run, as a sweep's.
        isolated: run the episodes in worker processes even with one worker (the command line always does: a
            node's parent process then holds nothing of the grader's command).
        python: the interpreter ROS nodes run under (``ros.python``), e.g. a wrapper that starts Python as another
            user; not part of any replay command, as it changes no episode.
        record_failures: a folder where each episode run now that did not succeed is recorded as a ROS 2 bag,
            ``cellC-seedS/`` (C the table's ``cell``), as a sweep's are (the ``record`` extra).
        log_line: the text of an event's line in a recording's ``/rosout``.
        progress: called as the sweep's progress callback.

    Raises:
        MailsimError: a bad rubric or target (one line, before any episode runs).
        WorkerDied: a worker process died; the table is kept for ``resume`` when it was given.
    """
    wall0 = time.perf_counter()
    if not targets:
        raise UsageError("expected at least one target to grade", param="targets")
    book = _rubric(rubric, hidden, episodes, only)
    if seed_file is not None and seed is not None:
        raise UsageError(f"{param('seed_file')}: the root seed is also given by {param('seed')}; give it in one place")
    root = read_seed_file(seed_file) if seed_file is not None else book.seed if seed is None else seed
    resolved = [resolve_target(t) for t in targets]
    check_distinct(resolved)
    baselines = _baselines(book, resolved)
    planned = plan_grade(
        rubric=book,
        targets=resolved,
        baselines=baselines,
        table=table,
        resume=resume,
        backend=backend,
        workers=workers,
        address=address,
        seed_secret=seed_file is not None,
        isolated=isolated,
        python=python,
        record_failures=record_failures,
        log_line=log_line,
    )
    try:
        done = run_plan(planned.plan, seed=root, progress=progress)
        rows = list(planned.plan.table.rows())
    finally:
        if planned.temporary is not None:
            shutil.rmtree(planned.temporary, ignore_errors=True)
    grades = _judge(planned, rows, root)
    return GradeResult(
        rubric=book,
        grades=grades,
        seed=None if seed_file is not None else root,
        table=None if planned.temporary is not None else planned.plan.table.out,
        episodes=planned.plan.total,
        ran=done.ran,
        resumed=done.resumed,
        wall_time_s=time.perf_counter() - wall0,
    )


def _rubric(
    rubric: Rubric | str | Path | None, hidden: str | Path | None, episodes: int | None, only: Sequence[str]
) -> Rubric:
    book = default_rubric() if rubric is None else rubric if isinstance(rubric, Rubric) else load_rubric(rubric)
    tests = list(book.tests)
    if hidden is not None:
        extra = load_rubric(hidden, hidden=True)
        public = {t.name for t in tests}
        for test in extra.tests:
            if test.name in public:
                where = test.lines.get("name", test.where)
                raise ConfigError(f"{where}: test name {test.name!r} is also in {book.source}")
        tests += [replace(t, key=len(book.tests) + t.key) for t in extra.tests]
    if only:
        names = [t.name for t in tests]
        for name in only:
            if name not in names:
                hint = did_you_mean(name, names) or f" It has: {', '.join(names)}."
                raise UsageError(f"{param('only')} {name}: no such test in {book.source}.{hint}")
        tests = [t for t in tests if t.name in only]
    if episodes is not None:
        if episodes < 1:
            raise UsageError(f"{param('episodes')} {episodes}: expected at least 1")
        tests = [replace(t, episodes=episodes) for t in tests]
    return Rubric(book.seed, tuple(tests), book.source)


def _baselines(book: Rubric, targets: Sequence[Target]) -> list[Target]:
    """The baselines the rubric's ``beats`` name, resolved as targets are (a path relative to the rubric first)."""
    found: dict[str, Target] = {}
    folder = Path(book.source).parent if Path(book.source).is_file() else Path(".")
    for index, test in enumerate(book.tests):
        for name in test.baselines:
            if name in found:
                continue
            local = folder / name.partition(":")[0]
            text = (
                str(folder / name) if not Path(name).is_absolute() and local.exists() and folder != Path(".") else name
            )
            try:
                resolved = resolve_target(text)
            except MailsimError as exc:
                where = test.lines.get("criteria", test.where)
                raise ConfigError(f"{where}: tests[{index}].criteria.beats: {name}: {exc.message}") from None
            found[name] = Target(name, resolved.controller, resolved.ros, resolved.folder)
    return list(found.values())


def _judge(planned: GradePlan, rows: list[dict[str, Any]], root: int) -> tuple[TargetGrade, ...]:
    by_cell: dict[int, list[dict[str, Any]]] = {}
    for row in rows:
        by_cell.setdefault(int(row["cell"]), []).append(row)
    for cell_rows in by_cell.values():
        cell_rows.sort(key=lambda r: int(r["episode"]))
    controllers = {t.name: t for t in (*planned.targets, *planned.baselines)}
    by_controller = {t.controller: t.name for t in planned.targets}
    grades = []
    for target in planned.targets:
        tests = []
        for index, test in enumerate(planned.tests):
            cell = planned.cell_of(target.name, index)
            assert cell is not None
            mine = by_cell.get(cell, [])
            results = []
            for criterion in test.spec.criteria:
                base = None
                if hasattr(criterion, "baseline"):
                    other = controllers[criterion.baseline]
                    name = by_controller.get(other.controller, other.name)
                    other_cell = planned.cell_of(name, index)
                    base = by_cell.get(other_cell, []) if other_cell is not None else []
                results.append(judge(criterion, mine, base))
            seeds = sorted({f.seed for c in results for f in c.failures})
            replays = {s: replay_command(target, test, s) for s in seeds}
            tests.append(TestGrade(test, index, len(mine), tuple(results), replays))
        grades.append(TargetGrade(target, tuple(tests)))
    return tuple(grades)
