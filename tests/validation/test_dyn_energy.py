"""Energy balance of the time-varying mesh, with the parametric work term 1/2 k' delta^2
(Oh, Grosh & Barber, J. Vib. Acoust. 127 (2005) 504-512), for the 6-DOF model.

E_vib = sum 1/2 m v^2 + sum 1/2 I phi'^2 + 1/2 k_b sum (x^2 + y^2) + 1/2 k(theta) delta^2
dE/dt = T1 phi1' - T2 phi2' - c_m delta'^2 - c_b sum (x'^2 + y'^2) + 1/2 (dk/dtheta) theta' delta^2
(the nominal-speed terms cancel: T1 Omega1 = T2 Omega2 and the rigid-body momentum is conserved).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from dynamics.integrate import simulate
from dynamics.synthetic import sine_table, square_wave_table
from itvms.app.validation.dynamics_checks import energy_residuals_6dof
from itvms.app.validation.references import energy_terms_6dof
from tests.support import dyn_params

K0, REL, Z = 3.6e8, 0.15, 16


def test_energy_balance_with_parametric_term():
    table = sine_table(K0, REL, Z)
    p = dyn_params(table, model="6dof")
    # from rest with unloaded teeth (large transient) to exercise every term; k(theta) is linear
    # between the table's grid points: its derivative is the cell slope
    err, err_np = energy_residuals_6dof(table, p)
    # Simpson at 4 MHz on modes <= 8.4 kHz: (w h)^4/180 ~ 1e-9; solver rtol 1e-11; but the power
    # jumps at the ~160 grid nodes crossed (slope changes of the piecewise-linear table), where
    # Simpson loses O(h dP) each: ~2e-6 relative measured, bound 1e-5
    assert err < 1e-5, f"energy balance with 1/2 k' delta^2 (Oh, Grosh & Barber 2005): rel residual {err:.2e}"
    # without the parametric term the balance visibly fails (the test can fail)
    assert err_np > 100 * err


def test_energy_jumps_at_breakpoints():
    """Square-wave stiffness: between breakpoints k' = 0; at a breakpoint E jumps by 1/2 dk delta^2."""
    table = square_wave_table(dip=0.15)
    p = dyn_params(table, model="6dof")
    r = simulate(table, p, duration_s=0.01, rate_hz=2e6, warmup_revs=0.5, rtol=1e-11, atol=1e-18)
    E, p_ext, p_diss, _ = energy_terms_6dof(r, p, lambda th: 0.0 * th)
    th = np.unwrap(r["angle"])
    bps = table.breakpoints_rad
    # sample intervals containing a breakpoint
    idx = []
    for b in bps:
        n0 = np.floor((th[0] - b) / (2 * np.pi))
        for n in (n0, n0 + 1, n0 + 2):
            a = b + 2 * np.pi * n
            i = np.searchsorted(th, a)
            if 0 < i < th.size:
                idx.append(i)
    idx = np.unique(idx)
    assert idx.size >= 3
    work = cumulative_simpson(p_ext - p_diss, x=r.t, initial=0.0)
    delta = r["mesh_deflection"]
    k = r["mesh_stiffness"]
    jumps = 0.5 * (k[idx] - k[idx - 1]) * (0.5 * (delta[idx] + delta[idx - 1])) ** 2
    # piecewise balance: E(t) - E(0) = W(t) + sum of the jumps passed so far
    passed = np.zeros_like(E)
    for i, j in zip(idx, jumps, strict=True):
        passed[i:] += j
    resid = (E - E[0]) - work - passed
    scale = np.max(np.abs(passed)) + np.max(np.abs(work))
    # the work integral across a kink (one sample, h = 0.5 us) and the midpoint delta: ~1e-5 rel
    err = np.max(np.abs(resid)) / scale
    assert err < 1e-4, (
        f"energy balance with stiffness jumps 1/2 dk delta^2 (Oh, Grosh & Barber 2005): {err:.2e}"
    )
    assert np.max(np.abs(passed)) > 1e3 * err * scale


@pytest.mark.parametrize("name", ["6dof", "8dof"])
def test_rigid_body_momentum_is_conserved(name):
    table = square_wave_table(dip=0.15)
    p = dyn_params(table, model=name)
    from dynamics.models import make_model

    m = make_model(p, table)
    r = simulate(table, p, duration_s=0.02, rate_hz=20_000, warmup_revs=0.5)
    pv = m.momentum_vector()
    P_dot = pv @ r.states[m.n_dof :]
    scale = np.max(np.abs(r.states[m.n_dof + m.i_q])) * np.max(np.abs(pv))
    # P'' = T1/rb1 - T2/rb2 = 0; the integrator keeps P' = 0 to ~ rtol of the vibratory velocities
    assert np.max(np.abs(P_dot)) < 1e-5 * scale
