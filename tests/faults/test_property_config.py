"""Over the accepted config ranges the stiffness is finite and positive, or refused with ItvmsError."""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from itvms.config import load_config
from itvms.errors import ItvmsError
from itvms.stiffness import compute_stiffness

DRY = ["model.lubrication=false", "model.roughness=false", "model.points_per_mesh=8"]


@settings(max_examples=12, deadline=None)
@given(
    z1=st.integers(8, 400),
    z2=st.integers(8, 400),
    module=st.floats(0.1, 100.0),
    width=st.floats(0.1, 2000.0),
    alpha=st.floats(10.0, 35.0),
    x1=st.floats(-1.0, 1.5),
    depth=st.floats(0.0, 100.0),
    angle=st.floats(5.0, 90.0),
    ctype=st.sampled_from(["none", "root", "surface"]),
)
def test_stiffness_finite_positive_or_clean_error(z1, z2, module, width, alpha, x1, depth, angle, ctype):
    sets = [
        f"gear.z1={z1}",
        f"gear.z2={z2}",
        f"gear.module_mm={module!r}",
        f"gear.face_width_mm={width!r}",
        f"gear.pressure_angle_deg={alpha!r}",
        f"gear.x1={x1!r}",
        f"crack.type={ctype}",
        f"crack.depth_pct={depth!r}",
        f"crack.angle_deg={angle!r}",
        f"gear.bore_radius_mm={0.4 * module * z1 / 2!r}",
        f"gear.bore_radius2_mm={0.4 * module * z2 / 2!r}",
    ]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = compute_stiffness(load_config(None, [*DRY, *sets]))
    except ItvmsError:
        return
    for curve in (res.healthy, res.cracked):
        assert np.all(np.isfinite(curve.k)) and np.all(curve.k > 0), sets
