"""The ``"dop853"`` engine: scipy's compiled DOP853 (Hairer, Norsett & Wanner 1993, *Solving Ordinary
Differential Equations I*, section II.10) through ``scipy.integrate.ode``, one call per smooth
segment (``docs/model/dynamics.md`` section 7).

The solver steps to each output time (exact solver states at the samples, no interpolation); a
``solout`` callback watches the event functions at every accepted step and stops at the first sign
change; the event time is then found by Newton iteration on the event function, re-integrating from
the start of that step (the derivatives of the event functions are state components).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import ode

from dynamics.batch_rhs import COMPILE_FROM_S, compiled_model
from dynamics.integrate.sampling import ENGINE_DOC, begin
from dynamics.models import REGIMES
from dynamics.signals import signals_held
from itvms.docstrings import fill
from itvms.errors import ConfigError, ConvergenceError

#: an :class:`dynamics.integrate.integrator.Integrator` (not imported: it imports this engine)
Integrator = Any

__all__ = ["run_dop853", "locate_event"]

#: time intervals below ``_TINY max(1, |t|)`` are not integrated (DOP853 rejects them as too small)
_TINY = 1e-14


def release(r: ode) -> None:
    """Drop the work arrays, the callback and the solver state of a finished ``scipy.integrate.ode``
    DOP853 integrator: each one stays referenced after its last call (one per segment and per event
    location), so their buffers would otherwise grow with the length of the run.

    Parameters
    ----------
    r : scipy.integrate.ode
        The finished integrator.
    """
    it = r._integrator
    it.call_args = None
    it.work = None
    it.iwork = None
    it.solout = None


def dop853_error(integ: Integrator, r, code: int, regime: int | None) -> ConvergenceError:
    """The error of a failed DOP853 call (scipy's message for the return code).

    Parameters
    ----------
    integ : Integrator
        The integrator (model, tolerances, counters, step log).
    r : scipy.integrate.ode
        The failed integrator (its time, s).
    code : int
        DOP853's return code.
    regime : int or None
        Contact regime of the segment.

    Returns
    -------
    ConvergenceError
        The error to raise, with the time and scipy's message.
    """
    where = f" in the {REGIMES[regime]} regime" if regime is not None else " (event location)"
    return ConvergenceError(
        f"DOP853 (scipy.integrate.ode, rtol={integ.rtol:g}, atol={integ.atol:g}) failed at "
        f"t = {r.t:.9g} s{where}: {r._integrator.messages.get(code, f'return code {code}')}"
    )


def _solout(evs, log, hit: list[int], prev: list, stop: list):
    """The ``solout`` callback of one segment: stops the solver (-1) at the first accepted step over
    which an event function changes sign in its direction (``hit``: those events; ``stop``: the
    step's ``(ta, ya, tb, yb)``); records the accepted steps in ``log``."""
    gs = [e[2] for e in evs]
    dirs = [e[1] for e in evs]

    def solout(tt, yy):
        vals = [g(tt, yy) for g in gs]
        pv = prev[1]
        if pv is not None:
            for i, d in enumerate(dirs):
                a, b = pv[i], vals[i]
                # a segment may start exactly on an event surface (a == 0: the event just
                # located); leaving it to the event's side is a crossing too
                if (a < 0.0 <= b or (a == 0.0 < b)) if d > 0 else (a > 0.0 >= b or (a == 0.0 > b)):
                    hit.append(i)
            if hit:
                stop.extend((prev[0], prev[2], tt, np.array(yy)))
                return -1
        prev[0], prev[1], prev[2] = tt, vals, np.array(yy)
        if log is not None:
            log.add(tt, prev[2])
        return 0

    return solout


def _to_samples(integ: Integrator, r, ts_list: list[float], i_s: int, t1: float, hit: list[int], regime: int):
    """Step ``r`` through the sample times ``ts_list[i_s:]`` up to ``t1`` (or the first event);
    returns ``(sample times, states, next sample index)``. SIGINT / SIGTERM are held over the
    segment (not per call: installing a handler costs ~1 us); one that arrives stops the segment
    after the call and is delivered on leaving."""
    seg_t: list[float] = []
    seg_y: list[np.ndarray] = []
    with signals_held() as interrupted:
        while True:
            target = ts_list[i_s] if i_s < len(ts_list) and ts_list[i_s] <= t1 else t1
            if target - r.t <= _TINY * max(1.0, abs(target)):
                # a sample at the start of the segment (or within round-off of it: DOP853
                # refuses steps below ~10 eps |t|; the state moves by < 1e-14 s x speed)
                yk, code = r.y, 1
            else:
                yk = r.integrate(target)
                if interrupted:
                    break
                integ.nfev += int(r._integrator.iwork[16])  # Hairer's NFCN of this call
                code = r.get_return_code()
            if code == -2 or integ.nfev > integ.max_nfev:
                raise integ._budget_error(r.t, t1)
            if code < 0:
                raise dop853_error(integ, r, code, regime)
            if hit:
                break
            if i_s < len(ts_list) and target == ts_list[i_s]:
                seg_t.append(target)
                seg_y.append(np.array(yk))
                i_s += 1
            if target >= t1:
                break
    if interrupted:  # delivered to a handler that did not stop the run: stop it here
        raise KeyboardInterrupt
    return seg_t, seg_y, i_s


@fill(ENGINE_DOC)
def run_dop853(integ: Integrator, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
    """:meth:`Integrator.run` with the compiled DOP853: ``(y1, samples)``.

    %(engine)s
    """
    m = integ.model
    t, y, g, regime, ts, record = begin(integ, t0, y0, t_samples)
    i_s = int(np.searchsorted(ts, t, side="left"))
    if i_s:  # pragma: no cover - defensive
        raise ConfigError(f"sample times before the start time {t!r}")
    ts_list = ts.tolist()
    same_time_events = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy warns on idid < 0; we raise instead
        while t < t1:
            if integ.progress is not None:
                integ.progress(t)
            seg = integ._segment(g, regime)
            rhs, many = _segment_rhs(integ, seg, t1 - t)
            evs = integ._event_functions(seg)
            hit: list[int] = []  # events whose sign changed over the last step
            prev: list[Any] = [None, None, None]  # (t, event values, state) at the previous step end
            stop: list[Any] = []  # (ta, ya, tb, yb) of the step with the sign change
            log = integ.steps
            if log is not None:
                log.open(rhs, m, many)
            budget = integ.max_nfev - integ.nfev
            if budget <= 0:
                raise integ._budget_error(t, t1)
            r = ode(rhs).set_integrator(
                "dop853", rtol=integ.rtol, atol=integ.atol, nsteps=max(10, budget // 12 + 1)
            )
            if evs or log is not None:
                r.set_solout(_solout(evs, log, hit, prev, stop))
            r.set_initial_value(y, t)
            integ.n_calls += 1
            try:
                seg_t, seg_y, i_s = _to_samples(integ, r, ts_list, i_s, t1, hit, regime)
            finally:
                release(r)
            if seg_t:
                record.add(m, seg, np.array(seg_t), np.array(seg_y).T)
            if not hit:
                t = t1
                y = np.array(r.y)
                if log is not None:
                    log.close()
                break
            t_new, y, kind = _first_event(integ, rhs, evs, hit, stop)
            if log is not None:
                log.add(t_new, y)
                log.close()
            same_time_events, g, regime = integ._after_event(kind, t_new, t, same_time_events, g, regime)
            t = t_new
            if not np.all(np.isfinite(y)):
                raise ConvergenceError(f"the state became non-finite at t = {t:.9g} s")
    return y, record.finish(i_s)


def _segment_rhs(integ: Integrator, seg, span: float):
    """``(rhs, many)`` of segment ``seg``: the model's right-hand side compiled from its generated
    statements (bit-identical derivatives; :func:`dynamics.batch_rhs.compiled_model`, made once per
    integrator when a span of at least ``COMPILE_FROM_S`` is integrated), else its Python function
    (``many`` None)."""
    if integ.compiled is None and span >= COMPILE_FROM_S:
        integ.compiled = compiled_model(integ.model) or False
    got = integ.compiled.for_segment(seg) if integ.compiled else None
    return got if got is not None else (integ.model.rhs(seg), None)


def _first_event(integ: Integrator, rhs, evs, hit: list[int], stop: list):
    """The earliest of the events ``hit`` over the step ``stop`` (ties: the breakpoint, listed
    first): ``(time, state, kind)``."""
    ta, ya, tb, yb = stop
    with signals_held() as interrupted:
        cand = [locate_event(integ, rhs, evs[i][2], evs[i][3], ta, ya, tb, yb) for i in hit]
    if interrupted:
        raise KeyboardInterrupt
    j = min(range(len(cand)), key=lambda k: (cand[k][0], hit[k]))
    t_new, y = cand[j]
    return t_new, y, evs[hit[j]][0]


def locate_event(
    integ: Integrator,
    rhs,
    g,
    gdot,
    ta: float,
    ya: np.ndarray,
    tb: float,
    yb: np.ndarray,
    *,
    t_first: float | None = None,
    error: Callable[[Any, int, float], Exception] | None = None,
):
    """Event time in ``(ta, tb]`` and the state there: safeguarded Newton on ``g``.

    The state at a trial time is integrated from the start ``(ta, ya)`` of the solver step that
    crossed the event (same tolerances), so the event state has the accuracy of the solver, not
    of an interpolant; ``gdot`` is the exact rate of ``g`` from the state.

    Parameters
    ----------
    integ : Integrator
        The integrator (model, tolerances, counters, step log).
    rhs : callable
        Right-hand side ``f(t, y)`` of the segment.
    g, gdot : callable
        Event function ``g(t, y)`` and its rate ``gdot(t, y)``.
    ta, tb : float
        Times of the step that crossed the event, s.
    ya, yb : numpy.ndarray
        States at ``ta`` and ``tb``.
    t_first : float, optional
        First trial time, s (default: the secant root of ``g`` between ``ta`` and ``tb``).
    error : callable, optional
        ``error(r, code, t)``: the exception for a failed trial integration to ``t`` (default: the
        DOP853 error of :func:`dop853_error`).

    Returns
    -------
    tuple
        ``(t_event, y_event)``: the event time, s, and the state there.
    """
    r = ode(rhs).set_integrator("dop853", rtol=integ.rtol, atol=integ.atol, nsteps=10_000)

    def state(tk):
        if tk == tb:
            return yb
        if tk - ta <= _TINY * max(1.0, abs(tk)):
            return ya
        r.set_initial_value(ya, ta)
        yk = np.array(r.integrate(tk))
        integ.nfev += int(r._integrator.iwork[16])
        code = r.get_return_code()
        if code < 0:
            raise dop853_error(integ, r, code, None) if error is None else error(r, code, tk)
        return yk

    ga, gb = g(ta, ya), g(tb, yb)
    if t_first is None:
        t_first = ta + (tb - ta) * ga / (ga - gb) if ga != gb else tb
    tk, yk = _bracketed_newton(state, g, gdot, (ta, tb, ga), t_first, yb)
    release(r)
    return tk, yk


def _bracketed_newton(
    state: Callable[[float], np.ndarray],
    g: Callable[[float, np.ndarray], float],
    gdot: Callable[[float, np.ndarray], float],
    bracket: tuple[float, float, float],
    tk: float,
    yk: np.ndarray,
) -> tuple[float, np.ndarray]:
    """Newton's method on ``g(t, state(t)) = 0`` kept inside a shrinking bracket (bisection when a step leaves it).

    Parameters
    ----------
    state : callable
        ``state(t)``: the state at time ``t`` (s), integrated at the solver's accuracy.
    g, gdot : callable
        Event function ``g(t, y)`` and its exact rate ``gdot(t, y)`` (unit of g per s).
    bracket : tuple of float
        ``(lo, hi, g(lo))``: times (s) with a sign change of ``g`` between them.
    tk : float
        First trial time, s.
    yk : numpy.ndarray
        State returned if no trial is made.

    Returns
    -------
    tuple
        ``(t_event, y_event)``: the root, s (``hi`` if Newton did not converge in 30 steps), and the
        state there.
    """
    lo, hi, glo = bracket
    step = math.inf
    for _ in range(30):
        tk = min(max(tk, lo), hi)
        yk = state(tk)
        gk = g(tk, yk)
        if gk == 0.0:
            step = 0.0
            break
        if (gk > 0.0) == (glo > 0.0):
            lo, glo = tk, gk
        else:
            hi = tk
        gd = gdot(tk, yk)
        step = gk / gd if gd != 0.0 else math.inf
        t_next = tk - step
        if abs(step) <= 1e-14 * max(1.0, abs(tk)):
            break
        tk = t_next if lo < t_next < hi else 0.5 * (lo + hi)
    if not abs(step) <= 1e-13 * max(1.0, abs(tk)):  # pragma: no cover - not converged
        tk = hi
        yk = state(tk)
    return tk, yk
