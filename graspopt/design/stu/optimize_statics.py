"""CasADi + IPOPT design optimisation of the STU hand on the full statics (``method = "statics"``).

Two formulations (:func:`optimise_statics`'s ``formulation``): ``"peak"``, the default, constrains the study's own
value, the force at the peak stroke (:mod:`graspopt.design.stu.optimize_peak`); ``"epigraph"``, below, makes the
strokes and forces variables. The epigraph form's optimum sits on the kink of the hold (its skin contacts change
there), where IPOPT did not converge in 60 iterations on the test's problem; the peak form converged in 38.

The epigraph problem (the cup-set count ``n`` fixed, the start's)::

    maximise    log R_max^BOHE(x) - log R^SOHE(x, beta)                        (size ratio, eqs. 2, 5)
    over        x = (s, theta, l, l_end, l_x2, r_cup, pitch) within the study's [parameters] bounds,
                beta (eq. 4), per case k (BOHE at R_max, BOHE at R_min, SOHE at R^SOHE): a stroke s_k, a force t_k
    subject to  eq. (4), the feasibility checks of :mod:`graspopt.design.stu.geometry` (as the closed-form NLP of
                :mod:`graspopt.design.stu.optimize`), and per case
                g_k(x, s_k, t_k) >= 0:  the statics SOCP's cones at the hold state of stroke s_k hold t_k
                                         along F1 and F2 (:meth:`graspopt.design.stu.hold_grad.CaseHold.constraints`)
                s_k >= s_ref,k(x)       the stroke is wound from the open hand past the one at which the closing
                                         formed the grasp (g_k's last row)
                t_k >= H  (the holding force to keep)

The epigraph form (the SOCP's cones as constraints, ``t_k`` and ``s_k`` variables) keeps the problem smooth:
``max_s`` of the SOCP's force has a kink at its optimum stroke, the cones themselves do not (each written
``σ_0 + ε >= sqrt(‖σ_r‖² + ε²)``, ε = 1e-9 N). ``g_k`` and its Jacobian reach IPOPT through a :class:`casadi.Callback` (one per
case) whose Jacobian is the implicit differentiation of the hold equations
(:meth:`~graspopt.design.stu.hold_grad.CaseHold.jacobian`); IPOPT approximates the Hessian (limited memory).
The hold states are those of the study's model: from the formed reference with the skin in contact
(:meth:`~graspopt.design.stu.hold_grad.CaseHold.setup`). The friction is the least of the study's objects (a larger cone only enlarges the feasible set).

Every optimised design is re-scored by :class:`~graspopt.design.stu.statics.StaticsHolding` (the study's model: its
own successive linearisation for the stroke and the formation check) at the radii of
:func:`~graspopt.design.stu.hold_grad.case_radius`; the report keeps a solve only if the re-scored design is
feasible, holds ``>= H`` and beats its start. Where the re-score holds less than ``H`` because its stroke is not
the NLP's, the NLP is solved again from its optimum with that case's requirement raised by the gap
(:data:`ROUNDS`; the report's ``rounds`` and ``stroke_gaps``).
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from graspopt.design.stu.hold_grad import CASES, DESIGN_ORDER, CaseHold, rescore, start_stroke
from graspopt.design.stu.nlp_common import SCALE, jacobian_callback, size_ratio_nlp
from graspopt.design.stu.nlp_common import ipopt_options as nlp_ipopt_options
from graspopt.errors import GraspOptError, InvalidInput

__all__ = [
    "optimise_statics",
    "start_stroke",
    "rescore",
    "CASES",
    "MAX_ITER",
    "ROUNDS",
    "IPOPT_OPTIONS",
    "FORMULATIONS",
]

log = logging.getLogger(__name__)

#: IPOPT iterations at most (each evaluates the three cases' Jacobians: about 5 s on the reference host with six
#: free parameters; there IPOPT converged in 87 iterations, 469 s, the size ratio from 40.2 to 79.2, verified)
MAX_ITER = 100
#: the NLP asks for ``t_k >= H (1 + HOLD_MARGIN)``: the re-score's stroke (the successive linearisation's fixed
#: point) is not the NLP's (the best stroke at its own hold state); they differed by 1.7e-4 of the force on a
#: BOHE R_max case (0.34850 against 0.34856 N)
HOLD_MARGIN = 1e-3
#: NLP solves at most per optimisation: where the re-scored design holds less than ``H`` (the study's stroke, the
#: successive linearisation's fixed point, is not the best stroke at the hold state it produces: 0.1833 N at the
#: study's stroke against 0.1877 N at the NLP's, 2.4 %, on design (θ 2.0, l_end 18.9 mm) at R_max), the NLP is
#: solved again from its optimum asking that case for ``H`` times that gap
ROUNDS = 3
#: the NLP's formulations (:func:`optimise_statics`)
FORMULATIONS = ("peak", "epigraph")
#: IPOPT's options over its defaults. The cone rows are piecewise smooth in the design and the stroke (the hold's
#: active contacts and joint limits change along them); on the test's two-parameter problem (tests/
#: test_design_stu_statics_opt.py, its start before the peak stroke and before the formed-stroke row) IPOPT's
#: defaults (monotone barrier, gradient-based NLP scaling, 6 L-BFGS pairs) did not converge in 30 or 60 iterations,
#: the primal infeasibility jumping to 17-26; these converged in 14, 9 and 7 iterations over its three rounds (SR1
#: updates alone in 37). With the formed-stroke row: 38 iterations, then 60 without convergence (the test's reason)
IPOPT_OPTIONS = {"mu_strategy": "adaptive", "limited_memory_max_history": 20, "nlp_scaling_method": "none"}


def _callbacks(cases: list[CaseHold], free: tuple[str, ...]) -> list[Any]:
    """Per case the rows ``g`` of ``(x (7), s, t)`` SI and their Jacobian (:func:`_eval`)."""
    out = []
    for ch in cases:
        cache: dict = {}
        out.append(jacobian_callback(f"hold_{ch.case}", 9, ch._nrow,
                                     lambda v, jac, ch=ch, cache=cache: _eval(ch, v, cache, free, jac=jac)))  # fmt: skip
    return out


def _eval(ch: CaseHold, v: np.ndarray, cache: dict, free: tuple[str, ...], *, jac: bool) -> tuple[Any, Any]:
    """``(g, J)`` at ``v = (x (7), s, t)`` SI, cached per point; a design without hold state: g = -1 (infeasible)."""
    key = tuple(np.round(v, 15).tolist())
    hit = cache.get(key)
    if hit is not None and (hit[1] is not None or not jac):
        return hit
    x = {k: float(v[i]) for i, k in enumerate(DESIGN_ORDER)}
    try:
        if jac:
            g, J = ch.jacobian(x, float(v[7]), float(v[8]), free)
        else:
            g, J = ch.constraints(x, float(v[7]), float(v[8])), None
        if g.size != ch._nrow:
            raise GraspOptError(f"the contact set changed ({g.size} rows, expected {ch._nrow})")
    except GraspOptError as e:
        log.debug("statics NLP %s: %s", ch.case, e)
        g, J = -np.ones(ch._nrow), np.zeros((ch._nrow, 9))
    cache.clear()
    cache[key] = (g, J)
    return g, J


def optimise_statics(
    settings: Any,
    mus: list[float],
    start: dict[str, float],
    n: int,
    bounds: dict[str, tuple[float, float]],
    hold_min: float,
    *,
    max_iter: int = MAX_ITER,
    ipopt_options: dict[str, Any] | None = None,
    formulation: str = "peak",
) -> dict[str, Any]:
    """Optimise from ``start`` (SI fields) with ``n`` cup sets inside ``bounds`` (SI, per field) keeping
    ``hold_min`` [N]; returns the run's report (SI params; ``verified`` as in the module docstring).
    ``ipopt_options``: IPOPT options over :data:`IPOPT_OPTIONS`. ``formulation``: ``"peak"`` (default) the NLP on
    the study's own value, the force at the peak stroke (:mod:`graspopt.design.stu.optimize_peak`); ``"epigraph"``
    the strokes and forces as variables and the SOCP's cones as constraints (this module's docstring)."""
    if formulation not in FORMULATIONS:
        raise InvalidInput(
            f"optimise_statics: formulation = {formulation!r}: expected one of {', '.join(FORMULATIONS)}",
            key="formulation",
        )
    if formulation == "peak":
        from graspopt.design.stu.optimize_peak import optimise_peak

        return optimise_peak(settings, mus, start, n, bounds, hold_min, max_iter=max_iter,
                             ipopt_options={**IPOPT_OPTIONS, **(ipopt_options or {})}, hold_margin=HOLD_MARGIN)  # fmt: skip
    import casadi as ca

    from graspopt.design.stu.geometry import closed_forms
    from graspopt.design.stu.params import file_params

    t0 = time.perf_counter()
    mu = float(min(mus))
    free = tuple(k for k in DESIGN_ORDER if bounds[k][1] > bounds[k][0])
    chs = [CaseHold(settings, mu, c, n) for c in CASES]
    s0 = [start_stroke(ch, start, peak=False) for ch in chs]
    t_start = [ch.value(start, s) for ch, s in zip(chs, s0, strict=True)]
    for ch, s, tt in zip(chs, s0, t_start, strict=True):
        ch._nrow = ch.constraints(start, s, tt).size
    cbs = _callbacks(chs, free)

    geo = size_ratio_nlp(settings, n)
    scale, X, beta = SCALE, geo.X, geo.beta
    S = ca.MX.sym("s", 3)  # [mm]
    T = ca.MX.sym("t", 3)  # [N]
    g, lbg, ubg = list(geo.g), list(geo.lbg), list(geo.ubg)
    for k, cb in enumerate(cbs):
        gk = cb(ca.vertcat(geo.xs, S[k] * 1e-3, T[k]))
        g.append(gk)
        lbg += [0.0] * chs[k]._nrow
        ubg += [ca.inf] * chs[k]._nrow
    z = ca.vertcat(X, beta, S, T)
    nlp = {"x": z, "f": geo.f, "g": ca.vertcat(*g)}
    opts = nlp_ipopt_options(max_iter, {**IPOPT_OPTIONS, **(ipopt_options or {})})
    solver = ca.nlpsol("stu_design_statics", "ipopt", nlp, opts)
    d0 = closed_forms(
        {**{k: np.array([val]) for k, val in start.items()}, "cup_sets": np.array([float(n)])},
        [mu],
        vacuum=settings.vacuum,
        fn_max=settings.fn_max,
        fn_max_sohe=settings.fn_max_sohe,
    )
    x0 = [start[k] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [float(d0.beta[0])]
    x0 += [s * 1e3 for s in s0] + list(t_start)
    lbx = [bounds[k][0] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [1e-6, 0.0, 0.0, 0.0]
    lbx += [hold_min * (1 + HOLD_MARGIN)] * 3
    ubx = [bounds[k][1] / scale[i] for i, k in enumerate(DESIGN_ORDER)] + [math.pi - 1e-6] + [ca.inf] * 6
    d_start = closed_forms(
        {**{k: np.array([val]) for k, val in start.items()}, "cup_sets": np.array([float(n)])},
        [mu],
        vacuum=settings.vacuum,
        fn_max=settings.fn_max,
        fn_max_sohe=settings.fn_max_sohe,
    )
    start_ratio = float(d_start.size_ratio[0])
    ts = time.perf_counter()
    gaps = [1.0, 1.0, 1.0]  # per case: the NLP's force at its stroke over the re-score's at the study's stroke
    for rounds in range(1, ROUNDS + 1):
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        stats = solver.stats()
        xo = np.array(sol["x"]).ravel()
        si = {k: float(xo[i]) * scale[i] for i, k in enumerate(DESIGN_ORDER)}
        d = closed_forms(
            {**{k: np.array([val]) for k, val in si.items()}, "cup_sets": np.array([float(n)])},
            [mu],
            vacuum=settings.vacuum,
            fn_max=settings.fn_max,
            fn_max_sohe=settings.fn_max_sohe,
            k_end=settings.k_end,
            k_pitch=settings.k_pitch,
            k_seal=settings.k_seal,
        )
        got = rescore(settings, mus, si, n)
        at_nlp = {c: ch.value(si, float(sk) * 1e-3) for c, ch, sk in zip(CASES, chs, xo[8:11], strict=True)}
        ratio = float(d.size_ratio[0])
        good = bool(d.feasible[0]) and got["holding_force_n"] >= hold_min and ratio >= start_ratio * (1 - 1e-9)
        short = [c for c in CASES if got[c] < hold_min]
        if good or not bool(d.feasible[0]) or not stats.get("success") or not short:
            break
        # the study's stroke (the successive linearisation's fixed point) holds less than the NLP's best stroke:
        # ask the NLP for that much more on the short cases, from where it stopped
        for k, c in enumerate(CASES):
            if c in short and got[c] > 0.0:
                gaps[k] = max(gaps[k], at_nlp[c] / got[c])
                lbx[11 + k] = hold_min * (1 + HOLD_MARGIN) * gaps[k]
        x0 = xo.tolist()
        log.info("statics NLP round %d: re-scored %s short of %.4g N; again with gaps %s", rounds, short, hold_min,
                 np.round(gaps, 4))  # fmt: skip
    return {
        "cup_sets": n,
        "formulation": "epigraph",
        "ipopt_status": stats.get("return_status"),
        "ipopt_success": bool(stats.get("success")),
        "iterations": int(stats.get("iter_count", -1)),
        "solve_s": time.perf_counter() - ts,
        "seconds": time.perf_counter() - t0,
        "nlp_size_ratio": float(math.exp(-float(sol["f"]))),
        "nlp_strokes_mm": [float(v) for v in xo[8:11]],
        "nlp_forces_n": [float(v) for v in xo[11:14]],
        "params": file_params({**si, "cup_sets": float(n)}),
        "size_ratio": ratio,
        "start_size_ratio": start_ratio,
        "start_strokes_mm": [s * 1e3 for s in s0],
        "start_holding_n": dict(zip(CASES, t_start, strict=True)),
        "rescored_holding_n": got,
        "holding_at_nlp_strokes_n": at_nlp,
        "hold_min_n": hold_min,
        "free": list(free),
        "verified": good,
        "rounds": rounds,
        "stroke_gaps": dict(zip(CASES, gaps, strict=True)),
    }
