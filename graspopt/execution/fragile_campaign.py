"""Fragile-grasp campaigns: closed-loop simulated runs over held-out class members and the paper's objects.

A member run plans from what the user knows (the problem's geometry, mass, friction, class), then runs the
:class:`~graspopt.execution.controllers.fragile.FragileGrasp` controller on the simulated gripper with the
member's physics (sensor noise, offset, quantisation, delay). Each row records ``fractured``, ``stop_mm``,
``physical_cp_mm``, ``fracture_mm``, ``outcome``, ``stop_reason``, the true resistible force at the stop
and the weight; :func:`summary` gives the campaign figures of issue 11.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from graspopt.errors import Infeasible
from graspopt.io.problem import Problem
from graspopt.mechanics.fragile.classes import physics_of, sample_draws
from graspopt.planning.planners.fragile import plan_fragile, template_of

__all__ = [
    "with_object_physics",
    "run_member",
    "member_problems",
    "summary",
    "fracture_upper_bound",
    "system_run",
    "system_campaign",
]


def with_object_physics(problem: Problem, physics: dict[str, float]) -> Problem:
    """``problem`` whose ``[object.physics]`` holds ``physics`` (file units)."""
    from graspopt.io.schema import parse_spec

    ph = parse_spec("object.physics", dict(physics), kind="fragile", prefix="[object.physics]")
    return dataclasses.replace(problem, object=dataclasses.replace(problem.object, physics=ph))


def member_problems(problem: Problem, n: int, seed: int) -> list[Problem]:
    """``n`` draws of ``problem``'s published class (all kept, no membership filter) with its geometry, drawn with
    ``seed`` (use seeds other than the planner's 0)."""
    members = sample_draws(template_of(problem), n, seed=seed, class_name=problem.object.object_class)
    return [with_object_physics(problem, physics_of(m)) for m in members]


def run_member(
    problem: Problem,
    *,
    seed: int = 0,
    sensor: Any = None,
    plan: Any = None,
    start_gap: float | None = None,
    t0: float = 1e4,
) -> dict[str, Any]:
    """One planned, simulated closed-loop grasp; the row of the module docstring."""
    from graspopt.execution.controllers.fragile import simulate_fragile_grasp

    try:
        plan = plan if plan is not None else plan_fragile(problem)
    except Infeasible as e:
        return {"outcome": "infeasible", "stop_reason": e.group, "fractured": False, "flagged": False}
    res, truth, _ = simulate_fragile_grasp(problem, plan, seed=seed, sensor=sensor, start_gap=start_gap, t0=t0)
    return _run_row(problem.name, seed, res, truth, truth["stop_distance_m"])


def _run_row(name: str, seed: int | None, res: Any, truth: dict, x: float | None) -> dict[str, Any]:
    """One campaign row: what the controller ended with (``res``) beside the simulator's ground truth (``truth``,
    for the campaign's counts only); ``x`` [m] the stop past contact."""
    return {
        "problem": name,
        "seed": seed,
        "outcome": res.outcome,
        "stop_reason": res.stop_reason,
        "fractured": bool(truth["fractured"]),
        "stop_mm": None if x is None else x * 1e3,
        "physical_cp_mm": truth["physical_cp_m"] * 1e3,
        "fracture_mm": truth["fracture_distance_m"] * 1e3,
        "true_fracture_mm": truth["fracture_distance_m"] * 1e3,
        "flagged": res.stop_reason == "fracture_suspected",
        "resistible_force_n": truth["resistible_force_n"],
        "weight_n": truth["weight_n"],
    }


def fracture_upper_bound(k: int, n: int, level: float = 0.95) -> float:
    """One-sided Clopper-Pearson upper bound of a rate with ``k`` events in ``n`` trials (1.0 when n = 0)."""
    if n == 0:
        return 1.0
    if k >= n:
        return 1.0
    from scipy.stats import beta

    return float(beta.ppf(level, k + 1, n - k))


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The campaign figures of issue 22, point 7 (and the counts of issue 11).

    ``graspable``: the rows whose true fracture comes >= 1.35 x after their physical CP; ``graspable_ok`` the
    fraction of them that ended grasped and intact (goal >= 0.95); ``flagged_fraction`` the fraction of the
    fractured runs the controller flagged itself (``fracture_suspected``; goal 1.0); the stop over the physical
    CP as median and 95th percentile over intact grasps (goals <= 1.15 and <= 1.30); the fracture rate with its
    95 % upper bound."""
    import numpy as np

    ran = [r for r in rows if r["outcome"] != "infeasible"]
    ratios = [r["stop_mm"] / r["physical_cp_mm"] for r in ran if r["stop_mm"] is not None and r["physical_cp_mm"] > 0]
    intact = [
        r["stop_mm"] / r["physical_cp_mm"]
        for r in ran
        if r["outcome"] == "grasped" and not r["fractured"] and r["stop_mm"] is not None and r["physical_cp_mm"] > 0
    ]
    graspable = [r for r in ran if r["true_fracture_mm"] >= 1.35 * r["physical_cp_mm"]]
    frac = [r for r in ran if r["fractured"]]
    nf = len(frac)
    return {
        "runs": len(rows),
        "infeasible": len(rows) - len(ran),
        "fractured": nf,
        "fracture_rate": nf / len(ran) if ran else None,
        "fracture_rate_upper_95": fracture_upper_bound(nf, len(ran)),
        "flagged": sum(bool(r.get("flagged")) for r in frac),
        "flagged_fraction": (sum(bool(r.get("flagged")) for r in frac) / nf) if nf else None,
        "unflagged_fractures": [r.get("seed") for r in frac if not r.get("flagged")],
        "graspable": len(graspable),
        "graspable_ok": (
            sum(r["outcome"] == "grasped" and not r["fractured"] for r in graspable) / len(graspable)
            if graspable
            else None
        ),
        "stop_over_cp_median": float(np.median(intact)) if intact else None,
        "stop_over_cp_p95": float(np.percentile(intact, 95)) if intact else None,
        "before_fracture": sum(not r["fractured"] for r in ran),
        "at_least_0p8_cp": sum(
            1 for r in ran if r["stop_mm"] is not None and r["stop_mm"] >= 0.8 * r["physical_cp_mm"]
        ),
        "grasped": sum(r["outcome"] == "grasped" for r in ran),
        "grasped_cannot_hold": sum(
            1 for r in ran if r["outcome"] == "grasped" and not r["resistible_force_n"] >= r["weight_n"]
        ),
        "stop_reasons": sorted({str(r["stop_reason"]) for r in ran if r["outcome"] == "stopped"}),
        "stop_over_cp_min": min(ratios) if ratios else None,
        "stop_over_cp_max": max(ratios) if ratios else None,
    }


def system_run(
    obj: Any, *, method: str = "drmse", p0: float = 3e3, seed: int = 0, gap: float = 5e-3, law: str = "fe-block"
) -> dict[str, Any]:
    """One closed-loop grasp of ``obj`` (a :class:`~graspopt.mechanics.fragile.objects.FragileObject`) with the
    **system** settings, no plan: ``p0``, 2 mm/s, 200 Hz, the default sensor chain, the detector ``method``
    with its default (system) settings, a 40 mm stroke limit past contact, the plant on the contact ``law``
    (:class:`~graspopt.execution.sim.FragileObjectPlant`; default the FE-built block law). The row of
    :func:`run_member`."""
    from graspopt.detection import DetectorConfig
    from graspopt.execution.controllers.fragile import FragileGrasp, FragileGraspParams
    from graspopt.execution.sim import FragileObjectPlant, SensorModel, SimulatedGripper

    plant = FragileObjectPlant(obj, gap=gap, law=law)
    drv = SimulatedGripper(plant, sensor=SensorModel(sample_rate=200.0), fluid_p0=p0, seed=seed)
    params = FragileGraspParams(fluid_p0=p0, stroke_limit=gap + 40e-3, detector=DetectorConfig(method=method))
    res = FragileGrasp(drv, params).run()
    drv.close()
    truth = plant.truth()
    x = None if res.final_position is None else res.final_position - gap
    return _run_row(obj.name, seed, res, truth, x)


def system_campaign(
    food: str, n: int, *, method: str = "drmse", seed: int = 1, p0: float = 3e3, law: str = "fe-block"
) -> list[dict]:
    """``n`` draws of ``food``'s published class (:data:`~graspopt.mechanics.fragile.ranges.FOOD_CLASSES`, all
    kept) at paper 1's size of that food, each grasped by :func:`system_run`."""
    from graspopt.mechanics.fragile.classes import PAPER_OBJECTS, sample_draws

    draws = sample_draws(PAPER_OBJECTS[food], n, seed=seed, class_name=food)
    return [system_run(o, method=method, p0=p0, seed=seed * 100003 + i, law=law) for i, o in enumerate(draws)]
