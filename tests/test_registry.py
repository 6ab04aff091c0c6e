"""Finding controllers: built-in names, entry points, module:Class and file.py:Class."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import GALBRAITH, ROOT, CliResult

from mailsim.cli.common import cli_message
from mailsim.control import registry
from mailsim.control.seed import SeedController
from mailsim.errors import ControllerError

Cli = Callable[..., CliResult]


def test_the_seed_controller_is_built_in() -> None:
    assert registry.load_controller("seed") is SeedController
    assert "seed" in registry.available()


def test_module_colon_class() -> None:
    assert registry.load_controller("mailsim.control.seed:SeedController") is SeedController


def test_file_path_colon_class(tmp_path: Path) -> None:
    path = tmp_path / "mine.py"
    path.write_text("from mailsim.control.seed import SeedController\nclass Mine(SeedController):\n    pass\n")
    factory = registry.load_controller(f"{path}:Mine")
    assert issubclass(factory, SeedController)  # type: ignore[arg-type]
    assert factory.__name__ == "Mine"


def test_register_by_name(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    registry.register("twin", SeedController)
    assert registry.load_controller("twin") is SeedController
    assert registry.available()["twin"] == "mailsim.control.seed:SeedController"


class _EntryPoint:
    def __init__(self, name: str, value: str) -> None:
        self.name, self.value = name, value

    def load(self) -> object:
        return registry._import(self.value, self.name)


def test_entry_point_group(monkeypatch: pytest.MonkeyPatch) -> None:
    def fake_entry_points(group: str) -> list[_EntryPoint]:
        assert group == "mailsim.controllers"
        return [_EntryPoint("plugin", "mailsim.control.seed:SeedController")]

    monkeypatch.setattr(registry, "_entry_points", fake_entry_points)
    assert registry.load_controller("plugin") is SeedController
    assert registry.available()["plugin"] == "mailsim.control.seed:SeedController"


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("sed", "--controller sed: unknown controller 'sed'. Did you mean 'seed'?"),
        ("nothing", "--controller nothing: unknown controller 'nothing'. Known: seed; or give module:Class."),
        (
            "no_such_module:X",
            "--controller no_such_module:X: cannot import 'no_such_module': No module named 'no_such_module'",
        ),
        (
            "mailsim.control.seed:SeedControler",
            "--controller mailsim.control.seed:SeedControler: mailsim.control.seed has no controller "
            "'SeedControler'. Did you mean 'SeedController'?",
        ),
        ("missing.py:X", "--controller missing.py:X: no such file 'missing.py'"),
        (":X", "--controller :X: expected a name or module:Class"),
        ("nope.py", "--controller nope.py: no such file 'nope.py'"),
        (
            "examples/bang_bang.py",
            "--controller examples/bang_bang.py: a controller file needs the class or function that makes the "
            "controller: examples/bang_bang.py:make",
        ),
    ],
)
def test_errors_say_what_was_wrong(spec: str, message: str) -> None:
    with pytest.raises(ControllerError) as info:
        registry.load_controller(spec)
    assert cli_message(info.value) == message


@pytest.mark.parametrize(
    ("source", "attr", "message"),
    [
        ("def f(:\n", "X", "--controller {p}:X: {p}:1: syntax error: invalid syntax"),
        ("x = 1 / 0\n", "X", "--controller {p}:X: loading {p} failed at {p}:1: ZeroDivisionError: division by zero"),
        (
            "import math\nimport no_such_package_here\n",
            "X",
            "--controller {p}:X: cannot import '{p}': {p}:2: No module named 'no_such_package_here'",
        ),
    ],
)
def test_a_controller_file_that_fails_to_load_is_one_line(tmp_path: Path, source: str, attr: str, message: str) -> None:
    path = tmp_path / "broken.py"
    path.write_text(source)
    with pytest.raises(ControllerError) as info:
        registry.load_controller(f"{path}:{attr}")
    assert cli_message(info.value) == message.format(p=path)


def test_make_controller_checks_what_the_factory_made(tmp_path: Path) -> None:
    path = tmp_path / "odd.py"
    path.write_text("class Boom:\n    def __init__(self):\n        raise RuntimeError('boom')\n")
    with pytest.raises(ControllerError) as info:
        registry.make_controller(registry.load_controller(f"{path}:Boom"), "odd")
    assert cli_message(info.value) == f"--controller odd: making the controller failed at {path}:3: RuntimeError: boom"
    path.write_text("class Needs:\n    def __init__(self, x):\n        pass\n")
    with pytest.raises(ControllerError) as info:  # failed as it was called: where the class is, not mailsim
        registry.make_controller(registry.load_controller(f"{path}:Needs"), "odd")
    assert cli_message(info.value).startswith(f"--controller odd: making the controller failed at {path}:1: TypeError")
    with pytest.raises(ControllerError) as info:
        registry.make_controller(registry.load_controller("os:getcwd"), "os:getcwd")
    assert cli_message(info.value) == (
        "--controller os:getcwd: made a str, not a controller; expected an object with reset(ctx) and act(reading, t)"
    )
    assert isinstance(registry.make_controller(SeedController, "seed"), SeedController)


NEIGHBOUR = "SPEED = 0.0\n"
USES_NEIGHBOUR = (
    "from mailsim.messages import Action\n"
    "import {neighbour}\n"
    "class Still:\n"
    "    def reset(self, ctx):\n"
    "        pass\n"
    "    def act(self, reading, t):\n"
    "        return Action({neighbour}.SPEED, 0.0, done=True)\n"
)


def test_a_controller_file_imports_the_modules_beside_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, cli: Callable[..., CliResult]
) -> None:
    monkeypatch.setattr("sys.path", list(sys.path))
    (tmp_path / "still_speeds.py").write_text(NEIGHBOUR)
    (tmp_path / "still.py").write_text(USES_NEIGHBOUR.format(neighbour="still_speeds"))
    monkeypatch.chdir(ROOT)  # not the controller's folder
    still = f"{tmp_path}/still.py:Still"
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", still)
    assert (result.code, result.err.strip().splitlines()[-1]) == (1, "[    0.00 s] episode ended: missed")


def test_module_colon_class_resolves_from_the_current_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, cli: Callable[..., CliResult]
) -> None:
    monkeypatch.setattr("sys.path", [p for p in sys.path if p not in ("", str(tmp_path))])
    (tmp_path / "here_speeds.py").write_text(NEIGHBOUR)
    (tmp_path / "here_controllers.py").write_text(USES_NEIGHBOUR.format(neighbour="here_speeds"))
    monkeypatch.chdir(tmp_path)
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", "here_controllers:Still")
    assert result.code == 1
    assert "episode ended: missed" in result.err


def test_a_module_attribute_that_is_not_callable_says_what_it_is() -> None:
    with pytest.raises(ControllerError) as info:
        registry.load_controller("os:path")
    assert cli_message(info.value) == (
        "--controller os:path: os.path is a module, not a class or function; "
        "expected a class, or a function returning a controller"
    )


def test_a_name_declared_as_an_entry_point_reaches_the_command_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, cli: Callable[..., CliResult]
) -> None:
    # What `pip install` of a package declaring [project.entry-points."mailsim.controllers"] leaves behind.
    (tmp_path / "plugged.py").write_text(USES_NEIGHBOUR.format(neighbour="math").replace("math.SPEED", "0.0"))
    info = tmp_path / "plugged-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: plugged\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[mailsim.controllers]\nplugged = plugged:Still\n")
    monkeypatch.setattr("sys.path", [*sys.path, str(tmp_path)])
    assert registry.available()["plugged"] == "plugged:Still"
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", "plugged")
    assert result.code == 1
    assert "episode ended: missed" in result.err


PLANNERS = """\
class NoContext:
    def decide(self, situation): ...


class NoDecide:
    def __init__(self, ctx): ...


def two_arguments(ctx, extra): ...
"""


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("NoContext", "cannot be made from the planning context (too many positional arguments)"),
        ("NoDecide", "NoDecide has no decide(situation); expected a planner class, made as NoDecide(ctx)"),
        ("two_arguments", "cannot be made from the planning context (missing a required argument: 'extra')"),
    ],
)
def test_a_planner_class_that_cannot_plan_is_refused_as_it_is_loaded(tmp_path: Path, name: str, message: str) -> None:
    path = tmp_path / "planners.py"
    path.write_text(PLANNERS, encoding="utf-8")
    with pytest.raises(ControllerError) as caught:
        registry.load_planner(f"{path}:{name}")
    assert str(caught.value).startswith(f"planner {path}:{name}: {message}")


def test_a_shipped_planner_named_by_its_module_is_made_as_its_name_makes_it(cli: Cli) -> None:
    from mailsim.plan.loop import LoopPlanner

    assert registry.load_planner("mailsim.plan.loop:LoopPlanner") == LoopPlanner.from_context
    by_name = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--planner", "loop")
    by_module = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--json", "--planner",
                    "mailsim.plan.loop:LoopPlanner")  # fmt: skip
    assert by_module.code == by_name.code == 0, by_module.err
    assert json.loads(by_module.out)["deliveries"] == json.loads(by_name.out)["deliveries"]


def test_a_planner_given_as_the_controller_is_pointed_to_planner(cli: Cli) -> None:
    planner = f"{ROOT / 'examples' / 'closest_target.py'}:ClosestTarget"
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--controller", planner)
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        f"mailsim: error: --controller {planner}: ClosestTarget is a planner (it has decide(situation), not "
        f"act(reading, t)): run it with the seed controller as --planner {planner}\n"
    )
    assert cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--planner", planner, "-q").code == 0


def test_a_controller_given_as_the_planner_is_pointed_to_controller(cli: Cli) -> None:
    controller = f"{ROOT / 'examples' / 'eager_planner.py'}:EagerController"
    result = cli("run", "--map", GALBRAITH, "--deliver", "7", "--seed", "1", "--planner", controller)
    assert (result.code, result.out) == (2, "")
    assert result.err == (
        f"mailsim: error: --planner {controller}: EagerController is a controller (it has act(reading, t), not "
        f"decide(situation)): run it as --controller {controller}\n"
    )
