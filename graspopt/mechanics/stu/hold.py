"""The STU hand's hold state by the nonlinear finger statics, and the statics linearised there.

:mod:`graspopt.mechanics.stu.statics` linearises at the geometric wrap ``q_w`` (eqs. 7-9), where the cups
touch with zero force. A wound spool moves the fingers away from ``q_w`` (the board bends where the
tendon closes it, not along the wrap's shape): for the SOHE pen by 0.30 rad, far outside the range where
the wrap's Jacobians describe the fingers. This module finds the hold state with the full kinematics and
re-linearises there, so the plan's certificate is taken where the hand actually is.

**Nonlinear statics** at a spool stroke ``s`` (load ``t d`` optional), unknowns ``x = (q, u, λ)``
(joint angles, the object's displacement ``u = (δc, ω)`` with a finite rotation vector ω, the two
wire tensions)::

    finger   K q - D λ + Σ_c J_c(q)ᵀ [F_c; τ_c] = r,   r >= 0 = q  or  r = 0 <= q    (per joint: the lower limit)
    object   Σ_c F_c + g + t d = 0,    Σ_c (a_c - c) × F_c + τ_c = 0      (moments: moment_balance)
    tendon   Dᵀ q = s, λ >= 0   or   λ = 0, Dᵀ q > s                     (a locked spool; a wire cannot push)

- Cup c is a spring between the cup frame's origin ``p_c(q)`` (Pinocchio FK) and the material point
  ``a_c(u) = c0 + δc + Rot(ω) (a_c0 - c0)`` of the object it first touched at the wrap (``a_c0 = p_c(q_w)``,
  sticking: the lip deflects, the contact point does not slide);
- ``w_c = K_c R_c(q)ᵀ (p_c(q) - a_c(u))``, ``F_c = R_c w_c``: the cup's force on the object, in the contact
  frame ``R_c(q) = R_L(q) R_L(q_w)ᵀ R_c0`` that turns with the cup's link (the lip's springs sit on the
  cup); the ring model adds ``τ_c = R_c K_rot R_cᵀ (θ_L(q) - ω)``, ``θ_L`` the link's rotation vector
  from ``q_w``;
- ``K_c``, ``K``, ``D`` are those of :mod:`graspopt.mechanics.stu.statics`.
- ``r`` the lower joint limits' reactions: the finger cannot bend outward (``q >= 0``, the URDF's limits, which
  MuJoCo enforces too). A straight root (BOHE: every joint before the tangent point P is at 0 in the wrap) is
  pushed outward by the object where the tendon's torque does not hold it; the limit then holds those joints.
  ``HoldState.statics.locked`` marks them, and :func:`~graspopt.mechanics.stu.statics.statics_maps` keeps
  them locked (``δq_j = 0``); a locked joint's finger-row residual is the limit's torque on it (>= 0).

**Solution**: a quasi-Newton method on the tangent matrix of
:func:`~graspopt.mechanics.stu.statics.tangent_system` (FK, Jacobians, frames and lever arms at the
current q, u; geometric stiffness left out), with an active set for the one-sided wires. The tangent is
evaluated at the first iterate and again where a step leaves more than ``REFRESH_RATIO`` (1/4) of the
residual, at most every third iterate; Broyden's rank-one updates along each step pick up the geometric
stiffness the tangent lacks (without it, the iteration can grow slowly in one mode near the solution:
seen on a random 129 mm, 786 g ball, where Newton with a fresh tangent at every iterate does not settle
from the winding path's extrapolated start). Should it not converge in ``QUASI_MAX_ITER`` iterations,
Newton with the tangent at every iterate takes over from the same start. A pass whose active set is
a guess (the wrap's, or one just changed) is solved to ``PASS_TOL`` first and on to ``tol`` only where
its set holds there. Started at the wrap (or a given state), step-limited to ``max_step`` rad. It stops when the residual is below ``tol`` (forces [N]
and moments [N m] per 50 mm lever, tendon length per 50 mm) and raises :class:`~graspopt.errors.Infeasible`
(group ``"hold"``) when it does not converge.

``HoldState.statics`` is the :class:`~graspopt.mechanics.stu.statics.FingerStatics` at the hold state
(``w_ref`` = the hold's cup wrenches), so that :func:`~graspopt.mechanics.stu.statics.statics_maps`
linearises there: its hold state at the same stroke is this hold state (up to ``tol``).
:func:`successive_linearisation` chooses the grasp state on those maps until it is consistent with its
own hold state; :func:`formation_vacuum` checks that the grasp can be formed (the wrap held by the wire,
every state of the winding inside the friction cones).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from graspopt.errors import Infeasible
from graspopt.mechanics.stu.cone import DEFAULT_RING_CONE, cone_margins, cone_modes, vacuum_to_hold
from graspopt.mechanics.stu.hold_eval import _evaluator
from graspopt.mechanics.stu.hold_solve import _iterate
from graspopt.mechanics.stu.statics import FingerStatics

_log = logging.getLogger(__name__)

__all__ = [
    "HoldState",
    "LinearisedState",
    "nonlinear_hold",
    "winding_path",
    "cone_margin",
    "successive_linearisation",
    "formation_vacuum",
]

#: active-set passes (one-sided wires, joints at their lower limit) before the hold state is given up
ACTIVE_SET_MAX = 12
#: a joint at its lower limit is released when the limit would have to pull it open by more than this [N m]
LIMIT_TOL_NM = 1e-9
#: the residual to which a pass right after a change of the active set is solved before its set is checked again
PASS_TOL = 1e-4
#: iterations of the quasi-Newton method before the solver falls back to Newton with the tangent at every iterate
QUASI_MAX_ITER = 20
#: with the skin's friction a hold that does not converge from a start at another stroke is wound there in halves,
#: down to strokes this far apart [m] (chosen: 20 µm, about 1/30 of the successive linearisation's longest jumps)
CONTINUATION_MIN_M = 20e-6
#: ... and one that does not converge near its start's stroke is solved with the friction raised in this many steps
FRICTION_RAMP = 4


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class HoldState:
    """A solved nonlinear statics state (SI): ``q`` (nq,), ``u`` (6,) object displacement from the wrap
    (``δc`` [m], rotation vector [rad]), ``lam`` (2,) wire tensions [N], ``w`` (m, nw) cup wrenches on the
    object in their frames, ``statics`` the data at this state (for :func:`statics_maps`), ``stroke`` [m],
    ``iterations``, ``residual`` (the scaled residual norm at the end)."""

    q: np.ndarray
    u: np.ndarray
    lam: np.ndarray
    w: np.ndarray
    statics: FingerStatics
    stroke: float
    iterations: int
    residual: float
    #: (2,) per finger: the wire is slack (tension 0, the finger closed beyond the stroke)
    slack: np.ndarray = field(default_factory=lambda: np.zeros(2, dtype=bool))

    @property
    def wire_length(self) -> np.ndarray:
        """``Dᵀ q`` per finger [m] (above ``stroke`` where the wire is slack)."""
        return self.statics.D.T @ self.q


def nonlinear_hold(
    model: Any,
    st0: FingerStatics,
    center: np.ndarray,
    stroke: float,
    gravity: np.ndarray,
    *,
    moment_balance: bool = True,
    ring: bool = False,
    start: HoldState | None = None,
    load: np.ndarray | None = None,
    tol: float = 1e-6,
    max_iter: int = 200,
    max_step: float = 0.05,
    locked: np.ndarray | None = None,
    fallback: bool = True,
) -> HoldState:
    """The nonlinear statics (module docstring) at ``stroke`` [m] from the wrap's ``st0`` (a
    :class:`FingerStatics` at ``q_w``, zero cup force) and the object's ``center`` [m] at the wrap.

    ``gravity`` (3,) the weight [N]; ``load`` (3,) an extra force at the centre [N]; ``start`` a
    previous solution to start from; ``locked`` (nq,) a first guess of the joints at their lower limit
    (default: ``start``'s, else none; the active-set passes correct it); ``fallback``: with the skin's friction, a
    solve that fails is tried again by continuation (in the stroke from ``start``, else in the friction). Raises
    :class:`Infeasible` (``"hold"``) without convergence.
    """
    kw = dict(moment_balance=moment_balance, ring=ring, load=load, tol=tol, max_iter=max_iter, max_step=max_step)
    try:
        return _nonlinear_hold(model, st0, center, stroke, gravity, start=start, locked=locked, **kw)
    except Infeasible:
        if not fallback:
            raise
        # a stroke far from the start's (the successive linearisation's jumps): wound there in halves from the
        # start, each from the last (the skin's sticking points make one long step fail where short ones converge)
        if st0.body_model is None or st0.body_model.mu <= 0.0:
            raise
        if start is None:  # from the reference's own wire length (where the skin's springs are at rest)
            s_ref = float(np.max(st0.D.T @ st0.q))
            if abs(stroke - s_ref) <= CONTINUATION_MIN_M:
                return _friction_ramp(model, st0, center, stroke, gravity, locked, kw)
            try:
                start = _nonlinear_hold(model, st0, center, s_ref, gravity, locked=locked, **kw)
            except Infeasible:
                start = _friction_ramp(model, st0, center, s_ref, gravity, locked, kw)
        elif abs(stroke - start.stroke) <= CONTINUATION_MIN_M:
            return _friction_ramp(model, st0, center, stroke, gravity, locked, kw)
    mid = 0.5 * (stroke + start.stroke)
    h = nonlinear_hold(model, st0, center, mid, gravity, start=start, locked=locked, **kw)
    return nonlinear_hold(model, st0, center, stroke, gravity, start=h, **kw)


def _friction_ramp(model: Any, st0: FingerStatics, center: np.ndarray, stroke: float, gravity: np.ndarray,
                   locked: Any, kw: dict) -> HoldState:  # fmt: skip
    """The hold at ``stroke`` with the skin's friction raised from 0 to its value in :data:`FRICTION_RAMP` steps, each
    solve started from the last (the frictionless hold converges where a start far from the sticking state does
    not)."""
    bm = st0.body_model
    h = None
    for f in np.linspace(0.0, 1.0, FRICTION_RAMP + 1)[:-1]:
        st_f = replace(st0, body_model=replace(bm, mu=float(f) * bm.mu))
        h = _nonlinear_hold(model, st_f, center, stroke, gravity, start=h, locked=locked if h is None else None, **kw)
    return _nonlinear_hold(model, st0, center, stroke, gravity, start=h, **kw)


def _nonlinear_hold(model: Any, st0: FingerStatics, center: np.ndarray, stroke: float, gravity: np.ndarray, *,
                    moment_balance: bool = True, ring: bool = False, start: HoldState | None = None,
                    load: np.ndarray | None = None, tol: float = 1e-6, max_iter: int = 200, max_step: float = 0.05,
                    locked: np.ndarray | None = None) -> HoldState:  # fmt: skip
    """:func:`nonlinear_hold` in one solve from ``start`` (its arguments, its defaults)."""
    ev = _evaluator(model, st0, center, moment_balance, ring)
    f_ext = np.asarray(gravity, dtype=float) + (0.0 if load is None else np.asarray(load, dtype=float))
    if start is None:
        q, u, lam = st0.q.copy(), np.zeros(6), np.zeros(2)
    else:
        q, u, lam = start.q.copy(), start.u.copy(), start.lam.copy()
    norm = math.inf
    slack = np.zeros(2, dtype=bool)  # the wire cannot push: a finger whose tension would be < 0 goes slack
    if locked is not None:  # joints held at their lower limit (q = 0)
        locked = np.asarray(locked, dtype=bool).copy()
    elif start is not None and start.statics.locked is not None:
        locked = start.statics.locked.copy()
    else:
        locked = np.zeros(st0.nq, dtype=bool)
    it = 0
    kw = dict(moment_balance=moment_balance, ring=ring, max_step=max_step)
    # a pass whose active set is a guess (just changed, or the wrap's empty set) is solved to PASS_TOL only:
    # should its set change, that state is only the next pass's start; should it not, the pass goes on from
    # there to ``tol``
    loose = start is None
    passes = 0
    while passes < ACTIVE_SET_MAX:  # active sets of the one-sided tendons and the joints' lower limits
        # the quasi-Newton iteration first; should it not converge, Newton with the tangent at every iterate
        # from the same start
        kw["tol"] = max(tol, PASS_TOL) if loose else tol
        out = _iterate(
            ev, q, u, lam, stroke, f_ext, slack, locked, quasi=True, max_iter=min(max_iter, QUASI_MAX_ITER), **kw
        )
        if not out[-1]:
            it += out[5]
            out = _iterate(ev, q, u, lam, stroke, f_ext, slack, locked, quasi=False, max_iter=max_iter, **kw)
        if not out[-1]:  # Newton's step backtracked, from the same start (LINE_SEARCH_HALVINGS)
            it += out[5]
            out = _iterate(ev, q, u, lam, stroke, f_ext, slack, locked, quasi=False, max_iter=max_iter,
                           line_search=True, **kw)  # fmt: skip
        q, u, lam, norm, (st, w, reaction), n_it, ok = out
        it += n_it
        if not ok:
            break
        q[locked] = 0.0
        length = st0.D.T @ q
        new = (slack & (length >= stroke - 1e-9)) | (~slack & (lam < -1e-9))
        new_locked = (locked & (reaction >= -LIMIT_TOL_NM)) | (~locked & (q < -1e-9))
        same = np.array_equal(new, slack) and np.array_equal(new_locked, locked)
        if same and norm <= tol:
            return HoldState(
                q=q, u=u, lam=lam, w=w, statics=st, stroke=stroke, iterations=it, residual=norm, slack=slack.copy()
            )
        if not same:
            passes += 1  # (a loose pass whose set holds goes on to ``tol``: not a new set)
        loose = not same
        slack, locked = new, new_locked
    raise Infeasible(
        f"finger statics: no hold state found at stroke {stroke * 1e3:.4g} mm (Newton residual {norm:.3g} after "
        f"{it} iterations{', a wire slack' if slack.any() else ''})",
        group="hold",
        cause="no_hold_state",
    )


def winding_path(
    model: Any,
    st0: FingerStatics,
    center: np.ndarray,
    stroke: float,
    gravity: np.ndarray,
    *,
    moment_balance: bool = True,
    ring: bool = False,
    steps: int = 12,
    first: HoldState | None = None,
) -> list[HoldState]:
    """Quasi-static hold states while the spool winds from the wrap's wire length ``Dᵀ q_w`` to ``stroke``.

    The grasp is formed this way (the cups touch at the wrap with zero force, vacuum on, then the spool
    winds), so each intermediate state must hold too: ``steps`` strokes, evenly spaced, the first being
    the wrap's own length (where the board's springs already act and only the cups keep the finger in
    the wrap's shape); ``first`` that state (at the wrap's own length) if already solved. Each solve
    starts from the path extrapolated from the states before it (the previous state for the second, a
    secant for the third, a quadratic after that; the previous state again should that fail). Raises
    :class:`Infeasible` (``"hold"``) where no state is found.
    """
    s0 = float(np.max(st0.D.T @ st0.q))
    out: list[HoldState] = []
    kw = dict(moment_balance=moment_balance, ring=ring)
    for k, s in enumerate(np.linspace(s0, stroke, max(2, steps))):
        if k == 0 and first is not None:
            out.append(first)
            continue
        if k < 2:
            start = out[-1] if out else None  # the wrap's own length from the wrap
            out.append(nonlinear_hold(model, st0, center, float(s), gravity, start=start, **kw))
            continue
        try:
            out.append(nonlinear_hold(model, st0, center, float(s), gravity, start=_extrapolate(out[-3:]), **kw))
        except Infeasible:  # from the previous state instead
            out.append(nonlinear_hold(model, st0, center, float(s), gravity, start=out[-1], **kw))
    return out


def _extrapolate(prev: list[HoldState]) -> HoldState:
    """A start for the next of evenly spaced strokes, extrapolated in ``(q, u, λ)`` (only those are read) from
    the last two states (``2 b - a``) or three (``3 c - 3 b + a``)."""
    w = (-1.0, 2.0) if len(prev) == 2 else (1.0, -3.0, 3.0)

    def ex(name: str) -> np.ndarray:
        return sum(c * getattr(h, name) for c, h in zip(w, prev, strict=True))

    return replace(prev[-1], q=ex("q"), u=ex("u"), lam=ex("lam"))


def cone_margin(
    hold: HoldState, mu: float, vacuum: float, cup_area: float, ring_cone: str = DEFAULT_RING_CONE
) -> np.ndarray:
    """Per cup, the margin of its whole cone at ``hold`` (:func:`graspopt.mechanics.stu.cone.cone_margins`: the point
    cup's ``μ (f_n + P S) - ‖(f_t1, f_t2)‖`` [N]; the ring's with torsion and rim bending); negative: the cup slides,
    tilts or lets go."""
    w = hold.w
    return cone_margins(w, vacuum * cup_area, cone_modes(w.shape[1], hold.statics.cup_radius, mu, ring_cone))


#: successive linearisation: at most this many re-linearisations, until the stroke changes by <= the tolerance [m]
RELINEARISE_MAX = 40
RELINEARISE_TOL_M = 1e-9
#: where the choice's stroke is a flat optimum (vacuum given, the most load: the load hardly depends on the
#: stroke there), the choice fixes the stroke only to its solver's tolerance: the 8 mm SOHE cylinder at 80 kPa
#: wanders by 10-60 nm about 11.089 mm from the 4th iterate on. After RELINEARISE_FLAT_AFTER iterates a change of
#: at most RELINEARISE_FLAT_TOL_M (0.1 µm, 1e-5 of the stroke, far below a spool's resolution) is settled too
RELINEARISE_FLAT_AFTER = 8
#: the choice can jump where body points come into contact (their stiffness enters the maps only once they touch): a
#: bracket of the fixed point narrower than this [m] with no fixed point in it ends the iteration at its nearer end
#: (chosen: 20 µm of wire, 1 % of the soccer ball's stroke; the state is certified at that end's own stroke)
RELINEARISE_JUMP_M = 2e-5
RELINEARISE_FLAT_TOL_M = 1e-7
#: the hold states of the successive linearisation are solved this much tighter than ``nonlinear_hold``'s default,
#: so that their own error does not move the chosen stroke by more than ``RELINEARISE_TOL_M``
RELINEARISE_HOLD_TOL = 1e-8


@dataclass(frozen=True)
class LinearisedState:
    """The fixed point of :func:`successive_linearisation`: ``maps`` linearised at ``hold`` (the nonlinear hold
    state at ``stroke`` up to ``RELINEARISE_TOL_M``), the chosen ``vacuum`` [Pa] and ``stroke`` [m],
    ``iterations`` (re-linearisations)."""

    maps: Any
    hold: HoldState
    vacuum: float
    stroke: float
    iterations: int
    #: the iteration ended at a jump of the choice (no fixed point): ``stroke`` is then the hold's own and ``vacuum`` the
    #: choice's at its neighbouring stroke (the caller chooses the vacuum at ``stroke`` again)
    jump: bool = False


def successive_linearisation(
    model: Any,
    st0: FingerStatics,
    center: np.ndarray,
    directions: np.ndarray,
    gravity: np.ndarray,
    choose: Any,
    *,
    moment_balance: bool = True,
    ring: bool = False,
    start_stroke: float | None = None,
) -> LinearisedState:
    """Choose the grasp state on statics linearised at the hold state that state produces.

    ``choose(maps) -> (vacuum [Pa], stroke [m])`` is the planner's (or a study's) choice on linear maps
    (:func:`~graspopt.mechanics.stu.statics.statics_maps`). Start at the wrap (or at ``start_stroke`` [m]: the
    first hold there, e.g. the formed reference's own stroke, where the body's contacts are known); then repeat: the nonlinear
    hold at the chosen stroke, the maps linearised there, a new choice; until the stroke changes by at most
    ``RELINEARISE_TOL_M`` (the vacuum follows). The plain iteration contracts by about two orders of magnitude
    per step on the shipped BOHE files (2-4 steps to 1 nm) but only by about -0.5 on the SOHE pen, so once two
    iterates exist a secant step on ``choose(s) - s`` is taken when it is no longer than a few plain steps.
    Raises :class:`Infeasible` (``"hold"``) when it does
    not settle, or what ``choose`` raises.
    """
    from graspopt.mechanics.stu.statics import statics_maps

    kw = dict(moment_balance=moment_balance, ring=ring)
    if start_stroke is None:
        maps = statics_maps(st0, directions, gravity, **kw)
        _, stroke = choose(maps)
        # the first hold from the wrap: its joints at their lower limit first guessed where the wrap's linear
        # statics push them below it (the active-set passes correct the guess)
        locked = st0.q + maps.state(stroke, 0.0, None)["dq"] < -1e-9
    else:  # from the given stroke (the formed reference's own: graspopt.mechanics.stu.formed_state)
        stroke, locked = float(start_stroke), None
    hold = None
    prev: tuple[float, float] | None = None  # (stroke, its fixed-point residual) of the last iterate
    # the iterates on each side of the fixed point (g = choose(s) - s > 0 below it, < 0 above): once both exist the
    # next stroke stays between them (regula falsi, halving where its step would not shrink the bracket), so that a
    # steep choice (the body's contacts make the wire's tension a steep function of the stroke) cannot cycle
    lo: tuple | None = None
    hi: tuple | None = None
    side = 0  # the bracket's end the last iterates moved: +k (the lower k times in a row), -k (the upper)
    for it in range(1, RELINEARISE_MAX + 1):
        hold = nonlinear_hold(
            model, st0, center, stroke, gravity, start=hold, tol=RELINEARISE_HOLD_TOL, locked=locked, **kw
        )
        locked = None  # then the previous hold's
        maps = statics_maps(hold.statics, directions, gravity, **kw)
        v_new, s_new = choose(maps)
        g = s_new - stroke
        _log.debug("relinearisation %d: stroke %.9g mm -> %.9g mm, %d body points", it, stroke * 1e3, s_new * 1e3,
                   0 if hold.statics.body is None else hold.statics.body.nb)  # fmt: skip
        if abs(g) <= RELINEARISE_TOL_M:
            return LinearisedState(maps=maps, hold=hold, vacuum=v_new, stroke=s_new, iterations=it)
        if it >= RELINEARISE_FLAT_AFTER and abs(g) <= RELINEARISE_FLAT_TOL_M:  # a flat optimum: settled at the maps'
            # own stroke (where they hold), the vacuum chosen again there (``jump``: as at a jump of the choice)
            return LinearisedState(maps=maps, hold=hold, vacuum=v_new, stroke=stroke, iterations=it, jump=True)
        here = (stroke, g, maps, hold, v_new, s_new)
        if g > 0 and (lo is None or stroke > lo[0]):
            lo, side = here, (1 if side == 1 else 0) + 1
        elif g < 0 and (hi is None or stroke < hi[0]):
            hi, side = here, (-1 if side == -1 else 0) - 1
        else:
            side = 0
        if lo is not None and hi is not None and lo[0] < hi[0]:
            width = hi[0] - lo[0]
            if width <= RELINEARISE_JUMP_M:  # a jump in the choice, no fixed point between: the nearer end, at its own
                best = min((lo, hi), key=lambda x: abs(x[1]))  # stroke (where its maps hold; the vacuum follows)
                return LinearisedState(maps=best[2], hold=best[3], vacuum=best[4], stroke=best[0], iterations=it,
                                       jump=True)  # fmt: skip
            ratio = abs(lo[1]) / abs(hi[1])
            nxt = lo[0] - lo[1] * width / (hi[1] - lo[1])
            inside = lo[0] + 0.05 * width < nxt < hi[0] - 0.05 * width
            # halve where regula falsi would not shrink the bracket from both sides: one side far steeper (a jump),
            # its step too near an end, or the same end moved twice in a row
            if not (0.1 < ratio < 10.0 and inside) or abs(side) >= 2:
                nxt = 0.5 * (lo[0] + hi[0])
            prev = (stroke, g)
            stroke = nxt
            hold = lo[3] if abs(nxt - lo[0]) < abs(nxt - hi[0]) else hi[3]
            continue
        # secant on g(s) = choose(s) - s: the plain iteration s <- choose(s) contracts only by about -0.5 per
        # step on the SOHE pen (it alternates); a secant step lands on the fixed point in a few steps
        nxt = s_new
        if prev is not None and prev[1] != g:
            sec = stroke - g * (stroke - prev[0]) / (g - prev[1])
            if abs(sec - stroke) <= 4.0 * abs(g):  # a step no longer than a few plain steps: trust it
                nxt = sec
        prev = (stroke, g)
        stroke = nxt
    raise Infeasible(
        f"the grasp state does not settle: after {RELINEARISE_MAX} re-linearisations at the hold state the spool "
        f"stroke still changes by more than {RELINEARISE_TOL_M * 1e9:g} nm",
        group="hold",
        cause="unsettled",
    )


def formation_vacuum(
    model: Any,
    st0: FingerStatics,
    center: np.ndarray,
    stroke: float,
    gravity: np.ndarray,
    mu: float,
    cup_area: float,
    *,
    moment_balance: bool = True,
    ring: bool = False,
    mode: str = "",
    locked: np.ndarray | None = None,
    ring_cone: str = DEFAULT_RING_CONE,
) -> tuple[float, float]:
    """The least vacuum [Pa] with which the grasp can be formed, and the stroke [m] where it is needed.

    The grasp is formed by switching the vacuum on at the wrap and winding the spool to ``stroke``
    (:func:`winding_path`); every state on the way must keep each cup inside its cone (``‖f_t‖ <= μ (f_n + P S)``
    for a point cup; the ring's with torsion and rim bending, :mod:`graspopt.mechanics.stu.cone`), which bounds P
    from below (the statics do not depend on P: suction is
    internal to a cup). Raises :class:`Infeasible` (``"hold"``) when the wire is slack at the wrap's own
    length: the tendon does not hold that wrap (only the cups would), e.g. the paper's SOHE arc (eq. 4: root
    bend, straight tips) on a board whose distal part bends too (``wrap_sohe(shape="arc")``). ``locked``: a
    guess of the joints at their lower limit at the wrap's wire length (:func:`nonlinear_hold`; e.g. those of
    the grasp's hold state).
    """
    kw = dict(moment_balance=moment_balance, ring=ring)
    s_wrap = float(np.max(st0.D.T @ st0.q))
    first = nonlinear_hold(model, st0, center, s_wrap, gravity, locked=locked, **kw)
    if first.slack.any():
        slack_mm = float(np.max(first.wire_length - first.stroke)) * 1e3
        name = f"{mode.upper()} wrap" if mode else "wrap"
        raise Infeasible(
            f"the {name} is not a shape the tendon holds: at the wrap's wire length the board's springs move the "
            f"finger off it and the wire goes {slack_mm:.3g} mm slack, so only the cups would keep the finger in the "
            f"wrap (net pull up to {max(0.0, -float(first.w[:, 2].min())):.3g} N per cup); one tendon closes every "
            "joint in proportion to its compliance and does not form this shape",
            group="hold",
            cause="slack_wrap",
        )
    path = winding_path(model, st0, center, stroke, gravity, first=first, **kw)
    modes = cone_modes(path[0].w.shape[1], st0.cup_radius, mu, ring_cone)
    need = [vacuum_to_hold(h.w, cup_area, modes) for h in path]
    k = int(np.argmax(need))
    return need[k], path[k].stroke
