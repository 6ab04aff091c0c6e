"""The version sets the suite runs with, kept in agreement with pyproject.toml: tests/requirements/tested.txt
(the README's test command installs with it) pins every declared package within its bounds, and the tools
at the exact versions pyproject.toml names."""

from __future__ import annotations

import tomllib

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version
from support import ROOT, pins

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
