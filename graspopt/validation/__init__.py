"""Independent checks of plans in a physics engine nobody here wrote (MuJoCo, ``pip install graspopt[mujoco]``).

:func:`validate` runs a plan's grasp state in the engine and ramps a load along each direction of the
required set until the object slips: a plan *holds* when every direction's simulated slip force is at
least ``hold_factor`` (0.9) times its planned force (the load at 1 mm of slide) and MuJoCo's first slip is at
least ``first_slip_factor`` (0.98) times the plan's certificate (``resistible_force_n``, every cup sticking). Modules: :mod:`.mujoco_sim` (engine settings, the
slip search), :mod:`.mujoco_stu` (the STU hand's scene from its URDF and the plan's state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from graspopt.errors import InvalidInput

__all__ = [
    "Validation",
    "validate",
    "check_budget",
    "worst_sim_seconds",
    "ENGINES",
    "STARTS",
    "SKINS",
    "HOLD_FACTOR",
    "FIRST_SLIP_FACTOR",
    "MAX_SIM_S",
]

ENGINES = ("mujoco",)
STARTS = ("open", "hold")
#: the skin in the scene (:class:`Validation`'s ``skin``): the object's friction, or frictionless as in the planner
SKINS = ("friction", "frictionless")
HOLD_FACTOR = 0.9
#: MuJoCo's first slip must reach this fraction of the certificate (issue 23: certificates never above first slip)
FIRST_SLIP_FACTOR = 0.98
#: the time limit of one validation, in simulated seconds (0.5 ms steps: 2.4 M steps, about 45 min of wall
#: time on the 2-core reference host at its slowest; the shipped STU problems need 18-80 s at the defaults)
MAX_SIM_S = 1200.0
#: the cup motion of the first slip [mm] (``simulate_directions(first_slip_mm=...)``'s default): --slip-mm's floor
FIRST_SLIP_MM = 0.1


def worst_sim_seconds(
    planned: list[float],
    rate: float,
    *,
    fast_rate: float = 3.0,
    fast_fraction: float = 0.8,
    cap_factor: float = 2.5,
    settle_s: float = 1.0,
) -> float:
    """The longest a validation can simulate [s] for directions of ``planned`` forces [N] at ``rate`` [N/s]:
    the settle, then per direction a fast ramp to ``fast_fraction`` x plan that slipped, and the slow ramp
    again from zero up to the cap (``max(cap_factor x plan, 1 N)``), as
    :func:`graspopt.validation.mujoco.sim.ramp_until_slip` does at worst."""
    return settle_s + sum(fast_fraction * p / fast_rate + max(cap_factor * p, 1.0) / rate for p in planned)


def check_budget(state: Any, dirs: list[tuple], rate: float, slip_mm: float) -> None:
    """InvalidInput (exit 2) for a ramp rate whose worst case (:func:`worst_sim_seconds`) is beyond
    :data:`MAX_SIM_S`, naming the least rate that fits, and for a slip threshold at or below the first-slip
    distance :data:`FIRST_SLIP_MM` (a chosen floor: the planner's lips stretch 0.3-0.4 mm at the shipped plans'
    loads, ``planned / (cups x tangential stiffness)``, so thresholds near it measure compliance, not sliding)."""
    planned = [float(d[2]) for d in dirs]
    need = worst_sim_seconds(planned, rate)
    if need > MAX_SIM_S:
        fixed = worst_sim_seconds(planned, math.inf)
        least = sum(max(2.5 * p, 1.0) for p in planned) / max(MAX_SIM_S - fixed, 1e-9)
        raise InvalidInput(
            f"--rate-n-per-s {rate:g}: the ramps of this plan ({len(planned)} directions, {sum(planned):.3g} N planned "
            f"in all, up to 2.5 x plan) could need {need:.3g} s of simulated time, beyond the limit of "
            f"{MAX_SIM_S:g} s; expected a rate >= {least:.3g} N/s",
            key="--rate-n-per-s",
            value=rate,
            expected=f">= {least:.3g} N/s",
        )
    if not slip_mm > FIRST_SLIP_MM:
        raise InvalidInput(
            f"--slip-mm {slip_mm:g}: at or below the {FIRST_SLIP_MM:g} mm of cup motion that is the first slip "
            "(every ramp records it), a slide cannot be told from the first slip or from the lips' elastic stretch; "
            f"expected a slip threshold > {FIRST_SLIP_MM:g} mm (default 1)",
            key="--slip-mm",
            value=slip_mm,
            expected=f"> {FIRST_SLIP_MM:g} mm",
        )


@dataclass
class Validation:
    """``engine``, ``ok`` (every direction holds at ``hold_factor`` x plan), ``directions``
    (:class:`graspopt.validation.mujoco.stu.DirectionResult`) and ``facts`` of the settled state."""

    engine: str
    problem: str
    hold_factor: float
    directions: list[Any]
    facts: dict[str, Any] = field(default_factory=dict)
    #: per direction name: the planner's model beyond first slip at the same slip distance
    #: (:func:`graspopt.planning.stu.slip_plan.plan_slip_forces`) [N], next to the engine's
    model_slip_n: dict[str, float] = field(default_factory=dict)
    first_slip_factor: float = FIRST_SLIP_FACTOR
    #: where the scene starts: ``"open"`` (the open hand winds its spool, cups seal on contact) or ``"hold"``
    start: str = "hold"
    #: the board and skin's friction in the scene: ``"friction"`` (the object's, Coulomb) or ``"frictionless"``
    #: (the planner's statics' skin, :mod:`graspopt.mechanics.stu.body`: a like-for-like check of the certificate)
    skin: str = "friction"

    @property
    def ok(self) -> bool:
        """Both checks in every direction: the 1 mm slide at ``hold_factor`` x plan and the first slip at
        ``first_slip_factor`` x the certificate."""
        return all(
            d.ratio is not None
            and d.ratio >= self.hold_factor
            and d.first_slip_ratio is not None
            and d.first_slip_ratio >= self.first_slip_factor
            for d in self.directions
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "engine": self.engine,
            "problem": self.problem,
            "ok": self.ok,
            "hold_factor": self.hold_factor,
            "first_slip_factor": self.first_slip_factor,
            "start": self.start,
            "skin": self.skin,
            "formation": {k: self.facts.get("formation", {}).get(k) for k in ("cups_planned", "cups_sealed")},
            "directions": [
                {
                    "name": d.name,
                    "direction": list(d.direction),
                    "resistible_force_n": d.resistible_force_n,
                    "sim_first_slip_n": d.sim_first_slip_n,
                    "first_slip_ratio": d.first_slip_ratio,
                    "first_slip_creep_mm": d.first_slip_creep_mm,
                    "planned_force_n": d.planned_force_n,
                    "sim_slip_force_n": d.sim_slip_force_n,
                    "ratio": d.ratio,
                    "model_slip_force_n": self.model_slip_n.get(d.name),
                    "status": d.status,
                    "sim_time_s": d.sim_s,
                }
                for d in self.directions
            ],
            "settled": self.facts,
        }


def validate(
    problem: Any,
    plan: Any = None,
    *,
    engine: str = "mujoco",
    hold_factor: float = HOLD_FACTOR,
    directions: list[str] | None = None,
    start: str = "open",
    skin: str = "friction",
    **options: Any,
) -> Validation:
    """Check ``plan`` (planned now if None) of an STU ``problem`` in ``engine``.

    ``start``: ``"open"`` (default: the hand starts open, the spool winds to the plan's stroke, cups seal where
    their lips reach the object, the finger body collides: :mod:`graspopt.validation.mujoco.stu`) or ``"hold"`` (the plan's wrap, every planned cup touching).
    ``skin``: ``"friction"`` (default: the board and skin touch the object with its friction) or ``"frictionless"``
    (the planner's statics' skin: the same model on both sides).
    ``directions`` restricts the check to those names of the plan's set; ``options`` go to
    :func:`graspopt.validation.mujoco.stu.simulate_directions` (``rate`` [N/s], ``slip_mm`` ...).
    Raises :class:`InvalidInput` for an unknown engine, a non-STU problem or a plan without the state.
    """
    if start not in STARTS:
        raise InvalidInput(f"--start {start!r}: expected one of {', '.join(STARTS)}", key="start", value=start)
    if skin not in SKINS:
        raise InvalidInput(f"--skin {skin!r}: expected one of {', '.join(SKINS)}", key="skin", value=skin)
    if engine not in ENGINES:
        raise InvalidInput(f"--engine {engine!r}: expected one of {', '.join(ENGINES)}", key="engine", value=engine)
    if getattr(problem.gripper, "kind", None) != "stu-hand":
        raise InvalidInput(
            f"{problem.source or problem.name}: [gripper] kind = {problem.gripper.kind!r}: validate checks STU "
            "plans only (expected 'stu-hand')",
            key="gripper.kind",
            value=problem.gripper.kind,
        )
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise InvalidInput(
            "--engine mujoco: the mujoco package is not installed (pip install 'graspopt[mujoco]')", key="engine"
        ) from None
    from graspopt.validation.mujoco.stu import hand_state_from_plan, plan_directions, simulate_directions

    if plan is None:
        import graspopt

        plan = graspopt.plan(problem)
    state = hand_state_from_plan(problem, plan)
    state.extra["start"] = start
    if skin == "frictionless":
        state.extra["body_friction"] = 0.0
    # scene options (graspopt.validation.mujoco.stu_scene)
    for key in ("rim_points", "lip_reach", "body_contact", "body_friction", "reach_mode", "impratio"):
        if key in options:
            state.extra[key] = options.pop(key)
    dirs = plan_directions(plan)
    if directions:
        known = [d[0] for d in dirs]
        bad = [n for n in directions if n not in known]
        if bad:
            raise InvalidInput(
                f"--direction {', '.join(bad)}: expected names of the plan's set ({', '.join(known)})",
                key="direction",
            )
        dirs = [d for d in dirs if d[0] in directions]
    check_budget(state, dirs, float(options.get("rate", 0.3)), float(options.get("slip_mm", 1.0)))
    results, facts = simulate_directions(state, dirs, **options)
    from graspopt.planning.stu.slip_plan import plan_slip_forces

    slip = plan_slip_forces(problem, plan, slip=float(options.get("slip_mm", 1.0)) * 1e-3)
    from graspopt.planning.stu.formed import NO_STATE_METHOD

    # as the plan: no load past a certificate beyond which the nonlinear statics have no state
    bound = {
        d["name"]: float(d["first_slip_force_n"])
        for d in plan.details.get("directions", [])
        if d.get("certificate_method") == NO_STATE_METHOD
    }
    model = {d[0]: min(slip[d[0]].force, bound.get(d[0], math.inf)) for d in dirs}
    facts["planned_tendon_tension_n"] = plan.values.get("tendon_tension_n")
    facts["planned_vacuum_kpa"] = plan.values.get("vacuum_kpa")
    facts["cup_model"] = plan.values.get("cup_model")
    return Validation(
        engine=engine,
        problem=problem.name,
        hold_factor=hold_factor,
        directions=results,
        facts=facts,
        model_slip_n=model,
        start=start,
        skin=skin,
    )
