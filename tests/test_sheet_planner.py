"""The bent-sheet planner (CasADi + IPOPT): valid regime, optimum vs a dense grid and the scipy model, p0 as a
decision, warm re-solves, the Fig. 16 phases."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import graspopt
from graspopt.errors import InvalidInput
from graspopt.io.problem import parse_problem
from graspopt.mechanics.fluid_fingertip import FluidFingertip, SheetEdgeContact
from graspopt.mechanics.sheet.grasp import (
    FluidSheetFingertip,
    RigidFingertip,
    grasp_state,
    loaded_state,
    resistible_force,
)
from graspopt.mechanics.sheet.strip import SheetProperties
from graspopt.planning.sheet.collocation import edge_force, edge_pressure
from graspopt.planning.sheet.nlp import build_sheet_nlp, grid_search

ROOT = Path(__file__).resolve().parents[1]
PET_FILE = ROOT / "problems" / "pet_sheet.toml"


@pytest.fixture(scope="module")
def problem():
    return graspopt.load_problem(PET_FILE)


@pytest.fixture(scope="module")
def nlp(problem):
    return build_sheet_nlp(problem)


@pytest.fixture(scope="module")
def optimum(nlp):
    sol = nlp.solve(warm=False)
    assert sol.success, sol.status
    return sol


def test_plan_pet_sheet(problem):
    plan = graspopt.plan(problem)
    assert plan.status == "optimal"
    v = plan.values
    for key in ("f_cr_n", "stroke_mm", "fluid_pressure_kpa", "grasp_force_n", "deflection_mm", "resistible_force_n"):
        assert np.isfinite(v[key]), key
    assert v["f_cr_n"] == pytest.approx(1.19039, rel=1e-5)
    # inside the valid regime: the paper's tested strokes 5-25 mm, end rotation <= 60 deg, strain <= 1 %
    assert 5.0 - 1e-6 <= v["stroke_mm"] <= 25.0 + 1e-6
    assert v["end_angle_deg"] <= 60.0 + 1e-6
    assert v["bending_strain"] <= problem.task.strain_allow * (1 + 1e-6)
    # the optimum: both ends on their (tilted) cones, at the largest tested stroke and the stiffest pressure
    assert set(plan.binding) == {"friction_cone", "stroke_max_valid", "p0_max"}
    assert v["stroke_mm"] == pytest.approx(25.0, rel=1e-6)
    assert v["fluid_pressure_kpa"] == pytest.approx(problem.gripper.p0_max / 1e3, rel=1e-6)
    assert plan.residuals["constraint_violation"] < 1e-7
    # Fig. 16 phases: soft contact, stiff transfer, stiff place (until the sheet touches), soft, release
    ph = {p.name: p.values for p in plan.phases}
    assert [p.name for p in plan.phases] == ["contact", "transfer", "place", "soften", "release"]
    assert ph["contact"]["fluid_pressure_kpa"] == pytest.approx(3.0, rel=1e-6, abs=1e-12)
    assert ph["contact"]["tip"] == "fluid" and ph["transfer"]["tip"] == "rigid-core"  # pet_sheet.toml
    assert ph["place"] == ph["transfer"] and ph["soften"] == ph["contact"]
    for name in ("contact", "transfer"):
        assert ph[name]["stroke_mm"] == pytest.approx(v["stroke_mm"], rel=1e-12)
    # each phase's resistible force is the scipy BVP's at that stroke and tip (1e-4: collocation vs adaptive)
    stroke = v["stroke_mm"] * 1e-3
    soft = FluidSheetFingertip(FluidFingertip(p0=3e3), problem.object.thickness)
    q_contact = resistible_force(nlp_sheet(problem), soft, stroke, mu=problem.task.friction).force
    # the rigid core locks each edge where the soft (3 kPa) contact phase left it: the rigid tip at the same end
    # distance, stroke - 2 d_soft (the sheet's end-shortening and grasp force unchanged at the lock)
    g_soft = grasp_state(nlp_sheet(problem), soft, stroke)
    locked = stroke - 2 * g_soft.indentation
    q_core = resistible_force(nlp_sheet(problem), RigidFingertip(), locked, mu=problem.task.friction).force
    assert ph["contact"]["resistible_force_n"] == pytest.approx(q_contact, rel=1e-4)
    # the second method: equilibria at *fixed* loads (loaded_state), the Coulomb limit written here for a
    # rigid tip (no envelopment): mu N(Q) - Q/2 = 0, root by brentq between Q = 0 (margin mu N0 > 0)
    # and Q = 2 mu N0 (N has fallen, margin < 0). Tolerance 1e-5: the BVP is solved to 1e-7.
    n0 = grasp_state(nlp_sheet(problem), RigidFingertip(), locked).force

    def coulomb_margin(q):
        st = loaded_state(nlp_sheet(problem), RigidFingertip(), locked, q, mu=problem.task.friction)
        return problem.task.friction * st.normal_force - q / 2

    q_root = brentq(coulomb_margin, 0.0, 2 * problem.task.friction * n0, xtol=1e-12)
    assert ph["transfer"]["resistible_force_n"] == pytest.approx(q_root, rel=1e-5)
    assert q_core == pytest.approx(q_root, rel=1e-5)
    # a core locked in place: the sheet's state does not change at the lock (grasp force and deflection of the
    # soft phase's statics), and the edges do not move (issue 24: <= 0.5 mm)
    assert ph["transfer"]["grasp_force_n"] == pytest.approx(g_soft.force, rel=1e-9)
    assert ph["transfer"]["deflection_mm"] == pytest.approx(g_soft.deflection * 1e3, rel=1e-9)
    assert abs(plan.details["edge_shift_mm"]) <= 0.5
    assert plan.details["core_depth_mm"] == pytest.approx(g_soft.indentation * 1e3, rel=1e-9)
    # the ratio the consistent core reaches: the post-buckling grasp force stays near f_cr (paper finding 1), and
    # the locked core loses the bag's envelopment of the edge (FE, issue 24); below the paper's 1.5x goal
    # (reported; whether it exceeds 1 is test_locked_core_resists_more_than_the_soft_contact)
    assert v["transfer_contact_ratio"] == pytest.approx(q_core / q_contact, rel=1e-4)
    assert v["transfer_contact_ratio"] < 1.5
    assert v["fluid_transfer_contact_ratio"] > 1.0
    # every fluid phase's bag pressure stays inside the AP-12S's +-100 kPa
    for name in ("contact", "transfer"):
        p0 = ph[name]["fluid_pressure_kpa"] * 1e3
        tip = FluidSheetFingertip(FluidFingertip(p0=p0), problem.object.thickness)
        d = tip.indentation(ph[name]["grasp_force_n"])
        assert float(tip.tip.pressure(d, SheetEdgeContact(problem.object.thickness))) <= 100e3
    assert ph["release"]["resistible_force_n"] == 0.0 and ph["release"]["stroke_mm"] == 0.0
    d = plan.to_dict()
    assert "phases" in d and "binding" in d and d["stroke_mm"] == v["stroke_mm"]


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 24 points 1 and 3): with the FE's envelopment in the contact model the soft 3 kPa "
    "contact phase at 25 mm (edge 5.7 mm deep, gamma 5.8 deg, V/N 0.634 at sliding) resists more than the rigid core "
    "locked where it left the edge (gamma 0, V/N 0.5): transfer/contact 0.78, not > 1 as Fig. 16 has it",
)
def test_locked_core_resists_more_than_the_soft_contact(problem):
    """Paper Sec. IV, Fig. 16: 'stiffer fingertips are preferable because they can resist large external forces'."""
    plan = graspopt.plan(problem)
    assert plan.values["transfer_contact_ratio"] > 1.0


def nlp_sheet(problem):
    o = problem.object
    return SheetProperties(o.length, o.width, o.thickness, o.youngs)


def test_planner_not_below_a_dense_grid(nlp, optimum):
    """The IPOPT optimum is not below the best point of a 21 x 5 grid over the valid strokes (5-25 mm) and p0 on
    the same model, and within 1 % of it; the grid's best sits at the same corner."""
    strokes = np.linspace(*nlp.valid_strokes, 21)
    pressures = np.linspace(nlp.p0_min, nlp.p0_max, 5)
    gs = grid_search(nlp, strokes, pressures)
    best, s_best, p_best = gs["best"]
    assert optimum.load >= best * (1 - 1e-6)
    assert abs(optimum.load - best) <= 0.01 * best
    assert s_best == pytest.approx(optimum.stroke, rel=1e-6) and p_best == pytest.approx(optimum.p0, rel=1e-6)
    # along every row the resistible force rises with p0 (the stiffer bag presses the edge harder)
    assert np.all(np.diff(gs["load"], axis=0)[np.isfinite(np.diff(gs["load"], axis=0))] > 0)


def test_p0_is_a_decision_with_a_positive_multiplier(nlp, optimum):
    """No tie-break: pinning p0 below p0_max (with the stroke free) loses resistible force, at the rate the
    bound's multiplier predicts (first order over 0.25 kPa, 5 %)."""
    lower = nlp.solve(fix_p0=nlp.p0_max - 250.0, warm=False)
    assert lower.success
    assert lower.load < optimum.load * (1 - 1e-4)
    lam = optimum.raw["lam_x"][3]  # CasADi: > 0 on an active upper bound; = dq/d(p0 [kPa]) at the optimum
    assert lam > 0
    predicted = lam * 0.25 * nlp.sheet.f_cr  # [N] for 0.25 kPa
    assert optimum.load - lower.load == pytest.approx(predicted, rel=0.05)


def test_optimum_agrees_with_the_scipy_bvp(nlp, optimum):
    """The collocated optimum (Hermite–Simpson, 24 intervals) vs the adaptive scipy BVP at the same (δ_dsp, p0):
    cone-limit load to 1e-4, end rotation and contact tilt to 1e-3."""
    tip = FluidSheetFingertip(nlp.tip.with_pressure(optimum.p0), nlp.sheet.thickness)
    ref = resistible_force(nlp.sheet, tip, optimum.stroke, mu=nlp.mu)
    assert optimum.load == pytest.approx(ref.force, rel=1e-4)
    assert optimum.end_angle == pytest.approx(ref.end_angle, rel=1e-3)
    assert optimum.tilt == pytest.approx(ref.state.tilt, rel=1e-3)


def test_fixed_point_matches_scipy(nlp):
    """Evaluating the NLP at (20 mm, 3 kPa), where only the cone binds, matches resistible_force to 1e-5."""
    sol = nlp.solve(fix_stroke=20e-3, fix_p0=3e3, warm=False)
    tip = FluidSheetFingertip(nlp.tip.with_pressure(3e3), nlp.sheet.thickness)
    ref = resistible_force(nlp.sheet, tip, 20e-3, mu=nlp.mu)
    assert sol.load == pytest.approx(ref.force, rel=1e-5)
    assert sol.binding == ("friction_cone",)


def test_kinematics_bridge_sets_the_stroke(nlp, optimum):
    """δ_dsp = l0 − gap(q) with the gap from Pinocchio FK of the two contact frames (1e-12 m)."""
    robot = nlp.robot
    q = np.zeros(robot.nq)
    q[robot.joint_index("right_finger")] = optimum.joint_strokes[0]
    q[robot.joint_index("left_finger")] = optimum.joint_strokes[1]
    pr = robot.frame_position(q, "right_fingertip_contact")
    pl = robot.frame_position(q, "left_fingertip_contact")
    assert nlp.sheet.length - (pr[1] - pl[1]) == pytest.approx(optimum.stroke, abs=1e-12)
    assert optimum.joint_strokes[0] == pytest.approx(optimum.joint_strokes[1], abs=1e-12)
    assert 0 <= optimum.joint_strokes[0] <= nlp.stroke_limit


def test_warm_resolve_matches_cold(nlp, optimum):
    """Re-solving warm after a parameter change gives the cold answer at that parameter (1e-7), in fewer iterations."""
    warm = nlp.solve(mu=0.55)
    cold = nlp.solve(mu=0.55, warm=False)
    assert warm.success and cold.success
    assert warm.load == pytest.approx(cold.load, rel=1e-7)
    assert warm.iterations < cold.iterations
    assert warm.load > optimum.load  # more friction, more resistible force
    back = nlp.solve(mu=nlp.mu)
    assert back.load == pytest.approx(optimum.load, rel=1e-8)


def test_edge_force_matches_shared_model(nlp):
    from graspopt.mechanics.fluid_fingertip import SheetEdgeContact

    for d in (1e-4, 5e-3, 1e-2):
        ref = float(nlp.tip.with_pressure(5e3).force(d, SheetEdgeContact(nlp.sheet.thickness)))
        assert float(edge_force(d, 5e3, nlp.tip, nlp.sheet.thickness)) == pytest.approx(ref, rel=1e-12)
        p_ref = float(nlp.tip.with_pressure(5e3).pressure(d, SheetEdgeContact(nlp.sheet.thickness)))
        assert float(edge_pressure(d, 5e3, nlp.tip, nlp.sheet.thickness)) == pytest.approx(p_ref, rel=1e-12)


def test_tighter_crease_limit_binds_inside_the_stroke_range(problem):
    """With ε_allow = 0.5 % the crease limit binds before the largest tested stroke: a smaller stroke and force."""
    base = graspopt.plan(problem).values
    task = dataclasses.replace(problem.task, strain_allow=0.005)
    tight = graspopt.plan(dataclasses.replace(problem, task=task))
    assert "bending_strain" in tight.binding and "stroke_max_valid" not in tight.binding
    assert tight.values["bending_strain"] == pytest.approx(0.005, rel=1e-6)
    assert 5.0 < tight.values["stroke_mm"] < base["stroke_mm"]
    assert tight.values["resistible_force_n"] < base["resistible_force_n"]


def test_sheet_longer_than_the_gripper_opening():
    data = {
        "gripper": {"kind": "fluid-gripper"},
        "object": {"kind": "sheet", "length_mm": 150.0, "width_mm": 70.0, "thickness_mm": 0.41, "youngs_gpa": 3.0},
        "task": {"kind": "sheet-grasp", "friction": 0.5},
    }
    with pytest.raises(InvalidInput, match="length_mm"):
        graspopt.plan(parse_problem(data))


def test_spec_validation():
    data = {
        "gripper": {"kind": "fluid-gripper"},
        "object": {"kind": "sheet", "length_mm": 100.0, "width_mm": 70.0, "thickness_mm": 30.0, "youngs_gpa": 3.0},
        "task": {"kind": "sheet-grasp"},
    }
    with pytest.raises(InvalidInput, match="thickness_mm"):
        parse_problem(data, file="x.toml")
    data["object"]["thickness_mm"] = 0.41
    data["task"]["friction"] = -1.0
    with pytest.raises(InvalidInput, match="friction"):
        parse_problem(data, file="x.toml")


@pytest.mark.parametrize(
    ("gripper_change", "expected"),
    [({"stroke_max": 0.01}, {"friction_cone", "stroke_max"}), ({"grasp_force_max": 1.3}, {"grasp_force_max"})],
)
def test_binding_constraint_is_named(problem, gripper_change, expected):
    """A short actuator stroke or a low grasp-force limit becomes the binding constraint (grasp force ≤ limit
    to the 0.1 % smoothing tolerance of the unloaded state)."""
    g = dataclasses.replace(problem.gripper, **gripper_change)
    plan = graspopt.plan(dataclasses.replace(problem, gripper=g))
    assert set(plan.binding) >= expected
    assert "bending_strain" not in plan.binding
    assert plan.values["grasp_force_n"] <= g.grasp_force_max * (1 + 1e-3)
    assert plan.values["stroke_mm"] <= 2 * g.stroke_max * 1e3 * (1 + 1e-6)


def test_embedded_demo_problem_is_the_shipped_file():
    """The demo's (and the sheet bench's fallback) embedded PET-sheet problem parses with today's required keys
    and is the same problem as problems/pet_sheet.toml (its values read from that file, not from the demo)."""
    import tomllib

    from graspopt.demo.sheet import PET_SHEET

    embedded = parse_problem(PET_SHEET)
    with open(ROOT / "problems" / "pet_sheet.toml", "rb") as fh:
        shipped = tomllib.load(fh)
    ref = parse_problem(shipped)
    assert embedded.object == ref.object
    assert embedded.task == ref.task


def _variant(text: str, **edits: str) -> str:
    for old, new in edits.items():
        assert old in text
        text = text.replace(old, new)
    return text


def test_soft_pressure_out_of_range_refused():
    """p0_soft_kpa above the gripper's p0_max_kpa is refused (InvalidInput, exit 2), not clamped."""
    text = _variant(PET_FILE.read_text(), **{"p0_soft_kpa = 3.0": "p0_soft_kpa = 25.0"})
    with pytest.raises(InvalidInput, match="p0_soft_kpa = 25"):
        graspopt.plan(parse_problem(tomllib.loads(text), file="variant.toml"))


def test_every_phase_checked_against_the_limits(problem):
    """check_phase_limits flags each limit a held phase exceeds, naming the phase (values of the real plan, the
    limits set just below them)."""
    from graspopt.planning.planners.sheet import check_phase_limits

    plan = graspopt.plan(problem)
    ph = {p.name: p.values for p in plan.phases}
    for name in ("contact", "transfer", "place", "soften"):
        vals = ph[name]
        limits = {
            "strain_allow": vals["bending_strain"] * 0.99,
            "end_angle_deg": vals["end_angle_deg"] * 0.99,
            "grasp_force_max_n": vals["grasp_force_n"] * 0.99,
            "p0_min_kpa": 1.0,
            "p0_max_kpa": vals["fluid_pressure_kpa"] * 0.99,
        }
        msgs = check_phase_limits(name, vals, limits)
        expected = 4 if vals["tip"] == "fluid" else 3
        assert len(msgs) == expected and all(m.startswith(f"phase {name}:") for m in msgs)
        loose = {**limits, "strain_allow": 1, "end_angle_deg": 90, "grasp_force_max_n": 100, "p0_max_kpa": 200}
        assert check_phase_limits(name, vals, loose) == []


def test_strain_limit_too_tight_is_infeasible():
    """strain_allow = 0.001 (the issue's case): no phase schedule meets it; the plan is infeasible (exit 1) with the
    phase named, not 'optimal'."""
    from graspopt.errors import Infeasible

    text = _variant(PET_FILE.read_text(), **{"strain_allow = 0.01": "strain_allow = 0.001"})
    with pytest.raises(Infeasible, match="phase "):
        graspopt.plan(parse_problem(tomllib.loads(text), file="variant.toml"))
