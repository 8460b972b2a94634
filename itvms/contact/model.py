"""Contact stiffness of one lubricated, rough tooth contact: Johnson load sharing, GW asperities, oil film.

k_c = k_r + k_o  (asperity and oil-film stiffness in parallel, paper section 2.4).

Load sharing (Johnson, Greenwood & Poon 1972): the load per unit length w is carried by the fluid, w_f = w/γ1,
and by the asperities, w_a = w/γ2, with 1/γ1 + 1/γ2 = 1. Both pressures are spread over the Hertz zone in the
Hertz shape, so the fluid behaves as an EHL contact with load w/γ1 and modulus E'/γ1 (its Hertz half-width is
then the dry one, b_H(w, E')). The film callable gives the mean film h̄ of that fluid contact; the asperity
load is the GW load at the separation d = h̄ - y_s (y_s: mean summit height above the mean plane of heights, the
film thickness being measured between mean planes), on the nominal area A_n = 2 b_H × face width. The unknown
fluid fraction x = w_f / w solves

    g(x) = W_a(h̄(x w, x E')) / face_width - (1 - x) w = 0,   x in (0, 1],

(bracketed Brent root; g is increasing in x because the film thins as the fluid share grows).

References
----------
* Johnson K. L., Greenwood J. A., Poon S. Y., "A simple theory of asperity contact in elastohydrodynamic
  lubrication", Wear 19 (1972) 91–108.
* Greenwood J. A., Williamson J. B. P., Proc. R. Soc. Lond. A 295 (1966) 300–319.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from scipy.optimize import brentq

from itvms.checks import positive
from itvms.contact.asperity import GreenwoodWilliamson
from itvms.contact.elastoplastic import KogutEtsion
from itvms.contact.hertz import hertz_half_width
from itvms.contact.oilfilm import bulk_modulus, oil_film_stiffness
from itvms.contact.surface import SurfaceStats
from itvms.errors import ConfigError, ConvergenceError

__all__ = ["FilmFunction", "ContactState", "AsperityModel", "contact_stiffness"]

#: ``film(w_fluid [N/m], E_eff [Pa]) -> (h_mean [m], p_mean [Pa], b [m])``
FilmFunction = Callable[[float, float], tuple[float, float, float]]
#: a summit law in Greenwood–Williamson statistics (``model.asperity``, :mod:`itvms.contact.asperity_models`)
AsperityModel = GreenwoodWilliamson | KogutEtsion


@dataclass(frozen=True)
class ContactState:
    """Result of :func:`contact_stiffness` for one contact (SI units).

    Attributes
    ----------
    k_c : float
        Contact stiffness k_r + k_o, N/m.
    k_r : float
        GW asperity contact stiffness, N/m.
    k_o : float
        Average oil-film stiffness, N/m.
    h_mean : float
        Mean film thickness over the Hertz zone (of the fluid share), m.
    p_mean : float
        Mean fluid pressure over the Hertz zone, Pa.
    bulk_modulus : float
        Lubricant tangent bulk modulus at p_mean, Pa.
    tau : float
        Real (asperity) contact area fraction used in k_o, in [0, 1].
    asperity_load_fraction : float
        w_a / w = 1/γ2 (-).
    w : float
        Load per unit face width, N/m.
    w_film, w_asperity : float
        Fluid and asperity shares of w, N/m (w_film + w_asperity = w up to ``load_residual``).
    b_hertz : float
        Dry Hertz half-width b_H(w, E'), m.
    A_n : float
        Nominal contact area 2 b_H × face width, m².
    separation : float
        GW separation d = h_mean - y_s, m (nan when roughness is off).
    film_calls : int
        Number of calls of the film callable.
    load_residual : float
        (w_film + w_asperity - w) / w.
    regime : str
        ``"smooth"`` (roughness off), ``"full-film"`` (no asperity load), ``"mixed"`` (Johnson load
        sharing) or ``"boundary"`` (the asperities carry the whole load, see :func:`contact_stiffness`).
    plasticity_index : float
        Greenwood–Williamson ψ = (E*/H)(σ_s/β)^½ of the composite surface (nan when smooth or without
        a hardness).
    plastic_load_fraction : float
        Share of the asperity load on summits past yield inception ω_c (nan when smooth or without a
        hardness; with the elastic GW law: the share that law still treats as elastic).
    fully_plastic_load_fraction : float
        Share of the asperity load on summits past 110 ω_c (fully plastic, Kogut & Etsion 2002).
    asperity_model : str
        ``model.asperity`` name of the summit law ("" when smooth).
    """

    k_c: float
    k_r: float
    k_o: float
    h_mean: float
    p_mean: float
    bulk_modulus: float
    tau: float
    asperity_load_fraction: float
    w: float
    w_film: float
    w_asperity: float
    b_hertz: float
    A_n: float
    separation: float
    film_calls: int
    load_residual: float
    regime: str = "smooth"
    plasticity_index: float = math.nan
    plastic_load_fraction: float = math.nan
    fully_plastic_load_fraction: float = math.nan
    asperity_model: str = ""


def _call_film(film: FilmFunction, w: float, E: float) -> tuple[float, float, float]:
    try:
        h, p, b = film(w, E)
        h, p, b = float(h), float(p), float(b)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConvergenceError(
            f"film callable must return (h_mean, p_mean, b) as three numbers; failed for w = {w!r} N/m, "
            f"E = {E!r} Pa: {exc}"
        ) from exc
    if not (math.isfinite(h) and h > 0.0 and math.isfinite(p) and p >= 0.0 and math.isfinite(b) and b > 0.0):
        raise ConvergenceError(
            f"film callable returned h_mean = {h!r} m (expected > 0), p_mean = {p!r} Pa (expected >= 0), "
            f"b = {b!r} m (expected > 0) for w = {w!r} N/m, E = {E!r} Pa"
        )
    return h, p, b


def contact_stiffness(
    w: float,
    R: float,
    face_width: float,
    E_reduced: float,
    B0: float,
    B0_prime: float,
    stats: SurfaceStats | None,
    film: FilmFunction,
    *,
    roughness: bool = True,
    asperity: AsperityModel | None = None,
    x_min: float = 1e-6,
    rtol: float = 1e-12,
) -> ContactState:
    """Contact stiffness k_c = k_r + k_o of one lubricated (rough) line contact.

    Parameters
    ----------
    w : float
        Normal load per unit face width, N/m.
    R : float
        Equivalent radius of curvature at the contact, m.
    face_width : float
        Face width, m.
    E_reduced : float
        EHL reduced modulus E' = 2/[(1-ν1²)/E1 + (1-ν2²)/E2], Pa (the summits use E* = E'/2).
    B0 : float
        Lubricant bulk modulus at ambient pressure, Pa.
    B0_prime : float
        Pressure derivative of the bulk modulus at ambient pressure (-).
    stats : SurfaceStats or None
        Composite roughness statistics (both flanks, see :func:`itvms.contact.surface.composite_stats`);
        ignored (may be None) when ``roughness`` is False.
    film : callable
        ``film(w_fluid, E_eff) -> (h_mean, p_mean, b)``: mean film thickness (m) and mean pressure (Pa)
        over the Hertz zone of a smooth EHL line contact with load w_fluid (N/m) and reduced modulus E_eff.
    roughness : bool
        False: smooth surfaces, k_r = 0, τ = 0, the whole load on the film (one film call).
    asperity : AsperityModel, optional
        Summit law: :class:`~itvms.contact.asperity.GreenwoodWilliamson` (elastic) or
        :class:`~itvms.contact.elastoplastic.KogutEtsion`; default elastic GW with E* = E'/2.
    x_min : float
        Smallest fluid load fraction tried when bracketing the load-sharing root, in (0, 0.5).
    rtol : float
        Relative tolerance on the fluid fraction in the root find.

    Returns
    -------
    ContactState

    Raises
    ------
    ConfigError
        Bad parameter (named, with the expected range).
    ConvergenceError
        The film callable failed, or the asperities cannot carry the load in the boundary limit.

    Notes
    -----
    If the asperity load exceeds (1 - x_min) w even at the fluid fraction x_min, the fluid share is
    negligible (boundary lubrication): the separation then solves W_a(d) = w × face width, the film is the
    gap between mean planes h = d + y_s, at the ambient-pressure bulk modulus B0 (``regime="boundary"``).
    """
    w, R, face_width, E_reduced, B0, B0_prime = _checked_inputs(
        w, R, face_width, E_reduced, B0, B0_prime, film, x_min
    )
    b_h = hertz_half_width(w, R, E_reduced)
    A_n = 2.0 * b_h * face_width
    if not roughness:
        h, p, _ = _call_film(film, w, E_reduced)
        B = bulk_modulus(p, B0, B0_prime)
        k_o = oil_film_stiffness(B, A_n, h, 0.0)
        return ContactState(k_o, 0.0, k_o, h, p, B, 0.0, 0.0, w, w, 0.0, b_h, A_n, math.nan, 1, 0.0)
    if not isinstance(stats, SurfaceStats):
        raise ConfigError(f"stats must be a SurfaceStats when roughness is on; got {stats!r}")
    law = GreenwoodWilliamson(0.5 * E_reduced) if asperity is None else asperity
    share = _LoadSharing(w, face_width, E_reduced, A_n, stats, film, law)
    return _shared_state(share, stats, x_min, rtol, b_h, B0, B0_prime)


def _checked_inputs(w, R, face_width, E_reduced, B0, B0_prime, film, x_min) -> tuple[float, ...]:
    """The positive inputs of :func:`contact_stiffness` as floats; ``film`` and ``x_min`` checked
    (a named error otherwise)."""
    if not callable(film):
        raise ConfigError(f"film must be a callable film(w, E) -> (h_mean, p_mean, b); got {film!r}")
    if not 0.0 < x_min < 0.5:
        raise ConfigError(f"x_min must be in (0, 0.5); got {x_min!r}")
    return (
        positive("w (load per unit length)", w, "N/m"),
        positive("R (equivalent radius)", R, "m"),
        positive("face_width", face_width, "m"),
        positive("E_reduced", E_reduced, "Pa"),
        positive("B0", B0, "Pa"),
        positive("B0_prime", B0_prime, "-"),
    )


def _shared_state(share, stats: SurfaceStats, x_min: float, rtol: float, b_h, B0, B0_prime) -> ContactState:
    """Solve the load sharing (mixed, or boundary when the fluid share is negligible) and its state."""
    x, regime = share.solve(x_min, rtol)
    if regime == "boundary":
        d, h, p, wa = share.boundary()
        x = 0.0
    else:
        h, p, _ = share.fluid(x)
        d = h - stats.summit_height
        wa = share.w_asp(x)
    return _state(share, x, regime, d, h, p, wa, b_h, B0, B0_prime)


class _LoadSharing:
    """Johnson, Greenwood & Poon (1972) split of the load w between the fluid (share x) and the summits."""

    def __init__(self, w, face_width, E_reduced, A_n, stats: SurfaceStats, film: FilmFunction, law):
        self.w, self.face_width, self.E, self.A_n = w, face_width, E_reduced, A_n
        self.stats, self.film, self.law = stats, film, law
        self.calls = 0
        self._cache: dict[float, tuple[float, float, float]] = {}

    def fluid(self, x: float) -> tuple[float, float, float]:
        """(h_mean, p_mean, b) of the fluid share x of the load (at the modulus x E')."""
        if x not in self._cache:
            self.calls += 1
            self._cache[x] = _call_film(self.film, x * self.w, x * self.E)
        return self._cache[x]

    def w_asp(self, x: float) -> float:
        """Asperity load per unit face width at the separation of the fluid share x, N/m."""
        d = self.fluid(x)[0] - self.stats.summit_height
        return self.law.load(d, self.stats, self.A_n) / self.face_width

    def g(self, x: float) -> float:
        return self.w_asp(x) - (1.0 - x) * self.w

    def solve(self, x_min: float, rtol: float) -> tuple[float, str]:
        """Fluid fraction x and the regime (bracketed Brent root of g; g increases with x)."""
        if self.g(1.0) <= 0.0:  # asperity load at the full-film separation underflows: no asperity contact
            return 1.0, "full-film"
        lo = 0.5
        while self.g(lo) >= 0.0 and lo > x_min:
            lo = max(lo * 0.1, x_min)
        if self.g(lo) >= 0.0:
            return 0.0, "boundary"
        hi = 1.0 if lo == 0.5 else min(1.0, lo * 10.0)
        return brentq(self.g, lo, hi, xtol=1e-300, rtol=max(rtol, 4.5e-16), maxiter=200), "mixed"

    def boundary(self) -> tuple[float, float, float, float]:
        """(d, h, p, w_a) when the summits carry the load alone: W_a(d) = w b, oil in the gap at p = 0."""
        s, wb = self.stats.sigma_s, self.w * self.face_width

        def f(t: float) -> float:
            return self.law.load(t * s, self.stats, self.A_n) - wb

        if f(-30.0) <= 0.0:
            raise ConvergenceError(
                f"asperities cannot carry the load w = {self.w!r} N/m within 30 sigma_s of compression; "
                f"check the roughness statistics (sigma_s = {s!r} m, n = {self.stats.n_asperity!r} 1/m^2)"
            )
        d = brentq(f, -30.0, 37.0, xtol=1e-14, rtol=1e-14, maxiter=200) * s
        h = d + self.stats.summit_height
        if not h > 0.0:
            raise ConvergenceError(
                f"boundary-lubrication limit gives a non-positive mean-plane gap h = {h!r} m "
                f"at w = {self.w!r} N/m (asperities flattened beyond the GW range); sigma_s = {s!r} m"
            )
        return d, h, 0.0, self.w


def _state(share: _LoadSharing, x, regime, d, h, p, wa, b_h, B0, B0_prime) -> ContactState:
    """The :class:`ContactState` of a solved load sharing."""
    law, stats, w = share.law, share.stats, share.w
    ints = law.integrals(d, stats, share.A_n)
    tau = min(max(ints["area"] / share.A_n, 0.0), 1.0)
    B = bulk_modulus(p, B0, B0_prime)
    k_o = oil_film_stiffness(B, share.A_n, h, tau) if tau < 1.0 else 0.0
    load = ints["load"]
    w_film = x * w
    return ContactState(
        k_c=ints["stiffness"] + k_o,
        k_r=ints["stiffness"],
        k_o=k_o,
        h_mean=h,
        p_mean=p,
        bulk_modulus=B,
        tau=tau,
        asperity_load_fraction=wa / w,
        w=w,
        w_film=w_film,
        w_asperity=wa,
        b_hertz=b_h,
        A_n=share.A_n,
        separation=d,
        film_calls=share.calls,
        load_residual=(w_film + wa - w) / w,
        regime=regime,
        plasticity_index=law.plasticity_index(stats),
        plastic_load_fraction=ints["plastic_load"] / load if load > 0.0 else 0.0,
        fully_plastic_load_fraction=ints["fully_plastic_load"] / load if load > 0.0 else 0.0,
        asperity_model=law.name,
    )
