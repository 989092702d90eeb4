"""Design-study speed on the planner's model: STU designs per second with ``method = "statics"``.

Every design is one of the default study's (``problems/studies/stu_geometry.toml``) feasible grid points, drawn
at random (seeded per worker), scored in its three cases (BOHE at the hand's R_max and at R_min, SOHE at R^SOHE)
by :class:`~graspopt.design.stu.statics.StaticsHolding`:

- ``design.stu_statics.1proc``: the study's path (``method="fast"``) in this process, against the reference path
  (``method="reference"``: a new statics SOCP per choice, the whole winding of the formation) in the same run;
- ``design.stu_statics.2proc``: the same on 2 worker processes (one per core), all designs over the wall time from
  the first worker's start of evaluation to the last one's end, the median of 3 runs; the baseline likewise;
- ``design.stu_statics.stop_at_zero.1proc`` / ``.winding.1proc``: the study's options (``stop_at_zero_case = true``:
  the same holding force; ``formation = "winding"``: a simplification) against its default path, same designs;
- ``design.stu_statics.closing_kernel.1proc``: the default path against itself with the closing's steps on their
  NumPy form (the compiled box QP of ``closing_kernels.c`` off), same designs.

Both paths give the same numbers (``tests/test_design_stu_statics.py``); ``extra`` has the designs timed, the
share whose holding force is 0 N in some case, and the load average (the machine is shared: compare the ratio).
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from graspopt.bench import BenchRow

NAME = "design_statics"
STUDY = Path(__file__).resolve().parents[2] / "problems" / "studies" / "stu_geometry.toml"


def _points(n: int, seed: int) -> tuple[Any, dict[str, np.ndarray], Any]:
    """The evaluator and ``n`` feasible points (SI arrays, closed forms) of the default study."""
    from graspopt.design.grid import n_points, point_values, to_si
    from graspopt.design.study import load_study

    st = load_study(STUDY)
    ev = st.evaluator()
    rng = np.random.default_rng(seed)
    idx = np.sort(rng.choice(n_points(st), size=min(n_points(st), 20 * n + 100), replace=False))
    p = to_si(st, point_values(st, idx))
    d = ev.closed(p)
    keep = np.flatnonzero(d.feasible)[:n]
    p = {k: v[keep] for k, v in p.items()}
    return ev, p, ev.closed(p)


def _window(method: str, n: int, seed: int | None = None, option: str = "") -> tuple[int, float, float, int]:
    """``(designs, start, end, designs with a 0 N case)`` of ``n`` designs on ``method`` (CLOCK_MONOTONIC, so the
    windows of two processes compare); ``option``: ``"stop_at_zero"`` or ``"winding"`` (the study's settings), or
    ``"numpy_closing"`` (the closing's steps on their NumPy form, not the compiled kernel)."""

    from graspopt.mechanics.stu import closing_energy

    kernel = closing_energy._closing
    if option == "numpy_closing":
        closing_energy._closing = None
    try:
        return _timed(method, n, seed, option)
    finally:
        closing_energy._closing = kernel


def _timed(method: str, n: int, seed: int | None, option: str) -> tuple[int, float, float, int]:
    from dataclasses import replace

    from graspopt.design.stu.statics import StaticsHolding

    ev, p, d = _points(n, os.getpid() % 1000 if seed is None else seed)
    st = replace(ev.settings, formation="winding") if option == "winding" else ev.settings
    h = StaticsHolding(st, ev.mus, method=method)
    w = {k: v[:1] for k, v in p.items()}
    h.cases(w, ev.closed(w))  # warm-up: imports, the SOCP solvers
    t0 = time.perf_counter()
    out = h.cases(p, d, stop_at_zero=option == "stop_at_zero")
    t1 = time.perf_counter()
    return len(d.feasible), t0, t1, int(np.sum(np.any(out[:, 0, :] == 0.0, axis=0)))


def _rate2(ex: ProcessPoolExecutor, method: str, n: int, rep: int) -> tuple[float, int]:
    rates, zeros = [], 0
    for _ in range(rep):
        wins = list(ex.map(_window, [method] * 2, [n, n]))
        rates.append(sum(w[0] for w in wins) / (max(w[2] for w in wins) - min(w[1] for w in wins)))
        zeros = sum(w[3] for w in wins)
    return sorted(rates)[len(rates) // 2], zeros


def run(quick: bool = False) -> list[BenchRow]:
    n = 12 if quick else 60
    rep = 1 if quick else 3
    # the two paths on the same designs, interleaved (the host's speed drifts), the median of rep runs each
    fast_r, ref_r = [], []
    for _ in range(rep):
        for method, rates in (("fast", fast_r), ("reference", ref_r)):
            w = _window(method, n, seed=1)
            rates.append(w[0] / (w[2] - w[1]))
    fast1, ref1 = sorted(fast_r)[rep // 2], sorted(ref_r)[rep // 2]
    with ProcessPoolExecutor(2) as ex:
        list(ex.map(_window, ["fast"] * 2, [2, 2]))  # start the workers, import graspopt there
        f2, r2 = [], []
        for _ in range(rep):
            f2.append(_rate2(ex, "fast", n, 1))
            r2.append(_rate2(ex, "reference", n, 1))
        fast2, zeros = sorted(f2)[rep // 2]
        ref2 = sorted(r2)[rep // 2][0]
    n_fast = n_ref = n
    # the study's options against its default path, same designs, interleaved
    opt: dict[str, list[float]] = {"": [], "stop_at_zero": [], "winding": [], "numpy_closing": []}
    for _ in range(rep):
        for option, rates in opt.items():
            w = _window("fast", n, seed=1, option=option)
            rates.append(w[0] / (w[2] - w[1]))
    med = {k: sorted(v)[rep // 2] for k, v in opt.items()}
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    base = "StaticsHolding(method='reference'): a new statics SOCP per choice, the whole winding"
    return [
        BenchRow(
            NAME,
            "STU full-statics holding force (3 cases/design), study path, 1 process",
            fast1,
            "1/s",
            base + ", 1 process",
            ref1,
            fast1 / ref1,
            extra={"designs": n_fast, "baseline_designs": n_ref, "load1": load},
            key="design.stu_statics.1proc",
        ),
        BenchRow(
            NAME,
            "STU full-statics holding force (3 cases/design), study path, 2 processes",
            fast2,
            "1/s",
            base + ", 2 processes",
            ref2,
            fast2 / ref2,
            target=">= 1000 designs/s on 2 cores, >= 100x the reference path",
            extra={
                "designs": 2 * n_fast,
                "baseline_designs": 2 * n_ref,
                "designs_with_a_0N_case": zeros,
                "load1": load,
            },
            key="design.stu_statics.2proc",
        ),
        BenchRow(
            NAME,
            "STU full-statics study with stop_at_zero_case = true (the same holding force), 1 process",
            med["stop_at_zero"],
            "1/s",
            "the study's default path, 1 process",
            med[""],
            med["stop_at_zero"] / med[""],
            extra={"designs": n, "load1": load},
            key="design.stu_statics.stop_at_zero.1proc",
        ),
        BenchRow(
            NAME,
            "STU full-statics study, the closing's steps by the compiled kernel (closing_kernels.c), 1 process",
            med[""],
            "1/s",
            "the same path with the closing's steps on their NumPy form, 1 process",
            med["numpy_closing"],
            med[""] / med["numpy_closing"],
            extra={"designs": n, "load1": load},
            key="design.stu_statics.closing_kernel.1proc",
        ),
        BenchRow(
            NAME,
            "STU statics study with formation = 'winding' (a simplification: no closing from the open hand), 1 process",
            med["winding"],
            "1/s",
            "the study's default path, 1 process",
            med[""],
            med["winding"] / med[""],
            extra={"designs": n, "load1": load},
            key="design.stu_statics.winding.1proc",
        ),
    ]
