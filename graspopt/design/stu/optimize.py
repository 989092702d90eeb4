"""CasADi + IPOPT design optimisation of the STU hand, started from the best grid point.

Problem (continuous in every swept length/angle, the cup-set count ``n`` fixed per solve; one solve
per value of ``n`` on the grid, each from the best grid point with that ``n``)::

    maximise    log R_max^BOHE(x) - log R^SOHE(x, beta)                       (size ratio, eqs. 2, 5)
    over        x = (s, theta, l, l_end, l_x2, r_cup, pitch) within the study's [parameters] bounds,
                beta (eq. 4), one push F_k per case k (3 sizes x m objects), holding t
    subject to  eq. (4):  s/2 - r cos(theta/2) + r cos(beta/2) - (l - l_x2) sin(beta/2) = 0,
                          r = 2 l_x2 / (theta + beta)
                per case: 0 <= F_k <= F_N,max,   a_k - b_k >= 0,  a_k + b_k >= 0,
                          t <= 2 (a_k - b_k)            (F1, eqs. 11, 16)
                          t^2 <= 4 (a_k - b_k)(a_k + b_k)   (F2^2, eqs. 13, 18)
                t >= H  (the holding force to keep: Table 2's)
                the feasibility checks of :mod:`graspopt.design.stu.geometry` (cups fit, on the finger, the
                tip cup seals on R^SOHE, ...).

``a_k = u_k (F_k + q)``, ``b_k = v_k (F_k - q)`` with the sums ``u = mu Σcos phi_i``, ``v = Σ sin phi_i``
written out for the fixed ``n``. The epigraph form makes the non-smooth ``max_F min(F1, F2)`` smooth.
Every optimised design is re-scored with the vectorised closed forms (an independent computation);
the report gives both and keeps a solve only if the re-scored design is feasible, holds ``>= H``
(exactly: the NLP asks for ``t >= H (1 + 1e-7)`` to absorb IPOPT's 1e-9 tolerances) and beats its start.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from graspopt.design.stu.geometry import feasibility_rows
from graspopt.errors import SolverFailed

__all__ = ["optimise_design", "build_problem"]

log = logging.getLogger(__name__)

_ORDER = ("s", "theta", "length", "l_end", "root_bend_length", "cup_radius", "cup_pitch")
_KEY = {
    "s": "s_mm",
    "theta": "theta_rad",
    "length": "length_mm",
    "l_end": "l_end_mm",
    "root_bend_length": "root_bend_length_mm",
    "cup_radius": "cup_radius_mm",
    "cup_pitch": "cup_pitch_mm",
}
_SCALE = {
    "s": 1e-3,
    "theta": 1.0,
    "length": 1e-3,
    "l_end": 1e-3,
    "root_bend_length": 1e-3,
    "cup_radius": 1e-3,
    "cup_pitch": 1e-3,
}  # decision variables in mm / rad (rockit-style nominal scales)


def build_problem(
    settings: Any, mus: list[float], n: int, bounds: dict[str, tuple[float, float]], hold_min: float
) -> dict[str, Any]:
    """Build the NLP for ``n`` cup sets. ``bounds``: field → (lo, hi) in mm/rad. Returns the CasADi
    solver and index maps (``"solver"``, ``"lbx"``, ``"ubx"``, ``"lbg"``, ``"ubg"``, ``"n_cases"``)."""
    import casadi as ca

    P = float(settings.vacuum)
    X = ca.SX.sym("x", len(_ORDER))
    v = {k: X[i] * _SCALE[k] for i, k in enumerate(_ORDER)}
    beta = ca.SX.sym("beta")
    m = len(mus)
    n_cases = 3 * m
    F = ca.SX.sym("F", n_cases)
    t = ca.SX.sym("t")
    s, theta, length, l_end = v["s"], v["theta"], v["length"], v["l_end"]
    lx2, rc, pitch = v["root_bend_length"], v["cup_radius"], v["cup_pitch"]
    h = theta / 2
    sh, ch = ca.sin(h), ca.cos(h)
    r_max = (s / (2 * sh) + length - l_end) * ca.tan(h)
    r_min = (s + 2 * length * sh) / (2 * ch + theta * sh)
    rr = 2 * lx2 / (theta + beta)
    g4 = s / 2 - rr * ch + rr * ca.cos(beta / 2) - (length - lx2) * ca.sin(beta / 2)
    r_sohe = l_end * ca.tan(beta / 2)
    alpha = 2 * ca.atan(rr / (length - lx2))
    q = 2 * P * math.pi * rc**2

    def sums(dphi: Any) -> tuple[Any, Any]:
        c = sum(ca.cos(h - i * dphi) for i in range(n))
        sn = sum(ca.sin(h - i * dphi) for i in range(n))
        return c, sn

    if n > 1:
        cs = [sums(l_end / ((n - 1) * r_max)), sums(h / (n - 1))]  # at R_min: l_x / R = theta / 2
    else:
        cs = [sums(0), sums(0)]
    cs.append((ca.cos(alpha / 2), ca.sin(alpha / 2)))
    fmax = [settings.fn_max, settings.fn_max, settings.fn_max_sohe]
    g: list[Any] = [g4 * 1e3]
    lbg: list[float] = [0.0]
    ubg: list[float] = [0.0]
    lbF, ubF = [], []
    k = 0
    for c_i, (C, Sn) in enumerate(cs):
        for mu in mus:
            u, w = mu * C, Sn
            a = u * (F[k] + q)
            b = w * (F[k] - q)
            amb, apb = a - b, a + b
            g += [amb, apb, 2 * amb - t, amb * apb - t**2 / 4]
            lbg += [0.0, 0.0, 0.0, 0.0]
            ubg += [ca.inf, ca.inf, ca.inf, ca.inf]
            lbF.append(0.0)
            ubF.append(float(fmax[c_i]))
            k += 1
    feas = feasibility_rows(settings, rc, l_end, pitch, length, n, lx2, r_min, h, r_sohe)
    g += feas
    lbg += [0.0] * len(feas)
    ubg += [ca.inf] * len(feas)
    z = ca.vertcat(X, beta, F, t)
    f = -(ca.log(r_max) - ca.log(r_sohe))
    nlp = {"x": z, "f": f, "g": ca.vertcat(*g)}
    opts = {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.tol": 1e-10,
        "ipopt.max_iter": 1000,
        "ipopt.constr_viol_tol": 1e-9,
    }
    solver = ca.nlpsol("stu_design", "ipopt", nlp, opts)
    # 1e-7 relative margin: the re-scored design (IPOPT tolerances 1e-9) still holds >= hold_min
    lbx = [bounds[k][0] for k in _ORDER] + [1e-6] + lbF + [hold_min * (1 + 1e-7)]
    ubx = [bounds[k][1] for k in _ORDER] + [math.pi - 1e-6] + ubF + [ca.inf]
    return {"solver": solver, "lbx": lbx, "ubx": ubx, "lbg": lbg, "ubg": ubg, "n_cases": n_cases}


def _rescore(ev: Any, si: dict[str, float]) -> dict[str, float]:
    b = ev.evaluate({k: np.array([val]) for k, val in si.items()})
    out = {k: float(val[0]) for k, val in b.values.items()}
    out["error"] = b.errors[0]  # type: ignore[assignment]
    return out


def _binding(
    si: dict[str, float],
    got: dict[str, Any],
    bounds: dict[str, tuple[float, float]],
    st: Any,
    hold_min: float,
    n: int,
    tol: float = 1e-5,
) -> list[str]:
    """What limits an optimised design: parameters at a bound and constraints at equality (rel. ``tol``)."""
    out = []
    for k in _ORDER:
        lo, hi = bounds[k]
        v = si[k] / _SCALE[k]
        if hi > lo and abs(v - lo) <= tol * max(1.0, abs(lo)):
            out.append(f"{_KEY[k]} at its lower bound {lo:g}")
        elif hi > lo and abs(v - hi) <= tol * max(1.0, abs(hi)):
            out.append(f"{_KEY[k]} at its upper bound {hi:g}")
    h = got.get("holding_force_n", math.nan)
    for key, label in (
        ("hold_bohe_max_n", "BOHE at R_max"),
        ("hold_bohe_min_n", "BOHE at R_min"),
        ("hold_sohe_n", "SOHE at R^SOHE"),
    ):
        if abs(got.get(key, math.nan) - hold_min) <= tol * hold_min and abs(h - hold_min) <= tol * hold_min:
            out.append(f"holding force {label} = the required {hold_min:.4g} N")
    rc = si["cup_radius"]
    checks = (
        (got.get("r_sohe_mm", math.nan) * 1e-3, st.k_seal * rc, "R^SOHE = sohe_seal_min_cup_radii x cup radius"),
        (si["l_end"], st.k_end * rc, "l_end = l_end_min_cup_radii x cup radius"),
        (si["cup_pitch"], st.k_pitch * rc, "cup pitch = pitch_min_cup_radii x cup radius"),
        (si["l_end"] + (n - 1) * si["cup_pitch"], si["length"], "cups reach the finger root"),
    )
    for a, b, label in checks:
        if abs(a - b) <= tol * max(abs(b), 1e-6):
            out.append(label)
    return out


def optimise_design(ev: Any, study: Any, table: Any, i_best: int, hold_min: float) -> dict[str, Any]:
    """Optimise from the best grid point of each cup-set count; return the report (file units).

    ``ev`` is the :class:`~graspopt.design.stu.study.STUGeometryEvaluator`, ``table`` the study's results,
    ``i_best`` the row of the best grid point, ``hold_min`` [N] the holding force to keep (the NLP
    enforces it; the study's other ``[constraints]`` are checked on the re-scored design).
    """
    from graspopt.design.stu.params import file_params, si_params

    st = ev.settings
    axes = {a.key: a for a in study.axes}
    bounds = {k: (axes[_KEY[k]].lo, axes[_KEY[k]].hi) for k in _ORDER}
    ratio, hold = table["size_ratio"], table["holding_force_n"]
    ok = table.ok & (table["feasible"] == 1.0) & (hold >= hold_min - 1e-9) & study.constraint_mask(table)
    if getattr(st, "method", "") == "statics":
        return _optimise_statics(ev, study, table, i_best, hold_min, bounds)
    n_axis = sorted({int(v) for v in axes["cup_sets"].values})
    runs = []
    t0 = time.perf_counter()
    for n in n_axis:
        mask = ok & (table["cup_sets"] == n)
        i0 = table.best_index("size_ratio", "max", mask=mask)
        if i0 is None:
            continue
        start_file = table.row(i0)["params"]
        start = si_params(start_file)
        d0 = ev.closed({k: np.array([val]) for k, val in start.items()}, per_object=True)
        prob = build_problem(st, ev.mus, n, bounds, hold_min)
        x0 = [start[k] / _SCALE[k] for k in _ORDER] + [float(d0.beta[0])]
        x0 += [float(val) for val in d0.fn_cases[:, :, 0].ravel()] + [float(d0.holding[0])]
        ts = time.perf_counter()
        sol = prob["solver"](x0=x0, lbx=prob["lbx"], ubx=prob["ubx"], lbg=prob["lbg"], ubg=prob["ubg"])
        stats = prob["solver"].stats()
        x = np.array(sol["x"]).ravel()
        si = {k: float(x[i]) * _SCALE[k] for i, k in enumerate(_ORDER)}
        si["cup_sets"] = float(n)
        got = _rescore(ev, si)
        start_ratio = float(ratio[i0])
        good = (
            not got["error"]
            and got["feasible"] == 1.0
            and got["holding_force_n"] >= hold_min
            and got["size_ratio"] >= start_ratio * (1 - 1e-9)
            and all(lo <= got[k] <= hi for k, lo, hi in study.constraints)
        )
        runs.append(
            {
                "cup_sets": n,
                "start": {
                    "point": int(table.point[i0]),
                    "params": start_file,
                    "size_ratio": start_ratio,
                    "holding_force_n": float(hold[i0]),
                },
                "ipopt_status": stats.get("return_status"),
                "ipopt_success": bool(stats.get("success")),
                "iterations": int(stats.get("iter_count", -1)),
                "solve_s": time.perf_counter() - ts,
                "nlp_size_ratio": float(math.exp(-float(sol["f"]))),
                "nlp_holding_force_n": float(x[-1]),
                "params": file_params(si),
                "outputs": {k: val for k, val in got.items() if k != "error"},
                "verified": bool(good),
                "binding": _binding(si, got, bounds, st, hold_min, n),
            }
        )
    if not runs:
        raise SolverFailed("STU optimisation: no feasible grid point to start from")
    good_runs = [r for r in runs if r["verified"]]
    pick = max(good_runs or runs, key=lambda r: r["outputs"]["size_ratio"] if r["verified"] else -1)
    best_start_ratio = float(ratio[i_best])
    return {
        "status": "ok" if good_runs else "not-verified",
        "method": "CasADi + IPOPT, one solve per cup-set count, from the best grid point of that count",
        "hold_min_n": hold_min,
        "params": pick["params"],
        "outputs": pick["outputs"],
        "start": pick["start"],
        "improvement": pick["outputs"]["size_ratio"] / best_start_ratio if good_runs else None,
        "ipopt_status": pick["ipopt_status"],
        "binding": pick["binding"],
        "seconds": time.perf_counter() - t0,
        "runs": runs,
    }


def _optimise_statics(
    ev: Any, study: Any, table: Any, i_best: int, hold_min: float, bounds: dict[str, tuple[float, float]]
) -> dict[str, Any]:
    """``method = "statics"``: one solve of :func:`graspopt.design.stu.optimize_statics.optimise_statics` from the
    best grid point (its cup-set count), in the report layout of :func:`optimise_design`."""
    from graspopt.design.stu.optimize_statics import optimise_statics
    from graspopt.design.stu.params import si_params

    t0 = time.perf_counter()
    start_file = table.row(i_best)["params"]
    start = si_params(start_file)
    n = int(round(start.pop("cup_sets")))
    si_bounds = {k: (lo * _SCALE[k], hi * _SCALE[k]) for k, (lo, hi) in bounds.items()}
    run = optimise_statics(ev.settings, ev.mus, start, n, si_bounds, hold_min)
    d = ev.closed({k: np.array([val]) for k, val in si_params(run["params"]).items()})
    held = run["rescored_holding_n"]  # StaticsHolding at the radii the hand reaches (R_max with the skin)
    outputs = {
        "size_ratio": float(d.size_ratio[0]),
        "holding_force_n": held["holding_force_n"],
        "r_max_bohe_mm": float(d.r_max_bohe[0]) * 1e3,
        "r_min_bohe_mm": float(d.r_min_bohe[0]) * 1e3,
        "r_sohe_mm": float(d.r_sohe[0]) * 1e3,
        "hold_bohe_max_n": held["bohe_rmax"],
        "hold_bohe_min_n": held["bohe_rmin"],
        "hold_sohe_n": held["sohe"],
        "feasible": float(d.feasible[0]),
    }
    good = run["verified"] and all(lo <= outputs[k] <= hi for k, lo, hi in study.constraints if k in outputs)
    run["start"] = {
        "point": int(table.point[i_best]),
        "params": start_file,
        "size_ratio": float(table["size_ratio"][i_best]),
        "holding_force_n": float(table["holding_force_n"][i_best]),
    }
    return {
        "status": "ok" if good else "not-verified",
        "method": "CasADi + IPOPT on the full statics (implicit differentiation of the hold equations), "
        f"{run.get('formulation', 'epigraph')} formulation, from the best grid point",
        "hold_min_n": hold_min,
        "params": run["params"],
        "outputs": outputs,
        "start": run["start"],
        "improvement": run["size_ratio"] / run["start"]["size_ratio"] if good else None,
        "ipopt_status": run["ipopt_status"],
        "binding": _statics_binding(run, bounds),
        "seconds": time.perf_counter() - t0,
        "runs": [run],
    }


def _statics_binding(run: dict[str, Any], bounds: dict[str, tuple[float, float]], tol: float = 1e-5) -> list[str]:
    """What limits a full-statics optimum: parameters at a bound, cases whose NLP force is at the requirement."""
    from graspopt.design.stu.optimize_statics import CASES, HOLD_MARGIN

    out = []
    for k in _ORDER:
        lo, hi = bounds[k]
        v = run["params"][_KEY[k]]
        if hi > lo and abs(v - lo) <= tol * max(1.0, abs(lo)):
            out.append(f"{_KEY[k]} at its lower bound {lo:g}")
        elif hi > lo and abs(v - hi) <= tol * max(1.0, abs(hi)):
            out.append(f"{_KEY[k]} at its upper bound {hi:g}")
    need = run["hold_min_n"] * (1 + HOLD_MARGIN)
    for case, t in zip(CASES, run["nlp_forces_n"], strict=True):
        if need > 0 and abs(t - need) <= 1e-4 * need:
            out.append(f"holding force {case} = the required {run['hold_min_n']:.4g} N")
    return out
