"""``itvms fmu build [--table FILE] [--fmi 2|3|both] [--out DIR]``."""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["add_arguments", "run", "params_from_config"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``fmu build`` options to ``parser``."""
    parser.add_argument("action", choices=["build"], help="what to do (build the FMU)")
    parser.add_argument(
        "--table",
        metavar="FILE",
        default=None,
        help="stiffness table (.npz from `itvms table`); default: the table passed by the caller",
    )
    parser.add_argument(
        "--fmi", choices=["2", "3", "both"], default="both", help="FMI version(s) (default both)"
    )
    parser.add_argument("--out", metavar="DIR", default="out/fmu", help="output directory (default out/fmu)")


def params_from_config(cfg: Any) -> dict[str, float]:
    """FMU parameter / input start values from a run configuration (``itvms.config.Config``).

    Same values as ``itvms simulate`` (:func:`dynamics.params.parameters_from_table` with
    ``cfg.dynamics`` and ``cfg.operating``).
    """
    d, op = cfg.dynamics, cfg.operating
    torque = float(op.torque_Nm)
    return {
        "mesh_damping_ratio": float(d.mesh_damping_ratio),
        "bearing_stiffness": float(d.bearing_stiffness_N_m),
        "bearing_damping": float(d.bearing_damping_N_s_m),
        "backlash": float(d.backlash_um) * 1e-6,
        "ste_amplitude": float(getattr(d, "ste_amplitude_um", 0.0)) * 1e-6,
        "speed_pinion": float(op.speed_rpm) * 2.0 * 3.141592653589793 / 60.0,
        "torque_drive": torque,
    }


def run(args: argparse.Namespace, cfg: Any, table: Any) -> int:
    """Build the FMU(s); print the written paths. Returns the exit code (0 = success).

    ``table`` is used when ``--table`` is not given. Errors of this package (``ItvmsError``) are
    reported on stderr with exit code 2.
    """
    from fmu.build import build_fmu
    from itvms.errors import ItvmsError

    try:
        if args.table:
            from itvms.table import StiffnessTable

            table = StiffnessTable.load(args.table)
        if table is None:
            print("itvms fmu build: no stiffness table (pass --table FILE)", file=sys.stderr)
            return 2
        if cfg is not None and getattr(cfg.dynamics, "model", "6dof") != "6dof":
            print(
                f"itvms fmu build: note: the FMU implements the 6dof model (config asks for "
                f"{cfg.dynamics.model})",
                file=sys.stderr,
            )
        params = params_from_config(cfg) if cfg is not None else None
        if params is not None:
            rb1 = float(table.metadata["geometry"]["base_radius1_m"])
            rb2 = float(table.metadata["geometry"]["base_radius2_m"])
            params["torque_load"] = params["torque_drive"] * rb2 / rb1
        fmi: int | str = args.fmi if args.fmi == "both" else int(args.fmi)
        for path in build_fmu(table, params, args.out, fmi):
            print(path)
    except ItvmsError as exc:
        print(f"itvms fmu build: {exc}", file=sys.stderr)
        return 2
    return 0
