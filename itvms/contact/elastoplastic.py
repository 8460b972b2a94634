"""Elastic–plastic asperity contact: the Kogut–Etsion sphere law in the Greenwood–Williamson statistics.

Single asperity (a sphere of radius β pressed to the interference ω against a rigid flat; E* the Hertz
contact modulus, H the hardness, ν Poisson's ratio). Yield starts at the critical interference
(Chang, Etsion & Bogy 1987, Eq. 4; Kogut & Etsion 2002, Eq. 1)::

    ω_c = (π K H / (2 E*))² β,    K = 0.454 + 0.41 ν,    H ≈ 2.8 Y

with the critical load and area of the Hertz solution at ω_c, P_c = (4/3) E* β^½ ω_c^(3/2) and
A_c = π β ω_c. Kogut & Etsion (2002, J. Appl. Mech. 69, 657–662, finite-element fits) give, with
ω* = ω/ω_c::

    ω* ≤ 1:          P = (4/3) E* β^½ ω^(3/2),    A = π β ω              (Hertz)
    1 ≤ ω* ≤ 6:      P/P_c = 1.03 ω*^1.425,       A/A_c = 0.93 ω*^1.136
    6 ≤ ω* ≤ 110:    P/P_c = 1.40 ω*^1.263,       A/A_c = 0.94 ω*^1.146
    ω* ≥ 110:        P = H A,                     A = 2 π β ω            (fully plastic)

The fits are the authors' own and are not continuous at the range ends (P jumps by 3 % at ω* = 1, 2 % at
6 and 9 % at 110 for K = 0.57): the statistical integrals below take the law as printed.

Statistics (Greenwood & Williamson 1966; Kogut & Etsion 2003, J. Tribol. 125, 499–506): summit heights
Gaussian with standard deviation σ_s, density n per unit area, separation d between the mean plane of
the summit heights and the flat; per nominal area A_n::

    W(d)   = n A_n ∫_0^∞ P(ω) φ_s(d + ω) dω                          asperity load, N
    k(d)   = −dW/dd = n A_n ∫_0^∞ P(ω) (d + ω)/σ_s² φ_s(d + ω) dω   stiffness, N/m
    A_r(d) = n A_n ∫_0^∞ A(ω) φ_s(d + ω) dω                          real contact area, m²

φ_s the normal density of variance σ_s². The stiffness form follows from differentiating under the
integral (φ_s′(z) = −z/σ_s² φ_s(z)); it holds with the jumps of P. Gauss–Legendre quadrature on the
pieces of the law (accurate to ~1e-10 relative, tested against adaptive quadrature).

Plasticity index (Greenwood & Williamson 1966, Eq. 14): ψ = (E*/H) (σ_s/β)^½; GW found contacts mostly
plastic for ψ > 1. The plastic share of the asperity load is the part of W carried by summits past
yield inception (ω > ω_c).

References
----------
* Chang W. R., Etsion I., Bogy D. B., "An elastic-plastic model for the contact of rough surfaces",
  J. Tribol. 109 (1987) 257–263.
* Kogut L., Etsion I., "Elastic-plastic contact analysis of a sphere and a rigid flat", J. Appl. Mech.
  69 (2002) 657–662.
* Kogut L., Etsion I., "A finite element based elastic-plastic model for the contact of rough surfaces",
  J. Tribol. 125 (2003) 499–506.
* Greenwood J. A., Williamson J. B. P., Proc. R. Soc. Lond. A 295 (1966) 300–319.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from itvms.checks import in_range, positive
from itvms.contact.surface import SurfaceStats

__all__ = [
    "KE_RANGES",
    "normal_density",
    "summit_nodes",
    "ke_coefficient",
    "critical_interference",
    "plasticity_index",
    "KogutEtsion",
]

#: Kogut & Etsion (2002) fits: (ω* from, ω* to, load coefficient, load exponent, area coefficient,
#: area exponent) with P/P_c = c_P ω*^e_P and A/A_c = c_A ω*^e_A
KE_RANGES: tuple[tuple[float, float, float, float, float, float], ...] = (
    (1.0, 6.0, 1.03, 1.425, 0.93, 1.136),
    (6.0, 110.0, 1.40, 1.263, 0.94, 1.146),
)
#: ω* beyond which the contact is fully plastic (Kogut & Etsion 2002)
KE_FULLY_PLASTIC = 110.0
#: upper end of the height integrals, in σ_s above max(d, 0): φ(10) / φ(0) = 2e-22
_U_SPAN = 10.0
_XG, _WG = np.polynomial.legendre.leggauss(48)


def ke_coefficient(nu: float) -> float:
    """K = 0.454 + 0.41 ν, the maximum Hertz pressure at yield inception over H (Chang et al. 1987).

    Parameters
    ----------
    nu : float
        Poisson's ratio.

    Returns
    -------
    float
        K (dimensionless).
    """
    return 0.454 + 0.41 * in_range("nu (Poisson ratio)", nu, 0.0, 0.5)


def critical_interference(beta: float, E_star: float, hardness: float, nu: float) -> float:
    """ω_c = (π K H / (2 E*))² β, m: interference of yield inception of a summit of radius β (m).

    Parameters
    ----------
    beta : float
        Summit radius, m.
    E_star : float
        Hertz contact modulus, Pa.
    hardness : float
        Hardness H, Pa.
    nu : float
        Poisson's ratio.

    Returns
    -------
    float
        ω_c, m.
    """
    return (math.pi * ke_coefficient(nu) * hardness / (2.0 * E_star)) ** 2 * beta


def plasticity_index(stats: SurfaceStats, E_star: float, hardness: float) -> float:
    """Greenwood–Williamson plasticity index ψ = (E*/H) (σ_s/β)^½ (-).

    Parameters
    ----------
    stats : SurfaceStats
        Composite surface statistics (σ_s, β in m).
    E_star : float
        Hertz contact modulus, Pa.
    hardness : float
        Hardness H, Pa.

    Returns
    -------
    float
        ψ (dimensionless).
    """
    return E_star / hardness * math.sqrt(stats.sigma_s / stats.beta)


def _gauss(a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights on [a, b] (empty if b <= a)."""
    if not b > a:
        return np.empty(0), np.empty(0)
    h = 0.5 * (b - a)
    return h * _XG + 0.5 * (a + b), h * _WG


def normal_density(z: np.ndarray, sigma: float) -> np.ndarray:
    """Normal density of standard deviation ``sigma`` at ``z`` (1/m).

    Parameters
    ----------
    z : numpy.ndarray
        Heights, m.
    sigma : float
        Standard deviation, m.

    Returns
    -------
    numpy.ndarray
        The density, 1/m.
    """
    return np.exp(-0.5 * (z / sigma) ** 2) / (math.sqrt(2.0 * math.pi) * sigma)


def summit_nodes(law_breaks, d: float, sigma: float, top: float) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature interferences ω (m) and weights (m) on [0, top] for the height integrals.

    The interval is cut where the summit law changes (``law_breaks``, m) and at the heights
    z = d + ω = 0, ±3 σ, ±6 σ, so that each piece has a smooth integrand; Gauss–Legendre on each. The first
    piece [0, ω_1] is mapped as ω = ω_1 v² (the Hertz law P ~ ω^(3/2) is smooth in v).

    Parameters
    ----------
    law_breaks : sequence of float
        Interferences at which the summit law changes, m.
    d : float
        Separation of the summits' mean plane, m.
    sigma : float
        Summit height deviation σ_s, m.
    top : float
        Upper end of the interference interval, m.

    Returns
    -------
    tuple of numpy.ndarray
        ``(omega, weights)``, both m.
    """
    cuts = {c for c in law_breaks if 0.0 < c < top}
    cuts |= {-d + k * sigma for k in (-6.0, -3.0, 0.0, 3.0, 6.0) if 0.0 < -d + k * sigma < top}
    pts = sorted(cuts) + [top]
    v, wv = _gauss(0.0, 1.0)
    nodes, weights = [pts[0] * v * v], [pts[0] * 2.0 * v * wv]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        x, wx = _gauss(a, b)
        nodes.append(x)
        weights.append(wx)
    return np.concatenate(nodes), np.concatenate(weights)


@dataclass(frozen=True)
class KogutEtsion:
    """Kogut–Etsion elastic–plastic summits in Greenwood–Williamson statistics (see the module doc).

    Parameters
    ----------
    E_star : float
        Hertz contact modulus E*, 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2, Pa.
    hardness : float
        Hardness H of the softer surface, Pa (H ≈ 2.8 Y).
    nu : float
        Poisson's ratio of the yielding material (enters K).
    """

    E_star: float
    hardness: float
    nu: float
    name: str = "kogut-etsion"

    def __post_init__(self) -> None:
        positive("E_star", self.E_star, "Pa")
        positive("hardness", self.hardness, "Pa")
        ke_coefficient(self.nu)

    def omega_c(self, stats: SurfaceStats) -> float:
        """Critical interference of the mean summit, m."""
        return critical_interference(stats.beta, self.E_star, self.hardness, self.nu)

    def plasticity_index(self, stats: SurfaceStats) -> float:
        """ψ = (E*/H) (σ_s/β)^½ (-)."""
        return plasticity_index(stats, self.E_star, self.hardness)

    # ------------------------------------------------------------------ single summit
    def summit(self, omega: np.ndarray, stats: SurfaceStats) -> tuple[np.ndarray, np.ndarray]:
        """Load P (N) and contact area A (m²) of one summit of radius β at interferences ``omega`` (m)."""
        w = np.asarray(omega, dtype=float)
        beta, H = stats.beta, self.hardness
        wc = self.omega_c(stats)
        Pc = (4.0 / 3.0) * self.E_star * math.sqrt(beta) * wc**1.5
        Ac = math.pi * beta * wc
        x = w / wc
        P = (4.0 / 3.0) * self.E_star * math.sqrt(beta) * np.clip(w, 0.0, None) ** 1.5
        A = math.pi * beta * np.clip(w, 0.0, None)
        for lo, hi, cP, eP, cA, eA in KE_RANGES:
            sel = (x > lo) & (x <= hi)
            P = np.where(sel, Pc * cP * x**eP, P)
            A = np.where(sel, Ac * cA * x**eA, A)
        full = x > KE_FULLY_PLASTIC
        A = np.where(full, 2.0 * math.pi * beta * w, A)
        P = np.where(full, H * A, P)
        return P, A

    # ------------------------------------------------------------------ statistics
    def _nodes(self, d: float, stats: SurfaceStats) -> tuple[np.ndarray, np.ndarray]:
        """Interferences ω (m) and weights (m) of the height integrals at separation d (m)."""
        s = stats.sigma_s
        top = max(d, 0.0) + _U_SPAN * s - d  # largest interference with a non-negligible density
        if not top > 0.0:
            return np.empty(0), np.empty(0)
        wc = self.omega_c(stats)
        return summit_nodes((wc, 6.0 * wc, KE_FULLY_PLASTIC * wc), d, s, top)

    def _density(self, z: np.ndarray, stats: SurfaceStats) -> np.ndarray:
        return normal_density(z, stats.sigma_s)

    def integrals(self, d: float, stats: SurfaceStats, A_n: float) -> dict[str, float]:
        """Asperity load W (N), stiffness k (N/m), real area A_r (m²), the load on summits past yield
        inception (ω > ω_c) and on fully plastic summits (ω > 110 ω_c), N.

        ``d`` is the separation of the flat from the mean plane of the summit heights (m, may be
        negative); ``A_n`` the nominal area (m²).
        """
        w, q = self._nodes(float(d), stats)
        if w.size == 0:
            return {
                "load": 0.0,
                "stiffness": 0.0,
                "area": 0.0,
                "plastic_load": 0.0,
                "fully_plastic_load": 0.0,
            }
        P, A = self.summit(w, stats)
        z = d + w
        phi = self._density(z, stats) * q
        c = stats.n_asperity * A_n
        wc = self.omega_c(stats)
        return {
            "load": c * float(np.sum(P * phi)),
            "stiffness": c * float(np.sum(P * z * phi)) / stats.sigma_s**2,
            "area": c * float(np.sum(A * phi)),
            "plastic_load": c * float(np.sum(np.where(w > wc, P, 0.0) * phi)),
            "fully_plastic_load": c * float(np.sum(np.where(w > KE_FULLY_PLASTIC * wc, P, 0.0) * phi)),
        }

    def load(self, d: float, stats: SurfaceStats, A_n: float) -> float:
        """Asperity load W(d), N."""
        return self.integrals(d, stats, A_n)["load"]

    def stiffness(self, d: float, stats: SurfaceStats, A_n: float) -> float:
        """Asperity stiffness k = −dW/dd, N/m."""
        return self.integrals(d, stats, A_n)["stiffness"]

    def area_fraction(self, d: float, stats: SurfaceStats) -> float:
        """Real-to-nominal contact area ratio τ = A_r/A_n (-), not clipped."""
        return self.integrals(d, stats, 1.0)["area"]

    def plastic_load_fraction(self, d: float, stats: SurfaceStats) -> float:
        """Share of the asperity load carried by summits past yield inception (ω > ω_c), in [0, 1]."""
        r = self.integrals(d, stats, 1.0)
        return r["plastic_load"] / r["load"] if r["load"] > 0.0 else 0.0
