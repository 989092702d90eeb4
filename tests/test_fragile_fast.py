"""The planner's cheap forms against the second method they replace (issue 22, point 9): the vectorised
``slope`` test against the controller's streaming detector on the public simulator's curves, the fracture
point on the wrap grid against :meth:`FragilePlantModel.fracture_distance`, the curve read off the wrap grid
against :meth:`FragilePlantModel.intact_state` (per-sample bisection); the block-law evaluation
(planning/fragile/block_eval.py) against :class:`BlockPlantModel` and the streaming detector on its presses."""

from __future__ import annotations

import numpy as np
import pytest

from graspopt.detection import CP, DetectorConfig, make_detector
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS, sample_draws
from graspopt.mechanics.fragile.objects import FragilePlantModel, simulate_compression
from graspopt.planning.fragile.fast import first_crossing, slope_cp_index, wrap_curve

FOODS = ["gelatin", "soft_tofu", "sushi", "origami", "potato_chip"]


def _cases(n=6):
    for food in FOODS:
        for i, o in enumerate(sample_draws(PAPER_OBJECTS[food], n, seed=11, class_name=food)):
            p0 = (1e3, 3e3, 6e3)[i % 3]
            yield food, i, FragilePlantModel(o, FluidFingertip(radius=0.011).with_pressure(p0))


@pytest.mark.parametrize("noise", [0.0, 1.0, 5.0])
def test_vectorised_slope_test_finds_the_streaming_detectors_cp(noise):
    cfg = DetectorConfig(method="slope")
    found = 0
    for food, i, m in _cases():
        x_f = m.fracture_distance()
        c = simulate_compression(
            m, speed=2e-3, start_gap=3e-3, sample_rate=200.0, noise=noise, quantum=1.0, seed=i, fracture_x=x_f
        )
        det, k = make_detector(cfg), None
        for j, (t, p) in enumerate(zip(c.t.tolist(), c.pressure.tolist(), strict=True)):
            if det.update(t, p) == CP:
                k = j
                break
        assert slope_cp_index(c.t, c.pressure, cfg) == k, (food, i, noise)
        found += k is not None
    assert found >= 10  # the comparison is not vacuous


def test_wrap_grid_matches_the_plants_fracture_point_and_curve():
    for food, i, m in _cases(4):
        o = m.obj
        cur = wrap_curve(m, 0.063)
        xf = min(
            first_crossing(cur, "stress", o.fracture_stress),
            first_crossing(cur, "strain", o.fracture_strain),
            first_crossing(cur, "force", o.fracture_force),
        )
        ref = m.fracture_distance()
        if np.isfinite(ref) and ref < 0.06:
            assert xf == pytest.approx(ref, abs=2e-6), (food, i)  # 2 um: a fifth of a 200 Hz sample at 2 mm/s
        x = np.linspace(1e-4, 0.03, 500)
        p = np.interp(x, cur["x"], cur["pressure"])
        st = m.intact_state(x)
        # within 0.5 Pa (the sensor's quantum is 1 Pa) or 1e-5 relative
        assert np.all(np.abs(p - st.pressure) <= np.maximum(0.5, 1e-5 * st.pressure)), (food, i)


# --- the FE-built block law (planning/fragile/block_eval.py): the second method is the plant itself,
# BlockPlantModel (block_contact's 34 bisections per push, physical_cp, fracture_distance) and the controller's
# streaming detector on the public simulator's press.


def _block_cases(n=4):
    from graspopt.mechanics.fragile.block import BlockPlantModel

    for food in FOODS:
        members = sample_draws(PAPER_OBJECTS[food], n, seed=11, class_name=food)
        yield (
            food,
            PAPER_OBJECTS[food],
            members,
            [[BlockPlantModel(o, FluidFingertip(radius=0.011).with_pressure(p0)) for p0 in P0S] for o in members],
        )


P0S = (1e3, 3e3, 6e3)


def test_block_curves_match_the_block_plant_on_and_between_the_grid():
    """On the grid (marching regula falsi) and at 2000 pushes between grid points (the law solved from the
    grid's bracket), pressure within 0.01 Pa (the sensor quantum is 1 Pa), stress, force, area and strain
    within 1e-7 relative of BlockPlantModel.intact_state (block_contact, bisection to 6e-12 m); measured 2e-4
    Pa and 2e-9 (block_contact's own resolution)."""
    from graspopt.planning.fragile.block_eval import block_curves, exact_at

    xq = np.linspace(1e-4, 0.06, 2000)
    for food, tpl, members, models in _block_cases():
        bc = block_curves(tpl, FluidFingertip(radius=0.011), members, P0S, 0.063)
        grid = bc["x"]
        between = exact_at(bc, xq)
        for i, row in enumerate(models):
            for j, m in enumerate(row):
                r = i * len(P0S) + j
                for x, cur in (
                    (grid, {k: v[r] for k, v in bc["curves"].items()}),
                    (xq, {k: v[r] for k, v in between.items()}),
                ):
                    st = m.intact_state(x)
                    assert np.max(np.abs(cur["pressure"] - st.pressure)) <= 0.01, (food, i, j)
                    for key in ("stress", "force", "area", "strain"):
                        ref = getattr(st, key)
                        assert np.allclose(cur[key], ref, rtol=1e-7, atol=1e-12), (food, i, j, key)


def test_block_curves_cp_and_fracture_are_the_plants():
    """The physical CP (the same soft knee and most nearly linear point on the same strokes, here for every
    curve at once) equal to BlockPlantModel.physical_cp to 10 nm (measured 1.7 nm: the curvature's valley
    sees the 2e-4 Pa between the marching solver and block_contact's bisection); the fracture point within 2 um of fracture_distance (a fifth of a
    200 Hz sample at 2 mm/s; measured 1.2 nm)."""
    from graspopt.planning.fragile.block_eval import block_curves

    n_frac = 0
    for food, tpl, members, models in _block_cases():
        bc = block_curves(tpl, FluidFingertip(radius=0.011), members, P0S, 0.063)
        for i, row in enumerate(models):
            for j, m in enumerate(row):
                r = i * len(P0S) + j
                assert bc["cp"][r] == pytest.approx(m.physical_cp(), abs=1e-8), (food, i, j)
                ref = m.fracture_distance()
                if np.isfinite(ref) and ref < 0.06:
                    n_frac += 1
                    assert bc["fracture"][r] == pytest.approx(ref, abs=2e-6), (food, i, j)
                else:
                    assert not bc["fracture"][r] < 0.06, (food, i, j)
    assert n_frac >= 20  # not vacuous


@pytest.mark.parametrize("method", ["slope", "cusum"])
def test_block_evaluation_stops_where_the_streaming_detector_stops(method):
    """The planner's vectorised press (block_evaluate) against the controller's streaming detector fed sample by
    sample from the public simulator (simulate_compression on the BlockPlantModel, the planner's seeds and 1 Pa
    quantum): the same stop, or none, in >= 95 % of the presses and within one evaluation step (5 samples,
    50 um) in all. Measured: slope 90 of 90 presses identical (29 with a stop), cusum 90 of 90 (37)."""
    from graspopt.planning.fragile.block_eval import block_evaluate

    cfg = DetectorConfig(method=method)
    noise_levels = (1.0, 5.0)
    gap = 1.5 * cfg.baseline * 2e-3 + 1e-3

    def seed_of(i, j, q):
        return 1000 * i + j + 100000 * q

    same = total = found = 0
    for food, tpl, members, models in _block_cases(3):
        r = block_evaluate(
            tpl,
            FluidFingertip(radius=0.011),
            members,
            P0S,
            cfg,
            noise_levels=noise_levels,
            seed_of=seed_of,
            rate=200.0,
            speed=2e-3,
            x_max=0.06,
        )
        for i, row in enumerate(models):
            for j, m in enumerate(row):
                x_f = m.fracture_distance()
                for q, noise in enumerate(noise_levels):
                    c = simulate_compression(
                        m,
                        speed=2e-3,
                        start_gap=gap,
                        duration=(gap + min(x_f, 0.06) + 2e-3) / 2e-3,
                        sample_rate=200.0,
                        noise=noise,
                        quantum=1.0,
                        seed=seed_of(i, j, q),
                        fracture_x=x_f,
                    )
                    det, x_stop = make_detector(cfg), None
                    for t, p, x in zip(c.t.tolist(), c.pressure.tolist(), c.x.tolist(), strict=True):
                        if det.update(t, p) == CP:
                            x_stop = x
                            break
                    got = r["stop"][i, j, q]
                    total += 1
                    if x_stop is None:
                        same += not np.isfinite(got)
                        continue
                    found += 1
                    assert np.isfinite(got) and abs(got - x_stop) <= 50e-6 + 1e-12, (food, i, j, q, got, x_stop)
                    same += abs(got - x_stop) <= 1e-9
    assert same >= 0.95 * total, (same, total)
    assert found >= 20  # not vacuous
