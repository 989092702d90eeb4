"""The nonlinear hold state and the successive linearisation of the STU statics (issue 10).

Independent numbers: the equilibrium of the hold state is recomputed here from Pinocchio FK and
Jacobians and the cup springs written out again (not the module's evaluator); the linear model at the
wrap is the reference where displacements are small (the soccer ball); the pen's SOHE wrap, which the
tendon does not hold, is refused (MuJoCo's side of that is in test_validate_mujoco.py).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.errors import Infeasible
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.hold import formation_vacuum, nonlinear_hold
from graspopt.mechanics.stu.statics import statics_at_wrap, statics_maps
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]
G = 9.80665


@pytest.fixture(scope="module")
def soccer():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    model = stu_model(prob.gripper)
    wrap, st = statics_at_wrap(prob.gripper, prob.object.radius, "bohe", model)
    return prob, model, wrap, st


def test_hold_state_is_an_equilibrium_recomputed_from_pinocchio(soccer):
    prob, model, wrap, st = soccer
    g = np.array([0.0, 0.0, 0.42 * G])
    h = nonlinear_hold(model, st, wrap.center, 0.0032, g)
    kn = prob.gripper.contact_stiffness
    K = np.diag([kn / 3, kn / 3, kn])
    a0 = model.frame_positions(st.q, list(st.names))
    p = model.frame_positions(h.q, list(st.names))
    c = wrap.center + h.u[:3]
    assert np.linalg.norm(h.u[3:]) < 1e-9  # symmetric hand and load: no rotation
    fin = st.k * h.q - st.D @ h.lam
    total = g.copy()
    moment = np.zeros(3)
    for i, name in enumerate(st.names):
        R0 = model.frame_placement(st.q, name).rotation
        R1 = model.frame_placement(h.q, name).rotation
        Rc = R1 @ R0.T @ st.frames[i]  # the contact frame turns with the cup's link
        F = Rc @ K @ Rc.T @ (p[i] - (a0[i] + h.u[:3]))
        fin += model.frame_jacobian(h.q, name)[:3].T @ F
        total += F
        moment += np.cross(a0[i] + h.u[:3] - c, F)
    # the finger cannot bend outward (URDF lower limits q >= 0): a joint at 0 may carry the limit's reaction
    # fin_j >= 0 (the limit pushes it closed); every other joint balances exactly
    at_limit = h.q <= 1e-12
    assert at_limit.sum() >= 4  # the straight root, pushed outward by the ball at P, rests on its limits
    assert np.max(np.abs(fin[~at_limit])) < 0.05 * 1e-6  # N m (tolerance 1e-6 N per 50 mm lever)
    assert fin[at_limit].min() > -0.05 * 1e-6 and np.all(h.q >= -1e-12)
    assert np.max(np.abs(total)) < 1e-6 and np.max(np.abs(moment)) < 0.05 * 1e-6
    assert float(np.max(st.D.T @ h.q)) == pytest.approx(0.0032, abs=1e-9)  # the locked spool
    assert h.lam.min() > 0 and not h.slack.any()


def test_small_displacements_agree_with_the_wrap_linearisation(soccer):
    """Soccer ball: the hold is 0.03 rad from the wrap; the linear model at the wrap (with the hold's joints at
    their limits held there) predicts it within 1e-3 rad and the tension within 1 % (the regime where the
    wrap's Jacobians are right). Without the limits it would bend the root 5.7 mrad outward."""
    prob, model, wrap, st = soccer
    g = np.array([0.0, 0.0, 0.42 * G])
    h = nonlinear_hold(model, st, wrap.center, 0.0032, g)
    free = statics_maps(st, np.eye(3), g).state(0.0032, 0.0, None)
    assert (st.q + free["dq"]).min() < -1e-3  # the limits matter here
    lin = statics_maps(replace(st, locked=h.statics.locked), np.eye(3), g).state(0.0032, 0.0, None)
    assert np.max(np.abs(st.q + lin["dq"] - h.q)) < 1e-3
    np.testing.assert_allclose(lin["lam"], h.lam, rtol=0.01)
    # and the maps linearised at the hold reproduce it at the same stroke (the fixed point's consistency)
    at = statics_maps(h.statics, np.eye(3), g).state(0.0032, 0.0, None)
    assert np.max(np.abs(at["dq"])) < 1e-7 and np.max(np.abs(at["w"] - h.w)) < 1e-6


def test_plan_hold_state_is_the_nonlinear_hold_at_its_stroke(soccer):
    """The plan's hold state (``si["hold_q"]``) is an equilibrium, recomputed here from Pinocchio FK,
    Jacobians and the cup springs written out again (ring cups: tilt springs kn r^2/2, torsion kt r^2) about the
    planner's formed reference, and the skin's contacts from the formation's own gap function (its gradients by
    the planar chain): the object's displacement is solved from the force balance (a root in 3 unknowns), the wire
    tensions from the joint balance, and what is left over must vanish."""
    from scipy.optimize import fsolve
    from scipy.spatial.transform import Rotation

    from graspopt.mechanics.stu.formation import _gaps
    from graspopt.mechanics.stu.formed_state import reference_statics

    prob, model, _, _ = soccer
    prob = lips_at_rest(prob)
    plan = graspopt.plan(prob)
    _, ref = reference_statics(prob.gripper, prob.object.radius, prob.object.kind, "bohe", model)
    wrap, st = ref.wrap, ref.st
    bm = st.body_model
    assert prob.task.cup_model == "ring"
    g = np.array([0.0, 0.0, 0.42 * G])
    q = np.asarray(plan.si["hold_q"])
    kn, r = prob.gripper.contact_stiffness, prob.gripper.cup_radius
    K = np.diag([kn / 3, kn / 3, kn])
    Kr = np.diag([kn * r**2 / 2, kn * r**2 / 2, kn / 3 * r**2])
    a0 = model.frame_positions(st.q, list(st.names))
    p = model.frame_positions(q, list(st.names))
    Rc = []
    for i, name in enumerate(st.names):
        R0 = model.frame_placement(st.q, name).rotation
        R1 = model.frame_placement(q, name).rotation
        Rc.append((R1 @ R0.T @ st.frames[i], Rotation.from_matrix(R1 @ R0.T).as_rotvec()))

    def body(du):
        """Per finger: the skin's forces on the object (3,) and on the joints (nq,) at the object offset du."""
        F, tq = np.zeros(3), np.zeros(st.nq)
        for side, sign in ((0, 1.0), (1, -1.0)):
            idx = bm.joints[side]
            c2 = np.array([sign * (wrap.center[1] + du[1]), wrap.center[2] + du[2]])
            gap, grad = _gaps(bm.chain, q[idx], c2, prob.object.radius, False, False)
            w, _ = bm.forces(gap, np.arange(gap.size) + side * gap.size)
            pts, _ = bm.chain.points(q[idx], bm.chain.body_seg, bm.chain.body_xi, jac=False)
            d = np.stack([np.zeros(gap.size), sign * pts[:, 0] - wrap.center[1] - du[1], pts[:, 1] - c2[1]], axis=1)
            F += (w[:, None] * d / np.linalg.norm(d, axis=1)[:, None]).sum(axis=0)
            tq[idx] += grad.T @ w
        return F, tq

    def balance(du):  # no rotation: symmetric load
        cups = sum(R @ K @ R.T @ (p[i] - (a0[i] + du)) for i, (R, _) in enumerate(Rc))
        return cups + body(du)[0] + g

    du = fsolve(balance, np.zeros(3), xtol=1e-14)
    rhs = st.k * q + body(du)[1]
    moment = np.zeros(3)
    for i, name in enumerate(st.names):
        R, th = Rc[i]
        F = R @ K @ R.T @ (p[i] - (a0[i] + du))
        tau = R @ Kr @ R.T @ th
        J = model.frame_jacobian(q, name, "local_world_aligned")
        rhs = rhs + J[:3].T @ F + J[3:].T @ tau
        moment += np.cross(a0[i] + du - (wrap.center + du), F) + tau
    assert np.max(np.abs(balance(du))) < 1e-9
    # finger balance K q - D lam + sum J^T [F; tau] + skin = r, with r = 0 on free joints and r >= 0 on joints resting
    # on their lower limit (q = 0: the finger cannot bend outward)
    free = q > 1e-12
    lam, *_ = np.linalg.lstsq(st.D[free], rhs[free], rcond=None)
    # Newton's tolerance 1e-8 N per 50 mm lever of the planner's holds
    assert np.max(np.abs(rhs - st.D @ lam)[free]) < 0.05 * 1e-6
    assert (rhs - st.D @ lam)[~free].min(initial=0.0) > -0.05 * 1e-6 and q.min() >= -1e-12
    assert np.max(np.abs(moment)) < 0.05 * 1e-6
    assert plan.values["tendon_tension_n"] == pytest.approx(float(np.max(lam)), rel=1e-6)
    assert float(np.max(st.D.T @ q)) == pytest.approx(plan.si["tendon_stroke"], abs=1e-9)  # the locked spool, 1 nm
    assert plan.details["object_hold_displacement_mm"] == pytest.approx(np.linalg.norm(du) * 1e3, rel=1e-5)
    # plumbing (the same Newton solver, checked independently in the first test): the plan's hold_q
    h = nonlinear_hold(model, st, wrap.center, plan.si["tendon_stroke"], g, ring=True)
    assert np.max(np.abs(q - h.q)) < 1e-6
    assert plan.details["winding_vacuum_kpa"] <= plan.values["vacuum_kpa"] + 1e-9


def test_sohe_arc_wrap_is_not_held_by_the_tendon():
    """The paper's eq. (4) arc (only l_x2 bent, the rest straight) on the graded board: at the arc's own wire
    length the wire goes slack (the distal joints, 2.9x stiffer but not rigid, curl too and the root opens),
    so only the cups would hold the finger there: the formation check refuses it."""
    prob = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")
    model = stu_model(prob.gripper)
    wrap, st = statics_at_wrap(prob.gripper, prob.object.radius, "sohe", model, sohe_shape="arc")
    g = np.array([0.0, 0.0, prob.object.mass * G])
    s_wrap = float(np.max(st.D.T @ st.q))
    h = nonlinear_hold(model, st, wrap.center, s_wrap, g)
    assert h.slack.all() and np.all(h.lam == 0.0)
    assert float(np.min(h.wire_length)) > s_wrap + 1e-4  # more than 0.1 mm of slack
    assert h.w[:, 2].min() < 0  # the cups pull (only suction holds the finger in the wrap)
    with pytest.raises(Infeasible, match="not a shape the tendon holds"):
        formation_vacuum(model, st, wrap.center, s_wrap + 0.007, g, 0.4, np.pi * 0.005**2, mode="sohe")


def test_sohe_tendon_wrap_is_held_by_the_tendon():
    """The default SOHE wrap (the tendon's own shape of the graded board) at its wire length: the wire is taut,
    with the tension the free finger needs, λ = k_j q_j / d at any joint (k_j, d written out from the gripper's
    keys), up to the pen's weight (9 g) that the cups now carry; the cups push, none pulls."""
    prob = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")
    grip = prob.gripper
    model = stu_model(grip)
    wrap, st = statics_at_wrap(grip, prob.object.radius, "sohe", model)
    g = np.array([0.0, 0.0, prob.object.mass * G])
    s_wrap = float(np.max(st.D.T @ st.q))
    h = nonlinear_hold(model, st, wrap.center, s_wrap, g)
    assert not h.slack.any()
    L = grip.length / grip.segments
    k_tip = grip.board_modulus * grip.board_width * grip.board_thickness**3 / 12 / L
    q_tip = wrap.q[model.joint_index(f"right_j{grip.segments - 1}")]
    lam_free = k_tip * q_tip / grip.tendon_moment_arm
    assert h.lam == pytest.approx([lam_free, lam_free], rel=0.05)
    assert np.all(h.w[:, 2] > -1e-9)


def test_winding_path_of_a_heavy_ball_is_found_and_is_an_equilibrium():
    """A heavy ball (129 mm, 786 g, point cups, 55.9 kPa; a seeded random case) whose winding path once ended
    in "no hold state found": Newton with a fresh tangent at every iterate grows slowly in one mode there.
    Every state of the path must be found, and each one's force balance recomputed here from Pinocchio FK
    (the cups' springs written out again) must close to the solver's tolerance (1e-6 N)."""
    import tomllib

    from scipy.spatial.transform import Rotation

    from graspopt.io.problem import parse_problem
    from graspopt.mechanics.stu.hold import winding_path

    with open(ROOT / "problems" / "stu_soccer_ball.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["object"].update(radius_mm=128.96, mass_g=785.9, friction=0.55)
    data["task"].update(cup_model="point", vacuum_kpa=55.9)
    prob = parse_problem(data, name="heavy ball")
    # the planner's own verdict, not a solver failure: at 55.9 kPa the hold from the formed reference exists and is
    # too weak (measured: 0.283 N in F2 against 3 N, group "required_force"; with the closing's joint limits as soft
    # penalties no stroke kept every cup in its cone, group "hold")
    with pytest.raises(Infeasible, match="less than safety_factor x required") as e:
        graspopt.plan(prob)
    assert e.value.group == "required_force"
    model = stu_model(prob.gripper)
    wrap, st = statics_at_wrap(prob.gripper, prob.object.radius, "bohe", model)
    g = np.array([0.0, 0.0, 0.7859 * G])
    s_wrap = float(np.max(st.D.T @ st.q))
    path = winding_path(model, st, wrap.center, s_wrap - 0.136e-3, g)
    kn = prob.gripper.contact_stiffness
    K = np.diag([kn / 3, kn / 3, kn])
    a0 = model.frame_positions(st.q, list(st.names))
    for h in path:
        p = model.frame_positions(h.q, list(st.names))
        total = g.copy()
        for i, name in enumerate(st.names):
            R0 = model.frame_placement(st.q, name).rotation
            R1 = model.frame_placement(h.q, name).rotation
            Rc = R1 @ R0.T @ st.frames[i]
            a = wrap.center + h.u[:3] + Rotation.from_rotvec(h.u[3:]).apply(a0[i] - wrap.center)
            total += Rc @ K @ Rc.T @ (p[i] - a)
        assert np.max(np.abs(total)) < 1e-6, h.stroke
