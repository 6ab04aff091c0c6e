"""A node's process driven alone, as mailsim's bridge drives it, with no simulation: a test sends it messages at
chosen times and reads what it did. It runs in milliseconds, so a client library's rules can be tested one
message at a time."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from mailsim.ros.launch import NodeRun
from mailsim.ros.process import NodeProcess
from mailsim.ros.sim._mailsim_ros.protocol import Log, Op, Print, Reply


def line(idx: int) -> list[Any]:
    """A ROS 2 ``line_idx`` message as mailsim routes it."""
    return ["/line_idx", "std_msgs/msg/UInt32", {"_t": "std_msgs/msg/UInt32", "data": idx}]


class NodeAlone:
    """The node file at ``path``, started with ``args``, waiting for mailsim's first command."""

    def __init__(self, path: Path, args: list[str] | None = None, seed: int = 0) -> None:
        self.path = path.resolve()
        self.proc = NodeProcess(NodeRun.file(path, list(args or ())), sys.executable, 5.0, 0.02, seed, ahead=False)
        self.replies = [self.proc.receive()]

    def advance(self, now: float, until: float | None = None, msgs: list[list[Any]] | None = None) -> Reply:
        """Set the node's clock to ``now``, hand it ``msgs``, and let it run until ``until`` (``now``)."""
        reply = self.proc.send(Op.ADVANCE, now=now, until=now if until is None else until, msgs=msgs or [])
        self.replies.append(reply)
        return reply

    def signal(self, until: float) -> Reply:
        """SIGINT, as mailsim delivers it at the end of an episode; the node may run until ``until``."""
        reply = self.proc.send(Op.SIGNAL, until=until)
        self.replies.append(reply)
        return reply

    def lines(self) -> list[tuple[float, str]]:
        """What the node logged and printed, with the simulated time of each: the text after a log line's
        stamps (``[INFO] [...] [node]: `` cut off), or a printed line as it is."""
        found = []
        for reply in self.replies:
            for record in reply.out:
                if isinstance(record, Log):
                    found.append((round(record.t, 6), record.line.split("]: ", 1)[1]))
                elif isinstance(record, Print):
                    found.append((round(record.t, 6), record.text))
        return found

    def close(self) -> None:
        self.proc.close()
