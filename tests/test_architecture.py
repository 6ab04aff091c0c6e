"""Dependencies point down: each module imports only from the layers below its own (or its own package).

The layers, bottom up, are those of docs/architecture.md. The check reads every module's imports,
including the ones made inside functions, so a lazy import cannot hide a dependency that points up.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest
from support import ROOT

PACKAGE = ROOT / "mailsim"

LAYERS: list[set[str]] = [
    {"_version", "frozen", "stops"},
    {"errors", "messages"},
    {"source"},
    {"config"},
    {"rng", "files", "presets"},
    {"layers"},
    {"world"},
    {"robot", "camera"},
    {"sim"},
    {"localize"},
    {"plan"},
    {"control"},
    {"task", "ros"},
    {"episode", "record"},
    {"render", "sweep"},
    {"grade"},
    {"cli", "gym", "pytest_plugin"},
    {"__main__"},
]
"""Bottom up; units in one layer do not import each other."""

LAYER = {unit: level for level, units in enumerate(LAYERS) for unit in units}


def unit_of(module: str) -> str:
    """``mailsim.world.raster`` -> ``world``; ``mailsim`` -> ``""`` (the package root)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every ``mailsim`` import in ``path``, wherever in the file it is."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names if alias.name.split(".")[0] == "mailsim"]
        elif (
            isinstance(node, ast.ImportFrom)
            and node.module
            and node.level == 0
            and node.module.split(".")[0] == "mailsim"
        ):
            found.append((node.lineno, node.module))
    return found


def violations(modules: dict[str, list[tuple[int, str]]]) -> list[str]:
    """Every import that points up, sideways within a layer, or at the package root."""
    bad = []
    for module, found in sorted(modules.items()):
        unit = unit_of(module)
        if not unit:
            continue  # the package root re-exports the public API from every layer
        for line, target in found:
            other = unit_of(target)
            if other == unit:
                continue
            if not other:
                bad.append(f"{module}:{line} imports the package root; import the module that defines the name")
            elif other not in LAYER or unit not in LAYER:
                bad.append(f"{module}:{line}: {unit!r} or {other!r} has no layer in LAYERS")
            elif LAYER[other] >= LAYER[unit]:
                bad.append(f"{module}:{line} imports {target}: {other!r} is not below {unit!r}")
    return bad


def test_every_import_points_down() -> None:
    modules = {module_name(p): imports(p) for p in PACKAGE.rglob("*.py")}
    assert violations(modules) == []


def test_the_check_catches_an_import_that_points_up() -> None:
    modules = {
        "mailsim.world.mapspec": [(3, "mailsim.sim")],
        "mailsim.config": [(5, "mailsim.world.source")],
        "mailsim.episode": [(7, "mailsim")],
        "mailsim.robot": [(9, "mailsim.camera")],
        "mailsim.world.raster": [(11, "mailsim.world.mapspec")],
    }
    assert violations(modules) == [
        "mailsim.config:5 imports mailsim.world.source: 'world' is not below 'config'",
        "mailsim.episode:7 imports the package root; import the module that defines the name",
        "mailsim.robot:9 imports mailsim.camera: 'camera' is not below 'robot'",
        "mailsim.world.mapspec:3 imports mailsim.sim: 'sim' is not below 'world'",
    ]


def test_every_unit_has_a_layer() -> None:
    units = {unit_of(module_name(p)) for p in PACKAGE.rglob("*.py")} - {""}
    assert units <= set(LAYER), f"put {sorted(units - set(LAYER))} in LAYERS and docs/architecture.md"


@pytest.mark.parametrize("module", ["mailsim.messages", "mailsim.control.base", "mailsim.task", "mailsim.errors"])
def test_the_vocabulary_of_the_seams_imports_nothing_heavy(module: str) -> None:
    code = f"import sys, {module}; print(sorted({{'numpy', 'pymunk', 'PIL'}} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


DISTRIBUTIONS = {"PIL": "pillow", "yaml": "pyyaml", "distributed": "dask", "imageio_ffmpeg": "imageio-ffmpeg"}
"""Import names whose distribution is called otherwise."""

OPTIONAL = {"click"}
"""Imported only inside ``try: ... except ImportError``: Typer's usage errors come from click where it has it.
(``_mailsim_camera`` is mailsim's own compiled gather, built by setup.py.)"""

SIMULATED_ROS = ROOT / "mailsim" / "ros" / "sim"
"""The simulated rospy a node imports: its packages import each other by their top-level names (and a node's
own imports are the node's business), so its files are not read for third-party imports."""


def test_every_package_the_code_imports_is_declared() -> None:
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    requirements = [*project["dependencies"]]
    for extra in project["optional-dependencies"].values():
        requirements += extra
    declared = {re.split(r"[<>=!\[ ;]", requirement, maxsplit=1)[0].lower() for requirement in requirements}
    stdlib = set(sys.stdlib_module_names)
    missing = set()
    for path in PACKAGE.rglob("*.py"):
        if SIMULATED_ROS in path.parents:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            for name in names:
                top = name.split(".")[0]
                if top in stdlib or top in {"mailsim", "_mailsim_camera"} or top in OPTIONAL:
                    continue
                if DISTRIBUTIONS.get(top, top).lower() not in declared:
                    missing.add(f"{path.relative_to(ROOT)}: {top}")
    assert sorted(missing) == []
