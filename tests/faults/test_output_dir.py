"""The output directory of ``itvms run``: lock, stale-lock detection, staging and swap (fast, in-process)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from itvms.app import outdir
from itvms.errors import ConfigError


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_swap_replaces_only_on_success(tmp_path):
    out = tmp_path / "S"
    with outdir.staged_output(out) as st:
        (st / "a.txt").write_text("one")
    assert (out / "a.txt").read_text() == "one" and (out / outdir.MARKER).is_file()
    with pytest.raises(RuntimeError), outdir.staged_output(out) as st:
        (st / "a.txt").write_text("two")
        raise RuntimeError("killed midway")
    assert (out / "a.txt").read_text() == "one"  # the old complete result
    assert sorted(p.name for p in tmp_path.iterdir()) == ["S"]  # no staging, no lock left


def test_second_run_refused_while_locked(tmp_path):
    out = tmp_path / "S"
    with outdir.output_lock(out):
        with pytest.raises(outdir.OutputBusyError, match="in use by another itvms run"):
            with outdir.staged_output(out):
                pass
    assert not outdir.lock_path(out).exists()


def test_stale_lock_is_taken(tmp_path):
    out = tmp_path / "S"
    lock = outdir.lock_path(out)
    lock.write_text(json.dumps({"pid": _dead_pid(), "host": os.uname().nodename, "started": 0}))
    (tmp_path / ".S.staging.1.dead").mkdir()  # leftover of a killed run
    with outdir.staged_output(out) as st:
        (st / "x").write_text("x")
    assert (out / "x").is_file() and not lock.exists()
    assert not (tmp_path / ".S.staging.1.dead").exists()


def test_user_directory_never_replaced(tmp_path):
    out = tmp_path / "home"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    with pytest.raises(ConfigError, match="not the output of an itvms run"):
        with outdir.staged_output(out):
            pass
    assert (out / "thesis.tex").read_text() == "precious"
