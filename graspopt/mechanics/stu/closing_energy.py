"""The closing's energy and its minimiser (:mod:`graspopt.mechanics.stu.formation`, module docstring): the gaps of
the finger's body and cup points to the object, and the equilibrium of the finger at a stroke with the skin's contact
and the joints' limits as stiff penalties, optionally with sealed lips stuck at anchors
(:mod:`graspopt.mechanics.stu.formation_stick`). Both closings, free and stuck, share it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from graspopt.mechanics.stu.formation import FingerChain


def _gaps(chain: FingerChain, q: np.ndarray, center: np.ndarray, radius: float, sphere: bool, cups: bool, jac=True):
    """Gaps [m] (m,) of the body (``cups = False``) or cup points to the object surface and their gradients (m, N)
    (``None`` without ``jac``).

    ``center`` (2,) the object centre in the finger plane. A sphere's surface at ``x`` lies on a circle of
    ``sqrt(R² - x²)`` in that plane: the gap of a point at ``(x, p)`` is ``sqrt(|p - c|² + x²) - R``."""
    if cups:
        p, dp = chain.points(q, chain.cup_seg, chain.cup_xi, jac)
        x2 = chain.cup_x**2 if sphere else 0.0
    else:
        p, dp = chain.points(q, chain.body_seg, chain.body_xi, jac)
        x2 = 0.0
    d = p - center
    dist = np.sqrt(np.sum(d * d, axis=1) + x2)
    g = dist - radius
    if not jac:
        return g, None
    grad = np.einsum("mi,min->mn", d / dist[:, None], dp)
    return g, grad


#: the skin's contact stiffness per sample point in the closing [N/m] and the joint limits' [N m/rad]: stiff penalties
#: (a newton of contact force presses a point in by 1 µm), so that the equilibrium is the constrained one to about that
PENALTY_N_PER_M = 1e6
LIMIT_NM_PER_RAD = 1e3
#: Newton iterations per stroke step, and the step's convergence on the joint angles [rad]
NEWTON_MAX = 60
NEWTON_TOL = 1e-9


def _equilibrium(
    chain: FingerChain, q0: np.ndarray, s: float, c: np.ndarray, radius: float, sphere: bool, springs: Any = None
):
    """The closing's state at stroke ``s``: ``min ½ qᵀKq + ½ k_p Σ min(0, g_i)² + ½ k_l Σ (limit violations)²`` on
    ``d Σ q = s`` by Gauss-Newton on its KKT system (the penalties stand for the constraints of the module
    docstring), from ``q0``, with a backtracking line search on the energy. ``springs``: ``(cups (k,), anchors (k, 2),
    stiffness (k, 2, 2))``, sealed lips stuck at their anchors (``+ ½ Σ (p - a)ᵀ K (p - a)``,
    :mod:`graspopt.mechanics.stu.formation_stick`). Returns ``(q, converged)``."""
    n, d = chain.n, chain.arm

    def lips(q: np.ndarray, jac: bool):
        if springs is None or not len(springs[0]):
            return 0.0, None, None
        pl, Jl = chain.points(q, chain.cup_seg[springs[0]], chain.cup_xi[springs[0]], jac)
        dl = pl - springs[1]
        Kd = np.einsum("kij,kj->ki", springs[2], dl)
        if not jac:
            return 0.5 * float(np.sum(dl * Kd)), None, None
        return 0.0, np.einsum("kin,ki->n", Jl, Kd), np.einsum("kin,kij,kjm->nm", Jl, springs[2], Jl)

    seg = np.concatenate([chain.body_seg, chain.cup_seg])
    xi = np.concatenate([chain.body_xi, chain.cup_xi])
    x2 = np.concatenate([np.zeros(chain.body_seg.size), chain.cup_x**2 if sphere else np.zeros(chain.cup_seg.size)])

    def energy(q: np.ndarray) -> float:
        pp, _ = chain.points(q, seg, xi, jac=False)
        dd = pp - c
        pen = np.sum(np.minimum(np.sqrt(np.sum(dd * dd, axis=1) + x2) - radius, 0.0) ** 2)
        lim = np.sum(np.minimum(q, 0.0) ** 2) + np.sum(np.maximum(q - chain.upper, 0.0) ** 2)
        e = 0.5 * float(chain.k @ (q * q)) + 0.5 * PENALTY_N_PER_M * pen + 0.5 * LIMIT_NM_PER_RAD * lim
        return e + lips(q, False)[0]

    q = q0 + (s - d * q0.sum()) / (d * n)  # onto the stroke
    e_prev = None
    for _ in range(NEWTON_MAX):
        p, _ = chain.points(q, seg, xi, jac=False)
        dd = p - c
        dist = np.sqrt(np.sum(dd * dd, axis=1) + x2)
        act = dist - radius < 0
        ga = (dist - radius)[act]
        pa, Ja = chain.points(q, seg[act], xi[act])  # the Jacobians of the points in contact only
        Ja = np.einsum("mi,min->mn", (pa - c) / dist[act][:, None], Ja)
        grad = chain.k * q + PENALTY_N_PER_M * (Ja.T @ ga)
        H = np.diag(chain.k) + PENALTY_N_PER_M * (Ja.T @ Ja)
        lo, hi = q < 0, q > chain.upper
        grad += LIMIT_NM_PER_RAD * (np.minimum(q, 0.0) + np.maximum(q - chain.upper, 0.0))
        H[np.diag_indices(n)] += LIMIT_NM_PER_RAD * (lo | hi)
        _, gl, Hl = lips(q, True)
        if gl is not None:
            grad, H = grad + gl, H + Hl
        # KKT of the stroke's equality: [H  d1; d1ᵀ 0] [dq; λ] = [-grad; s - d Σ q]
        A = np.zeros((n + 1, n + 1))
        A[:n, :n], A[:n, n], A[n, :n] = H, d, d
        rhs = np.concatenate([-grad, [s - d * q.sum()]])
        try:
            dq = np.linalg.solve(A, rhs)[:n]
        except np.linalg.LinAlgError:
            return q, False
        big = float(np.abs(dq).max())
        if big > 0.05:
            dq *= 0.05 / big
        e0, a = (energy(q) if e_prev is None else e_prev), 1.0
        while a > 1e-4 and (e_prev := energy(q + a * dq)) > e0 + 1e-15:  # (the stroke row is linear: any a keeps it)
            a *= 0.5
        if a <= 1e-4:
            e_prev = None  # (the last energy evaluated was not at the step taken)
        q = q + a * dq
        if a * big <= NEWTON_TOL:
            return q, True
    return q, False
