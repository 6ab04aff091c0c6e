"""ament_python packages, read as colcon and ``ros2 run`` read them, without running anything of theirs.

A package is a folder with a ``package.xml`` (its name; an ``ament_python`` build type) and a ``setup.py``
or ``setup.cfg`` whose ``console_scripts`` entry points are its executables (``driver =
mail_delivery.driver:main``): ``ros2 run PKG EXE`` calls that function as a console script does. mailsim
reads ``setup.py`` with :mod:`ast` and never executes it, so the entry points must be what a template
writes: strings, names assigned at the top of the file, ``+``, f-strings, ``str.format`` and ``%``.

A workspace is where ``ros2 launch`` finds the packages a launch file names: :func:`workspace_of` a path
inside ``WS/src/`` is ``WS/src``; otherwise the folder holding the path's own package (its siblings), or
the folder itself. :func:`find_packages` lists the packages in it as colcon does, not looking inside a
package or a folder marked ``COLCON_IGNORE``.
"""

from __future__ import annotations

import ast
import os
import re
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from mailsim.errors import ControllerError, did_you_mean
from mailsim.frozen import frozen

__all__ = ["Executable", "Package", "find_packages", "read_package", "workspace_of"]

MANIFEST = "package.xml"
IGNORE = ("COLCON_IGNORE", "AMENT_IGNORE", "CATKIN_IGNORE")
"""Files that make colcon skip the folder they are in."""

_ENTRY = re.compile(
    r"^\s*(?P<name>[^=\s][^=]*?)\s*=\s*(?P<module>[\w.]+)\s*(?::\s*(?P<attr>[\w.]+))?\s*(\[[^]]*])?\s*$"
)
"""A console_scripts entry: ``NAME = MODULE:ATTR [EXTRAS]``."""


@frozen
class Executable:
    """One of a package's executables: a ``console_scripts`` entry point."""

    name: str
    module: str
    """the module it is in, ``mail_delivery.driver``"""
    attr: str
    """the function called, ``main`` (a dotted path in the module)"""
    where: str
    """``setup.py:LINE`` (or ``setup.cfg:LINE``) of its entry"""

    @property
    def entry(self) -> str:
        return f"{self.module}:{self.attr}"


@frozen
class Package:
    """An ament_python package, as read from its files."""

    name: str
    path: Path
    """its folder (absolute), the one holding ``package.xml``"""
    root: Path
    """the folder its Python packages are in (its own, or ``package_dir``'s)"""
    executables: tuple[Executable, ...]
    setup: tuple[Path, ...]
    """the ``setup.py`` and ``setup.cfg`` its executables were read from"""

    def executable(self, name: str | None, given: str) -> Executable:
        """The executable ``name`` (None: the package's only one), as ``given`` on the command line.

        Raises:
            ControllerError: none, or several when ``name`` is None, or no such one.
        """
        names = [e.name for e in self.executables]
        if not names:
            raise ControllerError(
                f"{given}: package {self.name} has no executables: ros2 run runs the console_scripts of "
                f"setup.py's entry_points, e.g. entry_points={{'console_scripts': ['driver = "
                f"{self.name}.driver:main']}}"
            )
        if name is None:
            if len(names) > 1:
                raise ControllerError(
                    f"{given}: package {self.name} has {len(names)} executables ({', '.join(names)}); name the "
                    f"one to run: {given}:{names[0]}"
                )
            return self.executables[0]
        for executable in self.executables:
            if executable.name == name:
                return executable
        hint = did_you_mean(name, names)
        raise ControllerError(
            f"{given}: no executable {name!r} in package {self.name} (it has {', '.join(names)}).{hint}"
        )

    def module_file(self, module: str) -> Path | None:
        """The file of ``module`` (``mail_delivery.driver``) in the package, or None."""
        base = self.root.joinpath(*module.split("."))
        for candidate in (base.with_name(base.name + ".py"), base / "__init__.py"):
            if candidate.is_file():
                return candidate
        return None

    def modules(self, module: str) -> list[Path]:
        """The Python files of the top-level package ``module`` is in: the node's own files."""
        top = self.root / module.split(".")[0]
        if not top.is_dir():
            single = top.with_name(top.name + ".py")
            return [single] if single.is_file() else []
        found = []
        for folder, dirs, files in os.walk(top):
            dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d != "__pycache__")
            found += [Path(folder) / f for f in sorted(files) if f.endswith(".py")]
        return found


def read_package(path: Path) -> Package:
    """The package in the folder ``path``.

    Raises:
        ControllerError: no ``package.xml``, not an ament_python package, no ``setup.py`` or ``setup.cfg``, or
            one mailsim cannot read; in one line naming the file (and line).
    """
    folder = path.resolve()
    manifest = folder / MANIFEST
    if not manifest.is_file():
        raise ControllerError(
            f"{path}: not a ROS package: no {MANIFEST} (an ament_python package holds package.xml, setup.py and "
            "its Python package)"
        )
    name, build_type = _manifest(manifest)
    if build_type not in (None, "ament_python"):
        raise ControllerError(
            f"{manifest}: {name} is an {build_type} package; mailsim runs the Python nodes of ament_python packages"
        )
    setup_py, setup_cfg = folder / "setup.py", folder / "setup.cfg"
    read = [p for p in (setup_py, setup_cfg) if p.is_file()]
    if not read:
        raise ControllerError(
            f"{path}: package {name} has no setup.py or setup.cfg, where an ament_python package declares its "
            "executables (entry_points console_scripts)"
        )
    executables: list[Executable] = []
    root = folder
    if setup_py.is_file():
        found, package_dir = _setup_py(setup_py)
        executables += found
        if package_dir:
            root = folder / package_dir
    if setup_cfg.is_file():
        executables += [e for e in _setup_cfg(setup_cfg) if e.name not in {x.name for x in executables}]
    return Package(name, folder, root, tuple(executables), tuple(read))


def _manifest(path: Path) -> tuple[str, str | None]:
    """The package's name and build type (None if it names none) from its ``package.xml``."""
    import xml.etree.ElementTree as ET  # here: a run of node files reads no package

    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line = exc.position[0]
        raise ControllerError(f"{path}:{line}: not well-formed XML: {str(exc).split(':')[0]}") from None
    except OSError as exc:
        raise ControllerError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    name = (root.findtext("name") or "").strip()
    if root.tag != "package" or not name:
        raise ControllerError(f"{path}: expected a <package> with its <name>, as ros2 pkg create writes it")
    build_type = root.findtext("export/build_type")
    return name, (build_type.strip() if build_type else None)


# --- setup.py, read without running it ---------------------------------------------------------------


class _Unreadable(Exception):
    """An expression of setup.py that is not a constant mailsim reads."""

    def __init__(self, node: ast.AST) -> None:
        super().__init__(node)
        self.node = node


def _setup_py(path: Path) -> tuple[list[Executable], str | None]:
    """The console_scripts of ``setup()`` in ``path``, and its ``package_dir`` root (``''``'s folder), if any."""
    try:
        tree = ast.parse(path.read_bytes(), filename=str(path))
    except SyntaxError as exc:
        raise ControllerError(f"{path}:{exc.lineno}: syntax error: {exc.msg}") from None
    except (OSError, ValueError) as exc:
        raise ControllerError(f"{path}: cannot read it: {exc}") from None
    bound: dict[str, ast.expr] = {}
    for statement in tree.body:  # package_name = 'mail_delivery', as the template has it
        if isinstance(statement, ast.Assign) and len(statement.targets) == 1:
            target = statement.targets[0]
            if isinstance(target, ast.Name):
                bound[target.id] = statement.value
    call = next((node for node in ast.walk(tree) if _is_setup(node)), None)
    if not isinstance(call, ast.Call):
        return [], None
    given = {k.arg: k.value for k in call.keywords if k.arg is not None}
    read = _Reader(bound, path)
    package_dir = None
    if "package_dir" in given:
        dirs = read.value(given["package_dir"])
        package_dir = dirs.get("") if isinstance(dirs, dict) else None
    if "entry_points" not in given:
        return [], package_dir if isinstance(package_dir, str) else None
    scripts: list[tuple[str, int]] = []
    points = read.follow(given["entry_points"])
    if isinstance(points, ast.Dict):
        for key, value in zip(points.keys, points.values, strict=True):
            if key is not None and read.value(key) == "console_scripts":
                scripts += read.strings(value)
    else:
        table = read.value(points)
        if not isinstance(table, dict):
            raise ControllerError(f"{path}:{points.lineno}: entry_points: expected a dict of lists of strings")
        scripts += read.strings(points, table.get("console_scripts", []))
    return [_executable(text, f"{path}:{line}") for text, line in scripts], (
        package_dir if isinstance(package_dir, str) else None
    )


def _is_setup(node: ast.AST) -> bool:
    if not isinstance(node, ast.Call):
        return False
    func = node.func
    return (isinstance(func, ast.Name) and func.id == "setup") or (
        isinstance(func, ast.Attribute) and func.attr == "setup"
    )


class _Reader:
    """The constant values of setup.py's expressions, with the names assigned at its top."""

    def __init__(self, bound: Mapping[str, ast.expr], path: Path) -> None:
        self.bound, self.path = bound, path

    def follow(self, node: ast.expr) -> ast.expr:
        """The expression a name stands for (``entry_points=entry_points``), or ``node`` itself."""
        seen = set()
        while isinstance(node, ast.Name) and node.id in self.bound and node.id not in seen:
            seen.add(node.id)
            node = self.bound[node.id]
        return node

    def strings(self, node: ast.expr, value: Any = None) -> list[tuple[str, int]]:
        """The strings of a list (or one string), each with its line."""
        node = self.follow(node)
        if value is None and isinstance(node, ast.List | ast.Tuple):
            return [(self.text(item), item.lineno) for item in node.elts]
        value = self.value(node) if value is None else value
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not all(isinstance(item, str) for item in items):
            raise ControllerError(f"{self.path}:{node.lineno}: console_scripts: expected a list of strings")
        return [(item, node.lineno) for item in items]

    def text(self, node: ast.expr) -> str:
        value = self.value(node)
        if not isinstance(value, str):
            raise ControllerError(f"{self.path}:{node.lineno}: console_scripts: expected a string, got {value!r}")
        return value

    def value(self, node: ast.expr) -> Any:
        try:
            return self._value(node, frozenset())
        except _Unreadable as exc:
            bad = exc.node
            raise ControllerError(
                f"{self.path}:{getattr(bad, 'lineno', node.lineno)}: mailsim reads setup.py without running it and "
                f"cannot read {ast.unparse(bad)!r}; it reads strings, names assigned at the top of setup.py, +, "
                "f-strings, str.format and %"
            ) from None

    def _value(self, node: ast.AST, seen: frozenset[str]) -> Any:
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            if node.id in self.bound and node.id not in seen:
                return self._value(self.bound[node.id], seen | {node.id})
            raise _Unreadable(node)
        if isinstance(node, ast.List | ast.Tuple):
            return [self._value(item, seen) for item in node.elts]
        if isinstance(node, ast.Dict):
            table = {}
            for key, value in zip(node.keys, node.values, strict=True):
                if key is None:  # {**other}
                    raise _Unreadable(node)
                table[self._value(key, seen)] = self._value(value, seen)
            return table
        if isinstance(node, ast.JoinedStr):
            parts = []
            for part in node.values:
                if isinstance(part, ast.FormattedValue):
                    if part.format_spec is not None:
                        raise _Unreadable(node)
                    shown = self._value(part.value, seen)
                    parts.append(repr(shown) if part.conversion == ord("r") else str(shown))
                else:
                    parts.append(str(self._value(part, seen)))
            return "".join(parts)
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add | ast.Mod):
            left, right = self._value(node.left, seen), self._value(node.right, seen)
            try:
                if isinstance(node.op, ast.Add):
                    return left + right
                if isinstance(left, str):
                    return left % (tuple(right) if isinstance(right, list) else right)
            except (TypeError, ValueError):
                pass
            raise _Unreadable(node)
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "format"
            and all(k.arg is not None for k in node.keywords)
        ):
            template = self._value(node.func.value, seen)
            if isinstance(template, str):
                args = [self._value(a, seen) for a in node.args]
                kwargs = {str(k.arg): self._value(k.value, seen) for k in node.keywords}
                try:
                    return template.format(*args, **kwargs)
                except (IndexError, KeyError, ValueError):
                    pass
        raise _Unreadable(node)


def _setup_cfg(path: Path) -> list[Executable]:
    """The console_scripts of ``[options.entry_points]`` in ``path``."""
    import configparser  # here: most packages have no setup.cfg to read

    parser = configparser.ConfigParser(interpolation=None)
    try:
        text = path.read_text(encoding="utf-8")
        parser.read_string(text, source=str(path))
    except (OSError, UnicodeDecodeError) as exc:
        raise ControllerError(f"{path}: cannot read it: {exc}") from None
    except configparser.Error as exc:
        raise ControllerError(f"{path}: {' '.join(str(exc).split())}") from None
    if not parser.has_option("options.entry_points", "console_scripts"):
        return []
    lines = text.splitlines()
    found = []
    for entry in parser.get("options.entry_points", "console_scripts").splitlines():
        entry = entry.strip()
        if entry:
            line = next((i for i, text in enumerate(lines, 1) if text.strip() == entry), 0)
            found.append(_executable(entry, f"{path}:{line}"))
    return found


def _executable(text: str, where: str) -> Executable:
    match = _ENTRY.match(text)
    if match is None or not match["attr"]:
        raise ControllerError(f"{where}: console_scripts entry {text!r}: expected 'NAME = PACKAGE.MODULE:FUNCTION'")
    return Executable(match["name"], match["module"], match["attr"], where)


# --- workspaces --------------------------------------------------------------------------------------


def workspace_of(path: Path) -> Path:
    """The folder whose packages ``ros2 launch`` finds from ``path`` (a launch file, a package): the ``src``
    folder of the workspace ``path`` is in; else the folder holding ``path``'s own package; else the
    folder of ``path``."""
    path = path.resolve()
    start = path if path.is_dir() else path.parent
    for folder in (start, *start.parents):
        if folder.name == "src":
            return folder
    for folder in (start, *start.parents):
        if (folder / MANIFEST).is_file():
            return folder.parent
    return start


def find_packages(root: Path) -> dict[str, Path]:
    """The packages under ``root`` by name, found as colcon finds them.

    Raises:
        ControllerError: two packages of one name (colcon refuses them too).
    """
    found: dict[str, Path] = {}
    for folder in _package_folders(root):
        try:
            name, _ = _manifest(folder / MANIFEST)
        except ControllerError:
            continue  # not one ros2 launch could find either; said if it is the one asked for
        if name in found:
            raise ControllerError(
                f"{root}: two packages named {name!r} ({found[name]} and {folder}); colcon builds only one "
                "package of a name"
            )
        found[name] = folder
    return found


def _package_folders(root: Path) -> Iterator[Path]:
    for folder, dirs, files in os.walk(root):
        if MANIFEST in files:
            dirs[:] = []
            yield Path(folder)
        elif any(marker in files for marker in IGNORE):
            dirs[:] = []
        else:
            dirs[:] = sorted(d for d in dirs if not d.startswith((".", "_")) and d not in ("build", "install", "log"))
