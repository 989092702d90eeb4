"""STU finger statics: tendon, PVC-board joint stiffness and contact compliance, linearised at a wrap.

This is the hand model behind the STU planner's default (``moment_balance = true``) certificate: the
contact forces are only those the hand produces in one actuation state, not free variables.

The model (small displacements about the wrapped configuration ``q_w``, Pinocchio Jacobians there)::

    finger    K (q_w + δq) = D λ - Σ_c J_cᵀ R_c w_c          (nq rows: τ = J(q)ᵀ f against the board)
    tendon    Dᵀ (q_w + δq) = s                                (one per finger: the spool is locked)
    contact   w_c = K_c R_cᵀ (J_c δq - G_cᵀ u)                  (3 rows per cup; 6 with the ring model)
    object    Σ_c G_c R_c w_c + t d + g = 0                    (6 rows; 3 with moment_balance = false)

- ``q`` are the 2N revolute joints (both fingers); ``K = diag(k_j)`` the PVC board's joint stiffness,
  ``k_j = E b h³ / (12 L)`` (a beam of modulus E, width b, thickness h cut into segments of length L);
  the board is straight at rest (``q = 0``).
- ``D`` (nq, 2): the tendon's moment arms, one column per finger. The wire runs at ``tendon_arm`` from
  the board's neutral axis through guides at every joint and is anchored at the tip, so a tension λ
  closes every joint of its finger with ``λ d_j`` and shortening the wire by s needs ``Σ_j d_j q_j = s``.
- **Locked spool**: the planner chooses the spool stroke ``s`` once (the same for both wires, one
  spool); the tension λ of each wire then follows from the statics of each state (it is the multiplier
  of the length constraint). ``tendon_tension_n`` in a plan is λ in the hold state.
- ``J_c`` (3 or 6, nq): Pinocchio's frame Jacobian of cup c at ``q_w`` (LOCAL_WORLD_ALIGNED: base axes,
  origin at the cup); ``R_c`` the contact frame (t1 = x out of the finger plane, t2 in the plane,
  n into the object); ``u = (δc, ω)`` the object's small displacement (translation of its centre,
  rotation); ``G_cᵀ u = δc + ω × r_c`` the object's displacement at the cup, ``r_c`` from the centre.
- ``w_c`` the cup's wrench on the object in its frame: ``(f_t1, f_t2, f_n)`` for the point model
  (the paper's), ``(f_t1, f_t2, f_n, τ_t1, τ_t2, τ_n)`` with the finite-rim ring model. ``f_n`` is the
  *net* normal force on the object: the rim compression is ``f_n + P S`` (the vacuum pulls the object
  onto the rim), so suction is internal to the contact and does not enter the statics.
- ``K_c = diag(k_t, k_t, k_n[, k_n r²/2, k_n r²/2, k_t r²])``: the silicone skin and cup lip as
  springs (``k_n`` normal, ``k_t = k_n / 3``: rubber, G = E/3, same geometry); the ring's bending
  and torsion stiffness are those of springs ``k_n / (2 π r)`` per length spread on a rim of radius r.
- ``t d`` the disturbance (magnitude t, unit direction d) and ``g`` the weight, both at the centre of
  mass (the object's centre). The geometric wrap touches with zero force, so ``w = 0`` at
  ``δq = 0, u = 0``: every force comes from the stroke, the weight and the load.

With ``moment_balance = false`` the object may only translate (``ω = 0``) and the moment rows are
dropped: the simplification behind the paper's closed forms (11), (13), (16), (18), which balance
forces only. The ball can then not roll, which is why those forms are optimistic for lateral loads.

The system is square and regular (compliant contacts remove the static indeterminacy of the two cups
of a set). Its solution is affine in ``(s, t)`` for each load direction: :func:`statics_maps` solves
it once per geometry (one LU factorisation, a few right-hand sides) and returns those affine maps;
:mod:`graspopt.planning.stu.socp` then chooses ``s``, the vacuum and t under the friction cones.

Linearisation point: the geometric wrap here; the planner re-linearises at the nonlinear hold state
(:mod:`graspopt.mechanics.stu.hold`, ``FingerStatics.w_ref`` = the cup wrenches already acting there,
``w_c = w_ref,c + K_c R_cᵀ (J_c δq - G_cᵀ u)``).

Assumptions, stated: small displacements (J, R_c and the lever arms at the linearisation point; the linearised
contacts never separate, the cones keep ``f_n + P S >= 0``); sticking contacts (the certificate ends
where a cone binds); massless fingers (about 5 g per finger against the object's weight); a frictionless
tendon (equal tension at every joint); linear-elastic PVC and silicone.

The finger's parameters, their sources and the statics at one wrap: :mod:`graspopt.mechanics.stu.finger`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt.errors import InvalidInput
from graspopt.mechanics.stu.finger import FingerParameters, FingerStatics, finger_statics, statics_at_wrap
from graspopt.mechanics.stu.hold_solve import finger_blocks

__all__ = [
    "FingerParameters",
    "FingerStatics",
    "StaticsMaps",
    "finger_statics",
    "statics_at_wrap",
    "statics_maps",
    "tangent_system",
]


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class StaticsMaps:
    """Affine maps of one geometry: every state quantity is ``a0 + s a_s + t a_t[k]`` (SI).

    States: ``0`` = hold (weight only, t = 0), ``1..K`` = the K load directions. Shapes (nw = 3 or 6
    wrench components per cup in its frame, see the module docstring):

    - ``w0, ws`` (m, nw) hold-state cup wrenches per unit 1 and per unit stroke; ``wt`` (K, m, nw) per
      unit load t along direction k (the same ``w0 + s ws`` is the base of every state);
    - ``lam0, lams`` (2,), ``lamt`` (K, 2): wire tensions [N];
    - ``u0, us`` (6,), ``ut`` (K, 6): object displacement (δc [m], ω [rad]);
    - ``dq0, dqs`` (nq,), ``dqt`` (K, nq): joint displacements from ``statics.q`` [rad] (the wrap, or
      the hold state of :mod:`graspopt.mechanics.stu.hold`; ``u`` likewise from that point).
    """

    statics: FingerStatics
    directions: np.ndarray
    moment_balance: bool
    ring: bool
    w0: np.ndarray
    ws: np.ndarray
    wt: np.ndarray
    lam0: np.ndarray
    lams: np.ndarray
    lamt: np.ndarray
    u0: np.ndarray
    us: np.ndarray
    ut: np.ndarray
    dq0: np.ndarray
    dqs: np.ndarray
    dqt: np.ndarray
    gravity: np.ndarray
    #: the active body points' forces (nb,) (``statics.body``; :mod:`graspopt.mechanics.stu.body`): ``wb0 + s wbs
    #: + t wbt[k]``, ``<= 0`` where the object pushes the finger; ``None`` without body contact
    wb0: np.ndarray | None = None
    wbs: np.ndarray | None = None
    wbt: np.ndarray | None = None

    @property
    def nw(self) -> int:
        return self.w0.shape[1]

    def state(self, s: float, t: float, k: int | None) -> dict[str, np.ndarray]:
        """Cup wrenches ``w`` (m, nw), tensions ``lam`` (2,), ``u`` (6,), ``dq`` (nq,) in state k (None = hold)."""
        out = {
            "w": self.w0 + s * self.ws,
            "lam": self.lam0 + s * self.lams,
            "u": self.u0 + s * self.us,
            "dq": self.dq0 + s * self.dqs,
        }
        if k is not None:
            out["w"] = out["w"] + t * self.wt[k]
            out["lam"] = out["lam"] + t * self.lamt[k]
            out["u"] = out["u"] + t * self.ut[k]
            out["dq"] = out["dq"] + t * self.dqt[k]
        if self.wb0 is not None:
            out["wb"] = self.wb0 + s * self.wbs + (0.0 if k is None else t * self.wbt[k])
        return out

    def residual(self, s: float, t: float, k: int | None) -> dict[str, float]:
        """Residuals of the four equation groups at a state, recomputed from the raw data [N m, m, N]."""
        st = self.statics
        x = self.state(s, t, k)
        w, lam, u, dq = x["w"], x["lam"], x["u"], x["dq"]
        nw = self.nw
        fin = st.k * (st.q + dq) - st.D @ lam
        obj = np.zeros(6)
        kc = _contact_stiffness(st, nw)
        wref = np.zeros_like(w) if st.w_ref is None else st.w_ref[:, :nw]
        # all cups at once: R_c, their forces and moments in base axes, the lips' deflections in cup axes
        R = np.asarray(st.frames)
        RT = R.transpose(0, 2, 1)
        G = np.zeros((st.m, 6))
        G[:, :3] = (R @ w[:, :3, None])[:, :, 0]
        if nw == 6:
            G[:, 3:] = (R @ w[:, 3:, None])[:, :, 0]
        fin += st.J.reshape(st.m * 6, -1).T @ G.reshape(st.m * 6)
        obj[:3] += G[:, :3].sum(axis=0)
        obj[3:] += np.cross(st.r, G[:, :3]).sum(axis=0) + G[:, 3:].sum(axis=0)
        Jdq = st.J @ dq
        rel = (RT @ (Jdq[:, :3] - (u[:3] + np.cross(u[3:], st.r)))[:, :, None])[:, :, 0]
        if nw == 6:
            rel = np.concatenate([rel, (RT @ (Jdq[:, 3:] - u[3:])[:, :, None])[:, :, 0]], axis=1)
        con = float(np.max(np.abs(w - wref - kc * rel)))
        if "wb" in x:  # the body points: their force on the finger rows and the object
            b, wb = st.body, x["wb"]
            fin += b.a_T(wb)
            obj += b.U.T @ wb
            con = max(con, float(np.max(np.abs(wb - b.w_ref - b.rate(dq, u)), initial=0.0)))
        if k is not None:
            obj[:3] += t * self.directions[k]
        obj[:3] += self.gravity
        if not self.moment_balance:
            obj[3:] = 0.0
        ten = float(np.max(np.abs(st.D.T @ (st.q + dq) - s)))
        locked_rad = 0.0
        if st.locked is not None and np.any(st.locked):  # held by the limit: no equilibrium row, δq = 0
            fin[st.locked] = 0.0
            locked_rad = float(np.max(np.abs(dq[st.locked])))
        return {
            "locked_rad": locked_rad,
            "finger_nm": float(np.max(np.abs(fin))),
            "tendon_m": ten,
            "contact_n": con,
            "object_n": float(np.max(np.abs(obj))),
        }


def _contact_stiffness(st: FingerStatics, nw: int) -> np.ndarray:
    kn = st.params.contact_stiffness
    kt = kn / 3.0
    if nw == 3:
        return np.array([kt, kt, kn])
    r2 = st.cup_radius**2
    return np.array([kt, kt, kn, kn * r2 / 2.0, kn * r2 / 2.0, kt * r2])


def statics_maps(
    st: FingerStatics,
    directions: np.ndarray,
    gravity: np.ndarray,
    *,
    moment_balance: bool = True,
    ring: bool = False,
) -> StaticsMaps:
    """Solve the linearised statics (module docstring) for the hold state and unit loads along ``directions``.

    ``directions`` (K, 3) unit vectors, ``gravity`` (3,) the weight [N] (both at the object centre).
    The cup wrenches are eliminated first, ``w_c = K_c (A_c δq - U_c u)`` with ``A_c = R_cᵀ J_c`` and
    ``U_c = R_cᵀ [I, -[r_c]×; 0, I]``, leaving the stiffness system in ``(δq, u, λ)``::

        (K + Σ A_cᵀ K_c A_c) δq - Σ A_cᵀ K_c U_c u - D λ = -K q_w
        Σ U_cᵀ K_c A_c δq - Σ U_cᵀ K_c U_c u            = -t d - g
        Dᵀ δq                                           = s - Dᵀ q_w

    one dense solve (nq + 6 + 2 unknowns) with ``2 + K`` right-hand sides.
    """
    dirs = np.atleast_2d(np.asarray(directions, dtype=float))
    g = np.asarray(gravity, dtype=float).reshape(3)
    nq, m = st.nq, st.m
    nw = 6 if ring else 3
    nu = 6 if moment_balance else 3
    M, Aq, Au, kc = tangent_system(st, moment_balance=moment_balance, ring=ring)
    n = M.shape[0]
    wref = np.zeros(m * nw) if st.w_ref is None else np.asarray(st.w_ref)[:, :nw].reshape(m * nw)
    K = dirs.shape[0]
    rhs = np.zeros((n, 2 + K))
    rhs[:nq, 0] = -st.k * st.q - Aq.T @ wref
    rhs[nq : nq + 3, 0] = -g
    rhs[nq : nq + nu, 0] -= Au.T @ wref
    rhs[nq + nu :, 0] = -st.D.T @ st.q
    body = st.body if st.body is not None and st.body.nb else None
    if body is not None:  # the body points' forces at the linearisation point
        rhs[:nq, 0] -= body.a_T(body.w_ref)
        rhs[nq : nq + nu, 0] -= body.U[:, :nu].T @ body.w_ref
    rhs[nq + nu :, 1] = 1.0
    rhs[nq : nq + 3, 2:] = -dirs.T
    if st.locked is not None:  # a joint at its lower limit stays there: q_j + δq_j = 0 (tangent_system's row)
        j = np.flatnonzero(st.locked)
        rhs[j] = 0.0
        rhs[j, 0] = -st.q[j]
    try:
        Z = np.linalg.solve(M, rhs)
    except np.linalg.LinAlgError as e:  # pragma: no cover - singular only for broken geometry
        raise InvalidInput(f"finger statics: singular system ({e})", key="geometry") from None

    def split(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        u = np.zeros(6)
        u[:nu] = z[nq : nq + nu]
        dq = z[:nq]
        w = (kc * (Aq @ dq - Au @ z[nq : nq + nu])).reshape(m, nw)
        return dq, u, z[nq + nu :], w

    dq0, u0, l0, w0 = split(Z[:, 0])
    w0 = w0 + wref.reshape(m, nw)
    dqs, us, ls, ws = split(Z[:, 1])
    parts = [split(Z[:, 2 + k]) for k in range(K)]
    if body is not None:  # the body points' forces (<= 0: compressive), affine like the cups'

        def wb(z: np.ndarray) -> np.ndarray:
            return body.rate(z[:nq], z[nq : nq + nu])  # (tangent stiffness per row)

        body_maps = {"wb0": body.w_ref + wb(Z[:, 0]), "wbs": wb(Z[:, 1]),
                     "wbt": np.array([wb(Z[:, 2 + k]) for k in range(K)])}  # fmt: skip
    else:
        body_maps = {}
    return StaticsMaps(
        statics=st,
        directions=dirs,
        moment_balance=moment_balance,
        ring=ring,
        w0=w0,
        ws=ws,
        wt=np.array([p[3] for p in parts]),
        lam0=l0,
        lams=ls,
        lamt=np.array([p[2] for p in parts]),
        u0=u0,
        us=us,
        ut=np.array([p[1] for p in parts]),
        dq0=dq0,
        dqs=dqs,
        dqt=np.array([p[0] for p in parts]),
        gravity=g,
        **body_maps,
    )


def tangent_system(
    st: FingerStatics, *, moment_balance: bool = True, ring: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The stiffness matrix ``M`` of :func:`statics_maps` in ``(δq, u, λ)`` at ``st`` and the contact maps
    ``A_q`` (m nw, nq), ``A_u`` (m nw, nu), ``k_c`` (m nw,): ``w = w_ref + k_c (A_q δq - A_u u)``.

    ``M`` is the derivative of the statics residual (finger, object, tendon rows) without the
    geometric-stiffness terms (derivatives of J, R_c and r_c): the Newton matrix of
    :func:`graspopt.mechanics.stu.hold.nonlinear_hold`."""
    return _tangent(st, moment_balance, ring, finger_blocks(st.J, st.D))


def _tangent(
    st: FingerStatics,
    moment_balance: bool,
    ring: bool,
    blocks: Any,
    kc: np.ndarray | None = None,
    lock: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`tangent_system` with ``blocks`` of :func:`finger_blocks` (``None``: one dense ``q q`` product),
    ``kc`` its ``k_c`` if known; ``lock = False`` leaves the locked joints' rows as they are (for a caller that
    reads only the other rows)."""
    nq, m = st.nq, st.m
    nw = 6 if ring else 3
    nu = 6 if moment_balance else 3
    if kc is None:
        kc = np.tile(_contact_stiffness(st, nw), m)  # (m nw,)
    Rt = np.asarray(st.frames).transpose(0, 2, 1)  # per cup R_cᵀ (all cups at once: stacked products)
    if ring:  # R_cᵀ on the translation and the rotation rows of J_c at once
        Aq = Rt[:, None] @ st.J.reshape(m, 2, 3, nq)
    else:
        Aq = Rt @ st.J[:, :3]
    Aq = Aq.reshape(m, nw, nq)
    Au = np.zeros((m, nw, nu))
    Au[:, :3, :3] = Rt
    if moment_balance:
        Au[:, :3, 3:] = -(Rt @ _skews(np.asarray(st.r)))
        if ring:
            Au[:, 3:, 3:] = Rt
    kAq = kc.reshape(m, nw, 1) * Aq
    n = nq + nu + 2
    M = np.zeros((n, n))
    if blocks is None:
        M[:nq, :nq] = Aq.reshape(m * nw, nq).T @ kAq.reshape(m * nw, nq)
    else:  # block-diagonal per finger: each finger's cups act on its own joints only
        for cups, cols in blocks:
            nc = cols.stop - cols.start if isinstance(cols, slice) else cols.size
            a = Aq[cups][:, :, cols].reshape(-1, nc)
            ka = kAq[cups][:, :, cols].reshape(-1, nc)
            M[(cols, cols) if isinstance(cols, slice) else np.ix_(cols, cols)] = a.T @ ka
    Aq = Aq.reshape(m * nw, nq)
    Au = Au.reshape(m * nw, nu)
    M.reshape(-1)[: nq * (n + 1) : n + 1] += st.k  # the diagonal of the q q block
    uq = M[nq : nq + nu, :nq]
    np.matmul(Au.T, kAq.reshape(m * nw, nq), out=uq)
    M[:nq, nq : nq + nu] = -uq.T  # -A_qᵀ K_c A_u (the same sums, transposed)
    M[:nq, nq + nu :] = -st.D
    M[nq : nq + nu, nq : nq + nu] = -(Au.T @ (kc[:, None] * Au))
    M[nq + nu :, :nq] = st.D.T
    if st.body is not None and st.body.nb:
        _add_body(M, st.body, nq, nu)
    if lock:
        _lock_rows(st, M)
    return M, Aq, Au, kc


def _add_body(M: np.ndarray, body: Any, nq: int, nu: int) -> None:
    """In place: the active body points' terms of ``M`` (one-component contacts ``w_b = k_b (a_b δq - U_b u)``, the
    cups' form: :mod:`graspopt.mechanics.stu.body`), by :meth:`~graspopt.mechanics.stu.body_statics.BodyStatics.add_to`
    (the chain's suffix sums)."""
    body.add_to(M, nq, nu)


def _lock_rows(st: FingerStatics, M: np.ndarray) -> None:
    """In place: the rows of joints at their lower limit (``st.locked``) become ``δq_j = ...`` in ``M``: the
    limit's reaction takes the joint's equilibrium row (the right-hand side is the caller's)."""
    if st.locked is None or not np.any(st.locked):
        return
    j = np.flatnonzero(st.locked)
    M[j, :] = 0.0
    M[j, j] = 1.0


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _skews(r: np.ndarray) -> np.ndarray:
    """The cross-product matrices ``[r_c]×`` (m, 3, 3) of the rows of ``r`` (m, 3)."""
    sk = np.zeros((r.shape[0], 3, 3))
    sk[:, 0, 1], sk[:, 0, 2], sk[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
    sk[:, 1, 0], sk[:, 2, 0], sk[:, 2, 1] = r[:, 2], -r[:, 1], r[:, 0]
    return sk
