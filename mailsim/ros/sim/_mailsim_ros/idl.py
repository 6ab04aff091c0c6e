"""TEMPORARY STUB (not committed): ROS 2 message classes for testing rclpy."""

import array

TYPES = {}
_SEQ = {"float64": "d", "float32": "f", "int32": "i", "uint32": "I", "int64": "q", "uint8": "B"}
_DEF = {"float64": 0.0, "float32": 0.0, "string": "", "bool": False}


class Msg:
    __slots__ = ()

    def __init__(self, **kw):
        for name, kind in self._fields:
            if name in kw:
                v = kw[name]
            elif kind.endswith("[]"):
                el = kind[:-2]
                v = array.array(_SEQ[el]) if el in _SEQ else []
            elif kind in TYPES:
                v = TYPES[kind]()
            else:
                v = _DEF.get(kind, 0)
            object.__setattr__(self, name, v)

    def __eq__(self, o):
        return type(o) is type(self) and all(getattr(self, n) == getattr(o, n) for n, _ in self._fields)

    def __repr__(self):
        return (
            f"{self._type.split('/')[0]}.msg.{type(self).__name__}("
            + ", ".join(f"{n}={getattr(self, n)!r}" for n, _ in self._fields)
            + ")"
        )


def define(name, fields):
    cls = type(name.split("/")[-1], (Msg,), {"__slots__": [f for f, _ in fields], "_fields": fields, "_type": name})
    TYPES[name] = cls
    return cls


def type_name(cls):
    return cls._type


def is_message_class(cls):
    return isinstance(cls, type) and issubclass(cls, Msg)


def to_wire(v):
    if isinstance(v, Msg):
        d = {"_t": v._type}
        for n, _ in v._fields:
            d[n] = to_wire(getattr(v, n))
        return d
    if isinstance(v, (list, tuple, array.array)):
        return [to_wire(x) for x in v]
    return v


def from_wire(d, kind=None):
    if isinstance(d, dict) and "_t" in d:
        cls = TYPES[d["_t"]]
        kw = {}
        for n, k in cls._fields:
            val = d[n]
            if k.endswith("[]") and k[:-2] in _SEQ:
                val = array.array(_SEQ[k[:-2]], val)
            elif k.endswith("[]"):
                val = [from_wire(x) for x in val]
            elif isinstance(val, dict):
                val = from_wire(val)
            kw[n] = val
        return cls(**kw)
    return d
