"""``graspopt run`` for every problem kind: simulated gripper, Modbus against the pymodbus emulator on 127.0.0.1
and the STU vacuum board against the MCU emulator on a pty (real peers, nothing of pymodbus or pyserial
mocked), exit codes, logs and their replay through ``graspopt detect``."""

from __future__ import annotations

import json

import pytest

import graspopt
from graspopt.cli import main
from graspopt.io.logs import read_log

from .test_objects import ROOT

P = ROOT / "problems"
COMMON = ("outcome", "stop_reason", "cp_time_s", "max_pressure_kpa", "fractured", "log")


def run_json(capsys, *argv: str) -> tuple[int, dict]:
    code = main(["run", *argv, "--json"])
    out = capsys.readouterr().out
    return code, json.loads(out)


def test_run_fragile_sim_keeps_issue3_fields_and_replays(tmp_path, capsys):
    log = tmp_path / "chip.csv"
    code, r = run_json(capsys, str(P / "sushi_rice.toml"), "--seed", "3", "--log", str(log))
    assert code == 0 and r["outcome"] == "grasped" and r["stop_reason"] is None
    for key in (*COMMON, "stopped_at_mm", "pressure_kpa", "resistible_force_n", "true_cp_mm", "true_fracture_mm"):
        assert key in r
    assert r["fractured"] is False and 0.8 * r["true_cp_mm"] <= r["stopped_at_mm"] < r["true_fracture_mm"]
    # the pressure at the stop never exceeds the maximum seen, which stays under the fracture guard
    assert r["pressure_kpa"] <= r["max_pressure_kpa"] < r["pressure_limit_kpa"]
    # replay: graspopt detect on the run's log finds the same SP and CP rows, bit for bit
    assert main(["detect", str(log), "--json"]) == 0
    det = json.loads(capsys.readouterr().out)
    assert (det["sp_index"], det["cp_index"]) == (r["sp_index"], r["cp_index"])
    assert det["cp_time_s"] == r["cp_time_s"]
    side = json.loads(log.with_suffix(".json").read_text())
    names = [e["name"] for e in side["events"]]
    assert names == ["sp", "cp", "done"] and side["outcome"]["outcome"] == "grasped" and "plan" in side
    assert len(read_log(log)) == r["samples"]


def test_run_sheet_sim_places_the_sheet(tmp_path, capsys):
    log = tmp_path / "sheet.csv"
    code, r = run_json(capsys, str(P / "pet_sheet.toml"), "--log", str(log))
    assert code == 0 and r["outcome"] == "placed" and r["placed"] and not r["dropped"]
    assert r["phases"] == ["approach", "buckle", "bend", "stiffen", "transfer", "place", "soften", "release", "done"]
    for key in COMMON:
        assert key in r
    # buckling found within 0.2 mm of the plant's (5 ms sensor delay + the 50-sample plateau window at 2 mm/s)
    assert r["buckle_stroke_mm"] == pytest.approx(r["true_buckle_stroke_mm"], abs=0.2)
    # the plan's p0 schedule: 3 kPa soft, the plan's stiff p0 for the transfer (pet_sheet: 20 kPa)
    assert (r["soft_pressure_kpa"], round(r["stiff_pressure_kpa"], 6)) == (3.0, 20.0)
    side = json.loads(log.with_suffix(".json").read_text())
    phases = [e["phase"] for e in side["events"] if e["name"] == "phase"]
    assert phases == r["phases"]
    lg = read_log(log)
    assert len(lg) == r["samples"] and lg.vacuum is None  # no vacuum sensor on the fluid gripper


def test_run_stu_sim_holds(tmp_path, capsys):
    log = tmp_path / "ball.csv"
    code, r = run_json(capsys, str(P / "stu_soccer_ball.toml"), "--log", str(log))
    assert code == 0 and r["outcome"] == "grasped" and r["held"] and not r["dropped"]
    assert r["max_pressure_kpa"] is None  # the STU hand has no fluid sensor
    # regulated at 1.5 x the plan's least vacuum but at most the pump's 80 kPa, sealed at 95 % of that level
    assert r["vacuum_level_kpa"] == pytest.approx(min(1.5 * r["planned_vacuum_kpa"], 80.0), rel=1e-12)
    assert r["vacuum_reached_kpa"] >= 0.95 * r["vacuum_level_kpa"]
    # first-order build-up (tau 0.15 s) to 95 %: 3 tau = 0.449 s, within a period or two
    assert r["seal_time_s"] == pytest.approx(0.15 * 3.0, abs=3e-3)
    lg = read_log(log, require_pressure=False)
    assert lg.vacuum is not None and len(lg) == r["samples"]


def test_run_stopped_exits_1_with_the_reason(tmp_path, capsys):
    code = main(["run", str(P / "sushi_rice.toml"), "--fault", "timeout", "--log", str(tmp_path / "t.csv")])
    assert code == 1
    cap = capsys.readouterr()
    assert "stopped" in cap.out and "timeout" in cap.err
    side = json.loads((tmp_path / "t.json").read_text())
    assert side["events"][-1]["name"] == "stop" and side["events"][-1]["reason"] == "timeout"
    assert side["outcome"]["stop_reason"] == "timeout"  # the log is kept on a stop


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--driver", "modbus:/nohost"], "--driver"),
        (["--driver", "tcp://127.0.0.1:5020"], "expected sim, modbus://HOST:PORT or serial://DEVICE"),
        (["--fault", "gremlin"], "--fault 'gremlin'"),
        (["--driver", "serial:///dev/null"], "serial:// is the STU hand's vacuum board"),
    ],
)
def test_run_bad_input_exits_2(capsys, argv, needle):
    assert main(["run", str(P / "sushi_rice.toml"), *argv]) == 2
    assert needle in capsys.readouterr().err


def test_sheet_run_over_modbus_passes_the_sensor_range_check(capsys):
    """The sheet grasp's expected peak pressure (soft buckling, stiff hold) is inside the AP-12S's +-100 kPa, so
    a Modbus sheet run is not refused: it gets as far as connecting (nothing listens on port 9: a driver error)."""
    rc = main(["run", str(P / "pet_sheet.toml"), "--driver", "modbus://127.0.0.1:9"])
    err = capsys.readouterr().err
    assert "beyond the Modbus pressure input's range" not in err
    assert rc != 0 and "127.0.0.1:9" in err


def test_run_unreadable_problem_exits_2(tmp_path, capsys):
    assert main(["run", str(tmp_path / "missing.toml")]) == 2
    assert "missing.toml" in capsys.readouterr().err


def test_default_log_path(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(tmp_path / "runs"))
    code, r = run_json(capsys, str(P / "stu_soccer_ball.toml"))
    assert code == 0 and r["log"].startswith(str(tmp_path / "runs" / "stu_soccer_ball-"))
    assert len(read_log(r["log"], require_pressure=False)) == r["samples"]


def test_run_fragile_over_modbus_against_the_emulator(tmp_path, capsys):
    """A fragile grasp with the fingers on the emulated AZ drives and the pressure from the emulated I/O module,
    whose plant is the sushi rice piece on the plan's block law; the emulator runs 1.5x faster than real time, the driver samples on the
    device clock (io_rate) every 2 ms of wall time, i.e. ~330 Hz of emulated time (the detector holds from
    100 Hz, issue 3, so a host three times as slow still samples fast enough: at 2.5x a loaded 2-core host once
    ran past the CP without detecting it)."""
    pytest.importorskip("pymodbus")
    from graspopt.execution.modbus_emulator import ModbusEmulator
    from graspopt.execution.sim import FragileObjectPlant
    from graspopt.planning.fragile.robust import PLAN_LAW

    prob = tmp_path / "rice.toml"
    prob.write_text((P / "sushi_rice.toml").read_text() + "start_gap_mm = 3.0\n")
    obj = graspopt.load_problem(P / "sushi_rice.toml").object.to_object()
    plant = FragileObjectPlant(obj, gap=3e-3, law=PLAN_LAW)
    log = tmp_path / "modbus.csv"
    with ModbusEmulator(plant, time_scale=1.5, fluid_p0=0.0) as emu:
        # (a 2 s request timeout: on a loaded host the emulator's thread may answer late; this test is about the
        # grasp, the timeouts have their own tests)
        url = f"{emu.url}?period=0.002&io_rate=1000&timeout=2"
        code, r = run_json(capsys, str(prob), "--driver", url, "--log", str(log))
        truth = plant.truth()
    assert code == 0 and r["outcome"] == "grasped", r
    assert r["cp_index"] is not None and r["true_cp_mm"] is None  # no ground truth over the bus
    assert not truth["fractured"]
    # the stop (where the fingers came to rest) lies between 80 % of the true CP and the fracture
    x = r["stopped_at_mm"]
    assert x == pytest.approx(r["stop_stroke_mm"] - 3.0, abs=1e-9)  # past contact at the task's 3 mm gap
    assert 0.8 * truth["cp_distance_m"] * 1e3 <= x < truth["fracture_distance_m"] * 1e3
    # the pump set point went over the bus (HR 0, 3 Pa per count)
    assert emu.snapshot()["fluid_p0"] == pytest.approx(r["fluid_pressure_kpa"] * 1e3, abs=3.1)
    assert main(["detect", str(log), "--json"]) == 0
    det = json.loads(capsys.readouterr().out)
    assert (det["sp_index"], det["cp_index"]) == (r["sp_index"], r["cp_index"])


def test_run_stu_over_serial_against_the_mcu_emulator(tmp_path, capsys):
    """The STU vacuum from the MCU emulator on a pty (simulated fingers, paced to the emulator's clock)."""
    pytest.importorskip("serial")
    from graspopt.execution.serial_emulator import VacuumMcuEmulator

    log = tmp_path / "serial.csv"
    # real time: the plan's vacuum (x 1.5, about 79 kPa with full equilibrium) builds at up to 0.53 MPa/s;
    # a 2x or 4x emulator clock pushes the rise between samples past the safety layer's 2 MPa/s spike limit
    with VacuumMcuEmulator(time_scale=1.0) as mcu:
        url = f"serial://{mcu.port}?time_scale=1"
        code, r = run_json(capsys, str(P / "stu_soccer_ball.toml"), "--driver", url, "--log", str(log))
    assert code == 0 and r["outcome"] == "grasped", r
    assert r["phases"] == ["close", "vacuum", "lift", "done"]
    # the board's vacuum (10 Pa resolution) reached the seal threshold, 95 % of the regulated level
    assert r["vacuum_reached_kpa"] >= r["seal_threshold_kpa"] - 0.01
    lg = read_log(log, require_pressure=False)
    assert lg.vacuum is not None and float(lg.vacuum.max()) / 1e3 == pytest.approx(r["vacuum_reached_kpa"], abs=1e-9)


def test_log_kept_when_the_driver_fails(tmp_path, capsys):
    """No device on the port: exit 1 (the task could not be done), and the log's sidecar says why."""
    pytest.importorskip("pymodbus")
    import socket

    with socket.socket() as s:  # a port with nobody listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log = tmp_path / "dead.csv"
    code = main(["run", str(P / "sushi_rice.toml"), "--driver", f"modbus://127.0.0.1:{port}", "--log", str(log)])
    assert code == 1
    assert "cannot connect" in capsys.readouterr().err
    side = json.loads(log.with_suffix(".json").read_text())
    assert side["outcome"]["outcome"] == "stopped" and "cannot connect" in side["outcome"]["error"]
    assert log.read_text().startswith("t_s")  # the (empty) sample table is there too
