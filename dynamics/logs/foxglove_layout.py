"""Foxglove layout (``<stem>.layout.json``) mirroring the rerun blueprint of a log.

A Foxglove layout is a JSON object with ``configById`` (panel id ``"<Type>!<id>"`` -> panel config) and
``layout`` (a mosaic tree: a panel id, or ``{"direction", "first", "second", "splitPercentage"}``).
One ``Tab`` panel holds a tab per section; each view becomes a ``Plot`` panel whose title is the
quantity and unit (Foxglove's Plot panel has no free axis-title field: the y unit is in the title and the
series labels; the x axis is the time since the start of the file, s). The stiffness table is an XY plot
(``xAxisVal = "custom"``) of ``levels[i].k[:]`` over ``angle_deg[:]``. Import it in Foxglove with
*Layouts > Import from file*.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from dynamics.logs._common import LogError, Section
from itvms.atomic import atomic_write_text

__all__ = ["layout_path", "layout_dict", "write_layout", "layout_paths"]


def layout_path(mcap_path: str | os.PathLike) -> Path:
    """Layout file written beside an MCAP file: ``<stem>.layout.json``."""
    p = Path(mcap_path)
    return p.with_name(f"{p.stem}.layout.json")


def _plot(title: str, paths: list[dict[str, Any]], **extra: Any) -> dict[str, Any]:
    cfg = {
        "foxglovePanelTitle": title,
        "paths": paths,
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "showLegend": True,
        "legendDisplay": "floating" if len(paths) > 1 else "none",
        "showPlotValuesInLegend": False,
        "isSynced": True,
        "xAxisVal": "timestamp",
        "sidebarDimension": 240,
    }
    cfg.update(extra)
    return cfg


def _stack(ids: list[str], direction: str = "column") -> Any:
    """Mosaic tree splitting the space equally between ``ids`` (top to bottom)."""
    if len(ids) == 1:
        return ids[0]
    return {
        "direction": direction,
        "first": ids[0],
        "second": _stack(ids[1:], direction),
        "splitPercentage": 100.0 / len(ids),
    }


def _grid(ids: list[str]) -> Any:
    """Two columns when there are more than three plots, else one."""
    if len(ids) <= 3:
        return _stack(ids)
    half = (len(ids) + 1) // 2
    return {
        "direction": "row",
        "first": _stack(ids[:half]),
        "second": _stack(ids[half:]),
        "splitPercentage": 50.0,
    }


def layout_dict(case: str, sections: tuple[Section, ...], *, has_table: bool = False) -> dict[str, Any]:
    """The Foxglove layout of a log of ``case`` with the given views.

    Parameters
    ----------
    case : str
        Topic prefix of the log (``/<case>/state``).
    sections : tuple[Section, ...]
        Tabs and views (:func:`dynamics.logs._common.plan_views`), as in the rerun blueprint.
    has_table : bool
        Add the "Stiffness table" tab (XY plot of ``/<case>/stiffness_table``).

    Returns
    -------
    dict
        JSON-serialisable layout.
    """
    state = f"/{case}/state"
    config: dict[str, Any] = {}
    tabs = []
    n = 0
    for section in sections:
        ids = []
        for view in section.views:
            pid = f"Plot!{case}.{n}"
            n += 1
            paths = [
                {
                    "value": f"{state}.{s.name}",
                    "enabled": True,
                    "timestampMethod": "receiveTime",
                    "label": f"{s.label} [{s.unit}]",
                    "color": s.hex_color,
                }
                for s in view.series
            ]
            config[pid] = _plot(f"{view.heading} vs time [s]", paths)
            ids.append(pid)
        tabs.append({"title": section.title, "layout": _grid(ids)})
    if has_table:
        table = f"/{case}/stiffness_table"
        pid = f"Plot!{case}.table"
        config[pid] = _plot(
            "Stiffness table k [N/m] vs angle of the angle gear [deg]",
            [
                {
                    "value": f"{table}.levels[0].k[:]",
                    "enabled": True,
                    "timestampMethod": "receiveTime",
                    "label": "k, first load level [N/m]",
                    "color": "#4e9ae8",
                },
                {
                    "value": f"{table}.levels[0].k_raw[:]",
                    "enabled": True,
                    "timestampMethod": "receiveTime",
                    "label": "k_raw, first load level [N/m]",
                    "color": "#ff8c1a",
                },
            ],
            xAxisVal="custom",
            xAxisPath={"value": f"{table}.angle_deg[:]", "enabled": True},
            isSynced=False,
        )
        tabs.append({"title": "Stiffness table", "layout": pid})
    tab_id = f"Tab!{case}"
    config[tab_id] = {"activeTabIdx": 0, "tabs": tabs}
    return {
        "configById": config,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": tab_id,
    }


def layout_paths(layout: dict[str, Any]) -> list[str]:
    """Every message path a layout references (series and custom x axes), in order."""
    out = []
    for pid, cfg in layout["configById"].items():
        if pid.startswith("Plot!"):
            out += [p["value"] for p in cfg["paths"]]
            if "xAxisPath" in cfg:
                out.append(cfg["xAxisPath"]["value"])
    return out


def write_layout(
    path: str | os.PathLike, case: str, sections: tuple[Section, ...], *, has_table: bool = False
) -> Path:
    """Write :func:`layout_dict` to ``path`` atomically (UTF-8 JSON) and return the path."""
    text = json.dumps(layout_dict(case, sections, has_table=has_table), indent=1) + "\n"
    atomic_write_text(path, text, error=LogError)
    return Path(path)
