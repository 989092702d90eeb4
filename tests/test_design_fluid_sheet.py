"""Fluid-fingertip and sheet studies: each point equals an independent direct call of the physics."""

from __future__ import annotations

import numpy as np
import pytest

from graspopt.design.runner import run_study
from graspopt.design.study import parse_study

FLUID = {
    "kind": "fluid-fingertip",
    "parameters": {"radius_mm": 11, "p0_kpa": [2, 5], "bulk_modulus_kpa": 13},
    "settings": {"noise_pa": 3},
    "objects": [{"material": "gelatin"}, {"material": "potato_chip"}],
}


def _direct(p0s, names, det, overshoot, law="fe-block"):
    """Per p0: the margins, early margins and forces of a direct simulation with the streaming detector ``det``
    (as the controller runs it, sample by sample)."""
    from graspopt.detection import CP, make_detector
    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.fragile.block import LAWS
    from graspopt.mechanics.fragile.classes import object_named
    from graspopt.mechanics.fragile.objects import simulate_compression

    out = []
    for p0 in p0s:
        rows = []
        for j, name in enumerate(names):
            model = LAWS[law](object_named(name), FluidFingertip(radius=0.011, p0=p0))
            c = simulate_compression(
                model, speed=2e-3, start_gap=10e-3, sample_rate=200.0, noise=3.0, quantum=1.0, seed=1000 * j
            )
            d, k = make_detector(det), None
            for i, (t, p) in enumerate(zip(c.t.tolist(), c.pressure.tolist(), strict=True)):
                if d.update(t, p) == CP:
                    k = i
                    break
            if k is None:  # no CP: the stop never comes
                rows.append((-np.inf, -np.inf, 0.0))
                continue
            x = float(c.x[k]) + overshoot
            force = float(model.resistible_force(np.array([x]), c.fracture_distance)[0])
            rows.append((c.fracture_distance - x, x - 0.8 * c.cp_distance, force))
        out.append(rows)
    return out


@pytest.mark.parametrize("law", ["fe-block", "wrap"])
def test_fluid_study_runs_the_planners_system_detector_against_a_direct_simulation(tmp_path, law):
    """The study's object model is the planner's (the FE-built block law by default, the wrap law as a named
    option: issue 26 point 5) and its detector is the planner's: :func:`system_detector` of a fragile problem file (the fluid
    gripper's defaults), streamed sample by sample; the stop overshoots by the planner's sensor delay plus one
    sample period; safe = before fracture and not before 0.8 x CP (the planner's at-risk rule). Same CP to 1e-9 m
    (the study runs the blocked form)."""
    import graspopt
    from graspopt.planning.planners.fragile import SENSOR_DELAY, system_detector

    det = system_detector(graspopt.load_problem("problems/gelatin.toml"))
    assert det.method == "slope"  # the gripper's default: the study follows it, not the paper's drmse
    st = parse_study(
        {**FLUID, "settings": {**FLUID["settings"], **({} if law == "fe-block" else {"contact_law": law})}}
    )
    r = run_study(st, tmp_path / "o", executor="serial", plots=True)
    t = r.table
    assert r.n_failed == 0 and len(t) == 2
    assert r.summary["contact_law"] == law
    rows = _direct((2e3, 5e3), ("gelatin", "potato_chip"), det, 2e-3 * (SENSOR_DELAY + 1 / 200.0), law)
    for i, per in enumerate(rows):
        margins, early, forces = zip(*per, strict=True)
        for key, v in (("margin_min_mm", min(margins)), ("early_margin_min_mm", min(early))):
            if np.isfinite(v):
                assert t[key][i] == pytest.approx(v * 1e3, abs=1e-6)
            else:  # an object without a CP: NaN
                assert np.isnan(t[key][i])
        assert t["force_min_n"][i] == pytest.approx(min(forces), rel=1e-9)
        assert t["n_safe"][i] == sum(m > 0 and e > 0 for m, e in zip(margins, early, strict=True))
    assert r.summary["detector"] == "slope"
    print("fluid study, slope detector:", t["n_safe"].tolist(), t["margin_min_mm"].tolist())
    assert {p.name for p in r.plots} == {"fluid_force_map.png", "fluid_margin_map.png"}


def test_fluid_study_detector_key_is_the_grippers(tmp_path):
    """``detector = "drmse"`` with the gripper's ``cp_threshold_kpa``: the paper's test (DetectorConfig's own
    drmse defaults: 7 Pa, beta 5), checked against the streaming SPCPDetector."""
    from graspopt.detection import DetectorConfig
    from graspopt.planning.planners.fragile import SENSOR_DELAY

    d = {**FLUID, "parameters": {**FLUID["parameters"], "p0_kpa": 2}, "settings": {"noise_pa": 3, "detector": "drmse"}}
    r = run_study(parse_study(d), tmp_path / "o", executor="serial", plots=False)
    (per,) = _direct((2e3,), ("gelatin", "potato_chip"), DetectorConfig(method="drmse"), 2e-3 * (SENSOR_DELAY + 0.005))
    assert r.table["margin_min_mm"][0] == pytest.approx(min(m for m, _, _ in per) * 1e3, abs=1e-6)
    assert r.summary["detector"] == "drmse"


SHEET = {
    "kind": "sheet-stiffness",
    "parameters": {"thickness_mm": [0.41], "length_mm": [100], "tip_stiffness_n_per_mm": [0.2, 0.4, 3.2]},
    "settings": {"stroke_factor": 1.5},
}


def test_sheet_study_against_resistible_force_and_the_valid_regime(tmp_path):
    """Each point equals a direct call (*plumbing*: the study wraps resistible_force and buckling_stroke, compared
    at 1e-12; their physics is checked independently in tests/test_sheet_resistible_pyelastica.py, slow, and
    tests/test_sheet_fig15.py); ``valid`` is the regime check redone here from the point's stroke, end
    rotation and strain; f_cr against the paper's eq. (1). The strokes differ per tip (1.5 x each tip's own buckling stroke), so the points are no
    Fig. 15 comparison (that is at one stroke: the fixed-stroke test below)."""
    import math

    from graspopt.mechanics.sheet.grasp import ElasticFingertip, buckling_stroke, resistible_force
    from graspopt.mechanics.sheet.strip import SheetProperties

    st = parse_study(SHEET)
    r = run_study(st, tmp_path / "o", executor="serial", plots=True)
    t = r.table
    assert r.n_failed == 0
    sheet = SheetProperties(0.1, 0.07, 0.41e-3, 3e9)
    for i, k in enumerate((200.0, 400.0, 3200.0)):
        tip = ElasticFingertip(k)
        s = 1.5 * buckling_stroke(sheet, tip)
        r = resistible_force(sheet, tip, s)
        assert t["resistible_force_n"][i] == pytest.approx(r.force, rel=1e-12)
        inside = 5e-3 <= s <= 25e-3 and abs(r.state.end_angle) <= math.radians(60) and r.strain <= 0.01
        assert t["valid"][i] == float(inside)
    assert t["f_cr_n"][0] == pytest.approx(1.19, abs=0.01)  # bent-sheet paper, eq. (1)
    assert (tmp_path / "o" / "sheet_force_map.png").exists()


def test_demo_step_runs_and_meets_its_expectation(tmp_path):
    from graspopt.demo import study as demo

    res = demo.run(tmp_path)
    assert res.ok, res.lines
    assert res.data["max_rel_diff"] <= 1e-12
    assert res.data["optimised"]["outputs"]["size_ratio"] > res.data["best"]["outputs"]["size_ratio"]


def test_sheet_study_with_the_fluid_fingertip(tmp_path):
    """*Plumbing*: the study's buckling stroke and resistible force equal the functions it wraps (1e-12). The
    independent checks: the 3 kPa buckling stroke against the paper's ~15 mm (below; Sec. IV, to its 5 mm stroke
    spacing), the resistible force against PyElastica in tests/test_sheet_resistible_pyelastica.py (slow)."""
    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.sheet.grasp import FluidSheetFingertip, buckling_stroke, resistible_force
    from graspopt.mechanics.sheet.strip import SheetProperties

    d = {"kind": "sheet-stiffness", "parameters": {"fluid_p0_kpa": [3, 6]}, "settings": {"fingertip": "fluid"}}
    r = run_study(parse_study(d), tmp_path / "o", executor="serial", plots=False)
    sheet = SheetProperties(0.1, 0.07, 0.41e-3, 3e9)
    for i, p0 in enumerate((3e3, 6e3)):
        tip = FluidSheetFingertip(FluidFingertip(p0=p0), thickness=0.41e-3)
        b = buckling_stroke(sheet, tip)
        assert r.table["buckling_stroke_mm"][i] == pytest.approx(b * 1e3, rel=1e-12)
        # ~15 mm of stroke to buckle with a 3 kPa fluid fingertip (bent-sheet paper, Sec. IV)
        assert r.table["resistible_force_n"][i] == pytest.approx(resistible_force(sheet, tip, 1.5 * b).force, rel=1e-12)
    assert r.table["buckling_stroke_mm"][0] == pytest.approx(15.0, abs=1.0)


def test_sheet_study_at_a_fixed_stroke_stiffer_tips_resist_more(tmp_path):
    """Fig. 15's direction (bent-sheet paper): at the same 20 mm stroke, inside the valid regime, the resistible
    force rises monotonically with the fingertip stiffness (strictly, by more than 1e-6 N per step)."""
    from pathlib import Path

    from graspopt.design.study import load_study

    path = Path(__file__).resolve().parents[1] / "problems" / "studies" / "sheet_stiffness_fixed_stroke.toml"
    r = run_study(load_study(path), tmp_path / "o", executor="serial", plots=False)
    t = r.table
    assert r.n_failed == 0
    order = np.argsort(t["tip_stiffness_n_per_mm"])
    q = np.asarray(t["resistible_force_n"])[order]
    assert np.all(np.diff(q) > 1e-6), q
    assert q[-1] > 1.5 * q[0]
    assert np.all(np.asarray(t["valid"]) == 1.0)
