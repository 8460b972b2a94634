"""Vibration model against exact solutions: damped oscillator, matrix exponential, eigen-analysis,
quasi-static transmission error, free flight in the backlash.

Each reference is independent of the code under test (closed form, scipy.linalg.expm / eigh of
matrices written here from the equations of docs/model/dynamics.md). Every test runs on both
integration engines (compiled DOP853 through scipy.integrate.ode, and scipy.integrate.solve_ivp).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh, expm

from dynamics.integrate import simulate
from dynamics.synthetic import constant_table, square_wave_table
from itvms.app.validation.references import damped_step_response
from tests.support import backlash_resonance_case, dyn_params

K_CONST = 3.6e8


@pytest.fixture(scope="module")
def ctable():
    return constant_table(K_CONST)


@pytest.fixture(params=["dop853", "solve_ivp"])
def engine(request):
    return request.param


def _simulate(engine, *args, **kwargs):
    r = simulate(*args, engine=engine, **kwargs)
    assert r.info["engine"] == engine
    return r


def test_1dof_constant_stiffness_is_the_damped_oscillator(ctable, engine):
    p = dyn_params(ctable, model="1dof")
    me = 1.0 / (p.rb1**2 / p.I1 + p.rb2**2 / p.I2)
    c = 2 * 0.07 * math.sqrt(K_CONST * me)
    r = _simulate(
        engine, ctable, p, duration_s=3e-3, rate_hz=2e6, warmup_revs=0, rtol=1e-10, atol=1e-18, y0=np.zeros(4)
    )
    exact = damped_step_response(r.t, p.nominal_force, K_CONST, me, c)
    err = np.max(np.abs(r["dte"] - exact)) / (p.nominal_force / K_CONST)
    # rtol 1e-10 over ~18 periods: the global error stays below 1e-8 of the static deflection
    assert err < 1e-8, (
        f"1-DOF vs closed-form damped oscillator (Kahraman & Singh 1990 linear case): {err:.2e}"
    )


def test_6dof_torsion_with_rigid_bearings_is_the_same_oscillator(ctable, engine):
    # bearings 1e4 x stiffer than the mesh: the torsional mode shifts by ~ k_m/k_b ~ 4e-5 relative
    p = dyn_params(ctable, model="6dof", bearing_stiffness_N_m=3.6e12, bearing_damping_N_s_m=0.0)
    me = p.equivalent_mass
    c = p.mesh_damping
    y0 = np.zeros(12)
    r = _simulate(
        engine, ctable, p, duration_s=1.5e-3, rate_hz=1e6, warmup_revs=0, rtol=1e-9, atol=1e-18, y0=y0
    )
    exact = damped_step_response(r.t, p.nominal_force, K_CONST, me, c)
    err = np.max(np.abs(r["dte"] - exact)) / (p.nominal_force / K_CONST)
    # phase error ~ 9 periods * 2 pi * 2e-5 ~ 1e-3 plus the bearing compliance 2 k_m/k_b ~ 2e-4
    assert err < 3e-3, f"6-DOF torsion (rigid bearings) vs closed-form damped oscillator: {err:.2e}"


def _matrices_6dof(p, km):
    g = np.array([0, 1, p.rb1, 0, -1, -p.rb2], dtype=float)
    M = np.diag([p.m1, p.m1, p.I1, p.m2, p.m2, p.I2])
    B = np.diag([1.0, 1, 0, 1, 1, 0])
    K = p.bearing_stiffness_N_m * B + km * np.outer(g, g)
    C = p.bearing_damping_N_s_m * B + p.mesh_damping * np.outer(g, g)
    T = np.zeros((6, 6))
    T[0, 0] = T[1, 1] = T[2, 3] = T[3, 4] = T[4, 2] = 1.0
    T[5, 2], T[5, 5] = p.rb1, -p.rb2
    return M, K, C, T


def _transient_and_expm(engine, table, p, matrices, u0, duration_s, rate_hz, every):
    """The simulated integration states from the positions ``u0`` at rest and the exact ones of
    ``M u'' + C u' + K u = f`` (``matrices = (M, K, C, f, T)``, states ``z = [T u, T u']``): the
    matrix exponential of the state matrix augmented by the constant load, at every ``every``-th
    sample. Returns the state names and the two arrays (samples x states)."""
    M, K, C, f, T = matrices
    n = len(u0)
    r = _simulate(
        engine,
        table,
        p,
        duration_s=duration_s,
        rate_hz=rate_hz,
        warmup_revs=0,
        rtol=1e-10,
        atol=1e-18,
        y0=np.concatenate([T @ u0, np.zeros(n)]),
    )
    A = np.zeros((2 * n + 1, 2 * n + 1))
    A[:n, n : 2 * n] = np.eye(n)
    A[n : 2 * n, :n] = -np.linalg.solve(M, K)
    A[n : 2 * n, n : 2 * n] = -np.linalg.solve(M, C)
    A[n : 2 * n, -1] = np.linalg.solve(M, f)
    x0 = np.concatenate([u0, np.zeros(n), [1.0]])
    ref = np.array([expm(A * tk) @ x0 for tk in r.t[::every]])
    ref_z = np.concatenate([ref[:, :n] @ T.T, ref[:, n : 2 * n] @ T.T], axis=1)
    return r.state_names, r.states[:, ::every].T, ref_z


def test_6dof_transient_matches_matrix_exponential(ctable, engine):
    """Constant stiffness: the 6-DOF model is LTI; compare with expm of the state matrix."""
    p = dyn_params(ctable, model="6dof")
    M, K, C, T = _matrices_6dof(p, K_CONST)
    f = np.array([0, 0, p.torque_Nm, 0, 0, -p.load_torque])
    u0 = np.array([2e-6, 0.0, 0.0, -1e-6, 0.0, 0.0])  # unloaded teeth, displaced centres
    names, Z, ref_z = _transient_and_expm(engine, ctable, p, (M, K, C, f, T), u0, 2e-3, 200_000, 10)
    for i, name in enumerate(names):
        scale = np.max(np.abs(ref_z[:, i])) + 1e-30
        err = np.max(np.abs(Z[:, i] - ref_z[:, i])) / scale
        # rtol 1e-10 on ~17 periods of the fastest mode; expm itself is exact to ~1e-13
        assert err < 1e-7, f"6-DOF state {name} vs expm of the LTI state matrix: rel err {err:.2e}"


def test_6dof_eigenfrequencies_from_free_vibration(ctable, engine):
    """Start on each undamped mode shape: the response is u(t) = phi cos(w t) with w from eigh(K, M)."""
    p = dyn_params(ctable, model="6dof", mesh_damping_ratio=0.0, bearing_damping_N_s_m=0.0)
    M, K, _, T = _matrices_6dof(p, K_CONST)
    w2, V = eigh(K, M)
    from dynamics.models import make_model

    f_model = make_model(p, ctable).natural_frequencies(K_CONST)
    np.testing.assert_allclose(f_model[1:], np.sqrt(w2[1:]) / (2 * np.pi), rtol=1e-10)
    # static deflection under the torques (particular solution; K is singular along the rigid mode)
    f = np.array([0, 0, p.torque_Nm, 0, 0, -p.load_torque])
    u_s = np.linalg.lstsq(K, f, rcond=None)[0]
    for j in range(1, 6):
        w = math.sqrt(w2[j])
        phi = V[:, j] / np.max(np.abs(T @ V[:, j])) * 1e-6
        r = _simulate(
            engine,
            ctable,
            p,
            duration_s=2 * 2 * np.pi / w,
            rate_hz=40 * w / (2 * np.pi),
            warmup_revs=0,
            rtol=1e-10,
            atol=1e-18,
            y0=np.concatenate([T @ (u_s + phi), np.zeros(6)]),
        )
        expect = (T @ u_s)[:, None] + (T @ phi)[:, None] * np.cos(w * r.t)[None, :]
        err = np.max(np.abs(r.states[:6] - expect)) / 1e-6
        assert err < 1e-6, f"mode {j} ({w / 2 / np.pi:.1f} Hz, eigh of K, M): response error {err:.2e}"


def test_low_speed_dte_is_static_transmission_error(engine):
    """At 20 rpm (mesh 5.3 Hz << mesh mode 6 kHz) the DTE follows F0 / k(theta) between the jumps."""
    table = square_wave_table(dip=0.15, speed_rpm=20.0)
    p = dyn_params(table, model="1dof")
    r = _simulate(engine, table, p, duration_s=0.3, rate_hz=5000, warmup_revs=0)
    k = table(r["angle"])
    ste = p.nominal_force / k
    # skip 4 ms after each breakpoint: the jump transient decays as exp(-zeta w_n t) = 2.5e-5
    bps = table.breakpoints_rad
    th = np.unwrap(r["angle"])
    dist = np.min(np.abs(((th[:, None] - bps[None, :]) + np.pi) % (2 * np.pi) - np.pi), axis=1)
    far = dist > 4e-3 * p.speed_rad_s
    assert far.sum() > 1000
    err = np.max(np.abs(r["dte"][far] - ste[far]) / ste[far])
    assert err < 2e-4, f"low-speed DTE vs static transmission error F0/k(theta): {err:.2e}"


def test_backlash_free_flight_and_contact_loss(engine):
    """STE excitation near the mesh resonance (mesh frequency ~ f_n): the teeth separate, and in
    the gap m_e q'' = F0 exactly (free flight)."""
    table, p = backlash_resonance_case(K_CONST)
    r = _simulate(engine, table, p, duration_s=0.01, rate_hz=500_000, warmup_revs=2)
    gap = r["contact"] == 0
    assert r.info["contact_events"] > 0 and gap.sum() > 10, "expected contact loss"
    assert np.all(r["mesh_force"][gap] == 0.0)
    np.testing.assert_allclose(r["dte_acceleration"][gap], p.nominal_force / p.equivalent_mass, rtol=1e-12)
    # in contact the deflection is on the contact side of the clearance
    d = r["mesh_deflection"]
    assert np.all((d[~gap] >= -1e-12) | (d[~gap] <= -p.backlash_m + 1e-12))
    assert np.all((d[gap] <= 1e-12) & (d[gap] >= -p.backlash_m - 1e-12))


def test_backlash_without_separation_equals_linear_mesh(engine):
    table = square_wave_table(dip=0.15)
    p0 = dyn_params(table, model="1dof")
    r0 = _simulate(engine, table, p0, duration_s=0.02, rate_hz=20_000, warmup_revs=0.5, rtol=1e-9, atol=1e-16)
    r1 = _simulate(
        engine,
        table,
        p0.with_(backlash_m=20e-6),
        duration_s=0.02,
        rate_hz=20_000,
        warmup_revs=0.5,
        rtol=1e-9,
        atol=1e-16,
    )
    assert r1.info["contact_events"] == 0
    np.testing.assert_allclose(r1["dte"], r0["dte"], rtol=1e-9)


def _matrices_8dof(p, km):
    g = np.array([0, 1, 0, p.rb1, 0, -1, -p.rb2, 0], dtype=float)
    M = np.diag([p.m1, p.m1, p.motor_inertia_kgm2, p.I1, p.m2, p.m2, p.I2, p.load_inertia_kgm2])
    B = np.diag([1.0, 1, 0, 0, 1, 1, 0, 0])
    S1, S2 = np.zeros((8, 8)), np.zeros((8, 8))
    S1[np.ix_([2, 3], [2, 3])] = [[1, -1], [-1, 1]]
    S2[np.ix_([6, 7], [6, 7])] = [[1, -1], [-1, 1]]
    ks1, ks2 = p.shaft_stiffness1_Nm_rad, p.shaft_stiffness2_Nm_rad
    j1 = p.motor_inertia_kgm2 * p.I1 / (p.motor_inertia_kgm2 + p.I1)
    j2 = p.I2 * p.load_inertia_kgm2 / (p.I2 + p.load_inertia_kgm2)
    cs1, cs2 = (
        2 * p.shaft_damping_ratio * math.sqrt(ks1 * j1),
        2 * p.shaft_damping_ratio * math.sqrt(ks2 * j2),
    )
    K = p.bearing_stiffness_N_m * B + km * np.outer(g, g) + ks1 * S1 + ks2 * S2
    C = p.bearing_damping_N_s_m * B + p.mesh_damping * np.outer(g, g) + cs1 * S1 + cs2 * S2
    T = np.zeros((8, 8))
    for zi, ui in ((0, 0), (1, 1), (2, 4), (3, 5), (4, 2), (5, 3), (7, 7)):
        T[zi, ui] = 1.0
    T[6, 3], T[6, 6] = p.rb1, -p.rb2
    f = np.array([0, 0, p.torque_Nm, 0, 0, 0, 0, -p.load_torque])
    return M, K, C, T, f


def test_8dof_transient_matches_matrix_exponential(ctable, engine):
    """Motor and load on torsional shafts: LTI for constant k; compare with expm (shaft terms incl.)."""
    p = dyn_params(ctable, model="8dof")
    M, K, C, T, f = _matrices_8dof(p, K_CONST)
    u0 = np.zeros(8)
    u0[2] = 5e-3  # motor twisted ahead by 5 mrad (shaft loaded ~ T1/k_s1 = 19 mrad at rest)
    names, Z, ref_z = _transient_and_expm(engine, ctable, p, (M, K, C, f, T), u0, 4e-3, 100_000, 8)
    for i, name in enumerate(names):
        scale = np.max(np.abs(ref_z[:, i]))
        if scale == 0.0:
            assert np.max(np.abs(Z[:, i])) == 0.0
            continue
        err = np.max(np.abs(Z[:, i] - ref_z[:, i])) / scale
        assert err < 1e-7, f"8-DOF state {name} vs expm of the LTI state matrix: rel err {err:.2e}"
