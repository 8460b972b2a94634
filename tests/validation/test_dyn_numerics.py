"""Numerical properties: methods agree at tight tolerance, the default tolerance is accurate, the
breakpoints are hit exactly, shooting finds the periodic steady state."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.integrate import Integrator, shoot_periodic, simulate
from dynamics.models import make_model
from dynamics.synthetic import baseline_like_table
from tests.support import dyn_params


@pytest.fixture(scope="module")
def table():
    return baseline_like_table()


def test_methods_agree_at_tight_tolerance(table):
    p = dyn_params(table, model="1dof")
    kw = dict(duration_s=0.004, rate_hz=50_000, warmup_revs=0.1, atol=1e-18)
    ref = simulate(table, p, method="DOP853", rtol=1e-12, **kw)
    pp = np.ptp(ref["dte"])
    # independent schemes (explicit 5th order, Adams/BDF switching, implicit collocation) agree to
    # ~10x their rtol over the 3 breakpoints and ~25 mesh-mode periods (measured 5e-11 / 2e-10 / 5e-9).
    # Radau at the default atol: its error estimate on states near zero stalls the step far below 1e-12
    for method, rtol, atol, bound in (
        ("RK45", 1e-10, 1e-18, 1e-8),
        ("LSODA", 1e-10, 1e-18, 1e-8),
        ("Radau", 1e-7, 1e-12, 1e-6),
    ):
        r = simulate(table, p, method=method, rtol=rtol, **{**kw, "atol": atol})
        err = np.max(np.abs(r["dte"] - ref["dte"])) / pp
        assert err < bound, (
            f"{method} vs DOP853 (scipy solve_ivp) at rtol {rtol:g}: DTE error {err:.2e} of p-p"
        )


def test_default_tolerance_is_accurate(table):
    """Default rtol 1e-6 against a 1e-11 reference: DTE and bearing acceleration errors."""
    p = dyn_params(table, model="6dof")
    kw = dict(duration_s=0.02, rate_hz=51_200, warmup_revs=0.5)
    ref = simulate(table, p, rtol=1e-11, atol=1e-18, **kw)
    r = simulate(table, p, **kw)
    e_dte = np.max(np.abs(r["dte"] - ref["dte"])) / np.ptp(ref["dte"])
    e_acc = np.max(np.abs(r["ay1"] - ref["ay1"])) / np.ptp(ref["ay1"])
    # measured ~1e-6 / ~1e-5: well below what the diagnostics resolve (1e-3)
    assert e_dte < 1e-4, f"default rtol: DTE error {e_dte:.2e} of p-p vs the rtol 1e-11 reference"
    assert e_acc < 1e-3, f"default rtol: bearing acceleration error {e_acc:.2e} of p-p vs the reference"


@pytest.mark.parametrize("engine", ["dop853", "solve_ivp"])
def test_integration_stops_exactly_at_breakpoints(table, engine):
    """Every recorded sample sits on the correct side of the jumps: k in use = table value."""
    p = dyn_params(table, model="6dof")
    r = simulate(table, p, duration_s=0.05, rate_hz=51_200, warmup_revs=0.5, engine=engine)
    np.testing.assert_array_equal(r["mesh_stiffness"], table(r["angle"]))
    # one breakpoint event per transition passed: 32 per revolution
    revs = (0.5 * p.revolution_period + 0.05) / p.revolution_period
    assert abs(r.info["breakpoints"] - 32 * revs) <= 2


def test_shooting_gives_a_periodic_state(table):
    p = dyn_params(table, model="1dof")
    integ = Integrator(make_model(p, table), rtol=1e-9, atol=1e-18)
    m = integ.model
    y0 = m.initial_state()
    z, rep = shoot_periodic(integ, 0.0, y0, tol=1e-6)
    assert rep.converged, f"shooting residual {rep.residual:.2e}, history {rep.history}"
    assert rep.residual < 1e-6
    # independent check: one more revolution returns to the same vibratory state
    z1, _ = integ.run(0.0, z, p.revolution_period)
    scale = m.state_scales()
    assert np.max(np.abs(z1 - z) / scale) < 1e-6
    # the start guess (static equilibrium) was not periodic
    assert rep.history[0] > 1e3 * rep.residual


def test_simulate_with_shooting_reports_residual(table):
    p = dyn_params(table, model="1dof")
    r = simulate(table, p, duration_s=0.01, rate_hz=20_000, warmup_revs=1, shooting=True)
    sh = r.info["shooting"]
    assert sh["converged"] and sh["residual"] < 1e-4


def test_solver_failure_raises_with_scipy_message(table, monkeypatch):
    from itvms.errors import ConvergenceError

    p = dyn_params(table, model="1dof")
    import dynamics.integrate.ivp as di

    def failing(*a, **k):
        class R:
            status, message, nfev, t, y = (
                -1,
                "Required step size is less than spacing between numbers.",
                1,
                [],
                None,
            )

        return R()

    monkeypatch.setattr(di, "solve_ivp", failing)
    with pytest.raises(ConvergenceError, match="Required step size is less than spacing"):
        simulate(table, p, duration_s=1e-3, warmup_revs=0, engine="solve_ivp")


@pytest.mark.parametrize("engine", ["dop853", "solve_ivp"])
def test_rhs_budget_stops_a_too_stiff_model(table, engine):
    """Bearings 1e8 x stiffer than the mesh: the explicit step collapses; the RHS budget stops it."""
    from itvms.errors import ConvergenceError

    p = dyn_params(table, model="6dof", bearing_stiffness_N_m=1e16)
    with pytest.raises(ConvergenceError, match="max_nfev = 20000"):
        simulate(table, p, duration_s=0.01, warmup_revs=0, max_nfev=20_000, engine=engine)


def test_dop853_reports_a_stiff_model(table):
    """Hairer's DOP853 stiffness detection (Hairer & Wanner, Solving ODEs II, IV.2) stops a 1e16 N/m
    bearing quickly, with the solver's message, before the RHS budget is spent."""
    from itvms.errors import ConvergenceError

    p = dyn_params(table, model="6dof", bearing_stiffness_N_m=1e16)
    with pytest.raises(ConvergenceError, match="DOP853 .* problem is probably stiff"):
        simulate(table, p, duration_s=0.01, warmup_revs=0, engine="dop853")
