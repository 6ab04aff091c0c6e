"""``mailsim sweep``: many seeded episodes over a grid of settings, as a table, a summary and a plot."""

import sys
from contextlib import nullcontext, redirect_stdout
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from mailsim.cli.common import (
    AddressOption,
    Backend,
    BackendOption,
    ControllerOption,
    DeliverOption,
    JsonOption,
    MapOption,
    MaxTimeOption,
    NoiseOption,
    PlannerOption,
    ProgressOption,
    RecordFailuresOption,
    SetOption,
    cli_message,
    counted,
    err,
    print_json,
    sigterm_as_interrupt,
    warn_unread_planner,
)
from mailsim.cli.complete import complete_vary
from mailsim.config import setting_key
from mailsim.errors import MailsimError
from mailsim.task import parse_targets

if TYPE_CHECKING:  # the sweep (numpy, the simulator) and its progress bar (rich) load when a sweep runs
    from mailsim.sweep import SweepProgress, SweepResult


def sweep(
    map_path: MapOption,
    deliver: DeliverOption,
    episodes: Annotated[
        int,
        typer.Option(
            "--episodes", min=1, metavar="N", help="Seeded episodes per cell of the grid.", show_default=False
        ),
    ],
    out: Annotated[
        Path,
        typer.Option(
            "--out",
            metavar="FILE",
            help="Table of episodes: .csv, .jsonl or .parquet (needs pyarrow).",
            show_default=False,
        ),
    ],
    vary: Annotated[
        list[str] | None,
        typer.Option(
            "--vary",
            metavar="KEY=V1,V2,...",
            help="Vary a config key over these values; repeatable (a grid).",
            autocompletion=complete_vary,
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers", min=1, metavar="N", help="Worker processes (default: the CPU count); 1 runs in-process."
        ),
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", min=0, metavar="N", help="Root seed; drawn and printed when not given.")
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue an interrupted sweep in --out: run only missing episodes.")
    ] = False,
    backend: BackendOption = Backend.local,
    address: AddressOption = None,
    noise: NoiseOption = None,
    sets: SetOption = None,
    json_out: JsonOption = False,
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot",
            metavar="FILE.png",
            help="Plot the success rate and the time to finish against each varied key (needs matplotlib).",
        ),
    ] = None,
    max_time: MaxTimeOption = None,
    controller: ControllerOption = "seed",
    planner: PlannerOption = None,
    quiet: ProgressOption = False,
    record_failures: RecordFailuresOption = None,
    batch: Annotated[
        int | None,
        typer.Option(
            "--batch",
            min=1,
            metavar="N",
            help="Episodes a worker advances in lock-step where the camera gathers with numpy (default 16; the "
            "compiled gather steps them one by one, which is faster); the table is the same for any N.",
        ),
    ] = None,
) -> int:
    """Run seeded episodes over a grid of settings; stream a row per episode to --out; summarise each cell.

    Episodes start anywhere on the loop (start.at=random) unless --set or --vary give start.at.

    Exit 0 when the sweep completes, 2 on bad input, 3 when a worker process dies, 130 on Ctrl-C and 143
    on SIGTERM (then --resume finishes it).
    """
    from mailsim.cli.logs import event_line
    from mailsim.sweep import BATCH_DEFAULT, SweepInterrupted, WorkerDied, run_sweep
    from mailsim.sweep.worker import is_bad_input

    bar = _ProgressBar(out, enabled=not quiet)
    try:
        # With --json, stdout holds the one object: what a controller prints goes to stderr.
        quiet_stdout = redirect_stdout(sys.stderr) if json_out else nullcontext()
        with sigterm_as_interrupt() as stopped_by, quiet_stdout:  # the table left ready for --resume
            result = run_sweep(
                map_path=map_path,
                targets=parse_targets(deliver),
                episodes=episodes,
                out=out,
                vary=vary or (),
                sets=sets or (),
                noise=noise,
                max_time=max_time,
                controller=controller,
                planner=planner,
                seed=seed,
                resume=resume,
                backend=backend.value,
                workers=workers,
                address=address,
                plot=plot,
                progress=bar,
                batch=BATCH_DEFAULT if batch is None else batch,
                record_failures=record_failures,
                log_line=event_line if record_failures is not None else None,
            )
            planned = planner is not None or "controller.planner" in map(setting_key, [*(sets or ()), *(vary or ())])
            if controller != "seed" and planned:  # the sweep's input is good by now
                _warn_unread_planner(controller)
    except SweepInterrupted as stop:
        bar.close()
        err(
            f"mailsim: interrupted: {stop.done} of {stop.total} episodes are in {stop.out}; "
            f"run the same command with --resume to finish it"
        )
        return 128 + stopped_by[0] if stopped_by else 130
    except WorkerDied as exc:  # not bad input: the run is at fault, and the table is left for --resume
        bar.close()
        err(
            f"mailsim: error: {cli_message(exc)}; {exc.done} of {exc.total} episodes are in {exc.out}: "
            "run the same command with --resume to finish it (exit status 3)"
        )
        return 3
    except MailsimError as exc:  # bad input an episode found (a ROS node mailsim cannot run): its one line only
        bar.close(discard=is_bad_input(exc))
        raise
    finally:
        bar.close()
    if result.errors:
        theirs = "its message is" if result.errors == 1 else "their messages are"
        err(f"mailsim: warning: {counted(result.errors, 'episode')} crashed; {theirs} in the error column of {out}")
    if record_failures is not None:
        err(f"mailsim: each episode run now that did not succeed is recorded in {record_failures}/cellC-seedS/")
    note = "" if len(result.cells) == 1 else " (in cell 0; --json gives each cell's command)"
    err(f"mailsim: replay an episode from its seed with: {result.cells[0].reproduce}{note}")
    if json_out:
        print_json(result.to_json())
    else:
        print("\n".join(summary_lines(result)))
    return 0


def summary_lines(result: "SweepResult") -> list[str]:
    """The summary table: one line per cell."""
    from mailsim.sweep.grid import format_value

    keys = list(result.grid.keys)
    head = ["cell", *keys, "episodes", "errors", "success", "95% CI", "wrong", "t mean (s)", "t p95 (s)"]
    body = []
    for c in result.cells:
        s = c.stats
        ci = s.success_ci
        body.append(
            [
                str(c.cell),
                *(format_value(c.values[k]) for k in keys),
                str(s.episodes),
                str(s.errors),
                _pct(s.success_rate),
                f"{ci[0] * 100:.1f}-{ci[1] * 100:.1f}%" if ci else "-",
                _pct(s.wrong_rate),
                _secs(s.sim_time_mean_s),
                _secs(s.sim_time_p95_s),
            ]
        )
    widths = [max(len(row[i]) for row in [head, *body]) for i in range(len(head))]
    lines = ["  ".join(f"{v:>{w}}" for v, w in zip(row, widths, strict=True)) for row in [head, *body]]
    state = "complete" if result.complete else "INCOMPLETE"
    lines.append(
        f"\n{counted(result.episodes, 'episode')} in {counted(len(result.cells), 'cell')}, {state}: {result.ran} run "
        f"now, {result.resumed} already in {result.out}, {counted(result.errors, 'error')}, {result.wall_time_s:.1f} s"
    )
    return lines


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{x * 100:.1f}%"


def _secs(x: float | None) -> str:
    return "-" if x is None else f"{x:.1f}"


class _ProgressBar:
    """The sweep's progress callback: a rich bar on stderr with rate and ETA."""

    def __init__(self, out: Path, *, enabled: bool, label: str = "sweep") -> None:
        self.out, self.enabled, self.label = out, enabled, label
        self._progress: Any = None  # a rich Progress, once the sweep has begun
        self._task: Any = None
        self._started = False
        self._seed: int | None = None
        """a drawn root seed not yet said"""

    def __call__(self, p: "SweepProgress") -> None:
        if p.done > p.resumed:
            self._say_seed()
        if not self._started:
            self._started = True
            if p.seed_drawn:  # said once an episode has finished: bad input an episode finds is one line only
                self._seed = p.seed
            if p.resumed:
                err(f"mailsim: resuming {self.out}: {p.resumed} of {p.total} episodes already done")
            if self.enabled:
                self._progress = _progress(self.label)
                self._progress.start()
                self._task = self._progress.add_task("sweep", total=p.total, completed=p.done, errors=p.errors)
            return
        if self._progress is not None and self._task is not None:
            self._progress.update(self._task, completed=p.done, errors=p.errors)

    def _say_seed(self) -> None:
        if self._seed is not None:
            err(f"mailsim: seed {self._seed} (pass --seed {self._seed} to run this sweep again)")
            self._seed = None

    def close(self, *, discard: bool = False) -> None:
        """Stop the bar; ``discard`` it (and the seed) when the sweep was refused, leaving nothing drawn."""
        if self._progress is not None:
            if discard:  # a terminal's bar is erased; elsewhere its last state is not written at all
                self._progress.live.transient = True
                self._progress.console.quiet = not self._progress.console.is_terminal
            self._progress.stop()
            self._progress = None
        if discard:
            self._seed = None
        self._say_seed()


def _progress(label: str = "sweep") -> Any:
    """The rich progress bar on stderr, with rate and ETA (rich is imported only when a bar is shown)."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        Task,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )
    from rich.text import Text

    class RateColumn(ProgressColumn):
        """Episodes per second."""

        def render(self, task: Task) -> Text:
            speed = task.finished_speed or task.speed
            return Text("- ep/s" if speed is None else f"{speed:.1f} ep/s", style="progress.data.speed")

    return Progress(
        TextColumn(label),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        TextColumn("{task.fields[errors]} errors"),
        console=Console(stderr=True),
    )


def register(app: typer.Typer) -> None:
    app.command("sweep")(sweep)


def _warn_unread_planner(controller: str) -> None:
    """Warn when the sweep's controller does not read the planner it varies or sets (its cells would differ in
    name only); a controller that cannot be made is left for the sweep to refuse, with its own message."""
    from mailsim.control.registry import ControllerSpec

    try:
        made = ControllerSpec.parse(controller).make()
    except MailsimError:
        return
    warn_unread_planner(made, controller)
