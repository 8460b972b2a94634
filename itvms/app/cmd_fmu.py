"""``itvms fmu build [--table FILE] [--fmi 2|3|both] [--out DIR] [--name ID] [--model NAME]`` (a model of ``dynamics.models.MODELS``)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from dynamics.models import MODELS
from fmu.build import DEFAULT_NAME
from itvms.config import Config
from itvms.errors import ItvmsError
from itvms.pipeline.fmu_build import build_fmus_from_config
from itvms.table import StiffnessTable

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``fmu build`` options to ``parser``."""
    parser.add_argument("action", choices=["build"], help="what to do (build the FMU)")
    parser.add_argument(
        "--table",
        metavar="FILE",
        default=None,
        help="stiffness table (.npz from `itvms stiffness --out T.npz`); default: computed from the config",
    )
    parser.add_argument(
        "--fmi", choices=["2", "3", "both"], default="both", help="FMI version(s) (default both)"
    )
    parser.add_argument("--out", metavar="DIR", default="out/fmu", help="output directory (default out/fmu)")
    parser.add_argument(
        "--name",
        metavar="ID",
        default=DEFAULT_NAME,
        help=f"modelIdentifier and file stem, a C identifier (default {DEFAULT_NAME})",
    )
    parser.add_argument(
        "--model",
        choices=list(MODELS),
        default=None,
        help="vibration model inside the FMU (default: dynamics.model of the config)",
    )


def run(args: argparse.Namespace, cfg: Config | None, table: Any) -> int:
    """Build the FMU(s); print the written paths. Returns the exit code (0 = success).

    ``table`` is used when ``--table`` is not given. The work is
    :func:`itvms.pipeline.fmu_build.build_fmus_from_config` (parameter start values: the same as
    ``itvms simulate``). Errors of this package (``ItvmsError``) are reported on stderr with exit
    code 2.
    """
    try:
        if args.table:
            table = StiffnessTable.load(args.table)
        if table is None:
            print("itvms: error: fmu build: no stiffness table (pass --table FILE)", file=sys.stderr)
            return 2
        fmi: int | str = args.fmi if args.fmi == "both" else int(args.fmi)
        paths = build_fmus_from_config(
            table,
            cfg,
            args.out,
            fmi,
            name=getattr(args, "name", DEFAULT_NAME),
            model=getattr(args, "model", None),
        )
        for path in paths:
            print(path)
    except ItvmsError as exc:
        print(f"itvms: error: fmu build: {exc}", file=sys.stderr)
        return 2
    return 0
