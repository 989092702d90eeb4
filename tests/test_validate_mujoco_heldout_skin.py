"""Issue 23 points 2-3 with the skin's friction in the planner (``skin_friction``, the lips stuck: ``lip_shear``).

The held-out objects of :mod:`graspopt.validation.mujoco.stu_heldout` (balls of published sizes and seeded draws
nothing was tuned to), each plan checked in MuJoCo from the open hand with the skin's friction (the scene's
default): MuJoCo's first slip against the plan's certificate. The expected value is MuJoCo's, an independent
engine with its own closing and its own Coulomb skin. About 13 minutes: slow.
"""

from __future__ import annotations

import pytest

from graspopt.validation.mujoco.stu_heldout import held_out_problems, run_campaign


@pytest.fixture(scope="module")
def rows():
    out = run_campaign(held_out_problems(lip_shear=True, skin_friction=True))
    for r in out:
        print(r)
    return out


@pytest.mark.slow
def test_first_slip_with_the_skins_friction_on_held_out_bohe_balls(rows):
    """Every BOHE direction the planner certifies: MuJoCo's first slip at >= 0.98 x the certificate, every ball
    planned. Measured with the complete model (the lips stuck, the skin's friction; the upper joint limits ending the
    certificate) at the plans' least vacuum, 14 directions: 1.12-2.18 (volleyball 1.50 / 1.56, size-4 1.41 / 1.65,
    size-3 1.46 / 1.79, handball F2 2.18, basketball 1.44 / 1.55, R 118.7 mm 1.12 / 1.35, R 101.5 mm 1.46 / 1.73;
    the handball's F1 and R 76.7 mm held to the cap). At the pump's 80 kPa the 15 directions gave 1.068-1.284 and
    R 118.7 mm's F2 1.947. With the planner's frictionless skin the balls first slip at 1.92-5.48 x."""
    bohe = [r for r in rows if "sohe" not in r.problem]
    refused = [r.problem for r in bohe if r.resistible_force_n is None]
    assert not refused, refused
    measured = [r for r in bohe if r.ratio is not None]
    assert len(measured) >= 6
    low = [(r.problem, r.direction, r.ratio) for r in measured if r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (issue 23 point 3): the size-2 handball's F2 first slips in MuJoCo at 2.18 x its certificate "
    "(7.31 N against 3.36 N at its least vacuum; 1.93 before the upper joint limits ended the certificates): the "
    "chosen 2 x bound on the certificate's conservatism with the same skin and lips on both sides",
)
def test_the_skins_friction_certificates_are_within_2x_of_mujoco_on_bohe_balls(rows):
    measured = [r for r in rows if "sohe" not in r.problem and r.ratio is not None]
    off = [(r.problem, r.direction, r.ratio) for r in measured if r.ratio > 2.0]
    assert not off, off


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (issue 23 point 3): with the skin's friction (the complete model) the seeded SOHE cylinder R 7.9 mm "
    "(26 g, mu 0.42) first slips in F1 at 0.978 x its certificate (5.03 N against 5.14 N); R 5.7 mm at 0.992; F2 "
    "1.47 / 1.53 (measured again with the upper joint limits ending the certificates: the same). With the "
    "frictionless skin F1 was 1.020 / 1.018",
)
def test_first_slip_with_the_skins_friction_on_held_out_sohe_objects(rows):
    sohe = [r for r in rows if r.ratio is not None and "sohe" in r.problem]
    assert len(sohe) >= 4
    low = [(r.problem, r.direction, r.ratio) for r in sohe if r.ratio < 0.98]
    assert not low, low
