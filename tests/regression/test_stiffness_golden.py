"""Golden dry mesh-stiffness curves and summaries (healthy, root crack, surface crack).

Regenerate after an intended change of the model with:

    python -m tests.regression.test_stiffness_golden --regenerate
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).parent / "golden" / "stiffness_dry_v1.json"
CASES = {
    "root": ["crack.type=root"],
    "surface": ["crack.type=surface"],
    "root_parabolic_wheel": ["crack.type=root", "crack.path=parabolic", "crack.gear=wheel"],
}
DRY = ["model.lubrication=false", "model.roughness=false", "model.points_per_mesh=16"]


def compute() -> dict:
    from itvms.config import load_config
    from itvms.stiffness import compute_stiffness

    out = {}
    for name, ov in CASES.items():
        res = compute_stiffness(load_config(overrides=DRY + ov))
        out[name] = {
            "summary": res.summary(),
            "k_healthy": res.healthy.k.tolist(),
            "k_cracked": res.cracked.k.tolist(),
        }
    return out


def _flat(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _flat(v, f"{prefix}{k}.")
        elif isinstance(v, int | float) and not isinstance(v, bool):
            yield f"{prefix}{k}", float(v)


@pytest.mark.parametrize("case", list(CASES))
def test_matches_golden(case):
    golden = json.loads(GOLDEN.read_text())[case]
    now = compute_single(case)
    # 1e-10: the computation is deterministic; only floating-point summation order may differ
    np.testing.assert_allclose(
        now["k_cracked"], golden["k_cracked"], rtol=1e-10, err_msg=f"{case}: cracked curve"
    )
    np.testing.assert_allclose(
        now["k_healthy"], golden["k_healthy"], rtol=1e-10, err_msg=f"{case}: healthy curve"
    )
    g = dict(_flat(golden["summary"]))
    for key, val in _flat(now["summary"]):
        assert val == pytest.approx(g[key], rel=1e-10, abs=1e-12), f"{case}: summary {key}"


def compute_single(case):
    from itvms.config import load_config
    from itvms.stiffness import compute_stiffness

    res = compute_stiffness(load_config(overrides=DRY + CASES[case]))
    return {"summary": res.summary(), "k_healthy": res.healthy.k, "k_cracked": res.cracked.k}


if __name__ == "__main__":
    if "--regenerate" not in sys.argv:
        sys.exit("usage: python -m tests.regression.test_stiffness_golden --regenerate")
    GOLDEN.write_text(json.dumps(compute(), indent=1))
    print(f"wrote {GOLDEN}")
