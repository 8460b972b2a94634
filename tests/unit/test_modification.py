"""Tip relief (itvms.modification), the gap-based load sharing (itvms.mesh.share_load) and the
excitation array of the stiffness table."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itvms.config import Config
from itvms.errors import ConfigError, TableError
from itvms.mesh import mesh_stiffness, share_load
from itvms.modification import TipRelief, pair_gap, relief_profile
from itvms.stiffness import build_table, mesh_model_for
from itvms.table import StiffnessTable, make_table


def test_relief_profiles_linear_and_parabolic():
    u = np.array([-1e-3, 0.0, 1e-3, 2e-3, 4e-3, 5e-3])
    lin = relief_profile(u, 20e-6, 4e-3, "linear")
    par = relief_profile(u, 20e-6, 4e-3, "parabolic")
    np.testing.assert_allclose(lin, [20e-6, 20e-6, 15e-6, 10e-6, 0.0, 0.0], rtol=1e-15, atol=1e-21)
    np.testing.assert_allclose(par, [20e-6, 20e-6, 11.25e-6, 5e-6, 0.0, 0.0], rtol=1e-15, atol=1e-21)
    assert np.all(relief_profile(u, 20e-6, 4e-3, "none") == 0.0)


def test_pair_gap_sums_both_flanks_from_their_tips():
    r = TipRelief("linear", 10e-6, 1e-3, "both")
    g = pair_gap([0.0, 0.5e-3, 5e-3, 9.5e-3, 10e-3], 0.0, 10e-3, r)
    np.testing.assert_allclose(g, [10e-6, 5e-6, 0.0, 5e-6, 10e-6], rtol=1e-14)
    only_pinion = pair_gap([0.0, 10e-3], 0.0, 10e-3, dataclasses.replace(r, gear="pinion"))
    np.testing.assert_allclose(only_pinion, [0.0, 10e-6], rtol=1e-14)


def test_tip_relief_rejects_bad_values():
    with pytest.raises(ConfigError, match="modification.kind"):
        TipRelief("cubic", 1e-6, 1e-3)
    with pytest.raises(ConfigError, match="length"):
        TipRelief("linear", 1e-6, 0.0)
    with pytest.raises(ConfigError, match="modification.gear"):
        TipRelief("linear", 1e-6, 1e-3, "rack")


def test_share_load_every_row_satisfies_the_force_balance():
    rng = np.random.default_rng(3)
    rows = np.repeat(np.arange(50), 3)
    k = rng.uniform(1e8, 5e8, rows.size)
    g = rng.uniform(0.0, 20e-6, rows.size)
    delta, loaded = share_load(k, g, rows, 50, 2000.0)
    force = np.bincount(rows, weights=k * np.maximum(delta[rows] - g, 0.0), minlength=50)
    np.testing.assert_allclose(force, 2000.0, rtol=1e-12)
    assert np.array_equal(loaded, g < delta[rows])


def test_unmodified_mesh_is_the_sum_of_the_pairs_bit_for_bit():
    """No relief: e = 0 exactly and k = sum of the pair stiffnesses (the model without gaps)."""
    model = mesh_model_for(Config().with_(model={"lubrication": False, "roughness": False}))
    c = mesh_stiffness(model, 16)
    p = c.extras["pairs"]
    assert np.all(c.excitation == 0.0)
    assert np.array_equal(c.k, np.bincount(p["row"], weights=p["k"], minlength=c.k.size))
    zero = mesh_stiffness(dataclasses.replace(model, relief=TipRelief("linear", 0.0, 1e-3)), 16)
    assert np.array_equal(zero.k, c.k) and np.all(zero.excitation == 0.0)


def test_relieved_mesh_force_identity():
    model = mesh_model_for(Config().with_(model={"lubrication": False, "roughness": False}))
    m = dataclasses.replace(model, relief=TipRelief("linear", 15e-6, 3e-3))
    c = mesh_stiffness(m, 16)
    p = c.extras["pairs"]
    # F = k_m (delta - e) and the pair loads add up to F
    np.testing.assert_allclose(c.k * (c.ste - c.excitation), c.normal_load, rtol=1e-12)
    np.testing.assert_allclose(np.bincount(p["row"], weights=p["load"]), c.normal_load, rtol=1e-12)
    assert np.all(c.excitation >= 0.0) and np.max(c.excitation) > 0.0


def _relieved_cfg(**extra):
    return Config().with_(
        model={"lubrication": False, "roughness": False, "points_per_mesh": 16},
        modification={"kind": "linear", "amount_um": 10.0},
        **extra,
    )


def test_table_carries_the_excitation_and_round_trips(tmp_path):
    t = build_table(_relieved_cfg())
    assert t.has_excitation and t.metadata.excitation["unit"] == "m"
    t.save(tmp_path / "t.npz")
    back = StiffnessTable.load(tmp_path / "t.npz")
    assert back == t and np.array_equal(back.excitation_m, t.excitation_m)
    x = np.linspace(0.0, 7.0, 301)
    np.testing.assert_array_equal(back.excitation(x), t.excitation(x))
    f = t.excitation_evaluator()
    np.testing.assert_allclose([f(v)[0] for v in x], t.excitation(x), rtol=1e-12, atol=1e-18)
    t.to_csv(tmp_path / "t.csv")
    data = np.loadtxt(tmp_path / "t.csv", delimiter=",")
    np.testing.assert_array_equal(data[:, 4], t.excitation_m)


def test_load_axis_table_has_one_excitation_row_per_load():
    t = build_table(_relieved_cfg(table={"loads_N": (500.0, 2000.0)}))
    assert t.excitation_m.shape == t.k.shape == (2, t.n_angles)
    assert np.max(t.excitation_m[0]) > 0.0


def test_table_without_excitation_reads_as_zero(tmp_path):
    n = 16
    t = make_table(np.arange(n) * 2 * np.pi / n, np.full(n, 3e8))
    assert not t.has_excitation and np.all(t.excitation([0.1, 2.0]) == 0.0)
    t.save(tmp_path / "old.npz")
    with np.load(tmp_path / "old.npz") as z:
        assert "excitation_m" not in z.files
    assert np.all(StiffnessTable.load(tmp_path / "old.npz").excitation([1.0]) == 0.0)
    with pytest.raises(TableError, match="excitation_m"):
        make_table(np.arange(n) * 2 * np.pi / n, np.full(n, 3e8), excitation_m=np.zeros(n - 1))


def test_default_config_has_no_modification():
    from itvms.assembly import assemble

    assert not assemble(Config()).modification.active


# ---------------------------------------------------------------------------------------------- dynamics


@pytest.fixture(scope="module")
def relieved_table():
    return build_table(_relieved_cfg())


@pytest.mark.parametrize("name", ["1dof", "6dof", "8dof"])
def test_mesh_force_is_k_times_deflection_minus_excitation(relieved_table, name):
    """F = k(theta) (qbar - e(theta)) + c_m (qbar' - e'(theta) theta'), the one mesh law (Ozguven & Houser 1988)."""
    from dynamics.models import Segment, make_model
    from tests.support import dyn_params

    t = relieved_table
    model = make_model(dyn_params(t, {"model": name}), t)
    seg = Segment()
    mesh = model.mesh_closure(seg)
    rng = np.random.default_rng(1)
    for th in rng.uniform(0.0, 2 * np.pi, 20):
        qb, qbd, wa = rng.normal(2e-5, 5e-6), rng.normal(0, 1e-3), model.p.omega_a
        F, k, d = mesh(th, wa, qb, qbd)
        e = float(t.excitation(th))
        de = model.e_of(th)[1]
        assert k == float(t(th))
        np.testing.assert_allclose(d, qb - e, rtol=1e-13, atol=1e-22)
        np.testing.assert_allclose(F, k * (qb - e) + model.p.mesh_damping * (qbd - de * wa), rtol=1e-12)
    # the rhs uses the same law: its mesh acceleration against mesh_closure at a random state
    y = model.initial_state() + rng.normal(0, 1e-7, model.n)
    F_rhs = _rhs_mesh_force(model, seg, y)
    th, wa = model.angle(0.0, y), model.angle_rate(y, 0.0)
    F_ref = mesh(th, wa, float(model._c @ y[: model.n_dof]), float(model._c @ y[model.n_dof :]))[0]
    np.testing.assert_allclose(F_rhs, F_ref, rtol=1e-9)


def _rhs_mesh_force(model, seg, y):
    """The mesh force the generated rhs applies, recovered from two evaluations (F enters linearly)."""
    rhs = model.rhs(seg)
    i = int(np.flatnonzero(model._h)[0])
    z = rhs(0.0, y)
    lin = -model._A[i] @ y[: model.n_dof] - model._B[i] @ y[model.n_dof :] + model._b[i]
    return float((lin - z[model.n_dof + i]) / model._h[i])


def test_initial_state_is_the_static_equilibrium_with_the_excitation(relieved_table):
    """k(0) (qbar - e(0)) = F0 at the start (the elastic part; the damping of the moving excitation aside)."""
    from dynamics.models import Segment, make_model
    from tests.support import dyn_params

    model = make_model(dyn_params(relieved_table), relieved_table)
    y = model.initial_state()
    qb = float(model._c @ y[: model.n_dof])
    _, k, d = model.mesh_closure(Segment())(model.angle(0.0, y), model.angle_rate(y, 0.0), qb, 0.0)
    assert relieved_table.excitation(0.0) > 0.0
    np.testing.assert_allclose(k * d, model.p.nominal_force, rtol=1e-10)


@pytest.mark.parametrize("load_axis", [False, True])
def test_fmu_table_file_carries_the_excitation_bit_for_bit(tmp_path, load_axis):
    """Version-2 table file: the C reader's e and de/dtheta are the Python evaluator's, bit for bit."""
    import ctypes

    from fmu.tablefile import write_table_file
    from tests.fmu_support import TableStruct, clib, relieved_table

    table = relieved_table(load_axis)
    lib = clib()
    f = lib.table_excitation_segment
    f.argtypes = [ctypes.POINTER(TableStruct)] + [ctypes.c_double] * 4 + [ctypes.POINTER(ctypes.c_double)]
    f.restype = ctypes.c_double
    path = write_table_file(table, tmp_path / "t.bin")
    t = TableStruct()
    err = ctypes.create_string_buffer(512)
    assert lib.table_load_file(ctypes.byref(t), str(path).encode(), err, 512) == 0, err.value
    try:
        assert bool(t.e)
        F = 1800.0
        py = table.excitation_evaluator(F if load_axis else None)
        slope = ctypes.c_double()
        for th in np.linspace(-1.0, 8.0, 997):
            v = f(ctypes.byref(t), th, -np.inf, np.inf, F, ctypes.byref(slope))
            assert (v, slope.value) == py(float(th))
    finally:
        lib.table_free(ctypes.byref(t))


def test_example_config_loads_with_a_long_linear_relief():
    from pathlib import Path

    from itvms.assembly import assemble
    from itvms.config import load_config

    cfg = load_config(Path(__file__).resolve().parents[2] / "configs" / "tip_relief.toml")
    r = assemble(cfg).modification
    assert (r.kind, r.gear, r.amount, r.length) == ("linear", "both", 12.2e-6, 7.31e-3)
    pair = assemble(cfg).pair()
    # the length of the example is the long relief: tip to the point of single contact, (eps - 1) p_b
    assert r.length == pytest.approx((pair.contact_ratio - 1.0) * pair.base_pitch, rel=1e-3)


@settings(max_examples=60, deadline=None)
@given(
    k=st.lists(st.floats(1e7, 1e10), min_size=1, max_size=4),
    g=st.lists(st.floats(0.0, 5e-5), min_size=4, max_size=4),
    force=st.floats(1.0, 1e5),
)
def test_share_load_properties(k, g, force):
    """Force balance, loaded = gap below the approach, the approach grows with the force."""
    gaps = np.array(g[: len(k)])
    rows = np.zeros(len(k), dtype=int)
    delta, loaded = share_load(k, gaps, rows, 1, force)
    assert delta[0] > gaps.min()
    np.testing.assert_allclose(np.sum(np.array(k) * np.maximum(delta[0] - gaps, 0.0)), force, rtol=1e-9)
    assert np.array_equal(loaded, gaps < delta[0])
    assert share_load(k, gaps, rows, 1, 2.0 * force)[0][0] > delta[0]


def test_share_load_rejects_bad_input():
    with pytest.raises(ValueError, match="force must be finite and > 0 N"):
        share_load([1e8], [0.0], [0], 1, -1.0)
    with pytest.raises(ValueError, match="gap"):
        share_load([1e8], [-1e-6], [0], 1, 1.0)
    with pytest.raises(ValueError, match="every row"):
        share_load([1e8], [0.0], [0], 2, 1.0)


def test_stiffness_summary_reports_the_loaded_ste_of_a_relieved_pair():
    from itvms.stiffness import compute_stiffness

    s = compute_stiffness(_relieved_cfg()).summary()["modification"]
    assert s["kind"] == "linear" and s["amount_m"] == 10e-6
    assert 0.0 < s["healthy_excitation_max_m"] <= 10e-6
    assert s["healthy_ste_peak_to_peak_m"] > 0.0
    assert (
        "modification"
        not in compute_stiffness(_relieved_cfg().with_(modification={"kind": "none"})).summary()
    )
