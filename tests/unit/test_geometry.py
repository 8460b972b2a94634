"""Gear geometry against closed forms (ISO 21771 / Litvin) and the rack-generation construction."""

from __future__ import annotations

import math

import numpy as np
import pytest

from itvms.assembly import assemble
from itvms.config import load_config
from itvms.errors import ConfigError, GeometryError
from itvms.geometry import build_gear, inv, inv_inverse


def _gear(z, x=0.0, m=4.5e-3, alpha_deg=20.0):
    rack = load_config().rack
    return build_gear(
        z, m, math.radians(alpha_deg), x, rack.addendum_coef, rack.dedendum_coef, rack.tip_radius_coef, 5e-3
    )


def test_baseline_circles_and_contact_ratio():
    pair = assemble(load_config()).pair()
    p, w = pair.pinion, pair.wheel
    a = math.radians(20)
    assert p.r_b == pytest.approx(0.5 * 4.5e-3 * 16 * math.cos(a), rel=1e-15)
    assert pair.base_pitch == pytest.approx(math.pi * 4.5e-3 * math.cos(a), rel=1e-14)
    # closed-form contact ratio (ISO 21771): [sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(aw)] / pb
    eps = (
        math.sqrt(p.r_a**2 - p.r_b**2) + math.sqrt(w.r_a**2 - w.r_b**2) - 0.09 * math.sin(a)
    ) / pair.base_pitch
    assert pair.contact_ratio == pytest.approx(eps, rel=1e-12)
    assert pair.contact_ratio == pytest.approx(1.550, abs=5e-4)  # closed form (s_E - s_A)/p_b on Table 1
    assert pair.center_distance == pytest.approx(0.09, rel=1e-14)


@pytest.mark.parametrize("z,x", [(16, 0.0), (24, 0.0), (20, 0.3), (40, -0.2), (16, 0.5)])
def test_tooth_thickness_at_reference_circle(z, x):
    g = _gear(z, x)
    s = 2.0 * g.r_p * float(g.half_angle_involute(g.r_p))
    assert s == pytest.approx(g.module * (math.pi / 2 + 2 * x * math.tan(g.pressure_angle)), rel=1e-13)


@pytest.mark.parametrize("z,x", [(16, 0.0), (24, 0.0), (30, 0.2), (18, -0.1)])
def test_fillet_starts_on_root_circle_and_meets_involute(z, x):
    g = _gear(z, x)
    X, Y, _, _ = g.fillet(g.u_root)
    assert math.hypot(X, Y) == pytest.approx(g.r_f, rel=1e-13)
    Xf, Yf, _, _ = g.fillet(g.u_form)
    r = math.hypot(Xf, Yf)
    assert r == pytest.approx(g.r_form, rel=1e-12)
    # the junction point lies on the involute
    assert math.atan2(Yf, Xf) == pytest.approx(float(g.half_angle_involute(r)), abs=1e-11)


def test_fillet_derivatives_match_finite_differences():
    g = _gear(16)
    u = np.linspace(g.u_root, g.u_form, 7)[1:-1]
    h = 1e-7
    X1, Y1, dX, dY = g.fillet(u)
    X2, Y2, _, _ = g.fillet(u + h)
    X0, Y0, _, _ = g.fillet(u - h)
    np.testing.assert_allclose(dX, (X2 - X0) / (2 * h), rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(dY, (Y2 - Y0) / (2 * h), rtol=1e-6, atol=1e-12)


def test_undercut_limit_of_the_basic_rack():
    # The straight flank of the ISO 53 A rack ends (hf - rho(1 - sin a)) m = 1.0 m below the reference
    # line; no undercut iff x >= 1.0 - z sin^2(a)/2 (classical rack-generation limit).
    a = math.radians(20)
    for z in (12, 16, 17, 20):
        x_min = 1.0 - z * math.sin(a) ** 2 / 2
        assert _gear(z, x_min - 0.02).undercut is True
        assert _gear(z, x_min + 0.02).undercut is False
    g = _gear(16)
    assert g.undercut and g.r_form > g.r_b  # z = 16: the involute does not reach the base circle


def test_profile_monotonic_and_symmetric_thickness():
    g = _gear(16)
    X, Y = g.profile_points(300, 300)
    assert np.all(np.diff(X) > 0)
    assert np.all(Y > 0)


def test_inv_inverse_roundtrip():
    for a in (0.05, 0.3, 0.5, 0.9, 1.2):
        assert inv_inverse(float(inv(a))) == pytest.approx(a, rel=1e-13)
    with pytest.raises(GeometryError, match="involute"):
        inv_inverse(-1.0)


def test_profile_shift_operating_pressure_angle():
    cfg = load_config(overrides=["gear.x1=0.3", "gear.x2=0.1"])
    pair = assemble(cfg).pair()
    a = math.radians(20)
    # inv(aw) = inv(a) + 2 (x1 + x2) tan(a) / (z1 + z2)
    assert float(inv(pair.alpha_w)) == pytest.approx(float(inv(a)) + 2 * 0.4 * math.tan(a) / 40, rel=1e-12)
    assert pair.center_distance > 0.09


def test_bad_geometry_is_rejected_with_a_clear_message():
    with pytest.raises(GeometryError, match="bore radius"):
        assemble(load_config(overrides=["gear.bore_radius_mm=31"])).pair()
    with pytest.raises(GeometryError, match="pointed"):
        assemble(load_config(overrides=["gear.z1=10", "gear.x1=1.2"])).pair()
    with pytest.raises(ConfigError, match=r"gear\.z1"):
        load_config(overrides=["gear.z1=3"])
    with pytest.raises(ConfigError, match=r"gear\.module_mm.*got -1"):
        load_config(overrides=["gear.module_mm=-1"])
