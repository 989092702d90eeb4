"""The Modbus driver fails safe against misbehaving servers: raw sockets on 127.0.0.1 (tests/_modbus_raw.py),
and the pymodbus emulator for the FC6 echo. Every transport or protocol error is a DriverError, the safety
layer turns it into a stop (``driver_fault``, or ``timeout`` when the device stays silent), and ``stop()`` /
``close()`` reach every drive when one fails."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from graspopt.errors import DriverError, SafetyStop
from graspopt.execution import modbus as mb
from graspopt.execution.modbus import ModbusConfig, ModbusGripper
from graspopt.execution.safety import SafetyLayer, SafetyLimits, StopReason, is_timeout
from tests._cli import run_cli
from tests._modbus_raw import RawModbusServer

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"
BAD = ["reset", "short", "wrong_fc", "wrong_count", "exception", "silent"]
LIMITS = SafetyLimits(stroke_max=0.04, max_velocity=0.02, max_pressure=50e3, has_pressure=True, has_vacuum=False)


def _grip(port: int) -> ModbusGripper:
    return ModbusGripper(ModbusConfig(port=port, timeout=0.15, period=0.002)).open()


def _stops(srv: RawModbusServer, unit: int) -> int:
    """STOP-on writes (bit 5 of the NET input command) that reached ``unit``."""
    return sum(1 for u, fc, a, v in srv.writes if u == unit and a == mb.REG_INPUT_COMMAND and v[-1] & mb.IN_STOP)


@pytest.mark.parametrize("how", BAD)
@pytest.mark.parametrize("device", ["drive", "io"])
def test_every_bad_reply_is_a_driver_error_and_a_safety_stop(how, device):
    beh = {1: "ok", 2: "ok", 3: "ok"}
    beh[2 if device == "drive" else 3] = how
    with RawModbusServer(beh) as srv:
        g = _grip(srv.port)
        layer = SafetyLayer(g, LIMITS)
        with pytest.raises(SafetyStop) as e:
            for _ in range(3):
                layer.read()
        want = StopReason.TIMEOUT if how == "silent" else StopReason.DRIVER_FAULT
        assert e.value.reason == want
        assert layer.event is not None and layer.event.reason.value == want.value
        # the layer tried to stop: both drives got STOP (the failing one may refuse it)
        assert _stops(srv, 1) >= 1 and _stops(srv, 2) >= 1
        try:
            g.close()
        except DriverError:
            assert device == "drive"  # only a broken drive can refuse the closing STOP


@pytest.mark.parametrize("how", BAD)
def test_bad_replies_to_commands_are_driver_errors(how):
    with RawModbusServer({1: "ok", 2: how, 3: how}) as srv:
        g = _grip(srv.port)
        for cmd in (lambda: g.command_velocity(0.01), lambda: g.set_fluid_pressure(3e3), lambda: g.set_vacuum(True)):
            with pytest.raises(DriverError) as e:
                cmd()
            assert is_timeout(e.value) == (how == "silent")
        with pytest.raises(DriverError):
            g.close()


@pytest.mark.parametrize("dead", [1, 2])
def test_stop_reaches_every_drive_when_one_never_answers(dead):
    """Safety-relevant: the live drive gets STOP whichever of the two is dead; one DriverError names the dead
    one after it was retried."""
    with RawModbusServer({1: "ok", 2: "ok", 3: "ok", dead: "silent"}) as srv:
        g = _grip(srv.port)
        live = 3 - dead
        with pytest.raises(DriverError) as e:
            g.stop()
        msg = str(e.value)
        assert f"unit {dead}" in msg and f"unit {live}" not in msg and "1 of 2 drives" in msg
        assert _stops(srv, live) == 1
        assert _stops(srv, dead) == mb.STOP_ATTEMPTS  # tried, retried
        assert is_timeout(e.value)
        n_live = _stops(srv, live)
        with pytest.raises(DriverError, match=f"unit {dead}"):
            g.close()
        assert _stops(srv, live) == n_live + 1
        assert g._client is None  # disconnected although the STOP failed


def test_stop_names_both_drives_when_both_fail():
    with RawModbusServer({1: "exception", 2: "reset", 3: "ok"}) as srv:
        g = _grip(srv.port)
        with pytest.raises(DriverError, match="2 of 2 drives") as e:
            g.stop()
        assert "unit 1" in str(e.value) and "unit 2" in str(e.value)
        assert not is_timeout(e.value)


def test_emulator_fc6_echoes_the_request():
    """Modbus FC6 replies echo address and value; the AZ trigger then reads back 0."""
    from pymodbus.client import ModbusTcpClient

    from graspopt.execution.modbus_emulator import ModbusEmulator
    from graspopt.execution.plants import LinearContactPlant

    with ModbusEmulator(LinearContactPlant(), time_scale=1.0) as emu:
        c = ModbusTcpClient("127.0.0.1", port=emu.port, timeout=1.0)
        assert c.connect()
        try:
            rr = c.write_register(mb.REG_DD_TRIGGER + 1, 1, device_id=1)
            assert not rr.isError() and rr.registers == [1] and rr.address == mb.REG_DD_TRIGGER + 1
            back = c.read_holding_registers(mb.REG_DD_TRIGGER, count=2, device_id=1)
            assert back.registers == [0, 0]
        finally:
            c.close()


@pytest.mark.parametrize(("beh", "reason"), [({3: "reset"}, "driver_fault"), ({2: "silent"}, "timeout")])
def test_run_over_a_failing_bus_stops_logs_and_says_where(tmp_path, beh, reason):
    with RawModbusServer({1: "ok", 2: "ok", 3: "ok", **beh}) as srv:
        log = tmp_path / "run.csv"
        code, out, err = run_cli(
            [
                "run",
                str(PROBLEMS / "sushi_rice.toml"),
                "--driver",
                f"modbus://127.0.0.1:{srv.port}?timeout=0.15&period=0.002",
                "--log",
                str(log),
                "--json",
            ]
        )
    assert code == 1
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err  # pymodbus prints nothing itself
    rep = json.loads(out)
    assert rep["outcome"] == "stopped" and rep["stop_reason"] == reason
    assert rep["log"] == str(log) and log.exists() and log.with_suffix(".json").exists()
    side = json.loads(log.with_suffix(".json").read_text())
    assert side["outcome"]["stop_reason"] == reason


def test_unreachable_driver_exits_1_with_the_log_path(tmp_path):
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log = tmp_path / "dead.csv"
    code, out, err = run_cli(
        ["run", str(PROBLEMS / "sushi_rice.toml"), "--driver", f"modbus://127.0.0.1:{port}", "--log", str(log)]
    )
    assert code == 1 and "cannot connect" in err and len(err.strip().splitlines()) == 1
    assert str(log) in out and log.exists()
    assert "driver_fault" in log.with_suffix(".json").read_text()


@pytest.mark.parametrize(
    "url",
    [
        "modbus://127.0.0.1:notaport",
        "modbus://127.0.0.1:99999",
        "modbus://h:1?period=-1",
        "modbus://h:1?timeout=nan",
        "modbus://:5",
    ],
)
def test_bad_modbus_urls_exit_2(url):
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--driver", url])
    assert code == 2 and "--driver" in err and len(err.strip().splitlines()) == 1
