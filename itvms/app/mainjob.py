"""``itvms run``: the main job on the configured pair (default: the paper's Table 1 baseline).

Writes into the output directory::

    stiffness/   curves (CSV) of dry / lubricated / lubricated+rough, healthy and cracked, root and
                 surface crack (paper Figs 6-7 analogues as PNG in figures/)
    tables/      the configured cracked and healthy stiffness tables (.npz + .csv)
    figures/     stiffness figures, W-M surfaces (Figs 3d, 14, 16), vibration overview
    sim/         healthy and cracked time histories and diagnostic views in one MCAP file (run.mcap +
                 its Lichtblick/Foxglove layout) and one rerun recording (run.rrd)
    fmu/         the FMI 2.0 and 3.0 FMUs of the cracked pair
    summary.json, summary.md

Part of the face (:mod:`itvms.app`): it runs the pieces of :mod:`itvms.pipeline.job` (and the simulate
and FMU pipelines) as steps into a staged output directory, and prints.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from tqdm import tqdm

from dynamics.indicators import names
from dynamics.overview_plots import save_overview
from fmu.compile import host_target
from itvms.app import messages
from itvms.app.outdir import staged_output
from itvms.app.steps import Steps
from itvms.assembly import assemble
from itvms.atomic import atomic_write_text
from itvms.config import Config
from itvms.pipeline.fmu_build import build_fmus_from_config, c_compiler
from itvms.pipeline.job import contact_modes_figure, save_tables, simulate_pair, stiffness_models
from itvms.pipeline.simulation import finite_or_none, summary, write_logs
from itvms.plots.stiffness import plot_healthy_cracked
from itvms.plots.surfaces import plot_surfaces

__all__ = ["run_main_job"]

#: diagnostics shown in summary.md: the indicator registry (dynamics.indicators.INDICATORS)
INDICATORS = names()


class _Progress:
    """Step counter on stderr (tqdm when available and on a terminal)."""

    def __init__(self, total: int):
        self.bar = tqdm(total=total, file=sys.stderr, desc="itvms run", unit="step", leave=True)

    def step(self, what: str) -> None:
        self.bar.set_postfix_str(what)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


#: the glossary of summary.md: (quantity, definition)
GLOSSARY = (
    (
        "revolution mean / min / max",
        "mesh stiffness k(θ) (N/m) over one whole revolution of the cracked gear, every sample",
    ),
    (
        "meshing-interval mean / min / max",
        "k(θ) over the interval in which the cracked tooth is in contact (the same samples for the "
        "healthy and the cracked curve; with no crack the two are equal)",
    ),
    (
        "single / double region mean",
        "mean of k(θ) over the single- (one pair) and double-contact (two pairs) parts of that interval",
    ),
    (
        "max reduction single / double %",
        "largest (k_healthy − k_cracked)/k_healthy × 100 at one angle in the single / double region",
    ),
    (
        "film: ehl_mean_film_thickness",
        "model *lubricated*: mean film thickness over the Hertz zone of the smooth-surface isothermal "
        "EHL line-contact solution at each tooth pair's contact point and load (range over the revolution)",
    ),
    (
        "film: mean_plane_separation",
        "model *lubricated+rough*: gap between the mean planes of the rough surfaces from Johnson load "
        "sharing (the smooth EHL film of the fluid share of the load; the asperities carry the rest), "
        "so it is larger than the smooth film",
    ),
    (
        "measured",
        "the vibration signal as an accelerometer and a DAQ record it (dynamics.acquisition): anti-alias "
        "FIR with the second derivative of the simulated displacement, decimated to dynamics.rate_hz, plus "
        "the background of the sensor and of the rest of the machine ([sensor]; settings under Measurement)",
    ),
    ("rms, peak_to_peak", "of the measured signal (its name and unit in the table), over the record"),
    ("kurtosis, crest_factor", "4th standardised moment and peak/rms of the measured signal (-)"),
    (
        "fm0, fm4, na4, nb4, er",
        "indicators of the time-synchronous average of the cracked gear, order-tracked from a once-per-"
        "revolution tachometer (Stewart 1977; Zakrajsek et al. 1993; Lebold et al. 2000): peak-to-peak over "
        "the mesh-harmonic sum, kurtosis of the difference signal, normalised kurtosis of the residual, "
        "kurtosis of the envelope about the mesh order, energy ratio (-)",
    ),
    (
        "difference_rms_ratio",
        "RMS of the difference signal / RMS of the TSA (-); ~1e-7 for a noiseless healthy pair",
    ),
    (
        "ideal",
        "the same of the noiseless simulated signal point-sampled at the output rate; FM4, NA4 and NB4 are "
        "undefined there (the remainder after the meshing components is integration residue)",
    ),
    ("dte_pp, dte_mean", "peak-to-peak and mean dynamic transmission error (m)"),
)


def _write_md(path: Path, s: dict) -> None:
    st = s["stiffness"]
    lines = [
        "# itvms run — summary",
        "",
        f"Configuration: {s['configuration']}; crack: {s['crack']}. Wall time {s['wall_s']:.1f} s.",
        "",
        "## Mesh stiffness (N/m)",
        "",
        "Healthy (H) and cracked (C) over the same windows (see the glossary).",
        "",
        "| crack | model | revolution mean H | revolution mean C | meshing-interval mean H "
        "| meshing-interval mean C | single region H | single region C | double region H "
        "| double region C | max reduction single % | max reduction double % |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    keys = (
        "revolution_mean_N_per_m",
        "meshing_interval_mean_N_per_m",
        "single_region_mean_N_per_m",
        "double_region_mean_N_per_m",
    )
    for ctype, models in st.items():
        for label, m in models.items():
            cells = [f"{m[w][k]:.4e}" for k in keys for w in ("healthy", "cracked")]
            lines.append(
                f"| {ctype} | {label} | {' | '.join(cells)} | "
                f"{m['max_reduction_single_pct']:.2f} | {m['max_reduction_double_pct']:.2f} |"
            )
    film = s["configured_model"].get("film")
    if film:
        lines.append(
            f"\nFilm of the configured model ({s['configured_model']['model']}), `{film['quantity']}`: "
            f"healthy {film['healthy_min_m'] * 1e6:.3f}–{film['healthy_max_m'] * 1e6:.3f} µm, cracked "
            f"{film['cracked_min_m'] * 1e6:.3f}–{film['cracked_max_m'] * 1e6:.3f} µm ({film['definition']})."
        )
    lines += _dynamics_md(s.get("dynamics"))
    f = s.get("fmu", {})
    lines += ["", "## FMU", ""]
    if f.get("status") == "skipped":
        lines.append(f"Skipped: {f['reason']}")
    elif f.get("status") == "failed":
        lines.append(f"Failed: {f['error']} ({f['hint']})")
    else:
        lines += [f"- `{p}`" for p in f.get("files", [])]
    lines += _steps_md(s["steps"])
    lines += ["", "## Glossary", "", "| quantity | definition |", "|---|---|"]
    lines += [f"| {q} | {d} |" for q, d in GLOSSARY]
    lines += ["", "## Files", ""] + [f"- `{p}`" for p in s["files"]]
    atomic_write_text(path, "\n".join(lines) + "\n")


def _dynamics_md(dyn: dict | None) -> list[str]:
    """The vibration section of summary.md: measured and ideal indicators, the measurement chain."""
    if not dyn:
        return []
    lines: list[str] = []
    h_all, c_all = dyn["healthy"], dyn["cracked"]
    lines += [
        "",
        "## Vibration (configured crack)",
        "",
        "| indicator | signal | unit | healthy (measured) | cracked (measured) | healthy (ideal) | cracked (ideal) |",
        "|---|---|---|---|---|---|---|",
    ]
    for k in INDICATORS:
        h, c = h_all["indicators"][k], c_all["indicators"][k]
        hi, ci = h_all["ideal_indicators"][k], c_all["ideal_indicators"][k]
        lines.append(
            f"| {k} | {c['signal']} | {c['unit']} | {_fmt(h['value'])} | {_fmt(c['value'])} "
            f"| {_fmt_ideal(hi)} | {_fmt_ideal(ci)} |"
        )
    m = c_all["measurement"]
    aa, bg = m["antialias"], m["background"]
    noise = (
        f"SNR {bg['snr_dB']:g} dB"
        if "snr_dB" in bg
        else f"{bg['total_density_m_s2_rtHz']:.3g} (m/s²)/√Hz ({bg['rms_m_s2']:.3g} m/s² rms)"
    )
    rec = (
        f" Record: {c_all['duration_s']:g} s = {c_all['revolutions']} revolutions of the cracked gear "
        f"(the TSA-based indicators depend on it), {c_all['points_per_revolution']} points per revolution."
    )
    lines.append(f"\nMesh frequency {c_all['mesh_frequency_hz']:.6g} Hz.{rec}")
    lines.append(
        f"\nMeasurement: {m['signal']} at {m['daq_rate_hz']:g} Hz; internal {aa['internal_rate_hz']:g} Hz, "
        f"anti-alias FIR {aa['taps']} taps, pass band to {aa['passband_hz']:g} Hz, "
        f"{aa['achieved_attenuation_db']:.1f} dB from {aa['stopband_hz']:g} Hz; background {noise}; "
        f"ADC ±{m['range_m_s2']:.4g} m/s², {m['adc_bits']} bits."
    )
    return lines


def _steps_md(steps: list[dict]) -> list[str]:
    """The steps table of summary.md (what failed or was skipped, why, and what to do)."""
    failed = [o["name"] for o in steps if o["status"] == "failed"]
    head = f"{len(failed)} step(s) failed: {', '.join(failed)}." if failed else "Every step succeeded."
    lines = ["", "## Steps", "", head, "", "| step | status | error / reason | hint |", "|---|---|---|---|"]
    for o in steps:
        err = str(o.get("error", "")).replace("|", "\\|").replace("\n", " ")
        lines.append(f"| {o['name']} | {o['status']} | {err} | {o.get('hint', '')} |")
    return lines


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.5g}"


def _fmt_ideal(entry: dict) -> str:
    return "undefined" if "undefined" in entry else _fmt(entry["value"])


#: why the FMU step is skipped without a compiler, and what to do
_NO_COMPILER = (
    "no C compiler found ({cc} is not on PATH); the FMU compiles its model in C: install gcc (or cc) "
    "and rerun, or run `itvms fmu build` later"
)
_FMU_HINT = (
    "the FMU compiles its model in C: check the compiler (`gcc --version`), or run `itvms fmu build` later"
)


def _build_fmus(table, cfg: Config, out: Path, final: Path) -> dict:
    """The FMU step into ``out`` (staging directory of ``final``): the built FMUs."""
    paths = build_fmus_from_config(table, cfg, out, "both")
    for p in paths:
        print(final / Path(p).name)
    return {"status": "built", "files": [str(Path(p).name) for p in paths]}


def _fmu_step(steps: Steps, tables, cfg: Config, out: Path, final: Path) -> dict:
    """Run (or skip, without a C compiler) the FMU step; the summary's ``fmu`` entry."""
    if c_compiler() is None:
        reason = _NO_COMPILER.format(cc=host_target().cc)
        steps.skip("FMU", reason)
        return {"status": "skipped", "reason": reason}
    if tables is None:
        steps.skip("FMU", "needs the step 'tables', which did not succeed")
        return {"status": "skipped", "reason": "no stiffness table"}
    built = steps.run("FMU", lambda: _build_fmus(tables[1], cfg, out, final), hint=_FMU_HINT)
    if built is None:
        return {"status": "failed", "error": steps.failed[-1].error, "hint": _FMU_HINT}
    return built


def run_main_job(cfg: Config, out: Path, *, quick: bool = False) -> int:
    """Run the main job into ``out``; returns the exit code.

    The files are written into a fresh staging directory beside ``out`` that replaces ``out`` when the
    job completes; a second run into the same ``out`` meanwhile is refused (:mod:`itvms.app.outdir`,
    ``docs/INTERFACES.md``). A failing step (a figure, the logs, the FMU build ...) fails alone
    (:mod:`itvms.app.steps`): the others' outputs are published with the failure listed in the
    summary, and the exit code is :data:`~itvms.app.steps.EXIT_COMPLETED_WITH_FAILURES` (3). An
    interruption or a storage fault publishes nothing (the previous result stays).
    """
    t0 = time.perf_counter()
    out = Path(out)
    with staged_output(out) as stage:
        steps = _run_into(cfg, stage, out, quick=quick, t0=t0)
    failed = [o.name for o in steps.failed]
    tail = f"; {len(failed)} step(s) failed: {', '.join(failed)} (see summary.md)" if failed else ""
    print(
        f"itvms run: wrote {out}/ in {time.perf_counter() - t0:.1f} s (summary: {out / 'summary.md'}){tail}"
    )
    return steps.exit_code()


def _run_into(cfg: Config, out: Path, final: Path, *, quick: bool, t0: float) -> Steps:
    """The main job's files, written into ``out`` (the staging directory of ``final``); its steps."""
    dirs = {k: out / k for k in ("stiffness", "tables", "figures", "sim", "fmu")}
    for d in dirs.values():
        d.mkdir(parents=True, exist_ok=True)
    steps = Steps("itvms run")
    prog = _Progress(total=6)
    try:
        st = steps.run("stiffness models", lambda: stiffness_models(cfg, dirs["stiffness"], dirs["figures"]))
        prog.step("stiffness models")
        tables = steps.run("tables", lambda: save_tables(cfg, dirs["tables"]))
        figs = dirs["figures"]
        steps.run(
            "stiffness figure",
            lambda: plot_healthy_cracked(figs / "stiffness_configured.png", tables[0]),
            needs=["tables"],
        )
        steps.run("contact modes figure", lambda: contact_modes_figure(cfg, figs / "fig_contact_modes.png"))
        prog.step("tables")
        steps.run("surface figures", lambda: plot_surfaces(figs, seed=assemble(cfg).surface.seed))
        prog.step("surfaces")
        dyn = _dynamics_steps(steps, cfg, tables, dirs, quick)
        prog.step("simulations")
        fmu_step = _fmu_step(steps, tables, cfg, dirs["fmu"], final / "fmu")
        prog.step(f"FMU {fmu_step['status']}")
        _write_summary(out, cfg, t0, st=st, tables=tables, dyn=dyn, fmu_step=fmu_step, steps=steps)
        prog.step("summary")
    finally:
        prog.close()
    return steps


def _dynamics_steps(steps: Steps, cfg: Config, tables, dirs: dict[str, Path], quick: bool) -> dict | None:
    """Simulations, their logs and the vibration figure, each a step; the summary's ``dynamics``."""
    t_start = time.time_ns()  # the run's start: log time = start + simulated time
    res = steps.run("simulations", lambda: simulate_pair(cfg, tables[1], tables[2], quick), needs=["tables"])
    if res is None:
        return None
    runs = [("healthy", res["healthy"], tables[2]), ("cracked", res["cracked"], tables[1])]
    sim = dirs["sim"]
    steps.run("logs", lambda: write_logs(cfg, runs, sim / "run.mcap", sim / "run.rrd", t_start))
    overview = dirs["figures"] / "vibration_overview.png"
    steps.run("vibration figure", lambda: save_overview(res["cracked"], overview, healthy=res["healthy"]))
    return {name: summary(r, cfg, noise_key=name) for name, r in res.items()}


def _write_summary(out: Path, cfg: Config, t0: float, *, st, tables, dyn, fmu_step, steps: Steps) -> None:
    """summary.json and summary.md (what the steps made, and the steps' outcomes)."""
    c = cfg.crack
    s = {
        "configuration": "baseline (Table 1)" if cfg == Config() else "custom",
        "crack": f"{c.type}, depth {c.depth_pct:g} %, angle {c.angle_deg:g} deg, location "
        f"{c.location * 100:g} %, {c.path} path, {c.gear}",
        "configured_model": tables[0].summary() if tables else {},
        "stiffness": st or {},
        "tables": {"cracked": tables[1].content_hash, "healthy": tables[2].content_hash} if tables else {},
        "dynamics": dyn,
        "fmu": fmu_step,
        "steps": [o.to_dict() for o in steps.outcomes],
        "failed_steps": [o.name for o in steps.failed],
        "wall_s": time.perf_counter() - t0,
        "warnings": messages.collected(),
    }
    s["files"] = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    s["files"] += ["summary.json", "summary.md"]
    atomic_write_text(out / "summary.json", json.dumps(finite_or_none(s), indent=1, allow_nan=False))
    _write_md(out / "summary.md", s)
