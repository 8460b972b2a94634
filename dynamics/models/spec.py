"""The description of a gear-pair model as data, shared by every model (``docs/model/dynamics.md`` 4.5).

A model is written down once, as a :class:`ModelSpec`: its physical coordinates ``u`` with units
and inertias, the support springs and dampers (bearings, shafts), the mesh vector ``g``
(``delta = g . u - e``, the mesh force ``F_m`` acts as ``-g F_m``), the external torques ``f``, the
integration states ``z = T u`` and the recorded signals as linear forms of ``u``, ``u'``, ``u''``.
:func:`assemble` turns element lists into the matrices; the building blocks below (the torsional
pair, the bearings, the shafts and their signals) are the pieces the models of
:mod:`dynamics.models` are made of. :class:`Segment` and :class:`SpeedRamp` are the inputs of the
generated equations (:mod:`dynamics.models.base`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

from dynamics.params import DynamicsParameters
from itvms.docstrings import fill
from itvms.errors import ConfigError

#: the regimes and description types that :mod:`dynamics.models` re-exports
MODEL_TYPES = ("LINEAR", "DRIVE", "GAP", "BACK", "REGIMES", "Segment", "SpeedRamp", "Signal", "ModelSpec")

__all__ = [
    *MODEL_TYPES,
    "MODEL_TYPES",
    "Dof",
    "Support",
    "assemble",
    "transmission_error",
    "position_state",
    "pair_signals",
    "CONTACT_SIGNAL",
    "PAIR_SIGNAL_NAMES",
    "BEARING_SIGNAL_NAMES",
    "SHAFT_SIGNAL_NAMES",
    "bearing_dofs",
    "bearing_supports",
    "shaft_supports",
    "bearing_signals",
    "shaft_signals",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "p": """\
p : dynamics.params.DynamicsParameters
    Model parameters (SI).""",
    "i": """\
i : int
    Gear (1 pinion, 2 wheel).""",
}

#: contact regimes: LINEAR (no backlash), DRIVE (drive flank, delta > 0), GAP (-B <= delta <= 0),
#: BACK (back flank, delta < -B)
LINEAR, DRIVE, GAP, BACK = 0, 1, 2, 3
REGIMES = ("linear", "drive", "gap", "back")


@dataclass(frozen=True)
class Segment:
    """One smooth piece of the motion.

    ``lo``/``hi``: unwrapped angles of the angle gear (rad) between which the stiffness is evaluated
    (clamped to [lo, hi - eps]; +-inf = no breakpoint); ``regime``: one of the contact regimes.
    """

    lo: float = -math.inf
    hi: float = math.inf
    regime: int = LINEAR


@dataclass(frozen=True)
class SpeedRamp:
    """A linear run-up of the nominal motion (``docs/model/dynamics.md`` section 4.6).

    From ``t0`` on the nominal pinion speed is ``Omega1(t) = Omega1 + alpha1 (t - t0)`` (``Omega1``:
    ``params.speed_rad_s``), so the nominal angles are ``Omega_j t + alpha_j (t - t0)^2 / 2`` with every
    nominal speed in the fixed ratio of the pair. The model is valid for ``t >= t0`` only.

    Attributes
    ----------
    alpha1 : float
        Nominal angular acceleration of the pinion, rad/s^2 (finite; < 0 = run-down).
    t0 : float
        Start of the ramp, s.
    """

    alpha1: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        for name, v in (("alpha1", self.alpha1), ("t0", self.t0)):
            if not (isinstance(v, int | float) and math.isfinite(v)):
                raise ConfigError(f"SpeedRamp.{name} must be a finite number; got {v!r}")


# ---------------------------------------------------------------------------------------- description

#: a physical coordinate: (name, unit, inertia in kg or kg m^2)
Dof = tuple[str, str, float]
#: a spring-damper ``(i, j, k, c)`` between the coordinates ``i`` and ``j`` (``j=None``: to ground), SI
Support = tuple[str, str | None, float, float]


@dataclass(frozen=True)
class Signal:
    """A recorded signal ``const + a . u + b . u' + c . u''`` (coefficients by coordinate name).

    Mesh signals (``angle``, ``mesh_deflection``, ``mesh_force``, ``mesh_stiffness``, ``contact``)
    have ``kind="mesh"`` and are computed by the mesh law.
    """

    name: str
    unit: str
    u: Mapping[str, float] = field(default_factory=dict)
    ud: Mapping[str, float] = field(default_factory=dict)
    udd: Mapping[str, float] = field(default_factory=dict)
    const: float = 0.0
    kind: str = "linear"
    #: ``const`` is a nominal speed: under a :class:`SpeedRamp` it grows as ``Omega1(t) / Omega1``
    nominal_speed: bool = False


@dataclass(frozen=True, eq=False)
class ModelSpec:
    """A gear-pair model as data (physical coordinates ``u``, SI).

    Attributes
    ----------
    name : str
    dof_names, dof_units : tuple of str
        Physical coordinates ``u`` (section 4.4) and their units.
    mass : ndarray (n, n)
        Mass matrix ``M`` (kg, kg m^2).
    stiffness, damping : ndarray (n, n)
        Constant support parts ``K_s``, ``C_s`` (bearings, shafts), without the mesh.
    mesh : ndarray (n,)
        Mesh vector ``g``: ``delta = g . u - e(theta_a)``, generalised mesh force ``-g F_m``.
    force : ndarray (n,)
        External forces and torques ``f`` (N, N m).
    rigid_mode : ndarray (n,)
        Rigid-body rotation per unit LOA displacement (``1/r`` on the inertias, 0 on translations);
        momentum ``P = rigid_mode . M u'``.
    state_names, state_units : tuple of str
        Integration positions ``z = T u``.
    transform : ndarray (n, n)
        ``T``.
    signals : tuple of Signal
        Recorded signals, in output order.
    """

    name: str
    dof_names: tuple[str, ...]
    dof_units: tuple[str, ...]
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    mesh: np.ndarray
    force: np.ndarray
    rigid_mode: np.ndarray
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    transform: np.ndarray
    signals: tuple[Signal, ...]
    #: the coordinate driven by the input torque (motor side)
    drive: str = "phi1"

    def ramp_force(self, alpha1: float) -> np.ndarray:
        """Extra generalised forces of a nominal pinion acceleration ``alpha1`` rad/s^2 (section 4.6).

        In the relative coordinates each inertia ``I_j`` sees ``-I_j rho_j alpha1`` (``rho_j``: its
        nominal speed per pinion speed, ``r_b1 x rigid_mode``); the drive supplies the torque
        ``(rho . M rho) alpha1`` that accelerates the whole train along the nominal motion, so the
        rigid-body mode stays balanced (``rigid_mode . f = 0``).
        """
        i = self.dof_names.index(self.drive)
        rho = self.rigid_mode / self.rigid_mode[i]
        Mrho = self.mass @ rho
        f = -float(alpha1) * Mrho
        f[i] += float(alpha1) * float(rho @ Mrho)
        return f

    def natural_frequencies(self, k: float) -> np.ndarray:
        """Undamped natural frequencies with mesh stiffness ``k`` N/m, Hz, ascending: the square roots of
        the eigenvalues of ``(K_s + k g g^T, M)`` (rigid mode ~0 included)."""
        w2 = eigh(self.stiffness + float(k) * np.outer(self.mesh, self.mesh), self.mass, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * math.pi)


def _support_matrices(idx: Mapping[str, int], supports) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (N/m or N m/rad) and damping matrices of the spring-dampers ``(i, j, k, c)``."""
    n = len(idx)
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for i, j, k, c in supports:
        a = idx[i]
        if j is None:
            K[a, a] += k
            C[a, a] += c
            continue
        b = idx[j]
        for X, v in ((K, k), (C, c)):
            X[a, a] += v
            X[b, b] += v
            X[a, b] -= v
            X[b, a] -= v
    return K, C


def assemble(
    name: str,
    dofs: tuple[Dof, ...],
    supports: tuple[Support, ...],
    mesh: Mapping[str, float],
    loads: Mapping[str, float],
    rigid: Mapping[str, float],
    states: tuple[tuple[str, str, Mapping[str, float]], ...],
    signals: tuple[Signal, ...],
    drive: str = "phi1",
) -> ModelSpec:
    """The :class:`ModelSpec` of element lists (the matrices ``M``, ``K_s``, ``C_s``, ``T``; SI).

    ``dofs``: ``(name, unit, inertia)``; ``supports``: ``(i, j, k, c)`` spring-damper between
    coordinates ``i`` and ``j`` (``j=None``: to ground); ``mesh``, ``loads``, ``rigid``: coefficients
    by coordinate; ``states``: ``(name, unit, row of T)``.

    Parameters
    ----------
    name : str
        Model name.
    dofs : tuple of Dof
        Coordinates.
    supports : tuple of Support
        Spring-dampers.
    mesh, loads, rigid : mapping
        Coefficients by coordinate.
    states : tuple
        Integration states.
    signals : tuple of Signal
        Recorded signals.
    drive : str
        The driven coordinate.

    Returns
    -------
    assemble : ModelSpec
        The description.
    """
    names = tuple(d[0] for d in dofs)
    idx = {s: i for i, s in enumerate(names)}
    n = len(names)
    M = np.diag([float(d[2]) for d in dofs])
    K, C = _support_matrices(idx, supports)

    def vec(d: Mapping[str, float]) -> np.ndarray:
        out = np.zeros(n)
        for s, v in d.items():
            out[idx[s]] = v
        return out

    T = np.array([vec(row) for _, _, row in states])
    return ModelSpec(
        name=name,
        dof_names=names,
        dof_units=tuple(d[1] for d in dofs),
        mass=M,
        stiffness=K,
        damping=C,
        mesh=vec(mesh),
        force=vec(loads),
        rigid_mode=vec(rigid),
        state_names=tuple(s for s, _, _ in states),
        state_units=tuple(u for _, u, _ in states),
        transform=T,
        signals=signals,
        drive=drive,
    )


# ---------------------------------------------------------------------------------------- building blocks


def _mesh_signal(name: str, unit: str) -> Signal:
    return Signal(name, unit, kind="mesh")


@fill(_DOC)
def transmission_error(p: DynamicsParameters) -> dict[str, float]:
    """``q = r_b1 phi1 - r_b2 phi2`` (m) as coefficients of the gear rotations (section 4.1).

    Parameters
    ----------
    %(p)s

    Returns
    -------
    transmission_error : dict
        ``{coordinate: coefficient}`` (m/rad).
    """
    return {"phi1": p.rb1, "phi2": -p.rb2}


def position_state(name: str, unit: str) -> tuple[str, str, Mapping[str, float]]:
    """An integration state equal to one physical coordinate (a row of ``T``).

    Parameters
    ----------
    name : str
        Coordinate name.
    unit : str
        Its unit.

    Returns
    -------
    position_state : tuple
        ``(name, unit, row of T)``.
    """
    return (name, unit, {name: 1.0})


#: names of :func:`pair_signals`, :func:`bearing_signals` and :func:`shaft_signals`, in output order
#: (what a model class declares as its ``signal_names`` without parameters; the base class checks them)
PAIR_SIGNAL_NAMES = (
    "angle",
    "speed1",
    "speed2",
    "dte",
    "dte_velocity",
    "dte_acceleration",
    "mesh_deflection",
    "mesh_force",
    "mesh_stiffness",
)
BEARING_SIGNAL_NAMES = ("x1", "y1", "x2", "y2", "ax1", "ay1", "ax2", "ay2")
SHAFT_SIGNAL_NAMES = ("speed_motor", "speed_load", "shaft_torque1", "shaft_torque2")


@fill(_DOC)
def pair_signals(p: DynamicsParameters) -> tuple[Signal, ...]:
    """The signals every model records first, in output order (``CONTACT_SIGNAL`` goes last).

    Parameters
    ----------
    %(p)s

    Returns
    -------
    pair_signals : tuple of Signal
        The signals.
    """
    q = transmission_error(p)
    return (
        _mesh_signal("angle", "rad"),
        Signal("speed1", "rad/s", ud={"phi1": 1.0}, const=p.speed_rad_s, nominal_speed=True),
        Signal("speed2", "rad/s", ud={"phi2": 1.0}, const=p.omega2, nominal_speed=True),
        Signal("dte", "m", u=q),
        Signal("dte_velocity", "m/s", ud=q),
        Signal("dte_acceleration", "m/s^2", udd=q),
        _mesh_signal("mesh_deflection", "m"),
        _mesh_signal("mesh_force", "N"),
        _mesh_signal("mesh_stiffness", "N/m"),
    )


#: the contact indicator H(delta), the last signal of every model
CONTACT_SIGNAL = _mesh_signal("contact", "1")


@fill(_DOC)
def bearing_dofs(i: int, mass: float) -> tuple[Dof, Dof]:
    """The centre of gear ``i`` (1 pinion, 2 wheel): ``x_i`` normal to and ``y_i`` along the line of
    action, m, both with the gear's mass ``mass`` kg (section 4.2).

    Parameters
    ----------
    %(i)s
    mass : float
        Gear mass, kg.

    Returns
    -------
    bearing_dofs : tuple of Dof
        ``(x_i, y_i)``.
    """
    return (f"x{i}", "m", mass), (f"y{i}", "m", mass)


@fill(_DOC)
def bearing_supports(p: DynamicsParameters, i: int) -> tuple[Support, Support]:
    """The isotropic bearing of gear ``i``: ``k_b`` (N/m) and ``c_b`` (N s/m) from ``x_i`` and
    ``y_i`` to ground.

    Parameters
    ----------
    %(p)s
    %(i)s

    Returns
    -------
    bearing_supports : tuple of Support
        The two spring-dampers.
    """
    k, c = p.bearing_stiffness_N_m, p.bearing_damping_N_s_m
    return (f"x{i}", None, k, c), (f"y{i}", None, k, c)


@fill(_DOC)
def shaft_supports(p: DynamicsParameters) -> tuple[Support, Support]:
    """The torsional shafts: motor-pinion ``k_s1``, ``c_s1`` (``phim``-``phi1``) and wheel-load
    ``k_s2``, ``c_s2`` (``phi2``-``phiL``), N m/rad and N m s/rad (``docs/model/dynamics.md`` 4.3).

    Parameters
    ----------
    %(p)s

    Returns
    -------
    shaft_supports : tuple of Support
        The two spring-dampers.
    """
    return (
        ("phim", "phi1", p.shaft_stiffness1_Nm_rad, p.shaft_damping1),
        ("phi2", "phiL", p.shaft_stiffness2_Nm_rad, p.shaft_damping2),
    )


def bearing_signals() -> tuple[Signal, ...]:
    """Bearing displacements ``x1 .. y2`` (m), then accelerations ``ax1 .. ay2`` (m/s^2).

    Returns
    -------
    bearing_signals : tuple of Signal
        The signals.
    """
    xy = BEARING_SIGNAL_NAMES[:4]
    disp = tuple(Signal(s, "m", u={s: 1.0}) for s in xy)
    return disp + tuple(Signal("a" + s, "m/s^2", udd={s: 1.0}) for s in xy)


@fill(_DOC)
def shaft_signals(p: DynamicsParameters) -> tuple[Signal, ...]:
    """Motor and load speeds (rad/s) and the torques of the two shafts (N m, section 4.3).

    Parameters
    ----------
    %(p)s

    Returns
    -------
    shaft_signals : tuple of Signal
        The signals.
    """
    k1, k2 = p.shaft_stiffness1_Nm_rad, p.shaft_stiffness2_Nm_rad
    c1, c2 = p.shaft_damping1, p.shaft_damping2
    return (
        Signal("speed_motor", "rad/s", ud={"phim": 1.0}, const=p.speed_rad_s, nominal_speed=True),
        Signal("speed_load", "rad/s", ud={"phiL": 1.0}, const=p.omega2, nominal_speed=True),
        Signal("shaft_torque1", "N.m", u={"phim": k1, "phi1": -k1}, ud={"phim": c1, "phi1": -c1}),
        Signal("shaft_torque2", "N.m", u={"phi2": k2, "phiL": -k2}, ud={"phi2": c2, "phiL": -c2}),
    )
