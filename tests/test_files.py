"""Output files: SIGTERM (raised as Ctrl-C's KeyboardInterrupt is) at any moment leaves no file of mailsim's behind."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from mailsim.cli.common import Terminated, sigterm_as_interrupt
from mailsim.files import check_output, save_atomic


def sigterm_as_the_file_is_made(monkeypatch: pytest.MonkeyPatch) -> None:
    """SIGTERM arrives the moment mkstemp's ``os.open`` has made the file, inside mkstemp: before its name is known to
    anyone but mkstemp."""
    real_open = os.open

    def open_and_signal(path: str, flags: int, *args: int, **kwargs: int) -> int:
        fd = real_open(path, flags, *args, **kwargs)
        if flags & os.O_EXCL:  # mkstemp's, not another open's
            os.kill(os.getpid(), signal.SIGTERM)
        return fd

    monkeypatch.setattr(os, "open", open_and_signal)


def test_sigterm_while_the_folder_is_probed_leaves_no_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sigterm_as_the_file_is_made(monkeypatch)
    with pytest.raises(Terminated), sigterm_as_interrupt():
        check_output(tmp_path / "run.gif", [".gif"])
    assert list(tmp_path.iterdir()) == []


def test_sigterm_before_the_picture_is_written_leaves_no_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sigterm_as_the_file_is_made(monkeypatch)
    with pytest.raises(Terminated), sigterm_as_interrupt():
        save_atomic(tmp_path / "run.gif", lambda tmp: tmp.write_bytes(b"GIF89a"))
    assert list(tmp_path.iterdir()) == []


def test_sigterm_while_the_picture_is_written_leaves_no_file(tmp_path: Path) -> None:
    def write(tmp: Path) -> None:
        tmp.write_bytes(b"GIF8")
        os.kill(os.getpid(), signal.SIGTERM)
        tmp.write_bytes(b"GIF89a")

    with pytest.raises(Terminated), sigterm_as_interrupt():
        save_atomic(tmp_path / "run.gif", write)
    assert list(tmp_path.iterdir()) == []


def test_a_picture_written_whole_is_there_with_a_plain_file_s_mode(tmp_path: Path) -> None:
    save_atomic(tmp_path / "run.gif", lambda tmp: tmp.write_bytes(b"GIF89a"))
    assert [p.name for p in tmp_path.iterdir()] == ["run.gif"]
    assert (tmp_path / "run.gif").read_bytes() == b"GIF89a"
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "run.gif").stat().st_mode & 0o777 == 0o666 & ~mask
