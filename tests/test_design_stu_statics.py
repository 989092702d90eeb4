"""The STU geometry study on the planner's model (issue 26, points 1-2): ``method = "statics"`` is the default,
reported by ``graspopt study --json``; the paper's forms are ``method = "paper"`` (the old name refused naming the
new one); the holding at the hand's own R_max^BOHE is the planner's certificate there (another code path)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from graspopt.design.stu import geometry as stu
from graspopt.design.study import study_settings
from tests._cli import run_cli

TINY = """
name = "tiny STU statics"
kind = "stu-geometry"

[parameters]
theta_rad = [2.093]
s_mm = [35, 250]                      # 250 mm: the tips cannot meet -> a failed point

[settings]
optimise = false
{method}
[[objects]]
name = "tinfoil"
mu = 0.35
"""


def test_statics_is_the_default_method_and_json_reports_it(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(TINY.format(method=""))
    code, out, err = run_cli(["study", str(f), "--out", str(tmp_path / "o"), "--workers", "0", "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert d["method"] == "statics" and d["summary"]["method"] == "statics"
    assert "planner" in d["summary"]["model"]
    # the screening model next to it: the paper's forms hold more than the statics certify (forces only)
    chk = d["summary"]["paper_check"][0]
    assert chk["design"] == "Table 2" and chk["paper_holding_n"] > chk["holding_force_n"] > 0
    best = d["best"]["outputs"]
    assert best["why_0n_bohe_max"] == best["why_0n_bohe_min"] == best["why_0n_sohe"] == 0.0  # 0: it holds
    assert set(d["summary"]["zero_reasons"]) == {"BOHE at R_max", "BOHE at R_min", "SOHE at R^SOHE"}
    assert all(f["holding_force_n"] > 0 for f in d["summary"]["front"])  # a design that holds nothing is on no front
    # every case holds (the BOHE R_max case at the hand's own R_max, where its tip cups meet the ball)
    assert all(best[k] > 0 for k in ("hold_bohe_max_n", "hold_bohe_min_n", "hold_sohe_n"))


def test_the_shipped_default_study_runs_on_the_statics():
    from pathlib import Path

    from graspopt.design.study import load_study

    studies = Path(__file__).resolve().parents[1] / "problems" / "studies"
    assert load_study(studies / "stu_geometry.toml").settings.method == "statics"
    assert load_study(studies / "stu_geometry_paper.toml").settings.method == "paper"


def test_paper_method_is_labelled_a_screening_model_and_the_old_name_is_refused(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text(TINY.format(method='method = "paper"'))
    code, out, err = run_cli(["study", str(f), "--out", str(tmp_path / "o"), "--workers", "0", "--json"])
    assert code == 0, err
    d = json.loads(out)
    assert d["method"] == "paper" and "screening" in d["summary"]["model"]
    g = tmp_path / "c.toml"
    g.write_text(TINY.format(method='method = "closed-form"'))
    code, out, err = run_cli(["study", str(g), "--out", str(tmp_path / "o2"), "--workers", "0"])
    assert code == 2 and out == ""
    line = err.strip()
    assert "\n" not in line and "method = 'closed-form'" in line and "'paper'" in line and str(g) in line


def test_holding_at_the_hands_r_max_is_the_planners_certificate(tmp_path):
    """Case 0 (BOHE at R_max) is taken at the largest ball the wrap accepts (eq. 2 for the board's mid-plane less
    the skin): the same number as graspopt.plan on that cylinder (1e-6 relative)."""
    import graspopt
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.wrap import bohe_skin_r_max

    st = study_settings("stu-geometry", {"method": "statics"})
    p = {k: np.array([v]) for k, v in stu.TABLE2.items()}
    d = stu.closed_forms(p, [0.4], vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    cases = StaticsHolding(st, [0.4]).cases(p, d)
    radius = bohe_skin_r_max(STUHandSpec()) * (1 - 1e-6)
    assert radius < d.r_max_bohe[0]  # eq. (2) itself has no wrap (the skin lies inside the board's mid-plane)
    f = tmp_path / "rmax.toml"
    f.write_text(
        '[gripper]\nkind = "stu-hand"\n'
        f'[object]\nkind = "cylinder"\nradius_mm = {radius * 1e3!r}\nmass_g = 0\nfriction = 0.4\n'
        '[task]\nkind = "half-enveloping"\nrequired_force_n = 0.01\nsafety_factor = 1\nvacuum_kpa = 40\n'
        "lip_shear = false\nskin_friction = false\n"
        "gravity = false\n"
    )
    plan = graspopt.plan(graspopt.load_problem(f))
    assert cases[0, 0, 0] > 0
    assert cases[0, 0, 0] == pytest.approx(plan.values["resistible_force_n"], rel=1e-6)


#: three designs of the default study's space: all cases hold (a), the BOHE R_max formation needs more than
#: 40 kPa and the R_min grasp state does not hold (b: the fast path's early exit), R_min does not hold (c)
DESIGNS = {
    "s": [0.03746, 0.02004, 0.0492],
    "theta": [2.44946, 2.08075, 2.13624],
    "length": [0.11071, 0.10065, 0.0864],
    "l_end": [0.02312, 0.02973, 0.01168],
    "root_bend_length": [0.007, 0.007, 0.007],
    "cup_sets": [4.0, 5.0, 4.0],
    "cup_radius": [0.00535, 0.0031, 0.00328],
    "cup_pitch": [0.01512, 0.01025, 0.01747],
}


def test_fast_statics_path_gives_the_reference_numbers():
    """The study's path (one SOCP per structure re-loaded, the winding stopped at its first failing state) against
    the reference (a new SOCP per choice, formation_vacuum over the whole winding): the same holding per case
    (1e-9 relative; 0 N where the reference has 0 N)."""
    from graspopt.design.stu.statics import StaticsHolding

    st = study_settings("stu-geometry", {"method": "statics"})
    p = {k: np.array(v) for k, v in DESIGNS.items()}
    mus = [0.35, 0.5]
    d = stu.closed_forms(p, mus, vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe, k_seal=st.k_seal)
    assert d.feasible.all()
    fast = StaticsHolding(st, mus).cases(p, d)
    ref = StaticsHolding(st, mus, method="reference").cases(p, d)
    assert np.any(ref == 0.0) and np.sum(ref > 0.5) >= 4  # both branches are exercised
    assert np.array_equal(fast == 0.0, ref == 0.0)
    np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=0.0)
    h = StaticsHolding(st, mus)
    h.cases(p, d)
    assert np.array_equal(h.reasons == 0, fast[:, 0, :] > 0)  # a reason for every 0 N, none where it holds
    # (b) holds 0 N at R_max: from the formed reference no grasp state holds (2) or its winding needs more than 40 kPa (3)
    assert h.reasons[0, 1] in (2, 3)
    # stop_at_zero_case: the same least over the sizes; a size is skipped (NaN) only after one that holds 0 N
    skip = StaticsHolding(st, mus).cases(p, d, stop_at_zero=True)[:, 0, :]
    np.testing.assert_array_equal(np.nanmin(skip, axis=0), ref[:, 0, :].min(axis=0))
    for j in range(skip.shape[1]):
        for k in np.flatnonzero(np.isnan(skip[:, j])):
            assert np.any(skip[:k, j] == 0.0)
        assert np.array_equal(skip[np.isfinite(skip[:, j]), j], ref[np.isfinite(skip[:, j]), 0, j])
    assert np.isnan(skip).any()


def test_every_case_of_a_design_is_the_planners_certificate(tmp_path):
    """Design (a), not Table 2: each case's holding equals graspopt.plan on that cylinder (the point cup model where
    the object is narrower than a cup, as the study chooses), 1e-6 relative."""
    import graspopt
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.wrap import bohe_skin_r_max

    st = study_settings("stu-geometry", {"method": "statics"})
    p = {k: np.array(v[:1]) for k, v in DESIGNS.items()}
    d = stu.closed_forms(p, [0.35], vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    cases = StaticsHolding(st, [0.35]).cases(p, d)[:, 0, 0]
    spec = STUHandSpec(**{k: int(v[0]) if k == "cup_sets" else float(v[0]) for k, v in p.items()})
    hand = "".join(f"{k}_mm = {float(p[k][0]) * 1e3!r}\n" for k in ("s", "length", "l_end", "cup_radius", "cup_pitch"))
    hand += f"root_bend_length_mm = 7.0\ntheta_rad = {float(p['theta'][0])!r}\ncup_sets = {int(p['cup_sets'][0])}\n"
    radii = (bohe_skin_r_max(spec) * (1 - 1e-6), float(d.r_min_bohe[0]) * (1 + 1e-6), float(d.r_sohe[0]) * (1 + 1e-4))
    for k, r in enumerate(radii):
        f = tmp_path / f"case{k}.toml"
        f.write_text(
            f'[gripper]\nkind = "stu-hand"\n{hand}'
            f'[object]\nkind = "cylinder"\nradius_mm = {r * 1e3!r}\nmass_g = 0\nfriction = 0.35\n'
            '[task]\nkind = "half-enveloping"\nrequired_force_n = 0.001\nsafety_factor = 1\nvacuum_kpa = 40\n'
            "lip_shear = false\nskin_friction = false\n"
            "gravity = false\n" + ('cup_model = "point"\n' if r < spec.cup_radius else "")
        )
        plan = graspopt.plan(graspopt.load_problem(f))
        assert cases[k] > 0
        assert cases[k] == pytest.approx(plan.values["resistible_force_n"], rel=1e-6), k


def test_the_grasp_is_formed_from_the_open_hand_as_the_planner_forms_it(tmp_path):
    """A design whose grasp at R_min^BOHE cannot be formed from the open hand (the winding from the formed reference
    drags its cups unless the vacuum is 43.0 kPa, the study's 40 kPa): the study holds 0 N there, as graspopt.plan
    refuses the cylinder; with formation = "winding" (the named simplification) it would hold (2.69 N)."""
    import dataclasses

    import graspopt
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.errors import Infeasible

    st = study_settings("stu-geometry", {"method": "statics"})
    si = {"s": 0.035, "theta": 2.0, "length": 0.08, "l_end": 0.03, "root_bend_length": 0.007}
    si |= {"cup_sets": 3.0, "cup_radius": 0.0045, "cup_pitch": 0.014}
    p = {k: np.array([v]) for k, v in si.items()}
    d = stu.closed_forms(p, [0.35], vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    radius = float(d.r_min_bohe[0]) * (1 + 1e-6)
    wound = StaticsHolding(dataclasses.replace(st, formation="winding"), [0.35]).cases(p, d)[1, 0, 0]
    formed = StaticsHolding(st, [0.35]).cases(p, d)[1, 0, 0]
    assert wound > 1.0 and formed == 0.0
    f = tmp_path / "rmin.toml"
    f.write_text(
        '[gripper]\nkind = "stu-hand"\ns_mm = 35\ntheta_rad = 2.0\nlength_mm = 80\nl_end_mm = 30\n'
        "root_bend_length_mm = 7\ncup_sets = 3\ncup_radius_mm = 4.5\ncup_pitch_mm = 14\n"
        f'[object]\nkind = "cylinder"\nradius_mm = {radius * 1e3!r}\nmass_g = 0\nfriction = 0.35\n'
        '[task]\nkind = "half-enveloping"\nrequired_force_n = 0.001\nsafety_factor = 1\nvacuum_kpa = 40\n'
        "lip_shear = false\nskin_friction = false\n"
        "gravity = false\n"
    )
    # (the cups that do seal, without the tip's, cannot hold it: the pooled ring cone refuses it at the hold state)
    with pytest.raises(Infeasible, match="the grasp does not form|the grasp cannot be formed|does not hold the object"):
        graspopt.plan(graspopt.load_problem(f))


def test_the_hands_r_max_output_is_the_wraps_largest_ball():
    """``r_max_bohe_hand_mm`` (closed form in the study) equals the kinematics' bohe_skin_r_max (1e-12)."""
    from graspopt.design.stu.study import STUGeometryEvaluator, STUObjectSpec
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.wrap import bohe_skin_r_max

    ev = STUGeometryEvaluator(study_settings("stu-geometry", {"method": "paper"}), [STUObjectSpec(mu=0.4)])
    p = {k: np.array(v) for k, v in DESIGNS.items()}
    got = ev.evaluate(p).values["r_max_bohe_hand_mm"]
    for i in range(got.size):
        spec = STUHandSpec(**{k: int(v[i]) if k == "cup_sets" else float(v[i]) for k, v in p.items()})
        assert got[i] == pytest.approx(bohe_skin_r_max(spec) * 1e3, rel=1e-12)


def test_pending_points_with_a_limit_match_the_whole_bookkeeping():
    """The runner's pending points (block by block with a limit) against the whole mask, brute force."""
    from graspopt.design.runner import _pending

    total = (1 << 22) + 1000  # across a block boundary
    done = set(range(0, (1 << 22) + 500, 997)) | {total + 5}  # an index beyond the study is ignored
    mask = np.ones(total, dtype=bool)
    mask[[i for i in done if i < total]] = False
    full = np.flatnonzero(mask)
    for limit in (None, 0, 3, full.size - 1, full.size + 10):
        got, skipped = _pending(total, done, limit)
        assert skipped == total - full.size
        assert np.array_equal(got, full if limit is None else full[:limit])
    got, skipped = _pending(10, set(), 4)
    assert skipped == 0 and np.array_equal(got, np.arange(4))


def test_zero_reasons_name_the_planners_refusals():
    """The codes of why a size holds 0 N, from the errors' types and ``cause`` codes, never from their messages."""
    from graspopt.design.stu.statics import ZERO_REASONS, _reason
    from graspopt.errors import Infeasible, InvalidInput, SolverFailed

    assert _reason(InvalidInput("BOHE wrap: radius 176.8 mm needs a wrap length ...")) == 1
    assert _reason(Infeasible("x", group="hold", cause="no_grasp_state")) == 2
    assert _reason(Infeasible("x", group="hold", cause="slack_wrap")) == 3
    assert _reason(Infeasible("x", group="hold", cause="no_hold_state")) == 4
    assert _reason(Infeasible("x", group="hold", cause="unsettled")) == 4
    # a message alone names nothing
    assert _reason(Infeasible("finger statics: no hold state found at stroke 0.0012 mm", group="hold")) == 6
    assert _reason(SolverFailed("ipm stopped with status MaxIter", status="MaxIter")) == 6
    assert set(ZERO_REASONS) == set(range(7))


def test_the_statics_raise_sites_carry_their_cause():
    """The hold solver and the statics SOCP raise with every cause code the study reads (a check of their source;
    test_fast_statics_path_gives_the_reference_numbers meets real raises: its 0 N sizes get codes 2-3, never 6)."""
    import inspect

    from graspopt.mechanics.stu import hold
    from graspopt.planning.stu import socp

    src = inspect.getsource(hold) + inspect.getsource(socp)
    for cause in ("no_hold_state", "unsettled", "slack_wrap", "no_grasp_state"):
        assert f'cause="{cause}"' in src, cause


def _plan_case(tmp_path, p: dict, i: int, radius: float, mu: float) -> float:
    """graspopt.plan's resistible force [N] for design ``i`` of ``p`` (SI arrays) on a cylinder of ``radius`` [m] at
    the study's 40 kPa without gravity (point cups where the object is narrower than a cup, as the study); 0 N where
    the planner refuses the object."""
    import graspopt
    from graspopt.errors import Infeasible

    mm = ("s", "length", "l_end", "root_bend_length", "cup_radius", "cup_pitch")
    hand = "".join(f"{k}_mm = {float(p[k][i]) * 1e3!r}\n" for k in mm)
    hand += f"theta_rad = {float(p['theta'][i])!r}\ncup_sets = {int(p['cup_sets'][i])}\n"
    f = tmp_path / f"d{i}_{radius:.6f}.toml"
    f.write_text(
        f'[gripper]\nkind = "stu-hand"\n{hand}'
        f'[object]\nkind = "cylinder"\nradius_mm = {radius * 1e3!r}\nmass_g = 0\nfriction = {mu!r}\n'
        '[task]\nkind = "half-enveloping"\nrequired_force_n = 0.001\nsafety_factor = 1\nvacuum_kpa = 40\n'
        "lip_shear = false\nskin_friction = false\n"
        "gravity = false\n" + ('cup_model = "point"\n' if radius < float(p["cup_radius"][i]) else "")
    )
    try:
        return float(graspopt.plan(graspopt.load_problem(f)).values["resistible_force_n"])
    except Infeasible:
        return 0.0


@pytest.mark.slow
def test_the_study_is_the_planner_on_sampled_designs(tmp_path):
    """12 feasible grid points of the default study, every size: the study's holding equals graspopt.plan's
    resistible force on that cylinder (1e-6 relative; 0 N exactly where the planner refuses the object)."""
    from graspopt.bench.design_statics import _points
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.wrap import bohe_skin_r_max

    ev, p, d = _points(12, 5)
    cases = StaticsHolding(ev.settings, ev.mus).cases(p, d)[:, 0, :]
    mu = min(ev.mus)
    for i in range(cases.shape[1]):
        spec = STUHandSpec(**{k: int(v[i]) if k == "cup_sets" else float(v[i]) for k, v in p.items()})
        radii = (
            bohe_skin_r_max(spec) * (1 - 1e-6),
            float(d.r_min_bohe[i]) * (1 + 1e-6),
            float(d.r_sohe[i]) * (1 + 1e-4),
        )
        for k, r in enumerate(radii):
            want = _plan_case(tmp_path, p, i, r, mu)
            assert cases[k, i] == pytest.approx(want, rel=1e-6, abs=1e-9), (i, k, cases[k, i], want)


def test_a_design_that_holds_nothing_is_on_no_front():
    """Three feasible designs: the largest size ratio holds 0 N, so the front is the other two (brute force)."""
    from graspopt.design.store import Table
    from graspopt.design.study import parse_study

    study = parse_study(
        {
            "kind": "stu-geometry",
            "parameters": {"theta_rad": [1.9, 2.0, 2.1]},
            "settings": {"method": "paper", "optimise": False},
            "objects": [{"mu": 0.4}],
        }
    )
    ev = study.evaluator()
    outs = {o.key: np.full(3, 0.0) for o in ev.outputs}
    outs |= {"size_ratio": np.array([30.0, 40.0, 50.0]), "holding_force_n": np.array([2.0, 1.0, 0.0])}
    outs["feasible"] = np.ones(3)
    params = {a.key: np.full(3, a.lo) for a in study.axes}
    table = Table(np.arange(3), np.array(["ok"] * 3), [""] * 3, {**params, **outs}, tuple(params), tuple(outs))
    front = ev.summarize(table, study)["front"]
    assert [f["point"] for f in front] == [0, 1]
