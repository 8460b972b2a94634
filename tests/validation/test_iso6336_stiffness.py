"""Healthy dry mesh stiffness of the baseline against ISO 6336-1 (method B) c' and c_gamma_alpha.

ISO 6336-1 single-pair stiffness: q' = C1 + C2/zn1 + C3/zn2 + C4 x1 + C5 x1/zn1 + C6 x2 + C7 x2/zn2
+ C8 x1^2 + C9 x2^2 (mm um/N), c'_th = 1/q', c' = c'_th C_M C_R C_B cos(beta) with C_M = 0.8 (solid
disc gears), C_R = 1 (solid blanks), C_B = [1 + 0.5 (1.2 - hfP/m)][1 - 0.02 (20 - alpha)] = 0.975
for the ISO 53 A rack; mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25). The reference
(coefficient table and factors) is ``itvms.app.validation.references.iso6336_stiffness``.

These are empirical design values for ground steel gears; the band below (+-15 %) is the scatter
ISO itself attributes to the method-B fit against measurements and FE for standard gears, not a
fit target: the potential-energy model is not tuned to it.
"""

from __future__ import annotations

import numpy as np
import pytest

from itvms.app.validation.references import iso6336_stiffness
from tests.conftest import dry_result


def test_healthy_mesh_stiffness_within_iso_band():
    res = dry_result("crack.type=none")
    s = res.summary()
    iso = iso6336_stiffness(16, 24, 0.0, 0.0, s["contact_ratio"], 0.020)  # 100 N m: F_t/b = 139 N/mm
    c_prime, c_ga = iso.single_N_m, iso.mesh_N_m
    mean = s["healthy"]["revolution_mean_N_per_m"]
    single_max = float(np.max(res.healthy.k[res.cracked.region_masks()[0]]))
    assert mean == pytest.approx(c_ga, rel=0.15), (
        f"mean mesh stiffness {mean:.4g} N/m vs ISO 6336-1 c_gamma_alpha*b {c_ga:.4g} N/m"
    )
    assert single_max == pytest.approx(c_prime, rel=0.15), (
        f"max single-pair stiffness {single_max:.4g} N/m vs ISO 6336-1 c'*b {c_prime:.4g} N/m"
    )
