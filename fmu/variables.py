"""The FMU's variables: one list per model drives ``vars.h`` and both model descriptions.

Value references are the list positions (0 = ``time``); every Real lives in one C array ``v[]``
indexed by value reference; the Boolean parameters of :data:`BOOLEANS` follow (value references
from ``len(variables(...))`` on). Each variable carries its FMI attributes (causality, variability,
initial) and, for outputs, the knowns it depends on directly (``deps``: state, input names and
``"time"``), so the model descriptions only render this list. See ``docs/model/fmu.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from itvms.errors import ConfigError

__all__ = [
    "Var",
    "KINDS",
    "MODELS",
    "UNITS",
    "BOOLEANS",
    "variables",
    "parameter_names",
    "input_names",
    "state_names",
    "output_names",
]

#: kinds as the C layer sees them (KIND_<NAME> in vars.h)
KINDS = ("independent", "parameter", "input", "output", "state", "derivative", "local")

#: models the FMU implements (``docs/model/dynamics.md`` section 4)
MODELS = ("1dof", "6dof", "8dof")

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

#: (name, unit, description, lo, hi, models): the model parameters (docs/model/dynamics.md section 6)
_PARAMETERS = [
    ("mass_pinion", "kg", "mass m1 of the pinion body", _TINY, _INF, "68"),
    ("mass_wheel", "kg", "mass m2 of the wheel body", _TINY, _INF, "68"),
    ("inertia_pinion", "kg.m2", "polar moment of inertia I1 of the pinion", _TINY, _INF, "168"),
    ("inertia_wheel", "kg.m2", "polar moment of inertia I2 of the wheel", _TINY, _INF, "168"),
    ("base_radius_pinion", "m", "base radius r_b1 of the pinion", _TINY, _INF, "168"),
    ("base_radius_wheel", "m", "base radius r_b2 of the wheel", _TINY, _INF, "168"),
    (
        "speed_pinion",
        "rad/s",
        "nominal pinion speed Omega1 (reference of the relative angles)",
        _TINY,
        _INF,
        "168",
    ),
    ("bearing_stiffness", "N/m", "radial stiffness k_b of each bearing (x and y)", _TINY, _INF, "68"),
    ("bearing_damping", "N.s/m", "radial damping c_b of each bearing (x and y)", 0.0, _INF, "68"),
    ("mesh_damping", "N.s/m", "mesh damping coefficient c_m", 0.0, _INF, "168"),
    ("backlash", "m", "total backlash B along the line of action (0 = linear mesh)", 0.0, 1e-2, "168"),
    (
        "ste_amplitude",
        "m",
        "amplitude e_a of the static transmission error e_a sin(z_a theta_a)",
        0.0,
        1e-2,
        "168",
    ),
    ("stiffness_scale", "1", "factor applied to the stiffness table", _TINY, 1e3, "168"),
    ("nominal_force", "N", "mesh force that seeds the load-axis evaluation k(theta, F)", _TINY, _INF, "168"),
    ("motor_inertia", "kg.m2", "inertia I_m of the driving motor", _TINY, _INF, "8"),
    ("load_inertia", "kg.m2", "inertia I_L of the load", _TINY, _INF, "8"),
    (
        "shaft_stiffness_motor",
        "N.m/rad",
        "torsional stiffness k_s1 of the motor-pinion shaft",
        _TINY,
        _INF,
        "8",
    ),
    ("shaft_stiffness_load", "N.m/rad", "torsional stiffness k_s2 of the wheel-load shaft", _TINY, _INF, "8"),
    ("shaft_damping_motor", "N.m.s/rad", "torsional damping c_s1 of the motor-pinion shaft", 0.0, _INF, "8"),
    ("shaft_damping_load", "N.m.s/rad", "torsional damping c_s2 of the wheel-load shaft", 0.0, _INF, "8"),
    ("internal_step", "s", "Co-Simulation: largest internal RK4 step", 1e-12, 1.0, "168"),
]

_INPUTS = [
    ("torque_drive", "N.m", "driving torque T1 (on the pinion; on the motor in 8dof)"),
    ("torque_load", "N.m", "load torque T2 (on the wheel; on the load in 8dof), against the rotation"),
]

#: (name, unit, description, nominal, is_output, models), position states; velocities follow
_POSITIONS = [
    ("x1", "m", "pinion centre displacement normal to the line of action", 1e-6, True, "68"),
    ("y1", "m", "pinion centre displacement along the line of action", 1e-6, True, "68"),
    ("x2", "m", "wheel centre displacement normal to the line of action", 1e-6, True, "68"),
    ("y2", "m", "wheel centre displacement along the line of action", 1e-6, True, "68"),
    ("phi_motor", "rad", "motor angle deviation theta_m - Omega1 t", 1e-4, False, "8"),
    ("phi1", "rad", "pinion angle deviation theta1 - Omega1 t", 1e-4, False, "168"),
    ("dte", "m", "dynamic transmission error q = r_b1 theta1 - r_b2 theta2", 1e-6, True, "168"),
    ("phi_load", "rad", "load angle deviation theta_L - Omega2 t", 1e-4, False, "8"),
]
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

#: (name, unit, description, deps, models)
_OUTPUTS = [
    ("dte_acceleration", "m/s2", "second derivative of the dynamic transmission error", "ACC", "168"),
    ("mesh_deflection", "m", "mesh deflection delta = q + y1 - y2 - e(theta_a)", _MESH_POS, "168"),
    ("mesh_force", "N", "dynamic mesh force F_m along the line of action", _MESH, "168"),
    ("mesh_stiffness", "N/m", "mesh stiffness in use (table times stiffness_scale)", _MESH_POS, "168"),
    ("contact", "1", "contact indicator H(delta): changes only at events", (), "168"),
    ("theta_pinion", "rad", "pinion rotation angle theta1", ("time", "phi1"), "168"),
    ("theta_wheel", "rad", "wheel rotation angle theta2", _ANGLE, "168"),
    ("omega_pinion", "rad/s", "pinion speed", ("phi1_dot",), "168"),
    ("omega_wheel", "rad/s", "wheel speed", ("phi1_dot", "dte_velocity"), "168"),
    ("angle", "rad", "angle of the cracked gear modulo 2 pi (table angle)", _ANGLE, "168"),
    ("ax1", "m/s2", "pinion bearing acceleration, x", ("x1", "vx1"), "68"),
    ("ay1", "m/s2", "pinion bearing acceleration, y (the vibration signal)", _MESH + ("vy1",), "68"),
    ("ax2", "m/s2", "wheel bearing acceleration, x", ("x2", "vx2"), "68"),
    ("ay2", "m/s2", "wheel bearing acceleration, y", _MESH + ("vy2",), "68"),
    ("omega_motor", "rad/s", "motor speed", ("phi_motor_dot",), "8"),
    ("omega_load", "rad/s", "load speed", ("phi_load_dot",), "8"),
    (
        "shaft_torque_motor",
        "N.m",
        "torque in the motor-pinion shaft",
        ("phi_motor", "phi1", "phi_motor_dot", "phi1_dot"),
        "8",
    ),
    (
        "shaft_torque_load",
        "N.m",
        "torque in the wheel-load shaft",
        ("phi1", "dte", "phi_load", "phi1_dot", "dte_velocity", "phi_load_dot"),
        "8",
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

_MODEL_DIGIT = {"1dof": "1", "6dof": "6", "8dof": "8"}


def _check_model(model: str) -> str:
    if model not in MODELS:
        raise ConfigError(f"FMU model must be one of {', '.join(map(repr, MODELS))}; got {model!r}")
    return _MODEL_DIGIT[model]


def parameter_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the Real parameters of ``model``."""
    d = _check_model(model)
    return tuple(p[0] for p in _PARAMETERS if d in p[5])


def input_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the inputs (the same for every model)."""
    _check_model(model)
    return tuple(i[0] for i in _INPUTS)


def state_names(model: str = "6dof") -> tuple[str, ...]:
    """Continuous states of ``model``: positions, then their velocities."""
    d = _check_model(model)
    pos = [p[0] for p in _POSITIONS if d in p[5]]
    return tuple(pos + [_VELOCITY[p][0] for p in pos])


def output_names(model: str = "6dof") -> tuple[str, ...]:
    """Names of the variables with causality output (output states first)."""
    return tuple(v.name for v in variables(model) if v.causality == "output")


def _acc_deps(model: str) -> tuple[str, ...]:
    if model == "8dof":  # the torques act on the motor and the load, not on q directly
        return _MESH + ("phi_motor", "phi_motor_dot", "phi_load", "phi_load_dot")
    return _MESH + ("torque_drive", "torque_load")


def variables(model: str = "6dof", start: Mapping[str, float] | None = None) -> list[Var]:
    """The variable list of ``model`` with start values.

    Parameters
    ----------
    model : {"1dof", "6dof", "8dof"}
    start : mapping, optional
        Start value (SI units) of every parameter, input and state by name (missing ones: 0).

    Returns
    -------
    list of Var
        In value-reference order.
    """
    d = _check_model(model)
    start = dict(start or {})
    states = set(state_names(model))
    known = states | {"time", "torque_drive", "torque_load"}

    def s(name: str) -> float:
        return float(start.get(name, 0.0))

    out = [Var("time", "independent", "s", "simulation time")]
    for name, unit, desc, lo, hi, models in _PARAMETERS:
        if d in models:
            out.append(Var(name, "parameter", unit, desc, s(name), lo, hi))
    for name, unit, desc in _INPUTS:
        out.append(Var(name, "input", unit, desc, s(name), -1e9, 1e9))
    pos = [p for p in _POSITIONS if d in p[5]]
    rows = [(n, u, de, nom, o) for n, u, de, nom, o, _ in pos]
    rows += [(_VELOCITY[n][0], _DER_UNITS[u], *_VELOCITY[n][1:]) for n, u, *_ in pos]
    for name, unit, desc, nominal, is_out in rows:
        out.append(
            Var(
                name,
                "state",
                unit,
                desc,
                s(name),
                -1e12,
                1e12,
                nominal,
                is_out,
                deps=(name,) if is_out else None,
            )
        )
    for name, unit, _desc, nominal, _ in rows:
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
    for name, unit, desc, deps, models in _OUTPUTS:
        if d in models:
            dl = _acc_deps(model) if deps == "ACC" else deps
            out.append(Var(name, "output", unit, desc, deps=tuple(k for k in dl if k in known)))
    for name, unit, desc in _INDICATORS:
        out.append(Var(name, "local", unit, desc))
    return out
