"""Issue 11 campaigns: closed-loop simulated grasps of held-out class members and of the five paper objects.

The planner sees only size, mass, friction and class; each run simulates the member's own physics behind a
varied sensor (noise 0.5-5 Pa, offset +-0.5 kPa, 200 Hz-1 kHz, delay 0-10 ms) and start gap (5-15 mm).
Members are drawn from each food's published class (all kept) with seeds the planner never used (it samples
with seed 0); a food whose class the planner refuses is not run. Figures: 100 % stop before
fracture, >= 95 % stop at >= 0.8 x the physical CP, no "grasped" run whose true resistible force is below
the weight.
"""

from __future__ import annotations

import numpy as np
import pytest

import graspopt
from graspopt.errors import Infeasible
from graspopt.execution.fragile_campaign import member_problems, run_member, summary
from graspopt.execution.sim import SensorModel
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.block import plant_model

from .test_objects import NAMES, ROOT


def _sensor(rng) -> SensorModel:
    return SensorModel(
        noise=rng.uniform(0.5, 5.0),
        offset=rng.uniform(-500.0, 500.0),
        sample_rate=float(np.exp(rng.uniform(np.log(200.0), np.log(1000.0)))),
        delay=rng.uniform(0.0, 0.01),
    )


REFUSALS: dict[str, str] = {}  # food -> the planner's refusal group (filled by campaign())
#: the five paper foods (on the block law all five are refused) and the runnable rice piece (risk_max 0.05)
FILES = (*NAMES, "sushi_rice")


def campaign(paper_seeds: int, members_per_object: int, base: int = 1) -> list[dict]:
    """Runs of each shipped food whose plan exists; a food whose class the planner refuses (exit 1,
    ``class_at_risk``) is recorded in :data:`REFUSALS` and not run (nothing moves)."""
    rows = []
    for k, name in enumerate(FILES):
        prob = graspopt.load_problem(ROOT / "problems" / f"{name}.toml")
        try:
            plan = graspopt.plan(prob)
        except Infeasible as e:
            REFUSALS[name] = e.group
            continue
        rng = np.random.default_rng(base + 1000 * k)
        for seed in range(paper_seeds):
            row = run_member(prob, seed=seed, plan=plan, sensor=_sensor(rng), start_gap=rng.uniform(5e-3, 15e-3))
            rows.append(dict(row, _problem=prob, _plan=plan))
        for i, m in enumerate(member_problems(prob, members_per_object, seed=base + 100 + k)):
            row = run_member(m, seed=i, plan=plan, sensor=_sensor(rng), start_gap=rng.uniform(5e-3, 15e-3))
            rows.append(dict(row, _problem=m, _plan=plan))
    return rows


def _recount(rows: list[dict]) -> dict:
    """The campaign figures recounted by the test from each row, not from :func:`summary`: the physical CP
    and fracture distance come from a fresh plant model of the member on the plan's contact law (its own
    physics, the plan's fluid p0, the gripper's fingertip radius), the weight from m g, the true resistible force at the
    stop from the model's 2 x tangential capacity of the intact state there."""
    n = dict(runs=len(rows), infeasible=0, fractured=0, at_least_0p8_cp=0, grasped=0, grasped_cannot_hold=0)
    for r in rows:
        if r["outcome"] == "infeasible":
            n["infeasible"] += 1
            continue
        pr, plan = r["_problem"], r["_plan"]
        tip = FluidFingertip(radius=pr.gripper.fingertip_radius).with_pressure(plan.si["fluid_p0"])
        model = plant_model(pr.object.to_object(), tip, law=plan.details["contact_law"])
        x_cp, x_f = model.physical_cp(), model.fracture_distance()
        # the row's truth is the plant's table at the pump's p0, which may drift from the plan's p0 by the
        # plant's 0.5 Pa re-tabulation tolerance: 1 % on the distances is far more than that moves them
        assert r["physical_cp_mm"] == pytest.approx(x_cp * 1e3, rel=1e-2)
        stop = r["stop_mm"]
        # fractured: the run's own flag or a stop at / past the recomputed fracture distance
        broke = r["fractured"] or (stop is not None and stop >= x_f * 1e3)
        n["fractured"] += bool(broke)
        n["at_least_0p8_cp"] += stop is not None and stop >= 0.8 * x_cp * 1e3
        if r["outcome"] == "grasped":
            n["grasped"] += 1
            weight = pr.object.mass * 9.80665
            st = model.intact_state(np.array([stop * 1e-3]))
            hold = 0.0 if broke else float(2.0 * model.tangential_capacity(st)[0])
            n["grasped_cannot_hold"] += not hold >= weight
    return n


def check(rows: list[dict]) -> dict:
    s = _recount(rows)
    # the package's summary() must count the same (plumbing: its figures are not what is asserted below)
    pkg = summary(rows)
    assert {k: pkg[k] for k in s} == s, (pkg, s)
    assert s["infeasible"] == 0
    assert s["fractured"] == 0, [r for r in rows if r["fractured"]]
    assert s["at_least_0p8_cp"] >= 0.95 * s["runs"], s
    assert s["grasped_cannot_hold"] == 0
    return s


def test_small_campaign():
    """Each planned food x 3 seeds + its geometry x 3 held-out draws of its published class; the refused
    foods are refused as class_at_risk (the plan's honest outcome), never run."""
    rows = campaign(3, 3)
    s = check(rows)
    planned = {r["_problem"].name for r in rows}
    # refused: the class at risk, or (sushi at 25 g) the hold at the stop below 1.5 m g
    assert planned and len(planned) + len(REFUSALS) == len(FILES)
    assert set(REFUSALS.values()) <= {"class_at_risk", "insufficient_hold"}
    assert s["runs"] == 6 * len(planned) and s["grasped"] == s["runs"]


@pytest.mark.slow
def test_full_campaign():
    """Each planned food x 20 seeds + its geometry x 40 held-out draws of its published class."""
    rows = campaign(20, 40, base=11)
    s = check(rows)
    assert s["runs"] == 60 * len({r["_problem"].name for r in rows})
