"""What the command line loads before it does any work: help, the version, completion and argument
errors load no numeric library (numpy, pymunk, Pillow), each counted in a fresh process."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

HEAVY = {"numpy", "pymunk", "PIL", "matplotlib", "scipy"}
"""Libraries only an episode, a picture or a plot needs."""

# A fresh interpreter runs the command line as the console script does, then reports to stderr, after
# whatever the command printed, which of the heavy libraries it had loaded and how many modules in all.
PROBE = """\
import json, sys
from mailsim.cli import main
try:
    status = main(sys.argv[1:])
except SystemExit as exc:  # completion ends the process, as it does in a shell
    status = exc.code
loaded = sorted({m.split(".")[0] for m in sys.modules} & set(json.loads(sys.stdin.read())))
print("\\nPROBE " + json.dumps({"status": status, "heavy": loaded, "modules": len(sys.modules)}), file=sys.stderr)
"""


def probe(args: list[str], env: dict[str, str] | None = None) -> tuple[dict[str, object], str, str]:
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, *args],
        input=json.dumps(sorted(HEAVY)),
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        check=False,
    )
    err, _, report = proc.stderr.rpartition("\nPROBE ")
    assert report, proc.stderr
    return json.loads(report), proc.stdout, err


HELP = [
    ["--help"],
    ["run", "--help"],
    ["ros", "--help"],
    ["localize", "--help"],
    ["maps", "--help"],
    ["maps", "check", "--help"],
    ["maps", "list", "--help"],
    ["maps", "new", "--help"],
    ["render", "--help"],
    ["config", "--help"],
    ["sweep", "--help"],
]


@pytest.mark.parametrize("args", HELP, ids=[" ".join(a) for a in HELP])
def test_help_loads_no_numeric_library(args: list[str]) -> None:
    report, out, _ = probe(args)
    assert report["status"] == 0
    assert "Usage: mailsim" in out  # the help was shown: the probe saw the whole command
    assert report["heavy"] == []


def test_the_version_loads_no_numeric_library() -> None:
    report, out, _ = probe(["--version"])
    assert (report["status"], report["heavy"]) == (0, [])
    assert out.startswith("mailsim ")


ERRORS = [
    ["run", "--bogus"],
    ["run", "--map", "galbraith"],  # --deliver missing
    ["sweep", "--map", "galbraith", "--deliver", "7", "--episodes", "many", "--out", "t.csv"],
    ["localize", "--map", "galbraith", "--json"],  # no observation
    ["maps", "new", "--offices", "x"],
    ["bogus"],
]


@pytest.mark.parametrize("args", ERRORS, ids=[" ".join(a) for a in ERRORS])
def test_an_argument_error_loads_no_numeric_library(args: list[str]) -> None:
    report, _, err = probe(args)
    assert report["status"] == 2
    assert "error:" in err  # the one line of a usage error
    assert report["heavy"] == []


COMPLETIONS = {
    "a command": "mailsim ru",
    "an option": "mailsim sweep --ep",
    "a map name": "mailsim run --map gal",
    "a config key": "mailsim run --set camera.rgb",
}


@pytest.mark.parametrize("words", COMPLETIONS.values(), ids=list(COMPLETIONS))
def test_completion_loads_no_numeric_library(words: str) -> None:
    env = {"_MAILSIM_COMPLETE": "complete_bash", "COMP_WORDS": words, "COMP_CWORD": str(len(words.split(" ")) - 1)}
    report, out, _ = probe([], env)
    assert report["status"] == 0
    assert out.strip()  # something was offered
    assert report["heavy"] == []


def test_the_probe_sees_a_numeric_library_a_command_loads() -> None:
    # The same probe on a command that runs an episode: numpy and pymunk are counted there.
    report, _, _ = probe(["run", "--map", "galbraith", "--deliver", "7", "--seed", "1", "--max-time", "1", "-q"])
    assert {"numpy", "pymunk"} <= set(report["heavy"])  # type: ignore[arg-type]
