"""The work behind each CLI command (the CLI parses; this module runs)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from itvms.app import cmd_ehl as ehl
from itvms.app import cmd_fmu as fmu
from itvms.app import cmd_studies as studies
from itvms.app import cmd_validate as validate
from itvms.app import mainjob, messages, simulate, sweep
from itvms.app.arguments import parse_loads
from itvms.atomic import atomic_savetxt
from itvms.config import Config
from itvms.ensemble import ensemble_table, run_ensemble
from itvms.plots.stiffness import plot_ensemble, plot_healthy_cracked
from itvms.stiffness import build_table, compute_stiffness
from itvms.table import StiffnessTable

__all__ = ["dispatch"]


def _emit_json(obj) -> None:
    json.dump(obj, sys.stdout, indent=None, allow_nan=False)
    sys.stdout.write("\n")


#: (window label, key prefix) of the stiffness summary rows, each shown for healthy and cracked
_WINDOWS = (
    ("revolution", "revolution"),
    ("cracked-tooth meshing interval", "meshing_interval"),
)


def _print_summary(s: dict) -> None:
    print(
        f"model: {s['model']}   contact ratio {s['contact_ratio']:.4f}   normal load {s['normal_load_N']:.1f} N"
    )
    print("  mesh stiffness, N/m".ljust(48) + f"{'healthy':>11} {'cracked':>11}")
    h, c = s["healthy"], s["cracked"]
    for where, key in _WINDOWS:
        for stat in ("mean", "min", "max"):
            k = f"{key}_{stat}_N_per_m"
            print(f"  {stat} over the {where}:".ljust(48) + f"{h[k]:11.4e} {c[k]:11.4e}")
    for region in ("single", "double"):
        k = f"{region}_region_mean_N_per_m"
        print(f"  mean over the {region}-contact region:".ljust(48) + f"{h[k]:11.4e} {c[k]:11.4e}")
    print(
        f"  max reduction: single {s['max_reduction_single_pct']:.2f} %   double {s['max_reduction_double_pct']:.2f} %"
    )
    if "film" in s:
        f = s["film"]
        print(
            f"  film ({f['quantity']}): healthy {f['healthy_min_m'] * 1e6:.4f} .. {f['healthy_max_m'] * 1e6:.4f} um, "
            f"cracked {f['cracked_min_m'] * 1e6:.4f} .. {f['cracked_max_m'] * 1e6:.4f} um"
        )
        print(f"    = {f['definition']}")


def cmd_stiffness(args, cfg: Config) -> int:
    res = compute_stiffness(cfg)
    summary = res.summary()
    if res.label != "dry":
        # the dry reference model alongside the integrated one (paper Figs 6-7 (a))
        dry = compute_stiffness(cfg.with_(model={"lubrication": False, "roughness": False})).summary()
        summary["dry"] = {
            k: dry[k] for k in ("healthy", "cracked", "max_reduction_single_pct", "max_reduction_double_pct")
        }
    ens = None
    if getattr(args, "ensemble", None) is not None:
        loads = parse_loads(args.loads) if args.out else None
        ens = run_ensemble(cfg, args.ensemble, workers=args.workers, table=bool(args.out), loads_N=loads)
        summary["ensemble"] = {**ens.summary(), "wall_s": ens.wall_s, "workers": ens.workers}
    if args.out:
        loads = parse_loads(args.loads)
        if ens is not None:
            table = ensemble_table(ens, regularise_deg=args.regularise)
        else:
            table = build_table(cfg, loads_N=loads, regularise_deg=args.regularise, result=res)
        table.save(args.out)
        summary["table"] = {"path": str(args.out), "content_hash": table.content_hash}
    if args.csv:
        _write_curves_csv(args.csv, res)
    if args.plot:
        if ens is not None:
            plot_ensemble(args.plot, res, ens)
        else:
            plot_healthy_cracked(args.plot, res)
    summary["warnings"] = messages.merged(summary.get("warnings"))
    if args.json:
        _emit_json(summary)
    else:
        _print_summary(summary)
        if ens is not None:
            _print_ensemble(summary["ensemble"])
    return 0


def _print_ensemble(e: dict) -> None:
    print(
        f"ensemble of {e['n']} roughness realisations (seeds {e['seeds'][0]}..{e['seeds'][-1]}), "
        f"{e['wall_s']:.1f} s on {e['workers']} process(es): mean [p05, p95]"
    )
    for path, b in _band_leaves(e):
        unit = "%" if path.endswith("_pct") else ""
        print(f"  {path:42s} {b['mean']:.5g} [{b['p05']:.5g}, {b['p95']:.5g}] {unit}".rstrip())


def _band_leaves(d: dict, prefix: str = ""):
    """(dotted path, band) of every ``{"mean", "p05", "p95"}`` leaf of an ensemble summary."""
    for k, v in d.items():
        if isinstance(v, dict) and set(v) == {"mean", "p05", "p95"}:
            yield prefix + k, v
        elif isinstance(v, dict):
            yield from _band_leaves(v, f"{prefix}{k}.")


def _write_curves_csv(path, res) -> None:
    header = (
        f"itvms {res.label} mesh stiffness over one revolution of the {res.cracked.angle_gear}\n"
        "angle_deg,angle_rad,k_healthy_N_per_m,k_cracked_N_per_m"
    )
    h = res.healthy
    atomic_savetxt(path, [np.degrees(h.angle), h.angle, h.k, res.cracked.k], header)


def cmd_ehl(args, cfg: Config) -> int:
    return ehl.run(args, cfg)


def _table_for(args, cfg: Config):
    if getattr(args, "table", None):
        return StiffnessTable.load(args.table)
    return build_table(cfg)


def cmd_simulate(args, cfg: Config) -> int:
    table = _table_for(args, cfg)
    healthy = None
    if not getattr(args, "table", None) and cfg.crack.type != "none":
        # computed from the config: simulate the healthy pair too, diagnostics side by side
        healthy = build_table(cfg, healthy=True)
    return simulate.run(args, cfg, table, healthy)


def cmd_fmu(args, cfg: Config) -> int:
    return fmu.run(args, cfg, _table_for(args, cfg))


def cmd_study(args, cfg: Config) -> int:
    return studies.run_cli(args, cfg)


def cmd_run(args, cfg: Config) -> int:
    return mainjob.run_main_job(cfg, Path(args.out), quick=args.quick)


def dispatch(args, cfg: Config) -> int:
    table = {
        "stiffness": cmd_stiffness,
        "ehl": cmd_ehl,
        "simulate": cmd_simulate,
        "fmu": cmd_fmu,
        "study": cmd_study,
        "run": cmd_run,
        "validate": validate.run,
        "sweep": lambda args, cfg: sweep.run(args),
    }
    return table[args.command](args, cfg)
