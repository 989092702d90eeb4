"""The finger body's contacts and the joint limits in the slip analysis (:mod:`graspopt.planning.stu.slip`).

Between the analysis' events the cups stick or slide on fixed directions and the state is affine in the load. Two
kinds of unilateral condition change the system there: a skin point in contact (:mod:`graspopt.mechanics.stu.body`)
whose push the load takes to 0 leaves it (``"body_off"``; a released point whose gap closes comes back,
``"body_on"``), and a joint resting on its lower limit whose limit would have to pull is released (``"release"``;
a free joint that reaches ``q = 0`` is locked there, ``"lock"``).

One at a time these chatter where a skin point and its joint's limit act on the same motion (the root's skin on the
object, its joint on the stop): releasing the point lets the joint bend into its limit, locking the joint takes the
push off the point, and each flip undoes the other. At such a load the conditions of every point and limit at its
bound are one linear complementarity problem, solved here by enumeration (:meth:`Complementarity.settle`): the least
set of flips, by size, after which the state just past the load violates no body point and no limit. Checked
against a path-free primal-dual active-set solve of the same linear statics at the first slip
(``tests/test_stu_body.py``).
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["Complementarity", "SETTLE_N", "SETTLE_NM", "SETTLE_RAD", "SETTLE_CANDIDATES_MAX"]

log = logging.getLogger(__name__)

#: a body point or joint limit counts as at its bound (a candidate of the complementarity solved at an event) within
#: these [N], [N m], [rad]: the events themselves are located to 1e-9 N (N m) and 1e-12 rad
SETTLE_N, SETTLE_NM, SETTLE_RAD = 1e-6, 1e-7, 1e-9
#: the candidates of one complementarity problem (the event and the nearest to their bounds): 2^10 - 1 flip sets
SETTLE_CANDIDATES_MAX = 10
#: a violation just past a load: a body point pulling or a released one inside the object by more than this [N]
#: (stiffness times its gap), a limit pulling by more than this [N m], a free joint past its limit by this [rad]
VIOLATION_N, VIOLATION_NM, VIOLATION_RAD = 1e-9, 1e-9, 1e-12

_UNDO = {"body_off": "body_on", "body_on": "body_off", "release": "lock", "lock": "release"}


class Complementarity:
    """The body points released and the joints locked in one slip analysis, with their conditions.

    ``st`` the statics (``FingerStatics``), ``body`` its body points in contact at the hold (``BodyStatics``, or
    ``None``), ``Aq`` the cups' (m nw, nq) rows, ``nu`` the object's unknowns, ``limits`` whether the joint limits
    act. ``released`` (a set of body point positions) and ``locked`` (nq,) bool are the analysis' own state, changed
    in place by :meth:`flip`; ``joints`` (locked, free) their indices."""

    def __init__(self, st: Any, body: Any, Aq: np.ndarray, nu: int, limits: bool) -> None:
        self.st, self.body, self.Aq, self.nq, self.nu, self.limits = st, body, Aq, st.nq, nu, limits
        self.locked = np.zeros(st.nq, dtype=bool) if st.locked is None else np.asarray(st.locked, dtype=bool).copy()
        self.released: set[int] = set()
        self.joints = [np.flatnonzero(self.locked), np.flatnonzero(~self.locked)]
        # the normal rows (the unilateral contacts; a point's tangential rows, the skin's friction, go with them)
        self.normal = None if body is None else body.normal

    def off(self) -> np.ndarray:
        """(nb,) bool: the released body points."""
        out = np.zeros(self.body.nb, dtype=bool)
        out[list(self.released)] = True
        return out

    def body_forces(self, X: np.ndarray) -> np.ndarray:
        """(nb, 2): each body point's force (in contact) or stiffness times its linear gap (released, negative inside
        the object), affine in the load: ``WB[:, 0] + t WB[:, 1]``, for the stage ``X``."""
        b, nq = self.body, self.nq
        WB = b.rate(X[:nq], X[nq : nq + self.nu])
        WB[:, 0] += b.w_ref
        return WB

    def reactions(self, X: np.ndarray, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every joint's finger-row residual ``K (q + δq) - D λ + A_qᵀ w + a_bᵀ w_b`` (the reaction a lower limit
        gives, read at the locked joints: negative where it would have to pull), affine in the load (``R0 + t R1``)."""
        st, nq, nu = self.st, self.nq, self.nu
        DX, WA = st.D @ X[nq + nu : nq + nu + 2], W @ self.Aq
        R0 = st.k * (st.q + X[:nq, 0]) - DX[:, 0] + WA[0]
        R1 = st.k * X[:nq, 1] - DX[:, 1] + WA[1]
        if self.body is not None:  # the body's contacts push on the finger rows too (a released point on nothing)
            BA = self.body.a_T(np.where(self.off()[:, None], 0.0, self.body_forces(X)))
            R0, R1 = R0 + BA[:, 0], R1 + BA[:, 1]
        return R0, R1

    def flip(self, kk: tuple[int, str]) -> None:
        """Apply one body or limit event ``kk`` = (index, kind)."""
        if kk[1] == "body_off":  # (the point's rows: its normal and its tangential ones)
            self.released.update(int(i) for i in self.body.rows_of(kk[0]))
        elif kk[1] == "body_on":
            self.released.difference_update(int(i) for i in self.body.rows_of(kk[0]))
        else:
            self.locked[kk[0]] = kk[1] == "lock"
            self.joints[:] = [np.flatnonzero(self.locked), np.flatnonzero(~self.locked)]

    def _conditions(self, t: float, X: np.ndarray, W: np.ndarray) -> tuple[np.ndarray, ...]:
        """At the load ``t``: the body points' forces, whether released, the joints' reactions and angles."""
        off = self.off()
        WB = self.body_forces(X)
        wb = WB[:, 0] + t * WB[:, 1]
        R0, R1 = self.reactions(X, W)
        qt = self.st.q + X[: self.nq, 0] + t * X[: self.nq, 1]
        return wb, off, R0 + t * R1, qt

    def violated_past(self, t: float, X: np.ndarray, W: np.ndarray, tie_rel: float) -> list[tuple[int, str]]:
        """The flips that the stage ``(X, W)`` calls for just past the load ``t`` (by ``10 tie_rel`` relative): the
        body points pulling or released inside the object, the limits pulling and the free joints past them."""
        wb, off, R, qt = self._conditions(t + 10.0 * tie_rel * max(t, 1e-6), X, W)
        nrm = self.normal
        out = [(int(i), "body_off") for i in np.flatnonzero(~off & nrm & (wb > VIOLATION_N))]
        out += [(int(i), "body_on") for i in np.flatnonzero(off & nrm & (wb < -VIOLATION_N))]
        if self.limits:
            out += [(int(j), "release") for j in np.flatnonzero(self.locked & (R < -VIOLATION_NM))]
            out += [(int(j), "lock") for j in np.flatnonzero(~self.locked & (qt < -VIOLATION_RAD))]
        return out

    def boundary(self, t: float, X: np.ndarray, W: np.ndarray) -> list[tuple[float, tuple[int, str]]]:
        """The body points and joint limits at their bound at the load ``t`` (``(closeness, flip)``: a point in
        contact pushing less than ``SETTLE_N``, a released one within ``SETTLE_N / k_b`` of the object, a locked
        joint whose limit holds less than ``SETTLE_NM``, a free one within ``SETTLE_RAD`` of it)."""
        wb, off, R, qt = self._conditions(t, X, W)
        nrm = self.normal
        out = [(abs(wb[i]) / SETTLE_N, (int(i), "body_off")) for i in np.flatnonzero(~off & nrm & (wb > -SETTLE_N))]
        out += [(abs(wb[i]) / SETTLE_N, (int(i), "body_on")) for i in np.flatnonzero(off & nrm & (wb < SETTLE_N))]
        if self.limits:
            lk, fr = self.locked & (R < SETTLE_NM), ~self.locked & (qt < SETTLE_RAD)
            out += [(abs(R[j]) / SETTLE_NM, (int(j), "release")) for j in np.flatnonzero(lk)]
            out += [(abs(qt[j]) / SETTLE_RAD, (int(j), "lock")) for j in np.flatnonzero(fr)]
        return out

    def settle(
        self,
        t: float,
        key: tuple[int, str],
        X: np.ndarray,
        W: np.ndarray,
        stage: Callable[[], tuple[np.ndarray, np.ndarray]],
        tie_rel: float,
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """The stage past the load ``t`` at which the event ``key`` (a body point or a joint limit) is reached (module
        docstring): the least set of flips among the candidates (the event first, then the others at their bound by
        closeness, then what the present state or one candidate's flip violates), by size and then in that order,
        after which the state just past ``t`` (``stage()``: the stage's solution with the flips applied) violates no
        body point and no limit. The flips stay applied; ``None`` (nothing applied) if no set of up to
        :data:`SETTLE_CANDIDATES_MAX` candidates is consistent."""
        cand = [key] + [kk for _, kk in sorted(self.boundary(t, X, W)) if kk != key]
        cand += [kk for kk in self.violated_past(t, X, W, tie_rel) if kk not in cand]

        def trial(combo: tuple) -> tuple[list | None, tuple | None]:
            """The violations after the flips ``combo`` (None: a singular stage) and, if none, its solution; the
            flips are undone unless consistent."""
            for kk in combo:
                self.flip(kk)
            try:
                XW = stage()
                bad = self.violated_past(t, XW[0], XW[1], tie_rel)
            except np.linalg.LinAlgError:
                XW, bad = None, None
            if bad is None or bad:
                for kk in combo:
                    self.flip((kk[0], _UNDO[kk[1]]))
            return bad, XW

        # the candidates' closure: what a single flip of a candidate violates is a candidate too (in its own state's
        # terms: a joint freed by a flip may then need its limit back). The singles are tried in the search's order,
        # so the first consistent one is the search's answer
        i = 0
        while i < len(cand) and len(cand) < SETTLE_CANDIDATES_MAX:
            bad, XW = trial((cand[i],))
            if bad == []:
                log.debug("slip analysis: at %.12g N the body and limits settle by %s", t, cand[i])
                return XW
            cand += [kk for kk in (bad or []) if kk not in cand and (kk[0], _UNDO[kk[1]]) not in cand]
            i += 1
        return self._search(t, cand[:SETTLE_CANDIDATES_MAX], stage, tie_rel)

    def _search(self, t: float, cand: list, stage: Callable, tie_rel: float) -> tuple[np.ndarray, np.ndarray] | None:
        """The first consistent flip set among the candidates ``cand``, by size, then in their order (applied)."""
        log.debug("settle at %.12g N: candidates %s", t, cand)
        for size in range(1, len(cand) + 1):
            for combo in itertools.combinations(cand, size):
                for kk in combo:
                    self.flip(kk)
                try:
                    XW = stage()
                    if not self.violated_past(t, XW[0], XW[1], tie_rel):
                        log.debug("slip analysis: at %.12g N the body and limits settle by %s", t, combo)
                        return XW
                except np.linalg.LinAlgError:
                    pass
                for kk in combo:
                    self.flip((kk[0], _UNDO[kk[1]]))
        return None
