"""Timing helper shared by the benchmark scripts (plain scripts: no timed assertions anywhere).

Importing it also puts the repository root on ``sys.path``, so that ``python benchmarks/bench_*.py``
can use the test fixtures (``tests.fmu_support``) without an installed ``tests`` package.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

_ROOT = str(Path(__file__).resolve().parents[1])
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)


def median_time(fn: Callable[[], Any], repeat: int) -> tuple[float, float, Any]:
    """Run ``fn`` ``repeat`` times; return (median wall s, best wall s, the last result)."""
    times, out = [], None
    for _ in range(max(1, int(repeat))):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out
