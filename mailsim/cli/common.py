"""Pieces every command shares: option types, config layering, output helpers."""

from __future__ import annotations

import enum
import gc
import signal
import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Annotated, Any, TextIO

import typer

from mailsim.cli.complete import complete_map, complete_noise, complete_planner, complete_setting
from mailsim.errors import MailsimError, MailsimWarning
from mailsim.stops import stop

MapOption = Annotated[
    Path,
    typer.Option(
        "--map",
        metavar="PATH|NAME",
        help="Map file (YAML), or a bundled map's name (see 'mailsim maps list'), e.g. galbraith.",
        show_default=False,
        autocompletion=complete_map,
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Set a config key (see 'mailsim config'); repeatable.",
        autocompletion=complete_setting,
    ),
]
NoiseOption = Annotated[
    str | None,
    typer.Option(
        "--noise",
        metavar="NAME|FILE",
        help="Noise preset (none, default, seed, harsh, course2020) or a YAML config file.",
        autocompletion=complete_noise,
    ),
]
SeedOption = Annotated[
    int | None, typer.Option("--seed", min=0, help="Seed of the episode's noise; drawn and printed when not given.")
]
StartOption = Annotated[
    str | None,
    typer.Option(
        "--start",
        metavar="SPEC",
        help="Start position in office units (3.5 = midway between office 3 and 4), 'random' (anywhere) or "
        "'between' (anywhere the camera sees no office patch).",
    ),
]
RenderOption = Annotated[
    Path | None,
    typer.Option(
        "--render",
        metavar="OUT.png|OUT.gif",
        help="Also draw the episode: a summary picture (.png) or a replay (.gif; .mp4 with the video extra).",
    ),
]
FpsOption = Annotated[
    float | None,
    typer.Option("--fps", min=0.1, max=60, help="Frames per second of a replay (default 10).", show_default=False),
]
SpeedupOption = Annotated[
    float | None,
    typer.Option(
        "--speedup", min=0.1, help="Simulated seconds per second of a replay (default 20).", show_default=False
    ),
]
RecordOption = Annotated[
    Path | None,
    typer.Option(
        "--record",
        metavar="OUT.mcap|OUT.bag",
        help="Also record the episode as a ROS bag (the record extra): .mcap a ROS 2 bag (the folder OUT/), "
        ".bag a ROS 1 bag.",
    ),
]
QuietOption = Annotated[bool, typer.Option("--quiet", "-q", help="No log lines on stderr.")]
DeliverOption = Annotated[
    list[str],
    typer.Option(
        "--deliver",
        metavar="ID...|random:K",
        help="Office ids to deliver to, e.g. --deliver 7 9 0; or random:K, K targets drawn from each episode's seed.",
        show_default=False,
    ),
]
PlannerOption = Annotated[
    str | None,
    typer.Option(
        "--planner",
        metavar="NAME|module:Class",
        help="What to do at each office: loop (the report's rule), likely, expected, or module:Class "
        "(sets controller.planner).",
        autocompletion=complete_planner,
    ),
]
ControllerOption = Annotated[
    str,
    typer.Option(
        "--controller", metavar="NAME|module:Class", help="Controller to run: a name, module:Class or file.py:Class."
    ),
]
MaxTimeOption = Annotated[
    float | None, typer.Option("--max-time", metavar="S", help="Give up an episode after this many simulated seconds.")
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout; logs go to stderr.")]


class Backend(enum.StrEnum):
    local = "local"
    dask = "dask"


BackendOption = Annotated[Backend, typer.Option("--backend", help="Where episodes run.")]
AddressOption = Annotated[
    str | None,
    typer.Option(
        "--address", metavar="URL", help="Dask scheduler, e.g. tcp://host:8786 (default: start a local cluster)."
    ),
]
ProgressOption = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")]
RecordFailuresOption = Annotated[
    Path | None,
    typer.Option(
        "--record-failures",
        metavar="DIR",
        help="Record each episode that does not succeed as a ROS 2 bag, DIR/cellC-seedS/ (the record extra).",
    ),
]


FLAGS = {
    "targets": "--deliver",
    "controller": "--controller",
    "settings": "--set",
    "noise": "--noise",
    "vary": "--vary",
    "start": "--start",
    "max_time": "--max-time",
    "episodes": "--episodes",
    "backend": "--backend",
    "address": "--address",
    "workers": "--workers",
    "out": "--out",
    "plot": "--plot",
    "resume": "--resume",
    "batch": "--batch",
    "seed": "--seed",
    "render": "--render",
    "record": "--record",
    "record_failures": "--record-failures",
    "planner": "--planner",
    "offices": "--offices",
    "colours": "--colours",
    "shape": "--shape",
    "doors": "--doors",
    "size": "--size",
    "table": "--table",
    "seed_file": "--seed-file",
    "gradescope": "--gradescope",
    "python": "--python",
    "only": "--test",
}
"""The command line's flag for each library parameter an error can name (see :class:`MailsimError`)."""


_FREEZE = [False]
"""Whether :func:`start_up` freezes what it made: when mailsim runs as the program (see :func:`start_up`)."""


def freeze_start_up(freeze: bool) -> None:
    """Set whether :func:`start_up` freezes what it makes (``main`` sets it: True run as the program)."""
    _FREEZE[0] = freeze


@contextmanager
def start_up() -> Iterator[None]:
    """Run the block (imports, building the app) with the cyclic garbage collector paused.

    What start-up makes (modules, classes, the app) lives until the process ends, so collecting
    among it finds nothing and only costs time. Run as the program, the collector also freezes it
    afterwards: the episode's collections and the one at exit need not walk it again. Called
    in-process, as by a test or a script, it freezes nothing, so that the caller's garbage is
    collected as before.
    """
    collecting = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if collecting:
            if _FREEZE[0]:
                gc.freeze()
            gc.enable()


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread as Ctrl-C's KeyboardInterrupt is (see :func:`sigterm_as_interrupt`)."""


@contextmanager
def sigterm_as_interrupt() -> Iterator[list[int]]:
    """While a command runs, SIGTERM (``timeout``, a CI runner, a batch scheduler) stops it as Ctrl-C does:
    every ``finally`` runs, so no temporary file and no child process (a node, ffmpeg) outlives mailsim.
    Yields the list of SIGTERMs received, for the command to exit 143. Either stop waits for the end of a
    :func:`mailsim.stops.held` step. Only the main thread may set handlers: elsewhere this does nothing."""
    received: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield received
        return

    def terminate(signum: int, frame: FrameType | None) -> None:
        received.append(signum)
        stop(Terminated())

    def interrupt(signum: int, frame: FrameType | None) -> None:
        stop(KeyboardInterrupt())

    previous = signal.signal(signal.SIGTERM, terminate)
    previous_int = (
        signal.signal(signal.SIGINT, interrupt)
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler
        else None
    )
    try:
        yield received
    finally:
        signal.signal(signal.SIGTERM, previous)
        if previous_int is not None:
            signal.signal(signal.SIGINT, previous_int)


def cli_message(error: MailsimError) -> str:
    """``error``'s one line, naming the command line's flags where the library names its parameters.

    >>> from mailsim.errors import UsageError
    >>> cli_message(UsageError("expected at least one office id", param="targets"))
    '--deliver: expected at least one office id'
    """
    return error.render(FLAGS)


def counted(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural unless one.

    >>> counted(1, "cell"), counted(18, "cell"), counted(0, "error")
    ('1 cell', '18 cells', '0 errors')
    """
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def err(line: str) -> None:
    """One line on stderr."""
    print(line, file=sys.stderr, flush=True)


@contextmanager
def warnings_as_lines() -> Iterator[None]:
    """mailsim's own warnings (:class:`~mailsim.errors.MailsimWarning`) shown as the command line's own are,
    one line ``mailsim: warning: ...`` on stderr; any other warning as Python shows it."""
    with warnings.catch_warnings():
        python_s = warnings.showwarning

        def show(message: Warning | str, category: type[Warning], *where: Any, **more: Any) -> None:
            if issubclass(category, MailsimWarning):
                err(f"mailsim: warning: {message}")
            else:
                python_s(message, category, *where, **more)

        warnings.showwarning = show
        yield


def warn_unread_planner(controller: object, name: str) -> None:
    """Warn that a planner was chosen for ``controller`` (named ``name``) which does not read
    ``controller.planner``: the choice would change nothing, and results labelled by it would say otherwise."""
    from mailsim.control.seed import reads_planner

    if not reads_planner(controller):
        err(
            f"mailsim: warning: controller {name!r} does not read controller.planner (the seed controller does, and "
            "subclasses keeping its make_planner; a controller of your own says so with reads_planner = True): "
            "the planner chosen changes nothing"
        )


def print_json(obj: Any, out: TextIO | None = None) -> None:
    """``obj`` as one JSON object on stdout (no NaN or Infinity: they are not JSON)."""
    import json  # here, not at the top: only --json needs it, and every command's start would pay for it

    # dumps, not dump: it encodes in C, where dump runs the pure-Python encoder chunk by chunk, and
    # a value that cannot be written is refused before any of the object is.
    (out or sys.stdout).write(json.dumps(obj, allow_nan=False, separators=(",", ":")) + "\n")
