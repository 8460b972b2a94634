"""What the stiffness summary reports besides the curves' numbers: the statistics of a curve over
its windows, the oil film over the tooth pairs in contact, the effect of the crack on its healthy
partner pair and the displacement excitation of a modified pair (:meth:`itvms.stiffness.StiffnessResult.summary`,
docs/INTERFACES.md §6).
"""

from __future__ import annotations

import math

import numpy as np

from itvms.docstrings import fill
from itvms.mesh import MeshCurve
from itvms.modification import TipRelief

__all__ = [
    "CURVE_STATS_KEYS",
    "FILM_DEFINITIONS",
    "curve_stats",
    "film_summary",
    "partner_effect",
    "excitation_record",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "healthy": """\
healthy, cracked : itvms.mesh.MeshCurve
    The two curves over one revolution.""",
}


#: keys of :func:`curve_stats` (window_statistic_unit)
CURVE_STATS_KEYS = (
    "revolution_mean_N_per_m",
    "revolution_min_N_per_m",
    "revolution_max_N_per_m",
    "meshing_interval_mean_N_per_m",
    "meshing_interval_min_N_per_m",
    "meshing_interval_max_N_per_m",
    "single_region_mean_N_per_m",
    "double_region_mean_N_per_m",
)


def curve_stats(k: np.ndarray, single: np.ndarray, double: np.ndarray) -> dict[str, float]:
    """Statistics of one stiffness curve ``k`` (N/m) over the named windows (:data:`CURVE_STATS_KEYS`).

    ``revolution_*``: all samples (one revolution of the angle gear); ``meshing_interval_*``: the
    samples of ``single | double`` (the cracked tooth's meshing interval); ``single_region_mean`` /
    ``double_region_mean``: the means over ``single`` / ``double``
    (:meth:`itvms.mesh.MeshCurve.region_masks`). Apply the same masks to healthy and cracked curves.

    Parameters
    ----------
    k : numpy.ndarray
        Mesh stiffness over one revolution, N/m.
    single, double : numpy.ndarray of bool
        Samples of the single- and double-contact regions of the cracked tooth's meshing interval.

    Returns
    -------
    curve_stats : dict
        ``{name: value}`` of :data:`CURVE_STATS_KEYS`, N/m.
    """
    k = np.asarray(k, dtype=float)
    interval = single | double
    out = {}
    for window, sel in (("revolution", np.ones_like(k, dtype=bool)), ("meshing_interval", interval)):
        v = k[sel]
        out[f"{window}_mean_N_per_m"] = float(np.mean(v)) if v.size else math.nan
        out[f"{window}_min_N_per_m"] = float(np.min(v)) if v.size else math.nan
        out[f"{window}_max_N_per_m"] = float(np.max(v)) if v.size else math.nan
    for region, sel in (("single", single), ("double", double)):
        out[f"{region}_region_mean_N_per_m"] = float(np.mean(k[sel])) if sel.any() else math.nan
    return out


#: what the ``film`` entry of the summary is, per contact model (docs/INTERFACES.md)
FILM_DEFINITIONS = {
    "lubricated": (
        "ehl_mean_film_thickness",
        "mean film thickness over the Hertz zone of the smooth-surface isothermal EHL line-contact "
        "solution (numerical Reynolds solve) at each tooth pair's contact point and load",
    ),
    "lubricated+rough": (
        "mean_plane_separation",
        "gap between the mean planes of the rough surfaces (GW separation + summit height) from "
        "Johnson load sharing: the smooth EHL film of the fluid share of the load at the reduced "
        "modulus of that share, the asperities carrying the rest; thicker than the smooth-EHL film",
    ),
}


@fill(_DOC)
def film_summary(contact, healthy: MeshCurve, cracked: MeshCurve, label: str) -> dict:
    """The ``film`` entry of the summary: which film, its definition and its range (m) over every
    tooth pair in contact during the revolution, healthy and cracked.

    Parameters
    ----------
    contact : ContactModel
        The lubricated contact model of the run.
    %(healthy)s
    label : str
        Model label (:func:`itvms.stiffness.model_label`).

    Returns
    -------
    film_summary : dict
        Film name, definition and its range, m, healthy and cracked.
    """
    quantity, definition = FILM_DEFINITIONS[label]
    lo_c, hi_c = contact.film_range(cracked)
    lo_h, hi_h = contact.film_range(healthy)
    return {
        "quantity": quantity,
        "definition": definition,
        "healthy_min_m": lo_h,
        "healthy_max_m": hi_h,
        "cracked_min_m": lo_c,
        "cracked_max_m": hi_c,
    }


@fill(_DOC)
def partner_effect(healthy: MeshCurve, cracked: MeshCurve, contact) -> dict[str, float]:
    """Load and film of the healthy tooth pair meshing beside the cracked one (double contact).

    The paper (abstract, section 3.1) states that, combined with the healthy tooth, the crack raises
    the contact load and thins the oil film. Here it follows from the load sharing: at the same angle
    the healthy partner of the (softer) cracked pair carries more load than in the healthy mesh, so its
    film is thinner. Returned: the largest relative load increase and film change of the partner (%).

    Parameters
    ----------
    %(healthy)s
    contact : ContactModel or None
        The lubricated contact model (None: dry, no film).

    Returns
    -------
    partner_effect : dict
        The largest relative load increase and film change of the partner pair, %.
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


def excitation_record(relief: TipRelief, normal_load: float) -> dict:
    """The ``excitation`` entry of the table metadata: unit, definition and the relief it comes from.

    Parameters
    ----------
    relief : itvms.modification.TipRelief
        The tip relief (SI).
    normal_load : float
        Total normal mesh force at which the excitation is evaluated, N.

    Returns
    -------
    excitation_record : dict
        Unit (m), definition, the relief (kind, gear, amount m, length m) and the normal load, N.
    """
    return {
        "unit": "m",
        "definition": "e = delta - F/k_m: loaded static transmission error minus the elastic approach of "
        "the loaded pairs (Ozguven & Houser 1988), so that F = k_m (delta - e); dynamics evaluates it at "
        "the nominal mesh force",
        "relief": {
            "kind": relief.kind,
            "gear": relief.gear,
            "amount_m": relief.amount,
            "length_m": relief.length,
        },
        "normal_load_N": float(normal_load),
    }
