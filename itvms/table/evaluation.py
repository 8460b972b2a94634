"""Evaluation of the table's arrays from their cell coefficients (``docs/model/table.md`` section 2).

The contract of :class:`itvms.table.StiffnessTable`: piecewise linear on the uniform grid; in a cell
that holds a breakpoint each side is its own linear piece (right-continuous at the breakpoint); linear
in load between the points of a load axis, clamped outside. :func:`evaluate_cells` is the vectorised
path, :func:`scalar_function` the pure-Python one for ODE right-hand sides (the same floating-point
operations), :func:`value_and_slope_function` one row with its slope (the excitation of a modified pair).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from itvms.errors import TableError
from itvms.table.regularise import TWO_PI

__all__ = ["evaluate_cells", "scalar_function", "value_and_slope_function"]

#: a sample within this many cells (times (|theta/h| + N)) below a breakpoint evaluates to its right
#: side, so that unwrapped breakpoint angles p + 2 pi n (rounded) are right-continuous as well
_SNAP = 1e-14


def evaluate_cells(table: Any, coef: tuple[np.ndarray, ...], theta, load) -> np.ndarray:
    """Vectorised evaluation of one array of ``table`` from its cell coefficients.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Gives the grid size and the load axis.
    coef : tuple of ndarray
        ``(a, s, a2, s2, bc)`` of :func:`itvms.table.regularise.cell_coefficients` (rows = loads).
    theta : array_like
        Angle of the angle gear, rad (periodic).
    load : array_like or None
        Mesh force, N (required with a load axis of more than one point).

    Returns
    -------
    ndarray
        The values, broadcast shape of ``theta`` and ``load`` (unit of the array).
    """
    a, s, a2, s2, bc = coef
    th = np.asarray(theta, dtype=float)
    n = table.n_angles
    if not np.all(np.isfinite(th)):
        raise TableError("theta must be finite (rad); got a NaN or infinite angle")
    x = th * (n / TWO_PI)
    fl = np.floor(x)
    d = x - fl
    j = np.mod(fl, n).astype(np.intp)
    right = d >= bc[j] - (np.abs(x) + n) * _SNAP
    if table.load_N is None or table.n_loads == 1:
        out = np.where(right, a2[0, j] + s2[0, j] * d, a[0, j] + s[0, j] * d)
        return np.asarray(out, dtype=float)
    if load is None:
        raise TableError(
            f"load (mesh force, N) is required: the table has a load axis of {table.n_loads} "
            f"points {table.load_N[0]:.6g}..{table.load_N[-1]:.6g} N"
        )
    f = np.asarray(load, dtype=float)
    if not np.all(np.isfinite(f)):
        raise TableError("load must be finite (N); got a NaN or infinite mesh force")
    f, j, d, right = np.broadcast_arrays(f, j, d, right)
    ax = table.load_N
    i = np.clip(np.searchsorted(ax, f, side="right") - 1, 0, ax.size - 2)
    inv_df = 1.0 / np.diff(ax)  # same operations as the scalar path
    w = np.clip((f - ax[i]) * inv_df[i], 0.0, 1.0)
    v0 = np.where(right, a2[i, j] + s2[i, j] * d, a[i, j] + s[i, j] * d)
    v1 = np.where(right, a2[i + 1, j] + s2[i + 1, j] * d, a[i + 1, j] + s[i + 1, j] * d)
    return np.asarray(v0 + w * (v1 - v0), dtype=float)


def scalar_function(coef: tuple[np.ndarray, ...], n: int, load_N: np.ndarray | None) -> Callable[..., float]:
    """Pure-Python scalar evaluation from cell coefficients (:meth:`itvms.table.StiffnessTable.scalar_evaluator`).

    Parameters
    ----------
    coef : tuple of ndarray
        ``(a, s, a2, s2, bc)`` of :func:`itvms.table.regularise.cell_coefficients`.
    n : int
        Grid points over one revolution.
    load_N : ndarray or None
        The load axis, N (None or one point: no load interpolation).

    Returns
    -------
    callable
        ``f(theta, load=None) -> float`` (unit of the array); bad input raises :class:`TableError`.
    """
    a, s, a2, s2, bc = coef
    inv_h = n / TWO_PI
    bcl = [float(v) if math.isfinite(v) else 9.0 for v in bc]  # 9.0: never reached (d < 1)
    # coefficients interleaved per cell (and row): one cell's numbers sit next to each other
    # in memory, index 2 (j L + i) -> a, +1 -> s, +2 / +3 -> a, s of the next load row
    C = np.stack([a.T, s.T], axis=-1).ravel().tolist()
    C2 = np.stack([a2.T, s2.T], axis=-1).ravel().tolist()
    if load_N is None or int(load_N.size) == 1:
        return _angle_function(C, C2, bcl, n, inv_h)
    return _angle_load_function(C, C2, bcl, n, inv_h, load_N.tolist())


def _bad_theta(theta: Any) -> TableError:
    return TableError(f"theta must be a finite angle (rad); got {theta!r}")


def _angle_function(C: list, C2: list, bcl: list, n: int, inv_h: float) -> Callable[..., float]:
    """``k(theta)`` of a table without a load axis (:func:`scalar_function`)."""
    floor = math.floor

    def k_of_theta(theta: float, load: float | None = None) -> float:
        try:
            x = theta * inv_h
            fl = floor(x)
        except (TypeError, ValueError, OverflowError):
            raise _bad_theta(theta) from None
        d = x - fl
        j = fl % n
        b = bcl[j]
        o = 2 * j
        if b < 2.0 and d >= b - ((x if x >= 0.0 else -x) + n) * _SNAP:
            return C2[o] + C2[o + 1] * d
        return C[o] + C[o + 1] * d

    return k_of_theta


def _angle_load_function(C: list, C2: list, bcl: list, n: int, inv_h: float, F: list) -> Callable[..., float]:
    """``k(theta, load)`` of a table with a load axis ``F`` (N), linear in the load (:func:`scalar_function`)."""
    n_loads = len(F)
    f0, f_last = F[0], F[-1]
    inv_df = [1.0 / (F[i + 1] - F[i]) for i in range(len(F) - 1)]
    stride = 2 * n_loads
    last = 2 * (n_loads - 2)
    bisect_right = bisect.bisect_right
    floor = math.floor

    # load: a mesh force in N; anything else (None, NaN, a string) raises TableError below
    def k_of_theta_load(theta: float, load: Any = None) -> float:
        try:
            x = theta * inv_h
            fl = floor(x)
        except (TypeError, ValueError, OverflowError):
            raise _bad_theta(theta) from None
        d = x - fl
        j = fl % n
        try:
            if load >= f_last:
                o = j * stride + last
                w = 1.0
            elif load > f0:
                i = bisect_right(F, load) - 1
                o = j * stride + 2 * i
                w = (load - F[i]) * inv_df[i]
            elif load <= f0:
                o = j * stride
                w = 0.0
            else:
                raise TypeError
        except TypeError:
            raise TableError(
                f"load must be a finite mesh force (N) for a table with a load axis of {n_loads} points; "
                f"got {load!r}"
            ) from None
        b = bcl[j]
        if b < 2.0 and d >= b - ((x if x >= 0.0 else -x) + n) * _SNAP:
            v0 = C2[o] + C2[o + 1] * d
            return v0 + w * (C2[o + 2] + C2[o + 3] * d - v0)
        v0 = C[o] + C[o + 1] * d
        return v0 + w * (C[o + 2] + C[o + 3] * d - v0)

    return k_of_theta_load


def value_and_slope_function(
    coef: tuple[np.ndarray, ...], n: int, *, per_cell: bool = False
) -> Callable[[float], tuple[float, float]]:
    """Pure-Python ``f(theta) -> (value, slope)`` of one row of cell coefficients.

    Parameters
    ----------
    coef : tuple of ndarray
        ``(a, s, a2, s2, bc)`` of one row (1-D arrays of ``n`` cells, ``bc`` the breakpoint positions).
    n : int
        Grid points over one revolution.
    per_cell : bool
        Slope per grid cell instead of per rad.

    Returns
    -------
    callable
        ``f(theta) -> (value, d value / d theta)`` (unit of the array, and per rad or per cell).
    """
    a, s, a2, s2, bc = coef
    inv_h = n / TWO_PI
    scale = 1.0 if per_cell else inv_h
    bcl = [float(v) if math.isfinite(v) else 9.0 for v in bc]
    A, A2 = a.tolist(), a2.tolist()
    S, S2 = s.tolist(), s2.tolist()
    floor = math.floor

    def value_and_slope(theta: float) -> tuple[float, float]:
        x = theta * inv_h
        fl = floor(x)
        d = x - fl
        j = fl % n
        b = bcl[j]
        if b < 2.0 and d >= b - ((x if x >= 0.0 else -x) + n) * _SNAP:
            return A2[j] + S2[j] * d, S2[j] * scale
        return A[j] + S[j] * d, S[j] * scale

    return value_and_slope
