"""The vibration models of docs/model/dynamics.md as FMUs (FMI 2.0 / 3.0, ME + CS, compiled C).

Public API: :func:`fmu.build.build_fmu` (``table``, ``params``, ``out_dir``, ``fmi``, ``name=``,
``model=`` ...), :func:`fmu.tablefile.write_table_file`. See docs/model/fmu.md.
"""

from fmu.build import build_fmu
from fmu.errors import FMUBuildError
from fmu.tablefile import write_table_file

__all__ = ["build_fmu", "write_table_file", "FMUBuildError"]
