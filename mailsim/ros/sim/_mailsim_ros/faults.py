"""What a node's failures are, beyond their tracebacks: a module its interpreter lacks, numpy's removed
behaviours, callbacks that raise again and again. Every client library reports its nodes' failures here.

- :func:`missing_module`: a ``ModuleNotFoundError`` out of the node's own import line is bad input, not a
  crash: one line naming the line, the module, the interpreter and what to install (or where the module of
  the node's own package is).
- :func:`removed_behaviour`: a traceback that ends in something numpy removed (``np.float``, comparing arrays
  of different shapes with ``==``) gets one more line saying so, and how to run the node under an older numpy.
- :func:`raised`: a callback raised; the client library logs it as its own does, and mailsim is told (a
  :class:`~_mailsim_ros.protocol.Raised` record) so that it can sum up repeated ones and give the hint once.

Plain Python (3.8 and later).
"""

from __future__ import annotations

import os
import re
import sys

from .graph import GRAPH, node_frame
from .protocol import Raised, State
from .sched import SCHED

ROS_EXTRA = {"numpy": "numpy", "scipy": "scipy", "pandas": "pandas", "cv2": "opencv-python-headless",
             "matplotlib": "matplotlib"}  # fmt: skip
"""The course robot's Python packages that ``mailsim[ros]`` installs, by the module a node imports."""

PIP_NAMES = {**ROS_EXTRA, "sklearn": "scikit-learn", "skimage": "scikit-image", "PIL": "pillow", "yaml": "pyyaml",
             "serial": "pyserial", "termcolor": "termcolor", "tqdm": "tqdm", "simple_pid": "simple-pid",
             "filterpy": "filterpy", "transforms3d": "transforms3d"}  # fmt: skip
"""Modules course nodes import whose package on PyPI is known, by the module's name."""


def _source_line(where):
    """The source text at ``file:line``, or ''."""
    import linecache

    path, _, line = where.rpartition(":")
    return linecache.getline(path, int(line)).strip() if line.isdigit() else ""


def _imported(line):
    """The top-level modules an import statement's text imports, or None when it is no import statement."""
    import ast

    try:
        tree = ast.parse(line)
    except SyntaxError:
        return None
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.append(node.module)
    return names or None


def _package_root(node_dir):
    """The node's ROS package: the nearest folder up from the node's with a package.xml (three levels at most),
    else the folder above the node's."""
    here = node_dir
    for _ in range(4):
        if os.path.isfile(os.path.join(here, "package.xml")):
            return here
        up = os.path.dirname(here)
        if up == here:
            break
        here = up
    return os.path.dirname(node_dir)


def _found_in(root, top, depth=4):
    """The first ``top.py`` or ``top/`` package under ``root`` (``depth`` folders down at most), or None."""
    if depth < 0 or not os.path.isdir(root):
        return None
    try:
        entries = sorted(os.listdir(root))
    except OSError:
        return None
    if top + ".py" in entries:
        return os.path.join(root, top + ".py")
    if top in entries and os.path.isfile(os.path.join(root, top, "__init__.py")):
        return os.path.join(root, top)
    for entry in entries:
        path = os.path.join(root, entry)
        if (
            not entry.startswith((".", "_"))
            and entry not in ("build", "devel", "install", "log")
            and os.path.isdir(path)
        ):
            found = _found_in(path, top, depth - 1)
            if found is not None:
                return found
    return None


def missing_module(exc):
    """The one line for ``exc``, a module the node's own code imports that its interpreter cannot find, or None
    when ``exc`` is anything else (the node's traceback then says what it is)."""
    if not isinstance(exc, ModuleNotFoundError) or not exc.name:
        return None
    where = node_frame(exc)
    if where is None:
        return None
    top = exc.name.partition(".")[0]
    if top != exc.name:
        import importlib.util

        try:
            if importlib.util.find_spec(top) is not None:  # a submodule the package lacks: its traceback says so
                return None
        except (ImportError, ValueError):
            pass
    imported = _imported(_source_line(where)) or [exc.name]
    named = [name for name in imported if name.partition(".")[0] == top]
    head = f"{where} imports {named[0]}" if named else f"{where} imports {imported[0]}, which needs {exc.name},"
    python = sys.executable
    pip = PIP_NAMES.get(top)
    if pip is not None:
        extra = " (or mailsim[ros])" if top in ROS_EXTRA else ""
        return f"{head}, which {python} lacks: pip install {pip}{extra}, or --python an interpreter that has it"
    node_dir = os.path.dirname(where.rpartition(":")[0])
    found = _found_in(_package_root(node_dir), top)
    if found is not None:
        folder = os.path.dirname(found)
        return (
            f"{head}, a module of the node's own package that is not beside it: it is {found}; put its folder on "
            f"the path, as catkin's devel space does (PYTHONPATH={folder} mailsim ros ...), or move it beside the node"
        )
    return (
        f"{head}, which neither {python} nor the node's folder has: install the package that provides it, put "
        f"{top}.py beside the node, or --python an interpreter that has it"
    )


_REMOVED_NAMES = {
    **dict.fromkeys(("float", "int", "bool", "object", "str", "long", "unicode", "complex"), "1.24"),
    "asscalar": "1.23",
    "typeDict": "1.21",
    "msort": "2.0",
}
"""numpy's removed module attributes whose error does not say when, by name: the release that removed them."""


def removed_behaviour(exc, tb_line=None):
    """One line when ``exc`` is numpy refusing what an older numpy allowed, saying so and how to run the node
    under that numpy (``tb_line``: the source of the traceback's last line, if known), or None."""
    numpy = sys.modules.get("numpy")
    if numpy is None:
        return None
    text = str(exc)
    since = what = None
    if isinstance(exc, AttributeError):
        found = re.match(r"`np\.(\w+)` was removed in the NumPy 2\.0 release", text)
        if found:
            since, what = "2.0", f"np.{found.group(1)}"
        found = re.match(r"module 'numpy' has no attribute '(\w+)'", text)
        if found and found.group(1) in _REMOVED_NAMES:
            since, what = _REMOVED_NAMES[found.group(1)], f"np.{found.group(1)}"
    elif isinstance(exc, ValueError):
        line = tb_line if tb_line is not None else _last_line(exc)
        if text.startswith("operands could not be broadcast together") and ("==" in line or "!=" in line):
            since = "1.25"
            what = "comparing arrays of different shapes with == or !=, which returned one False or True before"
        elif "The requested array has an inhomogeneous shape" in text:
            since, what = "1.24", "an array of rows of different lengths, which made an object array before"
    if since is None:
        return None
    return (
        f"mailsim: this is numpy behaviour that numpy {since} removed ({what}); {sys.executable} has numpy "
        f"{numpy.__version__}: run the node under an interpreter with an older numpy, --python PATH "
        f"(e.g. a venv made with pip install 'numpy<{since}')"
    )


def _last_line(exc):
    """The source of the last line of ``exc``'s traceback."""
    tb = exc.__traceback__
    if tb is None:
        return ""
    while tb.tb_next is not None:
        tb = tb.tb_next
    return _source_line(f"{tb.tb_frame.f_code.co_filename}:{tb.tb_lineno}")


def callback_name(callback):
    """A callback's name as a person would say it: ``MailRobot.colour_callback``, ``on_line``, ``<lambda>``."""
    return getattr(callback, "__qualname__", None) or type(callback).__qualname__


def fail_if_missing(exc):
    """Whether ``exc``, raised in a callback, is a module the interpreter lacks: the process then fails with that
    one line (bad input), where the client library would log the error and go on."""
    text = missing_module(exc)
    if text is None:
        return False
    GRAPH.fail(State.UNSUPPORTED, text, exc)
    return True


def raised(node, callback, exc):
    """A callback of ``node`` (its number) raised ``exc``, which the client library has logged as its own does:
    mailsim is told, to sum repeated ones up and to say what numpy removed, once."""
    lines = str(exc).splitlines()
    error = type(exc).__name__ + (f": {lines[0].strip()}" if lines else "")
    GRAPH.emit(Raised(SCHED.now, node, callback_name(callback), error, node_frame(exc), removed_behaviour(exc)))


def crash_text(exc, traceback_text):
    """The text of a node whose main thread raised ``exc``: its traceback, and a line on what numpy removed."""
    hint = removed_behaviour(exc)
    return traceback_text if hint is None else traceback_text.rstrip("\n") + "\n" + hint + "\n"


__all__ = ["callback_name", "crash_text", "fail_if_missing", "missing_module", "raised", "removed_behaviour"]
