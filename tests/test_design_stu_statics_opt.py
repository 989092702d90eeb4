"""The CasADi + IPOPT design optimisation on the full statics: its optimum is no worse than the best grid point
around it, every design scored by the study's model (StaticsHolding), not by the NLP (issue 26, point 3)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from graspopt.design.study import parse_study

MUS = [0.35, 0.5]
SETTINGS = parse_study(
    {
        "kind": "stu-geometry",
        "settings": {"vacuum_kpa": 40},
        "objects": [{"name": "tinfoil", "mu": 0.35}, {"name": "polyethylene", "mu": 0.5}],
    }
).settings
BASE = {
    "s": 0.0337,
    "theta": 2.05,
    "length": 0.1013,
    "l_end": 0.0187,
    "root_bend_length": 0.007,
    "cup_radius": 0.005,
    "cup_pitch": 0.0153,
}
THETAS = (2.0, 2.05, 2.1)
L_ENDS = (0.0171, 0.0187, 0.0203, 0.0219)


@pytest.mark.slow
def test_statics_optimum_is_no_worse_than_the_grid_around_it():
    """The default (peak) formulation converges (measured: Solve_Succeeded in 38 iterations, size ratio 39.42 against
    the grid's 38.74, re-scored 0.18909 N against 0.18890 N kept). The epigraph formulation (the strokes and forces
    as variables) did not on this problem: from this start it stopped at 60 iterations, ratio 40.99, holding
    0.1865 N, unverified; its optimum lies on the kink of the hold where the skin's contacts change."""
    from graspopt.design.stu.geometry import closed_forms
    from graspopt.design.stu.optimize_statics import optimise_statics, rescore

    def closed(x):
        p = {**{k: np.array([v]) for k, v in x.items()}, "cup_sets": np.array([4.0])}
        st = SETTINGS
        d = closed_forms(p, MUS, vacuum=40e3, fn_max=5.0, fn_max_sohe=0.0, k_end=st.k_end, k_pitch=st.k_pitch)
        return float(d.size_ratio[0]), float(d.r_sohe[0]) >= st.k_seal * x["cup_radius"] and bool(d.feasible[0])

    grid = []
    for th, le in itertools.product(THETAS, L_ENDS):
        x = {**BASE, "theta": th, "l_end": le}
        r, feasible = closed(x)
        if feasible:  # the study's checks (the tip cup seals on R^SOHE: l_end >= 18.72 mm here)
            grid.append((x, r, rescore(SETTINGS, MUS, x, 4)["holding_force_n"]))
    assert 2 <= len(grid) < len(THETAS) * len(L_ENDS)
    holds = sorted(h for _, _, h in grid)
    hold_min = 0.99 * holds[len(holds) // 2]  # below the median: some grid points hold it, some do not
    ok = [g for g in grid if g[2] >= hold_min]
    x0, r0, _ = max(ok, key=lambda g: g[1])
    bounds = {k: (v, v) for k, v in BASE.items()}
    bounds["theta"] = (min(THETAS), max(THETAS))
    bounds["l_end"] = (min(L_ENDS), max(L_ENDS))
    run = optimise_statics(SETTINGS, MUS, x0, 4, bounds, hold_min, max_iter=60)
    assert run["formulation"] == "peak"
    assert run["ipopt_success"], run["ipopt_status"]
    assert run["verified"], run
    # the study's model (its own stroke choice and the formation check) on the optimum, and the closed-form ratio
    assert run["rescored_holding_n"]["holding_force_n"] >= hold_min
    assert run["size_ratio"] >= r0 * (1 - 1e-9)
    assert run["size_ratio"] >= max(r for _, r, h in grid if h >= hold_min) * (1 - 1e-9)
    print("grid best", r0, "optimum", run["size_ratio"], run["params"], run["seconds"], "s")


@pytest.mark.slow
def test_statics_study_optimises_on_the_full_statics(tmp_path):
    """``method = "statics"``: the study's optimised design comes from the full-statics NLP; its reported holding
    forces are StaticsHolding's on that design (recomputed here), and it is no worse than the best grid point.
    θ = 1.9 holds more than Table 2 at R_max, 2.2 less: the optimum lies between, where R_max holds Table 2's force."""
    from graspopt.design.runner import run_study
    from graspopt.design.stu.optimize_statics import rescore
    from graspopt.design.stu.params import si_params

    d = {
        "kind": "stu-geometry",
        "parameters": {
            "s_mm": 33.7,
            "theta_rad": [1.9, 2.2],
            "length_mm": 101.3,
            "l_end_mm": 20.3,
            "cup_sets": 4,
            "cup_pitch_mm": 15.3,
        },
        "settings": {"vacuum_kpa": 40, "method": "statics", "optimise": True},
        "objects": [{"name": "tinfoil", "mu": 0.35}],
    }
    r = run_study(parse_study(d), tmp_path / "o", executor="serial", plots=False)
    opt = r.summary["optimised"]
    assert opt["status"] == "ok" and "full statics" in opt["method"]
    si = si_params(opt["params"])
    n = int(si.pop("cup_sets"))
    again = rescore(SETTINGS, [0.35], si, n)
    assert opt["outputs"]["hold_bohe_max_n"] == pytest.approx(again["bohe_rmax"], rel=1e-9)
    assert opt["outputs"]["holding_force_n"] == pytest.approx(again["holding_force_n"], rel=1e-9)
    assert opt["outputs"]["size_ratio"] >= r.summary["best"]["outputs"]["size_ratio"] * (1 - 1e-9)
    assert opt["outputs"]["holding_force_n"] >= r.summary["hold_min_n"]
    assert 1.9 < opt["params"]["theta_rad"] < 2.2
