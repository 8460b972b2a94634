"""Closed-form film-thickness fits of a smooth EHL line contact: Pan-Hamrock and Dowson-Higginson.

The one home of the film fits and their dimensionless groups (the Hertz formulas are in
:mod:`itvms.contact.hertz`, the lubricant laws in :mod:`itvms.contact.ehl.lubricant`).

Dimensionless groups (line contact, Hamrock's notation)::

    W = w / (E' R)        load per unit length w [N/m]
    U = eta0 u / (E' R)   u = mean (entrainment) velocity (u1 + u2)/2 [m/s]
    G = alpha E'          alpha = initial pressure-viscosity coefficient [1/Pa]

E' is the reduced modulus 2 / [(1 - nu1^2)/E1 + (1 - nu2^2)/E2] and R the reduced radius of
curvature 1/R = 1/R1 + 1/R2.
"""

from __future__ import annotations

from itvms.checks import positive
from itvms.contact.ehl.lubricant import Lubricant, roelands_alpha
from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = [
    "PAN_HAMROCK_CENTRAL",
    "PAN_HAMROCK_MIN",
    "pan_hamrock",
    "dowson_higginson_hmin",
    "dimensionless_groups",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "w": """\
w, R, u, E_reduced : float
    Load per length [N/m], reduced radius [m], entrainment (mean) speed [m/s], reduced modulus [Pa].""",
}


#: Pan & Hamrock (1989) central film h_c/R = C W^eW U^eU G^eG as (C, eW, eU, eG)
PAN_HAMROCK_CENTRAL = (2.922, -0.166, 0.692, 0.470)
#: Pan & Hamrock (1989) minimum film h_min/R = C W^eW U^eU G^eG as (C, eW, eU, eG)
PAN_HAMROCK_MIN = (1.714, -0.128, 0.694, 0.568)


def _alpha_eta0(alpha, eta0) -> tuple[float, float]:
    if isinstance(alpha, Lubricant):
        if eta0 is not None:
            raise ConfigError("eta0 must not be given together with a Lubricant (it carries eta0_Pas)")
        return roelands_alpha(alpha), alpha.eta0_Pas
    if eta0 is None:
        raise ConfigError(
            "eta0 (ambient viscosity, Pa s, keyword) is required when alpha is a number; got eta0=None "
            "(or pass a Lubricant as alpha)"
        )
    return positive("alpha", alpha), positive("eta0", eta0)


def dimensionless_groups(w: float, R: float, u: float, E_reduced: float, eta0: float, alpha: float):
    """The dimensionless load, speed and material groups of a line contact (Dowson & Higginson 1966).

    Parameters
    ----------
    w : float
        Load per unit length, N/m.
    R : float
        Reduced radius of curvature, m.
    u : float
        Entrainment (mean rolling) speed, m/s.
    E_reduced : float
        Reduced modulus E', Pa.
    eta0 : float
        Ambient viscosity, Pa s.
    alpha : float
        Pressure-viscosity coefficient, 1/Pa.

    Returns
    -------
    dimensionless_groups : tuple of float
        ``(W, U, G) = (w/(E'R), eta0 u/(E'R), alpha E')``, all dimensionless.
    """
    w, R, u = positive("w", w), positive("R", R), positive("u", u)
    E, eta0, alpha = positive("E_reduced", E_reduced), positive("eta0", eta0), positive("alpha", alpha)
    return w / (E * R), eta0 * u / (E * R), alpha * E


@fill(_DOC)
def pan_hamrock(
    w: float, R: float, u: float, E_reduced: float, alpha: float | Lubricant, *, eta0: float | None = None
) -> tuple[float, float]:
    """Central and minimum film thickness of a smooth isothermal line contact (Pan & Hamrock 1989).

    ``h_c/R = 2.922 W^-0.166 U^0.692 G^0.470`` and ``h_min/R = 1.714 W^-0.128 U^0.694 G^0.568``,
    curve fits to Roelands/Dowson-Higginson Newtonian numerical solutions.

    Parameters
    ----------
    %(w)s
    alpha : float or Lubricant
        Pressure-viscosity coefficient [1/Pa], or a :class:`Lubricant`, in which case
        alpha = :func:`roelands_alpha` (lubricant) and eta0 = lubricant.eta0_Pas.
    eta0 : float
        Ambient viscosity [Pa s]; required (keyword) when ``alpha`` is a number.

    Returns
    -------
    (h_central, h_min) : tuple of float, [m]

    References
    ----------
    P. Pan, B. J. Hamrock, "Simple formulas for performance parameters used in elastohydrodynamically
    lubricated line contacts", ASME J. Tribol. 111 (1989) 246-251.
    """
    alpha, eta0 = _alpha_eta0(alpha, eta0)
    W, U, G = dimensionless_groups(w, R, u, E_reduced, eta0, alpha)
    (c, ew, eu, eg), (cm, ewm, eum, egm) = PAN_HAMROCK_CENTRAL, PAN_HAMROCK_MIN
    hc = c * W**ew * U**eu * G**eg * R
    hmin = cm * W**ewm * U**eum * G**egm * R
    return hc, hmin


@fill(_DOC)
def dowson_higginson_hmin(
    w: float, R: float, u: float, E_reduced: float, alpha: float | Lubricant, *, eta0: float | None = None
) -> float:
    """Minimum film thickness of a smooth line contact, Dowson-Higginson: h_min/R = 2.65 U^0.70 G^0.54 W^-0.13.

    Parameters
    ----------
    %(w)s
    alpha : float or Lubricant
        Pressure-viscosity coefficient [1/Pa], or a :class:`Lubricant` (as in :func:`pan_hamrock`).
    eta0 : float, optional
        Ambient viscosity [Pa s]; required (keyword) when ``alpha`` is a number.

    Returns
    -------
    dowson_higginson_hmin : float
        h_min [m].

    References
    ----------
    D. Dowson, G. R. Higginson, Elasto-Hydrodynamic Lubrication, Pergamon, 1966 (SI ed. 1977);
    D. Dowson, "Elastohydrodynamics", Proc. IMechE 182 (3A) (1967-68) 151-167.
    """
    alpha, eta0 = _alpha_eta0(alpha, eta0)
    W, U, G = dimensionless_groups(w, R, u, E_reduced, eta0, alpha)
    return 2.65 * U**0.70 * G**0.54 * W**-0.13 * R
