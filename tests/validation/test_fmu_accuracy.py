"""The FMU reproduces the scipy model of dynamics/ (docs/model/dynamics.md) in CS and ME, FMI 2 and 3.

Reference: ``dynamics.integrate.simulate`` (DOP853, rtol 1e-6, stops at every breakpoint) on the
baseline-like cracked-pair table, no warm-up, 0.1 s at 51.2 kHz. Criterion: DTE within
1 % RMS of its peak-to-peak. Measured: CS (RK4, 1 us) 5e-5, ME (CVode rtol 1e-9) 7e-8 of the
peak-to-peak, so the 1 % bound has a wide margin but still catches a wrong equation, parameter or
table evaluation (each of which moves the DTE by several percent).
"""

from __future__ import annotations

import fmpy
import numpy as np
import pytest

from itvms.app.validation.references import rms_error_of_peak_to_peak
from tests.fmu_support import built_fmus, reference_table
from tests.support import dyn_params

RATE = 51200.0


@pytest.fixture(scope="module")
def reference():
    from dynamics.integrate import simulate

    table = reference_table()
    return simulate(table, dyn_params(table), warmup_revs=0.0, duration_s=0.1, rate_hz=RATE)


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_dte_matches_scipy_model(reference, version, fmi_type):
    t_ref = reference.t
    r = fmpy.simulate_fmu(
        str(built_fmus()[version]),
        fmi_type=fmi_type,
        stop_time=float(t_ref[-1]),
        output_interval=1.0 / RATE,
        output=["dte", "mesh_force", "mesh_stiffness"],
        relative_tolerance=1e-9,
    )
    t = np.asarray(r["time"])
    for name in ("dte", "mesh_force"):
        err = rms_error_of_peak_to_peak(t_ref, reference[name], t, np.asarray(r[name]))
        assert err < 0.01, (
            f"FMI {version} {fmi_type}: {name} RMS error {err:.2e} of the peak-to-peak vs "
            f"dynamics.integrate.simulate (criterion 1 %)"
        )
    # the stiffness seen by both follows the same table (disagreement only at samples next to a jump)
    k_err = np.median(
        np.abs(np.interp(t_ref, t, np.asarray(r["mesh_stiffness"])) - reference["mesh_stiffness"])
    )
    assert k_err < 1e-6 * np.mean(reference["mesh_stiffness"]), "mesh_stiffness differs from the scipy model"


def test_cs_is_fourth_order_through_breakpoints():
    """Halving the internal step cuts the CS error ~16x: the breakpoints do not degrade the order."""
    path = str(built_fmus()[2])
    kw = dict(fmi_type="CoSimulation", stop_time=0.02, output_interval=1e-4, output=["dte"])
    fine = np.asarray(fmpy.simulate_fmu(path, start_values={"internal_step": 1.25e-7}, **kw)["dte"])
    errs = []
    for h in (4e-6, 2e-6):
        y = np.asarray(fmpy.simulate_fmu(path, start_values={"internal_step": h}, **kw)["dte"])
        errs.append(np.max(np.abs(y - fine)))
    order = np.log2(errs[0] / errs[1])
    # a first-order splitting error would give order ~1; RK4 with exact event location gives ~4
    assert order > 3.0, f"observed CS order {order:.2f} (errors {errs}) at internal_step 4 us -> 2 us"
