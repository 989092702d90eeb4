"""Simulated gripper, FragileGrasp controller and ``graspopt run``."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import graspopt
from graspopt.cli import main
from graspopt.errors import InvalidInput
from graspopt.execution.controllers.fragile import (
    FragileGrasp,
    FragileGraspParams,
    FragileState,
    simulate_fragile_grasp,
)
from graspopt.execution.driver import Driver
from graspopt.execution.plants import LinearContactPlant
from graspopt.execution.sim import ActuatorModel, FragileObjectPlant, SensorModel, SimulatedGripper
from graspopt.mechanics.fragile.block import plant_model
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS as OBJECTS

from .test_objects import ROOT


def test_sim_is_a_driver_and_runs_other_plants():
    drv = SimulatedGripper(LinearContactPlant(), sensor=SensorModel(noise=0.0, quantum=0.0, delay=0.0))
    assert isinstance(drv, Driver)
    drv.command_velocity(5e-3)
    for _ in range(2000):
        s = drv.read()
    # 2 s at 5 mm/s less the 0.5 m/s^2 ramp: v^2 / 2a = 25 um, less half a step (v dt / 2) of the explicit update
    assert s.position[0] == pytest.approx(10e-3 - 25e-6 + 2.5e-6, abs=1e-6)
    assert s.pressure == pytest.approx(3e3 + 4e5 * (s.position[0] - 5e-3), abs=1.0)


def test_sensor_model_noise_offset_quantum_rate():
    plant = FragileObjectPlant(OBJECTS["gelatin"], gap=10e-3)
    drv = SimulatedGripper(plant, sensor=SensorModel(noise=4.0, offset=50.0, quantum=2.0, sample_rate=250.0), seed=1)
    ps = np.array([drv.read().pressure for _ in range(4000)])
    assert drv.period == 1 / 250.0
    assert np.all(np.mod(ps, 2.0) == 0)  # quantised to 2 Pa
    assert ps.mean() == pytest.approx(3e3 + 50.0, abs=0.3)  # 4 Pa / sqrt(4000) = 0.06 Pa std of the mean
    assert ps.std() == pytest.approx(np.sqrt(4.0**2 + 2.0**2 / 12), rel=0.05)


def test_sensor_delay():
    mk = lambda d: SimulatedGripper(  # noqa: E731
        LinearContactPlant(contact_stroke=0.0), sensor=SensorModel(noise=0, quantum=0, delay=d), seed=0
    )
    a, b = mk(0.0), mk(0.01)
    for d in (a, b):
        d.command_velocity(5e-3)
    pa = [a.read().pressure for _ in range(200)]
    pb = [b.read().pressure for _ in range(200)]
    assert pb[150] == pytest.approx(pa[140], rel=1e-12)  # 10 samples of delay at 1 kHz


def test_stop_decelerates_within_accel_limit():
    drv = SimulatedGripper(LinearContactPlant(), actuator=ActuatorModel(accel=0.5))
    drv.command_velocity(2e-3)
    for _ in range(100):
        drv.read()
    x0 = drv.u.position
    drv.stop()
    for _ in range(100):
        drv.read()
    assert drv.u.velocity == 0.0
    assert drv.u.position - x0 == pytest.approx((2e-3) ** 2 / (2 * 0.5), abs=2e-6)  # v^2 / 2a = 4 um


def test_controller_grasps_at_cp():
    prob = graspopt.load_problem(ROOT / "problems" / "sushi_rice.toml")
    plan = graspopt.plan(prob)
    res, truth, rec = simulate_fragile_grasp(prob, plan, seed=2, record=True)
    assert res.ok and not truth["fractured"]
    assert [e["name"] for e in res.events] == ["sp", "cp", "done"]
    assert res.sp_index < res.cp_index < res.samples == len(rec)
    # the plan's window: from 0.8 x the physical CP (the slope test may stop just before it) to fracture
    assert 0.8 * truth["cp_distance_m"] <= truth["stop_distance_m"] < truth["fracture_distance_m"]
    # the hold: pressure and position constant after the fingers came to rest (within the noise)
    log = rec.to_log()
    hold = log.t > res.cp_time + 0.1
    assert np.ptp(log.position[hold]) == 0.0
    # resistible force at the stop: 2 A min(mu q, tau_s) (Coulomb capped by the shear strength), from the
    # quasi-static model at the stop distance (the plant tabulates it on a 5 um grid)
    o = prob.object.to_object()
    st = plant_model(o, plan_ft(plan), law=plan.details["contact_law"]).state(truth["stop_distance_m"])
    expect = 2 * float(st.area) * min(o.friction * float(st.stress), o.shear_strength)
    assert truth["resistible_force_n"] == pytest.approx(expect, rel=1e-3)
    assert res.hold_estimate <= truth["resistible_force_n"] * (1 + 1e-9)


def plan_ft(plan):
    from graspopt.mechanics.fluid_fingertip import FluidFingertip

    return FluidFingertip(p0=plan.si["fluid_p0"])


def test_controller_no_cp_before_stroke_limit():
    plant = FragileObjectPlant(OBJECTS["gelatin"], gap=10e-3)
    drv = SimulatedGripper(plant, seed=0)
    limit = 11e-3  # 1 mm past contact (the gap): an eighth of the gelatin's CP push, no CP can be found before it
    ctrl = FragileGrasp(drv, FragileGraspParams(stroke_limit=limit))
    res = ctrl.run()
    assert (
        ctrl.state is FragileState.STOPPED
        and res.outcome == "stopped"
        and res.stop_reason == "no_cp"
        and res.detail == "stroke_limit"
    )
    assert res.stop_position == pytest.approx(limit, abs=5e-6)


class Dropping:
    """A driver that stops delivering samples (watchdog)."""

    period = 1e-3

    def __init__(self):
        self.stopped = False

    def read(self):
        return None

    def command_velocity(self, v):
        pass

    def command_position(self, p, v):
        pass

    def stop(self):
        self.stopped = True

    def set_fluid_pressure(self, p):
        pass

    def set_vacuum(self, on, level=None):
        pass

    def close(self):
        pass


def test_controller_watchdog():
    d = Dropping()
    res = FragileGrasp(d, FragileGraspParams(max_missing=5)).run()
    assert res.outcome == "stopped" and res.stop_reason == "watchdog" and d.stopped


def test_run_cli_json(capsys):
    assert main(["run", str(ROOT / "problems" / "sushi_rice.toml"), "--driver", "sim", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "stopped_at_mm",
        "cp_time_s",
        "pressure_kpa",
        "fractured",
        "resistible_force_n",
        "true_cp_mm",
        "true_fracture_mm",
        "stop_mm",
        "physical_cp_mm",
        "outcome",
    ):
        assert key in out
    assert out["fractured"] is False and out["outcome"] == "grasped"
    # the physical CP is the mechanics' output: on the block law the soft knee of the intact curve over the CP
    # strokes (validation.fe.fit.soft_knee: a direct solve per candidate knee), moved to its most nearly linear
    # point by the depth of the curvature's valley (this rice piece's curve has no linear section)
    from graspopt.mechanics.fragile.block import cp_of, most_linear_of
    from graspopt.validation.fe.fit import soft_knee

    prob = graspopt.load_problem(ROOT / "problems" / "sushi_rice.toml")
    plan = graspopt.plan(prob)
    m = plant_model(prob.object.to_object(), plan_ft(plan), law=plan.details["contact_law"])
    s = m.cp_strokes()
    p = m.intact_state(s).pressure
    ref = cp_of(soft_knee(s, p, n_grid=400), *most_linear_of(s, p))
    assert out["physical_cp_mm"] == pytest.approx(ref * 1e3, abs=1e-6)
    assert 0.8 * out["physical_cp_mm"] <= out["stop_mm"] < out["true_fracture_mm"]
    assert math.isfinite(out["resistible_force_n"]) and out["resistible_force_n"] > 0


def test_run_cli_rejects_other_tasks(tmp_path, capsys):
    f = tmp_path / "p.toml"
    f.write_text(
        '[gripper]\nkind = "fluid-gripper"\n[object]\nkind = "fragile"\nlength_mm = 40\nwidth_mm = 40\n'
        "height_mm = 40\nfriction = 0.8\nmass_g = 10\n[object.physics]\nyoungs_modulus_kpa = 20\nfracture_stress_kpa = 50\n"
        'fracture_strain = 1.5\nshear_strength_kpa = 3\n[task]\nkind = "fragile-grasp"\n'
    )
    assert main(["run", str(f)]) == 2
    err = capsys.readouterr().err
    assert "[object.physics] fracture_strain" in err and "1.5" in err


def test_sim_validation():
    with pytest.raises(InvalidInput, match="sample_rate"):
        SensorModel(sample_rate=0.0)
    with pytest.raises(InvalidInput, match="noise"):
        SensorModel(noise=-1.0)
    with pytest.raises(InvalidInput, match="gap"):
        FragileObjectPlant(OBJECTS["gelatin"], gap=-1.0)
