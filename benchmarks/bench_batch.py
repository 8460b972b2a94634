"""Benchmark of batched integration (``dynamics.simulate_batch``): an 8-case crack-depth series.

Prints, in one run (plain script, no timed assertions anywhere):

1. the dynamics time of the 8 cases (dry baseline pair, root crack 0-60 %, 1200 rpm, 3 warm-up
   revolutions + ``--duration`` s at 51.2 kHz, default measurement chain) one at a time
   (``dynamics.integrate.simulate``, with its compiled right-hand side and with the Python one)
   against one batch of 8 and two batches of 4 (the sweep's
   ``BATCH_SIZE``), the ratio (target <= 0.35), and the batch-vs-single difference (max over the record,
   of the peak-to-peak) of ``dte`` and ``ay1``;
2. the scipy path per simulated second against the compiled FMU (fmpy Co-Simulation, its warm-up inside
   initialisation, then the same record at the same rate) for the deepest crack: single and batched
   (per case), with the DTE accuracy of the scipy runs against rtol 1e-10 (of the peak-to-peak);
3. the 8-case sweep of the same series (2 workers), before (every case alone) and after (batches),
   per-case cost split into table / dynamics / indicators / writing (:func:`bench_sweep.split`).

    python benchmarks/bench_batch.py [--duration 0.5] [--workers 2] [--skip-sweep] [--skip-fmu]
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import median_time  # noqa: F401  (puts the repository root on sys.path)
from bench_sweep import print_split

DEPTHS = [round(60.0 * i / 7, 3) for i in range(8)]
SET = [
    "model.lubrication=false",
    "model.roughness=false",
    "operating.speed_rpm=1200",
    "operating.torque_Nm=100",
]


def _cases():
    from itvms.config import load_config
    from itvms.pipeline.simulation import params_for
    from itvms.stiffness import build_table

    cfgs = [load_config(overrides=[*SET, f"crack.depth_pct={d}"]) for d in DEPTHS]
    tables = [build_table(c) for c in cfgs]
    return cfgs, tables, [params_for(t, c) for t, c in zip(tables, cfgs, strict=True)]


def _diff(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / np.ptp(b))


def dynamics(duration: float):
    from dynamics.batch import simulate_batch
    from dynamics.integrate import simulate

    cfgs, tables, params = _cases()
    kw = {"duration_s": duration, "warmup_revs": 3.0}
    simulate_batch(tables[:4], params[:4], **{**kw, "duration_s": 0.001, "warmup_revs": 0.0})  # compile once
    import dynamics.integrate.dop853 as dop

    keep, dop.COMPILE_FROM_S = dop.COMPILE_FROM_S, math.inf  # the Python right-hand side
    t0 = time.perf_counter()
    for t, p in zip(tables, params, strict=True):
        simulate(t, p, **kw)
    t_python = time.perf_counter() - t0
    dop.COMPILE_FROM_S = keep
    t0 = time.perf_counter()
    single = [simulate(t, p, **kw) for t, p in zip(tables, params, strict=True)]
    t_single = time.perf_counter() - t0
    t0 = time.perf_counter()
    b8 = simulate_batch(tables, params, **kw)
    t_b8 = time.perf_counter() - t0
    t0 = time.perf_counter()
    b4 = simulate_batch(tables[:4], params[:4], **kw) + simulate_batch(tables[4:], params[4:], **kw)
    t_b4 = time.perf_counter() - t0
    print(
        f"1. dynamics of 8 cases ({duration} s + 3 warm-up revolutions each, 1200 rpm, 51.2 kHz, chain on):"
    )
    print(
        f"   one at a time: {t_single:.2f} s ({t_single / 8:.3f} s/case, compiled right-hand side); "
        f"with the Python right-hand side {t_python:.2f} s ({t_python / 8:.3f} s/case)"
    )
    for label, t, res in (("one batch of 8", t_b8, b8), ("two batches of 4", t_b4, b4)):
        d = max(_diff(b["dte"], s["dte"]) for b, s in zip(res, single, strict=True))
        a = max(_diff(b["ay1"], s["ay1"]) for b, s in zip(res, single, strict=True))
        print(
            f"   {label}: {t:.2f} s, ratio {t / t_single:.3f} to compiled singles, {t / t_python:.3f} to "
            f"Python singles (target <= 0.35); batch vs single max |diff| dte {d:.1e}, ay1 {a:.1e} of "
            f"the p-p; batch size {res[0].info.get('batch')}"
        )
    return tables, params


def fmu_ratio(tables, params, duration: float) -> None:
    import fmpy

    from dynamics.integrate import simulate
    from dynamics.run import RunSettings
    from fmu.build import build_fmu

    table, p = tables[-1], params[-1]
    run = RunSettings(duration_s=duration, warmup_revs=3.0)
    with tempfile.TemporaryDirectory() as tmp:
        path = build_fmu(table, p, tmp, 2, windows=False, run=run)[0]
        rate = run.rate_hz
        n = int(round(duration * rate))
        kw = {"stop_time": (n - 1) / rate, "output_interval": 1.0 / rate, "output": ["dte", "ay1"]}
        t_fmu, _, res = median_time(lambda: fmpy.simulate_fmu(str(path), **kw), 3)
    from dynamics.batch import simulate_batch

    kw = {"duration_s": duration, "warmup_revs": 3.0, "sensor": None}  # no dense record: as the FMU
    ref = simulate(table, p, **kw, rtol=1e-10, atol=1e-16)
    t0 = time.perf_counter()
    one = simulate(table, p, **kw)
    t_single = time.perf_counter() - t0
    t0 = time.perf_counter()
    batch = simulate_batch(tables, params, **kw)
    t_batch = (time.perf_counter() - t0) / len(tables)
    span = 3.0 * p.revolution_period + duration
    print(
        f"2. per simulated second ({span:.3f} s: 3 warm-up revolutions + {duration} s, depth {DEPTHS[-1]} %):"
    )
    print(f"   FMU (fmpy CS, RK4 2 us, warm-up in initialisation): {t_fmu / span:.3f} s/s")
    print(
        f"   scipy single {t_single / span:.3f} s/s = {t_single / t_fmu:.1f}x the FMU; batched (8) "
        f"{t_batch / span:.3f} s/s = {t_batch / t_fmu:.1f}x (target <= 3x)"
    )
    print(
        f"   DTE accuracy vs rtol 1e-10 (max, of the p-p): scipy rtol 1e-6 single {_diff(one['dte'], ref['dte']):.1e}, "
        f"batched {_diff(batch[-1]['dte'], ref['dte']):.1e}; FMU {_diff(res['dte'][: ref.t.size], ref['dte']):.1e}"
    )


def sweep(duration: float, workers: int) -> None:
    import itvms.app.sweep as sw

    spec = {
        "sweep": {"duration_s": duration, "warmup_revs": 3},
        "grid": {"crack.depth_pct": DEPTHS},
        "set": {
            "model.lubrication": False,
            "model.roughness": False,
            "operating.speed_rpm": 1200.0,
            "operating.torque_Nm": 100.0,
        },
    }
    root = Path(tempfile.mkdtemp(prefix="bench_batch_"))
    print(f"3. 8-case sweep ({workers} workers):")
    for label, size in (("before (alone)", 1), ("after (batches)", sw.BATCH_SIZE)):
        keep = sw.BATCH_SIZE
        sw.BATCH_SIZE = size
        t0 = time.perf_counter()
        res = sw.run_sweep(spec, root / label.split()[0], workers=workers, progress=False)
        print_split(f"   {label}", res, time.perf_counter() - t0)
        sw.BATCH_SIZE = keep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--skip-fmu", action="store_true")
    a = ap.parse_args()
    tables, params = dynamics(a.duration)
    if not a.skip_fmu:
        fmu_ratio(tables, params, a.duration)
    if not a.skip_sweep:
        sweep(a.duration, a.workers)


if __name__ == "__main__":
    main()
