"""The sweep's table: its row schema, CSV / JSON Lines / Parquet files, and resuming one.

One row per episode, one line per row. While a sweep runs, each finished row is appended to the
*stream* file and flushed, so a killed sweep loses only the episodes in flight; the stream is the
output itself for ``.csv`` and ``.jsonl``, and ``OUT.partial.jsonl`` for ``.parquet`` (a Parquet
file cannot grow row by row). :meth:`TableFile.scan` reads a stream back for ``--resume``, dropping a
last line cut short by a kill; :meth:`TableFile.finalize` sorts the rows by (cell, episode), drops
duplicates and replaces the output atomically, so a finished table's content does not depend on
worker count, completion order or interruptions.

Columns, in order: any label columns (text naming a cell: a grade's ``target`` and ``test``), one per varied
key (named by the key), then :data:`COLUMNS`.
"""

from __future__ import annotations

import csv
import importlib
import importlib.util
import io
import json
import os
from collections.abc import Iterator, Sequence
from contextlib import suppress
from pathlib import Path
from typing import IO, Any, Protocol

from mailsim.errors import OutputError, param
from mailsim.files import save_atomic
from mailsim.frozen import frozen
from mailsim.source import parse_value
from mailsim.sweep.grid import Grid, format_value, json_value

__all__ = ["COLUMNS", "SUFFIXES", "RowWriter", "TableFile", "pyarrow_available"]

Row = dict[str, Any]

INT_COLUMNS = ("cell", "episode", "seed", "correct", "wrong", "missed", "measurements", "measurements_correct")
FLOAT_COLUMNS = ("sim_time_s", "start_at", "wall_time_s")

COLUMNS = (
    "cell",
    "episode",
    "seed",
    "success",
    "outcome",
    "correct",
    "wrong",
    "missed",
    "sim_time_s",
    "start_at",
    "measurements",
    "measurements_correct",
    "wall_time_s",
    "error",
)
"""The columns after the varied keys (see ``docs/sweep.md`` for their meaning)."""

SUFFIXES = (".csv", ".jsonl", ".parquet")


def pyarrow_available() -> bool:
    return importlib.util.find_spec("pyarrow") is not None


class RowFormat(Protocol):
    """How rows become lines of a stream file and back."""

    def header(self) -> str | None: ...

    def encode(self, row: Row) -> str: ...

    def decode(self, line: str) -> Row: ...


class CsvRows:
    """CSV with a header; ``true``/``false``, an empty field for null, floats in full precision."""

    def __init__(self, columns: Sequence[str], varied: Sequence[str], labels: Sequence[str] = ()) -> None:
        self.columns, self.varied, self.labels = tuple(columns), frozenset(varied), frozenset(labels)

    def _line(self, fields: Sequence[str]) -> str:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        return buf.getvalue()[:-1]

    def header(self) -> str:
        return self._line(self.columns)

    def encode(self, row: Row) -> str:
        return self._line([_csv_field(row[c], c in self.varied) for c in self.columns])

    def decode(self, line: str) -> Row:
        fields = next(csv.reader([line]))
        if len(fields) != len(self.columns):
            raise ValueError(f"expected {len(self.columns)} fields; got {len(fields)}")
        return {c: self._parse(c, f) for c, f in zip(self.columns, fields, strict=True)}

    def _parse(self, column: str, text: str) -> Any:
        if column in self.varied:
            return parse_value(text)
        if column in ("outcome", "error", "targets") or column in self.labels:
            return text
        if text == "":
            return None
        if column == "success":
            if text not in ("true", "false"):
                raise ValueError(f"success: expected true or false; got {text!r}")
            return text == "true"
        return int(text) if column in INT_COLUMNS else float(text)


def _csv_field(value: Any, varied: bool) -> str:
    if varied:
        return format_value(value)
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


class JsonlRows:
    """One JSON object per line, keys in column order."""

    def __init__(self, columns: Sequence[str]) -> None:
        self.columns = tuple(columns)

    def header(self) -> None:
        return None

    def encode(self, row: Row) -> str:
        return json.dumps({c: json_value(row[c]) for c in self.columns}, separators=(",", ":"), allow_nan=False)

    def decode(self, line: str) -> Row:
        row = json.loads(line)
        if not isinstance(row, dict) or list(row) != list(self.columns):
            raise ValueError("expected an object with this sweep's columns")
        return row


class RowWriter:
    """Appends rows to a stream file, one flushed line each."""

    def __init__(self, path: Path, fmt: RowFormat) -> None:
        self.path, self.fmt = path, fmt
        self._file: IO[str] = path.open("a", encoding="utf-8", newline="")

    def write(self, row: Row) -> None:
        self._file.write(self.fmt.encode(row) + "\n")
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            with suppress(OSError):
                os.fsync(self._file.fileno())
            self._file.close()

    def __enter__(self) -> RowWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@frozen
class TableFile:
    """The output of one sweep: where its rows stream to, and how it is finished."""

    out: Path
    grid: Grid
    extra: tuple[str, ...] = ()
    """columns after :data:`COLUMNS`: ``targets`` when each episode draws its own"""
    labels: tuple[str, ...] = ()
    """text columns before the varied keys"""

    @property
    def columns(self) -> tuple[str, ...]:
        return (*self.labels, *self.grid.keys, *COLUMNS, *self.extra)

    @property
    def parquet(self) -> bool:
        return self.out.suffix.lower() == ".parquet"

    @property
    def stream(self) -> Path:
        """The file rows are appended to while the sweep runs."""
        return self.out.with_name(self.out.name + ".partial.jsonl") if self.parquet else self.out

    @property
    def fmt(self) -> RowFormat:
        """The stream file's format."""
        if self.out.suffix.lower() == ".csv":
            return CsvRows(self.columns, self.grid.keys, self.labels)
        return JsonlRows(self.columns)

    def exists(self) -> bool:
        return self.out.exists() or self.stream.exists()

    def create(self) -> None:
        """A new, empty stream file (with its header), replacing any old one atomically."""
        header = self.fmt.header()
        _write_lines(self.stream, [] if header is None else [header])

    def writer(self) -> RowWriter:
        """Appends to the stream; a finished Parquet table is turned back into a stream first."""
        if self.parquet and not self.stream.exists() and self.out.exists():
            self._unpack_parquet()
        return RowWriter(self.stream, self.fmt)

    def scan(self) -> Iterator[tuple[int, int, int]]:
        """(cell, episode, seed) of every row on disk, for ``--resume``.

        A last line without its newline was cut short by a kill: it is truncated away, and its
        episode runs again.
        """
        if self.parquet and not self.stream.exists():
            if self.out.exists():
                for row in _read_parquet(self.out):
                    yield int(row["cell"]), int(row["episode"]), int(row["seed"])
            return
        fmt = self.fmt
        header = fmt.header()
        with self.stream.open("rb+") as f:
            offset = 0
            for number, raw in enumerate(f, start=1):
                if not raw.endswith(b"\n"):
                    f.truncate(offset)
                    break
                offset += len(raw)
                line = raw[:-1].decode("utf-8", errors="replace")
                if number == 1 and header is not None:
                    if line != header:
                        raise OutputError(
                            f"{param('resume')}: {self.stream}:1: expected the header {header!r}; "
                            f"is this the table of this sweep?"
                        )
                    continue
                try:
                    row = fmt.decode(line)
                    key = int(row["cell"]), int(row["episode"]), int(row["seed"])
                except (ValueError, TypeError, KeyError) as exc:
                    raise OutputError(
                        f"{param('resume')}: {self.stream}:{number}: not a row of this sweep's table: {exc}"
                    ) from None
                yield key
            else:
                if offset == 0 and header is not None:  # created but emptied
                    f.write((header + "\n").encode("utf-8"))

    def finalize(self) -> int:
        """Sort the rows by (cell, episode), keep the first of any duplicate, replace the output
        atomically; returns the number of rows."""
        fmt = self.fmt
        header = fmt.header()
        lines: dict[tuple[int, int], str] = {}
        with self.stream.open(encoding="utf-8", newline="") as f:
            if header is not None:
                next(f, None)
            for line in f:
                if not line.endswith("\n"):
                    break
                row = fmt.decode(line[:-1])
                lines.setdefault((int(row["cell"]), int(row["episode"])), line[:-1])
        ordered = [lines[key] for key in sorted(lines)]
        if self.parquet:
            self._write_parquet([fmt.decode(line) for line in ordered])
            self.stream.unlink()
        else:
            _write_lines(self.out, ([] if header is None else [header]) + ordered)
        return len(ordered)

    def rows(self) -> Iterator[Row]:
        """The rows of the finished table, in file order."""
        if self.parquet:
            yield from _read_parquet(self.out)
            return
        fmt = self.fmt
        with self.out.open(encoding="utf-8", newline="") as f:
            if fmt.header() is not None:
                next(f, None)
            for line in f:
                yield fmt.decode(line.rstrip("\n"))

    # --- Parquet ---

    def _write_parquet(self, rows: list[Row]) -> None:
        pa: Any = importlib.import_module("pyarrow")  # untyped: an optional extra
        pq: Any = importlib.import_module("pyarrow.parquet")

        fields = [pa.field(label, pa.string()) for label in self.labels]
        for axis in self.grid.axes:
            numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in axis.values)
            fields.append(pa.field(axis.key, pa.float64() if numeric else pa.string()))
        types = {c: pa.int64() for c in INT_COLUMNS} | {c: pa.float64() for c in FLOAT_COLUMNS}
        types |= {"success": pa.bool_(), "outcome": pa.string(), "error": pa.string(), "targets": pa.string()}
        schema = pa.schema([*fields, *(pa.field(c, types[c]) for c in (*COLUMNS, *self.extra))])
        string_keys = {f.name for f in fields if f.type == pa.string()} - set(self.labels)
        columns = {c: [format_value(r[c]) if c in string_keys else r[c] for r in rows] for c in self.columns}
        table = pa.table(columns, schema=schema)
        save_atomic(self.out, lambda tmp: pq.write_table(table, tmp), param("out"))

    def _unpack_parquet(self) -> None:
        fmt = self.fmt
        _write_lines(self.stream, [fmt.encode(row) for row in _read_parquet(self.out)])


def _read_parquet(path: Path) -> Iterator[Row]:
    pq: Any = importlib.import_module("pyarrow.parquet")
    yield from pq.read_table(path).to_pylist()


def _write_lines(path: Path, lines: Sequence[str]) -> None:
    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as f:
            f.writelines(line + "\n" for line in lines)

    save_atomic(path, write, param("out"))
