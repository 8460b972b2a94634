"""The two integration engines against each other and against a closed form.

``dop853``: Hairer's DOP853 compiled in scipy (``scipy.integrate.ode``), stepping to each sample,
events found by Newton iteration on re-integrated states; ``solve_ivp``: ``scipy.integrate.solve_ivp``
with ``method="DOP853"``, events by root finding on its dense output. Both integrate the same
generated right-hand sides, so at tight tolerance they must agree to the integration error; the
closed-form damped oscillator (constant stiffness, 1-DOF) is an independent reference.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.integrate import ENGINES, resolve_engine, simulate
from dynamics.synthetic import baseline_like_table, constant_table
from itvms.errors import ConfigError
from itvms.pipeline.simulation import summary
from tests.support import backlash_resonance_case, dyn_params

K_CONST = 3.6e8


@pytest.fixture(scope="module")
def table():
    return baseline_like_table()


@pytest.mark.parametrize("model", ["1dof", "6dof", "8dof"])
def test_engines_agree_at_tight_tolerance(table, model):
    """Baseline-like table (32 breakpoints per revolution), 0.5 warm-up revolutions + 20 ms."""
    p = dyn_params(table, model=model)
    kw = dict(duration_s=0.02, rate_hz=51_200, warmup_revs=0.5, rtol=1e-10, atol=1e-18)
    a = simulate(table, p, engine="dop853", **kw)
    b = simulate(table, p, engine="solve_ivp", **kw)
    assert a.info["breakpoints"] == b.info["breakpoints"] > 0
    sig = a.vibration_signal
    e_dte = np.max(np.abs(a["dte"] - b["dte"])) / np.ptp(b["dte"])
    e_acc = np.max(np.abs(a[sig] - b[sig])) / np.ptp(b[sig])
    # global error of each engine ~ rtol x (29 breakpoint restarts, ~120 mesh-mode periods):
    # measured 5e-11 .. 7e-11 (DTE) and 9e-11 .. 2e-10 (acceleration); 1e-8 leaves room for
    # different step sequences, far below the default-tolerance error (~1e-6)
    assert e_dte < 1e-8, f"{model}: dop853 vs solve_ivp (DOP853, rtol 1e-10) DTE differ by {e_dte:.2e} of p-p"
    assert e_acc < 1e-8, (
        f"{model}: dop853 vs solve_ivp (DOP853, rtol 1e-10) {sig} differ by {e_acc:.2e} of p-p"
    )


def test_engines_agree_through_contact_loss():
    """STE excitation near the mesh resonance with 50 um backlash: ~175 contact changes."""
    table, p = backlash_resonance_case(K_CONST)
    kw = dict(duration_s=0.01, rate_hz=500_000, warmup_revs=2, rtol=1e-10, atol=1e-18)
    a = simulate(table, p, engine="dop853", **kw)
    b = simulate(table, p, engine="solve_ivp", **kw)
    assert a.info["contact_events"] == b.info["contact_events"] > 50
    np.testing.assert_array_equal(a["contact"], b["contact"])
    err = np.max(np.abs(a["dte"] - b["dte"])) / np.ptp(b["dte"])
    # measured 1.8e-10: the event times agree to the integration error (the Newton iteration
    # converges to round-off on the event function, solve_ivp's root finder to its xtol)
    assert err < 1e-8, f"dop853 vs solve_ivp through contact loss: DTE differ by {err:.2e} of p-p"


def test_dop853_default_tolerance_matches_closed_form_oscillator():
    """Constant stiffness 1-DOF from rest (unloaded teeth): m_e q'' + c q' + k q = F0, underdamped."""
    table = constant_table(K_CONST)
    p = dyn_params(table, model="1dof")
    me, c = p.equivalent_mass, p.mesh_damping
    r = simulate(table, p, duration_s=3e-3, rate_hz=5e4, warmup_revs=0, y0=np.zeros(4), engine="dop853")
    wn = math.sqrt(K_CONST / me)
    z = c / (2 * math.sqrt(K_CONST * me))
    wd = wn * math.sqrt(1 - z * z)
    t = r.t
    exact = (
        p.nominal_force
        / K_CONST
        * (1 - np.exp(-z * wn * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z) * np.sin(wd * t)))
    )
    err = np.max(np.abs(r["dte"] - exact)) / (p.nominal_force / K_CONST)
    # default rtol 1e-6 over ~18 periods of the 6 kHz mode, 50 kHz samples (about one solver step
    # per sample): the global error is at most ~ periods x rtol ~ 2e-5; DOP853's local error
    # estimate is pessimistic for this smooth solution (measured 2.6e-8; solve_ivp 8e-7), so a
    # 2e-6 bound keeps a ~80x margin and still fails on a wrong damping or frequency
    assert err < 2e-6, (
        f"dop853 at default rtol vs closed-form damped oscillator (Kahraman & Singh 1990): {err:.2e}"
    )


def test_engine_values_and_reporting(table):
    assert tuple(ENGINES) == ("auto", "dop853", "solve_ivp")
    assert resolve_engine("auto", "DOP853") == "dop853"
    assert resolve_engine("auto", "RK45") == "solve_ivp"
    assert resolve_engine("solve_ivp", "DOP853") == "solve_ivp"
    with pytest.raises(
        ConfigError, match=r"dynamics.engine must be one of 'auto', 'dop853', 'solve_ivp'; got 'f'"
    ):
        resolve_engine("f", "DOP853")
    with pytest.raises(ConfigError, match="method 'DOP853' only; got method 'RK45'"):
        resolve_engine("dop853", "RK45")
    p = dyn_params(table, model="1dof")
    r = simulate(table, p, duration_s=2e-3, rate_hz=10_000, warmup_revs=0)
    assert r.info["engine"] == "dop853"
    assert r.metadata()["solver"]["engine"] == "dop853"
    assert summary(r)["engine"] == "dop853"
    r = simulate(table, p, duration_s=2e-3, rate_hz=10_000, warmup_revs=0, method="RK45")
    assert r.info["engine"] == "solve_ivp"
