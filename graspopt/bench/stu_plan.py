"""Speed of an STU plan with the skin's friction in the statics (``skin_friction``), same run.

``stu_plan.skin_friction.soccer_ball``: the shipped soccer ball at 1.2 N x 1.5 with its lips stuck where they sealed
(``lip_shear``) and the skin's friction (the nonlinear certificate of :mod:`graspopt.planning.stu.formed`, the
least vacuum of the nonlinear statics), against the same plan with the frictionless skin (the linear certificate).
``ratio`` < 1: the skin's friction costs that factor. ``extra`` holds both plans' vacuum and certificate. The plan's
own bound is 10 s (``plan_time_limit_s``); the target is that bound.

``stu_plan.hold_reuse.soccer_ball``: the shipped soccer ball at its own 2 N x 1.5 with the lips stuck and the skin's
friction, against the same plan
with each certificate's search solving its holds afresh at every vacuum (the holds of the nonlinear statics do not
depend on the vacuum, so the planner reuses them across the least-vacuum search: ``paths`` of
:func:`graspopt.planning.stu.formed.limit_aware_certificate`). ``ratio`` > 1: the reuse's gain.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from graspopt.bench import BenchRow, median_time

NAME = "stu_plan"


def _problem(skin: bool, required_n: float | None = 1.2):
    """The shipped soccer ball, its lips stuck, at ``required_n`` [N] (None: the file's)."""
    from graspopt.io.problem import parse_problem

    path = Path(__file__).resolve().parents[2] / "problems" / "stu_soccer_ball.toml"
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(lip_shear=True, skin_friction=skin)
    if required_n is not None:  # (the frictionless skin with the lips stuck refuses the file's 2 N)
        data["task"]["required_force_n"] = required_n
    return parse_problem(data, name="stu soccer ball")


def _without_reuse(plan, problem):
    """``plan(problem)`` with every certificate's holds solved afresh (``paths`` not shared)."""
    import graspopt.planning.planners.stu as planner

    real = planner._limit_aware

    def fresh(*a, paths=None, **kw):
        return real(*a, paths=None, **kw)

    planner._limit_aware = fresh
    try:
        return plan(problem)
    finally:
        planner._limit_aware = real


def run(quick: bool = False) -> list[BenchRow]:
    """Two rows: see the module docstring."""
    import graspopt

    shipped = _problem(True, None)
    with_skin, plain = _problem(True), _problem(False)
    repeat, warmup = (1, 0) if quick else (3, 1)
    t_reuse = median_time(lambda: graspopt.plan(shipped), repeat=repeat, warmup=warmup)
    t_fresh = median_time(lambda: _without_reuse(graspopt.plan, shipped), repeat=repeat, warmup=warmup)
    reuse = BenchRow(
        NAME,
        "STU plan, stu_soccer_ball, lips stuck, the skin's friction, the holds reused across vacuums",
        t_reuse,
        "s",
        "the same plan, every certificate's holds solved afresh",
        t_fresh,
        t_fresh / t_reuse,
        "<= 10 s (the plan's bound)",
        {"resistible_force_n": graspopt.plan(shipped).values["resistible_force_n"]},
        key="stu_plan.hold_reuse.soccer_ball",
    )
    t_skin = median_time(lambda: graspopt.plan(with_skin), repeat=repeat, warmup=warmup)
    t_plain = median_time(lambda: graspopt.plan(plain), repeat=repeat, warmup=warmup)
    a, b = graspopt.plan(with_skin), graspopt.plan(plain)
    extra = {
        "vacuum_kpa": {"skin_friction": a.values["vacuum_kpa"], "frictionless": b.values["vacuum_kpa"]},
        "resistible_force_n": {
            "skin_friction": a.values["resistible_force_n"],
            "frictionless": b.values["resistible_force_n"],
        },  # fmt: skip
    }
    return [
        BenchRow(
            NAME,
            "STU plan, stu_soccer_ball, lips stuck, the skin's friction",
            t_skin,
            "s",
            "the same plan, frictionless skin",
            t_plain,
            t_plain / t_skin,
            "<= 10 s (the plan's bound)",
            extra,
            key="stu_plan.skin_friction.soccer_ball",
        ),
        reuse,
    ]
