"""``graspopt view``: what the scene holds, read back from the recorded meshcat commands (no browser)."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest
import umsgpack

import graspopt
from graspopt.cli import main
from graspopt.viz.grasp import grasp_scene
from graspopt.viz.kinds import sheet_shape

ROOT = Path(__file__).resolve().parents[1]


def _commands(html: str) -> list[dict]:
    return [umsgpack.unpackb(base64.b64decode(b)) for b in re.findall(r'graspoptCommand\("([^"]+)"\)', html)]


def _paths(cmds, kind="set_object"):
    return [c["path"] for c in cmds if c["type"] == kind]


def test_stu_scene_draws_every_contact_on_the_object(tmp_path):
    problem = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    plan = graspopt.plan(problem)
    gs = grasp_scene(problem, plan.to_dict(), plan.si)
    cmds = _commands(gs.html)
    objs = _paths(cmds)
    n = len(plan.details["contacts"])
    assert sum("/graspopt/contacts/" in p for p in objs) == n
    assert sum("/graspopt/cones/" in p for p in objs) == n
    assert sum("/graspopt/frames/" in p for p in objs) == n
    assert any("/gripper/" in p for p in objs)  # Pinocchio's MeshcatVisualizer loaded the URDF visuals
    # contact points (their transforms) lie on the object within the lips' reach (where the cups sealed), each at the
    # closing's formed gap the plan reports: Pinocchio FK of the drawn frames against the closing's planar chain
    # (the sphere centre and radius from the problem and the wrap)
    c = np.asarray(plan.si["object_center_m"])
    drawn = {
        x["path"].rsplit("/", 1)[-1]: np.asarray(x["matrix"]).reshape(4, 4, order="F")[:3, 3]
        for x in cmds
        if x["type"] == "set_transform" and "/graspopt/contacts/" in x["path"]
    }
    names = [ct["name"] for ct in plan.details["contacts"]]
    pts = np.array([drawn[k] for k in sorted(drawn)])
    gaps = np.linalg.norm(pts - c, axis=1) - problem.object.radius
    formed = plan.details["formation"]
    want = np.array([formed["cup_gap_final_mm"][k] for k in names]) * 1e-3
    assert len(pts) == n
    assert np.all(gaps >= 0.0) and np.all(gaps <= formed["lip_reach_mm"] * 1e-3)
    np.testing.assert_allclose(np.sort(gaps), np.sort(want), rtol=0, atol=1e-9)
    # the legend: plan values in file units (the vacuum in kPa, as the problem file writes pressures)
    assert "vacuum_kpa" in gs.html and f"{plan.values['vacuum_kpa']:.4g}" in gs.html


def test_view_from_a_plan_file_matches_planning_now(tmp_path, capsys):
    f = ROOT / "problems" / "stu_soccer_ball.toml"
    assert main(["plan", str(f), "--json"]) == 0
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(capsys.readouterr().out)
    a, b = tmp_path / "a.html", tmp_path / "b.html"
    assert main(["view", str(f), "--plan", str(plan_file), "-o", str(a)]) == 0
    assert main(["view", str(f), "-o", str(b)]) == 0
    # the JSON plan has no q: the viewer recomputes the wrap; the gripper must be drawn the same
    ta = [c for c in _commands(a.read_text()) if c["type"] == "set_transform" and "/gripper/" in c["path"]]
    tb = [c for c in _commands(b.read_text()) if c["type"] == "set_transform" and "/gripper/" in c["path"]]
    assert [c["path"] for c in ta] == [c["path"] for c in tb]
    np.testing.assert_allclose([c["matrix"] for c in ta], [c["matrix"] for c in tb], atol=1e-9)


@pytest.mark.parametrize("text", ["{not json", json.dumps([1, 2])])
def test_bad_plan_file_is_exit_2(tmp_path, capsys, text):
    p = tmp_path / "plan.json"
    p.write_text(text)
    assert main(["view", str(ROOT / "problems" / "soft_tofu.toml"), "--plan", str(p), "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "--plan" in err and "Traceback" not in err


def test_sheet_shape_is_inextensible_with_the_plan_deflection():
    """The drawn sheet is the exact elastica: its arc length is l0 and its midspan deflection the plan's."""
    l0, a = 0.100, 0.0347
    y, z = sheet_shape(l0, a, n=2001)
    arc = np.sum(np.hypot(np.diff(y), np.diff(z)))
    assert arc == pytest.approx(l0, rel=1e-5)  # polyline of 2000 chords: error O(1/n^2)
    assert z.max() == pytest.approx(a, rel=1e-9)
    assert y[0] == pytest.approx(-y[-1], abs=1e-12)
    flat_y, flat_z = sheet_shape(l0, 0.0)
    assert np.all(flat_z == 0) and flat_y[-1] - flat_y[0] == pytest.approx(l0)


def test_stu_scene_reads_per_contact_forces_and_finger_q_when_given():
    """Plans that report ``finger_q_rad`` and per-contact dicts (name, net normal force at hold) are drawn
    from them: each push arrow is net + P S long at the scene's scale."""
    problem = graspopt.load_problem(ROOT / "problems" / "stu_melon.toml")
    plan = graspopt.plan(problem)
    d = plan.to_dict()
    names = [c["name"] if isinstance(c, dict) else c for c in d["details"]["contacts"]]
    net = [0.1 * (i % 4) for i in range(len(names))]
    d["details"] = {
        **d["details"],
        "contacts": [{"name": n, "normal_force_n": {"hold": f}} for n, f in zip(names, net, strict=True)],
    }
    d["finger_q_rad"] = plan.si["q"]
    gs = grasp_scene(problem, d)  # no si: everything from the documented keys
    cmds = _commands(gs.html)
    shafts = [c for c in cmds if c["type"] == "set_object" and "/graspopt/push/" in c["path"]]
    heads_and_shafts = [c["object"]["geometries"][0]["height"] for c in shafts]
    ps = d["vacuum_kpa"] * 1e3 * np.pi * problem.gripper.cup_radius**2
    push = np.array(net) + ps
    # arrows are (shaft, head) pairs in contact order; total length = force x scale, scale = span / max force
    lengths = np.add.reduceat(heads_and_shafts, np.arange(0, len(heads_and_shafts), 2))
    scale = 0.035 / max(push.max(), ps)
    np.testing.assert_allclose(lengths, push * scale, rtol=1e-6)
