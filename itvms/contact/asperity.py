"""Greenwood–Williamson asperity contact: load, normal stiffness and real contact area.

For summits with Gaussian heights (standard deviation σ_s) and equal radius β, density n per unit area,
pressed against a flat at separation d (measured from the mean plane of the summit heights), with Hertz contact of
each summit (Greenwood & Williamson 1966):

    W_a(d) = (4/3) n A_n E* β^(1/2) σ_s^(3/2) F_{3/2}(d/σ_s)          load, N
    k_r(d) = -dW_a/dd = 2 n A_n E* β^(1/2) σ_s^(1/2) F_{1/2}(d/σ_s)  normal stiffness, N/m
    A_r(d) = π n A_n β σ_s F_1(d/σ_s)                              real contact area, m²

with the standardised GW integrals  F_k(t) = ∫_t^∞ (s - t)^k φ(s) ds,  φ the standard normal density, and E*
the Hertz contact modulus, 1/E* = (1 - ν1²)/E1 + (1 - ν2²)/E2 (half the EHL reduced modulus E').

The F_k have a closed form through the parabolic cylinder function D_ν (Gradshteyn & Ryzhik 3.462.1):
    F_k(t) = Γ(k + 1) / √(2π) · exp(-t²/4) · D_{-k-1}(t).

References
----------
* Greenwood J. A., Williamson J. B. P., "Contact of nominally flat surfaces", Proc. R. Soc. Lond. A 295 (1966)
  300–319.
* Gradshteyn I. S., Ryzhik I. M., *Table of Integrals, Series and Products*, 7th ed., 3.462.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import pbdv

from itvms.checks import positive
from itvms.contact.elastoplastic import critical_interference, normal_density, plasticity_index, summit_nodes
from itvms.contact.surface import SurfaceStats
from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = ["gw_integral", "gw_load", "gw_stiffness", "gw_area_fraction", "GreenwoodWilliamson"]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "stats_E_star_A_n": """\
stats : SurfaceStats
    Composite surface statistics (n, β, σ_s).
E_star : float
    Hertz contact modulus E* = E'/2, Pa.
A_n : float
    Nominal contact area, m².""",
    "d_stats": """\
d : float
    Separation between the mean plane of the summits and the flat, m.
stats : SurfaceStats
    Composite surface statistics (n, β, σ_s).""",
}

_SQRT_2PI = math.sqrt(2.0 * math.pi)
#: above this standardised separation every F_k underflows to 0 (exp(-t²/2) < 1e-300)
_T_ZERO = 37.5
#: below this the GW integrals are evaluated by their large-negative-t expansion (all summits in contact)
_T_NEG = -30.0


def gw_integral(k: float, t: float) -> float:
    """Standardised Greenwood–Williamson integral F_k(t) = ∫_t^∞ (s - t)^k φ(s) ds (dimensionless).

    Parameters
    ----------
    k : float
        Exponent, k > -1 (0.5, 1 and 1.5 are the GW stiffness, area and load).
    t : float
        Standardised separation d / σ_s.

    Returns
    -------
    gw_integral : float
        F_k(t) (dimensionless).

    Notes
    -----
    Limits: F_k(0) = 2^(k/2 - 1) Γ((k + 1)/2) / √π; F_k(t) ~ φ(t) Γ(k + 1) / t^(k+1) for t → +∞;
    F_k(t) → E[(s - t)^k] ≈ ``|t|^k (1 + k(k-1)/(2 t²))`` for t → -∞. Accurate to ~1e-9 relative (scipy ``pbdv``).
    """
    k = float(k)
    t = float(t)
    if not k > -1.0:
        raise ConfigError(f"GW integral exponent k must be > -1; got {k!r}")
    if not math.isfinite(t):
        if t == math.inf:
            return 0.0
        raise ConfigError(f"standardised separation t must be finite or +inf; got {t!r}")
    if t >= _T_ZERO:
        return 0.0
    if t <= _T_NEG:
        # E[(s - t)^k] with s ~ N(0, 1) and |s| << |t|: binomial series to second order (rel. error ~ t^-4)
        a = -t
        return a**k * (1.0 + 0.5 * k * (k - 1.0) / (a * a))
    return math.gamma(k + 1.0) / _SQRT_2PI * math.exp(-0.25 * t * t) * float(pbdv(-k - 1.0, t)[0])


@fill(_DOC)
def gw_load(d: float, stats: SurfaceStats, E_star: float, A_n: float) -> float:
    """Asperity load W_a at separation d, N.

    Parameters
    ----------
    d : float
        Separation between the mean plane of the summits and the flat, m (may be negative).
    %(stats_E_star_A_n)s

    Returns
    -------
    gw_load : float
        W_a, N.
    """
    E_star = positive("E_star", E_star, "Pa")
    A_n = positive("A_n (nominal area)", A_n, "m^2")
    s = stats.sigma_s
    c = (4.0 / 3.0) * stats.n_asperity * A_n * E_star * math.sqrt(stats.beta) * s**1.5
    return c * gw_integral(1.5, d / s)


@fill(_DOC)
def gw_stiffness(d: float, stats: SurfaceStats, E_star: float, A_n: float) -> float:
    """Asperity normal contact stiffness k_r = -dW_a/dd at separation d, N/m (arguments: :func:`gw_load`).

    Parameters
    ----------
    d : float
        Separation between the mean plane of the summits and the flat, m.
    %(stats_E_star_A_n)s

    Returns
    -------
    gw_stiffness : float
        k_r, N/m.
    """
    E_star = positive("E_star", E_star, "Pa")
    A_n = positive("A_n (nominal area)", A_n, "m^2")
    s = stats.sigma_s
    c = 2.0 * stats.n_asperity * A_n * E_star * math.sqrt(stats.beta) * math.sqrt(s)
    return c * gw_integral(0.5, d / s)


@fill(_DOC)
def gw_area_fraction(d: float, stats: SurfaceStats) -> float:
    """Real-to-nominal contact area ratio τ = A_r / A_n = π n β σ_s F_1(d/σ_s) (-).

    Not clipped: GW (no interaction between summits) becomes meaningless as τ approaches 1.

    Parameters
    ----------
    %(d_stats)s

    Returns
    -------
    gw_area_fraction : float
        τ (dimensionless).
    """
    s = stats.sigma_s
    return math.pi * stats.n_asperity * stats.beta * s * gw_integral(1.0, d / s)


@dataclass(frozen=True)
class GreenwoodWilliamson:
    """Purely elastic (Hertz) summits: the closed forms above, in the interface of the asperity models.

    ``hardness`` and ``nu`` (optional) only serve the report: the plasticity index and the share of the
    load carried by summits past the yield-inception interference ω_c of Chang, Etsion & Bogy (1987),
    which the elastic model still treats as elastic (Greenwood & Williamson 1966: mostly plastic for
    ψ > 1).
    """

    E_star: float
    hardness: float | None = None
    nu: float = 0.3
    name: str = "gw"

    def __post_init__(self) -> None:
        positive("E_star", self.E_star, "Pa")
        if self.hardness is not None:
            positive("hardness", self.hardness, "Pa")

    def plasticity_index(self, stats: SurfaceStats) -> float:
        """ψ = (E*/H) (σ_s/β)^½ (-); nan without a hardness."""
        return math.nan if self.hardness is None else plasticity_index(stats, self.E_star, self.hardness)

    def integrals(self, d: float, stats: SurfaceStats, A_n: float) -> dict[str, float]:
        """Load W (N), stiffness k (N/m), real area A_r (m²) and the loads on summits past ω_c and past
        110 ω_c (N; nan without a hardness), as :meth:`itvms.contact.elastoplastic.KogutEtsion.integrals`."""
        load = gw_load(d, stats, self.E_star, A_n)
        past, full = self._past_yield(d, stats, A_n) if load > 0.0 else (0.0, 0.0)
        return {
            "load": load,
            "stiffness": gw_stiffness(d, stats, self.E_star, A_n),
            "area": gw_area_fraction(d, stats) * A_n,
            "plastic_load": past,
            "fully_plastic_load": full,
        }

    def _past_yield(self, d: float, stats: SurfaceStats, A_n: float) -> tuple[float, float]:
        if self.hardness is None:
            return math.nan, math.nan
        wc = critical_interference(stats.beta, self.E_star, self.hardness, self.nu)
        s = stats.sigma_s
        top = max(d, 0.0) + 10.0 * s - d
        if not top > wc:
            return 0.0, 0.0
        w, q = summit_nodes((wc, 110.0 * wc), d, s, top)
        P = (4.0 / 3.0) * self.E_star * math.sqrt(stats.beta) * w**1.5 * normal_density(d + w, s) * q
        c = stats.n_asperity * A_n
        return c * float(np.sum(np.where(w > wc, P, 0.0))), c * float(
            np.sum(np.where(w > 110.0 * wc, P, 0.0))
        )

    def load(self, d: float, stats: SurfaceStats, A_n: float) -> float:
        return gw_load(d, stats, self.E_star, A_n)

    def stiffness(self, d: float, stats: SurfaceStats, A_n: float) -> float:
        return gw_stiffness(d, stats, self.E_star, A_n)

    def area_fraction(self, d: float, stats: SurfaceStats) -> float:
        return gw_area_fraction(d, stats)

    def plastic_load_fraction(self, d: float, stats: SurfaceStats) -> float:
        """Share of the load on summits past ω_c (nan without a hardness)."""
        r = self.integrals(d, stats, 1.0)
        return r["plastic_load"] / r["load"] if r["load"] > 0.0 else 0.0
