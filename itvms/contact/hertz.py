"""Hertzian line contact: reduced modulus, half-width, peak pressure and the dry contact stiffness.

The one home of these formulas: the EHL solver (:mod:`itvms.contact.ehl`), the lubricated contact stiffness
(:mod:`itvms.contact`) and the mesh model (:mod:`itvms.mesh`) all import them from here.

References
----------
* Johnson K. L., *Contact Mechanics*, Cambridge University Press (1985), section 4.2 (2-D Hertz contact).
* Yang D. C. H., Sun Z. S., "A rotary model for spur gear dynamics", J. Mech. Trans. Autom. Des. 107 (1985)
  529–535 (linearised Hertzian stiffness of a tooth pair).
"""

from __future__ import annotations

import math

from itvms.checks import positive
from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = [
    "reduced_modulus",
    "hertz_half_width",
    "hertz_max_pressure",
    "hertz_line_contact",
    "dry_hertz_stiffness",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "w_R_E_reduced": """\
w : float
    Load per unit face width, N/m.
R : float
    Equivalent radius of curvature, m.
E_reduced : float
    EHL reduced modulus E' (= 2 E*), Pa.""",
}


def reduced_modulus(E1: float, nu1: float, E2: float | None = None, nu2: float | None = None) -> float:
    """EHL reduced modulus E' = 2 / [(1 - ν1²)/E1 + (1 - ν2²)/E2], Pa (the paper's E_e).

    Note the factor 2: E' is twice the Hertz contact modulus E* of Johnson (1985). Gear 2 defaults to gear 1;
    with one material E' = E/(1 - ν²) (Table 1 steel, 212 GPa and 0.289: 231.3 GPa).

    Parameters
    ----------
    E1 : float
        Young's modulus of gear 1, Pa.
    nu1 : float
        Poisson's ratio of gear 1.
    E2, nu2 : float, optional
        The same of gear 2 (default: gear 1's).

    Returns
    -------
    reduced_modulus : float
        E', Pa.
    """
    E1 = positive("E1", E1, "Pa")
    E2 = E1 if E2 is None else positive("E2", E2, "Pa")
    nu2 = nu1 if nu2 is None else nu2
    for name, nu in (("nu1", nu1), ("nu2", nu2)):
        if not 0.0 <= nu < 0.5:
            raise ConfigError(f"{name} (Poisson ratio) must be in [0, 0.5); got {nu!r}")
    return 2.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


@fill(_DOC)
def hertz_half_width(w: float, R: float, E_reduced: float) -> float:
    """Hertz half-width of a line contact b_H = (8 w R / (π E'))^(1/2), m.

    Parameters
    ----------
    %(w_R_E_reduced)s

    Returns
    -------
    hertz_half_width : float
        b_H, m.
    """
    w = positive("w (load per unit length)", w, "N/m")
    R = positive("R (equivalent radius)", R, "m")
    E_reduced = positive("E_reduced", E_reduced, "Pa")
    return math.sqrt(8.0 * w * R / (math.pi * E_reduced))


@fill(_DOC)
def hertz_line_contact(w: float, R: float, E_reduced: float) -> tuple[float, float]:
    """Hertz half-width b_H and peak pressure p_H = 2 w / (π b_H) of a line contact, (m, Pa).

    The pressure is p_H (1 - x²/b_H²)^(1/2); arguments as :func:`hertz_half_width` (Johnson 1985,
    Eqs. 4.43 and 4.45 with E* = E'/2).

    Parameters
    ----------
    %(w_R_E_reduced)s

    Returns
    -------
    hertz_line_contact : tuple of float
        ``(b_H, p_H)``: half-width, m, and peak pressure, Pa.
    """
    b = hertz_half_width(w, R, E_reduced)
    return b, 2.0 * w / (math.pi * b)


@fill(_DOC)
def hertz_max_pressure(w: float, R: float, E_reduced: float) -> float:
    """Maximum Hertz pressure p_H = 2 w / (π b_H), Pa (mean pressure over the zone is w / (2 b_H)).

    Parameters
    ----------
    %(w_R_E_reduced)s

    Returns
    -------
    hertz_max_pressure : float
        p_H, Pa.
    """
    return hertz_line_contact(w, R, E_reduced)[1]


def dry_hertz_stiffness(E: float, nu: float, face_width: float) -> float:
    """Load-independent Hertzian contact stiffness of a steel tooth pair, N/m.

    k_h = π E b / (4 (1 - ν²))   (Yang & Sun 1985), both gears of the same material.

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    nu : float
        Poisson ratio, in [0, 0.5).
    face_width : float
        Face width b, m.

    Returns
    -------
    dry_hertz_stiffness : float
        k_h, N/m.
    """
    E = positive("E (Young's modulus)", E, "Pa")
    face_width = positive("face_width", face_width, "m")
    if not 0.0 <= nu < 0.5:
        raise ConfigError(f"nu (Poisson ratio) must be in [0, 0.5); got {nu!r}")
    return math.pi * E * face_width / (4.0 * (1.0 - nu * nu))
