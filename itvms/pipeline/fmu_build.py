"""The FMU build from a config: the stiffness table and the config's dynamics parameters -> FMU files.

The library behind ``itvms fmu build`` and the main job's FMU step: the parameter start values are
:func:`itvms.pipeline.simulation.params_for` of the table and the config, the same values as
``itvms simulate``; the ``DefaultExperiment`` and the warm-up (``dynamics.warmup_revs``) those of the
config's run settings, so a plain ``fmpy.simulate_fmu`` reproduces the scipy path (docs/FMU.md).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from dynamics.run import RunSettings
from fmu.build import DEFAULT_NAME, build_fmu
from fmu.compile import host_target
from itvms.assembly import assemble
from itvms.config import Config
from itvms.pipeline.simulation import params_for
from itvms.table import StiffnessTable

__all__ = ["build_fmus_from_config", "c_compiler"]


def build_fmus_from_config(
    table: StiffnessTable,
    cfg: Config | None,
    out: str | Path,
    fmi: int | str = "both",
    *,
    name: str = DEFAULT_NAME,
    model: str | None = None,
) -> list[Path]:
    """Build the FMU(s) of ``table`` with the dynamics parameters of ``cfg``.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness of the pair, N/m over the pinion angle, rad.
    cfg : itvms.config.Config or None
        Run configuration (None: the defaults, the paper's Table 1 baseline).
    out : path
        Output directory of the ``.fmu`` files.
    fmi : {2, 3, "both"}
        FMI version(s).
    name : str
        ``modelIdentifier`` and file stem, a C identifier.
    model : str, optional
        Vibration model of :data:`dynamics.models.MODELS` (None: ``dynamics.model`` of ``cfg``).

    Returns
    -------
    list of pathlib.Path
        The written FMU files (:func:`fmu.build.build_fmu`).
    """
    cfg = Config() if cfg is None else cfg
    params = params_for(table, cfg)
    if model:
        params = params.with_(model=model)
    # the DefaultExperiment and the warm-up of the FMU: the config's run settings (docs/FMU.md)
    run = RunSettings.of(assemble(cfg).dynamics)
    return [Path(p) for p in build_fmu(table, params, out, fmi, name=name, run=run)]


def c_compiler() -> str | None:
    """Path of the C compiler the FMU build calls (:func:`fmu.compile.host_target`).

    Returns
    -------
    str or None
        The compiler's path, None when it is not on ``PATH``.
    """
    return shutil.which(host_target().cc)
