"""A recording written as a ROS bag with rosbags: a ROS 2 bag directory (MCAP) or a ROS 1 bag.

``NAME.mcap`` gives the ROS 2 bag directory ``NAME/``, holding ``NAME.mcap`` and its ``metadata.yaml``
(rosbag2 version 9, Jazzy's); ``NAME.bag`` gives a ROS 1 bag (format 2.0, uncompressed). Either is written
beside its place and moved there once complete, so a failure leaves nothing under the name asked for; a
directory is replaced only when it holds nothing but an earlier recording.
"""

from __future__ import annotations

import contextlib
import gc
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

from mailsim.errors import OutputError
from mailsim.frozen import frozen
from mailsim.record import bag_path
from mailsim.record.observe import Recording
from mailsim.record.store import Store
from mailsim.record.topics import Topic, messages

__all__ = ["Written", "write_bag"]

INFINITE = QosTime(9223372036, 854775807)
"""rmw's infinite duration, as rosbag2 records it"""
LATCHED = Qos(
    QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
    INFINITE, INFINITE, QosLiveliness.AUTOMATIC, INFINITE, False,
)  # fmt: skip
"""what a latched topic's publisher offers: ``ros2 bag play`` then publishes it so, for late subscribers too"""
CALLER = "/mailsim"


@frozen
class Written:
    """What :func:`write_bag` wrote."""

    path: Path
    """the bag: the ROS 2 bag's directory, or the ROS 1 bag's file"""
    bytes: int
    messages: int
    topics: int
    left_out: tuple[str, ...]
    """a line for each kind of message left out (a type the ROS lacks, a second type on one topic)"""


def write_bag(recording: Recording, path: Path, what: str = "") -> Written:
    """Write ``recording`` to ``path``: a ``.mcap`` (a ROS 2 bag directory) or a ``.bag`` (a ROS 1 bag).

    Raises:
        OutputError: the bag cannot be written there (``what`` names the option it came from).
    """
    ros2 = path.suffix.lower() == ".mcap"
    with _collector_paused():  # tens of thousands of messages, none in a cycle: freed as they go
        return _write(recording, path, what, ros2)


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    collecting = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if collecting:
            gc.enable()


_STORES: dict[bool, Store] = {}
"""each ROS's store, made once: its serialisers are generated for each type when first used"""


def _store(ros2: bool) -> Store:
    store = _STORES.get(ros2)
    if store is None:
        store = _STORES[ros2] = Store(ros2)
    return store


def _write(recording: Recording, path: Path, what: str, ros2: bool) -> Written:
    store = _store(ros2)
    topics, stream, left_out = messages(recording, store)
    final = bag_path(path)
    folder = final.parent if str(final.parent) else Path(".")
    name = f"{what} {path}" if what else str(path)
    try:
        scratch = Path(tempfile.mkdtemp(prefix=f".{final.name}.", dir=folder))
    except OSError as exc:
        raise OutputError(f"{name}: cannot write: {exc.strerror or exc}") from None
    try:
        made = scratch / final.name
        (_write_ros2 if ros2 else _write_ros1)(made, store, topics, stream)
        size = sum(f.stat().st_size for f in made.iterdir()) if ros2 else made.stat().st_size
        for file in made.iterdir() if ros2 else [made]:
            with file.open("rb") as f:
                os.fsync(f.fileno())
        _replace(made, final)
    except OSError as exc:
        raise OutputError(f"{name}: cannot write: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return Written(final, size, len(stream), len(topics), tuple(left_out))


def _write_ros2(path: Path, store: Store, topics: list[Topic], stream: list[Any]) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer

    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connections = {
            t.name: (
                writer.add_connection(
                    t.name, t.type, typestore=store.types, offered_qos_profiles=[LATCHED] if t.latched else []
                ),
                t.type,
            )
            for t in topics
        }
        for t_ns, topic, message in stream:
            connection, type_name = connections[topic]
            writer.write(connection, t_ns, message if type(message) is bytes else store.serialize(type_name, message))


def _write_ros1(path: Path, store: Store, topics: list[Topic], stream: list[Any]) -> None:
    from rosbags.rosbag1 import Writer

    with Writer(path) as writer:
        connections = {
            t.name: (
                writer.add_connection(
                    t.name, t.type, typestore=store.types, callerid=CALLER, latching=1 if t.latched else None
                ),
                t.type,
            )
            for t in topics
        }
        for t_ns, topic, message in stream:
            connection, type_name = connections[topic]
            writer.write(connection, t_ns, message if type(message) is bytes else store.serialize(type_name, message))


def _replace(made: Path, final: Path) -> None:
    """Move ``made`` to ``final``; an earlier recording there (see :func:`mailsim.record.check_record`) goes."""
    if not made.is_dir() or not final.exists():
        os.replace(made, final)
        return
    old = made.with_name(made.name + ".old")
    os.rename(final, old)
    try:
        os.rename(made, final)
    except OSError:
        with contextlib.suppress(OSError):
            os.rename(old, final)
        raise
    shutil.rmtree(old, ignore_errors=True)
