"""Bounds and plausibility guards of a vibration simulation, checked before it starts.

The simulation's cost is estimated up front and refused with a :class:`~itvms.errors.WorkLimitError`
that says how to get a smaller problem:

* memory of the record: samples (``duration_s x rate_hz``) x (signals + states) doubles against
  :data:`RECORD_MEMORY_LIMIT_BYTES`;
* right-hand-side evaluations of the explicit integrator: an explicit Runge-Kutta method resolves the
  highest natural frequency f_max of the model (``dynamics.models.model_spec(params)
  .natural_frequencies(k_max)``), so the evaluations are about
  ``NFEV_PER_PERIOD x (1e-6 / rtol)^(1/6) x f_max x (warm-up + duration)`` (constant measured on the
  baseline with DOP853: 120-190 evaluations per period of f_max at rtol 1e-6), against the
  ``dynamics.max_nfev`` key (default :data:`NFEV_BUDGET`, also the budget the integration itself
  stops at); the message names the value to set to run it anyway.

Plausibility (each a warning that also goes into the JSON summaries, or an error):

* the table's mean stiffness against ISO 6336-1 (:func:`itvms.plausibility.check_mesh_stiffness`);
* ``dynamics.atol`` against the static mesh deflection F/k (error above :data:`ATOL_ERROR_FRACTION`,
  warning above :data:`ATOL_WARN_FRACTION` of it);
* the mesh frequency against the Nyquist frequency of the output rate (warning: the signals alias).
"""

from __future__ import annotations

import math
import warnings
from types import SimpleNamespace
from typing import Any

import numpy as np

from dynamics.models import model_spec
from itvms import plausibility
from itvms.docstrings import fill
from itvms.errors import ConfigError, WorkLimitError
from itvms.plausibility import PlausibilityWarning

__all__ = [
    "RECORD_MEMORY_LIMIT_BYTES",
    "NFEV_BUDGET",
    "NFEV_PER_PERIOD",
    "ATOL_ERROR_FRACTION",
    "ATOL_WARN_FRACTION",
    "estimate_nfev",
    "check_simulation",
    "check_table_stiffness",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "params": """\
params : dynamics.params.DynamicsParameters
    Model parameters (SI).""",
}

#: memory allowed for the recorded samples (signals and states), bytes
RECORD_MEMORY_LIMIT_BYTES = 2 * 1024**3
#: default right-hand-side evaluations allowed for one simulation (the ``dynamics.max_nfev`` key's default)
NFEV_BUDGET = 50_000_000
#: RHS evaluations per period of the highest natural frequency at rtol = 1e-6 (DOP853, measured)
NFEV_PER_PERIOD = 200.0
#: measured cost of one RHS evaluation of the compiled DOP853 engine, s (for the time estimate only)
_SECONDS_PER_NFEV = 3e-6
ATOL_ERROR_FRACTION = 1e-2
ATOL_WARN_FRACTION = 1e-4


def _gear_of(table) -> SimpleNamespace | None:
    """Gear inputs for the ISO comparison from a table's metadata (None when it lacks them)."""
    geo = table.metadata.geometry
    if geo is None or geo.module_m is None or geo.contact_ratio is None:
        return None
    return SimpleNamespace(
        z1=geo.z1,
        z2=geo.z2,
        x1=geo.x1 or 0.0,
        x2=geo.x2 or 0.0,
        face_width=geo.face_width_m,
        module=geo.module_m,
        contact_ratio=geo.contact_ratio,
        E=geo.youngs_modulus_Pa,
    )


def check_table_stiffness(table) -> list[str]:
    """The table's revolution-mean stiffness against ISO 6336-1 (:func:`itvms.plausibility.check_mesh_stiffness`).

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m (with its gear geometry in the metadata; without it nothing is checked).

    Returns
    -------
    check_table_stiffness : list of str
        The warning texts (empty: plausible, or no geometry to compare with).
    """
    g = _gear_of(table)
    if g is None:
        return []
    k_mean = float(np.mean(table.k if table.load_N is None else table.k[0]))
    msg = plausibility.check_mesh_stiffness(k_mean, g, g.contact_ratio, g.E)
    return [msg] if msg else []


@fill(_DOC)
def estimate_nfev(
    params, table, *, rtol: float, duration_s: float, warmup_revs: float
) -> tuple[float, float]:
    """Estimated right-hand-side evaluations of one simulation, from the highest natural frequency.

    Parameters
    ----------
    %(params)s
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m (its maximum sets the stiffest mode).
    rtol : float
        Relative tolerance of the integrator.
    duration_s : float
        Recorded duration, s.
    warmup_revs : float
        Warm-up, revolutions of the cracked gear.

    Returns
    -------
    estimate_nfev : tuple of float
        ``(nfev, f_max)``: the evaluations and the highest natural frequency, Hz.
    """
    k_max = float(np.max(table.k))
    f_max = float(np.max(model_spec(params).natural_frequencies(k_max)))
    t_total = warmup_revs * params.revolution_period + duration_s
    nfev = NFEV_PER_PERIOD * (1e-6 / rtol) ** (1.0 / 6.0) * max(f_max, params.mesh_frequency) * t_total
    return nfev, f_max


@fill(_DOC)
def check_simulation(table, params, options: dict[str, Any]) -> list[str]:
    """Refuse a simulation too large for memory or the RHS budget; warn on implausible settings.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m.
    %(params)s
    options : dict
        The keyword arguments of :func:`dynamics.integrate.simulate` (``duration_s`` s, ``rate_hz``
        Hz, ``warmup_revs``, ``rtol``, ``atol`` m).

    Returns
    -------
    check_simulation : list of str
        The warning texts (also issued as :class:`~itvms.plausibility.PlausibilityWarning`).

    Raises
    ------
    WorkLimitError
        The record or the integration would exceed its bound (the message says what to reduce).
    ConfigError
        ``dynamics.atol`` cannot resolve the static mesh deflection.
    """
    duration = float(options.get("duration_s", 0.25))
    rate = float(options.get("rate_hz", 51200.0))
    warmup = float(options.get("warmup_revs", 3.0))
    rtol = float(options.get("rtol", 1e-6))
    atol = float(options.get("atol", 1e-12))
    values = (duration, rate, warmup, rtol, atol)
    if not all(math.isfinite(v) for v in values) or duration <= 0 or rate < 1 or warmup < 0 or rtol <= 0:
        return []  # out of range: dynamics.integrate.simulate refuses it with the parameter's range
    out = check_table_stiffness(table)

    spec = model_spec(params)
    n_samples = max(1, math.floor(duration * rate + 1e-9))
    per_sample = len(spec.signals) + 2 * len(spec.dof_names) + 1
    need = 8.0 * n_samples * per_sample
    if need > RECORD_MEMORY_LIMIT_BYTES:
        n_max = RECORD_MEMORY_LIMIT_BYTES // (8 * per_sample)
        raise WorkLimitError(
            f"the record of {duration:g} s at {rate:g} Hz has {n_samples:.3g} samples x {per_sample} signals "
            f"and states = {need / 1024**3:.1f} GiB (limit {RECORD_MEMORY_LIMIT_BYTES / 1024**3:g} GiB): "
            f"keep dynamics.duration_s x dynamics.rate_hz (--duration x --rate) <= {n_max:.3g} samples"
        )

    nfev, f_max = estimate_nfev(params, table, rtol=rtol, duration_s=duration, warmup_revs=warmup)
    budget = options.get("max_nfev", NFEV_BUDGET)
    if nfev > budget:
        t_total = warmup * params.revolution_period + duration
        need = 10 ** math.ceil(math.log10(1.2 * nfev))
        raise WorkLimitError(
            f"the simulation needs about {nfev:.2g} right-hand-side evaluations (~{nfev * _SECONDS_PER_NFEV:.2g} s; "
            f"budget dynamics.max_nfev = {budget:.2g}): highest natural frequency {f_max:.4g} Hz over "
            f"{t_total:.4g} s (dynamics.warmup_revs = {warmup:g} revolutions of {params.revolution_period:.4g} s "
            f"+ dynamics.duration_s = {duration:g} s). Raise the budget (--set dynamics.max_nfev={need:d}: "
            "the memory of a run no longer grows with the evaluations, only the time), or get a smaller "
            "problem with a shorter dynamics.duration_s or dynamics.warmup_revs, a larger dynamics.rtol, or "
            "a softer dynamics.bearing_stiffness_N_m / stiffness table (f_max grows as sqrt(k))"
        )

    return out + _setting_warnings(params, atol, rate)


def _setting_warnings(params, atol: float, rate: float) -> list[str]:
    """``dynamics.atol`` against the static mesh deflection F/k (error or warning) and the mesh
    frequency against the Nyquist frequency of the output rate (warning); the warning texts."""
    out: list[str] = []
    d0 = params.nominal_force / params.k_mean
    if atol > ATOL_ERROR_FRACTION * d0:
        raise ConfigError(
            f"dynamics.atol must be well below the static mesh deflection F/k = {d0:.3g} m to resolve the "
            f"response (<= {ATOL_ERROR_FRACTION * d0:.2g}); got {atol!r}"
        )
    if atol > ATOL_WARN_FRACTION * d0:
        msg = (
            f"dynamics.atol = {atol:g} is more than {ATOL_WARN_FRACTION:g} x the static mesh deflection "
            f"F/k = {d0:.3g} m: the vibration is resolved coarsely"
        )
        warnings.warn(msg, PlausibilityWarning, stacklevel=3)  # at the caller of check_simulation
        out.append(msg)

    f_mesh = params.mesh_frequency
    if f_mesh > rate / 2.0:
        msg = (
            f"mesh frequency {f_mesh:.6g} Hz is above the Nyquist frequency {rate / 2:.6g} Hz of the output "
            f"rate dynamics.rate_hz = {rate:g} Hz: the recorded signals alias (use a rate > {2 * f_mesh:.3g} Hz)"
        )
        warnings.warn(msg, PlausibilityWarning, stacklevel=3)  # at the caller of check_simulation
        out.append(msg)
    return out


#: revolutions of the cracked gear below which time-synchronous-average indicators are not reported
#: without a warning (FM0/FM4/NA4 and sidebands average too few revolutions to reject noise)
MIN_TSA_REVOLUTIONS = 3


def check_record(result, revolutions: int | None) -> list[str]:
    """Warnings about what the diagnostics of a finished simulation can say (also into the JSON).

    * fewer than :data:`MIN_TSA_REVOLUTIONS` revolutions of the cracked gear in the record: the
      time-synchronous average is dominated by noise and transients (FM0, FM4, NA4, sidebands);
    * a speed run-up: the TSA-based indicators are not comparable with constant-speed thresholds
      (healthy FM4 ~3), and the mesh frequency reported is the start value.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation.
    revolutions : int or None
        Whole revolutions of the cracked gear in the record (None: unknown).

    Returns
    -------
    check_record : list of str
        The warning texts (also issued as :class:`~itvms.plausibility.PlausibilityWarning`).
    """
    msgs = []
    p = result.params
    if revolutions is not None and revolutions < MIN_TSA_REVOLUTIONS:
        need = MIN_TSA_REVOLUTIONS * p.revolution_period
        msgs.append(
            f"the record holds {revolutions} revolution(s) of the cracked gear: FM0/FM4/NA4 and the sideband "
            f"amplitudes average fewer than {MIN_TSA_REVOLUTIONS} revolutions and are dominated by noise and "
            f"transients; record at least {need:.3g} s (dynamics.duration_s / --duration)"
        )
    ramp = result.info.get("ramp")
    if ramp:
        msgs.append(
            f"speed run-up {ramp['start_rpm']:.0f} -> {ramp['end_rpm']:.0f} rpm: the TSA-based indicators "
            "(FM0, FM4, NA4) are not comparable with constant-speed thresholds (healthy FM4 ~3), and "
            "mesh_frequency_hz is the start value"
        )
    for msg in msgs:
        warnings.warn(msg, PlausibilityWarning, stacklevel=2)
    return msgs
