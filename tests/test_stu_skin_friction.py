"""The finger skin's friction on the object (:mod:`graspopt.mechanics.stu.body`, ``skin_friction``; issue 23 point 2).

Expected values: closed forms of the saturating spring (its limits: the linear spring ``k d`` inside the cone, the
cone's radius far outside it), central finite differences of the same forces and residuals (a second method for the
rows' Jacobians and the hold's tangent with the friction's coupling to the push), and Coulomb's bound.
"""

from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt._units import G0
from graspopt.io.problem import parse_problem
from graspopt.mechanics.stu.body import _saturate

ROOT = Path(__file__).resolve().parents[1]


def _soccer(**task):
    with open(ROOT / "problems" / "stu_soccer_ball.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(task)
    return parse_problem(data, name="soccer")


@pytest.fixture(scope="module")
def reference():
    """The soccer ball's formed reference with the skin's friction (the ball's μ)."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import reference_statics

    prob = _soccer()
    g, obj = prob.gripper, prob.object
    model = stu_model(g)
    _, ref = reference_statics(g, obj.radius, obj.kind, "bohe", model, skin_mu=obj.friction)
    return prob, model, ref


def test_saturation_limits_and_derivatives():
    """``k d`` to 1e-6 relative at 1e-4 of the cone, ``cap d/|d|`` to 1e-3 at 1e3 times it, 1/√2 of the cone where
    the linear spring reaches it (``p = 2``); the diagonal tangent and ``∂f/∂cap`` against central differences
    (1e-6 relative)."""
    k = 1e6
    d = np.array([[3e-10, -4e-10], [3e-4, -4e-4], [3e-7, 4e-7], [0.0, 5e-7]])
    cap = np.array([0.5, 0.5, 0.5, 0.5])
    f, kd, dcap = _saturate(d, k, cap)
    assert np.allclose(f[0], k * d[0], rtol=1e-6)
    assert np.allclose(f[1], 0.5 * d[1] / np.linalg.norm(d[1]), rtol=1e-3)
    assert np.linalg.norm(f[3]) == pytest.approx(0.5 / np.sqrt(2.0), rel=1e-12)  # k |d| = cap
    h = 1e-12
    for i in range(2):
        dp, dm = d.copy(), d.copy()
        dp[:, i] += h
        dm[:, i] -= h
        fd = (_saturate(dp, k, cap)[0][:, i] - _saturate(dm, k, cap)[0][:, i]) / (2 * h)
        assert np.allclose(kd[2:, i], fd[2:], rtol=1e-6), (i, kd[:, i], fd)
    hc = 1e-7
    fdc = (_saturate(d, k, cap + hc)[0] - _saturate(d, k, cap - hc)[0]) / (2 * hc)
    assert np.allclose(dcap, fdc, rtol=1e-5, atol=1e-12)


def test_tangential_rows_match_finite_differences(reference):
    """Each anchored point's two tangential rows: their force change for a joint step, an object translation and a
    rotation is ``k (a δq - U u)`` within 1e-4 of its size (central differences of the forces themselves)."""
    from graspopt.mechanics.stu.hold import nonlinear_hold

    prob, model, ref = reference
    st = ref.st
    hold = nonlinear_hold(model, st, ref.wrap.center, float(np.max(st.D.T @ st.q)) + 1e-4,
                          np.array([0.0, 0.0, prob.object.mass * G0]), ring=True)  # fmt: skip
    bm = st.body_model
    c = ref.wrap.center + hold.u[:3]
    b = bm.linear(hold.q, c, hold.u[3:])
    t = b.comp != 0
    assert t.sum() >= 8
    rng = np.random.default_rng(3)
    for dq, du in (
        (1e-9 * rng.standard_normal(hold.q.size), np.zeros(6)),
        (np.zeros(hold.q.size), np.r_[1e-9 * rng.standard_normal(3), 0.0, 0.0, 0.0]),
        (np.zeros(hold.q.size), np.r_[0.0, 0.0, 0.0, 1e-8 * rng.standard_normal(3)]),
    ):
        bp = bm.linear(hold.q + dq, c + du[:3], hold.u[3:] + du[3:])
        bm_ = bm.linear(hold.q - dq, c - du[:3], hold.u[3:] - du[3:])
        assert np.array_equal(bp.index, b.index) and np.array_equal(bm_.index, b.index)
        fd = 0.5 * (bp.w_ref - bm_.w_ref)
        lin = b.rate(dq, du)
        scale = np.abs(fd[t]).max()
        assert scale > 0
        assert np.abs(fd[t] - lin[t]).max() <= 1e-4 * scale, (np.abs(fd[t] - lin[t]).max(), scale)


def test_hold_tangent_with_the_friction_matches_finite_differences(reference):
    """The hold's tangent (the rows' stiffness and the friction's coupling to the push) against central differences
    of the hold's residual at a wound state, within 1e-3 of the largest entry."""
    from graspopt.mechanics.stu.hold import nonlinear_hold
    from graspopt.mechanics.stu.hold_eval import HoldEvaluator

    prob, model, ref = reference
    st = ref.st
    load = np.array([0.0, 0.0, prob.object.mass * G0])
    hold = nonlinear_hold(model, st, ref.wrap.center, float(np.max(st.D.T @ st.q)) + 3e-4, load, ring=True)
    ev = HoldEvaluator(model, st, ref.wrap.center, True, True)
    x0 = np.concatenate([hold.q, hold.u, hold.lam + 1.0])
    nq = hold.q.size

    def res(x):
        return ev(x[:nq], x[nq : nq + 6], x[nq + 6 :], hold.stroke, load)[0]

    M = ev.tangent(ev(x0[:nq], x0[nq : nq + 6], x0[nq + 6 :], hold.stroke, load)[1], None)
    # the columns of the joints proximal to the skin in contact and the object's translation
    b = hold.statics.body
    cols = list(np.flatnonzero(np.any(b.a != 0.0, axis=0))[::4]) + [nq, nq + 1, nq + 2]
    h = 1e-10
    err, big = 0.0, 0.0
    for j in cols:
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        fd = (res(xp) - res(xm)) / (2 * h)
        err, big = max(err, float(np.abs(fd - M[:, j]).max())), max(big, float(np.abs(fd).max()))
    assert err <= 1e-3 * big, (err, big)


def test_the_hold_keeps_every_skin_point_within_coulombs_cone(reference):
    """At the hold wound 0.3 mm past the reference: the tangential force of every skin point within μ times its push
    (1e-9 N), and at least one point on its cone (the winding's shear reaches it: within 2 %)."""
    from graspopt.mechanics.stu.hold import nonlinear_hold

    prob, model, ref = reference
    st = ref.st
    hold = nonlinear_hold(model, st, ref.wrap.center, float(np.max(st.D.T @ st.q)) + 3e-4,
                          np.array([0.0, 0.0, prob.object.mass * G0]), ring=True)  # fmt: skip
    b = hold.statics.body
    push = {int(i): -w for i, w, c in zip(b.index, b.w_ref, b.comp, strict=True) if c == 0}
    ft: dict[int, list[float]] = {}
    for i, w, c in zip(b.index, b.w_ref, b.comp, strict=True):
        if c:
            ft.setdefault(int(i), []).append(float(w))
    ratio = []
    for i, (f1, f2) in ft.items():
        assert np.hypot(f1, f2) <= prob.object.friction * max(push[i], 0.0) + 1e-9, i
        if push[i] > 1e-3:
            ratio.append(np.hypot(f1, f2) / (prob.object.friction * push[i]))
    assert max(ratio) >= 0.98


def test_a_plan_with_the_skins_friction_is_certified_by_the_nonlinear_statics():
    """The stuck-lip soccer ball at 72 kPa with ``skin_friction``: the formation reports the ball's μ (the
    frictionless plan 0), every direction is certified by the nonlinear statics, the plan claims no more than its
    certificate at 1 mm, and a plain bisection of the same nonlinear statics (a second search: 20 halvings from
    twice the certificate, the skin re-anchored at the hold) lands within 0.5 % of each direction's certificate."""
    from dataclasses import replace as _replace

    from graspopt.mechanics.stu.hold import nonlinear_hold
    from graspopt.planning.stu import formed
    from graspopt.planning.stu.slip_plan import plan_statics

    plain = graspopt.plan(_soccer(required_force_n=0.2, vacuum_kpa=72.0, lip_shear=True, skin_friction=False))
    prob = _soccer(required_force_n=0.2, vacuum_kpa=72.0, lip_shear=True, skin_friction=True)
    plan = graspopt.plan(prob)
    assert plan.details["formation"]["skin_friction"] == pytest.approx(prob.object.friction)
    assert plain.details["formation"]["skin_friction"] == 0.0
    assert plan.details["limit_states"] == "nonlinear"
    ps = plan_statics(prob, plan)
    h0 = nonlinear_hold(ps["model"], ps["st"], ps["wrap"].center, plan.si["tendon_stroke"], ps["gravity"],
                        start=ps["hold"], **ps["kw"])  # fmt: skip
    bm = ps["st"].body_model.reanchored(h0.q, ps["wrap"].center + h0.u[:3], h0.u[3:])
    st_c = _replace(ps["st"], body_model=bm)
    for k, d in enumerate(plan.details["directions"]):
        assert d["certificate_method"].startswith("nonlinear"), d
        assert d["planned_force_n"] == d["first_slip_force_n"]
        t = d["first_slip_force_n"]
        old = formed.BISECT_STEPS
        formed.BISECT_STEPS = 20
        try:
            tb, _ = formed.nonlinear_first_slip(ps["model"], st_c, ps["wrap"].center, plan.si["tendon_stroke"],
                                                ps["gravity"], ps["directions"][k], 2.0 * t, mu=prob.object.friction,
                                                vacuum=plan.si["vacuum_pa"], cup_area=plan.details["cup_area_m2"],
                                                tension_max=prob.gripper.tendon_tension_max, start=h0, **ps["kw"])  # fmt: skip
        finally:
            formed.BISECT_STEPS = old
        assert tb == pytest.approx(t, rel=5e-3), (d["name"], tb, t)


def test_skin_friction_must_be_a_boolean():
    """``skin_friction = "yes"`` is bad input: one line naming the key."""
    from graspopt.errors import InvalidInput

    with pytest.raises(InvalidInput) as e:
        _soccer(skin_friction="yes")
    assert "skin_friction" in str(e.value)
    assert replace  # (dataclasses.replace: used by the slow tests' problems)


def test_the_least_vacuum_with_the_skins_friction_meets_its_certificate():
    """The stuck-lip soccer ball at 1.2 N x 1.5 with ``skin_friction`` plans below the pump's vacuum, and its least
    vacuum is consistent with the certificate's own search (a second computation on the same statics: the cones'
    radii from the holds at the required load, :func:`~graspopt.planning.stu.formed.skin_least_vacuum`, against the
    first slip found by secants through the margins at that vacuum): the worst direction's first slip there is the
    required load within 1 %."""
    from dataclasses import replace as _replace

    from graspopt.mechanics.stu.hold import nonlinear_hold
    from graspopt.planning.stu import formed
    from graspopt.planning.stu.slip_plan import plan_statics

    prob = _soccer(required_force_n=1.2, lip_shear=True, skin_friction=True)
    plan = graspopt.plan(prob)
    assert plan.values["vacuum_kpa"] < prob.gripper.vacuum_max / 1e3
    assert plan.values["resistible_force_n"] >= 1.8 * (1 - 1e-6)
    ps = plan_statics(prob, plan)
    stroke, area, mu = plan.si["tendon_stroke"], plan.details["cup_area_m2"], prob.object.friction
    need = formed.skin_least_vacuum(ps["model"], ps["st"], ps["wrap"], ps["hold"], stroke, ps["gravity"],
                                    ps["directions"], 1.8, area, mu, "pooled", ps["kw"])  # fmt: skip
    h0 = nonlinear_hold(ps["model"], ps["st"], ps["wrap"].center, stroke, ps["gravity"], start=ps["hold"], **ps["kw"])
    st_c = _replace(ps["st"], body_model=ps["st"].body_model.reanchored(h0.q, ps["wrap"].center + h0.u[:3], h0.u[3:]))
    worst = min(
        formed.margin_first_slip(
            ps["model"],
            st_c,
            ps["wrap"].center,
            stroke,
            ps["gravity"],
            d,
            1.8,
            mu=mu,
            vacuum=need,
            cup_area=area,
            tension_max=prob.gripper.tendon_tension_max,
            start=h0,
            **ps["kw"],
        )[0]  # fmt: skip
        for d in ps["directions"]
    )
    assert worst == pytest.approx(1.8, rel=1e-2)


def test_skin_rows_statics_terms_against_the_dense_products(reference):
    """The skin's rows' terms of the statics matrix by the chain's suffix sums (the compiled kernel and its NumPy
    form, :meth:`BodyStatics.add_to`) against the dense products ``aᵀ K a``, ``Uᵀ K a``, ``Uᵀ K U`` and the coupled rows'
    ``aᵀ C a_n`` written out here, on a perturbed state with stuck and sliding points (1e-12 of the largest entry);
    ``aᵀ w`` and ``a δq`` likewise; the dense rows ``a`` against central differences of the rows' displacements."""
    prob, model, ref = reference
    bm = ref.st.body_model
    rng = np.random.default_rng(1)
    q = ref.st.q + rng.normal(0.0, 0.02, ref.st.q.size)
    c = ref.wrap.center + np.array([0.0, 0.0, -3e-4])
    b = bm.linear(q, c, np.array([0.001, 0.002, -0.001]))
    ep = b.elastoplastic(bm.mu, bm.kt)
    assert b.nb > 100 and b.pairs[0].size > 50 and np.any(ep.k == 0.0)  # both kinds of point
    nq, nu = q.size, 6
    n = nq + nu + 2
    for be in (b, ep):
        a, U, k = be.a, be.U[:, :nu], be.k
        r, m = be.pairs
        cr = be.couple[r][:, None]
        D = np.zeros((n, n))
        D[:nq, :nq] = a.T @ (k[:, None] * a) + a[r].T @ (cr * a[m])
        D[nq : nq + nu, :nq] = U.T @ (k[:, None] * a) + U[r].T @ (cr * a[m])
        D[:nq, nq : nq + nu] = -(a.T @ (k[:, None] * U)) - a[r].T @ (cr * U[m])
        D[nq : nq + nu, nq : nq + nu] = -(U.T @ (k[:, None] * U)) - U[r].T @ (cr * U[m])
        scale = np.abs(D).max()
        for compiled in (True, False):
            M = np.zeros((n, n))
            be.add_to(M, nq, nu, compiled=compiled)
            assert np.abs(M - D).max() <= 1e-12 * scale
        w, dq = rng.normal(size=(be.nb, 2)), rng.normal(size=(nq, 3))
        assert np.abs(be.a_T(w) - a.T @ w).max() <= 1e-12 * np.abs(a.T @ w).max()
        assert np.abs(be.a_dot(dq) - a @ dq).max() <= 1e-12 * np.abs(a @ dq).max()
    # the rows' joint coefficients: each row's direction times its point's velocity per joint, by central differences
    h = 1e-7
    for j in rng.choice(nq, 6, replace=False):
        dq = np.zeros(nq)
        dq[j] = h
        dp = (bm.points(q + dq) - bm.points(q - dq)) / (2 * h)
        normal = np.flatnonzero(b.comp == 0)
        v = dp[b.index[normal]]
        nrm = bm.kinematics(q, c)[1][b.index[normal]]
        np.testing.assert_allclose(b.a[normal, j], (v * nrm).sum(axis=1), atol=1e-8)


def test_the_fountain_pen_plans_with_the_lips_stuck_and_the_skins_friction():
    """The shipped pen's winding with the skin's friction: its hold at 10.234 mm stalls under full Newton steps
    (residual 0.006 after 200) and is found with backtracked ones; the plan then certifies the pen's 1.5 x 2 N in both
    directions (the file's requirement)."""
    with open(ROOT / "problems" / "stu_fountain_pen.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(lip_shear=True, skin_friction=True)
    prob = parse_problem(data, name="pen")
    plan = graspopt.plan(prob)
    need = prob.task.safety_factor * prob.task.required_force
    assert plan.values["resistible_force_n"] >= need * (1.0 - 1e-9)
    assert all(d["first_slip_force_n"] >= need * (1.0 - 1e-9) for d in plan.details["directions"])
