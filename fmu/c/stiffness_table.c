/* Stiffness table: validation, evaluation, file reading. See stiffness_table.h. */
#include "stiffness_table.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

ITVMS_INTERNAL unsigned long long table_fnv1a64(const unsigned char *data, size_t n) {
    unsigned long long h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= data[i];
        h *= 1099511628211ULL;
    }
    return h;
}

/* itvms.regularise.grid_position: p / h in cells, snapped to an integer within SNAP_CELLS */
static double grid_position(double p, unsigned n) {
    double x = p * n / TABLE_TWO_PI, r = round(x);
    return fabs(x - r) <= 1e-9 ? r : x;
}

/* itvms.regularise.cell_coefficients of one row v (n samples) into cf (a, s, a2, s2; n each):
 * every cell linear from its sample to the next one */
static void linear_pieces(const double *v, double *cf, unsigned n) {
    double *a = cf, *s = cf + n, *a2 = cf + 2 * n, *s2 = cf + 3 * n;
    for (unsigned i = 0; i < n; i++) {
        a[i] = a2[i] = v[i];
        s[i] = s2[i] = v[(i + 1) % n] - v[i];
    }
}

/* the two pieces of the cell c0 = c mod n holding a breakpoint (c = ceil(grid position) - 1):
 * the left one continues cell c-1, the right one cell c+1 */
static void breakpoint_pieces(const double *v, double *cf, unsigned n, long c) {
    double *s = cf + n, *a2 = cf + 2 * n, *s2 = cf + 3 * n;
    unsigned cm1 = (unsigned)((c - 1 + n) % n), c0 = (unsigned)((c + n) % n);
    unsigned c1 = (unsigned)((c + 1) % n), c2 = (unsigned)((c + 2) % n);
    s[c0] = v[c0] - v[cm1];
    s2[c0] = v[c2] - v[c1];
    a2[c0] = v[c1] - s2[c0];
}

ITVMS_INTERNAL int table_init(Table *t, unsigned n, const double *angle, const double *k, unsigned nb, const double *bp,
               unsigned nl, const double *load, double mesh_period, const char *hash, char *err, size_t errlen) {
    memset(t, 0, sizeof(*t));
    if (n < 4 || n > TABLE_MAX_POINTS) {
        snprintf(err, errlen, "stiffness table: number of points must be in [4, %u]; got %u", TABLE_MAX_POINTS, n);
        return -1;
    }
    if (nl > TABLE_MAX_LOADS) {
        snprintf(err, errlen, "stiffness table: load axis must have <= %u points; got %u", TABLE_MAX_LOADS, nl);
        return -1;
    }
    unsigned rows = nl > 1 ? nl : 1;
    double d = TABLE_TWO_PI / n;
    for (unsigned i = 0; i < n; i++) { /* itvms.table: uniform grid within 1e-9 of the spacing */
        if (!(fabs(angle[i] - i * d) <= 1e-9 * d)) {
            snprintf(err, errlen, "stiffness table: angle grid must be uniform on [0, 2pi) (angle[%u] = %.17g, "
                     "expected %.17g)", i, angle[i], i * d);
            return -1;
        }
    }
    for (size_t i = 0; i < (size_t)rows * n; i++) {
        if (!(isfinite(k[i]) && k[i] > 0.0)) {
            snprintf(err, errlen, "stiffness table: k[%lu] must be finite and > 0 N/m; got %g", (unsigned long)i, k[i]);
            return -1;
        }
    }
    for (unsigned j = 0; j < nl; j++) {
        if (!(isfinite(load[j]) && load[j] > 0.0) || (j > 0 && !(load[j] > load[j - 1]))) {
            snprintf(err, errlen, "stiffness table: load axis must be finite, > 0 N and strictly increasing; "
                     "load[%u] = %g", j, load[j]);
            return -1;
        }
    }
    for (unsigned j = 0; j < nb; j++) {
        if (!(bp[j] >= 0.0 && bp[j] < TABLE_TWO_PI) || (j > 0 && !(bp[j] > bp[j - 1]))) {
            snprintf(err, errlen, "stiffness table: breakpoints must be strictly increasing in [0, 2pi); "
                     "breakpoint[%u] = %g", j, bp[j]);
            return -1;
        }
    }
    if (!(mesh_period > 0.0 && mesh_period <= TABLE_TWO_PI)) {
        snprintf(err, errlen, "stiffness table: mesh period must be in (0, 2pi] rad; got %g", mesh_period);
        return -1;
    }
    double *cf = malloc((4 * (size_t)rows + 1) * n * sizeof(double));
    double *idf = malloc((nl > 1 ? nl - 1 : 1) * sizeof(double));
    if (!cf || !idf) {
        free(cf);
        free(idf);
        snprintf(err, errlen, "stiffness table: out of memory");
        return -1;
    }
    for (unsigned j = 0; j + 1 < nl; j++) idf[j] = 1.0 / (load[j + 1] - load[j]);
    /* itvms.regularise.cell_coefficients: cell j holds a + s d left of its breakpoint and
     * a2 + s2 d right of it (d in [0, 1) across the cell); bc = breakpoint position in the cell */
    double *bc = cf + 4 * (size_t)rows * n;
    for (unsigned i = 0; i < n; i++) bc[i] = INFINITY;
    for (unsigned r = 0; r < rows; r++) linear_pieces(k + (size_t)r * n, cf + 4 * (size_t)r * n, n);
    for (unsigned j = 0; j < nb; j++) {
        double x = grid_position(bp[j], n);
        long c = (long)ceil(x) - 1; /* cell with theta_c < p <= theta_c+1 */
        unsigned cm1 = (unsigned)((c - 1 + n) % n), c0 = (unsigned)((c + n) % n), c1 = (unsigned)((c + 1) % n);
        if (isfinite(bc[c0]) || isfinite(bc[cm1]) || isfinite(bc[c1])) {
            snprintf(err, errlen, "stiffness table: breakpoint %u at %g rad is within one grid cell of another "
                     "(need >= 2 samples per smooth segment)", j, bp[j]);
            free(cf);
            free(idf);
            return -1;
        }
        for (unsigned r = 0; r < rows; r++) breakpoint_pieces(k + (size_t)r * n, cf + 4 * (size_t)r * n, n, c);
        bc[c0] = x - (double)c;
    }
    t->n = n;
    t->nb = nb;
    t->nl = nl > 1 ? nl : 0;
    t->angle = angle;
    t->k = k;
    t->bp = bp;
    t->load = load;
    t->coef = cf;
    t->inv_df = idf;
    t->inv_h = n / TABLE_TWO_PI;
    t->mesh_period = mesh_period;
    snprintf(t->hash, sizeof(t->hash), "%s", hash ? hash : "");
    return 0;
}

ITVMS_INTERNAL void table_free(Table *t) {
    free(t->ecoef);
    free(t->coef);
    free(t->inv_df);
    free(t->owned);
    memset(t, 0, sizeof(*t));
}

#define SNAP 1e-14 /* itvms.table._SNAP */

static unsigned cell_index(double fl, unsigned n) {
    double j = fmod(fl, (double)n);
    if (j < 0.0) j += n;
    unsigned i = (unsigned)j;
    return i < n ? i : 0;
}

/* row r of the natural evaluation at x = theta n / (2 pi) */
static double row_eval(const Table *t, unsigned r, double x) {
    unsigned n = t->n;
    double fl = floor(x), d = x - fl;
    unsigned j = cell_index(fl, n);
    const double *cf = t->coef + 4 * (size_t)r * n, *bc = t->coef + 4 * (size_t)(t->nl ? t->nl : 1) * n;
    double b = bc[j];
    if (b < 2.0 && d >= b - (fabs(x) + n) * SNAP) return cf[2 * n + j] + cf[3 * n + j] * d;
    return cf[j] + cf[n + j] * d;
}

/* row r held on the segment [lo, hi): see table_eval_segment */
static double row_eval_segment(const Table *t, unsigned r, double theta, double lo, double hi) {
    if (!isfinite(lo) || !isfinite(hi)) return row_eval(t, r, theta * t->inv_h);
    unsigned n = t->n;
    const double *cf = t->coef + 4 * (size_t)r * n;
    double x = theta * t->inv_h, fl = floor(x);
    double chi = ceil(grid_position(hi, n)) - 1.0, clo = ceil(grid_position(lo, n)) - 1.0;
    if (theta >= hi || fl >= chi) { /* cell of the upper breakpoint: its left branch, extended */
        unsigned j = cell_index(chi, n);
        return cf[j] + cf[n + j] * (x - chi);
    }
    if (theta < lo || fl <= clo) { /* cell of the lower breakpoint: its right branch, extended */
        unsigned j = cell_index(clo, n);
        return cf[2 * n + j] + cf[3 * n + j] * (x - clo);
    }
    return row_eval(t, r, x); /* a cell without breakpoint */
}

/* load row i and weight w of the force F (itvms.table scalar path: clamped outside the axis) */
static unsigned load_row(const Table *t, double F, double *w) {
    unsigned nl = t->nl;
    if (F >= t->load[nl - 1]) {
        *w = 1.0;
        return nl - 2;
    }
    if (F > t->load[0]) {
        unsigned lo = 0, hi = nl; /* bisect_right: first index with load > F */
        while (lo < hi) {
            unsigned mid = (lo + hi) / 2;
            if (F < t->load[mid]) hi = mid;
            else lo = mid + 1;
        }
        unsigned i = lo - 1;
        *w = (F - t->load[i]) * t->inv_df[i];
        return i;
    }
    *w = 0.0;
    return 0;
}

ITVMS_INTERNAL double table_eval(const Table *t, double theta, double F) {
    double x = theta * t->inv_h;
    if (!t->nl) return row_eval(t, 0, x);
    double w;
    unsigned i = load_row(t, F, &w);
    double v0 = row_eval(t, i, x);
    return v0 + w * (row_eval(t, i + 1, x) - v0);
}

ITVMS_INTERNAL double table_eval_segment(const Table *t, double theta, double lo, double hi, double F) {
    if (!t->nl) return row_eval_segment(t, 0, theta, lo, hi);
    double w;
    unsigned i = load_row(t, F, &w);
    double v0 = row_eval_segment(t, i, theta, lo, hi);
    return v0 + w * (row_eval_segment(t, i + 1, theta, lo, hi) - v0);
}

ITVMS_INTERNAL int table_set_excitation(Table *t, const double *e, char *err, size_t errlen) {
    unsigned n = t->n, rows = t->nl ? t->nl : 1;
    for (size_t i = 0; i < (size_t)rows * n; i++) {
        if (!isfinite(e[i])) {
            snprintf(err, errlen, "stiffness table: excitation e[%lu] must be finite (m); got %g", (unsigned long)i, e[i]);
            return -1;
        }
    }
    double *cf = malloc(4 * (size_t)rows * n * sizeof(double));
    if (!cf) {
        snprintf(err, errlen, "stiffness table: out of memory");
        return -1;
    }
    /* the pieces of table_init (itvms.regularise.cell_coefficients) on the breakpoints of k */
    for (unsigned r = 0; r < rows; r++) {
        const double *er = e + (size_t)r * n;
        double *cr = cf + 4 * (size_t)r * n;
        linear_pieces(er, cr, n);
        for (unsigned j = 0; j < t->nb; j++) breakpoint_pieces(er, cr, n, (long)ceil(grid_position(t->bp[j], n)) - 1);
    }
    free(t->ecoef);
    t->e = e;
    t->ecoef = cf;
    return 0;
}

/* row r of the excitation and its slope d/dx (per cell), natural evaluation (row_eval) */
static double e_row(const Table *t, unsigned r, double x, double *slope) {
    unsigned n = t->n;
    double fl = floor(x), d = x - fl;
    unsigned j = cell_index(fl, n);
    const double *cf = t->ecoef + 4 * (size_t)r * n, *bc = t->coef + 4 * (size_t)(t->nl ? t->nl : 1) * n;
    double b = bc[j];
    if (b < 2.0 && d >= b - (fabs(x) + n) * SNAP) {
        *slope = cf[3 * n + j];
        return cf[2 * n + j] + cf[3 * n + j] * d;
    }
    *slope = cf[n + j];
    return cf[j] + cf[n + j] * d;
}

/* row r of the excitation held on the segment [lo, hi) (row_eval_segment) and its slope per cell */
static double e_row_segment(const Table *t, unsigned r, double theta, double lo, double hi, double *slope) {
    if (!isfinite(lo) || !isfinite(hi)) return e_row(t, r, theta * t->inv_h, slope);
    unsigned n = t->n;
    const double *cf = t->ecoef + 4 * (size_t)r * n;
    double x = theta * t->inv_h, fl = floor(x);
    double chi = ceil(grid_position(hi, n)) - 1.0, clo = ceil(grid_position(lo, n)) - 1.0;
    if (theta >= hi || fl >= chi) {
        unsigned j = cell_index(chi, n);
        *slope = cf[n + j];
        return cf[j] + cf[n + j] * (x - chi);
    }
    if (theta < lo || fl <= clo) {
        unsigned j = cell_index(clo, n);
        *slope = cf[3 * n + j];
        return cf[2 * n + j] + cf[3 * n + j] * (x - clo);
    }
    return e_row(t, r, x, slope);
}

ITVMS_INTERNAL double table_excitation_segment(const Table *t, double theta, double lo, double hi, double F,
                                               double *slope) {
    if (!t->e) {
        *slope = 0.0;
        return 0.0;
    }
    double s0, s1, w;
    if (!t->nl) {
        double v = e_row_segment(t, 0, theta, lo, hi, &s0);
        *slope = s0 * t->inv_h;
        return v;
    }
    unsigned i = load_row(t, F, &w);
    double v0 = e_row_segment(t, i, theta, lo, hi, &s0);
    double v1 = e_row_segment(t, i + 1, theta, lo, hi, &s1);
    *slope = (s0 + w * (s1 - s0)) * t->inv_h;
    return v0 + w * (v1 - v0);
}

static uint32_t rd_u32(const unsigned char *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static uint64_t rd_u64(const unsigned char *p) {
    return (uint64_t)rd_u32(p) | ((uint64_t)rd_u32(p + 4) << 32);
}

static double rd_f64(const unsigned char *p) {
    uint64_t u = rd_u64(p);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

ITVMS_INTERNAL int table_load_file(Table *t, const char *path, char *err, size_t errlen) {
    memset(t, 0, sizeof(*t));
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errlen, "stiffness table file not found or not readable: %s", path);
        return -1;
    }
    unsigned char *buf = NULL;
    long size = -1;
    if (fseek(fp, 0, SEEK_END) == 0) size = ftell(fp);
    if (size < TABLE_HEADER_SIZE + 8 || size > (long)(TABLE_HEADER_SIZE + 8 + 8.0 * 4 * TABLE_MAX_POINTS)) {
        fclose(fp);
        snprintf(err, errlen, "stiffness table file %s is corrupt: size %ld bytes", path, size);
        return -1;
    }
    buf = malloc((size_t)size);
    int ok = buf && fseek(fp, 0, SEEK_SET) == 0 && fread(buf, 1, (size_t)size, fp) == (size_t)size;
    fclose(fp);
    if (!ok) {
        free(buf);
        snprintf(err, errlen, "stiffness table file %s could not be read", path);
        return -1;
    }
    const char *why = NULL;
    uint32_t version = rd_u32(buf + 8), n = rd_u32(buf + 12), nb = rd_u32(buf + 16), nl = rd_u32(buf + 20);
    size_t rows = nl > 1 ? nl : 1;
    size_t ne = version == TABLE_VERSION_E ? 2 : 1; /* k rows, plus as many e rows in version 2 */
    if (memcmp(buf, TABLE_MAGIC, 8) != 0) why = "bad magic (not an itvms stiffness table)";
    else if (version != 1 && version != TABLE_VERSION_E) why = "unsupported format version";
    else if (n > TABLE_MAX_POINTS || nb > TABLE_MAX_POINTS || nl > TABLE_MAX_LOADS ||
             (size_t)size != TABLE_HEADER_SIZE + 8 * ((1 + rows * ne) * (size_t)n + nb + nl) + 8)
        why = "size does not match header";
    else if (rd_u64(buf + size - 8) != table_fnv1a64(buf, (size_t)size - 8)) why = "checksum mismatch";
    if (why) {
        free(buf);
        snprintf(err, errlen, "stiffness table file %s is corrupt: %s", path, why);
        return -1;
    }
    double mesh_period = rd_f64(buf + 24);
    char hash[TABLE_HASH_LEN + 1];
    memcpy(hash, buf + 32, TABLE_HASH_LEN);
    hash[TABLE_HASH_LEN] = '\0';
    /* the file is little-endian; decode into an aligned array (angle, k rows, bp, loads) */
    size_t count = (1 + rows * ne) * (size_t)n + nb + nl;
    double *data = malloc((count ? count : 1) * sizeof(double));
    if (!data) {
        free(buf);
        snprintf(err, errlen, "stiffness table: out of memory");
        return -1;
    }
    for (size_t i = 0; i < count; i++) data[i] = rd_f64(buf + TABLE_HEADER_SIZE + 8 * i);
    free(buf);
    const double *kk = data + n, *bp = kk + rows * n, *ld = bp + nb;
    if (table_init(t, n, data, kk, nb, bp, nl, ld, mesh_period, hash, err, errlen) != 0) {
        free(data);
        return -1;
    }
    t->owned = data;
    if (ne == 2 && table_set_excitation(t, ld + nl, err, errlen) != 0) {
        table_free(t);
        return -1;
    }
    return 0;
}
