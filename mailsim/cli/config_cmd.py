"""``mailsim config``: every config key with its value, unit and meaning."""

from pathlib import Path
from typing import Annotated

import typer

from mailsim.cli.common import JsonOption, NoiseOption, SetOption, print_json
from mailsim.cli.complete import complete_map
from mailsim.config import Config, apply_settings, config_keys, get_value, parse_setting, to_dict
from mailsim.presets import noise_settings
from mailsim.world.mapspec import load_map


def config(
    map_path: Annotated[
        Path | None,
        typer.Option("--map", metavar="PATH|NAME", help="Include this map's defaults.", autocompletion=complete_map),
    ] = None,
    noise: NoiseOption = None,
    sets: SetOption = None,
    json_out: JsonOption = False,
) -> int:
    """List the config keys that --set and --vary accept, with their values."""
    settings = [*(noise_settings(noise) if noise else []), *(parse_setting(s) for s in sets or ())]
    cfg = load_map(map_path).config(settings) if map_path is not None else apply_settings(Config(), settings)
    if json_out:
        print_json(to_dict(cfg))
        return 0
    for key, info in config_keys().items():
        value = get_value(cfg, key)
        shown = (
            ",".join(f"{v:g}" for v in value)
            if isinstance(value, tuple)
            else "null"
            if value is None
            else f"{value:g}"
            if isinstance(value, float)
            else str(value)
        )
        unit = f" {info.unit}" if info.unit else ""
        print(f"{key:<28} {shown + unit:<22} {info.doc}")
    return 0


def register(app: typer.Typer) -> None:
    app.command("config")(config)
