"""Each model's C file (``fmu/c/models/<name>.c``) computes the right-hand side of the Python model.

For every model of :data:`dynamics.models.MODELS` the FMU (Model Exchange, FMI 2.0) is put into
random states near the static equilibrium and its ``fmi2GetDerivatives`` is compared with the
generated Python right-hand side ``GearModel.rhs`` of the same state and time. Both evaluate the
same equations (``docs/model/dynamics.md`` section 4) in IEEE double precision, only the order of the
operations differs: the criterion 1e-9 of the scale of each derivative (the Python model's
``state_scales`` times the highest natural frequency) leaves room for rounding amplified by the
cancellation of the large support terms (``k_b y`` vs ``F``, ~1e-6 relative) and catches any wrong
or missing term (an order of magnitude larger than the scale itself).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model

from dynamics.models import MODELS, Segment, make_model
from fmu.variables import state_names
from tests.fmu_support import TABLES, built_fmus
from tests.support import dyn_params

#: relative tolerance on each derivative, of its scale (see the module docstring)
RTOL = 1e-9
N_STATES = 20


def _me(path, tmp_path):
    md = read_model_description(str(path))
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=extract(str(path), str(tmp_path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="rhs",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    return fmu, md


@pytest.mark.parametrize(
    "model, table_name",
    [(m, "reference") for m in MODELS] + [(m, "relieved") for m in MODELS] + [("6dof", "relieved_loads")],
)
def test_c_derivatives_are_the_python_rhs(model, table_name, tmp_path):
    """Also for a modified pair (tip relief: the table's displacement excitation e enters the mesh
    force, with and without a load axis)."""
    table = TABLES[table_name]()
    params = dyn_params(table, model=model)
    m = make_model(params, table)
    if table_name != "reference":
        assert m.e_of is not None and np.max(np.abs(table.excitation_m)) > 1e-6
    fmu, md = _me(built_fmus(model, table_name)[2], tmp_path)
    try:
        # the FMU's states are the Python model's positions and velocities, in order
        assert md.numberOfContinuousStates == m.n
        states = [v.name for v in md.modelVariables if v.name in set(state_names(model))]
        assert states == list(state_names(model))
        rng = np.random.default_rng(20)
        z0 = m.initial_state()
        scale = m.state_scales()
        w_max = 2.0 * math.pi * float(m.natural_frequencies()[-1])
        seg = Segment()  # no clamp: the states stay inside the first table segment
        nx = m.n
        x = (ctypes.c_double * nx)()
        dx = (ctypes.c_double * nx)()
        worst = 0.0
        for _ in range(N_STATES):
            t = float(rng.uniform(0.0, 2e-5))  # < 1/32 of a revolution: the first segment
            z = z0 + 0.05 * scale * rng.standard_normal(nx)
            fmu.setTime(t)
            x[:] = z.tolist()
            fmu.setContinuousStates(x, nx)
            fmu.getDerivatives(dx, nx)
            ref = m.rhs(seg)(t, z)
            d_scale = np.concatenate([scale[nx // 2 :], scale[nx // 2 :] * w_max])
            err = np.abs(np.asarray(dx[:]) - ref) / d_scale
            worst = max(worst, float(err.max()))
        assert worst < RTOL, (
            f"{model}: fmu/c/models/{model}.c derivatives differ from dynamics.models {model} rhs by "
            f"{worst:.2e} of the derivative scale (same equations, docs/model/dynamics.md section 4)"
        )
    finally:
        fmu.terminate()
        fmu.freeInstance()
