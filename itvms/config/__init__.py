"""Run configuration: the declared keys (frozen dataclasses), TOML loading and ``--set`` overrides.

Every key is declared once, in its section's module (:mod:`~itvms.config.stiffness_keys` or
:mod:`~itvms.config.dynamics_keys`), with :func:`itvms.keys.key`: default, unit, valid
range, meaning and whether it changes the stiffness table. Validation, the key table of
``docs/CONFIG.md``, the units of sweep columns, the FMU variables' units and ranges and the
stiffness cache key are derived from that declaration (:data:`KEYS`).

Keys carry their units in their names (``module_mm``, ``torque_Nm`` ...); the conversion to SI
happens in :mod:`itvms.assembly` and nowhere else. The defaults are the paper's Table 1 gear pair
(Zhou et al., Machines 2026, 14, 759) plus the documented choices for what the paper leaves out
(basic rack, bore radii, crack angle ...), see ``docs/MODEL.md``; ``configs/baseline.toml`` holds
the same values (a test compares them).
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

from itvms.config.dynamics_keys import (
    DYNAMICS_ENGINES,
    DYNAMICS_METHODS,
    DYNAMICS_MODELS,
    SENSOR_SIGNALS,
    DynamicsConfig,
    SensorConfig,
    parse_speed_ramp,
)
from itvms.config.stiffness_keys import (
    ASPERITY_MODEL_NAMES,
    CONTACT_MODES,
    CRACK_DEPTH_MAX_PCT,
    CRACK_DEPTH_REFERENCES,
    CRACK_SIZE_KEYS,
    CRACK_STARTS,
    DEFAULT_CRACK_LOCATION_PCT,
    MODIFICATION_KINDS,
    MODIFICATION_LENGTH_KEYS,
    MODIFIED_GEARS,
    CrackConfig,
    EHLConfig,
    GearConfig,
    LubricantConfig,
    MaterialConfig,
    ModelConfig,
    ModificationConfig,
    OperatingConfig,
    RackConfig,
    SurfaceConfig,
    TableConfig,
)
from itvms.docstrings import fill
from itvms.errors import ConfigError
from itvms.keys import TABLE_LUBRICATED, TABLE_NEVER, Key, section_keys

__all__ = [
    "Config",
    "GearConfig",
    "RackConfig",
    "MaterialConfig",
    "OperatingConfig",
    "LubricantConfig",
    "SurfaceConfig",
    "CrackConfig",
    "EHLConfig",
    "ModelConfig",
    "TableConfig",
    "ModificationConfig",
    "DynamicsConfig",
    "SensorConfig",
    "SENSOR_SIGNALS",
    "KEYS",
    "CONTACT_MODES",
    "ASPERITY_MODEL_NAMES",
    "parse_speed_ramp",
    "load_config",
    "apply_dict",
    "apply_overrides",
    "config_to_dict",
    "validate_section",
    "table_config",
    "si_values",
    "DEFAULT_CRACK_LOCATION_PCT",
    "CRACK_SIZE_KEYS",
    "CRACK_DEPTH_REFERENCES",
    "CRACK_STARTS",
    "CRACK_DEPTH_MAX_PCT",
    "DYNAMICS_MODELS",
    "DYNAMICS_METHODS",
    "DYNAMICS_ENGINES",
    "MODIFICATION_KINDS",
    "MODIFIED_GEARS",
    "MODIFICATION_LENGTH_KEYS",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "cfg": """\
cfg : Config
    A validated configuration.""",
}


@dataclass(frozen=True)
class Config:
    """The whole run configuration. Build with :func:`load_config`; all values validated."""

    gear: GearConfig = field(default_factory=GearConfig)
    rack: RackConfig = field(default_factory=RackConfig)
    material: MaterialConfig = field(default_factory=MaterialConfig)
    operating: OperatingConfig = field(default_factory=OperatingConfig)
    lubricant: LubricantConfig = field(default_factory=LubricantConfig)
    surface: SurfaceConfig = field(default_factory=SurfaceConfig)
    crack: CrackConfig = field(default_factory=CrackConfig)
    ehl: EHLConfig = field(default_factory=EHLConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    table: TableConfig = field(default_factory=TableConfig)
    modification: ModificationConfig = field(default_factory=ModificationConfig)
    dynamics: DynamicsConfig = field(default_factory=DynamicsConfig)
    sensor: SensorConfig = field(default_factory=SensorConfig)

    def validate(self) -> Config:
        """Check every key against its declaration and the cross-key rules; return ``self``."""
        for f in fields(self):
            validate_section(f.name, getattr(self, f.name))
        if self.dynamics.model == "1dof" and self.sensor.signal not in ("auto", "dte_acceleration"):
            raise ConfigError(
                f"sensor.signal {self.sensor.signal!r} needs dynamics.model 6dof or 8dof; the 1dof model "
                "has dte_acceleration (or 'auto')"
            )
        z = self.gear.z1 if self.crack.gear == "pinion" else self.gear.z2
        if self.crack.type != "none" and not 0 <= self.crack.tooth < z:
            key = "gear.z1" if self.crack.gear == "pinion" else "gear.z2"
            raise ConfigError(
                f"crack.tooth must be in [0, {z - 1}] (the {self.crack.gear} has {key} = {z} teeth); "
                f"got {self.crack.tooth!r}"
            )
        return self

    def with_(self, **sections: Mapping[str, Any]) -> Config:
        """Return a copy with some keys replaced, e.g. ``cfg.with_(crack={"type": "none"})``."""
        return apply_dict(self, sections)


def _declared() -> dict[str, Key]:
    out: dict[str, Key] = {}
    for f in fields(Config):
        for k in section_keys(f.name, f.default_factory):  # type: ignore[arg-type]
            out[k.name] = k
    return out


#: every configuration key by name (``"section.field"``), in declaration order: the single source of
#: units, ranges, meanings and table relevance
KEYS: dict[str, Key] = _declared()


def validate_section(name: str, section: Any) -> None:
    """Check the values of one section (``name``: its ``[section]``) against :data:`KEYS`, then its
    ``cross_check`` (the rules between keys of the section), raising :class:`ConfigError`.

    Parameters
    ----------
    name : str
        Section name.
    section : Any
        The section dataclass (config units).
    """
    for f in fields(section):
        KEYS[f"{name}.{f.name}"].check(getattr(section, f.name))
    cross = getattr(section, "cross_check", None)
    if cross is not None:
        cross()


# ---------------------------------------------------------------------------------------------
# loading and overrides


def _coerce(k: Key, value: Any) -> Any:
    """Coerce a TOML or string value to the declared type of ``k``, or raise naming the key."""
    key, tp = k.name, k.type
    if isinstance(value, str) and tp != "str":
        value = _parse_scalar(value)
    if tp == "bool":
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{key} must be a boolean (true/false); got {value!r}")
    if tp == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise ConfigError(f"{key} must be an integer; got {value!r}")
        return value
    if tp in ("float", "float?"):
        if value is None and tp == "float?":
            return None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{key} must be a number; got {value!r}")
        return float(value)
    if tp == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{key} must be a string; got {value!r}")
        return value
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list | tuple) or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in value
    ):
        raise ConfigError(f"{key} must be a list of numbers; got {value!r}")
    return tuple(float(v) for v in value)


def _parse_scalar(text: str) -> Any:
    """Parse the value part of ``--set key=value`` as TOML (bare words become strings)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        if "," in text:
            return [_parse_scalar(t.strip()) for t in text.split(",") if t.strip()]
        return text


@fill(_DOC)
def apply_dict(cfg: Config, data: Mapping[str, Any], *, source: str = "") -> Config:
    """Return ``cfg`` with the nested mapping ``{section: {key: value}}`` applied and validated.

    Parameters
    ----------
    %(cfg)s
    data : mapping
        ``{section: {key: value}}`` in config units.
    source : str
        Where the values come from (named in errors).

    Returns
    -------
    apply_dict : Config
        The new, validated configuration.
    """
    where = f" (in {source})" if source else ""
    sections = {f.name: f for f in fields(Config)}
    new_sections: dict[str, Any] = {}
    for sname, sdata in data.items():
        if sname not in sections:
            raise ConfigError(f"unknown config section {sname!r}{where}; known: {', '.join(sections)}")
        if not isinstance(sdata, Mapping):
            raise ConfigError(f"config section {sname!r} must be a table{where}; got {sdata!r}")
        current = new_sections.get(sname, getattr(cfg, sname))
        kfields = [f.name for f in fields(current)]
        changes = {}
        for k, v in sdata.items():
            key = f"{sname}.{k}"
            if key not in KEYS:
                raise ConfigError(
                    f"unknown config key {key!r}{where}; known in [{sname}]: {', '.join(kfields)}"
                )
            changes[k] = _coerce(KEYS[key], v)
        new_sections[sname] = replace(current, **changes)
    return replace(cfg, **new_sections).validate()


@fill(_DOC)
def apply_overrides(cfg: Config, overrides: Iterable[str]) -> Config:
    """Apply ``section.key=value`` strings (the CLI's ``--set``).

    Parameters
    ----------
    %(cfg)s
    overrides : iterable of str
        ``section.key=value`` (config units).

    Returns
    -------
    apply_overrides : Config
        The new, validated configuration.
    """
    data: dict[str, dict[str, Any]] = {}
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"--set expects section.key=value; got {item!r}")
        key, _, value = item.partition("=")
        key = key.strip()
        if key.count(".") != 1:
            raise ConfigError(f"--set key must be section.key; got {key!r}")
        sname, k = key.split(".")
        data.setdefault(sname, {})[k] = value.strip()
    return apply_dict(cfg, data, source="--set")


def load_config(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Config:
    """Load the baseline defaults, then a TOML file (if given), then ``--set`` overrides.

    Parameters
    ----------
    path : path, optional
        A TOML file (None: the built-in baseline only).
    overrides : iterable of str
        ``section.key=value`` strings applied last.

    Returns
    -------
    load_config : Config
        The validated configuration (config units, e.g. mm, rpm, GPa).
    """
    cfg = Config()
    if path is not None:
        p = Path(path)
        if p.is_dir():
            raise ConfigError(f"--config expects a TOML file; got {str(p)!r}, which is a directory")
        try:
            data = tomllib.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"config file not found: {p}") from None
        except UnicodeDecodeError as exc:
            raise ConfigError(
                f"--config expects a UTF-8 TOML file; {p} is not UTF-8 (byte {exc.start}: {exc.reason})"
            ) from None
        except OSError as exc:
            raise ConfigError(f"--config: cannot read {p}: {exc.strerror or exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"config file {p} is not valid TOML: {exc}") from None
        cfg = apply_dict(cfg, data, source=str(p))
    return apply_overrides(cfg, overrides).validate()


@fill(_DOC)
def config_to_dict(cfg: Config) -> dict[str, dict[str, Any]]:
    """Plain nested dict (JSON/TOML friendly; ``None`` values dropped).

    Parameters
    ----------
    %(cfg)s

    Returns
    -------
    config_to_dict : dict
        ``{section: {key: value}}`` in config units.
    """
    out = {}
    for f in fields(cfg):
        sec = dataclasses.asdict(getattr(cfg, f.name))
        out[f.name] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sec.items() if v is not None}
    return out


@fill(_DOC)
def si_values(cfg: Config, section: str) -> MappingProxyType:
    """The values of one section in SI, by SI name (:attr:`itvms.keys.Key.si_name`): a read-only
    mapping, e.g. ``si_values(cfg, "dynamics")["backlash_m"]``.

    Parameters
    ----------
    %(cfg)s
    section : str
        Section name.

    Returns
    -------
    si_values : types.MappingProxyType
        ``{SI name: value}`` (SI units).
    """
    sec = getattr(cfg, section)
    out = {}
    for f in fields(sec):
        k = KEYS[f"{section}.{f.name}"]
        out[k.si_name] = k.to_si(getattr(sec, f.name))
    return MappingProxyType(out)


@fill(_DOC)
def table_config(cfg: Config) -> Config:
    """``cfg`` with every key that does not change the stiffness table set to its default.

    Derived from the declaration (:attr:`itvms.keys.Key.table` of :data:`KEYS`): keys marked
    ``never`` are reset; keys marked ``lubricated`` (they enter the oil film: the speed through the
    entrainment speed, ``[lubricant]``, ``[ehl]``, ``[surface]``) are reset when
    ``model.lubrication = false``. A crack of type ``none`` or of size 0 (``crack.size``) is the healthy tooth
    (``itvms.crack.build_crack`` returns None), so only its gear and tooth index remain. A modification
    of kind ``none`` or amount 0 is the unmodified tooth (all ``[modification]`` keys reset). Two
    configurations with the same :func:`table_config` build the same table.

    Parameters
    ----------
    %(cfg)s

    Returns
    -------
    table_config : Config
        The stiffness-relevant configuration (the table cache key).
    """
    reset = {TABLE_NEVER} | (set() if cfg.model.lubrication else {TABLE_LUBRICATED})
    changes: dict[str, Any] = {}
    for f in fields(cfg):
        section = getattr(cfg, f.name)
        defaults = type(section)()
        keep = {
            g.name: getattr(defaults, g.name)
            for g in fields(section)
            if KEYS[f"{f.name}.{g.name}"].table in reset
        }
        if keep:
            changes[f.name] = replace(section, **keep)
    out = replace(cfg, **changes)
    if cfg.crack.type == "none" or cfg.crack.size_value == 0.0:
        out = replace(out, crack=CrackConfig(type="none", gear=cfg.crack.gear, tooth=cfg.crack.tooth))
    if cfg.modification.kind == "none" or cfg.modification.amount_um == 0.0:
        out = replace(out, modification=ModificationConfig())
    return out
