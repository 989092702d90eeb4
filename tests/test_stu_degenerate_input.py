"""Schema-valid but degenerate STU inputs end as a task that cannot be done (exit 1, one line), never as a
bad-input error about internal state nor a traceback."""

from __future__ import annotations

from pathlib import Path

from graspopt.cli import main


def test_subnormal_contact_stiffness_is_an_infeasible_hold(tmp_path: Path, capsys):
    """5e-324 N/mm (the smallest positive double, inside the schema's open lower bound) makes the statics'
    tangent singular in floating point: the Newton iteration stops and the plan is refused (exit 1)."""
    src = Path("problems/stu_soccer_ball.toml").read_text()
    f = tmp_path / "soft_lip.toml"
    f.write_text(src.replace("[gripper]\n", "[gripper]\ncontact_stiffness_n_per_mm = 5e-324\n", 1))
    rc = main(["plan", str(f)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 1, err
    assert len(err) == 1 and "no hold state found" in err[0] and "nan" not in err[0], err
