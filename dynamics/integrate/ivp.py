"""The ``"solve_ivp"`` engine: ``scipy.integrate.solve_ivp`` (any of its methods) with terminal events
and ``t_eval``, one call per window of a smooth segment (``docs/model/dynamics.md`` section 7)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from dynamics.dense import StepLog
from dynamics.integrate.sampling import ENGINE_DOC, begin
from dynamics.models import REGIMES, GearModel
from itvms.docstrings import fill
from itvms.errors import ConvergenceError

#: an :class:`dynamics.integrate.integrator.Integrator` (not imported: it imports this engine)
Integrator = Any

__all__ = ["run_solve_ivp", "BudgetExceeded"]


class BudgetExceeded(Exception):
    """Raised by a counted right-hand side when the evaluation budget is spent."""


def _time_to_angle(dtheta: float, speed: float, alpha: float) -> float:
    """Time for the nominal motion to turn by ``dtheta`` rad from speed ``speed`` rad/s under the
    constant acceleration ``alpha`` rad/s^2: the positive root of ``alpha dt^2 / 2 + speed dt =
    dtheta`` (``2 dtheta / (speed + sqrt(speed^2 + 2 alpha dtheta))``, free of cancellation);
    ``inf`` when the motion never gets there (a run-down that stops first)."""
    if alpha == 0.0:
        return dtheta / speed
    disc = speed * speed + 2.0 * alpha * dtheta
    if disc < 0.0 or speed + math.sqrt(max(disc, 0.0)) <= 0.0:
        return math.inf
    return 2.0 * dtheta / (speed + math.sqrt(disc))


@fill(ENGINE_DOC)
def run_solve_ivp(integ: Integrator, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
    """:meth:`Integrator.run` with ``scipy.integrate.solve_ivp``: ``(y1, samples)``.

    %(engine)s
    """
    m = integ.model
    t, y, g, regime, ts, record = begin(integ, t0, y0, t_samples)
    i_s = 0
    p = m.p
    t_rev = p.revolution_period
    same_time_events = 0
    while t < t1:
        if integ.progress is not None:
            integ.progress(t)
        seg = integ._segment(g, regime)
        rhs, (events, kinds), jac = integ._functions(seg)
        # a window that normally contains the next breakpoint, at most one revolution long
        if math.isfinite(seg.hi):
            dt = _time_to_angle(seg.hi - m.angle(t, y), m.nominal_speed(t), m._alpha_a)
            window = min(max(1.25 * dt, 1e-3 * t_rev), t_rev)
        else:
            window = t_rev
        t_end = min(t1, t + window)
        if t1 - t_end < 1e-12 * max(1.0, abs(t1)):
            t_end = t1
        j = int(np.searchsorted(ts, t_end, side="right"))
        t_eval = ts[i_s:j]
        n_s = t_eval.size
        if n_s == 0 or t_eval[-1] < t_end:
            t_eval = np.append(t_eval, t_end)
        sol = _call(integ, rhs, jac, events, (t, t_end, t1), y, t_eval, regime)
        if integ.steps is not None and sol.sol is not None:
            _log_steps(integ.steps, m.rhs(seg), m, sol)
        n_got = len(sol.t)
        got = min(n_got, n_s)
        if got:
            record.add(m, seg, np.asarray(sol.t[:got]), sol.y[:, :got])
            i_s += got
        if sol.status == 1:
            hit = [i for i, te in enumerate(sol.t_events) if te.size]
            # earliest event (ties: breakpoint first)
            i_ev = min(hit, key=lambda i: (sol.t_events[i][0], i))
            t_new = float(sol.t_events[i_ev][0])
            y = np.array(sol.y_events[i_ev][0], dtype=float)
            same_time_events, g, regime = integ._after_event(
                kinds[i_ev], t_new, t, same_time_events, g, regime
            )
            t = t_new
        else:
            t = t_end
            y = np.array(sol.y[:, n_got - 1], dtype=float)
        if not np.all(np.isfinite(y)):
            raise ConvergenceError(f"the state became non-finite at t = {t:.9g} s")
    return y, record.finish(i_s)


def _call(integ: Integrator, rhs, jac, events, span: tuple[float, float, float], y, t_eval, regime: int):
    """One ``solve_ivp`` call over ``span[0] .. span[1]`` (of a run to ``span[2]``), counted, its
    failure or the exceeded budget raised as :class:`ConvergenceError`."""
    t, t_end, t1 = span
    try:
        sol = solve_ivp(
            rhs,
            (t, t_end),
            y,
            method=integ.method,
            rtol=integ.rtol,
            atol=integ.atol,
            t_eval=t_eval,
            events=events or None,
            dense_output=integ.steps is not None,
            **({"jac": jac} if jac is not None else {}),
        )
    except BudgetExceeded:
        raise ConvergenceError(
            f"more than max_nfev = {integ.max_nfev} right-hand-side evaluations "
            f"before t = {t_end:.6g} s "
            f"(segment from t = {t:.6g} s, end {t1:.6g} s): the model is too stiff for {integ.method} "
            f"at rtol={integ.rtol:g} (check bearing/shaft stiffness) or the budget dynamics.max_nfev is too small"
        ) from None
    integ.nfev += sol.nfev
    integ.n_calls += 1
    if sol.status == -1:
        raise ConvergenceError(
            f"solve_ivp ({integ.method}, rtol={integ.rtol:g}, atol={integ.atol:g}) failed at "
            f"t = {t:.9g} s in the {REGIMES[regime]} regime: {sol.message}"
        )
    return sol


def _log_steps(log: StepLog, rhs, m: GearModel, sol) -> None:
    """Hand the step ends of one ``solve_ivp`` call (its dense solution's nodes) to ``log``."""
    log.open(rhs, m)
    for tk in sol.sol.ts:
        log.add(float(tk), sol.sol(tk))
    log.close()
