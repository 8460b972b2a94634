"""The front end :func:`simulate`: warm-up, optional shooting for the periodic steady state, the
record at uniform sample times (optionally on a speed ramp) and the dense record of the measurement
chain (``docs/model/dynamics.md`` section 7)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from dynamics.acquisition import SensorChain
from dynamics.engines import resolve_engine
from dynamics.integrate.integrator import Integrator, check_settings
from dynamics.integrate.sampling import dense_log, preroll
from dynamics.integrate.shooting import shoot_periodic
from dynamics.models import SpeedRamp, make_model
from dynamics.params import DynamicsParameters
from dynamics.result import SimulationResult
from dynamics.run import RunSettings
from itvms.errors import ConfigError
from itvms.table import TWO_PI

__all__ = ["simulate"]

#: the measurement chain :func:`simulate` prepares the record for by default
_DEFAULT_SENSOR = SensorChain()
#: the defaults of :func:`simulate` (those of the ``[dynamics]`` keys)
_RUN = RunSettings()


def simulate(
    table,
    params: DynamicsParameters | None = None,
    *,
    method: str = _RUN.method,
    rtol: float = _RUN.rtol,
    atol: float = _RUN.atol,
    duration_s: float = _RUN.duration_s,
    rate_hz: float = _RUN.rate_hz,
    warmup_revs: float = _RUN.warmup_revs,
    shooting: bool = _RUN.shooting,
    y0: np.ndarray | None = None,
    max_nfev: int = _RUN.max_nfev,
    engine: str = _RUN.engine,
    progress: Callable[[float], object] | None = None,
    ramp_end_rad_s: float | None = None,
    sensor: SensorChain | None = _DEFAULT_SENSOR,
    dense_signals: tuple[str, ...] = (),
    dense_pad_s: float = 0.0,
) -> SimulationResult:
    """Simulate the gear pair and record uniform time histories.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness over one revolution of the cracked gear.
    params : DynamicsParameters
        From :func:`~dynamics.params.parameters_from_table` (required).
    method, engine, rtol, atol, max_nfev, duration_s, rate_hz, warmup_revs : str, str, float, float, int, float, float, float
        The ``dynamics.*`` keys of these names (docs/CONFIG.md: units, ranges): ``solve_ivp`` method,
        engine (``result.info["engine"]``), tolerances (SI), RHS budget, recorded duration after the
        warm-up (s), output rate (Hz; ``floor(duration_s rate_hz)`` samples, >= 1), warm-up revolutions.
    shooting, y0 : bool, ndarray or None
        Start the record from the periodic steady state (Newton shooting; ``result.info["shooting"]``);
        initial state at ``t = 0`` (default: the static equilibrium at angle 0).
    progress : callable, optional
        ``progress(fraction)`` of the simulated time done, in [0, 1]; last call with 1.0.
    ramp_end_rad_s : float, optional
        Run-up / run-down: the nominal pinion speed goes linearly over the record from ``params.speed_rad_s``
        to this value, rad/s (> 0; docs/model/dynamics.md 4.6, ``result.info["ramp"]``; None: constant).
    sensor : dynamics.acquisition.SensorChain or None
        The measurement chain: its signal's displacement and the angle are recorded as dense output
        with the pre/post-roll it needs (None: no dense record).
    dense_signals, dense_pad_s : tuple of str, float
        Further dense channels (:mod:`dynamics.dense`: ``"y1"``, or ``"ay1"`` through its displacement;
        ``"angle"`` always) and how long the dense record extends before and after the record, s (>= 0).

    Returns
    -------
    SimulationResult
        ``t`` starts at 0 at the end of the warm-up.

    Raises
    ------
    ConfigError, ConvergenceError
        Bad settings (naming the parameter, range and value); the solver failed or the RHS budget ran out.
    """
    engine, ramp_alpha = _check_inputs(
        params, method, rtol, atol, engine, duration_s, rate_hz, warmup_revs, max_nfev, ramp_end_rad_s
    )
    assert params is not None
    wall0 = time.perf_counter()
    model = make_model(params, table)
    integ = Integrator(model, method, rtol, atol, max_nfev=max_nfev, engine=engine)
    z = model.initial_state() if y0 is None else np.array(y0, dtype=float)
    t_w = warmup_revs * params.revolution_period
    if progress is not None:
        integ.progress = _fraction_done(progress, t_w + max(duration_s, 0.5 / rate_hz))
    t_rec, t_samples, t_end = _record_times(duration_s, rate_hz, t_w)
    names, pad = _dense_request(sensor, params.model, float(rate_hz), dense_signals, dense_pad_s)
    log = dense_log(names, pad, t_w, max(t_end, t_w + 0.5 / rate_hz))
    z, info = _start_of_record(integ, z, t_w, shooting, log, pad)
    integ.steps = log
    ramp = (ramp_alpha, t_w, float(ramp_end_rad_s or 0.0), float(duration_s))
    rec = integ if ramp_alpha is None else _ramped(integ, params, table, ramp, info)
    _, samples = rec.run(t_w, z, t_end if log is None else log.t_hi, t_samples)
    _add_counts(integ, rec, progress)
    info.update(engine=engine, method=method, rtol=rtol, atol=atol, duration_s=duration_s, rate_hz=rate_hz)
    _count_info(info, integ, table, warmup_revs, t_w, time.perf_counter() - wall0)
    return _result(integ, samples, log, info, params, sensor, pad, t_rec)


def _check_inputs(
    params, method, rtol, atol, engine, duration_s, rate_hz, warmup_revs, max_nfev, ramp_end_rad_s
):
    """Check the arguments of :func:`simulate` before any work; ``(engine, ramp acceleration or None)``."""
    if params is None:
        raise ConfigError("simulate needs params: build them with dynamics.params.parameters_from_table")
    check_settings(method, rtol, atol)
    engine = resolve_engine(engine, method)
    _check_record(duration_s, rate_hz, warmup_revs, max_nfev)
    return engine, _ramp_alpha(params, ramp_end_rad_s, duration_s)


def _fraction_done(progress: Callable[[float], object], t_total: float) -> Callable[[float], object]:
    """``progress`` called with the fraction of ``t_total`` (s) simulated, clipped to [0, 1]."""
    return lambda t: progress(min(1.0, max(0.0, t / t_total)))


def _record_times(duration_s: float, rate_hz: float, t_w: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Record times from 0 (s), the same from the end of the warm-up ``t_w`` (s), and the end time (s)."""
    n = max(1, int(math.floor(duration_s * rate_hz + 1e-9)))
    t_rec = np.arange(n) / float(rate_hz)
    t_samples = t_w + t_rec
    t_end = t_samples[-1] if t_samples[-1] > t_w else t_w + 0.5 / rate_hz
    return t_rec, t_samples, float(t_end)


def _add_counts(integ: Integrator, rec: Integrator, progress: Callable[[float], object] | None) -> None:
    """Add the counters of the ramped record's integrator ``rec`` to the warm-up's ``integ``; the
    last progress call (1.0)."""
    if rec is not integ:
        for k in ("nfev", "n_calls", "n_breakpoints", "n_contact_events"):
            setattr(integ, k, getattr(integ, k) + getattr(rec, k))
    if progress is not None:
        progress(1.0)


def _count_info(
    info: dict, integ: Integrator, table: Any, warmup_revs: float, t_w: float, wall: float
) -> None:
    """The run's counters, warm-up, wall time (s) and table hash into ``info``."""
    info.update(warmup_revs=warmup_revs, t_start_s=t_w, nfev=integ.nfev, solver_calls=integ.n_calls)
    info.update(breakpoints=integ.n_breakpoints, contact_events=integ.n_contact_events, wall_s=wall)
    info["table_hash"] = getattr(table, "content_hash", None)
    # the dop853 engine's right-hand side: compiled from the model's statements or its Python function
    info["rhs"] = "c" if integ.compiled else "python"


def _dense_request(sensor, model: str, rate_hz: float, names: tuple[str, ...], pad: float):
    """The dense channels and pad of a run: those asked for plus the measurement chain's."""
    if sensor is None:
        return names, pad
    opts = sensor.simulate_options(model, rate_hz)
    return tuple(dict.fromkeys((*opts["dense_signals"], *names))), max(float(pad), opts["dense_pad_s"])


def _start_of_record(integ: Integrator, z: np.ndarray, t_w: float, shooting: bool, log, pad: float):
    """The state at the start ``t_w`` of the record: after the warm-up, or the periodic steady state
    (Newton shooting, with the dense pre-roll before it); ``(state, info)``."""
    integ.steps = None if shooting else log
    if t_w > 0.0:
        z, _ = integ.run(0.0, z, t_w)
    info: dict = {}
    if shooting:
        z, rep = shoot_periodic(integ, t_w, z)
        preroll(integ, log, z, t_w, pad)
        info["shooting"] = {
            "residual": rep.residual,
            "iterations": rep.iterations,
            "converged": rep.converged,
            "history": list(rep.history),
            "nfev": rep.nfev,
        }
    return z, info


def _check_record(duration_s: float, rate_hz: float, warmup_revs: float, max_nfev: int) -> None:
    """Refuse record settings out of range (naming the key, the range and the value)."""
    for name, v, lo, hi in (
        ("duration_s", duration_s, 0.0, 1e4),
        ("rate_hz", rate_hz, 1.0, 1e8),
        ("warmup_revs", warmup_revs, 0.0, 1e4),
        ("max_nfev", max_nfev, 1.0, 1e12),
    ):
        if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi) or (
            name == "duration_s" and v <= 0.0
        ):
            bracket = "(" if name == "duration_s" else "["
            raise ConfigError(f"dynamics.{name} must be in {bracket}{lo!r}, {hi!r}]; got {v!r}")


def _ramp_alpha(params: DynamicsParameters, ramp_end_rad_s: float | None, duration_s: float) -> float | None:
    """Angular acceleration of the pinion's nominal speed over the record, rad/s^2 (None: constant)."""
    if ramp_end_rad_s is None:
        return None
    w_end = ramp_end_rad_s
    if not (isinstance(w_end, int | float) and math.isfinite(w_end) and 0.0 < w_end <= 1e5):
        raise ConfigError(f"ramp_end_rad_s (end speed of the ramp) must be in (0, 1e5] rad/s; got {w_end!r}")
    alpha1 = (float(w_end) - params.speed_rad_s) / float(duration_s)
    return alpha1 if alpha1 != 0.0 else None


def _ramped(
    integ: Integrator, params: DynamicsParameters, table, ramp: tuple[float, float, float, float], info: dict
) -> Integrator:
    """The integrator of the record on the speed ramp from ``t_w`` on; its relative states continue
    the warm-up's (the nominal angle and speed are continuous at ``t_w``). Notes the ramp in ``info``.

    ``ramp``: (acceleration alpha1 rad/s^2, start t_w s, end speed rad/s, record duration s)."""
    alpha1, t_w, end_rad_s, duration_s = ramp
    ramped = make_model(params, table, SpeedRamp(alpha1=alpha1, t0=t_w))
    rec = Integrator(
        ramped,
        integ.method,
        integ.rtol,
        integ.atol,
        max_nfev=max(1, integ.max_nfev - integ.nfev),
        engine=integ.engine,
    )
    rec.progress = integ.progress
    rec.steps = integ.steps
    info["ramp"] = {"start_rpm": params.speed_rad_s * 60.0 / TWO_PI, "end_rpm": None}
    info["ramp"].update(alpha1_rad_s2=alpha1, duration_s=None)
    info["ramp"].update(end_rpm=end_rad_s * 60.0 / TWO_PI, duration_s=duration_s)
    return rec


def _result(integ: Integrator, samples: dict, log, info: dict, params, sensor, dense_pad_s: float, t_rec):
    """The :class:`SimulationResult` of a run from its samples and dense step log."""
    states = samples.pop("_states")
    ang = np.mod(samples["angle"], TWO_PI)
    samples["angle"] = np.where(ang >= TWO_PI, 0.0, ang)  # mod of a tiny negative angle rounds to 2 pi
    dense = None
    if log is not None:
        dense = log.finish(t_ref=info["t_start_s"])
        info.update(nfev=integ.nfev + log.nfev, dense_nfev=log.nfev, dense_pad_s=float(dense_pad_s))
    units = integ.model.output_units
    signals = {k: (units[k], v) for k, v in samples.items()}
    return SimulationResult(
        t=t_rec,
        signals_=signals,
        states=states,
        state_names=integ.model.state_names,
        params=params,
        info=info,
        dense=dense,
        sensor=sensor,
    )
