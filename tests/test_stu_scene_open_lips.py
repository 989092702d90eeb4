"""The MuJoCo scene's cup lips from the open hand against the planner's closing (issue 23 point 3).

Expected values: the URDF's geometry (the cup frames lie on the skin surface, :mod:`graspopt.kinematics.urdf`;
the skin a 1.5 mm box on the board's inner face) for the lip's rest position, and MuJoCo's own settled lips for
the planner's stuck closing (the second method), never the planner's output alone.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.io.problem import parse_problem

ROOT = Path(__file__).resolve().parents[1]


def _soccer(lip_shear: bool, required_n: float, **task):
    with open(ROOT / "problems" / "stu_soccer_ball.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(lip_shear=lip_shear, required_force_n=required_n, **task)
    return parse_problem(data, name="soccer")


def _open_scene(prob, plan):
    from graspopt.validation.mujoco.stu import hand_state_from_plan
    from graspopt.validation.mujoco.stu_scene import build_scene

    state = hand_state_from_plan(prob, plan)
    state.extra["start"] = "open"
    return build_scene(state)


def test_open_start_lips_rest_on_the_skin_surface():
    """At the open hand each cup sphere's apex along its cup frame's axis lies on the skin box's outer face (within
    1 µm): before, it stood half the board and the skin (1.85-2.0 mm) proud of it."""
    mujoco = pytest.importorskip("mujoco")
    prob = _soccer(False, 2.0)
    plan = graspopt.plan(prob)
    sc = _open_scene(prob, plan)
    m, d = sc.model, sc.data
    mujoco.mj_forward(m, d)
    checked = 0
    for g in sc.cup_geoms:
        name = m.geom(g).name
        cup = next(c for c in sc.state.cups if name.startswith(c))
        body = m.body(cup).id
        axis = d.xmat[body].reshape(3, 3)[:, 2]  # the cup frame's +z: towards the object
        apex = d.geom_xpos[g] + m.geom_size[g][0] * axis
        skin = m.geom(f"{m.body(m.body_parentid[body]).name}_skin").id
        rot = d.geom_xmat[skin].reshape(3, 3)
        face = d.geom_xpos[skin] - m.geom_size[skin][1] * rot[:, 1]  # the skin box's -y face (the inner side)
        assert abs(float(np.dot(apex - face, rot[:, 1]))) <= 1e-6, name
        checked += 1
    assert checked == len(sc.state.cups)


def test_skin_and_board_are_coulomb_contacts_without_the_cups_rolling_friction():
    """The soccer ball's ring cups are condim-6 contacts (torsional mu r, rolling r/2: the ring's cone); the board
    and skin touching the ball are MuJoCo condim-3 contacts with the ball's friction (a skin has no rim): checked on
    MuJoCo's own contact list with one skin box pressed into the ball."""
    mujoco = pytest.importorskip("mujoco")
    prob = _soccer(False, 2.0)
    plan = graspopt.plan(prob)
    sc = _open_scene(prob, plan)
    m, d = sc.model, sc.data
    mu = prob.object.friction
    skins = [g for g in range(m.ngeom) if m.geom(g).name.endswith("_skin")]
    assert skins
    ball = m.geom("object").id
    # move the ball onto the first skin box: 0.5 mm into its inner face
    mujoco.mj_forward(m, d)
    skin = skins[len(skins) // 2]
    rot = d.geom_xmat[skin].reshape(3, 3)
    face = d.geom_xpos[skin] - m.geom_size[skin][1] * rot[:, 1]
    r = prob.object.radius
    adr = m.jnt_qposadr[m.joint("object_free").id]
    d.qpos[adr : adr + 3] = face - (r - 0.5e-3) * rot[:, 1]
    d.eq_active[m.eq("support").id] = 0
    mujoco.mj_forward(m, d)
    pairs = [d.contact[i] for i in range(d.ncon) if ball in (d.contact[i].geom1, d.contact[i].geom2)]
    on_skin = [c for c in pairs if skin in (c.geom1, c.geom2)]
    assert on_skin, [(m.geom(c.geom1).name, m.geom(c.geom2).name) for c in pairs]
    for c in on_skin:
        assert c.dim == 3
        assert c.friction[0] == pytest.approx(mu, rel=1e-12)
        assert c.friction[2] <= 1e-5 and c.friction[3] <= 1e-5  # no torsional or rolling friction (MuJoCo's floor)
    assert plan.values["cup_model"] == "ring"
    cup = sc.cup_geoms[0]
    assert int(m.geom_condim[cup]) == 6


def _settled(body_friction: float | None):
    """The soccer ball (1.2 N x 1.5, lips stuck) closed from the open hand in MuJoCo (``body_friction``: the skin's
    friction in the scene, ``None`` the object's, the scene's default; the planner's skin the same: ``skin_friction``
    where the scene's skin has friction) against the planner's hold at the plan's stroke (the state its certificate starts from, rebuilt as :mod:`graspopt.planning.stu.slip_plan` does):
    ``(facts, {right cup: ((shear, normal, bend)_mujoco, (shear, normal, bend)_planner)})`` [N, N, N m]. MuJoCo's
    are its lip slides x (k_t, k_t, k_n) and its b1/b2 hinges x the rim's k_n r²/2; the planner's the hold's cup
    wrenches (|(f_t1, f_t2)|, -f_n, |(τ_t1, τ_t2)|)."""
    pytest.importorskip("mujoco")
    from graspopt._units import G0
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import plan_reach, plan_skin_mu, reference_statics
    from graspopt.mechanics.stu.hold import nonlinear_hold
    from graspopt.validation.mujoco.stu import _settle, hand_state_from_plan
    from graspopt.validation.mujoco.stu_scene import build_scene

    prob = _soccer(True, 1.2, skin_friction=body_friction is None)
    plan = graspopt.plan(prob)
    g, obj = prob.gripper, prob.object
    model = stu_model(g)
    _, ref = reference_statics(g, obj.radius, obj.kind, plan.values["mode"], model, sheared=True,
                               reach=plan_reach(plan), skin_mu=plan_skin_mu(plan))  # fmt: skip
    hold = nonlinear_hold(model, ref.st, ref.wrap.center, plan.si["tendon_stroke"],
                          np.array([0.0, 0.0, obj.mass * G0]), ring=True)  # fmt: skip
    w_pl = dict(zip(ref.st.names, np.asarray(hold.w), strict=True))
    state = hand_state_from_plan(prob, plan)
    state.extra["start"] = "open"
    if body_friction is not None:
        state.extra["body_friction"] = body_friction
    sc = build_scene(state)
    facts = _settle(sc, 0.3, 0.7)
    m, d = sc.model, sc.data
    kt, kn = sc.state.lip
    kb = kn * g.cup_radius**2 / 2.0
    out = {}
    for cup in (c for c in sc.state.cups if c.startswith("right")):
        t1, t2, n, b1, b2 = (
            float(d.qpos[m.jnt_qposadr[m.joint(f"{cup}_{a}").id]]) for a in ("t1", "t2", "n", "b1", "b2")
        )
        w = w_pl[cup]
        out[cup] = ((kt * math.hypot(t1, t2), kn * n, kb * math.hypot(b1, b2)),
                    (float(np.hypot(w[0], w[1])), -float(w[2]), float(np.hypot(w[3], w[4]))))  # fmt: skip
    return facts, out


@pytest.fixture(scope="module")
def settled_soccer():
    """:func:`_settled` with the scene's skin friction (the object's)."""
    return _settled(None)


@pytest.fixture(scope="module")
def settled_soccer_frictionless_skin():
    """:func:`_settled` with a frictionless skin in MuJoCo: the planner's skin (graspopt.mechanics.stu.body)."""
    return _settled(0.0)


@pytest.mark.slow
def test_stuck_lips_after_the_closing_agree_with_mujoco_on_the_planners_skin(settled_soccer_frictionless_skin):
    """With the planner's frictionless skin in the scene too, MuJoCo's closing from the open hand leaves each right
    cup's lip sheared, pulled and its rim bent as the planner's hold at the plan's stroke: shear and normal pull
    within 0.3 N (k_t x 0.09 mm, chosen) and the rim's moment within 1.5 N mm (its k_n r²/2 = 125 N mm/rad x
    0.012 rad, chosen). Measured (sets 0 / 1 / 2): shear 0.59 / 0.71 / 0.92 N (MuJoCo) against 0.65 / 0.72 / 0.94 N,
    normal pull 2.55 / 1.86 / 1.85 against 2.48 / 1.59 / 1.59 N, rim 1.36 / 0.24 / 3.90 against 0.28 / 0.89 /
    4.94 N mm. It fails on the closing that stuck a lip before the vacuum had drawn it onto the object: that hold's
    rims bend 3.51 / 5.82 / 6.89 N mm."""
    facts, cups = settled_soccer_frictionless_skin
    assert facts["body_contacts"] > 0
    for cup, ((shear_mj, normal_mj, bend_mj), (shear_pl, normal_pl, bend_pl)) in cups.items():
        assert abs(shear_mj - shear_pl) <= 0.3, (cup, shear_mj, shear_pl)
        assert abs(normal_mj - normal_pl) <= 0.3, (cup, normal_mj, normal_pl)
        assert abs(bend_mj - bend_pl) <= 1.5e-3, (cup, bend_mj, bend_pl)


@pytest.mark.slow
def test_stuck_lips_normal_pull_and_rim_agree_with_mujoco(settled_soccer):
    """With the skin's friction in the scene and in the planner (``skin_friction``), the lips' normal pull (within
    0.5 N, chosen) and the rims' moments (within 1.5 N mm, as above) agree with the planner's hold. Measured (sets
    0 / 1 / 2): pull 2.01 / 1.75 / 1.68 N, rim 0.14 / 0.29 / 4.05 N mm (MuJoCo), against 1.98 / 1.60 / 1.58 N and
    0.84 / 1.11 / 4.59 N mm."""
    facts, cups = settled_soccer
    assert facts["body_contacts"] > 0
    for cup, ((_, normal_mj, bend_mj), (_, normal_pl, bend_pl)) in cups.items():
        assert abs(normal_mj - normal_pl) <= 0.5, (cup, normal_mj, normal_pl)
        assert abs(bend_mj - bend_pl) <= 1.5e-3, (cup, bend_mj, bend_pl)


@pytest.mark.slow
def test_stuck_lips_shear_agrees_with_mujoco_with_the_skins_friction(settled_soccer):
    """Each right cup's lip shear after the closing (MuJoCo with the skin's friction; the planner's hold with
    ``skin_friction``) within 0.3 N (chosen, as above): the skin's friction carries the winding's shear. Measured
    (sets 0 / 1 / 2): 0.090 / 0.062 / 0.209 N (MuJoCo) against 0.097 / 0.117 / 0.297 N. It fails on the planner's
    frictionless skin, whose hold shears the lips 0.65 / 0.72 / 0.94 N."""
    _, cups = settled_soccer
    for cup, ((shear_mj, _, _), (shear_pl, _, _)) in cups.items():
        assert abs(shear_mj - shear_pl) <= 0.3, (cup, shear_mj, shear_pl)


@pytest.mark.slow
def test_stuck_lip_certificates_like_for_like_with_mujoco():
    """The stuck-lip soccer ball (1.5 x 1.5 N) in MuJoCo with the planner's frictionless skin
    (``validate(..., skin="frictionless")``): first slip at >= 0.98 x the certificate in both directions, and
    within 1.6 x of it (chosen: the same model on both sides). Measured F1 1.08, F2 1.41; with the skin's friction
    MuJoCo first slips at 2.13 and 2.52 x."""
    pytest.importorskip("mujoco")
    from graspopt.validation import validate

    prob = _soccer(True, 1.5)
    res = validate(prob, skin="frictionless")
    assert res.skin == "frictionless" and {d.name for d in res.directions} == {"F1", "F2"}
    for d in res.directions:
        assert 0.98 <= d.first_slip_ratio <= 1.6, (d.name, d.first_slip_ratio)


@pytest.mark.slow
def test_certificates_with_the_skins_friction_against_mujoco():
    """The stuck-lip soccer ball at 72 kPa with ``skin_friction`` in MuJoCo with the skin's friction (the scene's
    default, an independent engine): first slip at >= 0.98 x the certificate in both directions and within 1.6 x of
    it (chosen: the same skin model on both sides), and the 1 mm check (the plan claims its certificate there).
    Measured F1 1.155 (15.84 N against 18.29 N), F2 1.315 (4.15 N against 5.46 N); the planner's frictionless skin
    gives 8.08 / 1.79 N (first slip 2.43 / 2.93 x)."""
    pytest.importorskip("mujoco")
    from graspopt.validation import validate

    prob = _soccer(True, 0.2, skin_friction=True, vacuum_kpa=72.0)
    plan = graspopt.plan(prob)
    res = validate(prob, plan)
    assert res.skin == "friction" and {d.name for d in res.directions} == {"F1", "F2"}
    for d in res.directions:
        assert 0.98 <= d.first_slip_ratio <= 1.6, (d.name, d.first_slip_ratio)
    assert res.ok
