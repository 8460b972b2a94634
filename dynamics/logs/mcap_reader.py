"""Reading MCAP logs back into arrays: format 3 (signal blocks, CDR or JSON) and formats 1-2 (one JSON
message per sample). A file whose ``itvms.status`` is not ``complete`` is refused unless asked for."""

from __future__ import annotations

import json
import math
import os
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.logs._common import IncompleteLogWarning, LogError, decoding, zero_series
from dynamics.logs.codec import CODECS, Field, MessageDef
from dynamics.logs.mcap_writer import FORMAT, FORMAT_VERSION, TABLE_ATTACHMENT
from itvms.docstrings import fill

__all__ = [
    "read_mcap",
    "read_mcap_records",
    "read_mcap_table_npz",
    "list_cases",
    "state_topic",
    "table_topic",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "path": """\
path : path
    The MCAP file.""",
    "case": """\
case : str
    Case name.""",
}

_MAGIC = b"\x89MCAP0\r\n"


@fill(_DOC)
def state_topic(case: str) -> str:
    """Topic of the per-sample state messages of formats 1-2 (``/<case>/state``).

    Parameters
    ----------
    %(case)s

    Returns
    -------
    state_topic : str
        The topic.
    """
    return f"/{case}/state"


@fill(_DOC)
def table_topic(case: str) -> str:
    """Topic of the stiffness-table message of format 2 (``/<case>/stiffness_table``).

    Parameters
    ----------
    %(case)s

    Returns
    -------
    table_topic : str
        The topic.
    """
    return f"/{case}/stiffness_table"


def _check_complete(path: Path) -> None:
    if not path.is_file():
        raise LogError(f"path must be an existing MCAP file; got {str(path)!r}")
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(8)
        if head != _MAGIC:
            raise LogError(f"{str(path)!r} is not an MCAP file (magic {head!r})")
        f.seek(max(0, size - 8))
        tail = f.read(8)
    if size < 16 or tail != _MAGIC:
        raise LogError(
            f"{str(path)!r} has no MCAP footer: its writer was killed or the file was cut short. "
            "Recover its complete chunks with dynamics.logs.recover_mcap(src, dst) and read dst."
        )


@fill(_DOC)
@decoding("MCAP")
def read_mcap_records(path: str | os.PathLike) -> dict[str, dict[str, str]]:
    """Metadata records of a finished MCAP file (name -> key/value strings; a repeated name keeps its last).

    Parameters
    ----------
    %(path)s

    Returns
    -------
    read_mcap_records : dict
        ``{record name: {key: value}}`` (strings).
    """
    from mcap.reader import make_reader

    p = Path(path)
    _check_complete(p)
    with open(p, "rb") as f:
        return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}


@fill(_DOC)
@decoding("MCAP")
def read_mcap_table_npz(path: str | os.PathLike, case: str | None = None) -> bytes | None:
    """Bytes of the stiffness-table attachment (of ``case`` when the file holds several), or ``None``.

    Load it with ``numpy.load(io.BytesIO(data), allow_pickle=False)`` or ``StiffnessTable.load``.

    Parameters
    ----------
    %(path)s
    case : str, optional
        Case name (None: the only or first one).

    Returns
    -------
    read_mcap_table_npz : bytes or None
        The ``.npz`` bytes of the table.
    """
    from mcap.reader import make_reader

    p = Path(path)
    _check_complete(p)
    names = {TABLE_ATTACHMENT} if case is None else {f"{case}_{TABLE_ATTACHMENT}", TABLE_ATTACHMENT}
    with open(p, "rb") as f:
        for att in make_reader(f).iter_attachments():
            if att.name in names or (case is None and att.name.endswith(TABLE_ATTACHMENT)):
                return bytes(att.data)
    return None


def _signal_channels(summary) -> list:
    return [
        c
        for c in (summary.channels.values() if summary else [])
        if c.metadata.get("format") == FORMAT and ("fields" in c.metadata)
    ]


@fill(_DOC)
@decoding("MCAP")
def list_cases(path: str | os.PathLike) -> list[str]:
    """Case names of the time histories in an MCAP log, in file order.

    Parameters
    ----------
    %(path)s

    Returns
    -------
    list_cases : list of str
        The case names.
    """
    from mcap.reader import make_reader

    p = Path(path)
    _check_complete(p)
    with open(p, "rb") as f:
        return [c.metadata.get("case", "") for c in _signal_channels(make_reader(f).get_summary())]


def _status(records: dict[str, dict[str, str]], p: Path, allow_incomplete: bool) -> None:
    status = records.get("itvms.status", {})
    state = status.get("status", "missing")
    if state == "complete":
        return
    what = (
        f"{str(p)!r} is not a complete log: itvms.status is {state!r}"
        f" ({status.get('n_samples', '?')} samples up to t = {status.get('t_end_s', '?')} s"
        f"{'; ' + status['exception'] if status.get('exception') else ''})"
    )
    if not allow_incomplete:
        raise LogError(what + "; pass allow_incomplete=True to read what it holds")
    warnings.warn(what, IncompleteLogWarning, stacklevel=3)


@decoding("MCAP")
def read_mcap(
    path: str | os.PathLike, *, case: str | None = None, allow_incomplete: bool = False
) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]], dict[str, Any]]:
    """Read a time history written by :func:`~dynamics.logs.write_mcap` (any format version) back.

    A file whose ``itvms.status`` is not ``complete`` (interrupted, failed, or recovered from a killed
    writer) is refused with a :class:`LogError` naming its status, unless ``allow_incomplete=True``:
    then it is read and an :class:`IncompleteLogWarning` says how far it goes.

    Parameters
    ----------
    path : str or Path
        Finished ``.mcap`` file (for a killed writer's file, run :func:`recover_mcap` first).
    case : str, optional
        Case to read; needed only when the file holds several (:func:`list_cases`).
    allow_incomplete : bool
        Read a file that was not completed (with a warning).

    Returns
    -------
    t : numpy.ndarray
        (n,) simulated time, s (exactly as written).
    signals : dict[str, tuple[str, numpy.ndarray]]
        name -> (SI unit, (n,) float64 values) in the written order: format 3 stores display units and
        returns ``stored / scale`` (within one rounding of the SI value; exact where the scale is 1);
        formats 1-2 are exact. Non-finite values and identically-zero signals are restored.
    metadata : dict
        The run metadata of the case.
    """
    from mcap.reader import make_reader

    p = Path(path)
    _check_complete(p)
    with open(p, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        channels = _signal_channels(summary)
        if case is not None:
            channels = [c for c in channels if c.metadata.get("case") == case]
        if len(channels) != 1:
            topics = [c.topic for c in (summary.channels.values() if summary else [])]
            raise LogError(
                f"{str(p)!r} must hold exactly one {FORMAT} signal channel"
                + (f" for case {case!r}" if case is not None else " (pass case=...)")
                + f"; its topics are {topics}"
            )
        chan = channels[0]
        version = int(chan.metadata.get("format_version", "0"))
        if version > FORMAT_VERSION:
            raise LogError(f"format_version must be <= {FORMAT_VERSION}; got {version} in {str(p)!r}")
        records = {rec.name: dict(rec.metadata) for rec in reader.iter_metadata()}
        _status(records, p, allow_incomplete)
        datas = [m.data for _, c, m in reader.iter_messages(log_time_order=False) if c.id == chan.id]
        name = chan.metadata.get("case", "")
        run = records.get(f"itvms.run.{name}", records.get("itvms.run", {}))
        metadata = {k: json.loads(v) for k, v in run.items()}
    if version >= 3:
        t, signals = _blocks(chan, datas)
    else:
        t, signals = _rows(chan, datas)
    zero = json.loads(chan.metadata.get("zero_signals", "{}"))
    for zname, spec in zero.items():
        signals[zname] = zero_series(spec, t.size)
    names = (
        [c["name"] for c in json.loads(chan.metadata["fields"])]
        if version >= 3
        else json.loads(chan.metadata["fields"])
    )
    order = json.loads(chan.metadata.get("all_fields", "null")) or [*names, *zero]
    return t, {k: signals[k] for k in order}, metadata


def _blocks(chan, datas: list[bytes]) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]]]:
    fields = json.loads(chan.metadata["fields"])
    msg = MessageDef(
        "itvms_msgs/msg/Signals", tuple(Field(n, "float64[]") for n in ["t_s", *(f["field"] for f in fields)])
    )
    codec = next((c for c in CODECS.values() if c.message_encoding == chan.message_encoding), None)
    if codec is None:
        raise LogError(
            f"message encoding must be one of {[c.message_encoding for c in CODECS.values()]}; got {chan.message_encoding!r}"
        )
    blocks = [codec.decode(msg, d) for d in datas]
    t = np.concatenate([b["t_s"] for b in blocks]) if blocks else np.zeros(0)
    out: dict[str, tuple[str, np.ndarray]] = {}
    for f in fields:
        v = np.concatenate([b[f["field"]] for b in blocks]) if blocks else np.zeros(0)
        scale = float(f["scale"])
        out[f["name"]] = (f["unit"], v if scale == 1.0 else v / scale)
    return t, out


def _rows(chan, datas: list[bytes]) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]]]:
    """Formats 1-2: one JSON message per sample; absent (2) or null (1) = non-finite, kind in ``nonfinite``."""
    names = json.loads(chan.metadata["fields"])
    units = {k: chan.metadata[f"unit.{k}"] for k in names}
    rows = json.loads(b"[" + b",".join(datas) + b"]") if datas else []
    keys = ["t", *names]
    nan = math.nan
    arr = (
        np.array([[nan if (v := r.get(k)) is None else v for k in keys] for r in rows], dtype=np.float64)
        if rows
        else np.empty((0, len(keys)))
    )
    for i, r in enumerate(rows):
        for k, kind in (r.get("nonfinite") or {}).items():
            arr[i, keys.index(k)] = {"nan": np.nan, "inf": np.inf, "-inf": -np.inf}[kind]
    return arr[:, 0].copy(), {k: (units[k], arr[:, j + 1].copy()) for j, k in enumerate(names)}
