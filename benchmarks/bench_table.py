"""Benchmark of the stiffness-table evaluation: prints medians, asserts nothing.

Target: <= 1 us per scalar evaluation (pure-Python path used inside ODE right-hand sides).

    python benchmarks/bench_table.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from _timing import median_time as _median_time

from dynamics.synthetic import square_wave_cracked_table
from itvms.table import StiffnessTable


def build(loads=None, n=1024, z=16, width=0.5):
    return square_wave_cracked_table(n, z, loads=loads, regularise_deg=width)


def median_time(fn, repeat=7):
    return _median_time(fn, repeat)[0]


def main():
    rng = np.random.default_rng(0)
    thetas = rng.uniform(0.0, 200.0, 20000).tolist()
    forces = rng.uniform(500.0, 5000.0, 20000).tolist()
    pairs = list(zip(thetas, forces, strict=True))
    loop = median_time(lambda: [None for _ in thetas])
    print("stiffness table benchmark (medians of 7 runs)")

    t_make = median_time(lambda: build(), repeat=5)
    tab = build()
    print(f"  make_table N=1024 -> {tab.n_angles} (0.5 deg blend, 33 jumps): {t_make * 1e3:8.2f} ms")
    ev = tab.scalar_evaluator()
    t = median_time(lambda: [ev(x) for x in thetas])
    print(
        f"  scalar k(theta)            : {(t - loop) / len(thetas) * 1e9:8.1f} ns/call "
        f"(incl. list-comprehension loop: {t / len(thetas) * 1e9:.1f} ns)"
    )

    loads = np.array([500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0])
    tabl = build(loads)
    evl = tabl.scalar_evaluator()
    t = median_time(lambda: [evl(x, f) for x, f in pairs])
    print(f"  scalar k(theta, F), L=6    : {(t - loop) / len(thetas) * 1e9:8.1f} ns/call")

    for size in (1, 100, 10_000, 1_000_000):
        x = rng.uniform(0.0, 200.0, size)
        t = median_time(lambda x=x: tab(x))
        print(f"  vectorised k(theta), n={size:>8}: {t / size * 1e9:10.2f} ns/point ({t * 1e6:9.1f} us/call)")
    x = rng.uniform(0.0, 200.0, 100_000)
    f = rng.uniform(500.0, 5000.0, 100_000)
    t = median_time(lambda: tabl(x, f))
    print(f"  vectorised k(theta, F), n=  100000: {t / x.size * 1e9:10.2f} ns/point")
    t = median_time(lambda: tab.breakpoints_between(10.0, 10.5), repeat=101)
    print(f"  breakpoints_between (half a revolution): {t * 1e6:8.1f} us")

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "t.npz"
        t = median_time(lambda: tabl.save(p), repeat=5)
        print(f"  save .npz (L=6, N={tabl.n_angles}): {t * 1e3:8.2f} ms, {p.stat().st_size / 1e6:.2f} MB")
        t = median_time(lambda: StiffnessTable.load(p), repeat=5)
        print(f"  load .npz + hash check       : {t * 1e3:8.2f} ms")


if __name__ == "__main__":
    main()
