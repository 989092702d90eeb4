"""The stroke that resists the most at its own hold state, near the successive linearisation's fixed point.

:func:`graspopt.mechanics.stu.hold.successive_linearisation` chooses the stroke on statics linearised at the hold
state that stroke produces. Its fixed point is not the best stroke at its own hold state: the linear maps do not see
the skin's contact points lift off as the wire shortens (:mod:`graspopt.mechanics.stu.body`), and where one does the
force has a kink. On the design NLP's R_max case (tests/test_design_stu_stroke_choice.py) the force peaks where the
skin's points in contact go from 6 to 4, at 0.4705 mm, 0.1877 N, with about 0.5 N/mm on both sides; the fixed point
lies 9 µm past it, 0.1833 N (2.4 % less).

:func:`peak_stroke` follows ``score(maps, stroke)`` (the caller's objective at a fixed stroke: the SOCP's force, or
minus its least vacuum) on the nonlinear hold re-solved at each trial stroke (warm-started from the nearest one
solved), and returns the best state in a bracket about the fixed point:

- the first step is :data:`STEP_REL` of the stroke (at least :data:`STEP_MIN_M`), doubled at most
  :data:`EXPANSIONS` times while the score keeps rising;
- then golden-section search to :data:`TOL_M` in the bracket;
- never below ``s_min`` (the callers pass the stroke at which the closing from the open hand formed the grasp, or
  the fixed point if that lies lower: the hand winds from the open hand to its stroke and does not back off).

A trial whose hold or score raises :class:`~graspopt.errors.Infeasible` scores ``-inf``. The fixed point is kept
unless a trial scores higher by more than :data:`GAIN_REL`; the best trial's hold is then solved again from the
reference (as :func:`graspopt.planning.stu.slip_plan.plan_statics` rebuilds a plan's), and kept if it still scores
higher. Each trial costs one hold from a neighbouring state (a few ms), about 15 per call.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from graspopt.errors import Infeasible

__all__ = ["peak_stroke", "STEP_REL", "STEP_MIN_M", "EXPANSIONS", "TOL_M", "GAIN_REL"]

#: the bracket's first half-width, a fraction of the fixed point's stroke, and its least [m] (chosen: the R_max
#: peak above lies 9 µm, 1.9 %, from the fixed point)
STEP_REL = 0.02
STEP_MIN_M = 5e-6
#: doublings of the bracket at most while the score rises outward (chosen: a local search; 16x the first step)
EXPANSIONS = 4
#: the golden-section search ends when the bracket is this narrow [m] (0.2 µm of wire, far below a spool's
#: resolution)
TOL_M = 2e-7
#: a trial replaces the fixed point only if it scores this much higher, relative (chosen: 0.1 %; smaller gains
#: moved the stroke for nothing a hand can feel and cost the fixed point's properties: on the pen, 62 µm for 0.03 %
#: less vacuum broke the mirror symmetry of its tied cone events; on R_min silica gel, 0.09 % more load put the
#: linearised wire tension at F1 4.4 % off the nonlinear statics, 2.0 % at the fixed point)
GAIN_REL = 1e-3
_GOLD = (math.sqrt(5.0) - 1.0) / 2.0


def peak_stroke(
    model: Any,
    st0: Any,
    center: np.ndarray,
    directions: np.ndarray,
    gravity: np.ndarray,
    fixed: Any,
    score: Callable[[Any, float], tuple[float, float]],
    *,
    moment_balance: bool = True,
    ring: bool = False,
    s_min: float = 0.0,
) -> Any:
    """The best :class:`~graspopt.mechanics.stu.hold.LinearisedState` near ``fixed`` (the successive
    linearisation's; module docstring). ``score(maps, stroke) -> (value, vacuum [Pa])`` at a fixed stroke, higher
    better; ``s_min`` [m] the least stroke tried. Returns ``fixed`` itself where no trial beats it."""
    from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
    from graspopt.mechanics.stu.statics import statics_maps

    kw = dict(moment_balance=moment_balance, ring=ring)
    s0 = float(fixed.stroke)
    lo_bound = min(float(s_min), s0)
    tried: dict[float, tuple[float, Any]] = {}  # stroke -> (score, state)

    def f(s: float) -> float:
        s = max(float(s), lo_bound)
        if s in tried:
            return tried[s][0]
        solved = [x for x, (_, state) in tried.items() if state is not None]
        near = min(solved, key=lambda x: abs(x - s)) if solved else None
        start = fixed.hold if near is None else tried[near][1].hold
        try:
            h = nonlinear_hold(model, st0, center, s, gravity, start=start, tol=RELINEARISE_HOLD_TOL, **kw)
            maps = statics_maps(h.statics, directions, gravity, **kw)
            v, vac = score(maps, s)
        except Infeasible:
            tried[s] = (-math.inf, None)
            return -math.inf
        tried[s] = (float(v), replace(fixed, maps=maps, hold=h, vacuum=float(vac), stroke=s, jump=False))
        return tried[s][0]

    f0 = f(s0)
    if not math.isfinite(f0):
        return fixed
    step = max(STEP_REL * abs(s0), STEP_MIN_M)
    a, b = max(s0 - step, lo_bound), s0 + step
    fa, fb = f(a), f(b)
    # bracket a local maximum: walk outward (doubling) on the side that rises
    mid, fm = s0, f0
    for _ in range(EXPANSIONS):
        if fm >= fa and fm >= fb:
            break
        step *= 2.0
        if fa > fb and a > lo_bound:
            b, fb, mid, fm = mid, fm, a, fa
            a = max(mid - step, lo_bound)
            fa = f(a)
        elif fb >= fa:
            a, fa, mid, fm = mid, fm, b, fb
            b = mid + step
            fb = f(b)
        else:
            break
    # golden-section search for the maximum in [a, b]
    c, d = b - _GOLD * (b - a), a + _GOLD * (b - a)
    fc, fd = f(c), f(d)
    while b - a > TOL_M:
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - _GOLD * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + _GOLD * (b - a)
            fd = f(d)
    best = max(tried, key=lambda s: tried[s][0])
    if not (tried[best][0] > f0 + GAIN_REL * abs(f0) and tried[best][1] is not None):
        return fixed
    # the chosen state's hold solved again from the reference, as a plan's statics are rebuilt from it
    # (graspopt.planning.stu.slip_plan.plan_statics): the trials' warm starts leave their round-off in it
    try:
        h = nonlinear_hold(model, st0, center, best, gravity, tol=RELINEARISE_HOLD_TOL, **kw)
        maps = statics_maps(h.statics, directions, gravity, **kw)
        v, vac = score(maps, best)
    except Infeasible:
        return fixed
    if not v > f0 + GAIN_REL * abs(f0):
        return fixed
    return replace(fixed, maps=maps, hold=h, vacuum=float(vac), stroke=best, jump=False)
