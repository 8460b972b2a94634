"""Integrated (lubricated + rough) stiffness: the contact-model trends of the paper, sections 3.5-3.7.

Each statement is the paper's text; the model is not tuned to any number. Contact maps are cached per
configuration, so the crack variations reuse them.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from itvms.config import load_config
from itvms.stiffness import compute_stiffness
from tests.conftest import dry_result

pytestmark = pytest.mark.slow


@functools.lru_cache(maxsize=32)
def integrated(*overrides: str):
    return compute_stiffness(load_config(overrides=list(overrides)))


def _means(res):
    s = res.summary()["cracked"]
    return (
        s["meshing_interval_mean_N_per_m"],
        s["single_region_mean_N_per_m"],
        s["double_region_mean_N_per_m"],
    )


@pytest.mark.parametrize("mode", ["series", "paper"])
def test_stiffness_rises_with_torque(mode):
    c = f"model.contact={mode}"
    lo, hi = _means(integrated(c, "operating.torque_Nm=50")), _means(integrated(c, "operating.torque_Nm=100"))
    assert all(h > l for h, l in zip(hi, lo, strict=True)), (lo, hi)
    # "the influence in the double-tooth region is significantly greater than in the single-tooth region"
    assert hi[2] - lo[2] > hi[1] - lo[1], "paper 3.6: torque influence larger in the double-tooth region"


def test_stiffness_falls_as_G_grows():
    vals = [_means(integrated(f"surface.G={g}")) for g in (1e-4, 2e-4, 4e-4)]
    for i in range(3):
        assert vals[0][i] > vals[1][i] > vals[2][i], ("paper 3.5: I-TVMS decreases with G", vals)
    assert vals[0][2] - vals[2][2] > vals[0][1] - vals[2][1], "paper 3.5: G acts more in the double region"


def test_larger_module_lower_stiffness_at_same_torque():
    def case(m):
        return integrated(
            f"gear.module_mm={m}",
            f"gear.bore_radius_mm={10 * m / 4.5}",
            f"gear.bore_radius2_mm={12 * m / 4.5}",
        )

    means = [case(m).summary()["cracked"]["meshing_interval_mean_N_per_m"] for m in (2.0, 3.0, 4.5)]
    assert means[0] > means[1] > means[2], ("paper 3.7: larger module, lower I-TVMS", means)


def test_lubrication_and_roughness_off_recovers_the_dry_model():
    dry = dry_result()
    res = compute_stiffness(load_config(overrides=["model.lubrication=false", "model.roughness=false"]))
    np.testing.assert_array_equal(res.cracked.k, dry.cracked.k)
    assert res.label == "dry"


def test_model_ordering_and_crack_effect():
    rough = integrated()
    smooth = integrated("model.roughness=false")
    dry = dry_result()
    # roughness lowers the contact stiffness of the lubricated contact (paper 3.5: real contact area
    # smaller than the nominal one)
    assert (
        rough.summary()["healthy"]["revolution_mean_N_per_m"]
        < smooth.summary()["healthy"]["revolution_mean_N_per_m"]
    )
    assert dry.summary()["healthy"]["revolution_mean_N_per_m"] != pytest.approx(
        rough.summary()["healthy"]["revolution_mean_N_per_m"], rel=1e-3
    )
    # crack lowers the I-TVMS in every model
    for r in (rough, smooth, dry):
        assert r.summary()["max_reduction_single_pct"] > 0


def test_crack_raises_partner_load_and_thins_its_film():
    """Abstract: 'combined with the healthy tooth, the crack increases the contact load ... and reduces
    the oil film thickness' -- from the load sharing, not imposed."""
    for res in (integrated(), integrated("model.roughness=false")):
        s = res.summary()
        assert s["partner_load_increase_pct_max"] > 0.5
        assert s["partner_film_change_pct_min"] < 0.0
        assert s["film"]["cracked_min_m"] < s["film"]["healthy_min_m"]


def test_roughness_is_deterministic_for_a_seed():
    from itvms.stiffness import _cached_contact_map

    a = compute_stiffness(load_config(overrides=["surface.seed=3"])).cracked.k
    _cached_contact_map.cache_clear()  # recompute the surface and the contact map from scratch
    b = compute_stiffness(load_config(overrides=["surface.seed=3"])).cracked.k
    c = compute_stiffness(load_config(overrides=["surface.seed=4"])).cracked.k
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(c - a) / a) > 1e-6


def test_series_lubricated_is_softer_than_dry_paper_stiffer():
    """Series mode: 1/k_c = 1/k_h + 1/(k_r + k_o) adds a positive compliance to every pair of the dry model
    (Johnson 1985, springs in series), so its I-TVMS lies below the dry one at every angle. Paper mode (k_c = k_r + k_o replacing k_h = 3.6e9 N/m) lies above it (Zhou et al. 2026, Figs 6-7)."""
    dry = dry_result()
    for rough in ("true", "false"):
        series = integrated("model.contact=series", f"model.roughness={rough}")
        paper = integrated("model.contact=paper", f"model.roughness={rough}")
        for curve in ("healthy", "cracked"):
            k_d, k_s, k_p = (getattr(r, curve).k for r in (dry, series, paper))
            assert np.all(k_s < k_d), (
                f"series mode ({curve}, rough={rough}) must be softer than dry everywhere"
            )
            assert np.all(k_p > k_d), (
                f"paper mode ({curve}, rough={rough}) is stiffer than dry (k_r + k_o > k_h)"
            )
        assert (
            series.summary()["healthy"]["revolution_mean_N_per_m"]
            > 0.95 * dry.summary()["healthy"]["revolution_mean_N_per_m"]
        ), (
            "series mode: the layer (k_r + k_o >= 3e9 N/m) can lower a pair by at most ~k_h/(k_h + 3e9) of its "
            "contact share; a >5 % drop of the mean means the layer compliance is double-counted"
        )
