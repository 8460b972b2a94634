"""Long records in bounded memory: the block-wise measurement chain, the dense log, the chunked log
writers and the evaluation budget give the results of the one-shot computations.

The block-wise FIR + decimation must reproduce ``scipy.signal.upfirdn`` on the whole record (the
reference nobody here wrote) to 1e-12 relative (the sums are the same products in the same order, so
the match is exact in practice); the block-wise transmission path ``scipy.signal.lfilter`` with its
state carried (``zi``), likewise.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import upfirdn

import dynamics.acquisition as acq
from dynamics.acquisition import SensorChain, decimate_blocks, filtered_stream
from dynamics.dense import DenseRecord
from dynamics.filters import SdofPath, design_antialias, sdof_path
from itvms.errors import WorkLimitError


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(b))), 1e-300))


@pytest.mark.parametrize("block", [8, 1000, 4096, 1 << 18])
@pytest.mark.parametrize("n_in", [1, 700, 20_001])
def test_block_decimation_is_upfirdn(monkeypatch, block, n_in):
    g = design_antialias(51200.0).acceleration
    M = 8
    u = np.random.default_rng(1).standard_normal(n_in)
    full = upfirdn(g, u, 1, M)
    monkeypatch.setattr(acq, "INTERNAL_BLOCK", block)
    for k0, n_out in (
        (0, full.size),
        (3, max(0, full.size - 7)),
        (full.size // 2, full.size - full.size // 2),
    ):
        got = decimate_blocks(g, M, lambda i0, i1: u[i0:i1], n_in, k0, n_out)
        ref = full[k0 : k0 + n_out]
        assert got.shape == ref.shape
        if ref.size:
            assert _rel(got, ref) <= 1e-12, "block FIR + decimation differs from scipy.signal.upfirdn"


def test_block_sdof_path_is_one_lfilter_call():
    x = np.cumsum(np.random.default_rng(2).standard_normal(50_000))
    ref = sdof_path(x, 409600.0, 3000.0, 0.05)
    path = SdofPath(409600.0, 3000.0, 0.05)
    got = np.concatenate([path(x[i : i + 777]) for i in range(0, x.size, 777)])
    assert _rel(got, ref) <= 1e-12, "sdof path in blocks (lfilter with zi) differs from one lfilter call"


def _dense(lo: float, hi: float) -> DenseRecord:
    """A smooth displacement y1(t) = 1e-6 sin(2 pi 700 t) + 1e-7 cos(2 pi 5100 t) on a step grid."""
    t = np.linspace(lo, hi, 40_001)
    w1, w2 = 2 * np.pi * 700.0, 2 * np.pi * 5100.0
    c0 = 1e-6 * np.sin(w1 * t) + 1e-7 * np.cos(w2 * t)
    c1 = 1e-6 * w1 * np.cos(w1 * t) - 1e-7 * w2 * np.sin(w2 * t)
    c2 = -1e-6 * w1**2 * np.sin(w1 * t) - 1e-7 * w2**2 * np.cos(w2 * t)
    return DenseRecord(pieces=((t, {"ay1": np.vstack([c0, c1, c2])}),), units={"ay1": "m"})


@pytest.mark.parametrize("path", ["none", "sdof"])
@pytest.mark.parametrize("lo", [-0.01, -1e-4])  # covered pre-roll / odd reflection before the span
def test_filtered_stream_in_blocks_is_the_one_shot_stream(monkeypatch, path, lo):
    src = _dense(lo, 0.25)
    chain = SensorChain(path=path)
    fs, n = 51200.0, 8000
    monkeypatch.setattr(acq, "INTERNAL_BLOCK", 1 << 30)  # one block: the one-shot computation
    ref, m, w_ref = filtered_stream(src, "ay1", fs, n, chain)
    monkeypatch.setattr(acq, "INTERNAL_BLOCK", 5000)
    got, m2, w_got = filtered_stream(src, "ay1", fs, n, chain)
    assert (m2, w_got) == (m, w_ref)
    assert (len(w_got) == 1) == (lo > -0.001)  # the reflection is warned once
    assert _rel(got, ref) <= 1e-12


def test_long_record_budget_is_refused_with_the_override_and_accepted_with_it():
    from dynamics.synthetic import baseline_like_table
    from itvms.pipeline.guards import check_simulation
    from tests.support import dyn_params

    table = baseline_like_table()
    p = dyn_params(table)
    opts = {"duration_s": 30.0, "rate_hz": 51200.0, "warmup_revs": 3.0, "rtol": 1e-6, "atol": 1e-12}
    with pytest.raises(WorkLimitError, match=r"--set dynamics\.max_nfev=100000000"):
        check_simulation(table, p, {**opts, "max_nfev": 50_000_000})
    check_simulation(table, p, {**opts, "max_nfev": 100_000_000})


def test_rrd_time_histories_sent_in_chunks_read_back_whole(tmp_path, monkeypatch):
    import dynamics.logs.rerun_writer as rw
    from dynamics.logs import read_rrd, write_rrd

    t = np.arange(5000) / 51200.0
    sig = {"dte": ("m", 1e-6 * np.sin(300 * t)), "ay1": ("m/s^2", np.cos(900 * t))}
    write_rrd(tmp_path / "one.rrd", t, sig)
    monkeypatch.setattr(rw, "SEND_BLOCK", 777)
    write_rrd(tmp_path / "chunks.rrd", t, sig)
    t1, s1, _ = read_rrd(tmp_path / "one.rrd")
    t2, s2, _ = read_rrd(tmp_path / "chunks.rrd")
    np.testing.assert_array_equal(t2, t1)
    for k in sig:
        np.testing.assert_array_equal(s2[k][1], s1[k][1])
