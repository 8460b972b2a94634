"""Piecewise time integration (``docs/model/dynamics.md`` section 7).

The motion is cut into smooth segments: the integration stops exactly at every table breakpoint
(terminal event on the angle of the cracked gear) and at every contact change (``delta = 0``,
``delta = -B``), then restarts from the event state with the next segment. Within a segment the
right-hand side is smooth, so the adaptive error control is not fooled by a stiffness jump.

The modules, by concept:

* :mod:`dynamics.integrate.integrator`: the :class:`Integrator` (breakpoints, segments, events, the
  evaluation budget; its public seam for other drivers is described there);
* :mod:`dynamics.integrate.dop853`: the ``"dop853"`` engine, scipy's compiled DOP853 (Hairer, Norsett
  & Wanner 1993, *Solving Ordinary Differential Equations I*, section II.10) through
  ``scipy.integrate.ode``, events located by Newton iteration from the start of the crossing step;
* :mod:`dynamics.integrate.ivp`: the ``"solve_ivp"`` engine (any ``scipy.integrate.solve_ivp``
  method, terminal events and ``t_eval``);
* :mod:`dynamics.integrate.sampling`: what a run records (samples written in place, the dense step
  log of the measurement chain);
* :mod:`dynamics.integrate.shooting`: the periodic steady state by Newton shooting;
* :mod:`dynamics.integrate.simulation`: :func:`simulate`, warm-up, shooting, ramp and record.
"""

from __future__ import annotations

from dynamics.engines import ENGINES, METHODS, resolve_engine
from dynamics.integrate.integrator import Integrator
from dynamics.integrate.shooting import ShootingReport, shoot_periodic
from dynamics.integrate.simulation import simulate

__all__ = [
    "METHODS",
    "ENGINES",
    "Integrator",
    "resolve_engine",
    "simulate",
    "shoot_periodic",
    "ShootingReport",
]
