"""The FMU's variables: one list per model drives ``vars.h`` and both model descriptions.

Value references are the list positions (0 = ``time``); every Real lives in one C array ``v[]``
indexed by value reference; the Boolean parameters of :data:`BOOLEANS` follow (value references
from ``len(variables(...))`` on). Each variable carries its FMI attributes (causality, variability,
initial) and, for outputs, the knowns it depends on directly (``deps``: state, input names and
``"time"``), so the model descriptions only render this list. See ``docs/model/fmu.md``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from dynamics.models import MODELS
from itvms.config import KEYS
from itvms.docstrings import fill
from itvms.errors import ConfigError
from itvms.keys import UNITS as KEY_UNITS

__all__ = [
    "Var",
    "KINDS",
    "MODELS",
    "KEYED_VARIABLES",
    "UNITS",
    "BOOLEANS",
    "variables",
    "parameter_names",
    "input_names",
    "state_names",
    "output_names",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "model": """\
model : str
    A key of :data:`dynamics.models.MODELS`.""",
}

#: kinds as the C layer sees them (KIND_<NAME> in vars.h)
KINDS = ("independent", "parameter", "input", "output", "state", "derivative", "local")

#: the models the FMU implements: the registry :data:`dynamics.models.MODELS` (each with its C file
#: ``fmu/c/models/<name>.c``)

#: unit name -> SI base-unit exponents (kg, m, s, rad); FMI BaseUnit attributes
UNITS: dict[str, dict[str, int]] = {
    "s": {"s": 1},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "kg": {"kg": 1},
    "kg.m2": {"kg": 1, "m": 2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N/m": {"kg": 1, "s": -2},
    "N.s/m": {"kg": 1, "s": -1},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m/rad": {"kg": 1, "m": 2, "s": -2, "rad": -1},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
    "1": {},
}


@dataclass(frozen=True)
class Var:
    """One Real variable of the FMU.

    ``kind`` is one of :data:`KINDS`; a ``state`` may also be an output (``output=True``); a
    ``derivative`` names its state in ``of``. ``lo``/``hi``: accepted range (inclusive) for the
    values an importer sets; ``nominal``: scale for the importer's error control; ``deps``: the
    knowns (state / input names, ``"time"``) an output depends on directly, ``None`` = all.
    """

    name: str
    kind: str
    unit: str
    description: str
    start: float = 0.0
    lo: float = -math.inf
    hi: float = math.inf
    nominal: float = 1.0
    output: bool = False
    of: str = ""
    deps: tuple[str, ...] | None = None

    @property
    def causality(self) -> str:
        """FMI causality."""
        if self.kind in ("independent", "parameter", "input"):
            return self.kind
        return "output" if (self.kind == "output" or self.output) else "local"

    @property
    def variability(self) -> str:
        """FMI variability."""
        return "fixed" if self.kind == "parameter" else "continuous"

    @property
    def initial(self) -> str | None:
        """FMI ``initial``: states are ``approx`` (computed when ``start_in_equilibrium``)."""
        return {"parameter": "exact", "state": "approx", "derivative": "calculated"}.get(
            self.kind, "calculated" if self.kind in ("output", "local") else None
        )

    @property
    def has_start(self) -> bool:
        return self.kind in ("parameter", "input", "state")


_INF = math.inf
_TINY = 1e-300

#: a parameter that carries a config key: its FMU name is ``<section>.<SI name>`` of the key
#: (``dynamics.backlash_um`` -> ``dynamics.backlash_m``, the name of the DynamicsParameters field),
#: unit, description and range come from the declaration (:data:`itvms.config.KEYS`)
KEYED = "key"

#: (name, unit, description, lo, hi, needs): the model parameters (docs/model/dynamics.md section 6);
#: ``needs``: the position state a model must have for the parameter to exist ("" = every model);
#: a row with unit KEYED names a config key instead (``lo`` > 0: the FMU also needs a value > 0)
_PARAMETERS: list[tuple[str, str, str, float, float, str]] = [
    ("mass_pinion", "kg", "mass m1 of the pinion body", _TINY, _INF, "x1"),
    ("mass_wheel", "kg", "mass m2 of the wheel body", _TINY, _INF, "x1"),
    ("inertia_pinion", "kg.m2", "polar moment of inertia I1 of the pinion", _TINY, _INF, ""),
    ("inertia_wheel", "kg.m2", "polar moment of inertia I2 of the wheel", _TINY, _INF, ""),
    ("base_radius_pinion", "m", "base radius r_b1 of the pinion", _TINY, _INF, ""),
    ("base_radius_wheel", "m", "base radius r_b2 of the wheel", _TINY, _INF, ""),
    (
        "operating.speed_rpm",
        KEYED,
        "nominal pinion speed Omega1 (reference of the relative angles)",
        0,
        0,
        "",
    ),
    ("dynamics.bearing_stiffness_N_m", KEYED, "", 0, 0, "x1"),
    ("dynamics.bearing_damping_N_s_m", KEYED, "", 0, 0, "x1"),
    ("mesh_damping", "N.s/m", "mesh damping coefficient c_m", 0.0, _INF, ""),
    ("dynamics.backlash_um", KEYED, "", 0, 0, ""),
    ("dynamics.ste_amplitude_um", KEYED, "", 0, 0, ""),
    ("stiffness_scale", "1", "factor applied to the stiffness table", _TINY, 1e3, ""),
    ("nominal_force", "N", "mesh force that seeds the load-axis evaluation k(theta, F)", _TINY, _INF, ""),
    ("dynamics.motor_inertia_kgm2", KEYED, "", 0, 0, "phim"),
    ("dynamics.load_inertia_kgm2", KEYED, "", 0, 0, "phiL"),
    (
        "dynamics.shaft_stiffness1_Nm_rad",
        KEYED,
        "torsional stiffness k_s1 of the motor-pinion shaft",
        1,
        0,
        "phim",
    ),
    (
        "dynamics.shaft_stiffness2_Nm_rad",
        KEYED,
        "torsional stiffness k_s2 of the wheel-load shaft",
        1,
        0,
        "phiL",
    ),
    (
        "shaft_damping_motor",
        "N.m.s/rad",
        "torsional damping c_s1 of the motor-pinion shaft",
        0.0,
        _INF,
        "phim",
    ),
    ("shaft_damping_load", "N.m.s/rad", "torsional damping c_s2 of the wheel-load shaft", 0.0, _INF, "phiL"),
    ("internal_step", "s", "Co-Simulation: largest internal RK4 step", 1e-12, 1.0, ""),
    (
        "dynamics.warmup_revs",
        KEYED,
        "revolutions of the angle gear integrated inside initialisation, ending at the start time "
        "(output starts in steady state; 0 = start from the initial state)",
        0,
        0,
        "",
    ),
]

#: (name, unit, description, lo, hi): the inputs, held between communication points
_INPUTS: list[tuple[str, str, str, float, float]] = [
    (
        "operating.torque_Nm",
        KEYED,
        "driving torque T1 (on the pinion; on the motor with a motor shaft)",
        0,
        0,
    ),
    (
        "torque_load",
        "N.m",
        "load torque T2 (on the wheel; on the load with a load shaft), against the rotation",
        -1e9,
        1e9,
    ),
]

#: the position states by the name of the Python model's position (``GearModel.positions``): FMU
#: name, unit, description, nominal, is_output; velocities follow (:data:`_VELOCITY`)
_POSITIONS: dict[str, tuple[str, str, str, float, bool]] = {
    "x1": ("x1", "m", "pinion centre displacement normal to the line of action", 1e-6, True),
    "y1": ("y1", "m", "pinion centre displacement along the line of action", 1e-6, True),
    "x2": ("x2", "m", "wheel centre displacement normal to the line of action", 1e-6, True),
    "y2": ("y2", "m", "wheel centre displacement along the line of action", 1e-6, True),
    "phim": ("phi_motor", "rad", "motor angle deviation theta_m - Omega1 t", 1e-4, False),
    "phi1": ("phi1", "rad", "pinion angle deviation theta1 - Omega1 t", 1e-4, False),
    "q": ("dte", "m", "dynamic transmission error q = r_b1 theta1 - r_b2 theta2", 1e-6, True),
    "phiL": ("phi_load", "rad", "load angle deviation theta_L - Omega2 t", 1e-4, False),
}
_VELOCITY = {
    "x1": ("vx1", "pinion centre velocity, x", 1e-3, False),
    "y1": ("vy1", "pinion centre velocity, y", 1e-3, False),
    "x2": ("vx2", "wheel centre velocity, x", 1e-3, False),
    "y2": ("vy2", "wheel centre velocity, y", 1e-3, False),
    "phi_motor": ("phi_motor_dot", "motor speed deviation", 1e-2, False),
    "phi1": ("phi1_dot", "pinion speed deviation", 1e-2, False),
    "dte": ("dte_velocity", "rate of the dynamic transmission error", 1e-3, True),
    "phi_load": ("phi_load_dot", "load speed deviation", 1e-2, False),
}
_DER_UNITS = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2"}

# direct dependencies (knowns) of the outputs; "MESH" = those of the mesh force
_ANGLE = ("time", "phi1", "dte")
_MESH_POS = ("time", "phi1", "dte", "y1", "y2")
_MESH = _MESH_POS + ("phi1_dot", "dte_velocity", "vy1", "vy2")

#: (name, unit, description, deps, needs): ``needs`` as for :data:`_PARAMETERS`
_OUTPUTS: list[tuple[str, str, str, Any, str]] = [
    ("dte_acceleration", "m/s2", "second derivative of the dynamic transmission error", "ACC", ""),
    ("mesh_deflection", "m", "mesh deflection delta = q + y1 - y2 - e(theta_a)", _MESH_POS, ""),
    ("mesh_force", "N", "dynamic mesh force F_m along the line of action", _MESH, ""),
    ("mesh_stiffness", "N/m", "mesh stiffness in use (table times stiffness_scale)", _MESH_POS, ""),
    ("contact", "1", "contact indicator H(delta): changes only at events", (), ""),
    ("theta_pinion", "rad", "pinion rotation angle theta1", ("time", "phi1"), ""),
    ("theta_wheel", "rad", "wheel rotation angle theta2", _ANGLE, ""),
    ("omega_pinion", "rad/s", "pinion speed", ("phi1_dot",), ""),
    ("omega_wheel", "rad/s", "wheel speed", ("phi1_dot", "dte_velocity"), ""),
    ("angle", "rad", "angle of the cracked gear modulo 2 pi (table angle)", _ANGLE, ""),
    ("ax1", "m/s2", "pinion bearing acceleration, x", ("x1", "vx1"), "x1"),
    ("ay1", "m/s2", "pinion bearing acceleration, y (the vibration signal)", _MESH + ("vy1",), "x1"),
    ("ax2", "m/s2", "wheel bearing acceleration, x", ("x2", "vx2"), "x1"),
    ("ay2", "m/s2", "wheel bearing acceleration, y", _MESH + ("vy2",), "x1"),
    ("omega_motor", "rad/s", "motor speed", ("phi_motor_dot",), "phim"),
    ("omega_load", "rad/s", "load speed", ("phi_load_dot",), "phiL"),
    (
        "shaft_torque_motor",
        "N.m",
        "torque in the motor-pinion shaft",
        ("phi_motor", "phi1", "phi_motor_dot", "phi1_dot"),
        "phim",
    ),
    (
        "shaft_torque_load",
        "N.m",
        "torque in the wheel-load shaft",
        ("phi1", "dte", "phi_load", "phi1_dot", "dte_velocity", "phi_load_dot"),
        "phiL",
    ),
]

_INDICATORS = [
    ("z_breakpoint_up", "rad", "event indicator: table angle minus the next breakpoint above"),
    ("z_breakpoint_down", "rad", "event indicator: table angle minus the breakpoint below"),
    ("z_contact_drive", "m", "event indicator: mesh deflection (drive-flank contact at >= 0)"),
    ("z_contact_back", "m", "event indicator: mesh deflection plus backlash (back-flank contact at < 0)"),
]

#: Boolean parameters (value references NVARS, NVARS + 1, ...): name, start, description
BOOLEANS = [
    (
        "use_resource_table",
        True,
        "read resources/stiffness_table.bin if present (else, or if absent, the table compiled in)",
    ),
    (
        "start_in_equilibrium",
        True,
        "compute the initial state as the static equilibrium at the start time (else the state start values)",
    ),
]


def _keyed(key_name: str, description: str, positive: bool) -> tuple[str, str, str, float, float]:
    """FMU name, unit, description and range (inclusive, SI) of the variable carrying ``key_name``.

    The range is the key's declared range in SI (an open bound becomes the next double inside it,
    since FMI's ``min``/``max`` are inclusive); ``positive``: the FMU also needs a value > 0 (a
    shaft stiffness of 0 means "derive it" in the config, the FMU gets the derived value).
    """
    k = KEYS[key_name]
    scale = KEY_UNITS[k.unit].scale
    lo = -_INF if k.lo is None else k.lo * scale
    hi = _INF if k.hi is None else k.hi * scale
    if k.lo_open:
        lo = math.nextafter(lo, _INF)
    if k.hi_open:
        hi = math.nextafter(hi, -_INF)
    if positive:
        lo = max(lo, math.nextafter(0.0, _INF))
    return f"{k.section}.{k.si_name}", k.si_unit, description or k.doc, lo, hi


def _rows(table: list) -> list[tuple]:
    """The rows of :data:`_PARAMETERS` or :data:`_INPUTS` with the KEYED ones resolved."""
    out = []
    for name, unit, desc, lo, hi, *needs in table:
        row = _keyed(name, desc, bool(lo)) if unit == KEYED else (name, unit, desc, lo, hi)
        out.append((*row, *needs))
    return out


#: FMU variable name -> the config key it carries (e.g. ``dynamics.backlash_m`` -> ``dynamics.backlash_um``);
#: the Python attribute of :class:`dynamics.params.DynamicsParameters` is ``KEYS[key].si_name``
KEYED_VARIABLES: dict[str, str] = {
    _keyed(key_name, "", False)[0]: key_name
    for key_name in [r[0] for r in _PARAMETERS if r[1] == KEYED] + [r[0] for r in _INPUTS if r[1] == KEYED]
}


def _positions(model: str) -> tuple[str, ...]:
    """The position states of ``model`` (Python names, :attr:`GearModel.positions`)."""
    if not isinstance(model, str) or model not in MODELS:
        raise ConfigError(f"FMU model must be one of {', '.join(map(repr, MODELS))}; got {model!r}")
    pos = MODELS[model].positions
    unknown = [p for p in pos if p not in _POSITIONS]
    if unknown:
        raise ConfigError(
            f"model {model!r}: no FMU state for the positions {unknown} (fmu/variables.py _POSITIONS)"
        )
    return pos


def _present(needs: str, positions: tuple[str, ...]) -> bool:
    return not needs or needs in positions


@fill(_DOC)
def parameter_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the Real parameters of ``model`` (a key of :data:`dynamics.models.MODELS`).

    Parameters
    ----------
    %(model)s

    Returns
    -------
    parameter_names : tuple of str
        The names.
    """
    pos = _positions(model)
    return tuple(r[0] for r in _rows(_PARAMETERS) if _present(r[5], pos))


@fill(_DOC)
def input_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the inputs (the same for every model).

    Parameters
    ----------
    %(model)s

    Returns
    -------
    input_names : tuple of str
        The names.
    """
    _positions(model)
    return tuple(r[0] for r in _rows(_INPUTS))


@fill(_DOC)
def state_names(model: str = "6dof") -> tuple[str, ...]:
    """Continuous states of ``model``: positions, then their velocities (FMU names).

    Parameters
    ----------
    %(model)s

    Returns
    -------
    state_names : tuple of str
        The names.
    """
    pos = [_POSITIONS[p][0] for p in _positions(model)]
    return tuple(pos + [_VELOCITY[p][0] for p in pos])


@fill(_DOC)
def output_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the variables with causality output (output states first).

    Parameters
    ----------
    %(model)s

    Returns
    -------
    output_names : tuple of str
        The names.
    """
    return tuple(v.name for v in variables(model) if v.causality == "output")


def _acc_deps(positions: tuple[str, ...], torque: tuple[str, ...]) -> tuple[str, ...]:
    if "phim" in positions:  # the torques act on the motor and the load, not on q directly
        return _MESH + ("phi_motor", "phi_motor_dot", "phi_load", "phi_load_dot")
    return _MESH + torque


def _state_vars(positions: tuple[str, ...], s: Callable[[str], float]) -> list[Var]:
    """The states (positions, then velocities) and their derivatives."""
    rows = [_POSITIONS[p] for p in positions]
    rows += [(_VELOCITY[n][0], _DER_UNITS[u], *_VELOCITY[n][1:]) for n, u, *_ in rows]
    out = [
        Var(
            name, "state", unit, desc, s(name), -1e12, 1e12, nominal, is_out, deps=(name,) if is_out else None
        )
        for name, unit, desc, nominal, is_out in rows
    ]
    out += [
        Var(f"der({name})", "derivative", _DER_UNITS[unit], f"derivative of {name}", nominal=nominal, of=name)
        for name, unit, _desc, nominal, _ in rows
    ]
    return out


def variables(model: str = "6dof", start: Mapping[str, float] | None = None) -> list[Var]:
    """The variable list of ``model`` with start values.

    Parameters
    ----------
    model : str
        A key of :data:`dynamics.models.MODELS`; its positions select the parameters, states and
        outputs (a bearing parameter exists when the model has ``x1``, a motor-shaft one with ``phim``).
    start : mapping, optional
        Start value (SI units) of every parameter, input and state by name (missing ones: 0).

    Returns
    -------
    variables : list of Var
        In value-reference order.
    """
    pos = _positions(model)
    start = dict(start or {})
    inputs = _rows(_INPUTS)
    known = set(state_names(model)) | {"time"} | {r[0] for r in inputs}

    def s(name: str) -> float:
        return float(start.get(name, 0.0))

    out = [Var("time", "independent", "s", "simulation time")]
    for name, unit, desc, lo, hi, needs in _rows(_PARAMETERS):
        if _present(needs, pos):
            out.append(Var(name, "parameter", unit, desc, s(name), lo, hi))
    for name, unit, desc, lo, hi in inputs:
        out.append(Var(name, "input", unit, desc, s(name), lo, hi))
    out += _state_vars(pos, s)
    torque = tuple(r[0] for r in inputs)
    for name, unit, desc, deps, needs in _OUTPUTS:
        if _present(needs, pos):
            dl = _acc_deps(pos, torque) if deps == "ACC" else deps
            out.append(Var(name, "output", unit, desc, deps=tuple(k for k in dl if k in known)))
    for name, unit, desc in _INDICATORS:
        out.append(Var(name, "local", unit, desc))
    return out
