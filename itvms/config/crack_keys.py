"""The keys of the crack: ``[crack]`` (declared with :func:`itvms.keys.key`; collected in
:data:`itvms.config.KEYS`).
"""

from __future__ import annotations

from dataclasses import dataclass

from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, key

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED


#: default crack start location by crack type, percent (paper section 3)
DEFAULT_CRACK_LOCATION_PCT = {"root": 25.0, "surface": 20.0, "none": 25.0}
#: values of ``crack.size``: the key that sets the crack size
CRACK_SIZE_KEYS = ("depth_pct", "depth_mm", "length_mm")
#: values of ``crack.depth_reference``: the thickness ``crack.depth_pct`` is a percentage of
CRACK_DEPTH_REFERENCES = ("half_thickness", "full_thickness")
#: values of ``crack.start``: where the crack starts
CRACK_STARTS = ("location", "base_circle")
#: largest crack.depth_pct per reference (the geometry refuses what leaves or cuts through the tooth)
CRACK_DEPTH_MAX_PCT = {"half_thickness": 200.0, "full_thickness": 100.0}


@dataclass(frozen=True)
class CrackConfig:
    """Crack on one tooth (paper sections 2.5 and 3).

    ``depth_pct``: penetration of the crack tip normal to the tooth centre line, in percent of the
    tooth half-thickness at the crack start (100 % = the tip reaches the centre line, more = past it;
    ``depth_reference = "full_thickness"``: of the whole thickness, 50 % = centre line).
    ``location_pct``: start point as a fraction of arc length along the fillet (root crack, 0 % = its
    junction C with the involute, 100 % = the root circle D) or along the involute (surface crack,
    0 % = involute start at the form circle, 100 % = tip). ``None`` (left out) selects the paper's
    default for the type (root 25 %, surface 20 %). ``angle_deg``: angle between the crack and the
    tooth centre line (90 deg = normal to it). ``size``, ``depth_reference``, ``depth_mm``,
    ``length_mm``, ``start``: the crack parametrisations of the literature (docs/model/geometry.md,
    "Crack parametrisations").
    """

    type: str = key("root", unit="", choices=("none", "root", "surface"), table=_A, doc="crack type")
    depth_pct: float = key(
        40.0,
        unit="pct",
        lo=0.0,
        hi=200.0,
        table=_A,
        doc="penetration normal to the tooth centre line, % of the crack.depth_reference thickness at the "
        "crack start (half-thickness: 100 = centre line, up to 200; full thickness: up to 100)",
    )
    angle_deg: float = key(
        45.0, unit="deg", lo=5.0, hi=90.0, table=_A, doc="angle between the crack and the tooth centre line"
    )
    location_pct: float | None = key(
        None,
        unit="pct",
        lo=0.0,
        hi=100.0,
        table=_A,
        doc="start point, % of the fillet (root) or involute (surface) arc length; left out = root 25, surface 20",
    )
    path: str = key("linear", unit="", choices=("linear", "parabolic"), table=_A, doc="crack path shape")
    gear: str = key(
        "pinion", unit="", choices=("pinion", "wheel"), table=_A, doc="gear that carries the crack"
    )
    tooth: int = key(
        0, unit="1", lo=0, hi=10_000, table=_A, doc="index of the cracked tooth (below the tooth count)"
    )
    # ---- crack parametrisations of the literature ---------------------------------------------
    size: str = key(
        "depth_pct",
        unit="",
        choices=CRACK_SIZE_KEYS,
        table=_A,
        doc="the key that sets the crack size: depth_pct (with depth_reference), depth_mm or length_mm",
    )
    depth_reference: str = key(
        "half_thickness",
        unit="",
        choices=CRACK_DEPTH_REFERENCES,
        table=_A,
        doc="what crack.depth_pct is a percentage of: the half-thickness y_E at the crack start or the "
        "full thickness 2 y_E",
    )
    depth_mm: float = key(
        0.0,
        unit="mm",
        lo=0.0,
        hi=100.0,
        table=_A,
        doc="crack depth as a length: penetration q sin(angle) normal to the centre line (crack.size = depth_mm)",
    )
    length_mm: float = key(
        0.0,
        unit="mm",
        lo=0.0,
        hi=200.0,
        table=_A,
        doc="crack length q along its path from the start point (crack.size = length_mm; Chaari et al. "
        "2009, Mohammed et al. 2013)",
    )
    start: str = key(
        "location",
        unit="",
        choices=CRACK_STARTS,
        table=_A,
        doc="crack start: location (crack.location_pct) or base_circle (root crack at the fillet point on "
        "the base circle, Tian 2004, Chaari et al. 2009)",
    )

    @property
    def location(self) -> float:
        """Crack start location as a fraction in [0, 1] (type default applied)."""
        pct = DEFAULT_CRACK_LOCATION_PCT[self.type] if self.location_pct is None else self.location_pct
        return pct / 100.0

    @property
    def size_value(self) -> float:
        """Value of the key that sets the crack size (``crack.size``), config units; 0 = no crack."""
        return float(getattr(self, self.size))

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        hi = CRACK_DEPTH_MAX_PCT[self.depth_reference]
        if self.depth_pct > hi:
            raise ConfigError(
                f"crack.depth_pct must be in [0.0, {hi!r}] (percent of the "
                f"{self.depth_reference.replace('_', '-')}, crack.depth_reference); got {self.depth_pct!r}"
            )
        for k in ("depth_mm", "length_mm"):
            if getattr(self, k) != 0.0 and self.size != k:
                raise ConfigError(
                    f"crack.{k} = {getattr(self, k)!r} is set but crack.size = {self.size!r} selects "
                    f"crack.{self.size}; set crack.size = {k!r} (or crack.{k} = 0)"
                )
        if self.start == "base_circle":
            if self.type == "surface":
                raise ConfigError(
                    "crack.start = 'base_circle' places a root crack; a surface crack starts on the involute "
                    "(crack.start = 'location'); got crack.type = 'surface'"
                )
            if self.location_pct is not None:
                raise ConfigError(
                    f"crack.location_pct = {self.location_pct!r} conflicts with crack.start = 'base_circle' "
                    "(the start point is the base-circle point); unset one of them"
                )
