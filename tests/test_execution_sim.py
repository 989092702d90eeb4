"""The one simulated driver (SimulatedGripper: full sensor model and the ideal configuration), the plants on
the shared mechanics (sheet vs mechanics.sheet_grasp, suction pull vs mechanics.stu), and the plan → controller
mappings."""

from __future__ import annotations

import math

import pytest

import graspopt
from graspopt.errors import InvalidInput
from graspopt.execution.controllers.sheet import sheet_params_from_plan
from graspopt.execution.controllers.suction import suction_params_from_plan, suction_pull_capacity
from graspopt.execution.plants import SheetParams, SheetPlant, SuctionCupParams, SuctionCupPlant
from graspopt.execution.runner import grasp_setup, kind_of
from graspopt.execution.sim import SensorModel, SimulatedGripper
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.sheet.grasp import FluidSheetFingertip, grasp_state
from graspopt.mechanics.stu import geometry as stu

from .test_objects import ROOT


def test_nan_channel_passes_the_full_sensor_model():
    """A plant without a fluid sensor (the STU cups) under noise, offset, quantisation and delay: the pressure
    stays NaN (it used to crash in round(nan)), the vacuum is read."""
    drv = SimulatedGripper(SuctionCupPlant(), sensor=SensorModel(noise=2.0, offset=5.0, quantum=1.0, delay=5e-3))
    drv.set_vacuum(True, 60e3)
    samples = [drv.read() for _ in range(200)]
    assert all(math.isnan(s.pressure) for s in samples)
    assert all(s.vacuum >= 0.0 and math.isfinite(s.vacuum) for s in samples)


def test_ideal_configuration_is_exact():
    """Ideal sensors and instant actuators: after n periods at v the stroke is n·v·dt (float rounding only),
    the pressure is the plant's, and a position target is reached and then held."""
    plant = SheetPlant()
    drv = SimulatedGripper.ideal(plant, period=1e-3, fluid_p0=3e3, pump_tau=0.0)
    drv.command_velocity(2e-3)
    for _ in range(1000):
        s = drv.read()
    assert s.position[0] == pytest.approx(2e-3, abs=1e-15)
    assert s.pressure == 3e3  # not touching yet (contact at 5 mm)
    drv.command_position(4e-3, 5e-3)
    for _ in range(1000):
        s = drv.read()
    assert s.position == (4e-3, 4e-3)  # arrived and held (the velocity command ends at the target)
    assert s.t == pytest.approx(2.0, abs=1e-12)


@pytest.mark.parametrize("p0", [3e3, 6e3, 20e3])
@pytest.mark.parametrize("stroke_mm", [4.0, 12.0, 20.0, 40.0, 54.0])
def test_sheet_plant_equilibrium_is_grasp_state_eq9(p0, stroke_mm):
    """The plant's tabulated equilibrium against mechanics.sheet_grasp.grasp_state (law eq9, f_dis = 0, the
    same FluidFingertip with the sheet-edge contact, solved by Brent's method): 1e-5 relative in force and
    indentation (linear interpolation on a 2.7 um indentation grid and a 0.15 mm shortening grid)."""
    plant = SheetPlant(SheetParams(dissipation=0.0))
    tip = FluidSheetFingertip(FluidFingertip(p0=p0), plant.p.thickness)
    ref = grasp_state(plant.sheet, tip, stroke_mm * 1e-3, law="eq9")
    f, delta, d = plant.equilibrium(stroke_mm * 1e-3, p0, ref.buckled)
    assert f == pytest.approx(ref.force, rel=1e-5)
    assert d == pytest.approx(ref.indentation, rel=1e-5)
    assert delta == pytest.approx(ref.delta, rel=1e-5, abs=1e-9)


def test_sheet_plant_fluid_pressure_is_the_fingertip_model():
    plant = SheetPlant(SheetParams(dissipation=0.0))
    drv = SimulatedGripper.ideal(plant, fluid_p0=6e3, pump_tau=0.0)
    drv.command_velocity(5e-3)
    for _ in range(3000):
        s = drv.read()
    ref = FluidFingertip(p0=6e3).pressure(plant.d, plant.geometry)
    assert s.pressure == pytest.approx(float(ref), rel=1e-5)


def test_suction_pull_capacity_is_paper3_eq11_with_one_count_of_suction():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    plan = graspopt.plan(prob)
    base, per_pa = suction_pull_capacity(prob, plan)
    angles = plan.details["contact_angles_rad"]
    phi = angles[0 : len(angles) // 2 : 2]
    cup = math.pi * prob.gripper.cup_radius**2
    plant = SuctionCupPlant(SuctionCupParams(pull_base=base, pull_per_pa=per_pa, mass=prob.object.mass))
    mu, fn = prob.object.friction, plan.values["normal_force_n"]
    for v in (0.0, plan.si["vacuum_pa"], 40e3):
        # eq. (11) by hand, the suction counted once: 2 [sum mu (F_N + 2PS) cos phi - sum F_N sin phi]
        ref = 2 * sum(mu * (fn + 2 * v * cup) * math.cos(a) - fn * math.sin(a) for a in phi)
        assert plant.holding_force(v) == pytest.approx(ref, rel=1e-9, abs=1e-9)
        # the printed form adds 4PS sum sin phi (the suction counted twice): the plant never uses it
        printed = stu.f1_max(mu, fn, v, cup, phi)
        assert printed - plant.holding_force(v) == pytest.approx(4 * v * cup * sum(map(math.sin, phi)), abs=1e-9)
    # the plan's consistent F1 at its vacuum is the same closed form
    assert plant.holding_force(plan.si["vacuum_pa"]) == pytest.approx(plan.values["f1_max_consistent_n"], rel=1e-9)


def test_plan_mappings():
    sheet = graspopt.load_problem(ROOT / "problems" / "pet_sheet.toml")
    sp = graspopt.plan(sheet)
    q = sheet_params_from_plan(sp, stroke_max=0.04)
    ph = {p.name: p.values for p in sp.phases}
    assert q.soft_pressure == pytest.approx(ph["contact"]["fluid_pressure_kpa"] * 1e3, rel=1e-12)
    # pet_sheet.toml locks a rigid core in transfer (its phase at the soft p0 the core locked at); the simulated
    # gripper has no core and stands in with the plan's stiff bag pressure
    assert ph["transfer"]["tip"] == "rigid-core"
    assert q.stiff_pressure == pytest.approx(sp.values["fluid_pressure_kpa"] * 1e3, rel=1e-12)
    assert q.target_stroke == pytest.approx(0.5 * ph["transfer"]["stroke_mm"] * 1e-3, rel=1e-12)
    assert q.stroke_max == 0.04
    ball = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    bp = graspopt.plan(ball)
    s = suction_params_from_plan(bp, vacuum_max=80e3)
    v = bp.si["vacuum_pa"]
    # 1.5 x the plan's vacuum, at most the pump's (the soccer plan's 61 kPa x 1.5 is above 80 kPa)
    level = min(1.5 * v, 80e3)
    assert s.vacuum_level == pytest.approx(level, rel=1e-12)
    assert s.seal_threshold == pytest.approx(0.95 * level, rel=1e-12)
    assert s.loss_threshold == pytest.approx(min(v, 0.9 * 0.95 * level), rel=1e-12)
    capped = suction_params_from_plan(bp, vacuum_max=8e3)
    assert capped.vacuum_level == 8e3 and capped.seal_threshold == pytest.approx(7.6e3, rel=1e-6, abs=1e-12)
    # the fragile safety limit comes from the plan (the class), never from the object's physics
    chip = graspopt.load_problem(ROOT / "problems" / "sushi_rice.toml")
    cp = graspopt.plan(chip)
    setup = grasp_setup(chip, cp)
    assert setup.limits.max_pressure == pytest.approx(cp.si["pressure_limit"], rel=1e-12)


def test_unsupported_problem_kind_is_bad_input(tmp_path):
    class P:
        key = ("stu-hand", "sheet-grasp")
        source = tmp_path / "x.toml"
        name = "x"

    with pytest.raises(InvalidInput, match="graspopt run supports"):
        kind_of(P())
