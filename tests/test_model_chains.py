"""RobotModel's frame queries run on one reduced Pinocchio model per finger (issue 14, start-up).

Independent numbers: Pinocchio's own whole-model algorithms (``computeJointJacobians`` +
``getFrameJacobian``, ``computeFrameJacobian``, ``forwardKinematics``) on a ``Data`` of the whole model,
at random configurations, for every frame and every reference frame. A frame's kinematics depend only on
the joints between it and the base, so the per-chain answers must be the whole model's (bit for bit
here; asserted to 1e-14).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from graspopt.kinematics.model import load_model, stu_model

REFS = {"local_world_aligned": pin.LOCAL_WORLD_ALIGNED, "world": pin.WORLD, "local": pin.LOCAL}


@pytest.fixture(scope="module", params=["stu-hand", "fluid-gripper", "stu-generated"])
def model(request):
    return stu_model() if request.param == "stu-generated" else load_model(request.param)


def _random_q(model, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(model.lower_limits(), np.minimum(model.upper_limits(), 1.5))


def test_the_model_splits_into_its_fingers(model):
    chains = model._chains()
    assert len(chains) == 2  # two fingers hanging from the base
    assert sorted(np.concatenate([c.qi for c in chains]).tolist()) == list(range(model.nq))


def test_fingers_of_one_structure_share_one_data(model):
    """The STU hand's fingers are one kinematic structure (the left is the right turned half a turn: every joint
    Pinocchio's RX), so their chains share one ``pinocchio.Data``; the fluid gripper's fingers differ (one
    prismatic joint along y, the other unaligned) and keep their own. The frame queries of the other tests run
    on these chains, alternating between the fingers."""
    chains = model._chains()
    types = [{j.shortname() for j in c.model.joints[1:]} for c in chains]
    shared = chains[0].data is chains[1].data
    if model.name == "stu-hand":
        assert types == [{"JointModelRX"}, {"JointModelRX"}]
        assert shared
    else:
        assert types[0] != types[1]
        assert not shared


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_frame_queries_equal_the_whole_models(model, seed):
    q = _random_q(model, seed)
    M = model.model
    d = M.createData()  # the whole model's own Data, independent of RobotModel's chains
    pin.computeJointJacobians(M, d, q)
    pin.updateFramePlacements(M, d)
    names = [f.name for f in M.frames if f.type == pin.FrameType.BODY]
    ids = [M.getFrameId(n, pin.FrameType.BODY) for n in names]
    for ref_name, ref in REFS.items():
        pos, rot, jac = model.frame_kinematics(q, names, ref_name)
        for k, fid in enumerate(ids):
            np.testing.assert_allclose(pos[k], d.oMf[fid].translation, rtol=0, atol=1e-14)
            np.testing.assert_allclose(rot[k], d.oMf[fid].rotation, rtol=0, atol=1e-14)
            np.testing.assert_allclose(jac[k], pin.getFrameJacobian(M, d, fid, ref), rtol=0, atol=1e-14)
    # the single-frame methods agree with Pinocchio's one-call frame Jacobian and placements too
    d2 = M.createData()
    for name in names[:: max(1, len(names) // 7)]:
        fid = M.getFrameId(name, pin.FrameType.BODY)
        J = pin.computeFrameJacobian(M, d2, q, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(model.frame_jacobian(q, name), J, rtol=0, atol=1e-14)
        pin.forwardKinematics(M, d2, q)
        pin.updateFramePlacements(M, d2)
        np.testing.assert_allclose(model.frame_position(q, name), d2.oMf[fid].translation, rtol=0, atol=1e-14)
    frames = model.contact_frames(q)
    for f in frames:
        fid = M.getFrameId(f.name, pin.FrameType.BODY)
        np.testing.assert_allclose(f.rotation, d.oMf[fid].rotation, rtol=0, atol=1e-14)
        np.testing.assert_allclose(f.normal, d.oMf[fid].rotation[:, 2], rtol=0, atol=1e-14)


def test_forward_still_fills_the_whole_models_data(model):
    """``forward`` and ``data`` keep their meaning (the whole model's Data, created on first use)."""
    q = _random_q(model, 5)
    model.forward(q)
    name = model.contact_frame_names[0]
    np.testing.assert_allclose(
        model.data.oMf[model.frame_id(name)].translation, model.frame_position(q, name), rtol=0, atol=1e-14
    )


def test_a_bad_configuration_is_refused_by_the_chain_queries(model):
    from graspopt.errors import InvalidInput

    with pytest.raises(InvalidInput, match="expects"):
        model.frame_kinematics(np.zeros(model.nq + 1), model.contact_frame_names[:1])
    with pytest.raises(InvalidInput, match="finite"):
        model.frame_position(np.full(model.nq, np.nan), model.contact_frame_names[0])
