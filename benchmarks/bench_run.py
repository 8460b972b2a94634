"""Wall time of the whole main job, `itvms run`, on the baseline (into a temporary directory).

python benchmarks/bench_run.py [--quick]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="short simulations (as the smoke test)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        cmd = [sys.executable, "-m", "itvms.app", "run", "--out", d] + (["--quick"] if args.quick else [])
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        print(f"itvms run{' --quick' if args.quick else ''}: {time.perf_counter() - t:.1f} s wall")


if __name__ == "__main__":
    main()
