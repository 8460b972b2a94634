"""Running sweeps: results file, error cases, refusal of another spec, lock, resume after SIGKILL,
Dask LocalCluster results identical to the process pool."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from itvms.app.sweep import run_sweep
from itvms.app.sweep_spec import SweepSpecError
from itvms.app.sweep_store import SweepBusyError, SweepDir

ROOT = Path(__file__).resolve().parents[2]
# 3000 rpm: one revolution = 0.02 s, so a 0.02 s record holds one complete revolution for the TSA
FAST = {"model.lubrication": False, "model.roughness": False, "operating.speed_rpm": 3000.0}
SWEEP = {"duration_s": 0.02, "warmup_revs": 1}


def _spec(grid, **sweep):
    return {"sweep": {**SWEEP, **sweep}, "grid": grid, "set": dict(FAST)}


@pytest.fixture(scope="module")
def error_sweep(tmp_path_factory):
    """Two cases: a crack so deep and steep that it reaches the bore (CrackError), and a valid one
    (at 100 % depth a root crack stays in the tooth from about 55 deg up)."""
    out = tmp_path_factory.mktemp("sweep_err")
    spec = {
        "sweep": SWEEP,
        "grid": {"crack.angle_deg": [5.0, 60.0]},
        "set": {**FAST, "crack.depth_pct": 100.0},
    }
    return out, spec, run_sweep(spec, out, workers=1, progress=False)


def test_error_case_recorded_and_sweep_goes_on(error_sweep):
    out, _, res = error_sweep
    assert (res.n_cases, res.n_run, res.n_errors) == (2, 2, 1)
    t = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["crack.angle_deg"] for r in t] == [5.0, 60.0]
    assert t[0]["status"] == "error" and t[0]["error"].startswith(
        "CrackError: the crack tip would lie inside"
    )
    assert t[0]["fm4"] is None
    assert t[1]["status"] == "ok" and t[1]["error"] is None and t[1]["revolutions"] == 1
    assert t[1]["fm4"] > 0 and t[1]["rms"] > 0 and t[1]["kurtosis_ideal"] > 0
    # the ideal (noiseless) FM4 is undefined: its difference signal is integration residue
    assert t[1]["fm4_ideal"] is None


def test_results_schema_and_metadata(error_sweep):
    out, _, res = error_sweep
    pf = pq.read_table(out / "results.parquet")
    s = pf.schema
    for c in (
        "case_id",
        "crack.angle_deg",
        "rms",
        "kurtosis",
        "crest_factor",
        "fm0",
        "fm4",
        "na4",
        "dte_pp",
        "dte_mean",
        "mesh_h1_amp",
        "sb_h1_m1_amp",
        "sb_h1_p1_amp",
        "fm4_ideal",
        "nb4",
        "er",
        "table_sha256",
        "wall_s",
        "status",
        "error",
    ):
        assert c in s.names, c
    assert s.field("rms").metadata[b"unit"] == "m/s²".encode()
    assert b"measured" in s.field("fm4").metadata[b"signal"]
    assert b"ideal" in s.field("fm4_ideal").metadata[b"signal"]
    assert b"undefined" in s.field("fm4_ideal").metadata[b"description"]
    assert s.field("dte_pp").metadata[b"unit"] == b"m"
    assert s.field("crack.angle_deg").metadata[b"unit"] == b"deg"
    assert s.metadata[b"itvms.sweep.spec_sha256"].decode() == res.spec_sha256
    assert json.loads(s.metadata[b"itvms.sweep.spec"])["grid"] == {"crack.angle_deg": [5.0, 60.0]}
    row = pf.to_pylist()[1]
    assert (out / row["table_file"]).exists()


def test_rerun_is_a_noop_and_other_spec_refused(error_sweep):
    out, spec, _ = error_sweep
    res = run_sweep(spec, out, workers=1, progress=False)
    assert (res.n_run, res.n_skipped, res.tables_built) == (0, 2, 0)
    other = {**spec, "grid": {"crack.angle_deg": [5.0, 40.0]}}
    with pytest.raises(SweepSpecError, match="holds another sweep .* Rerun the same spec to resume"):
        run_sweep(other, out, workers=1, progress=False)


def test_lock_refuses_a_concurrent_sweep(error_sweep):
    out, spec, _ = error_sweep
    with SweepDir(out).lock():
        with pytest.raises(SweepBusyError, match=f"another sweep is running in {out}.*pid {os.getpid()}"):
            run_sweep(spec, out, workers=1, progress=False)


def test_tables_shared_across_dynamics_and_reused_from_cache(tmp_path):
    spec = _spec({"dynamics.mesh_damping_ratio": [0.05, 0.1]})
    res = run_sweep(spec, tmp_path, workers=2, progress=False)
    assert (res.tables_built, res.tables_cached) == (1, 0)
    assert len(list((tmp_path / "tables").glob("*.npz"))) == 1
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    assert rows[0]["table_sha256"] == rows[1]["table_sha256"] and rows[0]["rms"] != rows[1]["rms"]
    # a new sweep in another directory does not see the cache; the same table file is rebuilt bitwise
    res2 = run_sweep(
        _spec({"dynamics.mesh_damping_ratio": [0.07]}), tmp_path / "b", workers=1, progress=False
    )
    assert res2.tables_built == 1
    assert {p.name for p in (tmp_path / "b" / "tables").glob("*.npz")} == {
        p.name for p in (tmp_path / "tables").glob("*.npz")
    }


def test_resume_after_sigkill(tmp_path):
    """Four cases at four speeds (each its own task: cases at different speeds are not batched, so
    they finish one after the other and the kill falls between two of them)."""
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(
        "[sweep]\nduration_s = 0.02\nwarmup_revs = 1\n"
        '[grid]\n"operating.speed_rpm" = [3000.0, 3050.0, 3100.0, 3150.0]\n'
        '[set]\n"model.lubrication" = false\n"model.roughness" = false\n'
    )
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "itvms.app",
            "sweep",
            str(spec_path),
            "--out",
            str(out),
            "--workers",
            "1",
            "--no-progress",
        ],
        env=env,
        start_new_session=True,  # its own process group: the kill reaches the pool worker too
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not list((out / "cases").glob("*.json")):
            assert proc.poll() is None, "the sweep ended before the kill"
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    before = {p.name: p.read_text() for p in (out / "cases").glob("*.json")}
    assert 1 <= len(before) < 4, before.keys()
    assert not (out / "results.parquet").exists()
    res = run_sweep(spec_path, out, workers=1, progress=False)
    assert res.n_skipped == len(before) and res.n_run == 4 - len(before)
    after = {p.name: p.read_text() for p in (out / "cases").glob("*.json")}
    assert len(after) == 4
    for name, text in before.items():  # finished cases untouched: same bytes (timestamp, pid, wall)
        assert after[name] == text
    assert not list((out / "cases").glob(".*.tmp")) and not list((out / "tables").glob(".*.tmp"))
    assert pq.read_table(out / "results.parquet").num_rows == 4


@pytest.mark.slow
def test_local_cluster_results_identical_to_pool(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = _spec({"crack.depth_pct": [0.0, 40.0]})
    pool = run_sweep(spec, tmp_path / "pool", workers=2, progress=False)
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp",  # in-process workers, but a real tcp:// address as --scheduler takes
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        dask = run_sweep(spec, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert pool.spec_sha256 == dask.spec_sha256
    a, b = pool.read(), dask.read()
    assert a.schema == b.schema
    for name in a.schema.names:
        if name == "wall_s":
            continue
        assert a.column(name).to_pylist() == b.column(name).to_pylist(), name  # bitwise (== on floats)
