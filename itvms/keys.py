"""Declaration of the configuration keys: each key once, with its unit, valid range and meaning.

A configuration section is a frozen dataclass whose fields are declared with :func:`key`. The field
metadata holds a :class:`Key`; from it follow the validation of a value (:meth:`Key.check`), its
conversion to SI (:meth:`Key.to_si`), the name of the quantity in SI objects (:attr:`Key.si_name`),
whether it changes the stiffness table (:attr:`Key.table`), the documentation table of the keys
(:func:`markdown_table`), the units of sweep columns and the units and ranges of FMU variables.

Names carry their units (README, "Keys carry their units"): a key ``section.stem_unit`` holds a value
in ``unit``; the SI object of its consumer names the same quantity ``stem_<SI unit>``
(``dynamics.backlash_um`` -> ``backlash_m``); dimensionless keys have no suffix.

>>> from itvms.keys import UNITS
>>> UNITS["um"].si, UNITS["um"].scale
('m', 1e-06)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from itvms.errors import ConfigError

__all__ = [
    "Unit",
    "UNITS",
    "TABLE_ALWAYS",
    "TABLE_NEVER",
    "TABLE_LUBRICATED",
    "Key",
    "key",
    "section_keys",
    "markdown_table",
]


@dataclass(frozen=True)
class Unit:
    """A unit of the configuration.

    Attributes
    ----------
    suffix : str
        How a key name ends in this unit (``"mm"``: ``module_mm``); ``""`` = no suffix.
    si : str
        The SI unit of the same quantity, in the spelling of :data:`fmu.variables.UNITS` (``"m"``,
        ``"rad/s"``, ``"1"`` = dimensionless).
    scale : float
        ``value_SI = scale * value``.
    si_suffix : str
        How the SI name of the quantity ends (``"m"``: ``backlash_m``); ``""`` = no suffix.
    label : str
        The unit as printed in documents (``"µm"``, ``"N·m"``).
    divisor : float
        For decimal units, ``value_SI = value / divisor`` (exactly rounded, ``4.5 mm -> 0.0045 m``);
        0 = multiply by ``scale``.
    """

    suffix: str
    si: str
    scale: float
    si_suffix: str
    label: str
    divisor: float = 0.0

    def si_value(self, value: float) -> float:
        """``value`` in this unit converted to SI."""
        return value / self.divisor if self.divisor else value * self.scale


#: config units by symbol: the README's suffix convention (SI symbols without spaces or operators)
UNITS: dict[str, Unit] = {
    "1": Unit("", "1", 1.0, "", "—"),
    "": Unit("", "", 1.0, "", ""),
    "mm": Unit("mm", "m", 1e-3, "m", "mm", 1e3),
    "um": Unit("um", "m", 1e-6, "m", "µm", 1e6),
    "m": Unit("m", "m", 1.0, "m", "m"),
    "deg": Unit("deg", "rad", math.pi / 180.0, "rad", "deg"),
    "pct": Unit("pct", "1", 1e-2, "", "%", 1e2),
    "GPa": Unit("GPa", "Pa", 1e9, "Pa", "GPa"),
    "Pa": Unit("Pa", "Pa", 1.0, "Pa", "Pa"),
    "Pas": Unit("Pas", "Pa.s", 1.0, "Pas", "Pa·s"),
    "Nm": Unit("Nm", "N.m", 1.0, "Nm", "N·m"),
    "N": Unit("N", "N", 1.0, "N", "N"),
    "rpm": Unit("rpm", "rad/s", 2.0 * math.pi / 60.0, "rad_s", "rpm"),
    "s": Unit("s", "s", 1.0, "s", "s"),
    "hz": Unit("hz", "Hz", 1.0, "hz", "Hz"),
    "dB": Unit("dB", "1", 1.0, "dB", "dB"),
    "N_m": Unit("N_m", "N/m", 1.0, "N_m", "N/m"),
    "N_s_m": Unit("N_s_m", "N.s/m", 1.0, "N_s_m", "N·s/m"),
    "Nm_rad": Unit("Nm_rad", "N.m/rad", 1.0, "Nm_rad", "N·m/rad"),
    "kgm2": Unit("kgm2", "kg.m2", 1.0, "kgm2", "kg·m²"),
    "kg_m3": Unit("kg_m3", "kg/m3", 1.0, "kg_m3", "kg/m³"),
    "mm_s": Unit("mm_s", "m/s", 1e-3, "m_s", "mm/s"),
    "m_s2": Unit("m_s2", "m/s2", 1.0, "m_s2", "m/s²"),
    "m_s2_rtHz": Unit("m_s2_rtHz", "m/s2/Hz0.5", 1.0, "m_s2_rtHz", "(m/s²)/√Hz"),
}

#: :attr:`Key.table` values: the key changes the stiffness table always / never / only when
#: ``model.lubrication = true`` (it enters the lubricated contact: speed, lubricant, EHL, surface)
TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED = "always", "never", "lubricated"
_TABLE = (TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED)
_TYPES = ("float", "int", "bool", "str", "float?", "floats")


@dataclass(frozen=True)
class Key:
    """One configuration key (the declaration behind a section field).

    Attributes
    ----------
    section, field : str
        ``[section]`` and field name; :attr:`name` is ``"section.field"``.
    type : {"float", "int", "bool", "str", "float?", "floats"}
        Value type (``"float?"``: a number or absent; ``"floats"``: a list of numbers).
    default : object
        Built-in value (config units).
    unit : str
        Config unit, a key of :data:`UNITS` (``"1"`` dimensionless, ``""`` for strings and booleans).
    doc : str
        Meaning, one line.
    table : {"always", "never", "lubricated"}
        Whether the key changes the stiffness table (:data:`TABLE_ALWAYS` ...).
    lo, hi : float or None
        Valid range (config units; None = unbounded); ``lo_open``/``hi_open`` exclude the bound.
    choices : tuple of str or None
        Valid values of a string key.
    stem_unit : bool
        The name ends in ``_<unit suffix>`` (False only for ``surface.G``, read in the unit of
        ``surface.L_mm``).
    """

    section: str
    field: str
    type: str
    default: Any
    unit: str
    doc: str
    table: str
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] | None = None
    stem_unit: bool = True

    @property
    def name(self) -> str:
        """``"section.field"``, the key as written in ``--set`` and in every record."""
        return f"{self.section}.{self.field}"

    @property
    def stem(self) -> str:
        """The field name without its unit suffix (``backlash_um`` -> ``backlash``)."""
        suffix = UNITS[self.unit].suffix
        if self.stem_unit and suffix and self.field.endswith("_" + suffix):
            return self.field[: -len(suffix) - 1]
        return self.field

    @property
    def si_unit(self) -> str:
        """SI unit of the quantity (``"m"``, ``"rad/s"``, ``"1"``, ``""`` for strings/booleans)."""
        return UNITS[self.unit].si

    @property
    def si_name(self) -> str:
        """Name of the quantity in SI objects: :attr:`stem` plus the SI unit suffix."""
        if not self.stem_unit:
            return self.field
        s = UNITS[self.unit].si_suffix
        return f"{self.stem}_{s}" if s else self.stem

    def range_text(self) -> str:
        """The valid range as printed in errors and documents, e.g. ``"(0.0, 1000000.0]"``."""
        if self.choices is not None:
            return "one of " + ", ".join(map(repr, self.choices))
        if self.type in ("bool", "str"):
            return "true or false" if self.type == "bool" else "a string"
        lo = "-inf" if self.lo is None else repr(self.lo)
        hi = "inf" if self.hi is None else repr(self.hi)
        return f"{'(' if self.lo_open or self.lo is None else '['}{lo}, {hi}{')' if self.hi_open or self.hi is None else ']'}"

    def si_range_text(self) -> str:
        """The valid range in SI units (``"[0.0, 0.01]"`` for ``dynamics.backlash_um``)."""
        scale = UNITS[self.unit].scale
        if scale == 1.0 or self.choices is not None or self.type in ("bool", "str"):
            return self.range_text()
        lo = "-inf" if self.lo is None else repr(self.lo * scale)
        hi = "inf" if self.hi is None else repr(self.hi * scale)
        return f"{'(' if self.lo_open or self.lo is None else '['}{lo}, {hi}{')' if self.hi_open or self.hi is None else ']'}"

    def contains_si(self, value: float) -> bool:
        """True if the number ``value`` in SI units lies in the declared range."""
        return self.contains(float(value) / UNITS[self.unit].scale)

    def contains(self, value: float) -> bool:
        """True if the number ``value`` (config units) is finite and in the range."""
        # integers compare exactly (a float would round 2**63 - 1 up past its own bound)
        v = value if isinstance(value, int) and not isinstance(value, bool) else float(value)
        if not math.isfinite(v):
            return False
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        return not (self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)))

    def check(self, value: Any) -> None:
        """Raise :class:`~itvms.errors.ConfigError` naming the key, its range and ``value`` if the
        (already coerced) value is outside the declaration."""
        if self.choices is not None:
            if value not in self.choices:
                raise ConfigError(f"{self.name} must be {self.range_text()}; got {value!r}")
            return
        if self.type in ("bool", "str") or value is None:
            return
        values = value if self.type == "floats" else (value,)
        for i, v in enumerate(values):
            if not self.contains(v):
                where = f"{self.name}[{i}]" if self.type == "floats" else self.name
                raise ConfigError(f"{where} must be in {self.range_text()}; got {v!r}")

    def to_si(self, value: Any) -> Any:
        """``value`` (config units) in SI (:attr:`si_unit`); strings, booleans and None unchanged."""
        if value is None or self.type in ("bool", "str"):
            return value
        u = UNITS[self.unit]
        if self.type == "floats":
            return tuple(u.si_value(float(v)) for v in value)
        if self.type == "int":
            return int(value)
        return u.si_value(float(value))


def key(
    default: Any,
    *,
    unit: str,
    doc: str,
    table: str,
    within: str | None = None,
    choices: tuple[str, ...] | None = None,
    stem_unit: bool = True,
) -> Any:
    """A dataclass field declaring one configuration key (see :class:`Key` for the arguments).

    The section and field name and the type are filled in by :func:`section_keys` from the
    dataclass the field belongs to.

    Parameters
    ----------
    default : Any
        Default value (config units).
    unit : str
        Unit of the value in the config.
    doc : str
        Meaning.
    table : str
        Whether the key changes the stiffness table.
    within : str, optional
        Valid range (config units) in interval notation, as :meth:`Key.range_text` prints it:
        ``"[0.0, 1e4]"`` closed, ``"(0.0, 1e4]"`` open at 0, ``"[0, inf)"`` unbounded above; a bound
        written as an integer is an ``int``. None = unbounded.
    choices : tuple of str, optional
        The allowed values of a string key.
    stem_unit : bool
        Whether the SI name carries the unit.

    Returns
    -------
    dataclasses.Field
        The field, its :class:`Key` in the metadata.
    """
    if unit not in UNITS:
        raise ValueError(f"unknown config unit {unit!r}; known: {', '.join(UNITS)}")
    if table not in _TABLE:
        raise ValueError(f"table must be one of {_TABLE}; got {table!r}")
    spec = dict(
        default=default,
        unit=unit,
        doc=doc,
        table=table,
        **_interval(within),
        choices=choices,
        stem_unit=stem_unit,
    )
    if isinstance(default, list | tuple):
        return dataclasses.field(default_factory=lambda: tuple(default), metadata={"key": spec})
    return dataclasses.field(default=default, metadata={"key": spec})


def _interval(text: str | None) -> dict[str, Any]:
    """``lo``, ``hi``, ``lo_open``, ``hi_open`` of an interval ``"[lo, hi]"`` / ``"(lo, hi]"`` ... (:func:`key`)."""
    if text is None:
        return {}
    inner = text[1:-1].split(",")
    if len(inner) != 2 or text[0] not in "[(" or text[-1] not in "])":
        raise ValueError(f"a range is written [lo, hi], (lo, hi], [lo, hi) or (lo, hi); got {text!r}")

    def bound(word: str, infinite: str) -> float | None:
        word = word.strip()
        if word == infinite:
            return None
        try:
            return int(word)
        except ValueError:
            return float(word)

    lo, hi = bound(inner[0], "-inf"), bound(inner[1], "inf")
    return dict(
        lo=lo, hi=hi, lo_open=text[0] == "(" and lo is not None, hi_open=text[-1] == ")" and hi is not None
    )


def _type_of(f: dataclasses.Field) -> str:
    tp = f.type if isinstance(f.type, str) else getattr(f.type, "__name__", str(f.type))
    tp = tp.replace(" ", "")
    out = {"float|None": "float?", "tuple[float,...]": "floats"}.get(tp, tp)
    if out not in _TYPES:
        raise TypeError(f"config field {f.name}: unsupported type {tp}")
    return out


def section_keys(section: str, cls: type) -> Iterator[Key]:
    """The :class:`Key` of every field of the section dataclass ``cls`` named ``section``.

    Parameters
    ----------
    section : str
        Section name.
    cls : type
        The section dataclass.

    Yields
    ------
    Key
        One per field.
    """
    for f in dataclasses.fields(cls):
        spec = f.metadata.get("key")
        if spec is None:
            raise TypeError(f"config field {section}.{f.name} is not declared with itvms.keys.key()")
        yield Key(section=section, field=f.name, type=_type_of(f), **spec)


def markdown_table(keys: Iterator[Key] | list[Key]) -> str:
    """The documentation table of ``keys``: key, default, unit, valid range, table, meaning.

    Parameters
    ----------
    keys : iterable of Key
        The keys.

    Returns
    -------
    str
        The Markdown table.
    """
    rows = [
        "| key | default | unit | valid range | changes the table | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for k in keys:
        d = k.default
        default = "—" if d is None else (repr(list(d)) if isinstance(d, tuple) else repr(d))
        unit = UNITS[k.unit].label
        default = default.replace("'", '"').replace("True", "true").replace("False", "false")
        rows.append(
            f"| `{k.name}` | {default} | {unit} | {k.range_text()} | {k.table} | {k.doc.replace('|', '/')} |"
        )
    return "\n".join(rows) + "\n"
