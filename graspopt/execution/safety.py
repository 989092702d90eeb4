"""The safety layer: a :class:`~graspopt.execution.driver.Driver` that wraps another and fails safe.

:class:`SafetyLayer` sits between a controller and any driver. It passes commands through after checking
them, checks every sample it reads, and on the first violation it **stops the motion itself**
(``driver.stop()``), latches, records a :class:`SafetyEvent` and raises :class:`~graspopt.errors.SafetyStop`
whose ``reason`` is a :class:`StopReason` (a ``str`` enum, so ``reason == "stroke_limit"`` works).

Checks (all thresholds in :class:`SafetyLimits`, SI):

- **commands**: a commanded velocity above ``max_velocity`` → ``RATE_LIMIT``; a position target outside
  [``stroke_min``, ``stroke_max``] → ``STROKE_LIMIT``; a fluid set point above ``max_pressure`` →
  ``PRESSURE_LIMIT``; a vacuum level above ``max_vacuum`` → ``VACUUM_LIMIT``. The offending command is not
  sent.
- **limits** on each sample, one period ahead: either finger's stroke, extrapolated by the commanded
  velocity over one period, outside [``stroke_min``, ``stroke_max``] → ``STROKE_LIMIT``; the pressure,
  extrapolated by its last rise, above ``max_pressure`` → ``PRESSURE_LIMIT``; vacuum above ``max_vacuum`` →
  ``VACUUM_LIMIT``. The stop lands before the limit; with a lagging plant a limit is exceeded for at most
  the period in which it was sampled.
- **watchdog**: ``watchdog_periods`` consecutive reads without a fresh sample (``None``, or a repeated
  ``seq``/non-advancing ``t``) → ``WATCHDOG``.
- **invalid samples**: NaN/inf in position or in a channel the gripper has (``has_pressure``/``has_vacuum``),
  or a value outside the sensor's range (``pressure_range``, ``vacuum_range``), or a rise faster than
  physically possible since the last valid sample (``max_pressure_rise``, ``max_vacuum_rise`` [Pa/s]: a spike;
  only rises are checked, since sudden drops are the fracture/slip/seal-loss signatures) → ``INVALID_SAMPLE``.
  ``invalid_tolerance`` consecutive invalid samples are tolerated (treated as missing, so they also count
  towards the watchdog); the default 0 stops at the first.
- **fracture / slip**: a sudden pressure drop, p(t − W) − p(t) > ``drop_threshold`` and
  > ``drop_fraction``·(p(t − W) − p0_set) over a window of W = ``drop_window`` samples (O(1): a preallocated
  ring buffer, the sample W periods ago). ``FRACTURE`` while the fingers are commanded to close, ``SLIP``
  otherwise (holding). Not checked while opening, for ``settle_time`` after the fluid set point was lowered,
  or while a controller declared an expected drop (:meth:`SafetyLayer.expect_drop`, e.g. sheet buckling).
- **stall**: motion commanded at ≥ ``stall_min_speed`` but the stroke moved less than
  ``stall_fraction`` of the commanded distance over ``stall_window`` samples → ``STALL``.
- **e-stop**: :meth:`SafetyLayer.estop` (thread-safe) calls ``driver.stop()`` as soon as no other driver call
  is in flight (within one period: drivers need not be thread-safe, so calls are serialised by a lock); the
  next ``read`` raises ``ESTOP``.
- **driver faults**: a :class:`~graspopt.errors.DriverError` from the wrapped driver, in ``read`` or in any
  command (motion, fluid set point, vacuum) → ``DRIVER_FAULT`` (``"driver_fault"``), or ``TIMEOUT`` when it
  was raised from a :class:`TimeoutError` (drivers signal timeouts that way:
  ``raise DriverError(...) from TimeoutError(...)``). The layer then tries ``driver.stop()`` itself.

Vacuum on a stop: ``driver.stop()`` halts the fingers only. The vacuum valve is left as it is, for every
reason including ``VACUUM_LIMIT``: a held object must not be dropped by the safety reaction itself (the STU
pump cannot exceed its 80 kPa, so an over-limit reading is far likelier a sensor fault than real
over-vacuum, and releasing would drop the object). Refused vacuum *commands* never reach the driver.
:meth:`SafetyLayer.estop` closes the valve only with ``release_vacuum=True``.

After a stop the layer is latched: motion commands (velocity, position, fluid set point, vacuum on) raise
:class:`~graspopt.errors.SafetyStop` with the latched reason without reaching the driver, while ``stop``,
``set_vacuum(False)`` and ``close`` pass. ``read`` keeps returning samples (so a run can log up to and past
the stop). :meth:`SafetyLayer.reset` clears the latch. With ``raise_on_stop=False`` nothing is raised; the
caller polls :attr:`SafetyLayer.tripped` / :attr:`SafetyLayer.event`.

Work per sample is bounded: a fixed number of comparisons and two ring-buffer slots.
"""

from __future__ import annotations

import logging
import math
import threading
from dataclasses import dataclass
from enum import StrEnum

from graspopt.errors import DriverError, InvalidInput, SafetyStop
from graspopt.execution.driver import Driver, Sample
from graspopt.execution.fracture_watch import FractureWatch

__all__ = ["StopReason", "SafetyLimits", "SafetyEvent", "SafetyLayer", "FractureWatch", "is_timeout"]

log = logging.getLogger(__name__)


class StopReason(StrEnum):
    """Why the motion stopped. The values are the strings reported in logs and ``graspopt run --json``."""

    STROKE_LIMIT = "stroke_limit"
    PRESSURE_LIMIT = "pressure_limit"
    VACUUM_LIMIT = "vacuum_limit"
    RATE_LIMIT = "rate_limit"
    WATCHDOG = "watchdog"
    INVALID_SAMPLE = "invalid_sample"
    FRACTURE = "fracture"
    SLIP = "slip"
    STALL = "stall"
    ESTOP = "estop"
    SEAL_LOSS = "seal_loss"
    TIMEOUT = "timeout"
    DRIVER_FAULT = "driver_fault"
    DRIVER_ERROR = "driver_fault"  # the former name (an alias of DRIVER_FAULT)
    INSUFFICIENT_HOLD = "insufficient_hold"  # the grasp cannot carry the object (fragile hold check)
    FRACTURE_SUSPECTED = "fracture_suspected"  # the fragile controller's own fracture watch (FractureWatch)
    PLAN_FAILED = "plan_failed"  # the plan refused before any motion


def is_timeout(err: BaseException) -> bool:
    """True if ``err`` is, or was raised from, a :class:`TimeoutError` (the drivers' timeout convention)."""
    e: BaseException | None = err
    for _ in range(4):
        if e is None:
            return False
        if isinstance(e, TimeoutError):
            return True
        e = e.__cause__
    return False


@dataclass(frozen=True)
class SafetyLimits:
    """Thresholds of the safety layer (SI units; see the module docstring for each check).

    Defaults fit the fluid gripper (Keyence AP-12S compound range ±100 kPa, 3–10 kPa working pressure) and
    the STU pump (≤ 80 kPa vacuum). ``max_pressure``/``max_vacuum`` ``None`` disable that limit.
    """

    stroke_max: float = 0.040  # [m]
    stroke_min: float = -0.5e-3  # [m]
    max_velocity: float = 0.020  # [m/s] commanded
    max_pressure: float | None = 20e3  # [Pa]
    max_vacuum: float | None = 85e3  # [Pa]
    has_pressure: bool = True
    has_vacuum: bool = False
    pressure_range: tuple[float, float] = (-100e3, 100e3)  # sensor range [Pa]
    vacuum_range: tuple[float, float] = (-1e3, 101.325e3)  # [Pa]
    watchdog_periods: int = 5
    invalid_tolerance: int = 0
    max_pressure_rise: float | None = 5e6  # [Pa/s] faster rises are sensor faults (spikes)
    max_vacuum_rise: float | None = 2e6  # [Pa/s] (the STU pump: ≤ 80 kPa / 0.15 s ≈ 0.5e6 Pa/s)
    drop_window: int = 10  # samples
    drop_threshold: float = 150.0  # [Pa]
    drop_fraction: float = 0.3
    settle_time: float = 0.5  # [s] after lowering the fluid set point
    stall_window: int = 50  # samples
    stall_min_speed: float = 0.5e-3  # [m/s]
    stall_fraction: float = 0.2

    def __post_init__(self) -> None:
        if not self.stroke_min < self.stroke_max:
            raise InvalidInput(
                f"stroke_min = {self.stroke_min} m must be < stroke_max = {self.stroke_max} m", key="stroke_max"
            )
        if not self.max_velocity > 0:
            raise InvalidInput(f"max_velocity = {self.max_velocity}: expected > 0 m/s", key="max_velocity")
        for name in ("watchdog_periods", "drop_window", "stall_window"):
            v = getattr(self, name)
            if not (isinstance(v, int) and 1 <= v <= 10_000):
                raise InvalidInput(f"{name} = {v!r}: expected an integer in [1, 10000]", key=name, value=v)
        if self.invalid_tolerance < 0:
            raise InvalidInput("invalid_tolerance must be >= 0", key="invalid_tolerance")
        if not 0.0 < self.stall_fraction < 1.0:
            raise InvalidInput("stall_fraction must be in (0, 1)", key="stall_fraction")


@dataclass(frozen=True)
class SafetyEvent:
    """A recorded stop: ``reason``, driver time ``t`` [s] (NaN if no sample yet), a message, the last sample."""

    reason: StopReason
    t: float
    message: str
    sample: Sample | None


_MODE_IDLE, _MODE_VEL, _MODE_POS = 0, 1, 2


class SafetyLayer:
    """Wrap ``driver`` with the checks of :class:`SafetyLimits` (see the module docstring)."""

    def __init__(self, driver: Driver, limits: SafetyLimits | None = None, *, raise_on_stop: bool = True) -> None:
        self.driver = driver
        self.limits = lim = limits or SafetyLimits()
        self.period = driver.period
        self.raise_on_stop = raise_on_stop
        self._lock = threading.RLock()
        self._estop_msg: str | None = None
        self._estop_release = False
        self._p_ring = [0.0] * lim.drop_window
        self._x_ring = [0.0] * lim.stall_window
        self.event: SafetyEvent | None = None
        self.events: list[SafetyEvent] = []
        self.last: Sample | None = None
        self.reset()

    # state -------------------------------------------------------------------------------------------
    def reset(self) -> None:
        """Clear the latch and the signal histories (after an operator acknowledged the stop)."""
        with self._lock:
            self.event = None
            self._estop_msg = None
            self._missing = 0
            self._invalid = 0
            self._last_seq: int | None = None
            self._last_t = -math.inf
            self._p_n = 0
            self._p_i = 0
            self._x_n = 0
            self._x_i = 0
            self._mode = _MODE_IDLE
            self._cmd_v = 0.0
            self._speed = 0.0
            self._target = 0.0
            self._p0 = 0.0
            self._mute_until = -math.inf
            self._mute_request = 0.0
            self._settle_until = -math.inf
            self._settle_request = 0.0
            self._p_prev = math.nan
            self._p_prev_t = -math.inf
            self.ticks = 0

    @property
    def tripped(self) -> bool:
        """True once a stop was latched."""
        return self.event is not None

    @property
    def reason(self) -> StopReason | None:
        return None if self.event is None else self.event.reason

    def expect_drop(self, duration: float) -> None:
        """Declare that a pressure drop within the next ``duration`` [s] is expected (not fracture/slip).

        The window starts at the next sample and replaces an earlier declaration (so a short call ends a long
        one); the settle window after lowering the fluid set point is separate.
        """
        self._mute_request = max(float(duration), 1e-12)

    def estop(self, message: str = "e-stop", *, release_vacuum: bool = False) -> None:
        """Emergency stop: stop the fingers now (thread-safe); the next :meth:`read` raises ``ESTOP``."""
        self._estop_msg = message
        self._estop_release = release_vacuum
        with self._lock:
            self._safe_stop(release_vacuum)

    # internals ---------------------------------------------------------------------------------------
    def _safe_stop(self, release_vacuum: bool) -> None:
        try:
            self.driver.stop()
        except Exception as e:  # the stop must not hide the reason
            log.error("driver.stop() failed during a safety stop: %s", e)
        if release_vacuum:
            try:
                self.driver.set_vacuum(False)
            except Exception as e:
                log.error("set_vacuum(False) failed during a safety stop: %s", e)
        self._mode = _MODE_IDLE
        self._cmd_v = 0.0
        self._speed = 0.0

    def _trip(self, reason: StopReason, message: str, sample: Sample | None) -> None:
        with self._lock:
            self._safe_stop(reason is StopReason.ESTOP and self._estop_release)
            t = sample.t if sample is not None else math.nan
            ev = SafetyEvent(reason, t, message, sample)
            self.event = ev
            self.events.append(ev)
        log.warning("safety stop %s at t=%.4f s: %s", reason.value, t, message)
        if self.raise_on_stop:
            raise SafetyStop(f"{reason.value}: {message}", reason=reason)

    def _refuse(self, reason: StopReason, message: str) -> None:
        if self.event is None:
            self._trip(reason, message, self.last)
        elif self.raise_on_stop:
            raise SafetyStop(f"{reason.value}: {message}", reason=reason)

    def _send(self, fn, *args) -> bool:
        """``fn(*args)`` on the driver; a DriverError trips the layer (DRIVER_FAULT / TIMEOUT), which then
        raises SafetyStop (or, with ``raise_on_stop=False``, returns False). After a stop it is re-raised."""
        try:
            fn(*args)
            return True
        except DriverError as e:
            if self.event is not None:
                raise
            reason = StopReason.TIMEOUT if is_timeout(e) else StopReason.DRIVER_FAULT
            self._trip(reason, str(e), self.last)
            return False

    def _latched(self) -> None:
        ev = self.event
        if ev is not None:
            raise SafetyStop(f"latched after {ev.reason.value}: {ev.message}", reason=ev.reason)

    # Driver protocol ---------------------------------------------------------------------------------
    def read(self) -> Sample | None:
        lim = self.limits
        if self._estop_msg is not None and self.event is None:
            self._trip(StopReason.ESTOP, self._estop_msg, self.last)
        try:
            with self._lock:  # drivers need not be thread-safe: an estop() waits for an in-flight read
                s = self.driver.read()
        except DriverError as e:
            if self.event is not None:
                raise
            reason = StopReason.TIMEOUT if is_timeout(e) else StopReason.DRIVER_FAULT
            self._trip(reason, str(e), self.last)
            return None
        self.ticks += 1
        if self.event is not None:
            if s is not None:
                self.last = s
            return s
        # freshness / watchdog
        if s is None or s.seq == self._last_seq or s.t <= self._last_t:
            self._missing += 1
            if self._missing >= lim.watchdog_periods:
                self._trip(StopReason.WATCHDOG, f"no fresh sample for {self._missing} periods", self.last)
            return None
        self._last_seq = s.seq
        self._last_t = s.t
        # validity
        x0, x1 = s.position
        p = s.pressure
        v = s.vacuum
        bad = None
        if not (math.isfinite(x0) and math.isfinite(x1)):
            bad = f"non-finite position {s.position}"
        elif lim.has_pressure and not (lim.pressure_range[0] <= p <= lim.pressure_range[1]):
            bad = f"pressure {p!r} Pa outside the sensor range {lim.pressure_range}"  # NaN fails the comparison
        elif lim.has_vacuum and not (lim.vacuum_range[0] <= v <= lim.vacuum_range[1]):
            bad = f"vacuum {v!r} Pa outside the sensor range {lim.vacuum_range}"
        elif (last := self.last) is not None:
            elapsed = s.t - last.t
            if (
                lim.has_pressure
                and lim.max_pressure_rise is not None
                and p - last.pressure > lim.max_pressure_rise * elapsed
            ):
                bad = f"pressure rose {p - last.pressure:.0f} Pa in {elapsed * 1e3:.1f} ms (implausible)"
            elif lim.has_vacuum and lim.max_vacuum_rise is not None and v - last.vacuum > lim.max_vacuum_rise * elapsed:
                bad = f"vacuum rose {v - last.vacuum:.0f} Pa in {elapsed * 1e3:.1f} ms (implausible)"
        if bad is not None:
            self._invalid += 1
            self._missing += 1
            if self._invalid > lim.invalid_tolerance:
                self._trip(StopReason.INVALID_SAMPLE, bad, s)
            elif self._missing >= lim.watchdog_periods:
                self._trip(StopReason.WATCHDOG, f"no valid sample for {self._missing} periods", self.last)
            return None
        self._invalid = 0
        self._missing = 0
        self.last = s
        # limits, one period ahead: the stroke at the commanded velocity, the pressure at its last rise
        ahead = self._cmd_v * self.period if self._mode == _MODE_VEL else 0.0
        xa = (x0 if x0 > x1 else x1) + ahead
        xb = (x0 if x0 < x1 else x1) + ahead
        if xa > lim.stroke_max or xb < lim.stroke_min:
            self._trip(
                StopReason.STROKE_LIMIT,
                f"stroke {s.position} m (next period {xa if ahead >= 0 else xb:.6f} m) outside "
                f"[{lim.stroke_min}, {lim.stroke_max}]",
                s,
            )
            return s
        if lim.has_pressure and lim.max_pressure is not None:
            prev, prev_t = self._p_prev, self._p_prev_t
            self._p_prev, self._p_prev_t = p, s.t
            # NaN prev: the comparison is False, no extrapolation; the slope is per elapsed time
            pa = p + ((p - prev) * self.period / (s.t - prev_t) if p > prev else 0.0)
            if pa > lim.max_pressure:
                self._trip(
                    StopReason.PRESSURE_LIMIT,
                    f"pressure {p:.1f} Pa (next period {pa:.1f} Pa) > {lim.max_pressure:.1f} Pa",
                    s,
                )
                return s
        if lim.has_vacuum and lim.max_vacuum is not None and v > lim.max_vacuum:
            self._trip(StopReason.VACUUM_LIMIT, f"vacuum {v:.1f} Pa > {lim.max_vacuum:.1f} Pa", s)
            return s
        # fracture / slip: drop over the window, O(1)
        if self._mute_request > 0.0:
            self._mute_until = s.t + self._mute_request
            self._mute_request = 0.0
        if self._settle_request > 0.0:
            self._settle_until = s.t + self._settle_request
            self._settle_request = 0.0
        if lim.has_pressure:
            w = lim.drop_window
            ring = self._p_ring
            i = self._p_i
            if self._p_n >= w:
                old = ring[i]
                drop = old - p
                if (
                    drop > lim.drop_threshold
                    and drop > lim.drop_fraction * (old - self._p0)
                    and s.t > self._mute_until
                    and s.t > self._settle_until
                    and not (self._mode == _MODE_VEL and self._cmd_v < 0.0)
                    and not (self._mode == _MODE_POS and self._target < x0)
                ):
                    closing = (self._mode == _MODE_VEL and self._cmd_v > 0.0) or (
                        self._mode == _MODE_POS and self._target > x0
                    )
                    reason = StopReason.FRACTURE if closing else StopReason.SLIP
                    self._trip(reason, f"pressure dropped {drop:.1f} Pa within {w} samples", s)
                    return s
            else:
                self._p_n += 1
            ring[i] = p
            self._p_i = i + 1 if i + 1 < w else 0
        # stall
        if self._mode != _MODE_IDLE and self._speed >= lim.stall_min_speed:
            w = lim.stall_window
            ring = self._x_ring
            i = self._x_i
            xm = 0.5 * (x0 + x1)
            moving = self._mode == _MODE_VEL or abs(self._target - xm) > self._speed * self.period * 2.0
            if self._x_n >= w and moving:
                moved = abs(xm - ring[i])
                expected = self._speed * w * self.period
                if moved < lim.stall_fraction * expected:
                    self._trip(StopReason.STALL, f"moved {moved * 1e3:.3f} mm of {expected * 1e3:.3f} mm expected", s)
                    return s
            elif self._x_n < w:
                self._x_n += 1
            if not moving:
                self._x_n = 0
            ring[i] = xm
            self._x_i = i + 1 if i + 1 < w else 0
        return s

    def _new_motion(self, mode: int, velocity: float, target: float) -> None:
        self._mode = mode
        self._cmd_v = velocity
        self._speed = abs(velocity)
        self._target = target
        self._x_n = 0
        self._x_i = 0

    def command_velocity(self, velocity: float) -> None:
        self._latched()
        lim = self.limits
        if not math.isfinite(velocity) or abs(velocity) > lim.max_velocity:
            self._refuse(StopReason.RATE_LIMIT, f"velocity {velocity!r} m/s > {lim.max_velocity} m/s")
            return
        with self._lock:
            if self._send(self.driver.command_velocity, velocity):
                self._new_motion(_MODE_VEL if velocity != 0.0 else _MODE_IDLE, velocity, 0.0)

    def command_position(self, position: float, velocity: float) -> None:
        self._latched()
        lim = self.limits
        if not math.isfinite(position) or not lim.stroke_min <= position <= lim.stroke_max:
            self._refuse(StopReason.STROKE_LIMIT, f"target {position!r} m outside [{lim.stroke_min}, {lim.stroke_max}]")
            return
        if not math.isfinite(velocity) or abs(velocity) > lim.max_velocity:
            self._refuse(StopReason.RATE_LIMIT, f"velocity {velocity!r} m/s > {lim.max_velocity} m/s")
            return
        with self._lock:
            if self._send(self.driver.command_position, position, velocity):
                self._new_motion(_MODE_POS, abs(velocity), position)

    def stop(self) -> None:
        with self._lock:
            self.driver.stop()
            self._mode = _MODE_IDLE
            self._cmd_v = 0.0
            self._speed = 0.0

    def set_fluid_pressure(self, pressure: float) -> None:
        self._latched()
        lim = self.limits
        if not math.isfinite(pressure) or (lim.max_pressure is not None and pressure > lim.max_pressure):
            self._refuse(StopReason.PRESSURE_LIMIT, f"fluid set point {pressure!r} Pa > {lim.max_pressure} Pa")
            return
        with self._lock:
            if not self._send(self.driver.set_fluid_pressure, pressure):
                return
            if pressure < self._p0:
                self._settle_request = lim.settle_time
            self._p0 = pressure

    def set_vacuum(self, on: bool, level: float | None = None) -> None:
        lim = self.limits
        if on:
            self._latched()
            if level is not None and (
                not math.isfinite(level) or (lim.max_vacuum is not None and level > lim.max_vacuum)
            ):
                self._refuse(StopReason.VACUUM_LIMIT, f"vacuum level {level!r} Pa > {lim.max_vacuum} Pa")
                return
        with self._lock:
            self._send(self.driver.set_vacuum, on, level)

    def close(self) -> None:
        with self._lock:
            try:
                self.driver.stop()
            finally:
                self.driver.close()

    def __getattr__(self, name: str):
        # extras of the wrapped driver (on_phase, truth, inject_leak, ...) pass through
        if name.startswith("_") or name == "driver":
            raise AttributeError(name)
        return getattr(self.driver, name)
