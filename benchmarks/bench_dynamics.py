"""Benchmark of the vibration model: baseline 6-DOF, 1 s of simulated time at rtol 1e-6, both engines.

Targets: compiled ``dop853`` engine <= 3 s wall for the 6-DOF case on the real baseline table, >= 3.5x
faster than the ``solve_ivp`` engine in the same run, DTE within 1e-6 of its peak-to-peak of the
``solve_ivp`` rtol 1e-9 reference. Prints, per model: the median wall time of each engine, nfev, the
cost per RHS evaluation all-in, the speed-up, and (``--reference``) the DTE error; then the cost of
one RHS evaluation of the generated models next to the hand-written models of an earlier commit
(``--rhs-ref``, read with ``git show``). Plain script (no timed assertions anywhere in the tests)::

    python benchmarks/bench_dynamics.py [--repeats 3] [--duration 1.0] [--models 6dof,1dof,8dof]
                                        [--table FILE.npz] [--engines dop853,solve_ivp]
                                        [--reference] [--rhs-ref 1228b1d]

Make the real baseline table with ``itvms stiffness --out /tmp/table.npz``. Without ``--table`` the
baseline-like synthetic table is used (3.0e8 / 4.2e8 N/m, contact ratio 1.55, 15 % dip on the
cracked tooth, z1 = 16, z2 = 24, 100 N m, 1200 rpm).
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _rhs_cost(models_module, table, params, n: int = 20_000, repeats: int = 5) -> float:
    """Best-of-``repeats`` mean cost of one RHS evaluation inside a breakpoint segment, s."""
    m = models_module.make_model(params, table)
    bps = np.asarray(table.breakpoints_rad)
    hi = float(bps[1]) if bps.size > 1 else np.inf
    f = m.rhs(models_module.Segment(lo=0.0, hi=hi))
    y = m.initial_state()
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(n):
            f(1e-6 * i, y)
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def _models_at(rev: str):
    """``dynamics/models.py`` of a git revision as a throw-away module (None when unavailable)."""
    root = Path(__file__).resolve().parents[1]
    try:
        src = subprocess.run(
            ["git", "-C", str(root), "show", f"{rev}:dynamics/models.py"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    path = Path(tempfile.mkdtemp()) / "models_ref.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location("models_ref", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["models_ref"] = mod
    try:
        spec.loader.exec_module(mod)
    except Exception as e:  # an old module may not import against today's params
        print(f"RHS reference {rev}: not importable ({e})")
        return None
    return mod


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=1.0, help="recorded (simulated) time, s")
    ap.add_argument("--warmup-revs", type=float, default=0.0)
    ap.add_argument("--rate", type=float, default=51200.0)
    ap.add_argument("--models", default="6dof")
    ap.add_argument("--engines", default="dop853,solve_ivp")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--table", default=None)
    ap.add_argument("--reference", action="store_true", help="DTE error vs solve_ivp at rtol 1e-9")
    ap.add_argument("--rhs-ref", default="1228b1d", help="git revision of the models to time against")
    a = ap.parse_args(argv)

    import dynamics.models as models
    from dynamics.integrate import simulate
    from dynamics.synthetic import baseline_like_table
    from itvms.app.simulate import params_for
    from itvms.config import Config

    if a.table:
        from itvms.table import StiffnessTable

        table = StiffnessTable.load(a.table)
    else:
        table = baseline_like_table()
    print(f"table {table!r}")
    engines = a.engines.split(",")
    for model in a.models.split(","):
        p = params_for(table, Config().with_(dynamics={"model": model}))
        sim = a.duration + a.warmup_revs * p.revolution_period
        kw = dict(rtol=a.rtol, duration_s=a.duration, rate_hz=a.rate, warmup_revs=a.warmup_revs)
        ref = None
        if a.reference:
            ref = simulate(table, p, **{**kw, "rtol": 1e-9}, atol=1e-18, engine="solve_ivp")
        med = {}
        for engine in engines:
            walls = []
            for _ in range(a.repeats):
                r = simulate(table, p, engine=engine, **kw)
                walls.append(r.info["wall_s"])
            med[engine] = statistics.median(walls)
            nfev = r.info["nfev"]
            acc = ""
            if ref is not None:
                err = np.max(np.abs(r["dte"] - ref["dte"])) / np.ptp(ref["dte"])
                acc = f", DTE error {err:.2e} of p-p vs solve_ivp rtol 1e-9"
            print(
                f"{model} {engine:9s}: {sim:.3f} s simulated, DOP853 rtol {a.rtol:g}: median wall "
                f"{med[engine]:.2f} s (runs {', '.join(f'{w:.2f}' for w in walls)}), nfev {nfev}, "
                f"{1e6 * med[engine] / nfev:.2f} us per RHS evaluation all-in, "
                f"breakpoints {r.info['breakpoints']}, solver calls {r.info['solver_calls']}{acc}"
            )
        if "dop853" in med and "solve_ivp" in med:
            print(f"{model}: speed-up dop853 / solve_ivp = {med['solve_ivp'] / med['dop853']:.2f}x")
    ref_models = _models_at(a.rhs_ref) if a.rhs_ref else None
    for model in a.models.split(","):
        p = params_for(table, Config().with_(dynamics={"model": model}))
        line = f"{model}: RHS alone {1e6 * _rhs_cost(models, table, p):.2f} us (generated)"
        if ref_models is not None:
            line += f", {1e6 * _rhs_cost(ref_models, table, p):.2f} us (hand-written, {a.rhs_ref})"
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
