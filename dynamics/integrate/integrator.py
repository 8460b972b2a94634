"""The :class:`Integrator`: one model integrated piecewise between table breakpoints and contact
changes (``docs/model/dynamics.md`` section 7).

The integration stops exactly at every table breakpoint (terminal event on the angle of the cracked
gear) and at every contact change (``delta = 0``, ``delta = -B``), then restarts from the event state
with the next segment; within a segment the right-hand side is smooth, so the adaptive error control
is not fooled by a stiffness jump. An engine (:mod:`dynamics.integrate.dop853`,
:mod:`dynamics.integrate.ivp`) integrates the segments.

The seam for other drivers (e.g. a batched integration of several cases): :meth:`Integrator.run`
(a span with its samples), and per segment :meth:`Integrator.start` (state, breakpoint index and
contact regime at a start time), :meth:`Integrator.segment` (the smooth segment of a breakpoint index
and regime), :meth:`Integrator.segment_at` (the segment that holds an angle),
:meth:`Integrator.event_functions` (its terminal events with their rates) and
:meth:`Integrator.after_event` (the next breakpoint index and regime after an event); with the
model's :meth:`~dynamics.models.GearModel.segment_clamps`, :meth:`~dynamics.models.GearModel.equations`
and :meth:`~dynamics.models.GearModel.rhs_source`, and the table's
:attr:`~itvms.table.StiffnessTable.cells`, that is all :mod:`dynamics.batch` uses.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from dynamics.dense import StepLog
from dynamics.engines import ENGINES, IMPLICIT_METHODS, METHODS, resolve_engine
from dynamics.integrate.dop853 import run_dop853
from dynamics.integrate.ivp import BudgetExceeded, run_solve_ivp
from dynamics.models import BACK, DRIVE, GAP, REGIMES, GearModel, Segment
from itvms.errors import ConfigError, ConvergenceError
from itvms.table import TWO_PI

__all__ = ["Integrator", "check_settings"]

_EVENT_KINDS = {"leave_drive": GAP, "enter_drive": DRIVE, "enter_back": BACK, "leave_back": GAP}


def check_settings(method: str, rtol: float, atol: float) -> None:
    """Refuse an unknown method or tolerances out of range (naming the key, range and value).

    Parameters
    ----------
    method : str
        ``dynamics.method``: a ``scipy.integrate.solve_ivp`` method.
    rtol, atol : float
        ``dynamics.rtol`` (dimensionless) and ``dynamics.atol`` (SI, all states).
    """
    if method not in METHODS:
        raise ConfigError(f"dynamics.method must be one of {', '.join(map(repr, METHODS))}; got {method!r}")
    if not (isinstance(rtol, int | float) and math.isfinite(rtol) and 1e-13 <= rtol <= 1e-1):
        raise ConfigError(f"dynamics.rtol must be in [1e-13, 0.1]; got {rtol!r}")
    if not (isinstance(atol, int | float) and math.isfinite(atol) and 0.0 < atol <= 1.0):
        raise ConfigError(f"dynamics.atol must be in (0, 1]; got {atol!r}")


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
        check_settings(method, rtol, atol)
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
        #: the compiled right-hand side of the dop853 engine (None: not yet tried; False: not
        #: compilable or no C compiler), :func:`dynamics.batch_rhs.compiled_model`
        self.compiled: Any = None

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
                raise BudgetExceeded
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

    def _run_dop853(self, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
        return run_dop853(self, t0, y0, t1, t_samples)

    def _run_solve_ivp(self, t0: float, y0: np.ndarray, t1: float, t_samples: np.ndarray | None):
        return run_solve_ivp(self, t0, y0, t1, t_samples)

    # ------------------------------------------------------------------ the public seam
    def start(self, t0: float, y0) -> tuple[float, np.ndarray, int | None, int]:
        """``(t, y, breakpoint index, contact regime)`` at the start ``(t0, y0)`` (state checked)."""
        return self._start(t0, y0)

    def segment(self, g: int | None, regime: int) -> Segment:
        """The smooth segment before breakpoint ``g`` (None: no table breakpoints) in ``regime``."""
        return self._segment(g, regime)

    def segment_at(self, theta: float, regime: int) -> Segment:
        """The smooth segment (contact ``regime``) of the breakpoint interval that holds the unwrapped
        angle ``theta`` (rad) of the angle gear: ``lo <= theta < hi``.

        Parameters
        ----------
        theta : float
            Unwrapped angle, rad.
        regime : int
            Contact regime (:data:`dynamics.models.REGIMES`).

        Returns
        -------
        Segment
        """
        return self._segment(self._first_index_after(theta), regime)

    def event_functions(self, seg: Segment) -> list[tuple[str, float, object, object]]:
        """``(kind, direction, g(t, y), g'(t, y))`` of the terminal events of ``seg``."""
        return self._event_functions(seg)

    def after_event(self, kind: str, t_new: float, t: float, same_time: int, g: int | None, regime: int):
        """Count the event ``kind`` at ``t_new`` (segment started at ``t``): ``(events without progress,
        breakpoint index, regime)`` of the next segment (chattering refused)."""
        return self._after_event(kind, t_new, t, same_time, g, regime)


def _angle_rate(m: GearModel):
    def rate(t, y):
        return m.angle_rate(y, t)

    return rate
