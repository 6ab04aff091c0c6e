"""``mailsim grade``: controllers and ROS nodes graded by a rubric over seeded episodes, for CI and autograders."""

import sys
from contextlib import nullcontext, redirect_stdout
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from mailsim.cli.common import (
    AddressOption,
    Backend,
    BackendOption,
    JsonOption,
    ProgressOption,
    RecordFailuresOption,
    cli_message,
    err,
    print_json,
    sigterm_as_interrupt,
)
from mailsim.errors import OutputError, UsageError, param

if TYPE_CHECKING:
    from mailsim.grade import GradeResult


def grade(
    targets: Annotated[
        list[str],
        typer.Argument(
            metavar="TARGET...",
            help="What to grade: a controller (seed, module:Class, file.py:Class), a ROS node file, package folder "
            "or launch file, or a submission folder (its one launch file, else package, node file or controller "
            "class).",
            show_default=False,
        ),
    ],
    rubric: Annotated[
        Path | None,
        typer.Option(
            "--rubric",
            metavar="FILE.yaml",
            help="The rubric (default: the demo and random targets on every bundled map; see docs/grading.md).",
        ),
    ] = None,
    hidden: Annotated[
        Path | None,
        typer.Option(
            "--hidden",
            metavar="FILE.yaml",
            help="Further tests (a rubric), shown to a student once grades are published.",
        ),
    ] = None,
    seed_file: Annotated[
        Path | None,
        typer.Option("--seed-file", metavar="FILE", help="The root seed in place of the rubric's, kept secret."),
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", min=0, metavar="N", help="The root seed in place of the rubric's.")
    ] = None,
    episodes: Annotated[
        int | None,
        typer.Option("--episodes", min=1, metavar="N", help="Every test's episodes in place of the rubric's."),
    ] = None,
    test: Annotated[
        list[str] | None,
        typer.Option(
            "--test",
            metavar="NAME",
            help="Run only this test of the rubric (repeatable); its episodes are those it has among all.",
        ),
    ] = None,
    junit: Annotated[
        Path | None, typer.Option("--junit", metavar="FILE.xml", help="JUnit XML: a testsuite per test.")
    ] = None,
    summary: Annotated[
        Path | None,
        typer.Option("--summary", metavar="FILE.md", help="Append a Markdown summary (e.g. $GITHUB_STEP_SUMMARY)."),
    ] = None,
    gradescope: Annotated[
        Path | None,
        typer.Option("--gradescope", metavar="results.json", help="Gradescope's autograder results (one target)."),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", metavar="grades.csv", help="One row per target: scores, criteria, failures' reasons."),
    ] = None,
    table: Annotated[
        Path | None,
        typer.Option(
            "--table",
            metavar="FILE",
            help="The episodes' table, kept for --resume (default: OUT.episodes.csv beside --out, else none kept).",
        ),
    ] = None,
    json_out: JsonOption = False,
    python: Annotated[
        str | None,
        typer.Option(
            "--python",
            metavar="PATH",
            help="Run ROS nodes under this interpreter (ros.python): e.g. a wrapper starting Python as another user.",
        ),
    ] = None,
    record_failures: RecordFailuresOption = None,
    workers: Annotated[
        int | None,
        typer.Option("--workers", min=1, metavar="N", help="Worker processes (default: the CPU count)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue an interrupted grade: run only missing episodes.")
    ] = False,
    backend: BackendOption = Backend.local,
    address: AddressOption = None,
    quiet: ProgressOption = False,
) -> int:
    """Grade controllers or ROS nodes by a rubric: seeded episodes on the sweep engine, each criterion judged with
    its confidence interval, the same verdict on any machine.

    mailsim grade is not a sandbox: a submission's code runs with your rights. Grade untrusted submissions one
    container each (docs/grading.md).

    Exit 0 when every criterion passes, 1 when one fails, 2 for a bad rubric or target, 3 when the grader itself
    crashed; 130 on Ctrl-C and 143 on SIGTERM (then --resume finishes it, given --out or --table).
    """
    from mailsim.cli.logs import event_line
    from mailsim.files import check_output
    from mailsim.grade import grade as run_grade
    from mailsim.sweep import SweepInterrupted, WorkerDied

    if gradescope is not None and len(targets) > 1:
        raise UsageError(
            f"{param('gradescope')} {gradescope}: grades one submission (Gradescope runs one container per "
            f"submission); got {len(targets)} targets"
        )
    for path, suffixes, flag in ((junit, (".xml",), "--junit"), (gradescope, (".json",), "--gradescope"),
                                 (out, (".csv",), "--out")):  # fmt: skip
        if path is not None:
            check_output(path, suffixes, flag)
    if summary is not None and not summary.parent.is_dir():  # any name: $GITHUB_STEP_SUMMARY has no suffix
        raise OutputError(f"--summary {summary}: no such folder {str(summary.parent)!r}")
    if table is None and out is not None:
        table = out.with_name(out.stem + ".episodes.csv")
    from mailsim.cli.sweep import _ProgressBar

    bar = _ProgressBar(table or Path("the grade"), enabled=not quiet, label="grade")
    try:
        quiet_stdout = redirect_stdout(sys.stderr) if json_out else nullcontext()
        with sigterm_as_interrupt() as stopped_by, quiet_stdout:
            result = run_grade(
                targets,
                rubric=rubric,
                hidden=hidden,
                seed=seed,
                seed_file=seed_file,
                episodes=episodes,
                only=test or (),
                table=table,
                resume=resume,
                backend=backend.value,
                workers=workers,
                address=address,
                python=python,
                record_failures=record_failures,
                log_line=event_line if record_failures is not None else None,
                progress=bar,
            )
    except SweepInterrupted as stop:
        bar.close()
        how = "run the same command with --resume to finish it" if table is not None else "no table was kept"
        err(f"mailsim: interrupted: {stop.done} of {stop.total} episodes were run; {how}")
        return 128 + stopped_by[0] if stopped_by else 130
    except WorkerDied as exc:
        bar.close()
        err(f"mailsim: error: {cli_message(exc)} (exit status 3)")
        return 3
    finally:
        bar.close()
    _write(result, junit=junit, summary=summary, gradescope=gradescope, out=out)
    if json_out:
        from mailsim.grade.report import to_json

        print_json(to_json(result))
    else:
        from mailsim.grade.report import terminal_lines

        print("\n".join(terminal_lines(result)))
    kept = f"; the episodes are in {result.table}" if result.table is not None else ""
    if record_failures is not None:
        kept += f"; each episode run now that did not succeed is recorded in {record_failures}/cellC-seedS/"
    err(f"mailsim: graded {result.episodes} episodes in {result.wall_time_s:.1f} s{kept}")
    return 0 if result.passed else 1


def _write(
    result: "GradeResult", *, junit: Path | None, summary: Path | None, gradescope: Path | None, out: Path | None
) -> None:
    import json

    from mailsim.files import save_atomic
    from mailsim.grade import report

    def text(path: Path, content: str, flag: str) -> None:
        save_atomic(path, lambda tmp: tmp.write_text(content, encoding="utf-8"), flag)

    if junit is not None:
        text(junit, report.junit_xml(result), "--junit")
    if gradescope is not None:
        text(gradescope, json.dumps(report.gradescope(result), indent=2) + "\n", "--gradescope")
    if out is not None:
        text(out, report.grades_csv(result), "--out")
    if summary is not None:  # appended, as $GITHUB_STEP_SUMMARY is written
        try:
            with summary.open("a", encoding="utf-8") as f:
                f.write(report.markdown(result))
        except OSError as exc:
            raise OutputError(f"--summary {summary}: cannot write it: {exc.strerror or exc}") from None


def register(app: typer.Typer) -> None:
    app.command("grade")(grade)
