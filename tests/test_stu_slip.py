"""Load beyond the first slip (graspopt.planning.stu.slip), issue 10.

Independent numbers: where the incremental analysis sees the first cone saturate is the statics SOCP's
own per-direction limit (a conic program's optimum against a sequence of linear solves); the force at
1 mm of slide against MuJoCo is in test_validate_mujoco.py (the soccer ball's F2, within 5 %).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.errors import Infeasible
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.formed_state import plan_reach, reference_statics
from graspopt.mechanics.stu.hold import nonlinear_hold
from graspopt.mechanics.stu.statics import statics_maps
from graspopt.planning.planners.stu import load_directions
from graspopt.planning.stu.slip_plan import plan_slip_forces
from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def soccer():
    """The soccer ball on the linear slip analysis' model (the lips at rest, the skin frictionless)."""
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml"))
    return prob, graspopt.plan(prob)


@pytest.fixture(scope="module")
def own_socp(soccer):
    """Each direction's limit at the plan's (vacuum, stroke), solved here: the statics rebuilt from the wrap
    and Newton's hold at the plan's stroke, one StaticsSOCP per direction (states=(k,))."""
    prob, plan = soccer
    model = stu_model(prob.gripper)
    _, ref = reference_statics(
        prob.gripper, prob.object.radius, prob.object.kind, plan.values["mode"], model, reach=plan_reach(plan)
    )
    wrap, st = ref.wrap, ref.st  # the planner's formed reference
    g = np.array([0.0, 0.0, prob.object.mass * 9.80665])
    ring = prob.task.cup_model == "ring"
    hold = nonlinear_hold(model, st, wrap.center, plan.si["tendon_stroke"], g, ring=ring)
    dirs, names = load_directions(prob.task.load_set, plan.values["mode"])
    maps = statics_maps(hold.statics, dirs, g, moment_balance=prob.task.moment_balance, ring=ring)
    mu, S = plan.details["object"]["friction"], math.pi * prob.gripper.cup_radius**2
    out = {}
    for k, name in enumerate(names):
        sp = StaticsProblem(
            maps,
            mu,
            S,
            prob.gripper.vacuum_max,
            vacuum=plan.si["vacuum_pa"],
            stroke=plan.si["tendon_stroke"],
            states=(k,),
        )
        out[name] = StaticsSOCP.for_problem(sp).solve().t
    return out


def test_first_slip_is_the_socp_certificate(soccer, own_socp):
    """The incremental analysis' first saturation (a linear solve and its first cone crossing in closed
    form) against the conic program's optimum for that direction, solved by the test (rel 1e-7: IPM
    ~1e-8, hold 1 nm of stroke; measured ~3e-9), both with the hold's joints at their lower limits kept
    there. Released where the load lifts them off, the pull F1 slips at another load (the root follows the ball)
    and the plan reports that too; the lateral F2 lifts none."""
    prob, plan = soccer
    res = plan_slip_forces(prob, plan, limits=False, body="bilateral")  # (the SOCP's model of the skin)
    assert set(res) == set(own_socp)
    for name, t in own_socp.items():
        assert res[name].first_slip == pytest.approx(t, rel=1e-7), name
    free = plan_slip_forces(prob, plan)
    assert free["F2"].first_slip == pytest.approx(own_socp["F2"], rel=1e-7)
    # the release matters along the pull F1 (measured 13.45 N against 13.82 N, -2.7 %: with the skin in contact a
    # released root lets the cups slip earlier; before the skin was in contact F1 slipped over 1 % later)
    assert abs(free["F1"].first_slip / own_socp["F1"] - 1.0) > 0.01
    reported = {d["name"]: d["first_slip_with_limit_release_n"] for d in plan.details["directions"]}
    # plumbing: the plan's own call (rel 1e-8: measured 1.4e-9 with the cups on the skin)
    assert reported["F1"] == pytest.approx(free["F1"].first_slip, rel=1e-8)


def _first_exit_by_scan(a0, a1, c0, c1, t0, t_max=50.0):
    """The first t >= t0 with ||a0 + t a1|| > c0 + t c1, by a dense scan and bisection (inf: none <= t_max)."""
    g = lambda t: np.linalg.norm(a0 + t * a1) - (c0 + t * c1)  # noqa: E731
    if g(t0) > 0:
        return t0
    ts = np.linspace(t0, t_max, 20001)
    over = np.flatnonzero([g(t) > 0 for t in ts])
    if over.size == 0:
        return math.inf
    lo, hi = ts[over[0] - 1], ts[over[0]]
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g(mid) <= 0 else (lo, mid)
    return hi


def test_cone_crossings_in_closed_form_match_a_scan():
    """The stage's cone events come from a quadratic (stu_crossings._cone_exit_row); a dense scan of the cone
    function with bisection (written here) must find the same first crossing (1e-9 relative), including
    cones that are left, never left, left at once, and the degenerate ||a1|| = |c1| case."""
    from graspopt.planning.stu.crossings import _cone_exit_row

    rng = np.random.default_rng(3)
    cases = []
    for _ in range(60):
        a0, a1 = rng.normal(size=3), rng.normal(size=3)
        c0 = float(np.linalg.norm(a0) + rng.uniform(0.01, 2.0))  # inside at t = 0
        c1 = float(rng.normal())
        cases.append((a0, a1, c0, c1, 0.0))
    a1 = np.array([0.6, 0.8, 0.0])
    cases += [
        (np.array([0.1, 0.0, 0.0]), a1, 1.0, 1.0, 0.0),  # ||a1|| = c1: linear, never left
        (np.array([0.1, 0.0, 0.0]), a1, 1.0, -1.0, 0.0),  # ||a1|| = -c1: left
        (np.array([2.0, 0.0, 0.0]), np.zeros(3), 1.0, 0.5, 0.0),  # outside at t0, coming back in: t0
        (np.array([0.5, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), 1.0, 0.0, 0.3),  # from t0 = 0.3
    ]
    for a0, a1, c0, c1, t0 in cases:
        got = _cone_exit_row(a0.tolist(), a1.tolist(), c0, c1, t0)
        want = _first_exit_by_scan(a0, a1, c0, c1, t0)
        if math.isinf(want):
            assert got > 50.0 or math.isinf(got), (a0, a1, c0, c1)
        else:
            assert got == pytest.approx(want, rel=1e-9, abs=1e-12), (a0, a1, c0, c1)


def test_slip_force_grows_with_the_slip_and_exceeds_first_slip(soccer):
    prob, plan = soccer
    small, big = plan_slip_forces(prob, plan, slip=0.2e-3), plan_slip_forces(prob, plan, slip=1e-3)
    for name in small:
        assert small[name].reason == "slip" and big[name].reason == "slip"
        assert small[name].first_slip < small[name].force < big[name].force, name
        assert len(big[name].sliding) >= len(small[name].sliding) >= 1


def test_plan_reports_the_slip_force_as_planned_and_first_slip_as_certificate(soccer, own_socp):
    prob, plan = soccer
    res = plan_slip_forces(prob, plan)
    for d in plan.details["directions"]:
        # plumbing: the planner reports plan_slip_forces' number (the same code path). The independent
        # check of the slip force is MuJoCo's, test_validate_mujoco.py (soccer F2 within 5 %).
        assert d["planned_force_n"] == pytest.approx(res[d["name"]].force, rel=1e-4)
        # the reported first slip against the test's own per-direction SOCP (rel 1e-5, as above), or below it where
        # the event-driven first slip with the limits released binds (the soccer ball's F1 since the skin is in
        # contact: 13.45 N against the cones' 13.82 N)
        own = min(own_socp[d["name"]], res[d["name"]].first_slip)
        assert d["first_slip_force_n"] == pytest.approx(own, rel=1e-5)
        assert d["planned_force_n"] > d["first_slip_force_n"]


#: every way a direction's analysis ends (graspopt.planning.stu.slip; "skin_friction": certified by the nonlinear statics)
ENDS = ("slip", "lost", "let_go", "gross_slip", "cap", "limit_cycle", "stage_cap", "no_state", "skin_friction")


@pytest.mark.parametrize("mu", [3.6, 5.0])
def test_high_friction_plans_end(mu, tmp_path):
    """Issue 23 (bounded time): the soccer ball at friction 3.6 to 5 (the schema allows [0, 5]) used to loop in
    the slip analysis: once the first cups slid, a root joint was released and locked again at one load,
    forever. The plan must end, its certificate standing; a direction whose analysis met that chatter ends
    there ("limit_cycle"), never below its own first slip. Independent number: the required 1.5 x 2 N (the
    task's), which the least-vacuum plan meets (measured with the skin's friction: 5.89 N at mu 3.6, where the
    hold's own cups need 44 kPa). A refusal on the time bound is an end too (point 8)."""
    import re

    text = (ROOT / "problems" / "stu_soccer_ball.toml").read_text()
    path = tmp_path / f"soccer_mu{mu}.toml"
    path.write_text(re.sub(r"(?m)^friction = .*$", f"friction = {mu}", text))
    prob = graspopt.load_problem(path)
    try:
        plan = graspopt.plan(prob)
    except Infeasible as e:
        assert e.group == "time", str(e)
        return
    assert plan.values["resistible_force_n"] >= 1.5 * 2.0 * (1 - 1e-6)
    for d in plan.details["directions"]:
        assert d["slip_end"] in ENDS
        assert d["planned_force_n"] >= d["first_slip_force_n"] * (1 - 1e-9)
