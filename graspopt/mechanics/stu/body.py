"""The STU finger's body in contact with the object: the skin's unilateral contacts in the finger statics (issue 23).

Only the cups are springs between the finger and the object in :mod:`graspopt.mechanics.stu.statics`; without more,
nothing keeps the rest of the finger out of the object, and in a BOHE hold the free tip beyond the tip cups (the
tendon closes every joint, anchored at the tip) curls 3-4 mm into it. Here the skin's centre line is a row of
contact points, sampled as :func:`graspopt.mechanics.stu.formation.finger_chain` samples it (each segment's start and
middle and the tip, on the skin surface ``h / 2 + SKIN_THICKNESS`` inside the board's mid-plane, both fingers).

**Model** (per point b, the object's outward normal ``n_b`` at the point, its gap ``g_b`` to the surface)::

    w_b = k_b min(g_b - g_b0, 0)              (the object's force on the finger along n_b is -w_b >= 0; on the object w_b n_b)

(its kink rounded over :data:`BODY_ROUND_M`, 1 µm)

- ``k_b`` (:data:`BODY_STIFFNESS_N_PER_M`, 1e6 N/m per point: 1 µm per newton) stands for a hard contact, as the
  closing of :mod:`graspopt.mechanics.stu.formation` and MuJoCo's 2 ms contacts of the board and skin
  (:mod:`graspopt.validation.mujoco.stu_scene`) treat it: chosen, not measured (the 1.5 mm silicone skin is softer;
  its compression is left out).
- ``g_b0 = min(g_b(q_w), 0)``: the wrap's own overlap of a point (the chain's 2 mm chords cut the wrapped circle by a
  few µm) is its rest contact, so the wrap touches with zero force as the cups do.
- **Friction** (``skin_friction``, :func:`with_friction`): a point sticks on the object where it meets it, its
  anchor the object's surface point nearest it at the formed reference (moving with the object's displacement and
  rotation; a point in contact there is on it); the skin's tangential spring ``k_t`` (:data:`SKIN_TANGENT_STIFFNESS_N_PER_M`) between the point and its
  anchor, saturated on the Coulomb cone ``|f_t| <= μ |w_b|`` (the object's friction, as the lips'; a smooth
  saturation, :func:`_saturate`: the skin slides where its spring would leave the cone). Two more rows per point
  (``comp`` 1 the in-plane tangent ``t1 = e_x × n`` normalised, 2 ``t2 = n × t1``) in the cups' form
  ``w = k (a δq - U u)`` with ``U = [t, r_A × t]``, so the linear statics carry them as they carry the normal rows.
  Without it (the default, a named simplification: **frictionless**) the body adds stiffness and normal force but
  no tangential hold. Named simplifications of the friction: a point that touches only after the reference (the
  winding presses more of the skin on) sticks where it was nearest the object at the reference, not where it
  touched; the tangent's off-diagonal terms and its dependence on the normal force are left out (the hold's
  Broyden updates pick them up; the linearised statics keep each point's diagonal stiffness there).
- The surface is the object's at its displaced centre (a sphere, or a cylinder along x; the cylinder's tilt by the
  object's small rotation is left out). A normal through the centre (sphere) or the axis (cylinder) has no moment
  about the centre for points in the finger plane.
- In the nonlinear statics the points are active where ``g_b < g_b0`` (a penalty: the semismooth Newton iteration
  of :mod:`graspopt.mechanics.stu.hold` carries the active set); the statics linearised at a hold keep the active
  points as one-component contacts of the cup form ``w_b = w_b,ref + k_b (a_b δq - U_b u)`` (``a_b = n_bᵀ J_b``,
  ``U_b = [n_bᵀ, (r_b × n_b)ᵀ]``), bilateral as the linearised cups are; the certificate checks that each stays
  compressive (``w_b <= 0``) in every certified state.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

__all__ = [
    "BODY_STIFFNESS_N_PER_M",
    "SKIN_TANGENT_STIFFNESS_N_PER_M",
    "BodyModel",
    "BodyStatics",
    "body_model",
    "surface_point",
    "tangent_basis",
    "with_friction",
]

#: the skin's contact stiffness per sample point [N/m] (chosen: a hard contact, 1 µm per newton; module docstring)
BODY_STIFFNESS_N_PER_M = 1.0e6
#: the contact law's kink is rounded over this overlap [m] (a C¹ force, so that Newton's method and the successive
#: linearisation see a continuous stiffness; 0.5 N per point at full stiffness)
BODY_ROUND_M = 2.0e-5
#: the skin's tangential contact stiffness per sample point [N/m] (chosen: the normal's, a hard stick as MuJoCo's
#: friction rows at impratio 1e4; the 1.5 mm silicone's own shear compliance is left out, as its compression is)
SKIN_TANGENT_STIFFNESS_N_PER_M = 1.0e6
#: the exponent of the tangential spring's smooth saturation (:func:`_saturate`: 0.71 of the cone where the linear
#: spring would reach it, 0.89 at twice that slip; chosen: at ``k_t`` the knee spans a few µm of slip, and the hold
#: with the lips stuck does not converge with a sharper knee, 4 or 8, on the soccer ball)
SATURATION_EXPONENT = 2.0
#: a skin point whose tangential force is this close to its cone in a hold slides there in the linearised statics
#: (:meth:`BodyStatics.elastoplastic`; chosen: the smooth law reaches 0.95 at three times the elastic slip)
SLIDE_RATIO = 0.95


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class BodyStatics:
    """The active body points at a linearisation point: ``a`` (nb, nq) ``n_bᵀ J_b``, ``U`` (nb, 6), ``k`` (nb,) [N/m]
    their tangent stiffness,
    ``w_ref`` (nb,) their forces there (``<= 0``: compressive), ``index`` (nb,) the points' indices in the
    :class:`BodyModel`."""

    a: np.ndarray
    U: np.ndarray
    k: np.ndarray
    w_ref: np.ndarray
    index: np.ndarray
    #: (nb,) each row's component: 0 the normal, 1 and 2 the skin's tangential springs (``None``: all normal)
    comp: np.ndarray | None = None
    #: (nb,) a tangential row's rate per unit of its point's normal displacement [N/m] (the Coulomb cap ``μ |w_b|``
    #: grows with the push: a saturated point's friction follows it; 0 for the normal rows), or ``None``
    couple: np.ndarray | None = None

    @cached_property
    def pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """The coupled rows and the positions of their points' normal rows (those present in this set)."""
        if self.couple is None:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        rows = np.flatnonzero(self.couple != 0.0)
        pos = {int(i): j for j, i in enumerate(self.index) if self.comp[j] == 0}
        keep = [(r, pos[int(self.index[r])]) for r in rows if int(self.index[r]) in pos]
        if not keep:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        r, n = zip(*keep, strict=True)
        return np.array(r, dtype=int), np.array(n, dtype=int)

    def rate(self, dq: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The rows' force changes (nb,) or (nb, c) for joint and object displacements ``dq`` (nq,) or (nq, c) and
        ``u`` (nu,) or (nu, c): ``k (a dq - U u)``, and a coupled row's ``couple`` times its point's normal
        displacement."""
        nu = u.shape[0]
        disp = self.a @ dq - self.U[:, :nu] @ u
        k = self.k if disp.ndim == 1 else self.k[:, None]
        out = k * disp
        rows, nrm = self.pairs
        if rows.size:
            c = self.couple[rows] if disp.ndim == 1 else self.couple[rows, None]
            out[rows] += c * disp[nrm]
        return out

    @property
    def nb(self) -> int:
        return int(self.w_ref.size)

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
        a, U, k, w = self.a.copy(), self.U.copy(), self.k.copy(), self.w_ref.copy()
        c = np.zeros(self.nb) if self.couple is None else self.couple.copy()
        for n in np.flatnonzero(self.comp == 0):
            rows = self.rows_of(int(n))
            r = rows[self.comp[rows] != 0]
            if r.size != 2:
                continue
            f, push = w[r], max(-float(w[n]), 0.0)
            mag = float(np.hypot(f[0], f[1]))
            k[r], c[r] = kt, 0.0
            if push > 0.0 and mag >= SLIDE_RATIO * mu * push:
                e = f / mag
                R = np.array([[e[0], e[1]], [-e[1], e[0]]])  # rows: ê, ê⊥ in the (t1, t2) basis
                a[r], U[r] = R @ a[r], R @ U[r]
                k[r[0]], c[r[0]] = 0.0, -mu * self.k[n]
                w[r] = (mag, 0.0)
        return replace(self, a=a, U=U, k=k, w_ref=w, couple=c)

    def subset(self, idx: Any) -> BodyStatics:
        """The rows ``idx`` (positions in this set)."""
        i = np.asarray(idx, dtype=int)
        return BodyStatics(a=self.a[i], U=self.U[i], k=self.k[i], w_ref=self.w_ref[i], index=self.index[i],
                           comp=None if self.comp is None else self.comp[i],
                           couple=None if self.couple is None else self.couple[i])  # fmt: skip

    def matrix(self, n: int, nq: int, nu: int) -> np.ndarray:
        """These points' terms (n, n) of the statics matrix (:func:`~graspopt.mechanics.stu.statics.tangent_system`)."""
        from graspopt.mechanics.stu.statics import _add_body

        M = np.zeros((n, n))
        _add_body(M, self, nq, nu)
        return M


@dataclass(frozen=True, eq=False)
class BodyModel:
    """The skin's contact points of both fingers against one object (module docstring)."""

    chain: Any  # formation.FingerChain (the right finger; the left is its mirror y -> -y)
    joints: tuple[np.ndarray, np.ndarray]  # per side (right, left) the model's q indices of j0..j{N-1}
    radius: float
    sphere: bool
    center0: np.ndarray  # (3,) the object centre at the wrap
    k: float
    g0: np.ndarray  # (2 nb_side,) the rest overlaps (<= 0) at the wrap, right finger's points first
    #: the skin's friction (0: frictionless), its tangential stiffness [N/m] and each point's anchor on the object
    #: (2 nb_side, 3) as a lever from ``center0`` (NaN: no anchor, the point frictionless): :func:`with_friction`
    mu: float = 0.0
    kt: float = 0.0
    anchor: np.ndarray | None = None

    @property
    def count(self) -> int:
        return int(self.g0.size)

    def kinematics(
        self, q: np.ndarray, center: np.ndarray, active: bool = False
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """At joint angles ``q`` (nq,) and the object centre ``center`` (3,): the points' gaps ``g`` (nb,) [m], outward
        normals ``n`` (nb, 3), lever arms ``r = p - center`` (nb, 3) and ``a = n_bᵀ J_b`` (nb, nq); ``active``: the
        Jacobian rows ``a`` of the points in contact only (the others zero).

        The planar chain's points as :meth:`~graspopt.mechanics.stu.formation.FingerChain.points` gives them (one pass
        per finger: the segments' directions, the joints, the points; the Jacobian ``∂p/∂q_j = e_x × (p - o_j)`` for
        the joints proximal to each point)."""
        ch = self.chain
        nq, N = q.size, ch.n
        seg, xi, off = ch.body_seg, ch.body_xi, ch.offset[ch.body_seg]
        nside = seg.size
        g = np.empty(2 * nside)
        n = np.zeros((2 * nside, 3))
        r = np.zeros((2 * nside, 3))
        a = np.zeros((2 * nside, nq))
        for side, sign in ((0, 1.0), (1, -1.0)):
            idx = self.joints[side]
            psi = ch.theta / 2.0 - np.cumsum(q[idx])
            sp, cp = np.sin(psi), np.cos(psi)
            oy = np.concatenate([[ch.root[0]], ch.root[0] + np.cumsum(ch.L * sp)])[:N]
            oz = np.concatenate([[ch.root[1]], ch.root[1] + np.cumsum(ch.L * cp)])[:N]
            py = oy[seg] + xi * sp[seg] - off * cp[seg]
            pz = oz[seg] + xi * cp[seg] + off * sp[seg]
            dy, dz = sign * py - center[1], pz - center[2]
            dx = -center[0] if self.sphere else 0.0
            dist = np.sqrt(dx * dx + dy * dy + dz * dz)
            rows = slice(side * nside, (side + 1) * nside)
            g[rows] = dist - self.radius
            n[rows, 0], n[rows, 1], n[rows, 2] = dx / dist, dy / dist, dz / dist
            r[rows, 0], r[rows, 1], r[rows, 2] = -center[0], dy, dz
            sel = np.flatnonzero(g[rows] < self.g0[rows]) if active else np.arange(nside)
            if sel.size:
                # the right finger's image: dp/dq_j = (-(p_z - o_z,j), p_y - o_y,j) for j <= seg; then y -> sign y
                ry = py[sel, None] - oy[None, :]
                rz = pz[sel, None] - oz[None, :]
                mask = np.arange(N)[None, :] <= seg[sel, None]
                ny, nz = n[rows][sel, 1], n[rows][sel, 2]
                a[side * nside + sel[:, None], idx[None, :]] = mask * (sign * ny[:, None] * -rz + nz[:, None] * ry)
        return g, n, r, a

    def forces(self, g: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``w_b`` (nb,) [N] and ``dw_b/dg`` (nb,) [N/m] at the gaps ``g``: ``k min(δ, 0)``, ``δ = g - g0``, its kink
        rounded over :data:`BODY_ROUND_M` (``-k δ² / 2ε`` for ``-ε < δ < 0``, ``k (δ + ε/2)`` below; module
        docstring); ``index``: the points ``g`` belongs to (default all)."""
        d, eps = g - (self.g0 if index is None else self.g0[index]), BODY_ROUND_M
        w = np.where(d <= -eps, self.k * (d + 0.5 * eps), -self.k * np.minimum(d, 0.0) ** 2 / (2.0 * eps))
        return w, self.k * np.clip(-d / eps, 0.0, 1.0)

    def linear(self, q: np.ndarray, center: np.ndarray, rot: np.ndarray | None = None) -> BodyStatics:
        """The active points at ``(q, center)`` (the object turned by the rotation vector ``rot`` from the
        reference, for the anchors) as :class:`BodyStatics` (their forces as ``w_ref``, their tangent stiffness as
        ``k``; with friction, each anchored point's two tangential rows after the normal rows)."""
        g, n, r, a = self.kinematics(q, center, active=True)
        act = np.flatnonzero(g < self.g0)
        U = np.concatenate([n[act], np.cross(r[act], n[act])], axis=1)
        w, kt = self.forces(g[act], act)
        if self.mu <= 0.0 or self.anchor is None or not act.size:
            return BodyStatics(a=a[act], U=U, k=kt, w_ref=w, index=act)
        stick = np.isfinite(self.anchor[act, 0])
        sel = act[stick]
        if not sel.size:
            return BodyStatics(a=a[act], U=U, k=kt, w_ref=w, index=act)
        at, Ut, wt, kk, dcap = self._tangential(q, np.asarray(center, dtype=float), rot, sel, n[sel], -w[stick])
        comp = np.concatenate([np.zeros(act.size, dtype=int), np.tile([1, 2], sel.size)])
        # d(cap)/d(normal displacement) = -μ dw_b/dg (the push grows as the gap closes)
        couple = np.concatenate([np.zeros(act.size), dcap * np.repeat(-self.mu * kt[stick], 2)])
        return BodyStatics(a=np.concatenate([a[act], at]), U=np.concatenate([U, Ut]), k=np.concatenate([kt, kk]),
                           w_ref=np.concatenate([w, wt]), index=np.concatenate([act, np.repeat(sel, 2)]),
                           comp=comp, couple=couple)  # fmt: skip

    def reanchored(self, q: np.ndarray, center: np.ndarray, rot: np.ndarray | None = None) -> BodyModel:
        """This model with each anchored point in contact at ``(q, center, rot)`` re-anchored on the object so that
        its tangential spring gives the same force there from the least slip (:func:`_saturate` inverted: the slip
        the law's elastic branch needs, the rest of the slip in the anchor). The loads applied from a hold then see
        the skin as incremental friction does (a point whose slip reverses unloads within its elastic slip, one
        that goes on stays on its cone), not the path-free law's memory of the winding's whole slip."""
        if self.mu <= 0.0 or self.anchor is None:
            return self
        q, c = np.asarray(q, dtype=float), np.asarray(center, dtype=float)
        b = self.linear(q, c, rot)
        if b.comp is None:
            return self
        from graspopt.mechanics.stu.hold_eval import _rot

        R = np.eye(3) if rot is None or not np.any(rot) else _rot(np.asarray(rot, dtype=float))
        p, _ = self.points(q)
        g, n, _, _ = self.kinematics(q, c)
        anchor = self.anchor.copy()
        push = {int(i): -w for i, w, k in zip(b.index, b.w_ref, b.comp, strict=True) if k == 0}
        for i in np.unique(b.index[b.comp != 0]):
            f = b.w_ref[(b.index == i) & (b.comp != 0)]  # (t1, t2) forces
            cap = self.mu * max(push.get(int(i), 0.0), 0.0)
            mag = float(np.hypot(f[0], f[1]))
            if cap <= 0.0:
                continue
            r = min(mag / cap, 1.0 - 1e-9)
            p_ = SATURATION_EXPONENT
            x = r / (1.0 - r**p_) ** (1.0 / p_)  # φ(x)/cap = x / (1 + x^p)^(1/p) = r
            t1, t2 = tangent_basis(n[i : i + 1])
            d = (x * cap / self.kt) * (f[0] * t1[0] + f[1] * t2[0]) / max(mag, 1e-300)
            A = p[i] - d  # the anchor's point (its normal offset does not enter)
            anchor[i] = R.T @ (A - c)
        return replace(self, anchor=anchor)

    def points(self, q: np.ndarray, sel: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """At joint angles ``q``: the points' positions ``p`` (nb, 3) and Jacobians ``J`` (nb, 3, nq) (x: 0, the
        chain is planar); ``sel``: those points only (positions into the model's points, rows in that order)."""
        ch = self.chain
        nq, N = q.size, ch.n
        seg, xi, off = ch.body_seg, ch.body_xi, ch.offset[ch.body_seg]
        nside = seg.size
        idx_all = np.arange(2 * nside) if sel is None else np.asarray(sel, dtype=int)
        p = np.zeros((idx_all.size, 3))
        J = np.zeros((idx_all.size, 3, nq))
        for side, sign in ((0, 1.0), (1, -1.0)):
            rows = np.flatnonzero((idx_all >= side * nside) & (idx_all < (side + 1) * nside))
            if not rows.size:
                continue
            k = idx_all[rows] - side * nside
            idx = self.joints[side]
            psi = ch.theta / 2.0 - np.cumsum(q[idx])
            sp, cp = np.sin(psi), np.cos(psi)
            oy = np.concatenate([[ch.root[0]], ch.root[0] + np.cumsum(ch.L * sp)])[:N]
            oz = np.concatenate([[ch.root[1]], ch.root[1] + np.cumsum(ch.L * cp)])[:N]
            sk = seg[k]
            py = oy[sk] + xi[k] * sp[sk] - off[k] * cp[sk]
            pz = oz[sk] + xi[k] * cp[sk] + off[k] * sp[sk]
            p[rows, 1], p[rows, 2] = sign * py, pz
            mask = np.arange(N)[None, :] <= sk[:, None]
            ry, rz = py[:, None] - oy[None, :], pz[:, None] - oz[None, :]
            J[rows[:, None], 1, idx[None, :]] = mask * (sign * -rz)
            J[rows[:, None], 2, idx[None, :]] = mask * ry
        return p, J

    def _tangential(self, q, center, rot, sel, n, push) -> tuple[np.ndarray, ...]:
        """The anchored points ``sel``' tangential rows (2 per point: ``t1``, ``t2``): ``a`` (2k, nq), ``U`` (2k, 6),
        forces (2k,) and their diagonal tangent stiffness (2k,); ``n`` (k, 3) their normals, ``push`` (k,) [N] their
        normal forces (>= 0); and ``∂f/∂cap`` (2k,) (:func:`_saturate`)."""
        p, J = self.points(q, sel)
        lever = self.anchor[sel]
        if rot is not None and np.any(rot):
            from graspopt.mechanics.stu.hold_eval import _rot

            lever = lever @ _rot(np.asarray(rot, dtype=float)).T
        rA = lever  # the anchors' levers about the displaced centre (they move and turn with the object)
        A = center + rA
        t1, t2 = tangent_basis(n)
        d = p - A
        dt = np.stack([np.einsum("bi,bi->b", t1, d), np.einsum("bi,bi->b", t2, d)], axis=1)  # (k, 2)
        f, kd, dcap = _saturate(dt, self.kt, self.mu * np.maximum(push, 0.0))
        T = np.stack([t1, t2], axis=1)  # (k, 2, 3)
        a = np.einsum("bci,bij->bcj", T, J).reshape(2 * len(sel), -1)
        U = np.concatenate([T, np.cross(rA[:, None, :], T)], axis=2).reshape(2 * len(sel), 6)
        return a, U, f.reshape(-1), kd.reshape(-1), dcap.reshape(-1)


def _saturate(d: np.ndarray, k: float, cap: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The tangential springs' forces (k, 2) [N] at the slips ``d`` (k, 2) [m], their diagonal tangent (k, 2)
    [N/m] and ``∂f/∂cap`` (k, 2): ``f = φ(|d|) d/|d|``, ``φ = k |d| / (1 + x^p)^(1/p)``, ``x = k |d| / cap`` (:data:`SATURATION_EXPONENT`
    ``p``; the spring ``k d`` inside the cone, ``cap`` far outside it); ``cap`` (k,) [N] the cone's radius ``μ |w_b|``."""
    p = SATURATION_EXPONENT
    s = np.linalg.norm(d, axis=1)
    c = np.maximum(cap, 1e-12)
    x = k * s / c
    den = (1.0 + x**p) ** (1.0 / p)
    f = (k / den)[:, None] * d
    dphi = k / den ** (p + 1.0)  # φ'(|d|)
    sec = k / den  # φ / |d|
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where(s[:, None] > 0.0, d / np.where(s > 0.0, s, 1.0)[:, None], 0.0)
    kd = sec[:, None] * (1.0 - e**2) + dphi[:, None] * e**2
    xp = x**p
    dcap = (xp / (1.0 + xp) / c)[:, None] * f  # ∂φ/∂cap = φ x^p / ((1 + x^p) cap), along d
    return f, kd, dcap


def with_friction(bm: BodyModel, q: np.ndarray, mu: float, kt: float = SKIN_TANGENT_STIFFNESS_N_PER_M) -> BodyModel:
    """``bm`` with the skin's friction ``mu``: each point anchored at the object's surface point nearest it at ``q``
    (the formed reference, the object at ``bm.center0``; module docstring)."""
    p, _ = bm.points(np.asarray(q, dtype=float))
    anchor = surface_point(p, bm.center0, bm.radius, bm.sphere) - bm.center0
    return replace(bm, mu=float(mu), kt=float(kt), anchor=anchor)


def surface_point(p: np.ndarray, center: np.ndarray, radius: float, sphere: bool) -> np.ndarray:
    """The object's surface points (k, 3) nearest the points ``p`` (k, 3): a sphere, or a cylinder along x."""
    d = np.asarray(p, dtype=float) - center
    if not sphere:
        d[:, 0] = 0.0
    return np.asarray(p, dtype=float) - d + radius * d / np.linalg.norm(d, axis=1, keepdims=True)


def tangent_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The skin's tangential directions (k, 3) at the outward normals ``n`` (k, 3): ``t1 = e_x × n`` normalised
    (in the finger plane), ``t2 = n × t1``."""
    t1 = np.stack([np.zeros(len(n)), -n[:, 2], n[:, 1]], axis=1)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(n, t1)


def body_model(spec: Any, model: Any, q_wrap: np.ndarray, center: np.ndarray, radius: float, *, sphere: bool,
               stiffness: float = BODY_STIFFNESS_N_PER_M) -> BodyModel:  # fmt: skip
    """The body's contact points of an ``STUHandSpec`` on ``model`` against an object of ``radius`` [m] centred at
    ``center`` (3,) [m] in the wrap ``q_wrap`` (nq,) (its overlaps there are the rest contacts)."""
    from graspopt.kinematics.urdf import STUGeometry
    from graspopt.mechanics.stu.formation import finger_chain

    geom = spec if isinstance(spec, STUGeometry) else STUGeometry.from_spec(spec)
    chain = finger_chain(spec)
    joints = tuple(np.array([model.joint_index(f"{s}_j{j}") for j in range(geom.segments)]) for s in ("right", "left"))
    c = np.asarray(center, dtype=float).copy()
    bm = BodyModel(chain=chain, joints=joints, radius=float(radius), sphere=bool(sphere), center0=c,
                   k=float(stiffness), g0=np.zeros(2 * chain.body_seg.size))  # fmt: skip
    g = bm.kinematics(np.asarray(q_wrap, dtype=float), c)[0]
    return BodyModel(chain=chain, joints=joints, radius=float(radius), sphere=bool(sphere), center0=c,
                     k=float(stiffness), g0=np.minimum(g, 0.0))  # fmt: skip
