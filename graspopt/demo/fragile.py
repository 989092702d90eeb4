"""Demo step: plan the five fragile foods of paper 1 and grasp in closed loop on the simulated gripper what plans.

For each object: plan (p0, approach, stroke limit), run the FragileGrasp controller at 1 kHz, write the run
log (CSV + JSON sidecar) and the detection plot (pressure with SP/CP, RMSE2/RMSE3/dRMSE as in paper 1,
Figs. 7 and 14), and check the stop came after 80 % of the true CP and before the fracture. A food whose published class the
system cannot grasp safely is refused by the planner (exit 1, the fraction at risk and the binding member):
that refusal is the step's line for it.
"""

from __future__ import annotations

from pathlib import Path

from graspopt.demo import DemoResult
from graspopt.io.atomic import save_figure

NAME = "fragile"
TITLE = (
    "Fragile food: five objects grasped in closed loop in simulation, stopping where the pressure curve turns (paper 1)"
)
ORDER = 30

#: the five foods of paper 1 (on the block law every published class is refused) and a rice piece whose user
#: accepts 5 % of the class at risk (problems/sushi_rice.toml)
OBJECT_FILES = ("gelatin", "soft_tofu", "sushi", "origami", "potato_chip", "sushi_rice")


def _problems_dir() -> Path:
    return Path(__file__).resolve().parents[2] / "problems"


def run(out_dir: Path) -> DemoResult:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import graspopt
    from graspopt.detection import DetectorConfig, detect
    from graspopt.detection.plots import plot_detection
    from graspopt.errors import Infeasible
    from graspopt.execution.controllers.fragile import simulate_fragile_grasp
    from graspopt.io.logs import write_log

    out = Path(out_dir) / "fragile"
    out.mkdir(parents=True, exist_ok=True)
    lines, data, ok = [], {}, True
    for name in OBJECT_FILES:
        prob = graspopt.load_problem(_problems_dir() / f"{name}.toml")
        try:
            plan = graspopt.plan(prob)
        except Infeasible as e:  # an honest refusal: the food's published class is not safe with this system
            risk = e.problem or {}
            lines.append(f"{prob.name}: refused before motion (exit 1), as planned: {e}")
            data[name] = {
                "refused": True,
                "at_risk_fraction": risk.get("at_risk_fraction"),
                "binding_member": risk.get("binding_member"),
            }
            continue
        res, truth, rec = simulate_fragile_grasp(prob, plan, seed=1, record=True)
        log = rec.to_log({"problem": prob.name, "plan": plan.to_dict(), "events": res.events, "truth": truth})
        csv_path, _ = write_log(out / f"{name}.csv", log)
        v = plan.values
        cfg = DetectorConfig(
            beta=v["beta"],
            threshold=v["threshold_kpa"] * 1e3,
            baseline=v["baseline_s"],
            min_samples=v["min_samples"],
            method=v["detector"],
        )
        det = detect(log.t, log.pressure, cfg, full=True)
        fig, _ = plot_detection(
            log.t, log.pressure, det, cfg, title=f"{prob.name}: p0 = {v['fluid_pressure_kpa']:g} kPa"
        )
        save_figure(fig, out / f"{name}.png", dpi=100)
        plt.close(fig)
        x = truth["stop_distance_m"]
        good = res.ok and not truth["fractured"] and 0.8 * truth["cp_distance_m"] <= x < truth["fracture_distance_m"]
        ok &= good and det.cp_index == res.cp_index
        xf, xcp = truth["fracture_distance_m"], truth["physical_cp_m"]
        lines.append(
            f"{prob.name}: p0 {v['fluid_pressure_kpa']:.1f} kPa, change-point test {v['detector']} (the gripper's, the same for every food), "
            f"worst class margin {v['worst_margin_mm']:.2f} mm; stopped at the detected CP {x * 1e3:.2f} mm past contact, "
            f"fingertip pressure {res.final_pressure / 1e3:.2f} kPa; hold estimate {res.hold_estimate:.2f} N "
            f"against weight x safety factor = {v['weight_n']:.3g} N x {v['hold_safety_factor']:g} = "
            f"{v['hold_required_n']:.3g} N required; " + ("ok" if good else "FAILED")
        )
        lines.append(
            f"  simulator truth: physical CP {xcp * 1e3:.1f} mm past contact (detected {(x - xcp) * 1e3:.1f} mm later), fracture at {xf * 1e3:.2f} mm past contact "
            f"(the stop is {(xf - x) * 1e3:.2f} mm short of it), "
            + ("fractured" if truth["fractured"] else "not fractured")
            + f", the grasp holds up to {truth['resistible_force_n']:.2f} N"
        )
        data[name] = {
            "stopped_at_mm": x * 1e3,
            "true_cp_mm": truth["cp_distance_m"] * 1e3,
            "physical_cp_mm": truth["physical_cp_m"] * 1e3,
            "worst_margin_mm": v["worst_margin_mm"],
            "true_fracture_mm": truth["fracture_distance_m"] * 1e3,
            "fractured": truth["fractured"],
            "resistible_force_n": truth["resistible_force_n"],
            "hold_estimate_n": res.hold_estimate,
            "hold_required_n": v["hold_required_n"],
            "log": str(csv_path),
        }
    lines.append(
        f"ok: the stop lies after 80 % of the physical CP and before fracture, and the object did not fracture; "
        f"logs (CSV + JSON) and plots (pressure with SP and CP, the fit errors and ΔRMSE) in {out}/"
    )
    terms = ["p0", "SP", "CP", "ΔRMSE", "worst class margin", "hold estimate", "safety factor", "physical CP"]
    return DemoResult(lines=lines, data=data, ok=ok, terms=terms)
