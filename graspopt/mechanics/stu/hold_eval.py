"""The residual of the STU hand's nonlinear statics (:mod:`graspopt.mechanics.stu.hold`, its module docstring has
the model) and the statics data at an evaluated state.

One evaluation is one Pinocchio kinematics pass over all cups
(:meth:`~graspopt.kinematics.model.RobotModel.frame_kinematics`: positions ``p``, rotations ``R_L``, Jacobians
``J``) and then the glue that turns them into the residual rows: the object's material points, the contact
frames ``R_L B``, the lips' deflections (and the ring model's ``log``), the cup wrenches and the finger, object
and tendon rows. That glue is some forty NumPy calls on arrays of a dozen cups, so its cost is NumPy's per-call
overhead; the compiled kernel ``graspopt._socp_c._hold.residual`` (hold_kernels.c) does it in one call.
:meth:`HoldEvaluator.glue` is the NumPy form: the reference (tests/test_stu_hold_kernels.py compares the two; the
small products BLAS sums in its own order agree to rounding) and the path where the extension is not built.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace
from typing import Any

import numpy as np

from graspopt.mechanics.stu.hold_solve import finger_blocks
from graspopt.mechanics.stu.statics import FingerStatics, _add_body, _contact_stiffness, _tangent

__all__ = ["HoldEvaluator"]

try:
    from graspopt._socp_c import _hold
except ImportError as _e:  # pragma: no cover - the extension is not built: the NumPy glue
    _hold = None
    logging.getLogger(__name__).warning(
        "graspopt._socp_c._hold is not built (%s): the hold's residual and tangent run on their NumPy forms "
        "(slower, same model); run `pip install -e .`",
        _e,
    )

_LEVER = 0.05  # m: scale of the moment rows in the convergence test (moments per 50 mm of lever)


def _rot(w: np.ndarray) -> np.ndarray:
    """The rotation matrix of a rotation vector (Rodrigues; first order below 1e-12 rad)."""
    x, y, z = (float(v) for v in w)
    th = math.sqrt(x * x + y * y + z * z)
    if th < 1e-12:
        return np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
    s, c = math.sin(th) / th, (1.0 - math.cos(th)) / (th * th)
    return np.array(
        [
            [1.0 - c * (y * y + z * z), -s * z + c * x * y, s * y + c * x * z],
            [s * z + c * x * y, 1.0 - c * (x * x + z * z), -s * x + c * y * z],
            [-s * y + c * x * z, s * x + c * y * z, 1.0 - c * (x * x + y * y)],
        ]
    )


def _log(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (m, 3) of rotation matrices (m, 3, 3)."""
    Rf = R.reshape(-1, 9)
    th = np.arccos(np.minimum(np.maximum((Rf[:, 0] + Rf[:, 4] + Rf[:, 8] - 1.0) / 2.0, -1.0), 1.0))
    v = (Rf[:, _VEE_I] - Rf[:, _VEE_J]) / 2.0  # vee of the skew part: R_21 - R_12, R_02 - R_20, R_10 - R_01
    big = th >= 1e-9
    if big.all():
        return v * (th / np.sin(th))[:, None]
    scale = np.where(big, th / np.where(big, np.sin(th), 1.0), 1.0)
    return v * scale[:, None]


_VEE_I, _VEE_J = np.array([7, 2, 3]), np.array([5, 6, 1])  # flat indices of (2, 1), (0, 2), (1, 0); transposed


def _moment_sum(r: np.ndarray, F: np.ndarray) -> np.ndarray:
    """``Σ_c r_c × F_c`` of (m, 3) arrays, from the one product ``S = rᵀ F`` (``S_ij = Σ r_i F_j``)."""
    S = (r.T @ F).reshape(9)
    return S[_CROSS_I] - S[_CROSS_J]


_CROSS_I, _CROSS_J = np.array([5, 6, 1]), np.array([7, 2, 3])  # flat indices of (1, 2), (2, 0), (0, 1); transposed


class HoldEvaluator:
    """Residual and current statics data of the nonlinear model at ``(q, u, λ)`` (all cups at once: one
    Pinocchio kinematics pass per evaluation, :meth:`~graspopt.kinematics.model.RobotModel.frame_kinematics`;
    the skin's contacts where ``st0.body_model`` is set). Public for callers that differentiate the hold
    equations (:mod:`graspopt.design.stu.hold_grad`)."""

    def __init__(self, model: Any, st0: FingerStatics, center: np.ndarray, moment_balance: bool, ring: bool):
        self.model, self.st0, self.mb, self.ring = model, st0, moment_balance, ring
        self.body = st0.body_model  # the skin's contact points (None: only the cups touch)
        self.c0 = np.asarray(center, dtype=float)
        self.nw = 6 if ring else 3
        self.kc = _contact_stiffness(st0, self.nw)
        self.kc_all = np.ascontiguousarray(np.tile(self.kc, st0.m))  # tangent_system's k_c (m nw,)
        self.names = [model.frame_id(n) for n in st0.names]  # frame ids: looked up once
        self.a0, self.R_L0, _ = model.frame_kinematics(st0.q, self.names)
        # the contact frame turns with the cup's link: frames(q) = R_L(q) @ (R_L(q_w)ᵀ R_c0)
        self.B = np.einsum("mji,mjk->mik", self.R_L0, np.asarray(st0.frames))
        if st0.anchors is not None:  # the lips stuck where they sealed (formed_state): preloaded at st0.q
            self.a0 = np.asarray(st0.anchors, dtype=float).copy()
        if st0.anchor_rot is not None:  # the ring's springs at rest at the cup's rotation where it sealed
            self.R_L0 = np.asarray(st0.anchor_rot, dtype=float).copy()
        self.R_L0T = np.ascontiguousarray(self.R_L0.transpose(0, 2, 1))
        self.r0 = self.a0 - self.c0  # the material points' lever arms (at the wrap, or where the lips sealed)
        # the fingers' joints (the tangent's block structure, :func:`finger_blocks`; one group where none)
        blocks = finger_blocks(st0.J, st0.D)
        joints = np.arange(st0.nq)
        self.groups = [joints] if blocks is None else [joints[cols] for _, cols in blocks]
        self.DT = np.ascontiguousarray(st0.D.T)
        nq, nu = st0.nq, (6 if moment_balance else 3)
        # _scaled_norm's weights: moments per 50 mm of lever, tendon lengths in mm
        self.scale = np.concatenate([np.full(nq, 1.0 / _LEVER), np.ones(3), np.full(nu - 3, 1.0 / _LEVER), [1e3, 1e3]])
        # the kernel's constant arguments (C-contiguous float64)
        f64 = np.ascontiguousarray
        self._const = tuple(f64(x, dtype=float) for x in (self.c0, self.r0, self.B, self.R_L0T, self.kc, st0.k, st0.D))

    def __call__(self, q: np.ndarray, u: np.ndarray, lam: np.ndarray, s: float, load: np.ndarray, locked=None):
        """``(residual, data, w)``: ``data`` is what :meth:`statics` turns into the statics at this state."""
        p, RL, J = self.model.frame_kinematics(q, self.names)
        if _hold is None:
            res, frames, r, w = self.glue(q, u, lam, s, load, p, RL, J)
        else:
            res, frames, r, w = self.compiled(q, u, lam, s, load, p, RL, J)
        body = None
        if self.body is not None:  # the skin's contacts (graspopt.mechanics.stu.body): the cups' form, row by row
            body = self.body.linear(q, self.c0 + u[:3], u[3:6] if u.size >= 6 else None)
            if body.nb:
                nq, nu = self.st0.nq, (6 if self.mb else 3)
                res[:nq] += body.a_T(body.w_ref)
                res[nq : nq + nu] += body.U[:, :nu].T @ body.w_ref
        return res, (q, J, frames, r, w, locked, body), w

    def compiled(self, q, u, lam, s, load, p, RL, J):
        """:meth:`glue` by the compiled kernel (one call; the same operations, BLAS's sums in plain order)."""
        st0, m, nw = self.st0, self.st0.m, self.nw
        res = np.empty(st0.nq + (6 if self.mb else 3) + 2)
        frames, r, w = np.empty((m, 3, 3)), np.empty((m, 3)), np.empty((m, nw))
        f64 = np.ascontiguousarray
        _hold.residual(
            f64(q, dtype=float),
            f64(u, dtype=float),
            f64(lam, dtype=float),
            float(s),
            f64(load, dtype=float),
            p,
            RL,
            J,
            *self._const,
            self.ring,
            self.mb,
            res,
            frames,
            r,
            w,
        )
        return res, frames, r, w

    def glue(self, q, u, lam, s, load, p, RL, J):
        """``(residual, frames, r, w)`` at ``(q, u, λ)`` from the kinematics there (``p``, ``RL``, ``J``): the
        NumPy reference of the compiled kernel."""
        st0, nw, m = self.st0, self.nw, self.st0.m
        nq, nu = st0.nq, (6 if self.mb else 3)
        c = self.c0 + u[:3]
        a = c + self.r0 @ _rot(u[3:]).T
        r = a - c
        frames = RL @ self.B
        # the lip's deflection and (ring) the link's rotation from q_w less the object's, in base axes
        d = np.empty((m, nw // 3, 3))
        d[:, 0] = p - a
        if self.ring:
            d[:, 1] = _log(RL @ self.R_L0T) - u[3:]
        w = (d @ frames).reshape(m, nw) * self.kc  # K_c Rᵀ d: d @ R = (Rᵀ d)ᵀ per cup
        G = np.zeros((m, 6))  # the cup's force and moment on the object, base axes
        G[:, :nw] = (w.reshape(m, nw // 3, 3) @ frames.transpose(0, 2, 1)).reshape(m, nw)
        res = np.empty(nq + nu + 2)
        res[:nq] = st0.k * q - st0.D @ lam + J.reshape(m * 6, -1).T @ G.reshape(m * 6)
        tot = G.sum(axis=0)
        res[nq : nq + 3] = load + tot[:3]
        if self.mb:
            res[nq + 3 : nq + 6] = _moment_sum(r, G[:, :3]) + tot[3:]
        res[nq + nu :] = self.DT @ q - s
        return res, frames, r, w

    def tangent(self, data: tuple, blocks: Any) -> np.ndarray:
        """The Newton matrix at an evaluated state (``data`` of :meth:`__call__`): ``tangent_system``'s ``M``
        without the locked rows (the hold solver's fixed rows are not read), by the compiled kernel where it is
        built, else :func:`~graspopt.mechanics.stu.statics._tangent` (the reference; ``blocks`` its
        :func:`finger_blocks`)."""
        if _hold is None:
            return _tangent(self.statics(data, False), self.mb, self.ring, blocks, self.kc_all, lock=False)[0]
        _, J, frames, r = data[:4]
        body = data[6] if len(data) > 6 else None
        n = self.st0.nq + (6 if self.mb else 3) + 2
        M = np.empty((n, n))
        f64 = np.ascontiguousarray
        k, D = self._const[5], self._const[6]
        _hold.tangent(
            f64(frames, dtype=float), f64(J, dtype=float), f64(r, dtype=float), self.kc_all, k, D, self.ring, self.mb, M
        )
        if body is not None and body.nb:
            _add_body(M, body, self.st0.nq, 6 if self.mb else 3)
        return M

    def statics(self, data: tuple, linearised: bool = True) -> FingerStatics:
        """The :class:`FingerStatics` at an evaluated state (``data`` of :meth:`__call__`; cup wrenches as
        ``w_ref``); ``linearised``: the skin's friction rows as the linearised statics take them
        (:meth:`~graspopt.mechanics.stu.body.BodyStatics.elastoplastic`; else the smooth law's tangent)."""
        q, J, frames, r, w, locked = data[:6]
        body = data[6] if len(data) > 6 else None  # (the body's contacts at this state, if any)
        if linearised and body is not None and self.body.mu > 0.0:  # the skin's friction, linearised
            body = body.elastoplastic(self.body.mu, self.body.kt)
        return replace(
            self.st0,
            q=np.asarray(q, dtype=float).copy(),
            J=J,
            frames=frames,
            r=r,
            w_ref=w.copy(),
            locked=locked,
            body=body,
        )


_Evaluator = HoldEvaluator  # the module's own name for it

_LAST: list[HoldEvaluator] = []  # the last evaluator built: the winding path solves one wrap a dozen times


def _evaluator(model: Any, st0: FingerStatics, center: Any, moment_balance: bool, ring: bool) -> HoldEvaluator:
    """A :class:`HoldEvaluator` for these arguments: the last one built where it was for the same objects (its
    set-up, one kinematics pass at the wrap, is a tenth of a hold solve on the winding path)."""
    c = np.asarray(center, dtype=float)
    if _LAST:
        ev = _LAST[0]
        if (
            ev.model is model
            and ev.st0 is st0
            and (ev.mb, ev.ring) == (moment_balance, ring)
            and np.array_equal(ev.c0, c)
        ):
            return ev
    _LAST[:] = [HoldEvaluator(model, st0, c, moment_balance, ring)]
    return _LAST[0]
