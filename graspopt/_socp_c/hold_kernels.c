/* The STU hold's residual evaluation (module graspopt._socp_c._hold): the C twin of the NumPy glue of
 * graspopt/mechanics/stu/hold.py's _Evaluator.__call__ after Pinocchio's kinematics (which stays the
 * reference, and serves where the extension is not built). Pinocchio's outputs come in as arrays.
 *
 *   residual(q, u, lam, s, load, p, RL, J, c0, r0, B, RL0T, kc, k, D, ring, mb, res, frames, r, w)
 *
 * fills res (nq + nu + 2), frames (m, 3, 3), r (m, 3), w (m, nw) in place (nu = 6 if mb else 3, nw = 6 if
 * ring else 3): the object's material points a = c0 + u[:3] + r0 Rot(u[3:])ᵀ (Rodrigues, as _rot),
 * r = a - c, the contact frames RL B, the lips' deflections p - a (and, ring, log(RL RL0ᵀ) - u[3:]),
 * w = K_c Rᵀ d, the wrenches G = R w in base axes, and the finger, object and tendon rows.
 *
 * Every elementwise operation is the Python one in the same order (doubles, no contraction into FMA:
 * -std=c99 is ISO mode); the small products that NumPy hands to BLAS (RL @ B, J.T @ G, D @ lam, ...) are
 * plain left-to-right sums here, so those agree to rounding (about 1e-16 relative to their terms), not to
 * the bit; tests/test_stu_hold_kernels.py checks that. Arrays are read through the buffer protocol and must
 * be C-contiguous float64 (the evaluator's are). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#include "buf.h"

/* the rotation matrix of a rotation vector (graspopt.mechanics.stu.hold._rot, the same operations) */
static void rot(const double *w, double R[9]) {
    double x = w[0], y = w[1], z = w[2];
    double th = sqrt(x * x + y * y + z * z);
    if (th < 1e-12) {
        R[0] = 1.0, R[1] = -z, R[2] = y;
        R[3] = z, R[4] = 1.0, R[5] = -x;
        R[6] = -y, R[7] = x, R[8] = 1.0;
        return;
    }
    double s = sin(th) / th, c = (1.0 - cos(th)) / (th * th);
    R[0] = 1.0 - c * (y * y + z * z), R[1] = -s * z + c * x * y, R[2] = s * y + c * x * z;
    R[3] = s * z + c * x * y, R[4] = 1.0 - c * (x * x + z * z), R[5] = -s * x + c * y * z;
    R[6] = -s * y + c * x * z, R[7] = s * x + c * y * z, R[8] = 1.0 - c * (x * x + y * y);
}

/* C = A B of row-major 3 x 3 matrices */
static void mul33(const double *A, const double *B, double *C) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* the rotation vector of a rotation matrix (stu_hold._log, the same operations) */
static void log_rot(const double *R, double v[3]) {
    double x = (R[0] + R[4] + R[8] - 1.0) / 2.0;
    x = x > -1.0 ? x : -1.0; /* np.maximum(x, -1) */
    x = x < 1.0 ? x : 1.0;
    double th = acos(x);
    double scale = th >= 1e-9 ? th / sin(th) : 1.0;
    v[0] = (R[7] - R[5]) / 2.0 * scale;
    v[1] = (R[2] - R[6]) / 2.0 * scale;
    v[2] = (R[3] - R[1]) / 2.0 * scale;
}

enum { Q, U, LAM, LOAD, P, RL, JAC, C0, R0, BF, RL0T, KC, K, D, RES, FR, RR, W, NBUF };

static PyObject *py_residual(PyObject *self, PyObject *args) {
    PyObject *o[NBUF];
    double s;
    int ring, mb;
    if (!PyArg_ParseTuple(args, "OOOdOOOOOOOOOOOppOOOO", &o[Q], &o[U], &o[LAM], &s, &o[LOAD], &o[P], &o[RL],
                          &o[JAC], &o[C0], &o[R0], &o[BF], &o[RL0T], &o[KC], &o[K], &o[D], &ring, &mb, &o[RES],
                          &o[FR], &o[RR], &o[W]))
        return NULL;
    static const char *names[NBUF] = {"q", "u", "lam", "load", "p", "RL", "J", "c0", "r0",
                                      "B", "RL0T", "kc", "k", "D", "res", "frames", "r", "w"};
    Buf b[NBUF];
    for (int i = 0; i < NBUF; i++) b[i].held = 0;
    PyObject *ret = NULL;
    if (get_buf(o[Q], &b[Q], 0, -1, names[Q]) || get_buf(o[P], &b[P], 0, -1, names[P])) goto done;
    const Py_ssize_t nq = b[Q].n, m = b[P].n / 3;
    const int nw = ring ? 6 : 3, nu = mb ? 6 : 3, nb = nw / 3;
    const Py_ssize_t size[NBUF] = {nq,         6,  2,  3,  3 * m,     9 * m, 6 * m * nq, 3, 3 * m,
                                   9 * m,      9 * m, nw, nq, 2 * nq, nq + nu + 2, 9 * m, 3 * m, nw * m};
    if (b[P].n != 3 * m) {
        PyErr_SetString(PyExc_ValueError, "p: expected (m, 3) values");
        goto done;
    }
    for (int i = 0; i < NBUF; i++) {
        if (i == Q || i == P) continue;
        if (get_buf(o[i], &b[i], i >= RES, size[i], names[i])) goto done;
    }
    {
        const double *q = b[Q].p, *u = b[U].p, *lam = b[LAM].p, *load = b[LOAD].p, *p = b[P].p, *RLp = b[RL].p;
        const double *J = b[JAC].p, *c0 = b[C0].p, *r0 = b[R0].p, *Bp = b[BF].p, *RL0Tp = b[RL0T].p;
        const double *kc = b[KC].p, *k = b[K].p, *Dp = b[D].p;
        double *res = b[RES].p, *F = b[FR].p, *r = b[RR].p, *w = b[W].p;
        double c[3], Rw[9], tot[6] = {0, 0, 0, 0, 0, 0}, S[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int i = 0; i < 3; i++) c[i] = c0[i] + u[i];
        rot(u + 3, Rw);
        double *G = PyMem_Malloc(sizeof(double) * (size_t)(6 * m + nq + 1)); /* base axes, per cup; Jᵀ G */
        if (!G) {
            PyErr_NoMemory();
            goto done;
        }
        for (Py_ssize_t cup = 0; cup < m; cup++) {
            const double *pc = p + 3 * cup, *r0c = r0 + 3 * cup, *RLc = RLp + 9 * cup;
            double *Fc = F + 9 * cup, *rc = r + 3 * cup, *wc = w + nw * cup, *Gc = G + 6 * cup;
            double a[3], d[6];
            for (int i = 0; i < 3; i++) {
                a[i] = c[i] + (r0c[0] * Rw[3 * i] + r0c[1] * Rw[3 * i + 1] + r0c[2] * Rw[3 * i + 2]);
                rc[i] = a[i] - c[i];
                d[i] = pc[i] - a[i];
            }
            mul33(RLc, Bp + 9 * cup, Fc);
            if (ring) {
                double Rrel[9], v[3];
                mul33(RLc, RL0Tp + 9 * cup, Rrel);
                log_rot(Rrel, v);
                for (int i = 0; i < 3; i++) d[3 + i] = v[i] - u[3 + i];
            }
            for (int j = 0; j < nb; j++) {
                const double *dj = d + 3 * j;
                for (int i = 0; i < 3; i++) /* (Rᵀ d)_i = Σ_k d_k R_ki, times K_c */
                    wc[3 * j + i] = (dj[0] * Fc[i] + dj[1] * Fc[3 + i] + dj[2] * Fc[6 + i]) * kc[3 * j + i];
                for (int i = 0; i < 3; i++) /* (R w)_i */
                    Gc[3 * j + i] = wc[3 * j] * Fc[3 * i] + wc[3 * j + 1] * Fc[3 * i + 1] + wc[3 * j + 2] * Fc[3 * i + 2];
            }
            if (!ring) Gc[3] = Gc[4] = Gc[5] = 0.0;
            for (int j = 0; j < 6; j++) tot[j] += Gc[j]; /* G.sum(axis=0): cup by cup */
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) S[3 * i + j] += rc[i] * Gc[j];
        }
        /* the finger rows: (k q - D λ) + Jᵀ G, the sum over the cups' rows in order (the point model's moment
         * rows of G are zero: left out) */
        double *acc = G + 6 * m;
        const int rows = 3 * nb;
        for (Py_ssize_t i = 0; i < nq; i++) acc[i] = 0.0;
        for (Py_ssize_t cup = 0; cup < m; cup++)
            for (int row = 0; row < rows; row++) {
                const double g = G[6 * cup + row], *Jr = J + nq * (6 * cup + row);
                for (Py_ssize_t i = 0; i < nq; i++) acc[i] += Jr[i] * g;
            }
        for (Py_ssize_t i = 0; i < nq; i++)
            res[i] = (k[i] * q[i] - (Dp[2 * i] * lam[0] + Dp[2 * i + 1] * lam[1])) + acc[i];
        PyMem_Free(G);
        for (int i = 0; i < 3; i++) res[nq + i] = load[i] + tot[i];
        if (mb) {
            res[nq + 3] = S[5] - S[7] + tot[3];
            res[nq + 4] = S[6] - S[2] + tot[4];
            res[nq + 5] = S[1] - S[3] + tot[5];
        }
        for (int f = 0; f < 2; f++) {
            double l = 0.0;
            for (Py_ssize_t i = 0; i < nq; i++) l += Dp[2 * i + f] * q[i];
            res[nq + nu + f] = l - s;
        }
    }
    ret = Py_None;
    Py_INCREF(ret);
done:
    for (int i = 0; i < NBUF; i++)
        if (b[i].held) PyBuffer_Release(&b[i].b);
    return ret;
}

/* ------------------------------------------------------------------ the tangent */

/* tangent(frames, J, r, kc, k, D, ring, mb, M): the Newton matrix of stu_statics._tangent (lock = False) into M
 * (n x n, n = nq + nu + 2), the same sums as its NumPy form: A_q = R_cᵀ J_c, A_u = R_cᵀ [I, -[r_c]×; 0, I],
 *   M_qq = K + Σ A_qᵀ (k_c A_q),  M_uq = A_uᵀ (k_c A_q),  M_qu = -M_uqᵀ,  M_uu = -A_uᵀ (k_c A_u),  ±D.
 * Each cup's sums run over its Jacobian's non-zero columns only (a cup acts on the joints before it on its
 * finger: the products left out are exact zeros, as are the other finger's blocks). */
/* a column of J_c (nq columns) with a non-zero in one of its first rows */
static int nonzero_column(const double *Jc, Py_ssize_t nq, int rows, Py_ssize_t j) {
    for (int row = 0; row < rows; row++)
        if (Jc[nq * row + j] != 0.0) return 1;
    return 0;
}

static PyObject *py_tangent(PyObject *self, PyObject *args) {
    enum { TF, TJ, TR, TKC, TK, TD, TM, TN };
    PyObject *o[TN];
    int ring, mb;
    if (!PyArg_ParseTuple(args, "OOOOOOppO", &o[TF], &o[TJ], &o[TR], &o[TKC], &o[TK], &o[TD], &ring, &mb, &o[TM]))
        return NULL;
    static const char *names[TN] = {"frames", "J", "r", "kc", "k", "D", "M"};
    Buf b[TN];
    for (int i = 0; i < TN; i++) b[i].held = 0;
    PyObject *ret = NULL;
    double *work = NULL;
    if (get_buf(o[TK], &b[TK], 0, -1, names[TK]) || get_buf(o[TR], &b[TR], 0, -1, names[TR])) goto done;
    const Py_ssize_t nq = b[TK].n, m = b[TR].n / 3;
    const int nw = ring ? 6 : 3, nu = mb ? 6 : 3, nb = nw / 3;
    const Py_ssize_t n = nq + nu + 2;
    const Py_ssize_t size[TN] = {9 * m, 6 * m * nq, 3 * m, nw * m, nq, 2 * nq, n * n};
    if (b[TR].n != 3 * m) {
        PyErr_SetString(PyExc_ValueError, "r: expected (m, 3) values");
        goto done;
    }
    for (int i = 0; i < TN; i++) {
        if (i == TK || i == TR) continue;
        if (get_buf(o[i], &b[i], i == TM, size[i], names[i])) goto done;
    }
    work = PyMem_Malloc(sizeof(double) * (size_t)(2 * nw * nq + 1) + sizeof(Py_ssize_t) * (size_t)nq);
    if (!work) {
        PyErr_NoMemory();
        goto done;
    }
    {
        const double *F = b[TF].p, *J = b[TJ].p, *r = b[TR].p, *kc = b[TKC].p, *k = b[TK].p, *Dp = b[TD].p;
        double *M = b[TM].p, *Aq = work, *kAq = work + nw * nq;
        Py_ssize_t *rowhi = (Py_ssize_t *)(work + 2 * nw * nq); /* per joint: the end of the cups' supports */
        memset(M, 0, sizeof(double) * (size_t)(n * n));
        for (Py_ssize_t i = 0; i < nq; i++) rowhi[i] = 0;
        for (Py_ssize_t cup = 0; cup < m; cup++) {
            const double *Fc = F + 9 * cup, *Jc = J + 6 * nq * cup, *rc = r + 3 * cup, *kcc = kc + nw * cup;
            /* the cup's non-zero Jacobian columns [lo, hi) (its rows that enter A_q) */
            Py_ssize_t lo = 0, hi = nq;
            while (lo < nq && !nonzero_column(Jc, nq, nw, lo)) lo++;
            while (hi > lo && !nonzero_column(Jc, nq, nw, hi - 1)) hi--;
            /* A_u (nw x nu) of this cup: R_cᵀ, -R_cᵀ [r_c]×, (ring) R_cᵀ */
            double Au[6][6];
            memset(Au, 0, sizeof Au);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) Au[i][j] = Fc[3 * j + i];
            if (mb) {
                for (int i = 0; i < 3; i++) { /* (Rᵀ [r]×)_ij = Σ_k R_ki S_kj, S = [r]× */
                    const double t0 = Fc[i], t1 = Fc[3 + i], t2 = Fc[6 + i];
                    Au[i][3] = -(t1 * rc[2] + t2 * -rc[1]);
                    Au[i][4] = -(t0 * -rc[2] + t2 * rc[0]);
                    Au[i][5] = -(t0 * rc[1] + t1 * -rc[0]);
                }
                if (ring)
                    for (int i = 0; i < 3; i++)
                        for (int j = 0; j < 3; j++) Au[3 + i][3 + j] = Fc[3 * j + i];
            }
            /* M_uu -= A_uᵀ (k_c A_u) */
            for (int row = 0; row < nw; row++)
                for (int a = 0; a < nu; a++)
                    for (int c = 0; c < nu; c++) M[(nq + a) * n + nq + c] -= Au[row][a] * (kcc[row] * Au[row][c]);
            if (hi <= lo) continue;
            for (Py_ssize_t i = lo; i < hi; i++) rowhi[i] = rowhi[i] > hi ? rowhi[i] : hi;
            /* A_q = R_cᵀ J_c and k_c A_q on [lo, hi) */
            for (int bl = 0; bl < nb; bl++)
                for (int i = 0; i < 3; i++) {
                    double *A = Aq + nq * (3 * bl + i), *kA = kAq + nq * (3 * bl + i);
                    const double *J0 = Jc + nq * (3 * bl), *J1 = J0 + nq, *J2 = J1 + nq;
                    const double R0 = Fc[i], R1 = Fc[3 + i], R2 = Fc[6 + i], kk = kcc[3 * bl + i];
                    for (Py_ssize_t j = lo; j < hi; j++) {
                        A[j] = R0 * J0[j] + R1 * J1[j] + R2 * J2[j];
                        kA[j] = kk * A[j];
                    }
                }
            /* M_qq += A_qᵀ (k_c A_q), the upper triangle (mirrored below: the matrix is symmetric; its lower
             * triangle is the same sums with the factors' roles swapped, equal up to rounding) */
            const double *A0 = Aq, *A1 = Aq + nq, *A2 = Aq + 2 * nq, *A3 = Aq + 3 * nq, *A4 = Aq + 4 * nq,
                         *A5 = Aq + 5 * nq;
            const double *K0 = kAq, *K1 = kAq + nq, *K2 = kAq + 2 * nq, *K3 = kAq + 3 * nq, *K4 = kAq + 4 * nq,
                         *K5 = kAq + 5 * nq;
            for (Py_ssize_t i = lo; i < hi; i++) {
                double *Mi = M + i * n;
                const double a0 = A0[i], a1 = A1[i], a2 = A2[i];
                if (ring) {
                    const double a3 = A3[i], a4 = A4[i], a5 = A5[i];
                    for (Py_ssize_t j = i; j < hi; j++)
                        Mi[j] += a0 * K0[j] + a1 * K1[j] + a2 * K2[j] + a3 * K3[j] + a4 * K4[j] + a5 * K5[j];
                } else {
                    for (Py_ssize_t j = i; j < hi; j++) Mi[j] += a0 * K0[j] + a1 * K1[j] + a2 * K2[j];
                }
            }
            for (int a = 0; a < nu; a++) { /* M_uq += A_uᵀ (k_c A_q) */
                double *Ma = M + (nq + a) * n;
                const double u0 = Au[0][a], u1 = Au[1][a], u2 = Au[2][a];
                if (ring) {
                    const double u3 = Au[3][a], u4 = Au[4][a], u5 = Au[5][a];
                    for (Py_ssize_t j = lo; j < hi; j++)
                        Ma[j] += u0 * K0[j] + u1 * K1[j] + u2 * K2[j] + u3 * K3[j] + u4 * K4[j] + u5 * K5[j];
                } else {
                    for (Py_ssize_t j = lo; j < hi; j++) Ma[j] += u0 * K0[j] + u1 * K1[j] + u2 * K2[j];
                }
            }
        }
        for (Py_ssize_t i = 0; i < nq; i++) /* the lower triangle: non-zero only where a cup's support is */
            for (Py_ssize_t j = i + 1; j < rowhi[i]; j++) M[j * n + i] = M[i * n + j];
        for (Py_ssize_t i = 0; i < nq; i++) {
            M[i * n + i] += k[i];
            for (int a = 0; a < nu; a++) M[i * n + nq + a] = -M[(nq + a) * n + i];
            for (int f = 0; f < 2; f++) {
                M[i * n + nq + nu + f] = -Dp[2 * i + f];
                M[(nq + nu + f) * n + i] = Dp[2 * i + f];
            }
        }
    }
    ret = Py_None;
    Py_INCREF(ret);
done:
    PyMem_Free(work);
    for (int i = 0; i < TN; i++)
        if (b[i].held) PyBuffer_Release(&b[i].b);
    return ret;
}

static PyMethodDef methods[] = {
    {"residual", py_residual, METH_VARARGS,
     "residual(q, u, lam, s, load, p, RL, J, c0, r0, B, RL0T, kc, k, D, ring, mb, res, frames, r, w): the STU "
     "hold's residual rows, contact frames, lever arms and cup wrenches, in place"},
    {"tangent", py_tangent, METH_VARARGS,
     "tangent(frames, J, r, kc, k, D, ring, mb, M): the hold's Newton matrix (stu_statics._tangent, no locked "
     "rows) into M"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_hold", "The STU hold's residual (stu_hold).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__hold(void) { return PyModule_Create(&module); }
