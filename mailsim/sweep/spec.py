"""A sweep's spec: everything that decides its rows, kept beside the table for ``--resume``.

The spec is written to ``OUT.spec.json`` before the first episode runs. Resuming compares the spec
the command line describes now with the stored one and refuses any difference, naming the first:
rows made under other settings must never be mixed into one table. The map is identified by the hash
of its content, not its path, so a sweep can be resumed from another folder.

The sidecar also says whether the table is ``complete`` (every episode present, sorted); a table
whose sidecar says ``false`` is a sweep still running or interrupted.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mailsim.errors import OutputError, param
from mailsim.files import save_atomic

__all__ = ["FORMAT", "check_same", "read_sidecar", "sidecar_path", "write_sidecar"]

FORMAT = "mailsim-sweep/1"

_IGNORED = {("map", "path")}
"""Fields that may differ on resume: where the map is, not what it holds."""


def sidecar_path(out: Path) -> Path:
    return out.with_name(out.name + ".spec.json")


def write_sidecar(out: Path, spec: dict[str, Any], *, complete: bool) -> None:
    """Write ``OUT.spec.json`` atomically."""
    path = sidecar_path(out)
    doc = {"format": FORMAT, "complete": complete, "spec": spec}
    text = json.dumps(doc, indent=2, allow_nan=False) + "\n"
    save_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"), param("out"))


def read_sidecar(out: Path) -> tuple[dict[str, Any], bool]:
    """The stored spec and whether the table is complete."""
    path = sidecar_path(out)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise OutputError(
            f"{param('resume')}: {out} has no {path.name} beside it, so it cannot be matched to this sweep; "
            f"remove {out} to start over"
        ) from None
    except (OSError, ValueError) as exc:
        raise OutputError(f"{param('resume')}: {path}: unreadable ({exc}); remove it and {out} to start over") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or not isinstance(doc.get("spec"), dict):
        raise OutputError(f"{param('resume')}: {path}: not a {FORMAT} spec; remove it and {out} to start over")
    return doc["spec"], bool(doc.get("complete"))


def check_same(stored: dict[str, Any], now: dict[str, Any], out: Path) -> None:
    """Refuse to resume ``out`` with a spec that differs from the one it was started with, but for more
    episodes per cell: a cell's episode seeds do not depend on how many there are, so a larger
    ``episodes`` extends the sweep with new episodes and leaves the stored ones as they are.

    >>> check_same({"episodes": 4, "seed": 1}, {"episodes": 8, "seed": 1}, Path("t.csv"))
    >>> check_same({"episodes": 8, "seed": 1}, {"episodes": 4, "seed": 1}, Path("t.csv"))
    Traceback (most recent call last):
    ...
    mailsim.errors.OutputError: resume: t.csv was started by a different sweep: episodes was 8, now 4; \
rerun with the options it was started with, or remove t.csv and t.csv.spec.json to start over

    Of lists too long to show whole, the message shows the first entry that differs.

    >>> long = [["camera.rgb_noise", 0.0], ["camera.line_noise", 0.0], ["controller.confidence", 0.9]]
    >>> check_same({"settings": long}, {"settings": [*long[:2], ["controller.confidence", 0.95]]}, Path("t.csv"))
    Traceback (most recent call last):
    ...
    mailsim.errors.OutputError: resume: t.csv was started by a different sweep: settings[2] was \
["controller.confidence",0.9], now ["controller.confidence",0.95]; rerun with the options it was started with, \
or remove t.csv and t.csv.spec.json to start over
    """
    before, after = stored.get("episodes"), now.get("episodes")
    if isinstance(before, int) and isinstance(after, int) and before < after:
        stored = {**stored, "episodes": after}
    diff = _first_difference(stored, now, ())
    if diff is not None:
        field, old, new = diff
        raise OutputError(
            f"{param('resume')}: {out} was started by a different sweep: {field} was {_show(old)}, now {_show(new)}; "
            f"rerun with the options it was started with, or remove {out} and {sidecar_path(out).name} to start over"
        )


def _first_difference(a: Any, b: Any, path: tuple[str, ...]) -> tuple[str, Any, Any] | None:
    if path in _IGNORED:
        return None
    if isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        for key in a:
            found = _first_difference(a.get(key), b.get(key), (*path, key))
            if found is not None:
                return found
        return None
    if isinstance(a, list) and isinstance(b, list) and a != b and _cut(a, b):  # too long to show: the entry
        i = next(i for i in range(max(len(a), len(b))) if i >= min(len(a), len(b)) or a[i] != b[i])
        at = ".".join(path) or "spec"
        return f"{at}[{i}]", a[i] if i < len(a) else _NONE, b[i] if i < len(b) else _NONE
    if a != b:
        return ".".join(path) or "spec", a, b
    return None


def _cut(*values: Any) -> bool:
    """Whether :func:`_show` would cut one of ``values`` short."""
    return any(_show(v).endswith("...") for v in values)


_NONE = object()
"""An entry one list has and the other lacks (shown as ``nothing``)."""


def _show(value: Any) -> str:
    """``value`` as JSON, cut to about 60 characters; a cut string keeps its closing quote.

    >>> _show("2fa2" * 20)
    '"2fa22fa22fa22fa22fa2..."'
    """
    if value is _NONE:
        return "nothing"
    text = json.dumps(value, separators=(",", ":"))
    if len(text) <= 60:
        return text
    if isinstance(value, str):
        return json.dumps(value[:20])[:-1] + '..."'
    return text[:57] + "..."
