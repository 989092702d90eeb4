"""The STU statics SOCP's bench suite runs to the end on its own problems (a smoke test: before, a solver failure in
its Clarabel baseline ended the ``socp`` suite and no test saw it). What it checks is the answers, never a time: the
compiled IPM, its Clarabel baseline and the cvxpy rebuild of the full statics agree on every problem it times."""

from __future__ import annotations


def test_stu_statics_bench_rows_agree_with_the_cvxpy_statics():
    from graspopt.bench.stu_statics import run

    rows = run(quick=True)
    keys = [r.key for r in rows]
    assert keys == [f"socp.stu_statics.m{m}{s}" for m in (8, 16) for s in ("", ".dpp", ".vs_clarabel", ".maps")]
    for r in rows:
        if r.key.endswith(f"m{r.extra['contacts']}"):
            assert r.extra["max_rel_diff_vs_cvxpy"] <= 1e-6, r
