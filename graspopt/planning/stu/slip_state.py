"""The slip analysis' own state along its sticking path (:mod:`graspopt.planning.stu.slip`), read at a load.

Up to the first slip the analysis' state is piecewise affine in the load: one affine piece per stage, the stages
starting at the body points' and joint limits' events (and a wire going slack), where the state is continuous and
only its rates change. :class:`SlipPath` keeps those pieces, so that the plan's certified state along a direction
(joints, wire tensions, cup wrenches, the skin's forces) is the state the certificate follows, with the joints the
analysis holds on their limits and the skin points it releases: not the bilateral linear state of the statics maps
(issue 23, point 5). Every quantity is affine within a piece, so over the loads ``[0, t]`` its extremes lie at the
pieces' ends (:meth:`SlipPath.points`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["SlipStage", "SlipPath", "SlipResult"]


@dataclass(frozen=True, eq=False)  # (array fields: identity equality)
class SlipStage:
    """One affine piece from the load ``t0`` [N]: each field (2, ...) is ``value = f[0] + t f[1]``. ``dq`` (2, nq)
    the joints from the statics' linearisation point [rad], ``u`` (2, 6) the object's displacement from it (``δc``
    [m], rotation [rad]; zeros where the moments are not balanced), ``lam`` (2, 2) the wire tensions [N], ``w``
    (2, m, nw) the cup wrenches in their frames [N, N m], ``wb`` (2, nb) the skin points' forces [N] (``<= 0``
    compressive; 0 where released), ``locked`` (nq,) the joints held on their lower limit, ``released`` the skin
    points off the object."""

    t0: float
    dq: np.ndarray
    u: np.ndarray
    lam: np.ndarray
    w: np.ndarray
    wb: np.ndarray | None
    locked: np.ndarray
    released: tuple[int, ...]

    @classmethod
    def from_stage(cls, t0: float, X: np.ndarray, W: np.ndarray, nq: int, nu: int, m: int, nw: int, cs=None):
        """The piece of the analysis' stage ``(X, W)`` (:mod:`graspopt.planning.stu.slip`) from ``t0``; ``cs`` its
        :class:`~graspopt.planning.stu.settle.Complementarity` (the joints locked, the body points released)."""
        u = np.zeros((2, 6))
        u[:, :nu] = X[nq : nq + nu].T
        wb = None
        locked = np.zeros(nq, dtype=bool)
        released: tuple[int, ...] = ()
        if cs is not None:
            locked = cs.locked.copy()
            if cs.body is not None:
                off = cs.off()
                wb = np.where(off[:, None], 0.0, cs.body_forces(X)).T.copy()
                released = tuple(int(i) for i in np.flatnonzero(off))
        return cls(t0=float(t0), dq=X[:nq].T.copy(), u=u, lam=X[nq + nu : nq + nu + 2].T.copy(),
                   w=W.reshape(2, m, nw).copy(), wb=wb, locked=locked, released=released)  # fmt: skip

    def at(self, t: float) -> dict[str, np.ndarray]:
        """The state at the load ``t`` [N] (keys as :meth:`~graspopt.mechanics.stu.statics.StaticsMaps.state`:
        ``dq``, ``u``, ``lam``, ``w``, ``wb`` where the skin has contacts; and ``locked``, ``released``)."""
        out = {k: getattr(self, k)[0] + t * getattr(self, k)[1] for k in ("dq", "u", "lam", "w")}
        if self.wb is not None:
            out["wb"] = self.wb[0] + t * self.wb[1]
        out["locked"], out["released"] = self.locked, self.released
        return out


@dataclass(frozen=True, eq=False)
class SlipPath:
    """The analysis' sticking path: its pieces in order of load, up to ``t_end`` [N] (the first slip, or the load
    where the analysis ended before it)."""

    stages: tuple[SlipStage, ...]
    t_end: float

    def state_at(self, t: float) -> dict[str, np.ndarray]:
        """The state at the load ``t`` [N] (``0 <= t <= t_end``; :meth:`SlipStage.at`): the last piece starting at or
        below ``t`` (at an event the pieces meet, the state is continuous)."""
        if not self.stages:
            raise ValueError("slip path: no stage recorded")
        if t > self.t_end * (1 + 1e-9) + 1e-12:
            raise ValueError(f"slip path: load {t:.9g} N beyond its end {self.t_end:.9g} N")
        stage = self.stages[0]
        for s in self.stages:
            if s.t0 <= t:
                stage = s
        return stage.at(t)

    def points(self, t: float) -> list[tuple[float, dict[str, np.ndarray]]]:
        """``(load, state)`` at each piece's ends within ``[0, t]``: where every affine quantity of the path up to
        ``t`` has its extremes."""
        out = []
        for i, s in enumerate(self.stages):  # each piece at both its ends (both sides of an event)
            if s.t0 > t:
                break
            end = min(self.stages[i + 1].t0 if i + 1 < len(self.stages) else math.inf, t)
            out += [(s.t0, s.at(s.t0)), (end, s.at(end))]
        return out


@dataclass(frozen=True)
class SlipResult:
    """``force`` [N] where the analysis ended, ``reason`` (``"slip"``, ``"lost"``, ``"gross_slip"``,
    ``"let_go"``, ``"cap"``, ``"limit_cycle"``: a joint limit chattering at one load, :data:`~graspopt.planning.stu.slip.LIMIT_FLIPS_MAX`, or
    the body points' and limits' complementarity without a solution among the settle step's candidates;
    ``"stage_cap"``: :data:`~graspopt.planning.stu.slip.STAGES_MAX`),
    ``first_slip`` [N] (the first cone saturation: the sticking certificate's own limit),
    ``sliding`` (cups sliding at the end, by index), ``stages``, ``notes`` (tied cone events whose rate problem
    had several, no or mechanism solutions: :mod:`graspopt.planning.stu.slip`)."""

    force: float
    reason: str
    first_slip: float
    sliding: tuple[int, ...]
    stages: int
    notes: tuple[str, ...] = ()
    #: how the finger body's contacts entered (the planner's, :func:`~graspopt.planning.stu.slip_plan.slip_with_body`:
    #: ``"released"``, ``"none"``; ``""`` a direct call)
    body: str = ""
    #: the largest force [N] of a body point in contact in the analysed states up to the first slip (> 0: a linearised
    #: skin contact pulls; ``-inf`` without body contact)
    body_force_max: float = -math.inf
    #: the analysis' own state along its sticking path, up to the first slip (or its end before it): the plan's
    #: certified states are read from it (:mod:`graspopt.planning.stu.slip_state`); ``None`` where nothing was solved
    path: SlipPath | None = field(default=None, compare=False)  # (not in ==: two analyses agree on their results)
