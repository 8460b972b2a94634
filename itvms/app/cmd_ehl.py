"""``itvms ehl``: solve the line-contact EHL problem at the pitch point (or a given point)."""

from __future__ import annotations

import argparse
import json
import sys

from itvms.assembly import assemble
from itvms.config import Config
from itvms.contact.ehl.lubricant import lubricant_laws
from itvms.contact.ehl.operating import pitch_point_conditions
from itvms.contact.ehl.solver import solve_line_contact
from itvms.plausibility import check_ehl_work

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``itvms ehl`` options to ``parser``."""
    parser.add_argument(
        "--w",
        type=float,
        default=None,
        metavar="N_PER_M",
        help="load per unit face width, N/m (default: pitch point of the config)",
    )
    parser.add_argument(
        "--R",
        type=float,
        default=None,
        metavar="M",
        help="reduced radius of curvature, m (default: pitch point)",
    )
    parser.add_argument(
        "--u",
        type=float,
        default=None,
        metavar="M_PER_S",
        help="entrainment (mean rolling) speed, m/s (default: pitch point, pure rolling)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace, cfg: Config) -> int:
    """Solve and print h_central, h_min [m], p_max [Pa], iterations, residual and wall time."""
    a = assemble(cfg)
    check_ehl_work(a.ehl.nodes, lubrication=True)  # the solve is asked for, whatever model.lubrication says
    pp = pitch_point_conditions(a.pair(), a.material, a.operating)
    w = pp.w if getattr(args, "w", None) is None else args.w
    R = pp.R if getattr(args, "R", None) is None else args.R
    u = pp.u if getattr(args, "u", None) is None else args.u
    e, lub = a.ehl, a.lubricant
    res = solve_line_contact(
        w,
        R,
        u,
        pp.E_reduced,
        lubricant_laws(lub),
        nodes=e.nodes,
        x_in=e.x_in,
        x_out=e.x_out,
        tol=e.tolerance,
        max_iter=e.max_iter,
    )
    out = {
        "w_N_per_m": res.w,
        "R_m": res.R,
        "u_m_per_s": res.u,
        "E_reduced_Pa": res.E_reduced,
        "b_hertz_m": res.b_hertz,
        "p_hertz_Pa": res.p_hertz,
        "h_central_m": res.h_central,
        "h_min_m": res.h_min,
        "h_mean_m": res.h_mean,
        "p_mean_Pa": res.p_mean,
        "p_max_Pa": res.p_max,
        "iterations": res.iterations,
        "residual": res.residual,
        "converged": res.converged,
        "wall_s": res.wall_s,
    }
    if getattr(args, "json", False):
        json.dump(out, sys.stdout)
        sys.stdout.write("\n")
    else:
        print(
            f"line-contact EHL: w = {res.w:.6g} N/m, R = {res.R:.6g} m, u = {res.u:.6g} m/s, "
            f"E' = {res.E_reduced:.6g} Pa"
        )
        print(f"  Hertz: b = {res.b_hertz:.6g} m, p_H = {res.p_hertz:.6g} Pa")
        print(f"  h_central = {res.h_central:.6g} m")
        print(f"  h_min     = {res.h_min:.6g} m")
        print(f"  p_max     = {res.p_max:.6g} Pa")
        print(
            f"  iterations = {res.iterations}, residual = {res.residual:.3e}, wall = {res.wall_s * 1e3:.1f} ms"
        )
    return 0
