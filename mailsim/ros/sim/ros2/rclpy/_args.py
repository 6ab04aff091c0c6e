"""ROS 2's command-line arguments, as rcl reads them: ``--ros-args -r FROM:=TO -p NAME:=VALUE ... [--]``.

Inside a ``--ros-args`` section (to ``--`` or the end): remappings ``-r``/``--remap [node:]from:=to``
(``__node:=``, ``__ns:=`` rename the node and its namespace), parameters ``-p``/``--param [node:]name:=value``
(the value read as YAML), ``--params-file FILE``, ``--log-level [logger:=]level``, and the flags rcl takes
and mailsim ignores (``--enable-rosout-logs`` and the like, ``-e``/``--enclave VALUE``). Anything else there
fails as rcl fails. Outside the sections, arguments are the node's own (``name:=value`` too, since Foxy).
"""

from __future__ import annotations

from .exceptions import RCLError
from .parameter import yaml_value

_FLAGS = {
    "--enable-rosout-logs", "--disable-rosout-logs", "--enable-stdout-logs", "--disable-stdout-logs",
    "--enable-external-lib-logs", "--disable-external-lib-logs",
}  # fmt: skip
_WITH_VALUE = {"-e", "--enclave", "--log-file-name", "--log-config-file"}


class RosArgs:
    """What a command line's ROS sections say."""

    def __init__(self):
        self.remaps = []
        """(node or None, from, to)"""
        self.params = []
        """(node or None, name, value)"""
        self.params_files = []
        self.log_levels = []
        """(logger name or '', level name)"""

    def extend(self, other):
        self.remaps += other.remaps
        self.params += other.params
        self.params_files += other.params_files
        self.log_levels += other.log_levels


def _rule(text, flag):
    """``[node:]name:=value`` as (node or None, name, value)."""
    if ":=" not in text:
        raise RCLError(f"Failed to parse ROS arguments: Couldn't parse '{text}' after '{flag}'")
    head, _, value = text.partition(":=")
    node, _, name = head.rpartition(":")
    if not name:
        raise RCLError(f"Failed to parse ROS arguments: Couldn't parse '{text}' after '{flag}'")
    return (node or None), name, value


def parse(argv, *, implicit=False):
    """The ROS arguments of ``argv`` (``implicit``: all of it is one ROS section, as a node's ``cli_args``)."""
    found = RosArgs()
    inside = implicit
    words = list(argv)
    i = 0
    while i < len(words):
        word = str(words[i])
        i += 1
        if not inside:
            inside = word == "--ros-args"
            continue
        if word == "--ros-args":
            continue
        if word == "--":
            inside = implicit
            continue
        if word in _FLAGS:
            continue
        if word in ("-r", "--remap", "-p", "--param", "--params-file", "--log-level", *_WITH_VALUE):
            if i >= len(words):
                raise RCLError(f"Failed to parse ROS arguments: Couldn't parse trailing {word} flag. No argument")
            value = str(words[i])
            i += 1
            if word in ("-r", "--remap"):
                found.remaps.append(_rule(value, word))
            elif word in ("-p", "--param"):
                node, name, text = _rule(value, word)
                found.params.append((node, name, yaml_value(text)))
            elif word == "--params-file":
                found.params_files.append(value)
            elif word == "--log-level":
                logger, _, level = value.rpartition(":=")
                found.log_levels.append((logger, level))
            continue
        raise RCLError(f"Failed to parse ROS arguments: Found unknown ROS argument '{word}'")
    return found


def remove(argv):
    """``argv`` without its ROS sections."""
    kept, inside = [], False
    for word in argv:
        if word == "--ros-args":
            inside = True
        elif inside and word == "--":
            inside = False
        elif not inside:
            kept.append(word)
    return kept


def params_from_file(path, node_fqn):
    """The parameters ``path`` (a ``--params-file``) gives the node named ``node_fqn``: name -> value."""
    try:
        import yaml
    except ImportError:
        raise RCLError(f"Failed to parse parameters file {path}: reading it needs PyYAML in this interpreter") from None
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise RCLError(f"Failed to parse global arguments: couldn't read parameters file {path}: {exc}") from None
    if not isinstance(doc, dict):
        raise RCLError(f"Failed to parse parameters file {path}: expected a mapping of node names")
    name = node_fqn.rpartition("/")[2]
    found = {}
    for key, section in doc.items():
        key = str(key)
        if key not in ("/**", name, node_fqn, "/**/" + name, node_fqn.lstrip("/")):
            continue
        params = section.get("ros__parameters") if isinstance(section, dict) else None
        if isinstance(params, dict):
            found.update(_flatten(params))
    return found


def _flatten(tree, prefix=""):
    out = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(_flatten(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out
