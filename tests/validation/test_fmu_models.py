"""Every model the FMU builds (dynamics.models.MODELS) and a load-dependent table reproduce the scipy model.

Reference: ``dynamics.integrate.simulate`` (DOP853, rtol 1e-9) with the same parameters and table,
no warm-up, 20 ms at 51.2 kHz. Criterion: DTE and mesh force within 1e-3 RMS of their peak-to-peak
(measured ~1e-6 in CS and ME): a wrong equation or a missing load interpolation (10 % in k here)
moves them by percents.
"""

from __future__ import annotations

import fmpy
import numpy as np
import pytest

from dynamics.integrate import simulate
from dynamics.models import MODELS
from fmu.build import build_fmu
from itvms.table import StiffnessTable
from tests.fmu_support import NO_WARMUP, built_fmus, reference_table, tmpdir
from tests.support import dyn_params

RATE = 51200.0
T_END = 0.02


def _compare(fmu, table, params, names=("dte", "mesh_force")):
    ref = simulate(table, params, warmup_revs=0.0, duration_s=T_END, rate_hz=RATE, rtol=1e-9, atol=1e-15)
    errs = {}
    for fmi_type in ("CoSimulation", "ModelExchange"):
        r = fmpy.simulate_fmu(
            str(fmu),
            fmi_type=fmi_type,
            stop_time=T_END,
            output_interval=1.0 / RATE,
            output=[*names, "mesh_stiffness"],
            relative_tolerance=1e-6,
        )
        t = np.asarray(r["time"])
        k = np.interp(ref.t, t, np.asarray(r["mesh_stiffness"]))
        # a sample on a stiffness jump may sit on either side of it: compare same-side samples
        same = np.abs(k - ref["mesh_stiffness"]) < 1e-3 * ref["mesh_stiffness"]
        assert np.mean(same) > 0.99, f"{fmi_type}: the FMU's stiffness differs from the scipy model's"
        for name in names:
            y = np.interp(ref.t, t, np.asarray(r[name]))[same]
            errs[(fmi_type, name)] = float(np.sqrt(np.mean((y - ref[name][same]) ** 2)) / np.ptp(ref[name]))
    return errs, ref


@pytest.mark.parametrize("model", [m for m in MODELS if m != "6dof"])  # 6dof: test_fmu_baseline.py
def test_model_matches_scipy(model):
    table = reference_table()
    errs, _ = _compare(built_fmus(model)[2], table, dyn_params(table, model=model))
    for key, err in errs.items():
        assert err < 1e-3, f"{model} FMU {key}: RMS error {err:.2e} of p-p vs dynamics.integrate.simulate"


def test_load_axis_table_matches_scipy():
    t = reference_table()
    k = np.outer([0.8, 1.0, 1.2], t.k)
    table = StiffnessTable(
        t.angle_rad, k, k, t.breakpoints_rad, load_N=[1000.0, 5000.0, 9000.0], metadata=t.metadata
    )
    params = dyn_params(table)
    fmu = build_fmu(table, params, tmpdir() / "load-axis", 2, run=NO_WARMUP)[0]
    errs, ref = _compare(fmu, table, params)
    for key, err in errs.items():
        assert err < 1e-3, f"load-axis FMU {key}: RMS error {err:.2e} of p-p vs dynamics.integrate.simulate"
    # the load interpolation is active: k at the nominal force ~2956 N is ~10 % below the 5000 N row
    k_row = np.mean(t.k)
    assert np.mean(ref["mesh_stiffness"]) < 0.95 * k_row
