"""The findings of the paper's section 3, measured with this model, in both contact modes.

Zhou et al., "An Improved Mesh Stiffness Model for Cracked Spur Gears Considering Tooth Surface Contact
Characteristics", Machines 2026, 14, 759, section 3 (parameter analysis) and section 4 (conclusions). The
paper's numbers are held back from this copy and its figures give no values the text states, so each
check states the sign of an effect, or which of two effects is larger (the comparative statements), and
measures it. Crack parameters act through the tooth compliance and are measured with the dry model;
surface morphology (G, D), torque and module act through the lubricated rough contact and are measured
with the integrated model in both ``model.contact`` modes ("paper" and "series", side by side). The torque
effect is also compared with ISO 6336-1's light-load factor C_F.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from itvms.app.validation.check import Check, Group
from itvms.app.validation.references import iso6336_stiffness
from itvms.assembly import assemble
from itvms.compliance import FoundationRangeWarning
from itvms.config import CONTACT_MODES, Config
from itvms.pool import run_pool
from itvms.stiffness import compute_stiffness

__all__ = ["trends_group", "modes_group", "Finding", "case_stats", "MODES"]

PAPER = "Zhou et al. (2026), Machines 14, 759"
REGIONS = ("single", "double")
#: the lubricated contact modes measured side by side
MODES: tuple[str, ...] = CONTACT_MODES
#: documented deviation (docs/model/deviations.md): the model's torque effect is of the order of 1 %
TORQUE_DEVIATION = (
    "the contact layer here (k_r + k_o ≈ 1–3e10 N/m, series: with the load-independent Hertz term) is a "
    "few % of the pair compliance, so doubling the torque moves the I-TVMS by ≈ 1 %, less than G and D "
    "(docs/model/deviations.md)"
)


def case_stats(cfg: Config) -> dict:
    """Summary of one stiffness case (region means of the cracked curve, maximal reductions, partner film,
    load conservation of the load sharing)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FoundationRangeWarning)
        res = compute_stiffness(cfg)
    s = res.summary()
    pairs = res.cracked.extras.get("pairs")
    balance = 0.0
    if pairs is not None:
        total = np.bincount(pairs["row"], weights=pairs["load"])
        balance = float(np.max(np.abs(total[total > 0] / res.cracked.normal_load - 1.0)))
    return {
        "single_mean": s["cracked"]["single_region_mean_N_per_m"],
        "double_mean": s["cracked"]["double_region_mean_N_per_m"],
        "mean": s["healthy"]["revolution_mean_N_per_m"],
        "max_reduction_single_pct": s["max_reduction_single_pct"],
        "max_reduction_double_pct": s["max_reduction_double_pct"],
        "partner_film_change_pct_min": s.get("partner_film_change_pct_min"),
        "load_balance": balance,
        "k_cracked": res.cracked.k,
        "k_healthy": res.healthy.k,
    }


def _mode_stats(cfgs: Sequence[Config]) -> list[dict]:
    """:func:`case_stats` of configurations that share one contact map (one worker: the map is cached)."""
    return [case_stats(c) for c in cfgs]


@dataclass(frozen=True)
class Finding:
    """One directional statement of the paper: sweep ``param`` over ``values``, expect the sign ``sign``.

    The measured value is the relative change (last − first)/first of the cracked tooth's mean I-TVMS in
    ``region``; the check passes when every step of the sweep has the sign. ``model``: "dry" or one of
    the integrated modes ("paper", "series").
    """

    section: str
    statement: str
    model: str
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
    # the paper (section 3.7): "keep the other parameters unchanged": the hub bores stay
    return cfg.with_(gear={"module_mm": v})


def _dry_findings() -> list[Finding]:
    F: list[Finding] = []
    for ct in ("root", "surface"):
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
    for ct in ("root", "surface"):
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
    return F


def _contact_findings(quick: bool, mode: str) -> list[Finding]:
    F: list[Finding] = []
    for ct in ("root",) if quick else ("root", "surface"):
        g = (1e-4, 4e-4) if quick else (1e-4, 2e-4, 4e-4)
        d = (2.6, 2.8) if quick else (2.6, 2.7, 2.8)
        t = (50.0, 100.0) if quick else (50.0, 75.0, 100.0)
        m = (2.0, 4.5) if quick else (2.0, 3.0, 4.5)
        for reg in REGIONS:
            F.append(
                Finding(
                    "§3.5",
                    "a larger W–M scale G (rougher surface) lowers the I-TVMS",
                    mode,
                    ct,
                    "G",
                    " mm",
                    g,
                    _surface("G"),
                    reg,
                    -1,
                )
            )
        F.append(
            Finding(
                "§3.5",
                "a larger fractal dimension D raises the I-TVMS in the double-tooth region",
                mode,
                ct,
                "D",
                "",
                d,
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
                    mode,
                    ct,
                    "torque",
                    " N m",
                    t,
                    _torque,
                    reg,
                    +1,
                )
            )
            F.append(
                Finding(
                    "§3.7",
                    "a larger module lowers the I-TVMS at the same torque (bores kept)",
                    mode,
                    ct,
                    "module",
                    " mm",
                    m,
                    _module,
                    reg,
                    -1,
                )
            )
    return F


def _base(cfg: Config, model: str, quick: bool) -> Config:
    if model == "dry":
        return cfg.with_(model={"lubrication": False, "roughness": False, "points_per_mesh": 32})
    flags = {"lubrication": True, "roughness": True, "contact": model}
    if quick:
        # EHL grid 64 nodes: a contact map costs a third and k_c moves by < 0.1 % (same sign for every
        # case), below the smallest step measured here
        return cfg.with_(model={**flags, "points_per_mesh": 16}, ehl={"nodes": 64})
    return cfg.with_(model={**flags, "points_per_mesh": 32}, ehl={"nodes": 128})


def _compute(cfgs: Sequence[Config], workers: int) -> dict[Config, dict]:
    """Stats of every configuration; those that differ only in ``model.contact`` share a worker (and
    so one contact map)."""
    uniq = list(dict.fromkeys(cfgs))
    groups: dict[Config, list[Config]] = {}
    for c in uniq:
        groups.setdefault(c.with_(model={"contact": MODES[0]}), []).append(c)
    items = list(groups.values())
    outs = run_pool(_mode_stats, items, workers=workers if len(items) > 2 else 1)
    return {c: st for it, out in zip(items, outs, strict=True) for c, st in zip(it, out, strict=True)}


def _finding_check(f: Finding, vals: np.ndarray) -> Check:
    steps = np.diff(vals)
    change = float((vals[-1] - vals[0]) / vals[0] * 100.0)
    seq = " → ".join(f"{v:.4g}" for v in vals)
    model = "dry model" if f.model == "dry" else f"integrated model, model.contact = {f.model}"
    return Check(
        f"{f.section} [{f.model}] {f.crack_type} crack, {f.region}-tooth region: {f.statement} "
        f"({f.param} {f.values[0]:g} → {f.values[-1]:g}{f.unit}; mean k {seq} N/m)",
        f"{PAPER}, {f.section}",
        change,
        "increase (> 0, every step)" if f.sign > 0 else "decrease (< 0, every step)",
        change,
        f"sign {'+' if f.sign > 0 else '−'} at every step",
        f"directional statement of the paper ({model}); its numbers are held back, the sign is compared",
        bool(np.all(steps * f.sign > 0.0)),
        "%",
        "trends",
        fails_if="a step of the sweep with the opposite sign (or no change)",
    )


def trends_group(cfg: Config, *, quick: bool = False, workers: int = 2) -> Group:
    """Every finding of section 3 measured with the model (see the module docstring)."""
    findings = _dry_findings() + [f for m in MODES for f in _contact_findings(quick, m)]
    plan = [
        (
            f,
            [
                f.override(
                    _base(cfg, f.model, quick).with_(crack={"type": f.crack_type, "location_pct": None}), v
                )
                for v in f.values
            ],
        )
        for f in findings
    ]
    dry = _base(cfg, "dry", quick)
    extra = {
        (ct, path): dry.with_(crack={"type": ct, "path": path, "location_pct": None})
        for ct in ("root", "surface")
        for path in ("linear", "parabolic")
    }
    integ = {m: _base(cfg, m, quick).with_(crack={"type": "root", "location_pct": None}) for m in MODES}
    all_cfgs = [c for _, cs in plan for c in cs] + list(extra.values()) + list(integ.values())
    stats = _compute([c for c in all_cfgs if not c.model.lubrication], 1)
    stats.update(_compute([c for c in all_cfgs if c.model.lubrication], workers))
    checks = [_finding_check(f, np.array([stats[c][f"{f.region}_mean"] for c in cs])) for f, cs in plan]
    curves = [
        {
            "label": f"{f.section} {f.param} [{f.model}] ({f.crack_type}, {f.region})",
            "x": f.values,
            "k": np.array([stats[c][f"{f.region}_mean"] for c in cs]),
        }
        for f, cs in plan
    ]
    for m in MODES:
        checks += _comparisons(stats, integ[m], m, quick)
    checks += _path_and_type_checks(stats, extra)
    checks += _partner_and_balance_checks(stats, integ)
    return Group(
        "trends",
        "Findings of section 3 (Zhou et al. 2026), both contact modes",
        tuple(checks),
        {"trends": curves},
        _notes(quick),
    )


def _notes(quick: bool) -> str:
    grid = (
        "(EHL 64 nodes, 16 points per mesh; --quick: root crack only, sweep end points)"
        if quick
        else "(EHL 128 nodes, 32 points per mesh)"
    )
    return (
        "Measured value = relative change of the cracked tooth's region-mean I-TVMS from the first to the last "
        "value of the sweep (%); pass = the paper's sign at every step. Dry model (Hertz contact, 32 points per "
        f"mesh) for the crack parameters; integrated model (lubricated + rough) {grid} for G, D, torque and "
        "module, in both model.contact modes ([paper]: k_r + k_o replaces the Hertz contact stiffness; [series]: "
        "Hertz compliance in series with k_r + k_o). Baseline: 40 % depth, 45°, root location 25 %, surface "
        "20 %, 100 N m. A *deviation* row is a documented disagreement with the paper."
    )


def _rel(hi: dict, lo: dict, key: str) -> float:
    return (hi[key] - lo[key]) / lo[key] * 100.0


def _stats_of(stats: dict, cfg: Config) -> dict:
    return stats[cfg] if cfg in stats else case_stats(cfg)


def _comparisons(stats: dict, base: Config, mode: str, quick: bool) -> list[Check]:
    """Comparative statements: G and torque act more in the double region (§3.5, §3.6), torque acts more
    than G and D (§3.6, Tables 5–6), and the torque effect vs ISO 6336-1's light-load factor."""
    ends = {
        "G": (_surface("G"), (1e-4, 4e-4)),
        "D": (_surface("D"), (2.6, 2.8)),
        "torque": (_torque, (50.0, 100.0)),
    }
    eff = {}
    for name, (ov, (a, b)) in ends.items():
        lo, hi = _stats_of(stats, ov(base, a)), _stats_of(stats, ov(base, b))
        eff[name] = {r: _rel(hi, lo, f"{r}_mean") for r in REGIONS} | {"mean": _rel(hi, lo, "mean")}
    out = []
    for sec, name, sign in (("§3.5", "G", -1), ("§3.6", "torque", +1)):
        d_s, d_d = eff[name]["single"], eff[name]["double"]
        diff = float(sign * (d_d - d_s))
        out.append(
            Check(
                f"{sec} [{mode}] root crack: {name} acts more in the double-tooth than in the single-tooth region "
                f"(change single {d_s:+.2f} %, double {d_d:+.2f} %)",
                f"{PAPER}, {sec}",
                diff,
                "|double| − |single| > 0",
                diff,
                "> 0",
                f"comparative statement of the paper (integrated model, model.contact = {mode})",
                bool(diff > 0.0 and d_s * sign > 0.0),
                "% points",
                "trends",
                fails_if="|double-region change| ≤ |single-region change|, or the single-region change of the wrong sign",
            )
        )
    t = min(abs(eff["torque"][r]) for r in REGIONS)
    rough = max(abs(eff[k][r]) for k in ("G", "D") for r in REGIONS)
    out.append(
        Check(
            f"§3.6, Tables 5–6 [{mode}] root crack: torque 50 → 100 N m acts more than the surface parameters "
            f"(smallest torque change {t:.2f} %, largest G/D change {rough:.2f} %)",
            f"{PAPER}, §3.6 ('more obvious than the foregoing parameters') and §3.7 (Tables 5–6: module and "
            "torque strongest)",
            float(t - rough),
            "> 0",
            float(t - rough),
            "> 0",
            "comparative statement of the paper on magnitudes (its only quantitative statement in the text)",
            bool(t > rough),
            "% points",
            "trends",
            fails_if="the smallest torque effect ≤ the largest G or D effect",
            known_deviation=TORQUE_DEVIATION,
        )
    )
    out.append(_iso_light_load_check(base, eff["torque"]["mean"], mode))
    return out


def _iso_light_load_check(base: Config, ours_pct: float, mode: str) -> Check:
    """Torque 50 → 100 N m: change of the mean mesh stiffness vs ISO 6336-1's C_F = [(F_t/b)/100]^0.25."""
    a = assemble(base)
    z1, r_p = a.gear.z1, 0.5 * a.gear.z1 * a.gear.module
    b = a.gear.face_width
    iso = [
        iso6336_stiffness(
            z1, a.gear.z2, a.gear.x1, a.gear.x2, 1.55, b, line_load_N_mm=T / r_p / b * 1e-3
        ).c_gamma_alpha
        for T in (50.0, 100.0)
    ]
    ref = (iso[1] / iso[0] - 1.0) * 100.0
    ratio = ours_pct / ref
    return Check(
        f"[{mode}] torque 50 → 100 N m: change of the healthy mean mesh stiffness ({ours_pct:+.2f} %) vs ISO "
        f"6336-1's light-load factor C_F ({ref:+.2f} %), ratio ours/ISO",
        "ISO 6336-1:2019 clause 9 (method B): c′ × C_F, C_F = [(F_t/b)/100 N/mm]^0.25 below 100 N/mm",
        float(ratio),
        1.0,
        float(ratio),
        "[0.5, 2]",
        "the order of magnitude of the load effect ISO's design factor states for this pair and face width "
        "(an empirical factor: only its order is compared)",
        bool(0.5 <= ratio <= 2.0),
        "",
        "trends",
        fails_if="ratio < 0.5 or > 2",
        known_deviation=TORQUE_DEVIATION,
    )


def _path_and_type_checks(stats: dict, extra: dict) -> list[Check]:
    """§3.1: linear and parabolic paths almost overlap; conclusion (3): root attenuates more than surface."""
    out = []
    for ct in ("root", "surface"):
        lin, par = stats[extra[(ct, "linear")]], stats[extra[(ct, "parabolic")]]
        diff = np.abs(lin["k_cracked"] - par["k_cracked"])
        rel = float(np.max(diff / lin["k_cracked"]) * 100.0)
        effect = float(np.max(lin["k_healthy"] - lin["k_cracked"]))
        ok = rel < 2.0 and float(np.max(diff)) < 0.25 * effect and float(np.max(diff)) > 0.0
        out.append(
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
                fails_if="max |Δk|/k ≥ 2 %, or ≥ ¼ of the crack effect, or exactly 0 (paths not distinguished)",
            )
        )
    for reg in REGIONS:
        r_root = stats[extra[("root", "linear")]][f"max_reduction_{reg}_pct"]
        r_surf = stats[extra[("surface", "linear")]][f"max_reduction_{reg}_pct"]
        out.append(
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
                fails_if="root reduction ≤ surface reduction",
            )
        )
    return out


def _partner_and_balance_checks(stats: dict, integ: dict) -> list[Check]:
    """Conclusion (2): the crack thins the film of the healthy partner; the load sharing conserves the load."""
    out = []
    for m, c in integ.items():
        s = stats[c]
        film = s["partner_film_change_pct_min"]
        out.append(
            Check(
                f"conclusion (2) [{m}]: the crack thins the oil film of the healthy partner tooth (largest change)",
                f"{PAPER}, abstract and conclusion (2)",
                float(film),
                "decrease (< 0)",
                float(film),
                "sign −",
                "the partner carries more of the load, and the EHL film of a line contact thins with load",
                bool(film < 0.0),
                "%",
                "trends",
                fails_if="film change ≥ 0",
            )
        )
        out.append(
            Check(
                f"[{m}] load sharing: Σ pair loads / F − 1, worst angle of the revolution (cracked mesh)",
                "equilibrium of the mesh: the pairs in contact carry the mesh force F = T / r_b1 together",
                float(s["load_balance"]),
                0.0,
                float(s["load_balance"]),
                "≤ 1e-9",
                "the load-sharing fixed point is iterated to a relative change < 1e-10",
                bool(s["load_balance"] <= 1e-9),
                "",
                "trends",
                kind="consistency",
                fails_if="|Σ F_i / F − 1| > 1e-9",
            )
        )
    return out


class _RigidLayer:
    """An interface of zero compliance (an infinitely stiff asperity + film layer)."""

    load_dependent = False

    def compliance(self, s, load):
        return np.zeros(np.shape(s))


def modes_group(cfg: Config, *, quick: bool = False) -> Group:
    """The contact modes side by side at the baseline (dry, paper, series) and the series mode's dry
    limit (a rigid interface layer gives the dry model exactly)."""
    from itvms.contact.conjunction import SeriesContact
    from itvms.contact.hertz import dry_hertz_stiffness
    from itvms.mesh import build_mesh_model, mesh_stiffness

    rows = []
    for m in ("dry", *MODES):
        base = _base(cfg, m, quick)
        lo, hi = case_stats(base.with_(operating={"torque_Nm": 50.0})), case_stats(base)
        rows.append((m, hi, _rel(hi, lo, "single_mean"), _rel(hi, lo, "double_mean")))
    a = assemble(_base(cfg, "dry", quick))
    pair = a.pair()
    k_h = dry_hertz_stiffness(a.material.E, a.material.nu, a.gear.face_width)
    ppm = a.model.points_per_mesh
    dry = mesh_stiffness(build_mesh_model(pair, a.material, a.crack, a.operating.torque, None), ppm)
    rigid = build_mesh_model(pair, a.material, a.crack, a.operating.torque, SeriesContact(_RigidLayer(), k_h))
    err = float(np.max(np.abs(mesh_stiffness(rigid, ppm).k / dry.k - 1.0)))
    check = Check(
        "series mode with a rigid interface layer (k_r + k_o → ∞) vs the dry model: max |k/k_dry − 1|",
        "1/k_c = 1/k_h + 1/(k_r + k_o) → 1/k_h (itvms.contact.conjunction)",
        err,
        0.0,
        err,
        "≤ 1e-12",
        "the same Hertz compliance in both: only rounding may differ",
        bool(err <= 1e-12),
        "",
        "modes",
        kind="consistency",
        fails_if="|k/k_dry − 1| > 1e-12",
    )
    table = "\n".join(
        f"| {m} | {s['mean']:.4e} | {s['single_mean']:.4e} | {s['double_mean']:.4e} | {ds:+.2f} % / {dd:+.2f} % |"
        for m, s, ds, dd in rows
    )
    notes = (
        "Baseline (root crack 40 %, 45°; 100 N m) in each contact model: healthy mean over the revolution, "
        "cracked single/double region means (N/m), and their change from 50 to 100 N m.\n\n"
        "| model | healthy mean | cracked single mean | cracked double mean | torque 50 → 100 N m (single / double) |\n"
        "|---|---:|---:|---:|---:|\n" + table
    )
    return Group("modes", "Contact modes side by side: dry, paper (default), series", (check,), {}, notes)
