"""Sweep specification: TOML parsing, validation, Cartesian case expansion and the stiffness cache key.

Format (``docs/INTERFACES.md`` section 5)::

    config = "file.toml"            # optional base configuration (relative to the spec file)

    [sweep]
    duration_s = 0.5                # recorded duration after the warm-up, s (required)
    warmup_revs = 3                 # optional, default dynamics.warmup_revs
    logs = false                    # per-case MCAP + rerun files in DIR/logs/
    noise = { snr_db = 30 }         # background override of the [sensor] chain: { snr_db = DB } or
                                    # { floor_m_s2_rtHz = S } (replaces sensor + machine densities),
                                    # optional seed = N; false = no background; true/absent = [sensor]
    # ramp = { key = "operating.speed_rpm", start = 600, stop = 3000, steps = 9 }   # optional: stepped
    #                               # speeds as a grid key (instead of the [grid] speeds below)
    # ramp = "600:3000"             # or a true run-up of every case: 600 -> 3000 rpm over duration_s

    [grid]                          # config key -> list; cases = Cartesian product
    "crack.depth_pct" = [0, 20, 40, 60]
    "operating.speed_rpm" = [600, 1200]

    [set]                           # fixed overrides of every case
    "model.lubrication" = false     # dry contact (then also no mixed-EHL roughness term)
    "model.roughness" = false

Every case's configuration is built (and validated by :func:`itvms.config.apply_dict`) when the spec
is loaded, so a bad key or value is refused before any work starts.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dynamics.noise import NoiseModel
from itvms import __version__
from itvms.config import Config, apply_dict, config_to_dict, load_config, parse_speed_ramp, table_config
from itvms.errors import ConfigError

__all__ = [
    "SweepSpecError",
    "SweepSettings",
    "Case",
    "SweepSpec",
    "load_spec",
    "canonical_json",
    "stiffness_key",
    "DEFAULT_NOISE",
    "SPEC_FORMAT",
]


def _format_block(doc: str) -> str:
    """The literal block after ``Format (...)::`` of this module's docstring (the one description of
    the format, shown by ``itvms sweep --help``)."""
    lines = doc.split("::\n", 1)[1].splitlines()
    block = []
    for line in lines[1:]:
        if line and not line.startswith("    "):
            break
        block.append(line[4:])
    return "\n".join(block).strip("\n")


#: the spec format with an example (the block of the module docstring), for ``itvms sweep --help``
SPEC_FORMAT = _format_block(__doc__ or "")

#: the most cases one spec may expand to (checked before any case is built): at the baseline's
#: ~3 s a case, 10 000 cases are about 8 h on one core; larger studies are split into several specs
MAX_CASES = 10_000

#: ``[sweep] noise = {...}`` without snr_db and floor_m_s2_rtHz: an SNR of 30 dB
DEFAULT_NOISE = NoiseModel(snr_db=30.0)

_TOP_KEYS = ("config", "sweep", "grid", "set")
_SWEEP_KEYS = ("duration_s", "warmup_revs", "logs", "noise", "ramp")
_NOISE_KEYS = ("snr_db", "floor_m_s2_rtHz", "seed")
_RAMP_KEYS = ("key", "start", "stop", "steps")


class SweepSpecError(ConfigError):
    """The sweep specification is malformed (names the key, what was expected and what was got)."""


def canonical_json(obj: Any) -> str:
    """Sorted-key, compact JSON (the text every hash of this module is taken over)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def _sha256(obj: Any) -> str:
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()


@dataclass(frozen=True)
class SweepSettings:
    """The ``[sweep]`` table, validated (SI units)."""

    duration_s: float
    warmup_revs: float | None = None
    logs: bool = False
    #: background override of the measurement chain (None: the ``[sensor]`` background, or none
    #: when ``background`` is False)
    noise: NoiseModel | None = None
    #: ``[sweep] noise = false`` sets False: the chain measures without a background
    background: bool = True
    #: mesh harmonics and shaft-order sidebands (per side) reported as columns
    harmonics: int = 3
    sidebands: int = 2

    def to_dict(self) -> dict[str, Any]:
        n = self.noise
        return {
            "duration_s": self.duration_s,
            "warmup_revs": self.warmup_revs,
            "logs": self.logs,
            "noise": None
            if n is None
            else {"snr_db": n.snr_db, "floor_m_s2_rtHz": n.floor_m_s2_rtHz, "seed": n.seed},
            "background": self.background,
            "harmonics": self.harmonics,
            "sidebands": self.sidebands,
        }


@dataclass(frozen=True)
class Case:
    """One point of the grid.

    ``values``: grid key -> value (as coerced by the config); ``config``: the full validated
    configuration; ``key``: sha256 of the canonical case description (config + settings), which
    also seeds the sensor noise; ``case_id``: ``<index:04d>-<key[:12]>``.
    """

    index: int
    values: dict[str, Any]
    config: Config
    key: str
    table_key: str

    @property
    def case_id(self) -> str:
        return f"{self.index:04d}-{self.key[:12]}"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: base configuration, grid, fixed overrides, settings and the cases."""

    raw: dict[str, Any]
    base: Config
    grid: dict[str, list[Any]]
    fixed: dict[str, Any]
    settings: SweepSettings
    cases: tuple[Case, ...] = field(default_factory=tuple)
    source: str = "<dict>"

    @property
    def sha256(self) -> str:
        """Hash of what determines the results: base config, grid, set, settings, package version."""
        return _sha256(
            {
                "base_config": config_to_dict(self.base),
                "grid": self.grid,
                "set": self.fixed,
                "sweep": self.settings.to_dict(),
                "version": __version__,
            }
        )

    def to_json(self) -> dict[str, Any]:
        """JSON form stored in ``sweep.json`` and the Parquet metadata."""
        return {
            "source": self.source,
            "spec": self.raw,
            "base_config": config_to_dict(self.base),
            "grid": self.grid,
            "set": self.fixed,
            "sweep": self.settings.to_dict(),
            "n_cases": len(self.cases),
        }


# ---------------------------------------------------------------------------------------------
# stiffness cache key


def stiffness_key(cfg: Config) -> str:
    """sha256 (hex) of the canonical JSON of :func:`itvms.config.table_config` and the package version."""
    return _sha256({"stiffness_config": config_to_dict(table_config(cfg)), "version": __version__})


# ---------------------------------------------------------------------------------------------
# parsing


def _flatten(table: Mapping[str, Any], where: str, prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": v}}`` or ``{"a.b": v}`` -> ``{"a.b": v}`` (TOML bare and quoted dotted keys)."""
    out: dict[str, Any] = {}
    for k, v in table.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(_flatten(v, where, prefix=f"{name}."))
        else:
            if name in out:
                raise SweepSpecError(f"[{where}] key {name!r} given twice")
            out[name] = v
    return out


def _nest(flat: Mapping[str, Any], where: str) -> dict[str, dict[str, Any]]:
    nested: dict[str, dict[str, Any]] = {}
    for key, v in flat.items():
        if key.count(".") != 1:
            raise SweepSpecError(
                f"[{where}] key {key!r} must be a config key 'section.key' (e.g. \"crack.depth_pct\")"
            )
        s, k = key.split(".")
        nested.setdefault(s, {})[k] = v
    return nested


def _number(where: str, v: Any, lo: float, hi: float, *, lo_open: bool = False) -> float:
    ok = isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
    if not ok or v < lo or v > hi or (lo_open and v == lo):
        rng = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"
        raise SweepSpecError(f"{where} must be a number in {rng}; got {v!r}")
    return float(v)


def _unknown(where: str, got: Mapping[str, Any], known: tuple[str, ...]) -> None:
    for k in got:
        if k not in known:
            raise SweepSpecError(f"unknown key {k!r} in {where}; expected one of {', '.join(known)}")


def _noise(v: Any) -> NoiseModel | None | bool:
    """``False`` (no background), ``None`` (the ``[sensor]`` background) or an override model."""
    if v is False:
        return False
    if v is True:
        return None
    if not isinstance(v, Mapping):
        raise SweepSpecError(
            f"[sweep] noise must be false, true or a table {{snr_db = DB}} / {{floor_m_s2_rtHz = S}}; got {v!r}"
        )
    _unknown("[sweep] noise", v, _NOISE_KEYS)
    seed = v.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise SweepSpecError(f"[sweep] noise.seed must be a non-negative integer; got {seed!r}")
    snr, floor = v.get("snr_db"), v.get("floor_m_s2_rtHz")
    if snr is None and floor is None:
        snr = DEFAULT_NOISE.snr_db
    try:
        return NoiseModel(snr_db=snr, floor_m_s2_rtHz=floor, seed=seed)
    except ConfigError as exc:
        raise SweepSpecError(f"[sweep] {exc}") from None


def _ramp(v: Any, grid: dict[str, list[Any]]) -> tuple[str, list[float]]:
    if not isinstance(v, Mapping):
        raise SweepSpecError(
            f'[sweep] ramp must be a table {{key, start, stop, steps}} (stepped) or "RPM0:RPM1" (run-up); got {v!r}'
        )
    _unknown("[sweep] ramp", v, _RAMP_KEYS)
    key = v.get("key", "operating.speed_rpm")
    if not isinstance(key, str):
        raise SweepSpecError(f"[sweep] ramp.key must be a config key string; got {key!r}")
    for k in ("start", "stop", "steps"):
        if k not in v:
            raise SweepSpecError(f"[sweep] ramp.{k} is required; got a ramp without it")
    start = _number("[sweep] ramp.start", v["start"], -1e12, 1e12)
    stop = _number("[sweep] ramp.stop", v["stop"], -1e12, 1e12)
    steps = v["steps"]
    if isinstance(steps, bool) or not isinstance(steps, int) or not 2 <= steps <= 10_000:
        raise SweepSpecError(f"[sweep] ramp.steps must be an integer in [2, 10000]; got {steps!r}")
    if key in grid:
        raise SweepSpecError(f"[sweep] ramp.key {key!r} is also a [grid] key; give it in one place only")
    return key, [start + (stop - start) * i / (steps - 1) for i in range(steps)]


def _settings(sw: Any) -> tuple[SweepSettings, Any]:
    if not isinstance(sw, Mapping):
        raise SweepSpecError(f"[sweep] must be a table; got {sw!r}")
    _unknown("[sweep]", sw, _SWEEP_KEYS)
    if "duration_s" not in sw:
        raise SweepSpecError("[sweep] duration_s (recorded duration per case, s) is required; got none")
    duration = _number("[sweep] duration_s", sw["duration_s"], 0.0, 1e4, lo_open=True)
    warm = sw.get("warmup_revs")
    warm = None if warm is None else _number("[sweep] warmup_revs", warm, 0.0, 1e4)
    logs = sw.get("logs", False)
    if not isinstance(logs, bool):
        raise SweepSpecError(f"[sweep] logs must be true or false; got {logs!r}")
    noise = _noise(sw.get("noise", True))
    settings = SweepSettings(
        duration_s=duration,
        warmup_revs=warm,
        logs=logs,
        noise=noise if isinstance(noise, NoiseModel) else None,
        background=noise is not False,
    )
    return settings, sw.get("ramp")


def _read(spec: str | os.PathLike | Mapping[str, Any]) -> tuple[dict[str, Any], Path | None, str]:
    if isinstance(spec, Mapping):
        return dict(spec), None, "<dict>"
    p = Path(spec)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SweepSpecError(f"sweep spec not found: {p}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepSpecError(f"sweep spec {p} is not valid TOML: {exc}") from None
    return data, p.parent, str(p)


def _tables_of(data: Mapping[str, Any], ramp: Any) -> tuple[dict[str, list[Any]], dict[str, Any]]:
    """The ``[grid]`` (with a stepped ramp's values) and the ``[set]`` overrides (with a run-up's), checked."""
    grid_raw = data.get("grid", {})
    set_raw = data.get("set", {})
    for name, t in (("grid", grid_raw), ("set", set_raw)):
        if not isinstance(t, Mapping):
            raise SweepSpecError(f"[{name}] must be a table of config keys; got {t!r}")
    grid = _flatten(grid_raw, "grid")
    fixed = _flatten(set_raw, "set")
    for k, v in grid.items():
        if not isinstance(v, list):
            raise SweepSpecError(f"[grid] {k!r} must be a list of values; got {v!r}")
        if not v:
            raise SweepSpecError(f"[grid] {k!r} must be a non-empty list; got []")
        if any(isinstance(x, list | Mapping) for x in v):
            raise SweepSpecError(f"[grid] {k!r} must be a list of scalars; got {v!r}")
    if isinstance(ramp, str):
        # true run-up: every case starts at RPM0 and ramps to RPM1 over [sweep] duration_s
        try:
            rpm0, rpm1 = parse_speed_ramp(ramp, "[sweep] ramp")
        except ConfigError as exc:
            raise SweepSpecError(str(exc)) from None
        for k, v in (("operating.speed_rpm", rpm0), ("dynamics.ramp_end_rpm", rpm1)):
            if k in grid or k in fixed:
                raise SweepSpecError(f"[sweep] ramp = {ramp!r} sets {k!r}, which is also in [grid] or [set]")
            fixed[k] = v
    elif ramp is not None:
        rk, rvals = _ramp(ramp, grid)
        grid[rk] = rvals
    for k in grid:
        if k in fixed:
            raise SweepSpecError(f"key {k!r} is in both [grid] and [set]; give it in one place only")
    _nest(grid, "grid")
    return grid, fixed


def _cases(base: Config, grid: dict[str, list[Any]], settings: SweepSettings) -> list[Case]:
    """The Cartesian product of ``grid`` over ``base``, each case's configuration validated."""
    keys = list(grid)
    n_cases = math.prod(len(grid[k]) for k in keys)
    if n_cases > MAX_CASES:
        sizes = " x ".join(f"{len(grid[k])} ({k})" for k in keys)
        raise SweepSpecError(
            f"the grid has {n_cases} cases ({sizes}), more than MAX_CASES = {MAX_CASES}: split the sweep "
            "into several specs (each resumable) or coarsen the grid"
        )
    cases = []
    for i, combo in enumerate(itertools.product(*(grid[k] for k in keys))):
        values = dict(zip(keys, combo, strict=True))
        try:
            cfg = apply_dict(base, _nest(values, "grid"), source="[grid]")
        except ConfigError as exc:
            raise SweepSpecError(f"sweep spec case {i} ({_describe(values)}): {exc}") from None
        coerced = {k: getattr(getattr(cfg, k.split(".")[0]), k.split(".")[1]) for k in keys}
        coerced = {k: (list(v) if isinstance(v, tuple) else v) for k, v in coerced.items()}
        key = _sha256({"config": config_to_dict(cfg), "sweep": settings.to_dict(), "version": __version__})
        cases.append(Case(i, coerced, cfg, key, stiffness_key(cfg)))
    return cases


def load_spec(spec: str | os.PathLike | Mapping[str, Any]) -> SweepSpec:
    """Parse and validate a sweep spec (TOML path or the same structure as a dict); expand the cases.

    Raises
    ------
    SweepSpecError
        Malformed spec (unknown table or key, empty or non-list grid value, missing duration ...).
    ConfigError
        A case whose configuration is invalid (the message names the case's grid values).
    """
    data, base_dir, source = _read(spec)
    _unknown("the sweep spec (top level)", data, _TOP_KEYS)
    if "sweep" not in data:
        raise SweepSpecError("the sweep spec needs a [sweep] table (with duration_s); got none")
    settings, ramp = _settings(data["sweep"])

    cfg_path = data.get("config")
    if cfg_path is not None and not isinstance(cfg_path, str):
        raise SweepSpecError(f"config must be the path of a TOML config file; got {cfg_path!r}")
    if cfg_path is not None and base_dir is not None and not Path(cfg_path).is_absolute():
        cfg_path = str(base_dir / cfg_path)
    base = load_config(cfg_path)

    grid, fixed = _tables_of(data, ramp)
    try:
        base = apply_dict(base, _nest(fixed, "set"), source="[set]")
    except SweepSpecError:
        raise
    except ConfigError as exc:
        raise SweepSpecError(f"sweep spec [set]: {exc}") from None
    cases = _cases(base, grid, settings)
    raw = json.loads(canonical_json(data))
    return SweepSpec(raw, base, grid, fixed, settings, tuple(cases), source)


def _describe(values: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in values.items()) or "no grid keys"
