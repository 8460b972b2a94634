"""Steady isothermal line-contact EHL: Newton-Raphson on the coupled (pressure, h0) system.

Equations (dimensional; paper section 2.2, after Dowson & Higginson and Houpert & Hamrock)::

    d/dx( rho h^3/(12 eta) dp/dx ) = u d(rho h)/dx          Reynolds, u = entrainment speed
    h(x) = h0 + x^2/(2R) - z_r(x) - (4/(pi E')) int p(s) ln|x - s| ds
    int p dx = w                                               load balance
    p >= 0,  Reynolds residual >= 0,  p * residual = 0         cavitation (complementarity)

Hertz-dimensionless form (X = x/b, P = p/p_H, H = h R/b^2, ``rho_ = rho/rho0``, ``eta_ = eta/eta0``)::

    d/dX( eps dP/dX ) = d(rho_ H)/dX,   eps = rho_ H^3 / (eta_ lambda),
    lambda = 12 eta0 u R^2 / (b^3 p_H)
    H = H0 + X^2/2 - Z_r + D @ P           (D: exact piecewise-linear log kernel, see kernel.py)
    sum_trapezoid(P) dX = pi/2

Discretisation on a uniform grid: conservative second-order Poiseuille term with face coefficients
eps_{i+1/2} = (eps_i + eps_{i+1})/2, second-order upwind (backward) wedge term
(3 q_i - 4 q_{i-1} + q_{i-2})/(2 dX), ``q = rho_ H`` (first-order at the first interior node),
P = 0 at both ends of the domain. The cavitation condition is written as the Fischer-Burmeister
equation phi(P_i, s_i G_i) = 0 with G_i the (sign-flipped, scaled) Reynolds residual and solved
together with the load balance by a damped semismooth Newton method with a dense analytic Jacobian,
started by nested iteration on coarser grids (cold) or from a previous solution (warm).
See docs/model/ehl.md.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from itvms.checks import positive
from itvms.contact.ehl._blas import single_thread_blas
from itvms.contact.ehl.formulas import pan_hamrock
from itvms.contact.ehl.kernel import deformation_matrix
from itvms.contact.ehl.lubricant import Lubricant, roelands_alpha
from itvms.contact.ehl.newton import _newton, _System
from itvms.contact.hertz import hertz_line_contact
from itvms.errors import ConfigError, ConvergenceError

__all__ = ["EHLResult", "solve_line_contact", "H_FLOOR_M"]

#: default film-thickness floor in the Reynolds coefficients [m] (a few molecular layers of oil)
H_FLOOR_M = 1e-9

#: coarsest grid of the nested cold start
_COARSEST = 48
#: Newton iterations allowed to a warm start before falling back to a cold start
_WARM_BUDGET = 25
#: Newton iterations allowed to one stage of the roughness continuation
_STAGE_BUDGET = 80
#: ... and abandoned when its correction is still > 0.3 after this many
_STAGE_STALL = 40


@dataclass(frozen=True, eq=False)
class EHLResult:
    """Converged line-contact EHL solution (SI units).

    Attributes
    ----------
    x : ndarray
        Grid coordinates [m], x = 0 at the Hertz centre, flow in +x.
    p : ndarray
        Film pressure [Pa] (>= 0; exactly 0 in the cavitated outlet).
    h : ndarray
        Film thickness [m], ``max(gap, h_floor)``.
    h0 : float
        Rigid-body approach constant [m] (includes the arbitrary constant of the log kernel).
    h_central, h_min, h_mean : float
        Film at x = 0, minimum film over the grid, and mean film over the Hertz zone ``|x| <= b`` [m].
    p_mean, p_max : float
        Mean pressure over ``|x| <= b`` and maximum pressure [Pa].
    b_hertz, p_hertz : float
        Hertz half-width [m] and Hertz peak pressure [Pa] of the same load.
    w, R, u, E_reduced : float
        Inputs: load per length [N/m], reduced radius [m], entrainment speed [m/s], reduced modulus [Pa].
    iterations : int
        Newton iterations (all continuation stages included).
    residual : float
        Relative size of the last (full) Newton correction, sum|dP| / sum|P| (the paper's criterion).
    converged : bool
        Always True for a returned result (``residual < tol``); non-convergence raises
        :class:`itvms.errors.ConvergenceError`.
    contact_fraction : float
        Fraction of the grid nodes in the Hertz zone ``|x| <= b`` where the film is at the floor (asperity
        contact); 0 for a smooth surface.
    wall_s : float
        Wall-clock solve time [s].
    """

    x: np.ndarray
    p: np.ndarray
    h: np.ndarray
    h0: float
    h_central: float
    h_min: float
    h_mean: float
    p_mean: float
    p_max: float
    b_hertz: float
    p_hertz: float
    w: float
    R: float
    u: float
    E_reduced: float
    iterations: int
    residual: float
    converged: bool
    contact_fraction: float
    wall_s: float

    def summary(self) -> dict:
        """Scalar fields as a JSON-friendly dict."""
        keys = (
            "h0 h_central h_min h_mean p_mean p_max b_hertz p_hertz w R u E_reduced iterations residual "
            "converged contact_fraction wall_s"
        ).split()
        return {k: getattr(self, k) for k in keys}


# ---------------------------------------------------------------------------------------------
# input checks


def _check_range(name: str, value, lo: float, hi: float, text: str) -> float:
    """``value`` as a float inside the interval described by ``text`` (closed unless "(" / ")")."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number in {text}; got {value!r}") from None
    lo_ok = v > lo if text.startswith("(") else v >= lo
    hi_ok = v < hi if text.endswith(")") else v <= hi
    if not (math.isfinite(v) and lo_ok and hi_ok):
        raise ConfigError(f"{name} must be in {text}; got {value!r}")
    return v


def _check_args(
    w, R, u, E_reduced, lubricant, nodes, x_in, x_out, tol, max_iter, h_floor
) -> tuple[float, float, float, float, int, float, float, float, int, float]:
    w = positive("w (load per unit length, N/m)", w)
    R = positive("R (reduced radius, m)", R)
    u = positive("u (entrainment speed, m/s)", u)
    E = positive("E_reduced (reduced modulus, Pa)", E_reduced)
    if not isinstance(lubricant, Lubricant):
        raise ConfigError(f"lubricant must be an itvms.contact.ehl.Lubricant; got {type(lubricant).__name__}")
    if isinstance(nodes, bool) or not isinstance(nodes, int | np.integer) or not (33 <= nodes <= 16385):
        raise ConfigError(f"nodes must be an integer in [33, 16385]; got {nodes!r}")
    x_in = _check_range("x_in (inlet, Hertz half-widths)", x_in, -50.0, -1.0, "[-50, -1)")
    x_out = _check_range("x_out (outlet, Hertz half-widths)", x_out, 1.0, 20.0, "(1, 20]")
    tol = _check_range("tol", tol, 1e-14, 0.1, "[1e-14, 0.1]")
    if isinstance(max_iter, bool) or not isinstance(max_iter, int | np.integer) or max_iter < 1:
        raise ConfigError(f"max_iter must be an integer >= 1; got {max_iter!r}")
    h_floor = positive("h_floor (film floor, m)", h_floor)
    return w, R, u, E, int(nodes), x_in, x_out, tol, int(max_iter), h_floor


def _roughness_on_grid(roughness, x: np.ndarray) -> np.ndarray:
    if roughness is None:
        return np.zeros_like(x)
    if callable(roughness):
        try:
            z = np.asarray(roughness(x.copy()), dtype=float)
        except Exception as exc:  # noqa: BLE001 - report any failure of the user callable clearly
            raise ConfigError(
                f"roughness callable must return z_r(x) [m] on the grid x [m]; got the error {exc!r}"
            ) from exc
        if z.shape == ():
            z = np.full_like(x, float(z))
    else:
        z = np.asarray(roughness, dtype=float)
    if z.shape != x.shape:
        raise ConfigError(
            f"roughness must be a callable z_r(x [m]) or an array of shape ({x.size},) on the grid; "
            f"got shape {z.shape}"
        )
    if not np.all(np.isfinite(z)):
        raise ConfigError("roughness z_r(x) must be finite everywhere on the grid; got NaN/inf values")
    return z


# ---------------------------------------------------------------------------------------------
# public solver


def _interp_mean(X, F, lo=-1.0, hi=1.0) -> float:
    """Mean over [lo, hi] of the piecewise-linear interpolant of F(X) (exact trapezoid)."""
    inside = (X > lo) & (X < hi)
    xs = np.concatenate(([lo], X[inside], [hi]))
    fs = np.concatenate(([np.interp(lo, X, F)], F[inside], [np.interp(hi, X, F)]))
    return float(np.trapezoid(fs, xs) / (hi - lo))


@dataclass(frozen=True)
class _Problem:
    """Grid-independent dimensionless data of one operating point."""

    lam: float
    p_H: float
    lub: Lubricant
    Hfloor: float
    x_in: float
    x_out: float

    def system(self, n: int, zr: np.ndarray | None = None) -> _System:
        X = np.linspace(self.x_in, self.x_out, n)
        D = deformation_matrix(n, X[1] - X[0])
        return _System(X, D, self.lam, np.zeros(n) if zr is None else zr, self.p_H, self.lub, self.Hfloor)


def _normalise_load(sys_: _System, P: np.ndarray) -> np.ndarray:
    P = np.where(np.isfinite(P), np.maximum(P, 0.0), 0.0)
    P[0] = P[-1] = 0.0
    area = sys_.dx * P.sum()
    if not area > 0.0:
        P = np.sqrt(np.clip(1.0 - sys_.X**2, 0.0, None))
        P[0] = P[-1] = 0.0
        area = sys_.dx * P.sum()
    return P * (0.5 * np.pi / area)


def _h0_for_target(sys_: _System, P: np.ndarray, H_target: float) -> float:
    """H0 such that the film at X = 0 equals H_target for the pressure P."""
    return H_target - float(np.interp(0.0, sys_.X, sys_.base + sys_.D @ P))


def _cold_cascade(prob: _Problem, n: int, H_target: float, tol: float, budget: int):
    """Nested iteration: Hertz start on a coarse grid, Newton, interpolate, refine up to n nodes.

    Returns P, H0, iterations, residual, converged.
    """
    levels = [n]
    while (levels[-1] - 1) // 2 + 1 >= _COARSEST:
        levels.append((levels[-1] - 1) // 2 + 1)
    levels.reverse()
    total = 0
    P_prev: np.ndarray | None = None
    X_prev: np.ndarray | None = None
    H0 = 0.0
    residual = np.inf
    for lev, m in enumerate(levels):
        sys_ = prob.system(m)
        if P_prev is None:
            P = _normalise_load(sys_, np.sqrt(np.clip(1.0 - sys_.X**2, 0.0, None)))
            H0 = _h0_for_target(sys_, P, H_target)
        else:
            assert X_prev is not None  # set with P_prev on the coarser level
            P = _normalise_load(sys_, np.asarray(np.interp(sys_.X, X_prev, P_prev)))
        last = lev == len(levels) - 1
        P, H0, it, residual, ok = _newton(sys_, P, H0, tol if last else max(tol, 1e-3), budget - total)
        total += it
        if not ok:
            return P, H0, total, residual, False
        P_prev, X_prev = P, sys_.X
    return P, H0, total, residual, True


def _roughness_continuation(prob: _Problem, n: int, zr: np.ndarray, P, H0, tol: float, budget: int):
    """From a smooth solution, reach the rough one by continuation in the roughness amplitude.

    The first stage tries the full amplitude; a failed stage (at most ``_STAGE_BUDGET`` iterations)
    is retried from the last converged amplitude with half the increment (down to 1/64), a
    successful one lets the increment grow by 1.5. Returns P, H0, iterations, residual, converged.
    """
    total, frac, inc = 0, 0.0, 1.0
    residual = np.inf
    while frac < 1.0:
        if total >= budget:
            return P, H0, total, residual, False
        target = min(1.0, frac + inc)
        P1, H01, it, residual, ok = _newton(
            prob.system(n, target * zr), P.copy(), H0, tol, min(_STAGE_BUDGET, budget - total), _STAGE_STALL
        )
        total += it
        if ok:
            P, H0, frac, inc = P1, H01, target, inc * 1.5
        else:
            inc *= 0.5
            if inc < 1.0 / 64.0:
                return P, H0, total, residual, False
    return P, H0, total, residual, True


def solve_line_contact(
    w: float,
    R: float,
    u: float,
    E_reduced: float,
    lubricant: Lubricant,
    *,
    nodes: int = 256,
    x_in: float = -4.0,
    x_out: float = 1.5,
    tol: float = 1e-5,
    max_iter: int = 200,
    roughness: Callable[[np.ndarray], np.ndarray] | np.ndarray | None = None,
    warm_start: EHLResult | None = None,
    h_floor: float = H_FLOOR_M,
) -> EHLResult:
    """Solve the steady isothermal line-contact EHL problem (smooth or with a given roughness profile).

    Parameters
    ----------
    w : float
        Load per unit contact length [N/m], > 0.
    R : float
        Reduced radius of curvature [m], > 0.
    u : float
        Entrainment (mean rolling) speed (u1 + u2)/2 [m/s], > 0, flow in +x.
    E_reduced : float
        Reduced modulus E' = 2/[(1-nu1^2)/E1 + (1-nu2^2)/E2] [Pa].
    lubricant : Lubricant
        Roelands / Dowson-Higginson lubricant.
    nodes : int, optional
        Uniform grid nodes on [x_in, x_out] (Table 1: 256), >= 33.
    x_in, x_out : float, optional
        Domain ends in Hertz half-widths (Table 1: -4.0, 1.5); x_in < -1, x_out > 1.
    tol : float, optional
        Convergence: relative pressure change of a Newton step, sum|dP|/sum|P| (Table 1: 1e-5).
    max_iter : int, optional
        Maximum number of Newton iterations (all continuation stages together).
    roughness : callable or ndarray, optional
        Surface height z_r(x) [m] of the combined roughness (positive = asperity peak, closes the
        gap): a callable of x [m] or an array of shape (nodes,) on the grid.
    warm_start : EHLResult, optional
        A previous solution (any w, R, u): its Hertz-scaled pressure and its film ratio to the
        Pan-Hamrock estimate seed the Newton iteration.
    h_floor : float, optional
        Positive floor of the film thickness in the Reynolds coefficients [m] (default 1 nm).

    Returns
    -------
    EHLResult

    Raises
    ------
    ConfigError
        On invalid arguments (the message names the argument, the range and the value).
    ConvergenceError
        When the tolerance is not reached within ``max_iter`` iterations.

    Notes
    -----
    See docs/model/ehl.md. Houpert & Hamrock, J. Tribol. 108 (1986) 411-420 (Newton-Raphson for
    heavily loaded line contacts); Venner & Lubrecht, Multilevel Methods in Lubrication (2000).
    """
    t0 = time.perf_counter()
    args = _check_args(w, R, u, E_reduced, lubricant, nodes, x_in, x_out, tol, max_iter, h_floor)
    if warm_start is not None and not isinstance(warm_start, EHLResult):
        raise ConfigError(f"warm_start must be an EHLResult or None; got {type(warm_start).__name__}")
    with single_thread_blas():
        return _solve(*args, lubricant, roughness, warm_start, t0)


def _solve(w, R, u, E, nodes, x_in, x_out, tol, max_iter, h_floor, lubricant, roughness, warm_start, t0):
    b, p_H = hertz_line_contact(w, R, E)
    hscale = b * b / R  # H = h / hscale
    alpha = roelands_alpha(lubricant)
    prob = _Problem(
        lam=12.0 * lubricant.eta0_Pas * u * R * R / (b**3 * p_H),
        p_H=p_H,
        lub=lubricant,
        Hfloor=h_floor / hscale,
        x_in=x_in,
        x_out=x_out,
    )
    smooth = prob.system(nodes)
    X = smooth.X
    zr = _roughness_on_grid(roughness, X * b) / hscale
    rough = np.any(zr != 0.0)
    hc_ph, _ = pan_hamrock(w, R, u, E, alpha, eta0=lubricant.eta0_Pas)

    total = 0
    residual = np.inf
    ok = False
    P = H0 = None
    if warm_start is not None:
        target = prob.system(nodes, zr) if rough else smooth
        P, H0, it, residual, ok = _warm(warm_start, smooth, target, lubricant, hc_ph / hscale, tol, max_iter)
        total += it
    if not ok:
        # cold start (or failed warm start): smooth nested iteration from the Hertz pressure
        P, H0, it, residual, ok = _cold_cascade(prob, nodes, hc_ph / hscale, tol, max_iter - total)
        total += it
        if ok and rough:
            P, H0, it, residual, ok = _roughness_continuation(prob, nodes, zr, P, H0, tol, max_iter - total)
            total += it
    if not ok:
        raise ConvergenceError(
            f"line-contact EHL did not converge: iterations={total} (max_iter={max_iter}), "
            f"residual={residual:.3e} (tol={tol:.1e}); w={w:.4g} N/m, R={R:.4g} m, u={u:.4g} m/s, "
            f"E'={E:.4g} Pa"
        )
    sys_ = prob.system(nodes, zr) if rough else smooth
    return _result(sys_, prob, P, H0, b, hscale, (w, R, u, E), total, residual, t0)


def _warm(warm_start: EHLResult, smooth: _System, target: _System, lubricant: Lubricant, H_ph, tol, max_iter):
    """Newton on ``target`` from a previous solution: its Hertz-scaled pressure, and H0 from its film
    ratio to Pan-Hamrock times this point's Pan-Hamrock film ``H_ph`` (dimensionless).

    Returns P, H0, iterations, residual, converged.
    """
    alpha = roelands_alpha(lubricant)
    prev_hc, _ = pan_hamrock(
        warm_start.w, warm_start.R, warm_start.u, warm_start.E_reduced, alpha, eta0=lubricant.eta0_Pas
    )
    ratio = float(np.clip(warm_start.h_central / prev_hc, 0.2, 5.0))
    Xo = np.asarray(warm_start.x) / warm_start.b_hertz
    Po = np.asarray(warm_start.p) / warm_start.p_hertz
    P = _normalise_load(smooth, np.interp(smooth.X, Xo, Po, left=0.0, right=0.0))
    H0 = _h0_for_target(smooth, P, ratio * H_ph)
    return _newton(target, P.copy(), H0, tol, min(max_iter, _WARM_BUDGET))


def _result(sys_: _System, prob: _Problem, P, H0, b, hscale, inputs, total, residual, t0) -> EHLResult:
    """The converged solution in SI units (``inputs``: the inputs w, R, u, E')."""
    w, R, u, E = inputs
    # the last FB correction may leave round-off negatives (~1e-9) in the cavitated zone: clip them
    # and restore the exact load (a relative change of the same order)
    P = np.maximum(P, 0.0)
    P *= 0.5 * np.pi / (sys_.dx * (P.sum() - 0.5 * (P[0] + P[-1])))
    Hgap = sys_.residual(P, H0)["H"]
    Hfloor = prob.Hfloor
    H = np.maximum(Hgap, Hfloor)
    X = sys_.X
    p_H = prob.p_H
    hz = np.abs(X) <= 1.0
    contact_fraction = float(np.count_nonzero(Hgap[hz] <= Hfloor)) / max(int(np.count_nonzero(hz)), 1)
    x = X * b
    p = P * p_H
    h = H * hscale
    for arr in (x, p, h):
        arr.setflags(write=False)
    return EHLResult(
        x=x,
        p=p,
        h=h,
        h0=float(H0 * hscale),
        h_central=float(np.interp(0.0, X, H) * hscale),
        h_min=float(H.min() * hscale),
        h_mean=_interp_mean(X, H) * hscale,
        p_mean=_interp_mean(X, P) * p_H,
        p_max=float(P.max() * p_H),
        b_hertz=b,
        p_hertz=p_H,
        w=w,
        R=R,
        u=u,
        E_reduced=E,
        iterations=int(total),
        residual=float(residual),
        converged=True,
        contact_fraction=contact_fraction,
        wall_s=time.perf_counter() - t0,
    )
