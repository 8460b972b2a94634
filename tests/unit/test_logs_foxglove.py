"""MCAP for Foxglove: topics per case, the layout file and its paths, the table message, schema, time base."""

from __future__ import annotations

import hashlib
import json
import re

import numpy as np
import pytest

from dynamics.logs import layout_path, read_mcap, write_mcap
from dynamics.logs.foxglove_layout import layout_paths


class FakeTable:
    """Duck-typed stand-in for itvms.table.StiffnessTable (docs/INTERFACES.md §1)."""

    def __init__(self, n: int = 72, loads=None):
        self.angle_rad = np.arange(n) * (2 * np.pi / n)
        base = 3e8 + 5e7 * np.cos(19 * self.angle_rad)
        self.load_N = None if loads is None else np.asarray(loads, dtype=float)
        self.k_raw = base if loads is None else np.stack([base * (1 + 1e-4 * x) for x in loads])
        self.k = self.k_raw * 0.99
        self.metadata = {"angle_gear": "pinion"}

    @property
    def content_hash(self) -> str:
        return "sha256:" + hashlib.sha256(self.k.tobytes()).hexdigest()

    def save(self, path) -> None:
        np.savez(path, angle_rad=self.angle_rad, k=self.k, k_raw=self.k_raw)


def _history(n: int = 100):
    rng = np.random.default_rng(7)
    t = np.arange(n) * 2.5e-5
    return t, {
        "dte": ("m", 1e-6 * rng.standard_normal(n)),
        "mesh_force": ("N", 3000 + rng.standard_normal(n)),
        "ay1": ("m/s^2", rng.standard_normal(n)),
        "ay2": ("m/s^2", rng.standard_normal(n)),
        "x1": ("m", np.zeros(n)),
        "my_signal": ("V", rng.standard_normal(n)),
    }


def _read_all(path):
    """topic -> (schema dict, metadata of the channel, list of (log_time, decoded message))."""
    from mcap.reader import make_reader

    out: dict[str, tuple[dict, dict, list]] = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, chan, msg in reader.iter_messages():
            entry = out.setdefault(chan.topic, (json.loads(schema.data), dict(chan.metadata), []))
            entry[2].append((msg.log_time, json.loads(msg.data)))
    return out


def _resolve(message, path: str):
    """Values of a Foxglove message path (the part after the topic: ``.a.b[0].c[:]``) in a message."""
    values = [message]
    for token in re.findall(r"\.[A-Za-z_][A-Za-z0-9_]*|\[[0-9:]+\]", path):
        nxt = []
        for v in values:
            if token.startswith("."):
                assert isinstance(v, dict) and token[1:] in v, f"{path}: no field {token[1:]!r}"
                nxt.append(v[token[1:]])
            elif token == "[:]":
                assert isinstance(v, list), f"{path}: {token} of a non-array"
                nxt.extend(v)
            else:
                nxt.append(v[int(token[1:-1])])
        values = nxt
    return values


@pytest.mark.parametrize("loads", [None, [1000.0, 2000.0]])
def test_layout_is_valid_and_every_path_exists_in_the_file(tmp_path, loads):
    import jsonschema

    t, sig = _history()
    sig["dte"][1][3] = np.nan
    path = write_mcap(
        tmp_path / "cracked.mcap", t, sig, {"x": 1}, table=FakeTable(loads=loads), case="cracked"
    )
    layout = json.loads(layout_path(path).read_text())
    assert layout_path(path) == tmp_path / "cracked.layout.json"
    config = layout["configById"]
    assert layout["layout"] in config and layout["layout"].startswith("Tab!")

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])

    tabs = config[layout["layout"]]["tabs"]
    placed = [pid for tab in tabs for pid in leaves(tab["layout"])]
    assert sorted(placed) == sorted(k for k in config if k.startswith("Plot!"))  # every panel placed once
    assert [tab["title"] for tab in tabs] == ["Mesh", "Vibration", "Other", "Stiffness table"]
    for pid in placed:
        cfg = config[pid]
        assert re.search(r"\[[^\]]+\]", cfg["foxglovePanelTitle"]), "unit in the title"
        units = {re.search(r"\[([^\]]+)\]$", p["label"]).group(1) for p in cfg["paths"]}
        assert len(units) == 1 and f"[{units.pop()}]" in cfg["foxglovePanelTitle"]
        colors = [p["color"] for p in cfg["paths"]]
        assert len(set(colors)) == len(colors)
    data = _read_all(path)
    assert set(data) == {"/cracked/state", "/cracked/stiffness_table"}
    refs = layout_paths(layout)
    assert "/cracked/state.dte" in refs and "/cracked/stiffness_table.angle_deg[:]" in refs
    assert "/cracked/state.x1" not in refs  # identically zero: not written, not plotted
    for ref in refs:
        topic, field = ref.split(".", 1)
        assert topic in data, ref
        schema, _, msgs = data[topic]
        assert field.split(".")[0].split("[")[0] in schema["properties"], ref
        message = next(m for _, m in msgs if "nonfinite" not in m)
        assert _resolve(message, "." + field), ref
    x = _resolve(data["/cracked/stiffness_table"][2][0][1], ".angle_deg[:]")
    y = _resolve(data["/cracked/stiffness_table"][2][0][1], ".levels[0].k[:]")
    assert len(x) == len(y) == 72
    np.testing.assert_allclose(y, np.atleast_2d(FakeTable(loads=loads).k)[0], rtol=0, atol=0)
    # every message conforms to its schema, including the one with a non-finite value
    for schema, _, msgs in data.values():
        for _, m in msgs:
            jsonschema.validate(m, schema)


def test_topics_per_case_default_from_metadata_or_sim(tmp_path):
    t, sig = _history(20)
    topics = {}
    for name, kwargs in {
        "h": {"case": "healthy"},
        "m": {"metadata": {"case": "cracked"}},
        "d": {},
    }.items():
        write_mcap(tmp_path / f"{name}.mcap", t, sig, **kwargs)
        topics[name] = set(_read_all(tmp_path / f"{name}.mcap"))
    assert topics == {"h": {"/healthy/state"}, "m": {"/cracked/state"}, "d": {"/sim/state"}}


def test_two_cases_opened_together_do_not_merge(tmp_path):
    t, sig = _history(20)
    write_mcap(tmp_path / "healthy.mcap", t, sig, case="healthy")
    write_mcap(tmp_path / "cracked.mcap", t, sig, case="cracked")
    a = _read_all(tmp_path / "healthy.mcap")
    b = _read_all(tmp_path / "cracked.mcap")
    assert set(a).isdisjoint(b)
    la = layout_paths(json.loads(layout_path(tmp_path / "healthy.mcap").read_text()))
    assert all(p.startswith("/healthy/") for p in la)


def test_start_epoch_sets_log_times_not_simulated_time(tmp_path):
    t, sig = _history(30)
    epoch = 1_700_000_000_123_456_789
    write_mcap(tmp_path / "e.mcap", t, sig, start_epoch_ns=epoch, case="c")
    data = _read_all(tmp_path / "e.mcap")
    times = [lt for lt, _ in data["/c/state"][2]]
    assert times == [epoch + round(x * 1e9) for x in t]
    assert data["/c/state"][1]["start_epoch_ns"] == str(epoch)
    t2, sig2, _ = read_mcap(tmp_path / "e.mcap")
    assert t2.tobytes() == t.tobytes()  # the payload keeps the simulated time
    write_mcap(tmp_path / "z.mcap", t, sig, case="c")
    assert [lt for lt, _ in _read_all(tmp_path / "z.mcap")["/c/state"][2]][:2] == [0, 25_000]
    with pytest.raises(ValueError, match="start_epoch_ns"):
        write_mcap(tmp_path / "bad.mcap", t, sig, start_epoch_ns=-1)


def test_read_mcap_zero_signals_restored_in_order(tmp_path):
    t, sig = _history(40)
    write_mcap(tmp_path / "a.mcap", t, sig)
    _, sig2, _ = read_mcap(tmp_path / "a.mcap")
    assert list(sig2) == list(sig)
    assert sig2["x1"] == ("m", sig2["x1"][1]) and not sig2["x1"][1].any()
    meta = _read_all(tmp_path / "a.mcap")["/sim/state"][1]
    assert json.loads(meta["zero_signals"]) == {"x1": {"unit": "m", "value": "0.0"}}
    assert "x1" not in json.loads(meta["fields"])
