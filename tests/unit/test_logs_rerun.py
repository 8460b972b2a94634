"""Unit tests of dynamics.logs.rerun_log: values read back with rerun.chunk.RrdReader, blueprint, verify."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess

import numpy as np
import pytest

from dynamics.logs import LogError, build_blueprint, plan_views, read_rrd, write_rrd
from dynamics.logs.rerun_log import ANGLE_TIMELINE, METADATA_ENTITY
from dynamics.result import SIGNAL_CATALOGUE, signal_info


class FakeTable:
    """Duck-typed stand-in for itvms.table.StiffnessTable (docs/INTERFACES.md §1)."""

    def __init__(self, n: int = 90, loads=None):
        self.angle_rad = np.arange(n) * (2 * np.pi / n)
        base = 3e8 + 5e7 * np.cos(19 * self.angle_rad)
        self.load_N = None if loads is None else np.asarray(loads, dtype=float)
        self.k_raw = base if loads is None else np.stack([base * (1 + 1e-4 * x) for x in loads])
        self.k = self.k_raw * 0.99
        self.metadata = {"format": "itvms-stiffness-table", "format_version": 1, "angle_gear": "pinion"}

    @property
    def content_hash(self) -> str:
        return "sha256:" + hashlib.sha256(self.k.tobytes()).hexdigest()

    def save(self, path) -> None:
        np.savez(path, angle_rad=self.angle_rad, k=self.k, k_raw=self.k_raw)


def _history(n: int = 500):
    rng = np.random.default_rng(3)
    t = np.arange(n) * 2.5e-5
    sig = {
        "dte": ("m", 1e-6 * np.sin(2 * np.pi * 320 * t)),
        "mesh_force": ("N", 3000 + 100 * rng.standard_normal(n)),
        "mesh_stiffness": ("N/m", 3e8 + 1e7 * rng.standard_normal(n)),
        "dte_acceleration": ("m/s^2", 5e3 * rng.standard_normal(n)),
        "speed1": ("rad/s", 125.0 + rng.standard_normal(n)),
        "omega_custom": ("rad/s", 125.0 + rng.standard_normal(n)),
    }
    return t, sig


def _six_dof_like(n: int = 300):
    """Every signal of the 6-DOF model (docs/model/dynamics.md section 8); x1, x2, ax1, ax2 identically 0."""
    rng = np.random.default_rng(5)
    t = np.arange(n) * 2.5e-5
    units = {k: v[2] for k, v in SIGNAL_CATALOGUE.items() if not k.startswith(("speed_", "shaft_"))}
    sig = {k: (u, rng.standard_normal(n)) for k, u in units.items()}
    sig["x1"] = ("m", np.zeros(n))
    sig["x2"] = ("m", np.zeros(n))
    sig["ax1"] = ("m/s^2", np.full(n, -0.0))  # a zero force times a negative factor
    sig["ax2"] = ("m/s^2", np.full(n, -0.0))
    return t, sig


META = {"config": {"dynamics": {"dt_s": 2.5e-5}}, "table_content_hash": "sha256:ab", "name": "unit-test"}


def _chunks(path):
    from rerun.chunk import RrdReader

    out: dict[str, list] = {}
    for ch in RrdReader(str(path)).stream():
        out.setdefault(ch.entity_path, []).append(ch)
    return out


def _static_column(chunks, col):
    for ch in chunks:
        rb = ch.to_record_batch()
        if ch.is_static and col in rb.schema.names:
            return rb.column(col).to_pylist()[-1]
    raise AssertionError(f"no static {col}")


def _views(bp):
    """(tab title, view) of every view of a blueprint built by build_blueprint."""
    out = []
    for tab in bp.root_container.contents:
        if hasattr(tab, "origin"):  # a view directly in the tab container
            out.append((str(tab.name), tab))
        else:
            out += [(str(tab.name), v) for v in tab.contents]
    return out


def test_round_trip_values_units_metadata(tmp_path):
    t, sig = _history()
    sig["dte"][1][7] = np.nan
    path = write_rrd(tmp_path / "a.rrd", t, sig, META)
    assert [p.name for p in tmp_path.iterdir()] == ["a.rrd"]  # no temporary file left
    t2, sig2, meta2 = read_rrd(path)
    assert list(sig2) == list(sig)
    for k, (unit, v) in sig.items():
        assert sig2[k][0] == unit
        np.testing.assert_array_equal(sig2[k][1], v)  # float64 scalars: exact (NaN kept)
    np.testing.assert_array_equal(np.rint(t2 * 1e9), np.rint(t * 1e9))  # 1 ns time resolution
    assert meta2 == META


def test_zero_signals_are_not_logged_listed_and_restored(tmp_path):
    t, sig = _six_dof_like()
    write_rrd(tmp_path / "z.rrd", t, sig, META, case="cracked")
    chunks = _chunks(tmp_path / "z.rrd")
    logged = {e[len("/signals/") :] for e in chunks if e.startswith("/signals/")}
    assert logged == set(sig) - {"x1", "x2", "ax1", "ax2"}
    doc = _static_column(chunks[METADATA_ENTITY], "TextDocument:text")[0]
    zero_part = doc.split("## Signals not logged (identically zero)")[1].split("##")[0]
    assert (
        zero_part.split()
        == (
            "* `ax1` [m/s^2]: -0.0 at every sample * `ax2` [m/s^2]: -0.0 at every sample "
            "* `x1` [m]: 0.0 at every sample * `x2` [m]: 0.0 at every sample"
        ).split()
    )
    t2, sig2, _ = read_rrd(tmp_path / "z.rrd")
    assert list(sig2) == list(sig)
    for k, (_, v) in sig.items():
        assert sig2[k][1].tobytes() == v.tobytes(), k  # bit-exact, the sign of -0.0 included


def test_blueprint_one_unit_per_view_dte_alone_distinct_colours():
    t, sig = _six_dof_like()
    units = {k: u for k, (u, _) in sig.items() if k not in ("x1", "x2", "ax1", "ax2")}
    sections = plan_views(units)
    bp = build_blueprint(sections, has_table=True)
    series_views = [(tab, v) for tab, v in _views(bp) if v.origin == "/signals"]
    seen = set()
    for _, view in series_views:
        names = [c[len("/signals/") :] for c in view.contents]
        view_units = {units[n] for n in names}
        assert len(view_units) == 1, (view.name, view_units)
        assert str(view.name).endswith(f"[{view_units.pop()}]")
        seen.update(names)
    assert seen == set(units)  # every logged signal is in exactly one view
    assert sum(len(v.contents) for _, v in series_views) == len(units)
    (dte_view,) = [v for _, v in series_views if "/signals/dte" in v.contents]
    assert dte_view.contents == ["/signals/dte"] and str(dte_view.name) == "DTE [m]"
    (acc_view,) = [v for _, v in series_views if "/signals/dte_acceleration" in v.contents]
    assert acc_view.contents == ["/signals/dte_acceleration"]
    colors = [s.color for sec in sections for v in sec.views for s in v.series]
    assert len(set(colors)) == len(colors)  # 14 series, 24 palette colours: all distinct
    assert [str(tab.name) for tab in bp.root_container.contents] == [
        "Mesh",
        "Vibration",
        "Rotation",
        "Stiffness table",
        "Run metadata",
    ]


def test_metadata_view_shows_exactly_one_document_and_table_has_its_own_views(tmp_path):
    t, sig = _history(50)
    write_rrd(tmp_path / "a.rrd", t, sig, META, table=FakeTable(), case="healthy")
    units = {k: u for k, (u, _) in sig.items()}
    bp = build_blueprint(plan_views(units), has_table=True)
    docs = [(tab, v) for tab, v in _views(bp) if type(v).__name__ == "TextDocumentView"]
    meta_views = [v for tab, v in docs if tab == "Run metadata"]
    assert len(meta_views) == 1
    (mv,) = meta_views
    assert (mv.origin, mv.contents) == (METADATA_ENTITY, "$origin")  # that one entity, no children
    # in the file: exactly one TextDocument at (or below) /run/metadata; the table info is elsewhere
    chunks = _chunks(tmp_path / "a.rrd")
    doc_entities = [
        e
        for e, chs in chunks.items()
        if any("TextDocument:text" in c.to_record_batch().schema.names for c in chs)
    ]
    assert sorted(doc_entities) == ["/run/metadata", "/table/info"]
    assert [e for e in chunks if e.startswith(METADATA_ENTITY)] == [METADATA_ENTITY]
    doc = _static_column(chunks[METADATA_ENTITY], "TextDocument:text")[0]
    assert doc.startswith("# Run `healthy`")
    assert json.loads(doc.split("```json\n")[1].split("```")[0]) == META
    (info_view,) = [v for tab, v in docs if tab == "Stiffness table"]
    assert (info_view.origin, info_view.contents) == ("/table/info", "$origin")
    (table_series,) = [v for tab, v in _views(bp) if tab == "Stiffness table" and v.origin == "/table"]
    assert ANGLE_TIMELINE in str(table_series.name)


def test_series_are_columnar_on_sim_time_with_minmax_labels_and_colours(tmp_path):
    t, sig = _history(200)
    write_rrd(tmp_path / "a.rrd", t, sig, META, recording_id="rec-1", application_id="itvms-test")
    chunks = _chunks(tmp_path / "a.rrd")
    info = signal_info({k: u for k, (u, _) in sig.items()})
    colours = []
    for name in sig:
        ent = chunks[f"/signals/{name}"]
        data = [c for c in ent if not c.is_static]
        assert sum(c.num_rows for c in data) == 200
        assert all(c.timeline_names == ["sim_time"] for c in data)
        assert _static_column(ent, "SeriesLines:names") == [info[name].label]
        assert _static_column(ent, "SeriesLines:aggregation_policy") == [5]  # MinMax
        colours.append(_static_column(ent, "SeriesLines:colors")[0])
    assert len(set(colours)) == len(colours)
    from rerun.chunk import RrdReader

    reader = RrdReader(str(tmp_path / "a.rrd"))
    (rec,) = reader.recordings()
    assert rec.application_id == "itvms-test" and rec.recording_id == "rec-1"
    (bp,) = reader.blueprints()
    titles = set()
    for ch in reader.stream(store=bp):
        rb = ch.to_record_batch()
        if "ViewBlueprint:display_name" in rb.schema.names:
            titles.update(x[0] for x in rb.column("ViewBlueprint:display_name").to_pylist())
    assert titles == {
        "DTE [m]",
        "Mesh force [N]",
        "Mesh stiffness [N/m]",
        "DTE acceleration [m/s^2]",
        "Gear speeds [rad/s]",
        "Angular speed (other) [rad/s]",
        "Run metadata",
    }


@pytest.mark.parametrize("loads", [None, [1000.0, 2000.0, 3000.0]])
def test_table_over_angle(tmp_path, loads):
    t, sig = _history(50)
    table = FakeTable(loads=loads)
    write_rrd(tmp_path / "a.rrd", t, sig, META, table=table)
    chunks = _chunks(tmp_path / "a.rrd")
    (k_chunk,) = [c for c in chunks["/table/k"] if not c.is_static]
    assert k_chunk.timeline_names == [ANGLE_TIMELINE]
    rb = k_chunk.to_record_batch()
    mdeg = np.asarray(rb.column(ANGLE_TIMELINE).to_pylist())
    np.testing.assert_array_equal(mdeg, np.rint(np.degrees(table.angle_rad) * 1000))
    k_back = np.array(rb.column("Scalars:scalars").to_pylist())  # (N, L)
    np.testing.assert_array_equal(k_back.T.reshape(np.shape(table.k)), table.k)
    info = json.loads(_static_column(chunks["/table/info"], "TextDocument:text")[0])
    assert info["content_hash"] == table.content_hash
    bars = "/table/k_bars" if loads is None else "/table/k_bars/load_0"
    assert bars in chunks
    names = _static_column(chunks["/table/k"], "SeriesLines:names")
    assert len(names) == (1 if loads is None else 3) and names[0].endswith("[N/m]")


def test_bad_input(tmp_path):
    t, sig = _history(10)
    with pytest.raises(LogError, match="strictly increasing"):
        write_rrd(tmp_path / "a.rrd", t[::-1], sig, META)
    with pytest.raises(LogError, match=r"shape \(10,\)"):
        write_rrd(tmp_path / "a.rrd", t, {"x": ("m", np.zeros(3))}, META)
    with pytest.raises(LogError, match="unknown"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, groups={"nope": ("DTE", "m", "nope")})
    with pytest.raises(LogError, match="one unit"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, groups={"mesh_force": ("DTE", "N", "F")})
    with pytest.raises(LogError, match="unit must be"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, groups={"mesh_force": ("Force", "kN", "F")})
    with pytest.raises(LogError, match="application_id"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, application_id="")
    with pytest.raises(LogError, match="case"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, case="a/b")
    with pytest.raises(LogError, match="StiffnessTable"):
        write_rrd(tmp_path / "a.rrd", t, sig, META, table=object())
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(LogError, match="existing"):
        read_rrd(tmp_path / "missing.rrd")


def test_truncated_file_is_refused(tmp_path):
    t, sig = _history(3000)
    path = write_rrd(tmp_path / "a.rrd", t, sig, META)
    data = path.read_bytes()
    for frac in (0.3, 0.9, 0.999):
        cut = tmp_path / f"cut{frac}.rrd"
        cut.write_bytes(data[: int(len(data) * frac)])
        with pytest.raises(LogError, match="incomplete|not a readable"):
            read_rrd(cut)


@pytest.mark.skipif(shutil.which("rerun") is None, reason="rerun CLI not installed")
def test_rerun_rrd_verify_passes(tmp_path):
    t, sig = _history(300)
    path = write_rrd(tmp_path / "v.rrd", t, sig, META, table=FakeTable())
    proc = subprocess.run(["rerun", "rrd", "verify", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stdout + proc.stderr
