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
- **Frictionless** (a named simplification: the skin's friction is left out, so the body adds stiffness and normal
  force but no tangential hold), and the surface is the object's at its displaced centre (a sphere, or a cylinder
  along x; the cylinder's tilt by the object's small rotation is left out). A normal through the centre (sphere) or
  the axis (cylinder) has no moment about the centre for points in the finger plane.
- In the nonlinear statics the points are active where ``g_b < g_b0`` (a penalty: the semismooth Newton iteration
  of :mod:`graspopt.mechanics.stu.hold` carries the active set); the statics linearised at a hold keep the active
  points as one-component contacts of the cup form ``w_b = w_b,ref + k_b (a_b δq - U_b u)`` (``a_b = n_bᵀ J_b``,
  ``U_b = [n_bᵀ, (r_b × n_b)ᵀ]``), bilateral as the linearised cups are; the certificate checks that each stays
  compressive (``w_b <= 0``) in every certified state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["BODY_STIFFNESS_N_PER_M", "BodyModel", "BodyStatics", "body_model"]

#: the skin's contact stiffness per sample point [N/m] (chosen: a hard contact, 1 µm per newton; module docstring)
BODY_STIFFNESS_N_PER_M = 1.0e6
#: the contact law's kink is rounded over this overlap [m] (a C¹ force, so that Newton's method and the successive
#: linearisation see a continuous stiffness; 0.5 N per point at full stiffness)
BODY_ROUND_M = 2.0e-5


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

    @property
    def nb(self) -> int:
        return int(self.w_ref.size)

    def subset(self, idx: Any) -> BodyStatics:
        """The points ``idx`` (positions in this set)."""
        i = np.asarray(idx, dtype=int)
        return BodyStatics(a=self.a[i], U=self.U[i], k=self.k[i], w_ref=self.w_ref[i], index=self.index[i])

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

    def linear(self, q: np.ndarray, center: np.ndarray) -> BodyStatics:
        """The active points at ``(q, center)`` as :class:`BodyStatics` (their forces as ``w_ref``, their tangent
        stiffness as ``k``)."""
        g, n, r, a = self.kinematics(q, center, active=True)
        act = np.flatnonzero(g < self.g0)
        U = np.concatenate([n[act], np.cross(r[act], n[act])], axis=1)
        w, kt = self.forces(g[act], act)
        return BodyStatics(a=a[act], U=U, k=kt, w_ref=w, index=act)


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
