"""Benchmark of ``itvms sweep``: 40 cases (2 crack types x 4 depths x 5 speeds, 0.5 s each) on 2 workers.

Runs the same spec on the local process pool and on a Dask ``LocalCluster`` (2 worker processes,
one thread each), prints the wall times, the per-case simulation time and whether the two result
files agree (all columns except ``wall_s``). Plain script (no timed assertions in the tests)::

    python benchmarks/bench_sweep.py [--out DIR] [--duration 0.5] [--workers 2] [--skip-dask]

Dry contact (``model.lubrication = false``) so the stiffness tables cost little; 100 N m.
The result directories stay in ``--out`` (default: a temporary directory) for a look at the figures.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path


def spec(duration: float) -> dict:
    return {
        "sweep": {"duration_s": duration, "warmup_revs": 3},
        "grid": {
            "crack.type": ["root", "surface"],
            "crack.depth_pct": [0.0, 20.0, 40.0, 60.0],
            "operating.speed_rpm": [600.0, 1200.0, 1800.0, 2400.0, 3000.0],
        },
        "set": {"model.lubrication": False, "model.roughness": False, "operating.torque_Nm": 100.0},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=None)
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-dask", action="store_true")
    a = ap.parse_args()
    from itvms.app.sweep import run_sweep

    root = Path(a.out or tempfile.mkdtemp(prefix="bench_sweep_"))
    sp = spec(a.duration)
    t0 = time.perf_counter()
    pool = run_sweep(sp, root / "pool", workers=a.workers, progress=True)
    t_pool = time.perf_counter() - t0
    walls = [w for w in pool.read().column("wall_s").to_pylist() if w]
    print(
        f"pool ({a.workers} workers): {pool.n_cases} cases in {t_pool:.1f} s wall "
        f"({t_pool / max(1, pool.n_run):.2f} s/case); per-case sim+diagnostics mean {sum(walls) / len(walls):.2f} s, "
        f"max {max(walls):.2f} s; tables built {pool.tables_built}; errors {pool.n_errors}; {root / 'pool'}"
    )
    if a.skip_dask:
        return
    import distributed

    with distributed.LocalCluster(
        n_workers=a.workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        t0 = time.perf_counter()
        dask = run_sweep(sp, root / "dask", scheduler=cluster.scheduler_address, progress=True)
        t_dask = time.perf_counter() - t0
    ta, tb = pool.read(), dask.read()
    same = all(ta.column(c).to_pylist() == tb.column(c).to_pylist() for c in ta.schema.names if c != "wall_s")
    print(
        f"dask LocalCluster ({a.workers} processes): {dask.n_cases} cases in {t_dask:.1f} s wall; "
        f"results identical to the pool (all columns but wall_s): {same}"
    )


if __name__ == "__main__":
    main()
