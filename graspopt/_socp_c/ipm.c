/* A small interior-point solver for the compact conic form of graspopt's SOCPs.
 *
 *     minimise  c'x   subject to   A x + s = b,   s in K = {0}^p x R+^l x Q^{q1} x ... x Q^{qN}
 *
 * rows ordered [zero | non-negative | second-order blocks], A in CSC (row indices need not be sorted).
 * Homogeneous self-dual embedding (so infeasibility and unboundedness come with certificates),
 * Nesterov-Todd scaling, Mehrotra predictor-corrector; the algorithm of ECOS (Domahidi, Chu, Boyd,
 * ECC 2013) and CVXOPT's conelp (Vandenberghe 2010), written for problems with tens to a few hundred
 * variables: the KKT matrix
 *
 *     [ 0   A_eq'   G'      ]      (+delta on the x block, -delta on the others: static regularisation,
 *     [ A_eq  0     0       ]       removed again by iterative refinement against the exact matrix)
 *     [ G     0   -W'W      ]
 *
 * is factored as L D L' with a fill pattern fixed at set-up: a minimum-degree elimination order
 * (cone rows first, then the variables they touch, then the equality rows, then free variables) is
 * simulated once and every update of the numeric factorisation is an indexed multiply-subtract.
 *
 * Python API (module graspopt._socp_c._ipm): Solver(n, indptr, indices, p, l, socdims, settings) and
 * Solver.solve(Avals, b, c, x, z, s) -> (status, iterations); Solver.solve_batch(...) loops in C with
 * the GIL released. All arrays are contiguous float64 (int64 for the pattern) through the buffer
 * protocol, so no NumPy headers are needed to build this file.
 *
 * Status codes: 0 solved, 1 primal infeasible, 2 dual infeasible (unbounded), 3 iteration limit,
 * 4 numerical trouble. z (length rows) are the multipliers in Clarabel's convention A'z + c = 0.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ST_SOLVED 0
#define ST_PINF 1
#define ST_DINF 2
#define ST_MAXIT 3
#define ST_NUMERR 4

typedef struct {
    /* sizes */
    int n, p, l, nsoc, mc, rows, nnz, N;
    int *socdim, *socstart; /* start of each block inside the cone rows (0..mc) */
    int degree;             /* l + nsoc */
    /* A pattern */
    int *acol, *arow, *acolptr;
    /* factor pattern (permuted indices) */
    int *perm, *iperm, *colptr, *rowidx, *sign;
    int nnzL;
    int *tgt;     /* update targets, flattened */
    int *tptr;    /* per column: first update */
    long ntgt;
    int *apos;    /* A entry -> value slot */
    int *socpos;  /* per SOC block, d*d slots (row-major, both triangles point to the same slot) */
    int *socoff;  /* offset of each block in socpos */
    /* settings */
    double feastol, abstol, reltol, delta, eps_dyn;
    int maxit, nref, verbose;
    long nrefs;
    /* work (sized at set-up) */
    double *vals, *vals0, *work, *dinv, *tmp2, *rhs2, *sol2, *wnn;
    double *x, *y, *z, *s, *dx, *dy, *dz, *ds, *x1, *y1, *z1;
    double *lam, *W2, *wbar, *eta, *rhs, *sol, *res, *tmp, *dsa, *dza, *dsc;
    double *rx, *ry, *rz, *h, *beq, *cv, *t1, *t2, *t3;
    double *Av; /* current A values */
} IPM;

/* ------------------------------------------------------------------ set-up */

static int order_and_pattern(IPM *w, const char *touched) {
    int N = w->N, n = w->n, p = w->p;
    unsigned char *adj = calloc((size_t)N * N, 1);
    int *deg = calloc(N, sizeof(int)), *group = malloc(N * sizeof(int)), *done = calloc(N, sizeof(int));
    int *nb = malloc(N * sizeof(int));
    int *colcount = calloc(N + 1, sizeof(int));
    int **cols = calloc(N, sizeof(int *));
    int *pos = NULL, rc = -1; /* every exit goes through `out`, which frees the scratch */
    if (!adj || !deg || !group || !done || !nb || !colcount || !cols) goto out;
    for (int k = 0; k < w->nnz; k++) {
        int a = w->acol[k], b = n + w->arow[k];
        adj[(size_t)a * N + b] = adj[(size_t)b * N + a] = 1;
    }
    for (int q = 0; q < w->nsoc; q++) {
        int b0 = n + p + w->l + w->socstart[q] - w->l, d = w->socdim[q];
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++)
                if (i != j) adj[(size_t)(b0 + i) * N + b0 + j] = 1;
    }
    for (int i = 0; i < N; i++) {
        adj[(size_t)i * N + i] = 0;
        for (int j = 0; j < N; j++) deg[i] += adj[(size_t)i * N + j];
        if (i >= n + p) group[i] = 0;
        else if (i < n && touched[i]) group[i] = 1;
        else if (i >= n) group[i] = 2;
        else group[i] = 3;
    }
    for (int k = 0; k < N; k++) {
        int best = -1;
        for (int i = 0; i < N; i++) {
            if (done[i]) continue;
            if (best < 0 || group[i] < group[best] || (group[i] == group[best] && deg[i] < deg[best])) best = i;
        }
        int v = best, cnt = 0;
        w->perm[k] = v;
        w->iperm[v] = k;
        done[v] = 1;
        for (int j = 0; j < N; j++)
            if (!done[j] && adj[(size_t)v * N + j]) nb[cnt++] = j;
        cols[k] = malloc((cnt > 0 ? cnt : 1) * sizeof(int));
        if (!cols[k]) goto out;
        memcpy(cols[k], nb, cnt * sizeof(int)); /* original node ids for now */
        colcount[k] = cnt;
        for (int a = 0; a < cnt; a++) { /* clique of the neighbours, v leaves the graph */
            int i = nb[a];
            adj[(size_t)i * N + v] = 0;
            deg[i]--;
            for (int b2 = 0; b2 < cnt; b2++) {
                int j = nb[b2];
                if (i != j && !adj[(size_t)i * N + j]) {
                    adj[(size_t)i * N + j] = 1;
                    deg[i]++;
                }
            }
        }
    }
    /* columns in permuted indices, sorted */
    w->colptr = malloc((N + 1) * sizeof(int));
    if (!w->colptr) goto out;
    w->colptr[0] = 0;
    for (int k = 0; k < N; k++) w->colptr[k + 1] = w->colptr[k] + colcount[k];
    w->nnzL = w->colptr[N];
    w->rowidx = malloc((w->nnzL > 0 ? w->nnzL : 1) * sizeof(int));
    if (!w->rowidx) goto out;
    for (int k = 0; k < N; k++) {
        int *c = cols[k], cnt = colcount[k];
        for (int a = 0; a < cnt; a++) c[a] = w->iperm[c[a]];
        for (int a = 1; a < cnt; a++) { /* insertion sort: columns are short */
            int v = c[a], b2 = a - 1;
            while (b2 >= 0 && c[b2] > v) {
                c[b2 + 1] = c[b2];
                b2--;
            }
            c[b2 + 1] = v;
        }
        memcpy(w->rowidx + w->colptr[k], c, cnt * sizeof(int));
    }
    /* slot lookup: pos[k*N + i] = slot of L(i, k) in vals (diagonal k -> k) */
    pos = malloc((size_t)N * N * sizeof(int));
    if (!pos) goto out;
    for (size_t t = 0; t < (size_t)N * N; t++) pos[t] = -1;
    for (int k = 0; k < N; k++) {
        pos[(size_t)k * N + k] = k;
        for (int q = w->colptr[k]; q < w->colptr[k + 1]; q++) pos[(size_t)k * N + w->rowidx[q]] = N + q;
    }
    long ntgt = 0;
    for (int k = 0; k < N; k++) ntgt += (long)colcount[k] * (colcount[k] + 1) / 2;
    w->ntgt = ntgt;
    w->tgt = malloc((ntgt > 0 ? ntgt : 1) * sizeof(int));
    w->tptr = malloc((N + 1) * sizeof(int));
    if (!w->tgt || !w->tptr) goto out;
    long t = 0;
    for (int k = 0; k < N; k++) {
        w->tptr[k] = (int)t;
        for (int a = w->colptr[k]; a < w->colptr[k + 1]; a++) {
            for (int b2 = a; b2 < w->colptr[k + 1]; b2++) {
                int i = w->rowidx[a], j = w->rowidx[b2]; /* i <= j */
                w->tgt[t++] = pos[(size_t)i * N + j];
            }
        }
    }
    w->tptr[N] = (int)t;
#define SLOT(u, v) (w->iperm[u] < w->iperm[v] ? pos[(size_t)w->iperm[u] * N + w->iperm[v]] : pos[(size_t)w->iperm[v] * N + w->iperm[u]])
    for (int k = 0; k < w->nnz; k++) w->apos[k] = SLOT(w->acol[k], n + w->arow[k]);
    int off = 0;
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = n + p + w->socstart[q];
        w->socoff[q] = off;
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++) w->socpos[off + i * d + j] = SLOT(b0 + i, b0 + j);
        off += d * d;
    }
#undef SLOT
    for (int k = 0; k < N; k++) w->sign[k] = w->perm[k] < n ? 1 : -1;
    rc = 0;
    for (long q = 0; q < ntgt; q++)
        if (w->tgt[q] < 0) rc = -2; /* a bug: the elimination graph must be closed */
out:
    if (cols)
        for (int k = 0; k < N; k++) free(cols[k]);
    free(cols);
    free(pos);
    free(adj);
    free(deg);
    free(group);
    free(done);
    free(nb);
    free(colcount);
    return rc;
}

static void ipm_free(IPM *w) {
    if (!w) return;
    void *ptrs[] = {w->socdim, w->socstart, w->acol, w->acolptr,  w->arow,   w->perm,   w->iperm,  w->colptr, w->rowidx,
                    w->sign,   w->tgt,      w->apos,  w->socpos, w->socoff, w->work, w->tptr};
    for (size_t i = 0; i < sizeof(ptrs) / sizeof(ptrs[0]); i++) free(ptrs[i]);
    memset(w, 0, sizeof(*w));
}

static int ipm_setup(IPM *w, int n, const long long *indptr, const long long *indices, int p, int l, int nsoc,
                     const long long *socdims) {
    memset(w, 0, sizeof(*w));
    w->n = n;
    w->p = p;
    w->l = l;
    w->nsoc = nsoc;
    w->nnz = (int)indptr[n];
    w->socdim = malloc((nsoc + 1) * sizeof(int));
    w->socstart = malloc((nsoc + 1) * sizeof(int));
    w->socoff = malloc((nsoc + 1) * sizeof(int));
    if (!w->socdim || !w->socstart || !w->socoff) return -1; /* the caller frees what was allocated */
    int mc = l, soctot = 0;
    for (int q = 0; q < nsoc; q++) {
        w->socdim[q] = (int)socdims[q];
        w->socstart[q] = mc;
        mc += (int)socdims[q];
        soctot += (int)(socdims[q] * socdims[q]);
    }
    w->mc = mc;
    w->rows = p + mc;
    w->N = n + w->rows;
    w->degree = l + nsoc;
    w->acol = malloc((w->nnz + 1) * sizeof(int));
    w->acolptr = malloc((n + 1) * sizeof(int));
    w->arow = malloc((w->nnz + 1) * sizeof(int));
    w->apos = malloc((w->nnz + 1) * sizeof(int));
    w->socpos = malloc((soctot + 1) * sizeof(int));
    w->perm = malloc(w->N * sizeof(int));
    w->iperm = malloc(w->N * sizeof(int));
    w->sign = malloc(w->N * sizeof(int));
    char *touched = calloc(n + 1, 1);
    if (!w->acol || !w->acolptr || !w->arow || !w->apos || !w->socpos || !w->perm || !w->iperm || !w->sign || !touched) {
        free(touched);
        return -1;
    }
    for (int j = 0; j <= n; j++) w->acolptr[j] = (int)indptr[j];
    for (int j = 0; j < n; j++)
        for (long long k = indptr[j]; k < indptr[j + 1]; k++) {
            w->acol[k] = j;
            w->arow[k] = (int)indices[k];
            if (indices[k] < 0 || indices[k] >= w->rows) {
                free(touched);
                return -3;
            }
            if (indices[k] >= p) touched[j] = 1;
        }
    int rc = order_and_pattern(w, touched);
    free(touched);
    if (rc) return rc;
    int N = w->N, R = w->rows;
    size_t nwork = 2 * (size_t)(N + w->nnzL) + 9 * (size_t)N + (size_t)w->l + 1 + 5 * (size_t)n + 5 * (size_t)p + 17 * (size_t)w->mc +
                   (size_t)soctot + (size_t)w->l + (size_t)nsoc + 1 + (size_t)w->nnz;
    (void)R;
    w->work = calloc(nwork + 64, sizeof(double));
    if (!w->work) return -1;
    double *q = w->work;
#define TAKE(ptr, cnt) \
    do {               \
        ptr = q;       \
        q += (cnt);    \
    } while (0)
    TAKE(w->vals, N + w->nnzL);
    TAKE(w->vals0, N + w->nnzL);
    TAKE(w->rhs, N);
    TAKE(w->sol, N);
    TAKE(w->res, N);
    TAKE(w->tmp, N);
    TAKE(w->dinv, N);
    TAKE(w->wnn, w->l + 1);
    TAKE(w->tmp2, 2 * N);
    TAKE(w->rhs2, N);
    TAKE(w->sol2, N);
    TAKE(w->x, n);
    TAKE(w->y, p);
    TAKE(w->z, w->mc);
    TAKE(w->s, w->mc);
    TAKE(w->dx, n);
    TAKE(w->dy, p);
    TAKE(w->dz, w->mc);
    TAKE(w->ds, w->mc);
    TAKE(w->x1, n);
    TAKE(w->y1, p);
    TAKE(w->z1, w->mc);
    TAKE(w->lam, w->mc);
    TAKE(w->dsa, w->mc);
    TAKE(w->dza, w->mc);
    TAKE(w->dsc, w->mc);
    TAKE(w->W2, soctot + w->l);
    TAKE(w->wbar, w->mc);
    TAKE(w->eta, nsoc + 1);
    TAKE(w->Av, w->nnz);
    TAKE(w->cv, n);
    TAKE(w->rx, n);
    TAKE(w->ry, p);
    TAKE(w->rz, w->mc);
    TAKE(w->h, w->mc);
    TAKE(w->beq, p);
    TAKE(w->t1, w->mc);
    TAKE(w->t2, w->mc);
    TAKE(w->t3, w->mc);
#undef TAKE
    w->feastol = 1e-8;
    w->abstol = 1e-8;
    w->reltol = 1e-8;
    w->delta = 1e-9;
    w->eps_dyn = 1e-13;
    w->maxit = 60;
    w->nref = 3;
    return 0;
}

/* ------------------------------------------------------------------ linear algebra */

/* The parts of K that do not change within a solve: A entries, +delta on the x block, -delta on the
 * others (into vals0, once per solve). */
static void kkt_fill_const(IPM *w) {
    int N = w->N, n = w->n;
    double *v = w->vals0;
    memset(v, 0, (N + w->nnzL) * sizeof(double));
    for (int k = 0; k < w->nnz; k++) v[w->apos[k]] += w->Av[k];
    for (int i = 0; i < n; i++) v[w->iperm[i]] += w->delta;
    for (int i = n; i < N; i++) v[w->iperm[i]] -= w->delta;
}

/* K values: the constant part and -W'W on the cone block. */
static void kkt_fill(IPM *w) {
    int n = w->n, p = w->p;
    double *v = w->vals;
    memcpy(v, w->vals0, (w->N + w->nnzL) * sizeof(double));
    for (int i = 0; i < w->l; i++) v[w->iperm[n + p + i]] -= w->W2[i];
    const double *W2 = w->W2 + w->l;
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], off = w->socoff[q];
        int b0 = n + p + w->socstart[q];
        for (int i = 0; i < d; i++) {
            v[w->iperm[b0 + i]] -= W2[off + i * d + i];
            for (int j = i + 1; j < d; j++) v[w->socpos[off + i * d + j]] -= W2[off + i * d + j];
        }
    }
}

static int ldl_factor(IPM *w) {
    int N = w->N;
    double *v = w->vals, *L = w->vals + N, *wk = w->tmp;
    const int *tg = w->tgt;
    for (int k = 0; k < N; k++) {
        double dk = v[k];
        if (w->sign[k] * dk <= w->eps_dyn) dk = w->sign[k] * w->delta;
        if (!isfinite(dk)) return -1;
        v[k] = dk;
        double inv = 1.0 / dk;
        w->dinv[k] = inv;
        int p0 = w->colptr[k], p1 = w->colptr[k + 1], cnt = p1 - p0;
        double *Lk = L + p0;
        for (int a = 0; a < cnt; a++) {
            double wa = Lk[a];
            wk[a] = wa;
            Lk[a] = wa * inv;
        }
        /* the Schur update of this column: entry (a, b >= a) of the clique, one index load per update */
        const int *t = tg + w->tptr[k];
        for (int a = 0; a < cnt; a++) {
            double wa = wk[a];
            const double *Lb = Lk + a;
            int len = cnt - a;
            for (int j = 0; j < len; j++) v[t[j]] -= wa * Lb[j];
            t += len;
        }
    }
    return 0;
}

/* L D L' x = b: column-oriented forward substitution (scatter), row-oriented backward (gather) */
static void ldl_solve(const IPM *w, const double *b, double *xo) {
    int N = w->N;
    const double *L = w->vals + N;
    const int *ri = w->rowidx, *cp = w->colptr, *perm = w->perm;
    double *y = w->tmp;
    for (int k = 0; k < N; k++) y[k] = b[perm[k]];
    for (int k = 0; k < N; k++) {
        double yk = y[k];
        for (int q = cp[k], q1 = cp[k + 1]; q < q1; q++) y[ri[q]] -= L[q] * yk;
    }
    for (int k = 0; k < N; k++) y[k] *= w->dinv[k];
    for (int k = N - 1; k >= 0; k--) {
        double acc = y[k];
        for (int q = cp[k], q1 = cp[k + 1]; q < q1; q++) acc -= L[q] * y[ri[q]];
        y[k] = acc;
        xo[perm[k]] = acc;
    }
}

/* two right-hand sides at once (one pass over the factor) */
static void ldl_solve2(const IPM *w, const double *b1, const double *b2, double *x1, double *x2) {
    int N = w->N;
    const double *L = w->vals + N;
    const int *ri = w->rowidx, *cp = w->colptr, *perm = w->perm;
    double *y = w->tmp2;
    for (int k = 0; k < N; k++) {
        y[2 * k] = b1[perm[k]];
        y[2 * k + 1] = b2[perm[k]];
    }
    for (int k = 0; k < N; k++) {
        double y0 = y[2 * k], y1 = y[2 * k + 1];
        for (int q = cp[k], q1 = cp[k + 1]; q < q1; q++) {
            int i = 2 * ri[q];
            y[i] -= L[q] * y0;
            y[i + 1] -= L[q] * y1;
        }
    }
    for (int k = 0; k < N; k++) {
        y[2 * k] *= w->dinv[k];
        y[2 * k + 1] *= w->dinv[k];
    }
    for (int k = N - 1; k >= 0; k--) {
        double a0 = y[2 * k], a1 = y[2 * k + 1];
        for (int q = cp[k], q1 = cp[k + 1]; q < q1; q++) {
            int i = 2 * ri[q];
            a0 -= L[q] * y[i];
            a1 -= L[q] * y[i + 1];
        }
        y[2 * k] = a0;
        y[2 * k + 1] = a1;
        x1[perm[k]] = a0;
        x2[perm[k]] = a1;
    }
}

/* out = K v with the exact (unregularised) K */
static void kkt_mul(const IPM *w, const double *v, double *out) {
    int n = w->n, p = w->p, N = w->N;
    memset(out, 0, N * sizeof(double));
    for (int k = 0; k < w->nnz; k++) {
        int c = w->acol[k], r = n + w->arow[k];
        double a = w->Av[k];
        out[c] += a * v[r];
        out[r] += a * v[c];
    }
    const double *zv = v + n + p;
    double *zo = out + n + p;
    for (int i = 0; i < w->l; i++) zo[i] -= w->W2[i] * zv[i];
    const double *W2 = w->W2 + w->l;
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], off = w->socoff[q], b0 = w->socstart[q];
        for (int i = 0; i < d; i++) {
            double acc = 0;
            for (int j = 0; j < d; j++) acc += W2[off + i * d + j] * zv[b0 + j];
            zo[b0 + i] -= acc;
        }
    }
}

static double norm_inf(const double *v, int n) {
    double m = 0;
    for (int i = 0; i < n; i++) {
        double a = fabs(v[i]);
        if (a > m) m = a;
    }
    return m;
}

/* solve K sol = rhs with iterative refinement; rhs, sol length N */
static void kkt_solve(IPM *w, const double *rhs, double *sol) {
    int N = w->N;
    ldl_solve(w, rhs, sol);
    if (w->nref <= 0) return;
    double bn = norm_inf(rhs, N), e0 = INFINITY;
    for (int it = 0; it <= w->nref; it++) {
        kkt_mul(w, sol, w->res);
        for (int i = 0; i < N; i++) w->res[i] = rhs[i] - w->res[i];
        double e = norm_inf(w->res, N);
        if (e <= 1e-11 * (1.0 + bn) || e > 0.5 * e0 || it == w->nref) break; /* good enough, or stalled */
        e0 = e;
        ldl_solve(w, w->res, w->res);
        for (int i = 0; i < N; i++) sol[i] += w->res[i];
        w->nrefs++;
    }
}

static void kkt_solve2(IPM *w, const double *r1, const double *r2, double *s1, double *s2) {
    if (w->nref > 0) {
        kkt_solve(w, r1, s1);
        kkt_solve(w, r2, s2);
    } else
        ldl_solve2(w, r1, r2, s1, s2);
}

/* ------------------------------------------------------------------ cones */

/* NT scaling at (s, z): W2 blocks, wbar, eta, and lam = W z. Returns -1 if a point left the cone. */
static int nt_scaling(IPM *w) {
    const double *s = w->s, *z = w->z;
    for (int i = 0; i < w->l; i++) {
        if (!(s[i] > 0 && z[i] > 0)) return -1;
        w->W2[i] = s[i] / z[i];
        w->wnn[i] = sqrt(w->W2[i]);
        w->lam[i] = sqrt(s[i] * z[i]);
    }
    double *W2 = w->W2 + w->l;
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = w->socstart[q], off = w->socoff[q];
        const double *sq = s + b0, *zq = z + b0;
        double *wb = w->wbar + b0, *lm = w->lam + b0;
        double sr = sq[0] * sq[0], zr = zq[0] * zq[0];
        for (int i = 1; i < d; i++) {
            sr -= sq[i] * sq[i];
            zr -= zq[i] * zq[i];
        }
        if (!(sq[0] > 0 && zq[0] > 0 && sr > 0 && zr > 0)) return -1;
        double srs = sqrt(sr), zrs = sqrt(zr), is = 1.0 / srs, iz = 1.0 / zrs;
        double dot = sq[0] * zq[0];
        for (int i = 1; i < d; i++) dot += sq[i] * zq[i];
        dot *= is * iz;
        double ig = 0.5 / sqrt(0.5 * (1.0 + dot)); /* 1 / (2 g) */
        wb[0] = (sq[0] * is + zq[0] * iz) * ig;
        for (int i = 1; i < d; i++) wb[i] = (sq[i] * is - zq[i] * iz) * ig;
        double e2 = srs * iz, eta = sqrt(e2);
        w->eta[q] = eta;
        double *Wq = W2 + off;
        for (int i = 0; i < d; i++) {
            double ti = 2 * e2 * wb[i];
            Wq[i * d + i] = ti * wb[i] + (i == 0 ? -e2 : e2);
            for (int j = i + 1; j < d; j++) Wq[i * d + j] = Wq[j * d + i] = ti * wb[j];
        }
        /* lam = W z = eta * Wbar z */
        double w1z1 = 0;
        for (int i = 1; i < d; i++) w1z1 += wb[i] * zq[i];
        lm[0] = eta * (wb[0] * zq[0] + w1z1);
        double cf = zq[0] + w1z1 / (1 + wb[0]);
        for (int i = 1; i < d; i++) lm[i] = eta * (zq[i] + cf * wb[i]);
    }
    return 0;
}

/* out = W v (cone rows) */
static void scale_W(const IPM *w, const double *v, double *out) {
    for (int i = 0; i < w->l; i++) out[i] = w->wnn[i] * v[i];
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = w->socstart[q];
        const double *wb = w->wbar + b0, *vq = v + b0;
        double *o = out + b0, eta = w->eta[q];
        double w1v1 = 0;
        for (int i = 1; i < d; i++) w1v1 += wb[i] * vq[i];
        double o0 = eta * (wb[0] * vq[0] + w1v1);
        double cf = vq[0] + w1v1 / (1 + wb[0]);
        for (int i = 1; i < d; i++) o[i] = eta * (vq[i] + cf * wb[i]);
        o[0] = o0;
    }
}


/* out = W' v = W v (W symmetric) */
#define scale_WT scale_W

/* Jordan product out = u o v */
static void jprod(const IPM *w, const double *u, const double *v, double *out) {
    for (int i = 0; i < w->l; i++) out[i] = u[i] * v[i];
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = w->socstart[q];
        const double *uq = u + b0, *vq = v + b0;
        double *o = out + b0;
        double dot = 0;
        for (int i = 0; i < d; i++) dot += uq[i] * vq[i];
        for (int i = 1; i < d; i++) o[i] = uq[0] * vq[i] + vq[0] * uq[i];
        o[0] = dot;
    }
}

/* Jordan division out = lam \ v (lam o out = v) */
static void jdiv(const IPM *w, const double *lam, const double *v, double *out) {
    for (int i = 0; i < w->l; i++) out[i] = v[i] / lam[i];
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = w->socstart[q];
        const double *lq = lam + b0, *vq = v + b0;
        double *o = out + b0;
        double rho = lq[0] * lq[0], l1v1 = 0;
        for (int i = 1; i < d; i++) {
            rho -= lq[i] * lq[i];
            l1v1 += lq[i] * vq[i];
        }
        double o0 = (lq[0] * vq[0] - l1v1) / rho;
        for (int i = 1; i < d; i++) o[i] = (vq[i] - o0 * lq[i]) / lq[0];
        o[0] = o0;
    }
}

/* largest alpha with u + alpha d in the cone (u interior); capped at amax */
static double cone_step(const IPM *w, const double *u, const double *d, double amax) {
    double a = amax;
    for (int i = 0; i < w->l; i++)
        if (d[i] < 0) {
            double t = -u[i] / d[i];
            if (t < a) a = t;
        }
    for (int q = 0; q < w->nsoc; q++) {
        int dim = w->socdim[q], b0 = w->socstart[q];
        const double *uq = u + b0, *dq = d + b0;
        double A = dq[0] * dq[0], B = uq[0] * dq[0], C = uq[0] * uq[0];
        for (int i = 1; i < dim; i++) {
            A -= dq[i] * dq[i];
            B -= uq[i] * dq[i];
            C -= uq[i] * uq[i];
        }
        if (C < 0) C = 0;
        double disc = B * B - A * C;
        if ((A >= 0 && B >= 0) || (A > 0 && disc < 0)) continue;
        double den = sqrt(disc > 0 ? disc : 0) - B;
        double t = den > 0 ? C / den : 0;
        if (t < a) a = t;
    }
    return a;
}

/* s + alpha e interior shift for initialisation */
static void shift_into_cone(const IPM *w, double *v) {
    double ap = -INFINITY;
    for (int i = 0; i < w->l; i++)
        if (-v[i] > ap) ap = -v[i];
    for (int q = 0; q < w->nsoc; q++) {
        int d = w->socdim[q], b0 = w->socstart[q];
        double nr = 0;
        for (int i = 1; i < d; i++) nr += v[b0 + i] * v[b0 + i];
        nr = sqrt(nr) - v[b0];
        if (nr > ap) ap = nr;
    }
    if (ap >= -1e-8) {
        double sh = 1.0 + ap;
        for (int i = 0; i < w->l; i++) v[i] += sh;
        for (int q = 0; q < w->nsoc; q++) v[w->socstart[q]] += sh;
    }
}

/* ------------------------------------------------------------------ the method */

/* four partial sums: no single add chain (the vectors have tens to hundreds of entries) */
static double dot(const double *a, const double *b, int n) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; i++) s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

static double nrm2(const double *a, int n) { return sqrt(dot(a, a, n)); }

/* rx = A_eq' y + G' z (the x part), ry = -A_eq x, rz = -G x (no tau terms); y|z and ry|rz are contiguous
 * in the work array, so one pass over the columns of A without a branch */
static void residual_parts(const IPM *w, double *rx, double *ry, double *rz) {
    int n = w->n, p = w->p;
    (void)rz;
    memset(ry, 0, (p + w->mc) * sizeof(double));
    const double *yz = w->y, *Av = w->Av, *x = w->x;
    const int *ar = w->arow, *cp = w->acolptr;
    for (int c = 0; c < n; c++) {
        double acc = 0, xc = x[c];
        for (int k = cp[c], k1 = cp[c + 1]; k < k1; k++) {
            double a = Av[k];
            int r = ar[k];
            acc += a * yz[r];
            ry[r] -= a * xc;
        }
        rx[c] = acc;
    }
}

/* The Newton system for right-hand sides d (see the derivation in the module notes):
 * K [dx; dy; dz] = [-dxr; dyr; dzr - W'(lam \ dsr)] + dtau [-c; b; h], plus dtau from the tau row.
 * newton_rhs writes the first right-hand side into r (and lam \ dsr into w->dsc); newton_finish
 * takes its solution and completes the direction. */
static void newton_rhs(IPM *w, const double *dxr, const double *dyr, const double *dzr, const double *dsr, double *r) {
    int n = w->n, p = w->p, mc = w->mc;
    jdiv(w, w->lam, dsr, w->dsc); /* lam \ ds */
    scale_WT(w, w->dsc, w->dsa);  /* W'(lam \ ds) (dsa as scratch) */
    for (int i = 0; i < n; i++) r[i] = -dxr[i];
    for (int i = 0; i < p; i++) r[n + i] = dyr[i];
    for (int i = 0; i < mc; i++) r[n + p + i] = dzr[i] - w->dsa[i];
}

static void newton_finish(IPM *w, const double *so, double dtr, double dkr, double tau, double kap, double den,
                          double *dtau_out, double *dkap_out) {
    int n = w->n, p = w->p, mc = w->mc;
    const double *x2 = so, *y2 = so + n, *z2 = so + n + p;
    double num = -dtr + dkr / tau + dot(w->cv, x2, n) + dot(w->beq, y2, p) + dot(w->h, z2, mc);
    double dtau = num / den;
    for (int i = 0; i < n; i++) w->dx[i] = x2[i] + dtau * w->x1[i];
    for (int i = 0; i < p; i++) w->dy[i] = y2[i] + dtau * w->y1[i];
    for (int i = 0; i < mc; i++) w->dz[i] = z2[i] + dtau * w->z1[i];
    /* ds = W'(lam \ ds - W dz) */
    scale_W(w, w->dz, w->dza);
    for (int i = 0; i < mc; i++) w->dsc[i] -= w->dza[i];
    scale_WT(w, w->dsc, w->ds);
    *dtau_out = dtau;
    *dkap_out = (dkr - kap * dtau) / tau;
}

static void newton(IPM *w, const double *dxr, const double *dyr, const double *dzr, double dtr, const double *dsr,
                   double dkr, double tau, double kap, double den, double *dtau_out, double *dkap_out) {
    newton_rhs(w, dxr, dyr, dzr, dsr, w->rhs);
    kkt_solve(w, w->rhs, w->sol);
    newton_finish(w, w->sol, dtr, dkr, tau, kap, den, dtau_out, dkap_out);
}

static int ipm_solve(IPM *w, const double *Av, const double *b, const double *c, double *xo, double *zo, double *so,
                     int *iters) {
    int n = w->n, p = w->p, mc = w->mc, N = w->N;
    memcpy(w->Av, Av, w->nnz * sizeof(double));
    memcpy(w->beq, b, p * sizeof(double));
    memcpy(w->h, b + p, mc * sizeof(double));
    memcpy(w->cv, c, n * sizeof(double));
    kkt_fill_const(w);
    double *x = w->x, *y = w->y, *z = w->z, *s = w->s;
    /* initial point: W = I */
    for (int i = 0; i < w->l; i++) w->W2[i] = 1.0;
    {
        double *W2 = w->W2 + w->l;
        for (int q = 0; q < w->nsoc; q++) {
            int d = w->socdim[q], off = w->socoff[q];
            for (int i = 0; i < d; i++)
                for (int j = 0; j < d; j++) W2[off + i * d + j] = (i == j);
        }
    }
    kkt_fill(w);
    if (ldl_factor(w)) return ST_NUMERR;
    double *r = w->rhs, *sl = w->sol;
    memset(r, 0, n * sizeof(double));
    memcpy(r + n, w->beq, p * sizeof(double));
    memcpy(r + n + p, w->h, mc * sizeof(double));
    double *r2 = w->rhs2, *sl2 = w->sol2;
    for (int i = 0; i < n; i++) r2[i] = -c[i];
    memset(r2 + n, 0, (p + mc) * sizeof(double));
    kkt_solve2(w, r, r2, sl, sl2);
    memcpy(x, sl, n * sizeof(double));
    for (int i = 0; i < mc; i++) s[i] = -sl[n + p + i];
    shift_into_cone(w, s);
    memcpy(y, sl2 + n, p * sizeof(double));
    memcpy(z, sl2 + n + p, mc * sizeof(double));
    shift_into_cone(w, z);
    double tau = 1.0, kap = 1.0;
    double resx0 = fmax(1.0, nrm2(c, n)), resy0 = fmax(1.0, nrm2(w->beq, p)), resz0 = fmax(1.0, nrm2(w->h, mc));
    int status = ST_MAXIT, it;
    double D1 = (double)w->degree + 1.0;
    for (it = 0; it <= w->maxit; it++) {
        /* residuals (my sign convention: r = M [x;y;z;tau] - [0;0;s;kap]) */
        residual_parts(w, w->rx, w->ry, w->rz); /* rx = A'y + G'z, ry = -Ax, rz = -Gx */
        double hresx = nrm2(w->rx, n), hresy = nrm2(w->ry, p), hresz_sum = 0;
        for (int i = 0; i < mc; i++) hresz_sum += (w->rz[i] - s[i]) * (w->rz[i] - s[i]); /* -Gx - s */
        double hresz = sqrt(hresz_sum);
        double cx = dot(c, x, n), by = dot(w->beq, y, p), hz = dot(w->h, z, mc);
        for (int i = 0; i < n; i++) w->rx[i] += c[i] * tau;
        for (int i = 0; i < p; i++) w->ry[i] += w->beq[i] * tau;
        for (int i = 0; i < mc; i++) w->rz[i] += w->h[i] * tau - s[i];
        double rt = -cx - by - hz - kap;
        double sz = dot(s, z, mc);
        double mu = (sz + tau * kap) / D1;
        double pres = fmax(nrm2(w->ry, p) / resy0, nrm2(w->rz, mc) / resz0) / tau;
        double dres = nrm2(w->rx, n) / resx0 / tau;
        double pcost = cx / tau, dcost = -(by + hz) / tau;
        double gap = sz / (tau * tau);
        double relgap = INFINITY;
        if (pcost < 0) relgap = gap / -pcost;
        else if (dcost > 0) relgap = gap / dcost;
        if (pres < w->feastol && dres < w->feastol && (gap < w->abstol || relgap < w->reltol)) {
            status = ST_SOLVED;
            break;
        }
        if (by + hz < 0 && hresx / -(by + hz) < w->feastol) {
            status = ST_PINF;
            break;
        }
        if (cx < 0 && fmax(hresy / resy0, hresz / resz0) / -cx < w->feastol) {
            status = ST_DINF;
            break;
        }
        if (w->verbose)
            fprintf(stderr, "it %2d pcost %+.9e dcost %+.9e gap %.2e pres %.2e dres %.2e tau %.2e kap %.2e refs %ld\n", it,
                    pcost, dcost, gap, pres, dres, tau, kap, w->nrefs);
        if (it == w->maxit) break;
        if (nt_scaling(w)) {
            status = ST_NUMERR;
            break;
        }
        kkt_fill(w);
        if (ldl_factor(w)) {
            status = ST_NUMERR;
            break;
        }
        /* K [x1;y1;z1] = [-c; b; h] */
        for (int i = 0; i < n; i++) r[i] = -c[i];
        memcpy(r + n, w->beq, p * sizeof(double));
        memcpy(r + n + p, w->h, mc * sizeof(double));
        /* affine right-hand side (ds = -lam o lam, dkap = -kap tau), solved with the constant one;
         * x1|y1|z1 are contiguous, so the constant solution lands there directly */
        double *dsr = w->t1, *ll = w->t3;
        jprod(w, w->lam, w->lam, ll);
        for (int i = 0; i < mc; i++) dsr[i] = -ll[i];
        newton_rhs(w, w->rx, w->ry, w->rz, dsr, r2);
        kkt_solve2(w, r, r2, w->x1, sl2);
        double den = kap / tau - (dot(c, w->x1, n) + dot(w->beq, w->y1, p) + dot(w->h, w->z1, mc));
        double *lam = w->lam;
        double dtau, dkap;
        newton_finish(w, sl2, rt, -kap * tau, tau, kap, den, &dtau, &dkap);
        /* newton_finish leaves W dz in dza and W^-T ds = lam \ ds_r - W dz in dsc */
        const double *Wids = w->dsc, *Wdz = w->dza;
        double a = cone_step(w, lam, Wids, 1.0);
        a = cone_step(w, lam, Wdz, a);
        if (dtau < 0 && -tau / dtau < a) a = -tau / dtau;
        if (dkap < 0 && -kap / dkap < a) a = -kap / dkap;
        double sigma = (1 - a) * (1 - a) * (1 - a);
        if (sigma < 1e-4) sigma = 1e-4;
        if (sigma > 1) sigma = 1;
        /* combined: ds = -lam o lam - (W^-T ds_a) o (W dz_a) + sigma mu e */
        jprod(w, Wids, Wdz, dsr);
        for (int i = 0; i < mc; i++) dsr[i] = -ll[i] - dsr[i];
        for (int i = 0; i < w->l; i++) dsr[i] += sigma * mu;
        for (int q = 0; q < w->nsoc; q++) dsr[w->socstart[q]] += sigma * mu;
        double dkr = -kap * tau - dkap * dtau + sigma * mu;
        double f = 1 - sigma;
        for (int i = 0; i < n; i++) w->rx[i] *= f;
        for (int i = 0; i < p; i++) w->ry[i] *= f;
        for (int i = 0; i < mc; i++) w->rz[i] *= f;
        newton(w, w->rx, w->ry, w->rz, f * rt, dsr, dkr, tau, kap, den, &dtau, &dkap);
        a = cone_step(w, lam, Wids, 1.0 / 0.99);
        a = cone_step(w, lam, Wdz, a);
        if (dtau < 0 && -tau / dtau < a) a = -tau / dtau;
        if (dkap < 0 && -kap / dkap < a) a = -kap / dkap;
        a *= 0.99;
        if (a > 1) a = 1;
        if (!(a > 1e-10)) {
            status = ST_NUMERR;
            break;
        }
        for (int i = 0; i < n; i++) x[i] += a * w->dx[i];
        for (int i = 0; i < p; i++) y[i] += a * w->dy[i];
        for (int i = 0; i < mc; i++) {
            z[i] += a * w->dz[i];
            s[i] += a * w->ds[i];
        }
        tau += a * dtau;
        kap += a * dkap;
        if (!isfinite(tau) || !isfinite(kap)) {
            status = ST_NUMERR;
            break;
        }
    }
    (void)N;
    *iters = it;
    double sc = 1.0;
    if (status == ST_SOLVED) sc = 1.0 / tau;
    else if (status == ST_PINF) sc = 1.0 / -(dot(w->beq, y, p) + dot(w->h, z, mc));
    else if (status == ST_DINF) sc = 1.0 / -dot(c, x, n);
    for (int i = 0; i < n; i++) xo[i] = x[i] * sc;
    for (int i = 0; i < p; i++) zo[i] = y[i] * sc;
    for (int i = 0; i < mc; i++) {
        zo[p + i] = z[i] * sc;
        so[p + i] = s[i] * sc;
    }
    for (int i = 0; i < p; i++) so[i] = 0;
    return status;
}

/* ------------------------------------------------------------------ Python wrapper */

typedef struct {
    PyObject_HEAD IPM w;
    int ready;
} SolverObject;

static void Solver_dealloc(SolverObject *self) {
    if (self->ready) ipm_free(&self->w);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int get_buf(PyObject *o, Py_buffer *v, Py_ssize_t nbytes_min, int writable, const char *what) {
    if (PyObject_GetBuffer(o, v, PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0))) return -1;
    if (v->len < nbytes_min) {
        PyErr_Format(PyExc_ValueError, "%s: buffer has %zd bytes, need %zd", what, v->len, nbytes_min);
        PyBuffer_Release(v);
        return -1;
    }
    return 0;
}

static int Solver_init(SolverObject *self, PyObject *args, PyObject *kw) {
    static char *kwlist[] = {"n",      "indptr", "indices", "p",    "l",       "socdims", "feastol",
                             "abstol", "reltol", "maxit",   "delta", "refine", "verbose", NULL};
    int n, p, l, maxit = 60, nref = 3, verbose = 0;
    double feastol = 1e-8, abstol = 1e-8, reltol = 1e-8, delta = 1e-9;
    PyObject *oip, *oix, *osd;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iOOiiO|dddidii", kwlist, &n, &oip, &oix, &p, &l, &osd, &feastol,
                                     &abstol, &reltol, &maxit, &delta, &nref, &verbose))
        return -1;
    Py_buffer bip, bix, bsd;
    if (get_buf(oip, &bip, (Py_ssize_t)(n + 1) * 8, 0, "indptr")) return -1;
    long long nnz = ((long long *)bip.buf)[n];
    if (get_buf(oix, &bix, (Py_ssize_t)nnz * 8, 0, "indices")) {
        PyBuffer_Release(&bip);
        return -1;
    }
    if (get_buf(osd, &bsd, 0, 0, "socdims")) {
        PyBuffer_Release(&bip);
        PyBuffer_Release(&bix);
        return -1;
    }
    int nsoc = (int)(bsd.len / 8);
    if (self->ready) ipm_free(&self->w);
    self->ready = 0; /* until the new set-up succeeds: a failed re-initialisation leaves no solver */
    int rc = ipm_setup(&self->w, n, bip.buf, bix.buf, p, l, nsoc, bsd.buf);
    PyBuffer_Release(&bip);
    PyBuffer_Release(&bix);
    PyBuffer_Release(&bsd);
    if (rc) {
        ipm_free(&self->w);
        PyErr_Format(PyExc_ValueError, "ipm set-up failed (code %d)", rc);
        return -1;
    }
    self->w.feastol = feastol;
    self->w.abstol = abstol;
    self->w.reltol = reltol;
    self->w.maxit = maxit;
    self->w.delta = delta;
    self->w.nref = nref;
    self->w.verbose = verbose;
    self->ready = 1;
    return 0;
}

static PyObject *Solver_solve(SolverObject *self, PyObject *args) {
    if (!self->ready) {
        PyErr_SetString(PyExc_RuntimeError, "ipm Solver is not set up (its initialisation failed)");
        return NULL;
    }
    PyObject *oa, *ob, *oc, *ox, *oz, *os;
    if (!PyArg_ParseTuple(args, "OOOOOO", &oa, &ob, &oc, &ox, &oz, &os)) return NULL;
    IPM *w = &self->w;
    Py_buffer ba, bb, bc, bx, bz, bs;
    if (get_buf(oa, &ba, (Py_ssize_t)w->nnz * 8, 0, "A values")) return NULL;
    if (get_buf(ob, &bb, (Py_ssize_t)w->rows * 8, 0, "b")) goto e1;
    if (get_buf(oc, &bc, (Py_ssize_t)w->n * 8, 0, "c")) goto e2;
    if (get_buf(ox, &bx, (Py_ssize_t)w->n * 8, 1, "x")) goto e3;
    if (get_buf(oz, &bz, (Py_ssize_t)w->rows * 8, 1, "z")) goto e4;
    if (get_buf(os, &bs, (Py_ssize_t)w->rows * 8, 1, "s")) goto e5;
    int iters = 0;
    int st = ipm_solve(w, ba.buf, bb.buf, bc.buf, bx.buf, bz.buf, bs.buf, &iters);
    PyBuffer_Release(&bs);
    PyBuffer_Release(&bz);
    PyBuffer_Release(&bx);
    PyBuffer_Release(&bc);
    PyBuffer_Release(&bb);
    PyBuffer_Release(&ba);
    return Py_BuildValue("ii", st, iters);
e5:
    PyBuffer_Release(&bz);
e4:
    PyBuffer_Release(&bx);
e3:
    PyBuffer_Release(&bc);
e2:
    PyBuffer_Release(&bb);
e1:
    PyBuffer_Release(&ba);
    return NULL;
}

/* solve_batch(Avals (B*nnz), b (B*rows), c (n, shared), x (B*n), z (B*rows), s (B*rows), status (B int32),
 * iters (B int32)): one C loop with the GIL released. */
static PyObject *Solver_solve_batch(SolverObject *self, PyObject *args) {
    if (!self->ready) {
        PyErr_SetString(PyExc_RuntimeError, "ipm Solver is not set up (its initialisation failed)");
        return NULL;
    }
    PyObject *oa, *ob, *oc, *ox, *oz, *os, *ost, *oit;
    Py_ssize_t B;
    if (!PyArg_ParseTuple(args, "nOOOOOOOO", &B, &oa, &ob, &oc, &ox, &oz, &os, &ost, &oit)) return NULL;
    IPM *w = &self->w;
    Py_buffer bf[8];
    PyObject *objs[8] = {oa, ob, oc, ox, oz, os, ost, oit};
    Py_ssize_t need[8] = {B * w->nnz * 8, B * w->rows * 8, (Py_ssize_t)w->n * 8, B * w->n * 8,
                          B * w->rows * 8, B * w->rows * 8, B * 4,               B * 4};
    const char *names[8] = {"A values", "b", "c", "x", "z", "s", "status", "iterations"};
    int k;
    for (k = 0; k < 8; k++)
        if (get_buf(objs[k], &bf[k], need[k], k >= 3, names[k])) break;
    if (k < 8) {
        for (int j = 0; j < k; j++) PyBuffer_Release(&bf[j]);
        return NULL;
    }
    const double *A = bf[0].buf, *b = bf[1].buf, *c = bf[2].buf;
    double *x = bf[3].buf, *z = bf[4].buf, *s = bf[5].buf;
    int *st = bf[6].buf, *its = bf[7].buf;
    Py_BEGIN_ALLOW_THREADS for (Py_ssize_t i = 0; i < B; i++) st[i] =
        ipm_solve(w, A + i * w->nnz, b + i * w->rows, c, x + i * w->n, z + i * w->rows, s + i * w->rows, its + i);
    Py_END_ALLOW_THREADS for (k = 0; k < 8; k++) PyBuffer_Release(&bf[k]);
    Py_RETURN_NONE;
}

static PyObject *Solver_info(SolverObject *self, PyObject *Py_UNUSED(ignored)) {
    if (!self->ready) {
        PyErr_SetString(PyExc_RuntimeError, "ipm Solver is not set up (its initialisation failed)");
        return NULL;
    }
    IPM *w = &self->w;
    return Py_BuildValue("{s:i,s:i,s:i,s:i,s:i,s:i,s:l}", "n", w->n, "rows", w->rows, "kkt_dim", w->N, "nnz_A",
                         w->nnz, "nnz_L", w->nnzL, "socs", w->nsoc, "update_ops", w->ntgt);
}

/* The wrench columns of one contact c (frame Rc, columns t1, t2, n; position pc; torsion radius r) into
 * four slabs of E x m (slab stride `slab`, column c): t1, t2, rho n (torque rows only), n. */
static void contact_wrench(const double *Rc, const double *pc, double r, int torque, Py_ssize_t m, Py_ssize_t c,
                           Py_ssize_t slab, double *out) {
    static const int slot[3] = {0, 1, 3};
    for (int j = 0; j < 3; j++) {
        double *o = out + slot[j] * slab + c;
        double a0 = Rc[0 * 3 + j], a1 = Rc[1 * 3 + j], a2 = Rc[2 * 3 + j];
        o[0 * m] = a0;
        o[1 * m] = a1;
        o[2 * m] = a2;
        if (torque) {
            o[3 * m] = pc[1] * a2 - pc[2] * a1;
            o[4 * m] = pc[2] * a0 - pc[0] * a2;
            o[5 * m] = pc[0] * a1 - pc[1] * a0;
        }
    }
    if (torque) {
        double *o = out + 2 * slab + c;
        o[3 * m] = r * Rc[0 * 3 + 2];
        o[4 * m] = r * Rc[1 * 3 + 2];
        o[5 * m] = r * Rc[2 * 3 + 2];
    }
}

/* wrench(R, p, rho, torque, out): per-contact wrench columns of B contact sets (the grasp map).
 * R (B, m, 3, 3) frames (columns t1, t2, n), p (B, m, 3), rho (B, m), out (4, B, E, m) zeroed by the
 * caller, E = 6 with torque rows (p x axis, about the origin; rho n for torsion) else 3. */
static PyObject *mod_wrench(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *oR, *op, *orho, *oout;
    int torque;
    Py_ssize_t B, m;
    if (!PyArg_ParseTuple(args, "nnOOOpO", &B, &m, &oR, &op, &orho, &torque, &oout)) return NULL;
    int E = torque ? 6 : 3;
    Py_buffer bR, bp, br, bo;
    if (get_buf(oR, &bR, B * m * 9 * 8, 0, "R")) return NULL;
    if (get_buf(op, &bp, B * m * 3 * 8, 0, "p")) {
        PyBuffer_Release(&bR);
        return NULL;
    }
    if (get_buf(orho, &br, B * m * 8, 0, "rho")) {
        PyBuffer_Release(&bR);
        PyBuffer_Release(&bp);
        return NULL;
    }
    if (get_buf(oout, &bo, 4 * B * E * m * 8, 1, "out")) {
        PyBuffer_Release(&bR);
        PyBuffer_Release(&bp);
        PyBuffer_Release(&br);
        return NULL;
    }
    const double *R = bR.buf, *P = bp.buf, *rho = br.buf;
    double *out = bo.buf;
    Py_ssize_t slab = B * E * m; /* one of the 4 column kinds */
    for (Py_ssize_t bi = 0; bi < B; bi++)
        for (Py_ssize_t c = 0; c < m; c++)
            contact_wrench(R + (bi * m + c) * 9, P + (bi * m + c) * 3, rho[bi * m + c], torque, m, c, slab,
                           out + bi * E * m);
    PyBuffer_Release(&bR);
    PyBuffer_Release(&bp);
    PyBuffer_Release(&br);
    PyBuffer_Release(&bo);
    Py_RETURN_NONE;
}

/* values(B, m, K, torque, R, p, rho, mu, area, fnmin, fnmax, blim, loads, gravity, scal, gA, gb, src, data, b):
 * the numbers of FastSOCP's conic form for B problems (graspopt/planning/socp_values.py): per problem the
 * source vector src (S entries: constants, wrench columns, products of the contact data) and the two
 * gathers data = src[gA], b = src[gb]. Shapes: R (B, m, 3, 3), p (B, m, 3), loads (B, K, 3), gravity (B, 3),
 * the per-contact arrays (B, m), scal (B, 2) = (b0, P_ref); gA (nnz), gb (rows) int64 indices into src (B, S).
 * Every array must be C-contiguous float64 (int64 for the maps) of exactly that size: TypeError or
 * ValueError otherwise (the caller then converts). Returns (any torsion radius != 0, any bending limit != 0). */
static PyObject *mod_values(PyObject *self, PyObject *args) {
    (void)self;
    Py_ssize_t B, m, K;
    int torque;
    PyObject *o[16];
    if (!PyArg_ParseTuple(args, "nnnpOOOOOOOOOOOOOOOO", &B, &m, &K, &torque, &o[0], &o[1], &o[2], &o[3], &o[4],
                          &o[5], &o[6], &o[7], &o[8], &o[9], &o[10], &o[11], &o[12], &o[13], &o[14], &o[15]))
        return NULL;
    int E = torque ? 6 : 3;
    Py_ssize_t S = 3 + 4 * E * m + 9 * m + E * m + E + 3 * K + m + m + 1 + E + m + m;
    enum { NV = 16 };
    Py_buffer v[NV];
    static const char *names[NV] = {"R",       "p",       "rho",   "mu",       "area",     "fn_min",
                                    "fn_max",  "bending_limit", "loads", "gravity", "scal", "gather_A",
                                    "gather_b", "src",     "data",  "b"};
    int nb = 0;
    const char *bad = NULL;
    for (; nb < NV; nb++) {
        int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (nb >= 13 ? PyBUF_WRITABLE : 0);
        if (PyObject_GetBuffer(o[nb], &v[nb], flags)) break;
        const char *f = v[nb].format ? v[nb].format : "B";
        if (*f == '<' || *f == '=' || *f == '@') f++;
        int is_int = nb == 11 || nb == 12;
        if (v[nb].itemsize != 8 || (is_int ? (*f != 'q' && *f != 'l') : *f != 'd') || f[1]) {
            bad = names[nb];
            nb++;
            break;
        }
    }
    Py_ssize_t nnz = 0, rows = 0;
    if (!bad && nb < NV) bad = names[nb];
    if (!bad) {
        nnz = v[11].len / 8;
        rows = v[12].len / 8;
        Py_ssize_t need[NV] = {B * m * 72, B * m * 24, B * m * 8, B * m * 8,  B * m * 8, B * m * 8,  B * m * 8, B * m * 8,
                               B * K * 24, B * 24,     B * 16,    nnz * 8,    rows * 8,  B * S * 8,  B * nnz * 8, B * rows * 8};
        for (int i = 0; i < NV && !bad; i++)
            if (v[i].len != need[i]) bad = names[i];
    }
    if (bad) {
        for (int i = 0; i < nb; i++) PyBuffer_Release(&v[i]);
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "values: %s is not a C-contiguous array of the expected type and size", bad);
        return NULL;
    }
    const double *R = v[0].buf, *P = v[1].buf, *rho = v[2].buf, *mu = v[3].buf, *area = v[4].buf, *flo = v[5].buf,
                 *fhi = v[6].buf, *blim = v[7].buf, *loads = v[8].buf, *grav = v[9].buf, *scal = v[10].buf;
    const long long *gA = v[11].buf, *gb = v[12].buf;
    double *src = v[13].buf, *data = v[14].buf, *bo = v[15].buf;
    int bad_index = 0, any_rho = 0, any_blim = 0;
    for (Py_ssize_t i = 0; i < B * m; i++) {
        any_rho |= rho[i] != 0.0;
        any_blim |= blim[i] != 0.0;
    }
    for (Py_ssize_t i = 0; i < nnz; i++)
        if (gA[i] < 0 || gA[i] >= S) bad_index = 1;
    for (Py_ssize_t i = 0; i < rows; i++)
        if (gb[i] < 0 || gb[i] >= S) bad_index = 1;
    if (!bad_index) {
        Py_BEGIN_ALLOW_THREADS;
        Py_ssize_t oW = 3, oR = oW + 4 * E * m, oWnd = oR + 9 * m, oEqp = oWnd + E * m, oL = oEqp + E, oSu = oL + 3 * K,
                   oSp = oSu + m, oB0 = oSp + m, oRhs = oB0 + 1, oMf = oRhs + E, oBl = oMf + m;
        for (Py_ssize_t bi = 0; bi < B; bi++) {
            double *s = src + bi * S;
            const double *Rb = R + bi * m * 9, *Pb = P + bi * m * 3;
            const double *rb = rho + bi * m, *mub = mu + bi * m, *ab = area + bi * m, *lob = flo + bi * m,
                         *hib = fhi + bi * m, *blb = blim + bi * m;
            double pr = scal[2 * bi + 1];
            s[0] = 0.0;
            s[1] = 1.0;
            s[2] = -1.0;
            double *w = s + oW;
            memset(w, 0, 4 * E * m * sizeof(double));
            for (Py_ssize_t c = 0; c < m; c++) contact_wrench(Rb + c * 9, Pb + c * 3, rb[c], torque, m, c, E * m, w);
            memcpy(s + oR, Rb, 9 * m * sizeof(double));
            const double *wn = w + 3 * E * m;
            for (int e = 0; e < E; e++) {
                double sp = 0.0, sl = 0.0;
                for (Py_ssize_t c = 0; c < m; c++) {
                    double x = wn[e * m + c];
                    s[oWnd + e * m + c] = x * (hib[c] - lob[c]);
                    sp += x * (ab[c] * pr);
                    sl += x * lob[c];
                }
                s[oEqp + e] = -sp;
                s[oRhs + e] = -sl - (e < 3 ? grav[bi * 3 + e] : 0.0);
            }
            memcpy(s + oL, loads + bi * K * 3, 3 * K * sizeof(double));
            for (Py_ssize_t c = 0; c < m; c++) {
                s[oSu + c] = -mub[c] * (hib[c] - lob[c]);
                s[oSp + c] = -mub[c] * ab[c] * pr;
                s[oMf + c] = mub[c] * lob[c];
                s[oBl + c] = blb[c];
            }
            s[oB0] = scal[2 * bi];
            double *d = data + bi * nnz, *bb = bo + bi * rows;
            for (Py_ssize_t i = 0; i < nnz; i++) d[i] = s[gA[i]];
            for (Py_ssize_t i = 0; i < rows; i++) bb[i] = s[gb[i]];
        }
        Py_END_ALLOW_THREADS;
    }
    for (int i = 0; i < NV; i++) PyBuffer_Release(&v[i]);
    if (bad_index) {
        PyErr_SetString(PyExc_ValueError, "values: gather index outside the source vector");
        return NULL;
    }
    return Py_BuildValue("(OO)", any_rho ? Py_True : Py_False, any_blim ? Py_True : Py_False);
}

static PyMethodDef mod_methods[] = {
    {"wrench", (PyCFunction)mod_wrench, METH_VARARGS, "wrench(B, m, R, p, rho, torque, out): grasp-map columns"},
    {"values", (PyCFunction)mod_values, METH_VARARGS, "values(B, m, K, torque, ...): FastSOCP's A values and b"},
    {NULL, NULL, 0, NULL}};

static PyMethodDef Solver_methods[] = {
    {"solve", (PyCFunction)Solver_solve, METH_VARARGS, "solve(Avals, b, c, x, z, s) -> (status, iterations)"},
    {"solve_batch", (PyCFunction)Solver_solve_batch, METH_VARARGS,
     "solve_batch(B, Avals, b, c, x, z, s, status, iterations): B problems of one structure"},
    {"info", (PyCFunction)Solver_info, METH_NOARGS, "sizes of the problem and of its factor"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject SolverType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "graspopt._socp_c._ipm.Solver",
    .tp_basicsize = sizeof(SolverObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Solver_init,
    .tp_dealloc = (destructor)Solver_dealloc,
    .tp_methods = Solver_methods,
    .tp_doc = "Interior-point SOCP solver with a fixed structure (see the C source's header).",
};

static struct PyModuleDef moddef = {PyModuleDef_HEAD_INIT, "_ipm", "Small dense-structured conic IPM.", -1, mod_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__ipm(void) {
    if (PyType_Ready(&SolverType) < 0) return NULL;
    PyObject *m = PyModule_Create(&moddef);
    if (!m) return NULL;
    Py_INCREF(&SolverType);
    PyModule_AddObject(m, "Solver", (PyObject *)&SolverType);
    return m;
}
