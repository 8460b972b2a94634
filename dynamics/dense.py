"""Dense output of the integration: the accepted solver steps, recorded, and sampled at any time.

The integration engines (:mod:`dynamics.integrate`) hand every accepted step of a smooth segment to a
:class:`StepLog`; :meth:`StepLog.finish` turns them into a :class:`DenseRecord`, which
:meth:`DenseRecord.sample` evaluates at arbitrary times. The engine never steps to the sampling
times of the dense record, so an oversampled record costs no solver steps
(``docs/model/dynamics.md`` section 7, "Dense output").

Each recorded *channel* is a position-level quantity ``c(t)``: a linear form ``w . z`` of the
position states (e.g. the bearing displacement ``y1``, the transmission error ``q``) or the unwrapped
angle ``theta_a`` of the angle gear. At every step end the state ``[z, z']`` and its derivative
``[z', z'']`` (one right-hand-side evaluation) give ``c``, ``c'`` and ``c''``, and between two step
ends of one segment ``c`` is the quintic Hermite interpolant of these six values: exact for
polynomials of degree 5, with the error bound ``|c - p| <= h^6 max|c^(6)| / 46080`` on a step of
length ``h`` (e.g. Stoer & Bulirsch, *Introduction to Numerical Analysis*, 3rd ed. 2002, section 2.1.5,
Hermite interpolation). The interpolant never crosses a segment end (a table breakpoint or a contact
change, where ``c''`` jumps): each segment is its own piece.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from itvms.errors import ConfigError

__all__ = ["Channel", "StepLog", "DenseRecord", "channels_for", "quintic_hermite"]


@dataclass(frozen=True)
class Channel:
    """A recorded position-level quantity: ``w . z`` (``w`` over the position states) or, with
    ``angle=True``, the unwrapped angle of the angle gear ``theta_nominal(t) + w . z``."""

    name: str
    unit: str
    w: np.ndarray
    angle: bool = False


def channels_for(model, names: Sequence[str]) -> tuple[Channel, ...]:
    """Channels of ``model`` (a :class:`dynamics.models.GearModel`) for the signals ``names``.

    A name is a displacement-level signal of the model (e.g. ``"y1"``, ``"dte"``), an acceleration
    signal whose second integral is recorded (``"ay1"`` -> the ``y1`` channel, ``"dte_acceleration"``
    -> ``dte``; the channel keeps the acceleration's name) or ``"angle"`` (unwrapped angle of the
    angle gear, rad).

    Parameters
    ----------
    model : dynamics.models.GearModel
        The vibration model.
    names : sequence of str
        Signal names.

    Returns
    -------
    tuple of Channel
        The channels (name, SI unit, weights of the states).
    """
    spec = model.spec
    Ti = np.linalg.inv(spec.transform)
    idx = {s: i for i, s in enumerate(spec.dof_names)}
    by_name = {s.name: s for s in spec.signals}
    out = []
    for name in names:
        if name == "angle":
            out.append(Channel("angle", "rad", np.asarray(model._ang, dtype=float).copy(), angle=True))
            continue
        sig = by_name.get(name)
        if sig is None or sig.kind != "linear":
            raise ConfigError(
                f"no dense channel for signal {name!r} of the {model.name} model; known: "
                f"{', '.join(s.name for s in spec.signals if s.kind == 'linear')}"
            )
        coefs = sig.u or sig.udd
        if sig.ud or (sig.u and sig.udd) or not coefs:
            raise ConfigError(
                f"signal {name!r} is neither a displacement nor an acceleration (it has a velocity or "
                "mixed terms): it has no dense channel"
            )
        w = np.zeros(len(spec.state_names))
        for s, a in coefs.items():
            w = w + float(a) * Ti[idx[s]]
        unit = sig.unit if sig.u else sig.unit.removesuffix("/s^2")
        out.append(Channel(name, unit or "1", w))
    return tuple(out)


def quintic_hermite(
    t0: np.ndarray,
    h: np.ndarray,
    c: tuple[np.ndarray, np.ndarray, np.ndarray],
    d: tuple[np.ndarray, np.ndarray, np.ndarray],
    s: np.ndarray,
) -> np.ndarray:
    """Quintic Hermite interpolant on ``[t0, t0 + h]`` at ``t = t0 + s h`` (``s`` in [0, 1]).

    ``c = (value, first, second derivative)`` at ``t0``, ``d`` the same at ``t0 + h`` (arrays of the
    shape of ``s``). Evaluated as ``p(s) = y0 + v0 s + a0 s^2 / 2 + c3 s^3 + c4 s^4 + c5 s^5`` (Horner),
    ``v = h c'``, ``a = h^2 c''``, with ``c3, c4, c5`` solved from the three conditions at ``s = 1``.

    Parameters
    ----------
    t0 : numpy.ndarray
        Interval starts, s.
    h : numpy.ndarray
        Interval lengths, s.
    c : tuple of numpy.ndarray
        Value, first and second derivative at ``t0`` (unit, unit/s, unit/s^2).
    d : tuple of numpy.ndarray
        The same at ``t0 + h``.
    s : numpy.ndarray
        Position in the interval, in [0, 1].

    Returns
    -------
    numpy.ndarray
        The interpolated values (unit of the value).
    """
    y0, v0, a0 = c[0], c[1] * h, c[2] * h * h
    y1, v1, a1 = d[0], d[1] * h, d[2] * h * h
    dy = y1 - y0
    c3 = 10.0 * dy - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1
    c4 = -15.0 * dy + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1
    c5 = 6.0 * dy - 3.0 * (v0 + v1) - 0.5 * a0 + 0.5 * a1
    return y0 + s * (v0 + s * (0.5 * a0 + s * (c3 + s * (c4 + s * c5))))


@dataclass
class _Piece:
    t: list[float] = field(default_factory=list)
    y: list[np.ndarray] = field(default_factory=list)


class StepLog:
    """Collects the accepted steps of the engines inside the window ``[t_lo, t_hi]`` (s, solver time).

    The engines call :meth:`open` at the start of a segment (with the segment's right-hand side and
    the model), :meth:`add` after every accepted step and at an event, and :meth:`close` at its end.
    Only steps that touch the window are kept (plus the last step end before ``t_lo`` and the first
    after ``t_hi``, so the window is covered); the derivatives are evaluated at :meth:`close`.

    Parameters
    ----------
    t_lo, t_hi : float
        Window, s (the solver's time axis).
    names : sequence of str
        Channel names (:func:`channels_for`).
    """

    def __init__(self, t_lo: float, t_hi: float, names: Sequence[str]) -> None:
        if not (math.isfinite(t_lo) and math.isfinite(t_hi) and t_hi > t_lo):
            raise ConfigError(f"dense window must be finite with t_hi > t_lo; got [{t_lo!r}, {t_hi!r}]")
        self.t_lo = float(t_lo)
        self.t_hi = float(t_hi)
        self.names = tuple(names)
        self._pieces: list[tuple[np.ndarray, dict[str, np.ndarray]]] = []
        self._units: dict[str, str] = {}
        self._cur: _Piece | None = None
        self._rhs: Callable | None = None
        self._model: Any = None  # the GearModel of the open segment
        self._many: Callable | None = None
        self.nfev = 0

    def open(self, rhs: Callable, model, many: Callable | None = None) -> None:
        """Start a segment integrated with ``rhs(t, y)`` of ``model``; ``many(t, Y)``, when given,
        evaluates the same derivatives at all step ends at once (``t`` (k,), ``Y`` (n, k))."""
        self._cur = _Piece()
        self._rhs = rhs
        self._many = many
        self._model = model

    def add(self, t: float, y) -> None:
        """An accepted step end ``(t, y)`` of the open segment (repeated or earlier times are ignored)."""
        p = self._cur
        if p is None:
            return
        if p.t and t <= p.t[-1]:
            return
        if t <= self.t_lo:  # before the window: keep only the latest point (the piece's start)
            p.t[:] = [t]
            p.y[:] = [np.array(y, dtype=float)]
            return
        if p.t and p.t[-1] >= self.t_hi:  # the window is covered
            return
        p.t.append(float(t))
        p.y.append(np.array(y, dtype=float))

    def extend(self, t: np.ndarray, Y: np.ndarray) -> None:
        """Accepted step ends ``t`` (k,) in increasing order with their states ``Y`` (k, n): the
        same as :meth:`add` of each in turn, in a few array operations."""
        p = self._cur
        t = np.asarray(t, dtype=float)
        if p is None or t.size == 0:
            return
        Y = np.asarray(Y, dtype=float)
        if p.t:
            keep = t > p.t[-1]
            t, Y = t[keep], Y[keep]
        before = np.flatnonzero(t <= self.t_lo)
        if before.size:  # the latest point before the window starts the piece
            j = int(before[-1])
            p.t[:] = [float(t[j])]
            p.y[:] = [np.array(Y[j])]
            t, Y = t[j + 1 :], Y[j + 1 :]
        if t.size == 0 or (p.t and p.t[-1] >= self.t_hi):
            return
        over = np.flatnonzero(t >= self.t_hi)
        if over.size:  # up to the first step end at or after the window's end
            t, Y = t[: over[0] + 1], Y[: over[0] + 1]
        p.t.extend(t.tolist())
        p.y.extend(np.array(Y))

    def close(self) -> None:
        """End the open segment: evaluate the derivatives at its step ends and keep its channels.

        Only the channels' values and derivatives at the step ends are kept (``3 x channels`` numbers
        per step); the states and their derivatives are dropped here, so the record grows with the
        channels, not with the model's states.
        """
        p, rhs, model = self._cur, self._rhs, self._model
        self._cur = None
        if p is None or rhs is None or len(p.t) < 2 or p.t[-1] <= self.t_lo or p.t[0] >= self.t_hi:
            return
        t = np.asarray(p.t)
        Y = np.array(p.y).T  # (n, k)
        if self._many is not None:
            F = self._many(t, Y)
        else:
            F = np.array([rhs(tk, yk) for tk, yk in zip(p.t, p.y, strict=True)]).T
        self.nfev += t.size
        chans = channels_for(model, self.names)
        if not self._units:
            self._units = {ch.name: ch.unit for ch in chans}
        self._pieces.append((t, _channel_values(t, Y, F, chans, model)))

    def finish(self, t_ref: float = 0.0) -> DenseRecord:
        """The :class:`DenseRecord` of the collected pieces on the time axis ``t - t_ref``."""
        pieces = tuple((t - t_ref, vals) for t, vals in self._pieces)
        self._pieces = []  # the record owns them now (a log is finished once)
        return DenseRecord(pieces=pieces, units=dict(self._units), nfev=self.nfev)


def _channel_values(t: np.ndarray, Y: np.ndarray, F: np.ndarray, chans, model) -> dict[str, np.ndarray]:
    """Value, first and second derivative ``(3, k)`` of each channel at the step ends ``t`` of one
    piece from the states ``Y = [z, z']`` and their derivatives ``F = [z', z'']`` (``(n, k)``)."""
    nd = Y.shape[0] // 2
    Z, V, A = Y[:nd], Y[nd:], F[nd:]
    vals = {}
    for ch in chans:
        c0, c1, c2 = ch.w @ Z, ch.w @ V, ch.w @ A
        if ch.angle:
            c0 = c0 + model.nominal_angle(t)
            c1 = c1 + model.nominal_speed(t)
            c2 = c2 + model._alpha_a
        vals[ch.name] = np.vstack([c0, c1, c2])
    return vals


@dataclass(frozen=True, eq=False)
class DenseRecord:
    """Channels of one run between solver step ends, sampled by quintic Hermite interpolation.

    Attributes
    ----------
    pieces : tuple of (t, {name: (3, k) array})
        Per smooth segment: step-end times (s, record time axis) and each channel's value, first and
        second time derivative there.
    units : dict
        Channel name -> unit of its value (``"m"``, ``"rad"``).
    nfev : int
        Right-hand-side evaluations spent on the derivatives.
    """

    pieces: tuple[tuple[np.ndarray, Mapping[str, np.ndarray]], ...]
    units: Mapping[str, str]
    nfev: int = 0

    @property
    def span(self) -> tuple[float, float]:
        """First and last recorded time, s (the pieces cover this interval without gaps)."""
        if not self.pieces:
            return (math.nan, math.nan)
        return (float(self.pieces[0][0][0]), float(self.pieces[-1][0][-1]))

    def sample(self, t, name: str) -> np.ndarray:
        """Channel ``name`` at the times ``t`` (s, inside :attr:`span`): the quintic Hermite interpolant."""
        if name not in self.units:
            raise ConfigError(f"no dense channel {name!r}; recorded: {', '.join(self.units) or 'none'}")
        tq = np.asarray(t, dtype=float)
        lo, hi = self.span
        if tq.size and (
            tq.min() < lo - 1e-12 * max(1.0, abs(lo)) or tq.max() > hi + 1e-12 * max(1.0, abs(hi))
        ):
            raise ConfigError(
                f"dense samples requested over [{tq.min():.9g}, {tq.max():.9g}] s, outside the recorded "
                f"span [{lo:.9g}, {hi:.9g}] s"
            )
        out = np.empty(tq.shape)
        starts = np.array([p[0][0] for p in self.pieces])
        which = np.clip(np.searchsorted(starts, tq, side="right") - 1, 0, len(self.pieces) - 1)
        for i in np.unique(which):
            t_p, vals = self.pieces[int(i)]
            m = which == i
            tt = tq[m]
            j = np.clip(np.searchsorted(t_p, tt, side="right") - 1, 0, t_p.size - 2)
            h = t_p[j + 1] - t_p[j]
            s = np.clip((tt - t_p[j]) / h, 0.0, 1.0)
            v = vals[name]
            out[m] = quintic_hermite(
                t_p[j], h, (v[0, j], v[1, j], v[2, j]), (v[0, j + 1], v[1, j + 1], v[2, j + 1]), s
            )
        return out
