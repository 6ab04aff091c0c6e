"""YAML loading that remembers lines: values, line numbers, and one-line errors naming file:line."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

from mailsim.errors import ConfigError, MapError
from mailsim.source import Document, format_path, load_yaml, parse_yaml

# --- format_path ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("path", "text"),
    [
        ((), ""),
        (("line",), "line"),
        (("line", "width"), "line.width"),
        (("offices", 3, "colour"), "offices[3].colour"),
        (("line", "path", 4, 1), "line.path[4][1]"),
        ((0,), "[0]"),
        ((0, "a"), "[0].a"),
    ],
    ids=["empty", "one-key", "nested-keys", "index-then-key", "two-indices", "bare-index", "index-first"],
)
def test_format_path(path: tuple[str | int, ...], text: str) -> None:
    assert format_path(path) == text


# --- parse_yaml: values and lines -------------------------------------------------------------------

TEXT = """\
name: demo
line:
  width: 0.03
  path: [[0, 0], [3, 0]]
offices:
  - {colour: red, at: [1, 0]}
  - colour: blue
    at: [2, 0]
"""


def test_parse_yaml_gives_plain_values() -> None:
    doc = parse_yaml(TEXT, "demo.yaml")
    assert doc.name == "demo.yaml"
    assert doc.data == {
        "name": "demo",
        "line": {"width": 0.03, "path": [[0, 0], [3, 0]]},
        "offices": [{"colour": "red", "at": [1, 0]}, {"colour": "blue", "at": [2, 0]}],
    }


@pytest.mark.parametrize(
    ("path", "line"),
    [
        ((), 1),
        (("name",), 1),
        (("line", "width"), 3),
        (("line", "path"), 4),
        (("line", "path", 1, 0), 4),
        (("offices", 0), 6),
        (("offices", 0, "at", 1), 6),
        (("offices", 1, "colour"), 7),
        (("offices", 1, "at"), 8),
        (("offices", 1, "at", 0), 8),
    ],
    ids=lambda v: format_path(v) if isinstance(v, tuple) else str(v),
)
def test_every_key_path_has_its_line(path: tuple[str | int, ...], line: int) -> None:
    assert parse_yaml(TEXT).line(path) == line


def test_line_falls_back_to_the_nearest_ancestor() -> None:
    doc = parse_yaml(TEXT, "demo.yaml")
    assert doc.line(("offices", 1, "at", 7, "nothing")) == 8
    assert doc.line(("line", "missing")) == doc.line(("line",))
    assert doc.line(("unknown",)) == 1  # the document itself


def test_empty_document_is_none_without_lines() -> None:
    for text in ("", "# only a comment\n"):
        doc = parse_yaml(text, "e.yaml")
        assert doc.data is None
        assert doc.line(("a",)) is None
        assert doc.where(("a",)) == "e.yaml"


def test_aliases_are_resolved() -> None:
    doc = parse_yaml("a: &p [1, 2]\nb: *p\n")
    assert doc.data == {"a": [1, 2], "b": [1, 2]}


# --- Document.where / error -------------------------------------------------------------------------


def test_where_names_file_and_line() -> None:
    doc = parse_yaml(TEXT, "demo.yaml")
    assert doc.where(("offices", 1, "colour")) == "demo.yaml:7"
    assert Document("bare.yaml", None).where(("x",)) == "bare.yaml"


def test_error_reads_file_line_key_message() -> None:
    doc = parse_yaml(TEXT, "demo.yaml")
    err = doc.error(("offices", 1, "colour"), "unknown colour 'blu'")
    assert type(err) is MapError
    assert str(err) == "demo.yaml:7: offices[1].colour: unknown colour 'blu'"


def test_error_at_top_level_has_no_key() -> None:
    assert str(parse_yaml(TEXT, "demo.yaml").error((), "empty map")) == "demo.yaml:1: empty map"
    assert str(Document("n.yaml", None).error((), "bad")) == "n.yaml: bad"


def test_error_kind_is_chosen_by_the_caller() -> None:
    err = parse_yaml(TEXT, "demo.yaml").error(("line", "width"), "too thin", kind=ConfigError)
    assert type(err) is ConfigError
    assert str(err) == "demo.yaml:3: line.width: too thin"


# --- parse_yaml: errors -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: 1\nb: [1, 2\nc: 3\n", "m.yaml:2: malformed YAML: expected ',' or ']', but got ':' (noticed at line 3)"),
        ("a: 1\n\tb: 2\n", "m.yaml:2: malformed YAML: found character '\\t' that cannot start any token"),
        ("a: b: c\n", "m.yaml:1: malformed YAML: mapping values are not allowed here"),
        ("a: 'abc\n", "m.yaml:1: malformed YAML: found unexpected end of stream (noticed at line 2)"),
        ("a: 1\nb c\nd: 3\n", "m.yaml:2: malformed YAML: could not find expected ':' (noticed at line 3)"),
        ("a: 1\nb: *nowhere\n", "m.yaml:2: malformed YAML: found undefined alias 'nowhere'"),
        ("a: !foo 1\n", "m.yaml:1: malformed YAML: could not determine a constructor for the tag '!foo'"),
    ],
    ids=["unclosed-flow", "tab", "nested-colon", "unclosed-quote", "missing-colon", "undefined-alias", "unknown-tag"],
)
def test_malformed_yaml_names_file_and_line(text: str, message: str) -> None:
    with pytest.raises(MapError) as info:
        parse_yaml(text, "m.yaml")
    assert str(info.value) == message


def test_two_documents_are_rejected_at_the_second() -> None:
    with pytest.raises(MapError, match=r"^m\.yaml:2: malformed YAML: "):
        parse_yaml("a: 1\n---\nb: 2\n", "m.yaml")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: 1\nb:\n  x: 1\n  x: 2\n", "m.yaml:4: b.x: duplicate key"),
        ("a: 1\na: 2\n", "m.yaml:2: a: duplicate key"),
        ("a: {x: 1, x: 2}\n", "m.yaml:1: a.x: duplicate key"),
        ("l:\n  - {k: 1}\n  - {k: 1, k: 2}\n", "m.yaml:3: l[1].k: duplicate key"),
    ],
    ids=["nested-block", "top-level", "flow", "in-list"],
)
def test_duplicate_keys_are_errors(text: str, message: str) -> None:
    with pytest.raises(MapError) as info:
        parse_yaml(text, "m.yaml")
    assert str(info.value) == message


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: 1\n3: x\n", "m.yaml:2: top level: key 3 is not a name"),
        ("true: 1\n", "m.yaml:1: top level: key True is not a name"),
        ("a:\n  b: 1\n  ~: 2\n", "m.yaml:3: a: key None is not a name"),
        ("a:\n  b: 1\n  1.5: 2\n", "m.yaml:3: a: key 1.5 is not a name"),
    ],
    ids=["int", "bool", "null", "float"],
)
def test_non_string_keys_are_errors(text: str, message: str) -> None:
    with pytest.raises(MapError) as info:
        parse_yaml(text, "m.yaml")
    assert str(info.value) == message


def test_a_collection_key_is_shown_as_written() -> None:
    with pytest.raises(MapError) as info:
        parse_yaml("a:\n  b: 1\n  [1, 2]: 3\n", "m.yaml")
    assert str(info.value) == "m.yaml:3: a: key [1, 2] is not a name"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: &a [*a]\n", "m.yaml:1: a[0]: an alias refers to a collection that contains it"),
        ("a: &a\n  b: *a\n", "m.yaml:2: a.b: an alias refers to a collection that contains it"),
        ("a: {x: 1}\nb: &l [1, &m {c: *m}]\n", "m.yaml:2: b[1].c: an alias refers to a collection that contains it"),
    ],
    ids=["list", "mapping", "nested"],
)
def test_an_alias_within_itself_is_an_error(text: str, message: str) -> None:
    with pytest.raises(MapError) as info:
        parse_yaml(text, "m.yaml")
    assert str(info.value).startswith(message)


def test_aliases_that_expand_without_bound_are_refused() -> None:
    # ten lines, each naming the one before nine times: 9**10 values once expanded
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 10)]
    with pytest.raises(MapError) as info:
        parse_yaml("\n".join(lines) + "\n", "m.yaml")
    assert str(info.value).startswith("m.yaml:6: a5: expands (through its aliases) to more than 100,000 values")


def test_aliases_within_bounds_are_values_like_any_other() -> None:
    doc = parse_yaml("c: &c [1, 2]\nd: *c\ne: {k: *c}\n", "m.yaml")
    assert doc.data == {"c": [1, 2], "d": [1, 2], "e": {"k": [1, 2]}}
    assert doc.line(("e", "k")) == 3


@pytest.mark.parametrize(
    "text", ["a: !!int foo\n", "a: !!float x\n", "a: !!bool maybe\n"], ids=["int", "float", "bool"]
)
def test_a_badly_tagged_scalar_is_a_map_error(text: str) -> None:
    with pytest.raises(MapError, match=r"^m\.yaml:1: "):
        parse_yaml(text, "m.yaml")


def test_default_name_in_messages() -> None:
    with pytest.raises(MapError, match=r"^<string>:2: a: duplicate key$"):
        parse_yaml("a: 1\na: 2\n")


# --- load_yaml: files -------------------------------------------------------------------------------


def test_load_yaml_reads_a_file_and_names_it(write_map: Callable[[str], Path]) -> None:
    path = write_map("name: x\nline:\n  width: 0.03\n")
    doc = load_yaml(path)
    assert doc.name == str(path)
    assert doc.data == {"name": "x", "line": {"width": 0.03}}
    assert doc.where(("line", "width")) == f"{path}:3"


def test_load_yaml_accepts_a_string_path(write_map: Callable[[str], Path]) -> None:
    path = write_map("a: 1\n")
    assert load_yaml(str(path)).data == {"a": 1}


def test_malformed_file_names_its_path_and_line(write_map: Callable[[str], Path]) -> None:
    path = write_map("a: 1\nb: [1, 2\nc: 3\n")
    with pytest.raises(MapError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}:2: malformed YAML: expected ',' or ']', but got ':' (noticed at line 3)"


def test_duplicate_key_in_a_file(write_map: Callable[[str], Path]) -> None:
    path = write_map("line:\n  width: 1\n  width: 2\n")
    with pytest.raises(MapError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}:3: line.width: duplicate key"


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    with pytest.raises(MapError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}: no such file"


def test_directory(tmp_path: Path) -> None:
    with pytest.raises(MapError) as info:
        load_yaml(tmp_path)
    assert str(info.value) == f"{tmp_path}: is a directory, expected a YAML file"


def test_non_utf8_file(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: café\n".encode("latin-1"))
    with pytest.raises(MapError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}: not UTF-8 text (byte 9)"


def test_path_through_a_file_cannot_be_read(tmp_path: Path) -> None:
    # NotADirectoryError is an OSError that is neither "missing" nor "a directory": the generic branch.
    (tmp_path / "plain").write_text("a: 1\n", encoding="utf-8")
    path = tmp_path / "plain" / "map.yaml"
    with pytest.raises(MapError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}: cannot read: Not a directory"


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root reads files whatever their mode")
def test_unreadable_file(write_map: Callable[[str], Path]) -> None:
    path = write_map("a: 1\n")
    path.chmod(0)
    try:
        with pytest.raises(MapError) as info:
            load_yaml(path)
    finally:
        path.chmod(0o644)
    assert str(info.value) == f"{path}: cannot read: Permission denied"
