"""Weierstrass–Mandelbrot fractal tooth surface and its asperity statistics.

The surface is the Ausloos–Berman form of the 3-D W–M function used by Yan & Komvopoulos (1998) and by
the paper (Zhou et al., Machines 2026, 14, 759, section 2.1):

.. math::

    z(x, y) = L \\left(\\frac{G}{L}\\right)^{D-2} \\left(\\frac{\\ln\\gamma}{M}\\right)^{1/2}
              \\sum_{m=1}^{M} \\sum_{n=0}^{n_{max}} \\gamma^{(D-3)n}
              \\left\\{\\cos\\phi_{mn} - \\cos\\left[\\frac{2\\pi\\gamma^n r}{L}
              \\cos\\left(\\theta - \\frac{\\pi m}{M}\\right) + \\phi_{mn}\\right]\\right\\}

with :math:`r\\cos(\\theta - \\theta_m) = x\\cos\\theta_m + y\\sin\\theta_m`, so every term is a plane wave
(a "ridge") of wave number :math:`k_n = 2\\pi\\gamma^n/L` travelling in direction
:math:`\\theta_m = \\pi m/M`.
``x`` is the rolling direction (along the tooth profile), ``y`` the face-width direction.

Units: SI (metres) everywhere. The run configuration gives ``surface.G`` in the unit of ``surface.L_mm``
(millimetres); :func:`itvms.assembly.assemble` converts it (see ``docs/model/contact.md`` for why).

Asperity statistics follow Nayak (1971), Bush, Gibson & Thomas (1975) and McCool (1986) for an isotropic
Gaussian surface described by the profile spectral moments :math:`m_0, m_2, m_4`.

References
----------
* Yan W., Komvopoulos K., "Contact analysis of elastic-plastic fractal surfaces", J. Appl. Phys. 84 (1998)
  3617–3624.
* Ausloos M., Berman D. H., "A multivariate Weierstrass–Mandelbrot function", Proc. R. Soc. Lond. A 400
  (1985) 331–350.
* Nayak P. R., "Random process model of rough surfaces", J. Lubr. Technol. 93 (1971) 398–407.
* McCool J. I., "Comparison of models for the contact of rough surfaces", Wear 107 (1986) 37–60.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from itvms.errors import ConfigError

__all__ = [
    "DEFAULT_CUTOFF_M",
    "WMSurface",
    "SurfaceStats",
    "wm_surface",
    "surface_stats",
    "stats_from_moments",
    "window_stats",
    "composite_stats",
]

#: default short-wavelength cut-off L_s of the W–M series, m (lateral resolution of an optical profiler)
DEFAULT_CUTOFF_M = 1e-6
#: Nayak's lower bound on the bandwidth parameter for which the summit-height variance is positive
_ALPHA_MIN = 0.8968
#: sample chunk size for the (points x waves) evaluation, keeps the temporary arrays near 8 MB
_CHUNK = 1 << 20


def _finite(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a real number; got {value!r}") from None
    if not math.isfinite(v):
        raise ConfigError(f"{name} must be finite; got {value!r}")
    return v


@dataclass(frozen=True, eq=False)
class WMSurface:
    """One realisation of the Ausloos–Berman W–M surface (immutable).

    Build it with :func:`wm_surface`. Heights and lengths in metres.

    Attributes
    ----------
    D : float
        Fractal dimension, 2 < D < 3 (-).
    G : float
        Characteristic scale (fractal roughness) parameter, m.
    L : float
        Sampling length = longest wavelength of the series, m.
    gamma : float
        Frequency density parameter γ > 1 (-).
    ridges : int
        Number M of superposed ridges (directions θ_m = π m / M).
    n_max : int
        Highest frequency index, ``floor(ln(L / L_s) / ln γ)``.
    cutoff : float
        Short-wavelength cut-off L_s, m.
    seed : int
        Seed of the ``numpy.random.Generator`` (PCG64) that drew the phases.
    phases : numpy.ndarray
        (M, n_max + 1) random phases φ_mn, uniform on [0, 2π), read-only.
    """

    D: float
    G: float
    L: float
    gamma: float
    ridges: int
    n_max: int
    cutoff: float
    seed: int
    phases: np.ndarray = field(repr=False)

    # ------------------------------------------------------------------ derived constants
    @property
    def amplitude(self) -> float:
        """Prefactor C = L (G/L)^(D-2) (ln γ / M)^(1/2), m."""
        return self.L * (self.G / self.L) ** (self.D - 2.0) * math.sqrt(math.log(self.gamma) / self.ridges)

    @property
    def wavenumbers(self) -> np.ndarray:
        """k_n = 2π γ^n / L for n = 0..n_max, rad/m."""
        return 2.0 * math.pi * self.gamma ** np.arange(self.n_max + 1) / self.L

    @property
    def weights(self) -> np.ndarray:
        """a_n = γ^((D-3) n), the relative amplitude of frequency n (-)."""
        return self.gamma ** ((self.D - 3.0) * np.arange(self.n_max + 1))

    @property
    def directions(self) -> np.ndarray:
        """Ridge directions θ_m = π m / M, m = 1..M, rad."""
        return math.pi * np.arange(1, self.ridges + 1) / self.ridges

    @property
    def mean_offset(self) -> float:
        """Constant term C Σ a_n cos φ_mn of the paper's form (its ensemble mean height), m."""
        return float(self.amplitude * np.sum(self.weights[None, :] * np.cos(self.phases)))

    # ------------------------------------------------------------------ evaluation
    def _waves(self, x: np.ndarray, y: np.ndarray, orders: tuple[int, ...]) -> list[np.ndarray]:
        """For each j in ``orders``: Σ_waves d^j/dx^j [-a cos(k (x cosθ + y sinθ) + φ)], without the factor C."""
        th = self.directions
        kx = (np.cos(th)[:, None] * self.wavenumbers[None, :]).ravel()  # (K,)
        ky = (np.sin(th)[:, None] * self.wavenumbers[None, :]).ravel()
        a = np.broadcast_to(self.weights[None, :], self.phases.shape).ravel()
        ph = self.phases.ravel()
        # d^j/dx^j cos(arg) = kx^j cos(arg + j π/2) = kx^j × (cos, -sin, -cos, sin)[j mod 4](arg)
        sign = (1.0, -1.0, -1.0, 1.0)
        coefs = [-a * kx**j * sign[j % 4] for j in orders]
        outs = [np.empty(x.size, dtype=float) for _ in orders]
        xf, yf = x.ravel(), y.ravel()
        step = max(1, _CHUNK // kx.size)
        for i in range(0, xf.size, step):
            arg = np.outer(xf[i : i + step], kx)
            arg += np.outer(yf[i : i + step], ky)
            arg += ph
            c = np.cos(arg) if any(j % 2 == 0 for j in orders) else None
            s = np.sin(arg) if any(j % 2 == 1 for j in orders) else None
            for out, j, coef in zip(outs, orders, coefs, strict=True):
                out[i : i + step] = (c if j % 2 == 0 else s) @ coef
        return [o.reshape(x.shape) for o in outs]

    def height(self, x: Any, y: Any, *, centred: bool = True) -> np.ndarray:
        """Surface height z(x, y), m.

        Parameters
        ----------
        x, y : array_like
            Coordinates, m (broadcast against each other).
        centred : bool
            If True (default) drop the constant Σ cos φ_mn term, so that z has zero ensemble mean; if False
            return the paper's form exactly (z(0, 0) = 0).
        """
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        z = self.amplitude * self._waves(xb, yb, (0,))[0]
        return z if centred else z + self.mean_offset

    def _tile(self, x: np.ndarray, tiling: str) -> np.ndarray:
        if tiling == "none":
            return x
        if tiling == "periodic":
            return np.mod(x, self.L)
        if tiling == "reflect":
            t = np.mod(x, 2.0 * self.L)
            return np.where(t > self.L, 2.0 * self.L - t, t)
        raise ConfigError(f"tiling must be one of 'periodic', 'reflect', 'none'; got {tiling!r}")

    def profile(
        self, x: Any, y: float = 0.0, *, tiling: str = "periodic", centred: bool = True
    ) -> np.ndarray:
        """Trace z(x) along the rolling direction at face-width position ``y``, m.

        Parameters
        ----------
        x : array_like
            Position along the tooth profile, m.
        y : float
            Face-width position of the trace, m.
        tiling : {"periodic", "reflect", "none"}
            How the L x L patch covers a longer profile: ``"periodic"`` evaluates at x mod L (period L, a
            height jump at every tile edge because the W–M series is not L-periodic), ``"reflect"`` mirrors
            every other tile (continuous, period 2L), ``"none"`` evaluates the series at x itself.
        centred : bool
            See :meth:`height`.
        """
        xt = self._tile(np.asarray(x, dtype=float), tiling)
        return self.height(xt, np.full_like(xt, float(y)), centred=centred)

    def profile_derivative(
        self, x: Any, y: float = 0.0, order: int = 1, *, tiling: str = "none"
    ) -> np.ndarray:
        """Analytic x-derivative d^order z / dx^order of the trace, m^(1-order).

        With ``tiling="reflect"`` the sign of odd derivatives flips on mirrored tiles.
        """
        if order not in (0, 1, 2, 3, 4):
            raise ConfigError(f"order must be an integer in [0, 4]; got {order!r}")
        x = np.asarray(x, dtype=float)
        xt = self._tile(x, tiling)
        d = self.amplitude * self._waves(xt, np.full_like(xt, float(y)), (order,))[0]
        if tiling == "reflect" and order % 2 == 1:
            flipped = np.mod(x, 2.0 * self.L) > self.L
            d = np.where(flipped, -d, d)
        return d


def wm_surface(
    D: float,
    G: float,
    L: float,
    *,
    seed: int,
    gamma: float = 1.5,
    ridges: int = 10,
    cutoff: float = DEFAULT_CUTOFF_M,
) -> WMSurface:
    """Build a reproducible W–M surface.

    Parameters
    ----------
    D : float
        Fractal dimension, 2 < D < 3.
    G : float
        Characteristic scale, m, 0 < G < L.
    L : float
        Sampling length (longest wavelength), m.
    seed : int
        Seed of ``numpy.random.default_rng``; the phases φ_mn are drawn row by row (ridge m, frequency n).
    gamma : float
        Frequency density, γ > 1 (1.5 is the usual choice for phase randomness and spectral density).
    ridges : int
        Number of ridges M ≥ 1 (M ≥ 3 makes the second and fourth spectral moments isotropic).
    cutoff : float
        Short-wavelength cut-off L_s, m, 0 < L_s < L: n_max = floor(ln(L / L_s) / ln γ).

    Returns
    -------
    WMSurface

    Raises
    ------
    ConfigError
        If a parameter is outside the range above.
    """
    D = _finite("D", D)
    G = _finite("G", G)
    L = _finite("L", L)
    gamma = _finite("gamma", gamma)
    cutoff = _finite("cutoff", cutoff)
    if not 2.0 < D < 3.0:
        raise ConfigError(f"D (fractal dimension) must be in (2, 3); got {D!r}")
    if not L > 0.0:
        raise ConfigError(f"L (sampling length) must be > 0 m; got {L!r}")
    if not 0.0 < G < L:
        raise ConfigError(f"G (characteristic scale) must be in (0, L = {L!r}) m; got {G!r}")
    if not 1.0 < gamma <= 10.0:
        raise ConfigError(f"gamma must be in (1, 10]; got {gamma!r}")
    if isinstance(ridges, bool) or not isinstance(ridges, int | np.integer) or not 1 <= ridges <= 1000:
        raise ConfigError(f"ridges must be an integer in [1, 1000]; got {ridges!r}")
    if not 0.0 < cutoff < L:
        raise ConfigError(f"cutoff (short-wavelength limit L_s) must be in (0, L = {L!r}) m; got {cutoff!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed must be a non-negative integer; got {seed!r}")
    n_max = int(math.floor(math.log(L / cutoff) / math.log(gamma) + 1e-12))
    if n_max > 200:
        raise ConfigError(
            f"cutoff gives n_max = {n_max} > 200 frequencies (L/L_s too large); got cutoff {cutoff!r}"
        )
    rng = np.random.default_rng(int(seed))
    phases = rng.uniform(0.0, 2.0 * math.pi, size=(int(ridges), n_max + 1))
    phases.setflags(write=False)
    return WMSurface(D, G, L, gamma, int(ridges), n_max, cutoff, int(seed), phases)


# ---------------------------------------------------------------------------------------------
# statistics


@dataclass(frozen=True)
class SurfaceStats:
    """Roughness and Greenwood–Williamson asperity parameters of a (composite) surface.

    Attributes
    ----------
    Rq : float
        RMS height σ = √m0, m.
    Ra : float
        Arithmetic mean height, m.
    m0, m2, m4 : float
        Profile spectral moments: variance of height (m²), of slope (-), of curvature (1/m²).
    alpha : float
        Nayak bandwidth parameter m0 m4 / m2² (-).
    sigma_s : float
        Standard deviation of summit heights, σ_s = σ (1 - 0.8968/α)^(1/2), m.
    summit_height : float
        Mean summit height above the mean plane of heights, y_s = 4 σ / (π α)^(1/2), m.
    n_asperity : float
        Summit density (per unit area) n = m4 / (6π√3 m2), 1/m².
    beta : float
        Mean summit radius of curvature β = (3/8) (π / m4)^(1/2), m.
    """

    Rq: float
    Ra: float
    m0: float
    m2: float
    m4: float
    alpha: float
    sigma_s: float
    summit_height: float
    n_asperity: float
    beta: float

    @property
    def n_beta_sigma(self) -> float:
        """GW dimensionless product n β σ_s (-)."""
        return self.n_asperity * self.beta * self.sigma_s


def stats_from_moments(m0: float, m2: float, m4: float, *, Ra: float | None = None) -> SurfaceStats:
    """Nayak / McCool asperity parameters of an isotropic Gaussian surface from its spectral moments.

    Parameters
    ----------
    m0 : float
        Height variance, m².
    m2 : float
        Slope variance (-).
    m4 : float
        Curvature variance, 1/m².
    Ra : float, optional
        Arithmetic mean height, m; default √(2/π) √m0 (Gaussian heights).

    Returns
    -------
    SurfaceStats

    Raises
    ------
    ConfigError
        If a moment is not positive or α = m0 m4 / m2² ≤ 0.8968 (no real summit-height variance).

    Notes
    -----
    n = m4/(6π√3 m2), β = 0.375 √(π/m4), σ_s² = (1 - 0.8968/α) m0, y_s = 4√m0/√(πα)
    (Nayak 1971; Bush, Gibson & Thomas 1975; McCool 1986, Table 1).
    """
    for name, v in (("m0", m0), ("m2", m2), ("m4", m4)):
        if not (math.isfinite(v) and v > 0.0):
            raise ConfigError(f"spectral moment {name} must be finite and > 0; got {v!r}")
    alpha = m0 * m4 / (m2 * m2)
    if alpha <= _ALPHA_MIN:
        raise ConfigError(
            f"bandwidth parameter alpha = m0*m4/m2^2 must be > {_ALPHA_MIN} for the Gaussian summit model; "
            f"got {alpha!r}"
        )
    sigma = math.sqrt(m0)
    return SurfaceStats(
        Rq=sigma,
        Ra=math.sqrt(2.0 / math.pi) * sigma if Ra is None else float(Ra),
        m0=m0,
        m2=m2,
        m4=m4,
        alpha=alpha,
        sigma_s=sigma * math.sqrt(1.0 - _ALPHA_MIN / alpha),
        summit_height=4.0 * sigma / math.sqrt(math.pi * alpha),
        n_asperity=m4 / (6.0 * math.pi * math.sqrt(3.0) * m2),
        beta=0.375 * math.sqrt(math.pi / m4),
    )


def surface_stats(surface: WMSurface) -> SurfaceStats:
    """Ensemble (closed-form) statistics of the trace along x of a W–M surface.

    Over the random phases every wave is an independent zero-mean term of variance C² a_n² / 2, so

    m0 = C²/2 Σ_m Σ_n a_n²,  m2 = C²/2 Σ_m Σ_n a_n² k_n² cos²θ_m,  m4 = C²/2 Σ_m Σ_n a_n² k_n⁴ cos⁴θ_m,

    independent of the seed. m0 is the areal (and, up to the ridge normal to x, the profile) height variance.
    Ra assumes Gaussian heights.

    Parameters
    ----------
    surface : WMSurface
        The Weierstrass–Mandelbrot surface (G, L in m; D dimensionless).

    Returns
    -------
    SurfaceStats
        Spectral moments (m^2, dimensionless, 1/m^2), summit density (1/m^2), radius (m), height
        deviation (m), Ra (m).
    """
    C2 = surface.amplitude**2
    a2 = surface.weights**2
    k = surface.wavenumbers
    c = np.cos(surface.directions)
    m0 = 0.5 * C2 * surface.ridges * float(np.sum(a2))
    m2 = 0.5 * C2 * float(np.sum(c**2)) * float(np.sum(a2 * k**2))
    m4 = 0.5 * C2 * float(np.sum(c**4)) * float(np.sum(a2 * k**4))
    return stats_from_moments(m0, m2, m4)


def window_stats(
    surface: WMSurface,
    x_center: float,
    width: float,
    *,
    y: float = 0.0,
    detrend: str = "linear",
    tiling: str = "periodic",
    points_per_cutoff: float = 4.0,
) -> SurfaceStats:
    """Local roughness statistics of the trace in the window [x_center - width/2, x_center + width/2].

    Use the Hertz contact width 2 b_H as ``width`` and the contact position along the tooth profile as
    ``x_center``; the W–M patch is tiled along the profile (see :meth:`WMSurface.profile`).

    Parameters
    ----------
    surface : WMSurface
    x_center : float
        Window centre along the profile, m.
    width : float
        Window width, m, at least 4 cut-off lengths.
    y : float
        Face-width position of the trace, m.
    detrend : {"linear", "mean"}
        Removed from the heights before m0 (and the fitted slope from the slopes before m2): wavelengths much
        longer than the window act as the local shape of the flank, not as roughness.
    tiling : {"periodic", "reflect", "none"}
        See :meth:`WMSurface.profile`.
    points_per_cutoff : float
        Samples per cut-off length L_s (≥ 2); heights and their derivatives are evaluated analytically.

    Returns
    -------
    SurfaceStats
        m0 = mean (z - trend)², m2 = mean (z' - trend')², m4 = mean z''², ``Ra = mean |z - trend|``.
    """
    x_center = _finite("x_center", x_center)
    width = _finite("width", width)
    if not 4.0 * surface.cutoff <= width <= 100.0 * surface.L:
        raise ConfigError(
            f"width must be in [4 cutoff, 100 L] = [{4 * surface.cutoff!r}, {100 * surface.L!r}] m; "
            f"got {width!r}"
        )
    if detrend not in ("linear", "mean"):
        raise ConfigError(f"detrend must be 'linear' or 'mean'; got {detrend!r}")
    if not 2.0 <= points_per_cutoff <= 64.0:
        raise ConfigError(f"points_per_cutoff must be in [2, 64]; got {points_per_cutoff!r}")
    n = max(64, int(math.ceil(width / surface.cutoff * points_per_cutoff)) + 1)
    x = x_center + np.linspace(-0.5 * width, 0.5 * width, n)
    xt = surface._tile(x, tiling)
    z, dz, d2z = (surface.amplitude * v for v in surface._waves(xt, np.full_like(xt, float(y)), (0, 1, 2)))
    if tiling == "reflect":
        dz = np.where(np.mod(x, 2.0 * surface.L) > surface.L, -dz, dz)
    if detrend == "linear":
        xi = x - x_center
        slope, intercept = np.polyfit(xi, z, 1)
        zr = z - (slope * xi + intercept)
        dzr = dz - slope
    else:
        zr = z - z.mean()
        dzr = dz
    return stats_from_moments(
        float(np.mean(zr**2)), float(np.mean(dzr**2)), float(np.mean(d2z**2)), Ra=float(np.mean(np.abs(zr)))
    )


def composite_stats(a: SurfaceStats, b: SurfaceStats) -> SurfaceStats:
    """Statistics of the sum (composite) of two independent rough surfaces.

    The composite of two uncorrelated surfaces against a flat is the usual reduction of a rough-on-rough
    contact (Greenwood & Tripp 1970/71): the spectral moments add, m_i = m_i^(a) + m_i^(b), and the
    asperity parameters follow from :func:`stats_from_moments` (Ra from the Gaussian relation).

    Parameters
    ----------
    a, b : SurfaceStats
        The two surfaces' statistics (SI).

    Returns
    -------
    SurfaceStats
        The composite surface's statistics (SI).
    """
    return stats_from_moments(a.m0 + b.m0, a.m2 + b.m2, a.m4 + b.m4)
