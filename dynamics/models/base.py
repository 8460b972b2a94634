"""The one generator of the equations of motion of every gear-pair model (``docs/model/dynamics.md`` 4.5).

:class:`GearModel` turns a model's description (:class:`~dynamics.models.spec.ModelSpec`, made by
the model's :meth:`GearModel.describe`) into

* the mass, stiffness and damping matrices (``M``, ``K_s + k g g^T``, ``C_s + c_m g g^T``),
* the right-hand side of ``M u'' + C_s u' + K_s u = f - g F_m`` in the states ``z``, generated as
  straight-line Python source with the coefficients inlined (one function per *segment*: between
  two table breakpoints, in one contact regime), and
* the per-sample output signals.

A segment runs between two table breakpoints (the stiffness is evaluated on the segment's own side
of them) in one contact regime (drive flank, separation, back flank); :mod:`dynamics.integrate`
stops at the segment ends and restarts with the next segment.

States are relative coordinates (``phi1 = theta1 - Omega1 t``, ``q = rb1 theta1 - rb2 theta2``), so
the integrator never sees the large rotation angles. What a model must provide: the numbered
contract of ``docs/model/dynamics.md`` section 4.7.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from dynamics.models.spec import BACK, DRIVE, GAP, LINEAR, REGIMES, ModelSpec, Segment, SpeedRamp
from dynamics.params import DynamicsParameters
from itvms.errors import ConfigError

__all__ = ["GearModel"]


# ---------------------------------------------------------------------------------------- generator


def _lin(coefs: np.ndarray, names: list[str], const: float = 0.0) -> str:
    """Source of ``const + sum coefs_i names_i`` with exact float literals (zeros dropped)."""
    terms = [repr(float(const))] if const != 0.0 else []
    for a, s in zip(coefs.tolist(), names, strict=True):
        if a == 0.0:
            continue
        if a == 1.0:
            terms.append(f"+ {s}")
        elif a == -1.0:
            terms.append(f"- {s}")
        else:
            terms.append(f"+ {a!r} * {s}" if a > 0 else f"- {-a!r} * {s}")
    if not terms:
        return "0.0"
    src = " ".join(terms)
    return src[2:] if src.startswith("+ ") else src


def _compile(src: str, filename: str, name: str, kf: Callable, ef: Callable | None = None):
    """Execute generated source (made here from numbers only) and return its function ``name``
    (``kf``: the table's stiffness evaluator, ``ef``: its excitation evaluator or None)."""
    ns = {"array": np.array, "sin": math.sin, "cos": math.cos, "abs": abs, "kf": kf, "ef": ef}
    exec(compile(src, filename, "exec"), ns)  # noqa: S102
    return ns[name]


def _clean(X: np.ndarray) -> np.ndarray:
    """Round-off residues of cancelling products (``rb1 - rb2 (rb1/rb2)``) set to exact zeros, per row."""
    X = np.array(X, dtype=float)
    rows = X.reshape(-1, X.shape[-1])
    tol = 1e-13 * np.max(np.abs(rows), axis=1, keepdims=True)
    rows[np.abs(rows) <= tol] = 0.0
    return rows.reshape(X.shape)


class GearModel:
    """A gear-pair model generated from its :class:`ModelSpec` (see :func:`make_model`).

    Attributes
    ----------
    name : str
    spec : ModelSpec
    n_dof : int
        Number of position states (the state has ``2 n_dof`` entries: positions then velocities).
    state_names, state_units : tuple of str
    i_phi1, i_q : int
        Indices of ``phi1`` and ``q`` among the positions.
    ramp : SpeedRamp or None
        The linear run-up of the nominal motion (None: constant speed; a zero ``alpha1`` is None).
    """

    #: the model's name: the value of ``dynamics.model`` and its key in :data:`dynamics.models.MODELS`
    name: ClassVar[str] = ""
    #: the position states ``z`` in order (``describe(p).state_names``; the FMU's states)
    positions: ClassVar[tuple[str, ...]] = ()
    #: the recorded signals in output order (``describe(p).signals``; ``contact`` last)
    signal_names: ClassVar[tuple[str, ...]] = ()

    @staticmethod
    def describe(p: DynamicsParameters) -> ModelSpec:
        """The model as data for the parameters ``p`` (contract item 2, section 4.7)."""
        raise NotImplementedError

    def __init__(self, params: DynamicsParameters, table: Any, ramp: SpeedRamp | None = None) -> None:
        if params.model != self.name:
            raise ConfigError(f"params.model is {params.model!r}, not {self.name!r}")
        self.p = params
        self.table = table
        self.k_of = table.scalar_evaluator()
        self.has_load_axis = getattr(table, "load_N", None) is not None and table.n_loads > 1
        #: the displacement excitation e(theta) of a modified pair (tip relief) and its slope, at the
        #: nominal mesh force: ``e_of(theta) -> (e, de/dtheta)``; None = e = 0 (the table has none)
        self.e_of = (
            table.excitation_evaluator(params.nominal_force if self.has_load_axis else None)
            if getattr(table, "has_excitation", False)
            else None
        )
        s = self.spec = self.describe(params)
        signals = tuple(x.name for x in s.signals)
        if s.state_names != self.positions or signals != self.signal_names:
            raise ValueError(
                f"model {self.name}: describe() gives the states {s.state_names} and the signals "
                f"{signals}; the class declares {self.positions} and {self.signal_names}"
            )
        self.position_names = s.state_names
        self.position_units = s.state_units
        self.physical_names = s.dof_names
        self.n_dof = len(s.state_names)
        self.n = 2 * self.n_dof
        self.i_phi1 = s.state_names.index("phi1")
        self.i_q = s.state_names.index("q")
        self.state_names = s.state_names + tuple(f"d{x}" for x in s.state_names)
        self.state_units = s.state_units + tuple(u + "/s" for u in s.state_units)
        # --- the equations in the states z: z'' = b - A z - B z' - h F_m,  qbar = c . z
        T = s.transform
        Ti = np.linalg.inv(T)
        Mi = np.diag(1.0 / np.diag(s.mass))
        self._Ti = Ti
        self._Mi = Mi
        self._A = _clean(T @ Mi @ s.stiffness @ Ti)
        self._B = _clean(T @ Mi @ s.damping @ Ti)
        if ramp is not None and not isinstance(ramp, SpeedRamp):
            raise ConfigError(f"ramp must be a dynamics.models.SpeedRamp or None; got {ramp!r}")
        self.ramp = ramp if ramp is not None and ramp.alpha1 != 0.0 else None
        #: nominal acceleration of the angle gear alpha_a (rad/s^2) and the ramp start t0 (s)
        self._alpha_a = self.ramp.alpha1 * params.omega_a / params.speed_rad_s if self.ramp else 0.0
        self._t0 = self.ramp.t0 if self.ramp else 0.0
        force = s.force + s.ramp_force(self.ramp.alpha1) if self.ramp else s.force
        self._force = force
        self._b = T @ Mi @ force
        self._h = T @ Mi @ s.mesh
        self._c = _clean(s.mesh @ Ti)
        a = s.dof_names.index("phi1" if params.angle_gear == "pinion" else "phi2")
        self._ang = _clean(Ti[a])  # phi_a = ang . z
        self._factories: dict = {}

    # ------------------------------------------------------------------ mesh kinematics
    def nominal_angle(self, t):
        """Nominal (rigid) angle of the angle gear ``Omega_a t [+ alpha_a (t - t0)^2 / 2]``, rad."""
        if self.ramp is None:
            return self.p.omega_a * t
        return self.p.omega_a * t + 0.5 * self._alpha_a * (t - self._t0) * (t - self._t0)

    def nominal_speed(self, t):
        """Nominal speed of the angle gear ``Omega_a [+ alpha_a (t - t0)]``, rad/s."""
        if self.ramp is None:
            return self.p.omega_a + 0.0 * t
        return self.p.omega_a + self._alpha_a * (t - self._t0)

    def _th_src(self, t: str, zs: list[str]) -> str:
        """Source of the unwrapped angle ``theta_a`` (nominal + ``phi_a``)."""
        src = f"{self.p.omega_a!r} * {t}"
        if self.ramp is not None:
            src += f" + {0.5 * self._alpha_a!r} * (({t}) - {self._t0!r}) * (({t}) - {self._t0!r})"
        return f"{src} + {_lin(self._ang, zs)}"

    def _wa_src(self, t: str, vs: list[str]) -> str:
        """Source of ``d theta_a / dt``."""
        if self.ramp is None:
            return _lin(self._ang, vs, self.p.omega_a)
        return f"{self.p.omega_a!r} + {self._alpha_a!r} * (({t}) - {self._t0!r}) + {_lin(self._ang, vs)}"

    def angle(self, t: float, y) -> float:
        """Unwrapped angle of the angle gear ``theta_a = theta_nominal(t) + phi_a``, rad."""
        return self.nominal_angle(t) + float(self._ang @ np.asarray(y[: self.n_dof]))

    def delta(self, t: float, y) -> float:
        """Mesh deflection ``delta = q + y1 - y2 - e(theta_a)``, m."""
        th = self.angle(t, y)
        e = self.p.ste_amplitude_m * math.sin(self.p.z_a * th) if self.p.ste_amplitude_m else 0.0
        if self.e_of is not None:
            e += self.e_of(th)[0]
        return float(self._c @ np.asarray(y[: self.n_dof])) - e

    def delta_rate(self, t: float, y) -> float:
        """``d delta / dt``, m/s."""
        nd = self.n_dof
        y = np.asarray(y)
        dd = float(self._c @ y[nd:])
        ea = self.p.ste_amplitude_m
        if ea:
            za = self.p.z_a
            dd -= ea * za * self.angle_rate(y, t) * math.cos(za * self.angle(t, y))
        if self.e_of is not None:
            dd -= self.e_of(self.angle(t, y))[1] * self.angle_rate(y, t)
        return dd

    def angle_rate(self, y, t: float | None = None) -> float:
        """``d theta_a / dt``, rad/s (``t`` is needed under a speed ramp)."""
        if self.ramp is None:
            return self.p.omega_a + float(self._ang @ np.asarray(y[self.n_dof :]))
        if t is None:
            raise ValueError("angle_rate needs the time t under a speed ramp")
        return self.nominal_speed(t) + float(self._ang @ np.asarray(y[self.n_dof :]))

    def regime_of(self, delta: float) -> int:
        """Contact regime at a mesh deflection (``LINEAR`` without backlash)."""
        B = self.p.backlash_m
        if B == 0.0:
            return LINEAR
        if delta > 0.0:
            return DRIVE
        if delta < -B:
            return BACK
        return GAP

    def segment_clamps(self, seg: Segment) -> tuple[float, float]:
        """The angles (rad, unwrapped) between which the right-hand side of ``seg`` evaluates the
        stiffness: ``seg.lo`` and just below ``seg.hi`` (the side of the segment at a breakpoint).

        Parameters
        ----------
        seg : Segment

        Returns
        -------
        tuple of float
            ``(lo, hi)``, rad; ``hi`` is ``inf`` for an open segment.
        """
        hi = seg.hi - (abs(seg.hi) + 2.0 * math.pi) * 1e-11 if math.isfinite(seg.hi) else math.inf
        return seg.lo, hi

    def equations(self) -> dict[str, np.ndarray]:
        """The linear part of the state equations ``z'' = b - A z - B z' - h F`` (SI), the
        deflection row ``c`` (``delta = c . z - e``) and the angle row ``a`` (``theta_a = Omega_a t +
        a . z``): what cases must share to be integrated as one batch.

        Returns
        -------
        dict
            ``A``, ``B`` (n_dof, n_dof), ``b``, ``h``, ``c``, ``a`` (n_dof,).
        """
        return {"A": self._A, "B": self._B, "b": self._b, "h": self._h, "c": self._c, "a": self._ang}

    def _mesh_constants(self, seg: Segment) -> dict:
        p = self.p
        lo, hi = self.segment_clamps(seg)
        return dict(
            lo=lo,
            hi=hi,
            ea=p.ste_amplitude_m,
            za=float(p.z_a),
            cm=p.mesh_damping,
            on=seg.regime != GAP,
            shift=p.backlash_m if seg.regime == BACK else 0.0,
            F0=p.nominal_force,
        )

    def mesh_source(self, regime: int, *, force: bool = True) -> list[str]:
        """The mesh law as source lines (8-space indent): the one definition of the mesh force.

        From ``th`` (unwrapped angle of the angle gear), ``wa`` (its rate), ``d = c . z`` and
        ``dd = c . z'`` (the deflection before the excitation) and the clamp angles ``lo``, ``hi`` of the
        segment, it leaves ``d``, ``dd`` (deflection and rate after the excitation), ``k`` and, with
        ``force``, ``F``: ``F = k(theta) (d + shift) + c_m dd`` with ``d = qbar - e_h(theta) - e(theta)``,
        ``e_h`` the harmonic STE ``dynamics.ste_amplitude_um`` and ``e`` the table's displacement
        excitation of a modified pair (Ozguven & Houser 1988); section 3 of the model document. The
        right-hand side (:meth:`rhs_source`), the outputs and the Jacobian (:meth:`mesh_closure`) all
        run these lines.
        """
        kc = self._mesh_constants(Segment(regime=regime))
        L = []
        if kc["ea"] != 0.0:
            L.append(f"s = {kc['za']!r} * th")
            L.append(f"d -= {kc['ea']!r} * sin(s)")
            L.append(f"dd -= {kc['ea'] * kc['za']!r} * wa * cos(s)")
        L.append("tc = lo if th < lo else (hi if th > hi else th)")
        if self.e_of is not None:
            L.append("e, de = ef(tc)")
            L.append("d -= e")
            L.append("dd -= de * wa")
        fd = f"(d + {kc['shift']!r})" if kc["shift"] else "d"
        if self.has_load_axis:
            L.append(f"k = kf(tc, {kc['F0']!r})")
            L.append(f"k = kf(tc, abs(k * {fd}))")
            L.append(f"k = kf(tc, abs(k * {fd}))")
        else:
            L.append("k = kf(tc)")
        if force:
            L.append(f"F = k * {fd} + {kc['cm']!r} * dd" if kc["on"] else "F = 0.0")
        return ["        " + x for x in L]

    def mesh_closure(self, seg: Segment) -> Callable[[float, float, float, float], tuple]:
        """Scalar mesh law for one segment: ``mesh(theta, theta_dot, qbar, qbar_dot) -> (F, k, delta)``.

        ``qbar = c . z`` (the deflection before the excitation), ``theta`` the unwrapped angle of
        the angle gear. Compiled from :meth:`mesh_source` (the source the right-hand side inlines).
        """
        key = ("mesh", seg.regime)
        make = self._factories.get(key)
        if make is None:
            src = "\n".join(
                [
                    "def make(lo, hi):",
                    "    def mesh(th, wa, d, dd):",
                    *self.mesh_source(seg.regime),
                    "        return F, k, d",
                    "",
                    "    return mesh",
                ]
            )
            name = f"<{self.name} mesh {REGIMES[seg.regime]}>"
            make = self._factories[key] = _compile(src + "\n", name, "make", self.k_of, self.e_of)
        kc = self._mesh_constants(seg)
        return make(kc["lo"], kc["hi"])

    def jacobian(self, seg: Segment) -> Callable[[float, np.ndarray], np.ndarray]:
        """Jacobian ``d(z', z'')/d(z, z')`` of one segment's right-hand side, for the implicit methods.

        ``z'' = b - A z - B z' - h F_m`` with ``F_m = k(theta) delta + c_m delta'`` and ``delta = c . z - e``
        gives ``[[0, I], [-A - k h c^T, -B - c_m h c^T]]``, ``k`` from :meth:`mesh_closure` (the one mesh
        law); the stiffness is frozen at the current angle
        (the terms of ``dk/dtheta`` and of the excitation's angle dependence are left out: a quasi-Newton
        Jacobian, which Radau/BDF/LSODA only use to converge their Newton iterations, not for accuracy).
        Without it scipy differences the right-hand side numerically (``2 n_dof`` extra evaluations per
        Jacobian, and step-size factors that overflow when ``atol`` is far below the states' scale).

        Parameters
        ----------
        seg : Segment
            The segment (angle interval, contact regime).

        Returns
        -------
        callable
            ``jac(t, y) -> ndarray (2 n_dof, 2 n_dof)``, SI units of the states per state.
        """
        nd = self.n_dof
        kc = self._mesh_constants(seg)
        hc = np.outer(self._h, self._c)
        base = np.zeros((2 * nd, 2 * nd))
        base[:nd, nd:] = np.eye(nd)
        base[nd:, :nd] = -self._A
        base[nd:, nd:] = -self._B - (kc["cm"] * hc if kc["on"] else 0.0)
        if not kc["on"]:
            return lambda t, y: base
        mesh = self.mesh_closure(seg)
        c = self._c

        def jac(t: float, y: np.ndarray) -> np.ndarray:
            k = mesh(self.angle(t, y), self.angle_rate(y, t), float(c @ y[:nd]), float(c @ y[nd:]))[1]
            J = base.copy()
            J[nd:, :nd] -= k * hc
            return J

        return jac

    # ------------------------------------------------------------------ generated right-hand side
    def rhs_source(self, regime: int) -> str:
        """Python source of ``make(lo, hi)``, the factory of the right-hand sides ``rhs(t, y)`` of
        the segments of one contact regime (straight-line code; ``lo``, ``hi``: the clamp angles)."""
        nd = self.n_dof
        zs = [f"z{i}" for i in range(nd)]
        vs = [f"v{i}" for i in range(nd)]
        kc = self._mesh_constants(Segment(regime=regime))
        L = [
            "def make(lo, hi):",
            "    def rhs(t, y, kf=kf, array=array):",
            f"        {', '.join(zs + vs)}, = y.tolist()",
        ]
        if kc["on"]:
            L.append(f"        th = {self._th_src('t', zs)}")
            L.append(f"        d = {_lin(self._c, zs)}")
            L.append(f"        dd = {_lin(self._c, vs)}")
            if kc["ea"] != 0.0 or self.e_of is not None:
                L.append(f"        wa = {self._wa_src('t', vs)}")
            L += self.mesh_source(regime)
        rows = list(vs)
        for i in range(nd):
            src = _lin(-self._A[i], zs, self._b[i])
            src2 = _lin(-self._B[i], vs)
            expr = src if src2 == "0.0" else f"{src} {src2}" if src2.startswith("-") else f"{src} + {src2}"
            h = float(self._h[i])
            if kc["on"] and h != 0.0:
                expr += f" - {h!r} * F" if h > 0 else f" + {-h!r} * F"
            rows.append(expr)
        L.append("        return array((" + ", ".join(rows) + ",))")
        L += ["", "    return rhs"]
        return "\n".join(L) + "\n"

    def rhs(self, seg: Segment) -> Callable[[float, np.ndarray], np.ndarray]:
        """Right-hand side ``z' = rhs(t, z)`` of one segment (source generated once per regime)."""
        key = ("rhs", seg.regime)
        make = self._factories.get(key)
        if make is None:
            src = self.rhs_source(seg.regime)
            name = f"<{self.name} rhs {REGIMES[seg.regime]}>"
            make = self._factories[key] = _compile(src, name, "make", self.k_of, self.e_of)
        kc = self._mesh_constants(seg)
        return make(kc["lo"], kc["hi"])

    def event_function(self, what: str, offset: float = 0.0) -> Callable[[float, np.ndarray], float]:
        """Generated scalar ``g(t, y)``: ``theta_a + offset`` (``what="angle"``) or
        ``delta + offset`` (``what="delta"``); cheap enough to evaluate at every solver step."""
        make = self._factories.get(what)
        if make is None:
            ys = [f"y[{i}]" for i in range(self.n_dof)]
            th = self._th_src("t", ys)
            if what == "angle":
                body = f"{th} + offset"
            elif what == "delta":
                body = f"{_lin(self._c, ys)} + offset"
                if self.p.ste_amplitude_m:
                    body += f" - {self.p.ste_amplitude_m!r} * sin({float(self.p.z_a)!r} * ({th}))"
                if self.e_of is not None:
                    body += f" - ef({th})[0]"
            else:
                raise ValueError(f"what must be 'angle' or 'delta'; got {what!r}")
            src = f"def make(offset):\n    def g(t, y):\n        return {body}\n\n    return g\n"
            make = self._factories[what] = _compile(
                src, f"<{self.name} {what}>", "make", self.k_of, self.e_of
            )
        return make(float(offset))

    # ------------------------------------------------------------------ outputs
    @property
    def output_units(self) -> dict[str, str]:
        return {s.name: s.unit for s in self.spec.signals}

    def outputs(self, seg: Segment, t: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
        """The recorded signals at times ``t`` (s) from the states ``Y`` (n, len(t)) of one segment."""
        nd = self.n_dof
        t = np.asarray(t, dtype=float)
        Y = np.asarray(Y, dtype=float).reshape(self.n, -1)
        Z, V = Y[:nd], Y[nd:]
        th = self.nominal_angle(t) + self._ang @ Z
        wa = self.nominal_speed(t) + self._ang @ V
        qb, qbd = self._c @ Z, self._c @ V
        mesh = self.mesh_closure(seg)
        FKD = np.array(
            [mesh(*a) for a in zip(th.tolist(), wa.tolist(), qb.tolist(), qbd.tolist(), strict=True)],
            dtype=float,
        ).reshape(-1, 3)
        F = FKD[:, 0]
        s = self.spec
        U, Ud = self._Ti @ Z, self._Ti @ V
        Udd = self._Mi @ (self._force[:, None] - s.stiffness @ U - s.damping @ Ud - np.outer(s.mesh, F))
        idx = {x: i for i, x in enumerate(s.dof_names)}
        mesh_sig = {
            "angle": th,
            "mesh_deflection": FKD[:, 2],
            "mesh_force": F,
            "mesh_stiffness": FKD[:, 1],
            "contact": np.full(t.size, 0.0 if seg.regime == GAP else 1.0),
        }
        out: dict[str, np.ndarray] = {}
        for sig in s.signals:
            if sig.kind == "mesh":
                out[sig.name] = mesh_sig[sig.name]
                continue
            v = np.full(t.size, sig.const)
            if sig.nominal_speed and self.ramp is not None:
                v = sig.const * (self.nominal_speed(t) / self.p.omega_a)
            for X, coefs in ((U, sig.u), (Ud, sig.ud), (Udd, sig.udd)):
                for name, a in coefs.items():
                    v = v + a * X[idx[name]]
            out[sig.name] = v
        return out

    # ------------------------------------------------------------------ initial state
    def initial_state(self) -> np.ndarray:
        """Static equilibrium at ``theta_a = 0`` (section 5): ``K_s u = f - g F0``, ``g . u = F0/k0 + e(0)``,
        ``phi_a = 0``; all velocities zero."""
        s = self.spec
        p = self.p
        F0 = p.nominal_force
        k0 = self.k_of(0.0, F0) if self.has_load_axis else self.k_of(0.0)
        e0 = self.e_of(0.0)[0] if self.e_of is not None else 0.0
        a = s.dof_names.index("phi1" if p.angle_gear == "pinion" else "phi2")
        e_a = np.zeros(len(s.dof_names))
        e_a[a] = 1.0
        A = np.vstack([s.stiffness, s.mesh, e_a])
        rhs = np.concatenate([s.force - s.mesh * F0, [F0 / k0 + e0, 0.0]])
        scale = np.max(np.abs(A), axis=1)
        keep = scale > 0.0  # coordinates without support (free rotations) give empty rows
        A, rhs = A[keep] / scale[keep, None], rhs[keep] / scale[keep]  # row equilibration
        u = np.linalg.lstsq(A, rhs, rcond=None)[0]
        u += np.linalg.lstsq(A, rhs - A @ u, rcond=None)[0]  # one step of iterative refinement
        z = np.zeros(self.n)
        z[: self.n_dof] = s.transform @ u
        return z

    # ------------------------------------------------------------------ linear algebra
    def mesh_vector(self) -> np.ndarray:
        """``g`` with ``delta = g . u`` in the physical coordinates (section 4.4)."""
        return self.spec.mesh.copy()

    def mass_matrix(self) -> np.ndarray:
        return self.spec.mass.copy()

    def stiffness_matrix(self, k: float | None = None) -> np.ndarray:
        """Linear stiffness matrix ``K_s + k g g^T`` in the physical coordinates, SI.

        ``k`` defaults to the revolution-mean mesh stiffness ``params.k_mean``.
        """
        k = self.p.k_mean if k is None else float(k)
        g = self.spec.mesh
        return self.spec.stiffness + k * np.outer(g, g)

    def damping_matrix(self) -> np.ndarray:
        """Linear damping matrix ``C_s + c_m g g^T`` in the physical coordinates, SI."""
        g = self.spec.mesh
        return self.spec.damping + self.p.mesh_damping * np.outer(g, g)

    def transform(self) -> np.ndarray:
        """Matrix ``T`` with ``z_positions = T u`` (physical coordinates to integration states)."""
        return self.spec.transform.copy()

    def momentum_vector(self) -> np.ndarray:
        """``p`` with ``P = p . z_positions = sum_j I_j phi_j / r_j`` (rigid-body momentum coordinate)."""
        return (self.spec.mass @ self.spec.rigid_mode) @ self._Ti

    def natural_frequencies(self, k: float | None = None) -> np.ndarray:
        """Undamped natural frequencies of the linearised model, Hz, ascending (rigid mode ~0 included);
        ``k`` defaults to the revolution-mean mesh stiffness ``params.k_mean``."""
        return self.spec.natural_frequencies(self.p.k_mean if k is None else k)

    def state_scales(self) -> np.ndarray:
        """Typical magnitude of each state (for the shooting residual and finite differences)."""
        p = self.p
        d0 = p.nominal_force / p.k_mean
        wn = math.sqrt(p.k_mean / p.equivalent_mass)
        pos = np.array([d0 if u == "m" else d0 / min(p.rb1, p.rb2) for u in self.position_units])
        return np.concatenate([pos, pos * wn])
