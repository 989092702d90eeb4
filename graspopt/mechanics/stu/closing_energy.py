"""The closing's energy and its minimiser (:mod:`graspopt.mechanics.stu.formation`, module docstring): the gaps of
the finger's body and cup points to the object, and the equilibrium of the finger at a stroke with the skin's contact
as a stiff penalty and the joints' limits as hard constraints, optionally with sealed lips stuck at anchors
(:mod:`graspopt.mechanics.stu.formation_stick`). Both closings, free and stuck, share it. The stuck one winds with
a wire that cannot push (:func:`slack_equilibrium`). Each Newton step's box QP runs on the compiled kernel
``graspopt._socp_c._closing`` (``closing_kernels.c``) where it is built; :func:`_box_qp_numpy` is the reference
(``tests/test_stu_closing_kernel.py``)."""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from graspopt.mechanics.stu.formation import FingerChain

log = logging.getLogger(__name__)

try:
    from graspopt._socp_c import _closing
except ImportError as _e:  # pragma: no cover - the extension is not built: the NumPy active set
    _closing = None
    log.debug("graspopt._socp_c._closing is not built (%s): the closing's steps run on their NumPy form", _e)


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


#: the skin's contact stiffness per sample point in the closing [N/m]: a stiff penalty (a newton of contact force
#: presses a point in by 1 µm), so that the equilibrium is the constrained one to about that. The joints' limits are
#: hard constraints (:func:`_equilibrium`: no closing state is past one).
PENALTY_N_PER_M = 1e6
#: Newton iterations per stroke step, and the step's convergence on the joint angles [rad]
NEWTON_MAX = 60
NEWTON_TOL = 1e-9
#: the largest joint step [rad] of one Newton iteration (the contact set changes within it)
STEP_MAX = 0.05
#: a joint this close to a limit [rad] is put on it (the stroke moves by ``d`` times that: below 1e-16 m)
LIMIT_SNAP = 1e-14


def _onto_stroke(q0: np.ndarray, s: float, lo: np.ndarray, hi: np.ndarray, d: float) -> np.ndarray:
    """The point of ``{lo <= q <= hi, d Σ q = s}`` nearest ``q0``: ``clip(q0 + τ, lo, hi)`` with ``τ`` the root of
    its stroke (monotone in ``τ``; bisection, then the last residual spread over the joints strictly inside).
    A stroke beyond the box's range gives its nearest corner."""
    target = s / d
    if target <= lo.sum():
        return lo.copy()
    if target >= hi.sum():
        return hi.copy()
    a, b = float(lo.min() - q0.max()), float(hi.max() - q0.min())  # Σ clip(q0 + a) = Σ lo, Σ clip(q0 + b) = Σ hi
    for _ in range(200):
        m = 0.5 * (a + b)
        if np.clip(q0 + m, lo, hi).sum() < target:
            a = m
        else:
            b = m
        if b - a <= 1e-15:
            break
    q = np.clip(q0 + 0.5 * (a + b), lo, hi)
    inside = (q > lo) & (q < hi)
    if inside.any():
        q[inside] += (target - q.sum()) / inside.sum()
        q = np.clip(q, lo, hi)
    return q


def _box_qp(H: np.ndarray, g: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """:func:`_box_qp_numpy` by the compiled kernel (``closing_kernels.c``: the same active set, the step by a
    Cholesky factor; equal to rounding) where it is built."""
    if _closing is None:
        return _box_qp_numpy(H, g, lo, hi)
    p = np.empty(g.size)
    arrs = [np.ascontiguousarray(a, dtype=float) for a in (H, g, lo, hi)]
    if _closing.box_qp(*arrs, p) < 0:
        raise np.linalg.LinAlgError("closing step: the free joints' Hessian is not positive definite")
    return p


def _box_qp_numpy(H: np.ndarray, g: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``min ½ pᵀHp + gᵀp`` on ``Σ p = 0`` and ``lo <= p <= hi`` (``lo <= 0 <= hi``) by a primal active set from
    ``p = 0``: the joints at a bound are fixed there; the equality-constrained step of the free ones goes to the first
    bound it meets (which joins the fixed set) and, once it is zero, the fixed joint whose multiplier has the wrong
    sign (``g + Hp + λ`` < 0 at a lower bound, > 0 at an upper one: the energy falls as it leaves) is released.
    ``H`` positive definite. Returns ``p`` (the last iterate if the active set did not settle)."""
    n = g.size
    p = np.zeros(n)
    side = np.where(lo >= 0.0, -1, np.where(hi <= 0.0, 1, 0))  # -1 at the lower bound, +1 at the upper, 0 free
    for _ in range(4 * n + 10):
        free = np.flatnonzero(side == 0)
        r = g + H @ p  # the model's gradient at p
        step = np.zeros(n)
        if free.size:
            m = free.size
            A = np.zeros((m + 1, m + 1))
            A[:m, :m] = H[np.ix_(free, free)]
            A[:m, m] = A[m, :m] = 1.0
            sol = np.linalg.solve(A, np.concatenate([-r[free], [0.0]]))
            step[free], lam = sol[:m], sol[m]
        else:
            lam = -float(np.mean(r))
        if np.abs(step).max() > 1e-14 * (1.0 + np.abs(p).max()):
            with np.errstate(divide="ignore", invalid="ignore"):
                t = np.where(step < 0, (lo - p) / step, np.where(step > 0, (hi - p) / step, np.inf))
            t[side != 0] = np.inf
            j = int(np.argmin(t))
            if t[j] >= 1.0:
                p = p + step
                continue
            p = p + t[j] * step
            p[j] = lo[j] if step[j] < 0 else hi[j]
            side[j] = -1 if step[j] < 0 else 1
            continue
        mu = -(r + lam) * side  # the bound's multiplier: > 0 it holds the joint, < 0 release it
        fixed = np.flatnonzero(side != 0)
        if not fixed.size or mu[fixed].min() >= -1e-12 * (1.0 + np.abs(r).max()):
            return p
        side[fixed[int(np.argmin(mu[fixed]))]] = 0
    return p


def _equilibrium(
    chain: FingerChain,
    q0: np.ndarray,
    s: float,
    c: np.ndarray,
    radius: float,
    sphere: bool,
    springs: Any = None,
    tension: list | None = None,
):
    """The closing's state at stroke ``s``: ``min ½ qᵀKq + ½ k_p Σ min(0, g_i)²`` on ``d Σ q = s`` and the joints'
    limits ``0 <= q <= upper`` (hard: every iterate within them), the skin's contact a penalty (module docstring),
    from ``q0`` projected onto the constraints (:func:`_onto_stroke`). Each Gauss-Newton step is the quadratic model's
    minimum on the constraints (:func:`_box_qp`: the joints at a limit fixed there, released where their multiplier
    says so), with a backtracking line search on the energy (any step along it keeps the constraints: they are
    linear). ``springs``: ``(cups (k,), anchors (k, 2), stiffness (k, 2, 2)[, turns at the seal (k,), rim bending
    stiffness (k,) [N m/rad]])``, sealed lips stuck at their anchors (``+ ½ Σ (p - a)ᵀ K (p - a)``, and with the
    last two ``+ ½ Σ k_b (φ - φ_seal)²``, φ a cup's turn in the finger plane:
    :mod:`graspopt.mechanics.stu.formation_stick`). Returns ``(q, converged)``; ``tension``: a list to which the
    wire's tension [N] at the state returned is appended (``∂E/∂q = T d`` on the joints off their limits: ``< 0``
    where the wire would have to push, the lips pulling the finger closed beyond the stroke)."""
    n, d = chain.n, chain.arm
    lo_q, hi_q = np.zeros(n), np.asarray(chain.upper, dtype=float)

    if springs is not None and len(springs[0]) and len(springs) > 3:  # the rims' bending: a cup's turn since its seal
        turn = (np.arange(n)[None, :] <= chain.cup_seg[springs[0]][:, None]).astype(float)  # (k, N): ψ_c = θ/2 - turn q
    else:
        turn = None

    def lips(q: np.ndarray, jac: bool):
        if springs is None or not len(springs[0]):
            return 0.0, None, None
        pl, Jl = chain.points(q, chain.cup_seg[springs[0]], chain.cup_xi[springs[0]], jac)
        dl = pl - springs[1]
        Kd = np.einsum("kij,kj->ki", springs[2], dl)
        if turn is not None:
            dphi, kb = turn @ q - springs[3], springs[4]
        if not jac:
            e = 0.5 * float(np.sum(dl * Kd))
            return e + (0.5 * float(np.sum(kb * dphi * dphi)) if turn is not None else 0.0), None, None
        g = np.einsum("kin,ki->n", Jl, Kd)
        H = np.einsum("kin,kij,kjm->nm", Jl, springs[2], Jl)
        if turn is not None:
            g, H = g + turn.T @ (kb * dphi), H + turn.T @ (kb[:, None] * turn)
        return 0.0, g, H

    seg = np.concatenate([chain.body_seg, chain.cup_seg])
    xi = np.concatenate([chain.body_xi, chain.cup_xi])
    x2 = np.concatenate([np.zeros(chain.body_seg.size), chain.cup_x**2 if sphere else np.zeros(chain.cup_seg.size)])

    def energy(q: np.ndarray) -> float:
        pp, _ = chain.points(q, seg, xi, jac=False)
        dd = pp - c
        pen = np.sum(np.minimum(np.sqrt(np.sum(dd * dd, axis=1) + x2) - radius, 0.0) ** 2)
        e = 0.5 * float(chain.k @ (q * q)) + 0.5 * PENALTY_N_PER_M * pen
        return e + lips(q, False)[0]

    q = _onto_stroke(np.asarray(q0, dtype=float), s, lo_q, hi_q, d)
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
        _, gl, Hl = lips(q, True)
        if gl is not None:
            grad, H = grad + gl, H + Hl
        try:  # the step within the limits and on the stroke (q is on it: Σ dq = 0)
            dq = _box_qp(H, grad, lo_q - q, hi_q - q)
        except np.linalg.LinAlgError:
            break
        big = float(np.abs(dq).max())
        if big > STEP_MAX:
            dq *= STEP_MAX / big
        e0, a = (energy(q) if e_prev is None else e_prev), 1.0
        while a > 1e-4 and (e_prev := energy(q + a * dq)) > e0 + 1e-15:
            a *= 0.5
        if a <= 1e-4:
            e_prev = None  # (the last energy evaluated was not at the step taken)
        q = np.clip(q + a * dq, lo_q, hi_q)
        q[q - lo_q < LIMIT_SNAP] = lo_q[q - lo_q < LIMIT_SNAP]  # (the steps onto a limit: exactly there)
        q[hi_q - q < LIMIT_SNAP] = hi_q[hi_q - q < LIMIT_SNAP]
        if a * big <= NEWTON_TOL:
            if tension is not None:
                tension.append(_tension(grad, q, lo_q, hi_q, d))
            return q, True
    if tension is not None:
        tension.append(_tension(grad, q, lo_q, hi_q, d))
    return q, False


def _tension(grad: np.ndarray, q: np.ndarray, lo: np.ndarray, hi: np.ndarray, d: float) -> float:
    """The wire's tension [N] of a closing state: ``∂E/∂q_j = T d`` on the joints off their limits (their mean);
    with every joint at a limit, the largest tension the joints at their lower limit admit (``∂E/∂q_j >= T d``
    there: < 0 where a joint the wire holds open would close by itself)."""
    free = (q > lo) & (q < hi)
    if free.any():
        return float(np.mean(grad[free]) / d)
    at_lo = q <= lo
    return float(np.min(grad[at_lo]) / d) if at_lo.any() else 0.0


#: the wire's slack [m] resolved by :func:`slack_equilibrium` (the stroke the lips pull the finger to, bisected)
SLACK_TOL_M = 1e-9


def slack_equilibrium(
    chain: FingerChain, q0: np.ndarray, s: float, c: np.ndarray, radius: float, sphere: bool, springs: Any = None
) -> tuple[np.ndarray, float]:
    """The closing's state at the spool's stroke ``s`` with a wire that cannot push (:func:`_equilibrium` on the
    locked stroke where its tension is >= 0; where the sealed lips pull the finger closed beyond it, the wire goes
    slack: the state at the larger stroke ``s*`` at which the tension is zero, bisected to :data:`SLACK_TOL_M`).
    Returns ``(q, s*)`` (``s* = s`` with the wire taut)."""
    t: list[float] = []
    q, _ = _equilibrium(chain, q0, s, c, radius, sphere, springs, tension=t)
    if t[-1] >= 0.0:
        return q, float(s)
    lo, hi, q_hi, step = float(s), float(s), q, 1e-5
    for _ in range(30):  # bracket the zero tension: strokes past s until the wire is taut again
        hi = lo + step
        t.clear()
        q_hi, _ = _equilibrium(chain, q_hi, hi, c, radius, sphere, springs, tension=t)
        if t[-1] >= 0.0:
            break
        lo, q, step = hi, q_hi, 2.0 * step
    else:
        return q_hi, hi
    while hi - lo > SLACK_TOL_M:
        mid = 0.5 * (lo + hi)
        t.clear()
        q_mid, _ = _equilibrium(chain, q, mid, c, radius, sphere, springs, tension=t)
        if t[-1] >= 0.0:
            hi, q_hi = mid, q_mid
        else:
            lo, q = mid, q_mid
    return q_hi, hi
