"""A grade's reports: the terminal's table, JUnit XML, a Markdown summary, Gradescope's results, JSON and a CSV of
grades. Each is a pure function of the :class:`~mailsim.grade.GradeResult`, and none holds a wall time, a
host name or the date: the same grade gives the same bytes on any machine.
"""

from __future__ import annotations

import csv
import io
import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING, Any

from mailsim.grade.rubric import Beats

if TYPE_CHECKING:
    from mailsim.grade import GradeResult, TargetGrade, TestGrade
    from mailsim.grade.verdict import CriterionResult

__all__ = ["failure_text", "grades_csv", "gradescope", "junit_xml", "markdown", "terminal_lines", "to_json"]

SHOWN = 3
"""Failing episodes the terminal shows of each criterion (every report file shows them all)."""


def _points(x: float) -> str:
    return f"{x:.4g}"


def failure_text(test: TestGrade, result: CriterionResult, limit: int | None = None) -> str:
    """The criterion's figures, then each episode that counts against it: its seed, its reason and the command
    that replays it; at most ``limit`` of them."""
    lines = [result.summary]
    failures = result.failures if limit is None else result.failures[:limit]
    for failure in failures:
        lines.append(f"episode {failure.episode}, seed {failure.seed}: {failure.reason}")
        lines.append(f"  replay: {test.replays[failure.seed]}")
    if limit is not None and len(result.failures) > limit:
        lines.append(f"... and {len(result.failures) - limit} more (every one is in --junit, --json and the table)")
    return "\n".join(lines)


def terminal_lines(result: GradeResult) -> list[str]:
    """What ``mailsim grade`` prints: each target's tests and criteria, then one line of grades per target."""
    lines: list[str] = []
    for target in result.grades:
        lines.append(f"{target.target.name}: {_points(target.score)}/{_points(target.max_score)}")
        for test in target.tests:
            spec = test.spec
            lines.append(f"  {spec.name} ({test.episodes} episodes, weight {_points(spec.weight)})")
            for criterion in test.criteria:
                mark = "pass" if criterion.passed else "FAIL"
                lines.append(f"    {mark}  {criterion.criterion.describe()}: {criterion.summary}")
                if not criterion.passed:
                    for extra in failure_text(test, criterion, SHOWN).splitlines()[1:]:
                        lines.append(f"          {extra}")
    if len(result.grades) > 1:
        lines += ["", *grades_table(result)]
    return lines


def grades_table(result: GradeResult) -> list[str]:
    """One line per target: its score and each test's."""
    names = [t.spec.name for t in result.grades[0].tests]
    head = ["target", "score", *names]
    body = [
        [g.target.name, f"{_points(g.score)}/{_points(g.max_score)}", *(_test_cell(t) for t in g.tests)]
        for g in result.grades
    ]
    widths = [max(len(row[i]) for row in [head, *body]) for i in range(len(head))]
    return ["  ".join(f"{v:<{w}}" if i == 0 else f"{v:>{w}}" for i, (v, w) in enumerate(zip(row, widths, strict=True)))
            for row in [head, *body]]  # fmt: skip


def _test_cell(test: TestGrade) -> str:
    success = next((c for c in test.criteria if "successes" in c.figures), None)
    rate = f" {success.figures['successes']}/{success.figures['episodes']}" if success is not None else ""
    return f"{_points(test.score)}/{_points(test.max_score)}{rate}"


def _suite_name(target: TargetGrade, test: TestGrade, many: bool) -> str:
    return f"{target.target.name}: {test.spec.name}" if many else test.spec.name


def junit_xml(result: GradeResult) -> str:
    """JUnit XML: one testsuite per target's test, each criterion a testcase; a failed criterion's failure holds
    its figures (k/n, the interval), every episode that counts against it and the command that replays each."""
    many = len(result.grades) > 1
    cases = sum(len(t.criteria) for g in result.grades for t in g.tests)
    failed = sum(1 for g in result.grades for t in g.tests for c in t.criteria if not c.passed)
    root = ET.Element("testsuites", name="mailsim grade", tests=str(cases), failures=str(failed), errors="0")
    for target in result.grades:
        for test in target.tests:
            name = _suite_name(target, test, many)
            suite = ET.SubElement(
                root,
                "testsuite",
                name=name,
                tests=str(len(test.criteria)),
                failures=str(sum(1 for c in test.criteria if not c.passed)),
                errors="0",
                skipped="0",
            )
            props = ET.SubElement(suite, "properties")
            spec = test.spec
            for key, value in (
                ("target", target.target.name),
                ("map", spec.map),
                ("episodes", str(test.episodes)),
                ("weight", _points(spec.weight)),
                ("score", _points(test.score)),
            ):
                ET.SubElement(props, "property", name=key, value=value)
            for criterion in test.criteria:
                case = ET.SubElement(suite, "testcase", name=criterion.criterion.describe(), classname=name)
                if not criterion.passed:
                    failure = ET.SubElement(case, "failure", type="criterion", message=criterion.summary)
                    failure.text = failure_text(test, criterion)
                else:
                    ET.SubElement(case, "system-out").text = criterion.summary
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def markdown(result: GradeResult) -> str:
    """A Markdown summary for ``$GITHUB_STEP_SUMMARY``: a table of every criterion, then the failing episodes."""
    out = []
    for target in result.grades:
        mark = "passed" if target.passed else "failed"
        out.append(
            f"### mailsim grade: `{target.target.name}` {mark}, {_points(target.score)}/{_points(target.max_score)}\n"
        )
        out.append("| test | criterion | result | figures |")
        out.append("|---|---|---|---|")
        for test in target.tests:
            for criterion in test.criteria:
                verdict = "✅ pass" if criterion.passed else "❌ fail"
                out.append(
                    f"| {_md(test.spec.name)} | {_md(criterion.criterion.describe())} | {verdict} | "
                    f"{_md(criterion.summary)} |"
                )
        failing = [(t, c) for t in target.tests for c in t.criteria if not c.passed]
        if failing:
            out.append("\n<details><summary>Failing episodes and how to replay each</summary>\n")
            for test, criterion in failing:
                out.append(f"**{_md(test.spec.name)}: {_md(criterion.criterion.describe())}**\n")
                out.append("```")
                out.append(failure_text(test, criterion, 10))
                out.append("```")
            out.append("\n</details>")
        out.append("")
    return "\n".join(out) + "\n"


def _md(text: str) -> str:
    return text.replace("|", "\\|")


def gradescope(result: GradeResult) -> dict[str, Any]:
    """Gradescope's autograder results: the score, and one test per criterion (its share of the test's weight),
    each with its output and the test's visibility."""
    (target,) = result.grades  # Gradescope grades one submission per container
    tests = []
    for test in target.tests:
        for number, criterion in enumerate(test.criteria, start=1):
            text = failure_text(test, criterion) if not criterion.passed else criterion.summary
            tests.append(
                {
                    "name": f"{test.spec.name}: {criterion.criterion.describe()}",
                    "number": f"{test.index + 1}.{number}",
                    "score": round(test.share if criterion.passed else 0.0, 6),
                    "max_score": round(test.share, 6),
                    "status": "passed" if criterion.passed else "failed",
                    "output": text,
                    "visibility": test.spec.visibility,
                    "tags": [test.spec.name],
                }
            )
    return {
        "score": round(target.score, 6),
        "output": f"mailsim grade: {_points(target.score)}/{_points(target.max_score)} by {result.rubric.source}",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }


def to_json(result: GradeResult) -> dict[str, Any]:
    """The ``mailsim grade --json`` object."""
    return {
        "rubric": result.rubric.source,
        "seed": result.seed,
        "passed": result.passed,
        "episodes": result.episodes,
        "ran": result.ran,
        "resumed": result.resumed,
        "table": None if result.table is None else str(result.table),
        "targets": [
            {
                "target": g.target.name,
                "score": g.score,
                "max_score": g.max_score,
                "passed": g.passed,
                "tests": [
                    {
                        "test": t.spec.name,
                        "map": t.spec.map,
                        "episodes": t.episodes,
                        "weight": t.spec.weight,
                        "score": t.score,
                        "passed": t.passed,
                        "criteria": [
                            {
                                "criterion": c.criterion.describe(),
                                "passed": c.passed,
                                "summary": c.summary,
                                **({"baseline": c.criterion.baseline} if isinstance(c.criterion, Beats) else {}),
                                "figures": dict(c.figures),
                                "failures": [
                                    {
                                        "episode": f.episode,
                                        "seed": f.seed,
                                        "reason": f.reason,
                                        "replay": t.replays[f.seed],
                                    }
                                    for f in c.failures
                                ],
                            }
                            for c in t.criteria
                        ],
                    }
                    for t in g.tests
                ],
            }
            for g in result.grades
        ],
    }


def grades_csv(result: GradeResult) -> str:
    """One row per target: its score, each test's score, each criterion's pass or fail, and each failed
    criterion's failing episodes with their reasons."""
    first = result.grades[0].tests
    head = ["target", "score", "max_score", "passed"]
    for test in first:
        head.append(f"{test.spec.name}: score")
        head += [f"{test.spec.name}: {c.criterion.describe()}" for c in test.criteria]
    head.append("failures")
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(head)
    for grade in result.grades:
        row: list[str] = [grade.target.name, _points(grade.score), _points(grade.max_score), str(grade.passed).lower()]
        reasons = []
        for test in grade.tests:
            row.append(_points(test.score))
            row += ["pass" if c.passed else "fail" for c in test.criteria]
            for criterion in test.criteria:
                if not criterion.passed:
                    seen: dict[str, list[int]] = {}
                    for failure in criterion.failures:
                        seen.setdefault(failure.reason, []).append(failure.seed)
                    for why, seeds in seen.items():
                        reasons.append(f"{test.spec.name}: {why} (seeds {' '.join(map(str, seeds))})")
        row.append("; ".join(dict.fromkeys(reasons)))
        writer.writerow(row)
    return buf.getvalue()
