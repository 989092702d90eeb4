"""The change-point tests side by side (issue 22, point 4): dRMSE (paper 1), windowed slope ratio, CUSUM on the
linear section's residual, windowed online PELT and BOCPD, on the same logs.

References are independent of the detectors: a closed-form quadratic-then-linear curve (its knee is known),
and the FE reference's curves with the CP by the FE branch's own definition (graspopt/detection/data/
fe_curves.json, written from graspopt.validation.fe; nothing in it comes from this package).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from graspopt.detection import CP, SP, DetectorConfig, OnlineCPDetector, make_detector
from graspopt.detection.compare import compare, fe_curves, sensor_log, stop_stroke
from graspopt.errors import InvalidInput

ONLINE = ("slope", "cusum", "pelt", "bocpd")


def _knee_curve(knee: float, scale: float, s_end: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """``p = p0 + scale (s^2 for s <= knee, then its tangent)``: C1, the CP at ``knee`` exactly."""
    s = np.linspace(2.5e-4, s_end, 80)
    rise = np.where(s <= knee, s * s, 2 * knee * s - knee * knee)
    return s, 3000.0 + scale * rise


@pytest.mark.parametrize("method", ("slope", "cusum"))
def test_stop_just_after_a_known_knee(method):
    # closed form: the knee at 8 mm; the slope tests see two 1 mm windows, so the stop comes 1-2 mm late at most
    s, p = _knee_curve(8e-3, 2e7)
    stops = [stop_stroke(DetectorConfig(method=method), *sensor_log(s, p, seed=k)) for k in range(3)]
    assert all(8e-3 <= x <= 8e-3 * 1.30 for x in stops), stops


@pytest.mark.parametrize(("method", "scale"), [("slope", 1.0), ("cusum", 1.0), ("pelt", 10.0), ("bocpd", 10.0)])
def test_one_setting_for_every_stiffness(method, scale):
    # the same curve shape with a 10-100 x larger pressure rise (a stiff object against a soft one): a
    # scale-free test stops at the same stroke (within 0.5 mm), where dRMSE's Pa threshold does not. The slope
    # tests hold from a 2.6 kPa rise over 20 mm; PELT and BOCPD only from ~26 kPa (below that their noise-floor
    # terms rule and they stop early: measured 3.0 and 2.1 mm for the 8 mm knee)
    s, p = _knee_curve(8e-3, 1e7 * scale)
    soft = stop_stroke(DetectorConfig(method=method), *sensor_log(s, p, seed=1))
    k = 100.0 / scale
    stiff = stop_stroke(DetectorConfig(method=method), *sensor_log(s, 3000.0 + k * (p - 3000.0), seed=1))
    assert math.isfinite(soft) and math.isfinite(stiff)
    assert abs(stiff - soft) <= 0.5e-3, (soft, stiff)


def test_drmse_threshold_depends_on_the_scale():
    # the paper's 7 Pa on the same two curves: the stiff one stops much earlier (the finding behind point 3)
    s, p = _knee_curve(8e-3, 1e7)
    soft = stop_stroke(DetectorConfig(), *sensor_log(s, p, seed=1))
    stiff = stop_stroke(DetectorConfig(), *sensor_log(s, 3000.0 + 100.0 * (p - 3000.0), seed=1))
    assert stiff < 0.6 * soft


def test_streaming_interface_matches_the_paper_detector():
    s, p = _knee_curve(8e-3, 2e7)
    t, x, meas = sensor_log(s, p, seed=0)
    paper = make_detector(DetectorConfig())
    ours = make_detector(DetectorConfig(method="slope"))
    assert isinstance(ours, OnlineCPDetector)
    ev_paper = [paper.update(a, b) for a, b in zip(t, meas, strict=True)]
    ev_ours = [ours.update(a, b) for a, b in zip(t, meas, strict=True)]
    # the same start point (eq. (3), the same baseline), one CP each
    assert ev_paper.index(SP) == ev_ours.index(SP)
    assert ev_ours.count(CP) == 1 and ours.cp_found and ours.cp_time > ours.sp_time
    assert ours.baseline_std == pytest.approx(paper.baseline_std, rel=1e-9)


def test_bad_method_is_one_clear_line():
    with pytest.raises(InvalidInput, match="method"):
        DetectorConfig(method="magic")
    with pytest.raises(InvalidInput, match="method"):
        OnlineCPDetector(DetectorConfig())


def test_side_by_side_on_the_fe_reference():
    """The FE branch's curves with the FE default membrane (2 MPa, 0.5 mm), CP = its ``knee``: the slope test
    meets the median and 95th-percentile goals (measured 0.97 / 1.28 over 11 curves x 3 seeds; CUSUM 0.96 /
    1.30) and dRMSE at 7 Pa stops far too early on stiff blocks (0.19-0.24 x at E >= 50 kPa) and misses soft
    ones."""
    curves = {k: v for k, v in fe_curves("knee").items() if not k.startswith("K-matched")}
    assert len(curves) >= 8
    r = compare(curves, ("drmse", "slope", "cusum"), seeds=(0, 1, 2))
    assert r["slope"]["median"] <= 1.15 and r["slope"]["p95"] <= 1.30
    assert r["cusum"]["median"] <= 1.15
    assert r["drmse"]["median"] < 0.6
    stiff = [v for k, v in r["drmse"]["per_curve"].items() if k.startswith(("E150", "E300", "E50_"))]
    assert max(stiff) < 0.3


@pytest.mark.slow
def test_side_by_side_all_methods_all_curves():
    """Every method on every FE curve (both membranes): recorded, and the finding that no method meets the goal
    on the K-matched membrane's S-shaped curves (E150: slope test 1.7 x its knee)."""
    r = compare({k: v for k, v in fe_curves("knee").items()}, seeds=(0, 1, 2, 3, 4))
    assert set(r) == {"drmse", *ONLINE}
    assert all(v["missed"] < len(v["ratios"]) for v in r.values())


@pytest.mark.parametrize("method", ("slope", "cusum"))
def test_controller_runs_the_online_test(method):
    """The fragile controller with ``detector.method``: SP, CP, done, on the simulated gripper, the stop after
    0.8 x and before 1.3 x the plant's physical CP (the lumped model's ground truth), intact."""
    from graspopt.execution.controllers.fragile import FragileGrasp, FragileGraspParams
    from graspopt.execution.sim import FragileObjectPlant, SensorModel, SimulatedGripper
    from graspopt.mechanics.fragile.classes import PAPER_OBJECTS

    plant = FragileObjectPlant(PAPER_OBJECTS["gelatin"], gap=5e-3)
    drv = SimulatedGripper(plant, sensor=SensorModel(sample_rate=200.0), fluid_p0=3e3, seed=3)
    params = FragileGraspParams(fluid_p0=3e3, stroke_limit=60e-3, detector=DetectorConfig(method=method))
    res = FragileGrasp(drv, params).run()
    truth = plant.truth()
    assert [e["name"] for e in res.events] == ["sp", "cp", "done"], res.message
    stop = res.final_position - 5e-3
    assert 0.8 * truth["cp_distance_m"] <= stop <= 1.3 * truth["cp_distance_m"], (stop, truth["cp_distance_m"])
    assert not truth["fractured"]


def test_reproduce_rows_on_the_fe_curves():
    from graspopt.reproduce.registry import compute

    by = {r.key: r for r in compute("fragile")}
    assert by["fragile.fe_drmse_stop"].engine_value < 0.6 < by["fragile.fe_slope_stop"].engine_value
    # the FE branch's knee of the E 15 kPa, 30 mm block
    assert by["fragile.fe_gel_cp"].engine_value == pytest.approx(10.16, abs=0.01)


def test_fe_comparison_rows_read_the_fe_reference():
    from graspopt.mechanics.fragile.fe_compare import fe_comparison_rows

    rows = fe_comparison_rows()
    by = {r["name"]: r for r in rows}
    curves = fe_curves("knee")
    s, p, cp, _ = curves["E300_30x30@15mm"]
    assert by["E300_30x30@15mm:p@5mm"]["engine_value"] == pytest.approx(float(np.interp(5e-3, s, p)) / 1e3)
    assert by["E300_30x30@15mm:cp"]["engine_value"] == pytest.approx(cp * 1e3)
    assert len(rows) == sum(1 + sum(v <= c[0][-1] * 1e3 for v in (2, 5, 8, 11, 14)) for c in curves.values())


@functools.cache
def _block_compare():
    from graspopt.bench.detection import block_curves
    from graspopt.detection.compare import compare

    return compare(block_curves(), ("slope", "cusum"), seeds=(0, 1, 2))


def test_detectors_side_by_side_on_the_block_law_curves():
    """Point 4 on the FE-built block law (the 25 FE cases' geometries, CP = the plant's physical CP, 3 seeds);
    measured on the first 20 (median / p95): drmse 0.19 / 0.82, slope 0.87 / never (6 misses), cusum 0.86 / 1.24
    (p5 0.48), pelt 0.71 / 1.08, bocpd 0.55 / 0.90. With the five narrow faces (brief fragile-small): slope 0.90 /
    never (21 misses: both 20 x 20 mm blocks and the five narrow faces), cusum 0.92 / never (12 misses: the chip
    and origami faces, no linear section); no test stops at >= 0.8 x CP on the 5th percentile."""
    from graspopt.detection.compare import GOAL_MEDIAN

    r = _block_compare()
    assert r["cusum"]["median"] <= GOAL_MEDIAN
    assert r["slope"]["missed"] > 0  # the small and the softest blocks: no linear section within the window
    assert not r["cusum"]["meets_goal"]  # its p5 is below 0.8 x CP


@pytest.mark.xfail(
    strict=True,
    reason="measured: cusum never stops on the block law's chip and origami faces (E40_14x10, E100_14x10, "
    "E20_17x15, E5_17x15: 12 of 75 runs missed, p95 never; 1.24 on the 20 wider cases)",
)
def test_cusum_p95_on_the_block_law_curves():
    from graspopt.detection.compare import GOAL_P95

    r = _block_compare()
    assert r["cusum"]["p95"] <= GOAL_P95 and r["cusum"]["missed"] == 0
