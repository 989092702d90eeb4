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
   taken where the hand is. **Formation**: the wire must hold the wrap at the wrap's own wire length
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
   set, with gravity; or, with ``vacuum_kpa`` given, the stroke that resists the most at that vacuum.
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

Plan interface (read by ``graspopt validate``, the runner and the studies; SI unless the key says):

``plan.values``
    ``mode`` ("bohe"/"sohe"), ``vacuum_kpa`` (vacuum magnitude of the state), ``tendon_tension_n`` (the
    wire tension in the hold state, per finger, both alike), ``tendon_stroke_mm`` (locked spool:
    wire shortening Σ d_j q_j), ``moment_balance`` (bool), ``cup_model`` ("ring"/"point"),
    ``finger_q_rad`` (list, nq = 2 x segments: the formed reference, where the closing from the open hand leaves
    the finger at the wrap's wire length (:mod:`graspopt.mechanics.stu.formed_state`), in Pinocchio's joint order = ``details["finger_statics"]["joint_names"]``:
    ``left_j0..left_j{N-1}, right_j0..right_j{N-1}`` for the generated URDF), ``resistible_force_n`` (worst direction),
    ``resistible_force_by_direction_n`` ({direction name: N}, first slip), ``slip_force_by_direction_n``
    ({direction name: N}, at 1 mm of slide), ``worst_direction`` (names),
    ``required_force_n``, ``safety_factor``, ``radius_mm``, the closed forms as printed ``f1_max_printed_n``,
    ``f2_max_printed_n`` (the suction counted twice; ``f1_max_n``, ``f2_max_n`` are the same numbers) and with
    the suction counted once ``f1_max_consistent_n``, ``f2_max_consistent_n`` (``None`` without a real value),
    ``f1_max_socp_n``, ``f2_max_socp_n`` (the prescribed-push SOCP, one count), ``normal_force_n``, and the
    shape (``l_x_mm``, ``cup_sets_in_contact`` BOHE; ``root_bend_rad`` (the wrap's root joints' total turn),
    ``root_bend_arc_rad`` (eq. 4's γ, the closed forms' wrap), ``alpha_rad`` SOHE).
``plan.si``
    ``vacuum_pa``, ``tendon_tension``, ``tendon_stroke``, ``q`` (= ``finger_q_rad``), ``hold_q`` (the
    elastic hold state ``q_w + δq``: cups pressed in by their compliance), ``object_center_m``.
``plan.details``
    - ``object``: ``kind``, ``center_m`` (hand base frame, on the axis), ``radius_m``, ``mass_kg``, ``friction``.
    - ``cup_radius_m``; ``cup_area_m2`` (one cup: π r²).
    - ``contacts``: one dict per contacting cup, ``name`` (URDF frame), ``position_m`` (base frame, on the
      cup at the formed reference), ``normal`` (unit, into the object, in the finger plane), ``normal_force_n``
      ({``"hold"`` and each direction name: the net normal force on the object at that direction's
      certified (first-slip) force [N], in the slip analysis' own state there (its joints held on their limits
      and skin points released where it settles them: :mod:`graspopt.planning.stu.slip_state`); the rim
      compression is this plus P S).
    - ``directions``: list of ``{name, direction (unit, base frame), planned_force_n (the force along
      it at which a cup has slid 1 mm at the plan state: :mod:`graspopt.planning.stu.slip`, saturated
      cups sliding on their cones while the others take the load; what ``graspopt validate`` checks),
      first_slip_force_n (the certificate: that direction's own limit with every cup sticking), slip_end
      (what ended the slip analysis: slip, lost, let_go, gross_slip, cap, limit_cycle; ``no_state`` where the
      nonlinear statics have no state past the certificate, which is then the planned force too), elastic_displacement_mm (the object centre's
      elastic motion at the first-slip force, predicted by the compliant model: not slip), tendon_tension_n (the
      larger wire tension there); both in the slip analysis' own state at that force}``.
    - ``finger_statics``: ``joint_names``, ``joint_stiffness_nm_per_rad`` (per joint, spring reference 0
      = straight board), ``tendon_moment_arm_m`` (per joint: a wire tension T closes joint j with T d_j;
      locked spool: Σ_j d_j q_j stays at ``tendon_stroke``), ``contact_stiffness_n_per_m``
      ({normal, tangential}), ``tendon_tension_max_n``.
    - ``moment_balance``, ``cup_model``, ``load_set``, ``binding``, range radii (``r_min_bohe_mm`` ...),
      ``contact_angles_rad`` (per contact: ``atan2(n_z, |n_y|)``), ``statics_residuals``,
      ``hold_joint_displacement_max_rad`` (largest |δq| of the hold and every planned load state from the
      hold state the statics are linearised at) and ``small_displacement_ok`` (it is at most
      ``SMALL_DISPLACEMENT_RAD`` = 0.1 rad; else the plan logs a warning), ``hold_from_wrap_max_rad``
      (largest |hold_q - q_w|), ``object_hold_displacement_mm`` (the object centre's motion from the wrap to
      the hold), ``relinearisations``, ``winding_vacuum_kpa`` (the least vacuum that forms the grasp).
    - forming the grasp from the open hand (:mod:`graspopt.planning.stu.formed`): ``cups_planned``, ``cups_sealed``
      ({side: cup names}), ``first_touch_stroke_mm``, ``formation`` (each cup's smallest gap on the way, the lip
      reach, ...), ``cups_left_out`` (planned cups that did not seal, left out of the certified contact set);
      ``min_body_clearance_mm`` (the skin's clearance from the object in the hold: negative where the body, which
      has no contact in the statics, lies inside it); ``joint_limits_ok``, ``joint_limit_excess_rad``,
      ``wire_slack_ok``, ``wire_tension_min_n``, ``body_force_max_n`` (every state from the hold to each
      direction's certificate, read from the slip analysis' own settled path: ``limit_states = "slip_path"``,
      :mod:`graspopt.planning.stu.slip_state`), ``directions[].certificate_method``
      (``"linear"``, or ``"nonlinear:<what ended it>"`` where the linear state put a joint past its limit).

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
from graspopt.planning.result import Plan, Timings
from graspopt.planning.stu.formed import NO_STATE_METHOD
from graspopt.planning.stu.formed import limit_aware_certificate as _limit_aware
from graspopt.planning.stu.inputs import check_problem as _check
from graspopt.planning.stu.inputs import load_directions
from graspopt.planning.stu.references import paper_references

__all__ = ["plan_stu", "load_directions", "GRAVITY", "paper_references"]


log = logging.getLogger(__name__)
GRAVITY = G0  # m/s²
#: joint displacement from the wrap [rad] beyond which the linearised statics are flagged as strained
SMALL_DISPLACEMENT_RAD = 0.1
#: the slide of a cup on the object at which a direction's planned force ends [m] (the MuJoCo check's 1 mm)
SLIP_M = 1e-3


def _none(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


#: re-plans with the cups that did not seal left out, before the plan is refused
FORMATION_ROUNDS = 3
#: raises of the vacuum where the certificate with the joints' limits kept falls short of the requirement
VACUUM_RAISES = 4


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
    plan = _plan_formed(problem, budget, p_close)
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

    ref = formed_reference(grip, model, wrap, st, obj.kind, reach, sheared=task.lip_shear)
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
    ring = task.cup_model == "ring"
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
    maps, nl, vacuum, stroke, relin = fixed.maps, fixed.hold, fixed.vacuum, fixed.stroke, fixed.iterations
    if task.vacuum is None and fixed.jump:  # the fixed point ended at a jump of the choice: the state is certified at
        # its hold's own stroke, with the least vacuum there
        vacuum = min(grip.vacuum_max, solved("need_at", StaticsProblem(maps, objective="min_vacuum", force=sf * req,
                                                                       stroke=stroke, fix_stroke=True, **common)).vacuum)  # fmt: skip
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
    for _ in range(VACUUM_RAISES + 1):  # the certificate with the joints' limits kept, more vacuum where it falls short
        budget.check(f"the certificate at {vacuum / 1e3:.4g} kPa")
        cert = StaticsSOCP.for_problem(StaticsProblem(maps, vacuum=vacuum, stroke=stroke, **common)).solve()
        if task.vacuum is not None and cert.t < sf * req * (1 - 1e-6):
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
        per_dir, cert_method = _limit_aware(model, st, wrap, maps, nl, stroke, gravity, dirs, per_dir, vacuum, mu,
                                            cup_area, params.tension_max, kw, check=budget.check,
                                            ring_cone=task.ring_cone)  # fmt: skip
        # beyond the first slip: the load the grasp carries until a cup has slid SLIP_M (saturated cups sliding on
        # their cones); the first-slip force per_dir[k] stays the certificate (with the hold's joints at their limits
        # kept there); the same event-driven analysis, which releases a joint the load lifts off its limit, must
        # reach the required force before its own first slip too
        slip = []
        for k in range(len(names)):
            budget.check(f"the slip analysis along {names[k]}")
            slip.append(slip_with_body(maps, stroke, vacuum, mu, cup_area, k, 5.0 * max(per_dir[k], 1.0), slip=SLIP_M,
                                       ring_cone=task.ring_cone))  # fmt: skip
        first = [min(slip[k].first_slip, slip[k].force) for k in range(len(names))]
        # the certificate: no state past a joint limit (the nonlinear statics above) and none that needs a limit to pull
        # (the event-driven analysis releases such a joint): the smaller of the two per direction
        per_dir = [min(per_dir[k], first[k]) for k in range(len(names))]
        worst_t = min(per_dir)
        cert = replace(cert, t=worst_t, worst=tuple(k for k, t in enumerate(per_dir) if t <= worst_t * (1 + 1e-9)))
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
    printed, consistent, (f1s, f2s), shape = paper_references(
        geo_wrap, hand, choice.mode, mu, task.normal_force, vacuum, cup_area, grip.vacuum_max
    )
    solve_s = time.perf_counter() - t_solve

    def certified(k: int, t: float) -> dict:
        """The state the certificate follows along direction ``k`` at the load ``t`` [N]: the slip analysis' own
        (joints held on their limits and skin points released where it settles them, graspopt.planning.stu.
        slip_state), the bilateral linear maps' only where the analysis solved nothing"""
        path = slip[k].path
        return maps.state(stroke, t, k) if path is None else path.state_at(t)

    hold = certified(0, 0.0)
    # what limits the certificate: per worst direction, its linear SOCP's binding constraints, the nonlinear statics'
    # end event, or the event-driven first slip (a joint released from its limit)
    label = {f"load{k}": nm for k, nm in enumerate(names)}
    binding: list[str] = []
    for k in cert.worst:
        if first[k] < one[k].t * (1 - 1e-9) and first[k] <= per_dir[k] * (1 + 1e-12) and cert_method[k] == "linear":
            new = [f"limit_release:{names[k]}"]
        elif cert_method[k] != "linear":
            new = [f"{cert_method[k].split(':', 1)[1]}:{names[k]}"]
        else:
            new = [
                b.split(":")[0] + ":" + label.get(b.split(":")[1], b.split(":")[1]) if ":" in b else b
                for b in one[k].binding
            ]
        binding += [b for b in new if b not in binding]
    if vacuum >= grip.vacuum_max * (1 - 1e-9) and "vacuum_max" not in binding:
        binding.append("vacuum_max")
    if path_binds and task.vacuum is None:
        binding.append("friction_cone:winding")
    contacts = []
    for c, fr in enumerate(wrap.frames):
        nf = {"hold": float(hold["w"][c, 2])}
        for k, nm in enumerate(names):
            nf[nm] = float(certified(k, per_dir[k])["w"][c, 2])
        contacts.append(
            {
                "name": fr.name,
                "position_m": np.asarray(fr.position, dtype=float).tolist(),
                "normal": st.frames[c][:, 2].tolist(),
                "normal_force_n": nf,
            }
        )
    worst_k = int(np.argmin(first))
    release_ok = first[worst_k] >= sf * req * (1 - 1e-6)
    if not release_ok:
        log.warning(
            "STU plan %s: the first slip along %s comes at %.4g N once finger joints leave their lower limits under "
            "the load (%.4g N with the hold's limits kept), less than safety_factor x required = %.4g N; the load "
            "at 1 mm of slide is %.4g N",
            problem.name,
            names[worst_k],
            first[worst_k],
            per_dir[worst_k],
            sf * req,
            slip[worst_k].force,
        )
    directions = []
    for k, nm in enumerate(names):
        x = certified(k, per_dir[k])
        # the load at 1 mm of slide is the linearised analysis' (small displacements about the hold); where the
        # nonlinear statics have no state past the certificate (the object pulled out of the grasp: the 8 mm SOHE
        # cylinder's F1, which the linear path carries 5.4 mm elastically to 16.2 N, MuJoCo loses at 12.3 N), the
        # plan claims no load beyond the certificate either: its own model holds nothing there
        no_state = cert_method[k] == NO_STATE_METHOD
        directions.append(
            {
                "name": nm,
                "direction": dirs[k].tolist(),
                "planned_force_n": per_dir[k] if no_state else max(slip[k].force, per_dir[k]),
                "first_slip_force_n": per_dir[k],
                "certificate_method": cert_method[k],
                "first_slip_with_limit_release_n": first[k],
                "slip_end": "no_state" if no_state else slip[k].reason,
                # the skin's contacts in the analysis: "released" (a point the load lifts off leaves the system,
                # the body points' and joint limits' complementarity solved at each of their events), "none"
                "body_contacts": slip[k].body,
                # simultaneous cone events whose rate problem had several, no or mechanism solutions (stu_slip)
                "slip_notes": list(slip[k].notes),
                "elastic_displacement_mm": float(np.linalg.norm(x["u"][:3] - hold["u"][:3]) * 1e3),
                "tendon_tension_n": float(np.max(x["lam"])),
            }
        )
    tension = float(np.max(hold["lam"]))
    lin = maps.statics  # the linearisation point: the nonlinear hold state at the previous stroke
    q_hold = lin.q + hold["dq"]
    # the linear model's largest joint motion from its linearisation point, in the hold and every load state
    dq_max = max(
        [float(np.max(np.abs(hold["dq"])))]
        + [float(np.max(np.abs(certified(k, per_dir[k])["dq"]))) for k in range(len(names))]
    )
    if dq_max > SMALL_DISPLACEMENT_RAD:
        log.warning(
            "STU plan %s: a planned state is %.3g rad from the hold state the statics are linearised at (> %g rad): "
            "the small-displacement statics are strained",
            problem.name,
            dq_max,
            SMALL_DISPLACEMENT_RAD,
        )
    from graspopt.planning.stu.formed import certified_limit_check, formation_details, hold_clearance, limit_check

    budget.check("the formation's report")
    formed = formation_details(grip, obj, wrap.center, ref.stroke, [f.name for f in geo_wrap.frames], ref.formation,
                               ref.st)  # fmt: skip
    clearance = hold_clearance(grip, obj, model, q_hold, wrap.center + (nl.u + hold["u"])[:3])
    # the joints' limits, the wires and the skin's contacts in the certified states: each direction's slip analysis
    # (the joint limits and skin points settled at their events) at every load from the hold to its certificate
    if all(slip[k].path is not None for k in range(len(names))):
        limits = certified_limit_check(lin.q, model.upper_limits(), {k: (slip[k].path, per_dir[k])
                                                                     for k in range(len(names))})  # fmt: skip
    else:  # pragma: no cover - an analysis that solved nothing (its hold outside a cone: no certificate)
        limits = limit_check(maps, stroke, dict(enumerate(per_dir)), model.upper_limits())
    q_hold = q_hold.tolist()
    values = {
        "mode": choice.mode,
        "reason": choice.reason,
        "radius_mm": radius * 1e3,
        "vacuum_kpa": vacuum / 1e3,
        "tendon_tension_n": tension,
        "tendon_stroke_mm": stroke * 1e3,
        "moment_balance": task.moment_balance,
        "cup_model": task.cup_model,
        "ring_cone": task.ring_cone,
        "resistible_force_n": cert.t,
        "resistible_force_by_direction_n": dict(zip(names, per_dir, strict=True)),
        "slip_force_by_direction_n": {nm: d["planned_force_n"] for nm, d in zip(names, directions, strict=True)},
        "worst_direction": [names[k] for k in cert.worst],
        "required_force_n": req,
        "safety_factor": sf,
        # the paper's closed forms as printed (suction counted twice) and with it counted once (named so)
        "f1_max_printed_n": _none(printed[0]),
        "f2_max_printed_n": _none(printed[1]),
        "f1_max_consistent_n": _none(consistent[0]),
        "f2_max_consistent_n": _none(consistent[1]),
        "f1_max_n": _none(printed[0]),  # = f1_max_printed_n (the name older readers use)
        "f2_max_n": _none(printed[1]),  # = f2_max_printed_n
        "f1_max_socp_n": _none(f1s),
        "f2_max_socp_n": _none(f2s),
        "normal_force_n": task.normal_force,
        "finger_q_rad": st.q.tolist(),
        **shape,
    }
    res = maps.residual(stroke, cert.t, cert.worst[0])
    residuals = {f"statics_{k}": v for k, v in res.items()}
    residuals["wrap_gap_m"] = geo_wrap.gap
    log.info(
        "STU plan %s: %s at %.3g kPa, tension %.3g N, worst %.3g N",
        problem.name,
        choice.mode,
        vacuum / 1e3,
        tension,
        cert.t,
    )
    kn = params.contact_stiffness
    return Plan(
        status="optimal",
        planner="stu",
        problem=problem.name,
        values=values,
        si={
            "vacuum_pa": vacuum,
            "tendon_tension": tension,
            "tendon_stroke": stroke,
            "q": st.q.tolist(),
            "hold_q": q_hold,
            "object_center_m": wrap.center.tolist(),
        },
        binding=tuple(binding),
        residuals=residuals,
        timings=Timings(build_s=build_s, solve_s=solve_s),
        details={
            "object": {
                "kind": obj.kind,
                "center_m": wrap.center.tolist(),
                "radius_m": radius,
                "mass_kg": obj.mass,
                "friction": mu,
            },
            "cup_radius_m": grip.cup_radius,
            "cup_area_m2": cup_area,
            "contacts": contacts,
            "directions": directions,
            "finger_statics": {
                "joint_names": list(st.joint_names),
                "joint_stiffness_nm_per_rad": st.k.tolist(),
                "tendon_moment_arm_m": (st.D.sum(axis=1)).tolist(),
                "contact_stiffness_n_per_m": {"normal": kn, "tangential": kn / 3.0},
                "tendon_tension_max_n": params.tension_max,
            },
            "binding_contacts": [],
            "contact_angles_rad": geo_wrap.angles.tolist(),
            "r_min_bohe_mm": choice.r_min_bohe * 1e3,
            "r_max_bohe_mm": choice.r_max_bohe * 1e3,
            "r_min_sohe_mm": None if choice.r_min_sohe is None else choice.r_min_sohe * 1e3,
            "r_max_sohe_mm": None if choice.r_max_sohe is None else choice.r_max_sohe * 1e3,
            "moment_balance": task.moment_balance,
            "cup_model": task.cup_model,
            "load_set": task.load_set,
            "statics_residuals": res,
            "hold_joint_displacement_max_rad": dq_max,
            "small_displacement_ok": dq_max <= SMALL_DISPLACEMENT_RAD,
            "hold_from_wrap_max_rad": float(np.max(np.abs(np.asarray(q_hold) - st.q))),
            "object_hold_displacement_mm": float(np.linalg.norm((nl.u + hold["u"])[:3]) * 1e3),
            "relinearisations": relin,
            "winding_vacuum_kpa": p_path / 1e3,
            # joints resting on their lower limits in the hold (the finger cannot bend outward), and whether the
            # first slip with their release under load still reaches safety_factor x required in every direction
            "joints_at_limit": int(0 if nl.statics.locked is None else np.count_nonzero(nl.statics.locked)),
            "limit_release_ok": bool(release_ok),
            # forming the grasp from the open hand (graspopt.planning.stu.formed), the body, the limits
            "formation": formed,
            "cups_planned": formed["cups_planned"],
            "cups_sealed": formed["cups_sealed"],
            "first_touch_stroke_mm": formed["first_touch_stroke_mm"],
            "min_body_clearance_mm": clearance,
            **limits,
        },
    )
