"""Piecewise time integration (``docs/model/dynamics.md`` section 7).

The motion is cut into smooth segments: the integration stops exactly at every table breakpoint
(terminal event on the angle of the cracked gear) and at every contact change (``delta = 0``,
``delta = -B``), then restarts from the event state with the next segment. Within a segment the
right-hand side is smooth, so the adaptive error control is not fooled by a stiffness jump.

Two engines integrate a segment:

* ``"dop853"``: scipy's compiled DOP853 (Hairer, Norsett & Wanner 1993, *Solving Ordinary
  Differential Equations I*, section II.10) through ``scipy.integrate.ode``. The solver steps to
  each output time (exact solver states at the samples, no interpolation); a ``solout`` callback
  watches the event functions at every accepted step and stops at the first sign change; the event
  time is then found by Newton iteration on the event function, re-integrating from the start of
  that step (the derivatives of the event functions are state components).
* ``"solve_ivp"``: ``scipy.integrate.solve_ivp`` (any of its methods) with terminal events and
  ``t_eval``.

:func:`simulate` adds warm-up revolutions, optional shooting for the periodic steady state and the
uniform resampling of the record from the solver's dense output.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import ode, solve_ivp

from dynamics.acquisition import SensorChain
from dynamics.dense import StepLog
from dynamics.engines import ENGINES, IMPLICIT_METHODS, METHODS, resolve_engine
from dynamics.models import BACK, DRIVE, GAP, REGIMES, GearModel, Segment, SpeedRamp, make_model
from dynamics.params import DynamicsParameters
from dynamics.result import SimulationResult
from dynamics.run import RunSettings
from dynamics.signals import signals_held
from itvms.errors import ConfigError, ConvergenceError
from itvms.table import TWO_PI

__all__ = [
    "METHODS",
    "ENGINES",
    "Integrator",
    "resolve_engine",
    "simulate",
    "shoot_periodic",
    "ShootingReport",
]

#: the measurement chain :func:`simulate` prepares the record for by default
_DEFAULT_SENSOR = SensorChain()
#: time intervals below ``_TINY max(1, |t|)`` are not integrated (DOP853 rejects them as too small)
_TINY = 1e-14
#: the defaults of :func:`simulate` (those of the ``[dynamics]`` keys)
_RUN = RunSettings()
_EVENT_KINDS = {"leave_drive": GAP, "enter_drive": DRIVE, "enter_back": BACK, "leave_back": GAP}


def _check_settings(method: str, rtol: float, atol: float) -> None:
    if method not in METHODS:
        raise ConfigError(f"dynamics.method must be one of {', '.join(map(repr, METHODS))}; got {method!r}")
    if not (isinstance(rtol, int | float) and math.isfinite(rtol) and 1e-13 <= rtol <= 1e-1):
        raise ConfigError(f"dynamics.rtol must be in [1e-13, 0.1]; got {rtol!r}")
    if not (isinstance(atol, int | float) and math.isfinite(atol) and 0.0 < atol <= 1.0):
        raise ConfigError(f"dynamics.atol must be in (0, 1]; got {atol!r}")


class _BudgetExceeded(Exception):
    pass


class Integrator:
    """Integrate one model piecewise between breakpoints and contact changes.

    Parameters
    ----------
    model : GearModel
    method : str
        Any ``solve_ivp`` method (default ``"DOP853"``).
    rtol, atol : float
        Tolerances of ``solve_ivp`` (``atol`` in SI units, all states).
    max_nfev : int
        Budget of right-hand-side evaluations; exceeding it raises :class:`ConvergenceError`
        (instead of a hang on a too stiff parameter set).
    engine : {"auto", "dop853", "solve_ivp"}
        ``"auto"`` (default): compiled DOP853 for ``method="DOP853"``, ``solve_ivp`` otherwise.

    Attributes
    ----------
    nfev, n_calls, n_breakpoints, n_contact_events : int
        Counters over the life of the integrator.
    """

    def __init__(
        self,
        model: GearModel,
        method: str = "DOP853",
        rtol: float = 1e-6,
        atol: float = 1e-12,
        max_nfev: int = 50_000_000,
        engine: str = "auto",
    ) -> None:
        _check_settings(method, rtol, atol)
        self.engine = resolve_engine(engine, method)
        self.model = model
        self.method = method
        self.rtol = float(rtol)
        self.atol = float(atol)
        self.max_nfev = int(max_nfev)
        bps = np.asarray(model.table.breakpoints_rad, dtype=float)
        self._bps = bps.tolist()
        self.nfev = 0
        self.n_calls = 0
        self.n_breakpoints = 0
        self.n_contact_events = 0
        self._cache: dict[tuple, tuple] = {}
        self._budget = [self.max_nfev]
        #: optional ``progress(t)`` callable, called with the time (s) reached after each segment
        self.progress: Callable[[float], object] | None = None
        #: optional :class:`dynamics.dense.StepLog`: when set, every accepted step is recorded there
        self.steps: StepLog | None = None

    # ------------------------------------------------------------------ breakpoints
    def _bp_angle(self, g: int) -> float:
        nb = len(self._bps)
        r, i = divmod(g, nb)
        return self._bps[i] + TWO_PI * r

    def _first_index_after(self, theta: float) -> int:
        """Global index of the first breakpoint strictly after ``theta`` (rad, unwrapped)."""
        nb = len(self._bps)
        r = math.floor(theta / TWO_PI)
        g = r * nb
        while self._bp_angle(g) <= theta:
            g += 1
        while g > 0 and self._bp_angle(g - 1) > theta:
            g -= 1
        return g

    def _segment(self, g: int | None, regime: int) -> Segment:
        if g is None:
            return Segment(regime=regime)
        return Segment(lo=self._bp_angle(g - 1), hi=self._bp_angle(g), regime=regime)

    def _functions(self, seg: Segment):
        key = (seg.lo, seg.hi, seg.regime)
        f = self._cache.get(key)
        if f is None:
            if len(self._cache) > 4096:
                self._cache.clear()
            jac = self.model.jacobian(seg) if self.method in IMPLICIT_METHODS else None
            f = (self._counted(self.model.rhs(seg)), self._events(seg), jac)
            self._cache[key] = f
        return f

    def _counted(self, rhs):
        """Wrap a RHS with the evaluation budget (a stiff parameter set raises instead of hanging)."""
        budget = self._budget

        def fun(t, y):
            budget[0] -= 1
            if budget[0] < 0:
                raise _BudgetExceeded
            return rhs(t, y)

        return fun

    def _events(self, seg: Segment):
        m = self.model
        evs = []
        kinds = []
        if math.isfinite(seg.hi):
            hi = seg.hi

            def ev_bp(t, y):
                return m.angle(t, y) - hi

            ev_bp.__dict__.update(terminal=True, direction=1.0)
            evs.append(ev_bp)
            kinds.append("breakpoint")
        B = m.p.backlash_m
        if seg.regime in (DRIVE, GAP):

            def ev_zero(t, y):
                return m.delta(t, y)

            ev_zero.__dict__.update(terminal=True, direction=-1.0 if seg.regime == DRIVE else 1.0)
            evs.append(ev_zero)
            kinds.append("leave_drive" if seg.regime == DRIVE else "enter_drive")
        if seg.regime in (GAP, BACK):

            def ev_back(t, y):
                return m.delta(t, y) + B

            ev_back.__dict__.update(terminal=True, direction=-1.0 if seg.regime == GAP else 1.0)
            evs.append(ev_back)
            kinds.append("enter_back" if seg.regime == GAP else "leave_back")
        return evs, kinds

    # ------------------------------------------------------------------ main loop
    def run(self, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None = None):
        """Integrate from ``(t0, y0)`` to ``t1``; return ``(y1, samples)``.

        ``t_samples``: sorted times in [t0, t1] at which the state and the outputs are recorded;
        ``samples`` is then a dict of output arrays plus ``"_states"`` (n, len(t_samples)), else None.
        """
        return getattr(self, ENGINES[self.engine].runner)(t0, y0, t1, t_samples)

    def _start(self, t0: float, y0) -> tuple[float, np.ndarray, int | None, int]:
        m = self.model
        y = np.array(y0, dtype=float)
        if y.shape != (m.n,) or not np.all(np.isfinite(y)):
            raise ConfigError(
                f"initial state must be {m.n} finite numbers ({', '.join(m.state_names)}); "
                f"got {np.asarray(y0)!r}"
            )
        t = float(t0)
        theta = m.angle(t, y)
        g = self._first_index_after(theta) if self._bps else None
        return t, y, g, m.regime_of(m.delta(t, y))

    def _budget_error(self, t: float, t1: float) -> ConvergenceError:
        return ConvergenceError(
            f"more than max_nfev = {self.max_nfev} right-hand-side evaluations before t = {t:.6g} s "
            f"(end {t1:.6g} s): the model is too stiff for {self.method} at rtol={self.rtol:g} "
            "(check bearing/shaft stiffness) or the budget dynamics.max_nfev is too small"
        )

    def _event_functions(self, seg: Segment) -> list[tuple[str, float, object, object]]:
        """``(kind, direction, g(t, y), g'(t, y))`` of the terminal events of a segment."""
        m = self.model
        out: list[tuple[str, float, object, object]] = []
        if math.isfinite(seg.hi):
            out.append(("breakpoint", 1.0, m.event_function("angle", -seg.hi), _angle_rate(m)))
        B = m.p.backlash_m
        if seg.regime in (DRIVE, GAP):
            g = m.event_function("delta")
            kind, direction = ("leave_drive", -1.0) if seg.regime == DRIVE else ("enter_drive", 1.0)
            out.append((kind, direction, g, m.delta_rate))
        if seg.regime in (GAP, BACK):
            g = m.event_function("delta", B)
            kind, direction = ("enter_back", -1.0) if seg.regime == GAP else ("leave_back", 1.0)
            out.append((kind, direction, g, m.delta_rate))
        return out

    def _run_dop853(self, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
        m = self.model
        t, y, g, regime = self._start(t0, y0)
        ts = np.empty(0) if t_samples is None else np.asarray(t_samples, dtype=float)
        i_s = int(np.searchsorted(ts, t, side="left"))
        if i_s:  # pragma: no cover - defensive
            raise ConfigError(f"sample times before the start time {t!r}")
        ts_list = ts.tolist()
        record = _SampleRecord(t_samples, m)
        same_time_events = 0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # scipy warns on idid < 0; we raise instead
            while t < t1:
                if self.progress is not None:
                    self.progress(t)
                seg = self._segment(g, regime)
                rhs = m.rhs(seg)
                evs = self._event_functions(seg)
                gs = [e[2] for e in evs]
                dirs = [e[1] for e in evs]
                hit: list[int] = []  # events whose sign changed over the last step
                prev: list = [None, None, None]  # (t, event values, state) at the previous step end
                stop: list = []  # (ta, ya, tb, yb) of the step with the sign change

                log = self.steps
                if log is not None:
                    log.open(rhs, m)

                def solout(tt, yy, gs=gs, dirs=dirs, hit=hit, prev=prev, stop=stop, log=log):
                    vals = [g(tt, yy) for g in gs]
                    pv = prev[1]
                    if pv is not None:
                        for i, d in enumerate(dirs):
                            a, b = pv[i], vals[i]
                            # a segment may start exactly on an event surface (a == 0: the event just
                            # located); leaving it to the event's side is a crossing too
                            if (
                                (a < 0.0 <= b or (a == 0.0 < b))
                                if d > 0
                                else (a > 0.0 >= b or (a == 0.0 > b))
                            ):
                                hit.append(i)
                        if hit:
                            stop.extend((prev[0], prev[2], tt, np.array(yy)))
                            return -1
                    prev[0], prev[1], prev[2] = tt, vals, np.array(yy)
                    if log is not None:
                        log.add(tt, prev[2])
                    return 0

                budget = self.max_nfev - self.nfev
                if budget <= 0:
                    raise self._budget_error(t, t1)
                r = ode(rhs).set_integrator(
                    "dop853", rtol=self.rtol, atol=self.atol, nsteps=max(10, budget // 12 + 1)
                )
                if evs or log is not None:
                    r.set_solout(solout)
                r.set_initial_value(y, t)
                self.n_calls += 1
                seg_t: list[float] = []
                seg_y: list[np.ndarray] = []
                # SIGINT / SIGTERM held for the segment (not per call: installing a handler costs ~1 us);
                # one that arrives stops the segment after the call and is delivered on leaving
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
                            self.nfev += int(r._integrator.iwork[16])  # Hairer's NFCN of this call
                            code = r.get_return_code()
                        if code == -2 or self.nfev > self.max_nfev:
                            raise self._budget_error(r.t, t1)
                        if code < 0:
                            raise self._dop853_error(r, code, regime)
                        if hit:
                            break
                        if i_s < len(ts_list) and target == ts_list[i_s]:
                            yk = np.array(yk)
                            seg_t.append(target)
                            seg_y.append(yk)
                            i_s += 1
                        if target >= t1:
                            break
                _release(r)
                if interrupted:  # delivered to a handler that did not stop the run: stop it here
                    raise KeyboardInterrupt
                if seg_t:
                    record.add(m, seg, np.array(seg_t), np.array(seg_y).T)
                if not hit:
                    t = t1
                    y = np.array(r.y)
                    if log is not None:
                        log.close()
                    break
                ta, ya, tb, yb = stop
                with signals_held() as interrupted:
                    cand = [self._locate(rhs, evs[i][2], evs[i][3], ta, ya, tb, yb) for i in hit]
                if interrupted:
                    raise KeyboardInterrupt
                # earliest event (ties: the breakpoint, listed first)
                j = min(range(len(cand)), key=lambda k: (cand[k][0], hit[k]))
                i_ev = hit[j]
                t_new, y = cand[j]
                if log is not None:
                    log.add(t_new, y)
                    log.close()
                same_time_events, g, regime = self._after_event(
                    evs[i_ev][0], t_new, t, same_time_events, g, regime
                )
                t = t_new
                if not np.all(np.isfinite(y)):
                    raise ConvergenceError(f"the state became non-finite at t = {t:.9g} s")
        return y, record.finish(i_s)

    def _after_event(self, kind: str, t_new: float, t: float, same_time: int, g: int | None, regime: int):
        """Count the event ``kind`` found at ``t_new`` (after ``t``); return the updated
        (events-without-progress count, breakpoint segment index, contact regime). Both engines."""
        same_time = same_time + 1 if t_new <= t else 0
        if same_time > 50:
            raise ConvergenceError(
                f"event chattering at t = {t_new:.9g} s (contact regime {REGIMES[regime]}): "
                "50 events without progress"
            )
        if kind == "breakpoint":
            assert g is not None  # a breakpoint event exists only where there are breakpoints
            self.n_breakpoints += 1
            return same_time, g + 1, regime
        self.n_contact_events += 1
        return same_time, g, _EVENT_KINDS[kind]

    def _dop853_error(self, r, code: int, regime: int | None) -> ConvergenceError:
        where = f" in the {REGIMES[regime]} regime" if regime is not None else " (event location)"
        return ConvergenceError(
            f"DOP853 (scipy.integrate.ode, rtol={self.rtol:g}, atol={self.atol:g}) failed at "
            f"t = {r.t:.9g} s{where}: {r._integrator.messages.get(code, f'return code {code}')}"
        )

    def _locate(self, rhs, g, gdot, ta: float, ya: np.ndarray, tb: float, yb: np.ndarray):
        """Event time in ``(ta, tb]`` and the state there: safeguarded Newton on ``g``.

        The state at a trial time is integrated from the start ``(ta, ya)`` of the solver step that
        crossed the event (same tolerances), so the event state has the accuracy of the solver, not
        of an interpolant; ``gdot`` is the exact rate of ``g`` from the state.
        """
        r = ode(rhs).set_integrator("dop853", rtol=self.rtol, atol=self.atol, nsteps=10_000)

        def state(tk):
            if tk == tb:
                return yb
            if tk - ta <= _TINY * max(1.0, abs(tk)):
                return ya
            r.set_initial_value(ya, ta)
            yk = np.array(r.integrate(tk))
            self.nfev += int(r._integrator.iwork[16])
            code = r.get_return_code()
            if code < 0:
                raise self._dop853_error(r, code, None)
            return yk

        ga, gb = g(ta, ya), g(tb, yb)
        lo, hi, glo = ta, tb, ga
        tk = ta + (tb - ta) * ga / (ga - gb) if ga != gb else tb
        yk, gk, step = yb, gb, math.inf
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
            if not (lo < t_next < hi):
                t_next = 0.5 * (lo + hi)
            tk = t_next
        if not abs(step) <= 1e-13 * max(1.0, abs(tk)):  # pragma: no cover - not converged
            tk = hi
            yk = state(tk)
        _release(r)
        return tk, yk

    def _run_solve_ivp(self, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
        m = self.model
        t, y, g, regime = self._start(t0, y0)
        ts = np.empty(0) if t_samples is None else np.asarray(t_samples, dtype=float)
        i_s = 0
        record = _SampleRecord(t_samples, m)
        p = m.p
        t_rev = p.revolution_period
        same_time_events = 0
        while t < t1:
            if self.progress is not None:
                self.progress(t)
            seg = self._segment(g, regime)
            rhs, (events, kinds), jac = self._functions(seg)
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
            try:
                sol = solve_ivp(
                    rhs,
                    (t, t_end),
                    y,
                    method=self.method,
                    rtol=self.rtol,
                    atol=self.atol,
                    t_eval=t_eval,
                    events=events or None,
                    dense_output=self.steps is not None,
                    **({"jac": jac} if jac is not None else {}),
                )
            except _BudgetExceeded:
                raise ConvergenceError(
                    f"more than max_nfev = {self.max_nfev} right-hand-side evaluations "
                    f"before t = {t_end:.6g} s "
                    f"(segment from t = {t:.6g} s, end {t1:.6g} s): the model is too stiff for {self.method} "
                    f"at rtol={self.rtol:g} (check bearing/shaft stiffness) or the budget dynamics.max_nfev is too small"
                ) from None
            self.nfev += sol.nfev
            self.n_calls += 1
            if sol.status == -1:
                raise ConvergenceError(
                    f"solve_ivp ({self.method}, rtol={self.rtol:g}, atol={self.atol:g}) failed at "
                    f"t = {t:.9g} s in the {REGIMES[regime]} regime: {sol.message}"
                )
            if self.steps is not None and sol.sol is not None:
                _log_steps(self.steps, m.rhs(seg), m, sol)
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
                same_time_events, g, regime = self._after_event(
                    kinds[i_ev], t_new, t, same_time_events, g, regime
                )
                t = t_new
            else:
                t = t_end
                y = np.array(sol.y[:, n_got - 1], dtype=float)
            if not np.all(np.isfinite(y)):
                raise ConvergenceError(f"the state became non-finite at t = {t:.9g} s")
        return y, record.finish(i_s)


def _release(r: ode) -> None:
    """Drop the work arrays, the callback and the solver state of a finished ``scipy.integrate.ode``
    DOP853 integrator: each one stays referenced after its last call (one per segment and per event
    location), so their buffers would otherwise grow with the length of the run."""
    it = r._integrator
    it.call_args = None
    it.work = None
    it.iwork = None
    it.solout = None


class _SampleRecord:
    """The outputs and states of a run at its sample times, written in place segment by segment
    (preallocated: no per-segment pieces kept and joined at the end)."""

    def __init__(self, t_samples, m: GearModel) -> None:
        self.n = -1 if t_samples is None else int(np.size(t_samples))
        self.i = 0
        self.out: dict[str, np.ndarray] | None = None
        self.states = np.empty((m.n, max(self.n, 0)))
        self.names = tuple(m.output_units)

    def add(self, m: GearModel, seg: Segment, t: np.ndarray, Y: np.ndarray) -> None:
        """The samples at the times ``t`` of segment ``seg`` with the states ``Y`` (n, len(t))."""
        if self.n < 0:
            return
        vals = m.outputs(seg, t, Y)
        if self.out is None:
            self.out = {k: np.empty(self.n, dtype=np.asarray(v).dtype) for k, v in vals.items()}
        i, j = self.i, self.i + t.size
        for k, v in vals.items():
            a = self.out[k]
            if not np.can_cast(np.asarray(v).dtype, a.dtype, casting="safe"):
                a = self.out[k] = a.astype(np.result_type(a, v))
            a[i:j] = v
        self.states[:, i:j] = Y
        self.i = j

    def finish(self, n_recorded: int):
        """The recorded samples (None without sample times), checked complete."""
        if self.n < 0:
            return None
        if n_recorded != self.n or self.i != self.n:  # pragma: no cover - defensive
            raise ConvergenceError(f"recorded {n_recorded} of {self.n} samples")
        out: dict[str, np.ndarray] = dict(self.out) if self.out is not None else {}
        if self.out is None:
            out.update({k: np.empty(0) for k in self.names})
        out["_states"] = self.states
        return out


def _log_steps(log: StepLog, rhs, m: GearModel, sol) -> None:
    """Hand the step ends of one ``solve_ivp`` call (its dense solution's nodes) to ``log``."""
    log.open(rhs, m)
    for tk in sol.sol.ts:
        log.add(float(tk), sol.sol(tk))
    log.close()


def _angle_rate(m: GearModel):
    def rate(t, y):
        return m.angle_rate(y, t)

    return rate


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


# ---------------------------------------------------------------------------------------- shooting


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
        J = np.empty((v.size, v.size))
        for j in range(v.size):
            h = 1e-5 * max(abs(v[j]), scales[j])
            vj = v.copy()
            vj[j] += h
            J[:, j] = (residual(vj) - R) / h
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


# ---------------------------------------------------------------------------------------- front end


def simulate(
    table,
    params: DynamicsParameters | None = None,
    *,
    method: str = _RUN.method,
    rtol: float = _RUN.rtol,
    atol: float = _RUN.atol,
    duration_s: float = _RUN.duration_s,
    rate_hz: float = _RUN.rate_hz,
    warmup_revs: float = _RUN.warmup_revs,
    shooting: bool = _RUN.shooting,
    y0: np.ndarray | None = None,
    max_nfev: int = _RUN.max_nfev,
    engine: str = _RUN.engine,
    progress: Callable[[float], object] | None = None,
    ramp_end_rad_s: float | None = None,
    sensor: SensorChain | None = _DEFAULT_SENSOR,
    dense_signals: tuple[str, ...] = (),
    dense_pad_s: float = 0.0,
) -> SimulationResult:
    """Simulate the gear pair and record uniform time histories.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness over one revolution of the cracked gear.
    params : DynamicsParameters
        From :func:`~dynamics.params.parameters_from_table` (required).
    method : str
        ``solve_ivp`` method: ``"DOP853"`` (default), ``"RK45"``, ``"RK23"``, ``"Radau"``, ``"BDF"``,
        ``"LSODA"``.
    rtol, atol : float
        Solver tolerances (``atol`` SI, all states).
    duration_s : float
        Recorded duration after the warm-up, s (> 0).
    rate_hz : float
        Output sampling rate, Hz (>= 1); ``floor(duration_s rate_hz)`` samples (at least 1).
    warmup_revs : float
        Revolutions of the angle gear integrated before the record starts (>= 0).
    shooting : bool
        Replace the warm-up end state by the periodic steady state (Newton shooting over one
        revolution); the residual goes to ``result.info["shooting"]``.
    y0 : ndarray, optional
        Initial state at ``t = 0`` (default: static equilibrium at angle 0).
    max_nfev : int
        Budget of RHS evaluations (:class:`ConvergenceError` beyond); default the ``dynamics.max_nfev``
        key's (5e7).
    engine : {"auto", "dop853", "solve_ivp"}
        ``"dop853"``: scipy's compiled DOP853 (``scipy.integrate.ode``), about 4x faster;
        ``"solve_ivp"``: ``scipy.integrate.solve_ivp`` with ``method``; ``"auto"`` (default):
        ``"dop853"`` when ``method="DOP853"``, else ``"solve_ivp"``. The engine that ran is
        ``result.info["engine"]``.
    progress : callable, optional
        ``progress(fraction)`` is called during the integration with the fraction in [0, 1] of the
        simulated time (warm-up + record) done, e.g. to drive a progress bar; last call with 1.0.
    ramp_end_rad_s : float, optional
        Run-up (or run-down): the nominal pinion speed rises linearly over the record from
        ``params.speed_rad_s`` to this value, rad/s (> 0), i.e. ``alpha1 = (ramp_end_rad_s - omega1) /
        duration_s`` from the end of the warm-up (run at ``params.speed_rad_s``) on; the drive supplies
        the torque that accelerates the train (``docs/model/dynamics.md`` section 4.6). ``None``
        (default) or ``params.speed_rad_s``: constant speed. The ramp goes to ``result.info["ramp"]``.
    sensor : dynamics.acquisition.SensorChain or None
        The measurement chain the record is measured with (``result.diagnostics()``,
        :func:`dynamics.monitoring.analyse`): its signal's displacement and the angle are recorded as
        dense output with the pre/post-roll it needs. Default ``SensorChain()``; None: no dense record
        (the diagnostics are then the ideal ones, FM4/NA4/NB4 undefined).
    dense_signals : tuple of str
        Further signals recorded as dense output (:mod:`dynamics.dense`) in ``result.dense``: displacements
        (``"y1"``), or accelerations whose displacement is recorded (``"ay1"``); the unwrapped angle
        of the angle gear (``"angle"``) is always added. Empty (default): no dense record.
    dense_pad_s : float
        The dense record extends this long before and after the record, s (>= 0; taken from the end
        of the warm-up, or, with ``shooting``, from one more revolution before the periodic state).

    Returns
    -------
    SimulationResult
        ``t`` starts at 0 at the end of the warm-up.

    Raises
    ------
    ConfigError
        Bad settings (naming the parameter, range and value).
    ConvergenceError
        The solver failed (scipy's message) or the RHS budget was exceeded.
    """
    if params is None:
        raise ConfigError("simulate needs params: build them with dynamics.params.parameters_from_table")
    _check_settings(method, rtol, atol)
    engine = resolve_engine(engine, method)
    for name, v, lo, hi in (
        ("duration_s", duration_s, 0.0, 1e4),
        ("rate_hz", rate_hz, 1.0, 1e8),
        ("warmup_revs", warmup_revs, 0.0, 1e4),
        ("max_nfev", max_nfev, 1.0, 1e12),
    ):
        if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi) or (
            name == "duration_s" and v <= 0.0
        ):
            bracket = "(" if name == "duration_s" else "["
            raise ConfigError(f"dynamics.{name} must be in {bracket}{lo!r}, {hi!r}]; got {v!r}")
    ramp_alpha = None
    if ramp_end_rad_s is not None:
        w_end = ramp_end_rad_s
        if not (isinstance(w_end, int | float) and math.isfinite(w_end) and 0.0 < w_end <= 1e5):
            raise ConfigError(
                f"ramp_end_rad_s (end speed of the ramp) must be in (0, 1e5] rad/s; got {w_end!r}"
            )
        alpha1 = (float(w_end) - params.speed_rad_s) / float(duration_s)
        if alpha1 != 0.0:
            ramp_alpha = alpha1
    wall0 = time.perf_counter()
    model = make_model(params, table)
    integ = Integrator(model, method, rtol, atol, max_nfev=max_nfev, engine=engine)
    z = model.initial_state() if y0 is None else np.array(y0, dtype=float)
    t_w = warmup_revs * params.revolution_period
    if progress is not None:
        t_total = t_w + max(duration_s, 0.5 / rate_hz)
        integ.progress = lambda t: progress(min(1.0, max(0.0, t / t_total)))
    t_end = t_w + (max(1, int(math.floor(duration_s * rate_hz + 1e-9))) - 1) / float(rate_hz)
    if sensor is not None:
        opts = sensor.simulate_options(params.model, float(rate_hz))
        dense_signals = tuple(dict.fromkeys((*opts["dense_signals"], *dense_signals)))
        dense_pad_s = max(float(dense_pad_s), opts["dense_pad_s"])
    log = _dense_log(dense_signals, dense_pad_s, t_w, max(t_end, t_w + 0.5 / rate_hz))
    integ.steps = None if shooting else log
    if t_w > 0.0:
        z, _ = integ.run(0.0, z, t_w)
    info: dict = {}
    if shooting:
        z, rep = shoot_periodic(integ, t_w, z)
        _preroll(integ, log, z, t_w, dense_pad_s)
        info["shooting"] = {
            "residual": rep.residual,
            "iterations": rep.iterations,
            "converged": rep.converged,
            "history": list(rep.history),
            "nfev": rep.nfev,
        }
    n = max(1, int(math.floor(duration_s * rate_hz + 1e-9)))
    t_rec = np.arange(n) / float(rate_hz)
    t_samples = t_w + t_rec
    t_end = t_samples[-1]
    if t_end <= t_w:
        t_end = t_w + 0.5 / rate_hz
    integ.steps = log
    rec = integ
    if ramp_alpha is not None:
        # the record runs on the ramped model; its relative states continue the warm-up's (the
        # nominal angle and speed are continuous at t_w)
        ramped = make_model(params, table, SpeedRamp(alpha1=ramp_alpha, t0=t_w))
        rec = Integrator(ramped, method, rtol, atol, max_nfev=max(1, max_nfev - integ.nfev), engine=engine)
        rec.progress = integ.progress
        rec.steps = log
        info["ramp"] = {
            "start_rpm": params.speed_rad_s * 60.0 / TWO_PI,
            "end_rpm": float(ramp_end_rad_s or 0.0) * 60.0 / TWO_PI,
            "alpha1_rad_s2": ramp_alpha,
            "duration_s": float(duration_s),
        }
    _, samples = rec.run(t_w, z, t_end if log is None else log.t_hi, t_samples)
    if rec is not integ:
        integ.nfev += rec.nfev
        integ.n_calls += rec.n_calls
        integ.n_breakpoints += rec.n_breakpoints
        integ.n_contact_events += rec.n_contact_events
    if progress is not None:
        progress(1.0)
    wall = time.perf_counter() - wall0
    states = samples.pop("_states")
    ang = np.mod(samples["angle"], TWO_PI)
    samples["angle"] = np.where(ang >= TWO_PI, 0.0, ang)  # mod of a tiny negative angle rounds to 2 pi
    info.update(
        engine=engine,
        method=method,
        rtol=rtol,
        atol=atol,
        duration_s=duration_s,
        rate_hz=rate_hz,
        warmup_revs=warmup_revs,
        t_start_s=t_w,
        nfev=integ.nfev,
        solver_calls=integ.n_calls,
        breakpoints=integ.n_breakpoints,
        contact_events=integ.n_contact_events,
        wall_s=wall,
        table_hash=getattr(table, "content_hash", None),
    )
    dense = None
    if log is not None:
        dense = log.finish(t_ref=t_w)
        info.update(nfev=integ.nfev + log.nfev, dense_nfev=log.nfev, dense_pad_s=float(dense_pad_s))
    units = model.output_units
    signals = {k: (units[k], v) for k, v in samples.items()}
    return SimulationResult(
        t=t_rec,
        signals_=signals,
        states=states,
        state_names=model.state_names,
        params=params,
        info=info,
        dense=dense,
        sensor=sensor,
    )


def _dense_log(names: tuple[str, ...], pad: float, t_w: float, t_end: float) -> StepLog | None:
    """The step log of a dense record over ``[t_w - pad, t_end + pad]`` (None without signals)."""
    if not names:
        return None
    if not (isinstance(pad, int | float) and math.isfinite(pad) and 0.0 <= pad <= 10.0):
        raise ConfigError(f"dense_pad_s must be in [0, 10] s; got {pad!r}")
    return StepLog(t_w - pad, t_end + pad, ("angle", *(n for n in names if n != "angle")))


def _preroll(integ: Integrator, log: StepLog | None, z: np.ndarray, t_w: float, pad: float) -> None:
    """Dense pre-roll before the periodic state ``z`` at ``t_w`` found by shooting: integrate whole
    revolutions ending at ``t_w`` from the same (periodic) state, recording their steps."""
    if log is None or pad <= 0.0:
        return
    T = integ.model.p.revolution_period
    k = max(1, math.ceil(pad / T))
    integ.steps = log
    integ.run(t_w - k * T, z, t_w)
    integ.steps = None
