"""Unit tests of dynamics.logs.mcap_log: round trip, schema, robustness (close on error, kill, truncation)."""

from __future__ import annotations

import hashlib
import io
import json
import os
import signal
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from dynamics.logs import (
    IncompleteLogWarning,
    LogError,
    McapLogger,
    incomplete_path,
    read_mcap,
    read_mcap_records,
    read_mcap_table_npz,
    recover_mcap,
    write_mcap,
)
from dynamics.logs.mcap_log import _sigint_deferred


class FakeTable:
    """Duck-typed stand-in for itvms.table.StiffnessTable (docs/INTERFACES.md §1)."""

    def __init__(self, n: int = 90):
        self.angle_rad = np.arange(n) * (2 * np.pi / n)
        self.k_raw = 3e8 + 5e7 * np.cos(19 * self.angle_rad)
        self.k = self.k_raw.copy()
        self.load_N = None
        self.metadata = {"format": "itvms-stiffness-table", "format_version": 1, "angle_gear": "pinion"}

    @property
    def content_hash(self) -> str:
        h = hashlib.sha256(self.k.tobytes() + json.dumps(self.metadata, sort_keys=True).encode())
        return "sha256:" + h.hexdigest()

    def save(self, path) -> None:
        np.savez(
            path,
            angle_rad=self.angle_rad,
            k=self.k,
            k_raw=self.k_raw,
            metadata=np.array(json.dumps(self.metadata)),
        )


def _history(n: int = 200, seed: int = 1):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 2.5e-5
    sig = {
        "dte": ("m", 1e-6 * np.sin(2 * np.pi * 320 * t) + 1e-8 * rng.standard_normal(n)),
        "mesh_force": ("N", 3000 + 100 * rng.standard_normal(n)),
        "k_mesh": ("N/m", 3e8 + 1e7 * rng.standard_normal(n)),
        "acc_pinion": ("m/s^2", rng.standard_normal(n)),
    }
    return t, sig


META = {
    "config": {"dynamics": {"dt_s": 2.5e-5, "n": 3}, "name": "baseline"},
    "table_content_hash": "sha256:ab",
}


def _assert_same(sig_a, sig_b):
    assert list(sig_a) == list(sig_b)
    for k in sig_a:
        assert sig_a[k][0] == sig_b[k][0], k
        np.testing.assert_array_equal(sig_a[k][1], sig_b[k][1], err_msg=k)  # NaN == NaN here


def test_round_trip_exact(tmp_path):
    t, sig = _history()
    sig["dte"][1][[3, 4]] = [np.nan, np.inf]
    sig["mesh_force"][1][10] = -np.inf
    write_mcap(tmp_path / "a.mcap", t, sig, META)
    t2, sig2, meta2 = read_mcap(tmp_path / "a.mcap")
    assert t2.tobytes() == t.tobytes()
    _assert_same(sig, sig2)
    assert (
        np.isposinf(sig2["dte"][1][4])
        and np.isnan(sig2["dte"][1][3])
        and np.isneginf(sig2["mesh_force"][1][10])
    )
    assert meta2 == META


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    values=hnp.arrays(
        np.float64, st.integers(1, 30), elements=st.floats(allow_nan=True, allow_infinity=True)
    ),
    dt=st.floats(1e-9, 1e3),
)
def test_round_trip_any_float(tmp_path, values, dt):
    t = np.arange(values.size) * dt
    if values.size > 1 and not np.all(np.diff(t) > 0):
        return
    write_mcap(tmp_path / "h.mcap", t, {"x": ("1", values)})
    t2, sig2, _ = read_mcap(tmp_path / "h.mcap")
    assert t2.tobytes() == t.tobytes()
    got = sig2["x"][1]
    fin = np.isfinite(values)
    assert got[fin].tobytes() == values[fin].tobytes()  # bit-exact, including -0.0
    np.testing.assert_array_equal(got[~fin], values[~fin])


def test_medium_round_trip(tmp_path):
    t, sig = _history(20_000)
    write_mcap(tmp_path / "m.mcap", t, sig, META, chunk_size=64 * 1024)
    t2, sig2, _ = read_mcap(tmp_path / "m.mcap")
    assert np.array_equal(t, t2)
    _assert_same(sig, sig2)


def _assert_foxglove_parsable(schema: dict, path: str = "") -> None:
    """Mirror of the subset Foxglove's parseJsonSchema (mcap-support) accepts: one type string per field."""
    assert schema["type"] == "object", path
    for name, field in schema["properties"].items():
        assert isinstance(field.get("type"), str), f"{path}{name}: union/missing type is rejected by Foxglove"
        assert field["type"] in ("boolean", "string", "number", "integer", "object", "array"), name
        if field["type"] == "object":
            _assert_foxglove_parsable(field, f"{path}{name}.")


def test_messages_are_valid_json_with_units_and_ns_times(tmp_path):
    from mcap.reader import make_reader

    t, sig = _history(20)
    sig["dte"][1][2] = np.nan
    write_mcap(tmp_path / "a.mcap", t, sig, META)

    def _no_constants(name):
        raise AssertionError(f"invalid JSON constant {name}")

    with open(tmp_path / "a.mcap", "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        (chan,) = summary.channels.values()
        schema = summary.schemas[chan.schema_id]
        assert chan.topic == "/sim/state" and chan.message_encoding == "json"
        assert schema.encoding == "jsonschema" and schema.name == "itvms.State"
        props = json.loads(schema.data)["properties"]
        assert list(props) == ["t", "dte", "mesh_force", "k_mesh", "acc_pinion", "nonfinite"]
        _assert_foxglove_parsable(json.loads(schema.data))
        assert chan.metadata["unit.t"] == "s" and chan.metadata["unit.dte"] == "m"
        assert chan.metadata["unit.k_mesh"] == "N/m" and chan.metadata["unit.acc_pinion"] == "m/s^2"
        msgs = list(reader.iter_messages())
        assert summary.statistics.message_count == 20
        assert any(ci.compression == "zstd" for ci in summary.chunk_indexes)
    for i, (_, _, m) in enumerate(msgs):
        assert m.log_time == m.publish_time == round(t[i] * 1e9)
        assert m.sequence == i
        body = json.loads(m.data, parse_constant=_no_constants)
        assert body["t"] == t[i]
    assert "dte" not in json.loads(msgs[2][2].data)  # absent: the schema requires only "t"
    assert json.loads(msgs[2][2].data)["nonfinite"] == {"dte": "nan"}
    assert json.loads(schema.data)["required"] == ["t"]


def test_streaming_equals_one_shot(tmp_path):
    t, sig = _history(300)
    units = {k: u for k, (u, _) in sig.items()}
    with McapLogger(tmp_path / "s.mcap", units, META, chunk_size=4096) as log:
        log.write(t[0], {k: v[0] for k, (_, v) in sig.items()})
        log.write_block(t[1:100], {k: v[1:100] for k, (_, v) in sig.items()})
        log.write_block(t[100:], {k: (u, v[100:]) for k, (u, v) in sig.items()})
        assert log.n_samples == 300
    assert log.closed
    t2, sig2, meta2 = read_mcap(tmp_path / "s.mcap")
    assert np.array_equal(t, t2)
    _assert_same(sig, sig2)
    assert meta2 == META
    status = read_mcap_records(tmp_path / "s.mcap")["itvms.status"]
    assert status["status"] == "complete" and status["n_samples"] == "300"


def test_table_attachment_and_record(tmp_path):
    t, sig = _history(10)
    table = FakeTable()
    write_mcap(tmp_path / "a.mcap", t, sig, META, table=table)
    data = read_mcap_table_npz(tmp_path / "a.mcap")
    z = np.load(io.BytesIO(data), allow_pickle=False)
    np.testing.assert_array_equal(z["k"], table.k)
    rec = read_mcap_records(tmp_path / "a.mcap")["itvms.table"]
    assert rec["content_hash"] == table.content_hash
    assert json.loads(rec["metadata"]) == table.metadata
    write_mcap(tmp_path / "b.mcap", t, sig, META)
    assert read_mcap_table_npz(tmp_path / "b.mcap") is None


@pytest.mark.parametrize(
    ("exc", "status"), [(RuntimeError("solver blew up"), "error"), (KeyboardInterrupt(), "interrupted")]
)
def test_file_finished_when_simulation_raises(tmp_path, exc, status):
    t, sig = _history(50)
    units = {k: u for k, (u, _) in sig.items()}
    write_mcap(tmp_path / "e.mcap", t, sig, {"previous": True})
    with pytest.raises(type(exc)), McapLogger(tmp_path / "e.mcap", units, META) as log:
        log.write_block(t[:20], {k: v[:20] for k, (_, v) in sig.items()})
        raise exc
    assert log.written_path == incomplete_path(tmp_path / "e.mcap") == tmp_path / "e.incomplete.mcap"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.incomplete.mcap", "e.layout.json", "e.mcap"]
    assert read_mcap(tmp_path / "e.mcap")[2] == {"previous": True}  # the previous file is intact
    with pytest.raises(LogError, match=f"itvms.status is '{status}'.*20 samples"):
        read_mcap(log.written_path)
    with pytest.warns(IncompleteLogWarning, match=status):
        t2, sig2, _ = read_mcap(log.written_path, allow_incomplete=True)
    assert np.array_equal(t2, t[:20])
    rec = read_mcap_records(log.written_path)["itvms.status"]
    assert rec["status"] == status and rec["n_samples"] == "20"


def test_sigint_is_deferred_to_the_end_of_a_batch():
    # a process started in the background may inherit SIGINT ignored: install Python's usual handler
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        done = []
        with pytest.raises(KeyboardInterrupt), _sigint_deferred():
            signal.raise_signal(signal.SIGINT)
            done.append("after signal")  # still runs: the interrupt waits for the end of the block
        assert done == ["after signal"]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, previous)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"t": np.array([0.0, 1.0, 1.0])}, "strictly increasing"),
        ({"t": np.array([-1.0, 0.0, 1.0])}, ">= 0"),
        ({"t": np.array([0.0, np.nan, 1.0])}, "finite"),
        ({"t": np.zeros((3, 1))}, "1-D"),
        ({"signals": {"x": ("m", np.zeros(2))}}, r"shape \(3,\)"),
        ({"signals": {"bad name": ("m", np.zeros(3))}}, "signal name"),
        ({"signals": {"t": ("s", np.zeros(3))}}, "signal name"),
        ({"signals": {"x": np.zeros(3)}}, "unit, values"),
        ({"signals": {}}, "at least one"),
        ({"metadata": {"x": float("nan")}}, "finite numbers"),
        ({"metadata": {"x": object()}}, "JSON-serialisable"),
        ({"metadata": {1: 2}}, "keys must be str"),
        ({"table": object()}, "StiffnessTable"),
    ],
)
def test_bad_input_is_rejected_before_writing(tmp_path, kwargs, match):
    args = {"t": np.arange(3.0), "signals": {"x": ("m", np.zeros(3))}, "metadata": {}, "table": None}
    args.update(kwargs)
    path = tmp_path / "bad.mcap"
    with pytest.raises(LogError, match=match):
        write_mcap(path, **args)
    assert list(tmp_path.iterdir()) == []  # neither the file nor a temporary one


def test_streaming_misuse(tmp_path):
    log = McapLogger(tmp_path / "s.mcap", {"x": "m"})
    log.write(1.0, {"x": 1.0})
    with pytest.raises(LogError, match="increase"):
        log.write(1.0, {"x": 2.0})
    with pytest.raises(LogError, match="continue after"):
        log.write_block(np.array([0.5, 2.0]), {"x": np.zeros(2)})
    with pytest.raises(LogError, match="missing"):
        log.write_block(np.array([2.0]), {"y": np.zeros(1)})
    with pytest.raises(LogError, match="unit must be 'm'"):
        log.write_block(np.array([2.0]), {"x": ("mm", np.zeros(1))})
    log.close()
    log.close()  # idempotent
    with pytest.raises(LogError, match="closed"):
        log.write(3.0, {"x": 1.0})
    with pytest.raises(LogError, match="chunk_size"):
        McapLogger(tmp_path / "c.mcap", {"x": "m"}, chunk_size=10)
    t, sig, _ = read_mcap(tmp_path / "s.mcap")
    assert t.tolist() == [1.0] and sig["x"][1].tolist() == [1.0]


def _truncate_copy(src: Path, dst: Path, size: int) -> None:
    dst.write_bytes(src.read_bytes()[:size])


def test_truncated_file_is_refused_then_recovered(tmp_path):
    t, sig = _history(2000)
    full = tmp_path / "full.mcap"
    write_mcap(full, t, sig, META, table=FakeTable(), chunk_size=8 * 1024)
    size = full.stat().st_size
    previous = -1
    for frac in (0.05, 0.3, 0.6, 0.95):
        cut = tmp_path / f"cut{frac}.mcap"
        _truncate_copy(full, cut, int(size * frac))
        with pytest.raises(LogError, match="recover_mcap"):
            read_mcap(cut)
        fixed = tmp_path / f"fixed{frac}.mcap"
        report = recover_mcap(cut, fixed)
        assert not report.source_complete and report.stopped_by
        status = read_mcap_records(fixed)["itvms.status"]["status"]
        if status != "complete":
            with pytest.raises(LogError, match="not a complete log"):
                read_mcap(fixed)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            t2, sig2, meta2 = read_mcap(fixed, allow_incomplete=True)
        assert (status != "complete") == any(issubclass(w.category, IncompleteLogWarning) for w in caught)
        n = t2.size
        assert n + 1 == report.n_messages and n >= previous  # + the table message; more file, more samples
        previous = n
        assert np.array_equal(t2, t[:n])
        _assert_same({k: (u, v[:n]) for k, (u, v) in sig.items()}, sig2)
        assert meta2 == META
        # a cut after the writer's own status record (end of the data section) keeps that record
        expected = ("recovered",) if frac <= 0.6 else ("recovered", "complete")
        assert read_mcap_records(fixed)["itvms.status"]["status"] in expected
        assert read_mcap_table_npz(fixed) is not None
    assert previous > 1000  # 95 % of the file holds most chunks
    report = recover_mcap(full, tmp_path / "again.mcap")
    assert report.source_complete and report.n_messages == 2001 and report.stopped_by == ""  # + table
    with pytest.raises(LogError, match="differ"):
        recover_mcap(full, full)


KILL_SCRIPT = textwrap.dedent(
    """
    import os, signal, sys
    import numpy as np
    from dynamics.logs import McapLogger
    path = sys.argv[1]
    log = McapLogger(path, {"x": "m", "v": "m/s"}, {"run": "killed"}, chunk_size=4096)
    for b in range(40):
        t = (np.arange(100) + 100 * b) * 1e-4
        log.write_block(t, {"x": np.sin(t), "v": np.cos(t)})
    print("wrote", flush=True)
    os.kill(os.getpid(), signal.SIGKILL)
    """
)


def test_killed_writer_loses_at_most_one_chunk(tmp_path):
    final = tmp_path / "killed.mcap"
    proc = subprocess.run(
        [sys.executable, "-c", KILL_SCRIPT, str(final)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=os.getcwd(),
    )
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    assert not final.exists()  # never appears before it is complete
    (src,) = tmp_path.glob(".killed.mcap.*.partial")
    with pytest.raises(LogError, match="no MCAP footer"):
        read_mcap(src)
    report = recover_mcap(src, tmp_path / "fixed.mcap")
    with pytest.warns(IncompleteLogWarning, match="recovered"):
        t, sig, meta = read_mcap(tmp_path / "fixed.mcap", allow_incomplete=True)
    assert meta == {"run": "killed"}
    # one message is ~100 bytes: a 4 KiB chunk holds ~40 samples, so well under 200 of 4000 are lost
    assert 3800 <= t.size < 4000 and report.n_messages == t.size
    t_ref = np.arange(4000) * 1e-4
    assert np.array_equal(t, t_ref[: t.size])
    assert np.array_equal(sig["x"][1], np.sin(t_ref[: t.size]))


def test_real_stiffness_table_round_trips_through_the_attachment(tmp_path):
    table_mod = pytest.importorskip("itvms.table")
    ang = np.arange(360) * (2 * np.pi / 360)
    table = table_mod.make_table(ang, 3e8 + 1e7 * np.cos(19 * ang), metadata={"angle_gear": "pinion"})
    t, sig = _history(10)
    write_mcap(tmp_path / "a.mcap", t, sig, META, table=table)
    (tmp_path / "back.npz").write_bytes(read_mcap_table_npz(tmp_path / "a.mcap"))
    back = table_mod.StiffnessTable.load(tmp_path / "back.npz")
    assert back.content_hash == table.content_hash
    assert read_mcap_records(tmp_path / "a.mcap")["itvms.table"]["content_hash"] == table.content_hash
