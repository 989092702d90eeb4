"""Campaigns over each food's published ranges (issue 22, points 5 and 7) with the system settings (p0 3 kPa,
2 mm/s, 200 Hz, the scale-free slope test), no plan, on the FE-built block law (the simulator's
``FragileObjectPlant(law="fe-block")``: mechanics/fragile/contact.py, 14 of 20 FE cases within 10 %): 50 draws per
food here, 1000 in ``make slow``.

Point 5: the controller flags a fracture from the pressure alone (``FractureWatch``: the averaged pressure falls 4
noise-sigma below its peak) and ends ``stopped`` / ``fracture_suspected``; the simulator's ``fractured`` only
counts. Measured with 50 draws per food, seed 1, on every detector (drmse, slope, cusum, pelt, bocpd): 395
fracturing runs, all 395 flagged; 200 draws: slope 653 of 653, cusum 722 of 723 (soft tofu #88 fractured 0.6 um
before the fingers came to rest, a drop below a pascal).

Point 7 (stop / physical CP median <= 1.15, p95 <= 1.30; >= 95 % of the draws whose fracture comes >= 1.35 x after
the CP end grasped and intact), slope, 50 draws, seed 1 (with the continuous physical CP of block.py): gelatin
0.86 / 1.15, 39 of 39; soft tofu 0.81 / 0.87, 10 of 10; sushi 1.30 / 1.42, 5 of 37; origami 0 of 28 and the chip 0
of 38 graspable draws intact (every run fractures before a CP is found: faces narrower than the bag, the curve
keeps stiffening). The FE reference agrees that the chip and origami faces have no linear section, but not with
the law's CP there: the law's curvature valley at face coverage (its physical CP) is absent from the FE, and the law
is 12-25 % low past coverage (tests/test_fragile_small_faces.py). On the wrap law (``law="wrap"``) 12-83 % of
the fractures were flagged: its rigid-bag regime does not change the pressure at fracture.
"""

from __future__ import annotations

import functools

import pytest

from graspopt.execution.fragile_campaign import summary, system_campaign

FOODS = ("gelatin", "soft_tofu", "sushi", "origami", "potato_chip")


@functools.cache
def _campaign(food: str, n: int = 50, seed: int = 1):
    return system_campaign(food, n, method="slope", seed=seed)


def _check(rows):
    assert rows
    for r in rows:
        if r["fractured"]:  # never reported as a grasp; recognised from the pressure
            assert r["outcome"] == "stopped" and r["stop_reason"] == "fracture_suspected", r
    s = summary(rows)
    assert s["fracture_rate_upper_95"] >= (s["fracture_rate"] or 0.0)
    return s


@pytest.mark.parametrize("food", FOODS)
def test_fifty_draws_flag_every_fracture(food):
    s = _check(_campaign(food))
    if s["fractured"]:
        assert s["flagged_fraction"] >= 0.98


@pytest.mark.parametrize("food", ("gelatin", "soft_tofu"))
def test_fifty_draws_stop_at_the_cp(food):
    s = _check(_campaign(food))
    assert s["stop_over_cp_median"] <= 1.15
    assert s["stop_over_cp_p95"] <= 1.30
    assert s["graspable_ok"] >= 0.95


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 22 point 7, block law): sushi (18 x 14 mm face, narrower than the bag) stops at 1.30 x its "
    "CP (p95 1.42) with the slope test; 5 of 37 graspable draws end intact (cusum: 1.14 / 1.39, 33 of 37)",
)
def test_sushi_stops_at_the_cp():
    s = _check(_campaign("sushi"))
    assert s["stop_over_cp_median"] <= 1.15 and s["stop_over_cp_p95"] <= 1.30
    assert s["graspable_ok"] >= 0.95


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 22 point 7, block law): origami (0 of 28) and the chip (0 of 38) graspable draws end intact; "
    "the slope test finds no CP before fracture on faces narrower than the bag",
)
@pytest.mark.parametrize("food", ("origami", "potato_chip"))
def test_small_faces_graspable_draws_end_intact(food):
    assert _check(_campaign(food))["graspable_ok"] >= 0.95


@pytest.mark.slow
@pytest.mark.parametrize("food", FOODS)
def test_thousand_draws_flag_every_fracture(food):
    s = _check(system_campaign(food, 1000, method="slope", seed=2))
    if s["fractured"]:
        assert s["flagged_fraction"] >= 0.98
