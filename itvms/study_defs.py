"""Definitions of the parameter studies of the paper's section 3: what each study sweeps and its cases.

Each :class:`StudyDef` sweeps one configuration key about a baseline for a root crack (panel a) and a
surface crack (panel b); :func:`build_cases` turns it into :class:`Case` objects with full
configurations (:func:`case_config`). The module study keeps the other parameters as the paper does
(section 3.7: "keep the other parameters unchanged"): only ``gear.module_mm`` changes, the hub bores stay;
the variant ``module_scaled_bores`` scales the bores with the module (geometrically similar gear bodies).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from itvms.config import Config
from itvms.errors import ConfigError

__all__ = [
    "CRACK_TYPES",
    "STUDIES",
    "STUDY_NAMES",
    "StudyDef",
    "Case",
    "case_config",
    "build_cases",
    "get_study",
]

#: panels of every figure: (a) root crack, (b) surface crack
CRACK_TYPES: tuple[str, ...] = ("root", "surface")


@dataclass(frozen=True)
class StudyDef:
    """One parameter sweep of section 3.

    Attributes
    ----------
    name : str
        CLI name (``itvms study NAME``).
    title : str
        Figure title.
    figure : str
        The paper's figure (and table) the study reproduces.
    parameter : str
        Human-readable parameter name with unit (table column ``parameter``).
    key : tuple of str
        ``(section, key)`` of the config value swept (``("gear", "module_mm")`` for the module study,
        which also scales the bore radii, see :func:`case_config`).
    values : mapping of str to tuple
        Sweep values per crack type, in increasing order; the first and last are the sweep ends used
        by the sensitivity table.
    fmt : callable
        ``value -> case label`` (no commas or colons: the label is part of CSV column names).
    sensitivity : bool
        Whether the sweep has an ordered low/high end (False for the categorical crack path).
    """

    name: str
    title: str
    figure: str
    parameter: str
    key: tuple[str, str]
    values: Mapping[str, tuple[Any, ...]]
    fmt: Callable[[Any], str]
    sensitivity: bool = True
    #: module study only: scale the bore radii with the module (True: the variant
    #: ``module_scaled_bores``; False, the paper's "other parameters unchanged": keep the baseline bores)
    scale_bores: bool = False


def _both(*values: Any) -> dict[str, tuple[Any, ...]]:
    return {t: tuple(values) for t in CRACK_TYPES}


STUDIES: dict[str, StudyDef] = {
    s.name: s
    for s in (
        StudyDef(
            "path",
            "crack propagation path",
            "Fig. 10",
            "crack path",
            ("crack", "path"),
            _both("linear", "parabolic"),
            lambda v: f"path={v}",
            sensitivity=False,
        ),
        StudyDef(
            "depth",
            "crack depth",
            "Fig. 11, Table 2",
            "crack depth (%)",
            ("crack", "depth_pct"),
            _both(30.0, 40.0, 50.0),
            lambda v: f"depth={v:g}%",
        ),
        StudyDef(
            # Fig. 12 / Table 3: RC 25 %, SC 20/40/60 %; Table 4 sensitivity ends RC 20-40 %, SC 15-60 %
            "location",
            "crack location",
            "Fig. 12, Tables 3-4",
            "crack location (%)",
            ("crack", "location_pct"),
            {"root": (20.0, 25.0, 40.0), "surface": (15.0, 20.0, 40.0, 60.0)},
            lambda v: f"location={v:g}%",
        ),
        StudyDef(
            "angle",
            "crack angle",
            "Fig. 13, Table 4",
            "crack angle (deg)",
            ("crack", "angle_deg"),
            _both(30.0, 45.0, 60.0, 90.0),
            lambda v: f"angle={v:g}deg",
        ),
        StudyDef(
            "G",
            "fractal roughness G",
            "Figs. 14-15",
            "fractal roughness G",
            ("surface", "G"),
            _both(1e-4, 2e-4, 4e-4),
            lambda v: f"G={v:.0e}",
        ),
        StudyDef(
            "D",
            "fractal dimension D",
            "Figs. 16-17",
            "fractal dimension D",
            ("surface", "D"),
            _both(2.6, 2.7, 2.8),
            lambda v: f"D={v:g}",
        ),
        StudyDef(
            "torque",
            "torque",
            "Fig. 18",
            "torque (N m)",
            ("operating", "torque_Nm"),
            _both(50.0, 60.0, 70.0, 80.0, 90.0, 100.0),
            lambda v: f"torque={v:g}Nm",
        ),
        StudyDef(
            # the paper (section 3.7): "keep the other parameters unchanged": the bores stay, so
            # h_f = r_f/r_int changes and the Sainsot foundation fit is extrapolated at m = 2-3 mm
            # (FoundationRangeWarning, in the table notes)
            "module",
            "module (same torque, bores fixed)",
            "Fig. 19",
            "module (mm)",
            ("gear", "module_mm"),
            _both(2.0, 3.0, 4.5),
            lambda v: f"module={v:g}mm",
        ),
        StudyDef(
            # variant: bores scaled with the module, geometrically similar gear bodies (the dry model is
            # then exactly scale invariant)
            "module_scaled_bores",
            "module (same torque, bores scaled with the module)",
            "Fig. 19 variant",
            "module (mm)",
            ("gear", "module_mm"),
            _both(2.0, 3.0, 4.5),
            lambda v: f"module={v:g}mm",
            scale_bores=True,
        ),
    )
}
#: ``module_fixed_bores``: the former name of the fixed-bore module study (``itvms study module
#: --fixed-bores``), now the default ``module`` study under another name
STUDIES["module_fixed_bores"] = replace(STUDIES["module"], name="module_fixed_bores")

#: the paper's studies, in its order (``itvms study all``); :data:`STUDIES` also holds their variants
STUDY_NAMES: tuple[str, ...] = tuple(
    n for n in STUDIES if n not in ("module_scaled_bores", "module_fixed_bores")
)


@dataclass(frozen=True)
class Case:
    """One curve of a study: a crack type, a swept value and the full configuration."""

    study: str
    crack_type: str
    value: Any
    label: str
    cfg: Config

    @property
    def key(self) -> str:
        """``"<crack type>:<label>"``, unique within a study."""
        return f"{self.crack_type}:{self.label}"


def case_config(base: Config, study: StudyDef, crack_type: str, value: Any) -> Config:
    """Configuration of one case: ``base`` with the crack type and the swept value set.

    The module study keeps the torque and every other parameter, the bores included (the paper,
    section 3.7): only ``gear.module_mm`` is set. The variant ``module_scaled_bores``
    (``StudyDef.scale_bores = True``) also scales both bore radii by ``module / base module``, so the whole
    gear body is geometrically similar. Face width, material and surface roughness stay as in ``base``.

    Parameters
    ----------
    base : itvms.config.Config
        Baseline configuration.
    study : StudyDef
        The study.
    crack_type : str
        ``"root"`` or ``"surface"``.
    value : Any
        The swept value (in the key's config unit).

    Returns
    -------
    itvms.config.Config
        The case's configuration.
    """
    section, key = study.key
    changes: dict[str, dict[str, Any]] = {"crack": {"type": crack_type}}
    if section == "gear" and key == "module_mm" and not study.scale_bores:
        changes["gear"] = {"module_mm": float(value)}
    elif section == "gear" and key == "module_mm":
        scale = float(value) / base.gear.module_mm
        changes["gear"] = {
            "module_mm": float(value),
            "bore_radius_mm": base.gear.bore_radius_mm * scale,
            "bore_radius2_mm": base.gear.bore_radius2_mm * scale,
        }
    else:
        changes.setdefault(section, {})[key] = value
    return base.with_(**changes)


def build_cases(name: str, cfg: Config) -> tuple[Case, ...]:
    """All cases of study ``name`` about the baseline ``cfg`` (root cases first, then surface).

    Parameters
    ----------
    name : str
        Study name.
    cfg : itvms.config.Config
        Baseline configuration.

    Returns
    -------
    tuple of Case
        The cases.

    Raises
    ------
    ConfigError
        ``name`` is not a study name.
    """
    study = get_study(name)
    out = []
    for ct in CRACK_TYPES:
        for v in study.values[ct]:
            out.append(Case(study.name, ct, v, study.fmt(v), case_config(cfg, study, ct, v)))
    return tuple(out)


def get_study(name: str) -> StudyDef:
    """The :class:`StudyDef` called ``name``; :class:`ConfigError` naming the valid names otherwise.

    Parameters
    ----------
    name : str
        Study name.

    Returns
    -------
    StudyDef
        The study.
    """
    try:
        return STUDIES[name]
    except KeyError:
        raise ConfigError(f"unknown study {name!r}; valid names: {', '.join(STUDIES)} or 'all'") from None
