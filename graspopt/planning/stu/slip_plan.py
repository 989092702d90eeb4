"""The STU plan's slip analysis as the planner runs it: the skin's contacts released where they lift off, and a
plan's analysis rebuilt from its state (:mod:`graspopt.planning.stu.slip` is the analysis itself)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from graspopt._units import G0
from graspopt.planning.stu.slip import SlipResult, force_at_slip

__all__ = ["slip_with_body", "plan_slip_forces", "plan_statics"]


def slip_with_body(
    maps: Any, stroke: float, vacuum: float, mu: float, cup_area: float, k: int, cap: float, **kw: Any
) -> SlipResult:
    """:func:`~graspopt.planning.stu.slip.force_at_slip` along direction ``k`` with the skin's points that the load
    lifts off released (``body_release``: the body points' and joint limits' complementarity solved at each of their
    events). Where it has no solution among the candidates (``limit_cycle``) the analysis ends at that load, which
    then bounds the certificate (the linearised contacts are not kept bilateral: a kept point could pull). ``kw``
    goes to ``force_at_slip`` (default ``slip`` 1 mm). The result's ``body`` says which: ``"released"``,
    ``"none"``."""
    kw.setdefault("slip", 1e-3)
    body = maps.statics.body
    if body is None or not body.nb:
        return replace(force_at_slip(maps, stroke, vacuum, mu, cup_area, k, cap=cap, **kw), body="none")
    return replace(force_at_slip(maps, stroke, vacuum, mu, cup_area, k, cap=cap, body_release=True, **kw),
                   body="released")  # fmt: skip


def plan_statics(problem: Any, plan: Any) -> dict[str, Any]:
    """The statics of an STU ``plan`` of ``problem`` rebuilt at its state, as the planner builds them: the formed
    reference (``model``, ``wrap``, ``st``), the nonlinear hold at the plan's stroke
    (:func:`graspopt.mechanics.stu.hold.nonlinear_hold`, to the planner's tolerance: ``hold``), the maps linearised
    there (``maps``), ``gravity`` (3,) [N], ``directions`` (K, 3) and the statics' options ``kw``
    (``moment_balance``, ``ring``)."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import plan_reach, plan_skin_mu, reference_statics
    from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
    from graspopt.mechanics.stu.statics import statics_maps

    g, obj, task = problem.gripper, problem.object, problem.task
    det, val, si = plan.details, plan.values, plan.si
    model = stu_model(g)
    sheared = bool(det.get("formation", {}).get("lip_shear", False))  # as the plan's task had it
    reach = plan_reach(plan)  # the plan's closing's lips
    ring = val.get("cup_model") == "ring"
    _, ref = reference_statics(g, obj.radius, obj.kind, val["mode"], model, sheared=sheared, reach=reach, ring=ring,
                               skin_mu=plan_skin_mu(plan))  # fmt: skip
    wrap, st = ref.wrap, ref.st
    gravity = np.array([0.0, 0.0, obj.mass * G0 if task.gravity else 0.0])
    kw = dict(moment_balance=bool(val.get("moment_balance", True)), ring=ring)
    dirs = np.array([d["direction"] for d in det["directions"]], dtype=float)
    hold = nonlinear_hold(model, st, wrap.center, si["tendon_stroke"], gravity, tol=RELINEARISE_HOLD_TOL, **kw)
    maps = statics_maps(hold.statics, dirs, gravity, **kw)
    return dict(model=model, wrap=wrap, st=st, hold=hold, maps=maps, gravity=gravity, directions=dirs, kw=kw)


def plan_slip_forces(
    problem: Any, plan: Any, *, slip: float = 1e-3, limits: bool = True, body: str = "auto"
) -> dict[str, SlipResult]:
    """:func:`force_at_slip` along each direction of an STU ``plan`` of ``problem`` (name -> result).

    The statics are rebuilt at the plan's state (:func:`plan_statics`), as the planner does; ``body``: ``"auto"``
    the skin's points released where they lift off, as the planner does (:func:`slip_with_body`), ``"bilateral"``
    the linearised skin contacts kept (the statics SOCP's model). Each result's ``path`` holds the analysis' own
    state up to its first slip (:mod:`graspopt.planning.stu.slip_state`): the plan's certified states.
    """
    det, si = plan.details, plan.si
    maps = plan_statics(problem, plan)["maps"]
    cone = plan.values.get("ring_cone", problem.task.ring_cone)  # as the plan's task had it
    out = {}
    for k, d in enumerate(det["directions"]):
        cap = 5.0 * max(float(d["planned_force_n"]), 1.0)
        args = (maps, si["tendon_stroke"], si["vacuum_pa"], problem.object.friction, det["cup_area_m2"], k)
        if body == "bilateral":  # the linearised skin contacts kept (the statics SOCP's model)
            out[d["name"]] = force_at_slip(*args, cap=cap, slip=slip, limits=limits, ring_cone=cone)
        else:
            out[d["name"]] = slip_with_body(*args, cap, slip=slip, limits=limits, ring_cone=cone)
    return out
