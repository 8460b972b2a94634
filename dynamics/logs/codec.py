"""Message encodings of the MCAP logs: CDR with ``ros2msg`` schemas (default) and JSON with JSON Schema.

A message type is a :class:`MessageDef`: a ROS 2 type name and its fields, each a primitive
(``float64``, ``int32``, ``uint32``, ``uint8``, ``string``), a nested message type, or an unbounded
sequence of either (``float64[]``). The same definition gives

* **CDR** (OMG Common Data Representation, little-endian, the ROS 2 wire format; OMG DDS-XTypes 1.3,
  section 7.4.3 "XCDR1"): a 4-byte encapsulation header ``00 01 00 00``, then the fields in order,
  each primitive aligned to its size (at most 8) relative to the end of the header; a string is a
  ``uint32`` length including the terminating NUL, the bytes and the NUL; a sequence is a ``uint32``
  count and its elements. Schema: the ``ros2msg`` text (the ``.msg`` definition, dependencies after a
  line of 80 ``=`` and ``MSG: <type>``), as the MCAP ROS 2 profile specifies.
* **JSON**: one object per message; arrays as JSON arrays; schema: JSON Schema restricted to what
  Foxglove / Lichtblick's ``parseJsonSchema`` accepts (one ``type`` string per field). JSON has no
  NaN/Infinity: a non-finite float is written as ``null`` and its kind recorded in
  ``nonfinite: {"<field>": [[index, "nan" | "inf" | "-inf"], ...]}`` (``index`` -1 for a scalar).

Float64 arrays are encoded and decoded with numpy (``tobytes`` / ``frombuffer``), so a block of samples
costs a copy, not a Python loop.
"""

from __future__ import annotations

import json
import math
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics.logs._common import LogError

__all__ = ["Field", "MessageDef", "Codec", "CDR", "JSON", "CODECS", "codec", "TIME"]

_PRIM = {"float64": ("<d", 8), "int32": ("<i", 4), "uint32": ("<I", 4), "uint8": ("<B", 1)}
_CDR_HEADER = b"\x00\x01\x00\x00"
_SEPARATOR = "=" * 80


@dataclass(frozen=True)
class Field:
    """One field: ``name`` and ``type`` (primitive, message type name, either with ``[]``)."""

    name: str
    type: str
    description: str = ""

    @property
    def base(self) -> str:
        return self.type[:-2] if self.type.endswith("[]") else self.type

    @property
    def is_array(self) -> bool:
        return self.type.endswith("[]")


@dataclass(frozen=True)
class MessageDef:
    """A message type: ROS 2 name ``pkg/msg/Name`` and fields; ``deps`` are its nested types."""

    name: str
    fields: tuple[Field, ...]
    deps: tuple[MessageDef, ...] = ()

    def dep(self, name: str) -> MessageDef:
        for d in self._all_deps():
            if d.name == name or d.name.replace("/msg/", "/") == name:
                return d
        raise KeyError(f"{self.name}: no nested type {name!r}")

    def _all_deps(self) -> list[MessageDef]:
        out: list[MessageDef] = []
        for d in self.deps:
            out += [d, *d._all_deps()]
        return out

    def ros2msg(self) -> str:
        """The ``ros2msg`` schema text (MCAP ROS 2 profile)."""
        parts = ["\n".join(f"{f.type.replace('/msg/', '/')} {f.name}" for f in self.fields)]
        seen: set[str] = set()
        for d in self._all_deps():
            if d.name not in seen:
                seen.add(d.name)
                body = "\n".join(f"{f.type.replace('/msg/', '/')} {f.name}" for f in d.fields)
                parts.append(f"{_SEPARATOR}\nMSG: {d.name.replace('/msg/', '/')}\n{body}")
        return "\n".join(parts) + "\n"


#: ``builtin_interfaces/msg/Time`` (ROS 2): seconds and nanoseconds since the epoch.
TIME = MessageDef("builtin_interfaces/msg/Time", (Field("sec", "int32"), Field("nanosec", "uint32")))


# ---------------------------------------------------------------------- CDR
class _Writer:
    def __init__(self) -> None:
        self.buf = bytearray(_CDR_HEADER)

    def align(self, n: int) -> None:
        pad = (-(len(self.buf) - 4)) % n
        if pad:
            self.buf += b"\x00" * pad

    def prim(self, kind: str, value: Any) -> None:
        fmt, size = _PRIM[kind]
        self.align(size)
        self.buf += struct.pack(fmt, value)

    def string(self, s: str) -> None:
        data = s.encode()
        self.prim("uint32", len(data) + 1)
        self.buf += data + b"\x00"


def _cdr_put(w: _Writer, msg: MessageDef, values: Mapping[str, Any]) -> None:
    for f in msg.fields:
        v = values[f.name]
        base = f.base
        if f.is_array:
            w.prim("uint32", len(v))
            if base == "float64":
                if len(v):
                    w.align(8)
                    w.buf += np.ascontiguousarray(v, dtype="<f8").tobytes()
            else:
                for item in v:
                    _cdr_item(w, msg, base, item)
        else:
            _cdr_item(w, msg, base, v)


def _cdr_item(w: _Writer, msg: MessageDef, base: str, v: Any) -> None:
    if base in _PRIM:
        w.prim(base, v)
    elif base == "string":
        w.string(v)
    else:
        _cdr_put(w, msg.dep(base), v)


class _Reader:
    def __init__(self, data: bytes) -> None:
        if bytes(data[:2]) != _CDR_HEADER[:2]:
            raise ValueError(f"not little-endian CDR (encapsulation header {bytes(data[:4])!r})")
        self.data = memoryview(data)
        self.pos = 4

    def align(self, n: int) -> None:
        self.pos += (-(self.pos - 4)) % n

    def prim(self, kind: str) -> Any:
        fmt, size = _PRIM[kind]
        self.align(size)
        (v,) = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return v

    def string(self) -> str:
        n = self.prim("uint32")
        s = bytes(self.data[self.pos : self.pos + n - 1]).decode()
        self.pos += n
        return s


def _cdr_get(r: _Reader, msg: MessageDef) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for f in msg.fields:
        base = f.base
        if f.is_array:
            n = r.prim("uint32")
            if base == "float64":
                if n:
                    r.align(8)
                out[f.name] = np.frombuffer(r.data, dtype="<f8", count=n, offset=r.pos).astype(np.float64)
                r.pos += 8 * n
            else:
                out[f.name] = [_cdr_get_item(r, msg, base) for _ in range(n)]
        else:
            out[f.name] = _cdr_get_item(r, msg, base)
    return out


def _cdr_get_item(r: _Reader, msg: MessageDef, base: str) -> Any:
    if base in _PRIM:
        return r.prim(base)
    if base == "string":
        return r.string()
    return _cdr_get(r, msg.dep(base))


# ---------------------------------------------------------------------- JSON
_JSON_TYPES = {
    "float64": "number",
    "int32": "integer",
    "uint32": "integer",
    "uint8": "integer",
    "string": "string",
}


def _json_schema_of(msg: MessageDef, root: MessageDef) -> dict[str, Any]:
    props: dict[str, Any] = {}
    for f in msg.fields:
        base = f.base
        item = {"type": _JSON_TYPES[base]} if base in _JSON_TYPES else _json_schema_of(root.dep(base), root)
        if f.description:
            item = {**item, "description": f.description}
        props[f.name] = {"type": "array", "items": item} if f.is_array else item
    return {"type": "object", "properties": props, "required": [f.name for f in msg.fields]}


def _json_values(msg: MessageDef, root: MessageDef, values: Mapping[str, Any], nonfinite: dict) -> dict:
    out: dict[str, Any] = {}
    for f in msg.fields:
        v = values[f.name]
        if f.base == "float64":
            arr = np.asarray(v, dtype=np.float64)
            bad = ~np.isfinite(arr)
            if bad.any():
                idx = np.flatnonzero(bad) if f.is_array else np.array([-1])
                kinds = [_kind(float(x)) for x in np.atleast_1d(arr)[np.atleast_1d(bad)]]
                nonfinite[f.name] = [[int(i), k] for i, k in zip(idx.tolist(), kinds, strict=True)]
                arr = np.where(bad, 0.0, arr)
                lst = arr.tolist()
                if f.is_array:
                    for i in idx.tolist():
                        lst[i] = None
                    out[f.name] = lst
                else:
                    out[f.name] = None
            else:
                out[f.name] = arr.tolist()
        elif f.base in _JSON_TYPES:
            out[f.name] = list(v) if f.is_array else v
        else:
            sub = root.dep(f.base)
            out[f.name] = (
                [_json_values(sub, root, x, {}) for x in v] if f.is_array else _json_values(sub, root, v, {})
            )
    return out


def _kind(x: float) -> str:
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


_KIND_VALUE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _json_restore(msg: MessageDef, root: MessageDef, body: dict) -> dict[str, Any]:
    nonfinite = body.get("nonfinite", {})
    out: dict[str, Any] = {}
    for f in msg.fields:
        v = body[f.name]
        if f.base == "float64":
            if f.is_array:
                arr = np.array([math.nan if x is None else x for x in v], dtype=np.float64)
                for i, kind in nonfinite.get(f.name, []):
                    arr[i] = _KIND_VALUE[kind]
                out[f.name] = arr
            else:
                out[f.name] = _KIND_VALUE[nonfinite[f.name][0][1]] if v is None else float(v)
        elif f.base in _JSON_TYPES:
            out[f.name] = v
        else:
            sub = root.dep(f.base)
            out[f.name] = (
                [_json_restore(sub, root, x) for x in v] if f.is_array else _json_restore(sub, root, v)
            )
    return out


# ---------------------------------------------------------------------- codecs
@dataclass(frozen=True)
class Codec:
    """A message encoding: its MCAP ``message_encoding`` and ``schema_encoding`` names."""

    name: str
    message_encoding: str
    schema_encoding: str

    def schema(self, msg: MessageDef) -> bytes:
        """Schema data of ``msg`` in this codec's schema encoding."""
        if self.name == "cdr":
            return msg.ros2msg().encode()
        schema = _json_schema_of(msg, msg)
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema["title"] = msg.name
        if any(f.base == "float64" for f in msg.fields):
            schema["properties"]["nonfinite"] = {
                "type": "object",
                "description": "present only when a float is non-finite: field -> [[index, kind]] "
                "(the value itself is null; index -1 for a scalar field)",
            }
        return json.dumps(schema).encode()

    def encode(self, msg: MessageDef, values: Mapping[str, Any]) -> bytes:
        """Bytes of one message with ``values`` (field name -> value; arrays as numpy or lists)."""
        if self.name == "cdr":
            w = _Writer()
            _cdr_put(w, msg, values)
            return bytes(w.buf)
        nonfinite: dict[str, Any] = {}
        body = _json_values(msg, msg, values, nonfinite)
        if nonfinite:
            body["nonfinite"] = nonfinite
        return json.dumps(body, allow_nan=False, separators=(",", ":")).encode()

    def decode(self, msg: MessageDef, data: bytes) -> dict[str, Any]:
        """Field values of one message (float64 arrays as numpy arrays, exactly as encoded)."""
        if self.name == "cdr":
            return _cdr_get(_Reader(data), msg)
        return _json_restore(msg, msg, json.loads(data))


CDR = Codec("cdr", "cdr", "ros2msg")
JSON = Codec("json", "json", "jsonschema")
#: encodings by name (``write_mcap(..., encoding=...)``)
CODECS: dict[str, Codec] = {c.name: c for c in (CDR, JSON)}


def codec(name: str) -> Codec:
    """The codec called ``name`` (``"cdr"`` or ``"json"``).

    Parameters
    ----------
    name : str
        ``"cdr"`` or ``"json"``.

    Returns
    -------
    Codec
        The message codec.
    """
    try:
        return CODECS[name]
    except (KeyError, TypeError):
        raise LogError(f"encoding must be one of {sorted(CODECS)}; got {name!r}") from None
