"""Demo step: a small STU design study, run serially and on a local cluster of 2 worker processes, then optimised."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np

from graspopt.demo import DemoResult

NAME = "study"
TITLE = "Design study: which STU hand geometry covers the widest range of object sizes and still holds"
ORDER = 70

STUDY = {
    "name": "demo STU geometry",
    "kind": "stu-geometry",
    "parameters": {
        "s_mm": [20, 35, 50],
        "theta_rad": {"lo": 1.8, "hi": 2.6, "n": 9},
        "length_mm": [80, 100, 120],
        "l_end_mm": {"lo": 9, "hi": 21, "step": 3},
        "cup_sets": [2, 4, 6],
        "cup_radius_mm": [4, 5, 6],
        "cup_pitch_mm": [12, 16],
    },
    "settings": {"vacuum_kpa": 40, "method": "paper"},  # the screening model: seconds for the whole grid
    "objects": [
        {"name": "A4 paper", "mu": 0.4},
        {"name": "polyethylene", "mu": 0.5},
        {"name": "silica gel", "mu": 0.8},
        {"name": "tinfoil", "mu": 0.35},
    ],
}


def _weakest(out: dict) -> str:
    """Which size sets a design's holding force (the least of its three cases)."""
    cases = {"hold_bohe_max_n": "R_max of BOHE", "hold_bohe_min_n": "R_min of BOHE", "hold_sohe_n": "R_min of SOHE"}
    vals = {k: out.get(k) for k in cases if isinstance(out.get(k), float) and np.isfinite(out[k])}
    if not vals:
        return ""
    k = min(vals, key=vals.get)
    return f" (set by the weakest size, {cases[k]})"


def run(out_dir: Path) -> DemoResult:
    import matplotlib

    matplotlib.use("Agg")
    from graspopt.design.runner import run_study
    from graspopt.design.study import parse_study

    study = parse_study(STUDY)
    base = Path(out_dir) / "study"
    for sub in ("serial", "dask"):
        shutil.rmtree(base / sub, ignore_errors=True)
    t0 = time.perf_counter()
    serial = run_study(study, base / "serial", executor="serial")
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    dask = run_study(study, base / "dask", executor="dask", workers=2, plots=False)
    t_dask = time.perf_counter() - t0
    diff = 0.0
    for k in serial.table.columns:
        a, b = serial.table[k], dask.table[k]
        f = np.isfinite(a)
        same_nan = bool(np.array_equal(np.isnan(a), np.isnan(b)))
        diff = max(diff, float(np.max(np.abs(a[f] - b[f]) / np.maximum(1.0, np.abs(a[f])))) if f.any() else 0.0)
        if not same_nan:
            diff = float("inf")
    s = serial.summary
    ref = s["reference"]["outputs"]
    best = s["best"]["outputs"] if s.get("best") else None
    opt = s.get("optimised", {})
    feasible = int(np.nansum(serial.table["feasible"])) if "feasible" in serial.table.columns else None
    lines = [
        f"{serial.n_points} hand designs (a grid over root distance s, opening angle theta, finger length l, tip "
        "length l_end, cup sets, cup radius and pitch), each scored on 4 surfaces (friction 0.35 to 0.8) at 3 object "
        f"sizes (R_max and R_min of BOHE, R_min of SOHE) at a vacuum of 40 kPa with the paper's forces-only forms (a "
        "screening model; a study's default is the planner's full statics): serially in {t_serial:.2f} s, on a "
        f"2-worker Dask cluster in {t_dask:.2f} s (cluster start included); the two results are identical "
        f"(largest relative difference {diff:.1e})"
        + (
            ""
            if feasible is None
            else f"; {feasible} designs pass the study's feasibility checks, {serial.n_points - feasible} fail them and get no "
            "holding force"
        ),
        f"Table 2 design: size ratio {ref['size_ratio']:.1f}, holding force {ref['holding_force_n']:.2f} N"
        + _weakest(ref),
    ]
    if best:
        lines.append(
            f"best grid design with at least Table 2's holding force: size ratio {best['size_ratio']:.1f}, holding "
            f"force {best['holding_force_n']:.2f} N; the Pareto front has {s['front_size']} designs"
        )
    if opt.get("status") == "ok":
        p = opt["params"]
        lines.append(
            f"IPOPT (continuous optimisation from the best grid design): size ratio {opt['outputs']['size_ratio']:.1f} "
            f"(x{opt['improvement']:.2f} over the grid) at theta = {p['theta_rad']:.3f} rad, l = {p['length_mm']:.1f} mm, "
            f"l_end = {p['l_end_mm']:.2f} mm, cup radius {p['cup_radius_mm']:.2f} mm, {int(p['cup_sets'])} cup sets"
        )
    lines += [f"plot: {Path(p).name} (size ratio against holding force, the Pareto front marked)" for p in serial.plots]
    ok = diff <= 1e-12 and bool(s.get("beats_table2")) and opt.get("status") == "ok"
    return DemoResult(
        lines=lines,
        data={
            "n_points": serial.n_points,
            "serial_s": t_serial,
            "dask_s": t_dask,
            "max_rel_diff": diff,
            "reference": ref,
            "best": s.get("best"),
            "optimised": {k: opt.get(k) for k in ("status", "params", "outputs", "improvement")},
        },
        ok=ok,
        terms=["Dask", "size ratio", "holding force", "Pareto front"],
    )
