"""The FMU in a co-simulation: a plain ``fmpy.simulate_fmu(path)`` reproduces the scipy path.

docs/FMU.md: the DefaultExperiment (stepSize = 1/dynamics.rate_hz, stopTime = the last of 1000
samples, tolerance = dynamics.rtol) and the warm-up inside initialisation (dynamics.warmup_revs) make
fmpy's default Co-Simulation run record the samples of ``dynamics.integrate.simulate`` with the same
run settings. Criterion for the ay1 RMS: |RMS(a) - RMS(b)| <= RMS(a - b) (Minkowski's inequality),
and the FMU's Co-Simulation integrator is documented to 1e-3 of the peak-to-peak (fmu/build.py
DEFAULT_INTERNAL_STEP, RK4 at 2 us), so the RMS may differ by at most 1e-3 of the ay1 peak-to-peak.
The Python snippets of docs/FMU.md are executed here, in order, in one namespace.
"""

from __future__ import annotations

import re
from pathlib import Path

import fmpy
import numpy as np
import pytest

from dynamics.integrate import simulate
from dynamics.run import RunSettings
from fmu.build import FMPY_MAX_POINTS, build_fmu, default_experiment
from tests.fmu_support import reference_table, tmpdir
from tests.support import dyn_params

ROOT = Path(__file__).resolve().parents[2]
#: the documented accuracy of the Co-Simulation integrator, of the peak-to-peak (fmu/build.py)
CS_ACCURACY = 1e-3


def _rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


@pytest.fixture(scope="module")
def default_fmu():
    """The FMU of the synthetic baseline-like table with the default run settings (3 warm-up revolutions)."""
    table = reference_table()
    params = dyn_params(table)
    return table, params, build_fmu(table, params, tmpdir() / "cosim", 2, windows=False)[0]


def test_default_experiment_is_the_scipy_record_grid():
    run = RunSettings()
    exp = default_experiment(run)
    assert exp.step == 1.0 / run.rate_hz and exp.tolerance == run.rtol and exp.start == 0.0
    n = round(exp.stop / exp.step) + 1
    assert n == FMPY_MAX_POINTS and not (exp.stop - exp.start) / exp.step > FMPY_MAX_POINTS
    short = default_experiment(RunSettings(duration_s=0.005))  # fewer samples than fmpy's limit
    assert round(short.stop / short.step) + 1 == int(0.005 * run.rate_hz)


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_plain_simulate_fmu_matches_the_scipy_rms(default_fmu, fmi_type):
    table, params, path = default_fmu
    run = RunSettings()
    kw = {} if fmi_type == "CoSimulation" else {"output_interval": 1.0 / run.rate_hz, "record_events": False}
    res = fmpy.simulate_fmu(str(path), fmi_type=fmi_type, **kw)
    n = len(res)
    ref = simulate(table, params, **{**run.kwargs(), "duration_s": n / run.rate_hz}, sensor=None)
    assert np.allclose(res["time"], ref.t, rtol=0.0, atol=1e-12), (
        "fmpy's default grid is not the scipy record's"
    )
    a, b = _rms(res["ay1"]), _rms(ref["ay1"])
    bound = CS_ACCURACY * np.ptp(ref["ay1"])
    assert abs(a - b) <= bound, (
        f"{fmi_type}: ay1 RMS {a:.6g} (fmpy defaults) vs {b:.6g} m/s^2 (dynamics.integrate.simulate), "
        f"|diff| {abs(a - b):.3g} > {bound:.3g} = {CS_ACCURACY:g} of the p-p (documented CS accuracy)"
    )


def test_warm_up_inside_initialisation_is_the_scipy_warm_up(default_fmu):
    """The FMU's state after initialisation (t = 0) is the scipy state after the warm-up (criterion: the
    documented CS accuracy, of the peak-to-peak over the first 5 ms of the record)."""
    table, params, path = default_fmu
    run = RunSettings()
    ref = simulate(table, params, **{**run.kwargs(), "duration_s": 0.005}, sensor=None)
    names = ["y1", "dte", "dte_velocity", "mesh_force"]
    kw = {"stop_time": 1.0 / run.rate_hz, "output": names}
    res = fmpy.simulate_fmu(str(path), **kw)
    cold = fmpy.simulate_fmu(str(path), start_values={"dynamics.warmup_revs": 0.0}, **kw)
    for name in names:
        err = abs(res[name][0] - ref[name][0]) / np.ptp(ref[name])
        assert err <= CS_ACCURACY, (
            f"{name} at t = 0: FMU {res[name][0]}, scipy {ref[name][0]} ({err:.1e} of p-p)"
        )
    # without the warm-up the FMU starts from the static equilibrium (dte_velocity 0)
    assert cold["dte_velocity"][0] == 0.0 and res["dte_velocity"][0] != 0.0


def test_warm_up_is_range_checked(default_fmu):
    _, _, path = default_fmu
    with pytest.raises(Exception, match="fmi2SetReal failed"):
        fmpy.simulate_fmu(str(path), start_values={"dynamics.warmup_revs": -1.0}, stop_time=1e-4)


def _snippets() -> list[str]:
    text = (ROOT / "docs" / "FMU.md").read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


@pytest.mark.slow
def test_docs_fmu_snippets_run(tmp_path, monkeypatch, capsys):
    """docs/FMU.md, executed: build from the baseline, plain simulate_fmu, scipy comparison, SSP."""
    snippets = _snippets()
    assert len(snippets) >= 5
    monkeypatch.chdir(tmp_path)
    ns: dict = {}
    for i, code in enumerate(snippets):
        exec(compile(code, f"docs/FMU.md python block {i + 1}", "exec"), ns)
    bound = CS_ACCURACY * np.ptp(ns["ref"]["ay1"])
    assert abs(ns["rms_fmu"] - ns["rms_scipy"]) <= bound, (
        f"baseline: ay1 RMS {ns['rms_fmu']:.6g} (plain simulate_fmu) vs {ns['rms_scipy']:.6g} m/s^2 (scipy) "
        f"differ by more than {CS_ACCURACY:g} of the p-p (documented CS accuracy)"
    )
    print(capsys.readouterr().out)
