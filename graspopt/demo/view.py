"""Demo step: 3-D views of planned grasps (``graspopt view``), one page per gripper kind.

Writes ``grasp_<problem>.html`` (meshcat, standalone, opens offline) for an STU-hand problem, a fluid-gripper
fragile problem and the bent sheet, each planned now.
"""

from __future__ import annotations

from pathlib import Path

from graspopt.demo import DemoResult

NAME = "view"
TITLE = "3-D views of planned grasps in the browser (meshcat, standalone HTML pages)"
ORDER = 85  # before the execution step, which stays last

PROBLEMS = ("stu_melon", "stu_soccer_ball", "sushi_rice", "pet_sheet")


def _what(planner: str, v: dict) -> str:
    """The plan's key number with its meaning (the STU certificate beside its requirement, two named numbers)."""
    if planner == "stu":
        req, sf = v["required_force_n"], v["safety_factor"]
        return (
            f"certificate in the worst direction {v['resistible_force_n']:.2f} N, required {req:g} N x safety factor "
            f"{sf:g} = {req * sf:.2f} N, vacuum {v['vacuum_kpa']:.1f} kPa"
        )
    if planner == "sheet":
        return f"δ_dsp {v['stroke_mm']:.1f} mm, p0 {v['fluid_pressure_kpa']:.1f} kPa, f_rst {v['resistible_force_n']:.3f} N"
    if planner == "fragile":
        return (
            f"p0 {v['fluid_pressure_kpa']:.1f} kPa, the stop expected {v['expected_stop_min_mm']:.1f} to "
            f"{v['expected_stop_max_mm']:.1f} mm past contact over the object class"
        )
    return ""


def run(out_dir: Path) -> DemoResult:
    import graspopt
    from graspopt._json import json_safe
    from graspopt.viz.grasp import write_grasp_html

    root = Path(__file__).resolve().parents[2] / "problems"
    res = DemoResult()
    for name in PROBLEMS:
        problem = graspopt.load_problem(root / f"{name}.toml")
        plan = graspopt.plan(problem)
        out = Path(out_dir) / f"grasp_{name}.html"
        write_grasp_html(problem, json_safe(plan.to_dict()), out, json_safe(plan.si))
        f = plan.values.get("resistible_force_n")
        res.lines.append(
            f"{out.name}: the planned grasp of the {problem.name} ({plan.planner} planner, {plan.status}); "
            + _what(plan.planner, plan.values)
        )
        res.data[name] = {"file": out.name, "planner": plan.planner, "status": plan.status, "resistible_force_n": f}
    return res
