"""Planner for fragile objects with the fluid gripper: ``("fluid-gripper", "fragile-grasp")``.

No prior knowledge of the object (paper 1, Sec. 5): the plan reads the fingertip, the object's size, mass,
friction and class, never ``[object.physics]``. The detection settings are the **system's**, from the
gripper (``detector``, ``sp_beta``, ``cp_threshold_kpa``; issue 22, point 3): the same for every object, so
``threshold_kpa`` is the same number in every fragile plan. The planner chooses only

- the initial fluid pressure ``p0`` (a grid in the gripper's ``[p0_min, p0_max]``, or the task's value),
- the approach speed: the fastest of 1 and 2 mm/s up to ``approach_speed_max`` (or the task's value)
  whose robust margin, after the overshoot of a sensor delay of 5 ms plus one sample period, stays within
  90 % of the slowest speed's,

over sampled members of the class across its published ranges (:mod:`graspopt.planning.fragile.robust`):
each member's margin is ``min(x_f - x_stop, x_stop - 0.8 x_cp)``; a member with margin <= 0 is **at risk**
(it fractures before the stop, or the stop comes before 0.8 x its CP). The candidate with the fewest members
at risk, then the largest worst-case margin, is chosen. When more than ``risk_max`` of the members (default
0) are at risk the plan **refuses** (``Infeasible``, group ``class_at_risk``, exit 1) with the fraction at
risk, its 95 % upper bound and the binding member (modulus, fracture stress, size). A grasp that cannot
carry the weight raises ``Infeasible`` (``insufficient_hold``) before any motion.
"""

from __future__ import annotations

import time

import numpy as np

from graspopt._units import G0
from graspopt.detection import DetectorConfig
from graspopt.errors import Infeasible
from graspopt.io.problem import Problem
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.classes import CLASSES
from graspopt.planning.fragile import robust as fr
from graspopt.planning.fragile.robust import p0_grid, template_of
from graspopt.planning.registry import register_planner
from graspopt.planning.result import Phase, Plan, Timings

__all__ = ["plan_fragile", "SPEEDS", "SENSOR_DELAY", "template_of", "system_detector", "risk_upper_bound"]

G = G0
SPEEDS = (1e-3, 2e-3)  # [m/s] candidate approach speeds (paper 1 pushes at 2 mm/s)
SENSOR_DELAY = 5e-3  # [s] planning assumption (the simulated AP-12S chain's default)


def system_detector(problem: Problem) -> DetectorConfig:
    """The system's detector: the gripper's test, SP factor and threshold; the task's baseline and samples."""
    g, task = problem.gripper, problem.task
    return DetectorConfig(
        beta=g.sp_beta,
        threshold=g.cp_threshold,
        baseline=task.baseline,
        min_samples=task.min_samples,
        method=g.detector,
    )


def risk_upper_bound(k: int, n: int, conf: float = 0.95) -> float:
    """One-sided Clopper-Pearson upper bound on a fraction with ``k`` of ``n`` at risk."""
    if k >= n:
        return 1.0
    from scipy.stats import beta

    return float(beta.ppf(conf, k + 1, n - k))


@register_planner("fluid-gripper", "fragile-grasp")
def plan_fragile(problem: Problem, *, cache: bool = True) -> Plan:
    """Choose p0 and the approach speed robustly over the class, with the system's detector (module docstring)."""
    t_build = time.perf_counter()
    g, obj, task = problem.gripper, problem.object, problem.task
    ft = FluidFingertip(radius=g.fingertip_radius)
    p0s = [task.p0] if task.p0 is not None else p0_grid(g)
    det = system_detector(problem)
    template = template_of(problem)
    tab = fr.member_table(template, ft, p0s, det, obj.object_class, cache=cache, law=fr.PLAN_LAW)
    t_solve = time.perf_counter()
    speeds = (
        [task.approach_speed]
        if task.approach_speed is not None
        else [v for v in SPEEDS if v <= task.approach_speed_max + 1e-12] or [min(SPEEDS)]
    )
    period = 1.0 / task.sample_rate

    def margins(j: int, v: float) -> np.ndarray:
        # the latest stop over the noise levels against fracture, the earliest against 0.8 x CP
        late = np.max(tab.stop[:, j, :], axis=1) + v * (SENSOR_DELAY + period)
        early = np.min(tab.stop[:, j, :], axis=1) + v * (SENSOR_DELAY + period)
        m = np.minimum(tab.fracture[:, j] - late, early - fr.EARLY_FRACTION * tab.cp[:, j])
        return np.where(np.isfinite(late) & np.isfinite(early), m, -np.inf)

    rows = []  # (members at risk, worst margin, p0 index, speed, binding member)
    for j in range(len(tab.p0)):
        for v in speeds:
            m = margins(j, v)
            rows.append((int(np.sum(~(m > 0))), float(np.min(m)), j, v, int(np.argmin(m))))
    # best p0 by (fewest at risk, worst-case margin) at the slowest speed, then the fastest speed within 90 %
    slow = [r for r in rows if r[3] == min(speeds)]
    ref = max(slow, key=lambda r: (-r[0], r[1]))
    ok_speeds = [
        r for r in rows if r[2] == ref[2] and r[0] <= ref[0] and r[1] >= (0.9 * ref[1] if ref[1] > 0 else ref[1])
    ]
    n_risk, worst, j, v, b = max(ok_speeds, key=lambda r: (r[3], r[1]))
    elapsed = time.perf_counter() - t_solve
    p0, th = tab.p0[j], det.threshold
    stops = np.max(tab.stop[:, j, :], axis=1) + v * (SENSOR_DELAY + period)
    early_stops = np.min(tab.stop[:, j, :], axis=1) + v * (SENSOR_DELAY + period)
    mm = margins(j, v)
    frac_side = ~(tab.fracture[:, j] - stops > 0)  # NaN stops (no CP before fracture) count as fracture side
    side = "fracture" if frac_side[b] else "early"
    n_members = len(tab.members)
    binding_member = {
        "index": b,
        "side": side,
        "length_mm": obj.length * 1e3,
        "width_mm": obj.width * 1e3,
        "height_mm": obj.height * 1e3,
        **tab.members[b],
    }
    risk = {
        "members": n_members,
        "at_risk": n_risk,
        "at_risk_fraction": n_risk / n_members,
        "at_risk_fraction_upper95": risk_upper_bound(n_risk, n_members),
        "fracture_side": int(np.sum(frac_side & ~(mm > 0))),
        "early_side": int(np.sum(~frac_side & ~(mm > 0))),
        "risk_max": task.risk_max,
    }
    # hold check: smallest resistible force over the members at their stops, with the user's friction
    mu = obj.friction
    safe = mm > 0
    hold = 2.0 * tab.area[:, j, :] * np.minimum(mu * tab.stress[:, j, :], tab.shear[:, None])
    hold = np.where(np.isfinite(hold), hold, 0.0)[safe] if np.any(safe) else np.zeros(1)
    hold_min = float(np.min(hold))
    weight = obj.mass * G
    need = task.hold_safety_factor * weight
    if n_risk / n_members > task.risk_max:
        bm = binding_member
        raise Infeasible(
            f"{problem.name}: class {obj.object_class!r} cannot be grasped safely: {n_risk} of {n_members} sampled "
            f"members ({100 * n_risk / n_members:.0f} %, 95 % upper bound "
            f"{100 * risk['at_risk_fraction_upper95']:.0f} %) fracture before the stop or stop before "
            f"{fr.EARLY_FRACTION:g} x their CP with the system detector {det.method!r} (best p0 "
            f"{p0 / 1e3:g} kPa, {v * 1e3:g} mm/s; risk_max {task.risk_max:g}); binding member: E "
            f"{bm['youngs_modulus_kpa']:.3g} kPa, fracture stress {bm['fracture_stress_kpa']:.3g} kPa, strain "
            f"{bm['fracture_strain']:.2f}, size {bm['length_mm']:g} x {bm['width_mm']:g} x {bm['height_mm']:g} mm "
            f"({side}: "
            + (f"margin {worst * 1e3:.2f} mm)" if np.isfinite(worst) else "no change point before fracture)"),
            group="class_at_risk",
            problem={
                **risk,
                "worst_margin_mm": worst * 1e3 if np.isfinite(worst) else None,
                "binding_member": binding_member,
            },
        )
    if hold_min < need:
        raise Infeasible(
            f"{problem.name}: insufficient_hold: the grasp at the change point resists {hold_min:.3g} N in the worst "
            f"class member (friction {mu:g}), below weight x safety factor = {weight:.3g} N x "
            f"{task.hold_safety_factor:g} = {need:.3g} N",
            group="insufficient_hold",
            problem={"resistible_force_min_n": hold_min, "required_n": need},
        )
    stop_max = float(np.nanmax(stops))
    stroke_limit = min(g.stroke_max, task.start_gap + max(stop_max + 3e-3, 1.5 * stop_max))
    p_stop_max = float(np.nanmax(tab.pressure[:, j, :]))
    a_hold = float(np.nanmin(tab.area[:, j, :][safe]))  # the smallest contact area any member has at its stop
    tau_min = CLASSES[obj.object_class]["shear_strength_kpa"][0] * 1e3
    values = {
        "fluid_pressure_kpa": p0 / 1e3,
        "approach_speed_mm_per_s": v * 1e3,
        "threshold_kpa": th / 1e3,
        "detector": det.method,
        "beta": det.beta,
        "baseline_s": task.baseline,
        "min_samples": task.min_samples,
        "sample_rate_hz": task.sample_rate,
        "start_gap_mm": task.start_gap * 1e3,
        "stroke_limit_mm": stroke_limit * 1e3,
        "pressure_limit_kpa": 2.0 * p_stop_max / 1e3,
        "worst_margin_mm": worst * 1e3,
        "binding_member_index": b,
        "members": n_members,
        "at_risk_fraction": n_risk / n_members,
        "at_risk_fraction_upper95": risk["at_risk_fraction_upper95"],
        "expected_stop_min_mm": float(np.nanmin(early_stops)) * 1e3,
        "expected_stop_max_mm": stop_max * 1e3,
        "resistible_force_min_n": hold_min,
        "weight_n": weight,
        "hold_required_n": need,
        "hold_safety_factor": task.hold_safety_factor,
        "hold_s": task.hold,
    }
    si = {
        "fluid_p0": p0,
        "approach_speed": v,
        "threshold": th,
        "start_gap": task.start_gap,
        "stroke_limit": stroke_limit,
        "pressure_limit": 2.0 * p_stop_max,
        "hold": task.hold,
        "sample_rate": task.sample_rate,
        "hold_area": a_hold,
        "hold_shear_min": tau_min,
        "friction": mu,
        "hold_required": need,
    }
    binding = ["worst_member_" + side]
    if len(tab.p0) > 1 and j in (0, len(tab.p0) - 1):
        binding.append("p0_min" if j == 0 else "p0_max")
    return Plan(
        status="optimal",
        planner="fragile",
        problem=problem.name,
        values=values,
        si=si,
        binding=tuple(binding),
        residuals={"worst_margin_m": worst},
        timings=Timings(build_s=t_solve - t_build, solve_s=elapsed),
        phases=(
            Phase("approach", {"approach_speed_mm_per_s": v * 1e3, "fluid_pressure_kpa": p0 / 1e3}),
            Phase("push", {"stop": "change point (online)", "stroke_limit_mm": stroke_limit * 1e3}),
            Phase("hold", {"hold_s": task.hold, "hold_required_n": need}),
        ),
        details={
            "binding_member": binding_member,
            "class": obj.object_class,
            "contact_law": fr.PLAN_LAW,
            "risk": risk,
            "member_margins_mm": [float(x) * 1e3 for x in mm],
            "candidates": [
                {
                    "fluid_pressure_kpa": tab.p0[r[2]] / 1e3,
                    "approach_speed_mm_per_s": r[3] * 1e3,
                    "members_at_risk": r[0],
                    "worst_margin_mm": r[1] * 1e3,
                }
                for r in rows
            ],
            "note": "the online change point sets the stop; the stroke and pressure limits are safety bounds",
            "holds_weight": True,
        },
    )
