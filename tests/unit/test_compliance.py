"""Potential-energy tooth compliance: cantilever limits, quadrature refinement, foundation term."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from itvms.app.validation.references import uniform_beam_nodes, uniform_cantilever_compliance
from itvms.assembly import assemble
from itvms.compliance import FoundationRangeWarning, ToothCompliance, beam_integrals, sainsot_coefficients
from itvms.config import load_config

E, NU, B = 212e9, 0.289, 0.02


@pytest.mark.parametrize("beta", [0.0, 0.2, -0.1])
def test_uniform_cantilever_limit(beta):
    """Uniform rectangular cantilever (length L, thickness t) loaded at its free end."""
    L, t, yb = 8e-3, 6e-3, 2.5e-3
    w, X, Y, dX = uniform_beam_nodes(L, t)
    bend, shear, axial = beam_integrals(
        w, X, Y, dX, np.array([L]), np.array([yb]), np.array([beta]), E, NU, B
    )
    exact_b, exact_s, exact_a = uniform_cantilever_compliance(L, t, yb, beta, E, NU, B)
    assert bend[0] == pytest.approx(exact_b, rel=1e-13)
    assert shear[0] == pytest.approx(exact_s, rel=1e-13)
    assert axial[0] == pytest.approx(exact_a, rel=1e-13, abs=1e-30)


def test_quadrature_refinement_reaches_1e_6():
    """The issue asks for 1e-6 relative accuracy shown by refinement: compare n against n = 64."""
    pair = assemble(load_config()).pair()
    g = pair.pinion
    r = np.linspace(g.r_form * 1.0001, g.r_a, 9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FoundationRangeWarning)
        ref = ToothCompliance(g, E, NU, B, n_gauss=64).parts(r)
        errs = {}
        for n in (6, 12, 24):
            p = ToothCompliance(g, E, NU, B, n_gauss=n).parts(r)
            errs[n] = max(
                np.max(np.abs(p.bending / ref.bending - 1)),
                np.max(np.abs(p.shear / ref.shear - 1)),
                np.max(np.abs(p.axial[1:] / ref.axial[1:] - 1)),
            )
    assert errs[24] < 1e-6, errs
    assert errs[12] < 1e-4
    assert errs[24] <= errs[12] <= errs[6]  # converges under refinement


def test_cracked_quadrature_refinement():
    cfg = load_config(overrides=["crack.type=surface"])
    from itvms.crack import build_crack

    g = assemble(cfg).pair().pinion
    crack = build_crack(g, assemble(cfg).crack)
    r = np.linspace(crack.r_E, g.r_a, 7)
    ref = ToothCompliance(g, E, NU, B, crack=crack, n_gauss=64, warn_range=False).compliance(r)
    val = ToothCompliance(g, E, NU, B, crack=crack, n_gauss=24, warn_range=False).compliance(r)
    assert np.max(np.abs(val / ref - 1)) < 1e-6


def test_compliance_grows_towards_the_tip():
    pair = assemble(load_config()).pair()
    g = pair.pinion
    tc = ToothCompliance(g, E, NU, B)
    r = np.linspace(g.r_form, g.r_a, 20)
    parts = tc.parts(r)
    # near the base circle the load angle beta < 0 and its radial component bends the tooth too,
    # so bending alone is monotonic only above the lowest contact points
    assert np.all(np.diff(parts.bending[2:]) > 0)
    assert np.all(np.diff(parts.total) > 0)
    assert np.all(parts.foundation > 0)


def test_sainsot_coefficients_and_range_warning():
    c = sainsot_coefficients(3.0, 0.15)
    # L* = A/th^2 + B h^2 + C h/th + D/th + E h + F with the published row for L*
    L = -5.574e-5 / 0.15**2 - 1.9986e-3 * 9 - 2.3015e-4 * 3 / 0.15 + 4.7702e-3 / 0.15 + 0.0271 * 3 + 6.8045
    assert c["L"] == pytest.approx(L, rel=1e-14)
    g = assemble(load_config(overrides=["gear.bore_radius_mm=25"])).pair().pinion
    with pytest.warns(FoundationRangeWarning, match="P\\*"):
        ToothCompliance(g, E, NU, B)


def test_contact_off_the_involute_is_rejected():
    g = assemble(load_config()).pair().pinion
    tc = ToothCompliance(g, E, NU, B)
    with pytest.raises(ValueError, match="contact radius"):
        tc.compliance([g.r_a * 1.01])
