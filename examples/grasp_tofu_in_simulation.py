"""Task script: ask for a grasp of soft tofu (refused: its published class cannot be grasped safely), then
plan a small sushi rice piece whose user accepts 5 % of the class at risk, run it in closed loop on the
simulated gripper, and replay the run's pressure log.

    python examples/grasp_tofu_in_simulation.py

The planner picks the fluid pressure p0 and the approach speed from the object's size and mass only, over
the food's published class; the detector is the gripper's (one setting for every object). Soft tofu
breaks below the contact stress at its change point in a large part of its class, so the plan refuses it
(exit 1 on the command line) with the fraction at risk and the binding member. The controller pushes at constant speed,
detects the start point (SP) and the change point (CP) online, and stops there. The simulated
object computes its physical CP and fracture from its mechanics, so the script can say how well the stop went.
"""

import tempfile
from pathlib import Path

import graspopt
from graspopt.detection import DetectorConfig, detect
from graspopt.errors import Infeasible
from graspopt.execution.runner import run_grasp
from graspopt.io.logs import read_log

problems = Path(__file__).resolve().parents[1] / "problems"
try:
    graspopt.plan(graspopt.load_problem(problems / "soft_tofu.toml"))
except Infeasible as e:
    print(f"soft tofu refused: {e.problem['at_risk_fraction']:.0%} of its class at risk; {e}")
problem = graspopt.load_problem(problems / "sushi_rice.toml")
plan = graspopt.plan(problem)
v = plan.values
print(
    f"plan: p0 = {v['fluid_pressure_kpa']:.2f} kPa, {v['approach_speed_mm_per_s']:g} mm/s, detector "
    f"{v['detector']}, {v['at_risk_fraction']:.1%} of {v['members']} class members at risk (accepted: risk_max)"
)

log = Path(tempfile.mkdtemp()) / "rice.csv"
run = run_grasp(problem, plan, "sim", seed=3, log_path=log)
r = run.report
print(
    f"run: {r['outcome']}, stopped {r['stopped_at_mm']:.2f} mm after contact "
    f"(physical CP {r['physical_cp_mm']:.2f} mm, fracture {r['true_fracture_mm']:.2f} mm), "
    f"p = {r['pressure_kpa']:.2f} kPa, fractured: {r['fractured']}"
)

# the log replays to the same change point, row for row
samples = read_log(run.log_path)
found = detect(samples.t, samples.pressure, DetectorConfig(threshold=plan.si["threshold"], method=v["detector"]))
print(
    f"replay of {run.log_path.name}: SP row {found.sp_index}, CP row {found.cp_index} (run: {r['sp_index']}, {r['cp_index']})"
)
assert (found.sp_index, found.cp_index) == (r["sp_index"], r["cp_index"])
