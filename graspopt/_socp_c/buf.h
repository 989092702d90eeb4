/* A float64 array read through the buffer protocol (the STU kernels' arguments: hold_kernels.c,
 * closing_kernels.c). Include after <Python.h>. */
#ifndef GRASPOPT_BUF_H
#define GRASPOPT_BUF_H
#include <string.h>

typedef struct {
    Py_buffer b;
    double *p;
    Py_ssize_t n; /* number of doubles */
    int held;
} Buf;

/* v: the C-contiguous float64 buffer of o (writable on request) with n doubles (n < 0: any); 0, or -1 with a
 * Python ValueError set */
static int get_buf(PyObject *o, Buf *v, int writable, Py_ssize_t n, const char *what) {
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(o, &v->b, flags)) return -1;
    v->held = 1;
    const char *f = v->b.format;
    if (v->b.itemsize != 8 || (f && strcmp(f, "d") != 0 && strcmp(f, "<d") != 0 && strcmp(f, "=d") != 0)) {
        PyErr_Format(PyExc_ValueError, "%s: expected a float64 array", what);
        return -1;
    }
    v->p = (double *)v->b.buf;
    v->n = v->b.len / 8;
    if (n >= 0 && v->n != n) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values, got %zd", what, n, v->n);
        return -1;
    }
    return 0;
}

#endif
