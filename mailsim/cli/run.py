"""``mailsim run``: one episode of the mail-delivery robot, logged and scored."""

import sys
import traceback
from collections.abc import Sequence
from contextlib import AbstractContextManager, nullcontext, redirect_stdout
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from mailsim.cli.common import (
    ControllerOption,
    DeliverOption,
    FpsOption,
    JsonOption,
    MapOption,
    MaxTimeOption,
    NoiseOption,
    PlannerOption,
    QuietOption,
    RecordOption,
    RenderOption,
    SeedOption,
    SetOption,
    SpeedupOption,
    StartOption,
    cli_message,
    err,
    print_json,
    start_up,
    warn_unread_planner,
)
from mailsim.errors import ContractError, ControllerCrash, MailsimError, UsageError, param

if TYPE_CHECKING:
    from collections.abc import Callable

    from mailsim.episode import EpisodeResult
    from mailsim.messages import Event
    from mailsim.record import Recording
    from mailsim.sim import World

RENDER_SUFFIXES = (".png", ".gif", ".mp4")


def run(
    map_path: MapOption,
    deliver: DeliverOption,
    seed: SeedOption = None,
    start: StartOption = None,
    noise: NoiseOption = None,
    sets: SetOption = None,
    json_out: JsonOption = False,
    max_time: MaxTimeOption = None,
    controller: ControllerOption = "seed",
    planner: PlannerOption = None,
    render: RenderOption = None,
    fps: FpsOption = None,
    speedup: SpeedupOption = None,
    quiet: QuietOption = False,
    record: RecordOption = None,
) -> int:
    """Run one episode: follow the line, localize, deliver; exit 0 if every delivery was right, else 1."""
    replay_only = [(flag, value) for flag, value in (("--fps", fps), ("--speedup", speedup)) if value is not None]
    if replay_only and (render is None or render.suffix.lower() == ".png"):  # an option that would do nothing
        flag, value = replay_only[0]
        raise UsageError(f"{flag} {value:g}: only used with --render OUT.gif or OUT.mp4 (a replay)")
    # With --json, stdout holds the one object: what a controller prints goes to stderr with the log.
    with _started_early(controller, sets or ()), redirect_stdout(sys.stderr) if json_out else nullcontext():
        world, result, recording = _episode(
            map_path, deliver, seed, start, noise, sets, max_time, controller, planner, render, quiet, record
        )  # fmt: skip
    from mailsim.cli.logs import summary_lines

    if json_out:
        print_json(result.to_json())
    else:
        print("\n".join(summary_lines(result)), flush=True)
    if record is not None and recording is not None:  # after the log and JSON, so a failure here loses neither
        _write_recording(recording, record)
    if render is not None:  # after the log and JSON, so a failure here loses neither
        from mailsim.render import replay, summary

        if render.suffix.lower() == ".png":
            summary.render_png(result, world, render)
            err(f"mailsim: wrote {render}")
        else:
            fps, speedup = fps or 10.0, speedup or 20.0
            frames = replay.render_gif(result, world, render, fps=fps, speedup=speedup)
            err(f"mailsim: wrote {render} ({frames} frames at {fps:g} fps, {speedup:g}x)")
    return 0 if result.success else 1


def _started_early(controller: str, sets: Sequence[str]) -> AbstractContextManager[object]:
    """What the controller starts as the command begins, before the simulator loads (a ``ros:`` node's
    process: see :meth:`~mailsim.control.registry.ControllerSpec.start_early`); nothing for a name the
    episode will refuse, with its own message."""
    from mailsim.control.registry import ControllerSpec

    try:
        spec = ControllerSpec.parse(controller)
    except MailsimError:
        return nullcontext()
    return spec.start_early(sets)


def _episode(
    map_path: Path,
    deliver: list[str],
    seed: int | None,
    start: str | None,
    noise: str | None,
    sets: list[str] | None,
    max_time: float | None,
    controller: str,
    planner: str | None,
    render: Path | None,
    quiet: bool,
    record: Path | None = None,
) -> "tuple[World, EpisodeResult, Recording | None]":  # a string: those modules load in here
    """The command's episode, its log printed once it is over (unless ``quiet``): its world, its result and its
    recording (if ``record``). A recording of an episode that crashed is written before the crash is raised."""
    if record is not None:  # refused before the episode runs, not after
        from mailsim.record import check_record

        check_record(record, param("record"))
    if render is not None:  # refused before the episode runs, not after
        from mailsim.files import check_output
        from mailsim.render import replay  # drawing code loads only when a picture is asked for

        check_output(render, RENDER_SUFFIXES, param("render"))
        replay.require_video_writer(render, param("render"))
    # The simulator's modules (numpy, pymunk) are imported here, after the nodes' processes have started:
    # the two starts then take one core each.
    with start_up():
        from mailsim.camera import single_threaded_blas
        from mailsim.cli.logs import event_line
        from mailsim.control.registry import ControllerSpec, check_planner
        from mailsim.episode import Episode, check_targets
        from mailsim.layers import layered_settings, planner_setting
        from mailsim.rng import fresh_seed
        from mailsim.sim import World
        from mailsim.source import parse_value
        from mailsim.task import parse_targets

    robot_controller = ControllerSpec.parse(controller).make()
    world = World.load(map_path)
    targets = check_targets(world, parse_targets(deliver))
    settings = layered_settings(
        noise=noise,
        settings=[*(sets or ()), *planner_setting(planner)],
        start=None if start is None else parse_value(start),
        max_time=max_time,
    )
    config = world.config(settings)
    check_planner(config, [*world.spec.defaults, *settings])  # refused before the episode runs
    if any(s.key == "controller.planner" for s in settings):  # once the input is known to be good
        warn_unread_planner(robot_controller, controller)
    drawn = seed is None
    if seed is None:
        seed = fresh_seed()
    log = _EpisodeLog(event_line, quiet, [_drawn_seed(seed)] if drawn else [])
    recording = None
    if record is not None:
        from mailsim.record import Recording

        recording = Recording(world, config, log_line=event_line)
    try:
        with (
            single_threaded_blas(),
            Episode(
                world, config, targets, seed, robot_controller, controller_name=controller,
                record_trajectory=render is not None, on_event=log, observer=recording,
            ) as episode,
        ):  # fmt: skip
            targets_now = " ".join(map(str, episode.task.targets))
            log.begin(f"mailsim: {map_path} deliver {targets_now} from {episode.sim.start_at:g}, seed {seed}")
            result = episode.play()
    except SystemExit as exc:  # the controller's own exit(): a crash of its code, not this command's status
        log.print()
        report = "".join(traceback.format_exception(exc)).rstrip("\n")
        crash = ControllerCrash(f"{report}\nmailsim: the controller {controller!r} called exit()")
        _record_crash(recording, record, crash)
        raise crash from None
    except BaseException as exc:
        # Bad input (exit 2: a ROS node mailsim cannot run) is its one line alone; after anything else (a
        # crash, a broken contract, Ctrl-C) the log up to it, and how to repeat the episode.
        if not (isinstance(exc, MailsimError) and not isinstance(exc, ContractError)):
            log.print()
            if not isinstance(exc, KeyboardInterrupt):
                _record_crash(recording, record, exc)
        raise
    log.print()
    return world, result, recording


def _write_recording(recording: "Recording", path: Path, crash: str = "") -> None:
    from mailsim.record import write_record

    written = write_record(recording, path, param("record"))
    for line in written.left_out:
        err(f"mailsim: warning: --record: left out {line}")
    kind = "ROS 2 bag folder" if path.suffix.lower() == ".mcap" else "ROS 1 bag"
    err(
        f"mailsim: wrote {written.path}{'/' if kind.startswith('ROS 2') else ''} ({kind}{crash}: "
        f"{written.messages} messages on {written.topics} topics, {written.bytes / 1e6:.1f} MB)"
    )


def _record_crash(recording: "Recording | None", path: Path | None, exc: BaseException) -> None:
    """Write the recording of an episode that crashed with ``exc``, up to the crash (then the crash is raised)."""
    if recording is None or path is None:
        return
    recording.crashed(exc)
    try:
        _write_recording(recording, path, ", up to the crash")
    except MailsimError as failed:  # the crash is what the command reports
        err(f"mailsim: warning: {cli_message(failed)}")


def _drawn_seed(seed: int) -> str:
    return f"mailsim: seed {seed} (pass --seed {seed} to run this episode again)"


class _EpisodeLog:
    """The episode's log lines, kept as its events happen and printed once it is over: whole after an episode
    that ran, up to the failure after one that crashed, not at all for bad input (its one line says it)."""

    def __init__(self, line_of: "Callable[[Event], str | None]", quiet: bool, first: list[str]) -> None:
        self._line_of, self._quiet = line_of, quiet
        self._lines = list(first)  # the drawn seed, if it was, then the header, then the events'
        self._first = len(first)

    def __call__(self, event: "Event") -> None:
        if not self._quiet:
            line = self._line_of(event)
            if line is not None:
                self._lines.append(line)

    def begin(self, header: str) -> None:
        """The episode has begun: its ``header`` goes before the lines of its events (a node's, as it starts)."""
        if not self._quiet:
            self._lines.insert(self._first, header)

    def print(self) -> None:
        """Print the lines so far on stderr."""
        if self._lines:
            err("\n".join(self._lines))


def register(app: typer.Typer) -> None:
    app.command("run")(run)
