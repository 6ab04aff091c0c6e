"""Messages packed straight into the bytes a bag holds: for the topics of every frame, thousands of messages alike.

The messages of one frame topic differ from each other only in a few numbers: a stamp, a pose, a colour, the
trail's points. :class:`Packer` walks the message type's definition in the typestore once, over a sample
message, and keeps the sample's wire bytes (CDR, little-endian, for ROS 2; ROS 1's serialisation) as the
constant runs between the fields that vary, with a :class:`struct.Struct` for each of those fields. A message
is then those runs joined with its own values packed in between: the bytes rosbags' serialiser gives for the
same message (tested, topic by topic), without making the message's objects or walking them to serialise them.

>>> from mailsim.record.store import Store
>>> store = Store(True)
>>> clock = Packer(store, "rosgraph_msgs/msg/Clock", store.build("rosgraph_msgs/msg/Clock", {}), ["clock"])
>>> message = store.build("rosgraph_msgs/msg/Clock", {"clock": {"sec": 1600000000, "nanosec": 5}})
>>> clock.pack((1600000000, 5)) == bytes(store.serialize("rosgraph_msgs/msg/Clock", message))
True
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterable
from typing import Any

from rosbags.interfaces import Nodetype

from mailsim.record.store import Store

__all__ = ["CDR_LE", "Packer", "Sequence"]

CDR_LE = b"\x00\x01\x00\x00"
"""a ROS 2 message's encapsulation header: plain CDR, little-endian"""
_CODES = {
    "bool": "?", "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
    "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q", "float32": "f", "float64": "d",
}  # fmt: skip
"""each primitive's :mod:`struct` code (little-endian, standard sizes)"""


class Sequence:
    """A varying field that is a sequence of like items (``Marker.points``, ``Float64MultiArray.data``), packed
    from its items' bytes, each item packed with :attr:`item`; one item at least, as the sample had."""

    def __init__(self, item: struct.Struct, pad: int) -> None:
        self.item = item
        """the struct of one item"""
        self._pad = bytes(pad)
        """CDR's alignment of the first item, after the count"""

    def pack(self, items: bytes | bytearray) -> bytes:
        if not items:
            raise ValueError("a varying sequence needs one item at least")
        return struct.pack("<I", len(items) // self.item.size) + self._pad + items


class Packer:
    """The wire bytes of messages of type ``type_name`` that are ``sample`` but for the fields named in
    ``varying`` (dotted paths from the message, a sequence's items by their index: ``markers.0.color``).

    A varying field is a message of primitives (a stamp, a pose) or a primitive, packed from the tuple of its
    primitives in their order (nested messages flattened), or a non-empty sequence of such items (a
    :class:`Sequence`, in :attr:`fields`), packed from its items' bytes. The sample's strings and the lengths of
    its other sequences, and so its layout, are every message's.

    Raises:
        ValueError: a varying field holds a string, an array or a sequence; a varying sequence is empty in the
            sample, or its items' size would move the CDR alignment of what follows (not a multiple of 8 bytes);
            a varying path the type does not have.
    """

    def __init__(self, store: Store, type_name: str, sample: object, varying: Iterable[str]) -> None:
        self._defs = store.types.fielddefs
        self._ros2 = store.ros2
        self._varying = set(varying)
        self._found: set[str] = set()
        self._pos = 0
        """the offset in the message's data (CDR aligns from there, after the encapsulation header)"""
        self._run = bytearray(CDR_LE if self._ros2 else b"")
        self._format: list[str] | None = None
        """the struct format of the varying field being walked (None: walking constant bytes)"""
        self.runs: list[bytes] = []
        """the constant bytes before each varying field, and after the last"""
        self.fields: list[struct.Struct | Sequence] = []
        self._message(type_name, sample, "")
        self.runs.append(bytes(self._run))
        if self._varying - self._found:
            raise ValueError(f"{type_name} has no field {', '.join(sorted(self._varying - self._found))}")
        self._packs = [(field.pack, isinstance(field, struct.Struct)) for field in self.fields]
        self.pack: Callable[..., bytes] = self._fast() or self._joined
        """The message's bytes, with the values of the varying fields in the message's order: a tuple of
        primitives for a message or a primitive, the items' bytes for a sequence."""

    def _joined(self, *values: Any) -> bytes:
        runs = self.runs
        parts = [runs[0]]
        for k, ((pack, spread), value) in enumerate(zip(self._packs, values, strict=True), 1):
            parts.append(pack(*value) if spread else pack(value))
            parts.append(runs[k])
        return b"".join(parts)

    def _fast(self) -> Callable[..., bytes] | None:
        """For up to three varying fields and no sequence (every frame topic but two), one struct for the whole
        message, the runs as its strings: a message is one call."""
        fields = [field for field in self.fields if isinstance(field, struct.Struct)]
        if len(fields) != len(self.fields) or not 1 <= len(fields) <= 3:
            return None
        runs = self.runs
        codes = "".join(f"{len(run)}s{field.format.lstrip('<')}" for run, field in zip(runs[:-1], fields, strict=True))
        whole = struct.Struct(f"<{codes}{len(runs[-1])}s").pack
        if len(fields) == 1:
            r0, r1 = runs
            return lambda a: whole(r0, *a, r1)
        if len(fields) == 2:
            r0, r1, r2 = runs
            return lambda a, b: whole(r0, *a, r1, *b, r2)
        r0, r1, r2, r3 = runs
        return lambda a, b, c: whole(r0, *a, r1, *b, r2, *c, r3)

    # --- the walk ------------------------------------------------------------------------------

    def _message(self, name: str, value: Any, path: str) -> None:
        for field, (kind, desc) in self._defs[name][1]:
            self._field(f"{path}{field}", kind, desc, getattr(value, field))

    def _field(self, path: str, kind: Nodetype, desc: Any, value: Any) -> None:
        if path in self._varying and self._format is None:
            self._found.add(path)
            self._vary(path, kind, desc, value)
        elif kind == Nodetype.NAME:
            self._message(desc, value, f"{path}.")
        elif kind == Nodetype.BASE:
            self._base(desc[0], value, path)
        elif self._format is not None:
            raise ValueError(f"{path}: a varying field holds an array or a sequence")
        else:
            (item_kind, item_desc), _ = desc
            if kind == Nodetype.SEQUENCE:
                self._base("uint32", len(value), path)
            for k, item in enumerate(value):
                self._field(f"{path}.{k}", item_kind, item_desc, item)

    def _base(self, type_name: str, value: Any, path: str) -> None:
        if type_name == "string":
            if self._format is not None:
                raise ValueError(f"{path}: a varying field holds a string")
            data = value.encode() + (b"\0" if self._ros2 else b"")
            self._base("uint32", len(data), path)
            self._run += data
            self._pos += len(data)
            return
        code = _CODES[type_name]
        size = struct.calcsize(code)
        self._align(size)
        if self._format is None:
            self._run += struct.pack(f"<{code}", value)
        else:
            self._format.append(code)
        self._pos += size

    def _align(self, size: int) -> None:
        pad = -self._pos % size if self._ros2 else 0
        if self._format is None:
            self._run += bytes(pad)
        elif pad:
            self._format.append(f"{pad}x")
        self._pos += pad

    def _vary(self, path: str, kind: Nodetype, desc: Any, value: Any) -> None:
        if kind == Nodetype.ARRAY:
            raise ValueError(f"{path}: a varying field holds an array")
        if kind != Nodetype.SEQUENCE:
            self._cut()
            self.fields.append(struct.Struct("<" + "".join(self._walked(lambda: self._field(path, kind, desc, value)))))
            return
        (item_kind, item_desc), _ = desc
        if len(value) == 0:
            raise ValueError(f"{path}: the sample's sequence is empty")
        self._align(4)
        self._cut()
        self._pos += 4  # the count
        codes = self._walked(lambda: self._field(f"{path}.0", item_kind, item_desc, value[0]))
        pad = int(codes.pop(0)[:-1]) if codes and codes[0].endswith("x") else 0  # before the first item only
        item = struct.Struct("<" + "".join(codes))
        if self._ros2 and item.size % 8:
            raise ValueError(f"{path}: items of {item.size} bytes would move the alignment of what follows")
        self._pos += (len(value) - 1) * item.size
        self.fields.append(Sequence(item, pad))

    def _cut(self) -> None:
        self.runs.append(bytes(self._run))
        self._run = bytearray()

    def _walked(self, walk: Callable[[], None]) -> list[str]:
        """The struct codes of what ``walk`` walks (a varying field), its alignment's pad bytes as ``Nx``."""
        self._format = []
        walk()
        codes, self._format = self._format, None
        return codes
