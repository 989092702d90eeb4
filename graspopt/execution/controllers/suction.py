"""SuctionGrasp: the STU hand's suction grasp as a state machine over a Driver.

States (paper 3 Sec. 2.1: pump → solenoid valve → cups, MCU reads the vacuum):

``CLOSE``
    close the fingers to ``close_stroke`` at ``close_speed`` (the cups press onto the object);
    done when within ``position_tol`` of the target; ``close_timeout`` → stop ``TIMEOUT``.
``VACUUM``
    open the valve at ``vacuum_level``; the seal is made once the vacuum exceeds ``seal_threshold`` within
    ``seal_timeout`` (else stop ``TIMEOUT``: no seal, e.g. a missed object or a leak).
``LIFT``
    announce ``on_phase("lift")`` (the arm lifts) and hold for ``hold_time``; a vacuum below
    ``loss_threshold`` for ``loss_ticks`` consecutive samples is a seal loss → stop ``SEAL_LOSS``.
``DONE``
    outcome ``"grasped"``.
``STOPPED``
    outcome ``"stopped"`` with ``stop_reason`` (a :class:`~graspopt.execution.safety.StopReason` value);
    safety stops raised by a :class:`~graspopt.execution.safety.SafetyLayer` land here with their reason.

On a stop the controller calls ``driver.stop()`` and leaves the valve as it is (a partly sealed object is
not let go on purpose). Work per tick is O(1): one ``read`` and a few comparisons. Timing uses the driver
clock of the samples. ``on_sample(sample)`` (e.g. a log writer) sees every fresh sample, ``on_phase(name)``
each phase change (``"close"``, ``"vacuum"``, ``"lift"``, ``"done"``, ``"stopped"``).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from graspopt._validate import positive
from graspopt.errors import InvalidInput
from graspopt.execution.controllers.base import GraspResult, TickController
from graspopt.execution.driver import Driver, Sample
from graspopt.execution.safety import StopReason

__all__ = [
    "SuctionState",
    "SuctionGraspParams",
    "GraspResult",
    "SuctionGrasp",
    "suction_params_from_plan",
    "suction_pull_capacity",
]

log = logging.getLogger(__name__)


class SuctionState(StrEnum):
    CLOSE = "close"
    VACUUM = "vacuum"
    LIFT = "lift"
    DONE = "done"
    STOPPED = "stopped"


@dataclass(frozen=True)
class SuctionGraspParams:
    """Parameters of :class:`SuctionGrasp` (SI). The lead maps a Plan's values into these."""

    close_stroke: float = 22e-3  # [m]
    close_speed: float = 10e-3  # [m/s]
    close_timeout: float = 5.0  # [s]
    position_tol: float = 0.2e-3  # [m]
    vacuum_level: float = 60e3  # [Pa] regulated level (≤ the pump's 80 kPa)
    seal_threshold: float = 40e3  # [Pa]
    seal_timeout: float = 1.0  # [s]
    loss_threshold: float = 30e3  # [Pa]
    loss_ticks: int = 5
    hold_time: float = 1.0  # [s] after lift before "grasped"

    def __post_init__(self) -> None:
        for name, unit in (
            ("close_stroke", "mm"),
            ("close_speed", "mm_per_s"),
            ("close_timeout", "s"),
            ("position_tol", "mm"),
            ("vacuum_level", "kPa"),
            ("seal_threshold", "kPa"),
            ("seal_timeout", "s"),
            ("loss_threshold", "kPa"),
            ("hold_time", "s"),
        ):
            positive(getattr(self, name), name, unit)
        if self.seal_threshold > self.vacuum_level:
            raise InvalidInput(
                f"seal_threshold = {self.seal_threshold} Pa exceeds vacuum_level = {self.vacuum_level} Pa: "
                "the seal could never be detected",
                key="seal_threshold",
            )
        if self.loss_threshold > self.seal_threshold:
            raise InvalidInput("loss_threshold must be <= seal_threshold", key="loss_threshold")
        if self.loss_ticks < 1:
            raise InvalidInput(f"loss_ticks = {self.loss_ticks}: expected >= 1", key="loss_ticks")


class SuctionGrasp(TickController):
    """Close → vacuum on → seal → lift → hold, over any :class:`~graspopt.execution.driver.Driver`."""

    NAME = "suction"
    DONE = SuctionState.DONE
    STOPPED = SuctionState.STOPPED

    def __init__(
        self,
        driver: Driver,
        params: SuctionGraspParams | None = None,
        *,
        on_phase: Callable[[str], None] | None = None,
        on_sample: Callable[[Sample], None] | None = None,
    ) -> None:
        super().__init__(driver, on_phase=on_phase, on_sample=on_sample)
        self.params = params or SuctionGraspParams()
        self._low = 0

    def _begin(self) -> None:
        self._enter(SuctionState.CLOSE, self._t)
        self.driver.command_position(self.params.close_stroke, self.params.close_speed)

    def _advance(self, s: Sample) -> None:
        t = self._t
        v = s.vacuum
        p = self.params
        st = self.state
        if st is SuctionState.CLOSE:
            x = 0.5 * (s.position[0] + s.position[1])
            if abs(x - p.close_stroke) <= p.position_tol:
                self._enter(SuctionState.VACUUM, t)
                self.driver.set_vacuum(True, p.vacuum_level)
            elif t - self._t_phase > p.close_timeout:
                self._stop(StopReason.TIMEOUT, f"stroke {x * 1e3:.2f} mm did not reach {p.close_stroke * 1e3:.2f} mm")
        elif st is SuctionState.VACUUM:
            if v >= p.seal_threshold:
                self._enter(SuctionState.LIFT, t)
            elif t - self._t_phase > p.seal_timeout:
                self._stop(
                    StopReason.TIMEOUT,
                    f"no seal: vacuum {v / 1e3:.1f} kPa < {p.seal_threshold / 1e3:.1f} kPa after {p.seal_timeout} s",
                )
        elif st is SuctionState.LIFT:
            if not v >= p.loss_threshold:  # NaN counts as low
                self._low += 1
                if self._low >= p.loss_ticks:
                    self._stop(StopReason.SEAL_LOSS, f"vacuum {v / 1e3:.1f} kPa < {p.loss_threshold / 1e3:.1f} kPa")
                    return
            else:
                self._low = 0
            if t - self._t_phase >= p.hold_time:
                self.result.outcome = "grasped"
                self._enter(SuctionState.DONE, t)


def suction_params_from_plan(
    plan: Any, *, vacuum_max: float = 80e3, margin: float = 1.5, **overrides: Any
) -> SuctionGraspParams:
    """Controller parameters from an STU ``half-enveloping`` :class:`~graspopt.planning.result.Plan`.

    The plan's vacuum ``v`` (``vacuum_kpa``) is the *least* vacuum that holds the object with its safety
    factor (paper 3 eqs. (10)-(18) / the SOCP). The controller regulates at ``level = min(margin·v,
    vacuum_max)`` [Pa] and calls the seal made once the vacuum has settled at ``0.95·level`` (a first-order
    pump only approaches its level; lifting on the settled vacuum rather than on ``v`` itself keeps a
    reading that is off by up to ``0.95·level − v`` from lifting an object that is not yet held), within
    ``seal_timeout`` (1 s, about 7 build-up time constants of the STU pump). A seal loss is a vacuum below
    ``min(v, 0.9·seal)`` while holding: the plan no longer certifies the hold. ``overrides`` set any field.
    """
    v = float(plan.values["vacuum_kpa"]) * 1e3
    positive(v, "vacuum_kpa", "kPa", owner=f"plan {plan.problem!r}")
    level = min(margin * v, vacuum_max)
    seal = 0.95 * level
    kw: dict[str, Any] = {
        "vacuum_level": level,
        "seal_threshold": seal,
        "loss_threshold": min(v, 0.9 * seal),
        "seal_timeout": 1.0,
        "close_speed": 20e-3,
    }
    kw.update(overrides)
    return SuctionGraspParams(**kw)


def suction_pull_capacity(problem: Any, plan: Any) -> tuple[float, float]:
    """Pull capacity of the planned grasp as ``(F1(0) [N], dF1/dP [N/Pa])``: paper 3 eq. (11) (BOHE) or (16)
    (SOHE) with the suction counted once (:func:`graspopt.mechanics.stu.geometry.f1_max_consistent`; the printed
    form counts it twice and sits above MuJoCo's pull-off) at the plan's contact angles, affine in the vacuum P
    (the SOCP plans with the exact cones; the closed form is the plant's reference)."""
    from graspopt.mechanics.stu import geometry as stu

    grip, obj = problem.gripper, problem.object
    cup_area = math.pi * grip.cup_radius**2
    fn = float(plan.values["normal_force_n"])
    if plan.values["mode"] == "bohe":
        angles = plan.details["contact_angles_rad"]
        phi = angles[0 : len(angles) // 2 : 2]  # right finger, one angle per cup set (as the planner)
    else:
        phi = [plan.values["alpha_rad"] / 2]
    f0 = stu.f1_max_consistent(obj.friction, fn, 0.0, cup_area, phi)
    f1 = stu.f1_max_consistent(obj.friction, fn, 1e3, cup_area, phi)
    return f0, (f1 - f0) / 1e3
