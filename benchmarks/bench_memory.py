"""Peak resident memory (RSS) of `itvms simulate --duration D --mcap --rrd` (healthy and cracked pair,
measurement chain, both logs), one child process per duration, into a temporary directory.

python benchmarks/bench_memory.py [--duration 3 10 ...] [--set SECTION.KEY=VALUE ...]

The peak is the child's maximum RSS (``getrusage(RUSAGE_CHILDREN).ru_maxrss``, what ``/usr/bin/time -v``
reports as "Maximum resident set size"); each duration runs in a fresh interpreter started by a
fresh helper so that the maxima are not shared. A run that streams its long arrays grows only by the
record it returns (the 51.2 kHz signals, states and dense channels of both cases), not by the
solver's steps or the 409.6 kHz internal record of the measurement chain.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _child(duration: float, sets: list[str], out: Path) -> dict:
    cmd = [sys.executable, "-m", "itvms.app", "simulate", "--duration", f"{duration:g}"]
    cmd += ["--mcap", str(out / "run.mcap"), "--rrd", str(out / "run.rrd")]
    for s in sets:
        cmd += ["--set", s]
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # KiB on Linux
    return {"duration_s": duration, "peak_rss_mib": peak_kib / 1024.0, "wall_s": wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, nargs="+", default=[1.0, 3.0], help="record lengths, s")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    ap.add_argument("--child", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child is not None:  # one measurement in this (fresh) process
        with tempfile.TemporaryDirectory(prefix="itvms-bench-mem-") as d:
            print(json.dumps(_child(args.child, args.set, Path(d))))
        return
    rows = []
    for dur in args.duration:
        cmd = [sys.executable, __file__, "--child", f"{dur:g}", *(a for s in args.set for a in ("--set", s))]
        rows.append(json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout))
    print(f"{'duration s':>10} {'peak RSS MiB':>13} {'wall s':>8}")
    for r in rows:
        print(f"{r['duration_s']:>10g} {r['peak_rss_mib']:>13.0f} {r['wall_s']:>8.1f}")
    if len(rows) > 1:
        a, b = rows[0], rows[-1]
        slope = (b["peak_rss_mib"] - a["peak_rss_mib"]) / (b["duration_s"] - a["duration_s"])
        print(f"growth {slope:.1f} MiB per simulated second")


if __name__ == "__main__":
    main()
