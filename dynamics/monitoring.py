"""Condition monitoring of one simulated run: measure, order-track, average, compute the indicators.

:func:`analyse` is the one pipeline every consumer calls (``itvms simulate``, ``itvms run``, the
sweep): the measurement chain (:mod:`dynamics.acquisition`), the tachometer and the angle-domain
TSA (:mod:`dynamics.order_tracking`), the indicators of the registry (:mod:`dynamics.indicators`)
on the measured record, and, beside them, the *ideal* indicators of the noiseless point-sampled
signal (``needs_background`` ones undefined). ``docs/model/dynamics.md`` section 13.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dynamics.acquisition import Measurement, SensorChain, measure, measure_channel
from dynamics.diagnostics import time_synchronous_average
from dynamics.indicators import evaluate, record
from dynamics.order_tracking import Revolutions, angle_map, resample_revolutions, tacho_pulses
from itvms.errors import ConfigError

__all__ = [
    "ConditionReport",
    "MeasurementWarning",
    "analyse",
    "condition",
    "order_tracked",
    "ideal_indicators",
    "ideal_tsa",
    "summary_record",
    "LOW_SNR_DB",
]

#: below this SNR of the measured record (filtered signal power / background power) a warning says
#: that the background dominates the measured signal
LOW_SNR_DB = 10.0


class MeasurementWarning(UserWarning):
    """The measurement of a run is questionable (clipping, overload, low SNR, short pre-roll)."""


@dataclass(frozen=True, eq=False)
class ConditionReport:
    """Everything the indicators of one run come from.

    Attributes
    ----------
    measurement : Measurement
        The measured record (with margins) and the chain it was measured with.
    revolutions : Revolutions
        The complete revolutions of the angle gear in the angle domain.
    tsa : ndarray
        Their average (empty without a complete revolution).
    z : int
        Teeth of the angle gear.
    pulses : ndarray
        Tachometer pulse times, s (record time axis).
    indicators : dict
        Measured indicators (the registry's, None when undefined).
    ideal : dict
        Indicators of the noiseless, unfiltered simulated signal, point-sampled at the DAQ rate.
    warnings : list of str
    """

    measurement: Measurement
    revolutions: Revolutions
    tsa: np.ndarray
    z: int
    pulses: np.ndarray
    indicators: dict[str, float | None]
    ideal: dict[str, float | None]
    warnings: list[str] = field(default_factory=list)

    @property
    def chain(self) -> dict[str, Any]:
        return self.measurement.chain


def order_tracked(source, meas: Measurement, chain: SensorChain) -> tuple[Revolutions, np.ndarray]:
    """The measured stream resampled per revolution of the angle gear, and the tachometer pulses
    (from the ``"angle"`` channel of ``source``, a dense record).

    Parameters
    ----------
    source : DenseRecord
        Dense record with the ``"angle"`` channel (rad).
    meas : Measurement
        The measured stream.
    chain : SensorChain
        The measurement chain.

    Returns
    -------
    tuple
        ``(revolutions, pulses)``: the resampled stream (m/s^2) and the pulse times, s.
    """
    t_stream = meas.t0 + np.arange(meas.stream.size) / meas.fs
    lo, hi = source.span  # the tachometer sees the simulated span (a short warm-up ends it early)
    t_stream = t_stream[(t_stream >= lo) & (t_stream <= hi)]
    theta = source.sample(t_stream, "angle")
    pulses = tacho_pulses(theta, t_stream, refine=lambda t: source.sample(t, "angle"))
    k0 = int(round(float(source.sample(pulses[:1], "angle")[0]) / (2.0 * math.pi))) if pulses.size else 0
    amap = angle_map(pulses, k0, t=t_stream, theta=theta)
    revs = resample_revolutions(
        meas.stream, meas.t0, meas.fs, amap, chain.kernel(meas.fs), record=(0.0, meas.x.size / meas.fs)
    )
    return revs, pulses


def condition(
    source, name: str, fs: float, n: int, z: int, chain: SensorChain, key: str, *, peak: float = 0.0
) -> ConditionReport:
    """Measurement, order tracking and the measured indicators of a dense record ``source`` with the
    displacement channel of the acceleration ``name`` and the angle channel ``"angle"`` (no DTE, no
    ideal indicators); see :func:`dynamics.acquisition.measure_channel` for the arguments.

    Parameters
    ----------
    source : DenseRecord
        Dense displacement record (m) with the angle channel (rad).
    name : str
        The measured acceleration.
    fs : float
        DAQ rate, Hz.
    n : int
        Samples of the record.
    z : int
        Teeth of the angle gear.
    chain : SensorChain
        The measurement chain.
    key : str
        Seed key of the background.
    peak : float
        Peak of the unfiltered acceleration, m/s^2.

    Returns
    -------
    ConditionReport
        Measurement, revolutions and indicators.
    """
    meas = measure_channel(source, name, fs, n, chain, key, peak=peak)
    revs, pulses = order_tracked(source, meas, chain)
    tsa = revs.tsa()
    measured = evaluate(meas.x, tsa if revs.count else None, z)
    return ConditionReport(meas, revs, tsa, z, pulses, measured, {}, list(meas.warnings))


def ideal_indicators(result, signal: str | None = None) -> dict[str, float | None]:
    """Indicators of the simulated signal as it is (noiseless, point-sampled at the output rate,
    TSA by :func:`dynamics.diagnostics.time_synchronous_average`); ``needs_background`` ones None.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation (SI).
    signal : str, optional
        Signal name (default the vibration signal).

    Returns
    -------
    dict
        ``{name: value or None}`` in each indicator's unit.
    """
    name = signal or result.vibration_signal
    return evaluate(
        result[name], ideal_tsa(result, name), result.params.z_a, dte=result["dte"], noiseless=True
    )


def ideal_tsa(result, signal: str) -> np.ndarray | None:
    """TSA of the simulated signal as it is (:func:`dynamics.diagnostics.time_synchronous_average`),
    None without a complete revolution.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation (SI).
    signal : str
        Signal name.

    Returns
    -------
    numpy.ndarray or None
        The TSA (signal unit).
    """
    x = result[signal]
    if x.size < 2:
        return None
    tsa, revs = time_synchronous_average(x, result["angle"])
    return tsa if revs else None


def analyse(result, chain: SensorChain | None = None, key: str = "record") -> ConditionReport:
    """Measure a simulated run and compute its indicators.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        Simulated with ``**chain.simulate_options(model, rate_hz)`` (a dense record of the sensor's
        displacement and the angle).
    chain : SensorChain, optional
        The measurement chain (default :class:`SensorChain()`).
    key : str
        Seed key of the background (e.g. ``"healthy"``, a sweep case key).

    Returns
    -------
    ConditionReport
        Measurement, order tracking, measured and ideal indicators.
    """
    chain = chain or SensorChain()
    if result.t.size < 2:
        raise ConfigError("analyse: the record has fewer than 2 samples")
    meas = measure(result, chain, key)
    revs, pulses = order_tracked(result.dense, meas, chain)
    tsa = revs.tsa()
    z = result.params.z_a
    quiet = _no_background(chain)
    measured = evaluate(meas.x, tsa if revs.count else None, z, dte=result["dte"], noiseless=quiet)
    ideal = ideal_indicators(result, meas.signal)
    warns = list(meas.warnings) + _snr_warning(meas, chain)
    for w in warns:
        warnings.warn(w, MeasurementWarning, stacklevel=2)
    return ConditionReport(meas, revs, tsa, z, pulses, measured, ideal, warns)


def _no_background(chain: SensorChain) -> bool:
    return chain.snr_dB is None and chain.background_density == 0.0


def _snr_warning(meas: Measurement, chain: SensorChain) -> list[str]:
    noise = float(meas.chain["noise_rms_m_s2"])
    x = meas.clean[meas.margin : meas.clean.size - meas.margin]
    px = float(np.var(x))
    if noise <= 0.0 or px <= 0.0:
        return []
    snr = 10.0 * math.log10(px / noise**2)
    if snr >= LOW_SNR_DB:
        return []
    return [
        f"measurement: SNR {snr:.1f} dB (< {LOW_SNR_DB:g} dB): the background dominates the measured "
        f"{meas.signal}; the indicators describe the background (check sensor.machine_velocity_mm_s, "
        "sensor.noise_floor_m_s2_rtHz, sensor.snr_dB)"
    ]


def summary_record(report: ConditionReport) -> dict[str, Any]:
    """The JSON-ready summary of a report: measured indicators, ideal indicators (noiseless ones
    flagged), the chain and the order tracking (what ``itvms simulate --json`` prints).

    Parameters
    ----------
    report : ConditionReport
        The report of :func:`analyse`.

    Returns
    -------
    dict
        The summary (indicators in their units, rates in Hz).
    """
    m = report.measurement
    return {
        "signal": m.signal,
        "signal_unit": m.unit,
        "indicators": record(report.indicators, f"{m.signal} (measured)", m.unit),
        "ideal_indicators": record(
            report.ideal, f"{m.signal} (ideal: noiseless, point-sampled)", m.unit, noiseless=True
        ),
        "revolutions": report.revolutions.count,
        "points_per_revolution": report.revolutions.n_per_rev,
        "measurement": m.chain,
    }
