"""Re-solve speed of the STU statics SOCP (:mod:`graspopt.planning.stu.socp`) against cvxpy, same run.

Per size m (cups in contact: 8 = two sets per finger on a 130 mm ball, 16 = four sets on an 85 mm
melon), the paper's F1/F2 set plus the hold state, ring cups, full equilibrium. Every call loads new
numbers (μ and the vacuum cycle through 8 variants) at the stroke of the first variant's plan:

- ``socp.stu_statics.m<m>``: :class:`StaticsSOCP` ``update + solve`` (default back-end, fixed pattern;
  ``.vs_clarabel`` against the Clarabel back-end in the same run)
  against a cvxpy rebuild of the full linear statics (:class:`CvxpyStatics`, every equation written
  out, as a user would model it; Clarabel, re-solved by SCS at 1e-9 where Clarabel stops only near its
  tolerances, as the tests' reference does: ``max_rel_diff_vs_cvxpy`` in ``extra`` is against that answer);
- ``socp.stu_statics.m<m>.dpp``: the same against a cvxpy DPP re-solve of the same reduced conic
  form (parameters ``A``, ``b``);
- ``socp.stu_statics.m<m>.maps``: a new geometry: Pinocchio Jacobians + the statics LU solve
  (:func:`statics_maps`), the price of changing the wrap rather than the numbers.
"""

from __future__ import annotations

import math
import os

import numpy as np

from graspopt.bench import BenchRow, median_time

NAME = "socp"
SIZES = {8: 0.130, 16: 0.085}  # cups in contact -> object radius [m] (BOHE, Table 2 hand)


def _setup(radius: float):
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.statics import statics_at_wrap, statics_maps
    from graspopt.planning.planners.stu import load_directions

    spec = STUHandSpec()
    model = stu_model(spec)
    dirs, _ = load_directions("paper", "bohe")

    def maps():
        _, st = statics_at_wrap(spec, radius, "bohe", model)
        return statics_maps(st, dirs, np.array([0.0, 0.0, 4.0]), moment_balance=True, ring=True)

    return maps


class _DPP:
    """cvxpy DPP form of :class:`StaticsSOCP`'s conic data: ``A``, ``b`` parameters, x = (t, p, s)."""

    def __init__(self, fast) -> None:
        import cvxpy as cp

        self.A = cp.Parameter(fast._A.shape)
        self.b = cp.Parameter(fast._b.shape)
        x = cp.Variable(3)
        e = self.b - self.A @ x
        z, n = fast.n_zero, fast.n_nn
        cons = [e[:z] == 0, e[z : z + n] >= 0]
        r = z + n
        S = fast.K + 1
        for _ in range(S * fast.m):
            cons.append(cp.SOC(e[r], e[r + 1 : r + fast.nf]))
            r += fast.nf
        if fast.rim:  # the separate rim cones (ring_cone = "separate")
            for _ in range(S * fast.m):
                cons.append(cp.SOC(e[r], e[r + 1 : r + 3]))
                r += 3
        self.x = x
        self.prob = cp.Problem(cp.Minimize(fast._q @ x), cons)

    def solve(self, fast) -> float:
        self.A.value, self.b.value = fast._A, fast._b
        self.prob.solve(solver="CLARABEL")
        return float(self.x.value[0])


def _measure(m: int, radius: float, quick: bool) -> list[BenchRow]:
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP
    from graspopt.planning.stu.socp_reference import CvxpyStatics

    make_maps = _setup(radius)
    maps = make_maps()
    S = math.pi * 0.005**2
    base = StaticsSOCP.for_problem(StaticsProblem(maps, 0.5, S, 80e3, vacuum=50e3, stroke=None)).solve()
    probs = [StaticsProblem(maps, 0.4 + 0.05 * v, S, 80e3, vacuum=40e3 + 5e3 * v, stroke=base.stroke) for v in range(8)]
    fast = StaticsSOCP.for_problem(probs[0])  # the default back-end (compiled IPM)
    ref = StaticsSOCP.for_problem(probs[0], solver="clarabel")
    dpp = _DPP(fast)
    state = {"i": 0}

    def nxt():
        state["i"] += 1
        return probs[state["i"] % len(probs)]

    def fast_cycle() -> float:
        fast.update(nxt())
        return fast.solve().t

    def ref_cycle() -> float:
        ref.update(nxt())
        return ref.solve().t

    def dpp_cycle() -> float:
        fast._fill(nxt())
        return dpp.solve(fast)

    def rebuild() -> float:
        return CvxpyStatics(nxt()).solve()[0]

    err = 0.0
    for p in probs:
        fast.update(p)
        t = fast.solve().t
        err = max(err, abs(t - CvxpyStatics(p).solve()[0]) / max(1.0, abs(t)))
    rep, num = (31, 5) if quick else (301, 5)
    t_fast = median_time(fast_cycle, repeat=rep, number=num, warmup=10)
    t_ref = median_time(ref_cycle, repeat=rep, number=num, warmup=10)
    t_dpp = median_time(dpp_cycle, repeat=3 if quick else 9, number=1 if quick else 3, warmup=2)
    t_rebuild = median_time(rebuild, repeat=3 if quick else 7, number=1, warmup=1)
    t_maps = median_time(make_maps, repeat=3 if quick else 11, number=1, warmup=1)
    us = 1e6
    extra = {
        "contacts": m,
        "states": fast.K + 1,
        "rows": fast.n_rows,
        "max_rel_diff_vs_cvxpy": err,
        "load_average_1min": os.getloadavg()[0],
    }
    key = f"socp.stu_statics.m{m}"
    return [
        BenchRow(NAME, f"stu statics re-solve m={m}", t_fast * us, "us", "cvxpy rebuild (full statics)",
                 t_rebuild * us, t_rebuild / t_fast, None, extra, key=key),
        BenchRow(NAME, f"stu statics re-solve m={m} vs DPP", t_fast * us, "us", "cvxpy DPP re-solve",
                 t_dpp * us, t_dpp / t_fast, None, {"contacts": m}, key=f"{key}.dpp"),
        BenchRow(NAME, f"stu statics re-solve m={m}: {fast.solver or 'default'} vs Clarabel back-end", t_fast * us,
                 "us", "StaticsSOCP with Clarabel", t_ref * us, t_ref / t_fast, None, {"contacts": m},
                 key=f"{key}.vs_clarabel"),
        BenchRow(NAME, f"stu statics new geometry m={m} (Jacobians + LU)", t_maps * us, "us", None, None, None,
                 None, {"contacts": m}, key=f"{key}.maps"),
    ]  # fmt: skip


def run(quick: bool = False) -> list[BenchRow]:
    """Rows for m = 8 and 16 (see the module docstring)."""
    rows: list[BenchRow] = []
    for m, radius in SIZES.items():
        rows.extend(_measure(m, radius, quick))
    return rows
