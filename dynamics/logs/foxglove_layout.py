"""Lichtblick / Foxglove layout (``<stem>.layout.json``) of an MCAP log: the diagnostic views first.

A layout is a JSON object with ``configById`` (panel id ``"<Type>!<id>"`` -> config) and ``layout``
(a mosaic tree of panel ids). One ``Tab`` panel holds the tabs: *Crack* (order spectrum, synchronous
average, ΔDTE, the run description), *Average* (TSA, residual, difference), *Indicators* (FM4, NA4,
kurtosis per revolution, with the record's values as reference lines), *Stiffness* (k(θ) with the
cracked tooth's meshing interval), then one tab per section of time histories (*Mesh*, *Vibration*
...), every case overlaid on the same axes. Every Plot panel has its title under both
``lichtblickPanelTitle`` (read by Lichtblick) and ``foxglovePanelTitle`` (Foxglove), axis titles
(``xAxisLabel`` / ``yAxisLabel``) and a legend. Plots are XY plots of array fields over an x-axis topic
(:mod:`dynamics.logs.mcap_topics`). Import with *Layouts > Import from file*.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from dynamics.logs._common import PALETTE, LogError, series_color
from dynamics.logs.mcap_topics import (
    CASE_TOPIC,
    MARKERS,
    TIME_TOPIC,
    VIEW_TOPICS,
    delta_topic,
    signals_topic,
    suffix,
    view_topic,
)
from dynamics.logs.recording import Recording
from dynamics.logs.units import display_unit, level_db
from itvms.atomic import atomic_write_text

__all__ = ["layout_path", "layout_dict", "write_layout", "layout_paths", "CASE_COLORS"]

#: colour of each case's series in the overlay plots (reference first): blue, red, green, purple
CASE_COLORS = ("#4e9ae8", "#e6194b", "#3cb44b", "#a479e2")
_MARK = "#9a9a9a"
_SIDEBAND = "#c8c81e"


def layout_path(mcap_path: str | os.PathLike) -> Path:
    """Layout file written beside an MCAP file: ``<stem>.layout.json``.

    Parameters
    ----------
    mcap_path : path
        The MCAP file.

    Returns
    -------
    pathlib.Path
        The layout file.
    """
    p = Path(mcap_path)
    return p.with_name(f"{p.stem}.layout.json")


def _hex(rgb: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def _path(value: str, label: str, color: str, **extra: Any) -> dict[str, Any]:
    return {
        "value": value,
        "enabled": True,
        "timestampMethod": "receiveTime",
        "label": label,
        "color": color,
        "lineSize": 1,
        **extra,
    }


def _plot(
    title: str,
    x: str,
    xlabel: str,
    ylabel: str,
    paths: list[dict[str, Any]],
    x_range: tuple[float, float | None] | None = None,
) -> dict[str, Any]:
    """A Plot panel; ``x_range``: fixed x limits (``None`` upper: automatic), e.g. 0-360° for an angle
    axis, whose automatic limits are the first and last sample (ticks "0.005 ... 359.9")."""
    limits = {} if x_range is None else {"minXValue": x_range[0]}
    if x_range is not None and x_range[1] is not None:
        limits["maxXValue"] = x_range[1]
    return {
        **limits,
        "lichtblickPanelTitle": title,
        "foxglovePanelTitle": title,
        "paths": paths,
        "xAxisVal": "custom",
        "xAxisPath": {"value": x, "enabled": True},
        "xAxisLabel": xlabel,
        "yAxisLabel": ylabel,
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "showLegend": True,
        "legendDisplay": "top",
        "showPlotValuesInLegend": False,
        "isSynced": False,
        "sidebarDimension": _legend_height(len(paths)),
    }


def _legend_height(n: int) -> int:
    """Legend size (px) of a panel with ``n`` series (``sidebarDimension``: the legend's size when it
    is beside the plot; ~24 px bar + ~30 px per entry). Above the plot Lichtblick 1.28 shows three
    entries whatever the value (docs/model/logs.md, section 3)."""
    return 24 + 30 * max(1, n)


def _stack(ids: list[str], direction: str = "column") -> Any:
    if len(ids) == 1:
        return ids[0]
    return {
        "direction": direction,
        "first": ids[0],
        "second": _stack(ids[1:], direction),
        "splitPercentage": 100.0 / len(ids),
    }


def _grid(ids: list[str]) -> Any:
    if len(ids) <= 3:
        return _stack(ids)
    half = (len(ids) + 1) // 2
    return {
        "direction": "row",
        "first": _stack(ids[:half]),
        "second": _stack(ids[half:]),
        "splitPercentage": 50.0,
    }


class _Builder:
    def __init__(self, rec: Recording) -> None:
        self.rec = rec
        self.config: dict[str, Any] = {}
        self.tabs: list[dict[str, Any]] = []
        self.n = 0
        self.viewed = [c for c in rec.cases if c.views is not None]
        self.gear = "angle gear"

    def add(self, cfg: dict[str, Any], kind: str = "Plot") -> str:
        pid = f"{kind}!itvms{self.n}"
        self.n += 1
        self.config[pid] = cfg
        return pid

    def color(self, i: int) -> str:
        return CASE_COLORS[i % len(CASE_COLORS)]

    def spectrum(self) -> str | None:
        cases = [
            (i, c) for i, c in enumerate(self.rec.cases) if c.views is not None and c.v.spectrum is not None
        ]
        if not cases:
            return None
        c0 = cases[0][1]
        db = level_db([1.0], c0.v.unit)[1]
        paths = [
            _path(f"{view_topic(c.name, 'spectrum')}.level_db[:]", f"{c.name} {c.v.signal}", self.color(i))
            for i, c in cases
        ]
        paths.append(_path(f"{MARKERS['spectrum']}.mesh_order_db[:]", "mesh orders n·z", _MARK))
        paths.append(_path(f"{MARKERS['spectrum']}.sideband_db[:]", "sidebands n·z ± 1, 2, 3", _SIDEBAND))
        title = f"Order spectrum of {c0.v.signal} [{db}] (Hann window, whole record)"
        return self.add(
            _plot(
                title,
                f"{VIEW_TOPICS['spectrum']}.order[:]",
                "order (multiples of the rotation frequency of the cracked gear)",
                f"level [{db}]",
                paths,
                x_range=(0.0, None),
            )
        )

    def average(self, what: str, label: str) -> str | None:
        cases = [
            (i, c) for i, c in enumerate(self.rec.cases) if c.views is not None and c.v.average is not None
        ]
        if not cases:
            return None
        c0 = cases[0][1]
        sfx, unit = suffix(c0), display_unit(c0.v.unit).label
        paths = [
            _path(
                f"{view_topic(c.name, 'average')}.{what}{sfx}[:]",
                f"{c.name} ({getattr(c.v.average, 'revolutions', 0)} rev.)",
                self.color(i),
            )
            for i, c in cases
        ]
        if any(c.v.crack_window_deg for _, c in cases):
            paths.append(
                _path(
                    f"{MARKERS['average']}.window_{what}{sfx}[:]", "cracked tooth in mesh", _MARK, lineSize=2
                )
            )
        title = f"{label} of {c0.v.signal} [{unit}] per revolution of the cracked gear"
        return self.add(
            _plot(
                title,
                f"{VIEW_TOPICS['average']}.angle_deg[:]",
                "angle of the cracked gear [deg]",
                f"{label} [{unit}]",
                paths,
                x_range=(0.0, 360.0),
            )
        )

    def delta(self) -> str | None:
        ref = self.rec.reference
        others = [
            (i, c)
            for i, c in enumerate(self.rec.cases)
            if i > 0 and "dte" in c.signals and "dte" in ref.signals
        ]
        if not others:
            return None
        paths = [
            _path(f"{delta_topic(c.name)}.delta_dte_um[:]", f"{c.name} − {ref.name}", self.color(i))
            for i, c in others
        ]
        title = f"ΔDTE = DTE({others[0][1].name}) − DTE({ref.name}) [µm]"
        return self.add(_plot(title, f"{TIME_TOPIC}.t_s[:]", "time [s]", "ΔDTE [µm]", paths))

    def indicator(self, key: str, label: str) -> str | None:
        cases = [
            (i, c)
            for i, c in enumerate(self.rec.cases)
            if c.views is not None and c.v.per_revolution is not None
        ]
        if not cases:
            return None
        paths = [
            _path(f"{view_topic(c.name, 'indicators')}.{key}[:]", f"{c.name} per revolution", self.color(i))
            for i, c in cases
        ]
        for i, c in cases:
            value = c.v.record.get(key)
            if isinstance(value, int | float) and value == value:
                paths.append(_path(repr(float(value)), f"{c.name}, whole record: {value:.3g}", self.color(i)))
        title = f"{label} of {cases[0][1].v.signal} per revolution (dashed: whole record, as in the summary)"
        return self.add(
            _plot(
                title,
                f"{VIEW_TOPICS['indicators']}.t_s[:]",
                "time at the end of the revolution [s]",
                f"{label} [-]",
                paths,
            )
        )

    def stiffness(self) -> str | None:
        cases = [
            (i, c) for i, c in enumerate(self.rec.cases) if c.views is not None and c.v.stiffness is not None
        ]
        if not cases:
            return None
        paths = []
        for i, c in cases:
            s = c.v.stiffness
            if s is None:
                continue
            paths.append(_path(f"{view_topic(c.name, 'stiffness')}.k_n_um[:]", f"{c.name} k", self.color(i)))
            if s.k_raw is not None and not (s.k_raw == s.k).all():
                paths.append(
                    _path(
                        f"{view_topic(c.name, 'stiffness')}.k_raw_n_um[:]",
                        f"{c.name} k_raw (before regularisation)",
                        self.color(i + 2),
                    )
                )
        if any(c.v.crack_window_deg for _, c in cases):
            paths.append(
                _path(
                    f"{MARKERS['stiffness']}.crack_interval_n_um[:]",
                    "cracked tooth's meshing interval",
                    _MARK,
                    lineSize=2,
                )
            )
        title = "Mesh stiffness k(θ) [N/µm] over one revolution of the cracked gear (k = k_raw unless listed)"
        return self.add(
            _plot(
                title,
                f"{VIEW_TOPICS['stiffness']}.angle_deg[:]",
                "angle of the cracked gear [deg]",
                "k [N/µm]",
                paths,
                x_range=(0.0, 360.0),
            )
        )

    def case_text(self) -> str | None:
        if not self.rec.description:
            return None
        cfg = {
            "lichtblickPanelTitle": "Run: case, configuration, measurement chain",
            "foxglovePanelTitle": "Run: case, configuration, measurement chain",
            "searchTerms": [],
            "minLogLevel": 1,
            "topicToRender": CASE_TOPIC,
        }
        return self.add(cfg, "RosOut")

    def time_views(self) -> None:
        ref = self.rec.reference
        k = 0
        for section in ref.sections:
            ids = []
            for view in section.views:
                unit = display_unit(view.unit).label
                paths = []
                for i, c in enumerate(self.rec.cases):
                    for j, s in enumerate(view.series):
                        if s.name not in c.signals:
                            continue
                        field = c.channel(s.name).field
                        if len(self.rec.cases) == 1:
                            color = _hex(s.color)
                        elif len(view.series) == 1:
                            color = self.color(i)
                        else:
                            color = _hex(PALETTE[series_color(k + j, i)])
                        label = s.label if len(self.rec.cases) == 1 else f"{c.name} {s.label}"
                        paths.append(_path(f"{signals_topic(c.name)}.{field}[:]", label, color))
                k += len(view.series)
                if paths:
                    title = f"{view.title} [{unit}]" + (
                        ""
                        if len(self.rec.cases) == 1
                        else " — " + " vs ".join(c.name for c in self.rec.cases)
                    )
                    ids.append(
                        self.add(
                            _plot(
                                title,
                                f"{TIME_TOPIC}.t_s[:]",
                                "time since the end of the warm-up [s]",
                                f"{view.title} [{unit}]",
                                paths,
                            )
                        )
                    )
            if ids:
                self.tabs.append({"title": section.title, "layout": _grid(ids)})

    def tab(self, title: str, ids: list[str | None], grid: bool = True) -> None:
        got = [i for i in ids if i is not None]
        if got:
            self.tabs.append({"title": title, "layout": _grid(got) if grid else _stack(got)})


def layout_dict(rec: Recording) -> dict[str, Any]:
    """The layout of a recording (see the module docstring); JSON-serialisable.

    Parameters
    ----------
    rec : Recording
        The recording (cases and views).

    Returns
    -------
    dict
        The layout.
    """
    b = _Builder(rec)
    b.tab("Crack", [b.spectrum(), b.delta(), b.average("tsa", "Synchronous average"), b.case_text()])
    b.tab(
        "Average",
        [
            b.average("tsa", "Synchronous average"),
            b.average("residual", "Residual signal"),
            b.average("difference", "Difference signal"),
        ],
        grid=False,
    )
    b.tab(
        "Indicators",
        [b.indicator("fm4", "FM4"), b.indicator("na4", "NA4"), b.indicator("kurtosis", "Kurtosis")],
        grid=False,
    )
    b.tab("Stiffness", [b.stiffness()])
    b.time_views()
    if not b.tabs:
        raise LogError("a layout needs at least one view; the recording has none")
    tab_id = "Tab!itvms"
    b.config[tab_id] = {"activeTabIdx": 0, "tabs": b.tabs}
    return {
        "configById": b.config,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": tab_id,
    }


def layout_paths(layout: dict[str, Any]) -> list[str]:
    """Every message path a layout references (series, custom x axes, log topics), reference lines excluded.

    Parameters
    ----------
    layout : dict
        A layout of :func:`layout_dict`.

    Returns
    -------
    list of str
        The message paths.
    """
    out = []
    for pid, cfg in layout["configById"].items():
        if pid.startswith("Plot!"):
            for p in cfg["paths"]:
                try:
                    float(p["value"])
                except ValueError:
                    out.append(p["value"])
            if "xAxisPath" in cfg:
                out.append(cfg["xAxisPath"]["value"])
        elif pid.startswith("RosOut!"):
            out.append(cfg["topicToRender"])
    return out


def write_layout(path: str | os.PathLike, rec: Recording) -> Path:
    """Write :func:`layout_dict` to ``path`` atomically (UTF-8 JSON) and return the path.

    Parameters
    ----------
    path : path
        The layout file.
    rec : Recording
        The recording.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    text = json.dumps(layout_dict(rec), indent=1, ensure_ascii=False) + "\n"
    atomic_write_text(path, text, error=LogError)
    return Path(path)
