"""Bent-sheet grasp planner (bent-sheet paper, Secs. II–IV), registered for ``("fluid-gripper", "sheet-grasp")``.

The decision — finger strokes and initial fluid pressure p0 maximising the resistible force inside the valid
regime — is the NLP of :mod:`graspopt.planning.sheet.nlp` (CasADi + IPOPT). This module turns it into a plan
with the Fig. 16 schedule, each phase evaluated on the same model:

- ``contact`` — soft (``p0_soft_kpa``) at the planned stroke: a small grasp force, the edge enveloped;
- ``transfer`` — stiff: the optimum's p0 (``transfer_tip = "fluid"``, the bag pumped up at the same finger
  position, which pushes each edge out of the bag by the indentation it loses) or the rigid core locked inside the
  fluid (``"rigid-core"``, the paper's variable-stiffness tip). The core locks each edge *where the soft phase left
  it*: its face stands at the soft phase's indentation behind the bag's apex (``core_depth_mm``), the sheet keeps
  its end-shortening and grasp force, and from then on the tip is rigid (no indentation, no envelopment). In the
  statics that is the rigid tip at the stroke ``δ_dsp − 2 d_soft`` (the same end distance); ``edge_shift_mm``
  (each edge's move between contact and transfer, from the two phases' statics) is 0 for it;
- ``place`` — stiff until the sheet touches the table (same as transfer: resist the impulse at touch);
- ``soften`` — soft again once the sheet touches, at the same stroke, to release the bending precisely;
- ``release`` — stroke 0, fingertips open.

``transfer_contact_ratio`` is the transfer phase's resistible force over the contact phase's (the paper's
stiff/soft contrast); ``fluid_transfer_contact_ratio`` the same with the fluid tip in transfer.

**Limits in every phase.** Each phase with the sheet held (contact, transfer, place, soften) is checked against the
same limits as the optimum: the bending strain and the end rotation at its resistible-force limit (``strain_allow``,
60°), its grasp force (``grasp_force_max_n``) and its initial pressure (``p0_min_kpa``–``p0_max_kpa``). A phase past
a limit makes the plan :class:`~graspopt.errors.Infeasible` (exit 1), the phase and the limit named. A soft-phase
pressure ``p0_soft_kpa`` outside the gripper's ``p0_min_kpa``–``p0_max_kpa`` is refused (exit 2), not clamped.
"""

from __future__ import annotations

import math
import time
from typing import Any

from graspopt.errors import Infeasible, InvalidInput, SolverFailed
from graspopt.io.problem import Problem
from graspopt.mechanics.sheet.grasp import (
    FluidSheetFingertip,
    VariableStiffnessFingertip,
    grasp_state,
    resistible_force,
)
from graspopt.planning.registry import register_planner
from graspopt.planning.result import Phase, Plan, Timings
from graspopt.planning.sheet.nlp import SheetGraspNLP, build_sheet_nlp

__all__ = ["plan_sheet", "phase_values", "check_phase_limits"]


def phase_values(nlp: SheetGraspNLP, stroke: float, p0: float, *, tip: str = "fluid") -> dict[str, Any]:
    """Values of one phase at stroke δ_dsp [m] with the fluid tip at ``p0`` [Pa] (``tip="fluid"``) or the rigid
    core locked (``"rigid-core"``): fluid phases through the NLP (same model as the plan), the rigid core through
    the scipy BVP (:func:`~graspopt.mechanics.sheet.grasp.resistible_force`, no tip compliance)."""
    sheet = nlp.sheet
    base: dict[str, Any] = {"fluid_pressure_kpa": p0 / 1e3, "tip": tip}
    if stroke <= 0:
        return {**base, "stroke_mm": 0.0, "grasp_force_n": 0.0, "deflection_mm": 0.0, "resistible_force_n": 0.0}
    if tip == "rigid-core":
        # the core locks the edges where the soft tip at p0 left them: the rigid tip at the same end distance
        soft = FluidSheetFingertip(nlp.tip.with_pressure(p0), sheet.thickness)
        g_soft = grasp_state(sheet, soft, stroke)
        core = VariableStiffnessFingertip(soft).locked()
        locked = stroke - 2.0 * g_soft.indentation
        try:
            rf = resistible_force(sheet, core, locked, mu=nlp.mu)
        except SolverFailed as exc:
            raise Infeasible(
                f"phase transfer: a rigid core locked at the soft phase's indentation {g_soft.indentation * 1e3:.3g} mm "
                f"(stroke {stroke * 1e3:.4g} mm, the sheet {'buckled' if g_soft.buckled else 'not yet buckled'}) gives "
                f"no loaded equilibrium: with the edges fixed a central load unloads the sheet at once ({exc})",
                group="transfer",
                problem=nlp,
            ) from exc
        g0 = grasp_state(sheet, core, locked)
        return {
            **base,
            "stroke_mm": stroke * 1e3,
            "grasp_force_n": g0.force,
            "deflection_mm": g0.deflection * 1e3,
            "resistible_force_n": rf.force,
            "end_angle_deg": rf.end_angle * 180 / math.pi,
            "bending_strain": rf.strain,
            "core_depth_mm": g_soft.indentation * 1e3,
            "edge_position_mm": (locked / 2.0 - g0.indentation) * 1e3,
        }
    sol = nlp.evaluate(stroke, p0, warm=False)
    g0 = grasp_state(sheet, FluidSheetFingertip(nlp.tip.with_pressure(p0), sheet.thickness), stroke)
    return {
        **base,
        "stroke_mm": stroke * 1e3,
        "grasp_force_n": g0.force,
        "deflection_mm": g0.deflection * 1e3,
        "resistible_force_n": sol.load if sol.success else None,
        "end_angle_deg": sol.end_angle * 180 / math.pi,
        "bending_strain": sol.strain,
        "binding": list(sol.binding),
        "edge_position_mm": (stroke / 2.0 - g0.indentation) * 1e3,
    }


_LIMIT_TEXT = {
    "bending_strain": ("bending strain at the resistible-force limit", "[task] strain_allow"),
    "end_angle": ("end rotation at the resistible-force limit", "the valid regime's end rotation"),
    "grasp_force": ("grasp force", "[gripper] grasp_force_max_n"),
    "pressure": ("initial fluid pressure", "[gripper] p0_min_kpa..p0_max_kpa"),
}


def check_phase_limits(name: str, values: dict[str, Any], limits: dict[str, float]) -> list[str]:
    """The limits phase ``name`` (its ``values``, user units) exceeds: strain and end rotation at its
    resistible-force limit, grasp force, initial pressure (``limits``: strain_allow, end_angle_deg,
    grasp_force_max_n, p0_min_kpa, p0_max_kpa). Each entry is one sentence naming the phase, value and limit."""
    out: list[str] = []
    tol = 1e-6
    strain = values.get("bending_strain")
    if strain is not None and strain > limits["strain_allow"] * (1 + tol):
        out.append(
            f"phase {name}: bending strain {strain * 100:.4g} % at its resistible-force limit exceeds "
            f"[task] strain_allow = {limits['strain_allow'] * 100:g} %"
        )
    ang = values.get("end_angle_deg")
    if ang is not None and ang > limits["end_angle_deg"] * (1 + tol):
        out.append(
            f"phase {name}: end rotation {ang:.4g} deg exceeds the valid regime's {limits['end_angle_deg']:g} deg"
        )
    # the grasp force: 0.1 % for the smoothing of the NLP's unloaded state (see plan_sheet)
    force = values.get("grasp_force_n")
    if force is not None and force > limits["grasp_force_max_n"] * (1 + 1e-3):
        out.append(
            f"phase {name}: grasp force {force:.4g} N exceeds [gripper] grasp_force_max_n = "
            f"{limits['grasp_force_max_n']:g} N"
        )
    if values.get("tip") == "fluid":
        p = values.get("fluid_pressure_kpa")
        if p is not None and not (limits["p0_min_kpa"] * (1 - tol) <= p <= limits["p0_max_kpa"] * (1 + tol)):
            out.append(
                f"phase {name}: initial fluid pressure {p:.4g} kPa outside [gripper] p0_min_kpa..p0_max_kpa = "
                f"{limits['p0_min_kpa']:g}..{limits['p0_max_kpa']:g} kPa"
            )
    return out


@register_planner("fluid-gripper", "sheet-grasp")
def plan_sheet(problem: Problem) -> Plan:
    """Plan a bent-sheet grasp: stroke and fluid pressure maximising the resistible force (see module).

    ``binding`` names the constraints active at the optimum (with a non-zero multiplier). The grasp force
    reported is the exact unloaded equilibrium; it may exceed ``grasp_force_max`` by the smoothing of state U
    (≤ 0.1 %).
    """
    t0 = time.perf_counter()
    nlp = build_sheet_nlp(problem)
    build_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    sol = nlp.solve(warm=False)
    if not sol.success:
        raise SolverFailed(
            f"IPOPT: {sol.status} (sheet-grasp, {problem.name}); no grasp meets the limits (stroke "
            f"{nlp.valid_strokes[0] * 1e3:g}-{nlp.valid_strokes[1] * 1e3:g} mm, p0, grasp force, end rotation, "
            f"crease strain {nlp.strain_allow:g})",
            status=sol.status,
            problem=nlp,
        )
    sheet = nlp.sheet
    p0_soft = problem.task.p0_soft
    if not (nlp.p0_min * (1 - 1e-12) <= p0_soft <= nlp.p0_max * (1 + 1e-12)):
        raise InvalidInput(
            f"{problem.source or problem.name}: [task] p0_soft_kpa = {p0_soft / 1e3:g}: expected within the gripper's "
            f"p0_min_kpa..p0_max_kpa = {nlp.p0_min / 1e3:g}..{nlp.p0_max / 1e3:g} kPa (the soft phases' pressure is "
            "not clamped)",
            key="p0_soft_kpa",
            value=p0_soft / 1e3,
        )
    g0 = grasp_state(sheet, FluidSheetFingertip(nlp.tip.with_pressure(sol.p0), sheet.thickness), sol.stroke)
    f_max = problem.gripper.grasp_force_max
    if g0.force > f_max * (1 + 1e-3):
        raise Infeasible(
            f"grasp force {g0.force:.4g} N at the optimum exceeds [gripper] grasp_force_max_n = {f_max:g} "
            f"beyond the 0.1 % smoothing tolerance",
            group="grasp_force_max",
            problem=nlp,
        )
    fluid_transfer = {
        "fluid_pressure_kpa": sol.p0 / 1e3,
        "tip": "fluid",
        "stroke_mm": sol.stroke * 1e3,
        "edge_position_mm": (sol.stroke / 2.0 - g0.indentation) * 1e3,
        "grasp_force_n": g0.force,
        "deflection_mm": g0.deflection * 1e3,
        "resistible_force_n": sol.load,
        "end_angle_deg": sol.end_angle * 180 / math.pi,
        "bending_strain": sol.strain,
        "binding": list(sol.binding),
    }
    stiff_tip = problem.task.transfer_tip
    transfer = fluid_transfer if stiff_tip == "fluid" else phase_values(nlp, sol.stroke, p0_soft, tip=stiff_tip)
    contact = phase_values(nlp, sol.stroke, p0_soft)
    phases = (
        Phase("contact", contact),
        Phase("transfer", transfer),
        Phase("place", dict(transfer)),
        Phase("soften", dict(contact)),
        Phase("release", phase_values(nlp, 0.0, p0_soft)),
    )
    limits = {
        "strain_allow": nlp.strain_allow,
        "end_angle_deg": nlp.end_angle_max * 180 / math.pi,
        "grasp_force_max_n": f_max,
        "p0_min_kpa": nlp.p0_min / 1e3,
        "p0_max_kpa": nlp.p0_max / 1e3,
    }
    broken = [msg for ph in phases if ph.name != "release" for msg in check_phase_limits(ph.name, ph.values, limits)]
    if broken:
        first = broken[0]
        raise Infeasible(
            f"{problem.source or problem.name}: " + "; ".join(broken),
            group=first.split(":")[0].removeprefix("phase "),
            problem=nlp,
        )
    # each edge's move between contact and transfer (statics of the two phases; 0 for a core locked in place)
    edge_shift = transfer["edge_position_mm"] - contact["edge_position_mm"]
    q_contact = contact["resistible_force_n"]
    ratio = transfer["resistible_force_n"] / q_contact if q_contact else None
    fluid_ratio = sol.load / q_contact if q_contact else None
    solve_s = time.perf_counter() - t1
    values = {
        "f_cr_n": sheet.f_cr,
        "stroke_mm": sol.stroke * 1e3,
        "fluid_pressure_kpa": sol.p0 / 1e3,
        "grasp_force_n": g0.force,
        "deflection_mm": g0.deflection * 1e3,
        "resistible_force_n": sol.load,
        "critical_grasp_force_n": sol.normal_force,
        "bending_strain": sol.strain,
        "end_angle_deg": sol.end_angle * 180 / math.pi,
        "contact_tilt_deg": sol.tilt * 180 / math.pi,
        "buckled": g0.buckled,
        "finger_strokes_mm": [sol.joint_strokes[0] * 1e3, sol.joint_strokes[1] * 1e3],
        "valid_stroke_mm": [nlp.valid_strokes[0] * 1e3, nlp.valid_strokes[1] * 1e3],
        "transfer_tip": stiff_tip,
        "transfer_contact_ratio": ratio,
        "fluid_transfer_contact_ratio": fluid_ratio,
    }
    return Plan(
        status="optimal",
        planner="sheet",
        problem=problem.name,
        values=values,
        si={
            "stroke": sol.stroke,
            "joint_strokes": list(sol.joint_strokes),
            "p0": sol.p0,
            "resistible_force": sol.load,
            "grasp_force": g0.force,
        },
        binding=sol.binding,
        residuals={"constraint_violation": sol.residual},
        timings=Timings(build_s=build_s, solve_s=solve_s),
        phases=phases,
        details={
            "ipopt_status": sol.status,
            "iterations": sol.iterations,
            "ipopt_solve_s": sol.solve_s,
            "collocation_intervals": nlp.M,
            "friction": nlp.mu,
            "strain_allow": nlp.strain_allow,
            "edge_shift_mm": edge_shift,
            "core_depth_mm": transfer.get("core_depth_mm"),
        },
    )
