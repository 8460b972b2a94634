"""Canonical forms and input checks of the stiffness table (:mod:`itvms.table.stiffness_table`).

The canonical angle grid, the canonical JSON that the content hash reads, the metadata as plain
JSON types, and the checks of a load axis and of stiffness samples (``docs/INTERFACES.md`` section 1).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np

from itvms.errors import TableError
from itvms.table.regularise import TWO_PI
from itvms.table.table_metadata import TableMetadata

__all__ = ["canonical_grid", "canonical_json", "normalise_metadata", "check_loads", "check_stiffness"]


def canonical_grid(n: int) -> np.ndarray:
    """The table's angle grid: ``n`` equally spaced angles from 0 over one revolution.

    Parameters
    ----------
    n : int
        Grid points over one revolution.

    Returns
    -------
    ndarray, shape (n,)
        ``2 pi j / n``, rad.
    """
    return np.arange(n, dtype=float) * (TWO_PI / n)


def _json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):
        return o.tolist()
    raise TypeError(f"object of type {type(o).__name__} is not JSON serialisable")


def canonical_json(obj: Any) -> str:
    """Canonical JSON of ``obj`` (sorted keys, no spaces, no NaN), the form the content hash reads.

    Parameters
    ----------
    obj : object
        A JSON-serialisable object (arrays as lists).

    Returns
    -------
    str
        The JSON text.
    """
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False, default=_json_default)


def normalise_metadata(metadata: Mapping[str, Any] | TableMetadata | None) -> dict:
    """The metadata as a canonical JSON object (a :class:`TableMetadata` as its dict).

    Parameters
    ----------
    metadata : mapping, TableMetadata or None
        The table's metadata.

    Returns
    -------
    dict
        The metadata as plain JSON types (empty for None).
    """
    if metadata is None:
        return {}
    if isinstance(metadata, TableMetadata):
        metadata = metadata.to_dict()
    if not isinstance(metadata, Mapping):
        raise TableError(f"metadata must be a mapping (JSON object); got {type(metadata).__name__}")
    try:
        return json.loads(canonical_json(dict(metadata)))
    except (TypeError, ValueError) as exc:
        raise TableError(f"metadata must be JSON-serialisable (no NaN/inf): {exc}") from None


def check_loads(loads: np.ndarray, name: str = "load_N") -> None:
    """Raise :class:`TableError` unless ``loads`` is a 1-D, finite, positive, increasing load axis.

    Parameters
    ----------
    loads : ndarray
        Mesh forces of the load axis, N.
    name : str
        Name of the array in the error message.
    """
    if loads.ndim != 1 or loads.size < 1:
        raise TableError(f"{name} must be a 1-D array of >= 1 mesh forces (N); got shape {loads.shape}")
    if not np.all(np.isfinite(loads)) or np.any(loads <= 0.0):
        raise TableError(f"{name} must be finite and > 0 N; got {loads.tolist()!r}")
    if np.any(np.diff(loads) <= 0.0):
        raise TableError(f"{name} must be strictly increasing; got {loads.tolist()!r}")


def check_stiffness(name: str, v: np.ndarray) -> None:
    """Raise :class:`TableError` naming the first sample of ``v`` that is not finite and > 0.

    Parameters
    ----------
    name : str
        Name of the array in the error message.
    v : ndarray
        Stiffness samples, N/m.
    """
    bad = ~np.isfinite(v) | (v <= 0.0)
    if np.any(bad):
        idx = np.unravel_index(int(np.flatnonzero(bad.ravel())[0]), v.shape)
        raise TableError(
            f"{name} must be finite and > 0 N/m everywhere; got {v[idx]!r} at index {tuple(map(int, idx))}"
        )
