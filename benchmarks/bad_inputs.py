"""Classify every bad command line of ``tests/faults/cases.py``: clear / traceback / silent / hang.

    PYTHONPATH=$PWD python benchmarks/bad_inputs.py [--timeout 60] [--root SRC_TREE]

Each case runs as ``python -m itvms.app ...`` in a subprocess (the tree ``--root``, default this one):
*clear* = exit 2 and one ``error:`` line on stderr without a traceback; *traceback* = a Python traceback;
*silent* = exit 0 (accepted); *hang* = still running after ``--timeout`` seconds; *other* = anything else.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.faults.badfiles import make_bad_files  # noqa: E402
from tests.faults.cases import CASES  # noqa: E402


def classify(rc: int | None, err: str) -> str:
    if rc is None:
        return "hang"
    if "Traceback" in err:
        return "traceback"
    if rc == 0:
        return "silent"
    if rc == 2 and sum("error:" in line for line in err.splitlines()) == 1:
        return "clear"
    return "other"


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--root", default=str(ROOT), help="source tree to run (PYTHONPATH)")
    ap.add_argument("-k", default="", help="only cases whose id contains this")
    args = ap.parse_args()
    env = {**os.environ, "PYTHONPATH": args.root}
    counts: Counter = Counter()
    with tempfile.TemporaryDirectory() as tmp:
        d = make_bad_files(Path(tmp))
        for cid, argv, frag in CASES:
            frag = frag.replace("{d}", "")
            if args.k not in cid:
                continue
            argv = [a.replace("{d}", str(d)) for a in argv]
            t0 = time.perf_counter()
            try:
                p = subprocess.run(
                    [sys.executable, "-m", "itvms.app", *argv],
                    capture_output=True,
                    text=True,
                    timeout=args.timeout,
                    env=env,
                    cwd=tmp,
                )
                rc, err = p.returncode, p.stderr
            except subprocess.TimeoutExpired:
                rc, err = None, ""
            verdict = classify(rc, err)
            if verdict == "clear" and frag not in err:
                verdict = "clear*"  # clear, but not the expected message
            counts[verdict] += 1
            last = err.strip().splitlines()[-1][:150] if err.strip() else ""
            print(f"{verdict:9s} {time.perf_counter() - t0:6.1f}s {cid:26s} {last}", flush=True)
    print(dict(counts), "of", sum(counts.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
