"""Time histories of a simulation to MCAP (Foxglove) and rerun (``.rrd``) files.

Input contract (docs/INTERFACES.md §3): ``t`` (s, 1-D, increasing), ``signals`` = ``{name: (unit, values)}``,
a JSON-serialisable ``metadata`` dict, optionally the stiffness table, the case name (topic prefix) and
the signal views (``SimulationResult.signal_groups()``). ``mcap`` and ``rerun`` are imported only when a
writer/reader runs. Every file appears only complete (unique temporary name, then ``os.replace``). Format
description, time base and interruption behaviour: ``docs/model/logs.md``.
"""

from __future__ import annotations

from dynamics.logs._common import IncompleteLogWarning, LogError, plan_views
from dynamics.logs.foxglove_layout import layout_dict, layout_path
from dynamics.logs.mcap_log import (
    McapLogger,
    RecoveryReport,
    incomplete_path,
    read_mcap,
    read_mcap_records,
    read_mcap_table_npz,
    recover_mcap,
    state_topic,
    table_topic,
    write_mcap,
)
from dynamics.logs.rerun_log import build_blueprint, read_rrd, write_rrd

__all__ = [
    "LogError",
    "IncompleteLogWarning",
    "McapLogger",
    "RecoveryReport",
    "build_blueprint",
    "incomplete_path",
    "layout_dict",
    "layout_path",
    "plan_views",
    "read_mcap",
    "read_mcap_records",
    "read_mcap_table_npz",
    "recover_mcap",
    "state_topic",
    "table_topic",
    "write_mcap",
    "read_rrd",
    "write_rrd",
]
