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
 * is factored as L D L' with a fill pattern fixed at set-up: a minimum-degree elimination order (any
 * order is stable for the regularised, quasi-definite matrix; grouping the cone rows first, as before,
 * cost 19-27 % more updates on the STU design SOCPs) is simulated once and every update of the numeric
 * factorisation is an indexed multiply-subtract.
 *
 * Files: this one (cones and the method), kkt.c (set-up and the KKT linear algebra; both share ipm.h),
 * module.c (the Python Solver type and module), values.c (FastSOCP's data kernels, values.h).
 *
 * Python API (module graspopt._socp_c._ipm): Solver(n, indptr, indices, p, l, socdims, settings) and
 * Solver.solve(Avals, b, c, x, z, s) -> (status, iterations); Solver.solve_batch(...) loops in C with
 * the GIL released. All arrays are contiguous float64 (int64 for the pattern) through the buffer
 * protocol, so no NumPy headers are needed to build this file.
 *
 * Termination: optimal as ECOS (residuals relative to the data, gap absolute or relative); primal
 * infeasible as Clarabel, when b'w < 0 and ||A'w||_inf <= tol (-b'w) max(1, ||w||_inf), w = (y, z).
 *
 * Status codes: 0 solved, 1 primal infeasible, 2 dual infeasible (unbounded), 3 iteration limit,
 * 4 numerical trouble. z (length rows) are the multipliers in Clarabel's convention A'z + c = 0.
 */
#include "ipm.h"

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

/* largest |v_i| (two running maxima, no NaN handling: the iterates are finite) */
static double norm_inf(const double *v, int n) {
    double m0 = 0, m1 = 0;
    int i = 0;
    for (; i + 2 <= n; i += 2) {
        double a = fabs(v[i]), b = fabs(v[i + 1]);
        m0 = a > m0 ? a : m0;
        m1 = b > m1 ? b : m1;
    }
    if (i < n) {
        double a = fabs(v[i]);
        m0 = a > m0 ? a : m0;
    }
    return m0 > m1 ? m0 : m1;
}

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

int ipm_solve(IPM *w, const double *Av, const double *b, const double *c_in, double *xo, double *zo, double *so,
                     int *iters) {
    int n = w->n, p = w->p, mc = w->mc, N = w->N;
    memcpy(w->Av, Av, w->nnz * sizeof(double));
    memcpy(w->beq, b, p * sizeof(double));
    memcpy(w->h, b + p, mc * sizeof(double));
    memcpy(w->cv, c_in, n * sizeof(double));
    equilibrate(w); /* from here on Av, beq, h, cv are the equilibrated data */
    const double *c = w->cv;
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
    if (ldl_factor(w)) {
        *iters = 0;
        return ST_NUMERR;
    }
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
    double resy0 = fmax(1.0, nrm2(w->beq, p)), resz0 = fmax(1.0, nrm2(w->h, mc));
    double normq = norm_inf(c, n), normb = fmax(norm_inf(w->beq, p), norm_inf(w->h, mc));
    int status = ST_MAXIT, it;
    double D1 = (double)w->degree + 1.0;
    for (it = 0; it <= w->maxit; it++) {
        /* residuals (my sign convention: r = M [x;y;z;tau] - [0;0;s;kap]) */
        residual_parts(w, w->rx, w->ry, w->rz); /* rx = A'y + G'z, ry = -Ax, rz = -Gx */
        double hresx = norm_inf(w->rx, n); /* A'y + G'z without the tau term: the certificate residual */
        double cx = dot(c, x, n), by = dot(w->beq, y, p), hz = dot(w->h, z, mc);
        double hresy = 0, hresz = 0; /* the unboundedness certificate's residuals, needed only when c'x < 0 */
        if (cx < 0) {
            double hz2 = 0;
            for (int i = 0; i < mc; i++) hz2 += (w->rz[i] - s[i]) * (w->rz[i] - s[i]); /* -Gx - s */
            hresy = nrm2(w->ry, p);
            hresz = sqrt(hz2);
        }
        for (int i = 0; i < n; i++) w->rx[i] += c[i] * tau;
        for (int i = 0; i < p; i++) w->ry[i] += w->beq[i] * tau;
        for (int i = 0; i < mc; i++) w->rz[i] += w->h[i] * tau - s[i];
        double rt = -cx - by - hz - kap;
        double sz = dot(s, z, mc);
        double mu = (sz + tau * kap) / D1;
        double pcost = cx / tau, dcost = -(by + hz) / tau;
        /* optimality as Clarabel (on the equilibrated data): infinity-norm residuals relative to the data
         * and to the iterate, the gap absolute or relative */
        double itau = 1.0 / tau, nx = norm_inf(x, n) * itau, ns = norm_inf(s, mc) * itau;
        double nyz = fmax(norm_inf(y, p), norm_inf(z, mc));
        double pres = fmax(norm_inf(w->ry, p), norm_inf(w->rz, mc)) * itau / fmax(1.0, normb + nx + ns);
        double dres = norm_inf(w->rx, n) * itau / fmax(1.0, normq + nx + nyz * itau);
        double gap = sz / (tau * tau);
        double relgap = INFINITY;
        if (pcost < 0) relgap = gap / -pcost;
        else if (dcost > 0) relgap = gap / dcost;
        if (pres < w->feastol && dres < w->feastol && (gap < w->abstol || relgap < w->reltol)) {
            status = ST_SOLVED;
            break;
        }
        /* a Farkas certificate w = (y, z): b'w < 0 and ||A'w|| small against -b'w and ||w|| (as Clarabel) */
        if (by + hz < -w->abstol && hresx / fmax(1.0, nyz) < -w->feastol * (by + hz)) {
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
    /* undo the equilibration: x = D x~, z = E z~, s = s~ / E (certificates: b'z and c'x are invariant) */
    const double *D = w->D, *E = w->E;
    for (int i = 0; i < n; i++) xo[i] = x[i] * sc * D[i];
    for (int i = 0; i < p; i++) zo[i] = y[i] * sc * E[i];
    for (int i = 0; i < mc; i++) {
        zo[p + i] = z[i] * sc * E[p + i];
        so[p + i] = s[i] * sc / E[p + i];
    }
    for (int i = 0; i < p; i++) so[i] = 0;
    return status;
}
