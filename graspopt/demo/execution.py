"""Demo step: one grasp of each kind in closed loop on the simulated gripper, as ``graspopt run`` does it.

Fragile object (a sushi rice piece, risk 5 % accepted: SP → CP → stop → hold, paper 1; the five foods' classes are refused by their plans), PET sheet (the Fig. 16 stiffness schedule, paper 2)
and the STU hand with a soccer ball (close → vacuum → seal → lift, paper 3): plan → controller → safety layer →
:class:`~graspopt.execution.sim.SimulatedGripper`, each run logged (CSV + JSON sidecar) under
``out_dir/execution``. Then one fault per kind (a stalled actuator, NaN readings, a seal leak) to show the
safe stop and its reason.
"""

from __future__ import annotations

import re
from pathlib import Path

from graspopt.demo import DemoResult
from graspopt.execution.tasks.sheet import SHEET_START_GAP

NAME = "execution"
TITLE = "Execution: one grasp of each kind on the simulated gripper (plan, then controller, safety layer, driver)"
ORDER = 90

RUNS = (("sushi_rice", None), ("pet_sheet", None), ("stu_soccer_ball", None))
FAULTS = (
    ("sushi_rice", "stall", 3.0, "stall"),
    ("pet_sheet", "nan", 5.0, "invalid_sample"),
    ("stu_soccer_ball", "leak", 1.8, "seal_loss"),
)

#: how the page names each injected fault
FAULT_LABEL = {"stall": "stall", "nan": "NaN readings", "leak": "leak"}


def _problems_dir() -> Path:
    return Path(__file__).resolve().parents[2] / "problems"


def _fragile(r: dict) -> str:
    x = r["stopped_at_mm"]
    if x is None:
        where = "the fingers' position is unknown"
    elif x < 0:
        where = f"stopped {-x:.2f} mm before reaching the object (no contact)"
    elif r["cp_index"] is None:
        where = f"stopped {x:.2f} mm past contact, before any CP"
    else:
        where = f"stopped at the detected CP, {x:.2f} mm past contact"
    hold = r.get("hold_estimate_n")
    out = f"{where}; fingertip pressure {r['pressure_kpa']:.2f} kPa"
    if hold is not None:
        out += f", hold estimate {hold:.2f} N against a weight of {r['weight_n']:.2f} N"
    return (
        out + f" (simulator truth: physical CP {r['physical_cp_mm']:.1f} mm, fracture at {r['true_fracture_mm']:.1f} "
        f"mm past contact, " + ("fractured)" if r["fractured"] else "not fractured)")
    )


def _sheet(r: dict) -> str:
    sched = (
        f"p0 schedule {r['soft_pressure_kpa']:.0f} -> {r['stiff_pressure_kpa']:.0f} -> {r['soft_pressure_kpa']:.0f} kPa "
        "(soft to touch and buckle, stiff to lift and place, soft to release)"
    )
    peak = f"highest fingertip pressure measured {r['max_pressure_kpa']:.1f} kPa"
    if r["buckle_stroke_mm"] is None:
        phase = [p for p in r["phases"] if p != "stopped"]
        return (
            f"stopped before buckling (in the {phase[-1] if phase else 'first'} phase), so the planned {sched} "
            f"was not run; {peak}"
        )
    gap = SHEET_START_GAP * 1e3
    d_dsp = 2.0 * (r["buckle_stroke_mm"] - gap)
    return (
        f"contact detected at a finger stroke of {r['contact_stroke_mm']:.2f} mm (the edges start {gap:.1f} mm "
        f"away), buckling at {r['buckle_stroke_mm']:.2f} mm: δ_dsp {d_dsp:.1f} mm from the edges; {sched}; {peak}"
    )


def _suction(r: dict) -> str:
    v, level = r["planned_vacuum_kpa"], r["vacuum_level_kpa"]
    if r["outcome"] == "stopped":
        return (
            f"highest vacuum measured {r['vacuum_reached_kpa']:.1f} kPa, then it fell below the plan's least vacuum "
            f"{v:.1f} kPa while holding; the valve stays open (simulator truth: "
            + ("still held)" if r.get("held") and not r.get("dropped") else "dropped)")
        )
    out = (
        f"vacuum set to {level:.1f} kPa = {level / v:.2f} x the plan's least vacuum {v:.1f} kPa (a margin on the "
        f"vacuum, on top of the safety factor on the force in the plan; capped at the pump's 80 kPa), so the lift waits for a measured {r['seal_threshold_kpa']:.1f} kPa, well above the plan, "
        f"whatever the sensor's error; highest vacuum measured {r['vacuum_reached_kpa']:.1f} kPa"
    )
    if r["seal_time_s"] is not None:
        out += f", lift {r['seal_time_s']:.3f} s after the valve opened"
    loss = r.get("loss_threshold_kpa")
    if loss is not None:
        out += f"; below {loss:.1f} kPa while holding the plan no longer holds: a seal loss"
    return out


def _message(r: dict) -> str:
    """The stop's message without its repeated reason, a sensor range in Pa written in kPa."""
    m = (r.get("message") or "").removeprefix(f"{r['stop_reason']}: ")

    def kpa(g: re.Match) -> str:
        return f"({float(g[1]) / 1e3:g} to {float(g[2]) / 1e3:g} kPa)"

    m = re.sub(r"\((-?[\d.]+), (-?[\d.]+)\)", kpa, m).replace("nan Pa", "NaN (not a number)")
    return m


def _line(r: dict) -> str:
    detail = {"fragile": _fragile, "sheet": _sheet, "suction": _suction}[r["kind"]](r)
    what = {"fragile": "fragile object, fluid gripper", "sheet": "sheet, fluid gripper", "suction": "STU hand"}
    out = r["outcome"] + (f" [{r['stop_reason']}: {_message(r)}]" if r["stop_reason"] else "")
    return f"{r['problem']} ({what[r['kind']]}): {out} - {detail}"


def run(out_dir: Path) -> DemoResult:
    import graspopt
    from graspopt.execution.runner import run_grasp

    out = Path(out_dir) / "execution"
    out.mkdir(parents=True, exist_ok=True)
    lines, data, ok = [], {}, True
    plans = {}
    for name, _ in RUNS:
        prob = graspopt.load_problem(_problems_dir() / f"{name}.toml")
        plans[name] = (prob, graspopt.plan(prob))
        o = run_grasp(prob, plans[name][1], "sim", seed=0, log_path=out / f"{name}.csv")
        r = o.report
        good = r["outcome"] in ("grasped", "placed") and not r["fractured"]
        ok &= good
        lines.append(_line(r) + ("" if good else "  FAILED"))
        data[name] = r
    lines.append("the same three with a fault injected between the safety layer and the gripper:")
    for name, fault, onset, reason in FAULTS:
        prob, plan = plans[name]
        o = run_grasp(prob, plan, "sim", seed=0, fault=fault, fault_onset=onset, log_path=out / f"{name}-{fault}.csv")
        r = o.report
        good = r["outcome"] == "stopped" and r["stop_reason"] == reason and not r["fractured"]
        ok &= good
        lines.append(
            f"  {FAULT_LABEL.get(fault, fault)} from {onset:.1f} s after the start: "
            + _line(r)
            + ("" if good else "  FAILED")
        )
        data[f"{name}-{fault}"] = r
    lines.append(f"logs in {out}/ (replay a fragile one: graspopt detect {out / 'sushi_rice.csv'})")
    terms = ["outcome", "CP", "hold estimate", "physical CP", "δ_dsp", "p0", "vacuum", "fault"]
    return DemoResult(lines=lines, data=data, ok=ok, terms=terms)
