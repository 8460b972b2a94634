"""Data of the diagnostic views of the logs, computed with the package's own analysis functions.

This is the one module of :mod:`dynamics.logs` that calls the analysis (:mod:`dynamics.diagnostics`):
the order spectrum with its markers (:func:`~dynamics.diagnostics.spectrum`,
:func:`~dynamics.diagnostics.spectral_markers`), the time-synchronous average with its residual and
difference signals (:func:`~dynamics.diagnostics.time_synchronous_average`,
:func:`~dynamics.diagnostics.residual_signal`, :func:`~dynamics.diagnostics.difference_signal`), the
indicators of the record (:func:`~dynamics.diagnostics.indicators`, the numbers of the run summary) and
per revolution (:func:`~dynamics.diagnostics.fm4`, :func:`~dynamics.diagnostics.na4`,
:func:`~dynamics.diagnostics.kurtosis`). The writers only scale and draw what it returns; a change of
the measurement chain is a change here. Definitions: ``docs/model/dynamics.md`` section 9 (Lebold et
al. 2000); views: ``docs/model/logs.md``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from dynamics import diagnostics as dg
from dynamics.logs._common import LogError

__all__ = [
    "Spectrum",
    "SynchronousAverage",
    "RevolutionIndicators",
    "StiffnessCurve",
    "CaseViews",
    "case_views",
    "views_of_result",
    "MESH_HARMONICS",
    "SIDEBANDS",
]

#: mesh harmonics shown in the order spectrum (up to this many, and below the Nyquist frequency)
MESH_HARMONICS = 6
#: shaft-order sidebands marked on each side of a mesh harmonic
SIDEBANDS = 3


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Single-sided amplitude spectrum (Hann) of the vibration signal over shaft orders.

    ``order = f / f_shaft`` (shaft = the angle gear, the cracked gear); ``amplitude`` in the signal's SI
    unit; ``mesh_orders`` = ``n z`` and ``sideband_orders`` = ``n z +- j`` (``j <= SIDEBANDS``).
    """

    order: np.ndarray
    amplitude: np.ndarray
    mesh_orders: tuple[float, ...]
    sideband_orders: tuple[float, ...]


@dataclass(frozen=True, eq=False)
class SynchronousAverage:
    """TSA over the record's complete revolutions, its residual and difference signals (SI unit).

    ``angle_deg``: angle of the angle gear in [0, 360), increasing (the average re-ordered so that it
    starts at 0).
    """

    angle_deg: np.ndarray
    tsa: np.ndarray
    residual: np.ndarray
    difference: np.ndarray
    revolutions: int


@dataclass(frozen=True, eq=False)
class RevolutionIndicators:
    """Indicators of each complete revolution, at the time ``t_end_s`` the revolution ends.

    ``fm4``: kurtosis of the difference signal of that revolution; ``na4``: its residual's fourth
    moment over the mean residual variance of the revolutions up to it (the trended NA4 of Lebold
    2000); ``kurtosis``: of the raw signal over the revolution.
    """

    t_end_s: np.ndarray
    fm4: np.ndarray
    na4: np.ndarray
    kurtosis: np.ndarray


@dataclass(frozen=True, eq=False)
class StiffnessCurve:
    """The mesh stiffness table over the angle of the angle gear (first load level), N/m."""

    angle_deg: np.ndarray
    k: np.ndarray
    k_raw: np.ndarray | None


@dataclass(frozen=True, eq=False)
class CaseViews:
    """Every diagnostic view of one case (``None`` where the record is too short for it)."""

    signal: str
    unit: str
    record: Mapping[str, Any]
    spectrum: Spectrum | None
    average: SynchronousAverage | None
    per_revolution: RevolutionIndicators | None
    stiffness: StiffnessCurve | None
    crack_window_deg: tuple[float, float] | None


def _spectrum(x: np.ndarray, rate_hz: float, mesh_hz: float, shaft_hz: float) -> Spectrum:
    f, amp = dg.spectrum(x, rate_hz)
    fmax = min(0.5 * rate_hz, (MESH_HARMONICS + 0.5) * mesh_hz)
    sel = (f > 0.0) & (f <= fmax)
    marks = dg.spectral_markers(mesh_hz, shaft_hz, fmax, sidebands=SIDEBANDS)
    return Spectrum(
        order=f[sel] / shaft_hz,
        amplitude=amp[sel],
        mesh_orders=tuple(h / shaft_hz for h in marks["harmonics"]),
        sideband_orders=tuple(s / shaft_hz for s in marks["sidebands"]),
    )


def _average(x: np.ndarray, angle: np.ndarray, z: int) -> SynchronousAverage | None:
    tsa, revs = dg.time_synchronous_average(x, angle)
    if revs < 1:
        return None
    n = tsa.size
    phi = np.mod(float(np.unwrap(angle)[0]) + 2.0 * math.pi * np.arange(n) / n, 2.0 * math.pi)
    order = np.argsort(phi, kind="stable")
    return SynchronousAverage(
        angle_deg=np.degrees(phi[order]),
        tsa=tsa[order],
        residual=dg.residual_signal(tsa, z)[order],
        difference=dg.difference_signal(tsa, z)[order],
        revolutions=revs,
    )


def _per_revolution(t: np.ndarray, x: np.ndarray, angle: np.ndarray, z: int) -> RevolutionIndicators | None:
    th = np.unwrap(angle)
    turns = np.floor((th - th[0]) / (2.0 * math.pi) * (1.0 + 1e-12)).astype(np.int64)
    starts = np.searchsorted(turns, np.arange(int(turns[-1]) + 1), side="left")
    bounds = [*starts.tolist(), x.size]  # the last revolution may end on the last sample
    rows: list[tuple[float, float, float, float]] = []
    residuals: list[np.ndarray] = []
    for k in range(len(bounds) - 1):
        i0, i1 = int(bounds[k]), int(bounds[k + 1])
        seg_x, seg_a = x[i0 : i1 + 1], angle[i0 : i1 + 1]  # + the next revolution's first sample
        if seg_x.size < 8:
            continue
        tsa, revs = dg.time_synchronous_average(seg_x, seg_a)
        if revs < 1:
            continue
        rows.append(
            (
                float(t[min(i1, t.size - 1)]),
                dg.fm4(tsa, z),
                dg.na4(tsa, z, baseline_residuals=residuals),
                dg.kurtosis(x[i0:i1]),
            )
        )
        residuals.append(dg.residual_signal(tsa, z))
    if not rows:
        return None
    cols = np.array(rows, dtype=np.float64).T
    return RevolutionIndicators(t_end_s=cols[0], fm4=cols[1], na4=cols[2], kurtosis=cols[3])


def _stiffness(table: Any) -> StiffnessCurve | None:
    if table is None:
        return None
    angle = np.asarray(table.angle_rad, dtype=np.float64)
    k = np.atleast_2d(np.asarray(table.k, dtype=np.float64))[0]
    raw = getattr(table, "k_raw", None)
    k_raw = None if raw is None else np.atleast_2d(np.asarray(raw, dtype=np.float64))[0]
    if k.size != angle.size or (k_raw is not None and k_raw.size != angle.size):
        raise LogError(
            f"table.k must have shape (N,) or (L, N) with N = {angle.size}; got {np.shape(table.k)}"
        )
    return StiffnessCurve(np.degrees(angle), k, k_raw)


def case_views(
    t: np.ndarray,
    x: np.ndarray,
    angle: np.ndarray,
    *,
    signal: str,
    unit: str,
    rate_hz: float,
    z: int,
    mesh_hz: float,
    shaft_hz: float,
    table: Any = None,
    crack_window_deg: tuple[float, float] | None = None,
) -> CaseViews:
    """The diagnostic views of one case.

    Parameters
    ----------
    t : numpy.ndarray
        (n,) time, s.
    x : numpy.ndarray
        (n,) vibration signal (SI unit ``unit``), the one the run summary analyses.
    angle : numpy.ndarray
        (n,) angle of the angle gear (the cracked gear), rad.
    signal, unit : str
        Name and SI unit of ``x``.
    rate_hz : float
        Sampling rate, Hz.
    z : int
        Teeth of the angle gear.
    mesh_hz, shaft_hz : float
        Mesh frequency and rotation frequency of the angle gear, Hz.
    table : StiffnessTable, optional
        Mesh stiffness table for the k(θ) view.
    crack_window_deg : (float, float), optional
        Angles of the angle gear at which the cracked tooth enters and leaves contact, deg (its
        meshing interval); ``None`` for a healthy pair.

    Returns
    -------
    CaseViews
    """
    xs = np.asarray(x, dtype=np.float64)
    ang = np.asarray(angle, dtype=np.float64)
    if xs.size < 2 or not (np.all(np.isfinite(xs)) and np.all(np.isfinite(ang))):
        return CaseViews(signal, unit, {}, None, None, None, _stiffness(table), crack_window_deg)
    record = dg.indicators(xs, ang, z)
    return CaseViews(
        signal=signal,
        unit=unit,
        record=record,
        spectrum=_spectrum(xs, rate_hz, mesh_hz, shaft_hz),
        average=_average(xs, ang, z),
        per_revolution=_per_revolution(np.asarray(t, dtype=np.float64), xs, ang, z),
        stiffness=_stiffness(table),
        crack_window_deg=crack_window_deg,
    )


def views_of_result(
    result: Any,
    table: Any = None,
    *,
    crack_window_deg: tuple[float, float] | None = None,
    key: str = "record",
) -> CaseViews:
    """:func:`case_views` of a :class:`dynamics.result.SimulationResult`.

    With a measurement chain (``result.sensor``, the default of ``simulate``) the views show the
    *measured* signal (:func:`dynamics.monitoring.analyse`, background seeded by ``key``: the case
    name, as the run summary uses) and the record's indicators are the summary's (order-tracked TSA);
    without one, the simulated signal, point-sampled.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation.
    table : itvms.table.StiffnessTable, optional
        Its stiffness table (the k(θ) view).
    crack_window_deg : tuple of float, optional
        The cracked tooth's meshing interval, deg.
    key : str
        Seed key of the measurement background.

    Returns
    -------
    CaseViews
        The diagnostic views (display units).
    """
    measured = _measured(result, key)
    name = result.vibration_signal if measured is None else measured[0]
    p = result.params
    views = case_views(
        result.t,
        result[name] if measured is None else measured[1],
        result["angle"],
        signal=name if measured is None else f"{name} (measured)",
        unit=result.unit(name),
        rate_hz=result.rate_hz,
        z=p.z_a,
        mesh_hz=p.mesh_frequency,
        shaft_hz=p.shaft_frequency,
        table=table,
        crack_window_deg=crack_window_deg,
    )
    if measured is not None and views.record:
        views = replace(views, record={**views.record, **measured[2]})
    return views


def _measured(result: Any, key: str) -> tuple[str, np.ndarray, dict[str, Any]] | None:
    """(signal, measured samples on the record's time axis, record indicators), or None."""
    sensor = getattr(result, "sensor", None)
    dense = getattr(result, "dense", None)
    if sensor is None or dense is None:
        return None
    from dynamics.monitoring import MeasurementWarning

    name = sensor.signal_for(result.params.model)
    if name not in dense.units:
        return None
    with warnings.catch_warnings():  # reported by the run's own analysis (the same report)
        warnings.simplefilter("ignore", MeasurementWarning)
        rep = result.report(sensor, key)
    m = rep.measurement
    x = m.stream[m.margin : m.margin + result.t.size]
    if x.size != result.t.size:
        return None
    record = {k: v for k, v in rep.indicators.items() if isinstance(v, int | float)}
    record["revolutions"] = rep.revolutions.count
    return name, np.asarray(x, dtype=np.float64), record
