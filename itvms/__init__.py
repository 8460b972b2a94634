"""itvms: integrated time-varying mesh stiffness of cracked spur gears.

The numerical core (geometry, tooth compliance, cracks, contact, EHL, tables) is pure numpy/scipy;
file I/O and plotting live at the edges; the command line, the main job and the study runner are
the face :mod:`itvms.app` (the core never imports it, nor :mod:`dynamics` or :mod:`fmu`).

Public API (docs/API.md)::

    import itvms
    cfg = itvms.load_config(overrides=["crack.depth_pct=50"])
    res = itvms.compute_stiffness(cfg)            # healthy and cracked curves, res.summary()
    table = itvms.build_table(cfg)                # StiffnessTable for the dynamics and the FMU

The names below are resolved lazily (PEP 562 module ``__getattr__``): ``import itvms.table`` (as
:mod:`dynamics` and :mod:`fmu` do) runs this file, and must not pull in the config, the assembly or
the stiffness model with it.
"""

from __future__ import annotations

import importlib

from itvms._version import __version__
from itvms.errors import ConfigError, ConvergenceError, CrackError, GeometryError, ItvmsError, TableError

#: public name -> module that defines it (imported on first access)
_LAZY = {
    "Config": "itvms.config",
    "load_config": "itvms.config",
    "Assembly": "itvms.assembly",
    "assemble": "itvms.assembly",
    "StiffnessResult": "itvms.stiffness",
    "compute_stiffness": "itvms.stiffness",
    "build_table": "itvms.stiffness",
    "StiffnessTable": "itvms.table",
}

#: the errors of the package's API (docs/API.md), imported above
_ERRORS = (ItvmsError, ConfigError, GeometryError, CrackError, ConvergenceError, TableError)

__all__ = ["__version__", *_LAZY, *(e.__name__ for e in _ERRORS)]


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'itvms' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later lookups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
