"""The FMU built by `itvms fmu build` for the real baseline cracked pair reproduces `itvms simulate`.

fmpy.simulate_fmu in CS and ME reproduces the scipy model's DTE for the baseline cracked pair
(integrated I-TVMS table of the configured root crack) within 1 % RMS of its peak-to-peak, with the
FMU's default parameters taken from the same configuration (no start values passed). Both runs start
from the same state (no warm-up), 40 ms at 51.2 kHz. See tests/validation/test_fmu_accuracy.py for
the measured margins on the synthetic table.
"""

from __future__ import annotations

import argparse

import fmpy
import pytest

from itvms.app.validation.dynamics_checks import fmu_dte_error
from itvms.app.validation.references import rms_error_of_peak_to_peak
from itvms.config import load_config

pytestmark = pytest.mark.slow
RATE = 51200.0


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    from itvms.app import cmd_fmu as fmu_cli
    from itvms.pipeline.simulation import simulate_run
    from itvms.stiffness import build_table

    cfg = load_config(overrides=["dynamics.warmup_revs=0", "dynamics.duration_s=0.04"])
    table = build_table(cfg)
    out = tmp_path_factory.mktemp("fmu_baseline")
    assert fmu_cli.run(argparse.Namespace(table=None, fmi="both", out=str(out)), cfg, table) == 0
    ref = simulate_run(table, cfg, rate_hz=RATE)
    return ref, {2: out / "itvms_gear-fmi2.fmu", 3: out / "itvms_gear-fmi3.fmu"}


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_baseline_fmu_matches_itvms_simulate(baseline, version, fmi_type):
    ref, fmus = baseline
    err = fmu_dte_error(fmus[version], fmi_type, ref, RATE)
    assert err < 0.01, (
        f"FMI {version} {fmi_type}: DTE RMS error {err:.2e} of p-p vs itvms simulate (criterion 1 %)"
    )


def test_fmu_with_no_start_values_reproduces_the_default_simulate_run(tmp_path):
    """Default `itvms simulate` (3 warm-up revolutions, then the record): the FMU started at t = 0 with its
    defaults runs the same warm-up inside its initialisation (dynamics.warmup_revs), so FMU time t
    corresponds to the record at t."""
    from itvms.app import cmd_fmu as fmu_cli
    from itvms.pipeline.simulation import simulate_run
    from itvms.stiffness import build_table

    cfg = load_config(overrides=["dynamics.duration_s=0.03"])
    table = build_table(cfg)
    assert fmu_cli.run(argparse.Namespace(table=None, fmi="2", out=str(tmp_path)), cfg, table) == 0
    ref = simulate_run(table, cfg, rate_hz=RATE)
    r = fmpy.simulate_fmu(
        str(tmp_path / "itvms_gear-fmi2.fmu"),
        fmi_type="CoSimulation",
        stop_time=float(ref.t[-1]),
        output_interval=1.0 / RATE,
        output=["dte"],
    )
    err = rms_error_of_peak_to_peak(ref.t, ref["dte"], r["time"], r["dte"])
    assert err < 0.01, (
        f"FMU (no start values) vs default itvms simulate: DTE RMS error {err:.2e} of p-p (criterion 1 %)"
    )
