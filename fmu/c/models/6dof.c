/* The 6dof model (dynamics.models.six_dof, docs/model/dynamics.md section 4.2): both gear centres on
 * isotropic bearings, states [x1, y1, x2, y2, phi1, q] and their rates. Included by model.c. */

enum { X1, Y1, X2, Y2, PHI1, Q, VX1, VY1, VX2, VY2, DPHI1, DQ };

#include "bearings.h"

/* the static equilibrium positions under the mesh force F0 (N) with the mesh compression q_mesh (m) */
static void equilibrium_positions(const ModelState *s, double F0, double q_mesh, double *x) {
    (void)bearing_equilibrium(s, F0, q_mesh, x);
}

/* the accelerations dx[NX/2 ..] at the mesh force F (N) */
static void accelerations(const ModelState *s, const double *x, double F, double *dx) {
    double I1 = P(inertia_pinion), I2 = P(inertia_wheel);
    double rb1 = P(base_radius_pinion), rb2 = P(base_radius_wheel);
    bearing_accelerations(s, x, F, dx);
    double a1 = (P(operating_torque_Nm) - rb1 * F) / I1, a2 = (rb2 * F - P(torque_load)) / I2;
    dx[DPHI1] = a1;
    dx[DQ] = rb1 * a1 - rb2 * a2;
}

/* the bearing accelerations */
static void model_signals(ModelState *s, const double *x, const double *dx, double phi2, double dphi2) {
    (void)x, (void)phi2, (void)dphi2;
    bearing_signals(s, dx);
}
