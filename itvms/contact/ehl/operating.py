"""Operating point of the tooth contact at the pitch point, from the gear pair and the SI operating point.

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

from itvms.contact.hertz import reduced_modulus

__all__ = ["PitchPoint", "pitch_point_conditions"]


@dataclass(frozen=True)
class PitchPoint:
    """Contact conditions at the pitch point [SI]."""

    w: float  #: load per unit length [N/m]
    R: float  #: reduced radius of curvature [m]
    u: float  #: entrainment speed [m/s]
    E_reduced: float  #: reduced modulus [Pa]
    F_n: float  #: normal tooth force [N]


def pitch_point_conditions(pair, material, operating) -> PitchPoint:
    """Pitch-point contact conditions of ``pair`` (Table 1 by default).

    Table 1 gives w = 1.478e5 N/m, R = 7.388 mm, u = 1.547 m/s, E' = 231.3 GPa.

    Parameters
    ----------
    pair : itvms.geometry.GearPair
        Gives the base radii, face width and the working pressure angle ``pair.alpha_w``.
    material : itvms.assembly.Material
        ``E`` Pa and ``nu`` (same for both gears).
    operating : itvms.assembly.OperatingPoint
        Pinion torque ``torque`` N m and speed ``omega1`` rad/s.

    Returns
    -------
    PitchPoint
        Load per length N/m, reduced radius m, entrainment speed m/s, reduced modulus Pa, normal force N.
    """
    alpha_w = pair.alpha_w
    rb1, rb2 = pair.pinion.r_b, pair.wheel.r_b
    rw1, rw2 = rb1 / math.cos(alpha_w), rb2 / math.cos(alpha_w)
    F_n = operating.torque / rb1
    w = F_n / pair.face_width
    R = rw1 * rw2 * math.sin(alpha_w) / (rw1 + rw2)
    u = operating.omega1 * rw1 * math.sin(alpha_w)
    E = reduced_modulus(material.E, material.nu)
    return PitchPoint(w=w, R=R, u=u, E_reduced=E, F_n=F_n)
