"""Default rerun blueprint of a recording: the diagnostic views first, every case overlaid.

Tabs: *Crack* (order spectrum with the mesh orders and sidebands, synchronous average with the cracked
tooth's window, ΔDTE, the run description), *Average* (TSA, residual, difference), *Indicators* (FM4,
NA4, kurtosis per revolution with the record values), *Stiffness* (k(θ) with the crack's meshing
interval), then one tab per section of time histories (*Mesh*, *Vibration* ...) overlaying the cases.
Time series read one float32 field of the case's ``signals`` struct (a component mapping with a
selector, rerun >= 0.30 "plot any scalar"); views over order or angle are bar charts.
"""

from __future__ import annotations

from typing import Any

from dynamics.logs._common import PALETTE, LogError, series_color
from dynamics.logs.recording import Recording
from dynamics.logs.units import display_unit, level_db

__all__ = ["TIMELINE", "SIGNALS_COMPONENT", "build_blueprint", "case_color", "entity"]

TIMELINE = "sim_time"
#: the struct component holding a case's signals (one float32 field per signal, display units)
SIGNALS_COMPONENT = "itvms.Signals:values"
_CASE_RGB = ((78, 154, 232), (230, 25, 75), (60, 180, 75), (164, 121, 226))
MARKER_RGB = (235, 235, 235)
SIDEBAND_RGB = (200, 200, 30)


def case_color(i: int, alpha: int = 255) -> tuple[int, int, int, int]:
    """Colour of case ``i`` (reference first) in the overlay views.

    Parameters
    ----------
    i : int
        Case index (0: the reference).
    alpha : int
        Opacity, 0-255.

    Returns
    -------
    tuple of int
        RGBA, 0-255.
    """
    r, g, b = _CASE_RGB[i % len(_CASE_RGB)]
    return (r, g, b, alpha)


def entity(case: str, *parts: str) -> str:
    """Entity path of a case's item, e.g. ``entity("cracked", "spectrum")`` -> ``/cracked/spectrum``.

    Parameters
    ----------
    case : str
        Case name.
    *parts : str
        Path parts below the case.

    Returns
    -------
    str
        The entity path.
    """
    return "/" + "/".join([case, *parts])


def _line(
    rr: Any, rrb: Any, field: str, name: str, color: tuple[int, ...], component: str = SIGNALS_COMPONENT
) -> Any:
    mapping = rrb.encodings.VisualizerComponentMapping(
        target="Scalars:scalars",
        source_kind=rrb.encodings.ComponentSourceKind.SourceComponent,
        source_component=component,
        selector=f".{field}",
    )
    return rr.SeriesLines(names=name, colors=[color[:3]], aggregation_policy="minmax").visualizer(
        mappings=[mapping]
    )


def _time_view(rr, rrb, title: str, lines: dict[str, list[Any]]) -> Any:
    return rrb.TimeSeriesView(
        name=title,
        origin="/",
        contents=list(lines),
        overrides=lines,
        plot_legend=rrb.PlotLegend(corner=rrb.components.Corner2D.LeftTop, visible=True),
    )


def _bar_view(rrb, title: str, contents: list[str]) -> Any:
    return rrb.BarChartView(
        name=title, origin="/", contents=contents, plot_legend=rrb.PlotLegend(visible=True)
    )


def _indicator_tab(rrb, cases, signal: str) -> Any | None:
    ind = []
    for key, label in (("fm4", "FM4"), ("na4", "NA4"), ("kurtosis", "Kurtosis")):
        with_rev = [c for _, c in cases if c.v.per_revolution is not None]
        contents = [entity(c.name, "indicators", key) for c in with_rev]
        contents += [
            entity(c.name, "indicators", f"{key}_record") for c in with_rev if c.v.record.get(key) is not None
        ]
        if contents:
            ind.append(
                rrb.TimeSeriesView(
                    name=f"{label} of {signal} per revolution [-] (thin: whole record, as in the summary)",
                    origin="/",
                    contents=contents,
                    plot_legend=rrb.PlotLegend(corner=rrb.components.Corner2D.LeftTop, visible=True),
                )
            )
    return rrb.Vertical(*ind, name="Indicators") if ind else None


def _stiffness_tab(rrb, cases, window: bool) -> Any | None:
    k = [entity(c.name, "stiffness", "k") for _, c in cases if c.v.stiffness is not None]
    if not k:
        return None
    title = "Mesh stiffness k(θ) [N/µm] over the angle of the cracked gear [deg]"
    title += " (grey: the crack's meshing interval)" if window else ""
    return rrb.Vertical(
        _bar_view(rrb, title, [*k, *(["/markers/crack_interval"] if window else [])]), name="Stiffness"
    )


_AVERAGE_LABELS = {
    "tsa": "Synchronous average",
    "residual": "Residual signal",
    "difference": "Difference signal",
}


def _average_views(rrb, cases, signal: str, unit: str, window: bool) -> dict[str, Any]:
    out = {}
    for w, label in _AVERAGE_LABELS.items():
        contents = [entity(c.name, "average", w) for _, c in cases if c.v.average is not None]
        if contents:
            title = f"{label} of {signal} [{unit}] over the angle of the cracked gear [deg]"
            title += " (grey: cracked tooth in mesh)" if window else ""
            out[w] = _bar_view(rrb, title, [*contents, *([f"/markers/crack_window_{w}"] if window else [])])
    return out


def _crack_tab(rr, rrb, rec: Recording, cases, window: bool) -> Any | None:
    v0 = cases[0][1].v
    crack = []
    spec = [entity(c.name, "spectrum") for _, c in cases if c.v.spectrum is not None]
    if spec:
        db = level_db([1.0], v0.unit)[1]
        title = f"Order spectrum of {v0.signal} [{db}] over orders of the cracked gear's rotation"
        title += " (white: mesh orders n·z, yellow: sidebands ±1..3)"
        crack.append(_bar_view(rrb, title, [*spec, "/markers/mesh_orders", "/markers/sidebands"]))
    ref = rec.reference
    deltas = {
        entity(c.name, "delta_dte"): [
            _line(rr, rrb, "delta_dte_um", f"{c.name} − {ref.name}", case_color(i), "itvms.Delta:values")
        ]
        for i, c in enumerate(rec.cases)
        if i > 0 and "dte" in c.signals and "dte" in ref.signals
    }
    if deltas:
        crack.append(_time_view(rr, rrb, f"ΔDTE = DTE − DTE({ref.name}) [µm] over time", deltas))
    avg = _average_views(rrb, cases, v0.signal, display_unit(v0.unit).label, window)
    if "tsa" in avg:
        crack.append(avg["tsa"])
    if rec.description:
        name = "Run: case, configuration, measurement chain"
        crack.append(rrb.TextDocumentView(name=name, origin="/run/case", contents="$origin"))
    return rrb.Grid(*crack, grid_columns=2, name="Crack") if crack else None


def _diagnostic_tabs(rr, rrb, rec: Recording) -> list[Any]:
    cases = [(i, c) for i, c in enumerate(rec.cases) if c.views is not None]
    if not cases:
        return []
    v0 = cases[0][1].v
    window = any(c.v.crack_window_deg for _, c in cases)
    avg = _average_views(rrb, cases, v0.signal, display_unit(v0.unit).label, window)
    tabs = [
        _crack_tab(rr, rrb, rec, cases, window),
        rrb.Vertical(*avg.values(), name="Average") if avg else None,
        _indicator_tab(rrb, cases, v0.signal),
        _stiffness_tab(rrb, cases, window),
    ]
    return [t for t in tabs if t is not None]


def _time_tabs(rr, rrb, rec: Recording) -> list[Any]:
    tabs = []
    ref = rec.reference
    k = 0
    for section in ref.sections:
        views = []
        for view in section.views:
            lines: dict[str, list[Any]] = {}
            for i, c in enumerate(rec.cases):
                vis = []
                for j, s in enumerate(view.series):
                    if s.name not in c.signals:
                        continue
                    if len(rec.cases) == 1:
                        color = (*s.color, 255)
                    elif len(view.series) == 1:
                        color = case_color(i)
                    else:
                        color = (*PALETTE[series_color(k + j, i)], 255)
                    label = s.label if len(rec.cases) == 1 else f"{c.name} {s.label}"
                    vis.append(_line(rr, rrb, c.channel(s.name).field, label, color))
                if vis:
                    lines[entity(c.name, "signals")] = vis
            k += len(view.series)
            if lines:
                unit = display_unit(view.unit).label
                views.append(_time_view(rr, rrb, f"{view.title} [{unit}]", lines))
        if views:
            tabs.append(
                rrb.Vertical(*views, name=section.title)
                if len(views) <= 3
                else rrb.Grid(*views, grid_columns=2, name=section.title)
            )
    return tabs


def build_blueprint(rec: Recording, *, active_tab: str | None = None) -> Any:
    """The default blueprint of ``rec`` (tabs as in the module docstring).

    Parameters
    ----------
    rec : Recording
        The recording written to the file.
    active_tab : str, optional
        Title of the tab shown first (default the first).

    Returns
    -------
    rerun.blueprint.Blueprint
    """
    import rerun as rr
    import rerun.blueprint as rrb

    tabs = [*_diagnostic_tabs(rr, rrb, rec), *_time_tabs(rr, rrb, rec)]
    tabs.append(rrb.TextDocumentView(name="Run metadata", origin="/run/metadata", contents="$origin"))
    titles = [str(tab.name) for tab in tabs]
    if active_tab is not None and active_tab not in titles:
        raise LogError(f"active_tab must be one of {titles}; got {active_tab!r}")
    return rrb.Blueprint(
        rrb.Tabs(*tabs, active_tab=None if active_tab is None else titles.index(active_tab)),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, state="collapsed"),
    )
