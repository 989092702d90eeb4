"""Execution bench: controller + safety tick cost at 1 kHz, simulated-run speed, protocol round trips.

- **tick cost** [µs]: one ``controller.step()`` through a :class:`~graspopt.execution.safety.SafetyLayer`
  over a replay driver that returns recorded samples at O(1) cost, so the figure is the controller and the
  safety checks only (the bare replay read is reported in ``extra``). Baseline: the 1 kHz period (1000 µs);
  ratio = period / tick (the headroom; the issue's target is tick ≤ 100 µs, i.e. ratio ≥ 10; stretch 50 µs).
- **simulated run speed** [× real time]: a complete grasp (plant + :class:`~graspopt.execution.sim.
  SimulatedGripper` with its default sensor model + safety + controller) at 1 kHz, simulated seconds per wall
  second, for the problem files' plans (sushi rice piece: the five foods' classes are refused, PET sheet, STU soccer ball; :mod:`graspopt.execution.runner`
  builds them as ``graspopt run`` does, without the log). Baseline: real time (1×); target ≥ 50×.
- **protocol round trips** [ms per ``read``]: ModbusGripper against the pymodbus emulator on 127.0.0.1 (five
  requests per read) and SerialVacuumBoard against the MCU emulator on a pty (one request), with a negligible
  period so the figure is the I/O. Baseline: the drivers' default periods (10 ms, 5 ms).
"""

from __future__ import annotations

import time

from graspopt.bench import BenchRow, median_time

NAME = "execution"


class _Replay:
    """A Driver that replays recorded samples (O(1) per read) and ignores commands."""

    def __init__(self, samples, period: float) -> None:
        self.samples = samples
        self.n = len(samples)
        self.i = 0
        self.period = period

    def read(self):
        s = self.samples[self.i]
        self.i += 1
        if self.i >= self.n:
            self.i = self.n - 1
        return s

    def command_velocity(self, velocity):
        pass

    def command_position(self, position, velocity):
        pass

    def stop(self):
        pass

    def set_fluid_pressure(self, pressure):
        pass

    def set_vacuum(self, on, level=None):
        pass

    def close(self):
        pass

    def on_phase(self, name):
        pass


def _problems_dir():
    from pathlib import Path

    return Path(__file__).resolve().parents[2] / "problems"


def _setups():
    """kind → (problem, plan): the problem files ``graspopt run`` would run."""
    import graspopt

    out = {}
    for kind, name in (("suction", "stu_soccer_ball"), ("sheet", "pet_sheet"), ("fragile", "sushi_rice")):
        prob = graspopt.load_problem(_problems_dir() / f"{name}.toml")
        out[kind] = (prob, graspopt.plan(prob))
    return out


def _sim_run(problem, plan, record: list | None = None):
    """One grasp on the simulated gripper (default sensor model, 1 kHz) through the safety layer."""
    from graspopt.execution.runner import grasp_setup, make_controller, open_driver
    from graspopt.execution.safety import SafetyLayer

    setup = grasp_setup(problem, plan)
    drv = open_driver("sim", setup, seed=0)
    rec = _Recorder(drv) if record is not None else drv
    ctl = make_controller(setup, SafetyLayer(rec, setup.limits), on_sample=_noop, on_phase=drv.on_phase)
    res = ctl.run()
    if record is not None:
        record.extend(rec.samples)
    return res, drv.t - drv.t0, setup


def _noop(*_a) -> None:
    return None


def _tick_cost(setup, samples, repeat: int) -> tuple[float, float, int]:
    """Controller + safety per tick [s] over a replay of ``samples`` (the controller's own detection included),
    and the bare replay read [s]."""
    from graspopt.execution.runner import make_controller
    from graspopt.execution.safety import SafetyLayer

    n = len(samples)
    counted = []

    def ticks():
        rep = _Replay(samples, 1e-3)
        make_controller(setup, SafetyLayer(rep, setup.limits), on_sample=_noop, on_phase=_noop).run()
        counted.append(min(rep.i + 1, n))

    per_tick = median_time(ticks, repeat=repeat) / max(counted[-1], 1)
    rep = _Replay(samples, 1e-3)

    def bare():
        rep.i = 0
        for _ in range(n):
            rep.read()

    per_read = median_time(bare, repeat=repeat) / n
    return per_tick, per_read, counted[-1]


class _Recorder:
    """Pass-through driver that records the samples it returns."""

    def __init__(self, d) -> None:
        self.d, self.period, self.samples = d, d.period, []

    def read(self):
        s = self.d.read()
        if s is not None:
            self.samples.append(s)
        return s

    def __getattr__(self, name):
        return getattr(self.d, name)


def _modbus_read_ms(n: int) -> float | None:
    try:
        from graspopt.execution.modbus import ModbusConfig, ModbusGripper
        from graspopt.execution.modbus_emulator import ModbusEmulator
    except ImportError:  # pragma: no cover
        return None
    with ModbusEmulator() as emu, ModbusGripper(ModbusConfig(port=emu.port, period=1e-6)) as g:
        g.read()
        t0 = time.perf_counter()
        for _ in range(n):
            g.read()
        return (time.perf_counter() - t0) / n * 1e3


def _serial_read_ms(n: int) -> float | None:
    try:
        from graspopt.execution.serial_board import SerialVacuumBoard
        from graspopt.execution.serial_emulator import VacuumMcuEmulator
    except ImportError:  # pragma: no cover
        return None
    with VacuumMcuEmulator() as mcu, SerialVacuumBoard(mcu.port, period=1e-6) as b:
        b.read_vacuum()
        t0 = time.perf_counter()
        for _ in range(n):
            b.read_vacuum()
        return (time.perf_counter() - t0) / n * 1e3


def run(quick: bool) -> list[BenchRow]:
    repeat = 3 if quick else 7
    rows: list[BenchRow] = []
    label = {"fragile": "fragile (SP/CP detection)", "sheet": "sheet (Fig. 16)", "suction": "suction (STU)"}
    for kind, (prob, plan) in _setups().items():
        rec: list = []
        res, sim_t, setup = _sim_run(prob, plan, rec)
        per_tick, per_read, k = _tick_cost(setup, rec, repeat)
        us = per_tick * 1e6
        rows.append(
            BenchRow(
                NAME,
                f"{label[kind]} controller + safety tick @ 1 kHz",
                us,
                "us",
                baseline_name="1 kHz period",
                baseline_value=1000.0,
                ratio=1000.0 / us,
                target="<= 100 us (stretch 50 us)",
                extra={"ticks": k, "bare_replay_read_us": per_read * 1e6, "outcome": res.outcome},
                key=f"control.tick.{kind}",
            )
        )
        wall = median_time(
            lambda p=prob, q=plan: _sim_run(p, q), repeat=1 if quick else repeat, warmup=0 if quick else 1
        )
        speed = sim_t / wall
        rows.append(
            BenchRow(
                NAME,
                f"{label[kind]} simulated run speed (SimulatedGripper + safety + controller)",
                speed,
                "x real time",
                baseline_name="real time",
                baseline_value=1.0,
                ratio=speed,
                target=">= 50x",
                extra={"simulated_s": sim_t, "wall_s": wall, "periods": round(sim_t / 1e-3), "outcome": res.outcome},
                key=f"execution.sim_speed.{kind}",
            )
        )
    n = 50 if quick else 300
    ms = _modbus_read_ms(n)
    if ms is not None:
        rows.append(
            BenchRow(
                NAME,
                "ModbusGripper.read over loopback TCP (5 requests)",
                ms,
                "ms",
                baseline_name="default period",
                baseline_value=10.0,
                ratio=10.0 / ms,
                extra={"reads": n},
                key="execution.modbus_read",
            )
        )
    ms = _serial_read_ms(n)
    if ms is not None:
        rows.append(
            BenchRow(
                NAME,
                "SerialVacuumBoard read over a pty (1 request)",
                ms,
                "ms",
                baseline_name="default period",
                baseline_value=5.0,
                ratio=5.0 / ms,
                extra={"reads": n},
                key="execution.serial_read",
            )
        )
    return rows
