"""launch_ros.utilities: namespaces as launch_ros combines them, and parameters as it reads them."""

from collections.abc import Mapping, Sequence

from launch import Substitution
from launch.utilities import normalize_to_list_of_substitutions, perform_substitutions, yaml_value


def prefix_namespace(base_ns, ns):
    """``ns`` prefixed with ``base_ns`` if it is relative (None if both are None), trailing slashes stripped."""
    if base_ns is None and ns is None:
        return None
    if ns is None:
        combined = base_ns
    elif not base_ns or ns.startswith("/"):
        combined = ns
    else:
        combined = ("" if base_ns == "/" else base_ns) + "/" + ns
    return combined if combined == "/" else combined.rstrip("/")


def make_namespace_absolute(ns):
    if ns is None:
        return None
    return ns if ns.startswith("/") else "/" + ns


def yaml_text(value):
    """``value`` written as YAML, as launch_ros writes a ``-p`` rule's value."""
    try:
        import yaml
    except ImportError:
        return str(value).lower() if isinstance(value, bool) else str(value)
    return yaml.dump(value)


def normalize_parameter_dict(parameters, prefix=None):
    """A dict of parameters with nested dicts flattened (``a: {b: 1}`` is ``a.b``), as launch_ros normalises it:
    each name a list of substitutions, each value a plain value, a list of substitutions (``('subs', [...])``),
    or a list of such (``('list', [...])``)."""
    if not isinstance(parameters, Mapping):
        raise TypeError("expected dict")
    out = []
    for name, value in parameters.items():
        name = normalize_to_list_of_substitutions(name)
        if prefix:
            from launch.substitutions import TextSubstitution

            name = [*prefix, TextSubstitution(text="."), *name]
        if isinstance(value, Mapping):
            out += normalize_parameter_dict(value, name)
            continue
        out.append((name, _normalize_value(value)))
    return out


def _normalize_value(value):
    from .parameter_descriptions import ParameterValue

    if isinstance(value, ParameterValue):
        return ("described", value)
    if isinstance(value, str):
        return ("plain", value)
    if isinstance(value, Substitution):
        return ("subs", [value])
    if isinstance(value, (bool, int, float)):
        return ("plain", value)
    if isinstance(value, bytes):
        raise TypeError("a bytes parameter is not simulated by mailsim; give a str or a list of ints")
    if isinstance(value, Sequence):
        kinds = set()
        for item in value:
            if isinstance(item, Substitution):
                kinds.add(Substitution)
            elif isinstance(item, (str, bool, int, float)):
                kinds.add(type(item))
            elif isinstance(item, Sequence):
                kinds.add(tuple)
            else:
                raise TypeError(f"Expected 'subvalue' to be one of [float, int, str, bool, Substitution], got {item!r}")
        if kinds == {int}:
            return ("plain", [int(v) for v in value])
        if kinds in ({float}, {int, float}):
            return ("plain", [float(v) for v in value])
        if Substitution in kinds and kinds <= {str, Substitution}:
            return ("subs", normalize_to_list_of_substitutions(list(value)))
        if kinds == {bool}:
            return ("plain", list(value))
        items = []
        for item in value:
            if isinstance(item, (str, bool, int, float)):
                items.append(("plain", item))
            else:
                items.append(("subs", normalize_to_list_of_substitutions(item)))
        return ("list", items)
    raise TypeError(f"Unexpected type for parameter value {value!r}")


def _uniform(items):
    if not items:
        return False
    kind = type(items[0])
    return kind in (bool, int, float, str) and all(type(item) is kind for item in items)


def evaluate_parameter_dict(context, normalized):
    """The parameters' names and values, their substitutions performed and read as YAML, as launch_ros does."""
    out = {}
    for name_subs, (kind, value) in normalized:
        name = perform_substitutions(context, name_subs)
        if kind == "plain":
            if isinstance(value, list) and not value:
                raise TypeError(f"Expected a non-empty sequence for parameter '{name}'")
            out[name] = value
        elif kind == "described":
            out[name] = value.evaluate(context)
        elif kind == "subs":
            out[name] = _typed(perform_substitutions(context, value), name)
        else:
            read = [item if k == "plain" else yaml_value(perform_substitutions(context, item)) for k, item in value]
            if not _uniform(read):
                raise TypeError(
                    "Expected a non-empty sequence, with items of uniform type. Allowed sequence item types are bool, "
                    f'int, float, str. Got inconsistent input for "{name}"'
                )
            out[name] = read
    return out


def _typed(text, name):
    try:
        value = yaml_value(text or "''")
    except Exception:
        raise TypeError(
            f"Unable to parse the value of parameter {name} as yaml. If the parameter is meant to be a string, try "
            "wrapping it in launch_ros.parameter_descriptions.ParameterValue(value, value_type=str)"
        ) from None
    if isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, list):
        if not _uniform(value):
            raise TypeError(
                "Expected a non-empty sequence, with items of uniform type. Allowed sequence item types are bool, "
                f'int, float, str. Got inconsistent input for "{name}"'
            )
        return value
    raise TypeError(
        f"Allowed value types are bytes, bool, int, float, str, Sequence[bool], Sequence[int], Sequence[float], "
        f'Sequence[str]. Got {type(value)} for "{name}". If the parameter is meant to be a string, try wrapping it in '
        "launch_ros.parameter_descriptions.ParameterValue(value, value_type=str)"
    )


__all__ = [
    "evaluate_parameter_dict",
    "make_namespace_absolute",
    "normalize_parameter_dict",
    "prefix_namespace",
    "yaml_text",
    "yaml_value",
]
