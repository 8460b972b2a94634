"""Benchmark: 1 s of simulated time of the baseline-like cracked pair, FMU vs the scipy model.

Prints the medians of repeated wall-clock runs (s) for
* ``fmpy.simulate_fmu`` (CS, FMI 2.0, output at 51.2 kHz),
* a raw ``doStep`` loop over the FMI 2.0 CS binary (fmpy's low-level class, 51.2 kHz steps),
* ``dynamics.integrate.simulate`` (scipy DOP853, rtol 1e-6, no warm-up, 51.2 kHz output),
and the speed-up over the scipy path (target: >= 20x). Run: ``python benchmarks/bench_fmu.py``.
"""

from __future__ import annotations

import fmpy
from _timing import median_time
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from itvms.config import Config
from itvms.pipeline.simulation import params_for
from tests.fmu_support import built_fmus, reference_table

RATE = 51200.0
DURATION = 1.0


def _median(fn, repeat):
    return median_time(fn, repeat)[0]


def main() -> None:
    from dynamics.integrate import simulate

    path = str(built_fmus()[2])
    unzipped = extract(path)
    md = read_model_description(unzipped)
    vr = next(v.valueReference for v in md.modelVariables if v.name == "dte")

    def fmpy_run():
        fmpy.simulate_fmu(
            unzipped, fmi_type="CoSimulation", stop_time=DURATION, output_interval=1 / RATE, output=["dte"]
        )

    def raw_loop():
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="itvms_gear", instanceName="b")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        h, n = 1 / RATE, int(DURATION * RATE)
        for i in range(n):
            fmu.doStep(i * h, h)
            fmu.getReal([vr])
        fmu.terminate()
        fmu.freeInstance()

    table = reference_table()
    params = params_for(table, Config())

    def scipy_run():
        simulate(table, params, warmup_revs=0.0, duration_s=DURATION, rate_hz=RATE)

    t_fmpy = _median(fmpy_run, 3)
    t_raw = _median(raw_loop, 3)
    t_scipy = _median(scipy_run, 1 if DURATION >= 1 else 3)
    print(f"1 s simulated, output {RATE:.0f} Hz, internal RK4 step: the FMU default")
    print(f"fmpy.simulate_fmu (CS, FMI 2): median {t_fmpy:.3f} s  speed-up {t_scipy / t_fmpy:.1f}x")
    print(f"raw doStep loop  (CS, FMI 2): median {t_raw:.3f} s  speed-up {t_scipy / t_raw:.1f}x")
    print(f"scipy dynamics.simulate (DOP853): median {t_scipy:.3f} s")


if __name__ == "__main__":
    main()
