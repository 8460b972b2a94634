"""Computed order tracking and the time-synchronous average (``docs/model/dynamics.md`` section 13.4).

1. **Tachometer**: one pulse per revolution of the angle gear (the gear whose TSA is taken: the
   cracked one), at the times its angle passes ``2 pi k`` (table angle 0: the cracked tooth enters
   contact), from the simulated rotation (:func:`tacho_pulses`).
2. **Angle-time map** through the pulses, ``theta(t_k) = 2 pi k``: a not-a-knot cubic spline (exact
   for a constant speed and for the constant acceleration of a linear run-up); with 3 or 2 pulses a
   quadratic or linear fit (Fyfe & Munck 1997, *Mech. Syst. Signal Process.* 11(2), 187-205,
   fit the angle through successive pulses under a constant acceleration).
3. **Angle-domain resampling** of every complete revolution inside the record (from the first
   angle of the grid reached) at ``n`` equal angle steps, ``n`` the power of two >= the samples per
   revolution at the slowest speed, by band-limited (Kaiser-windowed sinc) interpolation of the DAQ
   record (:class:`dynamics.filters.InterpolationKernel`); the times are found by Newton on the map.
4. **TSA**: the mean of the resampled revolutions, indexed by the angle of the gear
   (``tsa[i]`` at ``2 pi i / n``; McFadden 1987, *Mech. Syst. Signal Process.* 1(2), 173-183).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from itvms.errors import ConfigError

__all__ = ["AngleMap", "Revolutions", "tacho_pulses", "angle_map", "resample_revolutions"]


def tacho_pulses(theta: np.ndarray, t: np.ndarray, refine=None) -> np.ndarray:
    """Times at which the unwrapped angle ``theta`` (rad, sampled at the increasing times ``t``)
    passes the multiples of ``2 pi``.

    The crossing is located by linear interpolation between samples, then, if ``refine(t) -> theta``
    is given (e.g. the dense angle channel), by three secant steps on it.

    Parameters
    ----------
    theta : numpy.ndarray
        Unwrapped angle, rad.
    t : numpy.ndarray
        Sample times, s (increasing).
    refine : callable, optional
        ``refine(t) -> theta`` (rad) for the secant refinement.

    Returns
    -------
    numpy.ndarray
        Pulse times, s.
    """
    th = np.asarray(theta, dtype=float)
    tt = np.asarray(t, dtype=float)
    if th.shape != tt.shape or th.ndim != 1 or th.size < 2:
        raise ConfigError(
            f"tacho: angle and time must be 1-D of the same length >= 2; got {th.shape}, {tt.shape}"
        )
    if np.any(np.diff(th) <= 0.0):
        raise ConfigError("tacho: the angle must increase (forward rotation)")
    k = np.floor(th / (2.0 * math.pi))
    idx = np.nonzero(np.diff(k) > 0)[0]
    if np.any(np.diff(k)[idx] > 1):
        raise ConfigError("tacho: more than one revolution between two samples")
    target = 2.0 * math.pi * k[idx + 1]
    a, b = th[idx], th[idx + 1]
    tp = tt[idx] + (tt[idx + 1] - tt[idx]) * (target - a) / (b - a)
    if refine is not None and tp.size:
        lo, hi = tt[idx].copy(), tt[idx + 1].copy()
        t0, f0 = lo, a - target
        t1, f1 = tp, refine(tp) - target
        for _ in range(3):
            den = f1 - f0
            ok = den != 0.0
            t2 = np.where(ok, t1 - f1 * (t1 - t0) / np.where(ok, den, 1.0), t1)
            t2 = np.clip(t2, lo, hi)
            t0, f0 = t1, f1
            t1 = t2
            f1 = refine(t1) - target
        tp = t1
    return tp


@dataclass(frozen=True, eq=False)
class AngleMap:
    """``theta(t)`` through the tachometer pulses (``theta(pulses[k]) = 2 pi (k + k0)``)."""

    pulses: np.ndarray
    k0: int
    spline: CubicSpline | None
    coef: np.ndarray | None

    def __call__(self, t, nu: int = 0) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if self.spline is not None:
            return self.spline(t, nu)
        c = self.coef  # polynomial in t (highest power first)
        assert c is not None  # a map has a spline or a polynomial
        return np.polyval(np.polyder(c, nu) if nu else c, t)

    def times_of(self, theta: np.ndarray, guess: np.ndarray) -> np.ndarray:
        """Times at which the map reaches ``theta`` (Newton from ``guess``)."""
        t = np.asarray(guess, dtype=float).copy()
        for _ in range(6):
            step = (self(t) - theta) / self(t, 1)
            t -= step
            if np.max(np.abs(step)) < 1e-15 * max(1.0, float(np.max(np.abs(t)))):
                break
        return t


def angle_map(
    pulses: np.ndarray, k0: int = 0, *, t: np.ndarray | None = None, theta: np.ndarray | None = None
) -> AngleMap:
    """The angle-time map through the tachometer ``pulses`` (``theta(pulses[k]) = 2 pi (k + k0)``).

    With fewer than 2 pulses (a record shorter than about two revolutions) the speed cannot come from
    the tachometer: the map is then linear with the mean speed of the angle ``theta`` sampled at
    ``t`` (its first and last values) and, with one pulse, the pulse's phase.

    Parameters
    ----------
    pulses : numpy.ndarray
        Tachometer pulse times, s.
    k0 : int
        Revolution number of the first pulse.
    t, theta : numpy.ndarray, optional
        Sampled angle (s, rad) for a record with fewer than 2 pulses.

    Returns
    -------
    AngleMap
        The map (time s -> angle rad).
    """
    p = np.asarray(pulses, dtype=float)
    if p.size >= 2:
        if np.any(np.diff(p) <= 0.0):
            raise ConfigError("angle map: the pulse times must increase")
        th = 2.0 * math.pi * (np.arange(p.size) + k0)
        if p.size >= 4:
            return AngleMap(p, k0, CubicSpline(p, th, bc_type="not-a-knot"), None)
        return AngleMap(p, k0, None, np.polyfit(p, th, p.size - 1))
    if t is None or theta is None or np.size(t) < 2:
        raise ConfigError(
            f"angle map needs >= 2 tachometer pulses or the angle at two times; got {p.size} pulse(s)"
        )
    tt, th = np.asarray(t, dtype=float), np.asarray(theta, dtype=float)
    speed = (th[-1] - th[0]) / (tt[-1] - tt[0])
    t_ref, th_ref = (p[0], 2.0 * math.pi * k0) if p.size == 1 else (tt[0], th[0])
    return AngleMap(p, k0, None, np.array([speed, th_ref - speed * t_ref]))


@dataclass(frozen=True, eq=False)
class Revolutions:
    """Complete revolutions of the angle gear resampled in the angle domain.

    ``samples[r, i]``: revolution ``r`` at the angle ``2 pi i / n`` of the gear (``samples[s, r, i]``
    for stacked records); ``start_times[r]`` the time at which revolution ``r`` starts, s;
    ``n_per_rev`` the points per revolution.
    """

    samples: np.ndarray
    start_times: np.ndarray
    n_per_rev: int

    @property
    def count(self) -> int:
        return int(self.start_times.size)

    def tsa(self) -> np.ndarray:
        """Time-synchronous average (empty without a complete revolution)."""
        return self.samples.mean(axis=-2) if self.count else np.empty(0)


def resample_revolutions(
    x: np.ndarray,
    t0: float,
    fs: float,
    amap: AngleMap,
    kernel,
    record: tuple[float, float],
    n_per_rev: int | None = None,
) -> Revolutions:
    """Resample the complete revolutions of a uniformly sampled signal in the angle domain.

    The revolutions start at the first angle of the grid ``2 pi i / n`` reached in the record and
    follow each other up to the last complete one; the samples are returned indexed by the angle of
    the gear (``samples[r, i]`` at ``2 pi i / n`` of revolution ``r``).

    Parameters
    ----------
    x : ndarray
        Samples at ``t0 + k / fs`` along the last axis (including margins of at least the kernel's
        half-width); several records of the same times may be stacked.
    t0, fs : float
        Time of ``x[0]``, s, and the rate, Hz.
    amap : AngleMap
        The angle-time map (:func:`angle_map`, from the tachometer pulses).
    kernel : dynamics.filters.InterpolationKernel
        Band-limited interpolation kernel for the rate ``fs``.
    record : (float, float)
        The record's time span, s: revolutions lie inside it (half a sample of slack).
    n_per_rev : int, optional
        Points per revolution; default the power of two >= the samples per revolution at the slowest
        speed of the record.

    Returns
    -------
    Revolutions
        ``samples[r, i]`` (unit of ``x``) and the revolutions' start times, s.
    """
    lo, hi = record[0] - 0.5 / fs, record[1] + 0.5 / fs
    th_lo, th_hi = (float(v) for v in amap(np.array([lo, hi])))
    w_min = float(np.min(amap(np.linspace(lo, hi, 64), 1)))
    if n_per_rev is None:
        n_per_rev = 1 << max(3, math.ceil(math.log2(2.0 * math.pi / w_min * fs - 1e-9)))
    n = int(n_per_rev)
    step = 2.0 * math.pi / n
    j0 = math.ceil(th_lo / step - 1e-9)
    revs = int(math.floor((th_hi - j0 * step) / (2.0 * math.pi) + 1e-9))
    if revs < 1:
        return Revolutions(np.empty(np.shape(x)[:-1] + (0, n)), np.empty(0), n)
    theta = (j0 + np.arange(revs * n)) * step
    guess = lo + (theta - th_lo) / (th_hi - th_lo) * (hi - lo)
    t = amap.times_of(theta, guess)
    y = kernel(x, (t - t0) * fs)
    samples = y.reshape(np.shape(x)[:-1] + (revs, n))
    samples = np.roll(samples, j0 % n, axis=-1)  # column i <-> angle 2 pi i / n
    return Revolutions(samples, t[::n].copy(), n)
