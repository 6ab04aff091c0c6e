"""The shared seams: one controller spec, one config layering, errors that name parameters."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest

from mailsim.cli.common import cli_message
from mailsim.config import Setting
from mailsim.control import registry
from mailsim.control.registry import ControllerSpec
from mailsim.control.seed import SeedController
from mailsim.episode import check_targets
from mailsim.errors import ConfigError, ControllerError, UsageError, param
from mailsim.layers import layered_settings
from mailsim.presets import NOISE_KEYS
from mailsim.sim import World
from mailsim.sweep import worker


@pytest.mark.parametrize(
    ("text", "kind", "module", "attr"),
    [
        ("seed", "name", "seed", ""),
        ("mailsim.control.seed:SeedController", "module", "mailsim.control.seed", "SeedController"),
        ("examples/bang_bang.py:make", "file", "examples/bang_bang.py", "make"),
        ("nodes/node:Cls", "file", "nodes/node", "Cls"),
        ("a.b:c:D", "module", "a.b:c", "D"),
    ],
)
def test_a_controller_spec_is_parsed_in_one_place(text: str, kind: str, module: str, attr: str) -> None:
    spec = ControllerSpec.parse(text)
    assert (spec.kind, spec.module, spec.attr) == (kind, module, attr)


def test_a_file_spec_is_made_portable_and_hashed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "mine.py").write_text("from mailsim.control.seed import SeedController as Mine\n")
    monkeypatch.chdir(tmp_path)
    spec = ControllerSpec.parse("mine.py:Mine")
    portable = spec.portable()
    assert portable.text == f"{tmp_path / 'mine.py'}:Mine"
    assert portable.load() is SeedController
    assert spec.sha256() == portable.sha256() is not None
    assert ControllerSpec.parse("seed").sha256() is None


def test_a_scheme_names_a_controller_made_from_its_argument(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(registry, "_SCHEMES", {})
    made: list[str] = []

    def factory_for(argument: str) -> registry.Factory:
        made.append(argument)
        return SeedController

    registry.register_scheme("echo", factory_for)  # a bare maker: a Scheme of nothing else
    spec = ControllerSpec.parse("echo:node.py")
    assert (spec.kind, spec.module, spec.attr) == ("scheme", "echo", "node.py")
    assert isinstance(spec.make(), SeedController)
    assert made == ["node.py"]
    assert ControllerSpec.parse("other:Thing").kind == "module"  # not a scheme: module:Class as before


def test_settings_layer_in_one_order() -> None:
    fallback = Setting("start.at", "random", "sweep default")
    layered = layered_settings(
        noise="none", settings=["camera.rgb_noise=5"], start=2.5, max_time=60, fallbacks=[fallback]
    )
    assert [s.key for s in layered[:-3]] == list(NOISE_KEYS)  # the noise preset first
    assert [(s.key, s.value) for s in layered[-3:]] == [
        ("camera.rgb_noise", 5),
        ("start.at", 2.5),
        ("sim.max_time", 60),
    ]
    assert fallback not in layered  # start.at is given, so the fallback does not apply
    assert fallback in layered_settings(settings=["camera.rgb_noise=5"], fallbacks=[fallback])
    assert fallback not in layered_settings(fallbacks=[fallback], given=["start.at"])


def test_library_errors_name_parameters_and_the_cli_names_flags(galbraith: World) -> None:
    with pytest.raises(UsageError) as info:
        check_targets(galbraith, [11])
    assert str(info.value) == f"targets 11: office 11 is not in {galbraith.spec.shown} (its offices are 0-10)"
    assert cli_message(info.value) == f"--deliver 11: office 11 is not in {galbraith.spec.shown} (its offices are 0-10)"
    with pytest.raises(ConfigError) as config_info:
        galbraith.config(layered_settings(settings=["camera.rgb_nois=3"]))
    assert str(config_info.value).startswith("settings: camera.rgb_nois: unknown key")
    assert cli_message(config_info.value).startswith("--set: camera.rgb_nois: unknown key")
    with pytest.raises(ControllerError) as controller_info:
        ControllerSpec.parse("sed").load()
    assert str(controller_info.value) == "controller sed: unknown controller 'sed'. Did you mean 'seed'?"


def test_an_error_keeps_its_parameter_across_processes() -> None:
    error = pickle.loads(pickle.dumps(UsageError(f"exists; pass {param('resume')}", param="out", value="t.csv")))
    assert cli_message(error) == "--out t.csv: exists; pass --resume"


class _OneOff(SeedController):
    reusable = False


def test_a_sweep_worker_keeps_one_reusable_controller_and_makes_others_anew(galbraith: World) -> None:
    def used_twice(controller: str) -> tuple[object, object]:
        controllers = worker._Controllers(controller)
        first = controllers.take()
        controllers.give_back(first)  # the episode it ran is over
        return first, controllers.take()

    first, again = used_twice("seed")
    assert first is again
    registry.register("one-off", _OneOff)
    try:
        first, again = used_twice("one-off")
        assert first is not again
        assert isinstance(again, _OneOff)
    finally:
        del registry._REGISTRY["one-off"]
