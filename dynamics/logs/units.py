"""Display units of the logs: values are stored in the unit a reader of the plot expects (µm, kN, N/µm ...).

The package computes in SI (``docs/model/dynamics.md`` section 8); a DTE of 2e-5 m plotted on a metre
axis shows as a flat line at 0. The log writers therefore scale every signal once, at the edge, to a
display unit chosen by its SI unit (:data:`DISPLAY_UNITS`), name the stored field after the signal and
that unit (the README unit-suffix convention, lower-cased because ROS 2 field names must match
``[a-z][a-z0-9_]*`` without ``__`` or a trailing ``_``: ``dte_um``, ``mesh_force_kn``, ``ay1_m_s2``)
and record the scale, so that the readers return SI values again (``stored / scale``, within one
rounding of the float64 product).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

__all__ = ["DisplayUnit", "DISPLAY_UNITS", "display_unit", "field_name"]


@dataclass(frozen=True)
class DisplayUnit:
    """How a quantity in an SI unit is shown.

    Attributes
    ----------
    si : str
        SI unit string of the signal (as the simulation reports it, e.g. ``"m"``).
    label : str
        Display unit for labels, e.g. ``"µm"``.
    scale : float
        ``display value = scale * SI value``.
    suffix : str
        Field-name suffix (README unit-suffix convention, ASCII), ``""`` for dimensionless.
    """

    si: str
    label: str
    scale: float
    suffix: str


#: SI unit -> display unit. Lengths of gear vibration are microns, mesh forces kilonewtons, mesh
#: stiffness N/µm (the unit of ISO 6336-1's c_gamma), angles degrees, speeds rpm.
DISPLAY_UNITS: dict[str, DisplayUnit] = {
    u.si: u
    for u in (
        DisplayUnit("m", "µm", 1e6, "um"),
        DisplayUnit("m/s", "mm/s", 1e3, "mm_s"),
        DisplayUnit("m/s^2", "m/s²", 1.0, "m_s2"),
        DisplayUnit("N", "kN", 1e-3, "kn"),
        DisplayUnit("N/m", "N/µm", 1e-6, "n_um"),
        DisplayUnit("N.m", "N·m", 1.0, "nm"),
        DisplayUnit("rad", "deg", 180.0 / math.pi, "deg"),
        DisplayUnit("rad/s", "rpm", 30.0 / math.pi, "rpm"),
        DisplayUnit("s", "s", 1.0, "s"),
        DisplayUnit("1", "1", 1.0, ""),
    )
}
_SAFE = re.compile(r"[^A-Za-z0-9]+")


def display_unit(si_unit: str) -> DisplayUnit:
    """The display unit of a signal in ``si_unit``; an unknown unit is shown as it is (scale 1).

    Parameters
    ----------
    si_unit : str
        Unit string of the signal, e.g. ``"m"``, ``"N/m"``, ``"V"``.

    Returns
    -------
    DisplayUnit
    """
    known = DISPLAY_UNITS.get(si_unit)
    if known is not None:
        return known
    suffix = _SAFE.sub("_", si_unit).strip("_").lower()
    return DisplayUnit(si_unit, si_unit or "1", 1.0, suffix)


def field_name(name: str, unit: DisplayUnit) -> str:
    """Stored field of a signal: ``<name>_<suffix>`` (``dte_um``), or the name when dimensionless.

    Lower case, runs of ``_`` collapsed, no leading/trailing ``_`` and a leading letter (``s_``
    prepended otherwise): a valid ROS 2 field name. Two signals may map to one field (``X`` and
    ``x``); the writers refuse that.

    Parameters
    ----------
    name : str
        Signal name.
    unit : DisplayUnit
        Its display unit.

    Returns
    -------
    str
        The field name.
    """
    raw = f"{name}_{unit.suffix}" if unit.suffix else name
    out = re.sub(r"_+", "_", raw.lower()).strip("_")
    return out if out[:1].isalpha() else f"s_{out}"


#: reference values of levels in dB (ISO 1683:2015, Table 1: acceleration 1 µm/s², velocity 1 nm/s,
#: displacement 1 pm, force 1 µN); another unit is referred to 1 of itself
DB_REFERENCES: dict[str, tuple[float, str]] = {
    "m/s^2": (1e-6, "1 µm/s²"),
    "m/s": (1e-9, "1 nm/s"),
    "m": (1e-12, "1 pm"),
    "N": (1e-6, "1 µN"),
}


def level_db(amplitude, si_unit: str):
    """Amplitudes (SI) as levels ``20 log10(A / A_ref)`` in dB and the label ``"dB re <A_ref>"``.

    ``A_ref`` from :data:`DB_REFERENCES` (ISO 1683:2015); amplitudes below 1e-6 of the largest (and
    zeros) are shown at that floor (-120 dB below the peak) instead of -inf.

    Parameters
    ----------
    amplitude : array_like
        Amplitudes, in ``si_unit``.
    si_unit : str
        Their SI unit.

    Returns
    -------
    tuple
        ``(levels, label)``: dB re A_ref and the label.
    """
    import numpy as np

    ref, text = DB_REFERENCES.get(si_unit, (1.0, f"1 {si_unit or '(unit)'}"))
    a = np.asarray(amplitude, dtype=np.float64)
    peak = float(np.max(a)) if a.size else 0.0
    floor = peak * 1e-6 if peak > 0 else ref
    return 20.0 * np.log10(np.maximum(a, floor) / ref), f"dB re {text}"
