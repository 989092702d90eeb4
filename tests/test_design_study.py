"""Study files, grids and the resumable results store (serial runs; Dask is in test_design_dask.py)."""

from __future__ import annotations

import json
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from graspopt.cli import main
from graspopt.design.evaluator import Batch, Evaluator, Output
from graspopt.design.grid import n_points, point_values
from graspopt.design.runner import run_study
from graspopt.design.store import RESULTS
from graspopt.design.study import load_study, parse_study
from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec, quantity, spec, text

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "problems" / "studies"

SMALL = """
name = "small STU"
kind = "stu-geometry"

[parameters]
s_mm = [35, 250]                      # 250 mm: the tips cannot meet (eq. 4 has no root) -> failed points
theta_rad = { lo = 1.8, hi = 2.4, n = 4 }
l_end_mm = { lo = 6, hi = 18, step = 6 }
cup_sets = [2, 4]
cup_radius_mm = [4, 5]

[settings]
optimise = false
method = "paper"                      # the runner's mechanics on the fast screening model

[[objects]]
name = "A4 paper"
mu = 0.4

[[objects]]
mu = 0.8
"""


def write(tmp_path: Path, text: str, name: str = "study.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def small(tmp_path: Path):
    return load_study(write(tmp_path, SMALL))


def assert_same_tables(a, b, tol: float = 1e-12) -> None:
    """Same points, status, errors, and every column equal to ``tol`` (relative) with equal NaN patterns."""
    assert np.array_equal(a.point, b.point)
    assert list(a.status) == list(b.status)
    assert a.error == b.error
    for k in a.columns:
        x, y = a[k], b[k]
        assert np.array_equal(np.isnan(x), np.isnan(y)), k
        f = np.isfinite(x)
        np.testing.assert_allclose(x[f], y[f], rtol=tol, atol=0, err_msg=k)


def test_every_shipped_study_file_loads():
    files = sorted(STUDIES.glob("*.toml"))
    assert {f.stem for f in files} >= {"stu_geometry", "fluid_fingertip", "sheet_stiffness"}
    for f in files:
        st = load_study(f)
        assert n_points(st) >= 1


def test_grid_order_ranges_and_defaults(tmp_path):
    st = small(tmp_path)
    assert n_points(st) == 2 * 4 * 3 * 2 * 2
    ax = {a.key: a for a in st.axes}
    assert ax["theta_rad"].values == pytest.approx((1.8, 2.0, 2.2, 2.4), abs=1e-15)
    assert ax["l_end_mm"].values == (6.0, 12.0, 18.0)
    assert ax["length_mm"].values == (100.0,)  # not swept: Table 2 default
    v = point_values(st, [0, 1, n_points(st) - 1])
    # C order: the last parameter (cup_pitch_mm, fixed) then cup_radius_mm vary fastest
    assert v["cup_radius_mm"].tolist() == [4.0, 5.0, 5.0]
    assert v["s_mm"].tolist() == [35.0, 35.0, 250.0]


def test_random_sampling_is_seeded_and_within_bounds(tmp_path):
    text = SMALL + '\n[run]\nsampling = "random"\nsamples = 50\nseed = 3\n'
    st = load_study(write(tmp_path, text))
    a = point_values(st, np.arange(50))
    b = point_values(load_study(write(tmp_path, text, "again.toml")), np.arange(50))
    for k in a:
        assert np.array_equal(a[k], b[k])
    assert np.all((a["theta_rad"] >= 1.8) & (a["theta_rad"] <= 2.4))
    assert set(a["cup_sets"]) <= {2.0, 4.0}


@pytest.mark.parametrize(
    ("edit", "key", "words"),
    [
        (lambda d: d.update(colour="red"), "colour", "unknown top-level key"),
        (lambda d: d.update(kind="nope"), "kind", "expected one of"),
        (lambda d: d["parameters"].update(wingspan_mm=3), "wingspan_mm", "unknown design parameter"),
        (lambda d: d["parameters"].update(theta_rad=4.0), "theta_rad", "expected a number in rad"),
        (lambda d: d["parameters"].update(theta_rad={"lo": 2.0, "hi": 1.0, "n": 3}), "theta_rad", "lo <= hi"),
        (lambda d: d["parameters"].update(theta_rad={"lo": 1.0, "hi": 2.0}), "theta_rad", "one of n"),
        (lambda d: d["parameters"].update(theta_rad={"lo": 1.0, "hi": 2.0, "n": 0}), "theta_rad.n", "integer"),
        (lambda d: d["parameters"].update(cup_sets=[2, 2.5]), "cup_sets", "an integer"),
        (lambda d: d["parameters"].update(s_mm="wide"), "s_mm", "expected a number"),
        (lambda d: d["settings"].update(vacuum_kpa=500), "vacuum_kpa", "(0, 101.325]"),
        (lambda d: d["settings"].update(turbo=True), "turbo", "unknown key"),
        (lambda d: d["objects"][0].update(mu=-1), "mu", "expected a number"),
        (lambda d: d.update(objects=[]), "objects", "at least one"),
        (lambda d: d.update(run={"sampling": "sobol"}), "sampling", "'grid', 'random'"),
    ],
)
def test_bad_study_files_name_file_and_key(tmp_path, edit, key, words):
    d = tomllib.loads(SMALL)
    edit(d)
    f = str(tmp_path / "bad.toml")
    with pytest.raises(InvalidInput) as e:
        parse_study(d, file=f)
    assert e.value.key == key
    assert f in str(e.value) and words in str(e.value)


def test_cli_bad_study_exits_2(tmp_path, capsys):
    p = write(tmp_path, SMALL.replace("theta_rad = {", "theta_deg = {"))
    assert main(["study", str(p), "--workers", "0", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert str(p) in err and "theta_deg" in err


def test_failing_points_are_recorded_and_do_not_stop_the_study(tmp_path):
    st = small(tmp_path)
    r = run_study(st, tmp_path / "out", executor="serial", plots=False, format="csv")
    t = r.table
    assert r.complete and len(t) == n_points(st)
    bad = t["s_mm"] == 250.0
    assert r.n_failed == int(bad.sum()) == n_points(st) // 2
    assert all("fingertips cannot meet" in e for e, b in zip(t.error, bad, strict=True) if b)
    assert np.all(np.isnan(t["size_ratio"][bad])) and np.all(t.status[~bad] == "ok")
    rows = (tmp_path / "out" / RESULTS).read_text().splitlines()
    assert len(rows) == 1 + n_points(st) and "failed" in rows[-1]


def test_resume_after_interruption_computes_only_the_rest(tmp_path):
    st = small(tmp_path)
    ref = run_study(st, tmp_path / "ref", executor="serial", plots=False).table
    # 1) stop after k points
    part = run_study(st, tmp_path / "out", executor="serial", limit=20, plots=False, format="csv")
    assert part.n_computed == 20 and not part.complete

    # 2) an interruption in the middle of the next run (the progress callback raises)
    def interrupt(done: int, todo: int) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(st, tmp_path / "out", executor="serial", progress=interrupt, plots=False, format="csv")
    done_before = len(part.table)
    # 3) a row cut in half by a crash is dropped on reopening
    with (tmp_path / "out" / RESULTS).open("a") as fh:
        fh.write("999,ok,,35.0,2.")
    rest = run_study(st, tmp_path / "out", executor="serial", plots=False, format="csv")
    assert rest.n_skipped > done_before  # the interrupted run kept what it finished
    assert rest.n_skipped + rest.n_computed == n_points(st)
    assert rest.complete
    assert_same_tables(rest.table, ref, tol=0.0)
    again = run_study(st, tmp_path / "out", executor="serial", plots=False, format="csv")
    assert again.n_computed == 0 and again.n_skipped == n_points(st)


def test_results_of_another_study_are_refused(tmp_path):
    st = small(tmp_path)
    run_study(st, tmp_path / "out", executor="serial", limit=3, plots=False)
    other = load_study(
        write(
            tmp_path,
            SMALL.replace("vacuum_kpa", "x").replace("optimise = false", "vacuum_kpa = 50\noptimise = false"),
            "o.toml",
        )
    )
    with pytest.raises(InvalidInput, match="another study"):
        run_study(other, tmp_path / "out", executor="serial", plots=False)


def test_cli_json_summary_and_plot(tmp_path, capsys):
    p = write(tmp_path, SMALL.replace("optimise = false", "optimise = true"))
    out = tmp_path / "o"
    assert main(["study", str(p), "--workers", "0", "--out", str(out), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_points"] == 96 and d["n_failed"] == 48 and d["out"] == str(out)
    assert set(d["best"]) == {"point", "params", "outputs"}
    assert d["summary"]["optimised"]["status"] == "ok"
    assert (out / "pareto.png").stat().st_size > 0
    # the text summary of a resumed run
    assert main(["study", str(p), "--workers", "0", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "96/96 points (0 computed now, 96 resumed), 48 failed" in text and "Pareto front" in text


def test_studies_readme_documents_every_key():
    from dataclasses import fields

    from graspopt.io.schema import _meta, spec_class

    text = (STUDIES / "README.md").read_text()
    for kind in ("stu-geometry", "fluid-fingertip", "sheet-stiffness"):
        for sec in ("study-design", "study-settings", "study-object"):
            for f in fields(spec_class(sec, kind)):
                assert f"`{_meta(f).key}`" in text, (kind, sec, _meta(f).key)


def test_objectives_and_constraints_select_without_recomputing(tmp_path):
    st = small(tmp_path)
    out = tmp_path / "out"
    run_study(st, out, executor="serial", plots=False)
    text = SMALL + '\n[objectives]\nbest = "holding_force_n"\n\n[constraints]\nsize_ratio = { min = 50 }\n'
    st2 = load_study(write(tmp_path, text, "c.toml"))
    assert st2.fingerprint() == st.fingerprint()  # selection is not part of the results
    again = run_study(st2, out, executor="serial", plots=False)
    assert again.n_computed == 0
    t = again.table
    m = t.ok & (t["feasible"] == 1.0) & (t["size_ratio"] >= 50)
    assert again.summary["best"]["outputs"]["holding_force_n"] == pytest.approx(
        np.nanmax(t["holding_force_n"][m]), rel=1e-6, abs=1e-12
    )
    assert again.summary["best"]["outputs"]["size_ratio"] >= 50
    assert all(f["size_ratio"] >= 50 for f in again.summary["front"])


@pytest.mark.parametrize(
    ("extra", "key"),
    [
        ('[objectives]\nbest = "speed"\n', "best"),
        ('[objectives]\nbest = "size_ratio"\nsense = "up"\n', "sense"),
        ("[constraints]\nwingspan = { min = 1 }\n", "wingspan"),
        ("[constraints]\nsize_ratio = { least = 1 }\n", "size_ratio"),
        ("[constraints]\nsize_ratio = { min = 5, max = 1 }\n", "size_ratio"),
    ],
)
def test_bad_objectives_and_constraints(tmp_path, extra, key):
    p = write(tmp_path, SMALL + "\n" + extra)
    with pytest.raises(InvalidInput) as e:
        load_study(p)
    assert e.value.key == key and str(p) in str(e.value)


# ---- an evaluator that raises for a whole batch: the runner isolates the bad points one by one


@dataclass(frozen=True)
class _ToyDesign(Spec):
    x: float = quantity("x", None, lo=-10, hi=10, default=0.0)


@dataclass(frozen=True)
class _ToyNothing(Spec):
    name: str = text("name", default="")


class _Raising(Evaluator):
    kind = "test-raising"
    outputs = (Output("y", "x squared", "min"),)

    def evaluate(self, params):
        x = params["x"]
        if np.any(x > 2):
            raise ValueError(f"x = {float(x.max()):g} > 2 is not allowed")
        return Batch({"y": x**2})


def test_a_raising_batch_is_evaluated_point_by_point(tmp_path, monkeypatch):
    from graspopt.design import study as study_mod
    from graspopt.design.evaluator import _EVALUATORS

    spec("study-design", "test-raising")(_ToyDesign)
    spec("study-settings", "test-raising")(_ToyNothing)
    spec("study-object", "test-raising")(_ToyNothing)
    monkeypatch.setitem(study_mod.STUDY_KINDS, "test-raising", __name__)
    monkeypatch.setitem(_EVALUATORS, "test-raising", _Raising)
    st = parse_study(
        {"kind": "test-raising", "parameters": {"x": {"lo": -1, "hi": 4, "n": 6}}, "run": {"chunk_size": 6}}
    )
    r = run_study(st, tmp_path / "o", executor="serial", plots=False)
    t = r.table
    assert t["x"].tolist() == [-1.0, 0.0, 1.0, 2.0, 3.0, 4.0]
    assert t.status.tolist() == ["ok"] * 4 + ["failed"] * 2
    assert t["y"][:4].tolist() == [1.0, 0.0, 1.0, 4.0] and np.all(np.isnan(t["y"][4:]))
    assert t.error[4] == "ValueError: x = 3 > 2 is not allowed"
    assert r.summary["best"]["params"] == {"x": 0.0}  # the default summary: least y


def test_retry_failed_recomputes_only_the_failures(tmp_path):
    st = small(tmp_path)
    first = run_study(st, tmp_path / "o", executor="serial", plots=False)
    again = run_study(st, tmp_path / "o", executor="serial", plots=False, retry_failed=True)
    assert again.n_computed == first.n_failed == 48
    assert len(again.table) == n_points(st)  # a point recorded twice keeps its last row
    assert_same_tables(again.table, first.table, tol=0.0)
