"""``itvms fmu build [--table FILE] [--fmi 2|3|both] [--out DIR] [--name ID]``."""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["add_arguments", "run"]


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
    parser.add_argument("--name", metavar="ID", default="itvms_gear", help="modelIdentifier and file stem")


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
        from dynamics.params import parameters_from_table

        if cfg is None:
            params = parameters_from_table(table)
        else:
            op = cfg.operating
            params = parameters_from_table(
                table, cfg.dynamics, torque_Nm=op.torque_Nm, speed_rpm=op.speed_rpm
            )
        fmi: int | str = args.fmi if args.fmi == "both" else int(args.fmi)
        for path in build_fmu(table, params, args.out, fmi, name=getattr(args, "name", "itvms_gear")):
            print(path)
    except ItvmsError as exc:
        print(f"itvms fmu build: {exc}", file=sys.stderr)
        return 2
    return 0
