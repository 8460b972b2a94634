"""Speed of the stiffness layer: the dry table and the integrated (lubricated + rough) revolution.

Targets: dry baseline revolution with >= 64 points per mesh period <= 0.3 s;
full lubricated + rough baseline revolution <= 3 s, on the 2-core project machine.

    python benchmarks/bench_stiffness.py [--repeat N]
"""

from __future__ import annotations

import argparse
import warnings

from _timing import median_time


def _time(fn, repeat):
    return median_time(fn, repeat)[:2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    from itvms.config import load_config
    from itvms.mesh import mesh_stiffness
    from itvms.stiffness import _cached_contact_map, build_table, compute_stiffness, mesh_model_for

    dry = load_config(overrides=["model.lubrication=false", "model.roughness=false"])

    def dry_rev():
        mesh_stiffness(mesh_model_for(dry), 64)

    def dry_table():
        build_table(dry)

    def integrated():
        _cached_contact_map.cache_clear()
        compute_stiffness(load_config())

    for name, fn, rep in (
        ("dry revolution (64 pts/mesh, cracked, incl. model build)", dry_rev, args.repeat),
        ("dry table (healthy + cracked curves, regularised table)", dry_table, args.repeat),
        (
            "lubricated + rough revolution (healthy + cracked, from scratch)",
            integrated,
            max(1, args.repeat // 2),
        ),
    ):
        med, best = _time(fn, rep)
        print(f"{name:66s} median {med * 1e3:8.1f} ms   best {best * 1e3:8.1f} ms   (n={rep})")


if __name__ == "__main__":
    main()
