"""The FMU's variables: one list drives the generated C header (``vars.h``) and both model descriptions.

Value references are the list positions (0 = ``time``); every Real lives in one C array ``v[]``
indexed by value reference; the Boolean parameters are the
Booleans of :data:`BOOLEANS` (value references from ``len(variables(...))`` on).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

__all__ = [
    "Var",
    "KINDS",
    "PARAMETER_NAMES",
    "INPUT_NAMES",
    "OUTPUT_NAMES",
    "STATE_NAMES",
    "variables",
    "UNITS",
    "BOOLEANS",
]

#: kinds as the C layer sees them (KIND_<NAME> in vars.h)
KINDS = ("independent", "parameter", "input", "output", "state", "derivative", "local")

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
    "1": {},
}


@dataclass(frozen=True)
class Var:
    """One Real variable of the FMU.

    ``kind`` is one of :data:`KINDS`; a ``state`` may also be an output (``output=True``); a
    ``derivative`` names its state in ``of``. ``lo``/``hi``: accepted range (inclusive) for the
    values an importer sets; ``nominal``: scale for the importer's error control.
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


_INF = math.inf
_TINY = 1e-300

#: (name, unit, description, lo, hi): the dynamic model's parameters (docs/model/dynamics.md section 6)
_PARAMETERS = [
    ("mass_pinion", "kg", "mass m1 of the pinion body", _TINY, _INF),
    ("mass_wheel", "kg", "mass m2 of the wheel body", _TINY, _INF),
    ("inertia_pinion", "kg.m2", "polar moment of inertia I1 of the pinion", _TINY, _INF),
    ("inertia_wheel", "kg.m2", "polar moment of inertia I2 of the wheel", _TINY, _INF),
    ("base_radius_pinion", "m", "base radius r_b1 of the pinion", _TINY, _INF),
    ("base_radius_wheel", "m", "base radius r_b2 of the wheel", _TINY, _INF),
    (
        "speed_pinion",
        "rad/s",
        "nominal pinion speed Omega1 (the reference of the relative angles)",
        _TINY,
        _INF,
    ),
    ("bearing_stiffness", "N/m", "radial stiffness k_b of each bearing (x and y)", _TINY, _INF),
    ("bearing_damping", "N.s/m", "radial damping c_b of each bearing (x and y)", 0.0, _INF),
    ("mesh_damping_ratio", "1", "mesh damping ratio zeta_m (c_m = 2 zeta_m sqrt(k_mean m_e))", 0.0, 1.0),
    ("backlash", "m", "total backlash B along the line of action (0 = linear mesh)", 0.0, 1e-2),
    ("ste_amplitude", "m", "amplitude e_a of the static transmission error e_a sin(z_a theta_a)", 0.0, 1e-2),
    ("stiffness_scale", "1", "factor applied to the stiffness table", _TINY, 1e3),
    ("internal_step", "s", "Co-Simulation: largest internal RK4 step", 1e-12, 1.0),
]

_INPUTS = [
    ("torque_drive", "N.m", "driving torque T1 on the pinion (in +theta1)"),
    ("torque_load", "N.m", "load torque T2 on the wheel (against +theta2)"),
]

#: (name, unit, description, nominal, is_output), the state vector z of docs/model/dynamics.md 4.2
_STATES = [
    ("x1", "m", "pinion centre displacement normal to the line of action", 1e-6, True),
    ("y1", "m", "pinion centre displacement along the line of action", 1e-6, True),
    ("x2", "m", "wheel centre displacement normal to the line of action", 1e-6, True),
    ("y2", "m", "wheel centre displacement along the line of action", 1e-6, True),
    ("phi1", "rad", "pinion angle deviation theta1 - Omega1 t", 1e-4, False),
    ("dte", "m", "dynamic transmission error q = r_b1 theta1 - r_b2 theta2", 1e-6, True),
    ("vx1", "m/s", "pinion centre velocity, x", 1e-3, False),
    ("vy1", "m/s", "pinion centre velocity, y", 1e-3, False),
    ("vx2", "m/s", "wheel centre velocity, x", 1e-3, False),
    ("vy2", "m/s", "wheel centre velocity, y", 1e-3, False),
    ("phi1_dot", "rad/s", "pinion speed deviation", 1e-2, False),
    ("dte_velocity", "m/s", "rate of the dynamic transmission error", 1e-3, True),
]
_DER_UNITS = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2"}

_OUTPUTS = [
    ("dte_acceleration", "m/s2", "second derivative of the dynamic transmission error"),
    ("mesh_deflection", "m", "mesh deflection delta = q + y1 - y2 - e(theta_a)"),
    ("mesh_force", "N", "dynamic mesh force F_m along the line of action"),
    ("mesh_stiffness", "N/m", "mesh stiffness in use (table times stiffness_scale)"),
    ("contact", "1", "contact indicator H(delta)"),
    ("theta_pinion", "rad", "pinion rotation angle theta1"),
    ("theta_wheel", "rad", "wheel rotation angle theta2"),
    ("omega_pinion", "rad/s", "pinion speed"),
    ("omega_wheel", "rad/s", "wheel speed"),
    ("angle", "rad", "angle of the cracked gear modulo 2 pi (table angle)"),
    ("ax1", "m/s2", "pinion bearing acceleration, x"),
    ("ay1", "m/s2", "pinion bearing acceleration, y (the vibration signal)"),
    ("ax2", "m/s2", "wheel bearing acceleration, x"),
    ("ay2", "m/s2", "wheel bearing acceleration, y"),
]

_INDICATORS = [
    ("z_breakpoint_up", "rad", "event indicator: table angle minus the next breakpoint above"),
    ("z_breakpoint_down", "rad", "event indicator: table angle minus the breakpoint below"),
    ("z_contact_drive", "m", "event indicator: mesh deflection (drive-flank contact at >= 0)"),
    ("z_contact_back", "m", "event indicator: mesh deflection plus backlash (back-flank contact at < 0)"),
]

#: Boolean parameters (value references NVARS, NVARS + 1, ...): name, start, description
BOOLEANS = [
    ("use_resource_table", True, "read resources/stiffness_table.bin (else the table compiled into the FMU)"),
    (
        "start_in_equilibrium",
        True,
        "compute the initial state as the static equilibrium at theta_a = 0 (else the state start values)",
    ),
]

PARAMETER_NAMES = tuple(p[0] for p in _PARAMETERS)
INPUT_NAMES = tuple(p[0] for p in _INPUTS)
STATE_NAMES = tuple(p[0] for p in _STATES)
OUTPUT_NAMES = tuple([s[0] for s in _STATES if s[4]] + [o[0] for o in _OUTPUTS])


def variables(start: dict[str, float]) -> list[Var]:
    """The variable list with start values.

    Parameters
    ----------
    start : dict
        Start value (SI units) of every parameter, input and state, keyed by variable name.

    Returns
    -------
    list of Var
        In value-reference order.

    Raises
    ------
    KeyError
        A parameter, input or state has no start value.
    """
    out = [Var("time", "independent", "s", "simulation time")]
    for name, unit, desc, lo, hi in _PARAMETERS:
        out.append(Var(name, "parameter", unit, desc, float(start[name]), lo, hi))
    for name, unit, desc in _INPUTS:
        out.append(Var(name, "input", unit, desc, float(start[name]), -1e9, 1e9))
    for name, unit, desc, nominal, is_out in _STATES:
        out.append(Var(name, "state", unit, desc, float(start[name]), -1e12, 1e12, nominal, is_out))
    for name, unit, _desc, nominal, _ in _STATES:
        out.append(
            Var(
                f"der({name})",
                "derivative",
                _DER_UNITS[unit],
                f"derivative of {name}",
                nominal=nominal,
                of=name,
            )
        )
    for name, unit, desc in _OUTPUTS:
        out.append(Var(name, "output", unit, desc))
    for name, unit, desc in _INDICATORS:
        out.append(Var(name, "local", unit, desc))
    return out


def with_start(vars_: list[Var], **values: float) -> list[Var]:
    """Copy of ``vars_`` with some start values replaced (by name)."""
    return [replace(v, start=float(values[v.name])) if v.name in values else v for v in vars_]
