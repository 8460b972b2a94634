"""Regularisation of stiffness jumps: exact grid refinement and a mean-preserving C1 blend.

The numerical core behind :func:`itvms.table.make_table`. Everything here works on the sampled
representation of a periodic mesh-stiffness curve that :mod:`itvms.table` evaluates: samples
``k[..., i]`` at ``theta_i = i h`` (``h = 2 pi / N``), linear between samples, except that the grid cell
containing a discontinuity (breakpoint) ``p`` is evaluated from each side by linear extrapolation of that
side's two nearest samples (the jump sits exactly at ``p``, right-continuous).

Formulas, assumptions and the meaning of the blend width are written down in ``docs/model/table.md``.
The need for a regularisation of the tooth-surface-crack jump is stated in Zhou et al., Machines 2026,
14, 759, section 3.1 ("additional regularization should be considered when the stiffness curve is
further used in dynamic simulations").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from itvms.errors import TableError

__all__ = [
    "TWO_PI",
    "MIN_BLEND_CELLS",
    "MAX_TABLE_POINTS",
    "SNAP_CELLS",
    "grid_position",
    "BlendWindow",
    "smoothstep",
    "bump",
    "cell_coefficients",
    "revolution_integral",
    "check_segments",
    "plan_windows",
    "refine_factor",
    "refine",
    "blend",
]

#: 2π, rad per revolution: the one definition (re-exported by :mod:`itvms.table` for dynamics and the FMU)
TWO_PI = 2.0 * math.pi
#: a blend window must span at least this many grid cells; ``make_table`` refines the grid to get there
MIN_BLEND_CELLS = 16
#: upper limit of the angle-grid size after refinement
MAX_TABLE_POINTS = 2_000_000


@dataclass(frozen=True)
class BlendWindow:
    """One blend window: centred on the jump at ``angle_rad``, half-width ``half_width_rad`` (rad)."""

    angle_rad: float
    kind: str
    half_width_rad: float
    shrunk: bool = False


def smoothstep(t: np.ndarray) -> np.ndarray:
    """C1 weight ``phi(t) = 3 t^2 - 2 t^3`` on [0, 1], clipped to 0 / 1 outside.

    ``phi(0) = phi'(0) = phi'(1) = 0``, ``phi(1) = 1`` and ``phi(1 - t) = 1 - phi(t)`` (antisymmetric
    about ``t = 1/2``).

    Parameters
    ----------
    t : array_like
        Position across a blend window, dimensionless (0 at its start, 1 at its end).

    Returns
    -------
    ndarray
        ``phi(t)``, dimensionless, in [0, 1], the shape of ``t``.
    """
    t = np.clip(np.asarray(t, dtype=float), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def bump(s: np.ndarray) -> np.ndarray:
    """C1 mean-correction shape ``psi(s) = (1 - s^2)^2`` on [-1, 1], zero outside (psi = psi' = 0 at ±1).

    Parameters
    ----------
    s : array_like
        Position across a blend window, dimensionless (-1 at its start, 0 at the jump, 1 at its end).

    Returns
    -------
    ndarray
        ``psi(s)``, dimensionless, in [0, 1], the shape of ``s``.
    """
    s = np.asarray(s, dtype=float)
    return np.where(np.abs(s) < 1.0, (1.0 - s * s) ** 2, 0.0)


# ---------------------------------------------------------------------------------------------
# the sampled representation


#: a breakpoint closer than this (in grid cells) to a sample is taken to sit exactly on it
SNAP_CELLS = 1e-9


def grid_position(p: float, n: int) -> float:
    """Position ``p / h`` of the angle ``p`` on an ``n``-point grid, in cells, snapped to an integer
    when within ``SNAP_CELLS`` of one (so a breakpoint computed at a sample angle sits on that sample,
    whatever the rounding; that sample then carries the right-hand value).

    Parameters
    ----------
    p : float
        Angle, rad.
    n : int
        Grid points over one revolution.

    Returns
    -------
    float
        Position in cells, ``p n / (2 pi)``, snapped to an integer within ``SNAP_CELLS``.
    """
    x = float(p) * n / TWO_PI
    r = round(x)
    return float(r) if abs(x - r) <= SNAP_CELLS else x


def _first_sample_at_or_after(p: float, n: int) -> int:
    """Index ``r`` (unwrapped, in ``[0, n]``) of the first grid sample with ``theta_r >= p``."""
    return math.ceil(grid_position(p, n))


def check_segments(breakpoints: np.ndarray, n: int, *, name: str = "discontinuities") -> None:
    """Raise :class:`TableError` unless every smooth segment between breakpoints holds >= 2 samples.

    The one-sided extrapolation at a breakpoint needs two samples on each side.

    Parameters
    ----------
    breakpoints : array_like
        Breakpoint angles, rad.
    n : int
        Grid points over one revolution.
    name : str
        Name of the breakpoints in the error message.

    Raises
    ------
    TableError
        If a segment between two breakpoints holds fewer than two samples.
    """
    bps = np.sort(np.asarray(breakpoints, dtype=float))
    if bps.size == 0:
        return
    r = np.array([_first_sample_at_or_after(float(p), n) for p in bps])
    counts = np.diff(np.append(r, r[0] + n))
    bad = np.flatnonzero(counts < 2)
    if bad.size:
        i = int(bad[0])
        p0, p1 = bps[i], bps[(i + 1) % bps.size]
        raise TableError(
            f"{name}: the smooth segment between the discontinuities at {math.degrees(p0):.6g} deg and "
            f"{math.degrees(p1):.6g} deg holds {int(counts[i])} grid sample(s); need >= 2 samples per "
            f"segment (grid spacing {360.0 / n:.6g} deg): use a finer angle grid"
        )


def cell_coefficients(k: np.ndarray, breakpoints: np.ndarray):
    """Per-cell linear pieces of the evaluation contract.

    Parameters
    ----------
    k : ndarray, shape (L, N)
        Samples, N/m.
    breakpoints : ndarray, shape (B,)
        Discontinuity angles in [0, 2 pi), rad.

    Returns
    -------
    a, s, a2, s2 : ndarray, shape (L, N)
        In cell ``j`` (``theta = (j + d) h``, ``0 <= d < 1``) the value is ``a + s d`` left of the
        breakpoint and ``a2 + s2 d`` right of it (N/m, slope per cell).
    bc : ndarray, shape (N,)
        Breakpoint position in the cell, ``d_b = p / h - j`` in (0, 1]; ``inf`` in cells without one.
    """
    n = k.shape[-1]
    a = k.copy()
    s = np.roll(k, -1, axis=-1) - k
    a2 = a.copy()
    s2 = s.copy()
    bc = np.full(n, np.inf)
    for p in np.asarray(breakpoints, dtype=float):
        x = grid_position(float(p), n)
        c = math.ceil(x) - 1  # cell with theta_c < p <= theta_{c+1}
        beta = x - c
        cm1, c0, c1, c2 = ((c - 1) % n, c % n, (c + 1) % n, (c + 2) % n)
        a[:, c0] = k[:, c0]
        s[:, c0] = k[:, c0] - k[:, cm1]
        s2[:, c0] = k[:, c2] - k[:, c1]
        a2[:, c0] = k[:, c1] - s2[:, c0]
        bc[c0] = beta
    return a, s, a2, s2, bc


def revolution_integral(k: np.ndarray, breakpoints: np.ndarray) -> np.ndarray:
    """Exact integral over one revolution of the evaluated curve, per row (N/m * rad).

    ``I = h sum_j [a beta + s beta^2/2 + a2 (1 - beta) + s2 (1 - beta^2)/2]`` with ``beta = min(bc, 1)``;
    linear in the samples for a fixed breakpoint set.

    Parameters
    ----------
    k : ndarray, shape (L, N) or (N,)
        Samples of the table over one revolution (one row per load), N/m.
    breakpoints : ndarray
        Breakpoint angles, rad.

    Returns
    -------
    ndarray, shape (L,)
        Integral of each row over one revolution, N/m * rad.
    """
    a, s, a2, s2, bc = cell_coefficients(np.atleast_2d(k), breakpoints)
    beta = np.minimum(bc, 1.0)
    cell = a * beta + s * (0.5 * beta * beta) + a2 * (1.0 - beta) + s2 * (0.5 * (1.0 - beta * beta))
    n = cell.shape[-1]
    return cell.sum(axis=-1) * (TWO_PI / n)


# ---------------------------------------------------------------------------------------------
# windows and refinement


def plan_windows(discontinuities, width_rad: float, blend_kinds: set[str]) -> list[BlendWindow]:
    """Blend windows for the discontinuities of a kind in ``blend_kinds``.

    A window is centred on its jump with half-width ``width_rad / 2``. Where it would reach another
    discontinuity (blended or not) it is shrunk symmetrically to half the distance to the nearest one
    (periodic distance), so windows never overlap each other nor another jump.

    Parameters
    ----------
    discontinuities : sequence of dict
        The table's discontinuities (``angle_rad``, ``kind``).
    width_rad : float
        Full width of a blend window, rad (<= 0: no windows).
    blend_kinds : set of str
        The kinds of discontinuity to blend (e.g. ``{"surface_crack"}``).

    Returns
    -------
    list of BlendWindow
        One window per blended discontinuity, shrunk where it would reach another one.
    """
    if width_rad <= 0.0 or not discontinuities:
        return []
    angles = np.array([d["angle_rad"] for d in discontinuities], dtype=float)
    out = []
    for i, d in enumerate(discontinuities):
        if d["kind"] not in blend_kinds:
            continue
        hw = 0.5 * width_rad
        shrunk = False
        others = np.delete(angles, i)
        if others.size:
            diff = np.abs(others - angles[i]) % TWO_PI
            gap = float(np.min(np.minimum(diff, TWO_PI - diff)))
        else:
            gap = TWO_PI
        if hw > 0.5 * gap:
            hw = 0.5 * gap
            shrunk = True
        out.append(BlendWindow(float(angles[i]), d["kind"], hw, shrunk))
    return out


def refine_factor(windows: list[BlendWindow], n: int, oversample: int | None) -> int:
    """Integer grid-refinement factor so each window spans >= ``MIN_BLEND_CELLS`` cells.

    ``oversample=None`` picks the smallest such factor (1 without windows); an explicit factor is
    checked and a :class:`TableError` raised if it is too small.

    Parameters
    ----------
    windows : list of BlendWindow
        The blend windows (:func:`plan_windows`).
    n : int
        Grid points over one revolution.
    oversample : int or None
        Explicit refinement factor, or None to pick the smallest sufficient one.

    Returns
    -------
    int
        Refinement factor, >= 1.
    """
    if not windows:
        need = 1
    else:
        hw = min(w.half_width_rad for w in windows)
        need = max(1, math.ceil(MIN_BLEND_CELLS * TWO_PI / (2.0 * hw * n) - 1e-9))
    if oversample is None:
        m = need
    else:
        m = int(oversample)
        if m < need:
            hw_deg = math.degrees(min(w.half_width_rad for w in windows))
            raise TableError(
                f"oversample={m}: the narrowest blend window ({2 * hw_deg:.6g} deg) spans "
                f"{2 * hw_deg / (360.0 / (n * m)):.3g} cells of the angle grid; need >= {MIN_BLEND_CELLS}: "
                f"use oversample >= {need} (or oversample=None for automatic refinement)"
            )
    if n * m > MAX_TABLE_POINTS:
        raise TableError(
            f"regularise_deg: resolving the narrowest blend window needs {n * m} angle samples (> "
            f"{MAX_TABLE_POINTS}); increase regularise_deg, or check for discontinuities lying very close "
            f"together (windows are shrunk to half their distance)"
        )
    return m


def refine(k: np.ndarray, breakpoints: np.ndarray, m: int) -> np.ndarray:
    """Resample ``k`` (L, N) on the grid refined by the integer factor ``m`` (L, N m), exactly.

    Each fine sample is the evaluation-contract value of the coarse table, so the evaluated curve
    (including the one-sided pieces at breakpoints) is unchanged; coarse samples are copied bit-exactly.

    Parameters
    ----------
    k : ndarray, shape (L, N)
        Samples of the table, N/m (or the unit of the array).
    breakpoints : ndarray
        Breakpoint angles, rad.
    m : int
        Integer refinement factor, >= 1.

    Returns
    -------
    ndarray, shape (L, N m)
        The samples on the refined grid, same unit as ``k``.
    """
    if m == 1:
        return k.copy()
    n = k.shape[-1]
    nf = n * m
    a, s, a2, s2, _ = cell_coefficients(k, breakpoints)
    q = np.arange(nf)
    j = q // m
    d = (q % m) / m
    fine = a[:, j] + s[:, j] * d  # a, s: plain interpolation outside breakpoint cells
    for p in np.asarray(breakpoints, dtype=float):
        c = _first_sample_at_or_after(float(p), n) - 1  # coarse cell holding p (unwrapped)
        r_fine = _first_sample_at_or_after(float(p), nf)  # fine samples >= r_fine are right of p
        qq = c * m + np.arange(m)
        cell = c % n
        dd = np.arange(m) / m
        right = qq >= r_fine
        fine[:, qq % nf] = np.where(
            right, a2[:, cell, None] + s2[:, cell, None] * dd, a[:, cell, None] + s[:, cell, None] * dd
        )
    fine[:, ::m] = k  # exact copies of the coarse samples
    return fine


def blend(k_raw: np.ndarray, all_breakpoints: np.ndarray, windows: list[BlendWindow]):
    """Replace each windowed jump by a mean-preserving C1 blend.

    Parameters
    ----------
    k_raw : ndarray, shape (L, N)
        Raw samples on the (refined) grid, N/m.
    all_breakpoints : ndarray, shape (B,)
        Every discontinuity of ``k_raw``, rad in [0, 2 pi).
    windows : list of BlendWindow
        Non-overlapping windows (from :func:`plan_windows`).

    Returns
    -------
    k : ndarray, shape (L, N)
        Regularised samples; identical to ``k_raw`` outside the windows.
    remaining : ndarray
        Breakpoints left (not blended), sorted.
    corrections : ndarray, shape (len(windows), L)
        Amplitude ``c`` of the mean-correction bump of each window and row, N/m.

    Notes
    -----
    Inside a window ``|theta - p| < w`` (``s = (theta - p) / w``):
    ``k = (1 - phi) f_L + phi f_R + c psi(s)`` with ``phi = smoothstep((1 + s) / 2)``,
    ``psi = (1 - s^2)^2``, ``f_L``/``f_R`` the left/right pieces extended linearly across the jump, and
    ``c`` chosen so that the exact revolution integral of the evaluated curve is unchanged.
    """
    n = k_raw.shape[-1]
    h = TWO_PI / n
    k = k_raw.copy()
    all_bps = np.sort(np.asarray(all_breakpoints, dtype=float))
    blended = {w.angle_rad for w in windows}
    remaining = np.array([p for p in all_bps if p not in blended], dtype=float)
    corrections = np.zeros((len(windows), k_raw.shape[0]))
    i_raw = revolution_integral(k_raw, all_bps)
    for iw, w in enumerate(windows):
        # centre the window where the evaluation contract puts the jump (snapped to a sample when
        # within SNAP_CELLS of one), so the blend and the one-sided pieces agree on its side
        p, hw = grid_position(w.angle_rad, n) * h, w.half_width_rad
        r = _first_sample_at_or_after(p, n)  # unwrapped; r-1, r-2 left, r, r+1 right
        q = np.arange(math.ceil((p - hw) / h), math.floor((p + hw) / h) + 1)
        sv = (q * h - p) / hw
        q = q[np.abs(sv) < 1.0]
        sv = sv[np.abs(sv) < 1.0]
        idx = q % n
        kl1, kl2 = k_raw[:, (r - 1) % n, None], k_raw[:, (r - 2) % n, None]
        kr0, kr1 = k_raw[:, r % n, None], k_raw[:, (r + 1) % n, None]
        raw = k_raw[:, idx]
        f_left = np.where(q < r, raw, kl1 + (kl1 - kl2) * (q - (r - 1)))
        f_right = np.where(q >= r, raw, kr0 + (kr1 - kr0) * (q - r))
        phi = smoothstep(0.5 * (1.0 + sv))
        k[:, idx] = (1.0 - phi) * f_left + phi * f_right
        # mean correction: the integral functional is linear in the samples for fixed breakpoints
        others = all_bps[all_bps != w.angle_rad]
        trial = k_raw.copy()
        trial[:, idx] = k[:, idx]
        deficit = i_raw - revolution_integral(trial, others)
        psi = np.zeros((1, n))
        psi[0, idx] = bump(sv)
        unit = revolution_integral(psi, others)[0] - revolution_integral(np.zeros((1, n)), others)[0]
        if not unit > 0.0:  # pragma: no cover - windows span >= MIN_BLEND_CELLS cells
            raise TableError(f"blend window at {math.degrees(p):.6g} deg holds no grid sample")
        c = deficit / unit
        k[:, idx] += c[:, None] * psi[0, idx]
        corrections[iw] = c
    # final check of the locality argument (windows never share samples or a breakpoint cell)
    i_reg = revolution_integral(k, remaining)
    rel = np.abs(i_reg - i_raw) / np.abs(i_raw)
    if np.any(rel > 1e-12):  # pragma: no cover - guards the locality argument in docs/model/table.md
        raise TableError(f"internal: blend changed the revolution mean by {float(rel.max()):.3g} (relative)")
    return k, remaining, corrections
