"""Planner for ``("stu-hand", "half-enveloping")``: one grasp state (spool stroke, vacuum) for every load.

Steps (paper 3, issue 10):

1. **Mode** by object radius (:func:`graspopt.mechanics.stu.geometry.select_mode`): BOHE, SOHE, or outside the
   half-enveloping range (:class:`~graspopt.errors.Infeasible`, group ``"object_size"``).
2. **Wrap**: the geometric wrap of eqs. (1), (4), (7)-(9) on the Pinocchio chain
   (:mod:`graspopt.kinematics.wrap`) gives the finger configuration ``q_w`` at which the cups touch the
   object. (The wrap *from statics*, a CasADi + IPOPT problem, is
   :mod:`graspopt.planning.stu.wrap`; it is an explicit, slower step compared with this one in the
   tests and in ``examples/stu_wrap_statics.py``, not run at plan time, so planning needs neither
   CasADi nor cvxpy.)
3. **Finger statics** (:mod:`graspopt.mechanics.stu.statics`): τ = J(q)ᵀ f against the PVC board's
   joint stiffness, the tendon's moment arms, a locked spool, compliant cups and the object's full
   equilibrium about its centre of mass (``moment_balance = true``, the default; ``false`` drops the
   moment rows and the object's rotation: the paper's simplification behind (11), (13), (16), (18)).
   **Successive linearisation** (:mod:`graspopt.mechanics.stu.hold`): the statics are first linearised
   at the wrap, then at the nonlinear hold state (Pinocchio FK, Jacobians, frames and lever arms there)
   that the chosen state produces, re-solved until the stroke changes by <= 1 nm, so the certificate is
   taken where the hand is. From that fixed point the **peak stroke** (:mod:`graspopt.mechanics.stu.stroke_peak`):
   the stroke near it whose own hold state resists the most (or needs the least vacuum), never below the formed
   reference's stroke (the fixed point misses the kinks where the skin's points lift off: 2.4 % on a study design).
   **Formation**: the wire must hold the wrap at the wrap's own wire length
   (else :class:`~graspopt.errors.Infeasible`, group ``"hold"``: e.g. the paper's eq. (4) root-bend arc
   with a finite distal stiffness; the default SOHE wrap is the tendon's own shape of the graded board,
   :func:`graspopt.kinematics.wrap.sohe_shape`, which it holds), and every state of the winding from there to the stroke must
   keep the cups in their friction cones, which bounds the vacuum from below (``winding_vacuum_kpa``).
   The statics' reference is not the wrap itself but the **formed reference**
   (:mod:`graspopt.mechanics.stu.formed_state`): the closing from the open hand to the wrap's wire length, only its
   sealed cups in the contact set, and the finger's **skin in contact** with the object
   (:mod:`graspopt.mechanics.stu.body`: frictionless unilateral points along the skin; the slip analysis releases
   the points the load lifts off, :mod:`graspopt.planning.stu.slip_plan`).
4. **State** (:mod:`graspopt.planning.stu.socp`, ``min_vacuum``): the least vacuum, and the stroke,
   with which the hand resists ``safety_factor x required_force_n`` in every direction of the task's
   set, with gravity; or, with ``vacuum_kpa`` given, the stroke that resists the most at that vacuum. Where the
   least-vacuum choice finds no state on the holds it is linearised at, the most load at the pump's vacuum is
   planned instead if its certificate reaches the requirement (``details["vacuum_path"] = "pump"``).
5. **Certificate** at that one state (``max_load``): the largest force resisted in every direction
   (the worst), and each direction's own limit (``resistible_force_by_direction_n``), both with every
   cup sticking (first slip) and the finger joints that rest on their lower limits in the hold kept there.
   The event-driven analysis of :mod:`graspopt.planning.stu.slip`, which releases a joint the load lifts
   off its limit, gives each direction's first slip with that release (``first_slip_with_limit_release_n``);
   ``details["limit_release_ok"]`` says whether it still reaches the requirement (a warning is logged if not). **Beyond the first slip** (:mod:`graspopt.planning.stu.slip`): the load
   each direction carries until a cup has slid 1 mm (``slip_force_by_direction_n``, the directions'
   ``planned_force_n``).
6. **References**: the paper's closed forms F1, F2 (eqs. 11/13 BOHE, 16/18 SOHE) at the task's per-set
   push ``normal_force_n``, as printed (``f1_max_printed_n``: the suction counted twice) and consistent
   (``f1_max_consistent_n``: once, :mod:`graspopt.mechanics.stu.geometry`), next to the prescribed-push SOCP
   under the same assumption (forces only, point cups, pushes fixed, one count): ``f1_max_socp_n``/``f2_max_socp_n``.

The plan it returns, its keys and units: :mod:`graspopt.planning.stu.plan_report`.

Assumptions of the certificate are those of :mod:`graspopt.mechanics.stu.statics` (small displacements,
locked spool, sticking compliant contacts, massless fingers). Gravity acts along +z at the object's
centre (the hand above the object) when ``gravity = true``.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import replace

import numpy as np

from graspopt._units import G0
from graspopt.errors import Infeasible, InvalidInput
from graspopt.io.problem import Problem
from graspopt.planning.registry import register_planner
from graspopt.planning.result import Plan
from graspopt.planning.stu.formed import limit_aware_certificate as _limit_aware
from graspopt.planning.stu.inputs import check_problem as _check
from graspopt.planning.stu.inputs import load_directions
from graspopt.planning.stu.references import paper_references
from graspopt.planning.stu.slip_state import SlipResult

__all__ = ["plan_stu", "load_directions", "GRAVITY", "paper_references"]


log = logging.getLogger(__name__)
GRAVITY = G0  # m/s²
#: the slide of a cup on the object at which a direction's planned force ends [m] (the MuJoCo check's 1 mm)
SLIP_M = 1e-3


#: re-plans with the cups that did not seal left out, before the plan is refused
FORMATION_ROUNDS = 3
#: raises of the vacuum where the certificate with the joints' limits kept falls short of the requirement
VACUUM_RAISES = 4
#: with the skin's friction, the least vacuum of the nonlinear statics is certified this much higher (chosen: 1 %)
SKIN_VACUUM_MARGIN = 0.01


@register_planner("stu-hand", "half-enveloping")
def plan_stu(problem: Problem) -> Plan:
    """Plan a half-enveloping grasp (see the module docstring). Raises :class:`Infeasible`.

    The grasp is then formed from the open hand (:mod:`graspopt.planning.stu.formed`): a planned cup that does not
    seal is left out and the state chosen again with the sealed cups only, until every certified cup seals."""
    from graspopt.planning.stu.budget import TimeBudget

    budget = TimeBudget(problem.name, problem.task.plan_time_limit)  # refused past it: every plan ends in time
    # the closing's vacuum (graspopt.mechanics.stu.lip): the pump's, through the open valve while the hand closes
    # (the task's fixed vacuum where it sets one); the lips' reach follows from it
    p_close = problem.task.vacuum if problem.task.vacuum is not None else problem.gripper.vacuum_max
    try:
        plan = _plan_formed(problem, budget, p_close)
        plan.details["vacuum_path"] = "least" if problem.task.vacuum is None else "fixed"
    except Infeasible as e:
        if problem.task.vacuum is not None or e.group != "required_force":
            raise
        # the least-vacuum choice found no state on the holds it was linearised at, which is no proof that none
        # exists: the most load at the pump's vacuum is a second path to a state (its own successive
        # linearisation), planned there where its certificate reaches the requirement
        pinned = replace(problem, task=replace(problem.task, vacuum=problem.gripper.vacuum_max))
        try:
            plan = _plan_formed(pinned, budget, p_close)
        except Infeasible:
            raise e from None
        need = problem.task.safety_factor * problem.task.required_force
        if plan.values["resistible_force_n"] < need:
            raise e from None
        plan.details["vacuum_path"] = "pump"
        log.info("%s: no least-vacuum state; planned at the pump's %.4g kPa", problem.name, p_close / 1e3)
    plan.details["formation"]["closing_vacuum_kpa"] = p_close / 1e3
    return plan


def _plan_formed(problem: Problem, budget, p_close: float) -> Plan:
    """The plan whose closing seals the cups within the lips' reach at vacuum ``p_close`` [Pa]: re-planned with the
    cups that did not seal left out (:data:`FORMATION_ROUNDS`)."""
    from graspopt.mechanics.stu.lip import lip_reach

    reach = lip_reach(problem.gripper, p_close)
    left_out: frozenset[str] = frozenset()
    for _ in range(FORMATION_ROUNDS):
        budget.check("a formation round")
        plan = _plan_stu(problem, left_out, budget, reach)
        new = frozenset(plan.details["formation"]["cups_unsealed"])
        if not new or plan.details["formation"].get("sealed_only"):  # (the formed reference certifies sealed cups)
            plan.details["cups_left_out"] = sorted(left_out)
            return plan
        left_out = left_out | new
        if len(new) == plan.details["cups_planned"]:
            break  # no cup seals
    raise Infeasible(
        f"{problem.name}: the grasp does not form: closing from the open hand, cups {', '.join(sorted(new))} do not "
        f"come within the lip's reach ({reach * 1e3:.3g} mm at {p_close / 1e3:.4g} kPa) of the object",
        group="hold",
    )


def _plan_stu(problem: Problem, left_out: frozenset[str], budget, reach: float) -> Plan:
    """One round of :func:`plan_stu` with the cups ``left_out`` (URDF names) removed from the contact set; ``budget``
    the plan's :class:`~graspopt.planning.stu.budget.TimeBudget`, checked between its steps; ``reach`` [m] the lips'
    reach in the closing (:mod:`graspopt.mechanics.stu.lip`)."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu import geometry as stu
    from graspopt.mechanics.stu.hold import formation_vacuum, successive_linearisation
    from graspopt.mechanics.stu.statics import statics_at_wrap
    from graspopt.mechanics.stu.stroke_peak import peak_stroke
    from graspopt.planning.stu.slip_plan import slip_with_body
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP

    _check(problem)
    grip, obj, task = problem.gripper, problem.object, problem.task
    t_build = time.perf_counter()
    hand = stu.HandGeometry.from_spec(grip)
    radius, mu = obj.radius, obj.friction
    choice = stu.select_mode(hand, radius)
    if choice.mode == "none":
        raise Infeasible(f"{problem.name}: not a half-enveloping grasp: {choice.reason}", group="object_size")
    model = stu_model(grip)
    try:
        wrap, st = statics_at_wrap(grip, radius, choice.mode, model, exclude=left_out)
    except InvalidInput as e:  # the skin keeps the tip cup off an object near the paper's R_max (eq. 2)
        if e.key != "radius_mm":
            raise
        raise Infeasible(f"{problem.name}: not a half-enveloping grasp: {e}", group="object_size") from None
    # the reference state: the closing from the open hand to the wrap's wire length, its sealed cups the contact set
    # (graspopt.mechanics.stu.formed_state); the geometric wrap stays the closed forms' shape
    from graspopt.mechanics.stu.formed_state import formed_reference

    ring = task.cup_model == "ring"
    ref = formed_reference(grip, model, wrap, st, obj.kind, reach, sheared=task.lip_shear, ring=ring,
                           skin_mu=mu if task.skin_friction else 0.0)  # fmt: skip
    if ref.st is None:
        raise Infeasible(
            f"{problem.name}: the grasp does not form: closing from the open hand to the wrap's wire length "
            f"({ref.stroke * 1e3:.4g} mm), no cup comes within the lip's reach ({reach * 1e3:.3g} mm) of the object",
            group="hold",
        )
    geo_wrap, wrap, st = wrap, ref.wrap, ref.st
    cup_area = math.pi * grip.cup_radius**2
    params = st.params
    dirs, names = load_directions(task.load_set, choice.mode)
    gravity = np.array([0.0, 0.0, obj.mass * GRAVITY if task.gravity else 0.0])
    build_s = time.perf_counter() - t_build

    t_solve = time.perf_counter()
    sf, req = task.safety_factor, task.required_force
    common = dict(
        mu=mu,
        cup_area=cup_area,
        vacuum_max=grip.vacuum_max,
        stroke_min=ref.stroke if task.lip_shear else 0.0,
        ring_cone=task.ring_cone,
    )

    socps: dict[str, StaticsSOCP] = {}  # one per structure: re-solved with new numbers (StaticsSOCP.update)

    def solved(name: str, prob: StaticsProblem):
        try:
            socps[name].update(prob)
        except (KeyError, InvalidInput):  # a new structure (the body's points in contact change between holds)
            socps[name] = StaticsSOCP.for_problem(prob)
        return socps[name].solve()

    def choose(maps) -> tuple[float, float]:
        budget.check("a choice of the grasp state (successive linearisation)")
        try:
            if task.vacuum is None:
                state = solved("need", StaticsProblem(maps, objective="min_vacuum", force=sf * req, **common))
            else:
                state = solved("free", StaticsProblem(maps, vacuum=task.vacuum, stroke=None, **common))
        except Infeasible as e:
            raise Infeasible(
                f"{problem.name}: {e} (required {sf:g} x {req:g} N, set {task.load_set!r}, moment_balance = "
                f"{str(task.moment_balance).lower()}, cup_model = {task.cup_model!r})",
                group="required_force" if e.group != "hold" else "hold",
            ) from None
        return min(state.vacuum, grip.vacuum_max), max(state.stroke, 0.0)

    # successive linearisation: the state chosen on the statics linearised at the hold state it produces
    kw = dict(moment_balance=task.moment_balance, ring=ring)
    try:
        fixed = successive_linearisation(model, st, wrap.center, dirs, gravity, choose, start_stroke=ref.stroke, **kw)
    except Infeasible as e:
        if e.group != "hold" or str(e).startswith(problem.name):
            raise
        raise Infeasible(f"{problem.name}: {e}", group="hold") from None

    def score(maps, s: float) -> tuple[float, float]:
        """The choice's objective at a fixed stroke ``s``: the most load at the task's vacuum, or the least vacuum."""
        if task.vacuum is None:
            need = solved("peak_need", StaticsProblem(maps, objective="min_vacuum", force=sf * req, stroke=s,
                                                      fix_stroke=True, **common)).vacuum  # fmt: skip
            return -need, min(need, grip.vacuum_max)
        return solved("peak", StaticsProblem(maps, vacuum=task.vacuum, stroke=s, **common)).t, task.vacuum

    # the best stroke at its own hold state near the fixed point (graspopt.mechanics.stu.stroke_peak), wound from the
    # open hand past the formed one
    budget.check("the peak stroke")
    fixed = peak_stroke(model, st, wrap.center, dirs, gravity, fixed, score, s_min=ref.stroke, **kw)
    maps, nl, vacuum, stroke, relin = fixed.maps, fixed.hold, fixed.vacuum, fixed.stroke, fixed.iterations
    if task.vacuum is None and fixed.jump:  # the fixed point ended at a jump of the choice: the state is certified at
        # its hold's own stroke, with the least vacuum there
        try:
            vacuum = min(grip.vacuum_max, solved("need_at", StaticsProblem(maps, objective="min_vacuum", force=sf * req,
                                                                           stroke=stroke, fix_stroke=True, **common)).vacuum)  # fmt: skip
        except Infeasible as e:
            raise Infeasible(
                f"{problem.name}: {e} at the stroke its choice settled at ({stroke * 1e3:.4g} mm; required {sf:g} x "
                f"{req:g} N, set {task.load_set!r}, moment_balance = {str(task.moment_balance).lower()}, cup_model = "
                f"{task.cup_model!r})",
                group="required_force",
            ) from None
    # forming the grasp: vacuum on at the wrap, the spool winds to the stroke; every state on the way must hold
    budget.check("the winding's friction check")
    try:
        p_path, s_path = formation_vacuum(
            model,
            st,
            wrap.center,
            stroke,
            gravity,
            mu,
            cup_area,
            mode=choice.mode,
            locked=nl.statics.locked,
            ring_cone=task.ring_cone,
            **kw,
        )
    except Infeasible as e:
        raise Infeasible(f"{problem.name}: {e}", group="hold") from None
    path_binds = p_path > vacuum
    if p_path > grip.vacuum_max:
        raise Infeasible(
            f"{problem.name}: the grasp cannot be formed: winding the spool from the wrap to {stroke * 1e3:.4g} mm, "
            f"the finger's board springs pull the cups along the object beyond friction unless the vacuum is "
            f"{p_path / 1e3:.4g} kPa (at a stroke of {s_path * 1e3:.4g} mm), above the gripper's vacuum_max_kpa = "
            f"{grip.vacuum_max / 1e3:g}",
            group="hold",
        )
    if task.vacuum is None:
        vacuum = max(vacuum, p_path)
    elif p_path > vacuum:
        raise Infeasible(
            f"{problem.name}: at vacuum {vacuum / 1e3:g} kPa the grasp cannot be formed: winding the spool to "
            f"{stroke * 1e3:.4g} mm drags the cups along the object unless the vacuum is {p_path / 1e3:.4g} kPa",
            group="hold",
        )

    done: dict[float, tuple] = {}  # vacuum [Pa] -> its certificate (the least vacuum's search may come back to one)
    paths: dict = {}  # the nonlinear holds of the certificates, which do not depend on the vacuum (formed.py)

    def certify(vacuum: float) -> tuple:
        """The certificate at ``vacuum`` [Pa] with the joints' limits kept, more vacuum where it falls short (least
        vacuum): ``(cert, one, per_dir, cert_method, slip, first, vacuum, nl_states)``, or :class:`Infeasible`."""
        for _ in range(
            VACUUM_RAISES + 1
        ):  # the certificate with the joints' limits kept, more vacuum where it falls short
            if vacuum in done:
                cert, one, per_dir, cert_method, slip, first, nl_states = done[vacuum]
            else:
                cert, one, per_dir, cert_method, slip, first, nl_states = done[vacuum] = at(vacuum)
            if cert.t >= sf * req * (1 - 1e-6):
                break
            # the state was chosen on the linear maps and a limit event comes first: more vacuum (the forces grow about
            # in proportion to it), at the same stroke
            if task.vacuum is None and vacuum < grip.vacuum_max * (1 - 1e-9):
                vacuum = min(grip.vacuum_max, vacuum * 1.02 * sf * req / max(cert.t, 1e-3 * sf * req))
                continue
            raise Infeasible(
                f"{problem.name}: at vacuum {vacuum / 1e3:g} kPa the grasp resists {cert.t:.4g} N in its worst direction "
                f"({', '.join(names[k] for k in cert.worst)}) with the joints' limits kept, less than safety_factor x "
                f"required = {sf * req:.4g} N",
                group="required_force",
            )
        else:
            raise Infeasible(
                f"{problem.name}: at vacuum {vacuum / 1e3:g} kPa the grasp resists {cert.t:.4g} N in its worst direction "
                f"with the joints' limits kept, less than safety_factor x required = {sf * req:.4g} N",
                group="required_force",
            )
        return cert, one, per_dir, cert_method, slip, first, vacuum, nl_states

    def at(vacuum: float) -> tuple:
        """:func:`certify`'s certificate at ``vacuum`` [Pa] itself: ``(cert, one, per_dir, cert_method, slip, first,
        nl_states)``."""
        budget.check(f"the certificate at {vacuum / 1e3:.4g} kPa")
        cert = StaticsSOCP.for_problem(StaticsProblem(maps, vacuum=vacuum, stroke=stroke, **common)).solve()
        if task.vacuum is not None and cert.t < sf * req * (1 - 1e-6) and not task.skin_friction:
            raise Infeasible(
                f"{problem.name}: at vacuum {vacuum / 1e3:g} kPa the grasp resists {cert.t:.4g} N in its worst direction "
                f"({', '.join(names[k] for k in cert.worst)}), less than safety_factor x required = {sf * req:.4g} N",
                group="required_force",
            )
        one = [
            solved("one", StaticsProblem(maps, vacuum=vacuum, stroke=stroke, states=(k,), **common))
            for k in range(len(names))
        ]
        per_dir = [x.t for x in one]
        # a direction whose linear certificate puts a joint past its limit (the maps keep the hold's free joints free) is
        # certified by the nonlinear statics instead, the limits and wires as active sets (graspopt.planning.stu.formed)
        per_dir, cert_method, nl_states = _limit_aware(model, st, wrap, maps, nl, stroke, gravity, dirs, per_dir,
                                                       vacuum, mu, cup_area, params.tension_max, kw,
                                                       check=budget.check, ring_cone=task.ring_cone,
                                                       skin=task.skin_friction, paths=paths)  # fmt: skip
        # beyond the first slip: the load the grasp carries until a cup has slid SLIP_M (saturated cups sliding on
        # their cones); the first-slip force per_dir[k] stays the certificate (with the hold's joints at their limits
        # kept there); the same event-driven analysis, which releases a joint the load lifts off its limit, must
        # reach the required force before its own first slip too
        slip = []
        for k in range(len(names)):
            if task.skin_friction:  # the nonlinear statics certify (their states are the plan's); the linear
                # analysis, whose skin keeps the hold's state (its points neither sliding on nor sticking again),
                # is no model of the hand past the hold: not run
                slip.append(SlipResult(force=per_dir[k], reason="skin_friction", first_slip=per_dir[k], sliding=(),
                                       stages=0, body="unilateral"))  # fmt: skip
                continue
            budget.check(f"the slip analysis along {names[k]}")
            slip.append(slip_with_body(maps, stroke, vacuum, mu, cup_area, k, 5.0 * max(per_dir[k], 1.0), slip=SLIP_M,
                                       ring_cone=task.ring_cone))  # fmt: skip
        first = [min(slip[k].first_slip, slip[k].force) for k in range(len(names))]
        # the certificate: no state past a joint limit (the nonlinear statics above) and none that needs a limit to pull
        # (the event-driven analysis releases such a joint): the smaller of the two per direction
        # (with the skin's friction the nonlinear statics certify every direction, the limits and wires as active sets;
        # the linear analysis keeps the skin's hold state, its points neither sliding further nor sticking again)
        if not task.skin_friction:
            per_dir = [min(per_dir[k], first[k]) for k in range(len(names))]
        worst_t = min(per_dir)
        cert = replace(cert, t=worst_t, worst=tuple(k for k, t in enumerate(per_dir) if t <= worst_t * (1 + 1e-9)))
        return cert, one, per_dir, cert_method, slip, first, nl_states

    cert, one, per_dir, cert_method, slip, first, vacuum, nl_states = certify(vacuum)
    if task.skin_friction and task.vacuum is None and cert.t > sf * req * (1 + 1e-3):
        # the state was chosen on the linearised statics, whose skin is not the hand's: the least vacuum at which the
        # nonlinear statics hold the required load in every direction (their holds do not depend on the vacuum, only
        # the cups' cones do), certified again there
        from graspopt.planning.stu.formed import skin_least_vacuum

        budget.check("the least vacuum with the skin's friction")
        need = skin_least_vacuum(model, st, wrap, nl, stroke, gravity, dirs, sf * req, cup_area, mu, task.ring_cone,
                                 kw, check=budget.check)  # fmt: skip
        v_try = max(need * (1.0 + SKIN_VACUUM_MARGIN), p_path)
        if v_try < vacuum * (1.0 - 1e-3):
            try:
                cert, one, per_dir, cert_method, slip, first, vacuum, nl_states = certify(v_try)
            except Infeasible as e:  # (kept: the certificate at the higher vacuum)
                if e.group != "required_force":
                    raise
    printed, consistent, (f1s, f2s), shape = paper_references(
        geo_wrap, hand, choice.mode, mu, task.normal_force, vacuum, cup_area, grip.vacuum_max
    )
    solve_s = time.perf_counter() - t_solve
    from graspopt.planning.stu.plan_report import Solved, stu_plan

    return stu_plan(
        Solved(
            problem=problem,
            grip=grip,
            obj=obj,
            task=task,
            choice=choice,
            radius=radius,
            mu=mu,
            model=model,
            geo_wrap=geo_wrap,
            wrap=wrap,
            st=st,
            params=params,
            ref=ref,
            maps=maps,
            nl=nl,
            stroke=stroke,
            vacuum=vacuum,
            relin=relin,
            p_path=p_path,
            path_binds=path_binds,
            cert=cert,
            one=one,
            per_dir=per_dir,
            first=first,
            slip=slip,
            cert_method=cert_method,
            nl_states=nl_states,
            names=names,
            dirs=dirs,
            cup_area=cup_area,
            sf=sf,
            req=req,
            printed=printed,
            consistent=consistent,
            f1s=f1s,
            f2s=f2s,
            shape=shape,
            budget=budget,
            build_s=build_s,
            solve_s=solve_s,
        )
    )
