/* Generic FMU instance: see fmi_common.h. */
#include "fmi_common.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "table_data.c" /* generated: the embedded table */

static Status fail(Instance *c, const char *fmt, const char *arg);

#define MAX_EVENTS_PER_STEP 10000
/* the most internal RK4 steps of the warm-up in initialisation (about 40 s of wall time at 0.8 us per
   8-DOF RK4 step; 1e4 revolutions at 1200 rpm and the default internal_step need 2.5e8) */
#define MAX_WARMUP_STEPS 5e7
#define STATE_MAGIC 0x49545653u /* "ITVS" */

typedef struct {
    unsigned magic;
    unsigned size;
    int mode;
    int pad; /* always 0 */
    ModelState s;
} SavedState;

/* ---------------------------------------------------------------------------------- logging */

ITVMS_INTERNAL void inst_log(Instance *c, Status st, const char *category, const char *fmt, ...) {
    if (!c || !c->log) return;
    if (st == ST_OK && !c->logging_on) return;
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    c->log(c, st, category, msg);
}

static Status fail(Instance *c, const char *fmt, const char *arg) {
    inst_log(c, ST_ERROR, "logStatusError", fmt, arg);
    return ST_ERROR;
}

ITVMS_INTERNAL Status inst_unsupported(Instance *c, const char *function) {
    return fail(c, "%s is not supported by this FMU", function);
}

/* ---------------------------------------------------------------------------------- resources */

static int hexval(char ch) {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
}

ITVMS_INTERNAL int uri_to_path(const char *uri, char *out, size_t outlen) {
    if (!uri || !out || outlen < 2) return -1;
    const char *p;
    if (strncmp(uri, "file://", 7) == 0) {
        p = uri + 7;
        if (strncmp(p, "localhost/", 10) == 0) p += 9;
        if (*p != '/') return -1; /* file://host/...: not a local file */
    } else if (strncmp(uri, "file:", 5) == 0) {
        p = uri + 5;
        if (*p != '/') return -1;
    } else {
        return -1;
    }
    /* "/C:/dir" -> "C:/dir" (Windows drive letter) */
    if (p[0] == '/' && p[1] && p[2] == ':' && ((p[1] | 32) >= 'a' && (p[1] | 32) <= 'z')) p++;
    size_t n = 0;
    for (; *p; p++) {
        char ch = *p;
        if (ch == '%') {
            int hi = hexval(p[1]), lo = hi >= 0 ? hexval(p[2]) : -1;
            if (hi < 0 || lo < 0) return -1;
            ch = (char)(hi * 16 + lo);
            if (ch == '\0') return -1;
            p += 2;
        }
        if (n + 2 >= outlen) return -1;
        out[n++] = ch;
    }
    if (n == 0 || out[n - 1] != '/') out[n++] = '/';
    out[n] = '\0';
    return 0;
}

static Status load_embedded(Instance *c) {
    char err[512];
    if (table_init(&c->table, EMBEDDED_N, EMBEDDED_ANGLE, EMBEDDED_K, EMBEDDED_NB, EMBEDDED_BP, EMBEDDED_NL,
                   EMBEDDED_LOAD, EMBEDDED_MESH_PERIOD, EMBEDDED_HASH, err, sizeof err) != 0)
        return fail(c, "embedded %s", err);
    if (EMBEDDED_HAS_E && table_set_excitation(&c->table, EMBEDDED_E, err, sizeof err) != 0) {
        table_free(&c->table);
        return fail(c, "embedded %s", err);
    }
    c->table_src = 0;
    return ST_OK;
}

/* Load the table the Boolean use_resource_table asks for, unless it is loaded already: the resource
 * file if there is one (a missing file or resource folder falls back to the embedded table with a
 * log message; a corrupt file is an error), else the table compiled into the FMU. */
static Status ensure_table(Instance *c) {
    char err[512];
    int want = BOOLP(&c->s, use_resource_table) && c->resource_dir ? 1 : 0;
    if (c->table_src == want || (c->table_src == 0 && want == 1 && c->table_fallback)) return ST_OK;
    if (c->table_src >= 0) table_free(&c->table);
    c->table_src = -1;
    c->table_fallback = 0;
    if (!want) {
        if (BOOLP(&c->s, use_resource_table))
            inst_log(c, ST_OK, "logEvents", "no resource location given: using the embedded stiffness table");
        return load_embedded(c);
    }
    size_t len = strlen(c->resource_dir) + sizeof(TABLE_FILE_NAME) + 1;
    char *path = malloc(len);
    if (!path) return fail(c, "%s", "out of memory");
    snprintf(path, len, "%s%s", c->resource_dir, TABLE_FILE_NAME);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        inst_log(c, ST_WARNING, "logStatusWarning", "%s not found: using the stiffness table compiled into "
                 "the FMU", path);
        free(path);
        c->table_fallback = 1;
        return load_embedded(c);
    }
    fclose(fp);
    int rc = table_load_file(&c->table, path, err, sizeof err);
    if (rc == 0) inst_log(c, ST_OK, "logEvents", "stiffness table read from %s", path);
    free(path);
    if (rc != 0) {
        inst_log(c, ST_ERROR, "logStatusError", "%s (set use_resource_table = false to use the table "
                 "compiled into the FMU)", err);
        return ST_ERROR;
    }
    c->table_src = 1;
    return ST_OK;
}

/* ---------------------------------------------------------------------------------- life cycle */

static void set_defaults(ModelState *s) {
    memset(s, 0, sizeof *s);
    for (unsigned i = 0; i < NVARS; i++) s->v[i] = VARS[i].start;
    for (unsigned i = 0; i < NBOOLS; i++) s->b[i] = BOOL_START[i];
    s->contact = 1;
}

static char *dupstr(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

ITVMS_INTERNAL Instance *inst_new(const char *name, const char *resource_dir, int cosim, LogFn log, void *env,
                                  const void *callbacks, size_t cb_size, int logging_on) {
    if (cb_size > sizeof(((Instance *)0)->cb_store)) return NULL;
    Instance *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->log = log;
    c->env = env;
    if (callbacks && cb_size) memcpy(c->cb_store, callbacks, cb_size);
    c->callbacks = c->cb_store;
    c->table_src = -1;
    c->logging_on = logging_on;
    c->cosim = cosim;
    c->name = dupstr(name ? name : "itvms");
    if (resource_dir && *resource_dir) {
        size_t n = strlen(resource_dir);
        c->resource_dir = malloc(n + 2);
        if (c->resource_dir) {
            memcpy(c->resource_dir, resource_dir, n + 1);
            if (resource_dir[n - 1] != '/' && resource_dir[n - 1] != '\\') strcat(c->resource_dir, "/");
        }
    }
    if (!c->name || (resource_dir && *resource_dir && !c->resource_dir)) {
        inst_free(c);
        return NULL;
    }
    set_defaults(&c->s);
    c->mode = MODE_INSTANTIATED;
    return c;
}

ITVMS_INTERNAL void inst_free(Instance *c) {
    if (!c) return;
    if (c->table_src >= 0) table_free(&c->table);
    free(c->name);
    free(c->resource_dir);
    free(c);
}

ITVMS_INTERNAL void inst_reset(Instance *c) {
    if (c->table_src >= 0) table_free(&c->table);
    c->table_src = -1;
    c->table_fallback = 0;
    set_defaults(&c->s);
    c->x_saved = 0;
    c->warm_valid = 0;
    c->mode = MODE_INSTANTIATED;
}

ITVMS_INTERNAL Status inst_enter_init(Instance *c) {
    if (c->mode != MODE_INSTANTIATED) return fail(c, "%s", "EnterInitializationMode called in a wrong state");
    if (ensure_table(c) != ST_OK) {
        c->mode = MODE_ERROR;
        return ST_ERROR;
    }
    c->mode = MODE_INIT;
    return ST_OK;
}

static Status integrate(Instance *c, double H);

/* Period of one revolution of the angle gear (the gear whose angle is the table's axis), s */
static double angle_gear_period(const Instance *c) {
    double w = c->s.v[VR_operating_speed_rad_s];
    if (ANGLE_GEAR != 1) w *= c->s.v[VR_base_radius_pinion] / c->s.v[VR_base_radius_wheel];
    return TABLE_TWO_PI / w;
}

/* Warm-up inside initialisation (docs/model/fmu.md "Initialisation"): the initial state (static
 * equilibrium or the start values) is taken at t0 - t_w, t_w = dynamics.warmup_revs revolutions of the
 * angle gear, and integrated with the Co-Simulation integrator (RK4, step <= internal_step, events
 * located) up to the start time t0, inputs held; the time is then exactly t0. The same transient as the
 * scipy path's warm-up (dynamics.integrate.simulate), shifted by t_w: with whole revolutions the angle
 * at t0 is that of the scipy record's start for t0 = 0. */
static Status warm_up(Instance *c) {
    double revs = c->s.v[VR_dynamics_warmup_revs];
    double t0 = c->s.time, tw = revs * angle_gear_period(c);
    if (!(tw > 0.0)) {
        model_initialize(&c->s, &c->table);
        return ST_OK;
    }
    double hmax = c->s.v[VR_internal_step];
    if (tw / hmax > MAX_WARMUP_STEPS) {
        inst_log(c, ST_ERROR, "logStatusError", "dynamics.warmup_revs = %g revolutions (%g s) needs %.3g "
                 "internal steps of internal_step = %g s (at most %.0f): fewer revolutions or a longer "
                 "internal_step", revs, tw, tw / hmax, hmax, (double)MAX_WARMUP_STEPS);
        return ST_ERROR;
    }
    c->s.time = t0 - tw;
    model_initialize(&c->s, &c->table);
    unsigned long n = (unsigned long)ceil(tw / hmax - 1e-9);
    if (n < 1) n = 1;
    for (unsigned long i = 0; i < n; i++) {
        if (integrate(c, tw / n) != ST_OK) {
            c->s.time = t0;
            return ST_ERROR;
        }
    }
    c->s.time = t0;
    model_update_modes(&c->s, &c->table); /* the segment at exactly t0 (round-off of the step sum) */
    c->s.events = 0;
    return ST_OK;
}

/* Initialization Mode: the initial unknowns from the current parameters, inputs and start values
 * (after the warm-up; computed once until a value is set again) */
static Status init_values(Instance *c) {
    if (ensure_table(c) != ST_OK) return ST_ERROR;
    if (!c->warm_valid) {
        double *x = &c->s.v[VR_X0];
        if (c->x_saved) memcpy(x, c->x_set, sizeof c->x_set);
        else memcpy(c->x_set, x, sizeof c->x_set);
        c->x_saved = 1;
        if (warm_up(c) != ST_OK) return ST_ERROR;
        c->warm_valid = 1;
    }
    model_outputs(&c->s, &c->table);
    return ST_OK;
}

ITVMS_INTERNAL Status inst_exit_init(Instance *c) {
    char msg[512];
    if (c->mode != MODE_INIT) return fail(c, "%s", "ExitInitializationMode called in a wrong state");
    if (model_check(&c->s, msg, sizeof msg) != 0) {
        c->mode = MODE_ERROR;
        return fail(c, "invalid parameters: %s", msg);
    }
    if (init_values(c) != ST_OK) {
        c->mode = MODE_ERROR;
        return ST_ERROR;
    }
    c->mode = c->cosim ? MODE_STEP : MODE_EVENT;
    return ST_OK;
}

ITVMS_INTERNAL Status inst_enter_step_mode(Instance *c) {
    if (!c->cosim || c->mode != MODE_EVENT)
        return fail(c, "%s", "EnterStepMode is only allowed in Event Mode of a Co-Simulation instance "
                    "(this FMU enters Step Mode directly at ExitInitializationMode)");
    c->mode = MODE_STEP;
    return ST_OK;
}

/* ---------------------------------------------------------------------------------- variables */

static int check_vr(Instance *c, unsigned vr) {
    if (vr >= NVARS) {
        inst_log(c, ST_ERROR, "logStatusError", "unknown Real value reference %u", vr);
        return 0;
    }
    return 1;
}

ITVMS_INTERNAL Status inst_get_real(Instance *c, const unsigned *vr, size_t n, double *value) {
    if (c->mode == MODE_ERROR) return fail(c, "%s", "instance is in the error state (reset it)");
    if (c->mode == MODE_INIT) {
        if (init_values(c) != ST_OK) return ST_ERROR;
    } else if (c->table_src >= 0) {
        model_outputs(&c->s, &c->table);
    }
    for (size_t i = 0; i < n; i++) {
        if (!check_vr(c, vr[i])) return ST_ERROR;
        value[i] = c->s.v[vr[i]];
    }
    return ST_OK;
}

ITVMS_INTERNAL Status inst_set_real(Instance *c, const unsigned *vr, size_t n, const double *value) {
    if (c->mode == MODE_ERROR || c->mode == MODE_TERMINATED)
        return fail(c, "%s", "SetReal called after an error or after Terminate");
    int before_init_done = c->mode == MODE_INSTANTIATED || c->mode == MODE_INIT;
    for (size_t i = 0; i < n; i++) {
        if (!check_vr(c, vr[i])) return ST_ERROR;
        const VarInfo *vi = &VARS[vr[i]];
        double x = value[i];
        if (vi->kind == KIND_OUTPUT || vi->kind == KIND_DERIVATIVE || vi->kind == KIND_LOCAL ||
            vi->kind == KIND_INDEPENDENT) {
            inst_log(c, ST_ERROR, "logStatusError", "variable %s cannot be set", vi->name);
            return ST_ERROR;
        }
        if ((vi->kind == KIND_PARAMETER || vi->kind == KIND_STATE) && !before_init_done) {
            inst_log(c, ST_ERROR, "logStatusError", "%s can only be set before initialisation is finished",
                     vi->name);
            return ST_ERROR;
        }
        if (!(x >= vi->min && x <= vi->max)) { /* false for NaN */
            inst_log(c, ST_ERROR, "logStatusError", "%s must be in [%g, %g] %s; got %g", vi->name, vi->min,
                     vi->max, vi->unit, x);
            return ST_ERROR;
        }
    }
    for (size_t i = 0; i < n; i++) {
        c->s.v[vr[i]] = value[i];
        if (before_init_done && c->x_saved && vr[i] >= VR_X0 && vr[i] < VR_X0 + NX) c->x_set[vr[i] - VR_X0] = value[i];
    }
    if (before_init_done) c->warm_valid = 0;
    return ST_OK;
}

ITVMS_INTERNAL Status inst_get_bool(Instance *c, const unsigned *vr, size_t n, int *value) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] < NVARS || vr[i] >= NVARS + NBOOLS) {
            inst_log(c, ST_ERROR, "logStatusError", "unknown Boolean value reference %u", vr[i]);
            return ST_ERROR;
        }
        value[i] = c->s.b[vr[i] - NVARS];
    }
    return ST_OK;
}

ITVMS_INTERNAL Status inst_set_bool(Instance *c, const unsigned *vr, size_t n, const int *value) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] < NVARS || vr[i] >= NVARS + NBOOLS) {
            inst_log(c, ST_ERROR, "logStatusError", "unknown Boolean value reference %u", vr[i]);
            return ST_ERROR;
        }
        if (c->mode != MODE_INSTANTIATED && c->mode != MODE_INIT)
            return fail(c, "%s", "Boolean parameters can only be set before initialisation is finished");
    }
    for (size_t i = 0; i < n; i++) c->s.b[vr[i] - NVARS] = value[i] != 0;
    c->warm_valid = 0;
    return ST_OK;
}

/* ---------------------------------------------------------------------------------- integrator */

static void rk4(Instance *c, const double *x0, double h, double *x1) {
    double k1[NX], k2[NX], k3[NX], k4[NX], xt[NX];
    const ModelState *s = &c->s;
    double t0 = s->time;
    model_derivatives(s, &c->table, t0, x0, k1);
    for (int i = 0; i < NX; i++) xt[i] = x0[i] + 0.5 * h * k1[i];
    model_derivatives(s, &c->table, t0 + 0.5 * h, xt, k2);
    for (int i = 0; i < NX; i++) xt[i] = x0[i] + 0.5 * h * k2[i];
    model_derivatives(s, &c->table, t0 + 0.5 * h, xt, k3);
    for (int i = 0; i < NX; i++) xt[i] = x0[i] + h * k3[i];
    model_derivatives(s, &c->table, t0 + h, xt, k4);
    for (int i = 0; i < NX; i++) x1[i] = x0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static int side(double z) { return z < 0.0; }

/* Time in (0, h] at which indicator iz changes sign along the RK4 step from x0 (Illinois method).
 * Returns the end of the final bracket that lies on the new side. */
static double locate(Instance *c, const double *x0, double h, int iz, double za, double zb) {
    double a = 0.0, b = h, x[NX], z[NZ];
    int last = 0;
    for (int it = 0; it < 60 && b - a > 1e-10 * h; it++) {
        double m = (a * zb - b * za) / (zb - za);
        if (!(m > a && m < b)) m = 0.5 * (a + b);
        rk4(c, x0, m, x);
        model_event_indicators(&c->s, &c->table, c->s.time + m, x, z);
        if (side(z[iz]) != side(za)) {
            b = m;
            zb = z[iz];
            if (last == -1) za *= 0.5;
            last = -1;
        } else {
            a = m;
            za = z[iz];
            if (last == 1) zb *= 0.5;
            last = 1;
        }
    }
    return b;
}

/* Advance the states by H with the inputs held, splitting the step at every mode change. */
static Status integrate(Instance *c, double H) {
    double *x = &c->s.v[VR_X0];
    double rem = H;
    int events = 0;
    while (rem > 1e-12 * H) {
        double z0[NZ], z1[NZ], x1[NX];
        model_event_indicators(&c->s, &c->table, c->s.time, x, z0);
        rk4(c, x, rem, x1);
        model_event_indicators(&c->s, &c->table, c->s.time + rem, x1, z1);
        double tau = rem;
        int hit = 0;
        for (int i = 0; i < NZ; i++) {
            if (side(z0[i]) == side(z1[i])) continue;
            double ti = locate(c, x, rem, i, z0[i], z1[i]);
            if (!hit || ti < tau) tau = ti;
            hit = 1;
        }
        if (hit && tau < rem) rk4(c, x, tau, x1);
        memcpy(x, x1, sizeof x1);
        c->s.time += tau;
        rem -= tau;
        if (hit) {
            model_update_modes(&c->s, &c->table);
            if (++events > MAX_EVENTS_PER_STEP) {
                inst_log(c, ST_ERROR, "logStatusError", "more than %d mode changes in one internal step at "
                         "t = %g s (chattering contact?)", MAX_EVENTS_PER_STEP, c->s.time);
                return ST_ERROR;
            }
        }
    }
    for (int i = 0; i < NX; i++) {
        if (!isfinite(x[i])) {
            inst_log(c, ST_ERROR, "logStatusError", "state %s is not finite at t = %g s (unstable: reduce "
                     "internal_step)", VARS[VR_X0 + i].name, c->s.time);
            return ST_ERROR;
        }
    }
    return ST_OK;
}

/* the most internal RK4 steps one DoStep may take (about 8 s of wall time: 0.8 us per 8-DOF RK4 step
   measured): a bound on the work of one call, so that a huge communication step is an error, not a hang */
#define MAX_INTERNAL_STEPS 1e7

ITVMS_INTERNAL Status inst_do_step(Instance *c, double t, double h) {
    if (c->mode != MODE_STEP) return fail(c, "%s", "DoStep called outside step mode");
    if (!(h >= 0.0) || !isfinite(h) || !isfinite(t)) {
        inst_log(c, ST_ERROR, "logStatusError",
                 "DoStep: communication step must be finite and >= 0 s at a finite time; got %g s at %g s", h, t);
        return ST_ERROR;
    }
    double hmax = c->s.v[VR_internal_step];
    if (h / hmax > MAX_INTERNAL_STEPS) {
        inst_log(c, ST_ERROR, "logStatusError",
                 "DoStep: a communication step of %g s needs %.3g internal steps of internal_step = %g s "
                 "(more than %.0f per DoStep): use shorter communication steps", h, h / hmax, hmax,
                 (double)MAX_INTERNAL_STEPS);
        return ST_ERROR;
    }
    if (fabs(t - c->s.time) > 1e-12 * (1.0 + fabs(t))) {
        inst_log(c, ST_ERROR, "logStatusError", "DoStep: currentCommunicationPoint %.17g s differs from "
                 "the FMU time %.17g s (the FMU cannot jump in time)", t, c->s.time);
        return ST_ERROR;
    }
    c->s.time = t;
    unsigned long n = (unsigned long)ceil(h / hmax - 1e-9);
    if (n < 1) n = 1;
    for (unsigned long i = 0; i < n; i++) {
        if (integrate(c, h / n) != ST_OK) {
            c->mode = MODE_ERROR;
            return ST_ERROR;
        }
    }
    c->s.time = t + h;
    return ST_OK;
}

/* ---------------------------------------------------------------------------------- Model Exchange */

ITVMS_INTERNAL Status inst_set_time(Instance *c, double t) {
    if (!isfinite(t)) return fail(c, "%s", "SetTime: time is not finite");
    c->s.time = t;
    if (c->mode == MODE_INSTANTIATED || c->mode == MODE_INIT) c->warm_valid = 0;
    return ST_OK;
}

static Status check_nx(Instance *c, size_t n, size_t expected, const char *what) {
    if (n != expected) {
        inst_log(c, ST_ERROR, "logStatusError", "%s: expected %lu values, got %lu", what, (unsigned long)expected, (unsigned long)n);
        return ST_ERROR;
    }
    if (c->table_src < 0) return fail(c, "%s called before initialisation", what);
    return ST_OK;
}

ITVMS_INTERNAL Status inst_set_states(Instance *c, const double *x, size_t nx) {
    if (check_nx(c, nx, NX, "SetContinuousStates") != ST_OK) return ST_ERROR;
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i])) return fail(c, "SetContinuousStates: state %s is not finite", VARS[VR_X0 + i].name);
    memcpy(&c->s.v[VR_X0], x, nx * sizeof(double));
    return ST_OK;
}

ITVMS_INTERNAL Status inst_get_states(Instance *c, double *x, size_t nx) {
    if (check_nx(c, nx, NX, "GetContinuousStates") != ST_OK) return ST_ERROR;
    memcpy(x, &c->s.v[VR_X0], nx * sizeof(double));
    return ST_OK;
}

ITVMS_INTERNAL Status inst_get_derivatives(Instance *c, double *dx, size_t nx) {
    if (check_nx(c, nx, NX, "GetDerivatives") != ST_OK) return ST_ERROR;
    model_derivatives(&c->s, &c->table, c->s.time, &c->s.v[VR_X0], dx);
    return ST_OK;
}

ITVMS_INTERNAL Status inst_get_indicators(Instance *c, double *z, size_t nz) {
    if (check_nx(c, nz, NZ, "GetEventIndicators") != ST_OK) return ST_ERROR;
    model_event_indicators(&c->s, &c->table, c->s.time, &c->s.v[VR_X0], z);
    return ST_OK;
}

ITVMS_INTERNAL Status inst_get_nominals(Instance *c, double *x, size_t nx) {
    if (nx != NX) return fail(c, "%s", "GetNominalsOfContinuousStates: wrong number of states");
    for (size_t i = 0; i < nx; i++) x[i] = VARS[VR_X0 + i].nominal;
    return ST_OK;
}

ITVMS_INTERNAL Status inst_update_discrete(Instance *c, int *changed) {
    if (c->table_src < 0) return fail(c, "%s", "event update called before initialisation");
    *changed = 0;
    for (int it = 0; it < 100; it++) {
        if (!model_update_modes(&c->s, &c->table)) return ST_OK;
        *changed = 1;
    }
    return fail(c, "%s", "event iteration did not converge (chattering contact?)");
}

/* ---------------------------------------------------------------------------------- FMU state */

/* field-by-field copy into zeroed memory: no uninitialised padding is ever serialised */
static void copy_model_state(ModelState *dst, const ModelState *src) {
    memset(dst, 0, sizeof *dst);
    memcpy(dst->v, src->v, sizeof dst->v);
    dst->time = src->time;
    memcpy(dst->b, src->b, sizeof dst->b);
    dst->seg = src->seg;
    dst->contact = src->contact;
    dst->seg_rev = src->seg_rev;
    dst->seg_lo = src->seg_lo;
    dst->seg_hi = src->seg_hi;
    dst->events = src->events;
}

ITVMS_INTERNAL Status inst_get_state(Instance *c, void **state) {
    SavedState *p = *state ? *state : malloc(sizeof *p);
    if (!p) return fail(c, "%s", "out of memory");
    memset(p, 0, sizeof *p);
    p->magic = STATE_MAGIC;
    p->size = sizeof *p;
    p->mode = (int)c->mode;
    copy_model_state(&p->s, &c->s);
    *state = p;
    return ST_OK;
}

/* everything a state must satisfy without knowing the table: 0 = valid */
static const char *check_saved(const SavedState *p) {
    if (p->magic != STATE_MAGIC || p->size != sizeof *p) return "not a state of this FMU";
    if (p->pad != 0) return "corrupt header";
    if (p->mode < MODE_INSTANTIATED || p->mode > MODE_TERMINATED) return "invalid mode";
    for (unsigned i = 0; i < NVARS; i++)
        if (!isfinite(p->s.v[i])) return "non-finite variable value";
    if (!isfinite(p->s.time) || !isfinite(p->s.seg_rev) || !isfinite(p->s.events) || p->s.events < 0.0)
        return "non-finite time or discrete state";
    if (isnan(p->s.seg_lo) || isnan(p->s.seg_hi)) return "invalid segment bounds";
    for (unsigned i = 0; i < NBOOLS; i++)
        if (p->s.b[i] != 0 && p->s.b[i] != 1) return "invalid Boolean value";
    if (p->s.contact < -1 || p->s.contact > 1 || p->s.seg < 0) return "invalid contact mode or segment";
    return NULL;
}

ITVMS_INTERNAL Status inst_set_state(Instance *c, const void *state) {
    const SavedState *p = state;
    if (!p) return fail(c, "%s", "SetFMUState: NULL state");
    const char *why = check_saved(p);
    if (why) return fail(c, "SetFMUState: %s", why);
    ModelState keep;
    copy_model_state(&keep, &c->s);
    copy_model_state(&c->s, &p->s);
    if (p->mode != MODE_INSTANTIATED) {
        if (ensure_table(c) != ST_OK || (p->mode != MODE_INIT && model_check_discrete(&c->s, &c->table) != 0)) {
            copy_model_state(&c->s, &keep);
            return fail(c, "%s", "SetFMUState: the state does not fit the stiffness table of this instance");
        }
    }
    c->mode = (Mode)p->mode;
    c->x_saved = 0;
    c->warm_valid = c->mode != MODE_INSTANTIATED && c->mode != MODE_INIT;
    return ST_OK;
}

ITVMS_INTERNAL Status inst_free_state(Instance *c, void **state) {
    (void)c;
    if (state) {
        free(*state);
        *state = NULL;
    }
    return ST_OK;
}

ITVMS_INTERNAL size_t inst_serialized_size(void) { return sizeof(SavedState); }

/* *state is an output: its value on entry is never read (it may be uninitialised) */
ITVMS_INTERNAL Status inst_deserialize_state(Instance *c, const void *bytes, size_t size, void **state) {
    SavedState tmp;
    if (!state) return fail(c, "%s", "DeserializeFMUState: NULL output pointer");
    *state = NULL;
    if (!bytes || size != sizeof tmp) return fail(c, "%s", "DeserializeFMUState: buffer of the wrong size");
    memcpy(&tmp, bytes, sizeof tmp);
    const char *why = check_saved(&tmp);
    if (why) return fail(c, "DeserializeFMUState: %s", why);
    SavedState *p = malloc(sizeof *p);
    if (!p) return fail(c, "%s", "out of memory");
    memset(p, 0, sizeof *p);
    p->magic = tmp.magic;
    p->size = tmp.size;
    p->mode = tmp.mode;
    copy_model_state(&p->s, &tmp.s);
    *state = p;
    return ST_OK;
}
