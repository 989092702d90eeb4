"""Simulated gripper: the :class:`~graspopt.execution.driver.Driver` protocol over a physics plant,
with a realistic sensor (noise, offset, quantisation, delay) and actuators (speed and acceleration limits).

Plants use the interface of :mod:`graspopt.execution.plants` (``reset``, ``step(t, dt, u) -> (pressure,
vacuum)``, ``on_phase``, ``truth``), so the sheet and suction plants there run under this driver too.
:class:`FragileObjectPlant` here wraps :class:`graspopt.mechanics.fragile.objects.FragilePlantModel`.

Clock: virtual. ``read()`` advances the physics by one ``period`` and returns at once (simulated runs are
faster than real time). The first sample is at ``t0 + period`` (``t0`` e.g. 1e4 s "since boot").

Sensor model (:class:`SensorModel`, SI): the pressure the controller sees at step ``k`` is
``quantise(p_true[k - d] + offset + N(0, noise^2))`` with ``d = round(delay / period)`` samples of
transport delay (tube + ADC) and quantisation to ``quantum`` [Pa] (0: none). Defaults: 2 Pa noise, 1 Pa
quantum, 5 ms delay (assumptions of the order of an AP-12S behind a 12-16 bit ADC; the paper does not say).
The position is the actuator's, quantised to ``position_quantum`` (1 um, an encoder).

Actuators: both fingers move symmetrically; commanded velocities are reached with ``accel`` [m/s^2]
(default 0.5 m/s^2: 2 mm/s is reached in 4 ms, stopping from 2 mm/s takes 4 um; ``math.inf``: at once),
limited to ``max_speed`` and the travel ``[0, travel]``. The fluid pump follows its set point with a
first-order lag ``pump_tau``.

Ideal configuration: :meth:`SensorModel.ideal` (no noise, offset, quantisation or delay) with
:meth:`ActuatorModel.ideal` (instant velocity changes) is what the controller, safety and fault tests use
(:meth:`SimulatedGripper.ideal`); it replaces the former ``plants.PlantDriver``. A plant channel without a
sensor (NaN, e.g. the STU hand has no fluid pressure) passes through as NaN: noise, offset and quantisation
apply to finite readings only. The vacuum channel is read ideally.

Pacing: by default the clock is virtual and ``read`` returns at once. ``pace`` [simulated s per wall s]
makes ``read`` sleep to the period scaled by ``1/pace`` (1.0 = real time), for use next to a hardware peer
or an emulator that runs on the wall clock (``serial://``: simulated STU fingers with the real vacuum board).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._units import G0
from graspopt._validate import nonneg, positive
from graspopt.errors import InvalidInput
from graspopt.execution.driver import Sample
from graspopt.execution.plants import Plant, PlantInput
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.objects import FragileObject

__all__ = ["SensorModel", "ActuatorModel", "SimulatedGripper", "FragileObjectPlant"]


@dataclass(frozen=True)
class SensorModel:
    """Pressure/position sensor model (SI): ``noise`` std [Pa], ``offset`` [Pa], ``quantum`` [Pa],
    ``delay`` [s], ``sample_rate`` [Hz] (default 1 kHz), ``position_quantum`` [m]."""

    noise: float = 2.0
    offset: float = 0.0
    quantum: float = 1.0
    delay: float = 5e-3
    sample_rate: float = 1000.0
    position_quantum: float = 1e-6

    def __post_init__(self) -> None:
        for n, u in (("noise", "Pa"), ("quantum", "Pa"), ("delay", "s"), ("position_quantum", "mm")):
            nonneg(getattr(self, n), n, u, owner="SensorModel")
        positive(self.sample_rate, "sample_rate", "Hz", owner="SensorModel")
        if not math.isfinite(self.offset):
            raise InvalidInput(f"SensorModel.offset = {self.offset!r}: expected a finite Pa", key="offset")

    @classmethod
    def ideal(cls, sample_rate: float = 1000.0) -> SensorModel:
        """Ideal sensors at ``sample_rate`` [Hz]: no noise, offset, quantisation or delay."""
        return cls(noise=0.0, offset=0.0, quantum=0.0, delay=0.0, sample_rate=sample_rate, position_quantum=0.0)


@dataclass(frozen=True)
class ActuatorModel:
    """Finger actuators (SI): ``max_speed`` [m/s], ``accel`` [m/s^2], ``travel`` [m], ``pump_tau`` [s]."""

    max_speed: float = 0.02
    accel: float = 0.5
    travel: float = 0.05
    pump_tau: float = 0.05

    def __post_init__(self) -> None:
        for n, u in (("max_speed", "m/s"), ("travel", "mm")):
            positive(getattr(self, n), n, u, owner="ActuatorModel")
        if not self.accel > 0:  # math.inf allowed: instant velocity changes
            raise InvalidInput(f"ActuatorModel.accel = {self.accel!r}: expected > 0 m/s^2 (inf: instant)", key="accel")
        nonneg(self.pump_tau, "pump_tau", "s", owner="ActuatorModel")

    @classmethod
    def ideal(cls, *, max_speed: float = 0.05, travel: float = 0.05, pump_tau: float = 0.05) -> ActuatorModel:
        """Fingers that reach the commanded velocity at once (``accel = inf``)."""
        return cls(max_speed=max_speed, accel=math.inf, travel=travel, pump_tau=pump_tau)


class FragileObjectPlant:
    """A fragile object between the two fluid fingertips (plant interface of :mod:`.plants`).

    The object surface is ``gap`` [m] from each open fingertip; the pushing distance is
    ``x = position - gap``. The quasi-static curve of :class:`FragilePlantModel` is tabulated on a grid of
    ``dx`` [m] (default 5 um, linear interpolation) for the current p0 and rebuilt only when the pump's p0
    moves by more than ``p0_tolerance`` [Pa]. Fracture is irreversible: once the deepest push passed
    ``x_f`` the pressure follows the post-fracture branch. ``law`` names the contact law
    (:data:`graspopt.mechanics.fragile.block.LAWS`: ``"fe-block"``, the FE-built one the planner uses, by default;
    ``"wrap"``, the earlier rigid-bag wrap law, a simplification kept as an option). :meth:`truth` reports the physical CP and the
    fracture point computed by the mechanics (never inputs) and the resistible force at the current push.
    """

    def __init__(
        self,
        obj: FragileObject,
        *,
        gap: float = 10e-3,
        fingertip: FluidFingertip | None = None,
        x_max: float = 0.06,
        dx: float = 5e-6,
        p0_tolerance: float = 0.5,
        law: str = "fe-block",
    ) -> None:
        nonneg(gap, "gap", "mm", owner="FragileObjectPlant")
        positive(dx, "dx", "mm", owner="FragileObjectPlant")
        self.obj = obj
        self.gap = float(gap)
        self.fingertip = fingertip or FluidFingertip()
        self.x_max = float(x_max)
        self.dx = float(dx)
        self.p0_tolerance = float(p0_tolerance)
        self._p0_grid = math.nan
        self._grid: list[float] = []
        self._force: list[float] = []
        from graspopt.mechanics.fragile.block import LAWS

        if law not in LAWS:
            raise InvalidInput(f"FragileObjectPlant: law = {law!r}: expected one of {', '.join(LAWS)}", key="law")
        self._law = LAWS[law]
        self.model = self._law(obj, self.fingertip)
        self.reset()

    def reset(self) -> None:
        self.deepest = -math.inf
        self.fractured = False
        self.fracture_time = math.nan
        self.x = -self.gap
        self.pressure = math.nan

    def _tabulate(self, p0: float) -> None:
        self.model = self._law(self.obj, self.fingertip.with_pressure(max(p0, 0.0)))
        self.x_f = self.model.fracture_distance()
        self.x_cp = self.model.physical_cp()
        self.fracture_mode = self.model.fracture_mode()
        xs = np.arange(0.0, self.x_max + 2 * self.dx, self.dx)
        st = self.model.intact_state(xs)
        self._grid = st.pressure.tolist()
        self._force = st.force.tolist()
        self._hold = (2.0 * self.model.tangential_capacity(st)).tolist()
        self._p_f = (
            float(self.model.intact_state(np.array([self.x_f])).pressure[0]) if math.isfinite(self.x_f) else math.inf
        )
        self._p0_grid = p0
        self._inv_dx = 1.0 / self.dx

    def _lookup(self, table: list[float], x: float) -> float:
        f = x * self._inv_dx
        i = int(f)
        if i >= len(table) - 1:
            return table[-1]
        w = f - i
        return table[i] * (1.0 - w) + table[i + 1] * w

    def pressure_at(self, x: float) -> float:
        """True fluid pressure [Pa] at pushing distance ``x`` [m] in the current fracture state."""
        p0 = self.model.fingertip.p0
        if x <= 0.0:
            return p0
        p = self._lookup(self._grid, x)
        if self.fractured:
            frac = min(max((self.deepest - self.x_f) / 1e-3, 0.0), 1.0)
            post = max(self._p_f * (1.0 - self.obj.post_fracture_drop * frac), p0)
            p = min(p, post)
        return p

    def force_at(self, x: float) -> float:
        """Grip force [N] per finger at ``x`` (intact curve; scaled down with the pressure after fracture)."""
        if x <= 0.0:
            return 0.0
        f = self._lookup(self._force, x)
        if self.fractured:
            p_int = self._lookup(self._grid, x)
            f *= self.pressure_at(x) / p_int if p_int > 0 else 0.0
        return f

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]:
        if abs(u.fluid_p0 - self._p0_grid) > self.p0_tolerance or not self._grid:
            self._tabulate(u.fluid_p0)
        x = u.position - self.gap
        self.x = x
        if x > self.deepest:
            self.deepest = x
            if not self.fractured and x >= self.x_f:
                self.fractured = True
                self.fracture_time = t
        p = self.pressure_at(x)
        self.pressure = p
        return p, math.nan

    def on_phase(self, name: str) -> None:
        return None

    def resistible_force(self, x: float | None = None) -> float:
        """``2 A min(mu q, tau_s)`` [N] at ``x`` (default: the current push; both contacts); 0 once fractured."""
        xx = self.x if x is None else x
        if self.fractured or xx <= 0.0 or not self._grid:
            return 0.0
        return self._lookup(self._hold, xx)

    def truth(self) -> dict[str, Any]:
        if not self._grid:
            self._tabulate(self.fingertip.p0)
        return {
            "object": self.obj.name,
            "gap_m": self.gap,
            "pushing_distance_m": self.x,
            "cp_distance_m": self.x_cp,
            "physical_cp_m": self.x_cp,
            "fracture_distance_m": self.x_f,
            "fracture_mode": self.fracture_mode,
            "fractured": self.fractured,
            "fracture_time_s": self.fracture_time,
            "pressure_pa": self.pressure,
            "force_n": self.force_at(self.x),
            "resistible_force_n": self.resistible_force(),
            "weight_n": self.obj.mass * G0,
        }


class SimulatedGripper:
    """Driver protocol over a plant with sensor and actuator models (see the module docstring).

    ``seed`` seeds the sensor noise (numpy ``default_rng``; noise is drawn in blocks of 4096 so ``read``
    stays O(1) and allocation-free per sample except at block refills).
    """

    def __init__(
        self,
        plant: Plant,
        *,
        sensor: SensorModel | None = None,
        actuator: ActuatorModel | None = None,
        fluid_p0: float = 3e3,
        t0: float = 0.0,
        seed: int | None = 0,
        pace: float | None = None,
    ) -> None:
        if pace is not None:
            positive(pace, "pace", "x real time", owner="SimulatedGripper")
        self.pace = pace
        self._wall_deadline: float | None = None
        self.plant = plant
        self.sensor = sensor or SensorModel()
        self.actuator = actuator or ActuatorModel()
        self.period = 1.0 / self.sensor.sample_rate
        self._rng = np.random.default_rng(seed)
        self._noise: list[float] = []
        self._k = 0
        d = int(round(self.sensor.delay / self.period))
        self._ring = [math.nan] * (d + 1)
        self._ri = 0
        self.u = PlantInput(fluid_p0=fluid_p0)
        self._p0_set = float(fluid_p0)
        self._v_cmd = 0.0
        self._v = 0.0
        self._target: float | None = None
        self.t0 = float(t0)
        self.t = self.t0
        self.seq = 0
        self.closed = False
        plant.reset()

    @classmethod
    def ideal(
        cls,
        plant: Plant,
        *,
        period: float = 1e-3,
        fluid_p0: float = 3e3,
        pump_tau: float = 0.05,
        max_speed: float = 0.05,
        travel: float = 0.05,
        t0: float = 0.0,
    ) -> SimulatedGripper:
        """Ideal sensors and instant actuators over ``plant``, sampled every ``period`` [s] (see the module)."""
        positive(period, "period", "s", owner="SimulatedGripper")
        return cls(
            plant,
            sensor=SensorModel.ideal(1.0 / period),
            actuator=ActuatorModel.ideal(max_speed=max_speed, travel=travel, pump_tau=pump_tau),
            fluid_p0=fluid_p0,
            t0=t0,
            seed=None,
        )

    # --- Driver protocol -----------------------------------------------------------------------------
    def read(self) -> Sample | None:
        dt = self.period
        a = self.actuator
        u = self.u
        x = u.position
        v_goal = self._v_cmd
        if self._target is not None:
            err = self._target - x
            # slow down to arrive: v^2 <= 2 a |err|
            vmax = math.sqrt(2.0 * a.accel * abs(err)) if err != 0.0 else 0.0
            v_goal = math.copysign(min(abs(self._v_cmd), vmax), err)
        dv = v_goal - self._v
        lim = a.accel * dt
        self._v += lim if dv > lim else (-lim if dv < -lim else dv)
        x += self._v * dt
        if self._target is not None and (self._target - x) * (self._target - u.position) <= 0.0:
            x, self._v, self._target, self._v_cmd = self._target, 0.0, None, 0.0  # arrived: hold there
        if x < 0.0:
            x, self._v = 0.0, 0.0
        elif x > a.travel:
            x, self._v = a.travel, 0.0
        u.position, u.velocity = x, self._v
        if a.pump_tau > 0.0:
            u.fluid_p0 = self._p0_set + (u.fluid_p0 - self._p0_set) * math.exp(-dt / a.pump_tau)
        else:
            u.fluid_p0 = self._p0_set
        self.seq += 1
        self.t = self.t0 + self.seq * dt  # no accumulated rounding over long runs
        p_true, vac = self.plant.step(self.t, dt, u)
        # transport delay: ring buffer of true pressures
        ring = self._ring
        ring[self._ri] = p_true
        self._ri = (self._ri + 1) % len(ring)
        p_del = ring[self._ri]
        if p_del != p_del:  # NaN while the delay line fills: the first true value
            p_del = p_true
        s = self.sensor
        p_meas = p_del
        if p_del == p_del and p_del not in (math.inf, -math.inf):  # a channel without sensor stays NaN
            if s.noise > 0.0:
                if self._k >= len(self._noise):
                    self._noise = self._rng.normal(0.0, s.noise, 4096).tolist()
                    self._k = 0
                p_meas += self._noise[self._k]
                self._k += 1
            p_meas += s.offset
            if s.quantum > 0.0:
                p_meas = round(p_meas / s.quantum) * s.quantum
        xq = round(x / s.position_quantum) * s.position_quantum if s.position_quantum > 0 else x
        if self.pace is not None:
            self._sleep_to_period()
        return Sample(self.t, (xq, xq), p_meas, vac, self.seq)

    def _sleep_to_period(self) -> None:
        now = time.monotonic()
        step = self.period / self.pace  # type: ignore[operator]
        dl = now if self._wall_deadline is None else self._wall_deadline + step
        if dl > now:
            time.sleep(dl - now)
        else:
            dl = now  # overrun: do not try to catch up
        self._wall_deadline = dl

    def command_velocity(self, velocity: float) -> None:
        self._target = None
        self._v_cmd = max(-self.actuator.max_speed, min(self.actuator.max_speed, float(velocity)))

    def command_position(self, position: float, velocity: float) -> None:
        self._target = min(max(float(position), 0.0), self.actuator.travel)
        self._v_cmd = min(abs(float(velocity)), self.actuator.max_speed)

    def stop(self) -> None:
        """Decelerate to rest at ``accel`` (4 um from 2 mm/s with the defaults) and hold."""
        self._target = None
        self._v_cmd = 0.0

    def set_fluid_pressure(self, pressure: float) -> None:
        self._p0_set = float(pressure)

    def set_vacuum(self, on: bool, level: float | None = None) -> None:
        self.u.valve = bool(on)
        if level is not None:
            self.u.vacuum_level = float(level)

    def close(self) -> None:
        self.stop()
        self.closed = True

    # --- extras ---------------------------------------------------------------------------------------
    def on_phase(self, name: str) -> None:
        """Forward an arm phase ("lift", "transfer", "place", ...) to the plant."""
        self.plant.on_phase(name)

    def inject_leak(self, conductance_ratio: float = 50.0) -> None:
        """Seal loss in the plant's physics (plants with ``inject_leak``; otherwise ignored)."""
        hook = getattr(self.plant, "inject_leak", None)
        if hook is not None:
            hook(conductance_ratio)

    def truth(self) -> dict[str, Any]:
        return self.plant.truth()
