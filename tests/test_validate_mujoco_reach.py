"""The lip's reach from the open hand in MuJoCo (issue 23 points 3-4): a cup pushes only where it touches.

Independent facts:
- the engine: a geom's ``gap`` should make contacts between ``margin - gap`` and ``margin`` inactive (MuJoCo's
  documented meaning); a 10 mm sphere with ``margin = gap = 1 mm`` resting on a plane under gravity would then rest
  touching (distance 0). The installed MuJoCo (4.2.0) includes the contact from the margin (``includemargin`` =
  margin) and the sphere rests 0.63 mm above the plane. The harness therefore keeps the reach off the pushing
  sphere (:data:`graspopt.validation.mujoco.stu_scene.REACH_MODE`);
- the physics: a lip's face pushes on the object only in contact (distance <= 0 within MuJoCo's soft contact's
  tens of µm of overlap), and its frictionless reach twin carries no force of its own beyond the solver's
  regularisation (below 1 % of the cup's ``P S``).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

import graspopt
from graspopt.validation.mujoco import stu as S
from graspopt.validation.mujoco.stu_scene import REACH_SUFFIX

SPHERE_ON_PLANE = """<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
<body pos="0 0 0.0105"><freejoint/><geom name="s" type="sphere" size="0.01" margin="0.001" gap="0.001"/></body>
</worldbody></mujoco>"""


def test_the_engine_includes_contacts_from_the_margin_despite_the_gap():
    """The reason for the reach twin (module docstring): if this fails, MuJoCo honours ``gap`` again and the
    cup sphere's own margin would do."""
    m = mujoco.MjModel.from_xml_string(SPHERE_ON_PLANE)
    d = mujoco.MjData(m)
    for _ in range(2000):  # 1 s at the default 2 ms step: at rest
        mujoco.mj_step(m, d)
    (c,) = d.contact[: d.ncon]
    assert c.includemargin == pytest.approx(1e-3)  # documented meaning: margin - gap = 0
    assert c.dist > 0.5e-3  # rests 0.63 mm off the plane (measured), documented meaning: 0


def test_open_hand_cups_push_only_in_contact():
    """The pen from the open hand: every planned cup seals, each cup sphere touches the pen (distance within
    [-0.1, +0.01] mm; with the reach on the sphere's own margin they stood 0.208 mm off), and the twins carry
    under 1 % of P S."""
    prob = graspopt.load_problem("problems/stu_fountain_pen.toml")
    plan = graspopt.plan(prob)
    state = S.hand_state_from_plan(prob, plan)
    state.extra["start"] = "open"
    scene = S.build_scene(state)
    facts = S._settle(scene, 0.3, 0.7)
    m, d = scene.model, scene.data
    assert facts["formation"]["cups_sealed"] == 4 == len(scene.reach_geoms)
    obj = m.geom("object").id
    ps = state.vacuum * state.cup_area
    f = np.zeros(6)
    dist, twin = {}, {}
    for i in range(d.ncon):
        c = d.contact[i]
        if obj not in (c.geom1, c.geom2):
            continue
        g = int(c.geom2 if c.geom1 == obj else c.geom1)
        mujoco.mj_contactForce(m, d, i, f)
        name = m.geom(g).name
        if name.endswith(REACH_SUFFIX):
            twin[name] = f[0]
        elif g in scene.cup_geoms:
            dist[name] = c.dist
    assert len(dist) == 4 and len(twin) == 4
    for name, v in dist.items():
        assert -1e-4 <= v <= 1e-5, (name, v)
    for name, v in twin.items():
        assert abs(v) < 0.01 * ps, (name, v, ps)
