"""The FE check of the bent sheet's tip–edge contact (issue 24, point 1).

The engine values are the FE kernel's (graspopt.validation.fe.sheet_contact, plane-strain NGSolve; shipped in
graspopt/validation/fe/data/sheet_edge.json, ``make slow`` recomputes one soft case from scratch); the model values
are today's planner model. The default suite reads the table, it never reruns the FE.

The planner's envelopment law γ = c √(d / r) takes each soft tip's c from its 5 mm FE case only
(:func:`graspopt.validation.fe.sheet.fit_envelopment`); the 15 and 25 mm cases are the check.
"""

from __future__ import annotations

import json
import math

import pytest

from graspopt.mechanics.sheet.tips import ENVELOPMENT_C
from graspopt.validation.fe.sheet import (
    CASE_STROKES,
    CASE_TIPS,
    FIT_STROKE,
    TABLE,
    TOLERANCE,
    fit_envelopment,
    shipped_cases,
)
from tests._cli import run_cli


@pytest.fixture(scope="module")
def cases():
    return shipped_cases()


@pytest.fixture(scope="module")
def table():
    return json.loads(TABLE.read_text())


def test_every_case_is_reported(cases):
    names = {(c["tip"], c["stroke_mm"]) for c in cases}
    assert {(t, s * 1e3) for t in CASE_TIPS for s in CASE_STROKES} <= names


SILICONE_STALL = (
    "finding (issue 24 point 1): the silicone disc's FE drags stall (Newton, at every step cut) before the edge "
    "slides, with the edge bearing on its dent's wall and V/N still rising: 5 mm at V/N 0.740 (contact normal "
    "-16.2 deg), 15 mm at 0.688 (-17.9 deg), 25 mm at 0.427 (-11.5 deg, a bound below mu); the elastica at those ratios puts the FE's "
    "resistible force at >= 0.509 N and >= 0.823 N, the planner's plain cone (c = 0) at 0.427 and 0.690 N: at "
    "least 16 % below, no FE limit to fit c on. Numerics studies at 5 mm (not the table's): a friction-regularisation "
    "continuation leaves 0.739 (25 mm: 0.544, still sticking); penalty 200 E stalls at 0.803, 500 E at 0.7735, "
    "1000 E at 0.7721, friction smoothing /2 at 0.752: no run reaches gross sliding. Why (recorded min det F and "
    "principal stretch): the silicone ahead of the still-sticking edge is crushed along its surface (smallest "
    "stretch 0.52 -> 0.09, det F -> 0.12 at P3; an inverted element at P2 h 0.04) and folds; refinement, P3, "
    "penalty smoothing, an edge blend and damping leave the 5 mm stall at 1.27-1.33 mm of drag (V/N 0.726-0.749); P3 + edge blend + penalty 200 E gets to the "
    "onset of gross sliding (89 % of N' sliding) and stalls there at V/N 0.7852, 2.6 % below its cone (-12.3 deg): "
    "FE 0.521-0.526 N against the planner's 0.427 N at 5 mm (-18 %), not in the shipped table (fe_sliding false). "
    "The fully sliding state (a second method, drag_mode slide) converges at 0.2 mm deep but not at the limit "
    "states' 1.07-2.14 mm (tests/test_fe_sheet_silicone.py)"
)


def test_the_table_has_a_row_for_every_case(table):
    have = {(r["tip"], r["stroke_mm"]) for r in table["cases"]}
    assert all((t, s * 1e3) in have for t in CASE_TIPS for s in CASE_STROKES)


@pytest.mark.parametrize(
    "tip",
    [pytest.param("elastic", marks=pytest.mark.xfail(strict=True, reason=SILICONE_STALL)), "rigid", "fluid 3 kPa"],
)
def test_every_fe_run_reached_its_sliding_limit(table, tip):
    """Each run passed the peak of V'/N' (the stick failed) within its drag: the ratio is the limit, not a bound."""
    rows = [r for r in table["cases"] if r["tip"] == tip]
    assert len(rows) == len(CASE_STROKES)
    for row in rows:
        assert row["fe_sliding"], (row["tip"], row["stroke_mm"])


def test_rigid_tip_slides_at_the_coulomb_limit(table):
    """A rigid (ABS) tip: the edge slides when V/N reaches μ (Coulomb on a rigid body, a closed form), within 2 %."""
    for row in table["cases"]:
        if row["tip"] == "rigid":
            assert row["fe_ratio"] == pytest.approx(table["mu"], rel=0.02), row["stroke_mm"]


def test_fe_sliding_limit_is_the_cone_about_the_mean_contact_normal(table):
    """The model's form, in the FE's own record: at sliding V/N = tan(atan μ − β) with β the traction-weighted mean
    contact normal's tilt towards the load, within 0.3° (the Coulomb cone about the tilted normal)."""
    for row in [r for r in table["cases"] if r["fe_sliding"]]:
        gamma = math.degrees(math.atan(row["fe_ratio"]) - math.atan(table["mu"]))
        assert gamma == pytest.approx(-row["fe_tilt_deg"], abs=0.3), (row["tip"], row["stroke_mm"])


def test_soft_tips_tilt_against_the_load(table):
    """The FE's sign: the soft tips' contact normal tilts against the load at sliding (by more than 1°), so their
    edges slide above μ (a migration around the rounded tip would tilt it towards the load)."""
    for row in table["cases"]:
        if row["tip"] != "rigid":
            assert row["fe_tilt_deg"] < -1.0, (row["tip"], row["stroke_mm"])
            if row["fe_sliding"]:
                assert row["fe_ratio"] > table["mu"], (row["tip"], row["stroke_mm"])


def test_planner_envelopment_constants_are_the_fe_fit(table):
    """ENVELOPMENT_C is what the 5 mm FE cases give (to 0.5 %): the constant is traceable to the FE table. The
    silicone runs measured no sliding limit: the elastic tip keeps the grasp-axis cone (c = 0), a choice."""
    fit = fit_envelopment(table["cases"])
    assert ENVELOPMENT_C["fluid"] == pytest.approx(fit["fluid"], rel=5e-3)
    assert "elastic" not in fit and ENVELOPMENT_C["elastic"] == 0.0


def test_elastic_model_is_below_the_fe_lower_bound(cases):
    """Where the silicone run stalled in stick past V/N = μ, the FE's resistible force is at least the elastica's
    at the V/N it reached; the planner's elastic tip (plain cone) stays below that bound (5 and 15 mm)."""
    stalled = [
        c for c in cases if c["tip"] == "elastic" and c.get("engine_lower_bound") is not None and c["fe_ratio"] > 0.5
    ]
    assert stalled
    for c in stalled:
        assert c["model_value"] < c["engine_lower_bound"], c


def test_rigid_model_within_ten_percent_of_the_fe(cases):
    """The planner's resistible force within 10 % of the FE contact's (the elastica at the FE's sliding limit)."""
    done = [c for c in cases if c["engine_value"] is not None and c["tip"] == "rigid"]
    assert len(done) == len(CASE_STROKES)
    for c in done:
        assert abs(c["model_value"] - c["engine_value"]) <= TOLERANCE * c["engine_value"], c


@pytest.mark.parametrize(
    "tip", [pytest.param("elastic", marks=pytest.mark.xfail(strict=True, reason=SILICONE_STALL)), "fluid 3 kPa"]
)
@pytest.mark.parametrize("stroke_mm", [s * 1e3 for s in CASE_STROKES])
def test_soft_model_within_ten_percent_of_the_fe(cases, tip, stroke_mm):
    """The fit case (5 mm) and the held-out ones (15, 25 mm): the planner within 10 % of the FE."""
    (c,) = [c for c in cases if c["tip"] == tip and c["stroke_mm"] == stroke_mm]
    assert c["role"] == ("fit" if stroke_mm == FIT_STROKE * 1e3 else "held out")
    assert c["engine_value"] is not None
    assert abs(c["model_value"] - c["engine_value"]) <= TOLERANCE * c["engine_value"], c


def test_validate_cli_fe_json():
    code, out, err = run_cli(["validate", "problems/pet_sheet.toml", "--engine", "fe", "--json"])
    data = json.loads(out)
    assert data["engine"] == "fe" and isinstance(data["ok"], bool)
    assert code == (0 if data["ok"] else 1)
    # a case without an FE value is reported and never counted as agreeing
    assert data["ok"] == all(c["engine_value"] is not None and c["ok"] for c in data["cases"])
    names = {c["name"] for c in data["cases"]}
    assert {"rigid 5 mm", "elastic 15 mm", "fluid 3 kPa 25 mm"} <= names
    for c in data["cases"]:
        assert {"name", "model_value", "engine_value"} <= set(c)
        assert math.isfinite(c["model_value"])
        assert c["engine_value"] is None or math.isfinite(c["engine_value"])


def test_validate_fe_refuses_a_non_sheet_problem():
    code, out, err = run_cli(["validate", "problems/stu_melon.toml", "--engine", "fe"])
    assert code == 2 and "sheet-grasp" in err and "Traceback" not in err


@pytest.mark.slow
def test_a_soft_fe_case_recomputed_from_scratch_matches_the_table(table):
    """``make slow``: the fluid 3 kPa tip at 15 mm (a held-out case, ~2 CPU-min) run again from scratch, mesh and
    all: its sliding limit V'/N' within 1 % and its tilt at sliding within 0.3° of the shipped table (the same
    kernel; the margin covers BLAS/thread round-off through a path-dependent friction history)."""
    pytest.importorskip("ngsolve")
    from graspopt.validation.fe.sheet import run_case

    (row,) = [r for r in table["cases"] if r["tip"] == "fluid 3 kPa" and r["stroke_mm"] == 15.0]
    new = run_case(row["tip"], row["stroke_mm"] * 1e-3, h_contact=row["h_contact_mm"])
    assert new["kernel"] == row["kernel"]
    assert new["fe_sliding"]
    assert new["fe_ratio"] == pytest.approx(row["fe_ratio"], rel=0.01)
    assert new["fe_tilt_deg"] == pytest.approx(row["fe_tilt_deg"], abs=0.3)
