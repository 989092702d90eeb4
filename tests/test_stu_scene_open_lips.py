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


def _soccer(lip_shear: bool, required_n: float):
    with open(ROOT / "problems" / "stu_soccer_ball.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(lip_shear=lip_shear, required_force_n=required_n)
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


@pytest.fixture(scope="module")
def settled_soccer():
    """The soccer ball (1.2 N x 1.5, lips stuck: plans at 79.0 kPa with the pooled ring cone, which refuses 1.4 N)
    closed from the open hand in MuJoCo:
    ``(facts, {right cup: (shear_mj, normal_mj, shear_plan, normal_plan, bend_mj, bend_plan)})`` [N, N m]: the
    rim's bending moment is MuJoCo's b1/b2 hinges x ``k_n r²/2`` against the planner's preload ``w_ref`` (τ_t1,
    τ_t2) at its reference stroke."""
    pytest.importorskip("mujoco")
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.formed_state import plan_reach, reference_statics
    from graspopt.validation.mujoco.stu import _settle

    prob = _soccer(True, 1.2)
    plan = graspopt.plan(prob)
    pre = plan.details["formation"]["lip_preload_n"]
    g, obj = prob.gripper, prob.object
    _, ref = reference_statics(g, obj.radius, obj.kind, plan.values["mode"], stu_model(g), sheared=True,
                               reach=plan_reach(plan))  # fmt: skip
    w_ref = dict(zip(ref.st.names, np.asarray(ref.st.w_ref), strict=True))
    sc = _open_scene(prob, plan)
    facts = _settle(sc, 0.3, 0.7)
    m, d = sc.model, sc.data
    kt, kn = sc.state.lip
    kb = kn * g.cup_radius**2 / 2.0
    out = {}
    for cup in (c for c in sc.state.cups if c.startswith("right")):
        t1, t2, n, b1, b2 = (
            float(d.qpos[m.jnt_qposadr[m.joint(f"{cup}_{a}").id]]) for a in ("t1", "t2", "n", "b1", "b2")
        )
        out[cup] = (kt * math.hypot(t1, t2), kn * n, math.hypot(pre[cup][0], pre[cup][1]), abs(pre[cup][2]),
                    kb * math.hypot(b1, b2), float(np.hypot(*w_ref[cup][3:5])))  # fmt: skip
    return facts, out


@pytest.mark.slow
def test_stuck_lips_after_the_closing_agree_with_mujoco(settled_soccer):
    """After the closing from the open hand MuJoCo's skin touches the ball as the planner's, and each right cup's
    lip shear (MuJoCo's t1/t2 slides x k_t, against the planner's preload at the reference stroke, in-plane and out
    of plane) agrees within 0.3 N (k_t x 0.09 mm, chosen: a ninth of the 2.6 N MuJoCo measured with its lips
    standing 2 mm proud of the skin)."""
    facts, cups = settled_soccer
    assert facts["body_contacts"] > 0
    for cup, (shear_mj, _, shear_pl, _, _, _) in cups.items():
        assert abs(shear_mj - shear_pl) <= 0.3, (cup, shear_mj, shear_pl)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured with the pooled ring cone: the stuck-lip soccer ball plans only up to 1.2 N x 1.5 (79.0 kPa); "
    "at that plan MuJoCo's first right cup pulls 2.54 N after the closing against the planner's 1.64 N preload at "
    "its reference stroke (0.90 N off, 0.5 N allowed); at 1.8 N with the rim bound apart it pulled 1.84-1.97 N",
)
def test_stuck_lips_normal_pull_agrees_with_mujoco(settled_soccer):
    """Each right cup's normal lip force (MuJoCo's n slide x k_n; the planner's preload) within 0.5 N (chosen).

    Measured: MuJoCo's lips stretched onto the ball pull 1.97 / 1.90 / 1.84 N (sets 0 / 1 / 2: across the sphere's
    0.166 mm hover at x = 6 mm and the skin's press), the planner's preload 1.640 / 1.640 / 1.641 N (its in-plane
    stuck closing's; the closing keeps every joint within its limits, so the formed reference is that state)."""
    _, cups = settled_soccer
    for cup, (_, normal_mj, _, normal_pl, _, _) in cups.items():
        assert abs(normal_mj - normal_pl) <= 0.5, (cup, normal_mj, normal_pl)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured: after the closing MuJoCo's rims bend 0.71 / 0.28 / 3.99 N mm (sets 0 / 1 / 2), the planner's "
    "stuck-lip preload at its reference stroke 6.57 / 6.34 / 7.03 N mm: the planner's cups turn 0.051-0.056 rad "
    "after their seal, MuJoCo's -0.001 to 0.034 rad. The cause is open. Not the skin's friction: MuJoCo with a "
    "frictionless skin bends the rims as much (1.41 / 0.24 / 3.90 N mm; its lips' shear then rises from "
    "0.07-0.20 N to 0.58-0.92 N). Not only the rims' springs missing from the planner's in-plane closing: with "
    "them there its preload is 4.76 / 5.04 / 6.63 N mm",
)
def test_stuck_lips_rim_bending_agrees_with_mujoco(settled_soccer):
    """Each right cup's rim bending moment after the closing (MuJoCo's b1/b2 hinges x k_n r²/2; the planner's
    preload τ_t) within 1.5 N mm (chosen: the rim's k_n r²/2 = 125 N mm/rad times 0.012 rad, a third of the tip
    set's turn in MuJoCo after its seal)."""
    _, cups = settled_soccer
    for cup, (*_, bend_mj, bend_pl) in cups.items():
        assert abs(bend_mj - bend_pl) <= 1.5e-3, (cup, bend_mj, bend_pl)
