/* The STU skin's rows in the statics matrix (module graspopt._socp_c._body): the C twin of
 * graspopt/mechanics/stu/body_statics.py's BodyStatics.add_to (its NumPy form stays the reference, and serves where
 * the extension is not built).
 *
 *   add(M, coef, seg, side, k, U, pairs, origins, joints, nq, nu)
 *
 * adds into M (n, n) the rows' terms: a row b acts on its finger's joints j <= seg[b] through
 * a_bj = coef[b] . origins[side[b], j] and on the object through U[b, :nu]; with K = diag(k),
 *
 *   M_qq += aᵀ K a,   M_uq += Uᵀ K a,   M_qu -= (Uᵀ K a)ᵀ,   M_uu -= Uᵀ K U,
 *
 * and for each coupled pair (l, m, c) of pairs (p, 3: row l, its point's normal row m, the rate c; a point's rows
 * share its segment and finger) M_qq += c a_lᵀ a_m, M_uq += c U_lᵀ a_m, M_qu -= c a_lᵀ U_m, M_uu -= c U_lᵀ U_m.
 * The joint sums are suffix sums over the segments, S(m) = sum over seg_b >= m (body_statics' module docstring).
 * seg, side and pairs[:, :2] come as float64 holding integers; joints (2, N) the q indices of each finger's joints.
 * Arrays are read through the buffer protocol and must be C-contiguous float64. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#include "buf.h"

enum { B_M, B_COEF, B_SEG, B_SIDE, B_K, B_U, B_PAIRS, B_O, B_J, BN };

static PyObject *py_add(PyObject *self, PyObject *args) {
    PyObject *o[BN];
    Py_ssize_t nq, nu;
    if (!PyArg_ParseTuple(args, "OOOOOOOOOnn", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8], &nq,
                          &nu))
        return NULL;
    Buf b[BN];
    memset(b, 0, sizeof b);
    PyObject *ret = NULL;
    double *work = NULL;
    static const char *names[BN] = {"M", "coef", "seg", "side", "k", "U", "pairs", "origins", "joints"};
    for (int i = 0; i < BN; i++)
        if (get_buf(o[i], &b[i], i == B_M, -1, names[i])) goto done;
    const Py_ssize_t nb = b[B_K].n, N = b[B_O].n / 6, np_ = b[B_PAIRS].n / 3;
    const Py_ssize_t n = (Py_ssize_t)llround(sqrt((double)b[B_M].n));
    if (n * n != b[B_M].n || nu < 0 || nu > 6 || nq < 0 || nq + nu > n || b[B_COEF].n != 3 * nb ||
        b[B_SEG].n != nb || b[B_SIDE].n != nb || b[B_U].n != 6 * nb || b[B_J].n != 2 * N || b[B_O].n != 6 * N) {
        PyErr_SetString(PyExc_ValueError, "add: inconsistent shapes");
        goto done;
    }
    double *M = b[B_M].p;
    const double *coef = b[B_COEF].p, *seg = b[B_SEG].p, *side = b[B_SIDE].p, *k = b[B_K].p, *U = b[B_U].p,
                 *pr = b[B_PAIRS].p, *O = b[B_O].p, *jt = b[B_J].p;
    for (Py_ssize_t i = 0; i < nb; i++)
        if (seg[i] < 0 || seg[i] >= N || (side[i] != 0.0 && side[i] != 1.0)) {
            PyErr_SetString(PyExc_ValueError, "add: a row's segment or side is out of range");
            goto done;
        }
    for (Py_ssize_t i = 0; i < 2 * N; i++)
        if (jt[i] < 0 || jt[i] >= nq) {
            PyErr_SetString(PyExc_ValueError, "add: a joint index is out of range");
            goto done;
        }
    for (Py_ssize_t i = 0; i < np_; i++)
        if (pr[3 * i] < 0 || pr[3 * i] >= nb || pr[3 * i + 1] < 0 || pr[3 * i + 1] >= nb) {
            PyErr_SetString(PyExc_ValueError, "add: a pair's row is out of range");
            goto done;
        }
    /* per segment: S (3 x 3), G (nu x 3), Sc (3 x 3), Gc (nu x 3), Hc (3 x nu) */
    const Py_ssize_t per = 9 + 3 * nu + 9 + 3 * nu + 3 * nu;
    work = PyMem_Calloc((size_t)(N * per), sizeof(double));
    if (!work) {
        PyErr_NoMemory();
        goto done;
    }
    for (int s = 0; s < 2; s++) {
        memset(work, 0, sizeof(double) * (size_t)(N * per));
        int any = 0, anyc = 0;
        for (Py_ssize_t r = 0; r < nb; r++) {
            if ((int)side[r] != s) continue;
            any = 1;
            double *w = work + (Py_ssize_t)seg[r] * per;
            const double *c = coef + 3 * r, *Ur = U + 6 * r;
            const double kc[3] = {k[r] * c[0], k[r] * c[1], k[r] * c[2]};
            for (int a = 0; a < 3; a++)
                for (int e = 0; e < 3; e++) w[3 * a + e] += kc[a] * c[e];
            for (int u = 0; u < nu; u++)
                for (int e = 0; e < 3; e++) w[9 + 3 * u + e] += Ur[u] * kc[e];
        }
        for (Py_ssize_t p = 0; p < np_; p++) {
            const Py_ssize_t l = (Py_ssize_t)pr[3 * p], m = (Py_ssize_t)pr[3 * p + 1];
            if ((int)side[l] != s) continue;
            anyc = 1;
            const double cc = pr[3 * p + 2];
            double *w = work + (Py_ssize_t)seg[l] * per + 9 + 3 * nu;
            const double *cl = coef + 3 * l, *Ul = U + 6 * l, *Um = U + 6 * m;
            const double cn[3] = {cc * coef[3 * m], cc * coef[3 * m + 1], cc * coef[3 * m + 2]};
            for (int a = 0; a < 3; a++)
                for (int e = 0; e < 3; e++) w[3 * a + e] += cl[a] * cn[e];
            for (int u = 0; u < nu; u++)
                for (int e = 0; e < 3; e++) w[9 + 3 * u + e] += Ul[u] * cn[e];
            for (int a = 0; a < 3; a++)
                for (int u = 0; u < nu; u++) w[9 + 3 * nu + nu * a + u] += cl[a] * (cc * Um[u]);
        }
        if (!any) continue;
        for (Py_ssize_t j = N - 2; j >= 0; j--) /* suffix sums */
            for (Py_ssize_t e = 0; e < per; e++) work[j * per + e] += work[(j + 1) * per + e];
        const double *Os = O + 3 * N * s, *js = jt + N * s;
        for (Py_ssize_t j = 0; j < N; j++) {
            const double *w = work + j * per, *oj = Os + 3 * j;
            const Py_ssize_t qj = (Py_ssize_t)js[j];
            double So[3], Sco[3], oS[3]; /* S[j] o_j, Sc[j] o_j, Sc[j]ᵀ o_j */
            for (int a = 0; a < 3; a++) {
                So[a] = w[3 * a] * oj[0] + w[3 * a + 1] * oj[1] + w[3 * a + 2] * oj[2];
                Sco[a] = w[9 + 3 * nu + 3 * a] * oj[0] + w[9 + 3 * nu + 3 * a + 1] * oj[1] +
                         w[9 + 3 * nu + 3 * a + 2] * oj[2];
                oS[a] = w[9 + 3 * nu + a] * oj[0] + w[9 + 3 * nu + 3 + a] * oj[1] + w[9 + 3 * nu + 6 + a] * oj[2];
            }
            for (Py_ssize_t i = 0; i <= j; i++) {
                const double *oi = Os + 3 * i;
                const Py_ssize_t qi = (Py_ssize_t)js[i];
                const double v = oi[0] * So[0] + oi[1] * So[1] + oi[2] * So[2];
                M[qi * n + qj] += v;
                if (i != j) M[qj * n + qi] += v;
                if (anyc) {
                    M[qi * n + qj] += oi[0] * Sco[0] + oi[1] * Sco[1] + oi[2] * Sco[2]; /* o_iᵀ Sc[j] o_j, i <= j */
                    if (i != j) M[qj * n + qi] += oi[0] * oS[0] + oi[1] * oS[1] + oi[2] * oS[2]; /* o_jᵀ Sc[j] o_i */
                }
            }
            for (int u = 0; u < nu; u++) {
                const double *g = w + 9 + 3 * u, *gc = w + 18 + 3 * nu + 3 * u;
                const double uq = g[0] * oj[0] + g[1] * oj[1] + g[2] * oj[2];
                M[(nq + u) * n + qj] += uq;
                M[qj * n + nq + u] -= uq;
                if (anyc) {
                    M[(nq + u) * n + qj] += gc[0] * oj[0] + gc[1] * oj[1] + gc[2] * oj[2];
                    const double *h = w + 18 + 6 * nu;
                    M[qj * n + nq + u] -= oj[0] * h[u] + oj[1] * h[nu + u] + oj[2] * h[2 * nu + u];
                }
            }
        }
    }
    for (Py_ssize_t r = 0; r < nb; r++) /* M_uu -= Uᵀ K U */
        for (int a = 0; a < nu; a++)
            for (int e = 0; e < nu; e++) M[(nq + a) * n + nq + e] -= U[6 * r + a] * (k[r] * U[6 * r + e]);
    for (Py_ssize_t p = 0; p < np_; p++) {
        const Py_ssize_t l = (Py_ssize_t)pr[3 * p], m = (Py_ssize_t)pr[3 * p + 1];
        for (int a = 0; a < nu; a++)
            for (int e = 0; e < nu; e++) M[(nq + a) * n + nq + e] -= U[6 * l + a] * (pr[3 * p + 2] * U[6 * m + e]);
    }
    ret = Py_None;
    Py_INCREF(ret);
done:
    PyMem_Free(work);
    for (int i = 0; i < BN; i++)
        if (b[i].held) PyBuffer_Release(&b[i].b);
    return ret;
}

static PyMethodDef methods[] = {
    {"add", py_add, METH_VARARGS,
     "add(M, coef, seg, side, k, U, pairs, origins, joints, nq, nu): the skin rows' terms of the STU statics "
     "matrix, into M"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_body", "The STU skin's rows (stu_body).", -1, methods};

PyMODINIT_FUNC PyInit__body(void) { return PyModule_Create(&module); }
