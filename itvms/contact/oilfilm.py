"""Oil-film stiffness of the lubricated contact and the lubricant bulk modulus.

Average oil-film stiffness (paper Eq. 10, after Zhou et al. [6] and Xiao et al. [8]):

    k_o = B(p̄) A_n (1 - τ) / h̄          N/m

with h̄ the mean film thickness over the Hertz zone, p̄ the mean film pressure there, A_n = 2 b_H × face width
the nominal area and τ the real (asperity) contact area fraction: a column of oil of height h̄ and area
A_n (1 - τ) compressed at its tangent bulk modulus.

Bulk modulus: isothermal Tait equation of state in the form used for lubricants (Hamrock, Schmid & Jacobson,
*Fundamentals of Fluid Film Lubrication*, 2nd ed. 2004; Bair, *High Pressure Rheology for Quantitative
Elastohydrodynamics*, 2007):

    V/V0 = 1 - ln[1 + p (1 + B0')/B0] / (1 + B0')
    B(p) = -V dp/dV = (V/V0) [B0 + (1 + B0') p]

so that B(0) = B0 and dB/dp(0) = B0'. This is the paper's mangled "B = [1 - 1/(1+B0') ln(1 + p/B0 (1+B0'))]
(B0 + p (1+B0'))" with its minus signs and primes restored.

Also the Pan & Hamrock (1989) central-film fit (:func:`itvms.contact.ehl.pan_hamrock`) packaged as a film callable,
for tests and fast estimates.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from itvms.contact.ehl.formulas import pan_hamrock
from itvms.contact.hertz import hertz_half_width
from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = [
    "tait_relative_volume",
    "bulk_modulus",
    "oil_film_stiffness",
    "pan_hamrock_film",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "B0_B0_prime": """\
B0 : float
    Isothermal bulk modulus at ambient pressure, Pa.
B0_prime : float
    Its pressure derivative at ambient pressure (-).""",
}


def _check_tait(p: float, B0: float, B0_prime: float) -> None:
    if not (math.isfinite(B0) and B0 > 0.0):
        raise ConfigError(f"B0 (bulk modulus at ambient pressure) must be in (0, inf) Pa; got {B0!r}")
    if not (math.isfinite(B0_prime) and B0_prime > 0.0):
        raise ConfigError(f"B0_prime (dB/dp at p = 0) must be in (0, inf); got {B0_prime!r}")
    if not (math.isfinite(p) and p >= 0.0):
        raise ConfigError(f"p (mean film pressure) must be in [0, inf) Pa; got {p!r}")


@fill(_DOC)
def tait_relative_volume(p: float, B0: float, B0_prime: float) -> float:
    """Tait relative volume V/V0 = 1 - ln[1 + p (1 + B0')/B0] / (1 + B0') (-).

    Parameters
    ----------
    p : float
        Pressure above ambient, Pa, ≥ 0.
    %(B0_B0_prime)s

    Returns
    -------
    tait_relative_volume : float
        V/V0 (dimensionless).
    """
    _check_tait(p, B0, B0_prime)
    n1 = 1.0 + B0_prime
    return 1.0 - math.log1p(p * n1 / B0) / n1


@fill(_DOC)
def bulk_modulus(p: float, B0: float, B0_prime: float) -> float:
    """Isothermal tangent bulk modulus of the Tait equation, B(p) = (V/V0) (B0 + (1 + B0') p), Pa.

    Parameters
    ----------
    p : float
        Pressure above ambient, Pa, >= 0.
    %(B0_B0_prime)s

    Returns
    -------
    bulk_modulus : float
        B(p), Pa.

    Raises
    ------
    ConfigError
        If the pressure is beyond the range where the Tait form is physical: B must stay positive and
        V/V0 ≥ 1/(1 + B0') (beyond that point dB/dp < 0, the form has lost its meaning).
    """
    v = tait_relative_volume(p, B0, B0_prime)
    if v * (1.0 + B0_prime) < 1.0:
        p_lim = B0 * math.expm1(B0_prime) / (1.0 + B0_prime)
        p_zero = B0 * math.expm1(1.0 + B0_prime) / (1.0 + B0_prime)
        # the keys are named so that the configuration can be fixed (the pressure follows from the load)
        raise ConfigError(
            f"p (mean film pressure) must be in [0, {p_lim:.4g}] Pa for the Tait bulk modulus with "
            f"B0 = {B0!r} Pa, B0' = {B0_prime!r} (lubricant.B0_GPa, lubricant.B0_prime; dB/dp < 0 beyond, "
            f"V -> 0 at {p_zero:.4g} Pa); got {p!r}: raise lubricant.B0_prime (liquids: about 11) or lower the load"
        )
    return v * (B0 + (1.0 + B0_prime) * p)


def oil_film_stiffness(B: float, A_n: float, h: float, tau: float = 0.0) -> float:
    """Average oil-film stiffness k_o = B A_n (1 - τ) / h, N/m (paper Eq. 10).

    Parameters
    ----------
    B : float
        Bulk modulus at the mean film pressure, Pa.
    A_n : float
        Nominal contact area 2 b_H × face width, m².
    h : float
        Mean film thickness over the Hertz zone, m.
    tau : float
        Real (asperity) contact area fraction, in [0, 1].

    Returns
    -------
    oil_film_stiffness : float
        k_o, N/m.
    """
    for name, v, unit in (("B", B, "Pa"), ("A_n", A_n, "m^2"), ("h (mean film thickness)", h, "m")):
        if not (math.isfinite(v) and v > 0.0):
            raise ConfigError(f"{name} must be in (0, inf) {unit}; got {v!r}")
    if not 0.0 <= tau <= 1.0:
        raise ConfigError(f"tau (real contact area fraction) must be in [0, 1]; got {tau!r}")
    return B * A_n * (1.0 - tau) / h


def pan_hamrock_film(R: float, u: float, eta0: float, alpha: float) -> Callable[[float, float], tuple]:
    """Film callable ``film(w, E_eff) -> (h_mean, p_mean, b)`` from the Pan–Hamrock central-film formula.

    ``alpha`` is the pressure-viscosity coefficient (1/Pa, e.g. :func:`itvms.contact.ehl.roelands_alpha`) and
    ``eta0`` the ambient viscosity (Pa s); R in m, u (mean entrainment speed) in m/s.

    The mean film over the Hertz zone is taken as the central film (the Hertz-zone film of a heavily loaded
    EHL contact is nearly parallel), the mean pressure over the zone as w / (2 b_H) and b as the Hertz
    half-width for (w, E_eff). For tests and estimates; the numerical solver is ``itvms.contact.ehl``.

    Parameters
    ----------
    R : float
        Equivalent radius of curvature, m.
    u : float
        Mean entrainment speed, m/s.
    eta0 : float
        Ambient dynamic viscosity eta_0, Pa s.
    alpha : float
        Pressure-viscosity coefficient (e.g. :func:`itvms.contact.ehl.roelands_alpha`), 1/Pa.

    Returns
    -------
    pan_hamrock_film : callable
        ``film(w N/m, E_eff Pa) -> (h_mean m, p_mean Pa, b m)``.
    """

    def film(w: float, E_eff: float) -> tuple[float, float, float]:
        b = hertz_half_width(w, R, E_eff)
        return pan_hamrock(w, R, u, E_eff, alpha, eta0=eta0)[0], w / (2.0 * b), b

    return film
