"""Dataclass plumbing shared by every API type: decoding a JSON object into a dataclass
(tolerant of fields a newer server adds), encoding one back (omitting unset fields), and
checking argument types before a request is sent.

A field's JSON type comes from its annotation: float -> number (an int is accepted), int ->
integer, bool -> boolean, str -> string, list/List[X] -> array, dict/Dict -> object, another
Record -> that object, Any -> anything. `field(metadata=...)` may add ``nullable`` (None is
sent as JSON null rather than omitted), ``enum`` (the allowed strings) and ``json`` (the
JSON name when it differs from the Python one).
"""

import dataclasses
import math
import typing
from typing import Any


class _Unset:
    """Marks an argument that was not given (distinct from None, which may mean JSON null)."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self):
        return "UNSET"

    def __bool__(self):
        return False


UNSET = _Unset()


def json_name(f):
    return f.metadata.get("json", f.name)


def _is_record(t):
    return isinstance(t, type) and issubclass(t, Record)


def _strip_optional(t):
    if typing.get_origin(t) is typing.Union:
        args = [a for a in typing.get_args(t) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return t


def json_type(t):
    """The JSON schema type name of a (non-optional) annotation, or None for Any / unions."""
    t = _strip_optional(t)
    origin = typing.get_origin(t) or t
    if t is Any or origin is typing.Union:
        return None
    if origin is bool:
        return "boolean"
    if origin is int:
        return "integer"
    if origin is float:
        return "number"
    if origin is str:
        return "string"
    if origin in (list, tuple):
        return "array"
    if origin is dict or _is_record(origin):
        return "object"
    return None


def record_fields(cls):
    """(field, resolved annotation) for every API field of a Record class (not `extra`)."""
    hints = typing.get_type_hints(cls)
    return [(f, hints[f.name]) for f in dataclasses.fields(cls) if f.name != "extra"]


def _decode_value(t, value):
    if value is None:
        return None
    t = _strip_optional(t)
    origin = typing.get_origin(t)
    if _is_record(t) and isinstance(value, dict):
        return t.from_dict(value)
    if origin in (list, tuple) and isinstance(value, list):
        args = typing.get_args(t)
        if args and _is_record(args[0]):
            return [_decode_value(args[0], v) for v in value]
        return value
    if t is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def _type_ok(t, value):
    """Whether `value` may be sent as a field annotated `t` (shallow for containers)."""
    t = _strip_optional(t)
    origin = typing.get_origin(t) or t
    if t is Any or origin is typing.Union:
        return True
    if origin is bool:
        return isinstance(value, bool)
    if origin is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if origin is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if origin is str:
        return isinstance(value, str)
    if origin in (list, tuple):
        return isinstance(value, (list, tuple))
    if origin is dict:
        return isinstance(value, dict)
    if _is_record(origin):
        return isinstance(value, (origin, dict))
    return True


_TYPE_WORDS = {"boolean": "a bool", "integer": "an int", "number": "a number (int or float)",
               "string": "a str", "array": "a list", "object": "a dict"}


def check_value(where, t, value, nullable=False, enum=None):
    """Raise TypeError/ValueError naming `where` if `value` cannot be sent as type `t`."""
    if value is None:
        if nullable:
            return
        raise TypeError(f"{where} must not be None")
    if not _type_ok(t, value):
        word = _TYPE_WORDS.get(json_type(t), "a " + getattr(t, "__name__", str(t)))
        raise TypeError(f"{where} must be {word}, got {type(value).__name__} {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{where} must be finite, got {value!r}")
    if enum is not None and isinstance(value, str) and value not in enum:
        raise ValueError(f"{where} must be one of {', '.join(enum)}; got {value!r}")
    inner = _strip_optional(t)
    if typing.get_origin(inner) in (list, tuple):
        args = typing.get_args(inner)
        if args:
            for i, item in enumerate(value):
                check_value(f"{where}[{i}]", args[0], item)
    if _is_record(inner) and isinstance(value, inner):
        value.validate(where)


@dataclasses.dataclass
class Record:
    """Base of every API dataclass. Unknown JSON fields land in `extra` (never an error)."""

    extra: dict = dataclasses.field(default_factory=dict, repr=False, compare=False,
                                    kw_only=True)

    @classmethod
    def from_dict(cls, data):
        if isinstance(data, cls):
            return data
        if not isinstance(data, dict):
            raise TypeError(f"{cls.__name__} needs a JSON object, got {type(data).__name__}")
        kwargs, known = {}, set()
        for f, t in record_fields(cls):
            name = json_name(f)
            known.add(name)
            if name in data:
                kwargs[f.name] = _decode_value(t, data[name])
        extra = {k: v for k, v in data.items() if k not in known}
        return cls(**kwargs, extra=extra)

    def to_dict(self):
        """The JSON object: unset fields (and None unless the field is nullable) are omitted;
        `extra` entries are sent as they are (for fields this client does not know yet)."""
        out = {}
        for f, _ in record_fields(self.__class__):
            v = getattr(self, f.name)
            if v is UNSET or (v is None and not f.metadata.get("nullable")):
                continue
            out[json_name(f)] = _encode_value(v)
        for k, v in (self.extra or {}).items():
            out.setdefault(k, _encode_value(v))
        return out

    def validate(self, where=None):
        """Raise TypeError/ValueError if a set field has the wrong type or is not finite."""
        where = where or self.__class__.__name__
        for f, t in record_fields(self.__class__):
            v = getattr(self, f.name)
            if v is UNSET or (v is None and not f.metadata.get("nullable")):
                continue
            # Enum values are the server's to judge (a newer server may accept more).
            check_value(f"{where}.{json_name(f)}", t, v, f.metadata.get("nullable", False))
        return self


def _encode_value(v):
    if isinstance(v, Record):
        return v.to_dict()
    if isinstance(v, (list, tuple)):
        return [_encode_value(x) for x in v]
    if isinstance(v, dict):
        return {k: _encode_value(x) for k, x in v.items()}
    return v


def opt(*, nullable=False, enum=None, json=None, default=None):
    """A Record field that may be absent (default None)."""
    md = {}
    if nullable:
        md["nullable"] = True
    if enum is not None:
        md["enum"] = tuple(enum)
    if json is not None:
        md["json"] = json
    return dataclasses.field(default=default, metadata=md)
