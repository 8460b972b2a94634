"""Build a stiffness table from a sampled curve: validation, exact refinement and the C1 blend of its
jumps (``docs/model/table.md``; the regularisation itself is :mod:`itvms.table.regularise`)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from itvms._version import __version__
from itvms.errors import TableError
from itvms.table.regularise import (
    TWO_PI,
    blend,
    check_segments,
    grid_position,
    plan_windows,
    refine,
    refine_factor,
)
from itvms.table.stiffness_table import (
    DISCONTINUITY_KINDS,
    GRID_RTOL,
    TABLE_FORMAT,
    TABLE_FORMAT_VERSION,
    StiffnessTable,
    canonical_grid,
    check_loads,
    check_stiffness,
    normalise_metadata,
)
from itvms.table.table_metadata import TableMetadata

__all__ = ["make_table"]


def _parse_discontinuities(discontinuities: Iterable[Mapping[str, Any]]) -> list[dict]:
    out = []
    try:
        items = list(discontinuities)
    except TypeError:
        raise TableError(
            f"discontinuities must be a list of {{'angle_rad', 'kind'}} dicts; got {discontinuities!r}"
        ) from None
    for i, d in enumerate(items):
        if not isinstance(d, Mapping) or "angle_rad" not in d or "kind" not in d:
            raise TableError(
                f"discontinuities[{i}] must be a dict with keys 'angle_rad' and 'kind'; got {d!r}"
            )
        kind = d["kind"]
        if kind not in DISCONTINUITY_KINDS:
            raise TableError(f"discontinuities[{i}].kind must be one of {DISCONTINUITY_KINDS}; got {kind!r}")
        try:
            a = float(d["angle_rad"])
        except (TypeError, ValueError):
            raise TableError(
                f"discontinuities[{i}].angle_rad must be a number (rad); got {d['angle_rad']!r}"
            ) from None
        if not math.isfinite(a):
            raise TableError(f"discontinuities[{i}].angle_rad must be finite (rad); got {a!r}")
        a = a % TWO_PI
        if a >= TWO_PI:  # -tiny % 2pi rounds to 2pi
            a = 0.0
        out.append({"angle_rad": a, "kind": kind})
    out.sort(key=lambda x: x["angle_rad"])
    for x, y in zip(out, out[1:], strict=False):
        if y["angle_rad"] == x["angle_rad"]:
            raise TableError(f"discontinuities: two entries at the same angle {x['angle_rad']!r} rad")
    return out


def _check_grid(angle_rad) -> np.ndarray:
    """The angle grid as an array, checked: uniform ``i 2 pi / N`` on [0, 2 pi), endpoint excluded."""
    ang = np.asarray(angle_rad, dtype=float)
    if ang.ndim != 1 or ang.size < 4:
        raise TableError(f"angle_rad must be a 1-D array of >= 4 angles (rad); got shape {ang.shape}")
    n = ang.size
    if not np.all(np.isfinite(ang)):
        raise TableError("angle_rad must be finite (rad); got NaN or inf")
    if abs(ang[-1] - TWO_PI) <= GRID_RTOL * TWO_PI / max(n - 1, 1) and abs(ang[0]) <= 1e-12:
        raise TableError(
            f"angle_rad must exclude the endpoint 2pi (one revolution, periodic); got last value "
            f"{ang[-1]!r}: drop the last sample"
        )
    dev = np.max(np.abs(ang - canonical_grid(n)))
    if dev > GRID_RTOL * TWO_PI / n:
        raise TableError(
            f"angle_rad must be the uniform grid i*2pi/N, i = 0..N-1 (N = {n}, spacing {TWO_PI / n!r} rad); "
            f"got a deviation of {dev:.3g} rad (first {ang[0]!r}, spacing {ang[1] - ang[0]!r})"
        )
    return ang


def _check_values(n: int, k_raw, load_N, excitation_m):
    """``(loads, k, e)`` as arrays, checked against the grid of ``n`` angles (and the load axis)."""
    loads = None
    if load_N is not None:
        loads = (
            np.asarray(load_N, dtype=float).reshape(-1) if np.ndim(load_N) == 0 else np.asarray(load_N, float)
        )
        check_loads(loads)
    kr = np.asarray(k_raw, dtype=float)
    shape = (n,) if loads is None else (loads.size, n)
    what = "N angles" if loads is None else "L loads, N angles"
    if kr.shape != shape:
        raise TableError(f"k_raw must have shape {shape} ({what}); got {kr.shape}")
    check_stiffness("k_raw", kr)
    ex = None
    if excitation_m is not None:
        ex = np.asarray(excitation_m, dtype=float)
        if ex.shape != shape or not np.all(np.isfinite(ex)):
            raise TableError(
                f"excitation_m must be finite (m) with shape {shape} ({what}); got shape {ex.shape}"
            )
    return loads, kr, ex


def _check_options(regularise_deg, oversample) -> float:
    """The blend width in degrees, checked, and the oversampling factor checked."""
    try:
        width_deg = float(regularise_deg)
    except (TypeError, ValueError):
        raise TableError(f"regularise_deg must be a number (deg); got {regularise_deg!r}") from None
    if not (math.isfinite(width_deg) and 0.0 <= width_deg < 360.0):
        raise TableError(f"regularise_deg must be in [0, 360) deg; got {regularise_deg!r}")
    if oversample is not None and (
        isinstance(oversample, bool) or not isinstance(oversample, int | np.integer) or oversample < 1
    ):
        raise TableError(f"oversample must be None or an integer >= 1; got {oversample!r}")
    return width_deg


def _snapped_discontinuities(discontinuities, n: int) -> list[dict]:
    """Parsed discontinuities; a breakpoint within rounding of an input sample sits exactly on it (that
    sample is its right-hand value): fixed once here, so a refined grid cannot see it a hair off."""
    discs = _parse_discontinuities(discontinuities)
    for d in discs:
        x = grid_position(d["angle_rad"], n)
        if x == round(x):
            d["angle_rad"] = (x % n) * (TWO_PI / n)
    return discs


def _metadata(metadata, discs, windows, corr, width_deg, transitions, n, m) -> dict:
    """The table metadata with the file identification, the discontinuities, grid and regularisation."""
    meta = normalise_metadata(metadata)
    reg = dict(meta.get("regularisation") or {})
    reg.update(
        {
            "width_deg": width_deg,
            "transitions": bool(transitions),
            "method": "C1 smoothstep blend of one-sided linear extensions + C1 mean-correction bump",
            "windows": [
                {
                    "angle_rad": w.angle_rad,
                    "kind": w.kind,
                    "width_deg": math.degrees(2.0 * w.half_width_rad),
                    "shrunk": w.shrunk,
                    "mean_correction_N_m": corr[i].tolist(),
                }
                for i, w in enumerate(windows)
            ],
        }
    )
    meta.update(
        {
            "format": TABLE_FORMAT,
            "format_version": TABLE_FORMAT_VERSION,
            "itvms_version": __version__,
            "discontinuities": [
                {**d, "blended": d["angle_rad"] in {w.angle_rad for w in windows}} for d in discs
            ],
            "grid": {"n_angles": n * m, "source_n_angles": n, "oversample": m},
            "regularisation": reg,
        }
    )
    return meta


def _warn_shrunk(windows, width_deg: float) -> None:
    for w in windows:
        if w.shrunk:
            warnings.warn(
                f"make_table: the blend window of the {w.kind} jump at {math.degrees(w.angle_rad):.6g} deg "
                f"was shrunk from {width_deg:.6g} deg to {math.degrees(2 * w.half_width_rad):.6g} deg "
                f"to stay clear of a neighbouring discontinuity",
                UserWarning,
                stacklevel=3,
            )


def make_table(
    angle_rad,
    k_raw,
    *,
    load_N=None,
    discontinuities: Iterable[Mapping[str, Any]] = (),
    metadata: Mapping[str, Any] | TableMetadata | None = None,
    regularise_deg: float = 0.0,
    regularise_transitions: bool = False,
    oversample: int | None = None,
    excitation_m=None,
) -> StiffnessTable:
    """Build a :class:`StiffnessTable` from a sampled stiffness curve and regularise its jumps.

    Parameters
    ----------
    angle_rad : array_like, shape (N,)
        Uniform grid ``i 2 pi / N`` on [0, 2 pi) (endpoint excluded), rad, of the angle gear.
    k_raw : array_like, shape (N,) or (L, N)
        Mesh stiffness at the grid angles (and loads), finite and > 0, N/m.
    load_N : array_like, shape (L,), optional
        Strictly increasing, positive mesh forces, N (then ``k_raw`` is (L, N)).
    discontinuities : list of dict
        ``{"angle_rad": a, "kind": "surface_crack" | "contact_transition"}``: where ``k_raw`` jumps
        (angles taken modulo 2 pi). Each smooth segment between them needs >= 2 grid samples.
    metadata : mapping, optional
        JSON-serialisable metadata (see ``docs/INTERFACES.md``); ``format``, ``format_version``,
        ``itvms_version``, ``discontinuities``, ``grid`` and ``regularisation`` are (over)written here.
    regularise_deg : float
        Full width of the C1 blend replacing each surface-crack jump, degrees of rotation of the angle
        gear, in [0, 360); 0 = no blend (the jumps stay breakpoints).
    regularise_transitions : bool
        Blend the contact transitions as well.
    oversample : int, optional
        Integer refinement of the angle grid. ``None`` (default): the smallest factor that lets each
        blend window span >= ``itvms.regularise.MIN_BLEND_CELLS`` cells (1 without blending). The
        refinement is exact: the evaluated raw curve does not change.
    excitation_m : array_like, shape of ``k_raw``, optional
        Displacement excitation ``e`` of a modified pair, m (:attr:`itvms.mesh.MeshCurve.excitation`);
        refined exactly with ``k_raw``, never blended. None: no excitation (e = 0).

    Returns
    -------
    StiffnessTable

    Raises
    ------
    TableError
        Bad shapes, non-uniform grid, non-finite or non-positive stiffness, bad loads or
        discontinuities, or a blend that cannot be resolved.
    """
    n = _check_grid(angle_rad).size
    loads, kr, ex = _check_values(n, k_raw, load_N, excitation_m)
    width_deg = _check_options(regularise_deg, oversample)
    discs = _snapped_discontinuities(discontinuities, n)
    all_bps = np.array([d["angle_rad"] for d in discs], dtype=float)
    check_segments(all_bps, n)
    kinds = {"surface_crack"} | ({"contact_transition"} if regularise_transitions else set())
    windows = plan_windows(discs, math.radians(width_deg), kinds)
    _warn_shrunk(windows, width_deg)
    m = refine_factor(windows, n, oversample)
    k2 = refine(np.atleast_2d(kr), all_bps, m)
    e2 = None if ex is None else refine(np.atleast_2d(ex), all_bps, m)
    k_reg, remaining, corr = blend(k2, all_bps, windows)
    meta = _metadata(metadata, discs, windows, corr, width_deg, regularise_transitions, n, m)
    if loads is None:
        k2, k_reg = k2[0], k_reg[0]
        e2 = None if e2 is None else e2[0]
    return StiffnessTable(
        angle_rad=canonical_grid(n * m),
        k_raw=k2,
        k=k_reg,
        breakpoints_rad=remaining,
        load_N=loads,
        metadata=TableMetadata.of(meta),
        excitation_m=e2,
    )
