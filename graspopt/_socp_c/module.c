/* The Python face of the conic IPM (module graspopt._socp_c._ipm): the Solver type (set-up once, solve
 * and solve_batch many times) and the data kernels of values.c. See ipm.c for the method. */
#include "values.h" /* Python.h first */

#include "ipm.h"

/* ------------------------------------------------------------------ Python wrapper */

typedef struct {
    PyObject_HEAD IPM w;
    int ready;
} SolverObject;

static void Solver_dealloc(SolverObject *self) {
    if (self->ready) ipm_free(&self->w);
    Py_TYPE(self)->tp_free((PyObject *)self);
}


static int Solver_init(SolverObject *self, PyObject *args, PyObject *kw) {
    static char *kwlist[] = {"n",      "indptr", "indices", "p",      "l",       "socdims",     "feastol",
                             "abstol", "reltol", "maxit",   "delta", "refine", "verbose", "equilibrate", NULL};
    int n, p, l, maxit = 60, nref = 3, verbose = 0, equil = 4;
    double feastol = 1e-8, abstol = 1e-8, reltol = 1e-8, delta = 1e-9;
    PyObject *oip, *oix, *osd;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iOOiiO|dddidiii", kwlist, &n, &oip, &oix, &p, &l, &osd, &feastol,
                                     &abstol, &reltol, &maxit, &delta, &nref, &verbose, &equil))
        return -1;
    Py_buffer bip, bix, bsd;
    if (socp_get_buf(oip, &bip, (Py_ssize_t)(n + 1) * 8, 0, "indptr")) return -1;
    long long nnz = ((long long *)bip.buf)[n];
    if (socp_get_buf(oix, &bix, (Py_ssize_t)nnz * 8, 0, "indices")) {
        PyBuffer_Release(&bip);
        return -1;
    }
    if (socp_get_buf(osd, &bsd, 0, 0, "socdims")) {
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
    self->w.equil = equil < 0 ? 0 : equil;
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
    if (socp_get_buf(oa, &ba, (Py_ssize_t)w->nnz * 8, 0, "A values")) return NULL;
    if (socp_get_buf(ob, &bb, (Py_ssize_t)w->rows * 8, 0, "b")) goto e1;
    if (socp_get_buf(oc, &bc, (Py_ssize_t)w->n * 8, 0, "c")) goto e2;
    if (socp_get_buf(ox, &bx, (Py_ssize_t)w->n * 8, 1, "x")) goto e3;
    if (socp_get_buf(oz, &bz, (Py_ssize_t)w->rows * 8, 1, "z")) goto e4;
    if (socp_get_buf(os, &bs, (Py_ssize_t)w->rows * 8, 1, "s")) goto e5;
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
        if (socp_get_buf(objs[k], &bf[k], need[k], k >= 3, names[k])) break;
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
