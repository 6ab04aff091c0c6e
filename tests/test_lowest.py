"""The lower bounds pyproject.toml declares hold: mailsim installed in a fresh virtual environment with every
dependency, and every extra's packages, at the lowest version allowed (tests/requirements/lowest.txt) passes
the core of this suite there: the golden episodes, the command line, the episode and its parts, the map
cache, the pictures and replays, the sweep's tables and plot, a Dask cluster, the Gymnasium environments,
the ROS nodes (rospy and rclpy, with the robot's packages and the message definitions), the recordings (their
packed messages against rosbags' own serialisers too) and the examples.

    python -m pytest -n0 tests/test_lowest.py

The tests run against the installed package: the copy of the tree they run from has no mailsim/ folder.
Another package's DeprecationWarning does not fail them there, as it does in this suite: an old release
calling what a newer one of its own dependencies deprecated (Typer 0.16 and Click 8.5, Matplotlib 3.8 and
pyparsing 3.3) says nothing of mailsim. mailsim's own deprecation warnings, and every other warning, still do.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest
from packaging.utils import canonicalize_name
from support import copy_tree, pins

pytestmark = pytest.mark.install

CORE = (
    "tests/test_golden.py",
    "tests/test_cli.py",
    "tests/test_completion.py",
    "tests/test_config.py",
    "tests/test_episode.py",
    "tests/test_localize.py",
    "tests/test_camera.py",
    "tests/test_robot.py",
    "tests/test_mapspec.py",
    "tests/test_raster.py",
    "tests/test_bundled.py",
    "tests/test_cache.py",
    "tests/test_planners.py",
    "tests/test_registry.py",
    "tests/test_controller_contract.py",
    "tests/test_render.py",
    "tests/test_sweep_parts.py",
    "tests/test_sweep.py::test_dask_local_cluster_gives_the_same_table",
    "tests/test_gym.py",
    "tests/test_ros.py",
    "tests/test_ros_rospy.py::test_the_ros_extra_has_the_course_robot_s_packages",
    "tests/test_ros_messages.py",
    "tests/test_rclpy.py",
    "tests/test_record.py",
    "tests/test_record_wire.py",
    "tests/test_examples.py",
    "tests/test_grade.py::test_every_report_of_one_grade",
)
"""what runs against the lowest versions: every module that touches a dependency, without the slow sweeps
and acceptance runs, which exercise nothing of a dependency that these do not"""

WARNINGS = "\n".join(
    ["error", "ignore::DeprecationWarning:(?!mailsim)", "ignore::PendingDeprecationWarning:(?!mailsim)"]
)
"""the suite's filterwarnings, but for other packages' deprecations (see the module's docstring)"""

VERSIONS = "import importlib.metadata as m, json; print(json.dumps({d.name: d.version for d in m.distributions()}))"


def _run(*args: str | Path, cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_the_core_of_the_suite_passes_with_the_lowest_declared_versions(tmp_path: Path) -> None:
    source = copy_tree(tmp_path / "source")
    env = tmp_path / "venv"
    venv.create(env, with_pip=False)  # this pip installs into it: no second pip to bootstrap
    python = env / ("Scripts" if sys.platform == "win32" else "bin") / "python"
    lowest = source / "tests" / "requirements" / "lowest.txt"
    done = _run(
        sys.executable, "-m", "pip", "--python", python, "install", "-q", "-c", lowest, f"{source}[test]", cwd=tmp_path
    )
    assert done.returncode == 0, done.stderr
    shutil.rmtree(source / "mailsim")  # the tests can import the installed package only

    found = {
        canonicalize_name(name): version
        for name, version in json.loads(_run(python, "-c", VERSIONS, cwd=tmp_path).stdout).items()
    }
    wanted = pins("lowest.txt")
    assert {name: found.get(name) for name in wanted} == {name: str(version) for name, version in wanted.items()}

    ran = _run(
        python, "-m", "pytest", "-n0", "-p", "no:cacheprovider", "-o", f"filterwarnings={WARNINGS}", *CORE, cwd=source
    )
    assert ran.returncode == 0, ran.stdout[-6000:] + ran.stderr[-2000:]
    last = ran.stdout.strip().splitlines()[-1]
    assert re.fullmatch(r"=+ \d+ passed in .+ =+", last), last  # none skipped: every extra was there
