"""Public API: healthy and cracked mesh stiffness of a configured pair, and their summary.

>>> from itvms import load_config
>>> from itvms.stiffness import compute_stiffness
>>> res = compute_stiffness(load_config())          # doctest: +SKIP
>>> res.summary()["cracked"]["single_mean"]         # doctest: +SKIP
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from itvms.config import Config
from itvms.contact.conjunction import SeriesContact
from itvms.hertz import dry_hertz_stiffness
from itvms.mesh import ContactModel, MeshCurve, MeshModel, build_mesh_model, mesh_stiffness

__all__ = ["StiffnessResult", "compute_stiffness", "curve_stats", "model_label", "contact_model_for"]


def model_label(cfg: Config) -> str:
    """'dry', 'lubricated' or 'lubricated+rough' from ``[model]``."""
    if not cfg.model.lubrication:
        return "dry"
    return "lubricated+rough" if cfg.model.roughness else "lubricated"


def contact_model_for(cfg: Config, pair, load: float | None = None) -> ContactModel | None:
    """The contact model named by ``[model]`` (None = dry Hertz, built by the mesh layer).

    The contact does not depend on the crack, so the map is cached per configuration without its
    ``[crack]`` section (healthy and cracked curves, and studies over crack parameters, share it).
    """
    if not cfg.model.lubrication:
        return None
    # the map (k_r + k_o) does not depend on model.contact either: both modes share it
    base = replace(
        cfg,
        crack=type(cfg.crack)(),
        table=type(cfg.table)(),
        dynamics=type(cfg.dynamics)(),
        model=replace(cfg.model, contact=type(cfg.model)().contact),
    )
    interface = _cached_contact_map(base, None if load is None else float(load))
    if cfg.model.contact == "paper":
        return interface
    k_h = dry_hertz_stiffness(
        cfg.material.youngs_modulus_GPa * 1e9, cfg.material.poisson_ratio, pair.face_width
    )
    return SeriesContact(interface, k_h)


@functools.lru_cache(maxsize=16)
def _cached_contact_map(cfg: Config, total_load: float | None):
    from itvms.geometry import build_pair
    from itvms.integrated import build_contact_map

    # the load grid spans the pair loads of this total load (0.2-1.1 F), so nothing is clamped
    return build_contact_map(cfg, build_pair(cfg), total_load=total_load)


@dataclass(frozen=True)
class StiffnessResult:
    """Healthy and cracked mesh stiffness over one revolution of the angle gear."""

    cfg: Config
    healthy: MeshCurve
    cracked: MeshCurve
    model: MeshModel
    label: str
    extras: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """The `itvms stiffness --json` summary (N/m; reductions in percent)."""
        h, c = self.healthy, self.cracked
        single, double = c.region_masks()
        red = (h.k - c.k) / h.k * 100.0
        out = {
            "model": self.label,
            "angle_gear": c.angle_gear,
            "contact_ratio": c.contact_ratio,
            "mesh_frequency_hz": self.cfg.operating.speed_rpm / 60.0 * self.cfg.gear.z1,
            "normal_load_N": c.normal_load,
            "healthy": {
                **curve_stats(h.k, single, double, whole=True),
                # the healthy mean over the same window as the cracked mean (the cracked tooth's interval)
                "interval_mean": float(np.mean(h.k[single | double])),
            },
            "cracked": curve_stats(c.k, single, double, whole=False),
            "max_reduction_single_pct": float(np.max(red[single])) if single.any() else 0.0,
            "max_reduction_double_pct": float(np.max(red[double])) if double.any() else 0.0,
        }
        out["cracked"]["revolution_mean"] = float(np.mean(c.k))
        out.update(self.extras.get("summary", {}))
        return out


def curve_stats(k: np.ndarray, single: np.ndarray, double: np.ndarray, *, whole: bool) -> dict[str, float]:
    """mean/min/max (over the revolution if ``whole`` else over the single+double masks) and region means."""
    sel = np.ones_like(k, dtype=bool) if whole else (single | double)
    return {
        "mean": float(np.mean(k[sel])),
        "min": float(np.min(k[sel])),
        "max": float(np.max(k[sel])),
        "single_mean": float(np.mean(k[single])),
        "double_mean": float(np.mean(k[double])),
    }


def compute_stiffness(
    cfg: Config, *, points_per_mesh: int | None = None, load: float | None = None
) -> StiffnessResult:
    """Healthy and cracked mesh stiffness of ``cfg`` over one revolution of the cracked gear."""
    ppm = cfg.model.points_per_mesh if points_per_mesh is None else int(points_per_mesh)
    from itvms.geometry import build_pair

    pair = build_pair(cfg)
    contact = contact_model_for(cfg, pair, load)
    model = build_mesh_model(cfg, contact)
    healthy_model = replace(model, cracked=None)
    gear = cfg.crack.gear
    cracked = mesh_stiffness(model, ppm, angle_gear=gear, load=load)
    healthy = mesh_stiffness(healthy_model, ppm, angle_gear=gear, load=load)
    extras = {}
    if contact is not None and hasattr(contact, "film_range"):
        extras["summary"] = {
            "film_thickness_range_m": list(contact.film_range(cracked)),
            "film_thickness_range_healthy_m": list(contact.film_range(healthy)),
            **partner_effect(healthy, cracked, contact),
        }
    return StiffnessResult(cfg, healthy, cracked, model, model_label(cfg), extras)


def _curve(cfg: Config, *, load: float | None = None) -> tuple[MeshCurve, object]:
    """The one mesh-stiffness curve of ``cfg`` (cracked as configured), and its gear pair."""
    from itvms.geometry import build_pair

    pair = build_pair(cfg)
    model = build_mesh_model(cfg, contact_model_for(cfg, pair, load))
    return mesh_stiffness(model, cfg.model.points_per_mesh, angle_gear=cfg.crack.gear, load=load), pair


def partner_effect(healthy: MeshCurve, cracked: MeshCurve, contact) -> dict[str, float]:
    """Load and film of the healthy tooth pair meshing beside the cracked one (double contact).

    The paper (abstract, section 3.1) states that, combined with the healthy tooth, the crack raises
    the contact load and thins the oil film. Here it follows from the load sharing: at the same angle
    the healthy partner of the (softer) cracked pair carries more load than in the healthy mesh, so its
    film is thinner. Returned: the largest relative load increase and film change of the partner (%).
    """
    ph, pc = healthy.extras["pairs"], cracked.extras["pairs"]
    ct = cracked.crack_tooth
    sel_c = pc["tooth"] != ct
    rows_dbl = np.intersect1d(pc["row"][pc["tooth"] == ct], pc["row"][sel_c])
    if rows_dbl.size == 0:
        return {}
    mc = sel_c & np.isin(pc["row"], rows_dbl)
    mh = (ph["tooth"] != ct) & np.isin(ph["row"], rows_dbl)
    key_c = pc["row"][mc] * 100000 + pc["tooth"][mc]
    key_h = ph["row"][mh] * 100000 + ph["tooth"][mh]
    oc, oh = np.argsort(key_c), np.argsort(key_h)
    load_c, load_h = pc["load"][mc][oc], ph["load"][mh][oh]
    s_pos = pc["s"][mc][oc]
    film_c, film_h = contact.film(s_pos, load_c), contact.film(s_pos, load_h)
    return {
        "partner_load_increase_pct_max": float(np.max((load_c - load_h) / load_h) * 100.0),
        "partner_film_change_pct_min": float(np.min((film_c - film_h) / film_h) * 100.0),
    }


def table_metadata(cfg: Config, pair, label: str) -> dict:
    """Metadata of a stiffness table (docs/INTERFACES.md section 1)."""
    from itvms.config import config_to_dict

    geo = pair.summary()
    geo.update(
        {
            "youngs_modulus_Pa": cfg.material.youngs_modulus_GPa * 1e9,
            "poisson_ratio": cfg.material.poisson_ratio,
            "density_kg_m3": cfg.material.density_kg_m3,
        }
    )
    gear = cfg.crack.gear
    z = cfg.gear.z1 if gear == "pinion" else cfg.gear.z2
    c = cfg.crack
    return {
        "angle_gear": gear,
        "angle_zero": "tooth 0 enters contact (start of the path of contact); the cracked tooth "
        "(model.crack.tooth) enters at tooth x mesh period",
        "mesh_period_rad": 2.0 * math.pi / z,
        "geometry": geo,
        "operating": {"torque_Nm": cfg.operating.torque_Nm, "speed_rpm": cfg.operating.speed_rpm},
        "model": {
            "label": label,
            "lubrication": cfg.model.lubrication,
            "roughness": cfg.model.roughness,
            "contact": cfg.model.contact,
            "crack": {
                "type": c.type,
                "depth_pct": c.depth_pct,
                "angle_deg": c.angle_deg,
                "location_pct": c.location * 100.0,
                "path": c.path,
                "gear": c.gear,
                "tooth": c.tooth,
            },
        },
        "config": config_to_dict(cfg),
    }


def build_table(
    cfg: Config,
    *,
    healthy: bool = False,
    loads_N=None,
    regularise_deg: float | None = None,
    result: StiffnessResult | None = None,
):
    """Stiffness table of the configured pair (cracked, or ``healthy``) for the dynamics and the FMU.

    ``loads_N`` (total normal mesh force values, N) adds a load axis; default ``cfg.table.loads_N``,
    empty = one curve at the operating torque. ``regularise_deg`` defaults to ``cfg.table.regularise_deg``.
    """
    from itvms.table import make_table

    if healthy:
        cfg = cfg.with_(crack={"type": "none"})
    loads = tuple(cfg.table.loads_N if loads_N is None else loads_N)
    width = cfg.table.regularise_deg if regularise_deg is None else float(regularise_deg)
    if result is not None and result.cfg == cfg:
        curve, pair = (result.healthy if healthy else result.cracked), result.model.pair
    else:
        curve, pair = _curve(cfg)
    meta = table_metadata(cfg, pair, model_label(cfg))
    if loads:
        k_raw = np.vstack([_curve(cfg, load=F)[0].k for F in loads])
        load_axis = np.asarray(loads, dtype=float)
    else:
        k_raw = curve.k
        load_axis = None
    return make_table(
        curve.angle,
        k_raw,
        load_N=load_axis,
        discontinuities=list(curve.discontinuities),
        metadata=meta,
        regularise_deg=width,
        regularise_transitions=cfg.table.regularise_transitions,
    )
