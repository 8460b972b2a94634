"""Benchmark of the vibration model: baseline 6-DOF, 1 s of simulated time at rtol 1e-6.

Target: <= 10 s wall for the 6-DOF case. Prints the median wall time over the repeats, nfev and the
cost per RHS evaluation. Plain script (no timed assertions anywhere in the tests)::

    python benchmarks/bench_dynamics.py [--repeats 3] [--duration 1.0] [--models 6dof,1dof,8dof]
                                        [--table FILE.npz]

Without ``--table`` the baseline-like synthetic table is used (3.0e8 / 4.2e8 N/m, contact ratio
1.55, 15 % dip on the cracked tooth, z1 = 16, z2 = 24, 100 N m, 1200 rpm).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def _rhs_cost(table, params, n: int = 20_000) -> float:
    from dynamics.models import Segment, make_model

    m = make_model(params, table)
    f = m.rhs(Segment(lo=0.0, hi=float(table.breakpoints_rad[1]) if table.breakpoints_rad.size else np.inf))
    y = m.initial_state()
    t0 = time.perf_counter()
    for i in range(n):
        f(1e-6 * i, y)
    return (time.perf_counter() - t0) / n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=1.0, help="recorded (simulated) time, s")
    ap.add_argument("--warmup-revs", type=float, default=0.0)
    ap.add_argument("--rate", type=float, default=51200.0)
    ap.add_argument("--models", default="6dof")
    ap.add_argument("--method", default="DOP853")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--table", default=None)
    a = ap.parse_args(argv)

    from dynamics.integrate import simulate
    from dynamics.synthetic import baseline_like_table
    from tests.support import dyn_params

    if a.table:
        from itvms.table import StiffnessTable

        table = StiffnessTable.load(a.table)
    else:
        table = baseline_like_table()
    print(f"table {table!r}")
    for model in a.models.split(","):
        p = dyn_params(table, model=model)
        walls, nfev = [], 0
        for _ in range(a.repeats):
            r = simulate(
                table,
                p,
                method=a.method,
                rtol=a.rtol,
                duration_s=a.duration,
                rate_hz=a.rate,
                warmup_revs=a.warmup_revs,
            )
            walls.append(r.info["wall_s"])
            nfev = r.info["nfev"]
        med = statistics.median(walls)
        sim = a.duration + a.warmup_revs * p.revolution_period
        print(
            f"{model}: {sim:.3f} s simulated, {a.method} rtol {a.rtol:g}: median wall {med:.2f} s "
            f"(runs {', '.join(f'{w:.2f}' for w in walls)}), nfev {nfev}, "
            f"{1e6 * med / nfev:.1f} us per RHS evaluation all-in, "
            f"RHS alone {1e6 * _rhs_cost(table, p):.2f} us, "
            f"breakpoints {r.info['breakpoints']}, solver calls {r.info['solver_calls']}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
