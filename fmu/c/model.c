/* The parts every gear-pair model shares (docs/model/dynamics.md sections 3 and 5) in C: the mesh
 * law, the table segments, the events, the initial equilibrium and the common outputs. The model's
 * own equations are in fmu/c/models/<name>.c (MODEL_EQUATIONS, set in the generated vars.h),
 * included below; what such a file provides is listed in docs/model/fmu.md ("One C file per model").
 *
 * States: positions then velocities, angles as deviations from the nominal rigid rotation
 * (phi_i = theta_i - Omega_i t) and q = r_b1 theta1 - r_b2 theta2 (the DTE), in the order of the
 * Python model's positions (dynamics.models). The stiffness is read from the table at the dynamic
 * angle of the cracked gear theta_a (and, with a load axis, at the current mesh force); the discrete
 * states (table segment between two breakpoints, contact mode) are frozen during a step and changed
 * at events. */
#include "model.h"

#include <math.h>
#include <stdio.h>

#define P(name) (s->v[VR_##name])

typedef struct {
    double theta_a, k, delta, ddelta, force, contact;
} Mesh;

static double omega2(const ModelState *s) { return P(operating_speed_rad_s) * P(base_radius_pinion) / P(base_radius_wheel); }

#include MODEL_EQUATIONS

/* angle of the angle gear and its rate */
static void angle_gear(const ModelState *s, double time, const double *x, double *theta, double *rate) {
    double rb1 = P(base_radius_pinion), rb2 = P(base_radius_wheel);
    if (ANGLE_GEAR == 1) {
        *theta = P(operating_speed_rad_s) * time + x[PHI1];
        *rate = P(operating_speed_rad_s) + x[DPHI1];
    } else {
        *theta = omega2(s) * time + (rb1 * x[PHI1] - x[Q]) / rb2;
        *rate = omega2(s) + (rb1 * x[DPHI1] - x[DQ]) / rb2;
    }
}

/* scaled stiffness at theta on the current segment; with a load axis at the elastic mesh force
 * |k fd| by the fixed-point iteration of dynamics.models (seeded with the nominal force) */
static double stiffness(const ModelState *s, const Table *t, double theta, double fd) {
    double sc = P(stiffness_scale);
    if (!t->nl) return sc * table_eval_segment(t, theta, s->seg_lo, s->seg_hi, 0.0);
    double k = sc * table_eval_segment(t, theta, s->seg_lo, s->seg_hi, P(nominal_force));
    k = sc * table_eval_segment(t, theta, s->seg_lo, s->seg_hi, fabs(k * fd));
    return sc * table_eval_segment(t, theta, s->seg_lo, s->seg_hi, fabs(k * fd));
}

/* the excitation of the mesh: the harmonic STE e_h = e_a sin(z_a theta_a) composed with the table's
 * displacement excitation e_t(theta_a) of a modified pair (at the nominal force; 0 without one), and
 * its rate (dynamics.models.GearModel.mesh_source, docs/model/dynamics.md section 3) */
static double excitation(const ModelState *s, const Table *t, double theta, double rate, double *de) {
    double ea = P(dynamics_ste_amplitude_m), slope;
    double et = table_excitation_segment(t, theta, s->seg_lo, s->seg_hi, P(nominal_force), &slope);
    *de = ea * Z_ANGLE_GEAR * rate * cos(Z_ANGLE_GEAR * theta) + slope * rate;
    return ea * sin(Z_ANGLE_GEAR * theta) + et;
}

/* the one mesh law of the FMU: F = H (k(theta) f(delta) + c_m delta'), delta = q + y1 - y2 - e */
static void mesh(const ModelState *s, const Table *t, double time, const double *x, Mesh *m) {
    double rate, de, B = P(dynamics_backlash_m);
    angle_gear(s, time, x, &m->theta_a, &rate);
    double e = excitation(s, t, m->theta_a, rate, &de);
    m->delta = x[Q] + support_deflection(x) - e;
    m->ddelta = x[DQ] + support_deflection_rate(x) - de;
    double fd;
    if (B <= 0.0 || s->contact > 0) { /* linear mesh or drive flank */
        fd = m->delta;
        m->contact = 1.0;
    } else if (s->contact < 0) {
        fd = m->delta + B;
        m->contact = 1.0;
    } else {
        fd = m->delta;
        m->contact = 0.0;
    }
    m->k = stiffness(s, t, m->theta_a, fd);
    m->force = m->contact * (m->k * fd + P(mesh_damping) * m->ddelta);
}

ITVMS_INTERNAL int model_check(const ModelState *s, char *msg, size_t n) {
    if (!(P(internal_step) > 0.0)) {
        snprintf(msg, n, "internal_step must be > 0 s; got %g", P(internal_step));
        return -1;
    }
    return 0;
}

static void update_segment_bounds(ModelState *s, const Table *t) {
    unsigned nb = t->nb;
    s->seg_lo = s->seg_rev * TABLE_TWO_PI + t->bp[s->seg];
    s->seg_hi = (unsigned)s->seg + 1 < nb ? s->seg_rev * TABLE_TWO_PI + t->bp[s->seg + 1]
                                          : (s->seg_rev + 1.0) * TABLE_TWO_PI + t->bp[0];
}

/* the segment [lo, hi) of breakpoints that contains theta (right-continuous at a breakpoint) */
static void set_segment(ModelState *s, const Table *t, double theta) {
    if (t->nb == 0) {
        s->seg = 0;
        s->seg_rev = 0.0;
        s->seg_lo = -INFINITY;
        s->seg_hi = INFINITY;
        return;
    }
    double rev = floor(theta / TABLE_TWO_PI), th = theta - rev * TABLE_TWO_PI;
    unsigned j = 0;
    while (j < t->nb && t->bp[j] <= th) j++;
    if (j > 0) {
        s->seg = (int)j - 1;
        s->seg_rev = rev;
    } else {
        s->seg = (int)t->nb - 1;
        s->seg_rev = rev - 1.0;
    }
    update_segment_bounds(s, t);
}

/* docs/model/dynamics.md section 5: static equilibrium under torque_drive at the start time, with
 * the angle gear on its nominal rotation (theta_a = Omega_a t0) and the load torque balanced */
static void equilibrium(ModelState *s, const Table *t, double *x) {
    double F0 = P(operating_torque_Nm) / P(base_radius_pinion);
    double theta0 = (ANGLE_GEAR == 1 ? P(operating_speed_rad_s) : omega2(s)) * s->time;
    for (int i = 0; i < NX; i++) x[i] = 0.0;
    set_segment(s, t, theta0);
    double k0 = P(stiffness_scale) * table_eval(t, theta0, fabs(F0)), de;
    equilibrium_positions(s, F0, F0 / k0 + excitation(s, t, theta0, 0.0, &de), x);
}

ITVMS_INTERNAL void model_initialize(ModelState *s, const Table *t) {
    double *x = &s->v[VR_X0];
    if (BOOLP(s, start_in_equilibrium)) equilibrium(s, t, x);
    double theta, rate;
    angle_gear(s, s->time, x, &theta, &rate);
    set_segment(s, t, theta);
    s->contact = 1;
    if (P(dynamics_backlash_m) > 0.0) {
        Mesh m;
        mesh(s, t, s->time, x, &m);
        s->contact = m.delta >= 0.0 ? 1 : (m.delta + P(dynamics_backlash_m) < 0.0 ? -1 : 0);
    }
    s->events = 0;
}

ITVMS_INTERNAL void model_derivatives(const ModelState *s, const Table *t, double time, const double *x, double *dx) {
    Mesh m;
    mesh(s, t, time, x, &m);
    for (int i = 0; i < NX / 2; i++) dx[i] = x[i + NX / 2];
    accelerations(s, x, m.force, dx);
}

ITVMS_INTERNAL void model_event_indicators(const ModelState *s, const Table *t, double time, const double *x, double *z) {
    if (t->nb > 0) {
        double theta, rate;
        angle_gear(s, time, x, &theta, &rate);
        z[0] = theta - s->seg_hi;
        z[1] = theta - s->seg_lo;
    } else {
        z[0] = -1.0;
        z[1] = 1.0;
    }
    if (P(dynamics_backlash_m) > 0.0) {
        double theta, rate, de;
        angle_gear(s, time, x, &theta, &rate);
        double d = x[Q] + support_deflection(x) - excitation(s, t, theta, rate, &de);
        z[2] = d;
        z[3] = d + P(dynamics_backlash_m);
    } else {
        z[2] = 1.0;
        z[3] = 1.0;
    }
}

ITVMS_INTERNAL int model_update_modes(ModelState *s, const Table *t) {
    double z[NZ];
    int changed = 0;
    const double *x = &s->v[VR_X0];
    for (int it = 0; it < 1000 && t->nb > 0; it++) {
        model_event_indicators(s, t, s->time, x, z);
        if (z[0] >= 0.0) { /* passed the breakpoint above */
            if ((unsigned)++s->seg == t->nb) {
                s->seg = 0;
                s->seg_rev += 1.0;
            }
        } else if (z[1] < 0.0) { /* passed the breakpoint below */
            if (--s->seg < 0) {
                s->seg = (int)t->nb - 1;
                s->seg_rev -= 1.0;
            }
        } else {
            break;
        }
        update_segment_bounds(s, t);
        changed = 1;
    }
    model_event_indicators(s, t, s->time, x, z);
    int contact = P(dynamics_backlash_m) > 0.0 ? (z[2] >= 0.0 ? 1 : (z[3] < 0.0 ? -1 : 0)) : 1;
    if (contact != s->contact) {
        s->contact = contact;
        changed = 1;
    }
    if (changed) s->events += 1.0;
    return changed;
}

ITVMS_INTERNAL int model_check_discrete(const ModelState *s, const Table *t) {
    if (s->contact < -1 || s->contact > 1) return -1;
    if (t->nb == 0) return s->seg == 0 ? 0 : -1;
    if (s->seg < 0 || (unsigned)s->seg >= t->nb || !isfinite(s->seg_rev)) return -1;
    return isfinite(s->seg_lo) && isfinite(s->seg_hi) && s->seg_lo < s->seg_hi ? 0 : -1;
}

ITVMS_INTERNAL void model_outputs(ModelState *s, const Table *t) {
    const double *x = &s->v[VR_X0];
    double *dx = &s->v[VR_DX0];
    double time = s->time, rb1 = P(base_radius_pinion), rb2 = P(base_radius_wheel);
    Mesh m;
    mesh(s, t, time, x, &m);
    model_derivatives(s, t, time, x, dx);
    double phi2 = (rb1 * x[PHI1] - x[Q]) / rb2, dphi2 = (rb1 * x[DPHI1] - x[DQ]) / rb2;
    s->v[VR_time] = time;
    P(dte_acceleration) = dx[DQ];
    P(mesh_deflection) = m.delta;
    P(mesh_force) = m.force;
    P(mesh_stiffness) = m.k;
    P(contact) = m.contact;
    P(theta_pinion) = P(operating_speed_rad_s) * time + x[PHI1];
    P(theta_wheel) = omega2(s) * time + phi2;
    P(omega_pinion) = P(operating_speed_rad_s) + x[DPHI1];
    P(omega_wheel) = omega2(s) + dphi2;
    double a = fmod(m.theta_a, TABLE_TWO_PI);
    P(angle) = a < 0.0 ? a + TABLE_TWO_PI : a;
    model_signals(s, x, dx, phi2, dphi2);
    double z[NZ];
    model_event_indicators(s, t, time, x, z);
    P(z_breakpoint_up) = isfinite(z[0]) ? z[0] : -1.0;
    P(z_breakpoint_down) = isfinite(z[1]) ? z[1] : 1.0;
    P(z_contact_drive) = z[2];
    P(z_contact_back) = z[3];
}
