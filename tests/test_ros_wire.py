"""The pipe between mailsim and a node's process: frames read alike by both ends under any Python 3.8 or newer,
each value arriving as JSON would bring it, and a pipe that breaks mid-frame seen as gone."""

from __future__ import annotations

import glob
import json
import marshal
import os
import shutil
import struct
import subprocess
import sys
import threading
from typing import Any

import numpy as np
import pytest

from mailsim.ros.sim import PATH as SIM_PATH
from mailsim.ros.sim._mailsim_ros import message
from mailsim.ros.sim._mailsim_ros.protocol import Channel, State, as_json

SAMPLE: dict[str, Any] = {
    "op": "advance",
    "now": 0.14,
    "zero": -0.0,
    "special": [float("inf"), -float("inf")],
    "floats": [0.1, 1 / 3, 5e-324, 1.7976931348623157e308, 1600000006.64, 222.51223356415048],
    "ints": [0, -1, 2**31 - 1, 2**31, -(2**31) - 1, 2**63, -(2**63) - 1, 10**40, 1_600_000_000_000_000_000],
    "others": [True, False, None],
    "strings": ["", "é", "日本", "\U0001f600", "\ud800", "x" * 70_000, "a\nb\x00"],
    "nested": [[[]], {}, {"": {"k": [1, {"z": None}]}}],
    "msgs": [["/camera_rgb", "std_msgs/String", {"_t": "std_msgs/String", "data": "r:222.5, g:1.0, b:2.0"}]],
}

SHAPE = """
import struct
def shape(v):
    if isinstance(v, float):
        return ["float", struct.pack("<d", v).hex()]
    if v is None or isinstance(v, bool):
        return [repr(v)]
    if isinstance(v, int):
        return ["int", str(v)]
    if isinstance(v, str):
        return ["str", v.encode("utf-8", "surrogatepass").hex()]
    if isinstance(v, list):
        return ["list", [shape(x) for x in v]]
    if isinstance(v, dict):
        return ["dict", [[shape(k), shape(x)] for k, x in v.items()]]
    return [type(v).__name__]
"""
"""Every value's type and bits, in words any Python 3 can print: a float by its 8 bytes, a string by its code points."""

_space: dict[str, Any] = {}
exec(SHAPE, _space)
shape = _space["shape"]

ECHO = (
    SHAPE
    + """
import sys
from _mailsim_ros.protocol import Channel
channel = Channel(0, 1)
value = channel.read()
channel.write([shape(value), value, list(sys.version_info[:2])])
"""
)
"""A node's process in miniature: it reads one frame and answers with what it read, in both forms."""


def _interpreters() -> list[str]:
    """The Python 3.8 and newer interpreters this machine has (always this one), one of each version."""
    found = [sys.executable]
    found += filter(None, (shutil.which(f"python3.{minor}") for minor in range(8, 16)))
    root = os.environ.get("PYENV_ROOT") or os.path.expanduser("~/.pyenv")
    found += sorted(glob.glob(os.path.join(root, "versions", "3.*", "bin", "python3")))
    versions: dict[str, str] = {}
    for python in found:
        try:
            done = subprocess.run([python, "-c", "import sys; print(sys.version_info >= (3, 8), sys.version[:5])"],
                                  capture_output=True, text=True, timeout=30)  # fmt: skip
        except (OSError, subprocess.TimeoutExpired):
            continue
        ok, _, version = done.stdout.strip().partition(" ")
        if done.returncode == 0 and ok == "True":
            versions.setdefault(version.rstrip("."), python)
    return list(versions.values())


def _through(value: Any) -> Any:
    """``value`` sent over a pipe and read at its other end (written by a thread: a frame may exceed the pipe's
    buffer)."""
    r, w = os.pipe()
    writer = threading.Thread(target=Channel(-1, w).write, args=(value,))
    writer.start()
    try:
        return Channel(r, -1).read(timeout=30)
    finally:
        writer.join()
        os.close(r)
        os.close(w)


@pytest.mark.parametrize("python", _interpreters())
def test_both_ends_read_each_other_s_frames_to_the_bit_under_any_interpreter(python: str) -> None:
    to_child, w = os.pipe()
    r, from_child = os.pipe()
    env = {**os.environ, "PYTHONPATH": str(SIM_PATH)}
    child = subprocess.Popen([python, "-c", ECHO], stdin=to_child, stdout=from_child, env=env)
    os.close(to_child)
    os.close(from_child)
    channel = Channel(r, w)
    try:
        assert channel.write(SAMPLE)
        read_there, echoed, version = channel.read(timeout=60)
    finally:
        os.close(w)
        child.wait(timeout=60)
        os.close(r)
    assert read_there == shape(SAMPLE)  # the child read the parent's frame exactly
    assert shape(echoed) == shape(SAMPLE)  # and the parent the child's
    assert version >= [3, 8]


def test_a_value_arrives_as_json_brings_it() -> None:
    nan = struct.unpack("<d", bytes.fromhex("000000000000f8ff"))[0]  # the NaN numpy's 0 / 0 makes (sign set)
    values: list[Any] = [
        SAMPLE,
        {"state": State.RUNNING, "level": [1, np.float64(0.1)]},  # a string enum, numpy's float: JSON's fallback
        {"nan": [float("nan")]},
    ]
    for value in values:
        assert shape(_through(value)) == shape(json.loads(json.dumps(value)))
    assert struct.pack("<d", _through({"nan": nan})["nan"]) == struct.pack("<d", nan)  # its 8 bytes, as ROS's


def test_a_field_of_no_message_type_is_sent_as_json_brings_it() -> None:
    assert as_json({1: (2, 3), "s": State.EXITED}) == {"1": [2, 3], "s": "exited"}
    String = message.get("std_msgs/String")
    assert message.to_wire(String(data={1: (2, 3)})) == {"_t": "std_msgs/String", "data": {"1": [2, 3]}}
    with pytest.raises(TypeError, match="set is not JSON serializable"):
        message.to_wire(String(data={1, 2}))


def test_frames_split_or_run_together_arrive_whole_and_in_order() -> None:
    r, w = os.pipe()
    ours, theirs = Channel(-1, w), Channel(r, -1)
    frames = [{"i": i, "text": "x" * (i * 9_000)} for i in range(4)]
    for frame in frames[:3]:
        ours.write(frame)
    assert [theirs.read(timeout=5) for _ in range(3)] == frames[:3]
    # half a frame: no value yet, and none lost once the rest comes
    data = b"m" + marshal.dumps(frames[3], 2)
    whole = len(data).to_bytes(4, "little") + data
    for cut in (2, 1000):
        os.write(w, whole[:cut])
        with pytest.raises(TimeoutError):
            theirs.read(timeout=0.05)
        os.write(w, whole[cut:])
        assert theirs.read(timeout=5) == frames[3]
    os.close(r)
    os.close(w)


@pytest.mark.parametrize("cut", [0, 3, 9])
def test_a_pipe_that_ends_mid_frame_is_the_other_end_gone(cut: int) -> None:
    r, w = os.pipe()
    os.write(w, ((100).to_bytes(4, "little") + b"m" * 96)[:cut])
    os.close(w)
    channel = Channel(r, -1)
    with pytest.raises(EOFError):
        channel.read(timeout=5)
    os.close(r)
    r, w = os.pipe()
    os.close(r)
    assert Channel(-1, w).write({"op": "quit"}) is False  # nobody reads: gone, not an error
    os.close(w)
