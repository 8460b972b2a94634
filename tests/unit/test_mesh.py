"""Mesh assembly edge cases: high contact ratio, the cracked tooth's index, angle gear, tip interference."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from itvms.config import load_config
from itvms.crack import CrackWarning
from itvms.errors import CrackError, GeometryError
from itvms.mesh import mesh_stiffness
from itvms.stiffness import mesh_model_for
from tests.conftest import DRY, dry_result


def test_high_contact_ratio_regions_are_two_and_three_pairs():
    res = dry_result(
        "gear.z1=60",
        "gear.z2=80",
        "gear.pressure_angle_deg=14",
        "gear.bore_radius_mm=40",
        "gear.bore_radius2_mm=60",
        "model.points_per_mesh=32",
        "crack.angle_deg=60",
    )
    c = res.cracked
    assert 2.0 < c.contact_ratio < 3.0
    single, double = c.region_masks()
    assert single.any() and double.any()
    assert set(np.unique(c.n_contact[single])) == {2} and set(np.unique(c.n_contact[double])) == {3}
    s = res.summary()
    assert math.isfinite(s["cracked"]["single_region_mean_N_per_m"]) and s["max_reduction_single_pct"] > 0


def test_crack_tooth_index_shifts_the_cracked_interval():
    a = dry_result("crack.type=surface").cracked
    b = dry_result("crack.type=surface", "crack.tooth=3").cracked
    P = a.angle.size // 16  # points per mesh period (z1 = 16)
    np.testing.assert_allclose(np.roll(a.k, 3 * P), b.k, rtol=1e-13)
    jump_a = [d["angle_rad"] for d in a.discontinuities if d["kind"] == "surface_crack"][0]
    jump_b = [d["angle_rad"] for d in b.discontinuities if d["kind"] == "surface_crack"][0]
    assert jump_b == pytest.approx(jump_a + 3 * a.mesh_period, rel=1e-12)
    assert b.crack_start == pytest.approx(3 * a.mesh_period, rel=1e-12)


def test_cracked_model_on_the_other_gear_axis_is_rejected():
    model = mesh_model_for(load_config(overrides=DRY))
    with pytest.raises(ValueError, match="angle_gear must be the gear carrying the crack"):
        mesh_stiffness(model, 16, angle_gear="wheel")


def test_pinion_tip_beyond_T2_is_interference():
    with pytest.raises(GeometryError, match="T1T2"):
        mesh_model_for(load_config(overrides=DRY + ["gear.z1=100", "gear.z2=12", "gear.bore_radius2_mm=5"]))


def test_crack_tip_in_the_bore_or_below_the_root_circle_is_rejected():
    with pytest.raises(CrackError, match="hub bore"):
        mesh_model_for(
            load_config(overrides=DRY + ["crack.angle_deg=5", "crack.depth_pct=90", "crack.location_pct=100"])
        )
    # a crack leaving the tooth (tip below the root circle, in the rim) is refused, never saturated
    with warnings.catch_warnings():
        warnings.simplefilter("error", CrackWarning)
        with pytest.raises(
            CrackError,
            match=r"leaves the tooth.*crack\.location_pct = 80.*crack\.depth_pct <= .*"
            r"crack\.angle_deg = 10.*crack\.angle_deg >= ",
        ):
            mesh_model_for(load_config(overrides=DRY + ["crack.angle_deg=10", "crack.location_pct=80"]))
