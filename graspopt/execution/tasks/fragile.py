"""Task kind ``fragile``: the fluid gripper grasps a fragile object (controller
:class:`~graspopt.execution.controllers.fragile.FragileGrasp`, plant
:class:`~graspopt.execution.sim.FragileObjectPlant`)."""

from __future__ import annotations

from typing import Any

from graspopt.execution.safety import SafetyLimits
from graspopt.execution.tasks import GraspSetup, TaskKind, mm, register_task


@register_task
class Fragile(TaskKind):
    """Plan → :func:`~graspopt.execution.controllers.fragile.params_from_plan`; the object plant from the
    problem (fingertip radius of the gripper) at the task's start gap. Limits: stroke ≤ the gripper's
    ``stroke_max`` (the controller's own plan stroke limit, below it, gives ``no_cp`` first), velocity ≤
    ``speed_max``, pressure ≤ the plan's ``pressure_limit`` (twice the highest stop pressure over the sampled
    class members): neither the controller nor its limits read the object's own physics. The report adds
    ``stop_mm``, ``physical_cp_mm`` (the mechanics' ground truth), ``hold_estimate_n`` and ``weight_n``."""

    name, gripper, task = "fragile", "fluid-gripper", "fragile-grasp"
    fault_onset = 5.0  # pushing

    def plant(self, problem: Any, plan: Any, params: Any) -> Any:
        from graspopt.execution.controllers.fragile import plan_law
        from graspopt.execution.sim import FragileObjectPlant
        from graspopt.mechanics.fluid_fingertip import FluidFingertip

        return FragileObjectPlant(
            problem.object.to_object(),
            gap=problem.task.start_gap,
            fingertip=FluidFingertip(radius=problem.gripper.fingertip_radius),
            law=plan_law(plan),
        )

    def setup(self, problem: Any, plan: Any) -> GraspSetup:
        from graspopt.execution.controllers.fragile import params_from_plan

        grip, task = problem.gripper, problem.task
        params = params_from_plan(plan)
        limits = SafetyLimits(
            stroke_max=grip.stroke_max,
            max_velocity=grip.speed_max,
            max_pressure=plan.si["pressure_limit"],
            has_pressure=True,
            has_vacuum=False,
        )
        return GraspSetup(
            self.name,
            params,
            limits,
            self.plant(problem, plan, params),
            plan.si["fluid_p0"],
            task.sample_rate,
            {
                "fluid_pressure_kpa": plan.values["fluid_pressure_kpa"],
                "pressure_limit_kpa": plan.si["pressure_limit"] / 1e3,
            },
            start_gap=task.start_gap,
        )

    def controller(self, setup: GraspSetup, driver: Any, *, on_sample: Any, on_phase: Any) -> Any:
        from graspopt.execution.controllers.fragile import FragileGrasp

        return FragileGrasp(driver, setup.params, on_sample=lambda i, s: on_sample(s))

    def report(self, setup: GraspSetup, res: Any, truth: dict[str, Any]) -> dict[str, Any]:
        gap = truth.get("gap_m", setup.start_gap)  # hardware: the task's gap
        x = res.final_position
        return dict(
            detail=res.detail,
            sp_index=res.sp_index,
            sp_time_s=res.sp_time,
            cp_index=res.cp_index,
            delta_rmse_kpa=None if res.cp_delta_rmse is None else res.cp_delta_rmse / 1e3,
            stopped_at_mm=None if x is None or gap is None else (x - gap) * 1e3,
            stop_mm=None if x is None or gap is None else (x - gap) * 1e3,
            physical_cp_mm=mm(truth.get("physical_cp_m")),
            hold_estimate_n=getattr(res, "hold_estimate", None),
            weight_n=truth.get("weight_n"),
            stop_stroke_mm=mm(x),
            pressure_kpa=None if res.final_pressure is None else res.final_pressure / 1e3,
            resistible_force_n=truth.get("resistible_force_n"),
            true_cp_mm=mm(truth.get("cp_distance_m")),
            true_fracture_mm=mm(truth.get("fracture_distance_m")),
            phases=[n for n, _ in res.phases],
        )

    def log_meta(self, plan: Any) -> dict[str, Any]:
        v = plan.values
        return {
            "detector": {
                "beta": v["beta"],
                "threshold_kpa": v["threshold_kpa"],
                "method": v.get("detector", "drmse"),
                "baseline_s": v["baseline_s"],
                "min_samples": v["min_samples"],
            }
        }
