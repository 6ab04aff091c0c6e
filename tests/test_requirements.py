"""The version sets the suite runs with, kept in agreement with pyproject.toml: tests/requirements/tested.txt
(the README's test command installs with it) pins every declared package within its bounds, and the tools
at the exact versions pyproject.toml names."""

from __future__ import annotations

import tomllib

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version
from support import ROOT

REQUIREMENTS = ROOT / "tests" / "requirements"
TOOLS = ("ruff", "mypy", "types-pyyaml")
"""the linter, the type checker and the stubs it reads: exact versions, moved on purpose"""


def declared() -> list[Requirement]:
    """Every requirement pyproject.toml declares: the dependencies and each extra's (not mailsim's own extras)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    texts = [*project["dependencies"], *(r for extra in project["optional-dependencies"].values() for r in extra)]
    return [r for r in map(Requirement, texts) if canonicalize_name(r.name) != "mailsim"]


def pins(name: str) -> dict[str, Version]:
    """``name==version`` lines of a constraints file in tests/requirements, by canonical name."""
    out: dict[str, Version] = {}
    for line in (REQUIREMENTS / name).read_text(encoding="utf-8").splitlines():
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        requirement = Requirement(text)
        (spec,) = requirement.specifier  # one exact version a line
        assert spec.operator == "==", line
        out[canonicalize_name(requirement.name)] = Version(spec.version)
    return out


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
