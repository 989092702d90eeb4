"""The STU plan's report: the :class:`~graspopt.planning.result.Plan` that
:func:`graspopt.planning.planners.stu.plan_stu` returns, assembled from the state its steps solved
(:class:`Solved`): the contacts and directions in the certified states, what binds, the formation, the limits and
the skin's clearance (:mod:`graspopt.planning.stu.formed`).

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
      the hold), ``relinearisations``, ``winding_vacuum_kpa`` (the least vacuum that forms the grasp),
      ``vacuum_path`` (``"least"``: the least vacuum; ``"pump"``: the least-vacuum choice found no state and the
      most load at the pump's vacuum certified the requirement, :func:`~graspopt.planning.planners.stu.plan_stu`;
      ``"fixed"``: the task's ``vacuum_kpa``).
    - forming the grasp from the open hand (:mod:`graspopt.planning.stu.formed`): ``cups_planned``, ``cups_sealed``
      ({side: cup names}), ``first_touch_stroke_mm``, ``formation`` (each cup's smallest gap on the way, the lip
      reach, ...), ``cups_left_out`` (planned cups that did not seal, left out of the certified contact set);
      ``min_body_clearance_mm`` (the skin's clearance from the object in the hold: negative where the body, which
      has no contact in the statics, lies inside it); ``joint_limits_ok``, ``joint_limit_excess_rad``,
      ``wire_slack_ok``, ``wire_tension_min_n``, ``body_force_max_n`` (every state from the hold to each
      direction's certificate, read from the slip analysis' own settled path: ``limit_states = "slip_path"``,
      :mod:`graspopt.planning.stu.slip_state`), ``directions[].certificate_method``
      (``"linear"``, or ``"nonlinear:<what ended it>"`` where the linear state put a joint past its limit).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt.planning.result import Plan, Timings
from graspopt.planning.stu.formed import NO_STATE_METHOD

__all__ = ["Solved", "stu_plan", "SMALL_DISPLACEMENT_RAD"]

log = logging.getLogger("graspopt.planning.planners.stu")  # the planner's log: its warnings keep their source
#: joint displacement from the wrap [rad] beyond which the linearised statics are flagged as strained
SMALL_DISPLACEMENT_RAD = 0.1


def _none(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


@dataclass(frozen=True, eq=False)
class Solved:
    """What the planner's steps leave for the report (the names of :func:`graspopt.planning.planners.stu._plan_stu`):
    the problem's parts, the mode ``choice``, the hand's ``model``, the geometric and formed wraps, the formed
    reference ``ref`` and its statics ``st``, the linear ``maps`` at the nonlinear hold ``nl``, the state (``stroke``
    [m], ``vacuum`` [Pa]), the winding's vacuum ``p_path`` [Pa], the certificate ``cert`` with the per-direction
    ``one``, ``per_dir``, ``first``, ``slip``, ``cert_method``, the paper's references, and the timings [s]."""

    problem: Any
    grip: Any
    obj: Any
    task: Any
    choice: Any
    radius: Any
    mu: Any
    model: Any
    geo_wrap: Any
    wrap: Any
    st: Any
    params: Any
    ref: Any
    maps: Any
    nl: Any
    stroke: Any
    vacuum: Any
    relin: Any
    p_path: Any
    path_binds: Any
    cert: Any
    one: Any
    per_dir: Any
    first: Any
    slip: Any
    cert_method: Any
    #: with the skin's friction: direction index -> the nonlinear hold state at its certificate (else empty)
    nl_states: Any
    names: Any
    dirs: Any
    cup_area: Any
    sf: Any
    req: Any
    printed: Any
    consistent: Any
    f1s: Any
    f2s: Any
    shape: Any
    budget: Any
    build_s: Any
    solve_s: Any


def stu_plan(s: Solved) -> Plan:
    """The plan of the solved state ``s`` (the interface in the module docstring)."""
    from graspopt.planning.stu.formed import (
        certified_limit_check,
        formation_details,
        hold_clearance,
        limit_check,
        nonlinear_limit_check,
    )

    (
        problem,
        grip,
        obj,
        task,
        choice,
        radius,
        mu,
        model,
        geo_wrap,
        wrap,
        st,
        params,
        ref,
        maps,
        nl,
        stroke,
        vacuum,
        relin,
        p_path,
        path_binds,
        cert,
        one,
        per_dir,
        first,
        slip,
        cert_method,
        names,
        dirs,
        cup_area,
        sf,
        req,
        printed,
        consistent,
        f1s,
        f2s,
        shape,
        budget,
        build_s,
        solve_s,
    ) = (
        s.problem,
        s.grip,
        s.obj,
        s.task,
        s.choice,
        s.radius,
        s.mu,
        s.model,
        s.geo_wrap,
        s.wrap,
        s.st,
        s.params,
        s.ref,
        s.maps,
        s.nl,
        s.stroke,
        s.vacuum,
        s.relin,
        s.p_path,
        s.path_binds,
        s.cert,
        s.one,
        s.per_dir,
        s.first,
        s.slip,
        s.cert_method,
        s.names,
        s.dirs,
        s.cup_area,
        s.sf,
        s.req,
        s.printed,
        s.consistent,
        s.f1s,
        s.f2s,
        s.shape,
        s.budget,
        s.build_s,
        s.solve_s,
    )

    nl_states = s.nl_states or {}

    def certified(k: int, t: float) -> dict:
        """The state the certificate follows along direction ``k`` at the load ``t`` [N]: with the skin's friction the
        nonlinear statics' at the certificate (graspopt.planning.stu.formed.margin_first_slip; as the maps' state:
        joints and the object's displacement from the linearisation point), else the slip analysis' own (joints held
        on their limits and skin points released where it settles them, graspopt.planning.stu.slip_state), the
        bilateral linear maps' where the analysis solved nothing or ends before ``t``"""
        if t > 0.0 and k in nl_states:
            h = nl_states[k]
            return {"w": h.w, "lam": h.lam, "u": h.u - nl.u, "dq": h.q - maps.statics.q}
        path = slip[k].path
        return maps.state(stroke, t, k) if path is None or t > path.t_end else path.state_at(t)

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
    lin = maps.statics  # the linearisation point: the nonlinear hold state at the previous stroke
    skin = lin.body_model is not None and lin.body_model.mu > 0.0  # the skin's friction in the statics
    directions = []
    for k, nm in enumerate(names):
        x = certified(k, per_dir[k])
        # the load at 1 mm of slide is the linearised analysis' (small displacements about the hold); where the
        # nonlinear statics have no state past the certificate (the object pulled out of the grasp: the 8 mm SOHE
        # cylinder's F1, which the linear path carries 5.4 mm elastically to 16.2 N, MuJoCo loses at 12.3 N), the
        # plan claims no load beyond the certificate either: its own model holds nothing there
        # with the skin's friction the linear analysis keeps the skin as the hold has it (its points neither slide on
        # nor stick again): past the first slip it is not a model of the hand, and the plan claims the certificate
        no_state = cert_method[k] == NO_STATE_METHOD or skin
        directions.append(
            {
                "name": nm,
                "direction": dirs[k].tolist(),
                "planned_force_n": per_dir[k] if no_state else max(slip[k].force, per_dir[k]),
                "first_slip_force_n": per_dir[k],
                "certificate_method": cert_method[k],
                "first_slip_with_limit_release_n": first[k],
                "slip_end": ("skin_friction" if skin else "no_state") if no_state else slip[k].reason,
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

    budget.check("the formation's report")
    formed = formation_details(grip, obj, wrap.center, ref.stroke, [f.name for f in geo_wrap.frames], ref.formation,
                               ref.st)  # fmt: skip
    clearance = hold_clearance(grip, obj, model, q_hold, wrap.center + (nl.u + hold["u"])[:3])
    # the joints' limits, the wires and the skin's contacts in the certified states: each direction's slip analysis
    # (the joint limits and skin points settled at their events) at every load from the hold to its certificate
    if skin and all(
        k in nl_states for k in range(len(names))
    ):  # the skin's friction: the nonlinear statics certify every direction,
        # the joints' lower limits and the wires their active sets (graspopt.planning.stu.formed.limit_aware_certificate):
        # the hold and each direction's state at its certificate
        per = {k: h for k, h in nl_states.items() if k != "hold"}
        limits = {
            **nonlinear_limit_check(nl_states.get("hold", nl), per, model.upper_limits()),
            "limit_states": "nonlinear",
        }
    elif all(slip[k].path is not None for k in range(len(names))):
        body = lin.body if lin.body is not None and lin.body.nb else None
        limits = certified_limit_check(lin.q, model.upper_limits(), {k: (slip[k].path, per_dir[k])
                                                                     for k in range(len(names))},
                                       normal=None if body is None else body.normal)  # fmt: skip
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
