"""STU geometry study: the vectorised closed forms against graspopt.mechanics.stu.geometry (an independent scalar
implementation), the holding-force maximiser, the Pareto front, the SOCP path and the optimisation."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from graspopt.design.stu import geometry as stu
from graspopt.design.study import parse_study, study_settings
from graspopt.mechanics.stu import geometry as M

MUS = (0.35, 0.8)


def random_designs(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "s": rng.uniform(0.02, 0.06, n),
        "theta": rng.uniform(1.4, 2.8, n),
        "length": rng.uniform(0.08, 0.12, n),
        "l_end": rng.uniform(0.006, 0.03, n),
        "root_bend_length": rng.uniform(0.004, 0.02, n),
        "cup_sets": rng.integers(1, 7, n).astype(float),
        "cup_radius": rng.uniform(0.003, 0.008, n),
        "cup_pitch": rng.uniform(0.006, 0.02, n),
    }


def geometry(p, i) -> M.HandGeometry:
    return M.HandGeometry(
        s=p["s"][i],
        theta=p["theta"][i],
        length=p["length"][i],
        l_end=p["l_end"][i],
        root_bend_length=p["root_bend_length"][i],
    )


def test_table2_sizes_match_the_paper():
    d = stu.closed_forms(
        {k: np.array([v]) for k, v in stu.TABLE2.items()}, MUS, vacuum=40e3, fn_max=5.0, fn_max_sohe=0.0
    )
    # paper 3, Sec. 4: R_max^BOHE = 177 mm, R_min^BOHE = 74 mm, R^SOHE = 4 mm (rounded to the mm)
    assert d.r_max_bohe[0] * 1e3 == pytest.approx(177, abs=0.5)
    assert d.r_min_bohe[0] * 1e3 == pytest.approx(74, abs=0.5)
    # R^SOHE: the paper states "4 mm" but not l_x2; with the round 7 mm default (not fitted) eq. (5)
    # must land within that statement's rounding
    assert d.r_sohe[0] * 1e3 == pytest.approx(4.0, abs=0.5)
    assert d.size_ratio[0] > 40  # Sec. 5 (2): "the grasping size ratio ... is beyond 40"
    # alpha, eq. (14), recomputed here: r = 2 l_x2 / (theta + beta), alpha = 2 atan(r / (l - l_x2)).
    # The paper's Sec. 4.2 value 0.134 rad is not reproduced (0.120 rad at l_x2 = 7 mm; l_x2 is not given).
    g = M.HandGeometry()
    r = 2 * g.root_bend_length / (g.theta + M.sohe_tip_angle(g))
    assert d.alpha[0] == pytest.approx(2 * math.atan(r / (g.length - g.root_bend_length)), rel=1e-12)


def test_vectorised_geometry_matches_the_scalar_model():
    p = random_designs(400)
    d = stu.closed_forms(p, MUS, vacuum=40e3, fn_max=5.0, fn_max_sohe=0.0)
    n_checked = 0
    for i in range(400):
        if p["l_end"][i] + p["root_bend_length"][i] >= p["length"][i]:
            continue
        g = geometry(p, i)
        assert d.r_max_bohe[i] == pytest.approx(M.r_max_bohe(g), rel=1e-12)
        assert d.r_min_bohe[i] == pytest.approx(M.r_min_bohe(g), rel=1e-12)
        try:
            rs = M.r_sohe(g)
        except Exception:
            assert not d.solvable[i]
            continue
        assert d.solvable[i]
        assert d.r_sohe[i] == pytest.approx(rs, rel=1e-12)
        assert d.alpha[i] == pytest.approx(M.sohe_alpha(g), rel=1e-12)
        n_checked += 1
    assert n_checked > 300


def test_unsolvable_eq4_is_flagged():
    p = {k: np.array([v, v]) for k, v in stu.TABLE2.items()}
    p["s"] = np.array([0.035, 0.25])  # s/2 = 125 mm > l - l_x2: the tips cannot meet
    d = stu.closed_forms(p, MUS, vacuum=40e3, fn_max=5.0, fn_max_sohe=0.0)
    assert d.solvable.tolist() == [True, False]
    with pytest.raises(Exception, match="cannot meet"):
        M.r_sohe(M.HandGeometry(s=0.25))


def test_holding_force_is_the_max_over_the_push_of_min_f1_f2():
    """Against the scalar F1 (11)/(16) and F2 (13)/(18) at the chosen push, and a dense scan of the push."""
    p = random_designs(60, seed=1)
    vac, fmax = 40e3, 5.0
    d = stu.closed_forms(p, MUS, vacuum=vac, fn_max=fmax, fn_max_sohe=1.0, per_object=True)
    least = stu.closed_forms(p, MUS, vacuum=vac, fn_max=fmax, fn_max_sohe=1.0)
    np.testing.assert_array_equal(least.hold_cases[:, 0, :], d.hold_cases.min(axis=1))  # monotone in mu
    for i in np.flatnonzero(d.solvable)[:40]:
        g = geometry(p, i)
        n = int(p["cup_sets"][i])
        S = np.pi * p["cup_radius"][i] ** 2
        phis = [
            M.bohe_contact_angles(g, g.l_end, n),
            M.bohe_contact_angles(g, M.r_min_bohe(g) * g.theta / 2, n),
            np.array([M.sohe_alpha(g) / 2]),
        ]
        for c, k in itertools.product(range(3), range(len(MUS))):
            cap = 1.0 if c == 2 else fmax

            def h(fn, c=c, k=k, S=S, phis=phis):
                f1 = M.f1_max(MUS[k], fn, vac, S, phis[c])
                f2 = M.f2_max(MUS[k], fn, vac, S, phis[c])
                return 0.0 if not np.isfinite(f2) else max(min(f1, f2), 0.0)

            got = d.hold_cases[c, k, i]
            assert got == pytest.approx(h(d.fn_cases[c, k, i]), rel=1e-12, abs=1e-12)
            scan = max(h(x) for x in np.linspace(0.0, cap, 101))
            assert scan <= got * (1 + 1e-12) + 1e-12


def test_pareto_front_against_brute_force():
    rng = np.random.default_rng(2)
    x = np.round(rng.uniform(0, 10, 300), 1)  # ties on purpose
    y = np.round(rng.uniform(0, 10, 300), 1)
    y[::17] = np.nan
    front = set(stu.pareto_front(x, y).tolist())
    ok = np.isfinite(x) & np.isfinite(y)
    brute = {i for i in np.flatnonzero(ok) if not np.any(ok & (x >= x[i]) & (y >= y[i]) & ((x > x[i]) | (y > y[i])))}
    # duplicates of a front point: the front keeps one of them
    assert front <= brute
    assert {(x[i], y[i]) for i in front} == {(x[i], y[i]) for i in brute}


STUDY = {
    "kind": "stu-geometry",
    "parameters": {
        "s_mm": [30, 50],
        "theta_rad": {"lo": 1.8, "hi": 2.6, "n": 5},
        "length_mm": [100, 120],
        "l_end_mm": [12, 15, 18],
        "cup_sets": [3, 4],
        "cup_radius_mm": [5, 6],
        "cup_pitch_mm": 12,
    },
    "settings": {"vacuum_kpa": 40, "method": "paper"},  # the paper's forms (checked against the scalar model)
    "objects": [{"name": "A4 paper", "mu": 0.4}, {"name": "tinfoil", "mu": 0.35}],
}


def test_study_beats_table2_and_optimisation_improves_on_the_best_grid_point(tmp_path):
    from graspopt.design.runner import run_study

    st = parse_study(STUDY)
    r = run_study(st, tmp_path / "o", executor="serial", plots=False)
    s = r.summary
    ref = s["reference"]["outputs"]
    g2 = M.HandGeometry()  # the scalar model (another code path than the vectorised study)
    assert ref["size_ratio"] == pytest.approx(M.r_max_bohe(g2) / M.r_sohe(g2), rel=1e-9)
    assert ref["size_ratio"] > 40  # paper 3, Sec. 5 (2)
    best = s["best"]["outputs"]
    assert s["beats_table2"] and best["size_ratio"] > ref["size_ratio"]
    assert best["holding_force_n"] >= ref["holding_force_n"] - 1e-9
    opt = s["optimised"]
    assert opt["status"] == "ok" and opt["ipopt_status"] == "Solve_Succeeded"
    # re-scored with the closed forms: feasible, holds Table 2's force (1e-6 relative), better ratio
    assert opt["outputs"]["feasible"] == 1.0
    assert opt["outputs"]["holding_force_n"] >= ref["holding_force_n"]
    assert opt["outputs"]["size_ratio"] > best["size_ratio"] * 1.01
    for k, (lo, hi) in s["bounds"].items():
        if k in opt["params"]:
            assert lo - 1e-6 <= opt["params"][k] <= hi + 1e-6, k
    # the front: non-dominated and sorted by size ratio
    f = s["front"]
    assert [a["size_ratio"] for a in f] == sorted(a["size_ratio"] for a in f)
    assert all(a["holding_force_n"] >= b["holding_force_n"] for a, b in itertools.pairwise(f))


def test_socp_holding_agrees_with_cvxpy_rebuild_and_is_monotone_in_mu():
    from graspopt.design.stu.socp import SOCPHolding

    st = study_settings("stu-geometry", {"method": "socp"})
    p = {k: np.array([v]) for k, v in stu.TABLE2.items()}
    d = stu.closed_forms(p, MUS, vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    fast = SOCPHolding(st, [0.4]).cases(p, d)
    ref = SOCPHolding(st, [0.4], method="cvxpy-rebuild").cases(p, d)
    np.testing.assert_allclose(fast, ref, rtol=1e-6)
    more = SOCPHolding(st, [0.8]).cases(p, d)
    assert np.all(more >= fast * (1 - 1e-7))
    # SOHE (one set per tip at alpha/2) by hand with the suction counted once (tests/test_socp_suction.py): the
    # lip's compression c = mu (F + 2PS) bounds friction, the net push is F; per direction its own push F in
    # [0, fn_max]: F1 = 2 (c cos phi - F sin phi); F2 = 2 sqrt(c² - b²) with b = F tan phi (the z balance)
    d04 = stu.closed_forms(p, [0.4], vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    phi = 0.5 * float(d04.alpha[0])
    q = 2.0 * st.vacuum * np.pi * float(p["cup_radius"][0]) ** 2
    F = np.linspace(0.0, st.fn_max_sohe, 200001)
    c = 0.4 * (F + q)
    f1 = np.max(2.0 * (c * np.cos(phi) - F * np.sin(phi)))
    f2 = np.max(2.0 * np.sqrt(np.maximum(c**2 - (F * np.tan(phi)) ** 2, 0.0)))
    assert fast[2, 0, 0] == pytest.approx(min(f1, f2), rel=1e-5)


def test_statics_holding_is_the_planners_certificate(tmp_path):
    """method = "statics": Table 2's holding at R_min^BOHE equals the planner's worst-direction force for
    the same hand, object, vacuum and set (a problem file through graspopt.plan: another code path),
    and grows with friction."""
    import graspopt
    from graspopt.design.stu.statics import StaticsHolding

    st = study_settings("stu-geometry", {"method": "statics"})
    p = {k: np.array([v]) for k, v in stu.TABLE2.items()}
    d = stu.closed_forms(p, [0.4], vacuum=st.vacuum, fn_max=st.fn_max, fn_max_sohe=st.fn_max_sohe)
    low = StaticsHolding(st, [0.4]).cases(p, d)
    radius = float(d.r_min_bohe[0]) * (1 + 1e-6)
    f = tmp_path / "rmin.toml"
    f.write_text(
        '[gripper]\nkind = "stu-hand"\n'
        f'[object]\nkind = "cylinder"\nradius_mm = {radius * 1e3!r}\nmass_g = 0\nfriction = 0.4\n'
        '[task]\nkind = "half-enveloping"\nrequired_force_n = 0.01\nsafety_factor = 1\nvacuum_kpa = 40\n'
        "lip_shear = false\nskin_friction = false\n"
        "gravity = false\n"
    )
    plan = graspopt.plan(graspopt.load_problem(f))
    assert low[1, 0, 0] == pytest.approx(plan.values["resistible_force_n"], rel=1e-6)
    high = StaticsHolding(st, [0.8]).cases(p, d)
    assert np.all(high >= low * (1 - 1e-7))
