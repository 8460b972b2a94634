"""Speed of the log writers/readers: 2e5 samples x 10 signals to MCAP and to rerun (target <= 5 s each).

Run: ``python benchmarks/bench_logs.py [--samples 200000] [--signals 10] [--repeat 3]``.
Prints the median wall time of each step over ``--repeat`` runs and the file sizes. Not a test: no
assertion, the numbers are reported in the issue / PR.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
from _timing import median_time

from dynamics.logs import read_mcap, read_rrd, write_mcap, write_rrd


def _signals(n: int, m: int, seed: int = 0) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]]]:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-5
    base = [
        ("dte", "m"),
        ("mesh_force", "N"),
        ("k_mesh", "N/m"),
        ("acc_pinion", "m/s^2"),
        ("acc_wheel", "m/s^2"),
    ]
    names = [base[i] if i < len(base) else (f"signal_{i}", "1") for i in range(m)]
    sig = {
        name: (unit, np.sin(2 * np.pi * 320 * t + i) * 10.0 ** (-i) + 1e-3 * rng.standard_normal(n))
        for i, (name, unit) in enumerate(names)
    }
    return t, sig


def _time(fn, repeat: int) -> float:
    return median_time(fn, repeat)[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--samples", type=int, default=200_000)
    ap.add_argument("--signals", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    t, sig = _signals(args.samples, args.signals)
    meta = {"config": {"bench": True}, "table_content_hash": "sha256:" + "0" * 64}
    with tempfile.TemporaryDirectory(prefix="bench-logs-") as tmp:
        mc, rd = Path(tmp) / "bench.mcap", Path(tmp) / "bench.rrd"
        rows = [
            ("write_mcap", _time(lambda: write_mcap(mc, t, sig, meta), args.repeat), mc),
            ("read_mcap", _time(lambda: read_mcap(mc), args.repeat), None),
            ("write_rrd", _time(lambda: write_rrd(rd, t, sig, meta), args.repeat), rd),
            ("read_rrd", _time(lambda: read_rrd(rd), args.repeat), None),
        ]
        print(f"{args.samples} samples x {args.signals} signals, median of {args.repeat}")
        for name, sec, path in rows:
            size = f"  {path.stat().st_size / 1e6:8.1f} MB" if path is not None else ""
            per = sec / args.samples * 1e6
            print(f"{name:<11s} {sec:7.3f} s  ({per:5.2f} us/sample){size}")


if __name__ == "__main__":
    main()
