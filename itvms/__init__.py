"""itvms: integrated time-varying mesh stiffness of cracked spur gears.

The numerical core (geometry, tooth compliance, cracks, contact, EHL, tables) is pure numpy/scipy;
file I/O and plotting live at the edges; the command line, the main job and the study runner are
the face :mod:`itvms.app` (the core never imports it, nor :mod:`dynamics` or :mod:`fmu`).
"""

from __future__ import annotations

from itvms._version import __version__
from itvms.config import Config, load_config
from itvms.errors import ConfigError, ConvergenceError, CrackError, GeometryError, ItvmsError, TableError

__all__ = [
    "__version__",
    "Config",
    "load_config",
    "ItvmsError",
    "ConfigError",
    "GeometryError",
    "CrackError",
    "ConvergenceError",
    "TableError",
]
