"""The STU planner's time bound (issue 23, point 8; graspopt.planning.stu.budget): past its limit the planner refuses
with ``Infeasible(group="time", cause="time_bound")`` at its next check, never runs on. No wall time is asserted here
(speed is ``graspopt bench``'s and the range-end test's, under its kill): the limit is set to 0 s, which every check
exceeds, and the refusal's kind and message are checked."""

from __future__ import annotations

from pathlib import Path

import pytest

import graspopt
import graspopt.planning.stu.budget as budget
from graspopt.errors import Infeasible
from tests._stu import complete_model, lips_at_rest

ROOT = Path(__file__).resolve().parents[1] / "problems"


def test_past_its_limit_the_planner_refuses(monkeypatch):
    monkeypatch.setattr(budget.TimeBudget, "elapsed", lambda self: 1e9)  # a clock that has run out
    prob = graspopt.load_problem(ROOT / "stu_fountain_pen.toml")
    with pytest.raises(Infeasible) as e:
        graspopt.plan(prob)
    assert e.value.group == "time" and e.value.cause == "time_bound"
    assert "time bound" in str(e.value) and "before a formation round" in str(e.value)
    assert f"after {budget.REFUSE_AFTER_S:g} s" in str(e.value)  # the task's default limit is the module's


def test_the_task_sets_its_own_limit(monkeypatch, tmp_path):
    """``plan_time_limit_s`` in ``[task]`` shortens the 8 s default (never lengthens it: the schema's top is 8 s, the
    10 s bound)."""
    from graspopt.cli import main

    monkeypatch.setattr(budget.TimeBudget, "elapsed", lambda self: 1e9)
    f = tmp_path / "pen.toml"
    f.write_text((ROOT / "stu_fountain_pen.toml").read_text().replace("[task]\n", "[task]\nplan_time_limit_s = 3\n", 1))
    with pytest.raises(Infeasible, match="after 3 s"):
        graspopt.plan(graspopt.load_problem(f))
    f.write_text((ROOT / "stu_fountain_pen.toml").read_text().replace("[task]\n", "[task]\nplan_time_limit_s = 0\n", 1))
    assert main(["plan", str(f)]) == 2  # below the schema's 0.1 s
    f.write_text((ROOT / "stu_fountain_pen.toml").read_text().replace("[task]\n", "[task]\nplan_time_limit_s = 9\n", 1))
    assert main(["plan", str(f)]) == 2  # above its 8 s


@pytest.mark.parametrize("search", ["nonlinear_first_slip", "margin_first_slip"])
def test_the_checks_reach_the_nonlinear_bisection(monkeypatch, search):
    """A check inside the nonlinear first slip's search refuses there (the step that dominates the 100-segment
    hand's time): the budget's clock is made to run out at the first hold of that search. The bisection certifies
    the melon's +-y with the lips at rest and the skin frictionless (the default); the margins' secants every
    direction with the lips stuck and the skin's friction."""
    from graspopt.planning.stu import formed

    calls = []
    real = getattr(formed, search)

    def spy(*a, check=None, **kw):
        calls.append(check)

        def stop(where):
            raise Infeasible(f"stopped before {where}", group="time", cause="time_bound")

        return real(*a, check=stop, **kw)

    monkeypatch.setattr(formed, search, spy)
    prob = graspopt.load_problem(ROOT / "stu_melon.toml")
    prob = lips_at_rest(prob) if search == "nonlinear_first_slip" else complete_model(prob)
    with pytest.raises(Infeasible) as e:
        graspopt.plan(prob)
    assert e.value.cause == "time_bound" and "the nonlinear statics at" in str(e.value)
    assert calls and all(c is not None for c in calls)  # the planner passes its budget's check down
