"""launch.utilities: substitutions normalised and performed, as launch's own actions do it."""

from _mailsim_ros.plain import plain_value

from . import Substitution


def normalize_to_list_of_substitutions(subs):
    """A list of substitutions from a string, a substitution, or a list of either."""
    from .substitutions import TextSubstitution

    def normalize(x):
        if isinstance(x, Substitution):
            return x
        if isinstance(x, str):
            return TextSubstitution(text=x)
        raise TypeError(
            f"Failed to normalize given item of type '{type(x)}', when only 'str' or 'launch.Substitution' were "
            "expected."
        )

    if isinstance(subs, str):
        return [TextSubstitution(text=subs)]
    if isinstance(subs, Substitution):
        return [subs]
    try:
        items = list(subs)
    except TypeError:
        raise TypeError(
            f"Failed to normalize given item of type '{type(subs)}', when only 'str' or 'launch.Substitution' were "
            "expected."
        ) from None
    return [normalize(y) for y in items]


def perform_substitutions(context, subs):
    """The text the substitutions ``subs`` make, one after the other."""
    return "".join(context.perform_substitution(sub) for sub in subs)


def yaml_value(text):
    """``text`` read as YAML, as launch and launch_ros read a substitution's value (numbers and true/false alone
    without PyYAML)."""
    try:
        import yaml
    except ImportError:
        return plain_value(text)
    return yaml.safe_load(text)


def ensure_argument_type(argument, types, argument_name, caller=None):
    """Raise a TypeError, as launch does, if ``argument`` is none of ``types``."""
    types = types if isinstance(types, (list, tuple)) else [types]
    if not isinstance(argument, tuple(types)):
        of = f" of '{caller}'" if caller else ""
        names = ", ".join(t.__name__ for t in types)
        raise TypeError(f"Expected '{argument_name}'{of} to be one of [{names}], got {type(argument).__name__!r}")
