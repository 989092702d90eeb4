"""The linear algebra of the hold's quasi-Newton method (:func:`graspopt.mechanics.stu.hold.nonlinear_hold`)
and the finger structure it uses (:func:`finger_blocks`, also :func:`~graspopt.mechanics.stu.statics.tangent_system`'s).

The Newton matrix ``B`` of the STU statics (:func:`~graspopt.mechanics.stu.statics.tangent_system`, with unit
rows ``e_i`` for the locked joints and slack wires) has the structure of the hand: each finger's cups act on
that finger's joints only, so its joint block is block-diagonal per finger, coupled through the object's
``u`` (6) and the two wire tensions. :class:`BlockInverse` applies ``B⁻¹`` by block elimination: an explicit
inverse per finger (about 40 x 40 each) and the Schur complement of the few coupling unknowns, after which
each application is a handful of matrix-vector products (NumPy has no reusable LU factorisation, and one
dense solve of the about 80 free unknowns costs more than the finger inverses).

:class:`BroydenInverse` carries Broyden's rank-one updates of ``B`` (``B += (y - B dx) dxᵀ / dxᵀdx``) as
Sherman-Morrison corrections of that inverse instead of updating and solving the dense matrix: the same
matrices, so the same steps up to rounding.

:func:`_iterate` is the iteration itself, on the hold's residual with its active set fixed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["BlockInverse", "BroydenInverse", "finger_blocks"]

#: the hold's solver evaluates the tangent again where a step leaves more than this fraction of the residual
REFRESH_RATIO = 0.25
#: ... but at most every REFRESH_AFTER + 1 iterations (Broyden's updates in between)
REFRESH_AFTER = 2
#: where the quasi-Newton and then Newton's iteration fail, Newton's again from the same start, each step backtracked:
#: halved until the residual falls by the Armijo fraction ``1e-4 t`` of its norm, at most LINE_SEARCH_HALVINGS times
#: (chosen; the shortest step is then taken anyway). The skin's saturating springs and the contacts' rounded kinks give
#: a tangent whose full step can overshoot and cycle: the fountain pen's winding with the skin's friction stalled at a
#: residual of 0.006 in 200 full steps, and converges in 8 backtracked ones. Only as the last resort: with the skin's
#: friction the statics can have more than one state near a start (a saturated spring's slip), and the backtracked
#: steps need not reach the one the full steps reach where those converge (the melon's +-y certificates 6.70 against
#: 8.89 N, the R_min silica-gel cylinder's 22.3 against 14.2 N, had every Newton solve been backtracked)
LINE_SEARCH_HALVINGS = 10


def _scaled_norm(res: np.ndarray, scale: np.ndarray) -> float:
    """The residual's largest component, moments per ``_LEVER`` and tendon lengths in mm (``scale``)."""
    return float(np.abs(res * scale).max())


def _iterate(
    ev,
    q,
    u,
    lam,
    stroke,
    f_ext,
    slack,
    locked,
    *,
    quasi,
    max_iter,
    moment_balance,
    ring,
    tol,
    max_step,
    line_search=False,
):
    """Iterate on the statics residual from ``(q, u, λ)`` with the wires ``slack`` fixed (λ = 0 there) and the
    joints ``locked`` at their lower limit (q = 0 there; their finger row's residual is the limit's reaction).

    ``quasi``: the tangent at the first iterate, Broyden's updates after each step, the tangent again where
    a step leaves more than ``REFRESH_RATIO`` of the residual (at most every ``REFRESH_AFTER + 1``
    iterations); else Newton with the tangent at every iterate (``line_search``: its step backtracked,
    :data:`LINE_SEARCH_HALVINGS`). Returns ``(q, u, λ, residual, (statics,
    cup wrenches), iterations, converged)``."""
    st0 = ev.st0
    nq, nu = st0.nq, (6 if moment_balance else 3)
    q, u, lam = q.copy(), u.copy(), lam.copy()
    inv, prev, dx, step = None, math.inf, None, None  # B⁻¹ (with Broyden's updates), the last step (and unlimited)
    fresh = 0  # iterations since the tangent was evaluated
    norm, data, w, reaction = math.inf, None, None, np.zeros(nq)
    lk = locked.copy()
    ilk, isl = np.flatnonzero(lk), np.flatnonzero(slack)
    # the rows of B that are e_i (locked joints, slack wires; Broyden's updates keep them so): dx_i = -res_i
    fixed = np.concatenate([ilk, nq + nu + isl])
    layout = None  # BlockInverse's (the fixed rows do not change in here)

    def evaluate(q, u, lam):
        res, data, w = ev(q, u, lam, stroke, f_ext, lk)
        reaction = np.zeros(nq)  # the limit's torque on a locked joint (>= 0 to hold it)
        if ilk.size:
            reaction[ilk] = res[ilk]
            res[ilk] = q[ilk]  # locked: q_j = 0 (tangent_system's row e_j)
        if isl.size:
            res[nq + nu + isl] = lam[isl]
        return res, data, w, reaction, _scaled_norm(res, ev.scale)

    trial = None  # Newton's line search: the accepted point's evaluation
    for k in range(1, max_iter + 1):
        res, data, w, reaction, norm = evaluate(q, u, lam) if trial is None else trial
        trial = None
        if norm <= tol:
            return q, u, lam, norm, (ev.statics(data), w, reaction), k, True
        if not math.isfinite(norm):
            break
        fresh += 1
        try:
            if inv is None or not quasi or (norm > REFRESH_RATIO * prev and fresh > REFRESH_AFTER):
                fresh = 0
                blocks = finger_blocks(data[1], st0.D)  # (its zeros checked on this J)
                # the fixed rows (unit rows: tangent_system's locked joints, the slack wires) are not read
                B = ev.tangent(data, blocks)
                if blocks is None:
                    layout = None  # the whole joint block as one
                elif layout is None:
                    layout = BlockInverse.layout(B.shape[0], fixed, ev.groups)
                inv = BroydenInverse(BlockInverse(B, fixed, ev.groups if blocks else [np.arange(nq)], layout))
                g = inv.solve(res)
            elif dx is not None and (dd := float(dx @ dx)) > 0.0:  # Broyden: along the last step (the geometric
                g = inv.update(inv.solve(res), step, dx, dd)  # stiffness the tangent lacks)
            else:
                g = inv.solve(res)
        except np.linalg.LinAlgError:
            break
        if not np.isfinite(g).all():  # a tangent singular in floating point (e.g. a subnormal contact stiffness)
            break
        prev = norm
        step = -g
        dx = step.copy()
        big = float(np.abs(dx[:nq]).max())
        if big > max_step:
            dx *= max_step / big
        if line_search and not quasi:  # backtracking (LINE_SEARCH_HALVINGS)
            t = 1.0
            for _ in range(LINE_SEARCH_HALVINGS + 1):
                qt, ut, lt = q + t * dx[:nq], u.copy(), lam + t * dx[nq + nu :]
                ut[:nu] += t * dx[nq : nq + nu]
                trial = evaluate(qt, ut, lt)
                if trial[-1] <= (1.0 - 1e-4 * t) * norm:
                    break
                t *= 0.5
            else:  # no step along Newton's direction reduces the residual: a stationary point of it, not a state
                trial = None
                break
            q, u, lam = qt, ut, lt
            continue
        q = q + dx[:nq]
        u[:nu] += dx[nq : nq + nu]
        lam = lam + dx[nq + nu :]
    if trial is not None:  # the last step's point, evaluated by the line search
        res, data, w, reaction, norm = trial
        if norm <= tol:
            return q, u, lam, norm, (ev.statics(data), w, reaction), max_iter, True
    return q, u, lam, norm, (None if data is None else ev.statics(data), w, reaction), max_iter, False


def finger_blocks(J: np.ndarray, D: np.ndarray) -> tuple[tuple[Any, Any], ...] | None:
    """Per finger (column of ``D``): ``(cups, joints)`` (slices where contiguous, else index arrays) such that
    every cup's Jacobian in ``J`` (m, 6, nq) is zero outside its finger's joints; ``None`` where ``J`` is not so
    structured. Each finger is its own kinematic chain, so its cups' Jacobians are: the ``q q`` block of
    :func:`tangent_system`'s matrix is then block-diagonal per finger (one product per finger instead of one
    over all joints). The partition is found once per ``D`` (every state of one wrap shares it), the zeros are
    checked on every ``J`` (the check is exact: a zero block's product is exactly zero)."""
    if _BLOCKS and _BLOCKS[0][0] is D and _BLOCKS[0][1] == J.shape:
        blocks = _BLOCKS[0][2]
    else:
        blocks = _partition(J, D)
        if blocks is None:
            return None
        _BLOCKS[:] = [(D, J.shape, blocks)]  # (kept only where found: the zeros are checked below, every time)
    nq = J.shape[2]
    for cups, cols in blocks:  # the zeros outside each finger's joints, on this J
        Jc = J[cups]
        if isinstance(cols, slice):
            if Jc[:, :, : cols.start].any() or Jc[:, :, cols.stop :].any():
                return None
        else:
            out = np.ones(nq, dtype=bool)
            out[cols] = False
            if Jc[:, :, out].any():
                return None
    return blocks


_BLOCKS: list[tuple[np.ndarray, tuple[int, ...], Any]] = []  # (D, J's shape, its finger_blocks partition)


def _as_slice(idx: np.ndarray) -> Any:
    """``idx`` (sorted indices) as a slice where they are contiguous."""
    if idx.size and idx[-1] - idx[0] + 1 == idx.size:
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return idx


def _partition(J: np.ndarray, D: np.ndarray) -> tuple[tuple[Any, Any], ...] | None:
    """The candidate partition of :func:`finger_blocks`: each finger's joints (``D``'s non-zero rows) and the cups
    whose Jacobians touch them; ``None`` where a cup touches two fingers or a joint belongs to none or two."""
    m, _, nq = J.shape
    if D.shape[1] < 2:
        return None
    nz = np.abs(J).max(axis=1) > 0.0  # (m, nq): the cups' non-zero Jacobian columns
    cup_count, joint_count = np.zeros(m, dtype=int), np.zeros(nq, dtype=int)
    blocks = []
    for f in range(D.shape[1]):
        cols = np.flatnonzero(D[:, f])
        cups = np.flatnonzero(nz[:, cols].any(axis=1))
        cup_count[cups] += 1
        joint_count[cols] += 1
        blocks.append((_as_slice(cups), _as_slice(cols)))
    if not (np.all(cup_count == 1) and np.all(joint_count == 1)):
        return None
    return tuple(blocks)


class BlockInverse:
    """``B⁻¹`` of a square ``B`` whose rows ``fixed`` are unit rows ``e_i`` and whose rows and columns in
    ``groups`` (index arrays, e.g. each finger's joints) form a block-diagonal matrix (zero between two groups).

    The indices in no group and not fixed are the coupling unknowns ``v``; ``B`` restricted to the free
    indices is eliminated group by group (explicit inverses ``P_g⁻¹``) onto the Schur complement in ``v``.
    Raises :class:`numpy.linalg.LinAlgError` where a block or the Schur complement is singular."""

    def __init__(self, B: np.ndarray, fixed: np.ndarray, groups: list[np.ndarray], layout: tuple | None = None):
        """``layout``: :meth:`layout` of these ``B.shape[0]``, ``fixed``, ``groups`` (computed here if not given:
        the hold solver keeps it while its fixed rows do not change). Only ``B``'s free rows are read."""
        n = B.shape[0]
        order, sizes = layout if layout is not None else self.layout(n, fixed, groups)
        nf = sum(sizes)
        Br = B[order]
        Bo = Br[:, order]
        Pinv = np.zeros((nf, nf))  # block-diagonal: one explicit inverse per group
        o = 0
        for size in sizes:
            e = o + size
            Pinv[o:e, o:e] = np.linalg.inv(Bo[o:e, o:e])
            o = e
        self.Y = Pinv @ Bo[:nf, nf:]  # P⁻¹ E
        self.Ep = Bo[nf:, :nf]
        self.Sinv = np.linalg.inv(Bo[nf:, nf:] - self.Ep @ self.Y)
        self.Pinv, self.order, self.nf, self.n = Pinv, order, nf, n
        self.fixed = fixed
        self.C = Br[:, fixed] if fixed.size else None  # the free rows' coupling to the fixed unknowns

    @staticmethod
    def layout(n: int, fixed: np.ndarray, groups: list[np.ndarray]) -> tuple[np.ndarray, list[int]]:
        """The free unknowns in elimination order (each group's, then the coupling unknowns) and the groups'
        free sizes."""
        free = np.ones(n, dtype=bool)
        free[fixed] = False
        qf = [g[free[g]] for g in groups]  # each group's free indices
        in_group = np.zeros(n, dtype=bool)
        for g in groups:
            in_group[g] = True
        order = np.concatenate([*qf, np.flatnonzero(free & ~in_group)])
        return order, [g.size for g in qf]

    def solve(self, r: np.ndarray) -> np.ndarray:
        """``x = B⁻¹ r``."""
        nf, order = self.nf, self.order
        x = np.empty(self.n)
        rf = r[order]
        if self.C is not None:
            xf = r[self.fixed]  # the unit rows: x_i = r_i
            x[self.fixed] = xf
            rf -= self.C @ xf
        t = self.Pinv @ rf[:nf]
        xv = self.Sinv @ (rf[nf:] - self.Ep @ t)
        x[order[:nf]] = t - self.Y @ xv
        x[order[nf:]] = xv
        return x


class BroydenInverse:
    """``B_k⁻¹`` where ``B_k`` is ``B_0`` (a :class:`BlockInverse`) after ``k`` of Broyden's updates
    ``B_{j+1} = B_j + a_j b_jᵀ``, ``a_j = y_j - B_j dx_j``, ``b_j = dx_j / dx_jᵀdx_j`` (Sherman-Morrison:
    ``B_{j+1}⁻¹ r = x - z_j (b_jᵀ x) / (1 + b_jᵀ z_j)``, ``x = B_j⁻¹ r``, ``z_j = B_j⁻¹ a_j``).

    The fixed rows stay unit rows (``z_j`` is zero there): what the dense update gives them up to rounding, and
    the solve reads ``x_i = r_i`` there in either form."""

    def __init__(self, inv0: BlockInverse):
        self.inv0 = inv0
        self.terms: list[tuple[np.ndarray, np.ndarray, float]] = []

    def solve(self, r: np.ndarray) -> np.ndarray:
        """``B_k⁻¹ r``."""
        x = self.inv0.solve(r)
        for z, b, den in self.terms:
            x -= z * (float(b @ x) / den)
        return x

    def update(self, g: np.ndarray, step: np.ndarray, dx: np.ndarray, dd: float) -> np.ndarray:
        """Broyden's update along the last step ``dx`` (``dd = dxᵀdx``), from the residual ``r`` there as
        ``g = B_k⁻¹ r`` and ``step = -B_k⁻¹ r_prev`` (the previous step before its length limit): then
        ``z = B_k⁻¹ (r - r_prev - B_k dx) = g + step - dx``. Returns ``B_{k+1}⁻¹ r`` (the next step is its
        negative). Raises :class:`numpy.linalg.LinAlgError` where the update makes ``B`` singular."""
        z = g + step - dx
        z[self.inv0.fixed] = 0.0
        b = dx / dd
        den = 1.0 + float(b @ z)
        if den == 0.0 or not math.isfinite(den):
            raise np.linalg.LinAlgError("Broyden's update is singular")
        self.terms.append((z, b, den))
        return g - z * (float(b @ g) / den)
