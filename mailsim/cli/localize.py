"""``mailsim localize``: the Bayes filter alone, on a sequence of observed colours."""

from typing import TYPE_CHECKING, Annotated, Any

import typer

from mailsim.cli.common import JsonOption, MapOption, SetOption, print_json
from mailsim.config import parse_setting
from mailsim.errors import ConfigError, UsageError, did_you_mean
from mailsim.world.mapspec import MapSpec, load_map

if TYPE_CHECKING:  # the filter (numpy) is imported when it runs: `localize --help` needs none of it
    from mailsim.localize import Move


def parse_observation(text: str, spec: MapSpec) -> "tuple[Move, int]":
    """``"orange"`` / ``"+orange"`` (moved forward), ``"=orange"`` (stayed), ``"-orange"`` (moved back)."""
    from mailsim.localize import MOVES

    move: Move = "forward"
    name = text
    if text[:1] in MOVES:
        move, name = MOVES[text[0]], text[1:]
    names = spec.colour_names
    if name not in names:
        hint = did_you_mean(name, names) or f" Colours of {spec.name}: {', '.join(names)}."
        raise UsageError(f"observation {text!r}: unknown colour {name!r} in {spec.shown}.{hint}")
    return move, names.index(name)


VALUED = frozenset({"--map", "--set"})
"""localize's options that take a value"""


def observations_last(args: list[str]) -> list[str]:
    """``localize``'s observations moved after a ``--``, so that ``-orange`` (moved back) is not read as
    options ``-o range``; other commands' arguments are returned as they are.

    >>> observations_last(["localize", "--map", "m.yaml", "orange", "-green", "--json", "=green"])
    ['localize', '--map', 'm.yaml', '--json', '--', 'orange', '-green', '=green']
    """
    if not args or args[0] != "localize":
        return args
    options: list[str] = []
    observations: list[str] = []
    rest = iter(args[1:])
    for arg in rest:
        if arg == "--":
            observations.extend(rest)
        elif arg in VALUED:
            value = next(rest, None)
            options += [arg] if value is None else [arg, value]
        elif arg.startswith("--") or arg in ("-h",):
            options.append(arg)  # an option, or a misspelt one for click to name
        else:
            observations.append(arg)
    return ["localize", *options, *(["--", *observations] if observations else [])]


def localize(
    map_path: MapOption,
    observations: Annotated[
        list[str],
        typer.Argument(
            metavar="OBS...",
            help="Observed colours in order, each optionally prefixed + (moved forward, the default), "
            "= (stayed) or - (moved back), e.g. orange +green =green -orange.",
            show_default=False,
        ),
    ],
    json_out: JsonOption = False,
    sets: SetOption = None,
) -> int:
    """Run the discrete Bayes filter on OBS and print the belief after each observation."""
    from mailsim.localize import BayesLocalizer, most_likely

    spec = load_map(map_path)
    settings = [parse_setting(s) for s in sets or ()]
    config = spec.config(settings)  # unknown keys and bad values first, with their own messages
    for setting in settings:  # any other key would be taken and change nothing
        if not setting.key.startswith("localizer."):
            raise ConfigError(f"{setting.origin}: localize uses only the localizer.* keys (see 'mailsim config')")
    parsed = [parse_observation(text, spec) for text in observations]
    localizer = BayesLocalizer(config.localizer, spec.office_colours, len(spec.colour_names))
    steps: list[dict[str, Any]] = []
    for move, colour in parsed:
        belief = localizer.step(move, colour)
        office, confidence = most_likely(belief)
        steps.append(
            {
                "obs": spec.colour_names[colour],
                "move": move,
                "belief": [float(p) for p in belief],
                "office": office,
                "confidence": confidence,
            }
        )
    if json_out:
        print_json({"map": spec.name, "offices": len(spec.offices), "steps": steps})
        return 0
    n = len(spec.offices)
    print(f"{'step':>4}  {'obs':<8} {'move':<8} {'office':>6}  {'p':>8}   belief over offices 0-{n - 1}")
    for i, step in enumerate(steps, 1):
        bars = " ".join(f"{p:4.2f}" for p in step["belief"])
        print(f"{i:>4}  {step['obs']:<8} {step['move']:<8} {step['office']:>6}  {step['confidence']:8.6f}   {bars}")
    return 0


def register(app: typer.Typer) -> None:
    app.command("localize")(localize)
