"""The discrete line-contact EHL system and its damped semismooth Newton method.

The residual and the dense analytic Jacobian of the Hertz-dimensionless Reynolds / film / load
equations on a uniform grid (discretisation: :mod:`itvms.contact.ehl.solver`), the cavitation
condition as the Fischer-Burmeister equation, and the Newton iteration with chord steps in the
converging tail and an Armijo line search (Houpert & Hamrock, J. Tribol. 108 (1986) 411-420;
Fischer, Optimization 24 (1992) 269-284). :func:`itvms.contact.ehl.solver.solve_line_contact`
drives it (nested grids, warm start, roughness continuation). See docs/model/ehl.md.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import LinAlgError, lu_factor, lu_solve

from itvms.contact.ehl.lubricant import DH_A, DH_B, Lubricant

#: the Roelands exponent is capped here inside the iteration (only reached by wild Newton iterates)
_EXPO_CAP = 300.0
#: chord (frozen-Jacobian) steps start below this relative correction ...
_CHORD_START = 1e-2
#: ... and are kept while each one contracts the correction by at least this factor
_CHORD_RATE = 0.3
#: chord iterations stop at this fraction of tol (their error ~ the last correction)
_CHORD_POLISH = 0.1


# ---------------------------------------------------------------------------------------------
# the discrete system


class _System:
    """Residual and Jacobian of the dimensionless discrete EHL problem (one operating point)."""

    def __init__(self, X, D, lam, zr, p_H, lub: Lubricant, Hfloor):
        self.X = X
        self.n = X.size
        self.dx = X[1] - X[0]
        self.D = D
        self.Dc = D[:, 1:-1]  # columns of the unknown (interior) pressures
        self.lam = lam
        self.base = 0.5 * X**2 - zr
        self.rough = bool(np.any(zr != 0.0))
        self.Hfloor = Hfloor
        # lubricant constants in Hertz scaling
        self.kp = p_H / lub.p0_Pa
        self.Z = lub.Z
        self.S = lub.roelands_exponent_scale
        self.a = DH_A * p_H
        self.b = DH_B * p_H

    def lubricant(self, P):
        """eta/eta0, d ln(eta)/dP, rho/rho0, d(rho/rho0)/dP, evaluated at max(P, 0)."""
        pos = P > 0.0
        Pc = np.where(pos, P, 0.0)
        s = 1.0 + self.kp * Pc
        sz = s**self.Z
        expo = self.S * (sz - 1.0)
        capped = expo > _EXPO_CAP
        eta = np.exp(np.minimum(expo, _EXPO_CAP))
        dlneta = np.where(pos & ~capped, self.S * self.Z * self.kp * sz / s, 0.0)
        den = 1.0 + self.b * Pc
        rho = 1.0 + self.a * Pc / den
        drho = np.where(pos, self.a / den**2, 0.0)
        return eta, dlneta, rho, drho

    def residual(self, P, H0):
        """Return a state dict with G (n-2 interior Reynolds residuals), load residual and the film.

        G_i = -[eps_{i+1/2}(P_{i+1}-P_i) - eps_{i-1/2}(P_i-P_{i-1})] + dx * wedge_i, i = 1..n-2,
        so that G >= 0 where the lubricant cavitates.
        """
        n, dx = self.n, self.dx
        H = H0 + self.base + self.D @ P
        eta, dlneta, rho, drho = self.lubricant(P)
        wet = H > self.Hfloor
        Hf = np.where(wet, H, self.Hfloor)
        eps = rho * Hf**3 / (eta * self.lam)
        epsf = 0.5 * (eps[:-1] + eps[1:])
        half = 0.5 * np.diff(P)
        flux = 2.0 * epsf * half
        q = rho * H
        wedge = np.empty(n - 2)
        wedge[0] = q[1] - q[0]
        wedge[1:] = 1.5 * q[2:-1] - 2.0 * q[1:-2] + 0.5 * q[:-3]
        G = dx * wedge - (flux[1:] - flux[:-1])
        load = dx * (P.sum() - 0.5 * (P[0] + P[-1])) - 0.5 * np.pi
        return dict(
            G=G,
            load=load,
            H=H,
            wet=wet,
            Hf=Hf,
            eps=eps,
            epsf=epsf,
            half=half,
            rho=rho,
            drho=drho,
            dlneta=dlneta,
        )

    def jacobian(self, st, out):
        """Write dG/dP_interior into ``out`` ((n-2) x (n-2)) and return dG/dH0 (n-2)."""
        dx, Dc = self.dx, self.Dc
        eps, epsf, half, rho, H = st["eps"], st["epsf"], st["half"], st["rho"], st["H"]
        g3 = np.where(st["wet"], 3.0 * eps / st["Hf"], 0.0)  # d eps_k / d H_k
        e = eps * (st["drho"] / rho - st["dlneta"])  # local d eps_k / d P_k at fixed H
        hi, hm = half[1:], half[:-1]  # (P_{i+1}-P_i)/2 and (P_i-P_{i-1})/2 for i = 1..n-2
        # wedge stencil weights on q_i, q_{i-1}, q_{i-2}
        w0 = np.full(self.n - 2, 1.5)
        w1 = np.full(self.n - 2, -2.0)
        w2 = np.full(self.n - 2, 0.5)
        w0[0], w1[0], w2[0] = 1.0, -1.0, 0.0
        # dense part: coefficients of the deflection rows D_{i+1}, D_i, D_{i-1}, D_{i-2}
        cp1 = -hi * g3[2:]
        c0 = (hm - hi) * g3[1:-1] + dx * w0 * rho[1:-1]
        cm1 = hm * g3[:-2] + dx * w1 * rho[:-2]
        cm2 = dx * w2[1:] * rho[:-3]
        np.multiply(Dc[1:-1], c0[:, None], out=out)
        out += cp1[:, None] * Dc[2:]
        out += cm1[:, None] * Dc[:-2]
        out[1:] += cm2[:, None] * Dc[:-3]
        # local part (tridiagonal + second upwind diagonal)
        k = np.arange(self.n - 2)
        rH = st["drho"] * H
        out[k, k] += epsf[1:] + epsf[:-1] + (hm - hi) * e[1:-1] + dx * w0 * rH[1:-1]
        out[k[:-1], k[:-1] + 1] += -epsf[1:-1] - hi[:-1] * e[2:-1]
        out[k[1:], k[1:] - 1] += -epsf[1:-1] + hm[1:] * e[1:-2] + dx * w1[1:] * rH[1:-2]
        out[k[2:], k[2:] - 2] += dx * w2[2:] * rH[1:-3]
        # d/dH0 (dH/dH0 = 1)
        return (
            -hi * (g3[1:-1] + g3[2:])
            + hm * (g3[:-2] + g3[1:-1])
            + dx * (w0 * rho[1:-1] + w1 * rho[:-2] + np.concatenate(([0.0], w2[1:] * rho[:-3])))
        )


def _fb(a, b):
    """Fischer-Burmeister function phi(a, b) = a + b - sqrt(a^2 + b^2) and its partial derivatives."""
    r = np.hypot(a, b)
    phi = a + b - r
    safe = r > 0.0
    rs = np.where(safe, r, 1.0)
    da = np.where(safe, 1.0 - a / rs, 1.0 - 1.0 / np.sqrt(2.0))
    db = np.where(safe, 1.0 - b / rs, 1.0 - 1.0 / np.sqrt(2.0))
    return phi, da, db


def _newton_step(sys_: _System, st, P, sc, J):
    """Factorise the Newton matrix of [phi_FB(P_i, sc_i G_i), load] and solve for (dP, dH0).

    Returns (dP, dH0, lu) or None when the matrix is singular or the step not finite.
    """
    n = sys_.n
    k = np.arange(n - 2)
    phi, da, db = _fb(P[1:-1], sc * st["G"])
    JG = J[: n - 2, : n - 2]
    JG_h0 = sys_.jacobian(st, JG)
    JG *= (sc * db)[:, None]
    JG[k, k] += da
    J[: n - 2, n - 2] = sc * db * JG_h0
    J[n - 2, : n - 2] = sys_.dx
    J[n - 2, n - 2] = 0.0
    try:
        with np.errstate(all="raise"):
            lu = lu_factor(J, overwrite_a=True, check_finite=False)
    except (LinAlgError, FloatingPointError, ValueError):
        return None
    if not np.all(np.isfinite(lu[0])) or np.min(np.abs(np.diag(lu[0]))) == 0.0:
        return None
    return _chord_step(sys_, st, P, sc, lu) + (lu,)


def _chord_step(sys_: _System, st, P, sc, lu):
    """Solve with a factorised (possibly earlier) Newton matrix: (dP, dH0), or (None, None)."""
    n = sys_.n
    phi, _, _ = _fb(P[1:-1], sc * st["G"])
    step = lu_solve(lu, np.concatenate((-phi, [-st["load"]])), check_finite=False)
    if not np.all(np.isfinite(step)):
        return None, None
    dP = np.zeros(n)
    dP[1:-1] = step[: n - 2]
    return dP, float(step[n - 2])


def _merit(s_merit, st, Pn) -> float:
    """Fischer-Burmeister merit |phi(P_i, s_i G_i)|^2 + load^2 with the fixed scaling ``s_merit``."""
    phi, _, _ = _fb(Pn[1:-1], s_merit * st["G"])
    return float(phi @ phi + st["load"] ** 2)


def _line_search(sys_: _System, s_merit, st, P, H0, dP, dH0, f0):
    """Damped step along (dP, dH0): returns (t, P + t dP, its state, Armijo condition met)."""
    # damping: limit the pressure change to 1 (p_H) per step ...
    t = min(1.0, 1.0 / max(float(np.max(np.abs(dP))), 1e-300))
    # ... and a fraction-to-boundary rule: a wet node may lose at most half of its film per step
    # (smooth surface), or may close down to the floor but not beyond it (rough surface: the
    # floor is a legitimate state there, and halving would creep towards it geometrically)
    H = st["H"]
    dH = dH0 + sys_.D @ dP
    shrink = (H > 2.0 * sys_.Hfloor) & (dH < 0.0)
    if shrink.any():
        room = (H[shrink] - sys_.Hfloor) if sys_.rough else 0.5 * H[shrink]
        t = min(t, float(np.min(room / -dH[shrink])))
    # Armijo backtracking on the (continuously differentiable) FB merit
    while True:
        Pn = P + t * dP
        stn = sys_.residual(Pn, H0 + t * dH0)
        if _merit(s_merit, stn, Pn) <= (1.0 - 1e-4 * t) * f0:
            return t, Pn, stn, True
        if t < 1e-4:
            return t, Pn, stn, False
        t *= 0.5


def _newton(sys_: _System, P, H0, tol, max_iter, stall_after: int | None = None):
    """Damped semismooth Newton on [phi_FB(P_i, s_i G_i) = 0 (i = 1..n-2), load = 0].

    Newton equations: ``s_i = 1/(eps_{i-1/2} + eps_{i+1/2} + dx^2)`` scales each Reynolds residual
    to pressure units (Poiseuille-dominated inlet: 1/eps; wedge-dominated Hertz zone: 1/dx^2); any
    s_i > 0 has the same solution set, and this one keeps the fast local convergence.
    Line search: Armijo on the FB merit with the fixed scaling 1/dx^2 (robust far from the solution);
    when that direction is no descent for this merit, the step is recomputed with s_i = 1/dx^2, whose
    Newton direction is a descent direction of its own merit.

    ``stall_after``: give up early (not converged) when the correction is still > 0.3 after that many
    iterations (used by the roughness continuation to retry with a smaller increment).

    Returns P, H0, iterations, residual (relative size of the last full Newton correction), converged.
    """
    n = sys_.n
    dx2 = sys_.dx**2
    residual = np.inf
    it = 0
    J = np.empty((n - 1, n - 1))  # unknowns: P_1..P_{n-2}, H0
    s_merit = np.full(n - 2, 1.0 / dx2)

    st = sys_.residual(P, H0)
    lu = sc = None
    prev_full = np.inf
    for it in range(1, max_iter + 1):
        dP = None
        fresh = lu is None
        if lu is not None:
            # chord step: reuse the last factorisation (and its row scaling) in the converging tail
            dP, dH0 = _chord_step(sys_, st, P, sc, lu)
            if dP is not None:
                full = float(np.abs(dP).sum() / max(np.abs(P + dP).sum(), 1e-300))
                if not full < _CHORD_RATE * prev_full:
                    dP = None  # too slow a contraction: refresh the Jacobian
        if dP is None:
            sc = 1.0 / (st["epsf"][1:] + st["epsf"][:-1] + dx2)
            res = _newton_step(sys_, st, P, sc, J)
            if res is None:
                return P, H0, it, np.inf, False
            dP, dH0, lu = res
            full = float(np.abs(dP).sum() / max(np.abs(P + dP).sum(), 1e-300))
            fresh = True
        # converged when the Newton correction is below tol (paper: relative pressure change). A
        # Newton step converges quadratically, so its remaining error is << tol; chord steps converge
        # linearly and are continued down to _CHORD_POLISH * tol for the same accuracy.
        if full < (tol if fresh else _CHORD_POLISH * tol):
            return P + dP, H0 + dH0, it, full, True
        f0 = _merit(s_merit, st, P)
        t, Pn, stn, ok = _line_search(sys_, s_merit, st, P, H0, dP, dH0, f0)
        if not ok:
            res = _newton_step(sys_, st, P, s_merit, J)
            if res is None:
                return P, H0, it, np.inf, False
            dP, dH0, _ = res
            t, Pn, stn, ok = _line_search(sys_, s_merit, st, P, H0, dP, dH0, f0)
        # the factorisation is kept only for full steps in the quadratic tail
        if not (ok and t == 1.0 and full < _CHORD_START):
            lu = None
        P, H0, st = Pn, H0 + t * dH0, stn
        residual = prev_full = full
        if stall_after is not None and it >= stall_after and full > 0.3:
            return P, H0, it, residual, False
    return P, H0, it, residual, False
