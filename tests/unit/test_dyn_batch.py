"""Batched integration (dynamics.batch): the stacked right-hand side is the models' own, what is
batchable, and the fallback to one-at-a-time runs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from dynamics.batch import BatchIntegrator, batch_groups, batch_reason, simulate_batch
from dynamics.integrate import simulate
from dynamics.models import LINEAR, Segment, make_model
from dynamics.synthetic import (
    baseline_like_table,
    baseline_metadata,
    square_wave_cracked_table,
    square_wave_table,
)
from itvms.errors import ConfigError
from tests.support import dyn_params


def _with_excitation(table, amplitude: float):
    """``table`` with a displacement excitation of a relieved pair: ``amplitude`` (m) times a smooth
    periodic shape on the table's grid (dynamics section 3: ``e`` enters the mesh deflection)."""
    theta = np.arange(table.n_angles) * (2 * np.pi / table.n_angles)
    e = amplitude * (1.0 + np.cos(16 * theta)) ** 2
    return dataclasses.replace(table, excitation_m=np.broadcast_to(e, np.shape(table.k)).copy())


def _load_axis_table(i: int):
    """A cracked-pair table with a load axis ``k (F / F_0)^0.1`` (the axis scaled per case)."""
    loads = [(1500.0 + 100.0 * i) * f for f in (0.5, 1.0, 2.0, 4.0)]
    return square_wave_cracked_table(1024, 16, loads=loads, metadata=baseline_metadata())


def _cases(n=3, excitation: float = 0.0, load_axis: bool = False, **changes):
    """A crack-depth-like series: the baseline-like table with dips of 0, 10, 20 % ... (one angle grid)."""
    tables = [baseline_like_table(dip=0.1 * i) for i in range(n)]
    if load_axis:
        tables = [_load_axis_table(i) for i in range(n)]
    if excitation:
        tables = [_with_excitation(t, excitation * (1 + i)) for i, t in enumerate(tables)]
    params = [dyn_params(t).with_(**changes) if changes else dyn_params(t) for t in tables]
    return tables, params


@pytest.mark.parametrize("backend", ["c", "python"])
@pytest.mark.parametrize(
    ("ste", "excitation", "load_axis"),
    [(0.0, 0.0, False), (1e-6, 0.0, False), (0.0, 2e-6, False), (0.0, 0.0, True)],
)
def test_stacked_rhs_is_bitwise_the_models_rhs(backend, ste, excitation, load_axis):
    tables, params = _cases(3, excitation, load_axis, ste_amplitude_m=ste)
    models = [make_model(p, t) for p, t in zip(params, tables, strict=True)]
    try:
        bi = BatchIntegrator(models, 1e-6, 1e-12, backend=backend)
    except ConfigError as exc:  # no compiler: the C backend is optional
        pytest.skip(str(exc))
    rng = np.random.default_rng(0)
    for t in (0.0, 0.0123, 0.031):
        Y = np.array([m.initial_state() for m in models])
        Y += rng.normal(scale=1e-7, size=Y.shape)
        for i in range(len(models)):
            bi._set_segment(i, t, Y[i])
        ref = np.concatenate([m.rhs(bi._seg[i])(t, Y[i]) for i, m in enumerate(models)])
        got = bi.rhs(t, Y.ravel())
        assert np.array_equal(got, ref), f"{backend}: max |diff| {np.max(np.abs(got - ref))}"
        for i, m in enumerate(models):  # each case alone, at one point and at many
            one = bi._case_rhs(i)(t, Y[i])
            assert np.array_equal(one, ref[i * m.n : (i + 1) * m.n]), f"{backend}: case {i} alone"
            many = bi._case_many(i)
            if many is not None:
                ts = t + np.array([0.0, 1e-5, 2e-5])
                Ys = Y[i][:, None] + rng.normal(scale=1e-9, size=(m.n, 3))
                F = np.column_stack([m.rhs(bi._seg[i])(tk, yk) for tk, yk in zip(ts, Ys.T, strict=True)])
                assert np.array_equal(many(ts, Ys), F), f"{backend}: case {i} at many points"


def test_what_is_batchable():
    tables, params = _cases(2)
    models = [make_model(p, t) for p, t in zip(params, tables, strict=True)]
    assert batch_reason(models) is None
    assert "fewer than 2" in batch_reason(models[:1])
    assert "dop853" in batch_reason(models, engine="solve_ivp")
    backlash = [make_model(p.with_(backlash_m=1e-5), t) for p, t in zip(params, tables, strict=True)]
    assert "backlash" in batch_reason(backlash)
    fast = make_model(params[1].with_(speed_rad_s=2 * params[1].speed_rad_s), tables[1])
    assert "speed" in batch_reason([models[0], fast])


def test_not_batchable_cases_run_one_at_a_time():
    tables, params = _cases(2, backlash_m=1e-5)
    res = simulate_batch(tables, params, duration_s=0.002, warmup_revs=0.0, sensor=None)
    assert [r.info["batch"] for r in res] == [1, 1]


def test_bad_input_is_refused_before_work():
    tables, params = _cases(2)
    with pytest.raises(ConfigError, match="one table per params"):
        simulate_batch(tables, params[:1])
    with pytest.raises(ConfigError, match="dynamics.duration_s"):
        simulate_batch(tables, params, duration_s=-1.0)


def test_segment_of_a_batch_case():
    tables, params = _cases(2)
    models = [make_model(p, t) for p, t in zip(params, tables, strict=True)]
    bi = BatchIntegrator(models, 1e-6, 1e-12, backend="python")
    bi._set_segment(0, 0.0, models[0].initial_state())
    assert (
        isinstance(bi._seg[0], Segment)
        and bi._seg[0].regime == LINEAR
        and bi._seg[0].lo <= 0.0 < bi._seg[0].hi
    )


def test_cases_on_different_angle_grids_batch_together():
    fine = square_wave_table(3.0e8, 4.2e8, 1.55, 16, 256, dip=0.2)
    coarse = baseline_like_table(dip=0.0)
    assert fine.n_angles != coarse.n_angles
    params = [dyn_params(t) for t in (coarse, fine)]
    models = [make_model(p, t) for p, t in zip(params, (coarse, fine), strict=True)]
    assert batch_reason(models) is None
    run = {"duration_s": 0.004, "warmup_revs": 0.5, "sensor": None}
    res = simulate_batch([coarse, fine], params, **run)
    assert [r.info["batch"] for r in res] == [2, 2]
    for r, t, p in zip(res, (coarse, fine), params, strict=True):
        alone = simulate(t, p, **run)
        err = np.max(np.abs(r["dte"] - alone["dte"])) / np.ptp(alone["dte"])
        assert err < 1e-4, f"batch vs alone: {err:.2e} of the DTE peak-to-peak"


def test_batch_groups_split_what_cannot_share_a_batch():
    tables, params = _cases(3)
    fast = params[2].with_(speed_rad_s=2 * params[2].speed_rad_s)
    models = [make_model(p, t) for p, t in zip([params[0], params[1], fast], tables, strict=True)]
    assert batch_groups(models) == [[0, 1], [2]]
    res = simulate_batch(tables, [params[0], params[1], fast], duration_s=0.002, warmup_revs=0.0, sensor=None)
    assert [r.info["batch"] for r in res] == [2, 2, 1]
    assert res[2].params.speed_rad_s == fast.speed_rad_s  # in the order of the cases


def test_a_single_run_compiles_its_rhs_and_gives_the_same_numbers(monkeypatch):
    import dynamics.integrate.dop853 as dop

    table = baseline_like_table(dip=0.2)
    p = dyn_params(table)
    run = {"duration_s": 0.06, "warmup_revs": 0.5, "sensor": None}
    fast = simulate(table, p, **run)
    monkeypatch.setattr(dop, "COMPILE_FROM_S", math.inf)  # never compiled: the Python function
    slow = simulate(table, p, **run)
    if fast.info["rhs"] != "c":
        pytest.skip("no C compiler: the compiled right-hand side is optional")
    assert slow.info["rhs"] == "python"
    assert np.array_equal(fast.states, slow.states), "compiled and Python right-hand sides differ"
    assert fast.info["nfev"] == slow.info["nfev"]
    backlash = simulate(table, p.with_(backlash_m=1e-5), **run)
    assert backlash.info["rhs"] == "python"  # not compilable: backlash


def test_a_relieved_series_batches_and_matches_single_runs():
    relieved, params = _cases(2, excitation=2e-6)
    plain, plain_params = _cases(1)
    tables, params = relieved + plain, params + plain_params  # with and without an excitation
    assert [t.has_excitation for t in tables] == [True, True, False]
    run = {"duration_s": 0.004, "warmup_revs": 0.5, "sensor": None}
    res = simulate_batch(tables, params, **run)
    assert [r.info["batch"] for r in res] == [3, 3, 3], "a series with a displacement excitation must batch"
    for r, t, p in zip(res, tables, params, strict=True):
        alone = simulate(t, p, **run)
        err = np.max(np.abs(r["dte"] - alone["dte"])) / np.ptp(alone["dte"])
        assert err < 1e-4, f"batch vs alone: {err:.2e} of the DTE peak-to-peak"


def test_the_sweep_groups_a_series_of_relief_amounts_and_depths_but_not_speeds():
    from itvms.app.sweep_case import batch_group
    from itvms.config import load_config

    base = ["model.lubrication=false", "model.roughness=false"]
    relief = [
        load_config(overrides=[*base, "modification.kind=linear", f"modification.amount_um={a}"])
        for a in (4, 8)
    ]
    depth = [load_config(overrides=[*base, f"crack.depth_pct={d}"]) for d in (0, 40)]
    assert batch_group(relief[0]) == batch_group(relief[1]) == batch_group(depth[0]) == batch_group(depth[1])
    fast = load_config(overrides=[*base, "operating.speed_rpm=3000"])
    assert batch_group(fast) != batch_group(depth[0])
    loads = [
        load_config(overrides=[*base, "table.loads_N=[1000.0, 5000.0]", f"crack.depth_pct={d}"])
        for d in (0, 40)
    ]
    assert batch_group(loads[0]) == batch_group(loads[1]) is not None  # a load axis batches too


def test_a_series_with_a_load_axis_batches_and_matches_single_runs():
    tables, params = _cases(2, load_axis=True)
    assert all(t.n_loads > 1 for t in tables)
    run = {"duration_s": 0.004, "warmup_revs": 0.5, "sensor": None}
    res = simulate_batch(tables, params, **run)
    assert [r.info["batch"] for r in res] == [2, 2], "a series with a load axis must batch"
    for r, t, p in zip(res, tables, params, strict=True):
        alone = simulate(t, p, **run)
        err = np.max(np.abs(r["dte"] - alone["dte"])) / np.ptp(alone["dte"])
        assert err < 1e-4, f"batch vs alone: {err:.2e} of the DTE peak-to-peak"
