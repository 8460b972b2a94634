"""Tooth compliance by the potential-energy method (bending, shear, axial) and fillet foundation.

The tooth is a non-uniform cantilever from the root circle to the contact point, its section the
real rack-generated profile (fillet + involute). For a unit normal force at the contact point
``(x_beta, y_beta)`` acting at ``beta`` to the normal of the centre line (paper Eqs. 13-16, after
Yang & Lin 1987, Tian 2004, Chen & Shao 2011)::

    1/k_b = int [cos(beta)(x_beta - x) - y_beta sin(beta)]^2 / (E I(x)) dx
    1/k_s = int 1.2 cos^2(beta) / (G A(x)) dx
    1/k_a = int sin^2(beta) / (E A(x)) dx

over x from the root circle to x_beta, with ``I = h^3 b/12``, ``A = h b``, ``h = 2 y`` (healthy) or
the cracked effective height (:mod:`itvms.crack`), ``G = E / (2 (1 + nu))``. The integrals are taken
in the natural parameters of each profile piece (rolling parameter of the fillet, pressure angle of
the involute) by Gauss-Legendre quadrature on sub-intervals split at every kink of the integrand
(fillet/involute junction, crack tip, limit-line crossings), so the result converges spectrally.

Fillet foundation: Sainsot, Velex & Duverger (2004), J. Mech. Des. 126, 748-752::

    1/k_f = cos^2(beta)/(E b) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2(beta))]

with ``u_f = x_beta - y_beta tan(beta) - r_f`` (distance from the root circle to the point where the
force line cuts the centre line), ``S_f = 2 r_f theta_f`` and the polynomial coefficients X*(h_f,
theta_f), ``h_f = r_f / r_int``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from itvms.crack import CrackGeometry
from itvms.geometry import GearGeometry

__all__ = [
    "ToothCompliance",
    "ComplianceParts",
    "beam_integrals",
    "sainsot_coefficients",
    "FoundationRangeWarning",
]

# Sainsot, Velex & Duverger (2004), Table 1: X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F
_SAINSOT = {
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}
#: Envelope of the coefficient values inside which the fit is trusted: the bounds used by the ROSS
#: implementation (petrobras/ross, ``ross/gear_element.py``), which states no source for them. The
#: range of h_f and theta_f of Sainsot et al.'s own finite-element data could not be verified, so
#: the check is made on the coefficients themselves (docs/MODEL.md, "Fillet foundation").
SAINSOT_COEFFICIENT_ENVELOPE = {"L": (6.82, 6.94), "M": (1.08, 3.29), "P": (2.56, 13.47), "Q": (0.141, 0.62)}


class FoundationRangeWarning(UserWarning):
    """The fillet-foundation formula is used outside the range of its fitted finite-element data."""


def sainsot_coefficients(h_f: float, theta_f: float) -> dict[str, float]:
    """The four coefficients L*, M*, P*, Q* for ``h_f = r_f/r_int`` and root half-angle ``theta_f``.

    Parameters
    ----------
    h_f : float
        r_f / r_int (dimensionless).
    theta_f : float
        Root half-angle, rad.

    Returns
    -------
    dict
        ``{"L", "M", "P", "Q"}`` (dimensionless).
    """
    out = {}
    for name, (A, B, C, D, E, F) in _SAINSOT.items():
        out[name] = A / theta_f**2 + B * h_f**2 + C * h_f / theta_f + D / theta_f + E * h_f + F
    return out


def beam_integrals(weights, X, Y, dX, xb, yb, beta, E: float, nu: float, b: float, h=None):
    """Quadrature sums of the bending, shear and axial compliance integrands (m/N).

    Parameters
    ----------
    weights : array (P, Q) or (1, Q)
        Quadrature weights in the profile parameter.
    X, Y, dX : arrays broadcastable to (P, Q)
        Centre-line coordinate, healthy half-thickness and dX/dparameter at the nodes, m.
    xb, yb, beta : arrays (P,)
        Contact point coordinates (m) and load angle (rad) of each of the P contact points.
    E, nu, b : float
        Young's modulus (Pa), Poisson ratio, face width (m).
    h : array or None
        Effective section height for bending and shear (cracked tooth); None = healthy ``2 Y``.
        The axial term always uses the healthy section (paper section 2.5).

    Returns
    -------
    tuple of numpy.ndarray
        Bending, shear and axial compliances of the P contact points, m/N.
    """
    G = E / (2.0 * (1.0 + nu))
    h_healthy = 2.0 * Y
    h = h_healthy if h is None else h
    inertia = h**3 * b / 12.0
    area = h * b
    area_h = h_healthy * b
    cb, sb = np.cos(beta)[:, None], np.sin(beta)[:, None]
    arm = cb * (xb[:, None] - X) - yb[:, None] * sb
    w = weights * dX
    bend = np.sum(w * arm**2 / (E * inertia), axis=1)
    shear = np.sum(w * 1.2 * cb**2 / (G * area), axis=1)
    axial = np.sum(w * sb**2 / (E * area_h), axis=1)
    return bend, shear, axial


@dataclass(frozen=True)
class ComplianceParts:
    """Compliance parts of one tooth at a set of contact points (all m/N, arrays)."""

    bending: np.ndarray
    shear: np.ndarray
    axial: np.ndarray
    foundation: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.bending + self.shear + self.axial + self.foundation


@dataclass(frozen=True)
class ToothCompliance:
    """Compliance of one tooth of ``gear`` (optionally cracked) for a normal load at radius r.

    Parameters
    ----------
    gear : GearGeometry
    youngs_modulus : float
        E, Pa.
    poisson_ratio : float
    face_width : float
        b, m.
    crack : CrackGeometry or None
    n_gauss : int
        Gauss-Legendre nodes per sub-interval (24 gives ~1e-12 relative; see the refinement test).
    """

    gear: GearGeometry
    youngs_modulus: float
    poisson_ratio: float
    face_width: float
    crack: CrackGeometry | None = None
    n_gauss: int = 24
    warn_range: bool = True
    _nodes: tuple = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self):
        x, w = np.polynomial.legendre.leggauss(self.n_gauss)
        object.__setattr__(self, "_nodes", (x, w))
        if self.warn_range:
            g = self.gear
            h_f = g.r_f / g.bore_radius
            coeffs = sainsot_coefficients(h_f, g.root_half_angle)
            out = [
                f"{k}* = {v:.4g} (fitted {lo:g}..{hi:g})"
                for k, v in coeffs.items()
                for lo, hi in [SAINSOT_COEFFICIENT_ENVELOPE[k]]
                if not lo <= v <= hi
            ]
            if out:
                warnings.warn(
                    f"fillet-foundation formula (Sainsot et al. 2004) extrapolated for z={g.z}, h_f = r_f/r_int "
                    f"= {h_f:.3f}, theta_f = {g.root_half_angle:.4f} rad: " + "; ".join(out),
                    FoundationRangeWarning,
                    stacklevel=3,
                )

    def _segments(self, cracked: bool):
        """Fixed parameter break lists for the fillet and the involute."""
        g = self.gear
        fb = [g.u_root, g.u_form]
        ib = [g.alpha_form, g.alpha_tip]
        if cracked and self.crack is not None:
            for xb in self.crack.breaks_x:
                pos = g.profile_param_at_x(xb)
                if pos is None:
                    continue
                (fb if pos[0] == "fillet" else ib).append(pos[1])
        return sorted(set(fb)), sorted(set(ib))

    def _integrate(self, weights, X, Y, dX, xb, yb, beta, cracked: bool):
        h = self.crack.height(X, Y) if (cracked and self.crack is not None) else None
        return beam_integrals(
            weights, X, Y, dX, xb, yb, beta, self.youngs_modulus, self.poisson_ratio, self.face_width, h
        )

    def _beam(self, alpha_c: np.ndarray, cracked: bool):
        """Bending, shear and axial compliance for contact at involute pressure angles ``alpha_c``."""
        g = self.gear
        xq, wq = self._nodes
        Xc, Yc, _, _ = g.involute(alpha_c)
        beta = np.tan(alpha_c) - g.psi_b
        fb, ib = self._segments(cracked)
        P = alpha_c.size
        bend = np.zeros(P)
        shear = np.zeros(P)
        axial = np.zeros(P)
        # fillet: fully below every contact point
        for a, c in zip(fb[:-1], fb[1:], strict=True):
            t = 0.5 * (c - a) * xq + 0.5 * (a + c)
            X, Y, dX, _ = g.fillet(t)
            wt = 0.5 * (c - a) * wq
            parts = self._integrate(wt[None, :], X[None, :], Y[None, :], dX[None, :], Xc, Yc, beta, cracked)
            bend += parts[0]
            shear += parts[1]
            axial += parts[2]
        # involute: sub-intervals clipped at the contact point
        for a, c in zip(ib[:-1], ib[1:], strict=True):
            lo = np.minimum(a, alpha_c)
            hi = np.minimum(c, alpha_c)
            half = 0.5 * (hi - lo)
            t = half[:, None] * xq[None, :] + (0.5 * (hi + lo))[:, None]
            X, Y, dX, _ = g.involute(t)
            wt = half[:, None] * wq[None, :]
            parts = self._integrate(wt, X, Y, dX, Xc, Yc, beta, cracked)
            bend += parts[0]
            shear += parts[1]
            axial += parts[2]
        return bend, shear, axial

    def foundation(self, r_contact) -> np.ndarray:
        """Fillet-foundation compliance (Sainsot et al. 2004) at contact radii ``r_contact``, m/N."""
        g = self.gear
        r = np.asarray(r_contact, dtype=float)
        alpha_c = np.arccos(g.r_b / r)
        Xc, Yc, _, _ = g.involute(alpha_c)
        beta = np.tan(alpha_c) - g.psi_b
        theta_f = g.root_half_angle
        c = sainsot_coefficients(g.r_f / g.bore_radius, theta_f)
        u_f = Xc - Yc * np.tan(beta) - g.r_f
        s_f = 2.0 * g.r_f * theta_f
        ratio = u_f / s_f
        return (np.cos(beta) ** 2 / (self.youngs_modulus * self.face_width)) * (
            c["L"] * ratio**2 + c["M"] * ratio + c["P"] * (1.0 + c["Q"] * np.tan(beta) ** 2)
        )

    def parts(self, r_contact) -> ComplianceParts:
        """Compliance parts for a normal unit load at contact radii ``r_contact`` (m) on the involute."""
        g = self.gear
        r = np.atleast_1d(np.asarray(r_contact, dtype=float))
        if np.any(r < g.r_form * (1 - 1e-12)) or np.any(r > g.r_a * (1 + 1e-12)):
            raise ValueError(
                f"contact radius must be on the involute [{g.r_form:.6g}, {g.r_a:.6g}] m; "
                f"got [{r.min():.6g}, {r.max():.6g}]"
            )
        r = np.clip(r, g.r_form, g.r_a)
        alpha_c = np.arccos(g.r_b / r)
        b, s, a = self._beam(alpha_c, cracked=False)
        if self.crack is not None:
            act = self.crack.acts_at(r)
            if np.any(act):
                bc, sc, _ = self._beam(alpha_c[act], cracked=True)
                b = b.copy()
                s = s.copy()
                b[act] = bc
                s[act] = sc
        return ComplianceParts(b, s, a, self.foundation(r))

    def compliance(self, r_contact) -> np.ndarray:
        """Total tooth compliance 1/k_b + 1/k_s + 1/k_a + 1/k_f, m/N."""
        return self.parts(r_contact).total
