"""A simulated message module (``std_msgs.msg``) whose classes are made when the node first uses them."""

from __future__ import annotations


def message_module(module, namespace, names, get):
    """``__getattr__`` and ``__dir__`` for ``module``, whose globals are ``namespace``, with the classes of
    ``names`` (``get(name)`` makes one): each is made when first asked for, and kept in ``namespace``; a name
    not among them stops the node (:func:`~_mailsim_ros.unsupported.missing`)."""
    names = sorted(names)
    known = frozenset(names)

    def __getattr__(name):
        if name in known:
            cls = namespace[name] = get(name)
            return cls
        if name == "__all__":  # from std_msgs.msg import *
            return list(names)
        if name.startswith("__"):
            raise AttributeError(name)
        from .unsupported import missing  # here: only a node that reaches for a name not here needs it

        return missing(module, name, __dir__())

    def __dir__():
        return sorted({*namespace, *names})

    return __getattr__, __dir__
