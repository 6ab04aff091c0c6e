"""mailsim's pytest plugin: a ``mailsim`` fixture for a team's own tests of their controller or ROS nodes.

::

    def test_the_demo(mailsim):
        run = mailsim.run("src/my_node.py", map="galbraith", deliver=[7, 9, 0])
        run.assert_delivered()
        run.assert_finished_within(300)

    def test_the_rubric(mailsim):
        mailsim.grade("src/my_node.py", rubric="rubric.yaml").assert_passes()

Options: ``--mailsim-episodes N`` (every grade's tests run N episodes), ``--mailsim-seed N`` (the seed of a run
given none, and every grade's root seed) and ``--mailsim-record-failures DIR`` (each failed run's result as JSON
and its recording as a ROS 2 bag, with the ``record`` extra; each failed grade's report as JSON). A failure reads
as ``mailsim grade``'s: what was expected, what happened, and the command that replays it.

Registered through the ``pytest11`` entry point, the module imports nothing of mailsim's simulator until a test
asks for the fixture, so that installing mailsim does not slow any other test run.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from mailsim.episode import EpisodeResult
    from mailsim.grade import GradeResult
    from mailsim.record import Recording

__all__ = ["Grade", "Mailsim", "Run"]

RUN_SEED = 1
"""The seed of a run given none, without ``--mailsim-seed``: the demo's."""


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("mailsim", "mailsim: runs and grades of controllers and ROS nodes")
    group.addoption("--mailsim-episodes", type=int, metavar="N", help="Every mailsim grade's tests run N episodes.")
    group.addoption("--mailsim-seed", type=int, metavar="N", help="The seed of runs given none; every grade's root.")
    group.addoption(
        "--mailsim-record-failures", metavar="DIR", help="Keep each failed mailsim run (JSON, a bag) and grade (JSON)."
    )


@pytest.fixture
def mailsim(request: pytest.FixtureRequest) -> Mailsim:
    """Run episodes (:meth:`Mailsim.run`) and grades (:meth:`Mailsim.grade`) of a controller or ROS nodes."""
    return Mailsim(request.config, request.node.nodeid)


class Mailsim:
    """What the ``mailsim`` fixture gives a test."""

    def __init__(self, config: pytest.Config, nodeid: str) -> None:
        self._config, self._nodeid = config, nodeid

    def _option(self, name: str) -> Any:
        return self._config.getoption(name)

    def _record(self, name: str, doc: dict[str, Any]) -> Path | None:
        folder = self._option("mailsim_record_failures")
        if folder is None:
            return None
        Path(folder).mkdir(parents=True, exist_ok=True)
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", self._nodeid).strip("_")
        path = Path(folder) / f"{stem}-{name}.json"
        path.write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n", encoding="utf-8")
        return path

    def run(
        self,
        target: str = "seed",
        *,
        map: str | Path = "galbraith",
        deliver: Sequence[int] | str = (7, 9, 0),
        seed: int | None = None,
        start: float | str | None = None,
        noise: str | None = None,
        settings: dict[str, Any] | None = None,
        max_time: float | None = None,
    ) -> Run:
        """One episode of ``target`` (a controller, or ROS nodes, as ``mailsim grade`` takes them); ``deliver`` is
        office ids or ``"random:K"``."""
        from mailsim.config import Setting
        from mailsim.control.registry import ControllerSpec
        from mailsim.episode import run_episode
        from mailsim.grade.targets import resolve_target
        from mailsim.layers import layered_settings
        from mailsim.sim import World
        from mailsim.task import targets_of

        resolved = resolve_target(target)
        world = World.load(map)
        chosen = targets_of(deliver)
        own = [Setting(k, v, "mailsim.run", k) for k, v in (settings or {}).items()]
        layers = layered_settings(noise=noise, settings=own, start=start, max_time=max_time)
        episode_seed = seed if seed is not None else self._option("mailsim_seed")
        episode_seed = RUN_SEED if episode_seed is None else episode_seed
        controller = ControllerSpec.parse(resolved.controller).make()
        config = world.config(layers)
        recording = None
        if self._option("mailsim_record_failures") is not None:
            from mailsim.record import Recording, recorder_available

            recording = Recording(world, config) if recorder_available() else None
        result = run_episode(
            world, config, chosen, episode_seed, controller,
            controller_name=resolved.controller, record_trajectory=False, observer=recording,
        )  # fmt: skip
        from mailsim.grade.plan import replay
        from mailsim.sweep.grid import json_value

        command = replay(
            resolved, map=str(map), targets=chosen, seed=episode_seed, noise=noise,
            settings=[(s.key, json_value(s.value)) for s in own], start=start, max_time=max_time,
        )  # fmt: skip
        return Run(result, command, self, recording)

    def grade(self, *targets: str, rubric: str | Path | None = None, episodes: int | None = None) -> Grade:
        """Grade ``targets`` (default: the seed controller) by ``rubric`` (default: mailsim's default rubric), in this
        process; ``--mailsim-episodes`` and ``--mailsim-seed`` apply."""
        from mailsim.grade import grade

        count = episodes if episodes is not None else self._option("mailsim_episodes")
        result = grade(
            targets or ("seed",), rubric=rubric, episodes=count, seed=self._option("mailsim_seed"), workers=1,
            isolated=False,
        )  # fmt: skip
        return Grade(result, self)


class Run:
    """A finished episode and its assertions; :attr:`result` is the :class:`~mailsim.episode.EpisodeResult`."""

    def __init__(self, result: EpisodeResult, replay: str, owner: Mailsim, recording: Recording | None = None) -> None:
        self.result, self.replay, self._owner, self._recording = result, replay, owner, recording

    def _fail(self, expected: str, got: str) -> None:
        recorded = self._owner._record(f"seed{self.result.seed}", self.result.to_json())
        kept = f"\n  result: {recorded}" if recorded is not None else ""
        if recorded is not None and self._recording is not None:
            from mailsim.record import write_record

            bag = recorded.with_suffix(".mcap")
            write_record(self._recording, bag)
            kept += f"\n  recording: {bag.with_suffix('')}/"
        pytest.fail(f"mailsim: expected {expected}; {got}\n  replay: {self.replay}{kept}", pytrace=False)

    def _why(self) -> str:
        from mailsim.grade.verdict import reason
        from mailsim.sweep.worker import episode_row

        row = episode_row(self.result, 0, 0, self.result.seed or 0)
        return f"seed {self.result.seed} {reason(row)}"

    def assert_delivered(self) -> Run:
        """Every target delivered at its office."""
        if not self.result.success:
            self._fail(f"every target delivered ({' '.join(map(str, self.result.targets))})", self._why())
        return self

    def assert_finished_within(self, seconds: float) -> Run:
        """Delivered, and finished within ``seconds`` of simulated time."""
        self.assert_delivered()
        finish = self.result.finish_time_s
        if finish is None or finish > seconds:
            self._fail(f"finished within {seconds:g} s", f"seed {self.result.seed} finished at {finish or 0:.1f} s")
        return self

    def assert_belief(self, at_least: float) -> Run:
        """Every delivery made with a belief of at least ``at_least`` in the office delivered at (a controller that
        reports its belief: a ROS node's is not seen)."""
        low = [d for d in self.result.deliveries if d.confidence is None or d.confidence < at_least]
        if low:
            shown = ", ".join(
                f"office {d.target} at {'no belief' if d.confidence is None else f'p = {d.confidence:.3f}'}"
                for d in low
            )
            self._fail(f"every delivery believed with p >= {at_least:g}", f"seed {self.result.seed}: {shown}")
        return self


class Grade:
    """A finished grade; :attr:`result` is the :class:`~mailsim.grade.GradeResult`."""

    def __init__(self, result: GradeResult, owner: Mailsim) -> None:
        self.result, self._owner = result, owner

    def assert_passes(self) -> Grade:
        """Every criterion of every test passes; a failure lists the failed ones as ``mailsim grade`` does."""
        if self.result.passed:
            return self
        from mailsim.grade.report import terminal_lines, to_json

        recorded = self._owner._record("grade", to_json(self.result))
        lines = [line for line in terminal_lines(self.result) if "pass  " not in line]
        kept = f"\n  report: {recorded}" if recorded is not None else ""
        pytest.fail("mailsim grade failed:\n" + "\n".join(lines) + kept, pytrace=False)
