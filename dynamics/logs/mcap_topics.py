"""Topics and message types of an MCAP log (format 3) and the messages of the diagnostic views.

Lichtblick / Foxglove's Plot panel draws an XY series from array fields (``.y[:]`` over the
``xAxisPath`` ``.x[:]``), pairing the elements by index over all messages of the file; the x array must
come from another topic than the series (on the same topic the viewer reports "Mismatch in the number
of elements"). Every plotted quantity is therefore an array field and every x axis its own topic
(``/time``, ``/axis/*``); markers (mesh orders, sidebands, the cracked tooth's window) are series on
the same x axis: zero (or the lower edge) except at the marked positions. Signals are sent in blocks
of :data:`BLOCK_S` s of simulated time (the viewer warns about topics above 60 messages per second).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import numpy as np

from dynamics.logs.codec import TIME, Field, MessageDef
from dynamics.logs.recording import CaseLog, Recording
from dynamics.logs.units import display_unit, level_db
from itvms.docstrings import fill

__all__ = [
    "BLOCK_S",
    "TIME_TOPIC",
    "CASE_TOPIC",
    "signals_topic",
    "delta_topic",
    "view_topic",
    "AXIS",
    "DELTA",
    "LOG",
    "signals_def",
    "block_len",
    "spike_series",
    "window_series",
    "view_messages",
    "VIEW_TOPICS",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "case": """\
case : CaseLog
    The case.""",
    "case2": """\
case : str
    Case name.""",
}

#: simulated seconds per signals message (20 messages per simulated second at most)
BLOCK_S = 0.05
TIME_TOPIC = "/time"
CASE_TOPIC = "/run/case"
#: view topic suffixes (``/<case>/<view>``) and their x-axis topics
VIEW_TOPICS = {
    "spectrum": "/axis/order",
    "average": "/axis/angle",
    "indicators": "/axis/revolution",
    "stiffness": "/axis/table_angle",
}
#: marker topics (``/markers/<view>``) on the same x axes
MARKERS = {"spectrum": "/markers/spectrum", "average": "/markers/average", "stiffness": "/markers/stiffness"}


@fill(_DOC)
def signals_topic(case: str) -> str:
    """Topic of the signal blocks of a case, e.g. ``/cracked/signals``.

    Parameters
    ----------
    %(case2)s

    Returns
    -------
    signals_topic : str
        The topic.
    """
    return f"/{case}/signals"


@fill(_DOC)
def delta_topic(case: str) -> str:
    """Topic of ΔDTE (this case minus the reference case), e.g. ``/cracked/delta_dte``.

    Parameters
    ----------
    %(case2)s

    Returns
    -------
    delta_topic : str
        The topic.
    """
    return f"/{case}/delta_dte"


@fill(_DOC)
def view_topic(case: str, view: str) -> str:
    """Topic of a diagnostic view of a case, e.g. ``/cracked/spectrum``.

    Parameters
    ----------
    %(case2)s
    view : str
        View name.

    Returns
    -------
    view_topic : str
        The topic.
    """
    return f"/{case}/{view}"


def _arrays(name: str, names: Sequence[str]) -> MessageDef:
    return MessageDef(f"itvms_msgs/msg/{name}", tuple(Field(n, "float64[]") for n in names))


#: x-axis messages by topic
AXIS = {
    TIME_TOPIC: _arrays("TimeAxis", ["t_s"]),
    "/axis/order": _arrays("OrderAxis", ["order"]),
    "/axis/angle": _arrays("AngleAxis", ["angle_deg"]),
    "/axis/revolution": _arrays("RevolutionAxis", ["t_s"]),
    "/axis/table_angle": _arrays("AngleAxis", ["angle_deg"]),
}
#: ΔDTE blocks (a case minus the reference case), µm, on the ``/time`` axis
DELTA = _arrays("DeltaDte", ["delta_dte_um"])
#: ``foxglove_msgs/msg/Log`` (Foxglove well-known schema, ROS 2 form): the lines of the run description
LOG = MessageDef(
    "foxglove_msgs/msg/Log",
    (
        Field("timestamp", "builtin_interfaces/msg/Time"),
        Field("level", "uint8"),
        Field("message", "string"),
        Field("name", "string"),
        Field("file", "string"),
        Field("line", "uint32"),
    ),
    deps=(TIME,),
)
LOG_INFO = 2


@fill(_DOC)
def signals_def(case: CaseLog, type_name: str = "Signals") -> MessageDef:
    """Message of a signal block: ``t_s`` and one display-unit array per logged signal.

    Parameters
    ----------
    %(case)s
    type_name : str
        ROS 2 type name.

    Returns
    -------
    signals_def : MessageDef
        The message definition (fields in display units).
    """
    return _arrays(type_name, ["t_s", *(c.field for c in case.channels)])


def block_len(t: np.ndarray) -> int:
    """Samples per signal block: :data:`BLOCK_S` of simulated time (at least 1).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, s.

    Returns
    -------
    block_len : int
        Samples per block.
    """
    if t.size < 2:
        return max(1, t.size)
    dt = float(t[-1] - t[0]) / (t.size - 1)
    return max(1, int(math.ceil(BLOCK_S / dt - 1e-9)))


def spike_series(x: np.ndarray, marks: Sequence[float], height: float, base: float = 0.0) -> np.ndarray:
    """``base`` over the axis ``x`` with ``height`` at the sample nearest each mark inside it.

    Parameters
    ----------
    x : numpy.ndarray
        The axis (e.g. angle, deg).
    marks : sequence of float
        Mark positions on the axis.
    height : float
        Value at the marks.
    base : float
        Value elsewhere.

    Returns
    -------
    spike_series : numpy.ndarray
        The series (unit of ``height``).
    """
    out = np.full(x.size, float(base))
    if x.size == 0:
        return out
    for m in marks:
        if x[0] <= m <= x[-1]:
            out[int(np.argmin(np.abs(x - m)))] = height
    return out


def window_series(
    x: np.ndarray, window: tuple[float, float], lo: float, hi: float, period: float = 360.0
) -> np.ndarray:
    """A bracket over the window of ``x`` (deg, mod ``period``): ``hi`` inside, ``lo`` at the two samples
    just outside it (the bracket's legs), NaN elsewhere (not drawn).

    Parameters
    ----------
    x : numpy.ndarray
        Angle axis, deg.
    window : tuple of float
        Window start and end, deg.
    lo, hi : float
        Values of the legs and inside.
    period : float
        Period of the axis, deg.

    Returns
    -------
    window_series : numpy.ndarray
        The bracket series (NaN where not drawn).
    """
    a, b = window
    inside = np.mod(x - a, period) <= (b - a)
    out = np.where(inside, hi, np.nan)
    edges = np.flatnonzero(np.diff(inside.astype(np.int8)) != 0)
    for i in edges:
        j = i if not inside[i] else i + 1  # the outside neighbour of each edge
        out[j] = lo
    return out


@fill(_DOC)
def suffix(case: CaseLog) -> str:
    """Field suffix of the vibration signal's unit (``m_s2``), with a leading ``_`` (or ``""``).

    Parameters
    ----------
    %(case)s

    Returns
    -------
    suffix : str
        The suffix.
    """
    v = case.views
    assert v is not None
    d = display_unit(v.unit)
    return f"_{d.suffix}" if d.suffix else ""


def view_messages(rec: Recording) -> list[tuple[str, MessageDef, dict[str, np.ndarray]]]:
    """Every view message of a recording as ``(topic, type, values)`` (display units; axes first).

    Parameters
    ----------
    rec : Recording
        The recording.

    Returns
    -------
    view_messages : list of tuple
        ``(topic, MessageDef, values)``.
    """
    out: list[tuple[str, MessageDef, dict[str, np.ndarray]]] = []
    cases = [c for c in rec.cases if c.views is not None]
    axes_done: set[str] = set()

    def axis(topic: str, values: np.ndarray) -> None:
        if topic not in axes_done:
            axes_done.add(topic)
            out.append((topic, AXIS[topic], {AXIS[topic].fields[0].name: values}))

    window = next((c.v.crack_window_deg for c in cases if c.views and c.v.crack_window_deg), None)
    _spectra(cases, out, axis)
    _averages(cases, out, axis, window)
    _indicators(cases, out, axis)
    _stiffness(cases, out, axis, window)
    return out


def _spectra(cases, out, axis) -> None:
    with_spec = [c for c in cases if c.v.spectrum is not None]
    if not with_spec:
        return
    first = with_spec[0].v.spectrum
    n = first.order.size
    with_spec = [c for c in with_spec if c.v.spectrum.order.size == n]
    axis("/axis/order", first.order)
    levels = {c.name: level_db(c.v.spectrum.amplitude, c.v.unit)[0] for c in with_spec}
    top = max(float(np.max(v)) for v in levels.values()) + 3.0
    floor = min(float(np.min(v)) for v in levels.values())
    for c in with_spec:
        out.append(
            (view_topic(c.name, "spectrum"), _arrays("Spectrum", ["level_db"]), {"level_db": levels[c.name]})
        )
    mesh = spike_series(first.order, first.mesh_orders, top, floor)
    side = spike_series(first.order, first.sideband_orders, floor + 0.8 * (top - floor), floor)
    out.append(
        (
            MARKERS["spectrum"],
            _arrays("SpectrumMarkers", ["mesh_order_db", "sideband_db"]),
            {"mesh_order_db": mesh, "sideband_db": side},
        )
    )


def _averages(cases, out, axis, window) -> None:
    with_avg = [c for c in cases if c.v.average is not None]
    if not with_avg:
        return
    first = with_avg[0].v.average
    with_avg = [c for c in with_avg if c.v.average.tsa.size == first.tsa.size]
    axis("/axis/angle", first.angle_deg)
    sfx = suffix(with_avg[0])
    scale = display_unit(with_avg[0].v.unit).scale
    names = [f"tsa{sfx}", f"residual{sfx}", f"difference{sfx}"]
    hi = dict.fromkeys(names, 0.0)
    lo = dict.fromkeys(names, 0.0)
    for c in with_avg:
        a = c.v.average
        vals = {names[0]: a.tsa * scale, names[1]: a.residual * scale, names[2]: a.difference * scale}
        for k, v in vals.items():
            hi[k], lo[k] = max(hi[k], float(np.max(v))), min(lo[k], float(np.min(v)))
        out.append((view_topic(c.name, "average"), _arrays("SynchronousAverage", names), vals))
    if window is not None:  # one bracket per plot, spanning that plot's values
        bands = {f"window_{k}": window_series(first.angle_deg, window, lo[k], hi[k]) for k in names}
        out.append((MARKERS["average"], _arrays("AngleWindow", list(bands)), bands))


def _indicators(cases, out, axis) -> None:
    with_rev = [c for c in cases if c.v.per_revolution is not None]
    if not with_rev:
        return
    first = with_rev[0].v.per_revolution
    axis("/axis/revolution", first.t_end_s)
    for c in with_rev:
        r = c.v.per_revolution
        if r.t_end_s.size != first.t_end_s.size:
            continue
        out.append(
            (
                view_topic(c.name, "indicators"),
                _arrays("RevolutionIndicators", ["fm4", "na4", "kurtosis"]),
                {"fm4": r.fm4, "na4": r.na4, "kurtosis": r.kurtosis},
            )
        )


def _stiffness(cases, out, axis, window) -> None:
    with_k = [c for c in cases if c.v.stiffness is not None]
    if not with_k:
        return
    first = with_k[0].v.stiffness
    axis("/axis/table_angle", first.angle_deg)
    scale = display_unit("N/m").scale
    hi, lo = -math.inf, math.inf
    for c in with_k:
        s = c.v.stiffness
        if s.angle_deg.size != first.angle_deg.size:
            continue
        vals = {"k_n_um": s.k * scale}
        if s.k_raw is not None:
            vals["k_raw_n_um"] = s.k_raw * scale
        hi, lo = max(hi, float(np.max(vals["k_n_um"]))), min(lo, float(np.min(vals["k_n_um"])))
        out.append(
            (
                view_topic(c.name, "stiffness"),
                _arrays("StiffnessCurve" if s.k_raw is None else "StiffnessCurveRaw", list(vals)),
                vals,
            )
        )
    if window is not None and math.isfinite(hi):
        band = window_series(first.angle_deg, window, lo, hi)
        out.append(
            (
                MARKERS["stiffness"],
                _arrays("AngleWindowStiffness", ["crack_interval_n_um"]),
                {"crack_interval_n_um": band},
            )
        )


@fill(_DOC)
def type_name(case: str) -> str:
    """A ROS 2 type-name part (CamelCase alphanumerics) from a case name.

    Parameters
    ----------
    %(case2)s

    Returns
    -------
    type_name : str
        The type-name part.
    """
    parts = [p for p in re.split(r"[^A-Za-z0-9]+", case) if p]
    return "".join(p[:1].upper() + p[1:] for p in parts) or "Case"
