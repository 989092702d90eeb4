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

from graspopt.mechanics.stu.body_statics import SLIDE_RATIO, BodyStatics, chain_coefficients

__all__ = [
    "BODY_STIFFNESS_N_PER_M",
    "SLIDE_RATIO",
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

    def _chain(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One pass over both fingers' chains at joint angles ``q``: every point's right-finger image ``(py, pz)``
        (nb,), its finger's sign (nb,) (+1 right, -1 left: the mirror ``y -> -y``) and the joints' origins
        ``(1, o_y, o_z)`` (2, N, 3) per finger, in the image (the chain as
        :meth:`~graspopt.mechanics.stu.formation.FingerChain.points` gives it)."""
        ch = self.chain
        N = ch.n
        seg, xi, off = ch.body_seg, ch.body_xi, ch.offset[ch.body_seg]
        nside = seg.size
        py, pz = np.empty(2 * nside), np.empty(2 * nside)
        O = np.ones((2, N, 3))
        for side in (0, 1):
            psi = ch.theta / 2.0 - np.cumsum(q[self.joints[side]])
            sp, cp = np.sin(psi), np.cos(psi)
            oy = np.concatenate([[ch.root[0]], ch.root[0] + np.cumsum(ch.L * sp)])[:N]
            oz = np.concatenate([[ch.root[1]], ch.root[1] + np.cumsum(ch.L * cp)])[:N]
            rows = slice(side * nside, (side + 1) * nside)
            py[rows] = oy[seg] + xi * sp[seg] - off * cp[seg]
            pz[rows] = oz[seg] + xi * cp[seg] + off * sp[seg]
            O[side, :, 1], O[side, :, 2] = oy, oz
        return py, pz, np.repeat([1.0, -1.0], nside), O

    def kinematics(self, q: np.ndarray, center: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """At joint angles ``q`` (nq,) and the object centre ``center`` (3,): the points' gaps ``g`` (nb,) [m], outward
        normals ``n`` (nb, 3) and lever arms ``r = p - center`` (nb, 3)."""
        return self._geometry(q, center)[:3]

    def normal_jacobian(self, q: np.ndarray, center: np.ndarray) -> np.ndarray:
        """Every point's ``a_b = n_bᵀ J_b`` (nb, nq) at ``(q, center)``: its gap's rate per joint angle."""
        q = np.asarray(q, dtype=float)
        g, n, r, py, pz, sign, O = self._geometry(q, np.asarray(center, dtype=float))
        every = np.arange(g.size)
        return self._rows(every, n, py, pz, sign, O, q.size, U=np.zeros((g.size, 6)), k=np.zeros(g.size),
                          w_ref=np.zeros(g.size), index=every).a  # fmt: skip

    def _geometry(self, q: np.ndarray, center: np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`kinematics`' ``g, n, r`` and :meth:`_chain`'s ``py, pz, sign, O``."""
        py, pz, sign, O = self._chain(q)
        dy, dz = sign * py - center[1], pz - center[2]
        dx = np.full(py.size, -center[0] if self.sphere else 0.0)
        dist = np.sqrt(dx * dx + dy * dy + dz * dz)
        n = np.stack([dx / dist, dy / dist, dz / dist], axis=1)
        r = np.stack([np.full(py.size, -center[0]), dy, dz], axis=1)
        return dist - self.radius, n, r, py, pz, sign, O

    def _rows(self, sel: np.ndarray, v: np.ndarray, py, pz, sign, O, nq: int, **rows: Any) -> BodyStatics:
        """The :class:`BodyStatics` of rows along ``v`` (k, 3) at the points ``sel`` (k,) (``rows``: its other
        fields)."""
        nside = self.chain.body_seg.size
        seg = self.chain.body_seg[np.where(sel < nside, sel, sel - nside)]
        return BodyStatics(coef=chain_coefficients(v, py[sel], pz[sel], sign[sel]), seg=seg,
                           side=(sel >= nside).astype(int), origins=O, joints=self._joint_table, nq=nq,
                           **rows)  # fmt: skip

    @cached_property
    def _joint_table(self) -> np.ndarray:
        return np.stack([np.asarray(j, dtype=int) for j in self.joints])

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
        q = np.asarray(q, dtype=float)
        center = np.asarray(center, dtype=float)
        g, n, r, py, pz, sign, O = self._geometry(q, center)
        act = np.flatnonzero(g < self.g0)
        U = np.concatenate([n[act], _cross(r[act], n[act])], axis=1)
        w, kt = self.forces(g[act], act)
        geo = (py, pz, sign, O, q.size)
        stick = np.isfinite(self.anchor[act, 0]) if self.mu > 0.0 and self.anchor is not None else act[:0] > 0
        sel = act[stick]
        if not sel.size:
            return self._rows(act, n[act], *geo, U=U, k=kt, w_ref=w, index=act)
        p = np.stack([np.zeros(sel.size), sign[sel] * py[sel], pz[sel]], axis=1)
        T, Ut, wt, kk, dcap = self._tangential(p, center, rot, sel, n[sel], -w[stick])
        comp = np.concatenate([np.zeros(act.size, dtype=int), np.tile([1, 2], sel.size)])
        # d(cap)/d(normal displacement) = -μ dw_b/dg (the push grows as the gap closes)
        couple = np.concatenate([np.zeros(act.size), dcap * np.repeat(-self.mu * kt[stick], 2)])
        both = np.concatenate([act, np.repeat(sel, 2)])
        return self._rows(both, np.concatenate([n[act], T]), *geo, U=np.concatenate([U, Ut]),
                          k=np.concatenate([kt, kk]), w_ref=np.concatenate([w, wt]), index=both, comp=comp,
                          couple=couple)  # fmt: skip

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
        p = self.points(q)
        g, n, _ = self.kinematics(q, c)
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

    def points(self, q: np.ndarray) -> np.ndarray:
        """At joint angles ``q``: the points' positions ``p`` (nb, 3) (x: 0, the chain is planar)."""
        py, pz, sign, _ = self._chain(np.asarray(q, dtype=float))
        return np.stack([np.zeros(py.size), sign * py, pz], axis=1)

    def _tangential(self, p, center, rot, sel, n, push) -> tuple[np.ndarray, ...]:
        """The anchored points ``sel``' tangential rows (2 per point: ``t1``, ``t2``) at their positions ``p`` (k, 3):
        their directions (2k, 3), ``U`` (2k, 6), forces (2k,) and their diagonal tangent stiffness (2k,); ``n`` (k, 3)
        their normals, ``push`` (k,) [N] their normal forces (>= 0); and ``∂f/∂cap`` (2k,) (:func:`_saturate`)."""
        lever = self.anchor[sel]
        if rot is not None and np.any(rot):
            from graspopt.mechanics.stu.hold_eval import _rot

            lever = lever @ _rot(np.asarray(rot, dtype=float)).T
        rA = lever  # the anchors' levers about the displaced centre (they move and turn with the object)
        t1, t2 = tangent_basis(n)
        d = p - (center + rA)
        dt = np.empty((len(sel), 2))
        dt[:, 0], dt[:, 1] = (t1 * d).sum(axis=1), (t2 * d).sum(axis=1)
        f, kd, dcap = _saturate(dt, self.kt, self.mu * np.maximum(push, 0.0))
        T = np.stack([t1, t2], axis=1)  # (k, 2, 3)
        U = np.empty((len(sel), 2, 6))
        U[:, :, :3] = T
        U[:, 0, 3:], U[:, 1, 3:] = _cross(rA, t1), _cross(rA, t2)
        U = U.reshape(2 * len(sel), 6)
        return T.reshape(2 * len(sel), 3), U, f.reshape(-1), kd.reshape(-1), dcap.reshape(-1)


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
    p = bm.points(np.asarray(q, dtype=float))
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
    t1 = np.zeros((len(n), 3))
    t1[:, 1], t1[:, 2] = -n[:, 2], n[:, 1]
    t1 /= np.sqrt(t1[:, 1] ** 2 + t1[:, 2] ** 2)[:, None]
    return t1, _cross(n, t1)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rows' cross products ``a × b`` (k, 3) of ``a``, ``b`` (k, 3) (NumPy's ``cross``, without its overhead)."""
    out = np.empty((len(a), 3))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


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
