"""The skin's contact rows at a linearisation point (:class:`BodyStatics`) and their algebra on the finger's chain.

A row ``b`` (a skin point's normal, or one of its two tangential springs: :mod:`graspopt.mechanics.stu.body`) acts on
the object through ``U_b`` (6,) and on its own finger's joints through ``a_b = v_bᵀ J_b`` (``v_b`` the row's
direction, ``J_b`` the point's Jacobian). The finger is a planar chain turning about ``e_x``, so for a joint ``j``
proximal to the point (``j <= seg_b``, the point's segment)::

    a_bj = v_b · (e_x × (p_b - o_j)) = c_b · (1, o_y,j, o_z,j),      c_b = (-s v_y p_z + v_z p_y,  -v_z,  s v_y)

(in the right finger's image, ``s`` = +1 right, -1 left: the left finger is the mirror ``y -> -y``), and 0 beyond.
Every row is thus three coefficients ``c_b`` against the joints' origins ``O`` (N, 3), and the sums the statics need
are prefix or suffix sums over the segments::

    (aᵀ w)_j      = o_j · Σ_{seg_b >= j} w_b c_b
    (a δq)_b      = c_b · Σ_{j <= seg_b} o_j δq_j
    (aᵀ K a)_ij   = o_iᵀ S(max(i, j)) o_j,     S(m) = Σ_{seg_b >= m} k_b c_b c_bᵀ

so a point set's terms of the statics matrix cost ``O(nb + N²)`` per finger, not the dense ``O(nb N²)`` (606 rows on
the 100-joint hand). The dense rows ``a`` (nb, nq) are built only where asked for (:attr:`BodyStatics.a`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

try:  # the compiled add_to (graspopt/_socp_c/body_kernels.c); the NumPy form below is its reference
    from graspopt._socp_c import _body
except ImportError:  # pragma: no cover - only on a broken install
    _body = None

__all__ = ["BodyStatics", "chain_coefficients"]

#: a skin point whose tangential force is this close to its cone in a hold slides there in the linearised statics
#: (:meth:`BodyStatics.elastoplastic`; chosen: the smooth law reaches 0.95 at three times the elastic slip)
SLIDE_RATIO = 0.95


def chain_coefficients(v: np.ndarray, py: np.ndarray, pz: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """The rows' coefficients ``c_b`` (k, 3) (module docstring) for directions ``v`` (k, 3) at points whose right-finger
    images are ``(py, pz)`` (k,), ``sign`` (k,) +1 on the right finger and -1 on the left."""
    c = np.empty((len(v), 3))
    sy = sign * v[:, 1]
    c[:, 0] = -sy * pz + v[:, 2] * py
    c[:, 1] = -v[:, 2]
    c[:, 2] = sy
    return c


def _suffix(seg: np.ndarray, X: np.ndarray, N: int) -> np.ndarray:
    """``S`` (N, ...) with ``S[m] = Σ_{seg_b >= m} X_b`` over the rows of ``X`` (k, ...)."""
    S = np.zeros((N,) + X.shape[1:])
    np.add.at(S, seg, X)
    return np.cumsum(S[::-1], axis=0)[::-1]


def _sym_block(S: np.ndarray, O: np.ndarray) -> np.ndarray:
    """``B[i, j] = o_iᵀ S[max(i, j)] o_j`` (N, N) for ``S`` (N, 3, 3), ``O`` (N, 3) (either symmetry of ``S``)."""
    up = np.einsum("ia,jab,jb->ij", O, S, O)  # o_iᵀ S[j] o_j: the entries i <= j
    lo = np.einsum("ia,iab,jb->ij", O, S, O)  # o_iᵀ S[i] o_j: the entries i > j
    return np.triu(up) + np.tril(lo, -1)


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class BodyStatics:
    """The active body points' rows at a linearisation point: ``U`` (nb, 6), ``k`` (nb,) [N/m] their tangent
    stiffness, ``w_ref`` (nb,) their forces there (``<= 0``: compressive), ``index`` (nb,) the points' indices in the
    :class:`~graspopt.mechanics.stu.body.BodyModel`; their joint rows ``a`` (nb, nq) ``v_bᵀ J_b`` in the chain's form
    (module docstring): ``coef`` (nb, 3), ``seg`` (nb,) each row's segment, ``side`` (nb,) its finger (0 right, 1
    left), ``origins`` (2, N, 3) each finger's ``(1, o_y,j, o_z,j)`` and ``joints`` (2, N) their q indices, of
    ``nq`` joints."""

    U: np.ndarray
    k: np.ndarray
    w_ref: np.ndarray
    index: np.ndarray
    coef: np.ndarray
    seg: np.ndarray
    side: np.ndarray
    origins: np.ndarray
    joints: np.ndarray
    nq: int
    #: (nb,) each row's component: 0 the normal, 1 and 2 the skin's tangential springs (``None``: all normal)
    comp: np.ndarray | None = None
    #: (nb,) a tangential row's rate per unit of its point's normal displacement [N/m] (the Coulomb cap ``μ |w_b|``
    #: grows with the push: a saturated point's friction follows it; 0 for the normal rows), or ``None``
    couple: np.ndarray | None = None

    @property
    def nb(self) -> int:
        return int(self.w_ref.size)

    @cached_property
    def _sides(self) -> tuple[np.ndarray, np.ndarray]:
        return np.flatnonzero(self.side == 0), np.flatnonzero(self.side == 1)

    @cached_property
    def a(self) -> np.ndarray:
        """The dense joint rows (nb, nq) ``v_bᵀ J_b``."""
        a = np.zeros((self.nb, self.nq))
        N = self.origins.shape[1]
        for s, rows in enumerate(self._sides):
            if rows.size:
                vals = self.coef[rows] @ self.origins[s].T  # (r, N)
                a[rows[:, None], self.joints[s][None, :]] = vals * (np.arange(N)[None, :] <= self.seg[rows, None])
        return a

    def a_T(self, w: np.ndarray) -> np.ndarray:
        """``aᵀ w`` (nq,) or (nq, c) for ``w`` (nb,) or (nb, c)."""
        w = np.asarray(w, dtype=float)
        out = np.zeros((self.nq,) + w.shape[1:])
        N = self.origins.shape[1]
        for s, rows in enumerate(self._sides):
            if rows.size:
                X = self.coef[rows][:, :, None] * w[rows].reshape(rows.size, 1, -1)  # (r, 3, c)
                S = _suffix(self.seg[rows], X, N)
                out[self.joints[s]] = np.einsum("ja,jac->jc", self.origins[s], S).reshape((N,) + w.shape[1:])
        return out

    def a_dot(self, dq: np.ndarray) -> np.ndarray:
        """``a δq`` (nb,) or (nb, c) for ``dq`` (nq,) or (nq, c)."""
        dq = np.asarray(dq, dtype=float)
        out = np.zeros((self.nb,) + dq.shape[1:])
        for s, rows in enumerate(self._sides):
            if rows.size:
                D = self.origins[s][:, :, None] * dq[self.joints[s]].reshape(self.origins.shape[1], 1, -1)
                C = np.cumsum(D, axis=0)  # Σ_{j <= m} o_j δq_j
                out[rows] = np.einsum("ra,rac->rc", self.coef[rows], C[self.seg[rows]]).reshape(
                    (rows.size,) + dq.shape[1:]
                )
        return out

    @cached_property
    def pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """The coupled rows and the positions of their points' normal rows (those present in this set)."""
        if self.couple is None or not self.nb:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        rows = np.flatnonzero(self.couple != 0.0)
        normal = np.flatnonzero(self.comp == 0)
        pos = np.full(int(self.index.max()) + 1, -1)
        pos[self.index[normal]] = normal
        nrm = pos[self.index[rows]]
        keep = nrm >= 0
        return rows[keep], nrm[keep]

    def rate(self, dq: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The rows' force changes (nb,) or (nb, c) for joint and object displacements ``dq`` (nq,) or (nq, c) and
        ``u`` (nu,) or (nu, c): ``k (a dq - U u)``, and a coupled row's ``couple`` times its point's normal
        displacement."""
        nu = u.shape[0]
        disp = self.a_dot(dq) - self.U[:, :nu] @ u
        k = self.k if disp.ndim == 1 else self.k[:, None]
        out = k * disp
        rows, nrm = self.pairs
        if rows.size:
            c = self.couple[rows] if disp.ndim == 1 else self.couple[rows, None]
            out[rows] += c * disp[nrm]
        return out

    @property
    def normal(self) -> np.ndarray:
        """(nb,) bool: the normal rows (the unilateral contacts)."""
        return np.ones(self.nb, dtype=bool) if self.comp is None else self.comp == 0

    def rows_of(self, pos: int) -> np.ndarray:
        """The rows of the point whose normal row is at position ``pos`` (its tangential rows with it)."""
        if self.comp is None:
            return np.array([pos])
        return np.flatnonzero(self.index == self.index[pos])

    def elastoplastic(self, mu: float, kt: float) -> BodyStatics:
        """These rows as the linearised statics take them at a hold (the hold's own rows are the smooth law's tangent,
        for its Newton iteration): a point within :data:`SLIDE_RATIO` of its cone **sticks**, its tangential springs
        ``k_t`` elastic from its force there; one on it **slides** along its force's direction ``ê``: its rows turned
        to ``(ê, ê⊥)``, the first with its friction following its push (stiffness 0, ``couple`` ``-μ k_b``), the
        second elastic (``k_t``, force 0: the slip's direction turns with the motion across it)."""
        if self.comp is None or mu <= 0.0:
            return self
        coef, U, k, w = self.coef.copy(), self.U.copy(), self.k.copy(), self.w_ref.copy()
        c = np.zeros(self.nb) if self.couple is None else self.couple.copy()
        # a point's tangential rows come in pairs (t1, t2) after the normal rows (BodyModel.linear)
        t1 = np.flatnonzero(self.comp == 1)
        t1 = t1[(t1 + 1 < self.nb)]
        t1 = t1[self.comp[t1 + 1] == 2]
        t1 = t1[self.index[t1 + 1] == self.index[t1]]
        normal = np.flatnonzero(self.comp == 0)
        pos = np.full(int(self.index.max()) + 1, -1)
        pos[self.index[normal]] = normal
        nrm = pos[self.index[t1]]
        t1, nrm = t1[nrm >= 0], nrm[nrm >= 0]
        t2 = t1 + 1
        k[t1], k[t2], c[t1], c[t2] = kt, kt, 0.0, 0.0
        f1, f2 = w[t1], w[t2]
        push = np.maximum(-w[nrm], 0.0)
        mag = np.hypot(f1, f2)
        slide = (push > 0.0) & (mag >= SLIDE_RATIO * mu * push)
        if np.any(slide):
            i1, i2, m = t1[slide], t2[slide], mag[slide]
            e1, e2 = f1[slide] / m, f2[slide] / m  # rows: ê, ê⊥ in the (t1, t2) basis
            for X in (coef, U):
                x1, x2 = X[i1].copy(), X[i2]
                X[i1] = e1[:, None] * x1 + e2[:, None] * x2
                X[i2] = -e2[:, None] * x1 + e1[:, None] * x2
            k[i1], c[i1] = 0.0, -mu * self.k[nrm[slide]]
            w[i1], w[i2] = m, 0.0
        return replace(self, coef=coef, U=U, k=k, w_ref=w, couple=c)

    def subset(self, idx: Any) -> BodyStatics:
        """The rows ``idx`` (positions in this set)."""
        i = np.asarray(idx, dtype=int)
        return replace(self, U=self.U[i], k=self.k[i], w_ref=self.w_ref[i], index=self.index[i], coef=self.coef[i],
                       seg=self.seg[i], side=self.side[i], comp=None if self.comp is None else self.comp[i],
                       couple=None if self.couple is None else self.couple[i])  # fmt: skip

    def matrix(self, n: int, nq: int, nu: int) -> np.ndarray:
        """These points' terms (n, n) of the statics matrix (:func:`~graspopt.mechanics.stu.statics.tangent_system`)."""
        M = np.zeros((n, n))
        self.add_to(M, nq, nu)
        return M

    def add_to(self, M: np.ndarray, nq: int, nu: int, compiled: bool = True) -> None:
        """In place: these rows' terms of the statics matrix ``M`` (unknowns ``(δq, u, λ)``; the contacts' form
        ``w_b = k_b (a_b δq - U_b u)``): ``aᵀ K a`` and ``Uᵀ K a`` by the chain's suffix sums (module docstring), the
        coupled rows' ``aᵀ C a_n`` and its ``U`` terms likewise (a row and its point's normal row share the segment).
        Each point acts on its own finger's joints only, so the ``q q`` block stays block-diagonal per finger.
        ``compiled``: by ``graspopt._socp_c._body.add`` where it is built (the same sums, to rounding), else the
        NumPy form."""
        if compiled and _body is not None and M.flags.c_contiguous and M.dtype == np.float64:
            rows, nrm = self.pairs
            pairs = np.stack([rows, nrm, self.couple[rows] if rows.size else np.zeros(0)], axis=1).astype(float)
            f64 = np.ascontiguousarray
            _body.add(M, f64(self.coef, dtype=float), f64(self.seg, dtype=float), f64(self.side, dtype=float),
                      f64(self.k, dtype=float), f64(self.U, dtype=float), f64(pairs), f64(self.origins, dtype=float),
                      f64(self.joints, dtype=float), int(nq), int(nu))  # fmt: skip
            return
        N = self.origins.shape[1]
        U = self.U[:, :nu]
        uo = slice(nq, nq + nu)
        rows_c, nrm = self.pairs
        for s, rows in enumerate(self._sides):
            if not rows.size:
                continue
            O, jx, sg = self.origins[s], self.joints[s], self.seg[rows]
            c, kk = self.coef[rows], self.k[rows]
            kc = kk[:, None] * c
            blk = np.ix_(jx, jx)
            M[blk] += _sym_block(_suffix(sg, kc[:, :, None] * c[:, None, :], N), O)
            G = _suffix(sg, U[rows][:, :, None] * kc[:, None, :], N)  # Σ k_b U_b c_bᵀ (N, nu, 3)
            uq = np.einsum("jua,ja->uj", G, O)
            M[uo, jx] += uq
            M[jx, uo] -= uq.T
            if rows_c.size:
                on = self.side[rows_c] == s
                if np.any(on):
                    lr, nr = rows_c[on], nrm[on]
                    cl, cn = self.coef[lr], self.couple[lr][:, None] * self.coef[nr]
                    sl = self.seg[lr]
                    M[blk] += _sym_block(_suffix(sl, cl[:, :, None] * cn[:, None, :], N), O)
                    Gc = _suffix(sl, U[lr][:, :, None] * cn[:, None, :], N)  # Σ U_l (c a_n)ᵀ
                    M[uo, jx] += np.einsum("jua,ja->uj", Gc, O)
                    Hc = _suffix(sl, cl[:, :, None] * (self.couple[lr][:, None] * U[nr])[:, None, :], N)
                    M[jx, uo] -= np.einsum("ja,jau->ju", O, Hc)
        M[uo, uo] -= np.einsum("bi,bj->ij", U, self.k[:, None] * U)
        if rows_c.size:
            M[uo, uo] -= np.einsum("bi,bj->ij", U[rows_c], self.couple[rows_c][:, None] * U[nrm])
