"""Files that are not maps: devices, FIFOs, folders and huge files get one line and exit 2, unread."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from support import GALBRAITH, CliResult

import mailsim.source
from mailsim.errors import MapError
from mailsim.source import MAX_BYTES, load_yaml

Cli = Callable[..., CliResult]

needs_fifo = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no named pipes on this platform")
needs_dev_zero = pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero")


def _mailsim(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    """The real command in a child process, with a timeout: a read that never ends fails the test, not CI."""
    return subprocess.run(
        [sys.executable, "-m", "mailsim", *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=60
    )


@needs_dev_zero
def test_a_device_as_the_map_is_refused_at_once(tmp_path: Path) -> None:
    done = _mailsim("run", "--map", "/dev/zero", "--deliver", "7", "9", "0", cwd=tmp_path)
    assert (done.returncode, done.stdout) == (2, "")
    assert (
        done.stderr == "mailsim: error: /dev/zero: not a regular file; got a character device, expected a YAML file\n"
    )


@needs_fifo
def test_a_fifo_as_the_map_or_noise_file_is_refused_without_waiting_for_a_writer(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    expected = f"mailsim: error: {fifo}: not a regular file; got a named pipe (FIFO), expected a YAML file\n"
    done = _mailsim("maps", "check", fifo, cwd=tmp_path)
    assert (done.returncode, done.stderr) == (2, expected)
    done = _mailsim("run", "--map", GALBRAITH, "--deliver", "7", "--noise", fifo, cwd=tmp_path)
    assert (done.returncode, done.stderr) == (2, expected)


def test_a_huge_file_is_refused_before_it_is_read(cli: Cli, tmp_path: Path) -> None:
    huge = tmp_path / "huge.yaml"
    with huge.open("wb") as f:
        f.truncate(MAX_BYTES + 1)  # sparse: nothing is written, and nothing should be read
    expected = (
        f"mailsim: error: {huge}: too large for a map or config file; got 4,194,305 bytes, "
        "expected at most 4,194,304 (4 MiB)\n"
    )
    for args in (("run", "--map", huge, "--deliver", "0"), ("config", "--noise", huge), ("maps", "check", huge)):
        result = cli(*args)
        assert (result.code, result.out, result.err) == (2, "", expected), args


def test_a_file_of_the_largest_size_is_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(mailsim.source, "MAX_BYTES", 10)
    path = tmp_path / "ten.yaml"
    path.write_bytes(b"a: 1234567")
    assert load_yaml(path).data == {"a": 1234567}
    path.write_bytes(b"a: 12345678")
    with pytest.raises(MapError, match="got 11 bytes, expected at most 10"):
        load_yaml(path)


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="no /proc")
def test_a_file_larger_than_its_stat_says_is_cut_off_at_the_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    # /proc files say they are empty and are not: only the bounded read can catch them.
    assert os.stat("/proc/self/maps").st_size == 0
    monkeypatch.setattr(mailsim.source, "MAX_BYTES", 100)
    with pytest.raises(MapError) as info:
        load_yaml("/proc/self/maps")
    assert str(info.value) == (
        "/proc/self/maps: too large for a map or config file; got more than 100 bytes, expected at most 100"
    )


def test_a_folder_is_refused_as_before(cli: Cli, tmp_path: Path) -> None:
    result = cli("maps", "check", tmp_path)
    assert (result.code, result.err) == (2, f"mailsim: error: {tmp_path}: is a directory, expected a YAML file\n")
