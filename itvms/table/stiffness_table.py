"""The mesh-stiffness lookup table: one revolution of the cracked gear, optional load axis.

The contract is ``docs/INTERFACES.md`` section 1; formulas and choices are in ``docs/model/table.md``.

* :func:`make_table` validates a sampled stiffness curve, regularises its jumps (mean-preserving C1
  blend, :mod:`itvms.regularise`) and returns a frozen :class:`StiffnessTable` carrying its metadata,
  the package version and a content hash.
* :meth:`StiffnessTable.__call__` (vectorised) and :meth:`StiffnessTable.scalar_evaluator` (pure
  Python, for ODE right-hand sides) evaluate ``k(theta)`` / ``k(theta, F)`` periodically.
* :meth:`StiffnessTable.save` / :meth:`StiffnessTable.load` use a plain ``.npz`` (readable with
  ``numpy.load(path, allow_pickle=False)``), written atomically; :meth:`StiffnessTable.to_csv` exports.
"""

from __future__ import annotations

import bisect
import hashlib
import json
import math
import os
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from itvms._version import __version__
from itvms.atomic import atomic_write
from itvms.errors import TableError
from itvms.table.canonical import (
    canonical_grid,
    canonical_json,
    check_loads,
    check_stiffness,
    normalise_metadata,
)
from itvms.table.evaluation import evaluate_cells, scalar_function, value_and_slope_function
from itvms.table.regularise import TWO_PI, cell_coefficients, check_segments, revolution_integral
from itvms.table.table_metadata import TableMetadata

__all__ = [
    "TABLE_FORMAT",
    "TABLE_FORMAT_VERSION",
    "DISCONTINUITY_KINDS",
    "StiffnessTable",
    "TWO_PI",
]

TABLE_FORMAT = "itvms-stiffness-table"
TABLE_FORMAT_VERSION = 1
DISCONTINUITY_KINDS = ("surface_crack", "contact_transition")

#: relative tolerance on the angle grid against the canonical ``arange(N) * 2 pi / N``
GRID_RTOL = 1e-9
_ARRAY_KEYS = ("angle_rad", "k_raw", "k", "breakpoints_rad")


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class StiffnessTable:
    """Mesh stiffness over one revolution of the angle gear (optionally over mesh force).

    Attributes
    ----------
    angle_rad : ndarray, shape (N,)
        Uniform grid ``i 2 pi / N`` on [0, 2 pi), endpoint excluded, rad (angle of
        ``metadata["angle_gear"]``; 0 = the cracked tooth enters contact).
    k_raw : ndarray, shape (N,) or (L, N)
        Mesh stiffness as computed (possibly resampled exactly on a refined grid), N/m.
    k : ndarray, same shape
        Regularised stiffness (what dynamics uses), N/m.
    breakpoints_rad : ndarray, shape (B,)
        Sorted angles in [0, 2 pi) where ``k`` is still discontinuous, rad.
    load_N : ndarray, shape (L,), or None
        Strictly increasing mesh-force axis, N.
    metadata : TableMetadata
        Typed metadata (``docs/INTERFACES.md`` section 1); given as a mapping or a
        :class:`~itvms.table.TableMetadata`, stored typed, with the content hash filled in.
    excitation_m : ndarray, same shape as ``k``, or None
        Displacement excitation ``e(theta)`` (``e(theta, F)``) of a modified tooth pair, m: the mesh
        force is ``k (delta - e)`` (``docs/model/stiffness`` "Tip relief"; units and definition in
        ``metadata.excitation``). None (every unmodified table, and tables written before it
        existed) evaluates as ``e = 0``.

    Notes
    -----
    Evaluation: linear between samples; in a cell containing a breakpoint each side is extrapolated
    linearly from its own two nearest samples, so the jump sits exactly at the breakpoint
    (right-continuous). Linear in load between axis points, clamped outside. All arrays are read-only.
    Two tables compare equal when their content hashes are equal.
    """

    angle_rad: np.ndarray
    k_raw: np.ndarray
    k: np.ndarray
    breakpoints_rad: np.ndarray
    load_N: np.ndarray | None = None
    metadata: TableMetadata = field(default_factory=TableMetadata)
    excitation_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        ang = np.asarray(self.angle_rad, dtype=float)
        if ang.ndim != 1 or ang.size < 4:
            raise TableError(f"angle_rad must be a 1-D array of >= 4 angles; got shape {ang.shape}")
        n = ang.size
        if not np.all(np.isfinite(ang)) or np.max(np.abs(ang - canonical_grid(n))) > GRID_RTOL * TWO_PI / n:
            raise TableError(
                f"angle_rad must be the uniform grid i*2pi/N on [0, 2pi) (endpoint excluded), N = {n}; "
                f"got first/last values {ang[0]!r}, {ang[-1]!r}"
            )
        loads = None
        if self.load_N is not None:
            loads = np.asarray(self.load_N, dtype=float)
            check_loads(loads)
        shape = (n,) if loads is None else (loads.size, n)
        for name in ("k_raw", "k"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != shape:
                raise TableError(
                    f"{name} must have shape {shape} (angles{'' if loads is None else ', loads'}); "
                    f"got {v.shape}"
                )
            check_stiffness(name, v)
        if self.excitation_m is not None:
            ex = np.asarray(self.excitation_m, dtype=float)
            if ex.shape != shape or not np.all(np.isfinite(ex)):
                raise TableError(
                    f"excitation_m must be finite (m) with shape {shape} like k; got shape {ex.shape}"
                )
            object.__setattr__(self, "excitation_m", _readonly(ex))
        bps = np.asarray(self.breakpoints_rad, dtype=float).reshape(-1)
        if bps.size and (
            not np.all(np.isfinite(bps))
            or bps.min() < 0.0
            or bps.max() >= TWO_PI
            or np.any(np.diff(bps) <= 0)
        ):
            raise TableError(f"breakpoints_rad must be sorted, unique, in [0, 2pi); got {bps.tolist()!r}")
        check_segments(bps, n, name="breakpoints_rad")
        object.__setattr__(self, "angle_rad", _readonly(canonical_grid(n)))
        object.__setattr__(self, "k_raw", _readonly(self.k_raw))
        object.__setattr__(self, "k", _readonly(self.k))
        object.__setattr__(self, "breakpoints_rad", _readonly(bps))
        object.__setattr__(self, "load_N", None if loads is None else _readonly(loads))
        meta = normalise_metadata(self.metadata)
        meta.pop("content_hash", None)
        meta["content_hash"] = _hash(self, meta)
        object.__setattr__(self, "metadata", TableMetadata.of(meta))

    # ------------------------------------------------------------------ basic properties

    @property
    def n_angles(self) -> int:
        """Number of angle samples N."""
        return int(self.angle_rad.size)

    @property
    def n_loads(self) -> int:
        """Number of load-axis points L (1 without a load axis)."""
        return 1 if self.load_N is None else int(self.load_N.size)

    @property
    def content_hash(self) -> str:
        """``"sha256:<hex>"`` over the arrays and the metadata (without the hash itself)."""
        return str(self.metadata.content_hash)

    @property
    def all_discontinuities_rad(self) -> np.ndarray:
        """Every discontinuity of ``k_raw`` (blended or not), sorted, rad."""
        d = self.metadata.discontinuities
        if not d:
            return self.breakpoints_rad
        return np.sort(np.array([x.angle_rad for x in d], dtype=float))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, StiffnessTable):
            return NotImplemented
        return self.content_hash == other.content_hash

    def __hash__(self) -> int:
        return hash(self.content_hash)

    def __repr__(self) -> str:
        ld = "" if self.load_N is None else f", loads={self.n_loads}"
        return (
            f"StiffnessTable(N={self.n_angles}{ld}, breakpoints={self.breakpoints_rad.size}, "
            f"{self.content_hash[:19]}...)"
        )

    # ------------------------------------------------------------------ evaluation

    @cached_property
    def cells(self) -> tuple[np.ndarray, ...]:
        """The per-cell linear pieces the evaluators use: ``(a, s, a2, s2, bc)`` of
        :func:`itvms.table.regularise.cell_coefficients` on ``k`` (rows = loads; N/m and N/m per
        cell) and the breakpoints. A compiled evaluator repeating
        :meth:`scalar_evaluator`'s operations on these gives its values bit for bit."""
        return cell_coefficients(np.atleast_2d(self.k), self.breakpoints_rad)

    @cached_property
    def _coef_raw(self) -> tuple[np.ndarray, ...]:
        return cell_coefficients(np.atleast_2d(self.k_raw), self.all_discontinuities_rad)

    @property
    def has_excitation(self) -> bool:
        """True if the table carries a displacement excitation ``excitation_m`` (a modified pair)."""
        return self.excitation_m is not None

    @cached_property
    def excitation_cells(self) -> tuple[np.ndarray, ...]:
        """:attr:`cells` of the displacement excitation ``excitation_m`` (m, zeros without one): what
        :meth:`excitation` and :meth:`excitation_evaluator` read (same breakpoints as ``k``)."""
        e = np.zeros(np.shape(self.k)) if self.excitation_m is None else self.excitation_m
        return cell_coefficients(np.atleast_2d(e), self.breakpoints_rad)

    def excitation(self, theta, load=None) -> np.ndarray:
        """Evaluate the displacement excitation ``e``, m, periodic in ``theta`` (zeros without one).

        Same contract as :meth:`__call__` (piecewise linear, the breakpoints of ``k``, linear in load).

        Parameters
        ----------
        theta : array_like
            Angle of the angle gear, rad.
        load : array_like, optional
            Mesh force, N (required with a load axis of more than one point).

        Returns
        -------
        ndarray
            ``e`` with the broadcast shape of ``theta`` and ``load``, m.
        """
        return evaluate_cells(self, self.excitation_cells, theta, load)

    def excitation_evaluator(self, load: float | None = None) -> Callable[[float], tuple[float, float]]:
        """A fast pure-Python ``f(theta) -> (e, de/dtheta)`` (m, m/rad) at one mesh force.

        With a load axis the two rows around ``load`` (N, required; clamped outside the axis like
        :meth:`excitation`) are evaluated and combined, ``v0 + w (v1 - v0)`` (the slope likewise): the
        operations of the FMU's ``table_excitation_segment``. The slope is that of the evaluated piece
        (the right piece at a breakpoint). Zeros without an excitation.
        """
        a, s, a2, s2, bc = self.excitation_cells
        if self.load_N is None or self.n_loads <= 1:
            return value_and_slope_function((a[0], s[0], a2[0], s2[0], bc), self.n_angles)
        if load is None:
            raise TableError("excitation_evaluator: load (N) is required for a table with a load axis")
        F = self.load_N.tolist()
        if load >= F[-1]:
            i, w = len(F) - 2, 1.0
        elif load > F[0]:
            i = bisect.bisect_right(F, load) - 1
            w = (load - F[i]) * (1.0 / (F[i + 1] - F[i]))
        else:
            i, w = 0, 0.0
        f0 = value_and_slope_function((a[i], s[i], a2[i], s2[i], bc), self.n_angles, per_cell=True)
        f1 = value_and_slope_function(
            (a[i + 1], s[i + 1], a2[i + 1], s2[i + 1], bc), self.n_angles, per_cell=True
        )
        inv_h = self.n_angles / TWO_PI

        def value_and_slope(theta: float) -> tuple[float, float]:
            v0, d0 = f0(theta)
            v1, d1 = f1(theta)
            return v0 + w * (v1 - v0), (d0 + w * (d1 - d0)) * inv_h

        return value_and_slope

    def __call__(self, theta, load=None, *, raw: bool = False) -> np.ndarray:
        """Evaluate the stiffness, N/m, periodic in ``theta``.

        Parameters
        ----------
        theta : array_like
            Angle of the angle gear, rad (any real value; periodic with 2 pi).
        load : array_like, optional
            Mesh force, N, broadcast against ``theta``; required when the table has a load axis of
            more than one point, ignored otherwise. Linear between axis points, clamped outside.
        raw : bool
            Evaluate ``k_raw`` (with every discontinuity as a breakpoint) instead of ``k``.

        Returns
        -------
        ndarray
            ``k`` with the broadcast shape of ``theta`` and ``load``, N/m.
        """
        return evaluate_cells(self, self._coef_raw if raw else self.cells, theta, load)

    def scalar_evaluator(self, *, raw: bool = False) -> Callable[..., float]:
        """A fast pure-Python ``f(theta, load=None) -> float`` (N/m) for ODE right-hand sides.

        Same values as :meth:`__call__` (same floating-point operations, bit-identical results), with
        precomputed per-cell coefficients in Python lists and direct index arithmetic on the uniform
        grid: no numpy call per evaluation. Bad input (NaN/inf angle or load, missing load) raises
        :class:`TableError`.
        """
        return scalar_function(self._coef_raw if raw else self.cells, self.n_angles, self.load_N)

    def mean(self, *, raw: bool = False) -> float | np.ndarray:
        """Revolution mean ``(1/2pi) * integral of k over [0, 2pi)`` of the evaluated curve, N/m.

        A float without a load axis, else an array (L,) (one mean per load). Exact for the
        piecewise-linear evaluation contract (breakpoint cells integrated piece by piece).
        """
        kk = self.k_raw if raw else self.k
        bps = self.all_discontinuities_rad if raw else self.breakpoints_rad
        m = revolution_integral(np.atleast_2d(kk), bps) / TWO_PI
        return float(m[0]) if self.load_N is None else m

    def breakpoints_between(self, theta_a: float, theta_b: float) -> np.ndarray:
        """All breakpoint crossings between two unwrapped angles, in travel order, rad.

        Returns the angles ``t = p + 2 pi n`` (``p`` in ``breakpoints_rad``) with ``theta_a < t <= theta_b``
        sorted ascending (for ``theta_b >= theta_a``), or ``theta_b <= t < theta_a`` sorted descending
        for a reversed interval. An integrator sitting on a breakpoint therefore does not see it again.
        """
        try:
            ta, tb = float(theta_a), float(theta_b)
        except (TypeError, ValueError):
            raise TableError(
                f"theta_a, theta_b must be numbers (rad); got {theta_a!r}, {theta_b!r}"
            ) from None
        if not (math.isfinite(ta) and math.isfinite(tb)):
            raise TableError(f"theta_a, theta_b must be finite (rad); got {theta_a!r}, {theta_b!r}")
        bps = self.breakpoints_rad
        if bps.size == 0 or ta == tb:
            return np.empty(0)
        lo, hi = min(ta, tb), max(ta, tb)
        n_lo = math.floor((lo - TWO_PI) / TWO_PI) - 1
        n_hi = math.floor(hi / TWO_PI) + 1
        t = (bps[None, :] + TWO_PI * np.arange(n_lo, n_hi + 1, dtype=float)[:, None]).ravel()
        if tb > ta:
            t = np.sort(t[(t > ta) & (t <= tb)])
        else:
            t = np.sort(t[(t >= tb) & (t < ta)])[::-1]
        return t

    # ------------------------------------------------------------------ files

    def save(self, path: str | os.PathLike) -> None:
        """Write the table to ``path`` as ``.npz`` (uncompressed), atomically.

        Keys: ``angle_rad``, ``k_raw``, ``k``, ``breakpoints_rad``, ``load_N`` (only with a load axis),
        ``excitation_m`` (only for a modified pair; a file without it reads as ``e = 0``), ``format``, ``format_version`` and ``metadata_json`` (JSON string, includes the content hash).
        Readable with ``numpy.load(path, allow_pickle=False)``. The data go to a temporary file in the
        same directory, which then replaces ``path`` (``os.replace``): never a half-written file.
        """
        arrays = {k: np.asarray(getattr(self, k)) for k in _ARRAY_KEYS}
        if self.load_N is not None:
            arrays["load_N"] = np.asarray(self.load_N)
        if self.excitation_m is not None:
            arrays["excitation_m"] = np.asarray(self.excitation_m)
        arrays["format"] = np.array(TABLE_FORMAT)
        arrays["format_version"] = np.array(TABLE_FORMAT_VERSION, dtype=np.int64)
        arrays["metadata_json"] = np.array(canonical_json(self.metadata.to_dict()))

        def write(fh):
            np.savez(fh, **arrays)

        _atomic_write(Path(path), write, binary=True)

    @classmethod
    def load(cls, path: str | os.PathLike) -> StiffnessTable:
        """Read a table written by :meth:`save`; checks format, version and content hash.

        Raises
        ------
        TableError
            Missing, truncated or corrupt file, missing key, other format or format version, or a
            content hash that does not match the data.
        """
        p = Path(path)
        if not p.is_file():
            raise TableError(f"stiffness table file not found: {p}")
        try:
            with np.load(p, allow_pickle=False) as z:
                files = set(z.files)
                missing = [k for k in (*_ARRAY_KEYS, "metadata_json") if k not in files]
                if missing:
                    raise TableError(f"{p}: not a stiffness table, missing key(s) {', '.join(missing)}")
                data = {k: z[k] for k in files}
        except TableError:
            raise
        except (zipfile.BadZipFile, OSError, ValueError, EOFError, KeyError) as exc:
            raise TableError(
                f"{p}: corrupt or truncated stiffness table file ({type(exc).__name__}: {exc})"
            ) from None
        try:
            meta = json.loads(str(data["metadata_json"][()]))
        except (ValueError, TypeError) as exc:
            raise TableError(f"{p}: metadata_json is not valid JSON ({exc})") from None
        if not isinstance(meta, dict):
            raise TableError(f"{p}: metadata_json must hold a JSON object; got {type(meta).__name__}")
        fmt = meta.get("format")
        if fmt != TABLE_FORMAT:
            raise TableError(f"{p}: format must be {TABLE_FORMAT!r}; got {fmt!r}")
        ver = meta.get("format_version")
        if ver != TABLE_FORMAT_VERSION:
            raise TableError(
                f"{p}: written with table format_version {ver!r}; this itvms ({_version()}) reads "
                f"format_version {TABLE_FORMAT_VERSION} only: regenerate the table"
            )
        if "format_version" in data:
            try:
                file_ver = int(data["format_version"][()])
            except (TypeError, ValueError):
                file_ver = data["format_version"][()]
            if file_ver != TABLE_FORMAT_VERSION:
                raise TableError(
                    f"{p}: format_version must be {TABLE_FORMAT_VERSION} (this itvms, {_version()}); got "
                    f"{file_ver!r}: regenerate the table"
                )
        for key in (*_ARRAY_KEYS, "load_N", "excitation_m"):
            if key in data and data[key].dtype.kind not in "fiu":
                raise TableError(
                    f"{p}: {key} must be stored as numbers (float64); got dtype {data[key].dtype} "
                    f"({'strings' if data[key].dtype.kind in 'US' else data[key].dtype.kind})"
                )
        stored = meta.get("content_hash")
        try:
            table = cls(
                angle_rad=data["angle_rad"],
                k_raw=data["k_raw"],
                k=data["k"],
                breakpoints_rad=data["breakpoints_rad"],
                load_N=data.get("load_N"),
                metadata=TableMetadata.of(meta),
                excitation_m=data.get("excitation_m"),
            )
        except TableError as exc:
            raise TableError(f"{p}: invalid table content: {exc}") from None
        if table.content_hash != stored:
            raise TableError(
                f"{p}: content hash mismatch: stored {stored!r}, data give {table.content_hash!r} "
                f"(file modified or corrupt)"
            )
        return table

    def to_csv(self, path: str | os.PathLike) -> None:
        """Export as CSV, atomically; ``numpy.loadtxt(path, delimiter=",")`` reads the numbers.

        ``#`` header lines hold the key metadata (format, versions, hash, angle gear, breakpoints,
        regularisation, loads) and the column names: ``angle_deg, angle_rad, k_raw, k`` or, with a load
        axis, ``angle_deg, angle_rad, k_raw[F=...N]..., k[F=...N]...``; a modified pair adds its excitation
        ``e_m`` (``e_m[F=...N]...``, m). Values with 17 significant digits.
        """
        meta = self.metadata
        reg = meta.regularisation or {}
        lines = [
            f"# format: {TABLE_FORMAT}",
            f"# format_version: {TABLE_FORMAT_VERSION}",
            f"# itvms_version: {meta.itvms_version or ''}",
            f"# content_hash: {self.content_hash}",
            f"# angle_gear: {meta.angle_gear}",
            f"# n_angles: {self.n_angles}",
            f"# regularise_deg: {reg.get('width_deg', '')}; transitions: {reg.get('transitions', '')}",
            "# breakpoints_rad: " + json.dumps([float(v) for v in self.breakpoints_rad]),
            "# units: angle deg / rad, stiffness N/m",
        ]
        ex = self.excitation_m
        if ex is not None:
            lines[-1] += ", excitation e m"
        if self.load_N is None:
            cols = ["angle_deg", "angle_rad", "k_raw", "k", *(["e_m"] if ex is not None else [])]
            body = np.column_stack(
                [
                    np.degrees(self.angle_rad),
                    self.angle_rad,
                    self.k_raw,
                    self.k,
                    *([ex] if ex is not None else []),
                ]
            )
        else:
            lines.append("# load_N: " + json.dumps([float(v) for v in self.load_N]))
            tags = [f"F={v:.10g}N" for v in self.load_N]
            cols = ["angle_deg", "angle_rad", *(f"k_raw[{t}]" for t in tags), *(f"k[{t}]" for t in tags)]
            cols += [f"e_m[{t}]" for t in tags] if ex is not None else []
            body = np.column_stack(
                [
                    np.degrees(self.angle_rad),
                    self.angle_rad,
                    self.k_raw.T,
                    self.k.T,
                    *([ex.T] if ex is not None else []),
                ]
            )
        lines.append("# columns: " + ",".join(cols))

        def write(fh):
            fh.write("\n".join(lines) + "\n")
            np.savetxt(fh, body, delimiter=",", fmt="%.17g")

        _atomic_write(Path(path), write, binary=False)


# ---------------------------------------------------------------------------------------------
# helpers


def _version() -> str:
    return __version__


def _hash(table: StiffnessTable, meta_without_hash: Mapping[str, Any]) -> str:
    h = hashlib.sha256()
    h.update(f"{TABLE_FORMAT}/{TABLE_FORMAT_VERSION}\0".encode())
    # the excitation enters only when present: tables without it keep their hash
    extra = ("excitation_m",) if table.excitation_m is not None else ()
    for name in (*_ARRAY_KEYS, "load_N", *extra):
        arr = getattr(table, name)
        if arr is None:
            h.update(f"{name}:none\0".encode())
            continue
        a = np.ascontiguousarray(arr, dtype="<f8")
        h.update(f"{name}:{a.shape}\0".encode())
        h.update(a.tobytes())
    h.update(canonical_json({k: v for k, v in meta_without_hash.items() if k != "content_hash"}).encode())
    return "sha256:" + h.hexdigest()


def _atomic_write(path: Path, write: Callable, *, binary: bool) -> None:
    atomic_write(path, write, binary=binary, error=TableError)
