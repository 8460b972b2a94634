"""A failure of the sweep's machinery is not a result (itvms.app.sweep_faults): the cases it lost get
no case file, the sweep ends with SweepIncompleteError after writing what finished, and a rerun in the
same directory completes them; physics refusals and bugs in a task stay recorded rows; a main module
that spawned workers cannot re-import (a script on stdin) is refused before any pool is made."""

from __future__ import annotations

import subprocess
import sys
import time
import types
from concurrent.futures import Future
from concurrent.futures import as_completed as cf_as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import itvms.app.sweep as sweep_mod
import itvms.app.sweep_case as sweep_case
from itvms.app.cli import main as cli_main
from itvms.app.sweep import run_sweep
from itvms.app.sweep_case import build_case_table
from itvms.app.sweep_faults import (
    POOL_FAILURES,
    SweepIncompleteError,
    dask_failures,
    is_machinery_failure,
    outcome_of,
)
from itvms.app.sweep_spec import load_spec
from itvms.errors import ConfigError, ConvergenceError, StorageError
from itvms.pool import check_main_module, process_pool, run_pool

ROOT = Path(__file__).resolve().parents[2]
FAST = {"model.lubrication": False, "model.roughness": False}
# three speeds: one shared table (the speed is not stiffness-relevant when dry), three tasks (cases
# at different speeds are not batched); 3000 rpm and up: a 0.02 s record holds a whole revolution
SPEC = {
    "sweep": {"duration_s": 0.02, "warmup_revs": 1},
    "grid": {"operating.speed_rpm": [3000.0, 3050.0, 3100.0]},
    "set": FAST,
}
CASES = load_spec(SPEC).cases
BROKEN = "A process in the process pool was terminated abruptly while the future was running or pending."


def _ids(payload) -> set[str]:
    items = payload if isinstance(payload, list) else [payload]
    return {p["case_id"] for p in items if isinstance(p, dict) and "case_id" in p}


class FakeEngine:
    """Runs each task in this process at submission; the futures of the tasks of ``fail`` (case ids,
    or ``"tables"``) raise ``exc`` instead, as the local pool's do when a worker dies."""

    name = "pool"
    failures = POOL_FAILURES

    def __init__(self, fail, exc: BaseException) -> None:
        self.fail, self.exc, self.submitted = set(fail), exc, []

    def share(self, obj):
        return obj

    def submit(self, fn, *args):
        fut: Future = Future()
        ids = _ids(args[0])
        self.submitted.append(ids)
        if ids & self.fail or (fn is build_case_table and "tables" in self.fail):
            fut.set_exception(self.exc)
            return fut
        try:
            fut.set_result(fn(*args))
        except Exception as exc:
            fut.set_exception(exc)
        return fut

    def as_completed(self, futures):
        return cf_as_completed(futures)

    def close(self) -> None:
        pass


def _fake(monkeypatch, fail, exc) -> FakeEngine:
    engine = FakeEngine(fail, exc)
    monkeypatch.setattr(sweep_mod, "_engine", lambda *a: engine)
    return engine


def _case_files(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in (out / "cases").glob("*.json")}


def test_broken_pool_writes_no_case_file_and_a_rerun_completes_only_those(tmp_path, monkeypatch):
    lost = CASES[1].case_id
    _fake(monkeypatch, {lost}, BrokenProcessPool(BROKEN))
    with pytest.raises(SweepIncompleteError) as info:
        run_sweep(SPEC, tmp_path, progress=False)
    msg = str(info.value)
    assert "1 of 3 cases did not run because the local process pool failed" in msg
    assert f"BrokenProcessPool: {BROKEN[:-1]}" in msg
    assert "the 2 finished cases are kept" in msg and "rerun the same command to resume the 1" in msg
    assert "__main__" not in msg  # tasks finished: not a pool that could not start
    assert info.value.missing == (lost,)
    before = _case_files(tmp_path)
    assert sorted(before) == sorted(f"{c.case_id}.json" for c in (CASES[0], CASES[2]))
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    assert [r["case_id"] for r in rows] == [CASES[0].case_id, CASES[2].case_id]
    assert all(r["status"] == "ok" for r in rows)
    assert info.value.result.n_run == 2 and info.value.result.n_errors == 0

    engine = _fake(monkeypatch, set(), BrokenProcessPool(BROKEN))
    res = run_sweep(SPEC, tmp_path, progress=False)
    assert (res.n_cases, res.n_run, res.n_skipped, res.n_errors) == (3, 1, 2, 0)
    assert engine.submitted == [{lost}]  # the table is cached; only the lost case ran
    after = _case_files(tmp_path)
    assert len(after) == 3 and all(after[name] == data for name, data in before.items())
    assert pq.read_table(tmp_path / "results.parquet").num_rows == 3


def test_a_pool_broken_before_any_task_names_the_main_guard(tmp_path, monkeypatch):
    _fake(monkeypatch, {"tables"}, BrokenProcessPool(BROKEN))
    with pytest.raises(SweepIncompleteError, match="3 of 3 cases did not run") as info:
        run_sweep(SPEC, tmp_path, progress=False)
    msg = str(info.value)
    assert 'if __name__ == "__main__":' in msg and "no case finished" in msg
    assert _case_files(tmp_path) == {} and not list((tmp_path / "tables").glob("*.npz"))
    # the command line prints it as one error line and exits with 2
    spec = tmp_path / "spec.toml"
    spec.write_text(
        '[sweep]\nduration_s = 0.02\nwarmup_revs = 1\n[grid]\n"operating.speed_rpm" = [3000.0]\n'
        '[set]\n"model.lubrication" = false\n"model.roughness" = false\n'
    )
    assert cli_main(["sweep", str(spec), "--out", str(tmp_path / "cli"), "--no-progress"]) == 2


@pytest.mark.parametrize(
    ("exc", "recorded"),
    [
        (ConvergenceError("solver did not converge"), True),  # an ItvmsError: a result
        (ValueError("a bug in the task"), True),  # deterministic: recorded as before
        (MemoryError(), False),  # the machine, not the case
        (BrokenProcessPool(BROKEN), False),
    ],
)
def test_which_task_failures_are_recorded(tmp_path, monkeypatch, exc, recorded):
    lost = CASES[0].case_id
    _fake(monkeypatch, {lost}, exc)
    if recorded:
        res = run_sweep(SPEC, tmp_path, progress=False)
        assert (res.n_run, res.n_errors) == (3, 1)
        row = pq.read_table(tmp_path / "results.parquet").to_pylist()[0]
        assert row["status"] == "error" and row["error"] == f"{type(exc).__name__}: {exc}"
    else:
        with pytest.raises(SweepIncompleteError, match=f"1 of 3 cases did not run .*{type(exc).__name__}"):
            run_sweep(SPEC, tmp_path, progress=False)
        assert f"{lost}.json" not in _case_files(tmp_path)


def test_a_full_disk_writing_a_case_log_is_no_result(tmp_path, monkeypatch):
    """run_case does not record a StorageError (its logs): the case gets no file, as for a broken pool."""

    def full(directory, case_id, *args):
        raise StorageError(f"cannot write {directory}/{case_id}.mcap: no space left on the device")

    monkeypatch.setattr(sweep_case, "_write_logs", full)
    _fake(monkeypatch, set(), BrokenProcessPool(BROKEN))
    spec = {**SPEC, "sweep": {**SPEC["sweep"], "logs": True}, "grid": {"operating.speed_rpm": [3000.0]}}
    with pytest.raises(SweepIncompleteError, match="1 of 1 cases did not run .*StorageError: cannot write"):
        run_sweep(spec, tmp_path, progress=False)
    assert _case_files(tmp_path) == {}


def test_machinery_classes():
    assert is_machinery_failure(BrokenProcessPool("x"), POOL_FAILURES)
    assert is_machinery_failure(OSError(28, "No space left on device"), POOL_FAILURES)
    assert not is_machinery_failure(ValueError("x"), POOL_FAILURES)
    assert not is_machinery_failure(FileNotFoundError(2, "gone"), POOL_FAILURES)
    pytest.importorskip("distributed")
    from distributed.comm.core import CommClosedError
    from distributed.scheduler import KilledWorker

    kinds = dask_failures()
    assert is_machinery_failure(KilledWorker("task", "worker", 3), kinds)
    assert is_machinery_failure(CommClosedError("lost"), kinds)


def _sleep(x: float) -> float:
    time.sleep(x)
    return x


def test_a_cancelled_dask_future_is_a_machinery_failure():
    """Its result() raises FutureCancelledError (exception() returns None): outcome_of gives it."""
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        fut = client.submit(_sleep, 1.0, pure=False)
        fut.cancel()
        deadline = time.monotonic() + 30
        while not fut.done() and time.monotonic() < deadline:
            time.sleep(0.05)
        out, exc = outcome_of(fut)
    assert out is None and type(exc).__name__ == "FutureCancelledError"
    assert is_machinery_failure(exc, dask_failures())


@pytest.mark.parametrize("path", ["<stdin>", "/nonexistent/dir/script.py"])
def test_a_main_module_workers_cannot_import_is_refused(monkeypatch, path):
    main = types.ModuleType("__main__")
    main.__file__ = path
    main.__spec__ = None
    monkeypatch.setitem(sys.modules, "__main__", main)
    with pytest.raises(ConfigError, match=r'not an existing file.*if __name__ == "__main__":.*workers=1'):
        check_main_module()
    with pytest.raises(ConfigError, match="cannot start worker processes"):
        process_pool(2)
    assert run_pool(abs, [-1, -2], workers=1) == [1, 2]  # one worker: serial, no pool
    main.__file__ = __file__  # an existing file passes, and so does no file (interactive)
    check_main_module()
    del main.__file__
    check_main_module()


def _sweep_script(out: Path) -> str:
    return (
        "from itvms.app.sweep import run_sweep\n"
        "run_sweep({'sweep': {'duration_s': 0.02, 'warmup_revs': 1}, "
        "'grid': {'operating.speed_rpm': [3000.0, 3050.0]}, "
        "'set': {'model.lubrication': False, 'model.roughness': False}}, "
        f"{str(out)!r}, workers=2, progress=False)\n"
    )


def test_a_sweep_script_on_stdin_is_refused_end_to_end(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-"],
        input=_sweep_script(out),
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert proc.returncode != 0
    assert "ConfigError: cannot start worker processes: the main module is '<stdin>'" in proc.stderr
    assert 'if __name__ == "__main__":' in proc.stderr
    assert not list(out.glob("cases/*.json")) and not (out / "results.parquet").exists()


@pytest.mark.slow
def test_a_script_without_the_main_guard_breaks_the_pool_and_says_so(tmp_path):
    out = tmp_path / "out"
    script = tmp_path / "noguard.py"
    script.write_text(_sweep_script(out).replace("workers=2", "workers=1"))
    proc = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=300
    )
    assert proc.returncode != 0
    assert "SweepIncompleteError: sweep incomplete: 2 of 2 cases did not run" in proc.stderr
    assert 'under `if __name__ == "__main__":`' in proc.stderr
    assert not list(out.glob("cases/*.json"))
    # from the file, with the guard: the same directory resumes and completes
    script.write_text(
        'if __name__ == "__main__":\n' + "".join("    " + ln + "\n" for ln in _sweep_script(out).splitlines())
    )
    proc = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert len(list(out.glob("cases/*.json"))) == 2
