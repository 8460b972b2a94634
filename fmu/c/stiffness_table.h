/* Periodic mesh-stiffness table k(theta) or k(theta, F) with breakpoints (docs/INTERFACES.md section 1).
 *
 * Evaluation contract (itvms.table.StiffnessTable): piecewise linear on a uniform grid over one
 * revolution; in a grid cell that contains a breakpoint each side is extrapolated from its own
 * neighbouring cell, so the jump sits exactly at the breakpoint (right-continuous there). With a
 * load axis: linear in the mesh force between axis points, clamped outside. */
#ifndef ITVMS_STIFFNESS_TABLE_H
#define ITVMS_STIFFNESS_TABLE_H

#include <stddef.h>

#include "internal.h"

#define TABLE_TWO_PI 6.283185307179586476925286766559
#define TABLE_FILE_NAME "stiffness_table.bin"
#define TABLE_MAGIC "ITVMSKT1"
#define TABLE_VERSION_E 2 /* file version of a table with an excitation (version 1: without) */
#define TABLE_HASH_LEN 72
#define TABLE_HEADER_SIZE (32 + TABLE_HASH_LEN)
#define TABLE_MAX_POINTS 10000000u
#define TABLE_MAX_LOADS 1000u

typedef struct {
    unsigned n;          /* grid points over [0, 2 pi) */
    unsigned nb;         /* breakpoints */
    unsigned nl;         /* load-axis points (0 = no load axis: one row) */
    const double *angle; /* (n) rad, uniform, angle[0] = 0 */
    const double *k;     /* (max(nl, 1) n) N/m, row-major (load, angle) */
    const double *bp;    /* (nb) rad, sorted in [0, 2 pi) */
    const double *load;  /* (nl) N, strictly increasing */
    double *coef;        /* per row 4 n pieces a, s, a2, s2, then n breakpoint positions bc */
    double *inv_df;      /* (nl - 1) 1 / (load[i+1] - load[i]) */
    double inv_h;        /* n / (2 pi), cells per rad */
    double mesh_period;  /* rad of the angle gear */
    char hash[TABLE_HASH_LEN + 1];
    void *owned;         /* decoded file arrays when loaded from a file, else NULL */
    const double *e;     /* (max(nl, 1) n) m, displacement excitation of a modified pair, or NULL (e = 0) */
    double *ecoef;       /* its cell pieces (4 n per row, the breakpoint positions of coef) */
} Table;

/* Validate the arrays (the rules of itvms.table.StiffnessTable) and build the cell map. Returns 0,
 * or -1 with a message in err. The arrays are referenced, not copied. */
ITVMS_INTERNAL int table_init(Table *t, unsigned n, const double *angle, const double *k, unsigned nb,
                              const double *bp, unsigned nl, const double *load, double mesh_period,
                              const char *hash, char *err, size_t errlen);

/* Read a table file (format in docs/model/fmu.md). Returns 0, or -1 with a message in err. */
ITVMS_INTERNAL int table_load_file(Table *t, const char *path, char *err, size_t errlen);

ITVMS_INTERNAL void table_free(Table *t);

/* Attach the displacement excitation e (same rows and grid as k, finite, m) to an initialised table
 * (itvms.table.StiffnessTable.excitation_m). Returns 0, or -1 with a message in err. Referenced. */
ITVMS_INTERNAL int table_set_excitation(Table *t, const double *e, char *err, size_t errlen);

/* e and de/dtheta (m, m/rad) at theta on the segment [lo, hi) (as table_eval_segment) at the mesh
 * force F: the rows around F evaluated and combined v0 + w (v1 - v0), the same operations as
 * itvms.table.StiffnessTable.excitation_evaluator. Zeros without an excitation. */
ITVMS_INTERNAL double table_excitation_segment(const Table *t, double theta, double lo, double hi, double F,
                                               double *slope);

/* k at the absolute angle theta (rad) and mesh force F (N, ignored without a load axis), N/m: the
 * same floating-point operations as itvms.table.StiffnessTable.scalar_evaluator (bit-identical). */
ITVMS_INTERNAL double table_eval(const Table *t, double theta, double F);

/* k at (theta, F) for an integrator that holds the breakpoint segment [lo, hi) fixed: in the cells
 * of its two breakpoints always the segment's own branch (no snapping to the other side), extended
 * linearly beyond hi / below lo, so the right-hand side stays smooth until the event is handled;
 * elsewhere as table_eval. */
ITVMS_INTERNAL double table_eval_segment(const Table *t, double theta, double lo, double hi, double F);

/* 64-bit FNV-1a checksum, used by the table file. */
ITVMS_INTERNAL unsigned long long table_fnv1a64(const unsigned char *data, size_t n);

#endif
