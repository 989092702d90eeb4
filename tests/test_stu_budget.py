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

ROOT = Path(__file__).resolve().parents[1] / "problems"


def test_past_its_limit_the_planner_refuses(monkeypatch):
    monkeypatch.setattr(budget, "REFUSE_AFTER_S", 0.0)
    prob = graspopt.load_problem(ROOT / "stu_fountain_pen.toml")
    with pytest.raises(Infeasible) as e:
        graspopt.plan(prob)
    assert e.value.group == "time" and e.value.cause == "time_bound"
    assert "time bound" in str(e.value) and "before a formation round" in str(e.value)


def test_the_checks_reach_the_nonlinear_bisection(monkeypatch):
    """A check inside the nonlinear first slip's bisection refuses there (the step that dominates the 100-segment
    hand's time): the budget's clock is made to run out at the first hold of that bisection."""
    from graspopt.planning.stu import formed

    calls = []
    real = formed.nonlinear_first_slip

    def spy(*a, check=None, **kw):
        calls.append(check)

        def stop(where):
            raise Infeasible(f"stopped before {where}", group="time", cause="time_bound")

        return real(*a, check=stop, **kw)

    monkeypatch.setattr(formed, "nonlinear_first_slip", spy)
    prob = graspopt.load_problem(ROOT / "stu_melon.toml")  # (its +-y directions are certified by the nonlinear statics)
    with pytest.raises(Infeasible) as e:
        graspopt.plan(prob)
    assert e.value.cause == "time_bound" and "the nonlinear statics at" in str(e.value)
    assert calls and all(c is not None for c in calls)  # the planner passes its budget's check down
