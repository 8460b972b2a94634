"""Studies: refused cases as rows, the fixed-bore module variant with its warnings, roughness ensembles."""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from types import SimpleNamespace

import numpy as np
import pytest

from itvms import studies
from itvms.app import cmd_studies as app_studies
from itvms.config import load_config
from itvms.errors import ConfigError

DRY16 = ["model.lubrication=false", "model.roughness=false", "model.points_per_mesh=16"]
#: the lubricated + rough model on a coarse grid
ROUGH = ["model.points_per_mesh=8", "ehl.nodes=65"]


@pytest.fixture(scope="module")
def cfg():
    return load_config(overrides=DRY16)


def test_refused_case_is_a_row_not_a_crash(cfg, tmp_path):
    # at 50 % depth a root crack at 30 deg reaches below the root circle (limit about 35.8 deg)
    with ThreadPoolExecutor(max_workers=1) as ex:
        res = app_studies.run_study("angle", cfg.with_(crack={"depth_pct": 50.0}), tmp_path, executor=ex)
    assert set(res.refused) == {"root:angle=30deg"}
    assert "root:angle=30deg" not in res.curves
    row = res.tables["reduction"].select(crack_type="root", value=30.0)[0]
    assert row["notes"].startswith("refused: the root crack leaves the tooth")
    assert "crack.depth_pct <= " in row["notes"] and math.isnan(row["max_reduction_single_pct"])
    ok = res.tables["reduction"].select(crack_type="root", value=45.0)[0]
    assert ok["notes"] == "" and ok["max_reduction_single_pct"] > 0
    # the sensitivity ends are the computed cases
    sens = res.tables["sensitivity"].select(crack_type="root")[0]
    assert (sens["low"], sens["high"]) == (45.0, 90.0)
    md = (tmp_path / "angle_tables.md").read_text(encoding="utf-8")
    assert "case `root:angle=30deg` refused: the root crack leaves the tooth" in md
    assert (
        "root:angle=30deg" not in (tmp_path / "angle_curves.csv").read_text(encoding="utf-8").splitlines()[0]
    )


def test_scaled_bore_variant_is_scale_invariant_and_the_module_study_is_not(cfg):
    with ThreadPoolExecutor(max_workers=1) as ex:
        scaled = studies.run_study("module_scaled_bores", cfg, ex)
        fixed = studies.run_study("module", cfg, ex)
    # the former name of the fixed-bore study is the module study itself
    assert studies.build_cases("module_fixed_bores", cfg)[0].cfg == studies.build_cases("module", cfg)[0].cfg
    # geometrically similar gears under the same torque: same stiffness (dry model, exact similarity)
    for ct in studies.CRACK_TYPES:
        k = [r["single_mean_N_per_m"] for r in scaled.tables["reduction"].select(crack_type=ct)]
        assert np.ptp(k) / k[0] < 1e-12, k
    for c in studies.build_cases("module", cfg):
        assert (c.cfg.gear.bore_radius_mm, c.cfg.gear.bore_radius2_mm) == (
            cfg.gear.bore_radius_mm,
            cfg.gear.bore_radius2_mm,
        )
    rows = fixed.tables["reduction"].select(crack_type="root")
    assert rows[0]["single_mean_N_per_m"] > rows[-1]["single_mean_N_per_m"] * 1.2
    # h_f = r_f / r_int = 1.35 at m = 2 mm is outside the foundation fit: recorded, not hidden
    assert "FoundationRangeWarning" in rows[0]["notes"] and "h_f = r_f/r_int = 1.350" in rows[0]["notes"]
    assert all("FoundationRangeWarning" not in r["notes"] for r in scaled.tables["reduction"].records())


def test_fixed_bores_flag_selects_the_variant_and_only_for_module(cfg, tmp_path):
    ns = SimpleNamespace(name="depth", out=str(tmp_path), workers=1, ensemble=None, fixed_bores=True)
    with pytest.raises(ConfigError, match="--fixed-bores applies to the module study only"):
        app_studies.run_cli(ns, cfg)
    assert "module_fixed_bores" in studies.STUDIES and "module_fixed_bores" not in studies.STUDY_NAMES
    assert "module_scaled_bores" in studies.STUDIES and "module_scaled_bores" not in studies.STUDY_NAMES


def test_ensemble_study_reports_bands(tmp_path):
    base = load_config(overrides=ROUGH)
    with ThreadPoolExecutor(max_workers=1) as ex:
        res = app_studies.run_study("G", base, tmp_path, executor=ex, ensemble=2)
        one = studies.run_study("G", base.with_(surface={"seed": 1}), ex)
    assert res.seeds == (0, 1)
    tab = res.tables["reduction"]
    assert tab.columns[-len(studies.BAND_COLUMNS) :] == studies.BAND_COLUMNS
    for c in res.cases:
        r = tab.select(crack_type=c.crack_type, case=c.label)[0]
        per = [cv.region_stats()["max_reduction_single_pct"] for cv in res.realisations[c.key]]
        assert r["n_realisations"] == 2
        assert r["max_reduction_single_pct"] == pytest.approx(np.mean(per), rel=1e-14)
        assert (
            r["max_reduction_single_pct_p05"]
            <= r["max_reduction_single_pct"]
            <= r["max_reduction_single_pct_p95"]
        )
        # realisation 1 is the single-surface study at seed 1
        np.testing.assert_array_equal(res.realisations[c.key][1].k_cracked, one.curves[c.key].k_cracked)
        np.testing.assert_allclose(
            res.curves[c.key].k_cracked, np.mean([x.k_cracked for x in res.realisations[c.key]], axis=0)
        )
    md = (tmp_path / "G_tables.md").read_text(encoding="utf-8")
    assert "Ensemble of 2 roughness realisations" in md and "max_reduction_single_pct_p95" in md
