"""Physics plants for the suction and sheet controllers (and a linear test plant for protocol tests).

These plants exist so that :mod:`graspopt.execution.controllers.suction`, ``...sheet``, the safety layer,
the fault injector and the protocol emulators can be exercised against physics rather than scripted
numbers. They are deliberately small (O(1) work per step, no allocation on the hot path).

The plant interface
-------------------
A plant is any object with::

    reset() -> None
    step(t: float, dt: float, u: PlantInput) -> tuple[float, float]   # (pressure [Pa], vacuum [Pa])
    on_phase(name: str) -> None        # the arm/stage: "lift", "transfer", "place", ... (unknown names ignored)
    truth() -> dict[str, object]       # ground truth for tests (dropped, buckled, placed, ...)

``u`` (:class:`PlantInput`) carries the actuator state after kinematics: the finger stroke ``position`` [m]
(both fingers symmetric, closing positive, 0 = open), its ``velocity`` [m/s], the fingertip fluid's initial
gauge pressure ``fluid_p0`` [Pa] (after the pump's lag), the vacuum ``valve`` state and the regulated vacuum
``vacuum_level`` [Pa]. ``step`` advances the plant from ``t - dt`` to ``t`` and returns what the sensors see
(ideal: the driver adds no noise). A channel the gripper has no sensor for returns NaN. Optional hooks a
driver may call: ``inject_leak(conductance_ratio)`` (seal loss, used by the ``leak`` fault).

The arm or positioning stage (lift, move, lower) is outside the :class:`~graspopt.execution.driver.Driver`
protocol; controllers announce phases through an ``on_phase`` callback, and a plant reacts to them.

The one simulated driver over these plants is :class:`graspopt.execution.sim.SimulatedGripper` (sensor
noise, delay, quantisation, or :meth:`~graspopt.execution.sim.SimulatedGripper.ideal` sensors); the
fragile-object plant is :class:`graspopt.execution.sim.FragileObjectPlant`. Fingertip physics is the one of
:mod:`graspopt.mechanics.fluid_fingertip`; the sheet's is :mod:`graspopt.mechanics.sheet.strip` and
:mod:`graspopt.mechanics.sheet.grasp`.

Plants
------
- :class:`LinearContactPlant`: a *synthetic* linear pressure ramp p = p0 + k·max(0, x - x_c) (not a fingertip
  model: a signal with known slope for the protocol, safety and fault-injector tests).
- :class:`SuctionCupPlant`: the STU hand's cups (paper 3, Sec. 2.1 and eq. (10)): vacuum builds up with a time
  constant when the valve is open and the cups touch the object, leaks on seal loss, holds while the pull
  capacity (paper 3 eq. (11)/(16) with the suction counted once, affine in the vacuum; default the bare suction
  v·S·n) ≥ m·(g + a).
- :class:`SheetPlant`: the sheet of paper 2 between two fluid fingertips: pre-buckling, Euler buckling
  (eq. (1)), post-buckling from eq. (9) with A(δ) from eq. (6) (:mod:`graspopt.mechanics.sheet.strip`, tabulated),
  the fingertips as :class:`~graspopt.mechanics.fluid_fingertip.FluidFingertip` with the sheet-edge contact,
  the equilibrium of :func:`graspopt.mechanics.sheet.grasp.grasp_state` (law ``"eq9"``) solved per step.
- :class:`FingersOnlyPlant`: no sensors (NaN, NaN): finger kinematics only (the STU fingers next to a real
  vacuum board).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from graspopt._units import G0
from graspopt._validate import positive
from graspopt.errors import InvalidInput
from graspopt.mechanics.fluid_fingertip import DEFAULT_BULK_MODULUS, FluidFingertip, SheetEdgeContact
from graspopt.mechanics.sheet.strip import SheetProperties, force_ratio_eq9

__all__ = [
    "PlantInput",
    "Plant",
    "LinearContactPlant",
    "SuctionCupParams",
    "SuctionCupPlant",
    "SheetParams",
    "SheetPlant",
    "FingersOnlyPlant",
]

G = G0  # [m/s^2]


@dataclass(slots=True)
class PlantInput:
    """Actuator state handed to :meth:`Plant.step` (SI; see the module docstring)."""

    position: float = 0.0  # finger stroke [m], closing positive
    velocity: float = 0.0  # [m/s]
    fluid_p0: float = 0.0  # fingertip initial gauge pressure [Pa]
    valve: bool = False  # vacuum solenoid valve open
    vacuum_level: float = 80e3  # regulated vacuum magnitude [Pa]


class Plant(Protocol):
    """The plant interface (see the module docstring)."""

    def reset(self) -> None: ...

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]: ...

    def on_phase(self, name: str) -> None: ...

    def truth(self) -> dict[str, Any]: ...


def _first_order(x: float, target: float, dt: float, tau: float) -> float:
    """Exact discretisation of dx/dt = (target - x)/tau over dt."""
    if tau <= 0.0:
        return target
    return target + (x - target) * math.exp(-dt / tau)


class LinearContactPlant:
    """Fluid fingertip pressing a stiff object: p = p0 + k·max(0, x - x_c), plus a simple vacuum channel.

    ``contact_stroke`` x_c [m], ``stiffness`` k [Pa/m] (pressure rise per metre of stroke), vacuum: first-order
    towards ``vacuum_level`` (valve open) or 0 (closed) with ``vacuum_tau`` [s]. Set ``vacuum=False`` for a
    gripper without a vacuum sensor (returns NaN).
    """

    def __init__(
        self, contact_stroke: float = 5e-3, stiffness: float = 4e5, *, vacuum_tau: float = 0.1, vacuum: bool = True
    ) -> None:
        positive(stiffness, "stiffness", "Pa/m")
        self.contact_stroke = float(contact_stroke)
        self.stiffness = float(stiffness)
        self.vacuum_tau = float(vacuum_tau)
        self.has_vacuum = vacuum
        self.reset()

    def reset(self) -> None:
        self._vac = 0.0

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]:
        pen = u.position - self.contact_stroke
        p = u.fluid_p0 + (self.stiffness * pen if pen > 0.0 else 0.0)
        if not self.has_vacuum:
            return p, math.nan
        self._vac = _first_order(self._vac, u.vacuum_level if u.valve else 0.0, dt, self.vacuum_tau)
        return p, self._vac

    def pressure_at(self, position: float, p0: float) -> float:
        """Static pressure [Pa] at stroke ``position`` [m] with initial pressure ``p0`` [Pa]."""
        pen = position - self.contact_stroke
        return p0 + (self.stiffness * pen if pen > 0.0 else 0.0)

    def on_phase(self, name: str) -> None:
        return None

    def truth(self) -> dict[str, Any]:
        return {"vacuum": self._vac}


@dataclass(frozen=True)
class SuctionCupParams:
    """STU-hand suction parameters (SI).

    - ``contact_stroke`` [m]: finger stroke at which the cups touch the object.
    - ``cup_area`` S [m²] of one cup; ``cups`` n in contact (paper 3: each set has two cups).
    - ``pump_max`` [Pa]: the mini pump's best vacuum (paper 3 Sec. 2.1: −80 kPa → 80e3).
    - ``tau_build`` [s]: vacuum build-up time constant with the cups sealed; ``tau_release`` [s] venting with
      the valve closed; ``open_vacuum`` [Pa]: what the sensor sees with the valve open and no seal.
    - ``mass`` [kg] of the object and ``lift_accel`` [m/s²] of the lift, which lasts ``lift_time`` [s].
    - ``pull_base`` [N] and ``pull_per_pa`` [N/Pa]: the pull capacity F(v) = pull_base + pull_per_pa·v
      (paper 3 eq. (11)/(16) is affine in the vacuum: :func:`graspopt.mechanics.stu.geometry.f1_max_consistent`); ``None``
      (default) means the bare suction of the cups in contact, F = v·S·n.
    """

    contact_stroke: float = 20e-3
    cup_area: float = math.pi * 0.005**2
    cups: int = 4
    pump_max: float = 80e3
    tau_build: float = 0.15
    tau_release: float = 0.05
    open_vacuum: float = 1.5e3
    mass: float = 0.42
    lift_accel: float = 2.0
    lift_time: float = 0.3
    pull_base: float | None = None
    pull_per_pa: float | None = None

    def __post_init__(self) -> None:
        if (self.pull_base is None) != (self.pull_per_pa is None):
            raise InvalidInput("pull_base and pull_per_pa: give both or neither", key="pull_base")
        if self.pull_per_pa is not None and not (math.isfinite(self.pull_per_pa) and self.pull_per_pa >= 0):
            raise InvalidInput(f"pull_per_pa = {self.pull_per_pa!r}: expected >= 0 N/Pa", key="pull_per_pa")
        for name, unit in (("cup_area", "mm2"), ("pump_max", "kPa"), ("tau_build", "s"), ("tau_release", "s")):
            positive(getattr(self, name), name, unit)
        if self.cups < 1:
            raise InvalidInput(f"cups = {self.cups}: expected >= 1", key="cups", value=self.cups, expected=">= 1")
        if self.mass < 0:
            raise InvalidInput(f"mass = {self.mass}: expected >= 0 kg", key="mass", value=self.mass)


class SuctionCupPlant:
    """Suction cups of the STU hand against an object.

    Model (interpretation of paper 3 Sec. 2.1 and eq. (10), documented here):

    - The cups touch the object when the stroke reaches ``contact_stroke``; touching cups seal.
    - Valve open and sealed: the vacuum v follows dv/dt = (v_ss - v)/tau_build with
      v_ss = min(level, pump_max) · 1/(1 + g_leak), g_leak the leak conductance relative to the pump's
      (0 when the seal is good; :meth:`inject_leak` sets it). Valve open without a seal: v → ``open_vacuum``
      (flow through the open cups) with ``tau_release``. Valve closed: v → 0 with ``tau_release``.
    - Holding force F_hold(v) (:meth:`holding_force`: the params' pull capacity, default v·S·n). After ``on_phase("lift")`` the load is
      m·(g + a) during ``lift_time`` and m·g after; the object detaches (drops) when F_hold < load.
      A dropped object leaves the cups open: the seal is lost for good.
    - No fluid-pressure sensor: pressure is NaN.
    """

    def __init__(self, params: SuctionCupParams | None = None) -> None:
        self.p = params or SuctionCupParams()
        self.reset()

    def reset(self) -> None:
        self._vac = 0.0
        self._leak = 0.0
        self._lift_t: float | None = None
        self._t = 0.0
        self.dropped = False
        self.lifted = False
        self.max_load = 0.0
        self.min_margin = math.inf  # min over lifted time of F_hold - load [N]

    def inject_leak(self, conductance_ratio: float = 50.0) -> None:
        """Seal loss: a leak whose conductance is ``conductance_ratio`` times the pump's."""
        self._leak = max(0.0, float(conductance_ratio))

    def on_phase(self, name: str) -> None:
        if name == "lift" and self._lift_t is None:
            self._lift_t = self._t
            self.lifted = True

    def holding_force(self, vacuum: float) -> float:
        """Pull capacity [N] at a vacuum magnitude ``vacuum`` [Pa]: ``pull_base + pull_per_pa·v`` (paper 3
        eq. (11)/(16), suction counted once) or, by default, the suction pull v·S·n (eq. (10), pull term)."""
        p = self.p
        if p.pull_per_pa is not None:
            return p.pull_base + p.pull_per_pa * vacuum  # type: ignore[operator]
        return vacuum * p.cup_area * p.cups

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]:
        p = self.p
        self._t = t
        sealed = (not self.dropped) and u.position >= p.contact_stroke
        if u.valve and sealed:
            level = u.vacuum_level if u.vacuum_level < p.pump_max else p.pump_max
            target = level / (1.0 + self._leak)
            tau = p.tau_build
        elif u.valve:
            target, tau = p.open_vacuum, p.tau_release
        else:
            target, tau = 0.0, p.tau_release
        self._vac = _first_order(self._vac, target, dt, tau)
        if self._lift_t is not None and not self.dropped:
            load = p.mass * (G + (p.lift_accel if t - self._lift_t < p.lift_time else 0.0))
            if load > self.max_load:
                self.max_load = load
            margin = self.holding_force(self._vac) - load
            if margin < self.min_margin:
                self.min_margin = margin
            if margin < 0.0 or not sealed:
                self.dropped = True
        return math.nan, self._vac

    def truth(self) -> dict[str, Any]:
        return {
            "dropped": self.dropped,
            "lifted": self.lifted,
            "held": self.lifted and not self.dropped,
            "vacuum": self._vac,
            "max_load": self.max_load,
            "min_margin": self.min_margin,
            "fractured": False,
        }


class FingersOnlyPlant:
    """Finger kinematics only: no fluid or vacuum sensor (returns NaN, NaN). The STU fingers of
    ``graspopt run --driver serial://`` (the vacuum comes from the board)."""

    def reset(self) -> None:
        return None

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]:
        return math.nan, math.nan

    def on_phase(self, name: str) -> None:
        return None

    def truth(self) -> dict[str, Any]:
        return {"fractured": False}


@dataclass(frozen=True)
class SheetParams:
    """Thin sheet pinched at its edges (paper 2; defaults: the PET sheet 70 × 100 × 0.41 mm, E = 3 GPa).

    ``length`` l0 [m] between the contacts, ``width`` b and ``thickness`` h [m], ``youngs_modulus`` E [Pa],
    ``dissipation`` f_dis/f_cr (the force drop at buckling, paper 2 Fig. 4; 0 = the conservative elastica
    limit, the problem files' default), ``contact_stroke`` [m] per finger where the tips touch the sheet's
    edges, ``friction`` μ of the tip/sheet contact, ``mass`` [kg] of the sheet and ``transfer_accel`` [m/s²]
    of the transfer motion.
    """

    length: float = 0.100
    width: float = 0.070
    thickness: float = 0.41e-3
    youngs_modulus: float = 3e9
    dissipation: float = 0.4
    contact_stroke: float = 5e-3
    friction: float = 0.5
    mass: float = 0.070 * 0.100 * 0.41e-3 * 1380.0
    transfer_accel: float = 5.0

    def __post_init__(self) -> None:
        for name, unit in (("length", "mm"), ("width", "mm"), ("thickness", "mm"), ("youngs_modulus", "MPa")):
            positive(getattr(self, name), name, unit)
        if not 0.0 <= self.dissipation < 1.0:
            raise InvalidInput(f"dissipation = {self.dissipation}: expected in [0, 1)", key="dissipation")

    @property
    def properties(self) -> SheetProperties:
        """The sheet for :mod:`graspopt.mechanics.sheet.strip` / :mod:`~graspopt.mechanics.sheet.grasp`."""
        return SheetProperties(self.length, self.width, self.thickness, self.youngs_modulus)

    @property
    def critical_load(self) -> float:
        """Euler buckling load f_cr = π²EI/l0² [N], I = b h³/12 (paper 2, eq. (1))."""
        return self.properties.f_cr


class SheetPlant:
    """A thin sheet between two fluid fingertips (paper 2), both fingers closing symmetrically.

    Stroke: the total approach of the tips from first contact is S = 2·(x − ``contact_stroke``) (the
    ``stroke`` δ_dsp of :mod:`graspopt.mechanics.sheet.grasp`). It splits into S = δ + 2d + N/k_ax
    (bending end-shortening δ, indentation d of each tip, axial compression N/k_ax) with the grasp force
    N = F_tip(d) — the equilibrium of :func:`~graspopt.mechanics.sheet.grasp.grasp_state`, law ``"eq9"``:

    - before buckling δ = 0 (the straight sheet), until N reaches f_cr (eq. (1));
    - at buckling the force drops to f_b = f_cr − f_dis (``dissipation``·f_cr, paper 2 eq. (7));
    - after buckling N = P(δ) = f_b · (1 + (πA(δ)/l0)²/8) (eq. (9)), A(δ) from the arc length (6)
      (:func:`graspopt.mechanics.sheet.strip.force_ratio_eq9`, tabulated on a grid of δ at construction);
    - when δ returns to 0 on opening the sheet straightens (pre-buckling branch again).

    The tip is the shared :class:`~graspopt.mechanics.fluid_fingertip.FluidFingertip` (radius, K, V0) with
    the :class:`~graspopt.mechanics.fluid_fingertip.SheetEdgeContact` (membrane wrap) of the sheet's edge; its area and
    displaced volume are tabulated once (independent of p0), so F(d, p0) = (p0 + K ΔV(d)/V0)·A(d) costs two
    table lookups. Each step solves the equilibrium for d by safeguarded Newton from the previous d
    (typically 1–3 iterations). Table error: < 1e-4 relative against ``grasp_state`` (tested).

    The instrumented fingertip's fluid pressure p = p0 + K ΔV(d)/V0 is the sensor signal. Phases:
    ``"transfer"`` computes, once, the resistible force of the bent sheet at the current stroke and p0
    (:func:`graspopt.mechanics.sheet.grasp.resistible_force`, the loaded elastica with friction μ) and the
    sheet slips (lost, tips spring back to d = 0) if the inertial load m·(g + a) exceeds it, or later if the
    grasp force falls below the force at which it was computed by more than the load margin (simplified:
    N < load/(2μ)); ``"place"`` puts the sheet on the table; contact lost while placing = placed.
    """

    def __init__(
        self,
        params: SheetParams | None = None,
        tip: FluidFingertip | None = None,
        *,
        n_tip: int = 4000,
        n_delta: int = 600,
        delta_max_ratio: float = 0.9,
    ) -> None:
        self.p = p = params or SheetParams()
        self.tip = tip or FluidFingertip(bulk_modulus=DEFAULT_BULK_MODULUS)
        self.geometry = SheetEdgeContact(p.thickness)
        self.sheet = p.properties
        self.f_cr = self.sheet.f_cr
        self.f_b = self.f_cr * (1.0 - p.dissipation)
        self.k_ax = self.sheet.axial_stiffness
        self._kv = self.tip.volume_stiffness
        r = self.tip.radius
        self._d_max = 0.999 * r
        ds = np.linspace(0.0, self._d_max, n_tip)
        self._dd = float(ds[1])
        self._inv_dd = 1.0 / self._dd
        self._area = self.geometry.area(ds, r).tolist()
        self._vol = self.geometry.volume(ds, r).tolist()
        # post-buckling law P(δ)/f_b on a uniform δ grid (eq. (9) with eq. (6))
        l0 = p.length
        deltas = np.linspace(0.0, delta_max_ratio * l0, n_delta)
        ratio = [1.0] + [force_ratio_eq9(float(x), l0) for x in deltas[1:]]
        self._delta_grid = deltas.tolist()
        self._ratio = ratio
        self._ddelta = float(deltas[1])
        self.reset()

    # tabulated fingertip ---------------------------------------------------------------------------------
    def _tip(self, d: float, p0: float) -> tuple[float, float, float]:
        """(pressure [Pa], force [N], dF/dd [N/m]) of one tip at indentation ``d`` [m]."""
        f = d * self._inv_dd
        i = int(f)
        n = len(self._area) - 1
        if i >= n:
            i, f = n - 1, float(n)
        w = f - i
        a0, a1 = self._area[i], self._area[i + 1]
        v0, v1 = self._vol[i], self._vol[i + 1]
        area = a0 + (a1 - a0) * w
        vol = v0 + (v1 - v0) * w
        press = p0 + self._kv * vol
        # dF/dd = (K/V0) A² + p dA/dd  (fluid_fingertip module docstring)
        dk = self._kv * area * area + press * (a1 - a0) * self._inv_dd
        return press, press * area, dk

    def _delta_of_force(self, force: float) -> tuple[float, float]:
        """Inverse of the post-buckling law: (δ [m], dδ/dN [m/N]); δ = 0 below f_b."""
        r = force / self.f_b
        rat = self._ratio
        if r <= 1.0:
            return 0.0, 0.0
        lo, hi = 0, len(rat) - 1
        if r >= rat[hi]:
            lo = hi - 1
        else:
            while hi - lo > 1:
                mid = (lo + hi) >> 1
                if rat[mid] <= r:
                    lo = mid
                else:
                    hi = mid
        slope = (rat[lo + 1] - rat[lo]) / self._ddelta  # d ratio / d δ
        delta = self._delta_grid[lo] + (r - rat[lo]) / slope
        return delta, 1.0 / (slope * self.f_b)

    def _solve(self, stroke: float, p0: float, buckled: bool) -> float:
        """Indentation d [m] with stroke = δ(N) + 2d + N/k_ax, N = F_tip(d) (δ ≡ 0 if not ``buckled``)."""
        lo, hi = 0.0, min(0.5 * stroke, self._d_max)
        d = min(max(self.d, lo), hi)
        for _ in range(30):
            _, f, k = self._tip(d, p0)
            if buckled:
                delta, ddn = self._delta_of_force(f)
            else:
                delta, ddn = 0.0, 0.0
            g = delta + 2.0 * d + f / self.k_ax - stroke
            if abs(g) < 1e-10:
                break
            if g > 0.0:
                hi = d
            else:
                lo = d
            dg = ddn * k + 2.0 + k / self.k_ax
            dn = d - g / dg
            d = dn if lo < dn < hi else 0.5 * (lo + hi)
            if hi - lo < 1e-12:
                break
        return d

    def equilibrium(self, stroke: float, p0: float, buckled: bool) -> tuple[float, float, float]:
        """(force N [N], end-shortening δ [m], indentation d [m]) at total ``stroke`` [m] on the chosen branch."""
        d = self._solve(stroke, p0, buckled)
        _, f, _ = self._tip(d, p0)
        delta = self._delta_of_force(f)[0] if buckled else 0.0
        return f, delta, d

    # plant interface ---------------------------------------------------------------------------------
    def reset(self) -> None:
        self.buckled = False
        self.buckle_stroke: float | None = None
        self.buckle_time: float | None = None
        self.d = 0.0
        self.force = 0.0
        self.delta = 0.0
        self._phase = "grasp"
        self.dropped = False
        self.placed = False
        self.max_force = 0.0
        self.resistible: float | None = None
        self._transfer_pending = False

    def on_phase(self, name: str) -> None:
        if name in ("transfer", "place"):
            self._phase = name
            if name == "transfer" and self.resistible is None:
                self._transfer_pending = True

    def _resistible(self, stroke: float, p0: float) -> float:
        from graspopt.errors import GraspOptError
        from graspopt.mechanics.sheet.grasp import FluidSheetFingertip, resistible_force

        try:
            tip = FluidSheetFingertip(self.tip.with_pressure(max(p0, 0.0)), self.p.thickness)
            return resistible_force(self.sheet, tip, stroke, mu=self.p.friction).force
        except GraspOptError:  # no solution (e.g. not buckled): the simple cone criterion
            return 2.0 * self.p.friction * self.force

    def step(self, t: float, dt: float, u: PlantInput) -> tuple[float, float]:
        p0 = u.fluid_p0
        s = 2.0 * (u.position - self.p.contact_stroke)
        if self.dropped or s <= 0.0:
            self.d, self.force, self.delta = 0.0, 0.0, 0.0
            if s <= 0.0:
                self.buckled = False
                if self._phase == "place" and not self.dropped:
                    self.placed = True
            return p0, math.nan
        if self.placed:  # the sheet is on the table and released: the tips no longer hold it
            self.d, self.force = 0.0, 0.0
            return p0, math.nan
        if not self.buckled:
            f, delta, d = self.equilibrium(s, p0, False)
            if f >= self.f_cr:
                self.buckled = True
                if self.buckle_stroke is None:
                    self.buckle_stroke, self.buckle_time = u.position, t
            else:
                self.d, self.force, self.delta = d, f, 0.0
        if self.buckled:
            f, delta, d = self.equilibrium(s, p0, True)
            if delta <= 0.0 and f < self.f_b:  # straightened on opening
                self.buckled = False
                f, delta, d = self.equilibrium(s, p0, False)
            self.d, self.force, self.delta = d, f, delta
        if self.force > self.max_force:
            self.max_force = self.force
        if self._phase == "transfer":
            load = self.p.mass * (G + self.p.transfer_accel)
            if self._transfer_pending:
                self._transfer_pending = False
                self.resistible = self._resistible(s, p0)
            if (self.resistible is not None and load > self.resistible) or load > 2.0 * self.p.friction * self.force:
                self.dropped = True
                self.d, self.force = 0.0, 0.0
        return p0 + self._kv * self._tip_volume(self.d), math.nan

    def _tip_volume(self, d: float) -> float:
        f = d * self._inv_dd
        i = int(f)
        n = len(self._vol) - 1
        if i >= n:
            return self._vol[-1]
        w = f - i
        return self._vol[i] * (1.0 - w) + self._vol[i + 1] * w

    def truth(self) -> dict[str, Any]:
        return {
            "buckled": self.buckle_stroke is not None,
            "buckle_stroke": self.buckle_stroke,
            "buckle_time": self.buckle_time,
            "force": self.force,
            "max_force": self.max_force,
            "delta": self.delta,
            "resistible_force": self.resistible,
            "dropped": self.dropped,
            "placed": self.placed,
            "fractured": False,
        }
