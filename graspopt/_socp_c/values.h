/* Data kernels of FastSOCP's conic form (values.c): grasp-map columns and the A/b values of many
 * problems, plus the buffer helper shared with the Solver type. */
#ifndef GRASPOPT_SOCP_VALUES_H
#define GRASPOPT_SOCP_VALUES_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

int socp_get_buf(PyObject *o, Py_buffer *v, Py_ssize_t nbytes_min, int writable, const char *what);
PyObject *mod_wrench(PyObject *self, PyObject *args);
PyObject *mod_values(PyObject *self, PyObject *args);

#endif
