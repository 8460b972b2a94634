"""The FMU's variables are named by the config keys and carry the declaration's unit and range.

A variable that carries a config key is named ``<section>.<SI name>`` (``dynamics.backlash_um`` ->
``dynamics.backlash_m``), the SI name being the field of ``DynamicsParameters``; its unit is the key's
SI unit and its min/max the key's range in SI (an open bound: the next double inside; the shaft
stiffnesses, 0 = "derive" in the config, must be > 0 in the FMU). The modelDescription of every model
is checked against :data:`itvms.config.KEYS`, so a changed declaration that the FMU does not follow
fails here (``docs/model/fmu.md``, "Variables").
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import fields

import pytest
from fmpy import read_model_description

from dynamics.models import MODELS
from dynamics.params import DynamicsParameters
from fmu.modeldescription import Experiment, Info, model_description
from fmu.variables import KEYED_VARIABLES, variables
from itvms.config import KEYS
from itvms.keys import UNITS
from tests.fmu_support import built_fmus

#: config keys whose value 0 means "derived" (itvms.config): the FMU gets the derived value, > 0
POSITIVE_IN_FMU = {"dynamics.shaft_stiffness1_Nm_rad", "dynamics.shaft_stiffness2_Nm_rad"}


def _expected(key_name: str) -> tuple[str, str, float | None, float | None]:
    """FMU name, unit, min, max of the key (None = no bound), from the declaration alone."""
    k = KEYS[key_name]
    s = UNITS[k.unit].scale
    lo = None if k.lo is None else (math.nextafter(k.lo * s, math.inf) if k.lo_open else k.lo * s)
    hi = None if k.hi is None else (math.nextafter(k.hi * s, -math.inf) if k.hi_open else k.hi * s)
    if key_name in POSITIVE_IN_FMU:
        lo = max(lo or 0.0, math.nextafter(0.0, math.inf))
    return f"{k.section}.{k.si_name}", k.si_unit, lo, hi


def _md_variables(model: str, version: int) -> dict[str, dict[str, str]]:
    info = Info("m", "m", "m", "{0}", "0", 4, ("fmi2.c",))
    xml = model_description(version, variables(model), info, Experiment(0.0, 1.0, 1e-3, 1e-6))
    root = ET.fromstring(xml)
    out = {}
    for sv in root.iter("ScalarVariable" if version == 2 else "Float64"):
        attrs = dict(sv.attrib)
        if version == 2:
            real = sv.find("Real")
            if real is None:
                continue  # the Boolean parameters
            attrs.update(real.attrib)
        out[attrs["name"]] = attrs
    return out


def test_keyed_variables_are_config_keys_and_parameter_fields():
    """Each keyed variable is a field of DynamicsParameters or, for a run key, of RunSettings."""
    from dynamics.run import RunSettings

    names = {f.name for f in fields(DynamicsParameters)} | {f.name for f in fields(RunSettings)}
    assert KEYED_VARIABLES, "no FMU variable carries a config key"
    for fmu_name, key_name in KEYED_VARIABLES.items():
        assert key_name in KEYS
        assert fmu_name == _expected(key_name)[0]
        assert KEYS[key_name].si_name in names, (
            f"{fmu_name}: no DynamicsParameters/RunSettings.{KEYS[key_name].si_name}"
        )


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model", list(MODELS))
def test_model_description_agrees_with_keys(model, version):
    md = _md_variables(model, version)
    seen = 0
    for key_name in KEYED_VARIABLES.values():
        name, unit, lo, hi = _expected(key_name)
        if name not in md:
            continue  # not a variable of this model (e.g. the shafts of 8dof)
        seen += 1
        a = md[name]
        where = f"{model} FMI {version} {name} (config key {key_name}, itvms/config/)"
        assert a["unit"] == unit, f"{where}: unit {a['unit']} != {unit}"
        assert (float(a["min"]) if "min" in a else None) == lo, f"{where}: min {a.get('min')} != {lo!r}"
        assert (float(a["max"]) if "max" in a else None) == hi, f"{where}: max {a.get('max')} != {hi!r}"
    assert seen >= 4, f"{model}: only {seen} keyed variables"


def test_built_fmu_names_the_keys():
    md = read_model_description(str(built_fmus()[2]))
    by_name = {v.name: v for v in md.modelVariables}
    for name in ("dynamics.backlash_m", "dynamics.bearing_stiffness_N_m", "operating.speed_rad_s"):
        _, unit, lo, hi = _expected(KEYED_VARIABLES[name])
        v = by_name[name]
        assert (v.unit, float(v.min), float(v.max) if v.max is not None else None) == (unit, lo, hi), name
    assert by_name["operating.torque_Nm"].causality == "input"
    assert md.variableNamingConvention == "structured"
