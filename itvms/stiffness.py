"""Public API: healthy and cracked mesh stiffness of a configured pair, and their summary.

>>> from itvms import load_config
>>> from itvms.stiffness import compute_stiffness
>>> res = compute_stiffness(load_config())          # doctest: +SKIP
>>> res.summary()["cracked"]["single_region_mean_N_per_m"]  # doctest: +SKIP
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from itvms import plausibility
from itvms.assembly import Assembly, assemble
from itvms.config import Config
from itvms.contact.conjunction import SeriesContact
from itvms.contact.contact_map import asperity_summary, build_contact_map
from itvms.contact.hertz import dry_hertz_stiffness
from itvms.docstrings import fill
from itvms.geometry import GearPair
from itvms.mesh import ContactModel, MeshCurve, MeshModel, build_mesh_model, mesh_stiffness
from itvms.stiffness_summary import (
    CURVE_STATS_KEYS,
    curve_stats,
    excitation_record,
    film_summary,
    partner_effect,
)
from itvms.table import make_table

__all__ = [
    "StiffnessResult",
    "compute_stiffness",
    "build_table",
    "curve_stats",
    "CURVE_STATS_KEYS",
    "film_summary",
    "model_label",
    "contact_model_for",
    "mesh_model_for",
    "healthy_of",
    "raw_table_curves",
    "table_from_curves",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "cfg_healthy": """\
cfg : itvms.config.Config
    Run configuration.
healthy : bool
    The healthy pair instead of the cracked one.""",
    "cfg": """\
cfg : itvms.config.Config
    Run configuration.""",
}


@fill(_DOC)
def model_label(cfg: Config) -> str:
    """'dry', 'lubricated' or 'lubricated+rough' from ``[model]``.

    Parameters
    ----------
    %(cfg)s

    Returns
    -------
    model_label : str
        The label.
    """
    return assemble(cfg).model.label


@fill(_DOC)
def contact_model_for(cfg: Config, load: float | None = None) -> ContactModel | None:
    """The contact model named by ``[model]`` of ``cfg`` (None = dry Hertz, built by the mesh layer).

    The contact does not depend on the crack, so the map is cached per set of contact inputs
    (healthy and cracked curves, and studies over crack parameters, share it).

    Parameters
    ----------
    %(cfg)s
    load : float, optional
        Total normal mesh force the contact map is built around, N (default: that of the operating torque).

    Returns
    -------
    contact_model_for : ContactModel or None
        The lubricated contact model (contact map), None for the dry Hertz contact.
    """
    return _contact_model(assemble(cfg), load)


def _contact_model(a: Assembly, load: float | None = None) -> ContactModel | None:
    if not a.model.lubrication:
        return None
    # the map (k_r + k_o) depends neither on the crack nor on model.contact: both modes share it
    key = (
        a.gear,
        a.material,
        a.lubricant,
        a.operating,
        a.surface,
        a.ehl,
        a.model.roughness,
        a.model.asperity,
    )
    interface = _cached_contact_map(key, None if load is None else float(load))
    if a.model.contact == "paper":
        return interface
    return SeriesContact(interface, dry_hertz_stiffness(a.material.E, a.material.nu, a.gear.face_width))


@functools.lru_cache(maxsize=16)
def _cached_contact_map(key: tuple, total_load: float | None):
    gear, material, lubricant, operating, surface, ehl, roughness, asperity = key
    # the load grid spans the pair loads of this total load (0.2-1.1 F), so nothing is clamped
    return build_contact_map(
        gear.pair(),
        material,
        lubricant,
        operating,
        surface,
        ehl,
        roughness=roughness,
        asperity=asperity,
        total_load=total_load,
    )


@dataclass(frozen=True)
class StiffnessResult:
    """Healthy and cracked mesh stiffness over one revolution of the angle gear."""

    cfg: Config
    healthy: MeshCurve
    cracked: MeshCurve
    model: MeshModel
    label: str
    extras: dict = field(default_factory=dict)

    @functools.cached_property
    def assembly(self) -> Assembly:
        """The SI inputs of this result."""
        return assemble(self.cfg)

    def summary(self) -> dict:
        """The `itvms stiffness --json` summary (stiffness in N/m; reductions in percent).

        Healthy and cracked curves are reduced over the same windows (docs/INTERFACES.md, section
        "Stiffness summary"): the whole revolution of the angle gear, the cracked tooth's meshing
        interval (the span in which that tooth is in contact), and its single- and double-contact
        regions. So ``healthy`` and ``cracked`` entries are equal when the crack is ``"none"``.
        """
        h, c = self.healthy, self.cracked
        single, double = c.region_masks()
        red = (h.k - c.k) / h.k * 100.0
        out = {
            "model": self.label,
            "angle_gear": c.angle_gear,
            "contact_ratio": c.contact_ratio,
            "mesh_frequency_hz": self.assembly.operating.omega1 / (2.0 * math.pi) * self.assembly.gear.z1,
            "normal_load_N": c.normal_load,
            "healthy": curve_stats(h.k, single, double),
            "cracked": curve_stats(c.k, single, double),
            "max_reduction_single_pct": float(np.max(red[single])) if single.any() else 0.0,
            "max_reduction_double_pct": float(np.max(red[double])) if double.any() else 0.0,
        }
        r = self.assembly.modification
        if (
            r.active
        ):  # the loaded static transmission error of the relieved pair (docs/MODEL.md, "Tip relief")
            out["modification"] = {
                "kind": r.kind,
                "gear": r.gear,
                "amount_m": r.amount,
                "length_m": r.length,
                "healthy_ste_peak_to_peak_m": float(np.ptp(h.ste)),
                "cracked_ste_peak_to_peak_m": float(np.ptp(c.ste)),
                "healthy_excitation_max_m": float(np.max(h.excitation)),
                "cracked_excitation_max_m": float(np.max(c.excitation)),
            }
        out.update(self.extras.get("summary", {}))
        return out


@fill(_DOC)
def mesh_model_for(cfg: Config, contact: ContactModel | None = None) -> MeshModel:
    """:func:`itvms.mesh.build_mesh_model` of ``cfg``, dry unless ``contact`` is given.

    Parameters
    ----------
    %(cfg)s
    contact : ContactModel, optional
        The lubricated contact model (None: dry Hertz).

    Returns
    -------
    mesh_model_for : itvms.mesh.MeshModel
        The mesh model (geometry, compliance, crack and contact; SI).
    """
    return _mesh_model(assemble(cfg), contact)


def _mesh_model(a: Assembly, contact: ContactModel | None, pair=None) -> MeshModel:
    return build_mesh_model(
        a.pair() if pair is None else pair,
        a.material,
        a.crack,
        a.operating.torque,
        contact,
        relief=a.modification,
    )


def compute_stiffness(
    cfg: Config, *, points_per_mesh: int | None = None, load: float | None = None
) -> StiffnessResult:
    """Healthy and cracked mesh stiffness of ``cfg`` over one revolution of the cracked gear.

    Parameters
    ----------
    cfg : itvms.config.Config
        The run configuration (``itvms.load_config``).
    points_per_mesh : int, optional
        Angle samples per mesh period (default ``model.points_per_mesh``).
    load : float, optional
        Total normal mesh force, N (default: that of ``operating.torque_Nm``).

    Returns
    -------
    compute_stiffness : StiffnessResult
        Curves in N/m; :meth:`StiffnessResult.summary` reduces them.
    """
    a = assemble(cfg)
    ppm = a.model.points_per_mesh if points_per_mesh is None else int(points_per_mesh)
    pair = a.pair()
    plausibility.check_ehl_work(a.ehl.nodes, a.model.lubrication)
    contact = _contact_model(a, load)
    model = _mesh_model(a, contact, pair)
    healthy_model = replace(model, cracked=None)
    gear = a.crack.gear
    cracked = mesh_stiffness(model, ppm, angle_gear=gear, load=load)
    healthy = mesh_stiffness(healthy_model, ppm, angle_gear=gear, load=load)
    extras = {}
    if contact is not None and hasattr(contact, "film_range"):
        extras["summary"] = {
            "film": film_summary(contact, healthy, cracked, a.model.label),
            **({"asperity": asp} if (asp := asperity_summary(contact, healthy)) else {}),
            **partner_effect(healthy, cracked, contact),
        }
    extras.setdefault("summary", {})["warnings"] = _plausibility(a, pair, healthy, contact)
    return StiffnessResult(cfg, healthy, cracked, model, a.model.label, extras)


def _plausibility(a: Assembly, pair, healthy: MeshCurve, contact) -> list[str]:
    """The guards of :mod:`itvms.plausibility` on one result; returns the warning texts (also issued)."""
    g = a.gear
    out = [
        plausibility.check_mesh_stiffness(float(np.mean(healthy.k)), g, healthy.contact_ratio, a.material.E),
        plausibility.check_contact_pressure(
            plausibility.pitch_point_pressure(
                a.operating.torque,
                pair.pinion.r_b,
                pair.wheel.r_b,
                pair.alpha_w,
                g.face_width,
                a.material.E,
                a.material.nu,
            ),
            a.operating.torque,
        ),
    ]
    interface = getattr(contact, "interface", contact)
    fallbacks = getattr(interface, "fallbacks", ())
    if fallbacks:
        n_solves = getattr(interface, "n_ehl_solves", 0) or len(fallbacks)
        out.append(plausibility.check_ehl_fallbacks(fallbacks, n_solves, a.ehl.max_iter, a.ehl.tolerance))
    return [m for m in out if m]


def _curve(a: Assembly, *, load: float | None = None) -> tuple[MeshCurve, GearPair]:
    """The one mesh-stiffness curve of ``a`` (cracked as configured), and its gear pair."""
    pair = a.pair()
    model = _mesh_model(a, _contact_model(a, load), pair)
    return mesh_stiffness(model, a.model.points_per_mesh, angle_gear=a.crack.gear, load=load), pair


def _table_metadata(a: Assembly, pair, label: str) -> dict:
    """Metadata of a stiffness table (docs/INTERFACES.md section 1; typed by :class:`itvms.table.TableMetadata`)."""
    geo = pair.summary()
    geo.update(
        {
            "youngs_modulus_Pa": a.material.E,
            "poisson_ratio": a.material.nu,
            "density_kg_m3": a.material.rho,
            "x1": a.gear.x1,
            "x2": a.gear.x2,
        }
    )
    c = a.crack
    z = a.gear.z1 if c.gear == "pinion" else a.gear.z2
    return {
        "angle_gear": c.gear,
        "angle_zero": "tooth 0 enters contact (start of the path of contact); the cracked tooth "
        "(model.crack.tooth) enters at tooth x mesh period",
        "mesh_period_rad": 2.0 * math.pi / z,
        "geometry": geo,
        "operating": dict(a.operating_record),
        "model": {
            "label": label,
            "lubrication": a.model.lubrication,
            "roughness": a.model.roughness,
            "contact": a.model.contact,
            "crack": {
                "type": c.type,
                "depth_pct": a.record["crack"]["depth_pct"],
                "angle_deg": a.record["crack"]["angle_deg"],
                "location_pct": c.location * 100.0,
                "path": c.path,
                "gear": c.gear,
                "tooth": c.tooth,
            },
        },
        "config": a.record,
    }


@fill(_DOC)
def healthy_of(cfg: Config) -> Config:
    """The same run without the crack (``crack.type = "none"``).

    Parameters
    ----------
    %(cfg)s

    Returns
    -------
    healthy_of : itvms.config.Config
        The configuration with ``crack.type = "none"``.
    """
    return cfg.with_(crack={"type": "none"})


@fill(_DOC)
def raw_table_curves(
    cfg: Config,
    *,
    healthy: bool = False,
    loads_N=None,
    result: StiffnessResult | None = None,
):
    """The unregularised curves of a stiffness table: ``(curve, k_raw, load_axis, pair)``.

    ``curve``: the curve at the operating torque (angle grid, discontinuities); ``k_raw``: its k, shape
    (M,), or with a load axis one curve per load, shape (n_loads, M); ``load_axis``: None without one.

    Parameters
    ----------
    %(cfg_healthy)s
    loads_N : sequence of float, optional
        Load axis, total normal mesh force, N (default ``cfg.table.loads_N``).
    result : StiffnessResult, optional
        A result of ``cfg`` already computed (reused for the curve at the operating torque).

    Returns
    -------
    raw_table_curves : tuple
        ``(curve, k_raw, load_axis, pair)``: the MeshCurve, k in N/m, the load axis in N (or None), the GearPair.
    """
    if healthy:
        cfg = healthy_of(cfg)
    a = assemble(cfg)
    loads = tuple(a.table.loads if loads_N is None else loads_N)
    if result is not None and result.cfg == cfg:
        curve, pair = (result.healthy if healthy else result.cracked), result.model.pair
    else:
        curve, pair = _curve(a)
    if loads:
        k_raw = np.vstack([_curve(a, load=F)[0].k for F in loads])
        return curve, k_raw, np.asarray(loads, dtype=float), pair
    return curve, curve.k, None, pair


@fill(_DOC)
def table_from_curves(
    cfg: Config,
    k_raw,
    *,
    healthy: bool = False,
    loads_N=None,
    regularise_deg: float | None = None,
    extra_metadata: dict | None = None,
):
    """Stiffness table of ``cfg``'s angle grid with the given raw k (e.g. an ensemble mean).

    ``k_raw`` has the shape :func:`raw_table_curves` returns for the same ``loads_N``; the angle grid,
    discontinuities and metadata are those of ``cfg`` (healthy if ``healthy``), ``extra_metadata``
    is merged into the metadata.

    Parameters
    ----------
    %(cfg)s
    k_raw : array_like
        Raw mesh stiffness, N/m, shape (M,) or (n_loads, M).
    healthy : bool
        Use the healthy pair's grid and metadata.
    loads_N : sequence of float, optional
        Load axis, N.
    regularise_deg : float, optional
        Width of the regularisation of the discontinuities, deg (default ``cfg.table.regularise_deg``).
    extra_metadata : dict, optional
        Merged into the table's metadata.

    Returns
    -------
    table_from_curves : itvms.table.StiffnessTable
        The table (k in N/m over the angle of the angle gear, rad).
    """
    if healthy:
        cfg = healthy_of(cfg)
    a = assemble(cfg)
    loads = tuple(a.table.loads if loads_N is None else loads_N)
    curve, pair = _curve(a)
    k_raw = np.asarray(k_raw, dtype=float)
    want = (len(loads), curve.k.size) if loads else curve.k.shape
    if k_raw.shape != want:
        raise ValueError(f"table_from_curves: k_raw must have shape {want}; got {k_raw.shape}")
    return _make(
        a,
        curve,
        k_raw,
        np.asarray(loads, dtype=float) if loads else None,
        pair,
        regularise_deg,
        extra_metadata,
    )


def _make(a: Assembly, curve: MeshCurve, k_raw, load_axis, pair, regularise_deg, extra_metadata=None):
    width = a.table.regularise_deg if regularise_deg is None else float(regularise_deg)
    meta = _table_metadata(a, pair, a.model.label)
    meta.update(extra_metadata or {})
    excitation = None
    if a.modification.active:  # the displacement excitation e of the relieved pair (per load)
        excitation = (
            curve.excitation
            if load_axis is None
            else np.vstack([_curve(a, load=F)[0].excitation for F in load_axis])
        )
        meta["excitation"] = excitation_record(a.modification, curve.normal_load)
    return make_table(
        curve.angle,
        k_raw,
        excitation_m=excitation,
        load_N=load_axis,
        discontinuities=list(curve.discontinuities),
        metadata=meta,
        regularise_deg=width,
        regularise_transitions=a.table.regularise_transitions,
    )


@fill(_DOC)
def build_table(
    cfg: Config,
    *,
    healthy: bool = False,
    loads_N=None,
    regularise_deg: float | None = None,
    result: StiffnessResult | None = None,
):
    """Stiffness table of the configured pair (cracked, or ``healthy``) for the dynamics and the FMU.

    Parameters
    ----------
    %(cfg_healthy)s
    loads_N : sequence of float, optional
        Total normal mesh force values, N, of a load axis (default ``cfg.table.loads_N``; empty: one
        curve at the operating torque).
    regularise_deg : float, optional
        Regularisation width, deg (default ``cfg.table.regularise_deg``).
    result : StiffnessResult, optional
        A result of ``cfg`` already computed.

    Returns
    -------
    build_table : itvms.table.StiffnessTable
        The table (k in N/m over the angle of the angle gear, rad; load axis in N).
    """
    curve, k_raw, load_axis, pair = raw_table_curves(cfg, healthy=healthy, loads_N=loads_N, result=result)
    a = assemble(healthy_of(cfg) if healthy else cfg)
    return _make(a, curve, k_raw, load_axis, pair, regularise_deg)
