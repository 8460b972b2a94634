"""Dense output (dynamics.dense): the quintic Hermite interpolant, the step log of both engines, the
pre-roll, and its accuracy against the closed-form damped oscillator."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dynamics.dense import StepLog, channels_for, quintic_hermite
from dynamics.integrate import simulate
from dynamics.models import make_model
from dynamics.synthetic import baseline_like_table, constant_table
from itvms.app.validation.references import damped_step_response
from itvms.errors import ConfigError
from tests.support import dyn_params


def test_quintic_hermite_is_exact_for_degree_5():
    rng = np.random.default_rng(0)
    c = rng.normal(size=6)
    p = np.polynomial.Polynomial(c)
    dp, d2p = p.deriv(), p.deriv(2)
    t0, h = 0.3, 0.7
    s = np.linspace(0.0, 1.0, 11)
    ends = [np.array([f(t0), f(t0 + h)]) for f in (p, dp, d2p)]
    got = quintic_hermite(
        np.full(s.size, t0),
        np.full(s.size, h),
        tuple(np.full(s.size, e[0]) for e in ends),
        tuple(np.full(s.size, e[1]) for e in ends),
        s,
    )
    np.testing.assert_allclose(got, p(t0 + s * h), rtol=0, atol=1e-13)


@pytest.mark.parametrize("engine", ["dop853", "solve_ivp"])
def test_dense_record_matches_the_samples_and_covers_the_pads(engine):
    table = baseline_like_table()
    p = dyn_params(table, model="6dof")
    kw = dict(duration_s=0.02, rate_hz=51_200, warmup_revs=0.5, engine=engine)
    plain = simulate(table, p, sensor=None, **kw)
    r = simulate(table, p, sensor=None, dense_signals=("ay1",), dense_pad_s=1e-3, **kw)
    # the dense record does not change the integration of the samples (dop853: bit for bit;
    # solve_ivp: its last window reaches into the post-roll, so the last steps differ within rtol)
    if engine == "dop853":
        np.testing.assert_array_equal(plain["y1"], r["y1"])
    else:
        np.testing.assert_allclose(plain["y1"], r["y1"], rtol=0, atol=1e-5 * np.ptp(plain["y1"]))
    lo, hi = r.dense.span
    assert lo <= -1e-3 and hi >= r.t[-1] + 1e-3
    y = r.dense.sample(r.t, "ay1")  # the displacement y1 of the acceleration ay1
    scale = np.ptp(r["y1"])
    # dop853 steps to the samples; solve_ivp interpolates them with its own (order 7) dense output, the
    # record with the quintic Hermite: two interpolants within O(h^6) of the solution
    tol = 1e-12 if engine == "dop853" else 2e-5
    assert np.max(np.abs(y - r["y1"])) < tol * scale
    th = r.dense.sample(r.t, "angle")
    np.testing.assert_allclose(np.mod(th, 2 * math.pi), r["angle"], atol=1e-9)
    assert r.info["dense_nfev"] > 0 and r.info["nfev"] > plain.info["nfev"]


def test_dense_output_between_steps_against_the_closed_form_oscillator():
    """1-DOF with a constant stiffness from rest: q(t) is the damped step response (closed form). The
    dense output at 8x the output rate is within the quintic Hermite bound h^6 max|q^(6)| / 46080
    (Stoer & Bulirsch 2002, section 2.1.5) for steps h <= 1 / rate (dop853 steps to every sample) and
    |q^(6)| <= omega_n^6 F0/k (the oscillation about the static deflection F0/k)."""
    k = 3.6e8
    table = constant_table(k)
    p = dyn_params(table, model="1dof")
    me = p.equivalent_mass
    c = 2 * 0.07 * math.sqrt(k * me)
    r = simulate(
        table,
        p,
        duration_s=2e-3,
        rate_hz=51_200,
        warmup_revs=0,
        rtol=1e-8,
        y0=np.zeros(4),
        dense_signals=("dte",),
        dense_pad_s=0.0,
    )
    t_fine = np.arange(int(r.t[-1] * 409_600)) / 409_600
    exact = damped_step_response(t_fine, p.nominal_force, k, me, c)
    scale = p.nominal_force / k
    err_dense = np.max(np.abs(r.dense.sample(t_fine, "dte") - exact)) / scale
    err_samples = np.max(np.abs(r["dte"] - damped_step_response(r.t, p.nominal_force, k, me, c))) / scale
    bound = (math.sqrt(k / me) / 51_200) ** 6 / 46080
    assert err_dense < bound + 10 * err_samples, (err_dense, bound, err_samples)
    assert err_dense > err_samples  # the check can fail: between steps the error is the interpolant's


def test_shooting_gets_a_pre_roll_of_whole_revolutions():
    table = baseline_like_table()
    p = dyn_params(table, model="1dof")
    r = simulate(
        table,
        p,
        duration_s=0.01,
        rate_hz=20_000,
        warmup_revs=1,
        shooting=True,
        dense_signals=("dte",),
        dense_pad_s=2e-3,
    )
    lo, _ = r.dense.span
    assert lo <= -2e-3
    # periodic steady state: the pre-roll joins the record continuously
    y = r.dense.sample(np.array([-1e-9, 0.0]), "dte")
    assert abs(y[1] - r["dte"][0]) < 1e-9 * np.ptp(r["dte"])


def test_channels_for_rejects_velocities_and_unknown_names():
    table = baseline_like_table()
    m = make_model(dyn_params(table, model="6dof"), table)
    names = [c.name for c in channels_for(m, ("y1", "ay1", "dte_acceleration", "angle"))]
    assert names == ["y1", "ay1", "dte_acceleration", "angle"]
    with pytest.raises(ConfigError, match="velocity"):
        channels_for(m, ("dte_velocity",))
    with pytest.raises(ConfigError, match="no dense channel"):
        channels_for(m, ("nope",))


@settings(max_examples=60, deadline=None)
@given(
    gaps=st.lists(st.floats(1e-4, 0.3), min_size=0, max_size=25),
    start=st.floats(-0.5, 1.5),
    split=st.integers(0, 25),
    seed_point=st.booleans(),
)
def test_extend_is_add_of_each_step(gaps, start, split, seed_point):
    """StepLog.extend (the batch's bulk hand-over) keeps exactly what add of each step keeps: the
    latest step before the window, the steps inside it, the first at or after its end."""
    t = start + np.cumsum(np.asarray(gaps, dtype=float))
    Y = np.arange(t.size * 3, dtype=float).reshape(t.size, 3)
    logs = [StepLog(0.2, 0.8, ("dte",)) for _ in range(2)]
    for log in logs:
        log.open(lambda tt, y: y, None)
        if seed_point:
            log.add(start, np.full(3, -1.0))
    for tk, yk in zip(t, Y, strict=True):
        logs[0].add(tk, yk)
    logs[1].extend(t[:split], Y[:split])
    logs[1].extend(t[split:], Y[split:])
    a, b = logs[0]._cur, logs[1]._cur
    assert a.t == b.t, f"times: add {a.t} vs extend {b.t}"
    assert all(np.array_equal(x, y) for x, y in zip(a.y, b.y, strict=True))
