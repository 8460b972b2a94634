"""Tip relief against results nobody here wrote.

* The load sharing of two springs with a gap, solved by hand (statics: the second spring takes load
  only once the approach exceeds its gap).
* The classic trend of Harris (1958, Proc. IMechE 172, "Dynamic loads on the teeth of spur gears",
  his static transmission error maps) restated by Smith (2003, "Gear Noise and Vibration", ch. 3)
  and ISO 21771: a linear tip relief whose amount is about the single-pair deflection at the design
  load, extending over the double-contact zone ("long relief"), minimises the peak-to-peak loaded
  static transmission error (PPTE) at that load; too much relief raises it again, and at a light load
  that relief raises the PPTE above the unmodified pair's.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from itvms.config import Config
from itvms.mesh import mesh_stiffness, share_load
from itvms.modification import TipRelief
from itvms.stiffness import mesh_model_for


@pytest.mark.parametrize("force", [500.0, 1000.0, 1500.0, 4000.0])
def test_two_springs_with_a_gap_hand_solution(force):
    """k1 touches at once, k2 after the gap g: delta = F/k1 while F <= k1 g, else (F + k2 g)/(k1 + k2)."""
    k1, k2, g = 2.0e8, 3.0e8, 5.0e-6  # k1 g = 1000 N
    delta, loaded = share_load([k1, k2], [0.0, g], [0, 0], 1, force)
    hand = force / k1 if force <= k1 * g else (force + k2 * g) / (k1 + k2)
    # exact arithmetic of one division: agreement to rounding (a few ulp)
    np.testing.assert_allclose(delta[0], hand, rtol=1e-14, err_msg="two springs with a gap, hand statics")
    assert loaded.tolist() == [True, force > k1 * g]


def _ppte(model, amount, length, load):
    m = dataclasses.replace(model, relief=TipRelief("linear", amount, length, "both"))
    return float(np.ptp(mesh_stiffness(m, 64, angle_gear="pinion", load=load).ste))


def test_harris_long_linear_relief_minimises_ppte_at_the_design_load():
    cfg = Config().with_(model={"lubrication": False, "roughness": False}, crack={"type": "none"})
    model = mesh_model_for(cfg)
    pair, F = model.pair, model.normal_load
    length = (pair.contact_ratio - 1.0) * pair.base_pitch  # long relief: tip to the single-contact point
    c0 = mesh_stiffness(model, 64, angle_gear="pinion")
    d_single = F / float(np.mean(c0.k[c0.n_contact == 1]))  # single-pair deflection at the design load
    ratios = np.linspace(0.0, 2.0, 41)
    design = np.array([_ppte(model, r * d_single, length, F) for r in ratios])
    light = np.array([_ppte(model, r * d_single, length, 0.3 * F) for r in ratios])
    best = ratios[int(np.argmin(design))]
    src = "Harris (1958) / Smith (2003, ch. 3): optimum linear tip relief ~ single-pair deflection at the design load"
    assert design[ratios == 1.0][0] < 0.5 * design[0], src
    # "about the deflection": the sources give the optimum as an approximation, not a number; a band
    # of +-30 % around the single-pair deflection separates it from "no relief" and "twice too much"
    assert 0.7 <= best <= 1.3, f"{src}; minimum at {best:.2f} x the single-pair deflection"
    assert design[-1] > 2.0 * design.min(), f"{src}: too much relief raises the PPTE again"
    assert light[ratios == 1.0][0] > light[0], (
        "Harris (1958): at a light load the design relief raises the PPTE"
    )
