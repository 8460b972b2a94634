"""Equations of motion of the 1-, 6- and 8-DOF gear-pair models (``docs/model/dynamics.md`` 3-5).

A model turns :class:`~dynamics.params.DynamicsParameters` and a stiffness table into scalar
right-hand sides for one *segment* of the motion: between two table breakpoints (the stiffness is
evaluated on the segment's own side of them) and in one contact regime (drive flank, separation, back
flank). :mod:`dynamics.integrate` stops at the segment ends and restarts with the next segment.

States are relative coordinates (``phi1 = theta1 - Omega1 t``, ``q = rb1 theta1 - rb2 theta2``), so
the integrator never sees the large rotation angles. The right-hand sides are pure-Python float
arithmetic on ``y.tolist()`` with the table's scalar evaluator: one numpy array per call (the return).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dynamics.params import DynamicsParameters
from itvms.errors import ConfigError

__all__ = [
    "LINEAR",
    "DRIVE",
    "GAP",
    "BACK",
    "REGIMES",
    "Segment",
    "GearModel",
    "OneDofModel",
    "SixDofModel",
    "EightDofModel",
    "make_model",
    "linear_natural_frequencies",
]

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


def _common_output_units() -> dict[str, str]:
    return {
        "angle": "rad",
        "speed1": "rad/s",
        "speed2": "rad/s",
        "dte": "m",
        "dte_velocity": "m/s",
        "dte_acceleration": "m/s^2",
        "mesh_deflection": "m",
        "mesh_force": "N",
        "mesh_stiffness": "N/m",
        "contact": "1",
    }


#: output signals of the 1-DOF model, in the order of its output rows
ONE_DOF_SIGNALS = (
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
#: the 6-DOF model adds the bearing displacements and accelerations
SIX_DOF_SIGNALS = ONE_DOF_SIGNALS + (
    "x1",
    "y1",
    "x2",
    "y2",
    "ax1",
    "ay1",
    "ax2",
    "ay2",
)
#: the 8-DOF model adds the motor and load speeds and the shaft torques
EIGHT_DOF_SIGNALS = SIX_DOF_SIGNALS + ("speed_motor", "speed_load", "shaft_torque1", "shaft_torque2")


class GearModel:
    """Base class of the gear-pair models (not used directly; see :func:`make_model`).

    Attributes
    ----------
    name : str
    n_dof : int
        Number of position states (the state has ``2 n_dof`` entries: positions then velocities).
    state_names : tuple of str
    state_units : tuple of str
    """

    name = ""
    position_names: tuple[str, ...] = ()
    position_units: tuple[str, ...] = ()
    #: index of phi1 and q among the positions
    i_phi1 = 0
    i_q = 1
    #: physical coordinates of the matrices (section 4.4)
    physical_names: tuple[str, ...] = ()

    def __init__(self, params: DynamicsParameters, table) -> None:
        if params.model != self.name:
            raise ConfigError(f"params.model is {params.model!r}, not {self.name!r}")
        self.p = params
        self.table = table
        self.k_of = table.scalar_evaluator()
        self.has_load_axis = getattr(table, "load_N", None) is not None and table.n_loads > 1
        self.n_dof = len(self.position_names)
        self.n = 2 * self.n_dof
        self.state_names = self.position_names + tuple(f"d{s}" for s in self.position_names)
        vel_units = tuple(u + "/s" for u in self.position_units)
        self.state_units = self.position_units + vel_units

    # ------------------------------------------------------------------ mesh kinematics
    def angle(self, t: float, y) -> float:
        """Unwrapped angle of the angle gear ``theta_a = Omega_a t + phi_a``, rad."""
        p = self.p
        phi1 = y[self.i_phi1]
        if p.angle_gear == "pinion":
            return p.omega1 * t + phi1
        return p.omega2 * t + (p.rb1 * phi1 - y[self.i_q]) / p.rb2

    def _angle_code(self) -> tuple[bool, float, float, float]:
        """``(pinion is the angle gear, Omega_a, rb1, 1 / rb2)`` for the angle in the right-hand sides."""
        p = self.p
        return p.angle_gear == "pinion", p.omega_a, p.rb1, 1.0 / p.rb2

    def mesh_closure(self, seg: Segment) -> Callable[[float, float, float, float], tuple]:
        """Scalar mesh law for one segment: ``mesh(theta, theta_dot, qbar, qbar_dot) -> (F, k, delta)``.

        ``qbar = q + y1 - y2`` (the deflection before the excitation), ``theta`` the unwrapped angle
        of the angle gear. Implements section 3 of the model document.
        """
        p = self.p
        kf = self.k_of
        lo = seg.lo
        hi = seg.hi - (abs(seg.hi) + 2.0 * math.pi) * 1e-11 if math.isfinite(seg.hi) else math.inf
        ea = p.ste_amplitude
        za = float(p.z_a)
        c = p.mesh_damping
        on = seg.regime != GAP
        shift = p.backlash if seg.regime == BACK else 0.0
        F0 = p.nominal_force
        sin, cos = math.sin, math.cos
        load_axis = self.has_load_axis

        def mesh(th: float, wa: float, qb: float, qbd: float):
            tc = lo if th < lo else (hi if th > hi else th)
            if ea != 0.0:
                s = za * th
                d = qb - ea * sin(s)
                dd = qbd - ea * za * wa * cos(s)
            else:
                d = qb
                dd = qbd
            if load_axis:
                k = kf(tc, F0)
                fd = d + shift
                k = kf(tc, abs(k * fd))
                k = kf(tc, abs(k * fd))
            else:
                k = kf(tc)
            if on:
                return k * (d + shift) + c * dd, k, d
            return 0.0, k, d

        return mesh

    def delta(self, t: float, y) -> float:
        """Mesh deflection ``delta = q + y1 - y2 - e(theta_a)``, m."""
        th = self.angle(t, y)
        e = self.p.ste_amplitude * math.sin(self.p.z_a * th) if self.p.ste_amplitude else 0.0
        return float(self._qbar(y) - e)

    def _qbar(self, y) -> float:
        return y[self.i_q]

    def regime_of(self, delta: float) -> int:
        """Contact regime at a mesh deflection (``LINEAR`` without backlash)."""
        B = self.p.backlash
        if B == 0.0:
            return LINEAR
        if delta > 0.0:
            return DRIVE
        if delta < -B:
            return BACK
        return GAP

    # ------------------------------------------------------------------ to be provided
    def rhs(self, seg: Segment) -> Callable[[float, np.ndarray], np.ndarray]:  # pragma: no cover
        raise NotImplementedError

    def outputs(
        self, seg: Segment, t: np.ndarray, Y: np.ndarray
    ) -> dict[str, np.ndarray]:  # pragma: no cover
        raise NotImplementedError

    @property
    def output_units(self) -> dict[str, str]:  # pragma: no cover
        raise NotImplementedError

    def initial_state(self) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    # ------------------------------------------------------------------ linear algebra
    def mesh_vector(self) -> np.ndarray:
        """``g`` with ``delta = g . u`` in the physical coordinates (section 4.4)."""
        raise NotImplementedError  # pragma: no cover

    def mass_matrix(self) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def _support_stiffness(self) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def _support_damping(self) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def stiffness_matrix(self, k: float | None = None) -> np.ndarray:
        """Linear stiffness matrix ``K_support + k g g^T`` in the physical coordinates, SI.

        ``k`` defaults to the revolution-mean mesh stiffness ``params.k_mean``.
        """
        k = self.p.k_mean if k is None else float(k)
        g = self.mesh_vector()
        return self._support_stiffness() + k * np.outer(g, g)

    def damping_matrix(self) -> np.ndarray:
        """Linear damping matrix ``C_support + c_m g g^T`` in the physical coordinates, SI."""
        g = self.mesh_vector()
        return self._support_damping() + self.p.mesh_damping * np.outer(g, g)

    def transform(self) -> np.ndarray:
        """Matrix ``T`` with ``z_positions = T u`` (physical coordinates to integration states)."""
        raise NotImplementedError  # pragma: no cover

    def momentum_vector(self) -> np.ndarray:
        """``p`` with ``P = p . z_positions = sum_j I_j phi_j / r_j`` (rigid-body momentum coordinate)."""
        raise NotImplementedError  # pragma: no cover

    def natural_frequencies(self, k: float | None = None) -> np.ndarray:
        """Undamped natural frequencies of the linearised model, Hz, ascending (rigid mode ~0 included)."""
        from scipy.linalg import eigh

        w2 = eigh(self.stiffness_matrix(k), self.mass_matrix(), eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * math.pi)

    def state_scales(self) -> np.ndarray:
        """Typical magnitude of each state (for the shooting residual and finite differences)."""
        p = self.p
        d0 = p.nominal_force / p.k_mean
        wn = math.sqrt(p.k_mean / p.equivalent_mass)
        pos = []
        for u in self.position_units:
            pos.append(d0 if u == "m" else d0 / min(p.rb1, p.rb2))
        pos = np.array(pos)
        return np.concatenate([pos, pos * wn])


# ---------------------------------------------------------------------------------------- 1dof


class OneDofModel(GearModel):
    """Torsional pair reduced to the dynamic transmission error (Kahraman & Singh 1990).

    State ``[phi1, q, dphi1, dq]``: ``m_e q'' = F0 - F_m``, ``I1 phi1'' = T1 - rb1 F_m``.
    """

    name = "1dof"
    position_names = ("phi1", "q")
    position_units = ("rad", "m")
    physical_names = ("phi1", "phi2")
    i_phi1, i_q = 0, 1

    def rhs(self, seg: Segment):
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        F0, ime, rb1_I1 = p.nominal_force, 1.0 / p.equivalent_mass, p.rb1 / p.I1
        array = np.array

        def rhs(t, y):
            p1, q, w1, v = y.tolist()
            if pin:
                F = mesh(Oa * t + p1, Oa + w1, q, v)[0]
            else:
                F = mesh(Oa * t + (rb1 * p1 - q) * irb2, Oa + (rb1 * w1 - v) * irb2, q, v)[0]
            dF = F0 - F
            return array((w1, v, rb1_I1 * dF, ime * dF))

        return rhs

    @property
    def output_units(self) -> dict[str, str]:
        return _common_output_units()

    def outputs(self, seg: Segment, t: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        F0, ime = p.nominal_force, 1.0 / p.equivalent_mass
        rows = []
        for tk, (p1, q, w1, v) in zip(t.tolist(), Y.T.tolist(), strict=True):
            if pin:
                th, wa = Oa * tk + p1, Oa + w1
            else:
                th, wa = Oa * tk + (rb1 * p1 - q) * irb2, Oa + (rb1 * w1 - v) * irb2
            F, k, d = mesh(th, wa, q, v)
            w2 = (rb1 * w1 - v) * irb2
            rows.append((th, p.omega1 + w1, p.omega2 + w2, q, v, (F0 - F) * ime, d, F, k))
        return _rows_to_signals(rows, ONE_DOF_SIGNALS, seg)

    def initial_state(self) -> np.ndarray:
        p = self.p
        q0 = _static_deflection(self)
        phi1 = 0.0 if p.angle_gear == "pinion" else q0 / p.rb1
        return np.array([phi1, q0, 0.0, 0.0])

    def mesh_vector(self) -> np.ndarray:
        return np.array([self.p.rb1, -self.p.rb2])

    def mass_matrix(self) -> np.ndarray:
        return np.diag([self.p.I1, self.p.I2])

    def _support_stiffness(self) -> np.ndarray:
        return np.zeros((2, 2))

    def _support_damping(self) -> np.ndarray:
        return np.zeros((2, 2))

    def transform(self) -> np.ndarray:
        return np.array([[1.0, 0.0], [self.p.rb1, -self.p.rb2]])

    def momentum_vector(self) -> np.ndarray:
        p = self.p
        # P = I1 phi1/rb1 + I2 phi2/rb2, phi2 = (rb1 phi1 - q)/rb2
        return np.array([p.I1 / p.rb1 + p.I2 * p.rb1 / p.rb2**2, -p.I2 / p.rb2**2])


# ---------------------------------------------------------------------------------------- 6dof


class SixDofModel(GearModel):
    """x, y, theta of both gears on isotropic bearings; mesh force along the line of action (y).

    State ``[x1, y1, x2, y2, phi1, q]`` + velocities (``docs/model/dynamics.md`` 4.2).
    """

    name = "6dof"
    position_names = ("x1", "y1", "x2", "y2", "phi1", "q")
    position_units = ("m", "m", "m", "m", "rad", "m")
    physical_names = ("x1", "y1", "phi1", "x2", "y2", "phi2")
    i_phi1, i_q = 4, 5

    def _qbar(self, y) -> float:
        return y[5] + y[1] - y[3]

    def rhs(self, seg: Segment):
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        F0, ime, rb1_I1 = p.nominal_force, 1.0 / p.equivalent_mass, p.rb1 / p.I1
        kb, cb, im1, im2 = p.bearing_stiffness, p.bearing_damping, 1.0 / p.m1, 1.0 / p.m2
        array = np.array

        def rhs(t, y):
            x1, y1, x2, y2, p1, q, vx1, vy1, vx2, vy2, w1, v = y.tolist()
            if pin:
                F = mesh(Oa * t + p1, Oa + w1, q + y1 - y2, v + vy1 - vy2)[0]
            else:
                F = mesh(
                    Oa * t + (rb1 * p1 - q) * irb2, Oa + (rb1 * w1 - v) * irb2, q + y1 - y2, v + vy1 - vy2
                )[0]
            dF = F0 - F
            return array(
                (
                    vx1,
                    vy1,
                    vx2,
                    vy2,
                    w1,
                    v,
                    -(kb * x1 + cb * vx1) * im1,
                    -(kb * y1 + cb * vy1 + F) * im1,
                    -(kb * x2 + cb * vx2) * im2,
                    (F - kb * y2 - cb * vy2) * im2,
                    rb1_I1 * dF,
                    ime * dF,
                )
            )

        return rhs

    @property
    def output_units(self) -> dict[str, str]:
        u = _common_output_units()
        u.update({k: "m" for k in ("x1", "y1", "x2", "y2")})
        u.update({k: "m/s^2" for k in ("ax1", "ay1", "ax2", "ay2")})
        return u

    def outputs(self, seg: Segment, t: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        F0, ime = p.nominal_force, 1.0 / p.equivalent_mass
        kb, cb, im1, im2 = p.bearing_stiffness, p.bearing_damping, 1.0 / p.m1, 1.0 / p.m2
        rows = []
        for tk, s in zip(t.tolist(), Y.T.tolist(), strict=True):
            x1, y1, x2, y2, p1, q, vx1, vy1, vx2, vy2, w1, v = s
            if pin:
                th, wa = Oa * tk + p1, Oa + w1
            else:
                th, wa = Oa * tk + (rb1 * p1 - q) * irb2, Oa + (rb1 * w1 - v) * irb2
            F, k, d = mesh(th, wa, q + y1 - y2, v + vy1 - vy2)
            w2 = (rb1 * w1 - v) * irb2
            rows.append(
                (
                    th,
                    p.omega1 + w1,
                    p.omega2 + w2,
                    q,
                    v,
                    (F0 - F) * ime,
                    d,
                    F,
                    k,
                    x1,
                    y1,
                    x2,
                    y2,
                    -(kb * x1 + cb * vx1) * im1,
                    -(kb * y1 + cb * vy1 + F) * im1,
                    -(kb * x2 + cb * vx2) * im2,
                    (F - kb * y2 - cb * vy2) * im2,
                )
            )
        return _rows_to_signals(rows, SIX_DOF_SIGNALS, seg)

    def initial_state(self) -> np.ndarray:
        p = self.p
        F0, kb = p.nominal_force, p.bearing_stiffness
        y1, y2 = -F0 / kb, F0 / kb
        q0 = _static_deflection(self) + y2 - y1
        phi1 = 0.0 if p.angle_gear == "pinion" else q0 / p.rb1
        z = np.zeros(self.n)
        z[:6] = [0.0, y1, 0.0, y2, phi1, q0]
        return z

    def mesh_vector(self) -> np.ndarray:
        return np.array([0.0, 1.0, self.p.rb1, 0.0, -1.0, -self.p.rb2])

    def mass_matrix(self) -> np.ndarray:
        p = self.p
        return np.diag([p.m1, p.m1, p.I1, p.m2, p.m2, p.I2])

    def _support_stiffness(self) -> np.ndarray:
        return np.diag([1.0, 1.0, 0.0, 1.0, 1.0, 0.0]) * self.p.bearing_stiffness

    def _support_damping(self) -> np.ndarray:
        return np.diag([1.0, 1.0, 0.0, 1.0, 1.0, 0.0]) * self.p.bearing_damping

    def transform(self) -> np.ndarray:
        T = np.zeros((6, 6))
        T[0, 0] = T[1, 1] = T[2, 3] = T[3, 4] = T[4, 2] = 1.0
        T[5, 2], T[5, 5] = self.p.rb1, -self.p.rb2
        return T

    def momentum_vector(self) -> np.ndarray:
        p = self.p
        v = np.zeros(6)
        v[4] = p.I1 / p.rb1 + p.I2 * p.rb1 / p.rb2**2
        v[5] = -p.I2 / p.rb2**2
        return v


# ---------------------------------------------------------------------------------------- 8dof


class EightDofModel(SixDofModel):
    """6dof plus driving motor and load inertias on torsional shafts (section 4.3).

    State ``[x1, y1, x2, y2, phim, phi1, q, phiL]`` + velocities.
    """

    name = "8dof"
    position_names = ("x1", "y1", "x2", "y2", "phim", "phi1", "q", "phiL")
    position_units = ("m", "m", "m", "m", "rad", "rad", "m", "rad")
    physical_names = ("x1", "y1", "phim", "phi1", "x2", "y2", "phi2", "phiL")
    i_phi1, i_q = 5, 6

    def _qbar(self, y) -> float:
        return y[6] + y[1] - y[3]

    def rhs(self, seg: Segment):
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        rb2 = p.rb2
        T1, T2 = p.torque, p.load_torque
        kb, cb, im1, im2 = p.bearing_stiffness, p.bearing_damping, 1.0 / p.m1, 1.0 / p.m2
        ks1, ks2, cs1, cs2 = p.shaft_stiffness1, p.shaft_stiffness2, p.shaft_damping1, p.shaft_damping2
        iIm, iI1, iI2, iIL = 1.0 / p.motor_inertia, 1.0 / p.I1, 1.0 / p.I2, 1.0 / p.load_inertia
        array = np.array

        def rhs(t, y):
            x1, y1, x2, y2, pm, p1, q, pL, vx1, vy1, vx2, vy2, wm, w1, v, wL = y.tolist()
            p2 = (rb1 * p1 - q) * irb2
            w2 = (rb1 * w1 - v) * irb2
            if pin:
                F = mesh(Oa * t + p1, Oa + w1, q + y1 - y2, v + vy1 - vy2)[0]
            else:
                F = mesh(Oa * t + p2, Oa + w2, q + y1 - y2, v + vy1 - vy2)[0]
            Ms1 = ks1 * (pm - p1) + cs1 * (wm - w1)
            Ms2 = ks2 * (p2 - pL) + cs2 * (w2 - wL)
            a1 = (Ms1 - rb1 * F) * iI1
            a2 = (rb2 * F - Ms2) * iI2
            return array(
                (
                    vx1,
                    vy1,
                    vx2,
                    vy2,
                    wm,
                    w1,
                    v,
                    wL,
                    -(kb * x1 + cb * vx1) * im1,
                    -(kb * y1 + cb * vy1 + F) * im1,
                    -(kb * x2 + cb * vx2) * im2,
                    (F - kb * y2 - cb * vy2) * im2,
                    (T1 - Ms1) * iIm,
                    a1,
                    rb1 * a1 - rb2 * a2,
                    (Ms2 - T2) * iIL,
                )
            )

        return rhs

    @property
    def output_units(self) -> dict[str, str]:
        u = super().output_units
        u.update(speed_motor="rad/s", speed_load="rad/s", shaft_torque1="N.m", shaft_torque2="N.m")
        return u

    def outputs(self, seg: Segment, t: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
        p = self.p
        mesh = self.mesh_closure(seg)
        pin, Oa, rb1, irb2 = self._angle_code()
        rb2 = p.rb2
        kb, cb, im1, im2 = p.bearing_stiffness, p.bearing_damping, 1.0 / p.m1, 1.0 / p.m2
        ks1, ks2, cs1, cs2 = p.shaft_stiffness1, p.shaft_stiffness2, p.shaft_damping1, p.shaft_damping2
        iI1, iI2 = 1.0 / p.I1, 1.0 / p.I2
        rows = []
        for tk, s in zip(t.tolist(), Y.T.tolist(), strict=True):
            x1, y1, x2, y2, pm, p1, q, pL, vx1, vy1, vx2, vy2, wm, w1, v, wL = s
            p2 = (rb1 * p1 - q) * irb2
            w2 = (rb1 * w1 - v) * irb2
            if pin:
                th, wa = Oa * tk + p1, Oa + w1
            else:
                th, wa = Oa * tk + p2, Oa + w2
            F, k, d = mesh(th, wa, q + y1 - y2, v + vy1 - vy2)
            Ms1 = ks1 * (pm - p1) + cs1 * (wm - w1)
            Ms2 = ks2 * (p2 - pL) + cs2 * (w2 - wL)
            a1 = (Ms1 - rb1 * F) * iI1
            a2 = (rb2 * F - Ms2) * iI2
            rows.append(
                (
                    th,
                    p.omega1 + w1,
                    p.omega2 + w2,
                    q,
                    v,
                    rb1 * a1 - rb2 * a2,
                    d,
                    F,
                    k,
                    x1,
                    y1,
                    x2,
                    y2,
                    -(kb * x1 + cb * vx1) * im1,
                    -(kb * y1 + cb * vy1 + F) * im1,
                    -(kb * x2 + cb * vx2) * im2,
                    (F - kb * y2 - cb * vy2) * im2,
                    p.omega1 + wm,
                    p.omega2 + wL,
                    Ms1,
                    Ms2,
                )
            )
        return _rows_to_signals(rows, EIGHT_DOF_SIGNALS, seg)

    def initial_state(self) -> np.ndarray:
        p = self.p
        z6 = SixDofModel.initial_state(self)  # x1, y1, x2, y2, phi1, q (first 6 entries)
        x1, y1, x2, y2, phi1, q0 = z6[:6]
        phi2 = (p.rb1 * phi1 - q0) / p.rb2
        z = np.zeros(self.n)
        z[:8] = [
            x1,
            y1,
            x2,
            y2,
            phi1 + p.torque / p.shaft_stiffness1,
            phi1,
            q0,
            phi2 - p.load_torque / p.shaft_stiffness2,
        ]
        return z

    def mesh_vector(self) -> np.ndarray:
        return np.array([0.0, 1.0, 0.0, self.p.rb1, 0.0, -1.0, -self.p.rb2, 0.0])

    def mass_matrix(self) -> np.ndarray:
        p = self.p
        return np.diag([p.m1, p.m1, p.motor_inertia, p.I1, p.m2, p.m2, p.I2, p.load_inertia])

    def _shaft(self, a: float, b: float) -> np.ndarray:
        S = np.zeros((8, 8))
        S[2, 2] = S[3, 3] = a
        S[2, 3] = S[3, 2] = -a
        S[6, 6] = S[7, 7] = b
        S[6, 7] = S[7, 6] = -b
        return S

    def _support_stiffness(self) -> np.ndarray:
        K = np.diag([1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]) * self.p.bearing_stiffness
        return K + self._shaft(self.p.shaft_stiffness1, self.p.shaft_stiffness2)

    def _support_damping(self) -> np.ndarray:
        C = np.diag([1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0]) * self.p.bearing_damping
        return C + self._shaft(self.p.shaft_damping1, self.p.shaft_damping2)

    def transform(self) -> np.ndarray:
        # u = [x1, y1, phim, phi1, x2, y2, phi2, phiL] -> z = [x1, y1, x2, y2, phim, phi1, q, phiL]
        T = np.zeros((8, 8))
        for zi, ui in ((0, 0), (1, 1), (2, 4), (3, 5), (4, 2), (5, 3), (7, 7)):
            T[zi, ui] = 1.0
        T[6, 3], T[6, 6] = self.p.rb1, -self.p.rb2
        return T

    def momentum_vector(self) -> np.ndarray:
        p = self.p
        v = np.zeros(8)
        v[4] = p.motor_inertia / p.rb1
        v[5] = p.I1 / p.rb1 + p.I2 * p.rb1 / p.rb2**2
        v[6] = -p.I2 / p.rb2**2
        v[7] = p.load_inertia / p.rb2
        return v


# ---------------------------------------------------------------------------------------- helpers


def _static_deflection(model: GearModel) -> float:
    """Tooth deflection ``F0 / k(0, F0)`` at the start angle (static equilibrium), m."""
    p = model.p
    F0 = p.nominal_force
    k0 = model.k_of(0.0, F0) if model.has_load_axis else model.k_of(0.0)
    return F0 / k0


def _rows_to_signals(rows: list[tuple], names: tuple[str, ...], seg: Segment) -> dict[str, np.ndarray]:
    n = len(names)
    a = np.array(rows, dtype=float).reshape(-1, n)
    out = {name: a[:, i].copy() for i, name in enumerate(names)}
    out["contact"] = np.full(a.shape[0], 0.0 if seg.regime == GAP else 1.0)
    return out


_MODELS = {"1dof": OneDofModel, "6dof": SixDofModel, "8dof": EightDofModel}


def make_model(params: DynamicsParameters, table) -> GearModel:
    """The model named by ``params.model`` (``"1dof"``, ``"6dof"`` or ``"8dof"``) for ``table``."""
    try:
        cls = _MODELS[params.model]
    except KeyError:
        raise ConfigError(
            f"dynamics.model must be one of {', '.join(map(repr, _MODELS))}; got {params.model!r}"
        ) from None
    return cls(params, table)


def linear_natural_frequencies(params: DynamicsParameters, k: float | None = None) -> np.ndarray:
    """Undamped natural frequencies of the linearised model named by ``params.model``, Hz, ascending.

    The same numbers as :meth:`GearModel.natural_frequencies` without a stiffness table: the linear
    mass and stiffness matrices depend on the parameters only (mesh stiffness ``k``, default
    ``params.k_mean``). Used to mark the modes on spectra.
    """
    try:
        cls = _MODELS[params.model]
    except KeyError:
        raise ConfigError(
            f"dynamics.model must be one of {', '.join(map(repr, _MODELS))}; got {params.model!r}"
        ) from None
    model = cls.__new__(cls)  # the matrices read only ``p``; no table evaluator needed
    model.p = params
    return model.natural_frequencies(k)
