"""The key declaration (itvms.config.KEYS) is the single source: everything derived from it agrees.

Checked here: names carry their units; docs/CONFIG.md is generated from the declaration; the choices
of the dynamics keys are the names of the dynamics registries; the stiffness cache key follows the
declared table relevance; the sweep's column units come from the declaration; every key refuses
out-of-range values and values of the wrong type with a message naming the key and the range.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itvms.config import KEYS, Config, apply_dict, table_config
from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, UNITS

ROOT = Path(__file__).resolve().parents[2]


def test_every_field_is_declared_once():
    n = sum(len(fields(getattr(Config(), f.name))) for f in fields(Config))
    assert len(KEYS) == n
    for k in KEYS.values():
        assert k.doc and k.table in (TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED), k.name


def test_names_carry_their_units():
    for k in KEYS.values():
        suffix = UNITS[k.unit].suffix
        if not k.stem_unit:
            assert k.name == "surface.G", k.name  # the one documented exception: read in surface.L_mm's unit
            continue
        if suffix:
            assert k.field.endswith("_" + suffix), f"{k.name}: unit {k.unit!r} but the name lacks _{suffix}"
        else:
            assert k.si_name == k.field, k.name


def test_defaults_satisfy_their_own_declaration():
    for k in KEYS.values():
        k.check(k.default)


def test_si_names_and_scales():
    assert KEYS["dynamics.backlash_um"].si_name == "backlash_m"
    assert KEYS["operating.speed_rpm"].si_name == "speed_rad_s"
    assert KEYS["crack.depth_pct"].si_name == "depth"
    assert KEYS["operating.speed_rpm"].to_si(60.0) == pytest.approx(2.0 * math.pi)
    assert KEYS["gear.module_mm"].to_si(4.5) == pytest.approx(4.5e-3)
    assert KEYS["crack.angle_deg"].to_si(90.0) == pytest.approx(math.pi / 2)


def test_config_docs_are_generated_from_the_declaration():
    r = subprocess.run([sys.executable, str(ROOT / "docs" / "config_keys.py"), "--check"], cwd=ROOT)
    assert r.returncode == 0, "docs/CONFIG.md is stale: run `python docs/config_keys.py`"
    text = (ROOT / "docs" / "CONFIG.md").read_text(encoding="utf-8")
    for name in KEYS:
        assert f"`{name}`" in text, name


def test_dynamics_choices_are_the_registries():
    from dynamics.integrate import ENGINES, METHODS
    from dynamics.models import MODELS

    assert KEYS["dynamics.model"].choices == tuple(MODELS)
    assert KEYS["dynamics.method"].choices == tuple(METHODS)
    assert KEYS["dynamics.engine"].choices == tuple(ENGINES)


@pytest.mark.parametrize("name", [n for n, k in KEYS.items() if k.table == TABLE_NEVER])
def test_keys_that_never_change_the_table_leave_the_cache_key(name):
    k = KEYS[name]
    value = _other_valid_value(k)
    try:
        cfg = apply_dict(Config(), {k.section: {k.field: value}})
    except ConfigError:  # valid on its own, refused by a rule between keys: the (closed) upper bound
        assert k.hi is not None and not k.hi_open, name
        cfg = apply_dict(Config(), {k.section: {k.field: k.hi}})
    assert table_config(cfg) == table_config(Config()), name


def test_lubricated_keys_change_the_table_only_when_lubricated():
    wet = Config().with_(operating={"speed_rpm": 600.0})
    assert table_config(wet) != table_config(Config())
    dry = {"lubrication": False, "roughness": False}
    a = Config().with_(model=dry)
    b = Config().with_(model=dry, operating={"speed_rpm": 600.0}, lubricant={"eta0_Pas": 0.1})
    assert table_config(a) == table_config(b)


def test_healthy_crack_forms_share_the_cache_key():
    a = Config().with_(crack={"type": "none"})
    b = Config().with_(crack={"depth_pct": 0.0, "angle_deg": 60.0})
    assert table_config(a) == table_config(b)


def test_sweep_column_units_come_from_the_declaration():
    from itvms.app.sweep_store import column_metadata

    md = column_metadata(["crack.depth_pct", "dynamics.backlash_um", "surface.G"], 2, 1, "none")
    assert md["crack.depth_pct"]["unit"] == "%"
    assert md["dynamics.backlash_um"]["unit"] == "µm"
    assert md["surface.G"]["unit"] == "mm"


def _other_valid_value(k):
    if k.choices is not None:
        return next(c for c in k.choices if c != k.default)
    if k.type == "bool":
        return not k.default
    lo = k.lo if k.lo is not None else -1.0
    hi = k.hi if k.hi is not None else lo + 2.0
    v = 0.5 * (lo + hi) if math.isfinite(hi - lo) else lo + 1.0
    return int(v) if k.type == "int" else v


_NUMERIC = [k for k in KEYS.values() if k.type in ("float", "int", "float?") and k.choices is None]


@settings(max_examples=150, deadline=None)
@given(k=st.sampled_from(_NUMERIC), data=st.data())
def test_out_of_range_values_are_refused_naming_key_and_range(k, data):
    outside = []
    if k.lo is not None:
        outside.append(
            st.floats(max_value=float(k.lo), exclude_max=not k.lo_open, allow_nan=False, allow_infinity=False)
        )
    if k.hi is not None:
        outside.append(
            st.floats(min_value=float(k.hi), exclude_min=not k.hi_open, allow_nan=False, allow_infinity=False)
        )
    outside.append(st.sampled_from([math.nan, math.inf, -math.inf]))
    v = data.draw(st.one_of(outside))
    if k.type == "int":
        if not math.isfinite(v):
            return
        v = math.floor(v) if k.lo is not None and v <= k.lo else math.ceil(v)
        if k.contains(v):
            return
    with pytest.raises(ConfigError) as exc:
        apply_dict(Config(), {k.section: {k.field: v}})
    assert k.name in str(exc.value) and "must be" in str(exc.value)


@settings(max_examples=80, deadline=None)
@given(k=st.sampled_from(list(KEYS.values())), bad=st.sampled_from(["abc", [1, "x"], {"a": 1}, "1e400x"]))
def test_wrong_types_are_refused_naming_the_key(k, bad):
    if k.type == "str" and isinstance(bad, str) and k.choices is None:
        return  # any string is a string
    with pytest.raises(ConfigError) as exc:
        apply_dict(Config(), {k.section: {k.field: bad}})
    assert k.name in str(exc.value)


_BOUNDS = [
    (k, b)
    for k in _NUMERIC
    for b, is_open in ((k.lo, k.lo_open), (k.hi, k.hi_open))
    if b is not None and not is_open
]


@pytest.mark.parametrize(("k", "bound"), _BOUNDS, ids=[f"{k.name}={b:g}" for k, b in _BOUNDS])
def test_closed_bounds_are_accepted(k, bound):
    """A value on a closed bound of its declared range is valid for the key itself (the declaration
    says so); a refusal may only come from a documented cross-check with another key."""
    v = int(bound) if k.type == "int" else float(bound)
    try:
        cfg = apply_dict(Config(), {k.section: {k.field: v}})
    except ConfigError as exc:
        # only a range derived from another key (crack.tooth < gear.z1 ...) may refuse it
        assert k.range_text() not in str(exc), f"{k.name} = {v!r} is on its declared bound: {exc}"
        return
    assert getattr(getattr(cfg, k.section), k.field) == v


def test_key_range_is_written_in_interval_notation():
    """``key(within=...)`` reads the notation :meth:`Key.range_text` prints (integers stay ``int``)."""
    from itvms.keys import _interval

    assert _interval("(0.0, 1e4]") == dict(lo=0.0, hi=1e4, lo_open=True, hi_open=False)
    assert _interval("[0, inf)") == dict(lo=0, hi=None, lo_open=False, hi_open=False)
    assert type(_interval("[8, 400]")["lo"]) is int
    with pytest.raises(ValueError, match=r"\[lo, hi\]"):
        _interval("0, 1")
