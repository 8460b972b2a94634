"""Periodic steady state by Newton shooting over one revolution (``docs/model/dynamics.md`` section 7)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from dynamics.integrate.integrator import Integrator

__all__ = ["ShootingReport", "shoot_periodic"]


@dataclass(frozen=True)
class ShootingReport:
    """Outcome of :func:`shoot_periodic`.

    ``residual``: ``max_i |z_i(T) - z_i(0)| / scale_i`` over the vibratory states at the returned
    state (dimensionless); ``history``: the residual after each Newton iteration (first = the start).
    """

    residual: float
    iterations: int
    converged: bool
    history: tuple[float, ...] = field(default_factory=tuple)
    nfev: int = 0


def shoot_periodic(
    integrator: Integrator, t0: float, y0: np.ndarray, *, tol: float | None = None, max_iter: int = 8
) -> tuple[np.ndarray, ShootingReport]:
    """Periodic steady state over one revolution of the angle gear by Newton shooting.

    Unknowns: the state at ``t0`` without the rigid-body pair (``phi1``, ``dphi1``), which follows
    from the rigid-body momentum coordinate ``P = p . z`` being held at its value in ``y0`` (and its
    rate at 0). Residual ``R = z(t0 + T) - z(t0)`` on the same states, Jacobian by forward differences.

    Parameters
    ----------
    integrator : Integrator
    t0 : float
        Start time, s (the period is ``T = 2 pi / Omega_a``).
    y0 : ndarray
        Starting guess (e.g. the state after the warm-up).
    tol : float, optional
        Target of the scaled residual; default ``max(100 rtol, 1e-9)``.
    max_iter : int
        Newton iterations.

    Returns
    -------
    (ndarray, ShootingReport)
        The periodic state at ``t0`` and the report (``converged`` False when ``tol`` was not met;
        the best state is still returned).
    """
    m = integrator.model
    T = m.p.revolution_period
    nd = m.n_dof
    ip, iv = m.i_phi1, nd + m.i_phi1
    pvec = m.momentum_vector()
    free = [i for i in range(m.n) if i not in (ip, iv)]
    scales = m.state_scales()[free]
    tol = max(100.0 * integrator.rtol, 1e-9) if tol is None else float(tol)
    nfev0 = integrator.nfev
    P0 = float(pvec @ y0[:nd])

    def full(v: np.ndarray) -> np.ndarray:
        z = np.empty(m.n)
        z[free] = v
        z[ip] = 0.0
        z[iv] = 0.0
        z[ip] = (P0 - pvec @ z[:nd]) / pvec[m.i_phi1]
        z[iv] = -(pvec @ z[nd:]) / pvec[m.i_phi1]
        return z

    def residual(v: np.ndarray) -> np.ndarray:
        z0 = full(v)
        z1, _ = integrator.run(t0, z0, t0 + T)
        return (z1 - z0)[free]

    v = np.asarray(y0, dtype=float)[free].copy()
    R = residual(v)
    res = float(np.max(np.abs(R) / scales))
    history = [res]
    it = 0
    while res > tol and it < max_iter:
        it += 1
        J = _jacobian(residual, v, R, scales)
        try:
            dv = np.linalg.solve(J, -R)
        except np.linalg.LinAlgError:
            dv = np.linalg.lstsq(J, -R, rcond=None)[0]
        v_new = v + dv
        R_new = residual(v_new)
        res_new = float(np.max(np.abs(R_new) / scales))
        history.append(res_new)
        if res_new >= res:  # no progress (integration-noise floor)
            break
        v, R, res = v_new, R_new, res_new
    report = ShootingReport(
        residual=res,
        iterations=it,
        converged=res <= tol,
        history=tuple(history),
        nfev=integrator.nfev - nfev0,
    )
    return full(v), report


def _jacobian(
    residual: Callable[[np.ndarray], np.ndarray], v: np.ndarray, R: np.ndarray, scales: np.ndarray
) -> np.ndarray:
    """Forward-difference Jacobian of ``residual`` at ``v`` (``R = residual(v)``), steps
    ``1e-5 max(|v_j|, scale_j)``."""
    J = np.empty((v.size, v.size))
    for j in range(v.size):
        h = 1e-5 * max(abs(v[j]), scales[j])
        vj = v.copy()
        vj[j] += h
        J[:, j] = (residual(vj) - R) / h
    return J
