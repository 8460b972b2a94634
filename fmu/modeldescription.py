"""``modelDescription.xml`` (FMI 2.0 and 3.0) and ``sources/buildDescription.xml``, rendered from the
variable list of :mod:`fmu.variables` with one XML builder (:mod:`xml.etree.ElementTree`).

Structure declared for strict importers (``docs/model/fmu.md``): every output lists the knowns it
depends on directly (``dependencies``, kind ``dependent``; an output state depends on itself with
kind ``constant``), so only ``dte_acceleration`` (1dof, 6dof) depends on the torque inputs; the
states are ``initial="approx"`` initial unknowns (the static equilibrium is computed when
``start_in_equilibrium``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

from fmu.variables import BOOLEANS, UNITS, Var

__all__ = ["Experiment", "Info", "model_description", "build_description"]


@dataclass(frozen=True)
class Experiment:
    """``DefaultExperiment``: start, stop (s), output step (s) and relative tolerance."""

    start: float
    stop: float
    step: float
    tolerance: float


@dataclass(frozen=True)
class Info:
    """Identification of the FMU."""

    identifier: str
    name: str
    description: str
    guid: str
    version: str
    n_event_indicators: int
    source_files: tuple[str, ...]


def _num(x: float) -> str:
    return repr(float(x))


def _xml(root: ET.Element) -> str:
    ET.indent(root, "  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _real_attrs(v: Var, ref: dict[str, int]) -> dict[str, str]:
    a = {"unit": v.unit}
    if v.has_start:
        if math.isfinite(v.lo) and v.lo > -1e300:
            a["min"] = _num(v.lo)
        if math.isfinite(v.hi):
            a["max"] = _num(v.hi)
    if v.kind in ("state", "derivative"):
        a["nominal"] = _num(v.nominal)
    if v.has_start:
        a["start"] = _num(v.start)
    if v.kind == "derivative":
        a["derivative"] = str(ref[v.of])
    return a


def _var_attrs(v: Var, vr: int) -> dict[str, str]:
    a = {"name": v.name, "valueReference": str(vr), "causality": v.causality, "variability": v.variability}
    if v.initial and v.causality != "independent":
        a["initial"] = v.initial
    a["description"] = v.description
    return a


def _deps(v: Var, ref: dict[str, int]) -> dict[str, str]:
    if v.deps is None:
        return {}
    items = sorted((ref[d], "constant" if (d == v.name) else "dependent") for d in v.deps)
    return {
        "dependencies": " ".join(str(i) for i, _ in items),
        "dependenciesKind": " ".join(k for _, k in items),
    }


def _header(version: int, info: Info, exp: Experiment) -> ET.Element:
    root = ET.Element("fmiModelDescription", fmiVersion="2.0" if version == 2 else "3.0", modelName=info.name)
    root.set("guid" if version == 2 else "instantiationToken", info.guid)
    root.set("description", info.description)
    root.set("generationTool", f"itvms {info.version}")
    root.set("variableNamingConvention", "structured")
    if version == 2:
        root.set("numberOfEventIndicators", str(info.n_event_indicators))
    state = "canGetAndSetFMUstate" if version == 2 else "canGetAndSetFMUState"
    ser = "canSerializeFMUstate" if version == 2 else "canSerializeFMUState"
    me = ET.SubElement(
        root, "ModelExchange", {"modelIdentifier": info.identifier, state: "true", ser: "true"}
    )
    cs = ET.SubElement(
        root,
        "CoSimulation",
        {
            "modelIdentifier": info.identifier,
            "canHandleVariableCommunicationStepSize": "true",
            state: "true",
            ser: "true",
        },
    )
    if version == 2:
        for el in (me, cs):
            el.set("canNotUseMemoryManagementFunctions", "true")
            files = ET.SubElement(el, "SourceFiles")
            for f in info.source_files:
                ET.SubElement(files, "File", name=f)
    else:
        cs.set("hasEventMode", "false")
    units = ET.SubElement(root, "UnitDefinitions")
    for name, exps in UNITS.items():
        ET.SubElement(
            ET.SubElement(units, "Unit", name=name), "BaseUnit", {k: str(e) for k, e in exps.items()}
        )
    cats = ET.SubElement(root, "LogCategories")
    for name, desc in (
        ("logEvents", "information messages (table source, ...)"),
        ("logStatusWarning", "warnings"),
        ("logStatusError", "errors"),
    ):
        ET.SubElement(cats, "Category", name=name, description=desc)
    ET.SubElement(
        root,
        "DefaultExperiment",
        startTime=_num(exp.start),
        stopTime=_num(exp.stop),
        tolerance=_num(exp.tolerance),
        stepSize=_num(exp.step),
    )
    return root


def _fmi2(vars_: Sequence[Var], info: Info, exp: Experiment) -> str:
    root = _header(2, info, exp)
    idx = {v.name: i + 1 for i, v in enumerate(vars_)}
    mv = ET.SubElement(root, "ModelVariables")
    for i, v in enumerate(vars_):
        sv = ET.SubElement(mv, "ScalarVariable", _var_attrs(v, i))
        ET.SubElement(sv, "Real", _real_attrs(v, idx))
    for j, (name, start, desc) in enumerate(BOOLEANS):
        sv = ET.SubElement(
            mv,
            "ScalarVariable",
            name=name,
            valueReference=str(len(vars_) + j),
            causality="parameter",
            variability="fixed",
            description=desc,
        )
        ET.SubElement(sv, "Boolean", start="true" if start else "false")
    ms = ET.SubElement(root, "ModelStructure")
    outs = ET.SubElement(ms, "Outputs")
    for v in vars_:
        if v.causality == "output":
            ET.SubElement(outs, "Unknown", {"index": str(idx[v.name]), **_deps(v, idx)})
    ders = ET.SubElement(ms, "Derivatives")
    for v in vars_:
        if v.kind == "derivative":
            ET.SubElement(ders, "Unknown", index=str(idx[v.name]))
    init = ET.SubElement(ms, "InitialUnknowns")
    for v in vars_:
        if v.causality == "output" or v.kind in ("derivative", "state"):
            ET.SubElement(init, "Unknown", index=str(idx[v.name]))
    return _xml(root)


def _fmi3(vars_: Sequence[Var], info: Info, exp: Experiment) -> str:
    root = _header(3, info, exp)
    vr = {v.name: i for i, v in enumerate(vars_)}
    mv = ET.SubElement(root, "ModelVariables")
    for i, v in enumerate(vars_):
        ET.SubElement(mv, "Float64", {**_var_attrs(v, i), **_real_attrs(v, vr)})
    for j, (name, start, desc) in enumerate(BOOLEANS):
        ET.SubElement(
            mv,
            "Boolean",
            name=name,
            valueReference=str(len(vars_) + j),
            causality="parameter",
            variability="fixed",
            description=desc,
            start="true" if start else "false",
        )
    ms = ET.SubElement(root, "ModelStructure")
    for v in vars_:
        if v.causality == "output":
            ET.SubElement(ms, "Output", {"valueReference": str(vr[v.name]), **_deps(v, vr)})
    for v in vars_:
        if v.kind == "derivative":
            ET.SubElement(ms, "ContinuousStateDerivative", valueReference=str(vr[v.name]))
    for v in vars_:
        if v.causality == "output" or v.kind in ("derivative", "state"):
            ET.SubElement(ms, "InitialUnknown", valueReference=str(vr[v.name]))
    for v in vars_:
        if v.name.startswith("z_"):
            ET.SubElement(ms, "EventIndicator", valueReference=str(vr[v.name]))
    return _xml(root)


def model_description(version: int, vars_: Sequence[Var], info: Info, exp: Experiment) -> str:
    """The ``modelDescription.xml`` text of FMI ``version`` (2 or 3).

    Parameters
    ----------
    version : int
        FMI major version, 2 or 3.
    vars_ : sequence of Var
        The model variables (names ``<section>.<key>``, units, causality, ranges).
    info : Info
        Model name, identifier, GUID/token, description and generation details.
    exp : Experiment
        The DefaultExperiment (start, stop, step size in s; tolerance).

    Returns
    -------
    str
        The XML text.
    """
    return _fmi2(vars_, info, exp) if version == 2 else _fmi3(vars_, info, exp)


def build_description(identifier: str, source: str) -> str:
    """``sources/buildDescription.xml`` (FMI 3.0 source FMU; read by ``fmpy compile`` for both versions).

    Parameters
    ----------
    identifier : str
        The model identifier.
    source : str
        The C source file of the FMU (relative to ``sources/``).

    Returns
    -------
    str
        The XML text.
    """
    root = ET.Element("fmiBuildDescription", fmiVersion="3.0")
    cfg = ET.SubElement(root, "BuildConfiguration", modelIdentifier=identifier)
    files = ET.SubElement(cfg, "SourceFileSet", language="C99")
    ET.SubElement(files, "SourceFile", name=source)
    return _xml(root)
