"""Time histories and diagnostic views to MCAP (format 3; see ``docs/model/logs.md``).

* ``/<case>/signals`` (``itvms_msgs/msg/Signals``): blocks of :data:`~dynamics.logs.mcap_topics.BLOCK_S`
  s of simulated time; ``t_s`` (s, exact) and one array per logged signal in its display unit
  (``dte_um``, ``mesh_force_kn`` ...). Log time = publish time = ``start_epoch_ns + round(t0 * 1e9)``
  of the block's first sample; sequence = block index. Channel metadata: ``format``,
  ``format_version``, ``case``, ``start_epoch_ns``, ``fields`` (JSON: name, field, SI unit, display
  unit, scale), ``zero_signals``, ``all_fields``.
* ``/time``: the same blocks' ``t_s`` (the x axis of the Lichtblick/Foxglove time plots).
* views (:mod:`dynamics.logs.mcap_topics`): ``/<case>/spectrum|average|indicators|stiffness``, their
  axes ``/axis/*`` and markers ``/markers/*``; ``/<case>/delta_dte`` (ΔDTE to the first case);
  ``/run/case`` (``foxglove_msgs/msg/Log``: the run description).
* metadata records ``itvms.run`` (per case: ``itvms.run.<case>`` when several), ``itvms.views``,
  ``itvms.table`` (+ attachment ``stiffness_table.npz``), ``itvms.status`` written on close.

Encoding: CDR (``ros2msg`` schemas) by default, JSON (``jsonschema``) with ``encoding="json"``. Files
appear only complete (see :mod:`dynamics.logs.mcap_file`).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, Literal

import numpy as np

from dynamics.logs._common import LogError, Section, check_name, check_time, json_text, table_metadata_dict
from dynamics.logs.codec import codec
from dynamics.logs.foxglove_layout import layout_path, write_layout
from dynamics.logs.mcap_file import McapFile, gc_paused, json_record
from dynamics.logs.mcap_topics import (
    AXIS,
    CASE_TOPIC,
    DELTA,
    LOG,
    LOG_INFO,
    TIME_TOPIC,
    block_len,
    delta_topic,
    signals_def,
    signals_topic,
    view_messages,
)
from dynamics.logs.recording import CaseLog, Recording, make_case, make_recording

__all__ = ["FORMAT", "FORMAT_VERSION", "TABLE_ATTACHMENT", "McapLogger", "write_mcap", "write_recording_mcap"]

FORMAT = "itvms-log"
FORMAT_VERSION = 3
TABLE_ATTACHMENT = "stiffness_table.npz"


def _table_payload(table: Any) -> tuple[bytes, dict[str, str]]:
    """Bytes of ``table.save`` and the ``itvms.table`` record."""
    if not hasattr(table, "save"):
        raise LogError(f"table must be a StiffnessTable (with .save) or None; got {type(table).__name__}")
    with tempfile.TemporaryDirectory(prefix="itvms-log-") as tmp:
        p = Path(tmp) / "table.npz"
        table.save(p)
        data = p.read_bytes()
    meta_json = json_text(table_metadata_dict(table), param="table.metadata")
    record = {
        "content_hash": str(table.content_hash),
        "attachment": TABLE_ATTACHMENT,
        "shape": json.dumps(list(np.shape(table.k))),
        "metadata": meta_json,
    }
    return data, record


def _views_json(sections: tuple[Section, ...]) -> list[dict[str, Any]]:
    return [
        {
            "section": sec.title,
            "title": v.title,
            "unit": v.unit,
            "series": [{"name": s.name, "label": s.label, "color": s.hex_color} for s in v.series],
        }
        for sec in sections
        for v in sec.views
    ]


class _CaseStream:
    """The signals channel of one case: block buffering and the message per block."""

    def __init__(self, f: McapFile, case: CaseLog, epoch: int, type_suffix: str, *, time_axis: bool) -> None:
        self.f, self.case, self.epoch = f, case, epoch
        meta = {
            "format": FORMAT,
            "format_version": str(FORMAT_VERSION),
            "case": case.name,
            "start_epoch_ns": str(epoch),
            "unit.t_s": "s",
            "fields": json.dumps([c.to_json() for c in case.channels]),
            "zero_signals": json.dumps(case.zero),
            "all_fields": json.dumps(case.order),
        }
        self.cid = f.channel(signals_topic(case.name), signals_def(case, "Signals" + type_suffix), meta)
        self.tid = f.channel(TIME_TOPIC, AXIS[TIME_TOPIC]) if time_axis else None
        self.n = 0
        self.t_last = -math.inf

    def write(
        self,
        t: np.ndarray,
        values: Mapping[str, np.ndarray] | Callable[[int, int], Mapping[str, np.ndarray]],
        block: int,
    ) -> None:
        """Write samples ``t`` (display-unit ``values`` by field) as blocks of ``block`` samples.

        ``values`` is a mapping of whole arrays or ``values(i0, i1)``, the fields of the samples
        ``i0 <= i < i1``: then only one block is converted at a time (no whole scaled copies).
        """
        get = values if callable(values) else (lambda i0, i1: {k: v[i0:i1] for k, v in values.items()})
        for i0 in range(0, t.size, block):
            i1 = min(i0 + block, t.size)
            ns = self.epoch + round(float(t[i0]) * 1e9)
            msg = {"t_s": t[i0:i1], **get(i0, i1)}
            self.f.message(self.cid, ns, msg)
            if self.tid is not None:
                self.f.message(self.tid, ns, {"t_s": t[i0:i1]})
            self.n += i1 - i0
            self.t_last = float(t[i1 - 1])


def _write_start_records(f: McapFile, rec: Recording) -> None:
    several = len(rec.cases) > 1
    for c in rec.cases:
        f.metadata("itvms.run" if not several else f"itvms.run.{c.name}", json_record(c.metadata))
        f.metadata(
            "itvms.views" if not several else f"itvms.views.{c.name}",
            {"case": c.name, "views": json.dumps(_views_json(c.sections))},
        )
    if several:
        f.metadata("itvms.run", json_record(rec.reference.metadata))
    f.metadata(
        "itvms.recording",
        {
            "cases": json.dumps([c.name for c in rec.cases]),
            "title": rec.title,
            "start_epoch_ns": str(rec.start_epoch_ns),
        },
    )
    tables = [c for c in rec.cases if c.table is not None]
    for c in tables:
        data, record = _table_payload(c.table)
        suffix = "" if len(tables) == 1 else f".{c.name}"
        f.metadata("itvms.table" + suffix, record)
        f.attachment(
            TABLE_ATTACHMENT if len(tables) == 1 else f"{c.name}_{TABLE_ATTACHMENT}",
            "application/x-npz",
            rec.start_epoch_ns,
            data,
        )


def _write_description(f: McapFile, rec: Recording) -> None:
    if not rec.description:
        return
    cid = f.channel(CASE_TOPIC, LOG)
    sec, nsec = divmod(rec.start_epoch_ns, 10**9)
    # one message, one line per entry: the viewer counts messages per second of the file (> 60: alert)
    text = "\n".join(f"{key}: {value}" for key, value in rec.description)
    msg = {
        "timestamp": {"sec": sec, "nanosec": nsec},
        "level": LOG_INFO,
        "message": text,
        "name": rec.title,
        "file": "",
        "line": 0,
    }
    f.message(cid, rec.start_epoch_ns, msg)


def _write_views(f: McapFile, rec: Recording) -> None:
    for topic, msgdef, values in view_messages(rec):
        cid = f.channel(topic, msgdef)
        f.message(cid, rec.start_epoch_ns, values)


def _write_signals(f: McapFile, rec: Recording) -> int:
    ref = rec.reference
    block = block_len(rec.t)
    types: dict[tuple[str, ...], str] = {}
    n = 0
    for i, c in enumerate(rec.cases):
        key = tuple(ch.field for ch in c.channels)
        suffix = types.setdefault(key, "" if not types else str(len(types) + 1))
        stream = _CaseStream(f, c, rec.start_epoch_ns, suffix, time_axis=i == 0)
        with gc_paused():
            stream.write(c.t, c.display_block, block)
        n = max(n, stream.n)
        if i > 0 and "dte" in c.signals and "dte" in ref.signals:
            dte, dte_ref = c.signals["dte"][1], ref.signals["dte"][1]
            cid = f.channel(delta_topic(c.name), DELTA)
            for i0 in range(0, c.t.size, block):
                i1 = i0 + block
                f.message(
                    cid,
                    rec.start_epoch_ns + round(float(c.t[i0]) * 1e9),
                    {"delta_dte_um": (dte[i0:i1] - dte_ref[i0:i1]) * 1e6},
                )
    return n


def write_recording_mcap(
    path: str | os.PathLike,
    rec: Recording,
    *,
    encoding: str = "cdr",
    layout: bool = True,
    chunk_size: int = 1 << 20,
) -> Path:
    """Write a :class:`~dynamics.logs.recording.Recording` (cases, views, description) to one MCAP file.

    Parameters
    ----------
    path : str or Path
        Output ``.mcap`` file, replaced atomically when complete.
    rec : Recording
        From :func:`dynamics.logs.recording.make_recording`.
    encoding : {"cdr", "json"}
        Message encoding (CDR with ros2msg schemas, or JSON with JSON Schema).
    layout : bool
        Write the Lichtblick/Foxglove layout ``<stem>.layout.json`` beside it when complete.
    chunk_size : int
        Chunk size, bytes.

    Returns
    -------
    Path
        ``path``.
    """
    out = Path(path)
    f = McapFile(out, codec(encoding), chunk_size=chunk_size)
    n = 0
    try:
        _write_start_records(f, rec)
        _write_description(f, rec)
        _write_views(f, rec)
        n = _write_signals(f, rec)
    except KeyboardInterrupt as exc:
        f.close("interrupted", repr(exc), n_samples=n)
        raise
    except BaseException as exc:
        f.close("error", repr(exc), n_samples=n)
        raise
    t_end = float(rec.t[-1]) if rec.t.size else None
    f.close(
        "complete",
        n_samples=rec.t.size,
        t_end_s=t_end,
        on_complete=(lambda: write_layout(layout_path(out), rec)) if layout else None,
    )
    return out


def write_mcap(
    path: str | os.PathLike,
    t: np.ndarray,
    signals: Mapping[str, tuple[str, np.ndarray]],
    metadata: Mapping[str, Any] | None = None,
    table: Any = None,
    *,
    case: str | None = None,
    groups: Mapping[str, Any] | None = None,
    start_epoch_ns: int | None = 0,
    drop_zero: bool = True,
    layout: bool = True,
    chunk_size: int = 1 << 20,
    encoding: str = "cdr",
    views: Any = None,
) -> Path:
    """Write one time history to an MCAP file (and its layout ``<stem>.layout.json``).

    Parameters
    ----------
    path : str or Path
        Output ``.mcap`` file, replaced atomically when complete.
    t : numpy.ndarray
        (n,) simulated time, s, >= 0 and strictly increasing.
    signals : dict[str, tuple[str, numpy.ndarray]]
        name -> (SI unit, (n,) values); names are identifiers (not ``t`` / ``nonfinite``).
    metadata : dict, optional
        JSON-serialisable run metadata.
    table : StiffnessTable, optional
        Stored as the ``stiffness_table.npz`` attachment (and the k(θ) view with ``views``).
    case : str, optional
        Topic prefix, e.g. ``"cracked"``; default ``metadata["case"]`` or ``"sim"``.
    groups : dict[str, SignalInfo], optional
        Views of the time histories (``SimulationResult.signal_groups()``).
    start_epoch_ns : int or None
        Log time of ``t = 0``, ns since 1970 (``None``: now; default 0).
    drop_zero : bool
        Do not write identically-zero signals (listed in ``zero_signals``, restored by the reader).
    layout : bool
        Write the layout file.
    chunk_size : int
        Chunk size, bytes.
    encoding : {"cdr", "json"}
        Message encoding.
    views : CaseViews, optional
        Diagnostic views (:func:`dynamics.logs.views.case_views`).

    Returns
    -------
    Path
        ``path``.
    """
    codec(encoding)
    c = make_case(case, t, signals, metadata, table=table, groups=groups, views=views, drop_zero=drop_zero)
    rec = make_recording([c], start_epoch_ns=start_epoch_ns, title=str(c.metadata.get("name", c.name)))
    return write_recording_mcap(path, rec, encoding=encoding, layout=layout, chunk_size=chunk_size)


class McapLogger:
    """Streaming MCAP writer for one case's time histories (samples buffered into blocks).

    Parameters
    ----------
    path : str or Path
        Output ``.mcap`` file, replaced only when the logger closes with status ``complete``.
    units : dict[str, str]
        Signal names (in the order written) -> SI unit strings.
    metadata : dict, optional
        JSON-serialisable run metadata (``itvms.run`` record).
    table : StiffnessTable, optional
        Stored as the attachment and the ``itvms.table`` record.
    case : str, optional
        Topic prefix (default ``metadata["case"]`` or ``"sim"``).
    groups : dict, optional
        Views of the layout.
    zero_signals : dict, optional
        Signals known to be identically zero, not written (restored by the reader).
    start_epoch_ns : int or None
        Log time of ``t = 0``, ns since 1970 (``None``: now).
    layout : bool
        Write the layout beside the file when complete.
    signal_order : list of str, optional
        Order of all signals returned by the reader.
    chunk_size : int
        Chunk size, bytes; a killed process loses at most the chunk being filled and the block buffered.
    encoding : {"cdr", "json"}
        Message encoding.

    Notes
    -----
    :meth:`close` (called by the context manager also when the body raises) finishes the file:
    ``complete`` moves it to ``path``; ``error`` / ``interrupted`` to ``<stem>.incomplete.mcap``.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        units: Mapping[str, str],
        metadata: Mapping[str, Any] | None = None,
        *,
        table: Any = None,
        case: str | None = None,
        groups: Mapping[str, Any] | None = None,
        zero_signals: Mapping[str, Mapping[str, str]] | None = None,
        start_epoch_ns: int | None = 0,
        layout: bool = True,
        signal_order: list[str] | None = None,
        chunk_size: int = 1 << 20,
        encoding: str = "cdr",
    ) -> None:
        if not isinstance(units, Mapping) or not units:
            raise LogError(f"units must be a non-empty dict name -> unit; got {units!r:.80}")
        for name, unit in units.items():
            check_name(name)
            if not isinstance(unit, str):
                raise LogError(f"units[{name!r}] must be a str; got {unit!r}")
        zero = {k: dict(v) for k, v in (zero_signals or {}).items()}
        empty = {k: (u, np.zeros(0)) for k, u in units.items()}
        self.case_log = make_case(
            case, np.zeros(0), empty, metadata, table=table, groups=groups, drop_zero=False
        )
        order = list(signal_order) if signal_order is not None else [*units, *zero]
        if sorted(order) != sorted([*units, *zero]):
            raise LogError(f"signal_order must list the signals {list(units) + list(zero)}; got {order}")
        object.__setattr__(self.case_log, "zero", zero)
        object.__setattr__(self.case_log, "order", order)
        self.rec = make_recording([self.case_log], start_epoch_ns=start_epoch_ns, title=self.case_log.name)
        self.path = Path(path)
        self.units = dict(units)
        self.names = list(units)
        self.case = self.case_log.name
        self.sections = self.case_log.sections
        self.has_table = table is not None
        self._layout = bool(layout)
        self._block: list[np.ndarray] = []
        self._block_n = 0
        self._block_len: int | None = None
        self._file = McapFile(self.path, codec(encoding), chunk_size=chunk_size)
        try:
            _write_start_records(self._file, self.rec)
            self._stream = _CaseStream(self._file, self.case_log, self.rec.start_epoch_ns, "", time_axis=True)
        except BaseException:
            self._file.abort()
            raise
        self._t_last = -math.inf
        self._n = 0

    @property
    def written_path(self) -> Path | None:
        return self._file.written_path

    @property
    def n_samples(self) -> int:
        """Number of samples written so far."""
        return self._n

    @property
    def closed(self) -> bool:
        return self._file.closed

    def _check_open(self) -> None:
        if self._file.closed:
            raise LogError(f"McapLogger for {str(self.path)!r} is closed; cannot write")

    def write(self, t: float, values: Mapping[str, float]) -> None:
        """Write one sample (``t`` in s after the previous one; one value per signal, SI units)."""
        self._check_open()
        try:
            tf = float(t)
        except (TypeError, ValueError):
            raise LogError(f"t must be a float in s; got {t!r:.80}") from None
        if not (math.isfinite(tf) and tf >= 0.0):
            raise LogError(f"t must be finite and >= 0 s; got {tf!r}")
        if not tf > self._t_last:
            raise LogError(f"t must increase from sample to sample; got {tf!r} after {self._t_last!r}")
        if not isinstance(values, Mapping) or len(values) != len(self.names):
            raise LogError(
                f"values must be a dict with exactly the signals {self.names}; got {values!r:.120}"
            )
        try:
            row = [float(values[k]) for k in self.names]
        except KeyError as exc:
            raise LogError(f"values is missing signal {exc.args[0]!r}; expected {self.names}") from None
        except (TypeError, ValueError) as exc:
            raise LogError(f"values must be floats; {exc}") from None
        self._append(np.array([[tf, *row]]))

    def write_block(self, t: np.ndarray, signals: Mapping[str, Any]) -> None:
        """Write a block of samples (``signals``: exactly the logger's names -> values or (unit, values))."""
        from dynamics.logs._common import check_signals

        self._check_open()
        t_arr = check_time(t)
        sig = check_signals(signals, t_arr.size, units=self.units)
        if t_arr.size == 0:
            return
        if not t_arr[0] > self._t_last:
            raise LogError(
                f"t must continue after the previous sample {self._t_last!r} s; got t[0] = {t_arr[0]!r}"
            )
        self._append(np.column_stack([t_arr, *(sig[k][1] for k in self.names)]))

    def _append(self, rows: np.ndarray) -> None:
        self._block.append(rows)
        self._block_n += rows.shape[0]
        self._t_last = float(rows[-1, 0])
        self._n += rows.shape[0]
        data = np.concatenate(self._block) if len(self._block) > 1 else self._block[0]
        if self._block_len is None and data.shape[0] >= 2:
            self._block_len = block_len(data[:, 0])
        if self._block_len is not None and data.shape[0] >= self._block_len:
            full = (data.shape[0] // self._block_len) * self._block_len
            self._flush(data[:full])
            rest = data[full:]
            self._block, self._block_n = ([rest] if rest.shape[0] else []), rest.shape[0]
        else:
            self._block, self._block_n = [data], data.shape[0]

    def _flush(self, data: np.ndarray) -> None:
        if data.shape[0] == 0:
            return
        c = self.case_log
        vals = {ch.field: data[:, 1 + self.names.index(ch.name)] * ch.display.scale for ch in c.channels}
        self._stream.write(data[:, 0].copy(), vals, self._block_len or data.shape[0])

    def close(self, status: str = "complete", exception: str = "") -> None:
        """Flush the buffered samples, write the status record, finish and move the file (idempotent)."""
        if self._file.closed:
            return
        try:
            if self._block:
                self._flush(np.concatenate(self._block))
                self._block = []
        except BaseException:
            status, exception = "error", exception or "flush failed"
            raise
        finally:
            on_complete = (lambda: write_layout(layout_path(self.path), self.rec)) if self._layout else None
            self._file.close(
                status,
                exception,
                n_samples=self._stream.n,
                t_end_s=self._stream.t_last if self._stream.n else None,
                on_complete=on_complete,
            )

    def __enter__(self) -> McapLogger:
        return self

    def __exit__(self, exc_type, exc, tb) -> Literal[False]:
        if exc_type is None:
            self.close("complete")
        elif issubclass(exc_type, KeyboardInterrupt):
            self.close("interrupted", repr(exc))
        else:
            self.close("error", repr(exc))
        return False
