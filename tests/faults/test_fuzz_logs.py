"""Fuzzed log readers: random bytes, truncations at any byte and one-byte changes of real MCAP and
``.rrd`` recordings (healthy + cracked, with views) end in :class:`~dynamics.logs.LogError` or read
with :class:`~dynamics.logs.IncompleteLogWarning` / as the same content, never another exception."""

from __future__ import annotations

import functools
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from dynamics.logs import LogError, read_mcap, read_rrd, write_recording_mcap, write_recording_rrd
from tests.logs_support import two_case_recording

_FAST = settings(
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
READERS = {"mcap": read_mcap, "rrd": read_rrd}
ROOT = Path(__file__).resolve().parents[2]


@functools.cache
def _good(kind: str) -> bytes:
    d = Path(tempfile.mkdtemp(prefix="itvms-fuzzlog-"))
    rec = two_case_recording(revs=2)
    p = d / f"run.{kind}"
    (write_recording_mcap if kind == "mcap" else write_recording_rrd)(p, rec)
    return p.read_bytes()


def _read(kind: str, data: bytes, tmp_path) -> object | None:
    p = tmp_path / f"x.{kind}"
    p.write_bytes(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return READERS[kind](p)
        except LogError:
            return None


def _same(a, b) -> bool:
    ta, sa, _ = a
    tb, sb, _ = b
    if not np.array_equal(ta, tb) or sa.keys() != sb.keys():
        return False
    return all(np.array_equal(np.asarray(sa[k][1]), np.asarray(sb[k][1]), equal_nan=True) for k in sa)


@_FAST
@given(kind=st.sampled_from(sorted(READERS)), data=st.binary(max_size=2048))
@example(kind="mcap", data=b"\x89MCAP0\r\n")  # the magic and nothing else
@example(kind="rrd", data=b"RRF2")
def test_random_bytes(kind, data, tmp_path):
    assert _read(kind, data, tmp_path) is None


@_FAST
@given(kind=st.sampled_from(sorted(READERS)), cut=st.floats(0.0, 1.0, exclude_max=True))
def test_truncated_anywhere_is_refused(kind, cut, tmp_path):
    good = _good(kind)
    assert _read(kind, good[: int(cut * len(good))], tmp_path) is None, f"{kind} cut at {cut:.3f} was read"


@_FAST
@given(pos=st.floats(0.0, 1.0, exclude_max=True), byte=st.integers(0, 255))
def test_one_byte_changed_mcap(pos, byte, tmp_path):
    _one_byte_changed("mcap", pos, byte, tmp_path)


_RRD_CHILD = """
import sys, warnings
import numpy as np
import pytest
from pathlib import Path
from dynamics.logs import LogError, read_rrd
good = Path(sys.argv[1]).read_bytes()
rng = np.random.default_rng(int(sys.argv[2]))
out = Path(sys.argv[1]).with_name("x.rrd")
aborted = 0
for _ in range(int(sys.argv[3])):
    data = bytearray(good)
    data[int(rng.integers(len(good)))] = int(rng.integers(256))
    out.write_bytes(bytes(data))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            t, signals, meta = read_rrd(out)
            assert t.ndim == 1 and all(len(v[1]) == t.size for v in signals.values())
        except LogError as exc:
            assert str(out) in str(exc), exc
            aborted += "the decoder aborted" in str(exc)
print("ok", aborted)
"""


def test_one_byte_changed_rrd(tmp_path):
    """rerun-sdk's chunk decoder can abort the interpreter (a Rust panic) on a damaged chunk: the
    reader decodes in a worker process, so the abort is one LogError naming the file and the process
    that reads goes on (run in a child of the test, so that a regression cannot kill the test run)."""
    good = tmp_path / "good.rrd"
    good.write_bytes(_good("rrd"))
    r = subprocess.run(
        [sys.executable, "-c", _RRD_CHILD, str(good), "20261222", "60"],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert r.returncode == 0 and r.stdout.startswith("ok"), (r.returncode, r.stderr[-2000:])
    # how many of the damaged files made the decoder abort varies with the file's bytes (rerun writes
    # a fresh recording id and start time), so the abort path is tested on its own below


def test_decoder_abort_is_one_log_error(tmp_path, monkeypatch):
    """A worker that dies by SIGABRT mid-request (what rerun-sdk's decoder does on some damaged
    chunks) ends the read in one LogError naming the file and the signal; the next read starts a new
    worker and succeeds."""
    import signal

    from dynamics.logs import rrd_decode

    good = tmp_path / "good.rrd"
    good.write_bytes(_good("rrd"))
    real_start = rrd_decode._start

    def aborting_start():
        err = tempfile.TemporaryFile()
        code = (
            "import os, sys; sys.stdin.buffer.read(8); sys.stderr.write('panicked at decode\\n'); os.abort()"
        )
        proc = subprocess.Popen(
            [sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err
        )
        return proc, err

    rrd_decode._stop()
    monkeypatch.setattr(rrd_decode, "_start", aborting_start)
    with pytest.raises(LogError) as exc:
        read_rrd(good)
    text = str(exc.value)
    assert str(good) in text and "the decoder aborted" in text and signal.Signals.SIGABRT.name in text, text
    monkeypatch.setattr(rrd_decode, "_start", real_start)
    t, signals, _ = read_rrd(good, case="healthy")
    assert t.size > 0 and signals


def _one_byte_changed(kind, pos, byte, tmp_path):
    good = _good(kind)
    data = bytearray(good)
    data[int(pos * len(good))] = byte
    got = _read(kind, bytes(data), tmp_path)
    if got is None:
        return
    # read: a change in bytes the reader does not use (padding, a CRC it does not check, compressed
    # framing it re-synchronises on) or in a value: then the reader still returns well-formed data
    t, signals, meta = got
    assert isinstance(meta, dict) and t.ndim == 1 and all(len(v[1]) == t.size for v in signals.values())
