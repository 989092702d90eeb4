"""FragileGrasp: grasp a fragile object at the change point of the fluid pressure (paper 1, Fig. 6).

States:

``APPROACH``
    close both fingers at the constant ``speed`` from a separated start (paper 1, Sec. 2.2: 10 mm gap,
    2 mm/s). Every sample feeds the detector of ``params.detector.method`` (:func:`~graspopt.detection.make_detector`; the paper's dRMSE by default); its baseline window sees the
    unloaded fingertip. On the start point (eq. (3)) the state becomes ``PUSH``.
``PUSH``
    keep pushing at the same speed (the detector assumes constant speed); on the change point (dRMSE >
    threshold, eq. (7)) ``driver.stop()`` and ``HOLD``.
``HOLD``
    hold the stopped fingers for ``hold`` seconds (the object is grasped; lifting is the arm's job), then
    ``DONE`` with outcome ``"grasped"``.
``STOPPED``
    outcome ``"stopped"`` (the vocabulary of :mod:`graspopt.execution.controllers.base`) with
    ``stop_reason``: ``"no_cp"`` (the stroke limit, a safety bound from the plan, was reached without a CP),
    a :class:`~graspopt.execution.safety.StopReason` value from a safety layer's
    :class:`~graspopt.errors.SafetyStop`, ``"driver_fault"``/``"timeout"`` when the driver failed,
    ``"watchdog"`` (``max_missing`` samples in a row missing), ``"fracture_suspected"``: the controller's own
    :class:`~graspopt.execution.fracture_watch.FractureWatch` saw the pressure fall from its peak by more than its
    noise-derived threshold, from the SP on, while pushing or holding (the fingers stop where they are;
    exit 1), or ``"insufficient_hold"``: at the change
    point the grasp cannot carry the weight x safety factor (the hold check of
    :meth:`FragileGraspParams.hold_estimate`; the fingers stay stopped where they are). ``detail`` keeps the
    finer distinction (``"stroke_limit"``, ``"safety_stop"``, ``"driver_fault"``, ``"watchdog"``,
    ``"time_budget"``, ``"hold_check"``) and
    ``message`` the text. The fingers are stopped.

Work per tick is bounded: one detector update (a few dozen float operations) and a few comparisons.
Missing samples (``read() -> None``) and samples with a NaN pressure are skipped by the detector and
not logged; ``max_missing`` consecutive ones stop the run (a watchdog in case no safety layer is used).

Replay: the detector is fed ``(p / 1e3) * 1e3``, i.e. exactly the value a log stores in kPa and
:func:`graspopt.io.logs.read_log` reads back, so ``graspopt detect`` on the run's log finds the same SP
and CP bit for bit.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from graspopt._validate import nonneg, positive
from graspopt.detection import CP, SP, DetectorConfig, make_detector
from graspopt.errors import DriverError, SafetyStop
from graspopt.execution.driver import Driver, Sample
from graspopt.execution.fracture_watch import FractureWatch
from graspopt.execution.safety import StopReason, is_timeout

__all__ = [
    "FragileState",
    "FragileGraspParams",
    "FragileGraspResult",
    "FragileGrasp",
    "params_from_plan",
    "plan_law",
]

log = logging.getLogger(__name__)


class FragileState(StrEnum):
    APPROACH = "approach"
    PUSH = "push"
    HOLD = "hold"
    DONE = "done"
    STOPPED = "stopped"


@dataclass(frozen=True)
class FragileGraspParams:
    """Parameters (SI): ``speed`` [m/s] (2 mm/s), ``stroke_limit`` [m] (finger stroke at which to give up),
    ``hold`` [s], ``fluid_p0`` [Pa] (None: leave the pump as it is), ``detector``, ``max_missing``."""

    speed: float = 2e-3
    stroke_limit: float = 40e-3
    hold: float = 1.0
    fluid_p0: float | None = None
    detector: DetectorConfig = field(default_factory=DetectorConfig)
    max_missing: int = 50
    hold_area: float | None = None
    hold_shear: float | None = None
    friction: float | None = None
    hold_required: float | None = None

    def hold_estimate(self, pressure: float) -> float:
        """Resistible force [N] the grasp is known to carry at the stop pressure ``pressure`` [Pa]:
        ``2 A min(mu p, tau)`` with the plan's smallest stop area and the class's lowest shear strength
        (the contact stress is the fluid pressure, Pascal). ``inf`` without a hold check."""
        if None in (self.hold_area, self.hold_shear, self.friction, self.hold_required):
            return math.inf
        return 2.0 * self.hold_area * min(self.friction * pressure, self.hold_shear)  # type: ignore[operator]

    def __post_init__(self) -> None:
        positive(self.speed, "speed", "mm_per_s", owner="FragileGraspParams")
        positive(self.stroke_limit, "stroke_limit", "mm", owner="FragileGraspParams")
        nonneg(self.hold, "hold", "s", owner="FragileGraspParams")


@dataclass
class FragileGraspResult:
    """What happened (SI). Indices count the fresh samples the controller saw (the log's rows).

    ``outcome`` ∈ {"running", "grasped", "stopped"}; ``stop_reason`` (see the module docstring); ``detail``
    the finer stop kind; ``max_pressure`` [Pa] the largest pressure seen (NaN before any sample)."""

    outcome: str = "running"  # grasped | stopped
    stop_reason: str | None = None
    detail: str | None = None
    message: str = ""
    samples: int = 0
    max_pressure: float = math.nan
    sp_index: int | None = None
    sp_time: float | None = None
    sp_position: float | None = None
    cp_index: int | None = None
    cp_time: float | None = None
    cp_pressure: float | None = None
    cp_position: float | None = None
    cp_delta_rmse: float | None = None
    stop_time: float | None = None
    stop_position: float | None = None
    stop_pressure: float | None = None
    final_position: float | None = None
    final_pressure: float | None = None
    hold_estimate: float | None = None
    events: list[dict[str, Any]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.outcome == "grasped"

    @property
    def phases(self) -> list[tuple[str, float]]:
        """(event name, t [s]) of the SP, CP and the end, as the other controllers report phases."""
        return [(e["name"], e["t_s"]) for e in self.events]


class FragileGrasp:
    """The state machine of the module docstring over any :class:`~graspopt.execution.driver.Driver`.

    ``on_sample(index, sample)`` sees every fresh sample (e.g. a :class:`~graspopt.io.logs.LogRecorder`).
    Use :meth:`run` for the whole grasp, or :meth:`start` + :meth:`tick` from an outer loop.
    """

    def __init__(
        self,
        driver: Driver,
        params: FragileGraspParams | None = None,
        *,
        on_sample: Callable[[int, Sample], None] | None = None,
    ) -> None:
        self.driver = driver
        self.params = params or FragileGraspParams()
        self.detector = make_detector(self.params.detector)
        self.fracture_watch = FractureWatch()
        self.on_sample = on_sample
        self.state = FragileState.APPROACH
        self.result = FragileGraspResult()
        self._missing = 0
        self._hold_until = math.inf
        self._index = -1
        self._started = False
        self._last_t: float | None = None

    def _event(self, name: str, t: float, **extra: Any) -> None:
        self.result.events.append({"name": name, "index": self._index, "t_s": t, **extra})
        log.info("fragile grasp: %s at t = %.4f s (row %d)", name, t, self._index)

    def _finish(
        self, state: FragileState, reason: str | None, t: float, detail: str | None = None, message: str = ""
    ) -> None:
        """End the run: ``DONE`` (grasped) or ``STOPPED`` with ``reason`` (and the finer ``detail``)."""
        self.state = state
        r = self.result
        r.outcome = "grasped" if state is FragileState.DONE else "stopped"
        r.stop_reason = None if state is FragileState.DONE else str(reason)
        r.detail = detail
        r.message = message
        if t != t and self._last_t is not None:  # no sample at the stop: the last one's time
            t = self._last_t
        self._event("stop" if state is FragileState.STOPPED else "done", t, outcome=r.outcome, reason=r.stop_reason)

    def start(self) -> None:
        """Set the fluid pressure (if planned) and start the approach."""
        if self.params.fluid_p0 is not None:
            self.driver.set_fluid_pressure(self.params.fluid_p0)
        self.driver.command_velocity(self.params.speed)
        self._started = True

    def tick(self) -> FragileState:
        """Read one sample and advance the state machine; returns the new state."""
        st = self.state
        if st in (FragileState.DONE, FragileState.STOPPED):
            return st
        drv = self.driver
        try:
            s = drv.read()
        except SafetyStop as e:
            self._safe_stop()
            self._finish(FragileState.STOPPED, str(e.reason), math.nan, "safety_stop", str(e))
            return self.state
        except DriverError as e:
            self._safe_stop()
            reason = StopReason.TIMEOUT if is_timeout(e) else StopReason.DRIVER_FAULT
            self._finish(FragileState.STOPPED, reason, math.nan, "driver_fault", str(e))
            return self.state
        if s is None or s.pressure != s.pressure:  # no fresh sample, or NaN pressure: skip, count as missing
            self._missing += 1
            if self._missing >= self.params.max_missing:
                self._safe_stop()
                msg = f"no valid sample for {self._missing} periods"
                self._finish(FragileState.STOPPED, StopReason.WATCHDOG, math.nan, "watchdog", msg)
            return self.state
        self._missing = 0
        self._index += 1
        self._last_t = s.t
        res = self.result
        res.samples = self._index + 1
        if not s.pressure <= res.max_pressure:  # NaN start
            res.max_pressure = s.pressure
        if self.on_sample is not None:
            self.on_sample(self._index, s)
        pos = s.position[0]
        res.final_position = pos
        res.final_pressure = s.pressure
        if st is not FragileState.APPROACH and self.fracture_watch.update(s.pressure):
            drv.stop()
            fw = self.fracture_watch
            if res.stop_time is None:
                res.stop_time, res.stop_position, res.stop_pressure = s.t, pos, s.pressure
            msg = (
                f"fracture suspected: the pressure fell {fw.drop:.1f} Pa below its peak {fw.peak / 1e3:.3f} kPa "
                f"(threshold {fw.threshold:.1f} Pa, {fw.k_sigma:g} x the baseline noise)"
            )
            self._finish(FragileState.STOPPED, StopReason.FRACTURE_SUSPECTED, s.t, "fracture_watch", msg)
            return self.state
        if st is FragileState.HOLD:
            if s.t >= self._hold_until:
                drv.stop()
                self._finish(FragileState.DONE, None, s.t)
            return self.state
        ev = self.detector.update(s.t, (s.pressure / 1e3) * 1e3)
        if ev == SP:
            self.state = FragileState.PUSH
            self.fracture_watch.arm(self.detector.baseline_std)
            self.fracture_watch.update(s.pressure)
            res.sp_index, res.sp_time, res.sp_position = self._index, s.t, pos
            self._event("sp", s.t, pressure_pa=s.pressure, position_m=pos)
        elif ev == CP:
            drv.stop()
            self.state = FragileState.HOLD
            d = self.detector
            res.cp_index, res.cp_time, res.cp_pressure = self._index, s.t, s.pressure
            res.cp_position, res.cp_delta_rmse = pos, d.cp_delta_rmse
            res.stop_time, res.stop_position, res.stop_pressure = s.t, pos, s.pressure
            self._hold_until = s.t + self.params.hold
            self._event("cp", s.t, pressure_pa=s.pressure, position_m=pos, delta_rmse_pa=d.cp_delta_rmse)
            est = self.params.hold_estimate(s.pressure)
            res.hold_estimate = est
            if est < (self.params.hold_required or 0.0):
                msg = (
                    f"the grasp at the change point resists about {est:.3g} N (p = {s.pressure / 1e3:.2f} kPa), "
                    f"below the required {self.params.hold_required:.3g} N (weight x safety factor)"
                )
                self._finish(FragileState.STOPPED, StopReason.INSUFFICIENT_HOLD, s.t, "hold_check", msg)
            return self.state
        if max(s.position) >= self.params.stroke_limit:
            drv.stop()
            res.stop_time, res.stop_position, res.stop_pressure = s.t, pos, s.pressure
            msg = f"stroke {pos * 1e3:.2f} mm reached the limit {self.params.stroke_limit * 1e3:.2f} mm without a CP"
            self._finish(FragileState.STOPPED, "no_cp", s.t, "stroke_limit", msg)
        return self.state

    def _safe_stop(self) -> None:
        try:
            self.driver.stop()
        except Exception as e:  # the stop must not hide the reason
            log.error("driver.stop() failed: %s", e)

    def run(self, max_time: float | None = None) -> FragileGraspResult:
        """Run to ``DONE``/``STOPPED``. ``max_time`` [s of driver time since start] bounds the loop
        (default: time to cover the stroke limit at ``speed``, plus baseline, hold and 10 s)."""
        if not self._started:
            self.start()
        p = self.params
        budget = max_time if max_time is not None else p.stroke_limit / p.speed + p.detector.baseline + p.hold + 10.0
        n_max = int(budget / self.driver.period) + 1
        for _ in range(n_max):
            if self.tick() in (FragileState.DONE, FragileState.STOPPED):
                break
        else:
            self._safe_stop()
            msg = f"still running after {budget:.3g} s of driver time"
            self._finish(FragileState.STOPPED, StopReason.TIMEOUT, math.nan, "time_budget", msg)
        if self.result.stop_reason == StopReason.INSUFFICIENT_HOLD:
            self.result.stop_position = self.result.final_position
        if self.state is FragileState.DONE:
            # the stop ends where the decelerating fingers came to rest
            self.result.stop_position = self.result.final_position
        return self.result


def params_from_plan(plan: Any, *, start_gap: float | None = None) -> FragileGraspParams:
    """Controller parameters from a ``fragile`` :class:`~graspopt.planning.result.Plan`.

    ``start_gap`` [m] (when the actual gap differs from the planned one) shifts the stroke limit by the
    difference, so the safety bound stays the same pushing distance past contact.
    """
    si, v = plan.si, plan.values
    limit = si["stroke_limit"]
    if start_gap is not None:
        limit += start_gap - si["start_gap"]
    return FragileGraspParams(
        speed=si["approach_speed"],
        stroke_limit=limit,
        hold=si["hold"],
        fluid_p0=si["fluid_p0"],
        detector=DetectorConfig(
            beta=v["beta"],
            threshold=v["threshold_kpa"] * 1e3,
            baseline=v["baseline_s"],
            min_samples=v["min_samples"],
            method=v.get("detector", "drmse"),
        ),
        hold_area=si.get("hold_area"),
        hold_shear=si.get("hold_shear_min"),
        friction=si.get("friction"),
        hold_required=si.get("hold_required"),
    )


def plan_law(plan: Any) -> str:
    """The contact law the plan was evaluated on (``details["contact_law"]``; plans from before it was
    recorded: ``"wrap"``), so the simulated object is the one the planner reasoned about."""
    details = getattr(plan, "details", None) or {}
    return str(details.get("contact_law", "wrap"))


def simulate_fragile_grasp(
    problem: Any,
    plan: Any,
    *,
    seed: int | None = 0,
    sensor: Any = None,
    start_gap: float | None = None,
    t0: float = 1.0e4,
    record: bool = False,
) -> tuple[FragileGraspResult, dict[str, Any], Any]:
    """One closed-loop fragile grasp on the simulated gripper: ``(result, truth, recorder or None)``.

    ``problem`` is a ``fluid-gripper``/``fragile-grasp`` problem and ``plan`` its fragile plan; ``sensor`` a
    :class:`~graspopt.execution.sim.SensorModel` (default: the task's sample rate); ``start_gap`` [m]
    overrides the task's gap (the stroke limit shifts with it). ``truth`` is the plant's ground truth after
    the run, plus ``stop_distance_m`` (pushing distance since contact where the fingers came to rest).
    """
    from graspopt.execution.sim import FragileObjectPlant, SensorModel, SimulatedGripper
    from graspopt.io.logs import LogRecorder
    from graspopt.mechanics.fluid_fingertip import FluidFingertip

    gap = problem.task.start_gap if start_gap is None else start_gap
    plant = FragileObjectPlant(
        problem.object.to_object(),
        gap=gap,
        fingertip=FluidFingertip(radius=problem.gripper.fingertip_radius),
        law=plan_law(plan),
    )
    drv = SimulatedGripper(
        plant,
        sensor=sensor or SensorModel(sample_rate=problem.task.sample_rate),
        fluid_p0=plan.si["fluid_p0"],
        t0=t0,
        seed=seed,
    )
    rec = LogRecorder(capacity=1 << 15) if record else None
    hook = (lambda i, s: rec.append(s.t, (s.pressure / 1e3) * 1e3, s.position[0])) if rec is not None else None
    res = FragileGrasp(drv, params_from_plan(plan, start_gap=gap), on_sample=hook).run()
    drv.close()
    truth = plant.truth()
    truth["stop_distance_m"] = None if res.final_position is None else res.final_position - gap
    return res, truth, rec
