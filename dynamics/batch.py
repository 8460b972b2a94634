"""Batched integration: cases that share a model and a speed profile integrated together.

A crack-depth series, ensemble members or a healthy + cracked pair differ only in their stiffness
table (and what follows from it, e.g. the mesh damping of the damping ratio). :func:`simulate_batch`
integrates them as one stacked system ``Y = [z_1, ..., z_B]`` with scipy's compiled DOP853 (Hairer,
Norsett & Wanner 1993, *Solving Ordinary Differential Equations I*, section II.10): one right-hand-side
call per stage for the whole batch (the Python call, not the arithmetic, is what a single run pays),
one step-size control whose error norm runs over every state of every case.

The right-hand side is the models' own generated source (:meth:`GearModel.rhs_source`): its
mesh-force lines (angle, deflection, excitation, stiffness, force) are executed on arrays over the
cases, with the numbers that differ between the cases' sources (e.g. the mesh damping) as arrays; the
rows ``z'' = b - A z - B z' - h F`` use the models' matrices (equal for all cases, checked). The
stiffness of each case comes from its own table with the operations of
:meth:`itvms.table.StiffnessTable.scalar_evaluator` (bit-identical values).

Segments stay per case (``docs/model/dynamics.md`` section 7): each case has its own breakpoint
segment; when a step crosses the breakpoint of some cases, those cases are re-integrated over that
step alone by :class:`dynamics.integrate.Integrator` (which stops at the breakpoint exactly, as a
single run does) and the batch restarts at the step end. The batch changes which steps the cases
take, not the equations: the results equal one-at-a-time runs within the solver tolerance. The
stacked error norm is the RMS over the ``B`` cases, so one case's local error may reach ``sqrt(B)``
times the tolerance of a single run.

Batchable: constant speed, no backlash (one contact regime), no shooting, engine ``dop853``; tables
with a load axis or with the displacement excitation of a modified pair (not both), each case on its
own angle grid (a surface-crack table's finer grid batches with a healthy one). :func:`simulate_batch` splits the cases into the
largest batches that fit, in order, and runs a case that fits none alone.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import ode

from dynamics.acquisition import SensorChain
from dynamics.batch_rhs import c_rhs, compile_reason, python_rhs
from dynamics.dense import StepLog
from dynamics.engines import resolve_engine
from dynamics.integrate import Integrator, simulate
from dynamics.integrate.dop853 import _TINY, locate_event
from dynamics.integrate.sampling import dense_log
from dynamics.models import LINEAR, GearModel, Segment, make_model
from dynamics.params import DynamicsParameters
from dynamics.result import SimulationResult
from dynamics.run import RunSettings
from itvms.errors import ConfigError, ConvergenceError
from itvms.table import TWO_PI

__all__ = ["batch_reason", "batch_groups", "simulate_batch", "BatchIntegrator"]

_RUN = RunSettings()
_DEFAULT_SENSOR = SensorChain()


def batch_reason(models: Sequence[GearModel], engine: str = "dop853", shooting: bool = False) -> str | None:
    """Why ``models`` cannot be integrated as one batch (None: they can).

    Parameters
    ----------
    models : sequence of GearModel
        One per case.
    engine : str
        The resolved engine (batching needs ``"dop853"``).
    shooting : bool
        Newton shooting is per case (not batched).

    Returns
    -------
    str or None
    """
    if len(models) < 2:
        return "fewer than 2 cases"
    if engine != "dop853" or shooting:
        return "batching needs the dop853 engine and no shooting"
    m0 = models[0]
    for m in models:
        if m.name != m0.name:
            return "the cases need one model"
        why = compile_reason(m)
        if why is not None:
            return f"{why} (not batched)"
        if m.p.omega_a != m0.p.omega_a:
            return "the cases need one speed"
        eq, eq0 = m.equations(), m0.equations()
        if not all(np.array_equal(eq[k], eq0[k]) for k in eq0):
            return "the cases' equations differ beyond the mesh force"
        if len(m.table.breakpoints_rad) == 0:
            return "a table without breakpoints"
    return None


# ---------------------------------------------------------------------------------------- integrator


class BatchIntegrator:
    """Integrate a batch of models (:func:`batch_reason` is None) as one stacked system.

    Parameters
    ----------
    models : sequence of GearModel
    rtol, atol : float
        DOP853 tolerances of the stacked system (``atol`` SI, all states).
    max_nfev : int
        Budget of stacked right-hand-side evaluations.
    backend : {"auto", "c", "python"}
        The stacked right-hand side: the cases' generated statements compiled as one C function
        (``"c"``, needs gcc; ``"auto"`` falls back to ``"python"``) or as one Python function.

    Attributes
    ----------
    nfev : int
        Stacked right-hand-side evaluations (each evaluates every case).
    n_corrections : int
        Case-steps re-integrated alone over a breakpoint.
    integrators : list of Integrator
        One per case: its breakpoints, its steps over a breakpoint, its counters.
    logs : list of StepLog or None
        Dense record of each case (set by the caller), as :attr:`Integrator.steps`.
    """

    def __init__(
        self,
        models: Sequence[GearModel],
        rtol: float,
        atol: float,
        max_nfev: int = _RUN.max_nfev,
        backend: str = "auto",
    ):
        reason = batch_reason(models)
        if reason is not None:
            raise ConfigError(f"these cases cannot be integrated as one batch: {reason}")
        self.models = list(models)
        m0 = self.models[0]
        self.B, self.n, self.nd = len(self.models), m0.n, m0.n_dof
        self.rtol, self.atol, self.max_nfev = float(rtol), float(atol), int(max_nfev)
        self.integrators = [
            Integrator(m, "DOP853", rtol, atol, max_nfev=max_nfev, engine="dop853") for m in models
        ]
        self.lo = np.zeros(self.B)
        self.hi = np.zeros(self.B)
        self._lo_list = [0.0] * self.B
        self._hi_list = [0.0] * self.B
        self._hi_event = np.zeros(self.B)
        self._seg: list[Segment] = [Segment(regime=LINEAR)] * self.B
        crhs = c_rhs(self.models, self.lo, self.hi) if backend in ("auto", "c") else None
        if backend == "c" and crhs is None:
            raise ConfigError("batch backend 'c' needs a C compiler (gcc or $CC)")
        #: ``"c"`` (compiled from the generated statements) or ``"python"``
        self.backend = "c" if crhs is not None else "python"
        self.rhs = crhs.stacked if crhs is not None else python_rhs(self.models, self._lo_list, self._hi_list)
        #: per case, its compiled right-hand side alone and at many points (None: the model's own)
        self._one = [crhs.case(i) for i in range(self.B)] if crhs is not None else None
        self._many = [crhs.many(i) for i in range(self.B)] if crhs is not None else None
        self._ang = m0.equations()["a"].copy()
        self._om = m0.p.omega_a
        self.logs: list[StepLog | None] = [None] * self.B
        self.nfev = 0
        self.n_corrections = 0

    def _case_rhs(self, i: int):
        """Case ``i``'s right-hand side on its current segment (compiled when the batch is, reading
        the clamps ``lo[i]``, ``hi[i]`` at each call; else its model's)."""
        return self._one[i] if self._one is not None else self.models[i].rhs(self._seg[i])

    def _case_many(self, i: int):
        """Case ``i``'s derivatives at many points on its current segment (None: one call per point)."""
        return self._many[i] if self._many is not None else None

    def _set_segment(self, i: int, t: float, y: np.ndarray) -> None:
        integ, m = self.integrators[i], self.models[i]
        self._use_segment(i, integ.segment_at(m.angle(t, y), LINEAR))

    def _use_segment(self, i: int, seg: Segment) -> None:
        """Case ``i`` on ``seg``: its clamps where the compiled and Python right-hand sides read them."""
        lo, hi = self.models[i].segment_clamps(seg)
        self._seg[i] = seg
        self.lo[i], self.hi[i], self._hi_event[i] = lo, hi, seg.hi
        self._lo_list[i], self._hi_list[i] = lo, hi

    def run(
        self, t0: float, Y0: np.ndarray, t1: float, t_samples: np.ndarray | None = None
    ) -> tuple[np.ndarray, list[dict | None]]:
        """Integrate every case from ``(t0, Y0[i])`` to ``t1``; returns ``(Y1, samples)``: the states
        (B, n) at ``t1`` and, per case, the dict of :meth:`Integrator.run` (outputs and ``"_states"`` at
        ``t_samples``) or None without sample times."""
        B, n = self.B, self.n
        Y = np.array(Y0, dtype=float).reshape(B, n)
        t = float(t0)
        for i in range(B):
            self._set_segment(i, t, Y[i])
        ts = [] if t_samples is None else np.asarray(t_samples, dtype=float).tolist()
        rec = _Recorder(self.models, t_samples is not None)
        i_s = 0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            while t < t1:
                for i, log in enumerate(self.logs):
                    if log is not None and log._cur is None:
                        log.open(self._case_rhs(i), self.models[i], self._case_many(i))
                hit, stop, r, i_s = self._segment_run(t, Y, t1, ts, i_s, rec)
                if not hit:
                    Y = np.array(r.y).reshape(B, n)
                    break
                t, Y, i_s = self._over_breakpoints(hit, stop, ts, i_s, rec)
        for log in self.logs:
            if log is not None:
                log.close()
        return Y, rec.finish(t_samples)

    def _segment_run(self, t, Y, t1, ts, i_s, rec):
        """Integrate the batch until ``t1`` or the first step that crosses a case's breakpoint."""
        B, n, nd = self.B, self.n, self.nd
        hit: list[np.ndarray] = []
        prev: list = [None, None, None]
        stop: list = []
        logs = [(i, log) for i, log in enumerate(self.logs) if log is not None]
        # steps before every log's window need not be handed over, but the last one before it must be
        log_from = [min((log.t_lo for _, log in logs), default=math.inf)]
        om, hi_ev = self._om, self._hi_event
        W = np.zeros(n)
        W[:nd] = self._ang  # the angle deviation of each case: Y @ W
        steps: list[tuple[float, np.ndarray]] = []  # the accepted steps for the logs, handed over at the end

        def solout(tt, yy):
            if tt == prev[0]:  # a call's first point: the previous call's last, already seen
                return 0
            Yv = yy.reshape(B, n)
            ev = (Yv @ W + om * tt) - hi_ev
            pv = prev[1]
            # a crossing: from below to >= 0, or leaving 0 upwards (a segment started on its event)
            if pv is not None and ev.max() >= 0.0:
                cross = ((pv < 0.0) & (ev >= 0.0)) | ((pv == 0.0) & (ev > 0.0))
                if cross.any():
                    hit.append(np.flatnonzero(cross))
                    stop.extend((prev[0], prev[2], tt, Yv.copy()))
                    return -1
            Yc = Yv.copy()
            if logs and tt > log_from[0]:
                if log_from[0] != -math.inf and prev[2] is not None:
                    steps.append((prev[0], prev[2]))
                log_from[0] = -math.inf
                steps.append((tt, Yc))
            prev[0], prev[1], prev[2] = tt, ev, Yc
            return 0

        budget = self.max_nfev - self.nfev
        if budget <= 0:
            raise ConvergenceError(
                f"batch: more than max_nfev = {self.max_nfev} evaluations before t = {t:.6g} s"
            )
        r = ode(self.rhs).set_integrator(
            "dop853", rtol=self.rtol, atol=self.atol, nsteps=max(10, budget // 12 + 1)
        )
        r.set_solout(solout)
        r.set_initial_value(Y.ravel(), t)
        while True:
            target = ts[i_s] if i_s < len(ts) and ts[i_s] <= t1 else t1
            if target - r.t <= _TINY * max(1.0, abs(target)):
                yk, code = r.y, 1
            else:
                yk = r.integrate(target)
                self.nfev += int(r._integrator.iwork[16])
                code = r.get_return_code()
            if code < 0 or self.nfev > self.max_nfev:
                raise ConvergenceError(f"batch DOP853 failed at t = {r.t:.9g} s (return code {code})")
            if hit:
                break
            if i_s < len(ts) and target == ts[i_s]:
                rec.add_all(self._seg, target, np.array(yk).reshape(B, n))
                i_s += 1
            if target >= t1:
                break
        if steps:
            T, Ys = np.array([x[0] for x in steps]), np.array([x[1] for x in steps])
            for i, log in logs:
                log.extend(T, Ys[:, i, :])
        return hit, stop, r, i_s

    def _over_breakpoints(self, hit, stop, ts, i_s, rec):
        """The cases that crossed a breakpoint over the step ``(ta, tb]``: each re-integrated alone over
        it (exact stop at the breakpoint); the others keep the batch step. Returns ``(tb, Y, i_s)``."""
        ta, Ya, tb, Yb = stop
        at_sample = i_s < len(ts) and ts[i_s] == tb
        Y = Yb.copy()
        crossed = set(hit[0].tolist())
        for i in range(self.B):
            log = self.logs[i]
            if i not in crossed:
                if log is not None:
                    log.add(tb, Yb[i])
                continue
            Y[i] = self._cross(i, ta, Ya[i], tb, Yb[i])
            self.n_corrections += 1
        if at_sample:  # every case at tb, a crossed one on its new segment
            rec.add_all(self._seg, tb, Y)
        return tb, Y, i_s + (1 if at_sample else 0)

    def _cross(self, i: int, ta: float, ya: np.ndarray, tb: float, yb: np.ndarray) -> np.ndarray:
        """Case ``i`` crossed its breakpoint in the batch step ``(ta, tb]``: the crossing located as a
        single run locates it (:func:`dynamics.integrate.dop853.locate_event`: Newton on the angle, re-integrating from
        ``ta``), then the case integrated alone from there to ``tb`` on the next segment. Returns its
        state at ``tb``."""
        integ, m, log = self.integrators[i], self.models[i], self.logs[i]
        seg = self._seg[i]
        rhs = self._case_rhs(i)
        g = m.event_function("angle", -seg.hi)
        t_e, y_e = self._locate(i, rhs, g, ta, ya, tb, yb)
        integ.n_breakpoints += 1
        if log is not None:
            log.add(t_e, y_e)
            log.close()
        self._set_segment(i, t_e, y_e)
        if self._seg[i].hi == seg.hi:  # the located angle rounded below the breakpoint: step over it
            self._use_segment(i, integ.segment_at(seg.hi, LINEAR))
        rhs2 = self._case_rhs(i)
        if log is not None:
            log.open(rhs2, m, self._case_many(i))
            log.add(t_e, y_e)
        y = np.array(y_e)
        if tb - t_e > _TINY * max(1.0, abs(tb)):
            r = ode(rhs2).set_integrator("dop853", rtol=self.rtol, atol=self.atol, nsteps=10_000)
            r.set_initial_value(y_e, t_e)
            y = np.array(r.integrate(tb))
            integ.nfev += int(r._integrator.iwork[16])
            integ.n_calls += 1
            if r.get_return_code() < 0:
                raise ConvergenceError(
                    f"batch: DOP853 failed after the breakpoint at t = {t_e:.9g} s (case {i})"
                )
        if log is not None:
            log.add(tb, y)
        return y

    def _locate(self, i: int, rhs, g, ta: float, ya: np.ndarray, tb: float, yb: np.ndarray):
        """The breakpoint crossing of case ``i`` in ``(ta, tb]`` and its state: the safeguarded Newton
        iteration of :func:`dynamics.integrate.dop853.locate_event` (each trial state integrated from ``(ta, ya)``, the
        same stopping rules), started at the root of the cubic Hermite interpolant of the angle through
        both step ends (their angles and rates), which leaves one or two Newton steps instead of four."""
        m, integ = self.models[i], self.integrators[i]

        def gdot(t, y):
            return m.angle_rate(y, t)

        h = tb - ta
        ga, gb, da, db = g(ta, ya), g(tb, yb), gdot(ta, ya) * h, gdot(tb, yb) * h
        c2, c3 = (
            3.0 * (gb - ga) - 2.0 * da - db,
            2.0 * (ga - gb) + da + db,
        )  # p(s) = ga + da s + c2 s^2 + c3 s^3
        u = ga / (ga - gb) if ga != gb else 1.0
        for _ in range(30):
            p, dp = ga + u * (da + u * (c2 + u * c3)), da + u * (2.0 * c2 + 3.0 * u * c3)
            step = p / dp if dp != 0.0 else 0.0
            u = min(max(u - step, 0.0), 1.0)
            if abs(step) <= 1e-15:
                break

        def failed(r, code: int, tk: float) -> ConvergenceError:
            return ConvergenceError(
                f"batch: DOP853 failed locating a breakpoint at t = {tk:.9g} s (case {i})"
            )

        return locate_event(integ, rhs, g, gdot, ta, ya, tb, yb, t_first=ta + u * h, error=failed)


class _Recorder:
    """The samples of the batch: one stacked state ``(B, n)`` per sample time and, per case, the
    sample index from which each of its segments holds; computed into outputs per segment at the end."""

    def __init__(self, models: Sequence[GearModel], on: bool) -> None:
        self.models = models
        self.on = on
        self.t: list[float] = []
        self.Y: list[np.ndarray] = []
        self.runs: list[list[tuple[int, Segment]]] = [[] for _ in models]

    def add_all(self, segs: Sequence[Segment], t: float, Y: np.ndarray) -> None:
        """The sample at ``t`` of every case (``Y`` (B, n)), case ``i`` on ``segs[i]``."""
        if not self.on:
            return
        k = len(self.t)
        for runs, seg in zip(self.runs, segs, strict=True):
            if not runs or runs[-1][1] is not seg:
                runs.append((k, seg))
        self.t.append(t)
        self.Y.append(np.array(Y, dtype=float))

    def finish(self, t_samples) -> list[dict | None]:
        """Per case, its outputs and ``"_states"`` (n, samples) at the sample times (None without)."""
        if t_samples is None:
            return [None] * len(self.models)
        T = np.asarray(self.t, dtype=float)
        Yall = np.array(self.Y).reshape(T.size, len(self.models), -1)
        if T.size != np.size(t_samples):  # pragma: no cover - defensive
            raise ConvergenceError(f"batch: recorded {T.size} of {np.size(t_samples)} samples")
        out: list[dict | None] = []
        for i, m in enumerate(self.models):
            Yi = np.ascontiguousarray(Yall[:, i, :].T)
            ends = [k for k, _ in self.runs[i][1:]] + [T.size]
            parts = [
                m.outputs(seg, T[a:b], Yi[:, a:b]) for (a, seg), b in zip(self.runs[i], ends, strict=True)
            ]
            if not parts:
                d = {k: np.empty(0) for k in m.output_units}
            else:
                d = {k: np.concatenate([c[k] for c in parts]) for k in parts[0]}
            d["_states"] = Yi
            out.append(d)
        return out


# ---------------------------------------------------------------------------------------- front end


def simulate_batch(
    tables: Sequence[Any],
    params: Sequence[DynamicsParameters],
    *,
    method: str = _RUN.method,
    rtol: float = _RUN.rtol,
    atol: float = _RUN.atol,
    duration_s: float = _RUN.duration_s,
    rate_hz: float = _RUN.rate_hz,
    warmup_revs: float = _RUN.warmup_revs,
    shooting: bool = _RUN.shooting,
    engine: str = _RUN.engine,
    ramp_end_rad_s: float | None = None,
    sensor: SensorChain | None = _DEFAULT_SENSOR,
    dense_signals: tuple[str, ...] = (),
    dense_pad_s: float = 0.0,
    max_nfev: int = _RUN.max_nfev,
) -> list[SimulationResult]:
    """:func:`dynamics.integrate.simulate` of several cases at once (the same settings for all).

    The cases (``tables[i]``, ``params[i]``) are integrated as one batch (:class:`BatchIntegrator`)
    when :func:`batch_reason` allows it, else one at a time by :func:`simulate`; either way each result
    is that of ``simulate(tables[i], params[i], ...)`` within the solver tolerance (``info["batch"]``:
    the batch size, 1 when run alone). Cases that do not all fit one batch are split by
    :func:`batch_groups`.

    Parameters
    ----------
    tables : sequence of StiffnessTable
        One per case.
    params : sequence of DynamicsParameters
        One per case (same model and speed for a batch).
    method, rtol, atol, duration_s, rate_hz, warmup_revs, shooting, engine, ramp_end_rad_s, sensor, dense_signals, dense_pad_s, max_nfev
        As :func:`dynamics.integrate.simulate` (units there: s, Hz, rad/s).

    Returns
    -------
    list of SimulationResult
        In the order of the cases.

    Raises
    ------
    ConfigError
        Bad settings, or ``tables`` and ``params`` of different lengths.
    ConvergenceError
        The solver failed.
    """
    kw: dict[str, Any] = dict(
        method=method, rtol=rtol, atol=atol, duration_s=duration_s, rate_hz=rate_hz,
        warmup_revs=warmup_revs, shooting=shooting, engine=engine, ramp_end_rad_s=ramp_end_rad_s,
        sensor=sensor, dense_signals=dense_signals, dense_pad_s=dense_pad_s, max_nfev=max_nfev,
    )  # fmt: skip
    tables, params = list(tables), list(params)
    if len(tables) != len(params) or not tables:
        raise ConfigError(f"simulate_batch needs one table per params; got {len(tables)} and {len(params)}")
    ramp = ramp_end_rad_s is not None and any(ramp_end_rad_s != p.speed_rad_s for p in params)
    models = [make_model(p, t) for p, t in zip(params, tables, strict=True)]
    eng = resolve_engine(engine, method)
    groups = [[i] for i in range(len(models))] if ramp else batch_groups(models, eng, shooting)
    if any(len(g) > 1 for g in groups):
        _check_record(duration_s, rate_hz, warmup_revs)  # method and tolerances: by the integrators
    out: list[SimulationResult | None] = [None] * len(models)
    for g in groups:
        if len(g) == 1:
            r = simulate(tables[g[0]], params[g[0]], **kw)  # type: ignore[arg-type]
            r.info["batch"] = 1
            out[g[0]] = r
            continue
        pick = [tables[i] for i in g], [params[i] for i in g], [models[i] for i in g]
        for i, r in zip(g, _run_batch(*pick, kw), strict=True):
            out[i] = r
    return [r for r in out if r is not None]


def batch_groups(
    models: Sequence[GearModel], engine: str = "dop853", shooting: bool = False
) -> list[list[int]]:
    """The cases split into batches: each case joins the first earlier batch it fits
    (:func:`batch_reason` of the batch with it is None), else starts its own.

    Parameters
    ----------
    models : sequence of GearModel
        One per case.
    engine, shooting
        As :func:`batch_reason`.

    Returns
    -------
    list of list of int
        The indices of each batch, in the order of the cases (a batch of one runs alone).
    """
    groups: list[list[int]] = []
    for i, m in enumerate(models):
        for g in groups:
            if batch_reason([models[j] for j in g] + [m], engine, shooting) is None:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


def _check_record(duration_s: float, rate_hz: float, warmup_revs: float) -> None:
    """The record settings in their ranges (the messages of :func:`dynamics.integrate.simulate`)."""
    for name, v, lo, hi in (
        ("duration_s", duration_s, 0.0, 1e4),
        ("rate_hz", rate_hz, 1.0, 1e8),
        ("warmup_revs", warmup_revs, 0.0, 1e4),
    ):
        ok = isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi
        if not ok or (name == "duration_s" and v <= 0.0):
            bracket = "(" if name == "duration_s" else "["
            raise ConfigError(f"dynamics.{name} must be in {bracket}{lo!r}, {hi!r}]; got {v!r}")


def _run_batch(tables, params, models, kw) -> list[SimulationResult]:
    """The batched :func:`simulate`."""
    wall0 = time.perf_counter()
    B = len(models)
    rate, duration = float(kw["rate_hz"]), float(kw["duration_s"])
    bi = BatchIntegrator(models, kw["rtol"], kw["atol"], kw["max_nfev"])
    T = params[0].revolution_period
    t_w = kw["warmup_revs"] * T
    n = max(1, int(math.floor(duration * rate + 1e-9)))
    t_rec = np.arange(n) / rate
    t_samples = t_w + t_rec
    t_end = t_samples[-1] if t_samples[-1] > t_w else t_w + 0.5 / rate
    dense_signals, pad = tuple(kw["dense_signals"]), float(kw["dense_pad_s"])
    sensor = kw["sensor"]
    if sensor is not None:
        opts = sensor.simulate_options(params[0].model, rate)
        dense_signals = tuple(dict.fromkeys((*opts["dense_signals"], *dense_signals)))
        pad = max(pad, opts["dense_pad_s"])
    logs = [dense_log(dense_signals, pad, t_w, t_end) for _ in range(B)]
    bi.logs = list(logs)
    Y = np.array([m.initial_state() for m in models])
    if t_w > 0.0:
        Y, _ = bi.run(0.0, Y, t_w)
    log0 = logs[0]
    _, samples = bi.run(t_w, Y, t_end if log0 is None else log0.t_hi, t_samples)
    wall = (time.perf_counter() - wall0) / B
    out = []
    for i, (m, smp) in enumerate(zip(models, samples, strict=True)):
        assert smp is not None
        integ = bi.integrators[i]
        states = smp.pop("_states")
        ang = np.mod(smp["angle"], TWO_PI)
        smp["angle"] = np.where(ang >= TWO_PI, 0.0, ang)
        info: dict[str, Any] = dict(
            engine="dop853", method="DOP853", rtol=kw["rtol"], atol=kw["atol"], duration_s=duration,
            rate_hz=rate, warmup_revs=kw["warmup_revs"], t_start_s=t_w, nfev=bi.nfev + integ.nfev,
            solver_calls=integ.n_calls, breakpoints=integ.n_breakpoints, contact_events=0, wall_s=wall,
            table_hash=getattr(tables[i], "content_hash", None),
            batch=B, batch_nfev=bi.nfev, batch_corrections=bi.n_corrections, rhs=bi.backend,
        )  # fmt: skip
        dense = None
        log = logs[i]
        if log is not None:
            dense = log.finish(t_ref=t_w)
            info.update(nfev=info["nfev"] + log.nfev, dense_nfev=log.nfev, dense_pad_s=pad)
        units = m.output_units
        out.append(
            SimulationResult(
                t=t_rec,
                signals_={k: (units[k], v) for k, v in smp.items()},
                states=states,
                state_names=m.state_names,
                params=params[i],
                info=info,
                dense=dense,
                sensor=sensor,
            )
        )
    return out
