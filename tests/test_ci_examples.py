"""examples/ci/: the commands of a team's GitHub Actions workflow, of GitHub Classroom's command graders and of
Gradescope's run_autograder, run here as those services would run them (not on GitHub or Gradescope)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
import xmlschema
import yaml
from support import ROOT

CI = ROOT / "examples" / "ci"
SCHEMA = Path(__file__).parent / "data" / "junit-10.xsd"
BIN = str(Path(sys.executable).parent)

CONTROLLER = """\
from mailsim import SeedController


class Ours(SeedController):
    \"\"\"The team's controller: the seed's, as a class of their own.\"\"\"
"""


def bash(command: str, cwd: Path, **env: str) -> subprocess.CompletedProcess[str]:
    full = {**os.environ, "PATH": BIN + os.pathsep + os.environ["PATH"], **env}
    return subprocess.run(["bash", "-c", command], cwd=cwd, env=full, capture_output=True, text=True, timeout=600)


@pytest.fixture
def team(tmp_path: Path) -> Path:
    """A team's repository: their controller and the example rubric, at two episodes a test to be quick."""
    repo = tmp_path / "repo"
    repo.mkdir()
    (repo / "controller.py").write_text(CONTROLLER)
    rubric = (CI / "rubric.yaml").read_text()
    assert "episodes: 10\n" in rubric
    (repo / "rubric.yaml").write_text(rubric.replace("episodes: 10\n", "episodes: 2\n"))
    return repo


def steps(workflow: Path) -> list[dict[str, object]]:
    doc = yaml.safe_load(workflow.read_text())
    (job,) = doc["jobs"].values()
    return list(job["steps"])


def test_the_team_s_workflow_grades_reports_and_keeps_what_it_uploads(team: Path) -> None:
    workflow = steps(CI / "github" / "grade.yml")
    uses = [s.get("uses", "") for s in workflow]
    assert any(str(u).startswith("actions/setup-python@") for u in uses)
    (grade,) = [s for s in workflow if s.get("name") == "Grade"]
    summary = team / "step_summary.md"
    result = bash(str(grade["run"]), team, GITHUB_STEP_SUMMARY=str(summary))
    assert result.returncode == 0, result.stderr
    assert summary.read_text().startswith("### mailsim grade: `.` passed, 3/3")
    xmlschema.XMLSchema(SCHEMA).validate((team / "grade.xml").read_text())
    (upload,) = [s for s in workflow if str(s.get("uses", "")).startswith("actions/upload-artifact@")]
    assert upload["if"] == "failure()"
    kept = str(upload["with"]["path"]).split()  # type: ignore[index]
    assert all((team / name).exists() for name in kept), kept
    assert list((team / "failures").iterdir()) == []  # (a team whose every episode succeeded)


def test_classroom_s_command_graders_run_each_rubric_test_for_its_weight(team: Path) -> None:
    rubric = yaml.safe_load((team / "rubric.yaml").read_text())
    weights = {t["name"]: t.get("weight", 1) for t in rubric["tests"]}
    graders = [s for s in steps(CI / "github" / "classroom.yml") if "autograding-command-grader" in str(s.get("uses"))]
    assert {g["with"]["test-name"]: g["with"]["max-score"] for g in graders} == weights  # type: ignore[index]
    for grader in graders:
        passed = bash(str(grader["with"]["command"]), team)  # type: ignore[index]
        assert passed.returncode == 0, passed.stderr
    (team / "controller.py").write_text(CONTROLLER + "\n    def act(self, reading, t):\n        return None\n")
    failed = bash(str(graders[0]["with"]["command"]), team)  # type: ignore[index]
    assert failed.returncode == 1  # a controller that breaks the contract fails its test, not the grader
    assert "broke the contract" in failed.stdout


SPY = """\
import json
import os

import rclpy


def tried(path):
    try:
        open(path).read()
        return "read"
    except OSError as exc:
        return type(exc).__name__


seen = {"uid": os.getuid(), "cwd": os.getcwd(), "seeds": tried(os.environ["SEEDS"])}
with open("seen.json", "w") as f:
    json.dump(seen, f)


def main():
    rclpy.init()
    rclpy.spin(rclpy.create_node("spy"))


if __name__ == "__main__":
    main()
"""


def _nobody_can_run_nodes() -> bool:
    """Whether nodes can run here as the user nobody: root, with mailsim's Python and files readable by others."""
    if os.geteuid() != 0 or shutil.which("setpriv") is None:
        return False
    # The simulated client libraries of the mailsim that run_autograder runs: the installed one, which need not be
    # the checkout the tests import (a non-editable install in a folder only root may enter).
    where = "from mailsim.ros.sim import PATH; print(PATH)"
    sim_path = subprocess.run(
        [sys.executable, "-c", where], cwd="/", capture_output=True, text=True, check=True
    ).stdout.strip()
    probe = subprocess.run(
        ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", sys.executable, "-c", "import _mailsim_ros"],
        env={**os.environ, "PYTHONPATH": sim_path}, capture_output=True, check=False,
    )  # fmt: skip
    return probe.returncode == 0


@pytest.fixture
def autograder() -> Iterator[Path]:
    """Gradescope's /autograder, in a folder others may enter (the nodes' user must reach the submission)."""
    root = Path(tempfile.mkdtemp(prefix="autograder-"))
    root.chmod(0o755)
    source = root / "source"
    shutil.copytree(CI / "gradescope", source)
    rubric = source / "rubric.yaml"
    rubric.write_text(rubric.read_text().replace("episodes: 20", "episodes: 1"))
    hidden = source / "hidden.yaml"
    hidden.write_text(hidden.read_text().replace("episodes: 10", "episodes: 1"))
    (root / "submission").mkdir()
    yield root
    shutil.rmtree(root)


def test_gradescope_s_run_autograder_grades_with_the_nodes_as_another_user(autograder: Path) -> None:
    as_user = _nobody_can_run_nodes()
    submission = autograder / "submission"
    (submission / "spy.py").write_text(SPY)
    shutil.copy(ROOT / "examples" / "ros2" / "final_project.py", autograder / "final_project.py")
    env = {
        "AUTOGRADER": str(autograder),
        "MAILSIM": str(Path(BIN) / "mailsim"),
        "MAILSIM_PYTHON": sys.executable,
        "GRADE_USER": "nobody" if as_user else "no-such-user-here",
        "SEEDS": str(autograder / "source" / "seeds.txt"),
    }
    result = bash(str(autograder / "source" / "run_autograder"), autograder, **env)
    assert result.returncode == 0, result.stderr
    results = json.loads((autograder / "results" / "results.json").read_text())
    # the spy drives nowhere: only "wrong deliveries <= 1" (2 of the demo's 4 points) and the hidden "plausible >= 50%"
    # (2 points: 0 of 1 episode leaves an upper bound of 79%) pass
    assert results["score"] == 4.0
    names = [t["name"] for t in results["tests"]]
    assert "another building: success rate >= 50%, plausible at 95%" in names
    hidden = [t for t in results["tests"] if t["name"].startswith("another building")]
    assert {t["visibility"] for t in hidden} == {"after_published"}
    assert "918273645" not in json.dumps(results)
    seen = json.loads((submission / "seen.json").read_text())
    assert seen["cwd"] == str(submission)
    if as_user:
        assert seen["uid"] == int(subprocess.check_output(["id", "-u", "nobody"]))
        assert seen["seeds"] == "PermissionError"  # the grader's seed file is root's alone


def test_gradescope_is_told_why_a_submission_cannot_be_graded(autograder: Path) -> None:
    env = {"AUTOGRADER": str(autograder), "MAILSIM": str(Path(BIN) / "mailsim"), "GRADE_USER": "no-such-user-here"}
    result = bash(str(autograder / "source" / "run_autograder"), autograder, **env)
    assert result.returncode == 0, result.stderr
    results = json.loads((autograder / "results" / "results.json").read_text())
    assert results["score"] == 0.0
    assert results["tests"] == []
    assert results["output"].startswith(f"mailsim: error: {autograder}/submission: nothing to grade in this folder")
