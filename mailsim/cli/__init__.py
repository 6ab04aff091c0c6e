"""The ``mailsim`` command line: thin Typer commands over the library.

:func:`main` is the console script. It turns mailsim's own errors and click's usage errors into one
line on stderr and exit status 2; anything else is a bug and keeps its traceback.

A command line that names a command builds the app with that command alone, so that ``mailsim run``
imports neither the sweep nor rich's progress bar; ``--help``, completion and unknown commands get the
whole app.

These modules do without ``from __future__ import annotations``: Typer reads the signatures of the
commands it builds at every start, and annotations kept as strings would be compiled and evaluated
there, twice each.
"""

import importlib
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Annotated, Any

import typer

from mailsim._version import __version__
from mailsim.cli.common import (
    Terminated,
    cli_message,
    freeze_start_up,
    sigterm_as_interrupt,
    start_up,
    warnings_as_lines,
)
from mailsim.errors import ContractError, ControllerCrash, MailsimError

__all__ = ["COMMANDS", "app", "build_app", "main"]

COMMANDS = {
    "run": "run",
    "ros": "ros",
    "localize": "localize",
    "maps": "maps",
    "config": "config_cmd",
    "sweep": "sweep",
    "grade": "grade",
}
"""Each command's name and its module in this package, in the order ``--help`` lists them."""
HELP_NAMES = ["-h", "--help"]


def _version(value: bool) -> None:
    if value:
        print(f"mailsim {__version__}")
        raise typer.Exit()


def _root(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit."),
    ] = False,
    no_cache: Annotated[
        bool,
        typer.Option(
            "--no-cache", help="Load and rasterise maps afresh, without the on-disk cache (or set MAILSIM_NO_CACHE=1)."
        ),
    ] = False,
) -> None:
    """mailsim: the seed report's mail robot without ROS."""
    if no_cache:
        from mailsim.world.cache import NO_CACHE_ENV

        os.environ[NO_CACHE_ENV] = "1"  # read by every World.load, here and in sweep worker processes


def build_app(only: str | None = None) -> typer.Typer:
    """The Typer app with every command, or with the command ``only`` alone."""
    app = typer.Typer(
        name="mailsim",
        help="The ROB301 mail-delivery robot, simulated: line following, Bayes localization, delivery.",
        no_args_is_help=True,
        add_completion=True,  # --install-completion and --show-completion, Typer's own
        pretty_exceptions_enable=False,
        context_settings={"help_option_names": HELP_NAMES},
    )
    app.callback()(_root)
    for name, module in COMMANDS.items():
        if only is None or name == only:
            importlib.import_module(f"mailsim.cli.{module}").register(app)
    return app


def __getattr__(name: str) -> Any:
    """``app``, the whole Typer app, built on first use (PEP 562)."""
    if name == "app":
        return build_app()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _command_named(args: Sequence[str]) -> str | None:
    """The command ``args`` run, when it is a known one and no shell completion is asked for."""
    if "_MAILSIM_COMPLETE" in os.environ:  # Typer's completion needs every command
        return None
    first = next((a for a in args if not a.startswith("-")), None)
    return first if first in COMMANDS else None


def _cli_errors() -> tuple[type[Exception], ...]:
    """Typer's usage-error base: its own since Typer vendored click, click's before (a Typer that uses
    click has imported it by now; importing it here would cost every start where it is merely installed)."""
    errors: list[type[Exception]] = []
    if hasattr(typer, "TyperException"):
        errors.append(typer.TyperException)
    click = sys.modules.get("click")
    if click is not None:
        errors.append(click.ClickException)
    return tuple(errors)


_CLI_ERRORS = _cli_errors()

MULTI_VALUE_OPTIONS = frozenset({"--deliver"})
"""Options that take several values after one flag (``--deliver 7 9 0``), which click cannot parse."""


def expand_multi(args: Sequence[str]) -> list[str]:
    """``--deliver 7 9 0`` -> ``--deliver 7 --deliver 9 --deliver 0``, up to the next option or ``--``.

    ``--deliver=7 9`` works the same; a negative number counts as a value, so that ``--deliver 7 -1``
    reaches the check of office ids.

    >>> expand_multi(["run", "--deliver", "7", "9", "--seed", "1"])
    ['run', '--deliver', '7', '--deliver', '9', '--seed', '1']
    >>> expand_multi(["run", "--deliver=7", "9"])
    ['run', '--deliver', '7', '--deliver', '9']
    """
    out: list[str] = []
    i = 0
    while i < len(args):
        arg = args[i]
        i += 1
        if arg == "--":
            out.extend(args[i - 1 :])
            break
        flag, eq, first = arg.partition("=")
        if flag not in MULTI_VALUE_OPTIONS:
            out.append(arg)
            continue
        values = [first] if eq else []
        while i < len(args) and (not args[i].startswith("-") or args[i][1:].isdigit()):
            values.append(args[i])
            i += 1
        out.extend([flag] if not values else [part for v in values for part in (flag, v)])
    return out


def _plain_flags(command: typer.core.TyperCommand | typer.core.TyperGroup, parent: typer.Context | None = None) -> None:
    """Show every flag (``--json``, ``-h, --help``) without a value in the help: Typer labels each
    ``<bool>``, as if it took one."""
    ctx = typer.Context(command, parent=parent, help_option_names=HELP_NAMES)
    for option in [*command.params, command.get_help_option(ctx)]:
        if getattr(option, "is_flag", False) and option is not None and option.metavar is None:
            option.metavar = ""
    for sub in getattr(command, "commands", {}).values():
        _plain_flags(sub, ctx)


REQUIREMENTS = {
    "numpy": "numpy>=1.26",
    "pymunk": "pymunk>=6.6",
    "typer": "typer>=0.20.1,<0.29",
    "yaml": "pyyaml>=6.0",
    "PIL": "pillow>=10.1",
    "rich": "rich>=13",
    "threadpoolctl": "threadpoolctl>=3.1",
}
"""pyproject.toml's dependencies, by the name they are imported as (a test keeps the two the same). Kept
here, not read from the installed metadata: an environment installed before a dependency was added (an
editable install is not reinstalled when pyproject.toml changes) has metadata that does not list it."""


def missing_requirement(exc: ModuleNotFoundError) -> str | None:
    """The dependency (``"threadpoolctl>=3.1"``) whose module ``exc`` did not find, if it is one of mailsim's."""
    return REQUIREMENTS.get((exc.name or "").split(".")[0])


STOPPED_NODE = "mailsim: stopped node "
"""How the report of a ROS node that mailsim stopped begins (a thread of it ran ``ros.wall_guard`` wall-clock
seconds without waiting): the node did not crash, and the last line says so."""


def _interrupted(exc: BaseException | None) -> int:
    """Say how the command was stopped: 143 for SIGTERM, 130 for Ctrl-C (128 + the signal's number)."""
    if isinstance(exc, Terminated):
        print("mailsim: terminated", file=sys.stderr)
        return 143
    print("mailsim: interrupted", file=sys.stderr)
    return 130


def reflowed(text: str) -> str:
    """``text`` with each paragraph on one line, for Typer's help: rich keeps a docstring's line breaks where
    its lines were wrapped for the source, so that help broke mid-sentence wherever the terminal did not.

    >>> reflowed("Run seeded episodes,\\n    one row each.\\n\\n    Exit 0 when done.")
    'Run seeded episodes, one row each.\\n\\nExit 0 when done.'
    """
    paragraphs: list[list[str]] = [[]]
    for line in text.splitlines():
        if line.strip():
            paragraphs[-1].append(line.strip())
        elif paragraphs[-1]:
            paragraphs.append([])
    return "\n\n".join(" ".join(lines) for lines in paragraphs if lines)


def _reflow_help(command: typer.core.TyperCommand | typer.core.TyperGroup) -> None:
    """Reflow (see :func:`reflowed`) the help of ``command``, its options and every command under it."""
    if command.help:
        command.help = reflowed(command.help)
    for option in command.params:
        if getattr(option, "help", None):
            option.help = reflowed(option.help)  # type: ignore[attr-defined]
    for sub in getattr(command, "commands", {}).values():
        _reflow_help(sub)


def _startup_command(only: str | None, as_program: bool) -> typer.core.TyperGroup:
    """The click command of :func:`build_app` (``only``), built during :func:`~mailsim.cli.common.start_up`
    (frozen afterwards when ``as_program``, as everything start-up makes is from then on)."""
    freeze_start_up(as_program)
    with start_up():
        command = typer.main.get_command(build_app(only))
        _plain_flags(command)  # type: ignore[arg-type]
        _reflow_help(command)  # type: ignore[arg-type]
    return command  # type: ignore[return-value]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line on ``argv`` (default: ``sys.argv[1:]``) and return the exit status."""
    raw = list(sys.argv[1:] if argv is None else argv)
    only = _command_named(raw)
    try:  # Ctrl-C while the command line is read and built: the same one line as later
        if only == "ros":  # what follows '--' is the node's own argv, kept whole
            from mailsim.cli.ros import split_node_args

            raw = split_node_args(raw)
        args = expand_multi(raw)
        if only == "localize":  # its observations may start with '-': they go after every option
            from mailsim.cli.localize import observations_last

            args = observations_last(args)
        command = _startup_command(only, as_program=argv is None)
    except KeyboardInterrupt as exc:
        return _interrupted(exc)
    try:
        with sigterm_as_interrupt() as terminated, warnings_as_lines():
            status = command.main(args=args, prog_name="mailsim", standalone_mode=False)
        if terminated and status == 130:  # Typer returns 130 for any KeyboardInterrupt
            return _interrupted(Terminated())
    except ContractError as exc:  # the code being run is at fault, not the command line's input
        print(f"mailsim: error: {cli_message(exc)} (exit status 3)", file=sys.stderr)
        return 3
    except MailsimError as exc:
        print(f"mailsim: error: {cli_message(exc)}", file=sys.stderr)
        return 2
    except typer.Abort as exc:  # click's form of KeyboardInterrupt
        return _interrupted(exc.__cause__)
    except _CLI_ERRORS as exc:  # usage errors: a missing option, a bad value, an unknown command
        ctx = getattr(exc, "ctx", None)
        where = ctx.command_path if ctx is not None else "mailsim"
        hint = f" See '{where} --help'." if ctx is not None else ""
        message = (exc.format_message() if hasattr(exc, "format_message") else str(exc)).strip()
        if message:  # (an empty one follows the help text shown for a bare group command)
            end = "" if message.endswith((".", "?", "!")) else "."
            print(f"{where}: error: {message}{end}{hint}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        return _interrupted(exc)
    except ControllerCrash as exc:  # the controller's own failure: its report, not mailsim's traceback
        print(exc.report, file=sys.stderr)
        what = (
            "the node was stopped by ros.wall_guard"
            if exc.report.startswith(STOPPED_NODE)
            else "the controller crashed"
        )
        print(f"mailsim: error: {what} (exit status 3)", file=sys.stderr)
        return 3
    except ModuleNotFoundError as exc:
        requirement = missing_requirement(exc)
        if requirement is None:  # not one of mailsim's own dependencies: a bug, keep the traceback
            traceback.print_exc()
            print(f"mailsim: error: crashed with the {type(exc).__name__} above (exit status 3)", file=sys.stderr)
            return 3
        print(
            f"mailsim: error: mailsim needs {requirement}, which is not installed in this Python ({sys.executable});"
            f" install mailsim again (python -m pip install .) or the package alone"
            f" (python -m pip install '{requirement}')",
            file=sys.stderr,
        )
        return 2
    except Exception as exc:  # not bad input: a bug, or a controller that crashed; keep the whole traceback
        traceback.print_exc()
        print(f"mailsim: error: crashed with the {type(exc).__name__} above (exit status 3)", file=sys.stderr)
        return 3
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    sys.exit(main())
