"""Logs that lose nothing (issue 13): every run leaves a log whose path is printed (text and JSON), plan
failures included; the sample that tripped the safety layer is the log's last row; the default run folder is
per user."""

from __future__ import annotations

import json
import os
import re
import stat
import tempfile
from pathlib import Path

import pytest

from graspopt.execution import runner
from graspopt.io.logs import read_log
from tests._cli import run_cli

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"


@pytest.fixture
def heavy(tmp_path) -> Path:
    """The STU soccer-ball problem with a 90 kg ball: the planner refuses it (Infeasible)."""
    text = re.sub(r"mass_g = [0-9.]+", "mass_g = 90000", (PROBLEMS / "stu_soccer_ball.toml").read_text())
    p = tmp_path / "heavy.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("json_out", [False, True])
def test_a_plan_failure_still_writes_a_log_and_prints_its_path(tmp_path, heavy, json_out):
    log = tmp_path / "logs" / "heavy.csv"
    code, out, err = run_cli(["run", str(heavy), "--log", str(log), *(["--json"] if json_out else [])])
    assert code == 1 and "infeasible" in err and len(err.strip().splitlines()) == 1
    if json_out:
        d = json.loads(out)
        assert d["log"] == str(log) and d["sidecar"] == str(log.with_suffix(".json"))
    else:
        assert str(log) in out
    side = json.loads(log.with_suffix(".json").read_text())
    # the planner's refusal (a 90 kg ball: no vacuum, or no hold state of the finger statics under its weight)
    assert side["outcome"]["stop_reason"] == "plan_failed" and side["outcome"]["error"].startswith("Infeasible: ")
    assert log.read_text().startswith("t_s")


def test_the_default_log_of_a_failed_plan_lands_in_the_run_folder(tmp_path, heavy, monkeypatch):
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(tmp_path / "runs"))
    code, out, _ = run_cli(["run", str(heavy)])
    assert code == 1
    logs = list((tmp_path / "runs").glob("heavy-*.csv"))
    assert len(logs) == 1 and str(logs[0]) in out


def test_the_triggering_sample_is_the_last_row(tmp_path):
    """A +30 kPa spike trips the safety layer (implausible rise); the controller never sees that sample, the
    log keeps it as its last row and the stop event points at it."""
    log = tmp_path / "spike.csv"
    code, out, _ = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--fault", "spike", "--log", str(log), "--json"])
    assert code == 1
    rep = json.loads(out)
    assert rep["stop_reason"] == "invalid_sample"
    lg = read_log(log)
    stop = [e for e in json.loads(log.with_suffix(".json").read_text())["events"] if e["name"] == "stop"]
    trig = stop[-1]["trigger_sample"]
    assert trig["row"] == len(lg) - 1
    assert lg.t[-1] == pytest.approx(trig["t_s"], abs=0)
    # the spike is the fault's magnitude (30 kPa) above the previous reading, within the sensor model's noise
    assert lg.pressure[-1] - lg.pressure[-2] == pytest.approx(30e3, abs=50.0)


def test_run_folder_is_per_user(tmp_path, monkeypatch):
    monkeypatch.delenv("GRASPOPT_RUN_DIR", raising=False)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    assert runner.run_dir() == tmp_path / "state" / "graspopt" / "runs"
    monkeypatch.delenv("XDG_STATE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "no-such-home"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    d = runner.run_dir()
    assert d == tmp_path / "tmp" / f"graspopt-runs-{os.getuid()}"


def test_default_run_folder_is_created_private(tmp_path, monkeypatch):
    monkeypatch.delenv("GRASPOPT_RUN_DIR", raising=False)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    code, out, _ = run_cli(["run", str(PROBLEMS / "stu_soccer_ball.toml")])
    assert code == 0
    d = tmp_path / "state" / "graspopt" / "runs"
    assert stat.S_IMODE(d.stat().st_mode) == 0o700
    assert str(next(d.glob("*.csv"))) in out


def test_an_unusable_run_folder_exits_1_before_anything_moves(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(blocker / "runs"))
    code, out, err = run_cli(["run", str(PROBLEMS / "stu_soccer_ball.toml")])
    assert code == 1 and out == ""
    assert "GRASPOPT_RUN_DIR" in err and "--log" not in err.split("(")[0]
