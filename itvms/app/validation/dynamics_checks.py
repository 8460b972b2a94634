"""Validation of the vibration model (dynamics/) and its FMU against exact solutions and the scipy model."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import Any

import fmpy
import numpy as np
from scipy.integrate import cumulative_simpson

from dynamics.integrate import simulate
from dynamics.params import parameters_from_table
from dynamics.run import RunSettings
from dynamics.synthetic import baseline_like_table, constant_table, sine_table, square_wave_table
from fmu.build import build_fmu
from itvms.app.validation.check import Check, Group, bound_check, relative_check, skipped_check
from itvms.app.validation.references import damped_step_response, energy_terms_6dof, rms_error_of_peak_to_peak
from itvms.assembly import assemble
from itvms.config import Config
from itvms.pipeline.fmu_build import c_compiler

__all__ = ["dynamics_group", "fmu_group", "fmu_dte_error", "c_compiler", "energy_residuals_6dof"]

K_CONST = 3.6e8


def dynamics_group(cfg: Config, *, quick: bool = False) -> Group:
    """1-DOF closed form, static transmission error at low speed, energy balance of the 6-DOF model."""
    checks = [*_step_response_checks(cfg), _static_te_check(cfg), _energy_check(cfg)]
    return Group("dynamics", "Vibration model: exact solutions", tuple(checks))


def _step_response_checks(cfg: Config) -> list[Check]:
    """1-DOF, constant stiffness: the damped oscillator under the nominal force (frequency, history)."""
    # 1-DOF constant stiffness = damped oscillator under the nominal force
    table = constant_table(K_CONST)
    p = parameters_from_table(table, assemble(cfg).dynamics, model="1dof")
    me = 1.0 / (p.rb1**2 / p.I1 + p.rb2**2 / p.I2)
    c = 2.0 * p.mesh_damping_ratio * math.sqrt(K_CONST * me)
    r = simulate(
        table, p, duration_s=3e-3, rate_hz=2e6, warmup_revs=0, rtol=1e-10, atol=1e-18, y0=np.zeros(4)
    )
    exact = damped_step_response(r.t, p.nominal_force, K_CONST, me, c)
    err = float(np.max(np.abs(r["dte"] - exact)) / (p.nominal_force / K_CONST))
    return [
        _natural_frequency_check(r, p.nominal_force, K_CONST, me, c),
        bound_check(
            "1-DOF, constant k = 3.6e8 N/m, step load from rest: max |DTE − x(t)| / static deflection (3 ms)",
            "closed-form damped oscillator m_e x″ + c x′ + k x = F0 (Kahraman & Singh 1990, linear case)",
            err,
            "x(t) closed form",
            err,
            None,
            1e-8,
            "integrator rtol 1e-10 over ~18 periods: the global error stays below 1e-8 of the static deflection",
            group="dynamics",
        ),
    ]


def _static_te_check(cfg: Config) -> Check:
    """1-DOF at low speed: DTE = static transmission error F0 / k(theta) between the stiffness jumps."""
    # low speed: DTE = static transmission error F0 / k(theta) between the stiffness jumps
    table = square_wave_table(dip=0.15, speed_rpm=20.0)
    p = parameters_from_table(table, assemble(cfg).dynamics, model="1dof")
    r = simulate(table, p, duration_s=0.3, rate_hz=5000, warmup_revs=0)
    ste = p.nominal_force / table(r["angle"])
    th = np.unwrap(r["angle"])
    bps = table.breakpoints_rad
    dist = np.min(np.abs(((th[:, None] - bps[None, :]) + np.pi) % (2 * np.pi) - np.pi), axis=1)
    far = dist > 4e-3 * p.speed_rad_s
    err = float(np.max(np.abs(r["dte"][far] - ste[far]) / ste[far]))
    return bound_check(
        "1-DOF at 20 rpm (mesh 5 Hz ≪ mesh mode): max |DTE/STE − 1| away from the jumps",
        "quasi-static limit: DTE → F0 / k(θ) (static transmission error)",
        err,
        "F0/k(θ)",
        err,
        None,
        2e-4,
        "4 ms after each jump the transient has decayed to exp(−ζ ω_n t) ≈ 2.5e-5; the inertia term "
        "(mesh frequency / natural frequency)² ≈ 1e-6",
        group="dynamics",
    )


def energy_residuals_6dof(table: Any, p: Any) -> tuple[float, float]:
    """Energy balance of a 6-DOF run from rest (4 ms at 4 MHz, rtol 1e-11) on ``table``, with and
    without the parametric work term ½ k′ δ² (Oh, Grosh & Barber 2005).

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Stiffness table, piecewise linear in the angle (its derivative is the cell slope).
    p : dynamics.params.DynamicsParameters
        6-DOF parameters of ``table`` (SI).

    Returns
    -------
    (residual, residual_without_parametric) : tuple of float
        max |ΔE − work| / max |ΔE| (–), the work integrated by Simpson's rule.

    References
    ----------
    S. Oh, K. Grosh, J. R. Barber, J. Vib. Acoust. 127 (2005) 504–512.
    """
    r = simulate(
        table, p, duration_s=4e-3, rate_hz=4e6, warmup_revs=0, rtol=1e-11, atol=1e-18, y0=np.zeros(12)
    )
    kg, h = np.asarray(table.k), 2 * np.pi / table.n_angles
    slope = (np.roll(kg, -1) - kg) / h

    def dk(theta):
        return slope[np.floor(np.mod(theta, 2 * np.pi) / h).astype(int) % kg.size]

    E, p_ext, p_diss, p_par = energy_terms_6dof(r, p, dk)
    scale = float(np.max(np.abs(E - E[0])))
    residual = [
        float(np.max(np.abs((E - E[0]) - cumulative_simpson(power, x=r.t, initial=0.0))) / scale)
        for power in (p_ext - p_diss + p_par, p_ext - p_diss)
    ]
    return residual[0], residual[1]


def _energy_check(cfg: Config) -> Check:
    """Energy balance of the 6-DOF model with the parametric term 1/2 k' delta^2."""
    table = sine_table(K_CONST, 0.15, 16)
    p = parameters_from_table(table, assemble(cfg).dynamics, model="6dof")
    err, err_np = energy_residuals_6dof(table, p)
    return bound_check(
        f"6-DOF, k(θ) = k0 (1 + 0.15 sin 16θ), 4 ms from rest: energy residual / max ΔE "
        f"(without the parametric term: {err_np:.1e})",
        "Oh, Grosh & Barber (2005), J. Vib. Acoust. 127: dE/dt = P_ext − P_diss + ½ (dk/dθ) θ′ δ²",
        err,
        0.0,
        err,
        None,
        1e-5,
        "Simpson at 4 MHz on modes ≤ 8.4 kHz (~1e-9), solver rtol 1e-11, and the slope jumps of the "
        "piecewise-linear table at the ~160 nodes crossed (~2e-6 measured)",
        group="dynamics",
        kind="consistency",
    )


def _natural_frequency_check(r, F: float, k: float, me: float, c: float) -> Check:
    """Damped natural frequency of the 1-DOF step response (mean period between the upward crossings of
    the static deflection F/k, which a damped step response crosses every 2π/ω_d) against the closed
    form ω_d = (k/m_e)^½ (1 − ζ²)^½."""
    y = r["dte"] - F / k
    up = np.nonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    t_up = r.t[up] - y[up] * (r.t[up + 1] - r.t[up]) / (y[up + 1] - y[up])  # linear interpolation
    f_num = (t_up.size - 1) / (t_up[-1] - t_up[0])
    wn = math.sqrt(k / me)
    zeta = c / (2.0 * math.sqrt(k * me))
    f_ref = wn * math.sqrt(1.0 - zeta * zeta) / (2.0 * math.pi)
    dt = float(r.t[1] - r.t[0])
    tol = 2.0 * dt * f_ref / (t_up.size - 1)  # two samples of timing error over the counted periods
    return relative_check(
        f"1-DOF natural frequency from the step response ({t_up.size - 1} periods) vs ω_d/2π",
        "closed form: ω_d = (k/m_e)^½ (1 − ζ²)^½ (linear oscillator, e.g. Rao, Mechanical Vibrations §2.6)",
        f_num,
        f_ref,
        max(tol, 1e-6),
        "the crossings are timed to a fraction of the 0.5 µs sample; a wrong effective mass (e.g. one gear "
        "inertia missing) moves the frequency by tens of %",
        unit="Hz",
        group="dynamics",
    )


#: FMU vs scipy: bound of the integration errors of both (see the why of the check)
FMU_TOL = 1e-4
FMU_SRC = "dynamics.integrate.simulate (scipy DOP853, rtol 1e-6, stops at every breakpoint), same table and parameters"


def fmu_dte_error(path, fmi_type: str, ref, rate: float) -> float:
    """DTE RMS error of the FMU at ``path`` (fmpy, ``fmi_type``, no start values, CVode rtol 1e-9 for
    ME) against the scipy result ``ref`` over its record, in units of the DTE peak-to-peak."""
    res = fmpy.simulate_fmu(
        str(path),
        fmi_type=fmi_type,
        stop_time=float(ref.t[-1]),
        output_interval=1.0 / rate,
        output=["dte"],
        relative_tolerance=1e-9,
    )
    return rms_error_of_peak_to_peak(ref.t, ref["dte"], res["time"], res["dte"])


def fmu_group(cfg: Config, *, quick: bool = False) -> Group:
    """The FMU (C) against the scipy model: DTE RMS error of its peak-to-peak, CS and ME."""
    versions = (2,) if quick else (2, 3)
    if c_compiler() is None:
        skipped = tuple(
            skipped_check(
                f"FMI {v} FMU vs scipy model",
                FMU_SRC,
                "skipped: no C compiler (gcc/cc) on PATH",
                group="fmu",
                kind="consistency",
            )
            for v in versions
        )
        return Group("fmu", "FMU vs the scipy model", skipped)

    rate = 51200.0
    duration = 0.02 if quick else 0.1
    table = baseline_like_table()
    params = parameters_from_table(table, assemble(cfg).dynamics)
    ref = simulate(table, params, warmup_revs=0.0, duration_s=duration, rate_hz=rate)
    checks: list[Check] = []
    with tempfile.TemporaryDirectory(prefix="itvms-validate-fmu-") as tmp:
        # both from the static equilibrium at t = 0: no warm-up inside the FMU's initialisation either
        no_warmup = RunSettings(warmup_revs=0.0)
        paths = build_fmu(
            table, params, Path(tmp), versions[0] if len(versions) == 1 else "both", run=no_warmup
        )
        for v, path in zip(versions, paths, strict=True):
            for fmi_type in ("CoSimulation", "ModelExchange"):
                err = fmu_dte_error(path, fmi_type, ref, rate)
                checks.append(
                    bound_check(
                        f"FMI {v} {fmi_type}: DTE RMS error / peak-to-peak ({duration:g} s, baseline-like table)",
                        FMU_SRC,
                        err,
                        "scipy DTE",
                        err,
                        None,
                        FMU_TOL,
                        "the scipy reference integrates with rtol 1e-6 and the FMU with RK4 at 1 µs (CS, "
                        "(h ω)⁴ ≈ 1e-5 at the 8.4 kHz mode) or CVode rtol 1e-9 (ME): 1e-4 of the peak-to-peak "
                        "bounds both; a wrong equation, parameter or table evaluation moves the DTE by %",
                        group="fmu",
                        kind="consistency",
                    )
                )
    return Group("fmu", "FMU vs the scipy model", tuple(checks), notes=f"C compiler: `{c_compiler()}`.")
