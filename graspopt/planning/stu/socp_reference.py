"""The readable reference of the STU statics SOCP (:mod:`graspopt.planning.stu.socp`): the full linear statics of
:mod:`graspopt.mechanics.stu.statics` written out as cvxpy equalities (no elimination) with the same cones, for tests
and the bench."""

from __future__ import annotations

import numpy as np

from graspopt.errors import Infeasible
from graspopt.planning.stu.socp import StaticsProblem

__all__ = ["CvxpyStatics"]


class CvxpyStatics:
    """Reference: the full linear statics (δq, u, λ, w as cvxpy variables) with the same cones, at any linearisation
    point: the cup wrenches already acting there (``w_ref``), the joints held on their limit, the skin's points in
    contact.

    No elimination: the finger, tendon, contact and object equations of
    :mod:`graspopt.mechanics.stu.statics` are written out as equality constraints, so this is an
    independent check of :func:`~graspopt.mechanics.stu.statics.statics_maps` + :class:`StaticsSOCP`.
    ``parameters=True`` makes μ, vacuum/force and stroke cvxpy Parameters (DPP re-solve).
    """

    def __init__(self, prob: StaticsProblem) -> None:
        import cvxpy as cp

        from graspopt.mechanics.stu.statics import _contact_stiffness, _skew

        mp = prob.maps
        st = mp.statics
        nq, m = st.nq, st.m
        nw = mp.nw
        kc = _contact_stiffness(st, nw)
        self.mu = cp.Parameter(nonneg=True, value=prob.mu)
        self.fixed = cp.Parameter(value=prob.vacuum / prob.vacuum_max if prob.objective == "max_load" else prob.force)
        self.stroke_fix = cp.Parameter(nonneg=True, value=prob.stroke or 0.0)
        self.t, self.p, self.s = cp.Variable(), cp.Variable(), cp.Variable()
        pref, S, r = prob.vacuum_max, prob.cup_area, st.cup_radius
        cons = [self.s >= prob.stroke_min, self.p >= 0, self.p <= 1]
        if prob.objective == "max_load":
            cons += [self.p == self.fixed]
            if prob.stroke is not None:
                cons.append(self.s == self.stroke_fix)
            obj = cp.Maximize(self.t)
        else:
            cons += [self.t == self.fixed]
            obj = cp.Minimize(self.p)
        # scaling for the solver: joint and object displacements in mrad / mm, finger rows per 50 mm
        # of lever (so every row is about a newton)
        lever = 0.05
        wref = np.zeros((m, nw)) if st.w_ref is None else np.asarray(st.w_ref)[:, :nw]  # the hold's cup wrenches
        locked = np.zeros(nq, dtype=bool) if st.locked is None else np.asarray(st.locked, dtype=bool)
        skin = st.body if st.body is not None and st.body.nb else None  # the skin's points in contact
        for j in [None, *prob.states]:
            dq_s, lam, w = cp.Variable(nq), cp.Variable(2), cp.Variable((m, nw))
            dq = 1e-3 * dq_s
            u = 1e-3 * (cp.Variable(6) if mp.moment_balance else cp.hstack([cp.Variable(3), np.zeros(3)]))
            fin = cp.multiply(st.k, st.q + dq) - st.D @ lam
            fobj = mp.gravity + (0 if j is None else self.t * mp.directions[j])
            mobj = 0
            for c in range(m):
                R = st.frames[c]
                f = R @ w[c, :3]
                fin = fin + st.J[c, :3].T @ f
                fobj = fobj + f
                rel = R.T @ (st.J[c, :3] @ dq - u[:3] + _skew(st.r[c]) @ u[3:])
                cons.append(w[c, :3] == wref[c, :3] + cp.multiply(kc[:3], rel))
                mobj = mobj + _skew(st.r[c]) @ f
                cap = self.mu * (w[c, 2] + pref * S * self.p)
                body = [w[c, 0], w[c, 1]]
                if mp.ring:
                    tau = R @ w[c, 3:]
                    fin = fin + st.J[c, 3:].T @ tau
                    mobj = mobj + tau
                    rot = R.T @ (st.J[c, 3:] @ dq - u[3:])
                    cons.append(w[c, 3:] == wref[c, 3:] + cp.multiply(kc[3:], rot))
                    body.append(w[c, 5] / r)
                    if prob.ring_cone == "separate":
                        cons.append(cp.SOC(0.5 * r * (w[c, 2] + pref * S * self.p), cp.hstack([w[c, 3], w[c, 4]])))
                    else:  # pooled: (2μ/r) τ_t in the friction cone (graspopt.mechanics.stu.cone)
                        body += [(2.0 / r) * self.mu * w[c, 3], (2.0 / r) * self.mu * w[c, 4]]
                cons.append(cp.SOC(cap, cp.hstack(body)))
            if skin is not None:  # the skin's rows in the cups' form (graspopt.mechanics.stu.body)
                wb = cp.Variable(skin.nb)
                cons.append(wb == skin.w_ref + cp.multiply(skin.k, skin.a @ dq - skin.U @ u))
                fin = fin + skin.a.T @ wb
                fobj = fobj + skin.U[:, :3].T @ wb
                mobj = mobj + skin.U[:, 3:].T @ wb
                if prob.body_compressive:  # (the normal rows; the skin's tangential rows are not unilateral)
                    cons.append(wb[np.flatnonzero(skin.normal)] <= 0)
            ten = 1e3 * (st.D.T @ (st.q + dq) - self.s)  # mm
            free_q = np.flatnonzero(~locked)
            cons += [fin[free_q] / lever == 0, fobj == 0, ten == 0, lam >= 0, lam <= st.params.tension_max]
            if locked.any():  # a joint at its lower limit stays there (its reaction takes the equilibrium row)
                cons.append(1e3 * (st.q[locked] + dq[locked]) == 0)
            if mp.moment_balance:
                cons.append(mobj == 0)
        self.prob_cp = cp.Problem(obj, cons)
        self.problem = prob

    def solve(self) -> tuple[float, float, float]:
        """``(t, vacuum [Pa], stroke [m])``; raises :class:`Infeasible` if cvxpy finds none.

        Clarabel first; where it stops on a numerical error (seen with the point-cup model, whose
        hold state has many exactly-zero force components) or only near its tolerances (``optimal_inaccurate``:
        on the soccer ball's ring-cup statics its vacuum was 8e-7 and its stroke 8e-6 off, against 6e-11 and
        6e-9 by SCS), SCS at tolerances 1e-9: this is the reference the fast form is tested against.
        """
        import warnings

        import cvxpy as cp

        try:
            with warnings.catch_warnings():  # an inaccurate answer is re-solved below, not warned about
                warnings.simplefilter("ignore", UserWarning)
                self.prob_cp.solve(solver="CLARABEL")
            inaccurate = self.prob_cp.status == "optimal_inaccurate"
        except cp.error.SolverError:
            inaccurate = True
        if inaccurate:
            self.prob_cp.solve(solver="SCS", eps_abs=1e-9, eps_rel=1e-9, max_iters=200000)
        if self.prob_cp.status not in ("optimal", "optimal_inaccurate"):
            raise Infeasible(f"cvxpy statics: {self.prob_cp.status}", group="unknown")
        prob = self.problem
        return float(self.t.value), float(self.p.value) * prob.vacuum_max, float(self.s.value)
