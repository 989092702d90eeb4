"""The design NLP on the study's own value: the force at the peak stroke (``formulation = "peak"``, the default of
:func:`graspopt.design.stu.optimize_statics.optimise_statics`).

Problem (the cup-set count ``n`` fixed, the start's)::

    maximise    log R_max^BOHE(x) - log R^SOHE(x, beta)                        (size ratio, eqs. 2, 5)
    over        x within the study's [parameters] bounds, beta (eq. 4)
    subject to  eq. (4), the feasibility checks of :mod:`graspopt.design.stu.geometry`, and per case k
                H*_k(x) >= H (1 + HOLD_MARGIN)

``H*_k(x)`` is :meth:`~graspopt.design.stu.hold_grad.CaseHold.peak`: the force of the statics SOCP at the study's
stroke (the successive linearisation's fixed point, then the peak stroke near it), the number
:class:`~graspopt.design.stu.statics.StaticsHolding` reports. Its gradient
(:meth:`~graspopt.design.stu.hold_grad.CaseHold.peak_gradient`) combines the two branches' envelope gradients at the
peak (implicit differentiation of the hold equations, the SOCP's dual). The stroke is not a variable: the strokes
and forces of the epigraph form (:mod:`graspopt.design.stu.optimize_statics`, ``formulation = "epigraph"``) put the
optimum on the kink where the hold's skin contacts change, where IPOPT did not converge in 60 iterations; here the
kink lies inside the value, and the optimum is a smooth point of it where the same two branches cross.

Measured on the optimisation test's problem (tests/test_design_stu_statics_opt.py: θ and l_end free, start θ 2.05,
l_end 20.3 mm): IPOPT's ``Solve_Succeeded`` in 38 iterations (274 s on the reference host), θ 2.063, l_end 20.22 mm,
size ratio 39.42 against the grid's best 38.74; the study's model re-scores it at 0.18909 N against the 0.18890 N
kept. Each iteration scores three cases (a closing from the open hand, the peak search) and, for the Jacobian, two
envelope gradients per case.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from graspopt.design.stu.hold_grad import CASES, DESIGN_ORDER, CaseHold, rescore
from graspopt.design.stu.nlp_common import SCALE, jacobian_callback, size_ratio_nlp
from graspopt.design.stu.nlp_common import ipopt_options as nlp_ipopt_options

__all__ = ["optimise_peak"]

log = logging.getLogger(__name__)


def _callbacks(cases: list[CaseHold], free: tuple[str, ...]) -> list[Any]:
    """Per case ``H*`` of ``x`` (7,) SI and its gradient (:func:`_value`)."""

    def at(v: np.ndarray) -> dict[str, float]:
        return {k: float(v[i]) for i, k in enumerate(DESIGN_ORDER)}

    out = []
    for ch in cases:
        cache: dict = {}
        out.append(jacobian_callback(f"peak_{ch.case}", 7, 1,
                                     lambda v, jac, ch=ch, cache=cache: _value(ch, at(v), cache, free, jac=jac)))  # fmt: skip
    return out


def _value(ch: CaseHold, x: dict[str, float], cache: dict, free: tuple[str, ...], *, jac: bool) -> tuple[float, Any]:
    """``(H*, dH*/dx)`` at ``x``, cached per point (the value alone where ``jac`` is false; the Jacobian at a point
    whose value is cached reuses its peak)."""
    from graspopt.errors import GraspOptError

    key = tuple(round(x[k], 15) for k in DESIGN_ORDER)
    hit = cache.get(key)
    if hit is not None and (hit[1] is not None or not jac):
        return hit[0], hit[1]
    try:
        if jac:
            pk = hit[2] if hit is not None else ch.peak(x)
            H, g = ch.peak_gradient(x, free, at=pk)
        else:
            pk = ch.peak(x)
            H, g = pk[1], None
    except GraspOptError as e:
        log.debug("peak NLP %s: %s", ch.case, e)
        pk, H, g = (math.nan, 0.0), 0.0, np.zeros(len(DESIGN_ORDER))
    cache.clear()
    cache[key] = (H, g, pk)
    return H, g


def optimise_peak(
    settings: Any,
    mus: list[float],
    start: dict[str, float],
    n: int,
    bounds: dict[str, tuple[float, float]],
    hold_min: float,
    *,
    max_iter: int,
    ipopt_options: dict[str, Any],
    hold_margin: float,
) -> dict[str, Any]:
    """:func:`~graspopt.design.stu.optimize_statics.optimise_statics`'s run with ``formulation = "peak"`` (its
    report's keys; ``rounds`` 1: the NLP's value is the study's own)."""
    import casadi as ca

    from graspopt.design.stu.geometry import closed_forms
    from graspopt.design.stu.params import file_params

    t0 = time.perf_counter()
    mu = float(min(mus))
    free = tuple(k for k in DESIGN_ORDER if bounds[k][1] > bounds[k][0])
    chs = [CaseHold(settings, mu, c, n) for c in CASES]
    s_start = [ch.peak(start) for ch in chs]
    cbs = _callbacks(chs, free)

    geo = size_ratio_nlp(settings, n)
    scale = SCALE
    g, lbg, ubg = list(geo.g), list(geo.lbg), list(geo.ubg)
    for cb in cbs:
        g.append(cb(geo.xs))
        lbg.append(hold_min * (1 + hold_margin))
        ubg.append(ca.inf)
    nlp = {"x": ca.vertcat(geo.X, geo.beta), "f": geo.f, "g": ca.vertcat(*g)}
    opts = nlp_ipopt_options(max_iter, ipopt_options)
    solver = ca.nlpsol("stu_design_peak", "ipopt", nlp, opts)

    def forms(x: dict[str, float]) -> Any:
        return closed_forms(
            {**{k: np.array([val]) for k, val in x.items()}, "cup_sets": np.array([float(n)])},
            [mu],
            vacuum=settings.vacuum,
            fn_max=settings.fn_max,
            fn_max_sohe=settings.fn_max_sohe,
            k_end=settings.k_end,
            k_pitch=settings.k_pitch,
            k_seal=settings.k_seal,
        )

    d0 = forms(start)
    z0 = [start[k] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [float(d0.beta[0])]
    lbx = [bounds[k][0] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [1e-6]
    ubx = [bounds[k][1] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [math.pi - 1e-6]
    ts = time.perf_counter()
    sol = solver(x0=z0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    stats = solver.stats()
    xo = np.array(sol["x"]).ravel()
    si = {k: float(xo[i]) * scale[i] for i, k in enumerate(DESIGN_ORDER)}
    d = forms(si)
    got = rescore(settings, mus, si, n)
    at_nlp = [ch.peak(si) for ch in chs]
    ratio, start_ratio = float(d.size_ratio[0]), float(d0.size_ratio[0])
    good = bool(d.feasible[0]) and got["holding_force_n"] >= hold_min and ratio >= start_ratio * (1 - 1e-9)
    return {
        "cup_sets": n,
        "formulation": "peak",
        "ipopt_status": stats.get("return_status"),
        "ipopt_success": bool(stats.get("success")),
        "iterations": int(stats.get("iter_count", -1)),
        "solve_s": time.perf_counter() - ts,
        "seconds": time.perf_counter() - t0,
        "nlp_size_ratio": float(math.exp(-float(sol["f"]))),
        "nlp_strokes_mm": [float(s) * 1e3 for s, _ in at_nlp],
        "nlp_forces_n": [float(H) for _, H in at_nlp],
        "params": file_params({**si, "cup_sets": float(n)}),
        "size_ratio": ratio,
        "start_size_ratio": start_ratio,
        "start_strokes_mm": [float(s) * 1e3 for s, _ in s_start],
        "start_holding_n": dict(zip(CASES, [float(H) for _, H in s_start], strict=True)),
        "rescored_holding_n": got,
        "holding_at_nlp_strokes_n": dict(zip(CASES, [float(H) for _, H in at_nlp], strict=True)),
        "hold_min_n": hold_min,
        "free": list(free),
        "verified": good,
        "rounds": 1,
        "stroke_gaps": dict.fromkeys(CASES, 1.0),
    }
