"""Speed of the slip analysis (:func:`graspopt.planning.stu.slip.force_at_slip`), warm, same run.

``slip.stu_soccer_ball`` (and ``slip.stu_fountain_pen``, ``slip.stu_melon`` unless quick): every load direction
of the shipped problem's plan in turn, as the planner calls it (1 mm slide, its caps), on the planner's maps
rebuilt here; against the same analysis on the Python closed forms of :mod:`graspopt.planning.stu.crossings`
with nothing shared between the directions (each direction building its own tangent system and inverses: the
analysis before the compiled crossings). ``extra`` holds the directions, stages and whether both paths gave
the same results (they must: the compiled crossings are the Python ones to the bit).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from graspopt.bench import BenchRow, median_time

NAME = "slip"
PROBLEMS = ("soccer_ball", "fountain_pen", "melon")
_CROSSINGS = ("rise", "rise_min", "cone_exit_row", "cup_events")


def _inputs(name: str):
    import graspopt
    from graspopt._units import G0
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import plan_reach, reference_statics
    from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
    from graspopt.mechanics.stu.statics import statics_maps

    root = Path(__file__).resolve().parents[2] / "problems"
    prob = graspopt.load_problem(root / f"stu_{name}.toml")
    plan = graspopt.plan(prob)
    g, obj, task = prob.gripper, prob.object, prob.task
    model = stu_model(g)
    _, ref = reference_statics(g, obj.radius, obj.kind, plan.values["mode"], model, reach=plan_reach(plan))
    wrap, st = ref.wrap, ref.st
    gravity = np.array([0.0, 0.0, obj.mass * G0 if task.gravity else 0.0])
    ring, mb = task.cup_model == "ring", task.moment_balance
    det = plan.details
    dirs = np.array([d["direction"] for d in det["directions"]], dtype=float)
    stroke = plan.si["tendon_stroke"]
    hold = nonlinear_hold(
        model, st, wrap.center, stroke, gravity, moment_balance=mb, ring=ring, tol=RELINEARISE_HOLD_TOL
    )
    maps = statics_maps(hold.statics, dirs, gravity, moment_balance=mb, ring=ring)
    caps = [5.0 * max(float(d["first_slip_force_n"]), 1.0) for d in det["directions"]]  # the planner's caps
    return (maps, stroke, plan.si["vacuum_pa"], obj.friction, det["cup_area_m2"]), caps


def _measure(name: str, quick: bool) -> BenchRow:
    from graspopt.planning.stu import crossings as stu_crossings
    from graspopt.planning.stu import slip as stu_slip

    args, caps = _inputs(name)

    def compiled():
        return [stu_slip.force_at_slip(*args, k, slip=1e-3, cap=cap) for k, cap in enumerate(caps)]

    def reference():
        out = []
        for k, cap in enumerate(caps):
            stu_slip._SHARED.clear()  # nothing shared between the directions
            out.append(stu_slip.force_at_slip(*args, k, slip=1e-3, cap=cap))
        return out

    saved = {f: getattr(stu_slip, f) for f in _CROSSINGS}
    repeat = 5 if quick else 15
    t_new = median_time(compiled, repeat=repeat)
    res_new = compiled()
    try:
        for f in _CROSSINGS:
            setattr(stu_slip, f, getattr(stu_crossings, "_" + f))
        t_ref = median_time(reference, repeat=repeat)
        res_ref = reference()
    finally:
        for f, fn in saved.items():
            setattr(stu_slip, f, fn)
        stu_slip._SHARED.clear()
    extra = {
        "directions": len(caps),
        "stages": [r.stages for r in res_new],
        "identical_results": res_new == res_ref,
    }
    ms = 1e3
    return BenchRow(
        NAME,
        f"slip analysis, stu_{name} (every direction)",
        t_new * ms,
        "ms",
        "Python crossings, nothing shared",
        t_ref * ms,
        t_ref / t_new,
        None,
        extra,
        key=f"slip.stu_{name}",
    )


def run(quick: bool = False) -> list[BenchRow]:
    """One row per shipped STU problem (the soccer ball only when quick): see the module docstring."""
    return [_measure(name, quick) for name in (PROBLEMS[:1] if quick else PROBLEMS)]
