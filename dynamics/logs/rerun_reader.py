"""Reading rerun logs back (``rerun.chunk.RrdReader``), refusing files that are not whole.

A file is read only when all of these hold, else :class:`LogError` says which failed:

* it has the rrd footer (written when the recording stream closes; a file cut short has none, and
  ``RrdReader`` warns "no footer"),
* it has the ``itvms`` property (format and version; no default is assumed) and the ``itvms_status``
  property ``complete`` (sent last, after every data chunk),
* every case holds as many samples as ``itvms_status`` says.

Format 3 stores float32 display-unit values: the reader returns ``float64(stored) / scale`` (SI), i.e.
the values rounded to float32 (relative 6e-8). Format-2 files (one ``Scalars`` entity per signal,
float64) are still read, exactly.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.logs._common import LogError, decoding, zero_series
from dynamics.logs.rerun_blueprint import SIGNALS_COMPONENT, TIMELINE
from dynamics.logs.rerun_writer import FORMAT_VERSION, STATUS_PROPERTY
from dynamics.logs.rrd_decode import decode

__all__ = ["read_rrd", "rrd_cases"]


def _last(rb, col: str) -> Any:
    v = rb.column(col).to_pylist()[-1]
    return v[0] if isinstance(v, list) else v


def _chunks(p: Path) -> list:
    from rerun.chunk import RrdReader

    if not p.is_file():
        raise LogError(f"path must be an existing .rrd file; got {str(p)!r}")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            chunks = list(RrdReader(str(p)).stream())
    except Exception as exc:
        raise LogError(f"{str(p)!r} is not a readable .rrd file (cut short or corrupt): {exc}") from None
    footer = [w for w in caught if "footer" in str(w.message).lower()]
    if footer:
        raise LogError(
            f"{str(p)!r} is incomplete: it has no rrd footer (its writer was killed or the file was cut "
            f"short; {footer[0].message}); rewrite it"
        )
    return chunks


def _properties(chunks: list) -> tuple[dict[str, Any], dict[str, Any]]:
    props: dict[str, Any] = {}
    status: dict[str, Any] = {}
    for ch in chunks:
        if ch.entity_path == "/__properties/itvms":
            rb = ch.to_record_batch()
            props.update(
                {c: _last(rb, c) for c in rb.schema.names if not c.startswith(("rerun.", "log_", "sim_time"))}
            )
        elif ch.entity_path == f"/__properties/{STATUS_PROPERTY}":
            rb = ch.to_record_batch()
            status.update({c: _last(rb, c) for c in rb.schema.names})
    return props, status


def _check(p: Path, props: dict[str, Any], status: dict[str, Any]) -> int:
    if "format_version" not in props:
        raise LogError(
            f"{str(p)!r} has no 'itvms' property with a format_version: not an itvms log, or cut short"
        )
    version = int(props["format_version"])
    if version > FORMAT_VERSION:
        raise LogError(f"format_version must be <= {FORMAT_VERSION}; got {version} in {str(p)!r}")
    if status.get("status") != "complete":
        raise LogError(
            f"{str(p)!r} is incomplete: it has no '{STATUS_PROPERTY}' completion record (its writer was "
            "killed or the file was cut short); rewrite it"
        )
    return version


def rrd_cases(path: str | os.PathLike) -> list[str]:
    """Case names of a (complete) format-3 ``.rrd`` log, in order (decoded in a child process,
    :mod:`dynamics.logs.rrd_decode`).

    Parameters
    ----------
    path : path
        The ``.rrd`` file.

    Returns
    -------
    list of str
        The case names.
    """
    return decode("_rrd_cases_here", path)


@decoding(".rrd")
def _rrd_cases_here(path: str | os.PathLike) -> list[str]:
    """:func:`rrd_cases` in this process (a damaged chunk can abort it: rerun-sdk 0.41)."""
    p = Path(path)
    chunks = _chunks(p)
    props, status = _properties(chunks)
    if _check(p, props, status) < 3:
        return [str(props.get("case", "sim"))]
    return list(json.loads(props["cases"]))


def read_rrd(
    path: str | os.PathLike, *, case: str | None = None
) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]], dict[str, Any]]:
    """Read a time history written by :func:`~dynamics.logs.write_rrd` back (see the module docstring).

    The file is decoded in a child process (:mod:`dynamics.logs.rrd_decode`): a chunk that makes
    rerun-sdk's decoder abort ends in a :class:`LogError` naming the file, not in a crash.

    Parameters
    ----------
    path : str or Path
        ``.rrd`` file.
    case : str, optional
        Case to read; needed only when the file holds several.

    Returns
    -------
    t : numpy.ndarray
        (n,) simulated time, s (integer ns times 1e-9).
    signals : dict[str, tuple[str, numpy.ndarray]]
        name -> (SI unit, (n,) float64 values) in the written order; zero signals restored.
    metadata : dict
        The run metadata of the case.

    Raises
    ------
    LogError
        Not a whole itvms ``.rrd`` log, or corrupt (including a decoder abort).
    """
    return decode("_read_rrd_here", path, case=case)


@decoding(".rrd")
def _read_rrd_here(
    path: str | os.PathLike, *, case: str | None = None
) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]], dict[str, Any]]:
    """:func:`read_rrd` in this process (a damaged chunk can abort it: rerun-sdk 0.41)."""
    p = Path(path)
    chunks = _chunks(p)
    props, status = _properties(chunks)
    version = _check(p, props, status)
    if version < 3:
        return _read_v2(p, chunks, props)
    cases = json.loads(props["cases"])
    if case is None:
        if len(cases) != 1:
            raise LogError(f"{str(p)!r} holds the cases {list(cases)}; pass case=...")
        case = next(iter(cases))
    if case not in cases:
        raise LogError(f"case must be one of {list(cases)} in {str(p)!r}; got {case!r}")
    spec = cases[case]
    times, cols = [], []
    for ch in chunks:
        if ch.entity_path != f"/{case}/signals" or ch.is_static:
            continue
        rb = ch.to_record_batch()
        if SIGNALS_COMPONENT not in rb.schema.names:
            continue
        times.append(rb.column(TIMELINE).cast("int64").to_numpy())
        cols.append(rb.column(SIGNALS_COMPONENT).flatten())
    n_expected = int(status.get("n_samples", -1))
    if not times:
        raise LogError(f"{str(p)!r} holds no samples of case {case!r}")
    ns = np.concatenate(times)
    order = np.argsort(ns, kind="stable")
    if ns.size != n_expected:
        raise LogError(
            f"{str(p)!r} is incomplete: case {case!r} holds {ns.size} samples, its status says {n_expected}"
        )
    out: dict[str, tuple[str, np.ndarray]] = {}
    for f in spec["fields"]:
        v = np.concatenate([c.field(f["field"]).to_numpy(zero_copy_only=False) for c in cols]).astype(
            np.float64
        )[order]
        scale = float(f["scale"])
        out[f["name"]] = (f["unit"], v if scale == 1.0 else v / scale)
    t = ns[order] * 1e-9
    for name, z in spec["zero_signals"].items():
        out[name] = zero_series(z, t.size)
    names = [n for n in spec["order"] if n in out]
    return t, {n: out[n] for n in names}, spec["metadata"]


def _read_v2(
    p: Path, chunks: list, props: dict[str, Any]
) -> tuple[np.ndarray, dict[str, tuple[str, np.ndarray]], dict[str, Any]]:
    """Format 2: ``/signals/<name>`` Scalars entities (float64), units in static ``AnyValues``."""
    import pyarrow as pa  # type: ignore[import-untyped]

    fields = json.loads(props.get("fields", "[]"))
    zero = json.loads(props.get("zero_signals", "{}"))
    metadata = json.loads(props.get("metadata", "{}"))
    times: dict[str, list[np.ndarray]] = {}
    values: dict[str, list[np.ndarray]] = {}
    units: dict[str, str] = {}
    for ch in chunks:
        ent = ch.entity_path
        if not ent.startswith("/signals/"):
            continue
        name = ent[len("/signals/") :]
        rb = ch.to_record_batch()
        if ch.is_static:
            if "unit" in rb.schema.names:
                units[name] = _last(rb, "unit")
            continue
        if "Scalars:scalars" in rb.schema.names and TIMELINE in rb.schema.names:
            times.setdefault(name, []).append(rb.column(TIMELINE).cast(pa.int64()).to_numpy())
            values.setdefault(name, []).append(
                rb.column("Scalars:scalars").flatten().to_numpy(zero_copy_only=False)
            )
    if not values:
        raise LogError(f"{str(p)!r} holds no /signals/* series on timeline {TIMELINE!r}")
    t_ns = None
    out: dict[str, tuple[str, np.ndarray]] = {}
    for name in values:
        ns = np.concatenate(times[name])
        o = np.argsort(ns, kind="stable")
        if t_ns is None:
            t_ns = ns[o]
        out[name] = (units.get(name, ""), np.concatenate(values[name])[o].astype(np.float64))
    assert t_ns is not None
    for name, spec in zero.items():
        out[name] = zero_series(spec, t_ns.size)
    order = [n for n in fields if n in out] + [n for n in out if n not in fields]
    return t_ns * 1e-9, {n: out[n] for n in order}, metadata
