"""Benchmark of ``itvms sweep``: 40 cases (2 crack types x 4 depths x 5 speeds, 0.5 s each) on 2 workers.

Runs the same spec on the local process pool and on a Dask ``LocalCluster`` (2 worker processes,
one thread each), prints the wall times, the per-case cost split into table / dynamics / indicators /
writing (:func:`split`) and whether the two result files agree (all columns except ``wall_s``).
``--no-batch`` runs every case alone (the sweep before batched integration, ``itvms.app.sweep.BATCH_SIZE
= 1``) for the before -> after table. Plain script (no timed assertions in the tests)::

    python benchmarks/bench_sweep.py [--out DIR] [--duration 0.5] [--workers 2] [--skip-dask] [--no-batch]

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


def split(res) -> dict[str, float]:
    """Per-case cost of a finished sweep (:class:`itvms.app.sweep.SweepResult`), s: ``table`` (build
    time of each table over the cases that share it), ``dynamics`` (the simulation; a batch's share),
    ``indicators`` (measurement chain, indicators, spectrum), ``writing`` (case files, results.parquet,
    figures; main process), each the mean over the cases; ``wall`` the sweep's wall time per case."""
    import json

    docs = [json.loads(p.read_text()) for p in sorted((res.out_dir / "cases").glob("*.json"))]
    tm = [d["timing"] for d in docs if d.get("timing")]
    n = max(1, len(tm))
    ph = res.phases
    return {
        "table": sum(t.get("table_s", 0.0) / max(1, t.get("table_shared_by", 1)) for t in tm) / n,
        "dynamics": sum(t.get("dynamics_s", 0.0) for t in tm) / n,
        "indicators": sum(t.get("indicators_s", 0.0) for t in tm) / n,
        "writing": (ph.get("case_writes", 0.0) + ph.get("results", 0.0) + ph.get("figures", 0.0)) / n,
        "wall": sum(ph.get(k, 0.0) for k in ("tables", "cases", "results", "figures")) / n,
    }


def print_split(label: str, res, wall: float) -> None:
    s = split(res)
    print(
        f"{label}: {res.n_cases} cases, {wall:.1f} s wall; per case: table {s['table']:.3f} s, "
        f"dynamics {s['dynamics']:.3f} s, indicators {s['indicators']:.3f} s, writing {s['writing']:.3f} s "
        f"(CPU-side means; wall per case {wall / max(1, res.n_cases):.2f} s)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=None)
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-dask", action="store_true")
    ap.add_argument("--no-batch", action="store_true", help="every case alone (before batching)")
    a = ap.parse_args()
    import itvms.app.sweep as sweep_mod
    from itvms.app.sweep import run_sweep

    if a.no_batch:
        sweep_mod.BATCH_SIZE = 1  # the batches are made in this process

    root = Path(a.out or tempfile.mkdtemp(prefix="bench_sweep_"))
    sp = spec(a.duration)
    t0 = time.perf_counter()
    pool = run_sweep(sp, root / "pool", workers=a.workers, progress=True)
    t_pool = time.perf_counter() - t0
    walls = [w for w in pool.read().column("wall_s").to_pylist() if w]
    print(
        f"pool ({a.workers} workers{', no batching' if a.no_batch else ''}): {pool.n_cases} cases in "
        f"{t_pool:.1f} s wall ({t_pool / max(1, pool.n_run):.2f} s/case); per-case sim+diagnostics mean "
        f"{sum(walls) / len(walls):.2f} s, max {max(walls):.2f} s; tables built {pool.tables_built}; "
        f"errors {pool.n_errors}; {root / 'pool'}"
    )
    print_split("pool", pool, t_pool)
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
