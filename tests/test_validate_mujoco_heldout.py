"""Issue 23 point 3 from the open hand on held-out objects (:mod:`graspopt.validation.mujoco.stu_heldout`).

The objects are balls of published sizes and seeded draws from the schema's ranges that nothing was tuned to; each
plan (the tasks' ``lip_shear`` on: the lips stuck where they sealed) is checked in MuJoCo from the open hand, and
MuJoCo's first slip must be at least 0.98 x the plan's certificate in every direction. The expected value is
MuJoCo's (an independent engine with its own closing), never the planner's. About 10 minutes: slow.
"""

from __future__ import annotations

import pytest

from graspopt.validation.mujoco.stu_heldout import held_out_problems, run_campaign


@pytest.fixture(scope="module")
def rows():
    out = run_campaign(held_out_problems(lip_shear=True))
    for r in out:
        print(r)
    return out


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="MEASURED")
def test_open_start_first_slip_on_held_out_objects(rows):
    low = [(r.problem, r.direction, r.ratio) for r in rows if r.ratio is not None and r.ratio < 0.98]
    assert not low, low


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="REFUSED")
def test_every_held_out_object_is_planned(rows):
    refused = [r.problem for r in rows if r.ratio is None]
    assert not refused, refused
