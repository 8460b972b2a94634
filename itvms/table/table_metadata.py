"""Typed metadata of a stiffness table (``docs/INTERFACES.md`` section 1).

A table file holds its metadata as one JSON object; :class:`TableMetadata` is that object typed: the
parts other packages compute with (the angle gear, the gear geometry, the operating point, the model
and the crack) are frozen dataclasses with SI fields named with their units; the parts that are only
copied into files (the configuration record, the regularisation report, an ensemble band) stay JSON
objects. :meth:`TableMetadata.to_dict` and :meth:`TableMetadata.from_dict` round-trip the JSON object
exactly (the content hash of a table is computed over it), keys this version does not know included.

>>> m = TableMetadata.from_dict({"angle_gear": "pinion", "mesh_period_rad": 0.3927})
>>> m.angle_gear, m.to_dict()["mesh_period_rad"]
('pinion', 0.3927)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

from itvms.errors import TableError

__all__ = [
    "TableGeometry",
    "OperatingRecord",
    "CrackRecord",
    "ModelRecord",
    "Discontinuity",
    "GridRecord",
    "TableMetadata",
]

R = TypeVar("R", bound="_Record")


@dataclass(frozen=True)
class _Record:
    """A JSON object with typed fields: ``None`` = key absent; unknown keys kept in ``extra``."""

    extra: dict = field(default_factory=dict, kw_only=True, repr=False, compare=True)

    @classmethod
    def from_dict(cls: type[R], data: Any, where: str) -> R:
        if not isinstance(data, Mapping):
            raise TableError(f"table metadata {where} must be a JSON object; got {data!r}")
        names = {f.name for f in dataclasses.fields(cls)} - {"extra"}
        known = {k: _typed(cls, k, v, f"{where}.{k}" if where else k) for k, v in data.items() if k in names}
        extra = {k: v for k, v in data.items() if k not in names}
        missing = [
            f.name
            for f in dataclasses.fields(cls)
            if f.name not in known
            and f.name != "extra"
            and f.default is dataclasses.MISSING
            and f.default_factory is dataclasses.MISSING
        ]
        if missing:
            raise TableError(f"table metadata {where} lacks {', '.join(missing)}")
        return cls(**known, extra=extra)

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            if f.name == "extra":
                continue
            v = getattr(self, f.name)
            if v is None:
                continue
            if isinstance(v, _Record):
                v = v.to_dict()
            elif isinstance(v, tuple):
                v = [x.to_dict() if isinstance(x, _Record) else x for x in v]
            out[f.name] = v
        out.update(self.extra)
        return out


_NESTED: dict[tuple[str, str], Any] = {}


def _typed(cls: type, name: str, value: Any, where: str) -> Any:
    """Check a JSON value against the annotation of ``cls.name`` (numbers, strings, booleans, records)."""
    nested = _NESTED.get((cls.__name__, name))
    if nested is not None:
        kind, rec = nested
        if kind == "list":
            if not isinstance(value, list):
                raise TableError(f"table metadata {where} must be a list; got {value!r}")
            return tuple(rec.from_dict(v, f"{where}[{i}]") for i, v in enumerate(value))
        return rec.from_dict(value, where)
    tp = str(next(f.type for f in dataclasses.fields(cls) if f.name == name)).replace(" ", "")
    if tp.startswith("int") and not (isinstance(value, int) and not isinstance(value, bool)):
        raise TableError(f"table metadata {where} must be an integer; got {value!r}")
    if tp.startswith("float") and (
        isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value)
    ):
        raise TableError(f"table metadata {where} must be a finite number; got {value!r}")
    if tp.startswith("str") and not isinstance(value, str):
        raise TableError(f"table metadata {where} must be a string; got {value!r}")
    if tp.startswith("bool") and not isinstance(value, bool):
        raise TableError(f"table metadata {where} must be true or false; got {value!r}")
    if tp.startswith("dict") and not isinstance(value, dict):
        raise TableError(f"table metadata {where} must be a JSON object; got {value!r}")
    return value


@dataclass(frozen=True)
class TableGeometry(_Record):
    """The gear pair a table was computed for, SI (m, rad, Pa, kg/m^3); index 1 = pinion.

    The dynamics model reads the tooth counts, radii, face width and material; the rest documents
    the pair (``itvms.geometry.GearPair.summary``).
    """

    z1: int
    z2: int
    face_width_m: float
    base_radius1_m: float
    base_radius2_m: float
    pitch_radius1_m: float
    pitch_radius2_m: float
    bore_radius1_m: float
    bore_radius2_m: float
    youngs_modulus_Pa: float
    poisson_ratio: float
    density_kg_m3: float
    module_m: float | None = None
    pressure_angle_rad: float | None = None
    operating_pressure_angle_rad: float | None = None
    x1: float | None = None
    x2: float | None = None
    tip_radius1_m: float | None = None
    tip_radius2_m: float | None = None
    root_radius1_m: float | None = None
    root_radius2_m: float | None = None
    form_radius1_m: float | None = None
    form_radius2_m: float | None = None
    sap_radius1_m: float | None = None
    sap_radius2_m: float | None = None
    center_distance_m: float | None = None
    base_pitch_m: float | None = None
    contact_ratio: float | None = None
    undercut1: bool | None = None
    undercut2: bool | None = None


@dataclass(frozen=True)
class OperatingRecord(_Record):
    """The operating point a table was computed at, in the units of the config keys
    ``operating.torque_Nm`` (N m on the pinion) and ``operating.speed_rpm`` (pinion, rpm)."""

    torque_Nm: float | None = None
    speed_rpm: float | None = None


@dataclass(frozen=True)
class CrackRecord(_Record):
    """The crack of the table, in the units of the ``[crack]`` keys (``crack.depth_pct`` ...)."""

    type: str
    depth_pct: float | None = None
    angle_deg: float | None = None
    location_pct: float | None = None
    path: str | None = None
    gear: str | None = None
    tooth: int | None = None


@dataclass(frozen=True)
class ModelRecord(_Record):
    """Which stiffness model made the table (the ``[model]`` keys) and its crack."""

    label: str | None = None
    lubrication: bool | None = None
    roughness: bool | None = None
    contact: str | None = None
    crack: CrackRecord | None = None
    synthetic: bool | None = None


@dataclass(frozen=True)
class Discontinuity(_Record):
    """A jump of ``k_raw`` at ``angle_rad`` (rad, angle gear): ``kind`` surface_crack or
    contact_transition; ``blended`` = replaced by the C1 blend of the regularisation."""

    angle_rad: float
    kind: str
    blended: bool | None = None


@dataclass(frozen=True)
class GridRecord(_Record):
    """The angle grid: ``n_angles`` samples, refined ``oversample`` times from ``source_n_angles``."""

    n_angles: int
    source_n_angles: int
    oversample: int


@dataclass(frozen=True)
class TableMetadata(_Record):
    """The metadata of a :class:`itvms.table.StiffnessTable`.

    Attributes
    ----------
    angle_gear : {"pinion", "wheel"}
        Gear whose rotation angle is the table's angle axis (the cracked gear).
    mesh_period_rad : float or None
        ``2 pi / z`` of the angle gear, rad.
    geometry, operating, model : records or None
        See :class:`TableGeometry`, :class:`OperatingRecord`, :class:`ModelRecord`.
    discontinuities, grid, regularisation : written by :func:`itvms.table.make_table`.
    config : dict or None
        The configuration the table was built from (config keys and units): a record, never read.
    ensemble : dict or None
        Mean and band of a W–M ensemble (:mod:`itvms.ensemble`).
    excitation : dict or None
        What the table's ``excitation_m`` array is (``unit`` "m", ``definition``, the tip relief it
        comes from, the mesh force); None: no excitation array (unmodified pair, e = 0).
    angle_zero : str or None
        What angle 0 is.
    format, format_version, itvms_version, content_hash : file identification.
    """

    angle_gear: str = "pinion"
    mesh_period_rad: float | None = None
    angle_zero: str | None = None
    geometry: TableGeometry | None = None
    operating: OperatingRecord | None = None
    model: ModelRecord | None = None
    config: dict | None = None
    ensemble: dict | None = None
    excitation: dict | None = None
    discontinuities: tuple[Discontinuity, ...] | None = None
    grid: GridRecord | None = None
    regularisation: dict | None = None
    format: str | None = None
    format_version: int | None = None
    itvms_version: str | None = None
    content_hash: str | None = None

    def __post_init__(self) -> None:
        if self.angle_gear not in ("pinion", "wheel"):
            raise TableError(
                f"table metadata angle_gear must be 'pinion' or 'wheel'; got {self.angle_gear!r}"
            )

    @classmethod
    def of(cls, data: Mapping[str, Any] | TableMetadata | None) -> TableMetadata:
        """``data`` as a :class:`TableMetadata` (a mapping is parsed; None = empty)."""
        if isinstance(data, TableMetadata):
            return data
        return cls.from_dict({} if data is None else data, "")

    @property
    def z_a(self) -> int | None:
        """Teeth of the angle gear (None without geometry)."""
        if self.geometry is None:
            return None
        return self.geometry.z1 if self.angle_gear == "pinion" else self.geometry.z2

    def replace(self, **changes: Any) -> TableMetadata:
        """A copy with some fields replaced."""
        return dataclasses.replace(self, **changes)


_NESTED.update(
    {
        ("TableMetadata", "geometry"): ("one", TableGeometry),
        ("TableMetadata", "operating"): ("one", OperatingRecord),
        ("TableMetadata", "model"): ("one", ModelRecord),
        ("TableMetadata", "grid"): ("one", GridRecord),
        ("TableMetadata", "discontinuities"): ("list", Discontinuity),
        ("ModelRecord", "crack"): ("one", CrackRecord),
    }
)
