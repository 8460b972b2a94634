"""Recordings to a rerun ``.rrd`` file (rerun-sdk 0.41), written headlessly, with a default blueprint.

Entities (format 3; ``docs/model/logs.md``):

* ``/<case>/signals``: one struct component ``itvms.Signals:values`` with a float32 field per logged
  signal in its display unit (``dte_um`` ...), sent with ``send_columns`` against ONE time column on
  the duration timeline ``sim_time`` (ns since the end of the warm-up), in chunks of
  :data:`SEND_BLOCK` samples (the record is streamed, never copied whole);
* ``/<case>/delta_dte``: ΔDTE to the first case, µm (struct ``itvms.Delta:values``, same timeline);
* ``/<case>/spectrum``, ``/<case>/average/{tsa,residual,difference}``, ``/<case>/stiffness/k``: static
  ``BarChart`` over order / angle (deg); markers under ``/markers``;
* ``/<case>/indicators/{fm4,na4,kurtosis}``: ``Scalars`` at the end time of each revolution (and
  ``*_record``: the record's value as a two-point line);
* ``/run/case``, ``/run/metadata``: markdown ``TextDocument``;
* recording properties ``itvms`` (format, cases, fields, zero signals, metadata) and, last,
  ``itvms_status`` (``complete``, sample count).

The recording's start time (``RecordingInfo.start_time``) is the run's start epoch; the timeline is the
simulated time (a duration: readable ``+100 ms`` ticks), so that one time column serves every signal.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.logs._common import LogError, json_text
from dynamics.logs.partials import remove_stale_partials
from dynamics.logs.recording import CaseLog, Recording, make_case, make_recording
from dynamics.logs.rerun_blueprint import (
    MARKER_RGB,
    SIDEBAND_RGB,
    TIMELINE,
    build_blueprint,
    case_color,
    entity,
)
from dynamics.logs.units import display_unit, level_db
from itvms.atomic import commit_temp, unique_temp_path

__all__ = ["FORMAT", "FORMAT_VERSION", "STATUS_PROPERTY", "write_rrd", "write_recording_rrd"]

FORMAT = "itvms-log"
FORMAT_VERSION = 3
STATUS_PROPERTY = "itvms_status"


def _struct(pa, fields: dict[str, np.ndarray]):
    return pa.StructArray.from_arrays(
        [pa.array(np.asarray(v, dtype=np.float32)) for v in fields.values()], names=list(fields)
    )


#: samples per ``send_columns`` call of the time histories: the columns go out in chunks of this
#: many samples (1.28 s at 51.2 kHz), so no whole-record float32 copy is built
SEND_BLOCK = 65536


def _signals(rec_stream, rr, pa, c: CaseLog, ref: CaseLog, t: np.ndarray) -> None:
    """The time histories of case ``c`` (and its ΔDTE to ``ref``) in chunks of :data:`SEND_BLOCK`."""
    delta = c is not ref and "dte" in c.signals and "dte" in ref.signals
    for i0 in range(0, t.size, SEND_BLOCK):
        i1 = min(i0 + SEND_BLOCK, t.size)
        time_col = [rr.TimeColumn(TIMELINE, duration=t[i0:i1])]
        st = _struct(pa, c.display_block(i0, i1))
        rec_stream.send_columns(
            entity(c.name, "signals"),
            indexes=time_col,
            columns=rr.DynamicArchetype.columns(archetype="itvms.Signals", components={"values": st}),
        )
        if delta:
            d = (c.signals["dte"][1][i0:i1] - ref.signals["dte"][1][i0:i1]) * 1e6
            rec_stream.send_columns(
                entity(c.name, "delta_dte"),
                indexes=time_col,
                columns=rr.DynamicArchetype.columns(
                    archetype="itvms.Delta", components={"values": _struct(pa, {"delta_dte_um": d})}
                ),
            )
        rec_stream.flush()  # to the file before the next chunk: rerun's queue holds at most one


def _bars(
    rec_stream,
    rr,
    path: str,
    x: np.ndarray,
    y: np.ndarray,
    color: tuple[int, ...],
    width: float | None = None,
) -> None:
    """A bar chart with bars centred on ``x`` (rerun draws a bar from its abscissa to abscissa + width)."""
    w = width if width is not None else (float(np.median(np.diff(x))) if x.size > 1 else 1.0)
    left = np.asarray(x, dtype=np.float64) - 0.5 * w
    rec_stream.log(
        path,
        rr.BarChart(
            np.asarray(y, dtype=np.float64), abscissa=left, widths=np.full(left.size, w), color=color
        ),
        static=True,
    )


def _views(rs, rr, rec: Recording) -> None:
    cases = [(i, c) for i, c in enumerate(rec.cases) if c.views is not None]
    window = next((c.v.crack_window_deg for _, c in cases if c.v.crack_window_deg), None)
    spec_top = 0.0
    for i, c in cases:
        v = c.v
        scale = display_unit(v.unit).scale
        if v.spectrum is not None:
            level = level_db(v.spectrum.amplitude, v.unit)[0]
            _bars(rs, rr, entity(c.name, "spectrum"), v.spectrum.order, level, case_color(i, 170))
            spec_top = max(spec_top, float(np.max(level)))
        if v.average is not None:
            a = v.average
            for what, y in (("tsa", a.tsa), ("residual", a.residual), ("difference", a.difference)):
                _bars(rs, rr, entity(c.name, "average", what), a.angle_deg, y * scale, case_color(i, 150))
        if v.per_revolution is not None:
            r = v.per_revolution
            for key in ("fm4", "na4", "kurtosis"):
                path = entity(c.name, "indicators", key)
                rs.log(
                    path,
                    rr.SeriesLines(
                        names=f"{c.name} {key.upper()} per revolution", colors=[case_color(i)[:3]], widths=2.0
                    ),
                    rr.SeriesPoints(
                        names=f"{c.name} {key.upper()} per revolution",
                        colors=[case_color(i)[:3]],
                        marker_sizes=4.0,
                    ),
                    static=True,
                )
                rs.send_columns(
                    path,
                    indexes=[rr.TimeColumn(TIMELINE, duration=r.t_end_s)],
                    columns=rr.Scalars.columns(scalars=getattr(r, key)),
                )
                value = v.record.get(key)
                if isinstance(value, int | float) and np.isfinite(value):
                    rpath = entity(c.name, "indicators", f"{key}_record")
                    rs.log(
                        rpath,
                        rr.SeriesLines(
                            names=f"{c.name} whole record {float(value):.3g}",
                            colors=[case_color(i)[:3]],
                            widths=0.75,
                        ),
                        static=True,
                    )
                    ends = np.array([0.0, float(rec.t[-1])])
                    rs.send_columns(
                        rpath,
                        indexes=[rr.TimeColumn(TIMELINE, duration=ends)],
                        columns=rr.Scalars.columns(scalars=np.full(2, float(value))),
                    )
        k = v.stiffness
        if k is not None:
            _bars(rs, rr, entity(c.name, "stiffness", "k"), k.angle_deg, k.k * 1e-6, case_color(i, 150))
    first = next((c.views for _, c in cases if c.v.spectrum is not None), None)
    if first is not None and first.spectrum is not None:
        o = first.spectrum.order
        width = 0.6 * (float(o[1] - o[0]) if o.size > 1 else 1.0)
        for path, marks, h, rgb in (
            ("/markers/mesh_orders", first.spectrum.mesh_orders, 1.05, MARKER_RGB),
            ("/markers/sidebands", first.spectrum.sideband_orders, 0.6, SIDEBAND_RGB),
        ):
            m = np.array([x for x in marks if o[0] <= x <= o[-1]])
            if m.size:
                _bars(
                    rs,
                    rr,
                    path,
                    m,
                    np.full(m.size, h * spec_top + (3.0 if h > 1 else 0.0)),
                    (*rgb, 255),
                    width,
                )
    if window is not None:
        _window_bars(rs, rr, cases, window)


def _window_bars(rs, rr, cases, window: tuple[float, float]) -> None:
    a, b = window
    width = b - a
    avg = [c.v.average for _, c in cases if c.v.average is not None]
    if avg:
        scale = display_unit(cases[0][1].v.unit).scale
        for what in ("tsa", "residual", "difference"):  # one band per view, as tall as its values
            top = max(float(np.max(np.abs(getattr(x, what)))) for x in avg) * scale
            bar = rr.BarChart(
                np.array([top]), abscissa=np.array([a]), widths=np.array([width]), color=(128, 128, 128, 70)
            )
            rs.log(f"/markers/crack_window_{what}", bar, static=True)
    ks = [c.v.stiffness for _, c in cases if c.v.stiffness is not None]
    if ks:
        top = max(float(np.max(s.k)) for s in ks) * 1e-6
        rs.log(
            "/markers/crack_interval",
            rr.BarChart(
                np.array([top]), abscissa=np.array([a]), widths=np.array([width]), color=(128, 128, 128, 70)
            ),
            static=True,
        )


def _case_markdown(rec: Recording) -> str:
    lines = [f"# {rec.title}", ""]
    lines += [f"* **{k}**: {v}" for k, v in rec.description] or ["* (no description)"]
    return "\n".join(lines) + "\n"


def _metadata_markdown(rec: Recording) -> str:
    lines = [
        f"# {rec.title}",
        "",
        "Timeline `sim_time`: simulated time since the end of the warm-up (s); "
        f"the recording's start time is the run's start ({rec.start_epoch_ns} ns since 1970).",
        "",
    ]
    for c in rec.cases:
        lines += [
            f"## Case `{c.name}`",
            "",
            "Signals (stored unit): " + ", ".join(f"`{ch.field}` [{ch.display.label}]" for ch in c.channels),
            "",
        ]
        lines += [
            f"* `{n}` [{z['unit']}]: {z['value']} at every sample (not logged)" for n, z in c.zero.items()
        ]
        lines += ["", "```json", json_text(c.metadata, param="metadata", indent=1), "```", ""]
    return "\n".join(lines)


def _properties(rec: Recording) -> dict[str, str]:
    cases = {
        c.name: {
            "fields": [ch.to_json() for ch in c.channels],
            "zero_signals": c.zero,
            "order": c.order,
            "metadata": c.metadata,
            "table_content_hash": str(getattr(c.table, "content_hash", "")) if c.table is not None else "",
        }
        for c in rec.cases
    }
    return {
        "format": FORMAT,
        "format_version": str(FORMAT_VERSION),
        "cases": json_text(cases, param="metadata"),
        "title": rec.title,
    }


def write_recording_rrd(
    path: str | os.PathLike,
    rec: Recording,
    *,
    application_id: str = "itvms",
    recording_id: str | None = None,
    active_tab: str | None = None,
) -> Path:
    """Write a :class:`~dynamics.logs.recording.Recording` to one ``.rrd`` file (atomically; no viewer).

    Parameters
    ----------
    path : str or Path
        Output ``.rrd`` file (replaced when complete; a previous file survives a failure).
    rec : Recording
        From :func:`dynamics.logs.recording.make_recording`.
    application_id : str
        rerun application id.
    recording_id : str, optional
        rerun recording id (a random UUID by default).
    active_tab : str, optional
        Tab of the blueprint shown first (default the first, *Crack*).

    Returns
    -------
    Path
        ``path``.
    """
    import pyarrow as pa  # type: ignore[import-untyped]
    import rerun as rr

    if not isinstance(application_id, str) or not application_id:
        raise LogError(f"application_id must be a non-empty str; got {application_id!r}")
    out = Path(path)
    blueprint = build_blueprint(rec, active_tab=active_tab)
    remove_stale_partials(out)
    tmp = unique_temp_path(out, error=LogError)
    rs = rr.RecordingStream(application_id, recording_id=recording_id or str(uuid.uuid4()))
    if not rs.is_enabled():  # type: ignore[misc]
        tmp.unlink(missing_ok=True)
        raise LogError("rerun logging is disabled (environment variable RERUN=off?); cannot write an .rrd")
    try:
        rs.save(tmp, default_blueprint=blueprint)
        rs.send_recording_name(rec.title)
        rs.send_recording_start_time_nanos(rec.start_epoch_ns)
        rs.send_property("itvms", rr.AnyValues(**_properties(rec)))  # type: ignore[arg-type]
        rs.log("/run/case", rr.TextDocument(_case_markdown(rec), media_type="text/markdown"), static=True)
        rs.log(
            "/run/metadata", rr.TextDocument(_metadata_markdown(rec), media_type="text/markdown"), static=True
        )
        for c in rec.cases:
            _signals(rs, rr, pa, c, rec.reference, rec.t)
        _views(rs, rr, rec)
        rs.send_property(
            STATUS_PROPERTY,
            rr.AnyValues(status="complete", n_samples=str(rec.t.size), n_cases=str(len(rec.cases))),
        )
        rs.flush()
        rs.disconnect()
        commit_temp(tmp, out)
    except BaseException:
        try:
            rs.disconnect()
        finally:
            tmp.unlink(missing_ok=True)
        raise
    return out


def write_rrd(
    path: str | os.PathLike,
    t: np.ndarray,
    signals: Mapping[str, tuple[str, np.ndarray]],
    metadata: Mapping[str, Any] | None = None,
    table: Any = None,
    application_id: str = "itvms",
    *,
    recording_id: str | None = None,
    groups: Mapping[str, Any] | None = None,
    case: str | None = None,
    drop_zero: bool = True,
    start_epoch_ns: int | None = 0,
    views: Any = None,
) -> Path:
    """Write one time history to a rerun ``.rrd`` file (see :func:`write_recording_rrd`).

    Parameters
    ----------
    path : str or Path
        Output ``.rrd`` file.
    t, signals, metadata, table, groups, case, drop_zero, views
        As for :func:`dynamics.logs.write_mcap`.
    application_id, recording_id : str
        rerun ids.
    start_epoch_ns : int or None
        The recording's start time, ns since 1970 (``None``: now).

    Returns
    -------
    Path
    """
    c = make_case(case, t, signals, metadata, table=table, groups=groups, views=views, drop_zero=drop_zero)
    rec = make_recording([c], start_epoch_ns=start_epoch_ns, title=str(c.metadata.get("name", c.name)))
    return write_recording_rrd(path, rec, application_id=application_id, recording_id=recording_id)
