"""Holding force of STU designs with the planner's full model (``method = "statics"``, the study's default).

Per design and case (BOHE at R_max^BOHE and R_min^BOHE, SOHE at R^SOHE, the sizes of
:mod:`graspopt.design.stu.geometry`; R_max^BOHE the hand's own, :func:`graspopt.kinematics.wrap.bohe_skin_r_max`:
eq. (2) for the board's mid-plane less the skin, the largest ball whose tip cups the skin brings onto it, 2 mm
below eq. (2) on Table 2; eq. (2) itself has no wrap): the hand generated for the design (Pinocchio), the geometric
wrap, the finger statics (:mod:`graspopt.mechanics.stu.statics`: tendon, PVC joint stiffness, locked spool,
compliant cups, forces *and* moments about the centre) and the statics SOCP
(:mod:`graspopt.planning.stu.socp`): the largest force resisted along both the paper's F1 and F2 in
one grasp state, the stroke chosen, at the study's vacuum, without gravity (the paper's F1 includes
the weight), on statics linearised at the hold state (successive linearisation,
:mod:`graspopt.mechanics.stu.hold`) and only where the grasp can be formed at the study's vacuum (every state of
the winding from the wrap inside the friction cones, :func:`~graspopt.mechanics.stu.hold.formation_vacuum`; the SOHE
wrap is the tendon's own shape of the graded board, :func:`graspopt.kinematics.wrap.sohe_shape`; where it does not
reach the object, 0 N). Cups have the ring model where the object is at least as wide as a cup and the point
model where it is not (a cup wider than the object has no rim lying flat on it; the pen problem file
makes the same choice). The least over the objects is the value at the smallest ``mu`` (a larger
friction cone only enlarges the feasible set). A case that cannot hold (or whose wrap does not exist)
holds 0 N. As the planner, the grasp is then formed from the open hand (:mod:`graspopt.mechanics.stu.formation`: the
spool winds from ``q = 0``; a planned cup whose lip does not come within ``lip_reach`` of the object does not seal, is
left out and the state chosen again); ``[settings] formation = "winding"`` leaves that closing out (a named
simplification: only the winding from the wrap is checked). Not in the study: the lips' shear and the skin's friction
(the planner's options ``lip_shear`` and ``skin_friction``; the study's statics are the planner's default, with their
named simplifications, and its summary's ``model`` says so); and (the planner's certificate has them)
the per-direction certificate with the joints' limits kept and the first slip once a joint leaves its limit
(:mod:`graspopt.planning.stu.formed`, :mod:`graspopt.planning.stu.slip`); on the designs the tests compare with
``graspopt.plan`` they do not bind.

Two paths give the same numbers (``tests/test_design_stu_statics.py`` compares them):

- ``method="reference"``: :meth:`StaticsHolding.hold` as the planner composes it, a new SOCP per choice and
  :func:`~graspopt.mechanics.stu.hold.formation_vacuum` over the whole winding;
- ``method="fast"`` (default): one :class:`~graspopt.planning.stu.socp.StaticsSOCP` per structure (cups, states,
  ring, free stroke) re-loaded with each choice's numbers (the compiled solver is deterministic: a re-load is the
  same solve), and the winding stopped at its first state that needs more than the study's vacuum (the case then
  holds 0 N whatever the later states need: an exact early infeasibility; every failing winding of the default
  study's designs sampled fails at its first state, the wrap's own wire length).

The cost, where a size holds: about three quarters the closing from the open hand
(:func:`graspopt.mechanics.stu.formation.formation`), the rest the nonlinear statics (a dozen hold states per size for
the winding, a few for the linearisation), the SOCPs, the wraps and the hand's Pinocchio model per design (its cup
offset is 1.2 cup radii, so designs share no model); ``graspopt bench --only design_statics`` reports the rate
(``design.stu_statics.*``). ``stop_at_zero`` (:meth:`StaticsHolding.cases`) skips a design's later sizes once one
holds 0 N.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from graspopt.errors import GraspOptError, InvalidInput

__all__ = ["StaticsHolding", "METHODS", "ZERO_REASONS"]

log = logging.getLogger(__name__)

METHODS = ("fast", "reference")
#: why a size holds 0 N (:attr:`StaticsHolding.reasons`, the study's ``why_0n_*`` outputs): code -> meaning
ZERO_REASONS = {
    0: "holds (more than 0 N)",
    1: "no wrap: the hand does not reach this size",
    2: "no grasp state holds the object (a friction cone or the tendon limit fails)",
    3: "the winding from the wrap needs more than the study's vacuum",
    4: "the hold solver finds no state (the nonlinear statics do not converge or settle)",
    5: "the grasp does not form from the open hand (the cups do not seal)",
    6: "another error (see the log)",
}
#: states of the winding checked by the formation (that of :func:`graspopt.mechanics.stu.hold.winding_path`)
WINDING_STEPS = 12


class StaticsHolding:
    """The statics holding force per case for a batch (:meth:`cases`, shape ``(3, 1, n)`` [N])."""

    def __init__(self, settings: Any, mus: Sequence[float], *, method: str = "fast") -> None:
        if method not in METHODS:
            raise InvalidInput(
                f"StaticsHolding: method = {method!r}: expected one of {', '.join(METHODS)}", key="method"
            )
        self.settings = settings
        self.mu = float(min(mus))
        self.method = method
        self.n_solves = 0
        self._socps: dict[tuple, Any] = {}
        #: (3, n) :data:`ZERO_REASONS` codes of the last :meth:`cases` (NaN: not computed); ``reason`` of the last hold
        self.reasons: NDArray[np.float64] = np.zeros((3, 0))
        self.reason = 0
        #: [m] the stroke of the last :meth:`hold` (its grasp state's; NaN where the case cannot hold)
        self.stroke = math.nan

    def _socp(self, prob: Any) -> Any:
        from graspopt.planning.stu.socp import StaticsSOCP

        if self.method == "reference":
            return StaticsSOCP.for_problem(prob)
        key = (prob.maps.statics.m, prob.K, prob.maps.ring, prob.objective, prob.stroke is None)
        sol = self._socps.get(key)
        if sol is None:
            sol = self._socps[key] = StaticsSOCP.for_problem(prob)
        else:
            sol.update(prob)
        return sol

    def hold(self, spec: Any, radius: float, mode: str, model: Any = None) -> float:
        """Largest force [N] resisted along F1 and F2 of ``mode`` by the hand ``spec`` on ``radius`` [m]: as the
        planner, from the grasp formed from the open hand (``formation = "open-hand"``: the formed reference of
        :mod:`graspopt.mechanics.stu.formed_state`, its sealed cups the contact set, the skin in contact)."""
        from graspopt.kinematics.model import stu_model

        model = model or stu_model(spec)
        got = self._hold_once(spec, radius, mode, model)
        self.stroke = math.nan if got is None else got[1]
        if got is None:
            return 0.0
        t = got[0]
        self.reason = 0 if t > 0 else 2
        return t

    def _hold_once(self, spec: Any, radius: float, mode: str, model: Any) -> tuple[float, float, np.ndarray] | None:
        """:meth:`hold`'s ``(holding [N], stroke [m], object centre (3,) [m])``, or ``None`` where the case cannot
        hold (:attr:`reason` says why)."""
        from graspopt.mechanics.stu.formed_state import formed_reference
        from graspopt.mechanics.stu.hold import formation_vacuum, successive_linearisation
        from graspopt.mechanics.stu.lip import lip_reach
        from graspopt.mechanics.stu.statics import statics_at_wrap
        from graspopt.mechanics.stu.stroke_peak import peak_stroke
        from graspopt.planning.planners.stu import load_directions
        from graspopt.planning.stu.socp import StaticsProblem

        st = self.settings
        try:
            wrap, fs = statics_at_wrap(spec, radius, mode, model)
            start = None
            if getattr(st, "formation", "open-hand") == "open-hand":
                # the planner's reference: the closing from the open hand, its sealed cups, the body in contact
                ref = formed_reference(spec, model, wrap, fs, "cylinder", lip_reach(spec, spec.vacuum_max))
                if ref.st is None:
                    log.debug("statics holding %s R = %.4g mm: no cup seals from the open hand", mode, radius * 1e3)
                    self.reason = 5
                    return None
                wrap, fs, start = ref.wrap, ref.st, ref.stroke
            dirs, _ = load_directions("paper", mode)
            ring = radius >= spec.cup_radius
            vmax = max(st.vacuum, 80e3)
            area = math.pi * spec.cup_radius**2
            g = np.zeros(3)

            def choose(maps):
                prob = StaticsProblem(maps, self.mu, area, vmax, vacuum=st.vacuum, stroke=None)
                self.n_solves += 1
                return st.vacuum, max(self._socp(prob).solve().stroke, 0.0)

            fixed = successive_linearisation(
                model, fs, wrap.center, dirs, g, choose, moment_balance=True, ring=ring, start_stroke=start
            )

            def score(maps, s):
                prob = StaticsProblem(maps, self.mu, area, vmax, vacuum=st.vacuum, stroke=s)
                self.n_solves += 1
                return max(self._socp(prob).solve().t, 0.0), st.vacuum

            # the best stroke at its own hold state near the fixed point, not below the formed one (as the planner)
            fixed = peak_stroke(model, fs, wrap.center, dirs, g, fixed, score, ring=ring, s_min=start or 0.0)
            # the winding's states, its first guessed with the hold's joints at their limits (as the planner does:
            # from no guess the first state is not always found)
            locked = fixed.hold.statics.locked
            if self.method == "reference":
                p_form, _ = formation_vacuum(
                    model, fs, wrap.center, fixed.stroke, g, self.mu, area, ring=ring, locked=locked
                )
                formed = p_form <= st.vacuum
            else:
                first = _first_state(model, fs, wrap.center, g, self.mu, area, st.vacuum, ring, locked)
                formed = first is not None and _formed(
                    model, fs, wrap.center, fixed.stroke, g, self.mu, area, st.vacuum, ring, first
                )
            if not formed:
                log.debug("statics holding %s R = %.4g mm: the winding needs more than the vacuum", mode, radius * 1e3)
                self.reason = 3
                return None
            prob = StaticsProblem(fixed.maps, self.mu, area, vmax, vacuum=st.vacuum, stroke=fixed.stroke)
            self.n_solves += 1
            t = max(self._socp(prob).solve().t, 0.0)
            return t, fixed.stroke, wrap.center
        except GraspOptError as e:  # no wrap, or no state holds the object
            log.debug("statics holding %s R = %.4g mm: %s", mode, radius * 1e3, e)
            self.reason = _reason(e)
            return None

    def cases(
        self, params: Mapping[str, NDArray[np.float64]], d: Any, *, stop_at_zero: bool = False
    ) -> NDArray[np.float64]:
        """Holding per case (3, 1, n) [N] for a batch, NaN where the design is infeasible; ``stop_at_zero``: a
        design's later cases are not computed (NaN) once one holds 0 N (its least over the cases is 0 N either way)."""
        from graspopt.io.specs.grippers import STUHandSpec
        from graspopt.kinematics.model import stu_model
        from graspopt.kinematics.wrap import bohe_skin_r_max

        out = np.full((3, 1, np.asarray(params["theta"]).size), np.nan)
        self.reasons = np.full((3, out.shape[2]), np.nan)
        for i in np.flatnonzero(d.feasible):
            spec = STUHandSpec(
                s=float(params["s"][i]),
                theta=float(params["theta"][i]),
                length=float(params["length"][i]),
                l_end=float(params["l_end"][i]),
                root_bend_length=float(params["root_bend_length"][i]),
                cup_sets=int(params["cup_sets"][i]),
                cup_radius=float(params["cup_radius"][i]),
                cup_pitch=float(params["cup_pitch"][i]),
            )
            model = stu_model(spec)  # one Pinocchio model per design, three wraps on it
            todo = (
                (bohe_skin_r_max(spec) * (1 - 1e-6), "bohe"),
                (d.r_min_bohe[i] * (1 + 1e-6), "bohe"),
                (d.r_sohe[i] * (1 + 1e-4), "sohe"),
            )
            for k, (radius, mode) in enumerate(todo):
                out[k, 0, i] = self.hold(spec, radius, mode, model)
                self.reasons[k, i] = self.reason
                if stop_at_zero and out[k, 0, i] == 0.0:
                    break
        return out


#: :attr:`graspopt.errors.Infeasible.cause` -> :data:`ZERO_REASONS` code
_CAUSES = {"no_hold_state": 4, "unsettled": 4, "no_grasp_state": 2, "slack_wrap": 3}


def _reason(e: Exception) -> int:
    """The :data:`ZERO_REASONS` code of an error of :meth:`StaticsHolding._hold_once`, from its type and its
    ``cause`` code (never from its message)."""
    if isinstance(e, InvalidInput):
        return 1
    return _CAUSES.get(getattr(e, "cause", None) or "", 6)


def _need(h: Any, mu: float, area: float) -> float:
    """The least vacuum [Pa] that keeps every cup of hold state ``h`` inside its friction cone (formation_vacuum's)."""
    return float(np.max((np.linalg.norm(h.w[:, :2], axis=1) / mu - h.w[:, 2]) / area))


def _first_state(model, st0, center, g, mu, area, vacuum, ring, locked) -> Any:  # noqa: ANN001 - formation_vacuum
    """The winding's first state (:func:`~graspopt.mechanics.stu.hold.formation_vacuum`'s hold at the wrap's own wire
    length, ``locked`` its guess of the joints at their limits), or ``None`` where it needs more than ``vacuum``
    [Pa]: the case then holds 0 N. Raises what formation_vacuum raises there."""
    from graspopt.errors import Infeasible
    from graspopt.mechanics.stu.hold import nonlinear_hold

    s_wrap = float(np.max(st0.D.T @ st0.q))
    first = nonlinear_hold(model, st0, center, s_wrap, g, moment_balance=True, ring=ring, locked=locked)
    if first.slack.any():
        raise Infeasible(
            "the wrap is not a shape the tendon holds (the wire goes slack at its length)",
            group="hold",
            cause="slack_wrap",
        )
    return None if _need(first, mu, area) > vacuum else first


def _formed(model, st0, center, stroke, g, mu, area, vacuum, ring, first) -> bool:  # noqa: ANN001 - formation_vacuum
    """Whether :func:`~graspopt.mechanics.stu.hold.formation_vacuum` is at most ``vacuum`` [Pa] from its ``first`` state
    (:func:`_first_state`, within the vacuum): the same states (:func:`~graspopt.mechanics.stu.hold.winding_path`'s
    strokes and starts), stopped at the first that needs more. Raises what they raise."""
    from graspopt.errors import Infeasible
    from graspopt.mechanics.stu.hold import nonlinear_hold

    kw = dict(moment_balance=True, ring=ring)
    s_wrap = first.stroke
    path = [first]
    for k, s in enumerate(np.linspace(s_wrap, stroke, max(2, WINDING_STEPS))):
        if k == 0:
            continue
        if k < 2:
            h = nonlinear_hold(model, st0, center, float(s), g, start=path[-1], **kw)
        else:
            try:
                h = nonlinear_hold(model, st0, center, float(s), g, start=_extrapolate(path[-3:]), **kw)
            except Infeasible:
                h = nonlinear_hold(model, st0, center, float(s), g, start=path[-1], **kw)
        if _need(h, mu, area) > vacuum:
            return False
        path.append(h)
    return True


def _extrapolate(prev: list[Any]) -> Any:
    """The start of :func:`graspopt.mechanics.stu.hold.winding_path` for its next stroke (the same arithmetic)."""
    w = (-1.0, 2.0) if len(prev) == 2 else (1.0, -3.0, 3.0)

    def ex(name: str) -> np.ndarray:
        return sum(c * getattr(h, name) for c, h in zip(w, prev, strict=True))

    return replace(prev[-1], q=ex("q"), u=ex("u"), lam=ex("lam"))
