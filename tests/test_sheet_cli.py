"""``graspopt sheet`` and ``graspopt plan problems/pet_sheet.toml``: JSON fields, values and exit codes."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from graspopt.cli import main
from graspopt.mechanics.sheet.strip import deflection_eq6, elastica_from_shortening, force_ratio_eq9

ROOT = Path(__file__).resolve().parents[1]
ARGS = ["sheet", "--length-mm", "100", "--width-mm", "70", "--thickness-mm", "0.41", "--youngs-gpa", "3"]


def test_sheet_json(capsys):
    """f_cr against the paper's eq. (1) written here. The other four fields are *plumbing*: the CLI's output
    equals the functions it wraps (deflection_eq6, force_ratio_eq9, elastica_from_shortening) to 1e-12; their
    physics is checked independently in tests/test_sheet_mechanics.py (quadrature vs elliptic integrals, eq. (9)
    vs the exact elastica) and tests/test_sheet_pyelastica.py (the elastica vs a PyElastica rod, slow)."""
    assert main([*ARGS, "--delta-mm", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("f_cr_n", "deflection_mm", "force_ratio_eq9", "force_ratio_exact", "deflection_exact_mm"):
        assert key in out
    # bent-sheet paper eq. (1): f_cr = pi^2 E I / l0^2, I = w t^3 / 12 (100 x 70 x 0.41 mm, 3 GPa); 1e-9: the
    # CLI reads the sizes as decimal mm, exact up to float rounding
    f_cr = math.pi**2 * 3e9 * (0.070 * 0.41e-3**3 / 12) / 0.100**2
    assert out["f_cr_n"] == pytest.approx(f_cr, rel=1e-9)
    assert out["deflection_mm"] == pytest.approx(deflection_eq6(5e-3, 0.1) * 1e3, rel=1e-12)
    assert out["force_ratio_eq9"] == pytest.approx(force_ratio_eq9(5e-3, 0.1), rel=1e-12)
    el = elastica_from_shortening(0.05)
    assert out["force_ratio_exact"] == pytest.approx(el.load_ratio, rel=1e-12)
    assert out["deflection_exact_mm"] == pytest.approx(el.deflection_ratio * 100, rel=1e-12)


def test_sheet_text(capsys):
    assert main([*ARGS, "--delta-mm", "0"]) == 0
    text = capsys.readouterr().out
    assert "force_ratio_exact: 1" in text


@pytest.mark.parametrize(
    ("flag", "value", "match"),
    [("--delta-mm", "100", "--delta-mm"), ("--delta-mm", "-1", "--delta-mm"), ("--youngs-gpa", "0", "--youngs-gpa")],
)
def test_sheet_bad_input_exits_2(capsys, flag, value, match):
    argv = [*ARGS, "--delta-mm", "5"]
    if flag in argv:
        argv[argv.index(flag) + 1] = value
    else:
        argv += [flag, value]
    assert main(argv) == 2
    assert match in capsys.readouterr().err


def test_plan_pet_sheet_json(capsys):
    assert main(["plan", str(ROOT / "problems" / "pet_sheet.toml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "status",
        "f_cr_n",
        "stroke_mm",
        "fluid_pressure_kpa",
        "grasp_force_n",
        "deflection_mm",
        "resistible_force_n",
        "phases",
        "binding",
    ):
        assert key in out, key
    assert out["status"] == "optimal"
    assert [p["name"] for p in out["phases"]] == ["contact", "transfer", "place", "soften", "release"]
    assert all("fluid_pressure_kpa" in p and "resistible_force_n" in p for p in out["phases"])
    assert "friction_cone" in out["binding"]


def _resistible(capsys, *argv):
    assert main(["sheet", "resistible", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_sheet_resistible_fields_and_fig15_claims(capsys):
    """``graspopt sheet resistible`` over the paper's strokes: the four fields, rigid > elastic > fluid at every
    stroke, the rigid tip's force rising faster than in proportion to its grasp force and the fluid tip's slower
    (Fig. 15's statements, bars as in tests/test_sheet_fig15.py); every tested stroke is valid."""
    rows = {}
    for tip, extra in (("rigid", []), ("elastic", []), ("fluid", ["--p0-kpa", "3"])):
        rows[tip] = [_resistible(capsys, "--tip", tip, *extra, "--stroke-mm", str(s)) for s in (5, 10, 15, 20, 25)]
    for tip, rs in rows.items():
        for r in rs:
            for key in ("initial_grasp_force_n", "resistible_force_n", "end_angle_deg", "valid"):
                assert key in r, key
            assert r["valid"] is True, (tip, r)
    for i in range(5):
        assert rows["rigid"][i]["resistible_force_n"] > rows["elastic"][i]["resistible_force_n"]
        assert rows["elastic"][i]["resistible_force_n"] > rows["fluid"][i]["resistible_force_n"]
    # rigid: no envelopment, so at the limit V = mu N exactly: Q = 2 * 0.5 * N_crit. Plumbing-level consistency of
    # two CLI fields (both from the same BVP solution); the independent check of the rigid limit is the
    # fixed-load brentq root in tests/test_sheet_planner.py::test_plan_pet_sheet and the PyElastica rod in
    # tests/test_sheet_resistible_pyelastica.py (slow)
    for r in rows["rigid"]:
        assert r["resistible_force_n"] == pytest.approx(r["critical_grasp_force_n"], rel=1e-9)
        assert r["contact_tilt_deg"] == 0.0

    def elasticity(rs):
        g = np.log([r["initial_grasp_force_n"] for r in rs])
        f = np.log([r["resistible_force_n"] for r in rs])
        return np.polyfit(g, f, 1)[0]

    assert elasticity(rows["rigid"]) > 1.0 > elasticity(rows["fluid"])


def test_sheet_resistible_outside_the_regime_and_text(capsys):
    out = _resistible(capsys, "--tip", "rigid", "--stroke-mm", "40")
    assert out["valid"] is False and set(out["outside"]) >= {"stroke", "end_angle"}
    assert out["end_angle_deg"] > 60.0
    assert main(["sheet", "resistible", "--tip", "fluid", "--stroke-mm", "12"]) == 0
    assert "resistible_force_n:" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--tip", "rigid", "--p0-kpa", "3", "--stroke-mm", "10"], "--p0-kpa"),
        (["--tip", "fluid", "--stroke-mm", "-1"], "--stroke-mm"),
        (["--tip", "fluid", "--stroke-mm", "0"], "--stroke-mm"),
        (["--tip", "fluid", "--p0-kpa", "-2", "--stroke-mm", "10"], "--p0-kpa"),
        (["--tip", "fluid", "--stroke-mm", "10", "--friction", "0"], "--friction"),
        (["--tip", "fluid", "--stroke-mm", "10", "--thickness-mm", "200"], "--thickness-mm"),
    ],
)
def test_sheet_resistible_bad_input_exits_2(capsys, argv, match):
    assert main(["sheet", "resistible", *argv]) == 2
    err = capsys.readouterr().err
    assert match in err and "Traceback" not in err


def test_sheet_resistible_unknown_tip_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as e:
        main(["sheet", "resistible", "--tip", "soft", "--stroke-mm", "10"])
    assert e.value.code == 2
    assert "--tip" in capsys.readouterr().err
