"""The lips stuck where they sealed in the closing (``lip_shear``, :func:`graspopt.mechanics.stu.formed_state.
sheared_lips`; issue 23 point 3).

Independent numbers:
- a cup that seals with the hand still open (``q = 0``) sticks at the sphere's point nearest its open position,
  ``a = c + R (p_0 - c)/|p_0 - c|``; by the spring law of the hold statics (``k_t = k_n / 3``, ``k_n``, the rim's
  ``k_n r²/2`` and ``k_t r²``) its preload at the formed configuration is ``K_c R_cᵀ (p_f - a)`` and
  ``K_rot R_cᵀ θ`` (θ the cup's turn since q = 0): recomputed here from the URDF's frames at the two
  configurations alone (closed form, no anchors read);
- every cup's preload as the planner certifies it (``w_ref`` of the reference statics, NumPy) against the
  nonlinear hold model's lip forces at the same configuration (the compiled residual kernel of
  :class:`graspopt.mechanics.stu.hold_eval.HoldEvaluator`, a second code path of the same springs);
- the spring law on a displaced, turned cup: ``(k_t δx, k_t δy, k_n δz)`` and the rim's ``k_n r²/2`` per radian.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.formed_state import lip_preload, reference_statics

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def soccer():
    prob = graspopt.load_problem(ROOT / "problems" / "stu_soccer_ball.toml")
    model = stu_model(prob.gripper)
    wrap, ref = reference_statics(prob.gripper, prob.object.radius, "sphere", "bohe", model, sheared=True)
    return prob, model, wrap, ref


def test_a_cup_sealed_at_the_open_hand_is_sheared_by_the_whole_closing(soccer):
    """The soccer ball's middle cups come within the lip's reach with the hand still open (spool stroke 0): the
    vacuum draws their lips onto the ball, the pull bending the finger with the wire slack, and they stick at the
    sphere's point nearest the cup there; the closing shears them from there. Closed form from the URDF's cup frames
    at the seal's configuration and at the formed configuration only (no anchor read)."""
    prob, model, wrap, ref = soccer
    st, f = ref.st, ref.formation
    at_open = [n for n in st.names if f.cup_sealed_at[f.cup_names.index(n.split("_cup_")[1])] == 0.0]
    assert at_open, "the soccer ball's middle cups seal at the open hand"
    kn, r = prob.gripper.contact_stiffness, prob.gripper.cup_radius
    k = np.array([kn / 3.0, kn / 3.0, kn])
    krot = np.array([kn * r**2 / 2, kn * r**2 / 2, kn / 3.0 * r**2])
    c, R = np.asarray(wrap.center, dtype=float), prob.object.radius
    qs = np.asarray(ref.wrap.q, dtype=float).copy()  # the seal's configuration, both fingers
    qc = f.cup_sealed_q[f.cup_names.index(at_open[0].split("_cup_")[1])]
    for side in ("right", "left"):
        for jj, v in enumerate(qc):
            qs[model.joint_index(f"{side}_j{jj}")] = v
    p0, R0, _ = model.frame_kinematics(qs, at_open)  # the lips drawn onto the ball
    pf, Rf, _ = model.frame_kinematics(ref.wrap.q, at_open)  # the formed configuration
    for i, n in enumerate(at_open):
        a = c + R * (p0[i] - c) / np.linalg.norm(p0[i] - c)  # where the lip reached the sphere
        F = st.frames[st.names.index(n)]
        got = st.w_ref[st.names.index(n)]
        assert got[:3] == pytest.approx(k * (F.T @ (pf[i] - a)), abs=1e-9), n
        # the link's turn since the seal bends the rim: one small rotation about the cup's t1 axis
        dR = Rf[i] @ R0[i].T
        ang = np.arccos(np.clip((np.trace(dR) - 1.0) / 2.0, -1.0, 1.0))
        axis = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]]) / (2.0 * np.sin(ang))
        assert got[3:] == pytest.approx(krot * (F.T @ (ang * axis)), abs=1e-12), n
        assert np.hypot(got[0], got[1]) > 0.1  # N: sheared by the closing (0.25 N measured)


def test_the_draw_in_at_the_open_hand_against_a_second_minimiser(soccer):
    """The finger once the vacuum has drawn the open hand's lips onto the ball (spool at 0, the wire slack) against
    SciPy's bound-constrained minimiser of the same energy written here: the board's springs ½ Σ k q², the skin's
    and cups' penalty on the ball, each drawn lip's normal spring k_n to the ball's point nearest it. The cups' turns
    (their rims' rest) within 2e-5 rad: measured 0.0170 rad, MuJoCo's lip stuck at a turn of 0.0143 rad."""
    from scipy.optimize import minimize

    from graspopt.mechanics.stu.closing_energy import PENALTY_N_PER_M
    from graspopt.mechanics.stu.formation import FORMATION_SEGMENTS_MAX, finger_chain

    prob, model, wrap, ref = soccer
    f = ref.formation
    chain = finger_chain(prob.gripper, None, FORMATION_SEGMENTS_MAX)
    c = np.array([0.0, float(wrap.center[2])])
    R = float(wrap.radius)
    drawn = [j for j, v in enumerate(f.cup_sealed_at) if v == 0.0]
    assert drawn
    x2c = chain.cup_x**2  # a sphere: each cup's plane cuts a circle of sqrt(R² - x²)
    p_open, _ = chain.points(np.zeros(chain.n), chain.cup_seg, chain.cup_xi, jac=False)
    near = {j: c + np.sqrt(R**2 - x2c[j]) * (p_open[j] - c) / np.linalg.norm(p_open[j] - c) for j in drawn}
    nrm = {j: (near[j] - c) / np.linalg.norm(near[j] - c) for j in drawn}
    kn = prob.gripper.contact_stiffness

    def energy(q):
        pb, _ = chain.points(q, chain.body_seg, chain.body_xi, jac=False)
        pc, _ = chain.points(q, chain.cup_seg, chain.cup_xi, jac=False)
        gb = np.linalg.norm(pb - c, axis=1) - R
        gc = np.sqrt(np.sum((pc - c) ** 2, axis=1) + x2c) - R
        e = 0.5 * float(chain.k @ (q * q))
        e += 0.5 * PENALTY_N_PER_M * float(np.sum(np.minimum(gb, 0.0) ** 2) + np.sum(np.minimum(gc, 0.0) ** 2))
        return e + sum(0.5 * kn * float(np.dot(pc[j] - near[j], nrm[j])) ** 2 for j in drawn)

    res = minimize(energy, np.zeros(chain.n), method="L-BFGS-B", bounds=[(0.0, u) for u in chain.upper],
                   options=dict(ftol=1e-15, gtol=1e-12, maxiter=20000))  # fmt: skip
    for j in drawn:
        seg = int(chain.cup_seg[j])
        want = float(np.sum(res.x[: seg + 1]))
        got = float(np.sum(f.cup_sealed_q[j][: seg + 1]))
        assert got == pytest.approx(want, abs=2e-5), (f.cup_names[j], got, want)
        assert got > 0.005  # the draw-in bends the finger (0.0170 rad measured)


def test_certified_preload_is_the_nonlinear_models_lip_force(soccer):
    """``w_ref`` at the reference (what the linear statics, the SOCP and the slip analysis start from) against the
    nonlinear hold model's cup wrenches at the same state (the compiled kernel), both ring and point forms."""
    from graspopt.mechanics.stu.hold_eval import HoldEvaluator

    prob, model, wrap, ref = soccer
    st = ref.st
    assert np.max(np.abs(st.w_ref[:, :2])) > 0.1  # sheared: the tip cups sealed from the open hand on
    for ring in (True, False):
        ev = HoldEvaluator(model, st, wrap.center, True, ring)
        nw = 6 if ring else 3
        _, _, w = ev(st.q, np.zeros(6), np.zeros(2), 0.0, np.zeros(3))
        assert w == pytest.approx(st.w_ref[:, :nw], abs=1e-9)


def test_lip_preload_spring_law():
    """One cup displaced by δ from its anchor and turned by θ about its t1 axis, frames the identity."""
    from types import SimpleNamespace

    from graspopt.mechanics.stu.finger import FingerParameters

    kn, r = 1.0e4, 0.005
    st = SimpleNamespace(params=FingerParameters(contact_stiffness=kn), cup_radius=r, frames=np.eye(3)[None])
    delta, th = np.array([1e-4, -2e-4, 3e-4]), 0.01
    Rx = np.array([[1, 0, 0], [0, np.cos(th), -np.sin(th)], [0, np.sin(th), np.cos(th)]])
    w = lip_preload(st, delta[None], Rx[None], np.zeros((1, 3)), np.eye(3)[None])[0]
    assert w[:3] == pytest.approx([kn / 3 * 1e-4, -kn / 3 * 2e-4, kn * 3e-4], rel=1e-12)
    assert w[3:] == pytest.approx([kn * r**2 / 2 * th, 0.0, 0.0], abs=1e-15)
