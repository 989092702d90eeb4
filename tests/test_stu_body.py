"""The STU finger's body in contact (issue 23 point 2): the skin's contact points in the statics.

Independent numbers: the formation's own gap function (:func:`graspopt.mechanics.stu.formation._gaps`, a second
implementation of the skin's geometry) and finite differences of the gaps for the Jacobian rows; the nonlinear hold
(Newton on the full kinematics) against the statics linearised at a neighbouring hold; the issue's -0.05 mm bound
on the skin's clearance.
"""

from __future__ import annotations

import glob
import math
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.body import BODY_ROUND_M
from graspopt.mechanics.stu.formation import _gaps
from graspopt.mechanics.stu.formed_state import reference_statics
from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
from graspopt.mechanics.stu.statics import statics_maps

ROOT = Path(__file__).resolve().parents[1]
G = 9.80665


@pytest.fixture(scope="module")
def melon():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    model = stu_model(prob.gripper)
    _, ref = reference_statics(prob.gripper, prob.object.radius, prob.object.kind, "bohe", model)
    return prob, model, ref


def test_body_gaps_are_the_formations_and_their_jacobian_the_finite_differences(melon):
    prob, model, ref = melon
    bm = ref.st.body_model
    rng = np.random.default_rng(4)
    q = ref.st.q + rng.normal(0.0, 0.005, ref.st.q.size)
    c = ref.wrap.center + np.array([0.0, 4e-4, -7e-4])
    g, n, r = bm.kinematics(q, c)
    a = bm.normal_jacobian(q, c)
    ns = g.size // 2
    for side, sign in ((0, 1.0), (1, -1.0)):
        ref_g = _gaps(bm.chain, q[bm.joints[side]], np.array([sign * c[1], c[2]]), prob.object.radius, False, False)[0]
        np.testing.assert_allclose(g[side * ns : (side + 1) * ns], ref_g, atol=1e-15)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0) and np.allclose(np.cross(r, n), 0.0, atol=1e-15)
    h = 1e-7
    for j in rng.choice(q.size, 12, replace=False):
        dq = np.zeros(q.size)
        dq[j] = h
        fd = (bm.kinematics(q + dq, c)[0] - bm.kinematics(q - dq, c)[0]) / (2 * h)
        np.testing.assert_allclose(a[:, j], fd, atol=1e-8)


def test_body_law_is_c1_and_compressive(melon):
    """The rounded law: 0 off the object, k (δ + ε/2) beyond ε, continuous with its slope at both joins."""
    _, _, ref = melon
    bm = ref.st.body_model
    k, eps = bm.k, BODY_ROUND_M
    d = np.array([1e-6, 0.0, -0.5 * eps, -eps, -2 * eps])
    w, kt = bm.forces(d + bm.g0[:5], np.arange(5))
    np.testing.assert_allclose(w, [0.0, 0.0, -k * eps / 8, -k * eps / 2, -1.5 * k * eps], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(kt, [0.0, 0.0, 0.5 * k, k, k], rtol=1e-12)
    assert np.all(w <= 0.0)


def test_linearised_body_forces_follow_the_nonlinear_hold(melon):
    """The maps linearised at the hold at stroke s predict the hold at s + 2 µm (Newton on the full kinematics):
    the body points' forces within 2 % of their change, the cups' within 2 %."""
    prob, model, ref = melon
    st = ref.st
    g = np.array([0.0, 0.0, prob.object.mass * G])
    s = ref.stroke + 0.3e-3
    h0 = nonlinear_hold(model, st, ref.wrap.center, s, g, ring=True, tol=RELINEARISE_HOLD_TOL)
    h1 = nonlinear_hold(model, st, ref.wrap.center, s + 2e-6, g, ring=True, start=h0, tol=RELINEARISE_HOLD_TOL)
    assert h0.statics.body is not None and h0.statics.body.nb > 0
    assert np.array_equal(h0.statics.body.index, h1.statics.body.index)  # the same points in contact
    maps = statics_maps(h0.statics, np.eye(3), g, ring=True)
    x = maps.state(s + 2e-6, 0.0, None)
    dwb_lin = x["wb"] - h0.statics.body.w_ref
    dwb = h1.statics.body.w_ref - h0.statics.body.w_ref
    assert np.max(np.abs(dwb)) > 1e-3  # N: the stroke step loads the skin
    assert np.max(np.abs(dwb_lin - dwb)) <= 0.02 * np.max(np.abs(dwb))
    dw_lin, dw = x["w"] - h0.w, h1.w - h0.w
    assert np.max(np.abs(dw_lin - dw)) <= 0.02 * np.max(np.abs(dw))


def test_body_compressive_certificate_is_never_above_the_bilateral_one(melon):
    """``body_compressive``: each body point stays compressive in the certified state (by the maps), at a load no
    higher than the bilateral certificate's."""
    from graspopt.planning.planners.stu import load_directions
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP

    prob, model, ref = melon
    g = np.array([0.0, 0.0, prob.object.mass * G])
    s = ref.stroke + 0.3e-3
    hold = nonlinear_hold(model, ref.st, ref.wrap.center, s, g, ring=True, tol=RELINEARISE_HOLD_TOL)
    dirs, _ = load_directions(prob.task.load_set, "bohe")
    maps = statics_maps(hold.statics, dirs, g, ring=True)
    kw = dict(mu=prob.object.friction, cup_area=math.pi * prob.gripper.cup_radius**2, vacuum_max=80e3)
    for k in range(len(dirs)):
        bi = StaticsSOCP.for_problem(StaticsProblem(maps, vacuum=75e3, stroke=s, states=(k,), **kw)).solve()
        uni = StaticsSOCP.for_problem(
            StaticsProblem(maps, vacuum=75e3, stroke=s, states=(k,), body_compressive=True, **kw)
        ).solve()
        assert uni.t <= bi.t * (1 + 1e-7)
        assert np.max(maps.state(s, uni.t, k)["wb"]) <= 1e-6


def test_plan_reports_the_body(melon):
    prob, _, _ = melon
    d = graspopt.plan(prob).details
    assert d["body_force_hold_n"] > 0.0  # the skin carries part of the squeeze
    assert d["min_body_clearance_mm"] >= -0.05
    assert d["formation"]["sealed_only"] and d["formation"]["reference_stroke_mm"] > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(glob.glob(str(ROOT / "problems" / "stu_*.toml"))), ids=lambda p: Path(p).stem)
def test_no_shipped_plan_has_the_body_inside_the_object(path):
    """Issue 23 point 2 on every shipped STU file (the three objects and the paper's twelve load tests)."""
    plan = graspopt.plan(graspopt.load_problem(path))
    assert plan.details["min_body_clearance_mm"] >= -0.05


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(glob.glob(str(ROOT / "problems" / "stu_*.toml"))), ids=lambda p: Path(p).stem)
def test_no_certified_state_pulls_on_the_skin(path):
    """Issue 23 point 2: no skin point pulls in the hold or in any direction's analysed states up to its first slip
    (the certificate), on every shipped STU file. Before the body points and joint limits were settled together
    (graspopt.planning.stu.settle) the melon's, the soccer ball's and two R_min cylinders' did (0.095, 1.43, 4.30,
    3.02 N); measured now <= 1e-9 N on all 15."""
    plan = graspopt.plan(graspopt.load_problem(path))
    assert plan.details["body_contact_ok"], plan.details["body_force_max_n"]
