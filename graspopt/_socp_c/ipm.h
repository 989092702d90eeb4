/* The shared state of the compiled conic IPM and its KKT linear algebra (kkt.c); the method itself is
 * ipm.c, the Python-facing data kernels values.c. See ipm.c's header for the algorithm. */
#ifndef GRASPOPT_SOCP_IPM_H
#define GRASPOPT_SOCP_IPM_H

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
    double *Av; /* current A values (equilibrated) */
    double *D, *E; /* Ruiz equilibration: columns (n) and rows (rows); A_eq = diag(E) A diag(D) */
    int equil;     /* most rounds of equilibration per solve (0: none) */
} IPM;

/* kkt.c: set-up (elimination order, fixed fill pattern, work arrays) and the KKT system */
int ipm_setup(IPM *w, int n, const long long *indptr, const long long *indices, int p, int l, int nsoc,
              const long long *socdims);
void ipm_free(IPM *w);
void kkt_fill_const(IPM *w);                  /* A and the +-delta diagonal, once per solve */
void kkt_fill(IPM *w);                        /* plus -W'W on the cone block, once per iteration */
int ldl_factor(IPM *w);                       /* L D L' with the fixed pattern; -1 on a non-finite pivot */
void kkt_solve(IPM *w, const double *rhs, double *sol);
void kkt_solve2(IPM *w, const double *r1, const double *r2, double *s1, double *s2);
void equilibrate(IPM *w); /* scale Av, beq, h, cv in place (Ruiz, infinity norms); D, E kept for unscaling */

/* ipm.c: one solve (data copied in, equilibrated, solved, unscaled into xo, zo, so); the status code */
int ipm_solve(IPM *w, const double *Av, const double *b, const double *c, double *xo, double *zo, double *so,
              int *iters);

#endif
