"""Equations of motion: matrices, right-hand sides against the matrices, static equilibrium, signals."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.integrate import simulate
from dynamics.models import Segment, make_model
from dynamics.synthetic import baseline_like_table, constant_table
from itvms.errors import ConfigError
from tests.support import dyn_params

K_CONST = 3.6e8


@pytest.fixture(scope="module")
def ctable():
    return constant_table(K_CONST)


def _independent_matrices(p, model):
    """M, K, C and the map u -> z written from the equations of docs/model/dynamics.md section 4."""
    kb, cb, km, cm = p.bearing_stiffness_N_m, p.bearing_damping_N_s_m, K_CONST, p.mesh_damping
    if model == "1dof":
        g = np.array([p.rb1, -p.rb2])
        M = np.diag([p.I1, p.I2])
        K, C = km * np.outer(g, g), cm * np.outer(g, g)
        T = np.array([[1, 0], [p.rb1, -p.rb2]], dtype=float)
        return M, K, C, T
    if model == "6dof":
        g = np.array([0, 1, p.rb1, 0, -1, -p.rb2], dtype=float)
        M = np.diag([p.m1, p.m1, p.I1, p.m2, p.m2, p.I2])
        B = np.diag([1.0, 1, 0, 1, 1, 0])
        K, C = kb * B + km * np.outer(g, g), cb * B + cm * np.outer(g, g)
        # u = [x1, y1, phi1, x2, y2, phi2] -> z = [x1, y1, x2, y2, phi1, q]
        T = np.zeros((6, 6))
        T[0, 0] = T[1, 1] = T[2, 3] = T[3, 4] = T[4, 2] = 1.0
        T[5, 2], T[5, 5] = p.rb1, -p.rb2
        return M, K, C, T
    g = np.array([0, 1, 0, p.rb1, 0, -1, -p.rb2, 0], dtype=float)
    M = np.diag([p.m1, p.m1, p.motor_inertia_kgm2, p.I1, p.m2, p.m2, p.I2, p.load_inertia_kgm2])
    B = np.diag([1.0, 1, 0, 0, 1, 1, 0, 0])
    S1 = np.zeros((8, 8))
    S1[np.ix_([2, 3], [2, 3])] = [[1, -1], [-1, 1]]
    S2 = np.zeros((8, 8))
    S2[np.ix_([6, 7], [6, 7])] = [[1, -1], [-1, 1]]
    K = kb * B + km * np.outer(g, g) + p.shaft_stiffness1_Nm_rad * S1 + p.shaft_stiffness2_Nm_rad * S2
    C = cb * B + cm * np.outer(g, g) + p.shaft_damping1 * S1 + p.shaft_damping2 * S2
    T = np.zeros((8, 8))
    for zi, ui in ((0, 0), (1, 1), (2, 4), (3, 5), (4, 2), (5, 3), (7, 7)):
        T[zi, ui] = 1.0
    T[6, 3], T[6, 6] = p.rb1, -p.rb2
    return M, K, C, T


def _force(p, model):
    f = {
        "1dof": [p.torque_Nm, -p.load_torque],
        "6dof": [0, 0, p.torque_Nm, 0, 0, -p.load_torque],
        "8dof": [0, 0, p.torque_Nm, 0, 0, 0, 0, -p.load_torque],
    }[model]
    return np.array(f, dtype=float)


@pytest.mark.parametrize("name", ["1dof", "6dof", "8dof"])
def test_exported_matrices_match_the_equations(ctable, name):
    p = dyn_params(ctable, model=name)
    m = make_model(p, ctable)
    M, K, C, T = _independent_matrices(p, name)
    np.testing.assert_allclose(m.mass_matrix(), M, rtol=1e-14)
    np.testing.assert_allclose(m.stiffness_matrix(K_CONST), K, rtol=1e-13, atol=1e-6)
    np.testing.assert_allclose(m.damping_matrix(), C, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(m.transform(), T, rtol=1e-14)


@pytest.mark.parametrize("name", ["1dof", "6dof", "8dof"])
def test_rhs_is_the_linear_system_for_constant_stiffness(ctable, name):
    """z' = [v; T M^-1 (f - K u - C u')] at random states (constant k, no backlash, no STE)."""
    p = dyn_params(ctable, model=name)
    m = make_model(p, ctable)
    M, K, C, T = _independent_matrices(p, name)
    f = _force(p, name)
    rhs = m.rhs(Segment())
    rng = np.random.default_rng(1)
    n = M.shape[0]
    for _ in range(5):
        u = rng.normal(size=n) * 1e-5
        ud = rng.normal(size=n) * 1e-2
        z = np.concatenate([T @ u, T @ ud])
        t = float(rng.uniform(0, 0.1))
        expect = np.concatenate([T @ ud, T @ np.linalg.solve(M, f - K @ u - C @ ud)])
        got = rhs(t, z)
        scale = np.maximum(np.abs(expect), 1e-9 * np.max(np.abs(expect)))
        np.testing.assert_array_less(np.abs(got - expect) / scale, 1e-8)


@pytest.mark.parametrize("name", ["1dof", "6dof", "8dof"])
def test_initial_state_is_static_equilibrium(name):
    table = baseline_like_table()
    p = dyn_params(table, model=name)
    m = make_model(p, table)
    z0 = m.initial_state()
    a = m.rhs(Segment(lo=0.0, hi=float(table.breakpoints_rad[1])))(0.0, z0)
    # accelerations vanish to round-off relative to F0 / mass
    acc_scale = p.nominal_force / min(p.m1, p.equivalent_mass)
    assert np.max(np.abs(a[m.n_dof :])) < 1e-9 * acc_scale
    assert m.delta(0.0, z0) == pytest.approx(p.nominal_force / table(0.0)[()], rel=1e-12)


def test_natural_frequencies_include_rigid_mode(ctable):
    p = dyn_params(ctable, model="1dof")
    f = make_model(p, ctable).natural_frequencies(K_CONST)
    assert f[0] == pytest.approx(0.0, abs=1e-3)
    assert f[1] == pytest.approx(np.sqrt(K_CONST / p.equivalent_mass) / (2 * np.pi), rel=1e-12)


def test_signals_contract():
    table = baseline_like_table()
    r = simulate(table, dyn_params(table, model="6dof"), duration_s=0.01, rate_hz=10_000, warmup_revs=0.2)
    s = r.signals()
    assert r.t.shape == (100,) and np.allclose(np.diff(r.t), 1e-4)
    for name in ("angle", "speed1", "speed2", "dte", "mesh_force", "mesh_stiffness", "y1", "ay1", "ay2"):
        unit, arr = s[name]
        assert isinstance(unit, str) and arr.shape == r.t.shape and np.all(np.isfinite(arr))
    assert s["dte"][0] == "m" and s["mesh_force"][0] == "N" and s["ay1"][0] == "m/s^2"
    assert np.all((s["angle"][1] >= 0) & (s["angle"][1] < 2 * np.pi))
    # the stiffness in use is the table at the recorded angle
    np.testing.assert_allclose(s["mesh_stiffness"][1], table(s["angle"][1]), rtol=1e-9)
    assert r.info["nfev"] > 0 and r.info["breakpoints"] > 0
    with pytest.raises(KeyError, match="no signal 'nope'"):
        r["nope"]


def test_wheel_as_angle_gear_reads_the_wheel_angle():
    from dynamics.synthetic import baseline_metadata
    from itvms.table import make_table

    base = baseline_like_table()
    md = baseline_metadata()
    md["angle_gear"] = "wheel"
    n = 24 * 64
    ang = np.arange(n) * 2 * np.pi / n
    table = make_table(ang, 3.6e8 * (1 + 0.1 * np.sin(24 * ang)), metadata=md)
    p = dyn_params(table, model="1dof")
    assert p.z_a == 24 and p.omega_a == pytest.approx(p.speed_rad_s * p.rb1 / p.rb2)
    r = simulate(table, p, duration_s=0.005, rate_hz=20_000, warmup_revs=0)
    theta2 = p.omega2 * r.t + (p.rb1 * r.state("phi1") - r.state("q")) / p.rb2
    # compare as angles (a value at the 0 / 2 pi wrap may round to either side)
    diff = np.mod(r["angle"] - theta2 + np.pi, 2 * np.pi) - np.pi
    np.testing.assert_allclose(diff, 0.0, atol=1e-12)
    assert np.all((r["angle"] >= 0) & (r["angle"] < 2 * np.pi))
    assert base.metadata.angle_gear == "pinion"


def test_load_axis_stiffness_at_current_mesh_force():
    """With a load axis, k is read at the current elastic mesh force (two fixed-point steps from F0)."""
    from dynamics.synthetic import baseline_metadata
    from itvms.table import make_table

    n = 1024
    ang = np.arange(n) * 2 * np.pi / n
    loads = np.array([1000.0, 5000.0])
    base = 3.6e8 * (1 + 0.1 * np.sin(16 * ang))
    k = np.stack([base, 1.2 * base])  # 20 % stiffer at 5 kN
    table = make_table(ang, k, load_N=loads, metadata=baseline_metadata())
    p = dyn_params(table, model="1dof")
    F0 = p.nominal_force
    assert p.k_mean == pytest.approx(np.mean(table(ang, np.full(n, F0))), rel=1e-12)
    r = simulate(table, p, duration_s=0.01, rate_hz=20_000, warmup_revs=0.5)
    kin = r["mesh_stiffness"]
    delta = r["mesh_deflection"]
    # fixed point of k = table(theta, k delta): contraction |dk/dF delta| ~ 0.2 * 2956 / 4000 = 0.15
    # per step; two steps from F0 (k off by <= 6 %) leave <= 0.15^2 * 6 % ~ 1e-3 (measured 1.4e-6)
    k_fp = table(r["angle"], np.abs(kin * delta))
    np.testing.assert_allclose(kin, k_fp, rtol=1e-3)
    assert np.ptp(kin / table(r["angle"], F0)) > 5e-5  # the load dependence is visible (2e-4)


def test_cli_writes_mcap(tmp_path, capsys):
    import argparse

    from itvms.app.simulate import add_arguments, run
    from itvms.config import load_config

    ap = argparse.ArgumentParser()
    add_arguments(ap)
    path = tmp_path / "run.mcap"
    args = ap.parse_args(["--duration", "0.005", "--rate", "10000", "--json", "--mcap", str(path)])
    cfg = load_config(overrides=["dynamics.model=1dof", "dynamics.warmup_revs=0"])
    assert run(args, cfg, baseline_like_table()) == 0
    assert path.stat().st_size > 1000
    from dynamics.logs import read_mcap

    back = read_mcap(path)
    assert back is not None


@pytest.mark.parametrize("name", ["1dof", "6dof", "8dof"])
def test_model_description_signals_and_generated_rhs(ctable, name):
    """The description lists the documented signals in order; one generated factory per regime."""
    one = ("angle", "speed1", "speed2", "dte", "dte_velocity", "dte_acceleration")
    one += ("mesh_deflection", "mesh_force", "mesh_stiffness")
    six = one + ("x1", "y1", "x2", "y2", "ax1", "ay1", "ax2", "ay2")
    eight = six + ("speed_motor", "speed_load", "shaft_torque1", "shaft_torque2")

    p = dyn_params(ctable, model=name)
    m = make_model(p, ctable)
    expect = {"1dof": one, "6dof": six, "8dof": eight}[name]
    assert tuple(m.output_units) == expect + ("contact",) == type(m).signal_names
    assert m.spec.dof_names == m.physical_names and m.state_names[: m.n_dof] == m.spec.state_names
    assert m.position_units[m.i_q] == "m" and m.position_units[m.i_phi1] == "rad"
    # two segments of one regime share the generated code and differ only in the clamp angles
    f1, f2 = m.rhs(Segment(0.0, 0.5)), m.rhs(Segment(0.5, 1.0))
    assert f1.__code__ is f2.__code__
    z = m.initial_state()
    assert np.all(np.isfinite(f1(0.0, z)))
    # the signals of one sample are the linear forms of the description
    out = m.outputs(Segment(), np.array([1e-3]), z[:, None])
    assert out["speed1"][0] == pytest.approx(p.speed_rad_s)
    assert out["dte"][0] == pytest.approx(z[m.i_q], rel=1e-15)
    assert out["mesh_stiffness"][0] == K_CONST


def test_model_registry_contract(ctable):
    """Every registered model keeps the contract of docs/model/dynamics.md section 4.7."""
    from dynamics.models import MODELS, GearModel, model_spec
    from fmu.codegen import model_source
    from itvms.config import KEYS

    assert tuple(MODELS) == KEYS["dynamics.model"].choices
    for name, cls in MODELS.items():
        assert issubclass(cls, GearModel) and cls.name == name
        spec = model_spec(dyn_params(ctable, model=name))
        assert spec.state_names == cls.positions and {"phi1", "q"} <= set(cls.positions)
        assert {"phi1", "phi2"} <= set(spec.dof_names)
        assert tuple(s.name for s in spec.signals) == cls.signal_names and cls.signal_names[-1] == "contact"
        assert abs(float(spec.rigid_mode @ spec.force)) < 1e-9 * float(np.abs(spec.force).max())
        assert model_source(name).is_file()


def test_engine_registry():
    from dynamics.engines import ENGINES, METHODS, resolve_engine
    from dynamics.integrate import Integrator

    for name, engine in ENGINES.items():
        assert engine.name == name and set(engine.methods) <= set(METHODS)
        assert not engine.runner or callable(getattr(Integrator, engine.runner))
        for method in engine.methods:
            assert ENGINES[resolve_engine(name, method)].runner
    with pytest.raises(ConfigError, match="dynamics.engine 'dop853' integrates with method 'DOP853' only"):
        resolve_engine("dop853", "RK45")


def test_a_fourth_model_is_one_class_and_one_entry(ctable, monkeypatch):
    """Section 4.7: a purely torsional 4dof (motor, pinion, wheel, load) from the building blocks, one
    registry entry (and the config choice), and the generator, the equilibrium and the FMU variable
    list take it without further edits."""
    import dataclasses

    from dynamics.models import MODELS, GearModel
    from dynamics.models import spec as S
    from fmu.variables import parameter_names, state_names
    from itvms.config import KEYS

    class FourDofModel(GearModel):
        name = "4dof"
        positions = ("phim", "phi1", "q", "phiL")
        signal_names = (
            *("angle", "speed1", "speed2", "dte", "dte_velocity", "dte_acceleration"),
            *("mesh_deflection", "mesh_force", "mesh_stiffness"),
            *("speed_motor", "speed_load", "shaft_torque1", "shaft_torque2", "contact"),
        )

        @staticmethod
        def describe(p):
            q = S.transmission_error(p)
            return S.assemble(
                "4dof",
                dofs=(
                    ("phim", "rad", p.motor_inertia_kgm2),
                    ("phi1", "rad", p.I1),
                    ("phi2", "rad", p.I2),
                    ("phiL", "rad", p.load_inertia_kgm2),
                ),
                supports=S.shaft_supports(p),
                mesh=q,
                loads={"phim": p.torque_Nm, "phiL": -p.load_torque},
                rigid={"phim": 1 / p.rb1, "phi1": 1 / p.rb1, "phi2": 1 / p.rb2, "phiL": 1 / p.rb2},
                states=(
                    S.position_state("phim", "rad"),
                    S.position_state("phi1", "rad"),
                    ("q", "m", q),
                    S.position_state("phiL", "rad"),
                ),
                signals=(*S.pair_signals(p), *S.shaft_signals(p), S.CONTACT_SIGNAL),
                drive="phim",
            )

    monkeypatch.setitem(MODELS, "4dof", FourDofModel)
    key = KEYS["dynamics.model"]
    monkeypatch.setitem(KEYS, "dynamics.model", dataclasses.replace(key, choices=(*key.choices, "4dof")))
    p = dyn_params(ctable, model="4dof")
    m = make_model(p, ctable)
    z = m.initial_state()
    # the static equilibrium of section 5: no acceleration, mesh deflection F0 / k
    acc_scale = m.state_scales()[m.n_dof :] * np.sqrt(p.k_mean / p.equivalent_mass)
    assert np.max(np.abs(m.rhs(Segment())(0.0, z)[m.n_dof :]) / acc_scale) < 1e-9
    assert m.delta(0.0, z) == pytest.approx(p.nominal_force / K_CONST, rel=1e-12)
    assert state_names("4dof")[:4] == ("phi_motor", "phi1", "dte", "phi_load")
    assert "dynamics.motor_inertia_kgm2" in parameter_names("4dof")
    assert "dynamics.bearing_stiffness_N_m" not in parameter_names("4dof")
