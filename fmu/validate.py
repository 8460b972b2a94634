"""Checks of a packed FMU before it is written: :func:`fmpy.validation.validate_fmu` plus the
structure this project promises strict importers (``docs/model/fmu.md``)."""

from __future__ import annotations

import os
import zipfile
from pathlib import Path

from fmu.errors import FMUBuildError

__all__ = ["validate"]


def _own_checks(path: Path, identifier: str, platforms: list[str], suffixes: list[str]) -> list[str]:
    from fmpy import read_model_description

    problems = []
    md = read_model_description(str(path))
    names = set(zipfile.ZipFile(path).namelist())
    for plat, suf in zip(platforms, suffixes, strict=True):
        if f"binaries/{plat}/{identifier}{suf}" not in names:
            problems.append(f"binaries/{plat}/{identifier}{suf} missing")
    for side in (md.modelExchange, md.coSimulation):
        if side is None or side.modelIdentifier != identifier:
            problems.append(f"modelIdentifier must be {identifier!r} for ME and CS")
    outputs = [v for v in md.outputs]
    if any(u.dependencies is None for u in outputs):
        problems.append("every output must declare its dependencies")
    if md.defaultExperiment is None or md.defaultExperiment.tolerance is None:
        problems.append("DefaultExperiment must give a tolerance")
    return problems


def validate(path: str | os.PathLike, identifier: str, platforms: list[str], suffixes: list[str]) -> None:
    """Raise :class:`FMUBuildError` listing every problem found in the FMU at ``path``.

    Parameters
    ----------
    path : path
        The ``.fmu`` file.
    identifier : str
        Expected modelIdentifier.
    platforms : list of str
        Binary platform folders expected.
    suffixes : list of str
        Their library suffixes.
    """
    from fmpy.validation import validate_fmu

    path = Path(path)
    problems = list(validate_fmu(str(path))) + _own_checks(path, identifier, platforms, suffixes)
    if problems:
        raise FMUBuildError(f"validation of {path.name} found problems: " + "; ".join(problems))
