/* The 8dof model (dynamics.models.eight_dof, docs/model/dynamics.md section 4.3): the 6dof pair
 * between a driving motor and a load on torsional shafts, states [x1, y1, x2, y2, phim, phi1, q,
 * phiL] and their rates. Included by model.c. */

enum { X1, Y1, X2, Y2, PHIM, PHI1, Q, PHIL, VX1, VY1, VX2, VY2, DPHIM, DPHI1, DQ, DPHIL };

#include "bearings.h"

/* the static equilibrium positions under the mesh force F0 (N) with the mesh compression q_mesh (m) */
static void equilibrium_positions(const ModelState *s, double F0, double q_mesh, double *x) {
    double rb1 = P(base_radius_pinion), rb2 = P(base_radius_wheel);
    double q0 = bearing_equilibrium(s, F0, q_mesh, x);
    double phi2 = (rb1 * x[PHI1] - q0) / rb2;
    x[PHIM] = x[PHI1] + P(operating_torque_Nm) / P(dynamics_shaft_stiffness1_Nm_rad);
    x[PHIL] = phi2 - P(torque_load) / P(dynamics_shaft_stiffness2_Nm_rad);
}

/* torques of the motor-pinion and wheel-load shafts, N m */
static double shaft_torque1(const ModelState *s, const double *x) {
    return P(dynamics_shaft_stiffness1_Nm_rad) * (x[PHIM] - x[PHI1]) + P(shaft_damping_motor) * (x[DPHIM] - x[DPHI1]);
}
static double shaft_torque2(const ModelState *s, const double *x, double phi2, double dphi2) {
    return P(dynamics_shaft_stiffness2_Nm_rad) * (phi2 - x[PHIL]) + P(shaft_damping_load) * (dphi2 - x[DPHIL]);
}

/* the accelerations dx[NX/2 ..] at the mesh force F (N) */
static void accelerations(const ModelState *s, const double *x, double F, double *dx) {
    double I1 = P(inertia_pinion), I2 = P(inertia_wheel);
    double rb1 = P(base_radius_pinion), rb2 = P(base_radius_wheel);
    bearing_accelerations(s, x, F, dx);
    double phi2 = (rb1 * x[PHI1] - x[Q]) / rb2, w2 = (rb1 * x[DPHI1] - x[DQ]) / rb2;
    double Ms1 = shaft_torque1(s, x), Ms2 = shaft_torque2(s, x, phi2, w2);
    double a1 = (Ms1 - rb1 * F) / I1, a2 = (rb2 * F - Ms2) / I2;
    dx[DPHIM] = (P(operating_torque_Nm) - Ms1) / P(dynamics_motor_inertia_kgm2);
    dx[DPHIL] = (Ms2 - P(torque_load)) / P(dynamics_load_inertia_kgm2);
    dx[DPHI1] = a1;
    dx[DQ] = rb1 * a1 - rb2 * a2;
}

/* the bearing accelerations, the motor and load speeds and the shaft torques */
static void model_signals(ModelState *s, const double *x, const double *dx, double phi2, double dphi2) {
    bearing_signals(s, dx);
    P(omega_motor) = P(operating_speed_rad_s) + x[DPHIM];
    P(omega_load) = omega2(s) + x[DPHIL];
    P(shaft_torque_motor) = shaft_torque1(s, x);
    P(shaft_torque_load) = shaft_torque2(s, x, phi2, dphi2);
}
