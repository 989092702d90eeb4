"""``graspopt bench --quick`` runs every suite to the end (a smoke run: no speed is asserted, speed lives in the
bench). A suite that raises is reported under ``failed`` instead of stopping the others; this catches that (the
``socp`` suite once failed on a changed STU cone layout and no test ran it). About 2 minutes on 2 cores."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest


@pytest.mark.slow
def test_every_bench_suite_runs_and_reports_keyed_finite_rows():
    from graspopt.bench import suites

    names = {m.NAME for m in suites()}
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from graspopt.cli import main; sys.exit(main())",
            "bench",
            "--quick",
            "--json",
        ],  # fmt: skip
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout)
    assert got["failed"] == [], got["failed"]
    rows = got["rows"]
    assert {r["suite"] for r in rows} == names  # every registered suite reported rows
    keys = [r["key"] for r in rows]
    assert all(isinstance(k, str) and k for k in keys)
    assert len(set(keys)) == len(keys), sorted(k for k in keys if keys.count(k) > 1)
    for r in rows:
        if r["value"] is None:  # NaN in JSON: only a row that says it was skipped in --quick
            assert "skipped" in r["name"], r["key"]
            continue
        assert isinstance(r["value"], float | int) and math.isfinite(r["value"]), r["key"]
        for k in ("baseline_value", "ratio"):  # a reference without a ratio (the bare interpreter's imports) is allowed
            assert r[k] is None or math.isfinite(r[k]), (r["key"], k)
