"""The execution demo step runs one grasp of each kind and one fault per kind, and keeps their logs."""

from __future__ import annotations

from graspopt.demo import execution, steps


def test_demo_step(tmp_path):
    res = execution.run(tmp_path)
    assert res.ok, res.lines
    assert {res.data[n]["outcome"] for n in ("sushi_rice", "pet_sheet", "stu_soccer_ball")} == {"grasped", "placed"}
    for name, fault, _, reason in execution.FAULTS:
        assert res.data[f"{name}-{fault}"]["stop_reason"] == reason
    assert len(list((tmp_path / "execution").glob("*.csv"))) == 6
    assert steps()[-1].NAME == "execution"  # after the other steps
