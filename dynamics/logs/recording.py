"""What one log file holds: one or more cases (healthy, cracked ...) on a shared time axis, their views
and the description of the run; checked once, before any file is created, then handed to the writers.

A case is a time history (``t`` in s, SI signals, metadata, optionally the stiffness table and the
diagnostic views of :mod:`dynamics.logs.views`). Several cases in one recording must share the time
axis exactly (they are simulated with the same settings), so that they can be overlaid and
subtracted (ΔDTE = DTE of a case minus DTE of the first case).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dynamics.logs._common import (
    LogError,
    Section,
    check_case,
    check_metadata,
    check_signals,
    check_table,
    check_time,
    plan_views,
    split_zero_signals,
)
from dynamics.logs.units import DisplayUnit, display_unit, field_name
from dynamics.logs.views import CaseViews

__all__ = ["Channel", "CaseLog", "Recording", "make_case", "make_recording", "describe_run", "check_epoch"]


@dataclass(frozen=True)
class Channel:
    """One logged signal as stored: its name, SI unit, display unit and stored field name."""

    name: str
    si_unit: str
    display: DisplayUnit
    field: str
    label: str

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "field": self.field,
            "unit": self.si_unit,
            "display_unit": self.display.label,
            "scale": self.display.scale,
        }


@dataclass(frozen=True, eq=False)
class CaseLog:
    """A checked case: logged (non-zero) signals in SI, the omitted zero signals and the views."""

    name: str
    t: np.ndarray
    signals: dict[str, tuple[str, np.ndarray]]
    zero: dict[str, dict[str, str]]
    order: list[str]
    sections: tuple[Section, ...]
    channels: tuple[Channel, ...]
    metadata: dict[str, Any]
    table: Any = None
    views: CaseViews | None = None

    @property
    def v(self) -> CaseViews:
        """The views (for a case known to have them)."""
        if self.views is None:
            raise LogError(f"case {self.name!r} has no diagnostic views")
        return self.views

    def channel(self, name: str) -> Channel:
        for c in self.channels:
            if c.name == name:
                return c
        raise KeyError(name)

    def display_values(self, name: str) -> np.ndarray:
        """Values of a logged signal in its display unit (``scale * SI``)."""
        c = self.channel(name)
        v = self.signals[name][1]
        return v if c.display.scale == 1.0 else v * c.display.scale

    def display_block(self, i0: int, i1: int) -> dict[str, np.ndarray]:
        """The logged signals of the samples ``i0 <= i < i1`` in their display units, by field (what
        the writers send block by block instead of whole scaled copies)."""
        out = {}
        for c in self.channels:
            v = self.signals[c.name][1][i0:i1]
            out[c.field] = v if c.display.scale == 1.0 else v * c.display.scale
        return out


@dataclass(frozen=True, eq=False)
class Recording:
    """Cases sharing one time axis, the run description (key, text) lines and the start epoch, ns."""

    cases: tuple[CaseLog, ...]
    description: tuple[tuple[str, str], ...] = ()
    start_epoch_ns: int = 0
    title: str = "itvms run"
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def t(self) -> np.ndarray:
        return self.cases[0].t

    @property
    def reference(self) -> CaseLog:
        """The first case: the one ΔDTE subtracts (the healthy pair when it is given)."""
        return self.cases[0]


def check_epoch(start_epoch_ns: Any) -> int:
    """Check a start epoch (ns since 1970, int in [0, 2**62)); ``None`` = now.

    Parameters
    ----------
    start_epoch_ns : int or None
        Start of the record, ns since 1970 (None: now).

    Returns
    -------
    int
        The epoch, ns.
    """
    if start_epoch_ns is None:
        return time.time_ns()
    if isinstance(start_epoch_ns, bool) or not isinstance(start_epoch_ns, int | np.integer):
        raise LogError(f"start_epoch_ns must be an int in [0, 2**62) ns since 1970; got {start_epoch_ns!r}")
    if not 0 <= int(start_epoch_ns) < 1 << 62:
        raise LogError(f"start_epoch_ns must be an int in [0, 2**62) ns since 1970; got {start_epoch_ns!r}")
    return int(start_epoch_ns)


def _channels(sections: tuple[Section, ...], units: Mapping[str, str]) -> tuple[Channel, ...]:
    out: list[Channel] = []
    seen: dict[str, str] = {}
    labels = {s.name: s.label for sec in sections for v in sec.views for s in v.series}
    for name, unit in units.items():
        d = display_unit(unit)
        fld = field_name(name, d)
        if fld in seen or fld == "t_s":
            raise LogError(
                f"signals {seen.get(fld, 't')!r} and {name!r} map to one stored field {fld!r} (lower case "
                "with the unit suffix, a ROS 2 field name); rename one"
            )
        seen[fld] = name
        out.append(Channel(name, unit, d, fld, labels.get(name, name)))
    return tuple(out)


def make_case(
    name: str | None,
    t: Any,
    signals: Any,
    metadata: Any = None,
    *,
    table: Any = None,
    groups: Mapping[str, Any] | None = None,
    views: CaseViews | None = None,
    drop_zero: bool = True,
) -> CaseLog:
    """Check one case (see ``docs/model/logs.md``, input rules) and plan its views.

    Parameters
    ----------
    name : str or None
        Case name (topic prefix / entity root), e.g. ``"cracked"``; ``None``: ``metadata["case"]`` or
        ``"sim"``.
    t, signals, metadata, table, groups, drop_zero
        As for :func:`dynamics.logs.write_mcap`.
    views : CaseViews, optional
        Diagnostic views (:func:`dynamics.logs.views.case_views`).

    Returns
    -------
    CaseLog
    """
    t_arr = check_time(t)
    sig = check_signals(signals, t_arr.size)
    meta = check_metadata(metadata)
    case = check_case(name, meta)
    if table is not None:
        check_table(table, ("angle_rad", "k", "content_hash"))
    logged, zero = split_zero_signals(sig) if drop_zero else (sig, {})
    units = {k: u for k, (u, _) in logged.items()}
    sections = plan_views(units, groups, omitted=zero)
    return CaseLog(
        name=case,
        t=t_arr,
        signals=logged,
        zero=zero,
        order=list(sig),
        sections=sections,
        channels=_channels(sections, units),
        metadata=meta,
        table=table,
        views=views,
    )


def make_recording(
    cases: Sequence[CaseLog],
    *,
    description: Sequence[tuple[str, str]] = (),
    start_epoch_ns: int | None = 0,
    title: str = "itvms run",
) -> Recording:
    """Check that the cases can share one file: distinct names, one time axis.

    Parameters
    ----------
    cases : sequence of CaseLog
        From :func:`make_case`; the first is the reference of ΔDTE.
    description : sequence of (str, str)
        Lines of the run description (key, text), shown in the case panel of both viewers.
    start_epoch_ns : int or None
        Log time of ``t = 0``, ns since 1970 (``None``: now).
    title : str
        Recording name.

    Returns
    -------
    Recording
    """
    if not cases:
        raise LogError("cases must hold at least one case; got none")
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise LogError(f"case names must be distinct; got {names}")
    t0 = cases[0].t
    for c in cases[1:]:
        if c.t.shape != t0.shape or not np.array_equal(c.t, t0):
            raise LogError(
                f"case {c.name!r} must share the time axis of {cases[0].name!r} (same duration and rate) to be "
                f"logged in one file; got {c.t.size} samples against {t0.size}"
            )
    lines = tuple((str(k), str(v)) for k, v in description)
    return Recording(tuple(cases), lines, check_epoch(start_epoch_ns), str(title))


def _flat(record: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in record.items():
        if isinstance(v, Mapping):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


#: config keys always named in the description (which crack, load and speed)
CASE_KEYS = (
    "crack.type",
    "crack.depth_pct",
    "crack.angle_deg",
    "crack.tooth",
    "operating.torque_Nm",
    "operating.speed_rpm",
)


def describe_run(
    config: Mapping[str, Any] | None = None,
    baseline: Mapping[str, Any] | None = None,
    *,
    version: str = "",
    measurement: str = "",
    extra: Sequence[tuple[str, str]] = (),
) -> list[tuple[str, str]]:
    """Lines (key, text) describing a run: the case keys, the keys differing from the baseline, the
    package version and the measurement chain.

    Parameters
    ----------
    config, baseline : dict, optional
        Configuration records ``{section: {key: value}}`` (config units) of the run and of the built-in
        baseline.
    version : str
        Package version.
    measurement : str
        How the vibration signal was obtained (signal, sensor, rate, noise, filter).
    extra : sequence of (str, str)
        Further lines, appended.

    Returns
    -------
    list of tuple of str
        The ``(key, text)`` lines.
    """
    lines: list[tuple[str, str]] = []
    flat = _flat(config or {})
    base = _flat(baseline or {})
    for key in CASE_KEYS:
        if key in flat:
            lines.append((key, f"{flat[key]!r}"))
    if config is not None and baseline is not None:
        diff = [k for k in flat if k not in base or base[k] != flat[k]]
        if diff:
            lines += [(k, f"{flat[k]!r} (baseline {base.get(k, 'absent')!r})") for k in diff]
        else:
            lines.append(("configuration", "the built-in baseline (no key differs)"))
    if version:
        lines.append(("itvms version", version))
    if measurement:
        lines.append(("measurement chain", measurement))
    lines += [(str(k), str(v)) for k, v in extra]
    return lines
