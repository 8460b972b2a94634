/* Generic part of the FMU shared by the FMI 2.0 and 3.0 layers: instance life cycle, variable
 * access, resource handling, logging and the Co-Simulation integrator (RK4 with step splitting at
 * event-indicator sign changes). Knows the model only through model.h. */
#ifndef ITVMS_FMI_COMMON_H
#define ITVMS_FMI_COMMON_H

#include <stddef.h>

#include "internal.h"
#include "model.h"

typedef enum { ST_OK = 0, ST_WARNING = 1, ST_DISCARD = 2, ST_ERROR = 3, ST_FATAL = 4 } Status;

typedef enum {
    MODE_INSTANTIATED, MODE_INIT, MODE_EVENT, MODE_CONTINUOUS, MODE_STEP, MODE_TERMINATED, MODE_ERROR
} Mode;

typedef struct Instance Instance;
typedef void (*LogFn)(Instance *c, Status status, const char *category, const char *message);

struct Instance {
    char *name;
    char *resource_dir;  /* native directory path ending in '/', or NULL */
    int cosim;           /* 1 = Co-Simulation, 0 = Model Exchange */
    int logging_on;
    LogFn log;
    void *env;           /* importer's environment pointer */
    const void *callbacks; /* the layer's copy of the importer's callbacks (in cb_store) */
    void *cb_store[8];   /* storage of that copy (FMI 2.0: fmi2CallbackFunctions) */
    Mode mode;
    ModelState s;
    Table table;
    int table_src;       /* -1 no table loaded, 0 embedded, 1 resource file */
    int table_fallback;  /* 1: the resource file was missing, the embedded table is used */
    /* warm-up inside initialisation (dynamics.warmup_revs): the state start values as set (the warm-up
     * replaces the states in s.v) and whether s.v holds the warmed-up initial values of them */
    double x_set[NX];
    int x_saved;
    int warm_valid;
};

/* Create an instance (NULL on failure). resource_dir: native path or NULL. The callbacks
 * (cb_size bytes, <= sizeof cb_store) are copied. */
ITVMS_INTERNAL Instance *inst_new(const char *name, const char *resource_dir, int cosim, LogFn log, void *env,
                                  const void *callbacks, size_t cb_size, int logging_on);
ITVMS_INTERNAL void inst_free(Instance *c);
ITVMS_INTERNAL void inst_reset(Instance *c);
ITVMS_INTERNAL void inst_log(Instance *c, Status st, const char *category, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;

ITVMS_INTERNAL Status inst_enter_init(Instance *c);
/* fmi3EnterStepMode: only from Event Mode of a Co-Simulation instance */
ITVMS_INTERNAL Status inst_enter_step_mode(Instance *c);
ITVMS_INTERNAL Status inst_exit_init(Instance *c);
ITVMS_INTERNAL Status inst_get_real(Instance *c, const unsigned *vr, size_t n, double *value);
ITVMS_INTERNAL Status inst_set_real(Instance *c, const unsigned *vr, size_t n, const double *value);
ITVMS_INTERNAL Status inst_get_bool(Instance *c, const unsigned *vr, size_t n, int *value);
ITVMS_INTERNAL Status inst_set_bool(Instance *c, const unsigned *vr, size_t n, const int *value);
ITVMS_INTERNAL Status inst_do_step(Instance *c, double t, double h);

/* Model Exchange */
ITVMS_INTERNAL Status inst_set_time(Instance *c, double t);
ITVMS_INTERNAL Status inst_set_states(Instance *c, const double *x, size_t nx);
ITVMS_INTERNAL Status inst_get_states(Instance *c, double *x, size_t nx);
ITVMS_INTERNAL Status inst_get_derivatives(Instance *c, double *dx, size_t nx);
ITVMS_INTERNAL Status inst_get_indicators(Instance *c, double *z, size_t nz);
ITVMS_INTERNAL Status inst_get_nominals(Instance *c, double *x, size_t nx);
/* Event iteration: *changed = 1 if a discrete state changed. */
ITVMS_INTERNAL Status inst_update_discrete(Instance *c, int *changed);

/* FMU state: a zero-padded copy of the mode and ModelState */
ITVMS_INTERNAL Status inst_get_state(Instance *c, void **state);
ITVMS_INTERNAL Status inst_set_state(Instance *c, const void *state);
ITVMS_INTERNAL Status inst_free_state(Instance *c, void **state);
ITVMS_INTERNAL size_t inst_serialized_size(void);
/* Copy a serialized state (bytes from a state of inst_get_state) into *state, after checking it. */
ITVMS_INTERNAL Status inst_deserialize_state(Instance *c, const void *bytes, size_t size, void **state);

/* Convert an FMI 2.0 resource URI ("file:///...", "file:/...", "file://localhost/...",
 * percent-encoded) to a native directory path ending in '/'. Returns 0, or -1 if the URI is not a
 * local file URI or does not fit into out. */
ITVMS_INTERNAL int uri_to_path(const char *uri, char *out, size_t outlen);

/* "Function not supported" helper for the FMI layers. */
ITVMS_INTERNAL Status inst_unsupported(Instance *c, const char *function);

#endif
