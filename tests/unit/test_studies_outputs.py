"""Files written by the studies (CSV curves, PNG figure, CSV + Markdown tables) and the CLI entry point."""

from __future__ import annotations

import csv
import json
from concurrent.futures import ThreadPoolExecutor
from dataclasses import FrozenInstanceError
from types import SimpleNamespace

import numpy as np
import pytest

from itvms import studies
from itvms.app import cmd_studies as app_studies
from itvms.config import load_config
from itvms.errors import ConfigError

DRY16 = ["model.lubrication=false", "model.roughness=false", "model.points_per_mesh=16"]


@pytest.fixture(scope="module")
def cfg():
    return load_config(overrides=DRY16)


@pytest.fixture(scope="module")
def depth_run(cfg, tmp_path_factory):
    out = tmp_path_factory.mktemp("depth")
    with ThreadPoolExecutor(max_workers=2) as ex:
        res = app_studies.run_study("depth", cfg, out, executor=ex)
    return res, out


def _csv_rows(path):
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.reader(fh))


def test_study_result_is_frozen_and_complete(depth_run):
    res, _ = depth_run
    assert res.name == "depth" and res.model == "dry"
    assert len(res.cases) == 6 and set(res.curves) == {c.key for c in res.cases}
    assert set(res.tables) == {"reduction", "sensitivity"}
    with pytest.raises(FrozenInstanceError):
        res.name = "x"


def test_curves_csv_parses_and_matches_the_result(depth_run, cfg):
    res, out = depth_run
    path = out / "depth_curves.csv"
    header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
    assert header[0] == "angle_deg"
    assert header[1:] == [f"{c.key}:{kind}" for c in res.cases for kind in ("healthy", "cracked")]
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    n = cfg.model.points_per_mesh * cfg.gear.z1
    assert data.shape == (n, 1 + 2 * len(res.cases))
    np.testing.assert_allclose(data[:, 0], np.arange(n) * 360.0 / n, atol=1e-8)
    cv = res.curves["surface:depth=50%"]
    j = header.index("surface:depth=50%:cracked")
    np.testing.assert_allclose(data[:, j], cv.k_cracked, rtol=1e-9)  # written with 10 significant digits
    assert np.all((data[:, 1:] > 1e7) & (data[:, 1:] < 1e10))  # N/m, not 1e8 N/m


def test_table_csvs_have_the_paper_columns(depth_run):
    res, out = depth_run
    rows = _csv_rows(out / "depth_reduction.csv")
    assert tuple(rows[0]) == studies.REDUCTION_COLUMNS
    assert len(rows) == 1 + len(res.cases)
    col = rows[0].index("max_reduction_single_pct")
    assert [float(r[col]) for r in rows[1:]] == pytest.approx(
        res.tables["reduction"].column("max_reduction_single_pct"), rel=1e-12
    )
    rows = _csv_rows(out / "depth_sensitivity.csv")
    assert tuple(rows[0]) == studies.SENSITIVITY_COLUMNS  # the paper's Tables 5-6 (parameter, low, high, ...)
    assert [r[1] for r in rows[1:]] == ["root", "surface"]
    assert all(float(r[2]) == 30.0 and float(r[3]) == 50.0 for r in rows[1:])


def test_markdown_tables(depth_run):
    _, out = depth_run
    md = (out / "depth_tables.md").read_text(encoding="utf-8")
    assert "| study | crack_type | case | value | max_reduction_single_pct |" in md
    assert "| parameter | crack_type | low | high | single_mean_pct |" in md
    table_lines = [ln for ln in md.splitlines() if ln.startswith("|")]
    widths = {ln.count("|") for ln in table_lines}
    assert widths == {len(studies.REDUCTION_COLUMNS) + 1, len(studies.SENSITIVITY_COLUMNS) + 1}


def test_png_figure(depth_run):
    import matplotlib.image as mpimg

    _, out = depth_run
    path = out / "depth.png"
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = mpimg.imread(path)
    assert img.shape[0] > 400 and img.shape[1] > 400
    # not blank: lines of several colours were drawn
    assert np.unique(img.reshape(-1, img.shape[2])[:, :3], axis=0).shape[0] > 20


def test_path_study_writes_the_comparison_and_no_sensitivity(cfg, tmp_path):
    with ThreadPoolExecutor(max_workers=2) as ex:
        res = app_studies.run_study("path", cfg, tmp_path, executor=ex)
    assert "sensitivity" not in res.tables and not (tmp_path / "path_sensitivity.csv").exists()
    rows = _csv_rows(tmp_path / "path_comparison.csv")
    assert tuple(rows[0]) == studies.PATH_COLUMNS
    assert [r[0] for r in rows[1:]] == ["root", "surface"]
    for r in rows[1:]:
        assert float(r[1]) > 0.0 and float(r[4]) > 0.0 and float(r[5]) > 0.0


def test_run_cli_one_study(cfg, tmp_path, capsys):
    args = SimpleNamespace(name="angle", out=str(tmp_path), workers=1)
    assert app_studies.run_cli(args, cfg) == 0
    for f in (
        "angle_curves.csv",
        "angle.png",
        "angle_reduction.csv",
        "angle_sensitivity.csv",
        "angle_tables.md",
    ):
        assert (tmp_path / f).is_file(), f
    assert "study angle: 8 cases" in capsys.readouterr().out


def test_run_cli_unknown_study(cfg, tmp_path):
    with pytest.raises(ConfigError, match="valid names: path, depth, location, angle, G, D, torque, module"):
        app_studies.run_cli(SimpleNamespace(name="nope", out=str(tmp_path), workers=1), cfg)
    assert not any(tmp_path.iterdir())


def test_run_cli_all_with_the_default_process_pool(cfg, tmp_path):
    args = SimpleNamespace(name="all", out=str(tmp_path), workers=2)
    assert app_studies.run_cli(args, cfg) == 0
    for n in studies.STUDY_NAMES:
        assert (tmp_path / f"{n}.png").is_file() and (tmp_path / f"{n}_curves.csv").is_file()
    rows = _csv_rows(tmp_path / "sensitivity.csv")
    assert len(rows) == 1 + 2 * (len(studies.STUDY_NAMES) - 1)  # every sweep but the path, both crack types
    timing = json.loads((tmp_path / "timing.json").read_text())
    assert timing["cases"] > timing["unique_cases"] > 0
    assert "Tables 5-6" in (tmp_path / "tables.md").read_text()
