/* The STU closing's step (module graspopt._socp_c._closing): the C twin of
 * graspopt/mechanics/stu/closing_energy.py's _box_qp, which stays the reference and serves where the
 * extension is not built.
 *
 *   box_qp(H, g, lo, hi, p)
 *
 * fills p (n) with the minimiser of  ½ pᵀHp + gᵀp  on  Σ p = 0  and  lo <= p <= hi  (lo <= 0 <= hi, H (n, n)
 * positive definite, row-major) by the same primal active set from p = 0: the joints at a bound are fixed
 * there; the equality-constrained step of the free ones goes to the first bound it meets (which joins the
 * fixed set) and, once it is zero, the fixed joint whose multiplier has the wrong sign is released. Returns
 * the number of active-set iterations, or -1 where H's free block is not positive definite (the Python
 * reference raises LinAlgError there).
 *
 * The equality-constrained step is solved by a Cholesky factor of the free block (x = -H⁻¹r, y = H⁻¹1,
 * λ = Σx / Σy, step = x - λ y) where the reference solves the bordered system with LAPACK's LU, so the two
 * agree to rounding (tests/test_stu_closing_kernel.py), not to the bit. Arrays are read through the buffer
 * protocol and must be C-contiguous float64. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"

/* Cholesky factor L (m, m, lower, row-major) of the free block H[free, free]; 0, or -1 if not positive
 * definite */
static int chol(const double *H, Py_ssize_t n, const Py_ssize_t *free, Py_ssize_t m, double *L) {
    for (Py_ssize_t i = 0; i < m; i++) {
        for (Py_ssize_t j = 0; j <= i; j++) {
            double s = H[free[i] * n + free[j]];
            for (Py_ssize_t k = 0; k < j; k++) s -= L[i * m + k] * L[j * m + k];
            if (i == j) {
                if (!(s > 0.0)) return -1;
                L[i * m + i] = sqrt(s);
            } else {
                L[i * m + j] = s / L[j * m + j];
            }
        }
    }
    return 0;
}

/* x = (L Lᵀ)⁻¹ b in place (m) */
static void chol_solve(const double *L, Py_ssize_t m, double *x) {
    for (Py_ssize_t i = 0; i < m; i++) {
        double s = x[i];
        for (Py_ssize_t k = 0; k < i; k++) s -= L[i * m + k] * x[k];
        x[i] = s / L[i * m + i];
    }
    for (Py_ssize_t i = m - 1; i >= 0; i--) {
        double s = x[i];
        for (Py_ssize_t k = i + 1; k < m; k++) s -= L[k * m + i] * x[k];
        x[i] = s / L[i * m + i];
    }
}

static long box_qp_core(const double *H, const double *g, const double *lo, const double *hi, Py_ssize_t n,
                        double *p, double *work, Py_ssize_t *free, int *side) {
    double *r = work, *step = work + n, *x = work + 2 * n, *y = work + 3 * n, *L = work + 4 * n;
    for (Py_ssize_t j = 0; j < n; j++) {
        p[j] = 0.0;
        side[j] = lo[j] >= 0.0 ? -1 : (hi[j] <= 0.0 ? 1 : 0);
    }
    long it;
    for (it = 0; it < 4 * n + 10; it++) {
        Py_ssize_t m = 0;
        for (Py_ssize_t j = 0; j < n; j++)
            if (side[j] == 0) free[m++] = j;
        double rmax = 0.0, pmax = 0.0, lam = 0.0;
        for (Py_ssize_t i = 0; i < n; i++) {
            double s = g[i];
            for (Py_ssize_t j = 0; j < n; j++) s += H[i * n + j] * p[j];
            r[i] = s;
            if (fabs(s) > rmax) rmax = fabs(s);
            if (fabs(p[i]) > pmax) pmax = fabs(p[i]);
            step[i] = 0.0;
        }
        if (m) {
            if (chol(H, n, free, m, L)) return -1;
            for (Py_ssize_t i = 0; i < m; i++) x[i] = -r[free[i]], y[i] = 1.0;
            chol_solve(L, m, x);
            chol_solve(L, m, y);
            double sx = 0.0, sy = 0.0;
            for (Py_ssize_t i = 0; i < m; i++) sx += x[i], sy += y[i];
            lam = sx / sy;
            for (Py_ssize_t i = 0; i < m; i++) step[free[i]] = x[i] - lam * y[i];
        } else {
            double s = 0.0;
            for (Py_ssize_t j = 0; j < n; j++) s += r[j];
            lam = -s / (double)n;
        }
        double smax = 0.0;
        for (Py_ssize_t j = 0; j < n; j++)
            if (fabs(step[j]) > smax) smax = fabs(step[j]);
        if (smax > 1e-14 * (1.0 + pmax)) {
            Py_ssize_t jmin = -1;
            double tmin = INFINITY;
            for (Py_ssize_t j = 0; j < n; j++) {
                if (side[j] != 0) continue;
                double t = step[j] < 0 ? (lo[j] - p[j]) / step[j] : (step[j] > 0 ? (hi[j] - p[j]) / step[j] : INFINITY);
                if (t < tmin) tmin = t, jmin = j;
            }
            if (jmin < 0 || tmin >= 1.0) {
                for (Py_ssize_t j = 0; j < n; j++) p[j] += step[j];
                continue;
            }
            for (Py_ssize_t j = 0; j < n; j++) p[j] += tmin * step[j];
            p[jmin] = step[jmin] < 0 ? lo[jmin] : hi[jmin];
            side[jmin] = step[jmin] < 0 ? -1 : 1;
            continue;
        }
        /* the bounds' multipliers: > 0 holds the joint, < 0 release it */
        Py_ssize_t jrel = -1;
        double mumin = INFINITY;
        int any = 0;
        for (Py_ssize_t j = 0; j < n; j++) {
            if (side[j] == 0) continue;
            any = 1;
            double mu = -(r[j] + lam) * (double)side[j];
            if (mu < mumin) mumin = mu, jrel = j;
        }
        if (!any || mumin >= -1e-12 * (1.0 + rmax)) return it;
        side[jrel] = 0;
    }
    return it;
}

static PyObject *py_box_qp(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *oH, *og, *olo, *ohi, *op;
    if (!PyArg_ParseTuple(args, "OOOOO", &oH, &og, &olo, &ohi, &op)) return NULL;
    Buf bg = {0}, bH = {0}, blo = {0}, bhi = {0}, bp = {0};
    PyObject *out = NULL;
    double *work = NULL;
    Py_ssize_t *free_ = NULL;
    int *side = NULL;
    if (get_buf(og, &bg, 0, -1, "g")) goto done;
    Py_ssize_t n = bg.n;
    if (get_buf(oH, &bH, 0, n * n, "H") || get_buf(olo, &blo, 0, n, "lo") || get_buf(ohi, &bhi, 0, n, "hi") ||
        get_buf(op, &bp, 1, n, "p"))
        goto done;
    work = (double *)malloc(sizeof(double) * (size_t)(4 * n + n * n + 1));
    free_ = (Py_ssize_t *)malloc(sizeof(Py_ssize_t) * (size_t)(n + 1));
    side = (int *)malloc(sizeof(int) * (size_t)(n + 1));
    if (!work || !free_ || !side) {
        PyErr_NoMemory();
        goto done;
    }
    long it = box_qp_core(bH.p, bg.p, blo.p, bhi.p, n, bp.p, work, free_, side);
    out = PyLong_FromLong(it);
done:
    free(work);
    free(free_);
    free(side);
    if (bg.held) PyBuffer_Release(&bg.b);
    if (bH.held) PyBuffer_Release(&bH.b);
    if (blo.held) PyBuffer_Release(&blo.b);
    if (bhi.held) PyBuffer_Release(&bhi.b);
    if (bp.held) PyBuffer_Release(&bp.b);
    return out;
}

static PyMethodDef methods[] = {
    {"box_qp", py_box_qp, METH_VARARGS,
     "box_qp(H, g, lo, hi, p) -> iterations (-1: H's free block not positive definite); p filled in place"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_closing", "The STU closing's step (stu_closing).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__closing(void) { return PyModule_Create(&module); }
