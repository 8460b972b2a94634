"""The main job's library pieces (``itvms run``): the stiffness curves of the contact models, the
configured tables, the contact-modes figure and the healthy / cracked simulations.

:mod:`itvms.app.mainjob` runs them as steps into a staged output directory and prints; these
functions write files into the directories they are given and return what they computed.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dynamics.result import SimulationResult
from itvms.atomic import atomic_savetxt
from itvms.config import Config
from itvms.pipeline.simulation import simulate_run
from itvms.plots.stiffness import plot_contact_modes, plot_model_comparison
from itvms.stiffness import StiffnessResult, build_table, compute_stiffness
from itvms.table import StiffnessTable

__all__ = ["CONTACT_MODELS", "stiffness_models", "contact_modes_figure", "save_tables", "simulate_pair"]

#: the contact models the main job compares (``[model]`` lubrication / roughness switches)
CONTACT_MODELS = {
    "dry": {"lubrication": False, "roughness": False},
    "lubricated": {"lubrication": True, "roughness": False},
    "lubricated+rough": {"lubrication": True, "roughness": True},
}


def stiffness_models(cfg: Config, out: Path, figs: Path) -> dict[str, Any]:
    """Healthy and cracked stiffness of every :data:`CONTACT_MODELS` entry, root and surface crack.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration (its crack type is replaced by ``root`` and ``surface``).
    out : pathlib.Path
        Directory of the curves ``curves_<type>_crack.csv`` (angle in deg, stiffness in N/m).
    figs : pathlib.Path
        Directory of the figures ``fig6_root_crack_models.png`` and ``fig7_surface_crack_models.png``.

    Returns
    -------
    dict
        ``{crack type: {model label: StiffnessResult.summary()}}`` (stiffness in N/m).
    """
    summary = {}
    for ctype in ("root", "surface"):
        results = {}
        for label, model in CONTACT_MODELS.items():
            results[label] = compute_stiffness(cfg.with_(crack={"type": ctype}, model=model))
        ang = results["dry"].healthy.angle
        cols = [np.degrees(ang)]
        names = ["angle_deg"]
        for label, r in results.items():
            cols += [r.healthy.k, r.cracked.k]
            names += [f"{label}_healthy_N_per_m", f"{label}_{ctype}_cracked_N_per_m"]
        atomic_savetxt(out / f"curves_{ctype}_crack.csv", cols, ",".join(names))
        fig = "fig6_root_crack_models.png" if ctype == "root" else "fig7_surface_crack_models.png"
        plot_model_comparison(figs / fig, results, ctype)
        summary[ctype] = {label: r.summary() for label, r in results.items()}
    return summary


def contact_modes_figure(cfg: Config, path: Path) -> Path:
    """Dry / paper / series I-TVMS of the configured crack (the two modes share one contact map).

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration (its ``model.roughness`` is kept, lubrication switched on for the two modes).
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        The written figure.
    """
    results = {"dry (Hertz)": compute_stiffness(cfg.with_(model=CONTACT_MODELS["dry"]))}
    lub = {"lubrication": True, "roughness": cfg.model.roughness}
    results["paper (default): k_r + k_o"] = compute_stiffness(cfg.with_(model={**lub, "contact": "paper"}))
    results["series: 1/k_H + 1/(k_r + k_o)"] = compute_stiffness(
        cfg.with_(model={**lub, "contact": "series"})
    )
    return plot_contact_modes(path, results)


def save_tables(cfg: Config, tables_dir: Path) -> tuple[StiffnessResult, StiffnessTable, StiffnessTable]:
    """The configured cracked and healthy stiffness tables, saved as ``table_<name>.npz`` and ``.csv``.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration.
    tables_dir : pathlib.Path
        Directory of the table files.

    Returns
    -------
    tuple
        ``(result, cracked, healthy)``: the configured model's :class:`itvms.stiffness.StiffnessResult`
        and the two tables (stiffness in N/m over the pinion angle in rad).
    """
    res = compute_stiffness(cfg)
    table = build_table(cfg, result=res)
    table_h = build_table(cfg, healthy=True)
    for name, t in (("cracked", table), ("healthy", table_h)):
        t.save(tables_dir / f"table_{name}.npz")
        t.to_csv(tables_dir / f"table_{name}.csv")
    return res, table, table_h


def simulate_pair(
    cfg: Config, table: StiffnessTable, table_h: StiffnessTable, quick: bool
) -> dict[str, SimulationResult]:
    """The healthy and cracked simulations with the settings of ``cfg``.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration.
    table, table_h : itvms.table.StiffnessTable
        Cracked and healthy mesh stiffness, N/m.
    quick : bool
        A short run (0.06 s recorded after one warm-up revolution) instead of the configured duration.

    Returns
    -------
    dict
        ``{"healthy": result, "cracked": result}`` (:class:`dynamics.result.SimulationResult`).
    """
    kw: dict[str, Any] = {"duration_s": 0.06, "warmup_revs": 1.0} if quick else {}
    return {name: simulate_run(tab, cfg, **kw) for name, tab in (("healthy", table_h), ("cracked", table))}
