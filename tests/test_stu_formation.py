"""Forming an STU grasp from the open hand, the finger body's clearance, the certificate's joint limits (issue 23,
points 1, 2, 5).

Independent numbers: Pinocchio's forward kinematics of the URDF (against the formation's own planar chain), the
sphere's out-of-plane offset at a cup ``R - sqrt(R² - x²)`` (closed form), the nonlinear statics' joint limits and
wire tensions at the certified loads.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.errors import Infeasible
from graspopt.io.specs.grippers import STUHandSpec
from graspopt.kinematics.model import stu_model
from graspopt.kinematics.urdf import STUGeometry
from graspopt.kinematics.wrap import wrap_bohe
from graspopt.mechanics.stu.formation import finger_chain, formation
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]
SPEC = STUHandSpec()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_planar_chain_is_the_urdf(seed):
    """The formation's planar finger (skin-surface cup points) against Pinocchio's cup frames of the URDF, 1e-12 m."""
    rng = np.random.default_rng(seed)
    model = stu_model(SPEC)
    chain = finger_chain(SPEC)
    geom = STUGeometry.from_spec(SPEC)
    qs = rng.uniform(0.0, 0.05, geom.segments)
    q = model.neutral()
    for j in range(geom.segments):
        q[model.joint_index(f"right_j{j}")] = qs[j]
    p, _ = chain.points(qs, chain.cup_seg, chain.cup_xi)
    frames = model.contact_frames(q, [f"right_cup_{n}" for n in chain.cup_names])
    for k, f in enumerate(frames):
        assert f.position[0] == pytest.approx(chain.cup_x[k], abs=1e-12)
        assert f.position[1:] == pytest.approx(p[k], abs=1e-12)


def test_planar_chain_jacobian_by_finite_differences():
    chain = finger_chain(SPEC)
    q = np.random.default_rng(3).uniform(0.0, 0.03, chain.n)
    _, J = chain.points(q, chain.body_seg, chain.body_xi)
    h = 1e-7
    for j in (0, 7, 31, chain.n - 1):
        dq = np.zeros(chain.n)
        dq[j] = h
        fd = (
            chain.points(q + dq, chain.body_seg, chain.body_xi)[0]
            - chain.points(q - dq, chain.body_seg, chain.body_xi)[0]
        ) / (2 * h)
        assert J[:, :, j] == pytest.approx(fd, abs=1e-8)


def test_sphere_cups_hover_by_the_out_of_plane_offset():
    """Closing on a sphere, the skin's centre line touches; a cup at x = ±cup_offset never comes closer than the
    sphere's offset there, R - sqrt(R² - x²) (0.212 mm at the 85 mm melon), and comes within 0.05 mm of it as the
    contact rolls past (the chain's chords); the skin stays outside (penalty: 0.01 mm)."""
    R = 0.085
    w = wrap_bohe(SPEC, R)
    f = formation(SPEC, R, w.center[2], 4.7e-3, sphere=True)
    x = STUGeometry.from_spec(SPEC).cup_offset
    off = R - math.sqrt(R * R - x * x)
    assert off == pytest.approx(0.212e-3, abs=1e-6)
    assert np.all(f.cup_gap >= off - 1e-5)
    assert np.all(f.cup_gap <= off + 0.05e-3)
    assert f.body_clearance >= -1e-5
    assert f.first_touch_stroke is not None and f.first_touch_stroke < 1e-4  # the open finger touches at P
    assert f.converged


def test_cylinder_cups_touch():
    """On a cylinder the surface is the same at every x: the cups the skin brings onto it touch (gap 0 to 0.01 mm)."""
    R = 0.085
    w = wrap_bohe(SPEC, R)
    f = formation(SPEC, R, w.center[2], 4.7e-3, sphere=False)
    assert np.min(f.cup_gap) <= 1e-5
    assert f.body_clearance >= -1e-5


@pytest.fixture(scope="module")
def melon():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    return prob, graspopt.plan(prob)


def test_plan_reports_formation(melon):
    prob, plan = melon
    d = plan.details
    assert d["cups_planned"] == 16
    assert {len(v) for v in d["cups_sealed"].values()} == {8}  # within the lip reach (0.63 mm at 80 kPa)
    assert d["first_touch_stroke_mm"] is not None
    assert set(d["formation"]["cup_gap_min_mm"]) == {c["name"] for c in d["contacts"]}


def test_without_lip_reach_a_sphere_grasp_does_not_form():
    """A lip that closes no gap seals no cup on a sphere (the out-of-plane offset above): the plan is refused."""
    prob = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    prob = replace(prob, gripper=replace(prob.gripper, lip_reach=0.0))
    with pytest.raises(Infeasible, match="does not form|no cup left|resists"):
        graspopt.plan(prob)


def test_certified_states_keep_the_joint_limits():
    """The melon's ±y certificate (its linear state put a free joint past its stop): the nonlinear statics at that
    load keep every joint in [0, q_max] and the wire within [0, 40 N] with every cup in its cone, and fail 5 % above.
    On the wrap's statics, so with the lips at rest and the skin frictionless (the default's states:
    tests/test_stu_certified_state.py)."""
    from graspopt.mechanics.stu.hold import cone_margin, nonlinear_hold
    from graspopt.mechanics.stu.statics import statics_at_wrap

    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_melon.toml"))
    plan = graspopt.plan(prob)
    d = {x["name"]: x for x in plan.details["directions"]}
    assert d["+y"]["certificate_method"].startswith("nonlinear")
    model = stu_model(prob.gripper)
    wrap, st = statics_at_wrap(prob.gripper, prob.object.radius, "bohe", model)
    g = np.array([0.0, 0.0, prob.object.mass * 9.80665])
    s, P = plan.si["tendon_stroke"], plan.si["vacuum_pa"]
    area = math.pi * prob.gripper.cup_radius**2
    t = d["+y"]["first_slip_force_n"]
    hold = nonlinear_hold(model, st, wrap.center, s, g, ring=True)
    h = nonlinear_hold(model, st, wrap.center, s, g, ring=True, load=np.array([0.0, t, 0.0]), start=hold)
    assert np.all(h.q >= -1e-9) and np.all(h.q <= model.upper_limits() + 1e-9)
    assert 0.0 <= h.lam.min() and h.lam.max() <= 40.0
    assert np.min(cone_margin(h, prob.object.friction, P, area)) >= -1e-6
    # the certificate is the smaller of this and the event-driven first slip (which releases a joint the limit would
    # have to pull): one of the two is binding
    assert t == pytest.approx(min(t, d["+y"]["first_slip_with_limit_release_n"]), rel=1e-12)
    assert plan.details["joint_limits_ok"] and plan.details["wire_slack_ok"]


def test_no_plan_has_the_body_inside_the_object(melon):
    """Issue 23 point 2: the skin's smallest clearance from the object (the formation's geometric measure of the
    hold configuration) is at least -0.05 mm (the issue's bound)."""
    _, plan = melon
    assert plan.details["min_body_clearance_mm"] >= -0.05


@pytest.mark.parametrize(("R", "sphere", "stroke"), [(0.11, True, 1.9446e-3), (0.085, False, 3e-3)])
def test_closing_state_is_the_bound_constrained_minimum(R, sphere, stroke):
    """The closing's state at a stroke (the joint limits hard) against a second method, SciPy's trust-constr on the
    same energy with the limits as bounds and the stroke as a linear equality: the same joints on q = 0, the joints
    within 1e-6 rad, the energy no higher (1e-9 relative); the stroke holds to 1e-15 m and no joint is past a limit."""
    from scipy.optimize import Bounds, LinearConstraint, minimize

    from graspopt.mechanics.stu.closing_energy import PENALTY_N_PER_M, _equilibrium
    from graspopt.mechanics.stu.formation import FORMATION_SEGMENTS_MAX, _free_shape

    chain = finger_chain(SPEC, None, FORMATION_SEGMENTS_MAX)
    c = np.array([0.0, wrap_bohe(SPEC, R).center[2]])
    seg = np.concatenate([chain.body_seg, chain.cup_seg])
    xi = np.concatenate([chain.body_xi, chain.cup_xi])
    x2 = np.concatenate([np.zeros(chain.body_seg.size), chain.cup_x**2 if sphere else np.zeros(chain.cup_seg.size)])

    def energy(q):
        p, J = chain.points(q, seg, xi)
        d = p - c
        dist = np.sqrt(np.sum(d * d, axis=1) + x2)
        g = np.minimum(dist - R, 0.0)
        grad = chain.k * q + PENALTY_N_PER_M * np.einsum("m,mi,min->n", g, d / dist[:, None], J)
        return 0.5 * chain.k @ (q * q) + 0.5 * PENALTY_N_PER_M * g @ g, grad

    q0 = stroke * _free_shape(chain)
    q, ok = _equilibrium(chain, q0, stroke, c, R, sphere)
    assert ok and np.all(q >= 0.0) and np.all(q <= chain.upper)
    assert chain.arm * q.sum() == pytest.approx(stroke, abs=1e-15)
    ref = minimize(lambda x: energy(x), q0, jac=True, method="trust-constr", bounds=Bounds(0.0, chain.upper),
                   constraints=[LinearConstraint(chain.arm * np.ones((1, chain.n)), stroke, stroke)],
                   options={"maxiter": 5000, "gtol": 1e-12, "xtol": 1e-14})  # fmt: skip
    assert np.abs(ref.x - q).max() <= 1e-6
    assert np.array_equal(q == 0.0, ref.x < 1e-7)
    assert energy(q)[0] <= ref.fun * (1 + 1e-9)
