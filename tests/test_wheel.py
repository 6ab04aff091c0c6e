"""The installed package, as a new user gets it: the wheel built from this tree, in a fresh virtual
environment, run from another directory, with the bundled maps and the py.typed marker."""

from __future__ import annotations

import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest
from support import ROOT, copy_tree

# One worker builds the wheel once for the whole module.
pytestmark = [pytest.mark.install, pytest.mark.xdist_group("wheel")]


def _run(*args: str | Path, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The ``bin`` folder of a fresh venv with the wheel of this tree installed (and its dependencies)."""
    tmp = tmp_path_factory.mktemp("wheel")
    source = copy_tree(tmp / "source")
    built = _run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", tmp / "dist", source, cwd=tmp)
    assert built.returncode == 0, built.stderr
    (wheel,) = (tmp / "dist").glob("mailsim-*.whl")
    env = tmp / "venv"
    venv.create(env, with_pip=False)  # this pip installs into it: no second pip to bootstrap
    python = env / ("Scripts" if sys.platform == "win32" else "bin") / "python"
    # At the tested versions, as the README's test command installs: a new release is .ci/newest's to find.
    tested = ROOT / "tests" / "requirements" / "tested.txt"
    done = _run(sys.executable, "-m", "pip", "--python", python, "install", "-q", "-c", tested, wheel, cwd=tmp)
    assert done.returncode == 0, done.stderr
    return python.parent


def test_the_wheel_runs_the_demo_from_another_directory_by_map_name(installed: Path, tmp_path: Path) -> None:
    for ref in ("galbraith.yaml", "galbraith"):
        done = _run(
            installed / "mailsim", "run", "--map", ref, "--deliver", "7", "9", "0", "--seed", "1", "-q", cwd=tmp_path
        )
        assert done.returncode == 0, done.stderr
        rows = [line.split() for line in done.stdout.splitlines()]
        assert [row[:2] for row in rows if row[-2:] == ["right", "office"]] == [["7", "7"], ["9", "9"], ["0", "0"]]
        assert done.stdout.splitlines()[-1].startswith("success: all 3 delivered at the right offices")


def test_the_wheel_ships_every_bundled_map_and_the_type_marker(installed: Path, tmp_path: Path) -> None:
    listed = _run(installed / "mailsim", "maps", "list", cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    names = [line.split()[0] for line in listed.stdout.splitlines()[1:] if line and " bundled maps" not in line]
    assert names == sorted(p.stem for p in (ROOT / "maps").glob("*.yaml"))
    where = _run(
        installed / "python",
        "-c",
        "import mailsim, mailsim.maps; print(mailsim.__file__); print(mailsim.maps.__file__)",
        cwd=tmp_path,
    )
    package = Path(where.stdout.splitlines()[0]).parent
    assert installed.parent in package.parents  # the installed copy, not this tree
    assert Path(where.stdout.splitlines()[1]).parent == package / "maps"
    assert (package / "py.typed").is_file()


def test_the_typed_api_type_checks_in_a_users_project(installed: Path, tmp_path: Path) -> None:
    # Without py.typed mypy would call mailsim untyped ("missing library stubs or py.typed marker").
    user = tmp_path / "user.py"
    user.write_text('from mailsim import World\n\nworld: int = World.load("galbraith")\n', encoding="utf-8")
    mypy = shutil.which("mypy", path=str(Path(sys.executable).parent)) or shutil.which("mypy")
    assert mypy is not None, "mypy is in the test extra"
    done = _run(mypy, "--python-executable", installed / "python", "--no-incremental", user, cwd=tmp_path)
    assert done.stdout.splitlines()[0] == (
        f"{user.name}:3: error: Incompatible types in assignment "
        '(expression has type "World", variable has type "int")  [assignment]'
    ), done.stdout


def test_the_wheel_has_every_package_of_the_tree(installed: Path, tmp_path: Path) -> None:
    where = _run(installed / "python", "-c", "import mailsim; print(mailsim.__file__)", cwd=tmp_path)
    package = Path(where.stdout.strip()).parent
    tree = {p.relative_to(ROOT / "mailsim") for p in (ROOT / "mailsim").rglob("*.py") if "__pycache__" not in p.parts}
    assert tree <= {p.relative_to(package) for p in package.rglob("*.py")}
