"""Rubrics: what a valid one reads as, the default one, and every mistake refused in one line with its file:line."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
from support import CliResult

from mailsim.grade import read_seed_file
from mailsim.grade.rubric import Beats, MedianTime, Success, WrongDeliveries, default_rubric, load_rubric
from mailsim.task import RandomTargets
from mailsim.world.bundled import bundled_maps

GOOD = """\
seed: 7
episodes: 12
tests:
  - name: demo
    map: galbraith
    targets: [7, 9, 0]
    weight: 2
    criteria:
      success: {at_least: 0.9, rule: proven}
      wrong_deliveries: 0
      median_time: 300
      beats: {baseline: seed, by: time, alpha: 0.01}
  - name: noisy
    map: lab-2022
    targets: random:2
    noise: harsh
    settings: {camera: {rgb_noise: 4}}
    start: between
    episodes: 5
    visibility: after_due_date
    criteria:
      success: 0.5
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "rubric.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def test_a_rubric_reads_as_written(tmp_path: Path) -> None:
    rubric = load_rubric(write(tmp_path, GOOD))
    assert rubric.seed == 7
    demo, noisy = rubric.tests
    assert (demo.name, demo.map, demo.targets, demo.episodes, demo.weight) == ("demo", "galbraith", (7, 9, 0), 12, 2.0)
    assert demo.criteria == (
        Success(0.9, "proven"), WrongDeliveries(0), MedianTime(300.0), Beats("seed", "time", 0.01),
    )  # fmt: skip
    assert demo.baselines == ("seed",)
    assert noisy.targets == RandomTargets(2)
    assert noisy.episodes == 5
    assert noisy.start == "between"
    assert [(s.key, s.value) for s in noisy.settings] == [("camera.rgb_noise", 4)]
    assert noisy.visibility == "after_due_date"
    assert noisy.noise == "harsh"


def test_the_default_rubric_is_the_demo_and_random_targets_on_every_bundled_map() -> None:
    rubric = default_rubric()
    assert [t.name for t in rubric.tests] == ["demo", *(f"{name} random" for name in bundled_maps())]
    demo = rubric.tests[0]
    assert (demo.map, demo.targets, demo.weight, demo.episodes) == ("galbraith", (7, 9, 0), 2.0, 20)
    assert all((t.start, t.max_time) == ("between", 600.0) for t in rubric.tests)
    assert all(t.episodes == 10 for t in rubric.tests[1:])
    assert all(t.targets == RandomTargets(3) for t in rubric.tests[1:])
    assert {t.map for t in rubric.tests[1:]} == set(bundled_maps())


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("      wrong_deliveries: 0", "      wrong_deliveris: 0"),
         "rubric.yaml:10: tests[0].criteria.wrong_deliveris: unknown key 'wrong_deliveris'. "
         "Did you mean 'wrong_deliveries'?"),
        (("rule: proven", "rule: proved"), "rubric.yaml:9: tests[0].criteria.success.rule: unknown rule 'proved'. "
         "Did you mean 'proven'?"),
        (("    targets: [7, 9, 0]", "    targets: [seven]"),
         "rubric.yaml:6: tests[0].targets: expected office ids (e.g. [7, 9, 0]) or random:K; got ['seven']"),
        (("    weight: 2", "    wieght: 2"),
         "rubric.yaml:7: tests[0].wieght: unknown key 'wieght'. Did you mean 'weight'?"),
        (("by: time", "by: speedy"), "rubric.yaml:12: tests[0].criteria.beats.by: unknown comparison 'speedy'. "
         "Expected one of: success, time."),
        (("      success: 0.5", "      success: 1.5"),
         "rubric.yaml:22: tests[1].criteria.success: expected a success rate in [0, 1], e.g. 0.9; got 1.5"),
        (("  - name: noisy", "  - name: demo"), "rubric.yaml:13: tests[1].name: test name 'demo' is also test 0's"),
        (("visibility: after_due_date", "visibility: secret"),
         "rubric.yaml:20: tests[1].visibility: unknown visibility 'secret'. Expected one of: visible, hidden, "
         "after_due_date, after_published."),
        (("episodes: 12", "episodes: 0"), "rubric.yaml:2: episodes: expected at least 1 episode; got 0"),
    ],
)  # fmt: skip
def test_a_mistake_is_one_line_naming_its_line_and_key(
    cli: object, tmp_path: Path, change: tuple[str, str], message: str
) -> None:
    text = GOOD.replace(*change)
    assert text != GOOD
    path = write(tmp_path, text)
    run = cli  # the command line, in-process
    result: CliResult = run("grade", "seed", "--rubric", path)  # type: ignore[operator]
    assert result.code == 2
    assert result.out == ""
    assert result.err == f"mailsim: error: {path.parent}/{message}\n"


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("    map: galbraith", "    map: galbrath"),
         "rubric.yaml:5: tests[0].map: galbrath: no such file, nor a bundled map of that name"),
        (("    targets: [7, 9, 0]", "    targets: [7, 19, 0]"), "rubric.yaml:6: tests[0].targets: office 19"),
        (("camera: {rgb_noise: 4}", "camera: {rgb_noize: 4}"),
         "rubric.yaml:17: tests[1].settings.camera.rgb_noize: unknown key"),
        (("baseline: seed", "baseline: nobody.py:Node"), "rubric.yaml:8: tests[0].criteria.beats: nobody.py:Node"),
    ],
)  # fmt: skip
def test_what_the_map_or_config_refuse_names_the_rubric_s_line(
    cli: object, tmp_path: Path, change: tuple[str, str], message: str
) -> None:
    path = write(tmp_path, GOOD.replace(*change))
    result: CliResult = cli("grade", "seed", "--rubric", path)  # type: ignore[operator]
    assert result.code == 2, result.err
    assert result.err.startswith(f"mailsim: error: {path.parent}/{message}")
    assert result.err.count("\n") == 1


def test_a_seed_file_holds_one_root_seed_and_a_bad_one_is_not_echoed(tmp_path: Path) -> None:
    good = tmp_path / "seeds.txt"
    good.write_text("# the course's secret\n\n  424242  # this term\n")
    assert read_seed_file(good) == 424242
    bad = tmp_path / "bad.txt"
    bad.write_text("# comment\nsecret-7\n")
    with pytest.raises(Exception, match=r"bad.txt:2: expected the root seed, a whole number >= 0$"):
        read_seed_file(bad)
