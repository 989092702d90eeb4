"""Issue 23 point 3 from the open hand on held-out objects (:mod:`graspopt.validation.mujoco.stu_heldout`).

The objects are balls of published sizes and seeded draws from the schema's ranges that nothing was tuned to; each
plan (the tasks' ``lip_shear`` on: the lips stuck where they sealed; ``skin_friction`` off: the skin frictionless, a
simplification, whose complete model is tests/test_validate_mujoco_heldout_skin.py) is checked in MuJoCo from the
open hand, and
MuJoCo's first slip must be at least 0.98 x the plan's certificate in every direction. The expected value is
MuJoCo's (an independent engine with its own closing), never the planner's. About 10 minutes: slow.
"""

from __future__ import annotations

import pytest

from graspopt.validation.mujoco.stu_heldout import held_out_problems, run_campaign


@pytest.fixture(scope="module")
def rows():
    out = run_campaign(held_out_problems(lip_shear=True, skin_friction=False))
    for r in out:
        print(r)
    return out


@pytest.mark.slow
def test_open_start_first_slip_on_held_out_bohe_objects(rows):
    """The BOHE balls the planner plans (ring cups), one lip in planner and MuJoCo (reach P S / k_n at the closing's
    80 kPa, 0.63 mm), the lips drawn onto the ball before they stick: measured 1.92-5.48 over 7 balls (size-4
    2.26 / 2.73, size-3 2.43 / 2.47, handball 5.48 / 4.71, basketball 2.19 / 2.59, seeded R 76.7 mm at the pump's
    vacuum 5.04 / 4.07, R 118.7 mm 1.92 / 2.16, R 101.5 mm 2.42 / 2.86). It failed (fewer than 6 directions) while
    the lips stuck before their draw-in: 7 of 8 were refused."""
    bohe = [r for r in rows if r.ratio is not None and "sohe" not in r.problem]
    assert len(bohe) >= 6
    low = [(r.problem, r.direction, r.ratio) for r in bohe if r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
def test_open_start_first_slip_with_one_fixed_lip_reach():
    """The same lip in both closings at a fixed 0.5 mm reach (the gripper's ``lip_reach_mm``, a named
    simplification, passed to the MuJoCo scene): MuJoCo's first slip >= 0.98 x the certificate on the BOHE balls
    the planner plans. Measured on 7 balls, 14 directions, 1.94-5.95 (size-4 2.21 / 2.61, size-3 2.31 / 2.50,
    handball 5.46 / 4.72, basketball 2.19 / 2.55, seeded R 76.7 mm 5.95 / 4.60, R 118.7 mm 1.94 / 2.19, R 101.5 mm
    2.26 / 2.59; the volleyball refused). It failed while the lips stuck before their draw-in: 2 of 8 planned.
    Expected value: MuJoCo's."""
    from dataclasses import replace

    probs = [(n, p) for n, p in held_out_problems(lip_shear=True, skin_friction=False) if "sohe" not in n]
    probs = [(n, replace(p, gripper=replace(p.gripper, lip_reach=0.5e-3))) for n, p in probs]
    out = [r for r in run_campaign(probs) if r.ratio is not None]
    assert len(out) >= 12
    low = [(r.problem, r.direction, r.ratio) for r in out if r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
def test_open_start_first_slip_on_held_out_objects(rows):
    """Every planned direction, BOHE and SOHE, with the lips stuck: BOHE as above, SOHE (point cups) F1 1.020 /
    1.018, F2 1.48 / 1.54."""
    low = [(r.problem, r.direction, r.ratio) for r in rows if r.ratio is not None and r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (issue 23 point 2): with the lips stuck the volleyball (104.7 mm, 270 g) is refused at 1.5 x "
    "1.6 N: at the pump's 80 kPa its F2 certificate is 2.19 N (3.87 N with the lips at rest). The planner's skin is "
    "frictionless, so the winding past the formed reference shears the lips (0.65-0.94 N on the soccer ball, "
    "MuJoCo 0.07-0.20 N with the skin's friction: tests/test_stu_scene_open_lips.py)",
)
def test_every_held_out_object_is_planned(rows):
    refused = [r.problem for r in rows if r.ratio is None]
    assert not refused, refused


@pytest.mark.slow
def test_open_start_first_slip_with_the_lips_at_rest():
    """The simplified model (``lip_shear = false``, ``skin_friction = false``) on the same held-out objects from the open hand: MuJoCo's first
    slip >= 0.98 x the certificate in every direction (measured with the pooled ring cone, MuJoCo's, and the
    closing's hard joint limits: BOHE 1.17-3.60 over 16 directions, SOHE F1 0.983 / 1.023, F2 1.48 / 1.54, the
    1 mm slide 0.995-1.63 x plan; with the pooled cone and the soft-limit closing: BOHE 1.37-3.42; with the
    separate rim bound after the scene's lips were put on the skin surface: BOHE 1.36-3.11; before that, with
    the lips 2 mm proud of the skin, 5 F2 directions at 0.784-0.922). Expected value: MuJoCo's."""
    out = run_campaign(held_out_problems(lip_shear=False, skin_friction=False))
    planned = [r for r in out if r.ratio is not None]
    assert len(planned) >= 16
    low = [(r.problem, r.direction, r.ratio) for r in planned if r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
def test_the_paper_load_test_on_held_out_cylinders():
    """The paper's load test (a weightless cylinder, BOHE, F1 and F2 at its centre, 80 kPa; the engine's 300 g of
    inertia) on seeded cylinders between R_min and the tip cups' reach with frictions 0.25-1: MuJoCo's first slip
    from the open hand >= 0.98 x the plan's certificate in every planned direction, and every cylinder planned
    (measured on the 6 strata, R 88.9-157.9 mm: 1.107-1.856 over 12 directions). Expected value: MuJoCo's."""
    from graspopt.validation.mujoco.stu_heldout import paper_test_problems

    out = run_campaign(paper_test_problems(), rate=0.3)
    for r in out:
        print(r)
    assert not [r.problem for r in out if r.ratio is None and r.status.startswith("refused")]
    planned = [r for r in out if r.ratio is not None]
    assert len(planned) >= 6
    low = [(r.problem, r.direction, r.ratio) for r in planned if r.ratio < 0.98]
    assert not low, low
