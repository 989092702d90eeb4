"""The hostile-input fuzz, grown by the classes of issue 25 (see ``tests/test_cli_fuzz.py`` for the first ones):
outputs that are inputs (same path, other spellings, hard links, symlinks, sidecars), planted links at outputs,
foreign folders (run folders of another user or open to others, study folders holding a user's files),
unwritable outputs (one exit code, 1, as the README says), non-physical plans, logs and fits. Silent and
garbage schedulers are ``tests/test_study_scheduler_probe.py``; range ends of every key
``tests/test_plan_range_ends.py``.

Every bad case must end as one line on stderr with its exit code, never a traceback, and leave its inputs byte
for byte as they were (a SHA-256 before and after). Facts only: bytes, exit codes, file types and modes.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import tempfile
from pathlib import Path

import numpy as np
import pytest

from graspopt.io.logs import RunLog, write_log
from tests._cli import run_cli

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
STUDY = PROBLEMS / "studies" / "fluid_fingertip.toml"


def _digest(*paths: Path) -> dict[str, str | None]:
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() if p.exists() else None for p in paths}


def _one_line(code: int, err: str, want: int) -> None:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == want and len(lines) == 1 and "Traceback" not in err, (code, err)


def _press_log(path: Path, *, k=11.5e3, p0=4.2e3, seed=0, rate=200.0) -> Path:
    """A press on a rigid target from the bag law of paper 1 eq. (1), written from first principles (the cap
    volume pi d^2 (3r - d) / 3, V0 the hemisphere of r = 11 mm), with 2 Pa noise."""
    rng = np.random.default_rng(seed)
    speed, r, sc = 2e-3, 0.011, 6e-3
    t = np.arange(0.0, (sc + 8e-3) / speed, 1.0 / rate)
    s = speed * t
    d = np.clip(s - sc, 0.0, None)
    p = p0 + k / (2.0 / 3.0 * np.pi * r**3) * np.pi * d**2 * (3.0 * r - d) / 3.0 + rng.normal(0, 2.0, t.size)
    write_log(path, RunLog(t=t, pressure=p, position=s))
    return path


@pytest.fixture()
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(tmp_path / "runs"))
    monkeypatch.delenv("GRASPOPT_DEBUG", raising=False)
    (tmp_path / "runs").mkdir(mode=0o700)
    return tmp_path


@pytest.fixture()
def run_log(work) -> Path:
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--log", str(work / "run.csv")])
    assert code == 0, err
    return work / "run.csv"


# --- outputs that are inputs ---------------------------------------------------------------------------
def _spellings(work: Path, target: Path) -> list[str]:
    """``target`` as the same path, another spelling of it, a hard link and a symlink to it."""
    hard, soft = work / f"hard{target.suffix}", work / f"soft{target.suffix}"
    for p in (hard, soft):
        if p.exists() or p.is_symlink():
            p.unlink()
    os.link(target, hard)
    soft.symlink_to(target)
    return [str(target), f"{target.parent}/./{target.name}", str(hard), str(soft)]


def test_log_export_refuses_its_log_and_sidecar_by_path_and_inode(work, run_log):
    side = run_log.with_suffix(".json")
    before = _digest(run_log, side)
    for target in (run_log, side):
        for out in _spellings(work, target):
            code, _, err = run_cli(["log", "export", str(run_log), "-o", out])
            _one_line(code, err, 2)
    assert _digest(run_log, side) == before


def test_calibrate_write_refuses_its_logs_sidecars_and_object(work, run_log):
    prob = work / "sushi_rice.toml"
    prob.write_bytes((PROBLEMS / "sushi_rice.toml").read_bytes())
    side = run_log.with_suffix(".json")
    before = _digest(run_log, side, prob)
    for target in (run_log, side, prob):
        for out in _spellings(work, target):
            code, _, err = run_cli(["calibrate", str(run_log), "--object", str(prob), "--write", out])
            _one_line(code, err, 2)
    assert _digest(run_log, side, prob) == before


def test_view_refuses_the_problem_and_the_plan(work):
    prob = work / "p.toml"
    prob.write_bytes((PROBLEMS / "stu_fountain_pen.toml").read_bytes())
    code, out, _ = run_cli(["plan", str(prob), "--json"])
    plan = work / "plan.json"
    plan.write_text(out)
    before = _digest(prob, plan)
    for target in (prob, plan):
        for o in _spellings(work, target):
            code, _, err = run_cli(["view", str(prob), "--plan", str(plan), "-o", o])
            _one_line(code, err, 2)
    assert _digest(prob, plan) == before


def test_run_log_refuses_a_sidecar_that_is_the_problem(work):
    prob = work / "p.json"  # a TOML problem file named .json: `--log p.csv`'s sidecar would be it
    prob.write_bytes((PROBLEMS / "sushi_rice.toml").read_bytes())
    before = _digest(prob)
    code, _, err = run_cli(["run", str(prob), "--log", str(work / "p.csv")])
    _one_line(code, err, 2)
    assert _digest(prob) == before and not (work / "p.csv").exists()


def test_detect_plot_refuses_the_log(work, run_log):
    png = work / "log.png"  # a log named like a plot
    png.write_bytes(run_log.read_bytes())
    before = _digest(png)
    code, _, err = run_cli(["detect", str(png), "--plot", str(png)])
    _one_line(code, err, 2)
    assert _digest(png) == before


def test_study_out_refuses_the_study_file_and_a_folder_of_foreign_files(work):
    study = work / "s.toml"
    study.write_bytes(STUDY.read_bytes())
    mine = work / "mine"
    mine.mkdir()
    (mine / "pareto.png").write_bytes(b"my own picture")
    (work / "d").mkdir()
    (work / "d" / "s.toml").write_bytes(STUDY.read_bytes())
    before = _digest(study, mine / "pareto.png", work / "d" / "s.toml")
    for argv in (
        ["study", str(study), "--out", str(work)],  # the folder holding the study file
        ["study", str(work / "d" / "s.toml"), "--out", str(work / "d")],
        ["study", str(study), "--out", str(mine)],  # a user's file named like a plot
        ["study", str(study), "--out", str(study)],  # a file, not a folder
    ):
        code, _, err = run_cli([*argv, "--workers", "0", "--limit", "1", "--no-plots"])
        _one_line(code, err, 2)
    assert _digest(study, mine / "pareto.png", work / "d" / "s.toml") == before
    assert sorted(os.listdir(mine)) == ["pareto.png"]  # no study.json left behind


def test_a_refused_study_leaves_no_folder(work):
    big = work / "big.toml"  # beyond the 2 M point limit: refused before it starts
    text = STUDY.read_text().replace("p0_kpa = [1, 2, 3, 4, 6, 8]", f"p0_kpa = {list(range(1, 800))}")
    big.write_text(text.replace("radius_mm = [8, 11, 14]", f"radius_mm = {[8 + i / 100 for i in range(1000)]}"))
    code, _, err = run_cli(["study", str(big), "--out", str(work / "new"), "--workers", "0"])
    _one_line(code, err, 2)
    assert not (work / "new").exists()


# --- planted links ------------------------------------------------------------------------------------
def _plant(work: Path, name: str) -> tuple[Path, Path, str]:
    victim = work / f"victim-{name}"
    victim.write_text("someone else's file\n")
    link = work / name
    link.symlink_to(victim)
    return victim, link, hashlib.sha256(victim.read_bytes()).hexdigest()


def _replaced(link: Path, victim: Path, digest: str) -> None:
    assert stat.S_ISREG(os.lstat(link).st_mode), f"{link} is still a link"
    assert hashlib.sha256(victim.read_bytes()).hexdigest() == digest, f"{victim} was written through a link"


def test_outputs_replace_planted_links_never_write_through(work, run_log):
    cases = {
        "v.html": ["view", str(PROBLEMS / "sushi_rice.toml"), "-o", "v.html"],
        "e.mcap": ["log", "export", str(run_log), "-o", "e.mcap"],
        "f.toml": ["calibrate", str(_press_log(work / "press.csv")), "--write", "f.toml"],
        "p.png": ["detect", str(run_log), "--plot", "p.png"],
        "m.urdf": ["models", "generate", "fluid-gripper", "-o", "m.urdf"],
    }
    for name, argv in cases.items():
        victim, link, digest = _plant(work, name)
        code, _, err = run_cli(argv)
        assert code == 0, (argv, err)
        _replaced(link, victim, digest)


def test_run_log_and_sidecar_replace_planted_links(work):
    v1, l1, d1 = _plant(work, "r.csv")
    v2, l2, d2 = _plant(work, "r.json")
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--log", str(l1)])
    assert code == 0, err
    _replaced(l1, v1, d1)
    _replaced(l2, v2, d2)


def test_an_existing_output_is_replaced_whole(work, run_log):
    out = work / "x.mcap"
    out.write_bytes(b"old content that is longer than nothing" * 1000)
    code, _, err = run_cli(["log", "export", str(run_log), "-o", str(out)])
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89MCAP0\r\n"  # the MCAP magic: a new file, not the old one's tail
    assert not [p for p in os.listdir(work) if p.startswith(".x.mcap.")]  # no temporary file left


# --- foreign folders ----------------------------------------------------------------------------------
def test_a_run_folder_open_to_others_is_refused(work, monkeypatch):
    d = work / "open"
    d.mkdir()
    os.chmod(d, 0o777)
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(d))
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml")])
    _one_line(code, err, 1)
    assert os.listdir(d) == []


@pytest.mark.skipif(not hasattr(os, "getuid") or os.getuid() != 0, reason="chown to another user needs root")
def test_a_run_folder_of_another_user_is_refused(work, monkeypatch):
    d = work / "theirs"
    d.mkdir(mode=0o755)
    os.chown(d, 65534, 65534)  # nobody
    monkeypatch.setenv("GRASPOPT_RUN_DIR", str(d))
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml")])
    _one_line(code, err, 1)
    assert os.listdir(d) == []


def test_the_shared_temp_fallback_planted_by_another_falls_back_to_a_private_folder(work, monkeypatch):
    tmp = work / "tmp"
    tmp.mkdir()
    monkeypatch.delenv("GRASPOPT_RUN_DIR")
    monkeypatch.delenv("XDG_STATE_HOME", raising=False)
    monkeypatch.setenv("HOME", str(work / "no-such-home"))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    planted = tmp / f"graspopt-runs-{os.getuid()}"
    planted.mkdir()
    os.chmod(planted, 0o777)
    code, out, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--json"])
    assert code == 0, err
    log = Path(json.loads(out)["log"])
    assert os.listdir(planted) == [] and log.exists()
    assert log.parent.parent == tmp and stat.S_IMODE(os.stat(log.parent).st_mode) == 0o700


# --- unwritable outputs: exit 1 in every command -------------------------------------------------------
def test_unwritable_outputs_exit_1_everywhere(work, run_log):
    bad = "/proc/graspopt-no-such/dir"
    press = str(_press_log(work / "press.csv"))
    for argv in (
        ["view", str(PROBLEMS / "sushi_rice.toml"), "-o", f"{bad}/v.html"],
        ["log", "export", str(run_log), "-o", f"{bad}/e.mcap"],
        ["calibrate", press, "--write", f"{bad}/f.toml"],
        ["run", str(PROBLEMS / "sushi_rice.toml"), "--log", f"{bad}/r.csv"],
        ["detect", str(run_log), "--plot", f"{bad}/p.png"],
        ["models", "generate", "fluid-gripper", "-o", f"{bad}/m.urdf"],
        ["study", str(STUDY), "--out", bad, "--workers", "0", "--limit", "1"],
        ["demo", "--out", bad, "--only", "models"],
    ):
        code, _, err = run_cli(argv)
        _one_line(code, err, 1)


# --- non-physical plans, logs and fits -----------------------------------------------------------------
@pytest.fixture()
def stu_plans(work):
    prob = PROBLEMS / "stu_fountain_pen.toml"
    plan = json.loads(run_cli(["plan", str(prob), "--json"])[1])
    other = json.loads(run_cli(["plan", str(PROBLEMS / "stu_soccer_ball.toml"), "--json"])[1])
    return prob, plan, other


def test_view_plan_refuses_nonsense(work, stu_plans):
    prob, plan, other = stu_plans
    bad = {
        "other_problem": other,
        "nan": {**plan, "vacuum_kpa": float("nan")},
        "negative_vacuum": {**plan, "vacuum_kpa": -5.0},
        "huge_joint": {**plan, "finger_q_rad": [1e9] * len(plan["finger_q_rad"])},
        "short_joints": {**plan, "finger_q_rad": plan["finger_q_rad"][:3]},
        "string_force": {**plan, "tendon_tension_n": "lots"},
        "other_gripper": {**plan, "fingerprint": {**plan["fingerprint"], "gripper": "0" * 24}},
        "no_fingerprint_other_name": {k: v for k, v in {**plan, "problem": "x"}.items() if k != "fingerprint"},
    }
    for name, d in bad.items():
        f = work / f"{name}.json"
        f.write_text(json.dumps(d))
        code, _, err = run_cli(["view", str(prob), "--plan", str(f), "-o", str(work / "v.html")])
        _one_line(code, err, 2)
    assert not (work / "v.html").exists()
    ok = work / "ok.json"
    ok.write_text(json.dumps(plan))
    assert run_cli(["view", str(prob), "--plan", str(ok), "-o", str(work / "v.html")])[0] == 0


def test_view_refuses_a_hand_beyond_the_memory_budget(work):
    text = (PROBLEMS / "stu_soccer_ball.toml").read_text().replace("[object]", "segments = 400\n\n[object]", 1)
    (work / "big.toml").write_text(text)
    code, _, err = run_cli(["view", str(work / "big.toml"), "-o", str(work / "v.html")])
    ram = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    if 150e6 + 550 * 400**3 <= ram / 2:  # pragma: no cover - a host with more than 70 GB
        pytest.skip("this host could draw 400 segments")
    _one_line(code, err, 2)


def test_log_readers_refuse_duplicate_unknown_columns_ragged_rows_and_a_foreign_sidecar(work, run_log):
    lines = run_log.read_text().splitlines()
    head, body = lines[0], lines[1:]
    cases = {
        "dup": f"{head},t_s\n" + "\n".join(f"{r},{r.split(',')[0]}" for r in body),
        "unknown": f"{head},temperature_c\n" + "\n".join(f"{r},20" for r in body),
        "ragged": head + "\n" + "\n".join(body[:50] + [body[50] + ",9"] + body[51:]),
    }
    for name, text in cases.items():
        p = work / f"{name}.csv"
        p.write_text(text + "\n")
        code, _, err = run_cli(["log", "export", str(p), "-o", str(work / f"{name}.mcap")])
        _one_line(code, err, 2)
    other = work / "other.csv"  # another run's log under this sidecar
    code, _, err = run_cli(["run", str(PROBLEMS / "sushi_rice.toml"), "--seed", "7", "--log", str(other)])
    assert code == 0, err
    other.with_suffix(".json").write_bytes(run_log.with_suffix(".json").read_bytes())
    code, _, err = run_cli(["log", "export", str(other), "-o", str(work / "o.mcap")])
    _one_line(code, err, 2)
    for name in ("dup", "ragged"):  # the CSV readers of detect and calibrate refuse them too
        _one_line(*run_cli(["detect", str(work / f"{name}.csv")])[::2], 2)


def test_calibrate_refuses_pressures_beyond_the_gauge_and_unphysical_fits(work):
    p = _press_log(work / "press.csv")
    lines = p.read_text().splitlines()
    t, pk, x = lines[40].split(",")
    lines[40] = f"{t},-1000000000.0,{x}"
    (work / "neg.csv").write_text("\n".join(lines) + "\n")
    code, _, err = run_cli(["calibrate", str(work / "neg.csv"), "--write", str(work / "f.toml")])
    _one_line(code, err, 2)
    assert not (work / "f.toml").exists()


def test_calibrate_fits_several_logs_jointly_or_refuses(work):
    a = _press_log(work / "a.csv", seed=1)
    b = _press_log(work / "b.csv", seed=2)
    code, _, err = run_cli(["calibrate", str(a), str(b), "--write", str(work / "joint.toml")])
    assert code == 0, err
    text = (work / "joint.toml").read_text()
    assert "inf" not in text and "nan" not in text
    k = float(text.split("bulk_modulus_kpa = ")[1].split()[0])
    lo, hi = (float(v) for v in text.split("bulk_modulus_kpa = ")[1].split("[")[1].split("]")[0].split(","))
    assert lo <= 11.5 <= hi and abs(k - 11.5) < 0.5  # the presses' K (11.5 kPa, the log's own law) inside
    c = _press_log(work / "c.csv", k=23e3, seed=3)  # another fingertip: twice as stiff
    code, _, err = run_cli(["calibrate", str(a), str(c), "--write", str(work / "bad.toml")])
    _one_line(code, err, 2)
    assert not (work / "bad.toml").exists()


def test_validate_refuses_rates_and_slips_that_cannot_finish(work):
    pytest.importorskip("mujoco")
    pen = str(PROBLEMS / "stu_fountain_pen.toml")
    for flag, v in (
        ("--rate-n-per-s", "1e-9"),
        ("--rate-n-per-s", "1e-3"),
        ("--slip-mm", "1e-9"),
        ("--slip-mm", "0.1"),
    ):
        code, _, err = run_cli(["validate", pen, flag, v])
        _one_line(code, err, 2)
