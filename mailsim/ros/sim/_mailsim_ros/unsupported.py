"""What mailsim does not simulate: a node that reaches for it stops with one line saying so.

Which packages the simulated client library has, and what to say of the ROS packages it has not, is the
client library's own description, ``_mailsim_client`` (beside its packages on the node's ``sys.path``).
"""

from __future__ import annotations

import sys
from importlib.machinery import PathFinder as _PathFinder

import _mailsim_client as CLIENT


class Unsupported(BaseException):
    """The node used something mailsim does not simulate (a BaseException: a node's ``except
    Exception`` must not swallow it)."""


def unsupported(what, instead=None):
    """Stop the node: ``what`` is not simulated."""
    raise Unsupported(f"{what} is not simulated by mailsim ({instead or 'mailsim simulates ' + CLIENT.SIMULATED})")


def _typo_of(name, names):
    """The one of ``names`` that ``name`` is likely a typo of, or None."""
    import difflib  # here: only a node that reaches for a missing name needs it

    close = difflib.get_close_matches(name, [n for n in names if not n.startswith("_")], 1, 0.8)
    return close[0] if close else None


def missing(module, name, names, instead=None):
    """Stop the node at ``module.name``, a name the simulated ``module`` (whose names are ``names``) lacks:
    a typo of one of them is Python's own AttributeError, with its suggestion; anything else is not simulated."""
    typo = _typo_of(name, names) if instead is None else None
    if typo is not None:
        if sys.version_info >= (3, 12):  # its traceback adds the suggestion itself, from name and obj
            raise AttributeError(f"module {module!r} has no attribute {name!r}", name=name, obj=sys.modules[module])
        raise AttributeError(f"module {module!r} has no attribute {name!r}. Did you mean: {typo!r}?")
    unsupported(f"{module}.{name}", instead)


SIM_PACKAGES = (*CLIENT.PACKAGES, "_mailsim_ros", "_mailsim_client")


class _Finder:
    """A meta path finder (``find_spec`` is all the import system asks of one; the ``importlib.abc`` base
    class would cost the node's start-up a dozen modules it may never use)."""

    def find_spec(self, fullname, path, target=None):
        top = fullname.split(".")[0]
        if top in SIM_PACKAGES:
            if path is not None and _PathFinder.find_spec(fullname, path) is None:  # std_msgs.srv, rospy.impl
                parent, _, last = fullname.rpartition(".")
                typo = _typo_of(last, dir(sys.modules[parent])) if parent in sys.modules else None
                if typo is not None:  # from std_msgs.msg import Strng
                    raise ImportError(f"cannot import name {last!r} from {parent!r}. Did you mean: {typo!r}?")
                unsupported(f"import {fullname}", CLIENT.MODULE_INSTEAD.get(fullname.split(".")[1]))
            return
        if top in CLIENT.INSTEAD or top in CLIENT.ROS_PACKAGES or top.endswith(("_msgs", "_srvs")):
            unsupported(f"import {fullname}", CLIENT.INSTEAD.get(top))
        return


def install():
    """Refuse every import of a ROS package mailsim does not simulate."""
    sys.meta_path.insert(0, _Finder())
