"""What a run records: the outputs and states at the sample times, written in place segment by
segment, and the dense step log of the measurement chain's window (``docs/model/dynamics.md``
section 7, "Dense output")."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dynamics.dense import StepLog
from dynamics.models import GearModel, Segment
from itvms.errors import ConfigError, ConvergenceError

#: an :class:`dynamics.integrate.integrator.Integrator` (not imported: its engines import this module)
Integrator = Any

__all__ = ["ENGINE_DOC", "SampleRecord", "begin", "dense_log", "preroll"]

#: the numpydoc Parameters/Returns of an engine (:func:`begin`'s callers), filled by
#: :func:`itvms.docstrings.fill`
ENGINE_DOC = {
    "engine": """Parameters
----------
integ : Integrator
    The integrator (model, tolerances, counters, step log).
t0, t1 : float
    Start and end of the span, s.
y0 : numpy.ndarray
    State at ``t0`` (SI per state).
t_samples : numpy.ndarray or None
    Output times in ``[t0, t1]``, s (None: no samples).

Returns
-------
tuple
    ``(y1, samples)``: the state at ``t1`` and the samples (dict of arrays, SI) or None."""
}


class SampleRecord:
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


def begin(integ: Integrator, t0: float, y0, t_samples) -> tuple:
    """What an engine starts from: the checked start, the sample times and an empty record.

    Parameters
    ----------
    integ : Integrator
        The integrator.
    t0 : float
        Start time, s.
    y0 : array_like
        State at ``t0`` (SI per state).
    t_samples : array_like or None
        Output times, s (None: no samples).

    Returns
    -------
    tuple
        ``(t, y, breakpoint index, contact regime, sample times as an array, SampleRecord)``.
    """
    t, y, g, regime = integ._start(t0, y0)
    ts = np.empty(0) if t_samples is None else np.asarray(t_samples, dtype=float)
    return t, y, g, regime, ts, SampleRecord(t_samples, integ.model)


def dense_log(names: tuple[str, ...], pad: float, t_w: float, t_end: float) -> StepLog | None:
    """The step log of a dense record over ``[t_w - pad, t_end + pad]`` (None without signals).

    Parameters
    ----------
    names : tuple of str
        Dense channels.
    pad : float
        Pre- and post-roll, s.
    t_w, t_end : float
        Start and end of the record, s.

    Returns
    -------
    StepLog or None
        The log the integrator fills step by step.
    """
    if not names:
        return None
    if not (isinstance(pad, int | float) and math.isfinite(pad) and 0.0 <= pad <= 10.0):
        raise ConfigError(f"dense_pad_s must be in [0, 10] s; got {pad!r}")
    return StepLog(t_w - pad, t_end + pad, ("angle", *(n for n in names if n != "angle")))


def preroll(integ: Integrator, log: StepLog | None, z: np.ndarray, t_w: float, pad: float) -> None:
    """Dense pre-roll before the periodic state ``z`` at ``t_w`` found by shooting: integrate whole
    revolutions ending at ``t_w`` from the same (periodic) state, recording their steps.

    Parameters
    ----------
    integ : Integrator
        The integrator (model, tolerances, counters, step log).
    log : StepLog or None
        The dense step log (None: nothing to do).
    z : numpy.ndarray
        The periodic state at ``t_w``.
    t_w, pad : float
        Start of the record and pre-roll, s.
    """
    if log is None or pad <= 0.0:
        return
    T = integ.model.p.revolution_period
    k = max(1, math.ceil(pad / T))
    integ.steps = log
    integ.run(t_w - k * T, z, t_w)
    integ.steps = None
