"""The STU statics SOCP: one actuation state (spool stroke, vacuum) against every load direction.

The hand's cup wrenches are affine in the stroke ``s`` and the load ``t`` (finger statics,
:mod:`graspopt.mechanics.stu.statics`), so the conic program has three variables ``x = (t, p, s / STROKE_UNIT)``,
``p = P / P_max`` the scaled vacuum and the stroke in millimetres (:data:`STROKE_UNIT`: in metres its column is
four orders above the others, and the IPM and Clarabel stalled on a design study's R_max cylinder)::

    per state j in {hold, load 1..K} and cup c, with w = w0 + s ws + t wt[j] (t = 0 in the hold state):
      friction   ‖(f_t1, f_t2[, τ_n / r, (2μ/r) τ_t1, (2μ/r) τ_t2])‖ <= μ (f_n + P S)
                                      (rim compression f_n + P S; the ring's pooled cone, MuJoCo's elliptic one)
      rim        ‖(τ_t1, τ_t2)‖ <= (r / 2) (f_n + P S)   (``ring_cone = "separate"`` only: friction with torsion
                                      ‖(f_t1, f_t2, τ_n / r)‖ <= μ (f_n + P S) and this bound apart)
      tendon     0 <= λ_f <= T_max                                   (the wire pulls, the motor's limit)
      body       w_b <= 0 per body point in contact                  (``body_compressive`` only: the skin is
                                                                     pushed, never pulled)
    0 <= s,  0 <= p <= 1

- ``"max_load"``: max t at a fixed (P, s): the plan's certificate (the worst direction of the set).
- ``"min_vacuum"``: min P with t fixed to the required force, s free: the planner's choice of the state.

The ring model's limits (a cup of rim radius r): a bending moment M tilts the rim pressure
``(f_n + P S)/(2π r) + M cos φ / (π r²)``, which stays non-negative (the seal holds) while
``M <= r (f_n + P S) / 2``; friction on the rim at radius r bounds torsion by ``μ r (f_n + P S)``,
combined elliptically with the tangential force as in Dex-Net 3.0's suction ring (Mahler et al., 2018),
whose separate material limit ``π r κ`` on bending is :class:`graspopt.mechanics.contact.RingSuctionContact`.
By default the three are pooled in one elliptic cone, the validation engine's (:mod:`graspopt.mechanics.stu.cone`).

Clarabel data (the same compact standard form as :class:`graspopt.planning.socp.fast.FastSOCP`:
``min q'x  s.t.  A x + s = b, s ∈ K``, ``P = 0``): :meth:`StaticsSOCP.standard_form` returns
``(P, q, A, b, cones)`` with cones ``[ZeroConeT, NonnegativeConeT, SecondOrderConeT...]``. ``A`` has a
fixed dense pattern (three columns), so a new geometry of the same sizes only overwrites numbers
(``update`` + ``solve``); nothing here imports cvxpy. The readable reference, the full linear statics as cvxpy
equalities (no elimination), for tests and the bench, is :class:`graspopt.planning.stu.socp_reference.CvxpyStatics`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from graspopt._validate import nonneg, positive
from graspopt.errors import Infeasible, InvalidInput, SolverFailed
from graspopt.mechanics.stu.cone import DEFAULT_RING_CONE, RING_CONES
from graspopt.mechanics.stu.statics import StaticsMaps

__all__ = ["StaticsProblem", "StaticsSolution", "StaticsSOCP", "OBJECTIVES", "STROKE_UNIT"]

OBJECTIVES = ("max_load", "min_vacuum")

#: [m] the unit of the SOCP's stroke variable (``x[2]``): 1 mm, so that the stroke's column (N per unit) is of the
#: order of the load's and the vacuum's (in metres it is 1e4-1e5 N/m against 1 N/N; the compiled IPM then stopped
#: with a numerical error and Clarabel, without iterative refinement, with InsufficientProgress; scaled, 8 iterations)
STROKE_UNIT = 1.0e-3


@dataclass(frozen=True)
class StaticsProblem:
    """What the statics SOCP reads (SI). ``states`` selects load directions of ``maps`` (default all).

    ``mu`` friction; ``cup_area`` S [m²] per cup; ``vacuum_max`` [Pa]; ``objective`` with ``vacuum``
    [Pa] and ``stroke`` [m] fixed (max_load) or ``force`` [N] fixed (min_vacuum). ``stroke=None``
    with max_load: the stroke is chosen too (the largest worst-direction load at that vacuum).
    """

    maps: StaticsMaps
    mu: float
    cup_area: float
    vacuum_max: float
    objective: str = "max_load"
    vacuum: float = 0.0
    stroke: float | None = 0.0
    force: float = 0.0
    states: tuple[int, ...] | None = None
    #: keep every body point in contact compressive in every state (``w_b <= 0``): a certificate that ends where the
    #: first lifts off; off (the default), the linearised body contacts are bilateral here and the event-driven slip
    #: analysis (:mod:`graspopt.planning.stu.slip`) releases a point that lifts off
    body_compressive: bool = False
    #: ``min_vacuum`` at the given ``stroke`` (else the stroke is chosen too)
    fix_stroke: bool = False
    #: the least stroke [m] a chosen stroke may take (the closing's reference stroke where the lips stick where they
    #: sealed on the way there, ``lip_shear``: a shorter stroke is a closing that never sealed them so)
    stroke_min: float = 0.0
    #: the ring cup's cone (:mod:`graspopt.mechanics.stu.cone`): ``"pooled"`` MuJoCo's one elliptic cone (the
    #: default), ``"separate"`` friction and rim bending bounded apart
    ring_cone: str = DEFAULT_RING_CONE

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise InvalidInput(f"objective = {self.objective!r}: expected one of {OBJECTIVES}", key="objective")
        for k, unit in (("mu", None), ("cup_area", "mm2"), ("vacuum", "kPa"), ("stroke", "mm"), ("force", "N"),
                        ("stroke_min", "mm")):  # fmt: skip
            v = getattr(self, k)
            if v is None and k == "stroke":
                if self.objective == "max_load":
                    continue  # the stroke is then a decision variable
                raise InvalidInput(
                    f"StaticsProblem.stroke = None: a free stroke needs objective 'max_load', not {self.objective!r}",
                    key="stroke",
                )
            nonneg(v, k, unit, owner="StaticsProblem")
        positive(self.vacuum_max, "vacuum_max", "kPa", owner="StaticsProblem")
        if self.ring_cone not in RING_CONES:
            raise InvalidInput(f"ring_cone = {self.ring_cone!r}: expected one of {RING_CONES}", key="ring_cone")
        if self.states is None:
            object.__setattr__(self, "states", tuple(range(self.maps.directions.shape[0])))

    @property
    def K(self) -> int:
        return len(self.states)


@dataclass(frozen=True)
class StaticsSolution:
    """A solved statics SOCP: ``t`` [N], ``vacuum`` [Pa], ``stroke`` [m], the binding state(s) and cups."""

    t: float
    vacuum: float
    stroke: float
    worst: tuple[int, ...]
    binding: tuple[str, ...]
    solve_s: float
    iterations: int
    problem: StaticsProblem = field(repr=False)

    def state(self, k: int | None, t: float | None = None) -> dict[str, np.ndarray]:
        """Cup wrenches, tensions, displacements in load state ``k`` (None: hold) at load ``t`` (default: self.t)."""
        return self.problem.maps.state(self.stroke, self.t if t is None else t, k)

    @property
    def tension(self) -> float:
        """Hold-state wire tension [N] (the larger of the two fingers)."""
        return float(np.max(self.state(None)["lam"]))


def _body_points(prob: StaticsProblem) -> int:
    """The finger body's contact points constrained to stay compressive (``prob.body_compressive``; the maps' points
    in contact, :mod:`graspopt.mechanics.stu.body`; 0 without)."""
    maps = prob.maps
    return 0 if not prob.body_compressive or maps.wb0 is None else int(np.sum(maps.statics.body.normal))


class StaticsSOCP:
    """Build once per size (cups m, states K, objective, ring), re-solve with new numbers. ``solver``: the
    back-end of :mod:`graspopt.planning.conic` (default the compiled IPM, Clarabel as fallback/reference)."""

    def __init__(
        self,
        m: int,
        K: int,
        *,
        ring: bool,
        objective: str,
        free_stroke: bool | None = None,
        settings: dict | None = None,
        solver: str | None = None,
        nb: int = 0,
        ring_cone: str = DEFAULT_RING_CONE,
    ) -> None:
        self.solver = solver
        self.m, self.K, self.ring, self.objective = int(m), int(K), bool(ring), objective
        self.ring_cone = ring_cone if self.ring else ""
        self.rim = self.ring_cone == "separate"  # a separate rim cone per cup and state
        self.nb = int(nb)  # the finger body's contact points in the maps (each stays compressive in every state)
        # (default: chosen with min_vacuum, fixed with max_load)
        self.free_stroke = objective == "min_vacuum" if free_stroke is None else bool(free_stroke)
        # the cup cone's rows: μ(f_n + P S), f_t1, f_t2[, τ_n / r[, (2μ/r) τ_t1, (2μ/r) τ_t2 pooled]]
        self.nf = 3 if not ring else (4 if self.rim else 6)
        self._settings = dict(settings or {})
        S = K + 1  # hold + loads
        self.n_zero = 1 if self.free_stroke else 2
        self.n_nn = 4 * S + 3 + S * self.nb  # tensions lo/hi per finger and state, s >= 0, p in [0, 1], body contacts
        self.n_soc = S * m * self.nf + (S * m * 3 if self.rim else 0)
        self.n_rows = self.n_zero + self.n_nn + self.n_soc
        self._A = np.zeros((self.n_rows, 3))
        self._b = np.zeros(self.n_rows)
        self._q = np.array([-1.0, 0.0, 0.0]) if objective == "max_load" else np.array([0.0, 1.0, 0.0])
        self._solver: Any = None
        self._problem: StaticsProblem | None = None
        self._cones: list | None = None

    @classmethod
    def for_problem(cls, prob: StaticsProblem, **kw: Any) -> StaticsSOCP:
        free = (prob.objective == "max_load" and prob.stroke is None) or (
            prob.objective == "min_vacuum" and not prob.fix_stroke
        )
        out = cls(prob.maps.statics.m, prob.K, ring=prob.maps.ring, objective=prob.objective, free_stroke=free,
                  nb=_body_points(prob), ring_cone=prob.ring_cone, **kw)  # fmt: skip
        out.update(prob)
        return out

    # -- data ---------------------------------------------------------------------------------
    def _fill(self, prob: StaticsProblem) -> None:
        """Write ``A``, ``b`` (rows: each expression e = c0 + ct t + cp p + cs s as b = c0, A = -(ct, cp, cs))."""
        mp = prob.maps
        A, b = self._A, self._b
        A[:] = 0.0
        b[:] = 0.0
        pref, r, m = prob.vacuum_max, mp.statics.cup_radius, self.m
        if self.objective == "max_load":
            A[0, 1], b[0] = 1.0, prob.vacuum / pref
        else:
            A[0, 0], b[0] = 1.0, prob.force
        row = 1
        if not self.free_stroke:
            A[1, 2], b[1] = 1.0, prob.stroke / STROKE_UNIT
            row = 2
        St = self.K + 1  # hold, then the selected loads
        sel = list(prob.states)
        lt = np.zeros((St, 2))
        lt[1:] = mp.lamt[sel]
        wt = np.zeros((St, m, mp.nw))
        wt[1:] = mp.wt[sel]
        T = mp.statics.params.tension_max
        ten = A[row : row + 4 * St].reshape(St, 2, 2, 3)  # (state, finger, lo/hi, x)
        ten[:, :, 0, 0], ten[:, :, 0, 2] = -lt, -mp.lams[None, :]
        ten[:, :, 1, 0], ten[:, :, 1, 2] = lt, mp.lams[None, :]
        bt = b[row : row + 4 * St].reshape(St, 2, 2)
        bt[:, :, 0], bt[:, :, 1] = mp.lam0[None, :], T - mp.lam0[None, :]
        row += 4 * St
        A[row, 2], b[row] = -1.0, -prob.stroke_min / STROKE_UNIT  # s >= stroke_min (>= 0)
        stroke_rows = [row] + ([1] if not self.free_stroke else [])  # rows already in the variable's unit
        A[row + 1, 1] = -1.0  # p >= 0
        A[row + 2, 1], b[row + 2] = 1.0, 1.0  # p <= 1
        row += 3
        if self.nb:  # the body's contacts stay compressive: -(wb0 + s wbs + t wbt) >= 0
            nrm = mp.statics.body.normal  # (the normal rows; the skin's tangential rows are not unilateral)
            bw = A[row : row + St * self.nb].reshape(St, self.nb, 3)
            bw[1:, :, 0] = mp.wbt[sel][:, nrm]
            bw[:, :, 2] = mp.wbs[None, nrm]
            b[row : row + St * self.nb] = np.tile(-mp.wb0[nrm], St)
            row += St * self.nb
        mu, S = prob.mu, prob.cup_area
        nf = self.nf
        fr = A[row : row + St * m * nf].reshape(St, m, nf, 3)
        bf = b[row : row + St * m * nf].reshape(St, m, nf)
        fr[:, :, 0, 0], fr[:, :, 0, 1], fr[:, :, 0, 2] = -mu * wt[:, :, 2], -mu * S * pref, -mu * mp.ws[None, :, 2]
        bf[:, :, 0] = mu * mp.w0[None, :, 2]
        for i, comp in enumerate((0, 1)):
            fr[:, :, 1 + i, 0], fr[:, :, 1 + i, 2] = -wt[:, :, comp], -mp.ws[None, :, comp]
            bf[:, :, 1 + i] = mp.w0[None, :, comp]
        if self.ring:
            fr[:, :, 3, 0], fr[:, :, 3, 2] = -wt[:, :, 5] / r, -mp.ws[None, :, 5] / r
            bf[:, :, 3] = mp.w0[None, :, 5] / r
        if self.ring and not self.rim:  # pooled: the rim's bending in the same cone, (2μ/r) τ_t
            kr = 2.0 * mu / r
            for i, comp in enumerate((3, 4)):
                fr[:, :, 4 + i, 0], fr[:, :, 4 + i, 2] = -kr * wt[:, :, comp], -kr * mp.ws[None, :, comp]
                bf[:, :, 4 + i] = kr * mp.w0[None, :, comp]
        row += St * m * nf
        if self.rim:
            bn = A[row : row + St * m * 3].reshape(St, m, 3, 3)
            bb = b[row : row + St * m * 3].reshape(St, m, 3)
            h = 0.5 * r
            bn[:, :, 0, 0], bn[:, :, 0, 1], bn[:, :, 0, 2] = -h * wt[:, :, 2], -h * S * pref, -h * mp.ws[None, :, 2]
            bb[:, :, 0] = h * mp.w0[None, :, 2]
            for i, comp in enumerate((3, 4)):
                bn[:, :, 1 + i, 0], bn[:, :, 1 + i, 2] = -wt[:, :, comp], -mp.ws[None, :, comp]
                bb[:, :, 1 + i] = mp.w0[None, :, comp]
            row += St * m * 3
        assert row == self.n_rows  # noqa: S101 - structural invariant of this class
        # the stroke column was written per metre: per STROKE_UNIT (the variable's unit), but the rows set above
        keep = A[stroke_rows, 2].copy()
        A[:, 2] *= STROKE_UNIT
        A[stroke_rows, 2] = keep

    def standard_form(self) -> tuple[Any, np.ndarray, Any, np.ndarray, list]:
        """``(P, q, A, b, cones)`` exactly as handed to ``clarabel.DefaultSolver`` (P = 0, A CSC, dense pattern)."""
        import clarabel
        from scipy import sparse

        # the dense pattern (zeros kept) so that updates never change it
        A = sparse.csc_matrix(
            (self._A.T.ravel().copy(), np.tile(np.arange(self.n_rows), 3), np.arange(4) * self.n_rows),
            shape=self._A.shape,
        )
        P = sparse.csc_matrix((3, 3))
        cones = [clarabel.ZeroConeT(self.n_zero), clarabel.NonnegativeConeT(self.n_nn)]
        S = self.K + 1
        cones += [clarabel.SecondOrderConeT(self.nf)] * (S * self.m)
        if self.rim:
            cones += [clarabel.SecondOrderConeT(3)] * (S * self.m)
        return P, self._q.copy(), A, self._b.copy(), cones

    def update(self, prob: StaticsProblem) -> None:
        """Load the numbers of ``prob`` (same sizes); builds the solver on first use."""
        free = prob.stroke is None if prob.objective == "max_load" else not prob.fix_stroke
        cone = prob.ring_cone if prob.maps.ring else ""
        if (prob.maps.statics.m, prob.K, prob.maps.ring, prob.objective, free, _body_points(prob), cone) != (
            self.m,
            self.K,
            self.ring,
            self.objective,
            self.free_stroke,
            self.nb,
            self.ring_cone,
        ):
            raise InvalidInput(
                f"StaticsSOCP built for m={self.m}, K={self.K}, ring={self.ring} ({self.ring_cone or 'point'} cone), "
                f"{self.objective}, {self.nb} body points: build a new one",
                key="problem",
            )
        self._fill(prob)
        self._problem = prob
        if self._solver is None:  # the compact form of standard_form(), through FastSOCP's solver back-ends
            from graspopt.planning.conic import default_solver, make_backend

            S, n = self.K + 1, self._A.shape[1]
            cones = [("zero", self.n_zero), ("nonneg", self.n_nn)] + [("soc", self.nf)] * (S * self.m)
            if self.rim:
                cones += [("soc", 3)] * (S * self.m)
            indptr = np.arange(n + 1) * self.n_rows  # the dense pattern (zeros kept): updates never change it
            indices = np.tile(np.arange(self.n_rows), n)
            self._solver = make_backend(self.solver or default_solver(), n, indptr, indices, cones, self._settings)
        self._solver.load(self._A.T.ravel().copy(), self._b.copy(), self._q)

    def solve(self) -> StaticsSolution:
        """Solve; raises :class:`Infeasible` (group ``"hold"``/``"vacuum_bound"``/``"required_force"``) or SolverFailed."""
        prob = self._problem
        if prob is None:
            raise InvalidInput("StaticsSOCP.solve: call update(problem) first", key="problem")
        sol = self._solver.solve()
        dt = sol.solve_s
        status = sol.status
        if status in ("PrimalInfeasible", "AlmostPrimalInfeasible"):
            if prob.objective == "min_vacuum":
                raise Infeasible(
                    f"no stroke and no vacuum up to {prob.vacuum_max / 1e3:g} kPa resists {prob.force:.4g} N in every "
                    "direction of the set with the finger statics",
                    group="vacuum_bound",
                )
            stroke = "free" if prob.stroke is None else f"{prob.stroke * 1e3:.4g} mm"
            raise Infeasible(
                f"the grasp state (vacuum {prob.vacuum / 1e3:g} kPa, stroke {stroke}) does not hold the object "
                "(a friction cone or the tendon limit fails in the hold state)",
                group="hold",
                cause="no_grasp_state",
            )
        if status not in ("Solved", "AlmostSolved"):
            raise SolverFailed(f"{sol.solver} stopped with status {status}", status=status)
        x = np.asarray(sol.x)
        z = np.asarray(sol.z)
        t = float(x[0]) if prob.objective == "max_load" else prob.force
        vacuum = prob.vacuum if prob.objective == "max_load" else float(x[1]) * prob.vacuum_max
        stroke = float(x[2]) * STROKE_UNIT if self.free_stroke else prob.stroke
        return StaticsSolution(
            t=t,
            vacuum=vacuum,
            stroke=stroke,
            worst=self._worst(z, prob),
            binding=self._binding(z, prob),
            solve_s=dt,
            iterations=int(sol.iterations),
            problem=prob,
        )

    def _dual_blocks(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        S = self.K + 1
        o = self.n_zero + self.n_nn
        fr = z[o : o + S * self.m * self.nf].reshape(S, self.m, self.nf)[:, :, 0]
        if self.rim:  # a binding rim cone binds the cup too
            o += S * self.m * self.nf
            fr = fr + z[o : o + S * self.m * 3].reshape(S, self.m, 3)[:, :, 0]
        ten = z[self.n_zero : self.n_zero + 4 * S].reshape(S, 4)
        return fr, ten

    def _worst(self, z: np.ndarray, prob: StaticsProblem) -> tuple[int, ...]:
        fr, ten = self._dual_blocks(z)
        act = fr[1:].sum(axis=1) + ten[1:].sum(axis=1)
        tol = 1e-6 * max(1.0, float(act.max()))
        idx = tuple(prob.states[i] for i in np.flatnonzero(act > tol).tolist())
        return idx or (prob.states[int(np.argmax(act))],)

    def _binding(self, z: np.ndarray, prob: StaticsProblem) -> tuple[str, ...]:
        fr, ten = self._dual_blocks(z)
        tol = 1e-6 * max(1.0, float(np.abs(z).max()))
        out = []
        names = ("hold",) + tuple(f"load{k}" for k in prob.states)
        for j in range(self.K + 1):
            if fr[j].max() > tol:
                out.append(f"friction_cone:{names[j]}")
            if ten[j, 0::2].max() > tol:
                out.append(f"tendon_slack:{names[j]}")
            if ten[j, 1::2].max() > tol:
                out.append(f"tendon_max:{names[j]}")
        nn = self.n_zero + 4 * (self.K + 1)
        if z[nn + 2] > tol:
            out.append("vacuum_max")
        if self.nb:
            zb = z[nn + 3 : nn + 3 + (self.K + 1) * self.nb].reshape(self.K + 1, self.nb)
            out += [f"body_contact:{names[j]}" for j in range(self.K + 1) if zb[j].max() > tol]
        return tuple(out)

    def cups(self, sol: StaticsSolution, k: int | None) -> dict[str, np.ndarray]:
        """Cup wrenches ``w`` (m, nw) in state k at ``sol``, and the friction capacity ``cap`` (m,) [N]."""
        x = sol.state(k)
        cap = sol.problem.mu * (x["w"][:, 2] + sol.vacuum * sol.problem.cup_area)
        return {"w": x["w"], "cap": cap}
