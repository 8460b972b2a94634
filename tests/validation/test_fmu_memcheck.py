"""Memory check: valgrind on the strict-importer harness (tests/c/fmi2_harness.c) driving the FMI 2.0
binary: initialisation, interleaved CS instances, reset, (de)serialisation with a garbage output
pointer and corrupt states, and a short Model Exchange run with events. valgrind must report no
errors and no definitely/indirectly lost bytes. Skipped when valgrind or a C compiler is missing.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from tests.fmu_harness import harness_for
from tests.fmu_support import built_fmus

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("args", [("init", 0.01, 100.0, 95.0, 1, 0.0), ("cs",), ("me", 0.002, 1e-4, 1)])
def test_valgrind_clean(args):
    if shutil.which("valgrind") is None or (shutil.which("cc") is None and shutil.which("gcc") is None):
        pytest.skip("valgrind or a C compiler not installed")
    h = harness_for(built_fmus()[2])
    r = subprocess.run(h.command(*args, valgrind=True), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (
        f"valgrind/harness {args} exit {r.returncode}:\n{r.stdout[-1000:]}\n{r.stderr[-3000:]}"
    )
    assert "ERROR SUMMARY: 0 errors" in r.stderr, r.stderr[-3000:]
    assert "definitely lost: 0 bytes" in r.stderr or "All heap blocks were freed" in r.stderr, r.stderr[
        -2000:
    ]
