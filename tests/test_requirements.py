"""The version sets the suite runs with, kept in agreement with pyproject.toml: tests/requirements/tested.txt
(the README's test command installs with it) pins every declared package within its bounds and the tools at
the exact versions pyproject.toml names; lowest.txt is every lower bound. And .ci/newest, which runs the suite
at the newest versions, names the release that broke it."""

from __future__ import annotations

import runpy
import tomllib
from collections.abc import Callable

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version
from support import REQUIREMENTS, ROOT, pins

TOOLS = ("ruff", "mypy", "types-pyyaml")
"""the linter, the type checker and the stubs it reads: exact versions, moved on purpose"""


def declared() -> list[Requirement]:
    """Every requirement pyproject.toml declares: the dependencies and each extra's (not mailsim's own extras)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    texts = [*project["dependencies"], *(r for extra in project["optional-dependencies"].values() for r in extra)]
    return [r for r in map(Requirement, texts) if canonicalize_name(r.name) != "mailsim"]


def test_the_tested_set_pins_every_declared_package_within_its_bounds() -> None:
    tested = pins("tested.txt")
    for requirement in declared():
        name = canonicalize_name(requirement.name)
        assert name in tested, f"tested.txt has no {name}"
        assert requirement.specifier.contains(tested[name], prereleases=True), (str(requirement), tested[name])


def test_the_tools_are_pinned_exactly_at_their_tested_versions() -> None:
    tested = pins("tested.txt")
    exact = {
        canonicalize_name(r.name): Version(next(iter(r.specifier)).version)
        for r in declared()
        if [s.operator for s in r.specifier] == ["=="]
    }
    assert set(TOOLS) <= set(exact)
    assert {name: tested[name] for name in exact} == exact


def test_every_declared_package_has_a_lower_bound_or_an_exact_version() -> None:
    for requirement in declared():
        operators = {s.operator for s in requirement.specifier}
        assert ">=" in operators or operators == {"=="}, str(requirement)


def test_the_lowest_set_is_every_declared_lower_bound() -> None:
    bounds = {
        canonicalize_name(r.name): max(Version(s.version) for s in r.specifier if s.operator == ">=")
        for r in declared()
        if any(s.operator == ">=" for s in r.specifier)
    }
    assert pins("lowest.txt") == bounds


def test_the_newest_check_names_the_release_that_broke_the_suite() -> None:
    script = runpy.run_path(str(ROOT / ".ci" / "newest"))
    newest = {"numpy": "2.5.0", "rich": "15.1.0", "ruff": "0.18.0", "new": "1.0"}
    moved = script["changes"]({"numpy": "2.4.6", "rich": "15.0.0", "ruff": "0.17.8", "gone": "1.0"}, newest)
    assert moved == [
        ("gone", "1.0", ""),
        ("new", "", "1.0"),
        ("numpy", "2.4.6", "2.5.0"),
        ("rich", "15.0.0", "15.1.0"),
        ("ruff", "0.17.8", "0.18.0"),
    ]
    installed = dict(newest)

    def blame(passes: Callable[[], bool]) -> tuple[str, list[str]]:
        found = script["blame"](moved, installed.update, passes)
        assert installed == newest  # left as it found them
        return found

    assert blame(lambda: installed["ruff"] == "0.17.8") == ("one", ["ruff"])
    assert blame(lambda: installed["ruff"] == "0.17.8" and installed["numpy"] == "2.4.6") == (
        "forward",
        ["numpy", "ruff"],
    )
    assert blame(lambda: installed["ruff"] == "0.17.8" or installed["numpy"] == "2.4.6") == ("one", ["numpy", "ruff"])
    at_newest = ("numpy", "rich", "ruff")
    assert blame(lambda: sum(installed[n] == newest[n] for n in at_newest) < 2) == ("together", ["rich", "ruff"])
    assert blame(lambda: False) == ("not a release", [])


def test_the_newest_check_upgrades_the_tools_pyproject_pins_and_reads_pip_s_freeze() -> None:
    script = runpy.run_path(str(ROOT / ".ci" / "newest"))
    assert script["exact_pins"]((ROOT / "pyproject.toml").read_text(encoding="utf-8")) == sorted(TOOLS)
    frozen = "Jinja2==3.1.6\nmailsim @ file:///home/me/mailsim\ntypes-PyYAML==6.0.12.20261217\n"
    assert script["read_pins"](frozen) == {"jinja2": "3.1.6", "types-pyyaml": "6.0.12.20261217"}
    assert {n: str(v) for n, v in pins("tested.txt").items()} == script["read_pins"](
        (REQUIREMENTS / "tested.txt").read_text(encoding="utf-8")
    )


def test_the_readme_s_test_command_installs_the_tested_set() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme.split("## Quickstart", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    commands = [line for line in block.splitlines() if line.strip()]  # as .ci/run reads them
    assert len(commands) == 2
    assert commands[1] == 'python -m pip install ".[test]" -c tests/requirements/tested.txt && python -m pytest'
