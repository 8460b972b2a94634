"""Operating point of the tooth contact at the pitch point, from the run configuration.

At the pitch point of a spur gear pair (whole load on one tooth pair, pure rolling)::

    r_b1 = m z1 cos(alpha)/2                   base radius of the pinion
    F_n  = T / r_b1                            normal tooth force, T = pinion torque
    w    = F_n / B                             load per unit face width
    R    = r_w1 r_w2 sin(alpha_w) / (r_w1 + r_w2)   reduced radius of the involutes at the pitch point
    u_m  = omega1 r_w1 sin(alpha_w)            mean rolling (entrainment) speed = each surface's speed
    E'   = E / (1 - nu^2)                      same material for both gears

with r_w = r_b / cos(alpha_w) the operating pitch radii and alpha_w the working pressure angle
(inv alpha_w = inv alpha + 2 tan(alpha) (x1 + x2)/(z1 + z2); alpha_w = alpha and r_w = m z/2 without
profile shift, the Table 1 case).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from itvms.geometry import working_pressure_angle
from itvms.hertz import reduced_modulus

__all__ = ["PitchPoint", "pitch_point_conditions"]


@dataclass(frozen=True)
class PitchPoint:
    """Contact conditions at the pitch point [SI]."""

    w: float  #: load per unit length [N/m]
    R: float  #: reduced radius of curvature [m]
    u: float  #: entrainment speed [m/s]
    E_reduced: float  #: reduced modulus [Pa]
    F_n: float  #: normal tooth force [N]


def pitch_point_conditions(cfg) -> PitchPoint:
    """Pitch-point contact conditions of an :class:`itvms.config.Config` (Table 1 by default).

    Table 1 gives w = 1.478e5 N/m, R = 7.388 mm, u = 1.547 m/s, E' = 231.3 GPa.
    """
    g, op, mat = cfg.gear, cfg.operating, cfg.material
    m = g.module_mm * 1e-3
    alpha = math.radians(g.pressure_angle_deg)
    rb1 = 0.5 * m * g.z1 * math.cos(alpha)
    rb2 = 0.5 * m * g.z2 * math.cos(alpha)
    alpha_w = working_pressure_angle(alpha, g.x1, g.x2, g.z1, g.z2)
    rw1, rw2 = rb1 / math.cos(alpha_w), rb2 / math.cos(alpha_w)
    F_n = op.torque_Nm / rb1
    w = F_n / (g.face_width_mm * 1e-3)
    R = rw1 * rw2 * math.sin(alpha_w) / (rw1 + rw2)
    omega1 = op.speed_rpm * 2.0 * math.pi / 60.0
    u = omega1 * rw1 * math.sin(alpha_w)
    E = reduced_modulus(mat.youngs_modulus_GPa * 1e9, mat.poisson_ratio)
    return PitchPoint(w=w, R=R, u=u, E_reduced=E, F_n=F_n)
