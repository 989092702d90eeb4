"""STU wrap (Pinocchio FK), the half-enveloping planner on the problem files, and the ``graspopt stu`` CLI."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.cli import main
from graspopt.errors import Infeasible, InvalidInput
from graspopt.io.specs.grippers import STUHandSpec
from graspopt.kinematics.model import stu_model
from graspopt.kinematics.urdf import STUGeometry
from graspopt.kinematics.wrap import wrap_bohe, wrap_sohe
from graspopt.mechanics.stu import geometry as stu
from tests._stu import complete_model, lips_at_rest

ROOT = Path(__file__).resolve().parents[1]
SPEC = STUHandSpec()
HAND = stu.HandGeometry.from_spec(SPEC)
G = 9.80665


def _hold_maps(prob, plan):
    """The plan's statics rebuilt here: the wrap, Newton's nonlinear hold at the plan's stroke, the maps
    linearised there (what the planner's fixed point converges to, within 1 nm of stroke)."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import reference_statics
    from graspopt.mechanics.stu.hold import nonlinear_hold
    from graspopt.mechanics.stu.statics import statics_maps
    from graspopt.planning.planners.stu import load_directions

    model = stu_model(prob.gripper)
    mode = plan.values["mode"]
    # the planner's reference: the formed configuration, the body in contact (graspopt.mechanics.stu.formed_state)
    _, ref = reference_statics(prob.gripper, prob.object.radius, prob.object.kind, mode, model)
    wrap, st = ref.wrap, ref.st
    g = np.array([0.0, 0.0, prob.object.mass * G])
    ring = prob.task.cup_model == "ring"
    hold = nonlinear_hold(model, st, wrap.center, plan.si["tendon_stroke"], g, ring=ring)
    dirs, names = load_directions(prob.task.load_set, mode)
    maps = statics_maps(hold.statics, dirs, g, moment_balance=prob.task.moment_balance, ring=ring)
    return model, st, hold, maps, names


def _own_limits(prob, plan, maps, names):
    """Each direction's largest load at the plan's (vacuum, stroke): one StaticsSOCP per direction."""
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP

    mu, S = prob.object.friction, math.pi * prob.gripper.cup_radius**2
    kw = dict(vacuum=plan.si["vacuum_pa"], stroke=plan.si["tendon_stroke"])
    return {
        nm: StaticsSOCP.for_problem(StaticsProblem(maps, mu, S, prob.gripper.vacuum_max, states=(k,), **kw)).solve().t
        for k, nm in enumerate(names)
    }


def _cone_slack(prob, plan, x):
    """Least slack of every cup limit in state x, relative: the ring cup inside MuJoCo's elliptic cone of a condim-6
    contact with friction (mu, mu r, r/2), (f_t/mu)^2 + (tau_n/(mu r))^2 + (tau_t/(r/2))^2 <= (f_n + P S)^2, the
    validation scene's; the wire in [0, T_max]."""
    P, r, mu = plan.si["vacuum_pa"], prob.gripper.cup_radius, prob.object.friction
    S = math.pi * r**2
    w, lam = x["w"], x["lam"]
    C = w[:, 2] + P * S
    ell = np.sqrt((w[:, 0] / mu) ** 2 + (w[:, 1] / mu) ** 2 + (w[:, 5] / (mu * r)) ** 2
                  + (w[:, 3] / (r / 2)) ** 2 + (w[:, 4] / (r / 2)) ** 2)  # fmt: skip
    cone = (C - ell) / C.max()
    T = prob.gripper.tendon_tension_max  # N: the motor's limit
    return min(cone.min(), lam.min() / T, (T - lam.max()) / T)


@pytest.mark.parametrize("n_sets", [2, 3, 4])
def test_fk_contact_angles_equal_eq9(n_sets):
    """Wrap starting at the root-most contacting cup (the paper's tangent point P): the cup normals
    from FK are theta/2 - i Δα with Δα = pitch / R (eq. 9, Δx = the cup pitch), to 1e-9 rad."""
    lx = SPEC.l_end + (n_sets - 1) * SPEC.cup_pitch
    # the cups lie on the skin, the board's mid-plane one skin offset outside it: eq. (1) and (9) hold for the
    # mid-plane's circle of R + e (same centre)
    e = STUGeometry.from_spec(SPEC).skin_offset
    radius = stu.bohe_radius(HAND, lx) - e
    if radius + e < stu.r_min_bohe(HAND):
        pytest.skip("wrap beyond R_min")
    w = wrap_bohe(SPEC, radius)
    assert len(w.frames) == 4 * n_sets  # 2 fingers x n sets x 2 cups
    dalpha = SPEC.cup_pitch / (radius + e)
    for f, phi in zip(w.frames, w.angles, strict=True):
        k = int(f.name.split("_cup_")[1][:-1])
        i = n_sets - 1 - k  # paper index from P toward the tip
        assert abs(phi - (SPEC.theta / 2 - i * dalpha)) < 1e-9
        assert abs(f.normal[0]) < 1e-12  # planar
    assert w.gap < 2e-4  # m: cups within O(L^2/R) of the surface for 2 mm segments


def test_wrap_general_radius_angles_and_symmetry():
    radius = 0.11
    w = wrap_bohe(SPEC, radius)
    r_mid = radius + STUGeometry.from_spec(SPEC).skin_offset  # the board's mid-plane wraps R + e (skin on the object)
    lx = stu.bohe_wrap_length(HAND, r_mid)
    for f, phi in zip(w.frames, w.angles, strict=True):
        k = int(f.name.split("_cup_")[1][:-1])
        arc = lx - SPEC.l_end - k * SPEC.cup_pitch  # from P along the wrap
        assert abs(phi - (SPEC.theta / 2 - arc / r_mid)) < 1e-9
    right = [f for f in w.frames if f.name.startswith("right")]
    left = [f for f in w.frames if f.name.startswith("left")]
    for r, l in zip(right, left, strict=True):  # mirror images in y
        np.testing.assert_allclose(r.position * [1, -1, 1], l.position, atol=1e-12)
    assert np.all(w.q >= 0)
    # root stays straight up to P: joints before l - l_x are zero
    L = SPEC.length / SPEC.segments
    n_straight = int((SPEC.length - lx) / L)
    assert np.all(w.q[:n_straight] == 0)


@pytest.mark.parametrize("shape", ["arc", "tendon"])
def test_sohe_wrap_cups_touch_the_pen(shape):
    spec = STUHandSpec(root_bend_length=0.007)
    w = wrap_sohe(spec, 0.0045, shape=shape)
    assert w.cup_names == ("right_cup_0a", "right_cup_0b", "left_cup_0a", "left_cup_0b")
    assert w.gap < 1e-12  # solved on the chain: the cup normals pass through the centre
    # fingertip normals point toward the palm (-z): the push ejects toward the palm
    assert all(f.normal[2] < 0 for f in w.frames)
    if shape == "arc":  # the paper's eq. (4) geometry, on the chain, against its closed form
        g = stu.HandGeometry.from_spec(spec)
        # the closed form's finger line is the board's mid-plane, one skin offset outside the cups' surface
        e = STUGeometry.from_spec(spec).skin_offset
        assert w.bend == pytest.approx(stu.sohe_bend_for_radius(g, 0.0045 + e), abs=5e-3)  # chain vs arc


def test_sohe_tendon_wrap_is_the_free_fingers_equilibrium():
    """The default SOHE wrap is the shape one tendon gives the graded board with no contact force:
    k_j q_j is the same at every joint (= λ d), with k_j = E b h_j³ / (12 L) written out here from the
    gripper's keys (root 0.7 mm over the first ceil(l_x2 / L) joints, the rest 1 mm)."""
    spec = STUHandSpec(root_bend_length=0.007)
    w = wrap_sohe(spec, 0.0045)
    model = stu_model(spec)
    q = np.array([w.q[model.joint_index(f"right_j{j}")] for j in range(spec.segments)])
    L = spec.length / spec.segments
    n_root = math.ceil(0.007 / L - 1e-9)
    h = np.where(np.arange(spec.segments) < n_root, spec.root_board_thickness, spec.board_thickness)
    assert spec.root_board_thickness == pytest.approx(0.7e-3) and spec.board_thickness == pytest.approx(1e-3)
    k = spec.board_modulus * spec.board_width * h**3 / 12 / L
    torque = k * q
    assert np.ptp(torque) < 1e-12 * torque.max()
    assert w.bend == pytest.approx(q[:n_root].sum(), rel=1e-12)


def test_sohe_pen_does_better_with_a_thinner_root(monkeypatch):
    """Paper 3: the joints' stiffness is configured (the board's thickness) so that the finger root moves before
    the fingertip, and the hand "performs better". On the pen (SOHE): with a uniform 1 mm board the tendon curls
    the finger evenly through more than a half turn before the tips reach the pen, and the grasp needs the
    motor's whole 40 N; with a thinner root the same pen needs less vacuum and less wire tension."""
    from graspopt.planning.stu.budget import TimeBudget

    base = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")

    def plan(h_root_m):
        grip = dataclasses.replace(base.gripper, root_board_thickness=h_root_m)
        return graspopt.plan(dataclasses.replace(base, gripper=grip))

    # the outcome asserted is the physics', not a loaded host's clock: the time bound is off here
    monkeypatch.setattr(TimeBudget, "check", lambda self, where: None)

    w = wrap_sohe(dataclasses.replace(base.gripper, root_board_thickness=1.0e-3), base.object.radius)
    assert w.q.sum() / 2 > math.pi  # one finger's total turn [rad]
    thick, thin = plan(0.7e-3).values, plan(0.4e-3).values
    # the uniform board: its state needs the motor's whole 40 N (within 0.1 %), and with the joints' limits kept its
    # F1 certificate (the nonlinear statics' bisection, ended where Newton's method finds no state) straddles the
    # required 1.5 x 2 N by round-off (measured 2.58 and 3.52 N at strokes 1e-11 m apart: the SOCP's stroke in
    # metres or in millimetres): planned at the motor's limit, or refused
    try:
        uniform = plan(1.0e-3).values
    except Infeasible as e:
        assert e.group == "required_force", str(e)
    else:
        assert uniform["tendon_tension_n"] >= 0.999 * 40.0
        assert uniform["vacuum_kpa"] > thick["vacuum_kpa"]
    assert thin["vacuum_kpa"] < thick["vacuum_kpa"]
    assert thin["tendon_tension_n"] < thick["tendon_tension_n"] < 40.0


def test_plan_soccer_ball_is_bohe():
    plan = graspopt.plan(graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml"))
    v = plan.values
    assert plan.status == "optimal" and v["mode"] == "bohe"
    assert v["moment_balance"] is True and v["cup_model"] == "ring"  # the complete model by default
    assert 0 < v["tendon_tension_n"] <= 40.0  # N: the motor's limit (gripper default)
    assert 0 < v["vacuum_kpa"] <= 80
    # least vacuum: the set just holds (with the skin's friction certified at SKIN_VACUUM_MARGIN, 1 %, above the
    # nonlinear statics' least vacuum: within 2 % of the requirement)
    assert 1.5 * 2.0 <= v["resistible_force_n"] <= 1.5 * 2.0 * 1.02
    assert len(v["finger_q_rad"]) == 2 * SPEC.segments
    # the closed forms at the plan's vacuum, recomputed here from eq. (11) and (13) on the wrap's angles:
    # as printed (net push F_N - 2PS, friction mu (F_N + 2PS): the suction twice) and consistent (net push F_N)
    P, S, mu, fn = v["vacuum_kpa"] * 1e3, math.pi * 0.005**2, 0.6, 1.0
    phi = np.array(plan.details["contact_angles_rad"][0:6:2])
    cap = np.sum(mu * (fn + 2 * P * S) * np.cos(phi))
    f1 = 2 * (cap - np.sum((fn - 2 * P * S) * np.sin(phi)))
    assert v["f1_max_printed_n"] == pytest.approx(f1, rel=1e-9) and v["f1_max_n"] == v["f1_max_printed_n"]
    a, b = cap, np.sum((fn - 2 * P * S) * np.sin(phi))
    assert (v["f2_max_printed_n"] is None) == (a * a < b * b)  # (13) has no real value where a² < b²
    f1c = 2 * (cap - np.sum(fn * np.sin(phi)))
    assert v["f1_max_consistent_n"] == pytest.approx(f1c, rel=1e-9)
    assert v["f1_max_printed_n"] - v["f1_max_consistent_n"] == pytest.approx(4 * P * S * np.sum(np.sin(phi)), rel=1e-9)
    bc = np.sum(fn * np.sin(phi))
    assert v["f2_max_consistent_n"] == pytest.approx(2 * math.sqrt(cap**2 - bc**2), rel=1e-9)
    # the prescribed-push SOCP under the closed forms' assumption (forces only, point cups, one count) equals
    # the consistent (11) and is never below the consistent (13) (module docstring of mechanics.stu.geometry)
    assert v["f1_max_socp_n"] == pytest.approx(f1c, rel=1e-6)
    assert v["f2_max_socp_n"] >= v["f2_max_consistent_n"] * (1 - 1e-7)
    # the plan's self-reported statics residuals are not checked here: the equilibrium of its states is
    # recomputed from the wrenches in test_plan_contact_forces_balance_the_object


def test_plan_contact_forces_balance_the_object():
    """Independent check of the certificate, on the statics rebuilt at the plan's hold (not the planner's
    maps): at each direction's first slip and planned force the contact wrenches, the weight and the load
    balance (forces and moments about the centre), the finger statics hold through Pinocchio's
    Jacobians evaluated afresh, and the first slip is the direction's limit: every cup limit holds there
    and 1 % more breaks a cone or the tendon. On the linear slip analysis' model (the lips at rest, the skin
    frictionless: the default's certificates are the nonlinear statics', tests/test_stu_certified_state.py)."""
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml"))
    plan = graspopt.plan(prob)
    model, _, hold, maps, names = _hold_maps(prob, plan)
    hs = hold.statics
    weight = np.array([0, 0, 0.420 * G])
    s = plan.si["tendon_stroke"]
    assert [d["name"] for d in plan.details["directions"]] == list(names)
    for k, d in enumerate(plan.details["directions"]):
        for load in (d["first_slip_force_n"], d["planned_force_n"]):
            x = maps.state(s, load, k)
            f = np.einsum("cij,cj->ci", hs.frames, x["w"][:, :3])
            tau = np.einsum("cij,cj->ci", hs.frames, x["w"][:, 3:])
            net_f = f.sum(axis=0) + load * np.asarray(d["direction"]) + weight
            net_m = np.cross(hs.r, f).sum(axis=0) + tau.sum(axis=0)
            if hs.body is not None:  # the skin's contacts: along the object's normal at each point (force, moment)
                net_f += hs.body.U[:, :3].T @ x["wb"]
                net_m += hs.body.U[:, 3:].T @ x["wb"]
            # linear solve of well-scaled statics: 1e-9 N, N m (the loads are O(10 N))
            assert np.max(np.abs(net_f)) < 1e-9 and np.max(np.abs(net_m)) < 1e-9
            # finger statics through Pinocchio's Jacobians at the hold, evaluated afresh: K q - D λ = -Σ Jᵀ f
            q = hs.q + x["dq"]
            lhs = hs.k * q - hs.D @ x["lam"]
            rhs = np.zeros_like(lhs)
            for c, name in enumerate(hs.names):
                J = model.frame_jacobian(hs.q, name, "local_world_aligned")
                rhs -= J[:3].T @ f[c] + J[3:].T @ tau[c]
            if hs.body is not None:
                rhs -= hs.body.a.T @ x["wb"]
            # joints resting on their lower limit in the hold stay there (δq = 0); their row carries the limit's
            # reaction instead
            lk = np.zeros(hs.nq, dtype=bool) if hs.locked is None else hs.locked
            assert lk.any() and np.all(np.abs(q[lk]) < 1e-12)
            np.testing.assert_allclose(lhs[~lk], rhs[~lk], atol=1e-9)
        # the first slip is the limit: feasible (IPM tolerance 1e-7 relative), and 1 % more is not (by > 1e-4), or
        # the certificate is the event-driven first slip that releases a joint from its limit (below the cones')
        assert _cone_slack(prob, plan, maps.state(s, d["first_slip_force_n"], k)) > -1e-7
        if d["first_slip_force_n"] != pytest.approx(d["first_slip_with_limit_release_n"], rel=1e-8):
            assert _cone_slack(prob, plan, maps.state(s, 1.01 * d["first_slip_force_n"], k)) < -1e-4
            assert d["first_slip_force_n"] < d["first_slip_with_limit_release_n"]
        assert d["planned_force_n"] > d["first_slip_force_n"]


def test_plan_fountain_pen_is_sohe_on_the_graded_board(capsys):
    """The SOHE pen plans (exit 0) with the complete model, and the plan's joint stiffness is the graded board's:
    E b h³ / (12 L) for h = 0.7 mm over the root bend's ceil(7 mm / 2 mm) = 4 joints, 1 mm beyond (written out)."""
    rc = main(["plan", str(ROOT / "problems" / "stu_fountain_pen.toml"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    v = out
    assert v["mode"] == "sohe" and v["moment_balance"] is True and v["cup_model"] == "point"
    assert 0 < v["tendon_tension_n"] <= 40.0 and 0 < v["vacuum_kpa"] <= 80.0
    assert 1.5 * 2.0 <= v["resistible_force_n"] <= 1.5 * 2.0 * 1.02  # least vacuum (with SKIN_VACUUM_MARGIN, 1 %)
    fs = out["details"]["finger_statics"]
    k = dict(zip(fs["joint_names"], fs["joint_stiffness_nm_per_rad"], strict=True))
    E, b, L = 3.0e9, 0.020, 0.100 / 50
    for side in ("right", "left"):
        for j in range(50):
            h = 0.7e-3 if j < 4 else 1.0e-3
            assert k[f"{side}_j{j}"] == pytest.approx(E * b * h**3 / 12 / L, rel=1e-12)


def test_sohe_closed_forms_against_the_socp_under_their_assumption():
    """(16), (18) with the suction counted once against the prescribed-push SOCP (forces only, fixed push) on
    the pen's SOHE wrap; the printed forms exceed them by 4PS sin(alpha/2) (F1) as derived by hand here."""
    from graspopt.mechanics.stu.statics import statics_at_wrap
    from graspopt.planning.planners.stu import paper_references

    prob = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")
    g, o = prob.gripper, prob.object
    wrap, _ = statics_at_wrap(g, o.radius, "sohe")
    area = np.pi * g.cup_radius**2
    printed, (f1, f2), (f1s, f2s), shape = paper_references(
        wrap, stu.HandGeometry.from_spec(g), "sohe", o.friction, 0.5, 40e3, area, g.vacuum_max
    )
    assert f1s == pytest.approx(f1, rel=1e-6)
    assert f2s >= f2 * (1 - 1e-7)
    half = shape["alpha_rad"] / 2
    assert printed[0] - f1 == pytest.approx(4 * 40e3 * area * math.sin(half), rel=1e-9)  # 4PS sin(alpha/2)


def test_plan_midsize_problem():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    plan = graspopt.plan(prob)
    assert plan.values["mode"] == "bohe"
    assert plan.values["resistible_force_n"] >= 1.5 * 2.0 * (1 - 1e-6)
    # the certificate against the worst of the per-direction SOCPs solved here on the rebuilt hold
    # (rel 1e-5: hold within 1 nm of stroke, IPM ~1e-8)
    _, _, _, maps, names = _hold_maps(prob, plan)
    own = _own_limits(prob, plan, maps, names)
    by_dir = plan.values["resistible_force_by_direction_n"]
    assert plan.values["resistible_force_n"] == pytest.approx(min(by_dir.values()), rel=1e-12)
    # where the linear state keeps the joints within their limits, the certificate is that SOCP's (or the
    # event-driven first slip's, which releases a joint the limit would have to pull: never above it)
    for d in plan.details["directions"]:
        if d["certificate_method"] == "linear":
            assert by_dir[d["name"]] <= own[d["name"]] * (1 + 1e-5)


def test_plan_outside_range_and_fixed_vacuum(tmp_path):
    text = (ROOT / "problems" / "stu_soccer_ball.toml").read_text()
    p = tmp_path / "big.toml"
    p.write_text(text.replace("radius_mm = 110.0", "radius_mm = 300.0"))
    with pytest.raises(Infeasible) as e:
        graspopt.plan(graspopt.load_problem(p))
    assert e.value.group == "object_size" and "R_max^BOHE" in str(e.value)
    least = graspopt.plan(graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")).values["vacuum_kpa"]
    p.write_text(text.replace("normal_force_n = 1.0", f"normal_force_n = 1.0\nvacuum_kpa = {0.8 * least:.3f}"))
    with pytest.raises(Infeasible) as e:
        graspopt.plan(graspopt.load_problem(p))
    assert e.value.group in ("required_force", "hold")  # below the least vacuum the set is not met
    p.write_text(text.replace("normal_force_n = 1.0", "normal_force_n = 1.0\nvacuum_kpa = 75.0"))
    plan = graspopt.plan(graspopt.load_problem(p))
    assert plan.values["vacuum_kpa"] == pytest.approx(75.0, rel=1e-6) and plan.values["resistible_force_n"] > 3.0
    assert main(["plan", str(tmp_path / "missing.toml")]) == 2


def test_cli_range(capsys):
    rc = main(
        ["stu", "range", "--s-mm", "35", "--theta-rad", "2.093", "--length-mm", "100", "--l-end-mm", "18", "--json"]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    # eqs. (2), (3) of the STU paper (half-enveloping grasping), written out with Table 2's parameters
    s, th, ln, le = 35.0, 2.093, 100.0, 18.0
    r_max = (s / (2 * math.sin(th / 2)) + ln - le) * math.tan(th / 2)  # 176.76 mm
    r_min = (s + 2 * ln * math.sin(th / 2)) / (2 * math.cos(th / 2) + th * math.sin(th / 2))  # 73.99 mm
    assert out["r_max_bohe_mm"] == pytest.approx(r_max, rel=1e-9)
    assert out["r_min_bohe_mm"] == pytest.approx(r_min, rel=1e-9)
    # the paper's numbers (sec. 4: "R_max^BOHE = 177 mm, R_min^BOHE = 74 mm"), to their rounding (0.5 mm)
    assert out["r_max_bohe_mm"] == pytest.approx(177.0, abs=0.5)
    assert out["r_min_bohe_mm"] == pytest.approx(74.0, abs=0.5)


def test_cli_forces_matches_closed_forms(capsys):
    args = [
        "stu",
        "forces",
        "--mode",
        "bohe",
        "--mu",
        "0.8",
        "--fn-n",
        "1",
        "--vacuum-kpa",
        "20",
        "--cup-area-mm2",
        "78.5",
        "--sets",
        "3",
        "--lx-mm",
        "40",
        "--json",
    ]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    ref = stu.f1_max_bohe(HAND, 0.8, 1.0, 20e3, 78.5e-6, 3, 0.04)
    assert out["f1_max_n"] == pytest.approx(ref, rel=1e-12)
    assert out["f1_max_printed_n"] == out["f1_max_n"]
    # the SOCP counts the suction once: it equals the consistent (11) (exactly, a second computation) and never
    # gives less than the consistent (13)
    phi = stu.bohe_contact_angles(HAND, 0.04, 3)
    consistent = stu.f1_max_consistent(0.8, 1.0, 20e3, 78.5e-6, phi)
    assert out["f1_max_consistent_n"] == pytest.approx(consistent, rel=1e-12)
    assert out["f1_max_socp_n"] == pytest.approx(consistent, rel=1e-6)
    assert out["f1_max_n"] - consistent == pytest.approx(4 * 20e3 * 78.5e-6 * float(np.sum(np.sin(phi))), rel=1e-9)
    if out["f2_max_consistent_n"] is not None:
        assert out["f2_max_socp_n"] >= out["f2_max_consistent_n"] * (1 - 1e-7)


@pytest.mark.parametrize(
    ("extra", "msg"),
    [
        (["--mu", "-1"], "--mu"),
        (["--vacuum-kpa", "120"], "--vacuum-kpa"),
        (["--lx-mm", "500"], "--lx-mm"),
        (["--sets", "0"], "--sets"),
    ],
)
def test_cli_forces_bad_input_exit_2(capsys, extra, msg):
    base = {
        "--mu": "0.5",
        "--fn-n": "1",
        "--vacuum-kpa": "20",
        "--cup-area-mm2": "78.5",
        "--sets": "3",
        "--lx-mm": "40",
    }
    base[extra[0]] = extra[1]
    args = ["stu", "forces", "--mode", "bohe", *[x for kv in base.items() for x in kv]]
    assert main(args) == 2
    assert msg in capsys.readouterr().err


def test_problem_spec_validation():
    with pytest.raises(InvalidInput, match="radius_mm"):
        graspopt.io.problem.parse_problem(
            {
                "gripper": {"kind": "stu-hand"},
                "object": {"kind": "sphere", "radius_mm": -3},
                "task": {"kind": "half-enveloping"},
            }
        )
    assert math.isfinite(stu.r_max_bohe(HAND))


def test_moment_balance_false_is_the_explicit_simplification(tmp_path):
    """moment_balance = false drops the moment rows (the paper's closed forms): on the soccer ball the
    contact forces it plans then leave a net moment about the centre, i.e. they do not hold the ball."""
    from graspopt.mechanics.stu.statics import statics_at_wrap, statics_maps
    from graspopt.planning.planners.stu import load_directions

    text = (ROOT / "problems" / "stu_soccer_ball.toml").read_text()
    p = tmp_path / "mb.toml"
    p.write_text(text.replace("normal_force_n = 1.0", "normal_force_n = 1.0\nmoment_balance = false"))
    prob = graspopt.load_problem(p)
    plan = graspopt.plan(prob)
    assert plan.values["moment_balance"] is False
    _, st = statics_at_wrap(prob.gripper, prob.object.radius, "bohe")
    dirs, _ = load_directions("paper", "bohe")
    maps = statics_maps(st, dirs, np.array([0, 0, 0.420 * 9.80665]), moment_balance=False, ring=True)
    d = plan.details["directions"][1]  # F2, out of the finger plane
    x = maps.state(plan.si["tendon_stroke"], d["planned_force_n"], 1)
    f = np.einsum("cij,cj->ci", st.frames, x["w"][:, :3])
    tau = np.einsum("cij,cj->ci", st.frames, x["w"][:, 3:])
    net_m = np.cross(st.r, f).sum(axis=0) + tau.sum(axis=0)
    assert np.linalg.norm(net_m) > 0.1  # N m: far from equilibrium (the load's arm is the 110 mm radius)


@pytest.mark.parametrize("fname", ["stu_soccer_ball.toml", "stu_melon.toml"])
def test_small_displacement_flag(fname):
    """The statics are linearised at the nonlinear hold state (successive linearisation). Recomputed here:
    the hold's distance from the wrap (Newton's hold at the plan's stroke against the wrap's q, to 1e-6
    rad as the hold tests), and every state at the first slip within 0.1 rad of the hold (the linear
    maps rebuilt at the hold, the states those of the slip analysis on them: the certified states, with the joints
    on their limits and the skin points released where it settles them, issue 23 point 5). On the slip analysis'
    model (the lips at rest, the skin frictionless)."""
    from graspopt.planning.stu.slip_plan import plan_slip_forces

    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / fname))
    plan = graspopt.plan(prob)
    _, st, hold, maps, names = _hold_maps(prob, plan)
    assert plan.details["hold_from_wrap_max_rad"] == pytest.approx(np.max(np.abs(hold.q - st.q)), abs=1e-6)
    s = plan.si["tendon_stroke"]
    by = plan.values["resistible_force_by_direction_n"]
    paths = {nm: r.path for nm, r in plan_slip_forces(prob, plan).items()}
    dq = [np.max(np.abs(maps.state(s, 0.0, None)["dq"]))]
    dq += [np.max(np.abs(paths[nm].state_at(by[nm])["dq"])) for nm in names]
    assert max(dq) <= 0.1
    assert plan.details["hold_joint_displacement_max_rad"] == pytest.approx(max(dq), abs=1e-6)
    assert plan.details["small_displacement_ok"] is bool(max(dq) <= 0.1)


def test_no_load_is_planned_past_a_certificate_with_no_nonlinear_state_beyond():
    """The 8 mm SOHE silica-gel cylinder along F1: the nonlinear statics find no state past the certificate (the
    object is pulled out of the grasp). MuJoCo (an independent engine, from the open hand) loses it at 12.32 N,
    its first slip there; the linearised slip analysis carried it to 16.22 N. So the plan's 1 mm figure must stay
    within ``graspopt validate``'s 0.9 x of that loss, and is the certificate itself (the plan's own bound): with the
    lips at rest and the skin frictionless (the default), where the statics run out of states, and with the lips
    stuck and the skin's friction, where the nonlinear statics certify every direction."""
    prob = graspopt.load_problem(ROOT / "problems" / "stu_paper_sohe8_silica_gel.toml")
    for p in (lips_at_rest(prob), complete_model(prob)):
        (d,) = [d for d in graspopt.plan(p).details["directions"] if d["name"] == "F1"]
        assert d["certificate_method"].startswith("nonlinear:")
        if not p.task.skin_friction:
            assert d["certificate_method"] == "nonlinear:no_state" and d["slip_end"] == "no_state"
        assert d["planned_force_n"] <= 12.32 / 0.9
        assert d["planned_force_n"] == pytest.approx(d["first_slip_force_n"], rel=1e-12)


def test_a_least_vacuum_plan_falls_back_to_the_pumps_vacuum_path():
    """A least-vacuum plan whose choice finds no state on the holds it was linearised at is planned on the
    second path, the most load at the pump's vacuum, where that path certifies the requirement; where it does not,
    the plan is refused. Expected values: the same problem with ``vacuum_kpa`` fixed at the pump's 80 kPa (the
    max-load formulation, a second method). Held-out balls with the lips stuck (1.5 x 1.6 N): the seeded 76.7 mm
    ball (80 kPa: F2 3.10 N >= 2.4 N, refused before the fallback) plans; the volleyball (80 kPa: F2 2.19 N) is
    refused."""
    from graspopt.validation.mujoco.stu_heldout import held_out_problems

    probs = {n: p for n, p in held_out_problems(str(ROOT), lip_shear=True, skin_friction=False)}
    ball = next(p for n, p in probs.items() if "R=76.7" in n)
    volley = next(p for n, p in probs.items() if n.startswith("volleyball"))
    need = ball.task.safety_factor * ball.task.required_force
    pinned = graspopt.plan(dataclasses.replace(ball, task=dataclasses.replace(ball.task, vacuum=80e3)))
    assert pinned.values["resistible_force_n"] >= need
    plan = graspopt.plan(ball)
    assert plan.details["vacuum_path"] == "pump" and plan.values["vacuum_kpa"] == pytest.approx(80.0, abs=1e-9)
    assert plan.values["resistible_force_n"] == pytest.approx(pinned.values["resistible_force_n"], rel=1e-9)
    assert all(d["first_slip_force_n"] >= need * (1 - 1e-9) for d in plan.details["directions"])
    top = graspopt.plan(
        dataclasses.replace(volley, task=dataclasses.replace(volley.task, vacuum=80e3, required_force=0.05))
    )
    assert top.values["resistible_force_n"] < need  # so no path can plan it
    with pytest.raises(Infeasible) as e:
        graspopt.plan(volley)
    assert e.value.group == "required_force" and str(e.value).startswith(volley.name)
