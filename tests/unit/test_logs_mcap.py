"""Unit tests of the MCAP writer/reader: round trip (CDR and JSON), the CDR bytes against an independent
decoder (mcap-ros2-support), robustness (close on error, kill, truncation, recovery)."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import textwrap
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
from dynamics.signals import signals_held
from tests.logs_support import FakeTable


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
    """Same names, units and values: exact for unscaled units, within one rounding for µm, kN, N/µm ..."""
    assert list(sig_a) == list(sig_b)
    for k in sig_a:
        assert sig_a[k][0] == sig_b[k][0], k
        a, b = sig_a[k][1], sig_b[k][1]
        np.testing.assert_array_equal(np.isfinite(a), np.isfinite(b), err_msg=k)
        np.testing.assert_array_equal(a[~np.isfinite(a)], b[~np.isfinite(b)], err_msg=k)  # NaN == NaN here
        if sig_a[k][0] in ("1", "m/s^2", "s"):
            assert a[np.isfinite(a)].tobytes() == b[np.isfinite(b)].tobytes(), k  # scale 1: bit-exact
        else:
            np.testing.assert_allclose(b[np.isfinite(b)], a[np.isfinite(a)], rtol=4.5e-16, atol=0, err_msg=k)


@pytest.mark.parametrize("encoding", ["cdr", "json"])
def test_round_trip_exact(tmp_path, encoding):
    t, sig = _history()
    sig["dte"][1][[3, 4]] = [np.nan, np.inf]
    sig["mesh_force"][1][10] = -np.inf
    write_mcap(tmp_path / "a.mcap", t, sig, META, encoding=encoding)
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
    encoding=st.sampled_from(["cdr", "json"]),
)
def test_round_trip_any_float(tmp_path, values, dt, encoding):
    t = np.arange(values.size) * dt
    if values.size > 1 and not np.all(np.diff(t) > 0):
        return
    write_mcap(tmp_path / "h.mcap", t, {"x": ("1", values)}, encoding=encoding)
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
        if field["type"] == "object" and "properties" in field:
            _assert_foxglove_parsable(field, f"{path}{name}.")
        if field["type"] == "array":
            assert isinstance(field["items"].get("type"), str), f"{path}{name}[]"


def test_cdr_messages_decode_with_an_independent_ros2_decoder(tmp_path):
    """mcap-ros2-support (the MCAP project's ROS 2 decoder) reads every message the writer encodes."""
    from mcap.reader import make_reader

    mcap_ros2 = pytest.importorskip("mcap_ros2.decoder")
    t, sig = _history(20_000)
    sig["dte"][1][2] = np.nan
    epoch = 1_700_000_000_000_000_000
    write_mcap(tmp_path / "a.mcap", t, sig, META, start_epoch_ns=epoch)
    with open(tmp_path / "a.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[mcap_ros2.DecoderFactory()])
        summary = reader.get_summary()
        assert reader.get_header().profile == "ros2"
        by_topic: dict[str, list] = {}
        for schema, chan, msg, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and chan.message_encoding == "cdr"
            by_topic.setdefault(chan.topic, []).append((msg, decoded))
    assert set(by_topic) == {"/sim/signals", "/time"}
    blocks = by_topic["/sim/signals"]
    assert len(blocks) == 10  # 0.5 s of samples in blocks of 0.05 s
    got_t = np.concatenate([d.t_s for _, d in blocks])
    assert got_t.tobytes() == t.tobytes()
    dte_um = np.concatenate([d.dte_um for _, d in blocks])
    assert np.isnan(dte_um[2])
    np.testing.assert_allclose(np.delete(dte_um, 2), np.delete(sig["dte"][1] * 1e6, 2), rtol=0, atol=0)
    for msg, d in blocks:
        assert msg.log_time == msg.publish_time == epoch + round(d.t_s[0] * 1e9)
    np.testing.assert_array_equal(
        np.concatenate([d.mesh_force_kn for _, d in blocks]), sig["mesh_force"][1] * 1e-3
    )
    (chan,) = [c for c in summary.channels.values() if c.topic == "/sim/signals"]
    fields = json.loads(chan.metadata["fields"])
    assert [(f["name"], f["field"], f["unit"], f["display_unit"]) for f in fields] == [
        ("dte", "dte_um", "m", "µm"),
        ("mesh_force", "mesh_force_kn", "N", "kN"),
        ("k_mesh", "k_mesh_n_um", "N/m", "N/µm"),
        ("acc_pinion", "acc_pinion_m_s2", "m/s^2", "m/s²"),
    ]
    assert any(ci.compression == "zstd" for ci in summary.chunk_indexes)


def test_json_encoding_schema_is_foxglove_parsable_and_messages_are_strict_json(tmp_path):
    from mcap.reader import make_reader

    def _no_constants(name):
        raise AssertionError(f"invalid JSON constant {name}")

    t, sig = _history(50)
    sig["dte"][1][2] = np.nan
    write_mcap(tmp_path / "a.mcap", t, sig, META, encoding="json")
    with open(tmp_path / "a.mcap", "rb") as f:
        for schema, chan, msg in make_reader(f).iter_messages():
            assert schema.encoding == "jsonschema" and chan.message_encoding == "json"
            _assert_foxglove_parsable(json.loads(schema.data))
            body = json.loads(msg.data, parse_constant=_no_constants)
            if chan.topic == "/sim/signals":
                assert body["dte_um"][2] is None and body["nonfinite"] == {"dte_um": [[2, "nan"]]}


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
        with pytest.raises(KeyboardInterrupt), signals_held():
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


def _topics(path) -> set[str]:
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        return {c.topic for c in make_reader(f).get_summary().channels.values()}


def test_truncated_file_is_refused_then_recovered(tmp_path):
    t, sig = _history(40_000)  # 1 s: 20 signal blocks of 0.05 s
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
        assert status == "recovered"  # the writer's status record is the last record of its data
        if "/sim/signals" not in _topics(fixed):  # cut before the channel was declared
            with pytest.raises(LogError, match="exactly one itvms-log signal channel"):
                read_mcap(fixed, allow_incomplete=True)
            continue
        with pytest.raises(LogError, match="not a complete log"):
            read_mcap(fixed)
        with pytest.warns(IncompleteLogWarning, match="recovered"):
            t2, sig2, meta2 = read_mcap(fixed, allow_incomplete=True)
        n = t2.size
        assert n >= previous and n % 2000 == 0  # whole blocks; more file, more samples
        previous = n
        assert np.array_equal(t2, t[:n])
        _assert_same({k: (u, v[:n]) for k, (u, v) in sig.items()}, sig2)
        assert meta2 == META
        assert read_mcap_table_npz(fixed) is not None  # written at the start
    assert previous >= 30_000  # 95 % of the file holds most blocks
    report = recover_mcap(full, tmp_path / "again.mcap")
    assert report.source_complete and report.stopped_by == ""
    assert read_mcap_records(tmp_path / "again.mcap")["itvms.status"]["status"] == "complete"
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
    t = (np.arange(50) + 4000) * 1e-4  # buffered: not yet a whole block of 0.05 s = 500 samples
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
    # a block (500 samples, 12 kB) is larger than a chunk (4 KiB): every full block reached the file;
    # only the 50 buffered samples are lost
    assert t.size == 4000 and report.n_messages in (15, 16)  # 8 blocks on /sim/signals, 7-8 on /time
    t_ref = np.arange(4050) * 1e-4
    assert np.array_equal(t, t_ref[: t.size])
    np.testing.assert_allclose(sig["x"][1], np.sin(t_ref[: t.size]), rtol=4.5e-16)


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
