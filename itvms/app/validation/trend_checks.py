"""The directional findings of the paper's section 3, measured with this model.

Zhou et al., "An Improved Mesh Stiffness Model for Cracked Spur Gears Considering Tooth Surface Contact
Characteristics", Machines 2026, 14, 759, section 3 (parameter analysis) and section 4 (conclusions). The
paper's numbers are not used: each check states the sign of an effect (or which case is larger) and
measures it. Crack parameters act through the tooth compliance and are measured with the dry model;
surface morphology (G, D), torque and module act through the lubricated rough contact and are measured
with the integrated model (lubricated + rough; a coarser EHL grid in ``--quick``).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from itvms.app.validation.check import Check, Group
from itvms.compliance import FoundationRangeWarning
from itvms.config import Config
from itvms.stiffness import compute_stiffness

__all__ = ["trends_group", "Finding", "case_stats"]

PAPER = "Zhou et al. (2026), Machines 14, 759"
REGIONS = ("single", "double")


def case_stats(cfg: Config) -> dict:
    """Summary of one stiffness case (region means of the cracked curve, maximal reductions, partner effect)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FoundationRangeWarning)
        res = compute_stiffness(cfg)
    s = res.summary()
    return {
        "single_mean": s["cracked"]["single_region_mean_N_per_m"],
        "double_mean": s["cracked"]["double_region_mean_N_per_m"],
        "max_reduction_single_pct": s["max_reduction_single_pct"],
        "max_reduction_double_pct": s["max_reduction_double_pct"],
        "partner_load_increase_pct_max": s.get("partner_load_increase_pct_max"),
        "partner_film_change_pct_min": s.get("partner_film_change_pct_min"),
        "k_cracked": res.cracked.k,
        "k_healthy": res.healthy.k,
    }


@dataclass(frozen=True)
class Finding:
    """One directional statement of the paper: sweep ``param`` over ``values``, expect the sign ``sign``.

    The measured value is the relative change (last − first)/first of the cracked tooth's mean I-TVMS in
    ``region``; the check passes when every step of the sweep has the sign.
    """

    section: str
    statement: str
    model: str  # "dry" or "integrated"
    crack_type: str
    param: str
    unit: str
    values: tuple
    override: Callable[[Config, object], Config]
    region: str = "single"
    sign: int = -1


def _crack(key: str):
    def f(cfg: Config, v) -> Config:
        return cfg.with_(crack={key: v})

    return f


def _surface(key: str):
    def f(cfg: Config, v) -> Config:
        return cfg.with_(surface={key: v})

    return f


def _torque(cfg: Config, v) -> Config:
    return cfg.with_(operating={"torque_Nm": v})


def _module(cfg: Config, v) -> Config:
    g = cfg.gear
    s = v / g.module_mm
    # geometric similarity of the blanks: the hub bores scale with the module
    return cfg.with_(
        gear={
            "module_mm": v,
            "bore_radius_mm": g.bore_radius_mm * s,
            "bore_radius2_mm": g.bore_radius2_mm * s,
        }
    )


def _findings(quick: bool) -> list[Finding]:
    F: list[Finding] = []
    types = ("root", "surface")
    for ct in types:
        for reg in REGIONS:
            F.append(
                Finding(
                    "§3.2",
                    "a deeper crack lowers the I-TVMS",
                    "dry",
                    ct,
                    "depth",
                    "%",
                    (30.0, 40.0, 50.0),
                    _crack("depth_pct"),
                    reg,
                    -1,
                )
            )
    for reg in REGIONS:
        F.append(
            Finding(
                "§3.3",
                "a surface crack nearer the tip (location ↑) attenuates less: the I-TVMS rises",
                "dry",
                "surface",
                "location",
                "%",
                (15.0, 20.0, 40.0, 60.0),
                _crack("location_pct"),
                reg,
                +1,
            )
        )
        F.append(
            Finding(
                "§3.3",
                "a root crack nearer the root circle (location ↑, away from the involute) attenuates more: the I-TVMS falls",
                "dry",
                "root",
                "location",
                "%",
                (20.0, 25.0, 40.0),
                _crack("location_pct"),
                reg,
                -1,
            )
        )
    for ct in types:
        for reg in REGIONS:
            F.append(
                Finding(
                    "§3.4",
                    "a larger crack angle raises the I-TVMS",
                    "dry",
                    ct,
                    "angle",
                    "°",
                    (30.0, 45.0, 60.0, 90.0),
                    _crack("angle_deg"),
                    reg,
                    +1,
                )
            )
    int_types = ("root",) if quick else types
    for ct in int_types:
        for reg in REGIONS:
            F.append(
                Finding(
                    "§3.5",
                    "a larger W–M scale G (rougher surface) lowers the I-TVMS",
                    "integrated",
                    ct,
                    "G",
                    " mm",
                    (1e-4, 4e-4) if quick else (1e-4, 2e-4, 4e-4),
                    _surface("G"),
                    reg,
                    -1,
                )
            )
        F.append(
            Finding(
                "§3.5",
                "a larger fractal dimension D raises the I-TVMS in the double-tooth region",
                "integrated",
                ct,
                "D",
                "",
                (2.6, 2.8) if quick else (2.6, 2.7, 2.8),
                _surface("D"),
                "double",
                +1,
            )
        )
        for reg in REGIONS:
            F.append(
                Finding(
                    "§3.6",
                    "a larger torque raises the I-TVMS",
                    "integrated",
                    ct,
                    "torque",
                    " N m",
                    (50.0, 100.0) if quick else (50.0, 75.0, 100.0),
                    _torque,
                    reg,
                    +1,
                )
            )
            F.append(
                Finding(
                    "§3.7",
                    "a larger module lowers the I-TVMS at the same torque",
                    "integrated",
                    ct,
                    "module",
                    " mm",
                    (2.0, 4.5) if quick else (2.0, 3.0, 4.5),
                    _module,
                    reg,
                    -1,
                )
            )
    return F


def _base(cfg: Config, model: str, quick: bool) -> Config:
    if model == "dry":
        return cfg.with_(model={"lubrication": False, "roughness": False, "points_per_mesh": 32})
    if quick:
        # EHL grid 64 nodes: a contact map costs ~0.5 s instead of 1-2 s and k_c moves by < 0.1 %
        # (same sign for every case), below the smallest step measured here
        return cfg.with_(
            model={"lubrication": True, "roughness": True, "points_per_mesh": 16}, ehl={"nodes": 64}
        )
    return cfg.with_(
        model={"lubrication": True, "roughness": True, "points_per_mesh": 32}, ehl={"nodes": 128}
    )


def _compute(cfgs: Sequence[Config], workers: int) -> dict[Config, dict]:
    uniq = list(dict.fromkeys(cfgs))
    if workers > 1 and len(uniq) > 2:
        # contact maps are cached per process: group the cases of one contact configuration together
        with ProcessPoolExecutor(max_workers=workers) as ex:
            return dict(zip(uniq, ex.map(case_stats, uniq), strict=True))
    return {c: case_stats(c) for c in uniq}


def trends_group(cfg: Config, *, quick: bool = False, workers: int = 2) -> Group:
    """Every directional finding of section 3 measured with the model (see the module docstring)."""
    findings = _findings(quick)
    plan: list[tuple[Finding, list[Config]]] = []
    for f in findings:
        base = _base(cfg, f.model, quick).with_(crack={"type": f.crack_type, "location_pct": None})
        plan.append((f, [f.override(base, v) for v in f.values]))
    # extra cases: path overlap, root vs surface at the baseline, partner load/film
    dry = _base(cfg, "dry", quick)
    extra = {
        (ct, path): dry.with_(crack={"type": ct, "path": path, "location_pct": None})
        for ct in ("root", "surface")
        for path in ("linear", "parabolic")
    }
    integ = _base(cfg, "integrated", quick).with_(crack={"type": "root", "location_pct": None})
    all_cfgs = [c for _, cs in plan for c in cs] + list(extra.values()) + [integ]
    # dry cases are cheap: threads of one process would not help (GIL); the integrated ones in a pool
    dry_cfgs = [c for c in all_cfgs if not c.model.lubrication]
    int_cfgs = [c for c in all_cfgs if c.model.lubrication]
    stats = _compute(dry_cfgs, 1)
    stats.update(_compute(int_cfgs, workers))

    checks: list[Check] = []
    curves = []
    for f, cs in plan:
        vals = np.array([stats[c][f"{f.region}_mean"] for c in cs])
        steps = np.diff(vals)
        change = float((vals[-1] - vals[0]) / vals[0] * 100.0)
        ok = bool(np.all(steps * f.sign > 0.0))
        seq = " → ".join(f"{v:.4g}" for v in vals)
        checks.append(
            Check(
                f"{f.section} {f.crack_type} crack, {f.region}-tooth region: {f.statement} "
                f"({f.param} {f.values[0]:g} → {f.values[-1]:g}{f.unit}; mean k {seq} N/m)",
                f"{PAPER}, {f.section}",
                change,
                "increase (> 0, every step)" if f.sign > 0 else "decrease (< 0, every step)",
                change,
                f"sign {'+' if f.sign > 0 else '−'} at every step",
                f"directional statement of the paper ({f.model} model); its numbers are held back, only the sign is compared",
                ok,
                "%",
                "trends",
            )
        )
        curves.append(
            {"label": f"{f.section} {f.param} ({f.crack_type}, {f.region})", "x": f.values, "k": vals}
        )
    # region comparisons of the contact findings: G and torque act more in the double region
    for sec, stmt, ov, vals_, sign in (
        (
            "§3.5",
            "G acts more in the double-tooth than in the single-tooth region",
            _surface("G"),
            (1e-4, 4e-4),
            -1,
        ),
        (
            "§3.6",
            "torque acts more in the double-tooth than in the single-tooth region",
            _torque,
            (50.0, 100.0),
            +1,
        ),
    ):
        base = integ
        lo, hi = stats.get(ov(base, vals_[0])), stats.get(ov(base, vals_[-1]))
        if lo is None or hi is None:  # not in the plan (never with the lists above)
            lo, hi = case_stats(ov(base, vals_[0])), case_stats(ov(base, vals_[-1]))
        d_single = (hi["single_mean"] - lo["single_mean"]) / lo["single_mean"] * 100.0
        d_double = (hi["double_mean"] - lo["double_mean"]) / lo["double_mean"] * 100.0
        diff = float(sign * (d_double - d_single))
        checks.append(
            Check(
                f"{sec} root crack: {stmt} (change single {d_single:+.2f} %, double {d_double:+.2f} %)",
                f"{PAPER}, {sec}",
                diff,
                "|double| − |single| > 0",
                diff,
                "> 0",
                "comparative statement of the paper (integrated model)",
                bool(diff > 0.0 and d_single * sign > 0.0),
                "% points",
                "trends",
            )
        )
    # §3.1 / conclusion (2): linear and parabolic paths almost overlap
    for ct in ("root", "surface"):
        lin, par = stats[extra[(ct, "linear")]], stats[extra[(ct, "parabolic")]]
        diff = np.abs(lin["k_cracked"] - par["k_cracked"])
        rel = float(np.max(diff / lin["k_cracked"]) * 100.0)
        effect = float(np.max(lin["k_healthy"] - lin["k_cracked"]))
        ok = rel < 2.0 and float(np.max(diff)) < 0.25 * effect and float(np.max(diff)) > 0.0
        checks.append(
            Check(
                f"§3.1 {ct} crack: linear and parabolic paths almost overlap, max |Δk|/k "
                f"(max |Δk| = {np.max(diff):.3g} N/m, crack effect {effect:.3g} N/m)",
                f"{PAPER}, §3.1 and conclusion (2)",
                rel,
                "< 2 % and < ¼ of the crack effect",
                rel,
                "< 2 %",
                "'almost overlap': closer to each other than to the healthy curve, and within a plotted line "
                "width (2 % of the 2e8–4e8 N/m axes)",
                bool(ok),
                "%",
                "trends",
            )
        )
    # conclusion (3): a root crack attenuates more than a surface crack
    for reg in REGIONS:
        r_root = stats[extra[("root", "linear")]][f"max_reduction_{reg}_pct"]
        r_surf = stats[extra[("surface", "linear")]][f"max_reduction_{reg}_pct"]
        checks.append(
            Check(
                f"conclusion (3) {reg}-tooth region: a root crack attenuates more than a surface crack "
                f"(max reduction root {r_root:.2f} %, surface {r_surf:.2f} %)",
                f"{PAPER}, §3.6 and conclusion (3)",
                float(r_root - r_surf),
                "root − surface > 0",
                float(r_root - r_surf),
                "> 0",
                "comparative statement of the paper (dry model, baseline crack 40 %, 45°)",
                bool(r_root > r_surf),
                "% points",
                "trends",
            )
        )
    # conclusion (2) / abstract: the crack loads the healthy partner more and thins its film
    s = stats[integ]
    load, film = s["partner_load_increase_pct_max"], s["partner_film_change_pct_min"]
    checks.append(
        Check(
            "conclusion (2): the crack raises the contact load of the healthy partner tooth (max increase)",
            f"{PAPER}, abstract and conclusion (2)",
            float(load),
            "increase (> 0)",
            float(load),
            "sign +",
            "follows from the load sharing, not imposed (integrated model)",
            bool(load > 0.0),
            "%",
            "trends",
        )
    )
    checks.append(
        Check(
            "conclusion (2): … and so thins its oil film (largest film change)",
            f"{PAPER}, abstract and conclusion (2)",
            float(film),
            "decrease (< 0)",
            float(film),
            "sign −",
            "EHL film under the raised partner load (integrated model)",
            bool(film < 0.0),
            "%",
            "trends",
        )
    )
    return Group(
        "trends",
        "Directional findings of section 3 (Zhou et al. 2026)",
        tuple(checks),
        {"trends": curves},
        "Measured value = relative change of the cracked tooth's region-mean I-TVMS from the first to the last "
        "value of the sweep (%); pass = the paper's sign at every step. Dry model (Hertz contact, 32 points per "
        "mesh) for the crack parameters; integrated model (lubricated + rough) for G, D, torque and module "
        + (
            "(EHL 64 nodes, 16 points per mesh; --quick: root crack only, sweep end points)."
            if quick
            else "(EHL 128 nodes, 32 points per mesh)."
        )
        + " Baseline: 40 % depth, 45°, root location 25 %, surface 20 %, 100 N m.",
    )
