"""The lips stuck where they sealed in the closing (``lip_shear``, :func:`graspopt.mechanics.stu.formed_state.
sheared_lips`; issue 23 point 3).

Independent numbers:
- a cup that seals at the reference stroke itself has not been sheared: its lip spans the gap to the object's
  nearest surface point, so by the spring law of the hold statics (``k_t = k_n / 3``, ``k_n``) its preload is
  ``K_c R_cᵀ (a - p)`` with ``a = c + R (p - c)/|p - c|`` on the sphere: recomputed here from the cup's position
  and frame alone (closed form, no anchors read);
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


def test_a_cup_sealed_at_the_reference_stroke_spans_its_gap(soccer):
    prob, model, wrap, ref = soccer
    st, f = ref.st, ref.formation
    at_ref = [n for n in st.names if n.startswith("right_") and f.cup_sealed_at[f.cup_names.index(n.split("_cup_")[1])]
              >= ref.stroke * (1 - 1e-12)]  # fmt: skip
    assert at_ref, "the soccer ball's base cups seal at the reference stroke (the closing's last step)"
    kn = prob.gripper.contact_stiffness
    k = np.array([kn / 3.0, kn / 3.0, kn])
    c, R = np.asarray(wrap.center, dtype=float), prob.object.radius
    pos, rot, _ = model.frame_kinematics(ref.wrap.q, at_ref)
    for i, n in enumerate(at_ref):
        p, F = pos[i], st.frames[st.names.index(n)]
        a = c + R * (p - c) / np.linalg.norm(p - c)  # the sphere's nearest point: where the lip reaches
        expect = k * (F.T @ (p - a))
        got = st.w_ref[st.names.index(n), :3]
        assert got == pytest.approx(expect, abs=1e-9), n
        # a hovering cup on a sphere: its lip stretched over the gap pulls the object (about k_n x 0.1 mm)
        assert got[2] < -0.1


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
