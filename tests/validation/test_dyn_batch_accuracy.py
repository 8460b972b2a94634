"""A batch (dynamics.batch.simulate_batch) gives the one-at-a-time results within the solver tolerance.

Four cases of a crack-depth series (dry baseline pair, root or surface crack 0-60 %, 3000 rpm; the
surface series mixes the healthy table's angle grid with the cracked tables' finer one) integrated as one
batch and one at a time with DOP853 at rtol 1e-6, both compared with one-at-a-time runs at rtol 1e-10
(the reference). Criterion from the error control of DOP853 (Hairer, Norsett & Wanner 1993, *Solving
ODEs I*, section II.4, eq. 4.11: the step is accepted when the RMS over the components of
err_i / (atol + rtol |y_i|) is <= 1): over a batch of B cases the RMS runs over B times the components,
so one case's local error may grow to sqrt(B) times that of its single run. The batch error against
the reference may therefore reach sqrt(B) times the largest single-run error, not more. The measured
indicators (seeded background) of batch and single runs must agree within the measurement's own
reproducibility: the spread of each indicator over three other background seeds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.acquisition import SensorChain
from dynamics.batch import simulate_batch
from dynamics.integrate import simulate
from itvms.config import load_config
from itvms.pipeline.simulation import params_for
from itvms.stiffness import build_table

pytestmark = pytest.mark.slow
DEPTHS = (0.0, 20.0, 40.0, 60.0)
RUN = {"duration_s": 0.04, "warmup_revs": 1.0, "rate_hz": 51200.0}
SOURCE = "DOP853 error norm, Hairer, Norsett & Wanner 1993, section II.4 eq. 4.11"


@pytest.fixture(scope="module", params=["root", "surface"])
def runs(request):
    """Batch, single and reference runs of the series; ``surface``: the healthy table (1024 angles)
    batched with the finer surface-crack tables (each case on its own grid)."""
    cfgs = [
        load_config(
            overrides=[
                "model.lubrication=false",
                "model.roughness=false",
                "operating.speed_rpm=3000",
                f"crack.type={request.param}",
                f"crack.depth_pct={d}",
            ]
        )
        for d in DEPTHS
    ]
    tables = [build_table(c) for c in cfgs]
    params = [params_for(t, c) for t, c in zip(tables, cfgs, strict=True)]
    batch = simulate_batch(tables, params, **RUN)
    single = [simulate(t, p, **RUN) for t, p in zip(tables, params, strict=True)]
    ref = [
        simulate(t, p, **RUN, rtol=1e-10, atol=1e-16, sensor=None)
        for t, p in zip(tables, params, strict=True)
    ]
    return batch, single, ref


def _err(x, ref) -> float:
    return float(np.max(np.abs(np.asarray(x) - ref)) / np.ptp(ref))


@pytest.mark.parametrize("signal", ["dte", "ay1"])
def test_batch_is_as_accurate_as_single_runs(runs, signal):
    batch, single, ref = runs
    assert all(r.info["batch"] == len(DEPTHS) for r in batch), "the cases were not batched"
    e_single = max(_err(s[signal], r[signal]) for s, r in zip(single, ref, strict=True))
    e_batch = max(_err(b[signal], r[signal]) for b, r in zip(batch, ref, strict=True))
    bound = math.sqrt(len(DEPTHS)) * e_single
    assert e_batch <= bound, (
        f"{signal}: batch error {e_batch:.2e} of p-p vs the rtol 1e-10 reference exceeds sqrt(B) x the "
        f"single-run error {e_single:.2e} = {bound:.2e} ({SOURCE})"
    )


def test_measured_indicators_within_the_measurement_reproducibility(runs):
    batch, single, _ = runs
    chain = SensorChain()
    for b, s, depth in zip(batch, single, DEPTHS, strict=True):
        key = f"depth{depth}"
        ib, is_ = b.report(chain, key).indicators, s.report(chain, key).indicators
        seeds = [s.report(chain, f"{key}-seed{k}").indicators for k in range(3)]
        for name in ("rms", "kurtosis", "crest_factor", "peak_to_peak"):
            if name not in ib:
                continue
            spread = max(x[name] for x in seeds) - min(x[name] for x in seeds)
            assert abs(ib[name] - is_[name]) <= spread, (
                f"depth {depth} %: measured {name} batch {ib[name]:.6g} vs single {is_[name]:.6g} differ by "
                f"more than its spread over background seeds ({spread:.3g})"
            )
