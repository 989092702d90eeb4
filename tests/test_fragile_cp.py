"""The physical change point of the block law as an object property (issue 22, point 1; brief fragile5).

Expected values come from the NGSolve FE table (``validation/fe/data/cases.json``: its hard knees and its
curves) and from a second implementation of the soft knee (:func:`graspopt.validation.fe.fit.soft_knee`, the
soft-min the law's constants were fitted with), never from the plant's own output.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.block import BlockPlantModel, cp_of, most_linear_of, soft_knee_of
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS
from graspopt.mechanics.fragile.ranges import FOOD_CLASSES
from graspopt.validation.fe.cases import table_curves
from graspopt.validation.fe.fit import soft_knee
from graspopt.validation.fe.report import lumped_model


def _fe_table():
    from graspopt.validation.fe.cases import load_table

    return load_table()["cases"]


def test_soft_knee_is_the_fits_soft_knee():
    """Second implementation: the plant's soft knee equals validation.fe.fit.soft_knee (a direct solve per
    candidate) on every FE curve, at the same candidate grid."""
    for name, (_, curve) in table_curves().items():
        ok = curve.valid
        s, p = curve.strokes[ok], curve.pressure[ok]
        assert soft_knee_of(s, p, n_grid=200) == pytest.approx(soft_knee(s, p, n_grid=200), abs=1e-9), name


def test_soft_knee_is_the_fe_knee_where_the_fe_has_one():
    """On the FE curves that have a knee (18 of 20), the soft knee of the FE curve is the FE table's hard knee
    within 1 % (measured at most 0.7 %): the definition is the FE's, made continuous."""
    n, table = 0, _fe_table()
    for name, (_, curve) in table_curves().items():
        knee = table[name]["cp_knee_m"]
        if knee is None or not math.isfinite(knee):
            continue
        ok = curve.valid  # converged, before the block reaches the holder
        assert soft_knee_of(curve.strokes[ok], curve.pressure[ok]) == pytest.approx(knee, rel=0.01), name
        n += 1
    assert n >= 18


def _cp(s, p):
    return cp_of(soft_knee_of(s, p), *most_linear_of(s, p))


def test_cp_definition_is_the_fe_knee_where_the_fe_has_one():
    """The physical CP's definition (soft knee moved to the most nearly linear point by the valley's depth) on
    the FE curves with a knee: within 10 % of the FE table's hard knee on all 19 (measured -5.5 % to +0.3 %:
    E100 25 x 25 mm 8.31 against 8.79 mm, E5 30 x 30 mm 15.54 against 16.33 mm; the 19th is the stiff chip face
    E100_14x10, whose knee moves with the window's end: 5.85 / 6.21 / 7.42 mm to 7.5 / 8.0 / 9.5 mm)."""
    n, table = 0, _fe_table()
    for name, (_, curve) in table_curves().items():
        knee = table[name]["cp_knee_m"]
        if knee is None or not math.isfinite(knee):
            continue
        ok = curve.valid
        assert _cp(curve.strokes[ok], curve.pressure[ok]) == pytest.approx(knee, rel=0.10), name
        n += 1
    assert n == 19


def test_lumped_cp_follows_the_fe_cp():
    """The physical CP's definition on the lumped law against the same definition on the FE curve, over the FE
    curve's strokes: at least 13 of the 20 cases within 10 % (measured 13, 17 within 12 %). The misses are the
    law's, not the definition's: 30 x 30 mm at 5 and 15 kPa 26 % early, the 20 x 20 mm block at 15 kPa 47 %
    early (6.7 against 12.5 mm: the law's curvature has a deeper valley), three large faces 10-12 % late. On
    the 50 kPa 20 x 20 mm block, which has no FE hard knee, both give the most nearly linear point within 3 %
    (FE 7.46 mm, the FE report's ``flattest`` 7.50 mm)."""
    within = 0
    for name, (case, curve) in table_curves().items():
        ok = curve.valid
        s, p = curve.strokes[ok], curve.pressure[ok]
        fe = _cp(s, p)
        lu = _cp(s, lumped_model(case).intact_state(s).pressure)
        within += abs(lu / fe - 1.0) <= 0.10
        if name == "E50_20x20":
            assert lu == pytest.approx(fe, rel=0.03)
            assert fe == pytest.approx(_fe_table()[name]["cp_flattest_m"], rel=0.02)
    assert within >= 13


FOODS = ("gelatin", "soft_tofu", "sushi", "origami", "potato_chip")


def _centre(food):
    lo, hi = FOOD_CLASSES[food]["youngs_modulus_kpa"]
    return replace(PAPER_OBJECTS[food], youngs_modulus=math.sqrt(lo * hi) * 1e3)


@pytest.mark.parametrize("food", FOODS)
def test_physical_cp_is_continuous_in_size(food):
    """Goal 1: the CP is a continuous function of the face and the length. At each food class's centre modulus
    (geometric mean of its range), over face widths 10-60 mm (height in the food's aspect) and lengths 15-80 mm
    in 1 mm steps, the CP moves by at most 1.5 mm per 1 mm (measured at most 0.68 mm per 0.5 mm: tofu at a 14.5
    mm face; 0.57 mm per 1.4 % of modulus). The earlier definition (hard knee on a fixed 0.5 mm grid, else
    the most nearly linear point, else the window's end) jumped by 4-9.5 mm within 0.5 mm of face width or
    length (sushi 45 mm long: 9.0 mm at a 13 mm face; origami 14.5 mm at a 58.5 mm length)."""
    o, ft = _centre(food), FluidFingertip()
    ws = np.arange(10.0, 61.0, 1.0)
    cw = [
        BlockPlantModel(replace(o, width=w * 1e-3, height=w * 1e-3 * o.height / o.width), ft).physical_cp() for w in ws
    ]
    ls = np.arange(15.0, 81.0, 1.0)
    cl = [BlockPlantModel(replace(o, length=v * 1e-3), ft).physical_cp() for v in ls]
    assert np.max(np.abs(np.diff(cw))) <= 1.5e-3
    assert np.max(np.abs(np.diff(cl))) <= 1.5e-3


def test_physical_cp_window_scales_with_the_length():
    """The window is 44 strokes evenly spaced to min(22 mm, 3/4 of the half-length) (closed form)."""
    ft = FluidFingertip()
    for length, end in ((0.02, 7.5e-3), (0.045, 16.875e-3), (0.08, 22e-3)):
        s = BlockPlantModel(replace(PAPER_OBJECTS["sushi"], length=length), ft).cp_strokes()
        assert s.size == 44
        assert s[-1] == pytest.approx(end, rel=1e-12)
        assert np.allclose(np.diff(s), end / 44, rtol=1e-9)


def test_soft_knee_rows_equal_the_scalar_soft_knee():
    """The planner's vectorised soft knee against the scalar one on block-law curves of several modulus and p0,
    and the rows' CP against BlockPlantModel.physical_cp."""
    from graspopt.planning.fragile.block_eval import soft_knee_rows

    o = PAPER_OBJECTS["soft_tofu"]
    s = BlockPlantModel(o, FluidFingertip()).cp_strokes()
    ps = np.array(
        [
            BlockPlantModel(replace(o, youngs_modulus=e), FluidFingertip().with_pressure(p0)).intact_state(s).pressure
            for e in (5e3, 14e3, 40e3)
            for p0 in (1e3, 3e3, 6e3)
        ]
    )
    rows = soft_knee_rows(s, ps)
    cps = cp_of(rows, *most_linear_of(s, ps))
    for r in range(ps.shape[0]):
        assert rows[r] == pytest.approx(soft_knee_of(s, ps[r]), abs=1e-9)
        assert cps[r] == pytest.approx(_cp(s, ps[r]), abs=1e-9)
    assert json.dumps([float(v) for v in cps])  # finite


def _in_window_share(food, cfg, n=6):
    """Share of ``n`` draws of ``food`` (p0 3 kPa, the detector fed the intact block-law curve through
    detection.compare's sensor log) whose stop falls in [0.8 x CP, fracture)."""
    from graspopt.detection.compare import compare
    from graspopt.mechanics.fragile.classes import sample_draws

    curves, xf = {}, {}
    for i, o in enumerate(sample_draws(PAPER_OBJECTS[food], n, seed=0, class_name=food)):
        m = BlockPlantModel(o, FluidFingertip().with_pressure(3e3))
        cp = m.physical_cp()
        s = np.linspace(2e-4, 0.75 * 0.5 * o.length, 300)
        curves[str(i)], xf[str(i)] = (s, m.intact_state(s).pressure, cp), m.fracture_distance() / cp
    r = np.asarray(compare(curves, (cfg.method,), seeds=(0,), config=cfg)[cfg.method]["ratios"], dtype=float)
    fr = np.array([xf[k] for k in curves])
    return float(np.mean(np.isfinite(r) & (r >= 0.8) & (r < fr)))


@pytest.mark.xfail(
    strict=True,
    reason="measured: the slope test's linearity tolerance trades the chip against gelatin (12 draws x 2 p0: "
    "slope_tol 0.06 gelatin 20/24, origami 0/24, chip 0/24; 0.15: 8, 22, 15; 0.25: 2, 0, 24); pelt_tol and "
    "bocpd_tol trade the same way (docs/models/fluid-fingertip.md)",
)
def test_one_slope_tolerance_puts_every_food_between_cp_and_fracture():
    """Goal: a system-wide slope tolerance that stops >= 80 % of gelatin, origami and chip draws in
    [0.8 x CP, fracture) on the block law."""
    from graspopt.detection import DetectorConfig

    best = 0.0
    for tol in (0.06, 0.15, 0.25):
        cfg = DetectorConfig(method="slope", slope_tol=tol)
        best = max(best, min(_in_window_share(f, cfg) for f in ("gelatin", "origami", "potato_chip")))
    assert best >= 0.8


def test_hard_knee_rows_equal_the_scalar_knee_on_fe_curves():
    """block_eval.knee_rows (shared normal equations) against block.knee_of (a solve per candidate) on every FE
    curve's valid strokes, one row at a time (NaN where both have no knee)."""
    from graspopt.mechanics.fragile.block import knee_of
    from graspopt.planning.fragile.block_eval import knee_rows

    for name, (_, curve) in table_curves().items():
        ok = curve.valid
        s, p = curve.strokes[ok], curve.pressure[ok]
        a, b = knee_rows(s, p[None, :])[0], knee_of(s, p)
        assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, abs=1e-9), name
