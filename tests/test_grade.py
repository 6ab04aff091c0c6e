"""``mailsim grade`` end to end: its reports (JUnit against its schema, Gradescope's keys, Markdown, JSON, CSV),
the same verdict for 1 and 2 workers and under load, crashing and hanging nodes graded as failures, many
submissions at once and resumed, targets resolved or refused, and nothing of a grader's secret handed to a node."""

from __future__ import annotations

import csv
import io
import json
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import xmlschema
from support import ROOT

EXAMPLES = ROOT / "examples"
SCHEMA = Path(__file__).parent / "data" / "junit-10.xsd"

RUBRIC = """\
seed: 3
tests:
  - name: one office
    map: galbraith
    targets: [7]
    episodes: 4
    start: between
    weight: 2
    criteria:
      success: 0.75
      wrong_deliveries: 0
      median_time: 1
  - name: against bang-bang
    map: galbraith
    targets: [7]
    episodes: 3
    start: between
    criteria:
      beats: {{baseline: {bang}, by: time}}
"""
"""The seed controller passes three criteria, fails median_time (1 s) and, with 3 pairs, cannot show it beats
bang-bang (p = 1/8 at best)."""


def mailsim(
    *args: str | Path, cwd: Path | None = None, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """``mailsim ARGS`` as a command, as CI runs it."""
    return subprocess.run(
        [sys.executable, "-m", "mailsim", *map(str, args)],
        capture_output=True, text=True, cwd=cwd, timeout=600, check=False,
    )  # fmt: skip


@pytest.fixture
def rubric(tmp_path: Path) -> Path:
    path = tmp_path / "rubric.yaml"
    path.write_text(RUBRIC.format(bang=EXAMPLES / "bang_bang.py:make"), encoding="utf-8")
    return path


def reports(folder: Path) -> dict[str, str]:
    """Every report in ``folder``: not the episodes' table, whose wall_time_s column is the machine's."""
    return {p.name: p.read_text(encoding="utf-8") for p in sorted(folder.iterdir()) if "episodes" not in p.name}


def test_every_report_of_one_grade(rubric: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    summary = out / "summary.md"
    summary.write_text("earlier step\n")  # $GITHUB_STEP_SUMMARY is appended to
    result = mailsim(
        "grade", "seed", "--rubric", rubric, "--junit", out / "report.xml", "--summary", summary,
        "--gradescope", out / "results.json", "--out", out / "grades.csv", "--workers", "2", "-q", "--json",
    )  # fmt: skip
    assert result.returncode == 1, result.stderr  # median_time and beats fail
    doc = json.loads(result.stdout)
    (target,) = doc["targets"]
    assert (target["target"], target["score"], target["max_score"]) == ("seed", pytest.approx(4 / 3), 3.0)
    one, bang = target["tests"]
    assert [c["passed"] for c in one["criteria"]] == [True, True, False]
    assert one["criteria"][0]["figures"]["successes"] == 4
    failures = one["criteria"][2]["failures"]
    assert len(failures) == 4  # every episode takes longer than 1 s
    for failure in failures:
        assert failure["replay"].startswith("mailsim run --map galbraith --deliver 7 ")
        assert failure["replay"].endswith(f"--seed {failure['seed']} --record seed{failure['seed']}.mcap")
    # a replay is the episode again, to the simulated second, and records it
    command = shlex.split(failures[0]["replay"])
    replayed = mailsim(*command[1:], "--json", "-q", cwd=tmp_path)
    assert replayed.returncode == 0, replayed.stderr
    assert f"finished at {json.loads(replayed.stdout)['finish_time_s']:.1f} s" == failures[0]["reason"]
    assert (tmp_path / f"seed{failures[0]['seed']}" / "metadata.yaml").is_file()
    assert bang["criteria"][0]["passed"] is False
    assert bang["criteria"][0]["figures"]["pairs"] == 3
    assert doc["seed"] == 3

    # JUnit: valid against the schema CI services read; one testsuite per test, one testcase per criterion
    xml = (out / "report.xml").read_text()
    schema = xmlschema.XMLSchema(SCHEMA)
    schema.validate(xml)
    parsed = schema.to_dict(xml)
    suites = parsed["testsuite"]
    assert [s["@name"] for s in suites] == ["one office", "against bang-bang"]
    assert [len(s["testcase"]) for s in suites] == [3, 1]
    assert (parsed["@tests"], parsed["@failures"]) == ("4", "2")
    median = suites[0]["testcase"][2]
    assert median["@name"] == "median time to finish <= 1 s"
    text = median["failure"][0]["$"]
    assert text.splitlines()[0].startswith("median time to finish ")
    assert failures[0]["replay"] in text
    assert f"seed {failures[0]['seed']}" in text

    # Gradescope: the keys of its autograder results, one test per criterion, scores adding up
    gs = json.loads((out / "results.json").read_text())
    assert set(gs) >= {"score", "tests", "output", "visibility"}
    assert gs["score"] == pytest.approx(4 / 3, abs=1e-6)
    for test in gs["tests"]:
        assert set(test) >= {"name", "score", "max_score", "output", "visibility", "status"}
        assert test["visibility"] in ("visible", "hidden", "after_due_date", "after_published")
        assert test["status"] == ("passed" if test["score"] == test["max_score"] else "failed")
    assert sum(t["max_score"] for t in gs["tests"]) == pytest.approx(3.0)
    assert sum(t["score"] for t in gs["tests"]) == pytest.approx(gs["score"])

    # the step summary: appended, a Markdown table with a row per criterion
    md = summary.read_text()
    assert md.startswith("earlier step\n### mailsim grade: `seed` failed, 1.333/3\n")
    assert "| test | criterion | result | figures |" in md
    assert md.count("| one office |") == 3
    assert "❌ fail" in md

    # the grades: one row per target, each criterion, the failures' reasons
    (row,) = list(csv.DictReader(io.StringIO((out / "grades.csv").read_text())))
    assert row["target"] == "seed"
    assert row["one office: success rate >= 75%"] == "pass"
    assert row["one office: median time to finish <= 1 s"] == "fail"
    assert "finished at" in row["failures"]
    assert (out / "grades.episodes.csv").is_file()  # the episodes' table, kept for --resume


def test_the_same_report_with_one_or_two_workers_and_on_a_loaded_machine(rubric: Path, tmp_path: Path) -> None:
    """A ROS 2 node beside the seed controller: the report, every byte of it, does not move with the workers or
    the machine's load (simulated time only; the wall guard is far from a node that waits for its messages)."""
    node = EXAMPLES / "ros2" / "final_project.py"
    runs = {}
    burners: list[subprocess.Popen[bytes]] = []
    for name, workers, load in (("alone", "1", 0), ("loaded", "2", 3)):
        out = tmp_path / name
        out.mkdir()
        burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(load)]
        try:
            result = mailsim(
                "grade", "seed", node, "--rubric", rubric, "--episodes", "2", "--workers", workers,
                "--junit", out / "report.xml", "--out", out / "grades.csv", "--summary", out / "summary.md",
                "--json", "-q",
            )  # fmt: skip
        finally:
            for burner in burners:
                burner.kill()
                burner.wait()
        assert result.returncode == 1, result.stderr
        doc = json.loads(result.stdout)
        assert doc.pop("table") == str(out / "grades.episodes.csv")  # where each run was told to keep it
        (out / "grade.json").write_text(json.dumps(doc))
        runs[name] = reports(out)
    assert runs["alone"] == runs["loaded"]
    assert "final_project.py" in runs["alone"]["grades.csv"]


CRASH = """\
import rclpy
from rclpy.node import Node
from std_msgs.msg import String


class Crash(Node):
    def __init__(self):
        super().__init__("crash")
        self.create_subscription(String, "line_idx", self.seen, 10)

    def seen(self, msg):
        return 1 / 0


def main():
    rclpy.init()
    rclpy.spin(Crash())


if __name__ == "__main__":
    main()
"""

HANG = """\
import rospy
from std_msgs.msg import String


def seen(msg):
    while True:
        pass


if __name__ == "__main__":
    rospy.init_node("hang")
    rospy.Subscriber("line_idx", String, seen)
    rospy.spin()
"""

QUICK = """\
seed: 5
tests:
  - name: quick
    map: galbraith
    targets: [7]
    episodes: {episodes}
    start: between
    settings: {{ros: {{wall_guard: 1}}}}
    criteria:
      success: 0.5
"""


def submission(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True)
    (folder / name).write_text(text, encoding="utf-8")
    return folder


def test_many_submissions_one_crashing_and_one_hanging_graded_and_resumed(tmp_path: Path) -> None:
    subs = tmp_path / "submissions"
    submission(subs / "crash", "node.py", CRASH)
    submission(subs / "hang", "node.py", HANG)
    good = subs / "good"
    good.mkdir()
    shutil.copy(EXAMPLES / "ros" / "node_2022.py", good / "node.py")
    submission(subs / "python", "mine.py", "from mailsim import SeedController\n\n\nclass Mine(SeedController):\n"
               "    def act(self, reading, t):\n        return super().act(reading, t)\n")  # fmt: skip
    rubric = tmp_path / "r.yaml"
    rubric.write_text(QUICK.format(episodes=2))
    grades = tmp_path / "grades.csv"
    folders = sorted(str(p) + "/" for p in subs.iterdir())
    result = mailsim("grade", *folders, "--rubric", rubric, "--out", grades, "--workers", "2", "-q")
    assert result.returncode == 1, result.stderr
    rows = {Path(r["target"]).name: r for r in csv.DictReader(io.StringIO(grades.read_text()))}
    assert set(rows) == {"crash", "hang", "good", "python"}
    assert (rows["good"]["score"], rows["python"]["score"]) == ("1", "1")
    assert rows["crash"]["score"] == rows["hang"]["score"] == "0"
    assert "crashed at node.py:12: ZeroDivisionError: division by zero" in rows["crash"]["failures"]
    assert "hung: stopped node hang: it ran 1 s (ros.wall_guard) without waiting" in rows["hang"]["failures"]
    assert "hung" in result.stdout
    assert "crashed" in result.stdout

    # interrupted half-way: --resume runs only the missing episodes and grades as before
    table = tmp_path / "grades.episodes.csv"
    lines = table.read_text().splitlines(keepends=True)
    table.write_text("".join(lines[: 1 + (len(lines) - 1) // 2]))
    before = grades.read_text()
    again = mailsim(
        "grade", *folders, "--rubric", rubric, "--out", grades, "--workers", "2", "-q", "--resume", "--json"
    )
    assert again.returncode == 1, again.stderr
    doc = json.loads(again.stdout)
    assert (doc["resumed"], doc["ran"]) == (4, 4)
    assert grades.read_text() == before

    # a changed rubric is not mixed into that table
    rubric.write_text(QUICK.format(episodes=3).replace("0.5", "0.6"))
    refused = mailsim("grade", *folders, "--rubric", rubric, "--out", grades, "--resume", "-q")
    assert refused.returncode == 2
    assert "was started by a different sweep" in refused.stderr


def test_targets_are_resolved_by_the_documented_rule_and_ambiguity_refused(tmp_path: Path) -> None:
    from mailsim.grade.targets import resolve_target

    launch = resolve_target(str(EXAMPLES / "ros2"))  # a folder whose one launch file starts its package
    assert launch.controller.endswith("mail_delivery/launch/delivery.launch.py")
    assert resolve_target(str(EXAMPLES / "ros2" / "mail_delivery") + ":driver").controller.startswith("ros:")
    assert resolve_target("seed").controller == "seed"
    pair = resolve_target(f"ros:{EXAMPLES}/ros/pair_driver.py,{EXAMPLES}/ros/pair_localizer.py")
    assert pair.ros is not None
    assert [Path(f).name for f in pair.ros[0]] == ["pair_driver.py", "pair_localizer.py"]
    assert resolve_target(str(EXAMPLES / "bang_bang.py") + ":make").controller.endswith("bang_bang.py:make")

    two = tmp_path / "two"
    two.mkdir()
    for name in ("a.py", "b.py"):
        shutil.copy(EXAMPLES / "ros" / "node_2020.py", two / name)
    result = mailsim("grade", two, "--episodes", "1", cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr == (
        f"mailsim: error: {two}: a submission folder with 2 ROS node files (two/a.py, two/b.py); name the one "
        "to grade instead of the folder, e.g. mailsim grade two/a.py (or run node files together: ros:A.py,B.py)\n"
    )
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "nothing to grade in this folder" in mailsim("grade", empty).stderr
    assert mailsim("grade", tmp_path / "missing.py").returncode == 2
    both = mailsim("grade", "seed", EXAMPLES / "bang_bang.py:make", "--gradescope", tmp_path / "r.json")
    assert both.returncode == 2
    assert "grades one submission" in both.stderr


SPY = """\
import json
import os
import sys

import rospy


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read().decode("utf-8", "replace")
    except OSError as exc:
        return "<%s>" % exc


parent = os.getppid()
seen = {
    "argv": sys.argv,
    "environ": dict(os.environ),
    "cwd": os.getcwd(),
    "listing": sorted(os.listdir(".")),
    "parent_cmdline": read("/proc/%d/cmdline" % parent),
    "parent_environ": read("/proc/%d/environ" % parent),
    "parent_cwd_listing": sorted(os.listdir("/proc/%d/cwd" % parent)),
}
with open("seen.jsonl", "a") as f:
    f.write(json.dumps(seen) + "\\n")

if __name__ == "__main__":
    rospy.init_node("spy")
    rospy.spin()
"""


def test_a_node_finds_no_secret_in_its_or_its_parent_s_command_line_environment_or_folder(tmp_path: Path) -> None:
    grader = tmp_path / "grader"
    grader.mkdir()
    secret = "8675309123"
    seeds = grader / "secret-seeds.txt"
    seeds.write_text(f"{secret}\n")
    rubric = grader / "hidden-rubric.yaml"
    rubric.write_text(QUICK.format(episodes=1).replace("targets: [7]", "targets: [7]\n    max_time: 5"))
    team = submission(tmp_path / "team", "spy.py", SPY)
    result = mailsim("grade", team, "--rubric", rubric, "--seed-file", seeds, "--workers", "1", "--json", "-q",
                     cwd=grader)  # fmt: skip
    assert result.returncode == 1, result.stderr
    assert json.loads(result.stdout)["seed"] is None  # the root seed is named by no output
    assert secret not in result.stdout + result.stderr
    (seen,) = [json.loads(line) for line in (team / "seen.jsonl").read_text().splitlines()]
    assert seen["cwd"] == str(team)  # its own folder, not the grader's
    assert "secret-seeds.txt" not in seen["listing"]
    text = json.dumps(seen)
    for leak in (secret, "secret-seeds", "hidden-rubric", str(grader)):
        assert leak not in text, leak
    assert "multiprocessing" in seen["parent_cmdline"]  # its parent is a worker process, not the grade command


MINE = """\
from helper import STOP

from mailsim import SeedController
from mailsim.messages import Action


class Mine(SeedController):
    def act(self, reading, t):
        return Action(0.0, 0.0) if STOP else super().act(reading, t)
"""


def test_one_submission_s_files_do_not_change_another_s_results(tmp_path: Path) -> None:
    """Two submissions' controllers import a module of the same name from their own folders, in one worker."""
    for name, stop in (("a", False), ("b", True)):
        submission(tmp_path / name, "mine.py", MINE)
        (tmp_path / name / "helper.py").write_text(f"STOP = {stop}\n")
    rubric = tmp_path / "r.yaml"
    rubric.write_text(QUICK.format(episodes=1).replace("targets: [7]", "targets: [7]\n    max_time: 400"))
    result = mailsim("grade", tmp_path / "a", tmp_path / "b", "--rubric", rubric, "--workers", "1", "--json", "-q")
    assert result.returncode == 1, result.stderr
    scores = {Path(t["target"]).name: t["score"] for t in json.loads(result.stdout)["targets"]}
    assert scores == {"a": 1.0, "b": 0.0}
    again = mailsim("grade", tmp_path / "b", tmp_path / "a", "--rubric", rubric, "--workers", "1", "--json", "-q")
    assert {Path(t["target"]).name: t["score"] for t in json.loads(again.stdout)["targets"]} == scores


def test_a_worker_that_dies_is_the_grader_s_crash_exit_3(tmp_path: Path) -> None:
    """A Python controller runs inside the worker: one that ends its process ends the grade, with exit 3."""
    submission(tmp_path / "gone", "gone.py", "import os\n\n\nclass Gone:\n    def reset(self, ctx):\n        pass\n\n"
               "    def act(self, reading, t):\n        os._exit(1)\n")  # fmt: skip
    rubric = tmp_path / "r.yaml"
    rubric.write_text(QUICK.format(episodes=1))
    result = mailsim("grade", tmp_path / "gone", "--rubric", rubric, "--workers", "1", "-q")
    assert result.returncode == 3
    assert result.stderr.startswith("mailsim: error: a worker process died while running episodes (cell 0, episode 0)")


def test_the_dask_backend_grades_as_the_local_one(rubric: Path, tmp_path: Path) -> None:
    docs = []
    for backend in ("local", "dask"):
        result = mailsim("grade", "seed", "--rubric", rubric, "--episodes", "2", "--backend", backend, "--workers", "2",
                         "--json", "-q")  # fmt: skip
        assert result.returncode == 1, result.stderr
        docs.append(json.loads(result.stdout))
    assert docs[0] == docs[1]
