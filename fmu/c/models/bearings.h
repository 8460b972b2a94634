/* Two gear centres on isotropic bearings, shared by the 6dof and 8dof models (dynamics.models.six_dof,
 * dynamics.models.eight_dof; docs/model/dynamics.md sections 4.2 and 4.3): the supports' share of the
 * mesh deflection, the static bearing deflections, the bearing accelerations and their signals.
 * Included by a model file after its state enum, which names X1, Y1, X2, Y2, PHI1, Q and the rates
 * VX1, VY1, VX2, VY2. */

/* the supports' share of the mesh deflection: y1 - y2 along the line of action */
static double support_deflection(const double *x) { return x[Y1] - x[Y2]; }
static double support_deflection_rate(const double *x) { return x[VY1] - x[VY2]; }

/* the static bearing deflections under the mesh force F0 (N), the mesh coordinate
 * q0 = q_mesh + (y2 - y1) (m) and the pinion angle (the angle gear's deviation is 0); returns q0 */
static double bearing_equilibrium(const ModelState *s, double F0, double q_mesh, double *x) {
    double kb = P(dynamics_bearing_stiffness_N_m);
    x[Y1] = -F0 / kb;
    x[Y2] = F0 / kb;
    double q0 = q_mesh + (x[Y2] - x[Y1]);
    x[Q] = q0;
    x[PHI1] = ANGLE_GEAR == 1 ? 0.0 : q0 / P(base_radius_pinion);
    return q0;
}

/* the accelerations of the gear centres (m/s^2) on their bearings at the mesh force F (N) */
static void bearing_accelerations(const ModelState *s, const double *x, double F, double *dx) {
    double m1 = P(mass_pinion), m2 = P(mass_wheel);
    double kb = P(dynamics_bearing_stiffness_N_m), cb = P(dynamics_bearing_damping_N_s_m);
    dx[VX1] = (-kb * x[X1] - cb * x[VX1]) / m1;
    dx[VY1] = (-kb * x[Y1] - cb * x[VY1] - F) / m1;
    dx[VX2] = (-kb * x[X2] - cb * x[VX2]) / m2;
    dx[VY2] = (-kb * x[Y2] - cb * x[VY2] + F) / m2;
}

/* the bearing acceleration signals ax1, ay1, ax2, ay2 (m/s^2) */
static void bearing_signals(ModelState *s, const double *dx) {
    P(ax1) = dx[VX1];
    P(ay1) = dx[VY1];
    P(ax2) = dx[VX2];
    P(ay2) = dx[VY2];
}
