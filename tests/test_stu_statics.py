"""The STU finger-statics model and its SOCP (issue 10, points 1, 2, 4).

- The eliminated form (affine maps + a 3-variable Clarabel SOCP) against the full linear statics
  written out as cvxpy equalities (no elimination), for both cup models and both equilibria.
- Maxwell-Betti reciprocity: the object's compliance under loads at its centre is symmetric and
  positive definite, an independent physical check of the signs of the assembled statics.
- One grasp state: the plan's stroke is shared by every direction, never better than re-squeezing.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.mechanics.stu.statics import FingerParameters, statics_at_wrap, statics_maps
from graspopt.planning.planners.stu import load_directions
from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP
from graspopt.planning.stu.socp_reference import CvxpyStatics
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]
S = math.pi * 0.005**2


def _maps_at_plan_hold(prob, plan, dirs, gravity, ring=True):
    """The statics linearised at the nonlinear hold state of the plan's stroke (what the planner's fixed
    point converges to, within 1 nm of stroke), rebuilt here from the wrap and Newton's method."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import reference_statics
    from graspopt.mechanics.stu.hold import nonlinear_hold

    model = stu_model(prob.gripper)
    _, ref = reference_statics(prob.gripper, prob.object.radius, prob.object.kind, "bohe", model)
    wrap, st = ref.wrap, ref.st  # the planner's formed reference
    hold = nonlinear_hold(model, st, wrap.center, plan.si["tendon_stroke"], gravity, ring=ring)
    return statics_maps(hold.statics, dirs, gravity, moment_balance=True, ring=ring)


@pytest.fixture(scope="module")
def soccer():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    _, st = statics_at_wrap(prob.gripper, prob.object.radius, "bohe")
    return prob, st


@pytest.mark.parametrize(("ring", "moment_balance"), [(True, True), (False, True), (True, False), (False, False)])
def test_eliminated_socp_matches_full_cvxpy_statics(soccer, ring, moment_balance):
    prob, st = soccer
    dirs, _ = load_directions("paper", "bohe")
    maps = statics_maps(st, dirs, np.array([0, 0, 0.42 * 9.80665]), moment_balance=moment_balance, ring=ring)
    sp = StaticsProblem(maps, 0.6, S, 80e3, objective="min_vacuum", force=3.0)
    fast = StaticsSOCP.for_problem(sp).solve()
    _, vac, stroke = CvxpyStatics(sp).solve()
    # the reference at SCS 1e-9 (Clarabel stops near its tolerances here): measured <= 3e-10 and <= 6e-9
    assert fast.vacuum == pytest.approx(vac, rel=1e-8)
    assert fast.stroke == pytest.approx(stroke, rel=1e-7)
    # form (a) at that state: the worst direction just holds the required 3 N
    cert = StaticsSOCP.for_problem(StaticsProblem(maps, 0.6, S, 80e3, vacuum=fast.vacuum, stroke=fast.stroke)).solve()
    assert cert.t == pytest.approx(3.0, rel=1e-5)


@pytest.mark.parametrize("moment_balance", [True, False])
def test_object_compliance_is_symmetric_positive_definite(soccer, moment_balance):
    """Loads at the centre along x, y, z: the centre's displacement per newton C_ij = u_i(load j) must
    be symmetric (reciprocity of a conservative elastic system, locked tendon included) and PD."""
    _, st = soccer
    maps = statics_maps(st, np.eye(3), np.zeros(3), moment_balance=moment_balance, ring=True)
    C = maps.ut[:, :3].T  # column j: displacement for a unit load along axis j
    np.testing.assert_allclose(C, C.T, rtol=1e-6, atol=1e-12 * np.abs(C).max())
    assert np.all(np.linalg.eigvalsh(0.5 * (C + C.T)) > 0)
    # rolling: balancing moments lets the ball rotate, so it is softer out of the finger plane
    if moment_balance:
        locked = statics_maps(st, np.eye(3), np.zeros(3), moment_balance=False, ring=True).ut[:, :3].T
        assert C[0, 0] > locked[0, 0]


def test_suction_is_internal_to_the_contact(soccer):
    """The vacuum enters only the friction and rim cones, never the statics: the same stroke gives the
    same cup forces at any vacuum, and more vacuum never resists less."""
    _, st = soccer
    dirs, _ = load_directions("paper", "bohe")
    maps = statics_maps(st, dirs, np.array([0, 0, 4.12]), moment_balance=True, ring=True)
    ts, ws = [], []
    for P in (40e3, 60e3, 80e3):
        sol = StaticsSOCP.for_problem(StaticsProblem(maps, 0.6, S, 80e3, vacuum=P, stroke=3e-3)).solve()
        ts.append(sol.t)
        # the cup wrenches of each solved state at a common load (1 N): the vacuum must not enter them
        ws.append(np.stack([sol.state(k, t=1.0)["w"] for k in [None, *range(len(dirs))]]))
    # same stroke, same load -> the same cup forces at 40, 60, 80 kPa (bit-identical: P is not an input)
    np.testing.assert_array_equal(ws[0], ws[1])
    np.testing.assert_array_equal(ws[0], ws[2])
    assert ts[0] <= ts[1] + 1e-9 <= ts[2] + 2e-9


def test_one_state_is_never_better_than_re_squeezing(soccer):
    """The plan's certificate uses one stroke for every direction; a stroke per direction (the old
    model's re-squeeze) can only resist more. (The linear maps' model: the lips at rest, the skin frictionless.)"""
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_melon.toml"))
    plan = graspopt.plan(prob)
    dirs, names = load_directions("pull-lateral", "bohe")
    maps = _maps_at_plan_hold(prob, plan, dirs, np.array([0, 0, 0.9 * 9.80665]))
    P, s = plan.si["vacuum_pa"], plan.si["tendon_stroke"]
    at_plan = []
    for k, name in enumerate(names):
        own = StaticsSOCP.for_problem(StaticsProblem(maps, 0.5, S, 80e3, vacuum=P, stroke=None, states=(k,))).solve()
        if plan.details["directions"][k]["certificate_method"] == "linear":  # (else the nonlinear statics')
            assert own.t >= plan.values["resistible_force_by_direction_n"][name] * (1 - 1e-6)
        # the plan's one state, direction k alone, solved here on the maps rebuilt at the hold
        at_plan.append(
            StaticsSOCP.for_problem(StaticsProblem(maps, 0.5, S, 80e3, vacuum=P, stroke=s, states=(k,))).solve().t
        )
    # the certificate is at most the worst of these where the linear state keeps the joints within their limits (rel
    # 1e-5: the rebuilt hold agrees to ~1 nm of stroke, IPM ~1e-8); the others are the nonlinear statics'
    lin = [t for t, d in zip(at_plan, plan.details["directions"], strict=True) if d["certificate_method"] == "linear"]
    assert plan.values["resistible_force_n"] <= min(lin) * (1 + 1e-5)


def test_joint_stiffness_is_the_beam_formula():
    """k = E b h³ / (12 L): 3 GPa, 20 mm x 1 mm board, 2 mm segments -> 2.5 N m/rad."""
    p = FingerParameters()
    assert p.joint_stiffness(0.002) == pytest.approx(3.0e9 * 0.020 * 1e-3**3 / 12 / 0.002, rel=1e-12)
    assert p.joint_stiffness(0.002) == pytest.approx(2.5, rel=1e-12)


def test_ring_rim_limit_from_the_rim_pressure(soccer):
    """The ring model's bending limit M <= r (f_n + P S) / 2, checked on a solved certificate whose
    limit is the rim (mu = 2 keeps the friction cones slack, the wire stays below 40 N). Independent
    check: the rim line pressure C/(2 pi r) + M cos(phi)/(pi r^2) of each cup (C = f_n + P S, M the
    bending moment of graspopt's state), integrated here on the rim (it carries force C and moment M),
    must stay >= 0 (the seal holds) in every state and touch 0 in the state that ends the certificate;
    1 % more load opens some rim (negative pressure). The rim bound apart is the ``ring_cone = "separate"`` form."""
    _, st = soccer
    dirs, _ = load_directions("paper", "bohe")
    maps = statics_maps(st, dirs, np.array([0, 0, 0.42 * 9.80665]), moment_balance=True, ring=True)
    r, mu, P = 0.005, 2.0, 80e3
    sol = StaticsSOCP.for_problem(
        StaticsProblem(maps, mu, S, 80e3, vacuum=P, stroke=3e-3, ring_cone="separate")
    ).solve()
    phi = np.linspace(0, 2 * np.pi, 20001)[:-1]
    dphi = phi[1] - phi[0]

    def rim_pressure(t, k):
        w = maps.state(3e-3, t, k)["w"]
        C = w[:, 2] + P * S
        M = np.hypot(w[:, 3], w[:, 4])
        p = C[:, None] / (2 * np.pi * r) + M[:, None] * np.cos(phi)[None, :] / (np.pi * r**2)
        # the pressure field carries the cup's force and moment (Riemann sum of a trig polynomial: exact to 1e-9)
        np.testing.assert_allclose(np.sum(p * r * dphi, axis=1), C, rtol=1e-9)
        np.testing.assert_allclose(np.sum(p * r * np.cos(phi) * r * dphi, axis=1), M, rtol=1e-9, atol=1e-15)
        return p.min(axis=1) / (C / (2 * np.pi * r))  # min pressure relative to the mean

    rel = [rim_pressure(sol.t, k) for k in [None, *range(len(dirs))]]
    assert min(x.min() for x in rel) > -1e-7  # IPM feasibility ~1e-9 of the cone scale
    assert min(x.min() for x in rel) < 1e-6  # the rim is the active limit (the certificate ends there)
    for k in [None, *range(len(dirs))]:  # friction and the wire are not what ends it
        x = maps.state(3e-3, sol.t, k)
        C = x["w"][:, 2] + P * S
        assert (mu * C - np.sqrt(x["w"][:, 0] ** 2 + x["w"][:, 1] ** 2 + (x["w"][:, 5] / r) ** 2)).min() > 0
        assert x["lam"].max() < 40
    assert min(rim_pressure(1.01 * sol.t, k).min() for k in range(len(dirs))) < -1e-4


def test_certificate_states_respect_the_cup_limits(soccer):
    """Every cup in every state of the soccer certificate, recomputed from the wrenches: inside MuJoCo's elliptic
    cone of a condim-6 contact with friction (mu, mu r, r/2), (f_t/mu)^2 + (tau_n/(mu r))^2 + (tau_t/(r/2))^2 <=
    (f_n + P S)^2 (the validation scene's contact), wire tension in [0, T_max]; and in the worst direction one of
    them is active (the certificate ends at a limit). (The linear maps' model: the lips at rest, the skin
    frictionless.)"""
    prob = lips_at_rest(soccer[0])
    plan = graspopt.plan(prob)
    dirs, _ = load_directions("paper", "bohe")
    maps = _maps_at_plan_hold(prob, plan, dirs, np.array([0, 0, 0.42 * 9.80665]))
    P, s, r, mu = plan.si["vacuum_pa"], plan.si["tendon_stroke"], 0.005, 0.6
    t = plan.values["resistible_force_n"]
    slack = []
    for k in (None, 0, 1):
        x = maps.state(s, t, k)
        w, lam = x["w"], x["lam"]
        C = w[:, 2] + P * S
        ell = np.sqrt((w[:, 0] / mu) ** 2 + (w[:, 1] / mu) ** 2 + (w[:, 5] / (mu * r)) ** 2
                      + (w[:, 3] / (r / 2)) ** 2 + (w[:, 4] / (r / 2)) ** 2)  # fmt: skip
        cone = C - ell
        assert cone.min() > -1e-7 / mu and lam.min() > -1e-9 and lam.max() < 40 + 1e-7
        if k == 1:  # F2, the worst direction here
            slack = [cone.min() / C.max(), (40 - lam.max()) / 40]
    assert min(slack) < 1e-5


#: a design of the default geometry study (the 12-point sample of tests/test_design_stu_statics.py, design 11) on a
#: cylinder at its R_max: the first free-stroke choice of its successive linearisation stalled the compiled IPM and
#: Clarabel while the stroke was the SOCP's variable in metres
_STALLED_DESIGN = """[gripper]
kind = "stu-hand"
s_mm = 30.0
length_mm = 90.0
l_end_mm = 24.0
root_bend_length_mm = 7.0
cup_radius_mm = 4.0
cup_pitch_mm = 8.0
theta_rad = 1.6
cup_sets = 6
[object]
kind = "cylinder"
radius_mm = 87.48592027439986
mass_g = 0
friction = 0.35
[task]
kind = "half-enveloping"
required_force_n = 0.001
safety_factor = 1
lip_shear = false
skin_friction = false
vacuum_kpa = 40
gravity = false
"""


def test_free_stroke_choice_is_the_full_cvxpy_statics_on_a_badly_scaled_design(tmp_path, monkeypatch):
    """Every statics SOCP the planner solves on that design answers (no SolverFailed), and each free-stroke choice
    is cvxpy's full statics (independent: no elimination) within 1e-6 of the force and 1e-5 of the stroke. The file
    keeps the lips at rest and the skin frictionless: the cvxpy rebuild's skin rows are diagonal springs, without the
    saturated skin's coupling (graspopt.mechanics.stu.body_statics)."""
    from graspopt.errors import Infeasible

    seen = []
    solve = StaticsSOCP.solve

    def recorded(self):
        sol = solve(self)
        seen.append(sol)
        return sol

    monkeypatch.setattr(StaticsSOCP, "solve", recorded)
    f = tmp_path / "design11_rmax.toml"
    f.write_text(_STALLED_DESIGN)
    try:
        graspopt.plan(graspopt.load_problem(f))
    except Infeasible:
        pass  # the planner may refuse the object; it must not fail to solve
    free = [s for s in seen if s.problem.objective == "max_load" and s.problem.stroke is None]
    # the successive linearisation's choices, each at a hold state with the skin in contact (2-20 points) and the
    # cups' wrenches already acting (measured: the two within 1e-8 of the force and 2e-9 of the stroke)
    assert len(free) >= 2
    assert all(s.problem.maps.wb0 is not None for s in free)
    for sol in free:
        t, _, stroke = CvxpyStatics(sol.problem).solve()
        assert sol.t == pytest.approx(t, rel=1e-6, abs=1e-9)
        assert sol.stroke == pytest.approx(stroke, rel=1e-5)
