"""One cup lip for the planner's closing and the MuJoCo scene (:mod:`graspopt.mechanics.stu.lip`, issue 23 point 3).

Expected values: the closed form of the lip's reach (the vacuum's pull on the cup's area against the lip's normal
spring, ``P S / k_n``) from the gripper's own numbers, and the MuJoCo scene's reach for the plan (the harness's
second path to the same number), never the planner's output.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

import graspopt
from graspopt.mechanics.stu.lip import CupLip, lip_reach
from tests._stu import complete_model

ROOT = Path(__file__).resolve().parents[1]


def test_reach_is_the_vacuum_pull_over_the_lip_stiffness():
    # 80 kPa on a 5 mm cup (78.54 mm²) against 10 N/mm: 6.283 N / 10 N/mm = 0.6283 mm
    prob = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    grip = prob.gripper
    expected = 80e3 * math.pi * 0.005**2 / 1.0e4
    assert grip.lip_reach is None
    assert lip_reach(grip, 80e3) == pytest.approx(expected, rel=1e-12)
    assert CupLip.from_spec(grip).k_t == pytest.approx(1.0e4 / 3.0, rel=1e-12)
    fixed = replace(grip, lip_reach=0.5e-3)  # the named override: the reach does not follow the vacuum
    assert lip_reach(fixed, 30e3) == pytest.approx(0.5e-3, rel=1e-12)


def test_planner_and_scene_close_with_the_same_lip():
    """The pen's plan (vacuum chosen, 30.6 kPa): its closing's reach is P S / k_n at the pump's 80 kPa (the valve
    open while the hand closes: 0.6283 mm), and the MuJoCo scene built from the plan seals across the same gap."""
    pytest.importorskip("mujoco")
    from graspopt.validation.mujoco.stu import hand_state_from_plan
    from graspopt.validation.mujoco.stu_scene import lip_reach as scene_reach

    prob = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")
    assert prob.task.vacuum is None
    plan = graspopt.plan(prob)
    closed = 80e3 * math.pi * 0.005**2 / 1.0e4
    formation = plan.details["formation"]
    assert formation["closing_vacuum_kpa"] == pytest.approx(80.0, rel=1e-12)
    assert formation["lip_reach_mm"] * 1e-3 == pytest.approx(closed, rel=1e-9)
    state = hand_state_from_plan(prob, plan)
    state = replace(state, extra={**state.extra, "start": "open"})
    assert float(plan.si["vacuum_pa"]) < 60e3  # the hold's vacuum is not the closing's
    assert scene_reach(state) == pytest.approx(closed, rel=1e-9)


@pytest.mark.parametrize("name", ["soccer_ball", "melon"])
def test_shipped_files_plan_with_the_lips_stuck(name):
    """The complete model (the lips stuck, the skin's friction) plans the shipped soccer ball and melon at their
    1.5 x 2 N. With the skin frictionless the stuck lips' shear refused both (measured: F2 2.40 N at 80 kPa, +-y
    1.71 N), and MuJoCo, whose skin has friction, first slipped at 2.13 / 2.52 x those certificates."""
    prob = complete_model(graspopt.load_problem(ROOT / "problems" / f"stu_{name}.toml"))
    plan = graspopt.plan(prob)
    assert plan.values["resistible_force_n"] >= prob.task.safety_factor * prob.task.required_force * (1 - 1e-6)
