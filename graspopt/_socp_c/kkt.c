/* KKT linear algebra of the conic IPM (see ipm.c): the elimination order and fill pattern fixed at
 * set-up, the numeric L D L' factorisation with its indexed updates, triangular solves and iterative
 * refinement against the exact (unregularised) matrix. */
#include "ipm.h"

/* equilibration stops once every row and column norm of the scaled A lies within [EQ_LO, 1 / EQ_LO] */
#define EQ_LO 0.5
#define EQ_EXP 13 /* the accumulated factors stay within 2^-13 .. 2^13 (about 1e-4 .. 1e4) */

/* ------------------------------------------------------------------ set-up */

static int order_and_pattern(IPM *w) {
    int N = w->N, n = w->n, p = w->p;
    unsigned char *adj = calloc((size_t)N * N, 1);
    int *deg = calloc(N, sizeof(int)), *done = calloc(N, sizeof(int));
    int *nb = malloc(N * sizeof(int));
    int *colcount = calloc(N + 1, sizeof(int));
    int **cols = calloc(N, sizeof(int *));
    int *pos = NULL, rc = -1; /* every exit goes through `out`, which frees the scratch */
    if (!adj || !deg || !done || !nb || !colcount || !cols) goto out;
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
    }
    for (int k = 0; k < N; k++) {
        int best = -1;
        for (int i = 0; i < N; i++) {
            if (done[i]) continue;
            if (best < 0 || deg[i] < deg[best]) best = i; /* minimum degree (quasi-definite: any order is stable) */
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
    free(done);
    free(nb);
    free(colcount);
    return rc;
}

void ipm_free(IPM *w) {
    if (!w) return;
    void *ptrs[] = {w->socdim, w->socstart, w->acol, w->acolptr,  w->arow,   w->perm,   w->iperm,  w->colptr, w->rowidx,
                    w->sign,   w->tgt,      w->apos,  w->socpos, w->socoff, w->work, w->tptr};
    for (size_t i = 0; i < sizeof(ptrs) / sizeof(ptrs[0]); i++) free(ptrs[i]);
    memset(w, 0, sizeof(*w));
}

int ipm_setup(IPM *w, int n, const long long *indptr, const long long *indices, int p, int l, int nsoc,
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
    if (!w->acol || !w->acolptr || !w->arow || !w->apos || !w->socpos || !w->perm || !w->iperm || !w->sign) return -1;
    for (int j = 0; j <= n; j++) w->acolptr[j] = (int)indptr[j];
    for (int j = 0; j < n; j++)
        for (long long k = indptr[j]; k < indptr[j + 1]; k++) {
            w->acol[k] = j;
            w->arow[k] = (int)indices[k];
            if (indices[k] < 0 || indices[k] >= w->rows) return -3;
        }
    int rc = order_and_pattern(w);
    if (rc) return rc;
    int N = w->N, R = w->rows;
    size_t nwork = 2 * (size_t)(N + w->nnzL) + 9 * (size_t)N + (size_t)w->l + 1 + 6 * (size_t)n + 6 * (size_t)p + 17 * (size_t)w->mc +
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
    TAKE(w->D, n);
    TAKE(w->E, w->rows);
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
    w->equil = 4;
    return 0;
}

/* ------------------------------------------------------------------ linear algebra */

/* The parts of K that do not change within a solve: A entries, +delta on the x block, -delta on the
 * others (into vals0, once per solve). */
void kkt_fill_const(IPM *w) {
    int N = w->N, n = w->n;
    double *v = w->vals0;
    memset(v, 0, (N + w->nnzL) * sizeof(double));
    for (int k = 0; k < w->nnz; k++) v[w->apos[k]] += w->Av[k];
    for (int i = 0; i < n; i++) v[w->iperm[i]] += w->delta;
    for (int i = n; i < N; i++) v[w->iperm[i]] -= w->delta;
}

/* K values: the constant part and -W'W on the cone block. */
void kkt_fill(IPM *w) {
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

int ldl_factor(IPM *w) {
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
void kkt_solve(IPM *w, const double *rhs, double *sol) {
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

void kkt_solve2(IPM *w, const double *r1, const double *r2, double *s1, double *s2) {
    if (w->nref > 0) {
        kkt_solve(w, r1, s1);
        kkt_solve(w, r2, s2);
    } else
        ldl_solve2(w, r1, r2, s1, s2);
}

/* Ruiz equilibration, as Clarabel's default: each round divides every column and row of A by the square
 * root of its largest |entry|, rounded to a power of two so that the scaling itself is exact (one factor
 * per second-order cone, so that the cones are kept), until every norm lies within [1/2, 2] or after
 * w->equil rounds (4); the accumulated factors stay within 2^-13 .. 2^13.
 * b and c follow. Measured: 9.24 -> 8.16 iterations on the STU design SOCPs (worst objective 4.4e-9 from
 * Clarabel at 1e-10 over 1800 of them), 3-D cup family 9.5 as without equilibration (square-root factors
 * not rounded to powers of two: STU 7.86, 3-D 10.9). */
void equilibrate(IPM *w) {
    int n = w->n, R = w->rows, p = w->p;
    double *D = w->D, *E = w->E, *Av = w->Av, *cn = w->tmp, *rn = w->tmp + n; /* tmp has N = n + rows */
    for (int i = 0; i < n; i++) D[i] = 1.0;
    for (int i = 0; i < R; i++) E[i] = 1.0;
    for (int round = 0; round < w->equil; round++) {
        memset(cn, 0, (size_t)(n + R) * sizeof(double));
        for (int c = 0; c < n; c++)
            for (int k = w->acolptr[c]; k < w->acolptr[c + 1]; k++) {
                double a = fabs(Av[k]);
                int r = w->arow[k];
                if (a > cn[c]) cn[c] = a;
                if (a > rn[r]) rn[r] = a;
            }
        for (int q = 0; q < w->nsoc; q++) {
            double *blk = rn + p + w->socstart[q], m = 0;
            for (int i = 0; i < w->socdim[q]; i++) m = blk[i] > m ? blk[i] : m;
            for (int i = 0; i < w->socdim[q]; i++) blk[i] = m;
        }
        int balanced = 1; /* every non-empty row and column norm within [EQ_LO, 1 / EQ_LO]: done */
        for (int i = 0; i < n + R && balanced; i++) balanced = cn[i] == 0 || (cn[i] >= EQ_LO && cn[i] <= 1.0 / EQ_LO);
        if (balanced) break;
        for (int i = 0; i < n + R; i++) { /* this round's factor, kept within the total's bounds */
            double *tot = i < n ? D + i : E + (i - n);
            int e = 0, te = 0;
            if (cn[i] > 0) frexp(cn[i], &e); /* norm = m 2^e, m in [1/2, 1): 2^-floor(e/2) brings it to [1/2, 2) */
            frexp(*tot, &te);                /* tot = 2^(te - 1) exactly (a power of two) */
            int k = -(e >= 0 ? e / 2 : -((1 - e) / 2)), t = te - 1 + k;
            if (t > EQ_EXP) k -= t - EQ_EXP;
            if (t < -EQ_EXP) k += -EQ_EXP - t;
            cn[i] = ldexp(1.0, k);
            *tot = ldexp(*tot, k);
        }
        for (int c = 0; c < n; c++)
            for (int k = w->acolptr[c]; k < w->acolptr[c + 1]; k++) Av[k] *= rn[w->arow[k]] * cn[c];
    }
    for (int i = 0; i < p; i++) w->beq[i] *= E[i];
    for (int i = 0; i < w->mc; i++) w->h[i] *= E[p + i];
    for (int i = 0; i < n; i++) w->cv[i] *= D[i];
}
