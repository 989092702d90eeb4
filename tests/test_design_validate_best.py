"""The STU study's best design planned on every study object and checked in MuJoCo (issue 26, point 4)."""

from __future__ import annotations

import math

import pytest

from graspopt.design.study import parse_study

SMALL = {
    "kind": "stu-geometry",
    "parameters": {"s_mm": 35, "theta_rad": [2.093, 2.2], "length_mm": 100, "l_end_mm": 18, "cup_sets": 4},
    "settings": {"vacuum_kpa": 40, "optimise": False, "validate_best": "binding"},
    "objects": [{"name": "polyethylene", "mu": 0.5}, {"name": "tinfoil", "mu": 0.35}],
}
TABLE2 = {
    "s_mm": 35.0,
    "theta_rad": 2.093,
    "length_mm": 100.0,
    "l_end_mm": 18.0,
    "root_bend_length_mm": 7.0,
    "cup_sets": 4,
    "cup_radius_mm": 5.0,
    "cup_pitch_mm": 16.0,
}


def test_the_check_problem_is_the_design_on_the_object():
    """The problem of a design and an object: the design's hand, the object's friction, the study's vacuum and
    the R_max the skin reaches: eq. (2) for the finger lines less board/2 + skin = 2 mm (the paper problems'
    174.76 mm for Table 2)."""
    from graspopt.design.stu.validate_best import _radius, design_problem

    st = parse_study(SMALL)
    r = _radius(TABLE2, {}, "bohe_rmax", "r_max_bohe_mm", 1.0)
    h = 2.093 / 2
    eq2 = (35.0 / (2 * math.sin(h)) + 100.0 - 18.0) * math.tan(h)  # 176.76 mm
    assert r == pytest.approx(eq2 - 2.0, abs=1e-9)
    assert r == pytest.approx(174.76, abs=0.01)
    p = design_problem(TABLE2, st.settings, st.objects[1], r, 0.5, "x")
    assert p.object.friction == 0.35 and p.object.radius == pytest.approx(r * 1e-3)
    assert p.task.vacuum == pytest.approx(40e3) and p.task.gravity is False and p.task.cup_model == "ring"
    assert p.gripper.theta == 2.093 and p.gripper.cup_sets == 4
    small = design_problem(TABLE2, st.settings, st.objects[0], 4.0, 0.5, "y")
    assert small.task.cup_model == "point"  # a 10 mm cup on an 8 mm cylinder (as the pen)


def test_an_incomplete_study_is_not_validated(tmp_path):
    from graspopt.design.runner import run_study

    r = run_study(parse_study(SMALL), tmp_path / "o", executor="serial", plots=False, limit=1)
    bv = r.summary["best_validation"]
    assert bv["ok"] is None and "incomplete (1 of 2 points)" in bv["reason"]


@pytest.mark.slow
def test_best_design_checked_in_mujoco(tmp_path):
    """The summary's best_validation against a direct ``graspopt validate`` of the same problem: the same ratios
    (one engine, one scene: equal to 1e-9), every object checked at the binding size."""
    pytest.importorskip("mujoco")
    from graspopt.design.runner import run_study
    from graspopt.design.stu.validate_best import TOKEN_REQUIRED_N, design_problem
    from graspopt.validation import validate

    st = parse_study(SMALL)
    r = run_study(st, tmp_path / "o", executor="serial", plots=False)
    bv = r.summary["best_validation"]
    assert bv["engine"] == "mujoco" and [x["object"] for x in bv["per_object"]] == ["polyethylene", "tinfoil"]
    row = bv["per_object"][1]
    assert row["planned"] and row["first_slip_over_certificate"] is not None
    p = design_problem(bv["params"], st.settings, st.objects[1], row["radius_mm"], TOKEN_REQUIRED_N, "direct")
    d = validate(p).to_dict()
    assert row["first_slip_over_certificate"] == pytest.approx(min(x["first_slip_ratio"] for x in d["directions"]))
    assert row["slide_1mm_over_plan"] == pytest.approx(min(x["ratio"] for x in d["directions"]))
    assert bv["ok"] == all(x["ok"] for x in bv["per_object"])


def test_sizes_binding_and_all_select_the_checks(monkeypatch):
    """``binding``: per object the case with the least holding force; ``all``: the three, at the study's radii
    (R_min, R^SOHE with StaticsHolding's offsets). The checks themselves are stubbed (no MuJoCo here)."""
    from graspopt.design.stu import validate_best as vb

    seen = []

    def fake(probs, kw, workers):
        seen.extend(probs)
        return [{"planned": True, "ok": True, "certificate_n": 5.0} for _ in probs]

    monkeypatch.setattr(vb, "_run_checks", fake)
    st = parse_study(SMALL)
    outputs = {
        "r_max_bohe_mm": 176.76,
        "r_min_bohe_mm": 73.99,
        "r_sohe_mm": 3.99,
        "hold_bohe_max_n": 9.0,
        "hold_bohe_min_n": 3.0,
        "hold_sohe_n": 4.0,
    }
    summary = {"best": {"params": TABLE2, "outputs": outputs}, "hold_min_n": 4.0}
    r = vb.validate_best(st.settings, st.objects, summary, sizes="binding")
    assert [x["case"] for x in r["per_object"]] == ["bohe_rmin", "bohe_rmin"]
    assert r["per_object"][0]["radius_mm"] == pytest.approx(73.99 * (1 + 1e-6))
    assert r["ok"] and r["meets_hold_min"] and r["design"] == "best grid"
    seen.clear()
    r = vb.validate_best(st.settings, st.objects, {**summary, "hold_min_n": 6.0}, sizes="all")
    assert [x["case"] for x in r["per_object"]] == ["bohe_rmax", "bohe_rmin", "sohe"] * 2
    assert [p.object.friction for p in seen] == [0.5] * 3 + [0.35] * 3
    assert seen[2].object.radius == pytest.approx(3.99e-3 * (1 + 1e-4))
    assert not r["meets_hold_min"]  # 5 N certificates against a 6 N requirement
