"""Load beyond the first slip: incremental elastic-frictional analysis of an STU grasp state.

The plan's certificate (:mod:`graspopt.planning.stu_socp`) ends where the first cup's friction cone binds
(sticking contacts). A grasp does not fail there: the saturated cup slides on its cone while the others
take the extra load. This module follows that redistribution at the plan's state (stroke, vacuum) for one
load direction, on the statics linearised at the hold state (:mod:`graspopt.mechanics.stu_statics`,
``maps.statics``), up to a stated slip.

Model (per cup c, components of its wrench ``w_c`` in the contact frame)::

    sticking   w_c = w_ref,c + K_c (A_c δq - U_c u)
    sliding    w_c = w_ref,c + K_c (A_c δq - U_c u - σ_c ê_c),   e_c · (f_t1, f_t2, τ_n/r) = μ (f_n + P S)

``σ_c >= 0`` is the cup's accumulated slide along the fixed direction ``e_c`` (the unit direction of its
friction wrench ``(f_t1, f_t2, τ_n/r)`` when it saturated; ``ê_c`` the same as a displacement: the
translations ``e_t1, e_t2`` and the twist ``e_τ / r``), so each stage is a square linear system and the
state is affine in the load between events. Events: a sticking cup reaches its cone (it starts sliding);
a wire's tension reaches 0 (it goes slack: λ = 0 from there on, the spool stays locked);
a joint held at its lower limit (``statics.locked``, the finger cannot bend outward) would need the limit to
pull (it is released), or a free joint reaches ``q = 0`` (it is locked there);
a cup's translational slide ``σ_c ‖(e_t1, e_t2)‖`` reaches ``slip`` (the end: this is the resistible force
at that slip); the object's centre has moved ``lost`` from the hold (the engine's
definition of a lost object, 10 mm; lateral loads on large objects end here, the fingers being compliant);
a cup's net compression ``f_n + P S`` or, with the ring model, its rim bound
``‖(τ_t1, τ_t2)‖ <= (r/2)(f_n + P S)`` fails (the cup lets go: the end); the stage's matrix is singular
(every cup slides: gross slip, the end). Assumptions: fixed slide directions within a stage sequence,
sliding cups do not stick again, the wire's tension limit is the motor's and not a limit here (a locked
spool holds any tension), small displacements about the hold state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from graspopt._units import G0
from graspopt.mechanics.stu_statics import StaticsMaps, tangent_system

__all__ = ["SlipResult", "force_at_slip", "plan_slip_forces"]


@dataclass(frozen=True)
class SlipResult:
    """``force`` [N] where the analysis ended, ``reason`` (``"slip"``, ``"lost"``, ``"gross_slip"``,
    ``"let_go"``, ``"cap"``), ``first_slip`` [N] (the first cone saturation: the sticking certificate's own limit),
    ``sliding`` (cups sliding at the end, by index), ``stages``."""

    force: float
    reason: str
    first_slip: float
    sliding: tuple[int, ...]
    stages: int


def _friction_components(nw: int) -> list[int]:
    return [0, 1, 5] if nw == 6 else [0, 1]


def force_at_slip(
    maps: StaticsMaps,
    stroke: float,
    vacuum: float,
    mu: float,
    cup_area: float,
    k: int,
    *,
    slip: float = 1e-3,
    lost: float = 10e-3,
    cap: float = 100.0,
    step: float = 0.02,
) -> SlipResult:
    """The load along direction ``k`` of ``maps`` at which some cup has slid ``slip`` [m] (module docstring).

    ``stroke`` [m], ``vacuum`` [Pa] the plan's state; ``cap`` [N] ends the search; ``step`` the relative
    load increment between event checks (``step x max(t, 1 N)``; events inside a step are located by
    bisection to 1e-6 x max(t, 1 N)). An event that starts and ends within one step is missed only if a
    cone is entered and left again inside it.
    """
    st = maps.statics
    nq, m, nw = st.nq, st.m, maps.nw
    ring = nw == 6
    nu = 6 if maps.moment_balance else 3
    # the unlocked rows: which joints sit at their limit changes between stages (applied in stage_solution)
    M0, Aq, Au, kc = tangent_system(replace(st, locked=None), moment_balance=maps.moment_balance, ring=ring)
    n0 = M0.shape[0]
    r = st.cup_radius
    PS = vacuum * cup_area
    # slide modes: (components of w, their scale in the cone, the cone's coefficient on f_n + P S)
    modes = {"friction": (_friction_components(nw), np.array([1.0, 1.0, 1.0 / r][: len(_friction_components(nw))]), mu)}
    if ring:  # the rim: bending beyond (r/2)(f_n + P S) tilts the cup (MuJoCo: rolling friction r/2)
        modes["rim"] = ([3, 4], np.array([1.0, 1.0]), 0.5 * r)
    wref = np.zeros(m * nw) if st.w_ref is None else np.asarray(st.w_ref)[:, :nw].reshape(m * nw)
    d = maps.directions[k]
    rhs0 = np.zeros(n0)
    rhs0[:nq] = -st.k * st.q - Aq.T @ wref
    rhs0[nq : nq + 3] = -maps.gravity
    rhs0[nq : nq + nu] -= Au.T @ wref
    rhs0[nq + nu :] = stroke - st.D.T @ st.q
    rhs1 = np.zeros(n0)
    rhs1[nq : nq + 3] = -d
    kAq, kAu = kc[:, None] * Aq, kc[:, None] * Au

    sliding: list[tuple[int, str]] = []
    dirs: dict[tuple[int, str], np.ndarray] = {}
    slack: set[int] = set()  # fingers whose wire went slack (a wire cannot push)
    # joints at their lower limit (a finger cannot bend outward): held at the hold state, released when the
    # limit would have to pull; a free joint that reaches q = 0 is locked there
    locked = np.zeros(nq, dtype=bool) if st.locked is None else np.asarray(st.locked, dtype=bool).copy()
    kfull = st.k

    stage_cache: dict[tuple, np.ndarray] = {}

    def _slide_matrix(nS: int) -> np.ndarray:
        E = np.zeros((m * nw, nS))
        for j, key in enumerate(sliding):
            c, kind = key
            comps, scale, _ = modes[kind]
            for i, comp in enumerate(comps):
                E[c * nw + comp, j] = dirs[key][i] * scale[i]  # displacement along the slide (twist: e_τ / r)
        return E

    def stage_solution(stage: tuple) -> np.ndarray:
        """(n, 2): the state at load t is X[:, 0] + t X[:, 1] (the stage's system is affine in the load; its
        matrix depends only on which cups slide and which wires are slack, so one solve serves the stage)."""
        nS = len(sliding)
        kE = kc[:, None] * _slide_matrix(nS)
        n = n0 + nS
        M = np.zeros((n, n))
        M[:n0, :n0] = M0
        M[:nq, n0:] = -(Aq.T @ kE)
        M[nq : nq + nu, n0:] = -(Au.T @ kE)
        b = np.zeros((n, 2))
        b[:n0, 0] = rhs0
        b[:n0, 1] = rhs1
        for j, key in enumerate(sliding):
            c, kind = key
            comps, scale, coef_n = modes[kind]
            row = n0 + j
            sel = [c * nw + comp for comp in comps]
            nrm = c * nw + 2
            coef = dirs[key] * scale  # e · (scaled components) - a f_n = a P S
            M[row, :nq] = coef @ kAq[sel] - coef_n * kAq[nrm]
            M[row, nq : nq + nu] = -(coef @ kAu[sel] - coef_n * kAu[nrm])
            M[row, n0:] = -(coef @ kE[sel] - coef_n * kE[nrm])
            b[row, 0] = coef_n * PS - (coef @ wref[sel] - coef_n * wref[nrm])
        for f in slack:
            M[nq + nu + f, :] = 0.0
            M[nq + nu + f, nq + nu + f] = 1.0
            b[nq + nu + f] = 0.0  # both columns
        # joints at their lower limit: δq_j = -q_j (stay at 0), the limit's reaction takes the row
        M0_rows = np.flatnonzero(locked)
        if M0_rows.size:
            M[M0_rows, :] = 0.0
            M[M0_rows, M0_rows] = 1.0
            b[M0_rows, 0] = -st.q[M0_rows]
            b[M0_rows, 1] = 0.0
        return np.linalg.solve(M, b)

    def reaction(x: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Lower-limit torque [N m] per locked joint at state x (>= 0 while the limit holds it)."""
        dq = x[:nq]
        fin = kfull * (st.q + dq) - st.D @ x[nq + nu : nq + nu + 2] + Aq.T @ w.reshape(m * nw)
        return np.where(locked, fin, 0.0)

    def solve(t: float):
        stage = (tuple(sliding), tuple(sorted(slack)), tuple(np.flatnonzero(locked).tolist()))
        X = stage_cache.get(stage)
        if X is None:
            X = stage_cache[stage] = stage_solution(stage)
        x = X[:, 0] + t * X[:, 1]
        nS = len(sliding)
        kE = kc[:, None] * _slide_matrix(nS)
        dq, u = x[:nq], x[nq : nq + nu]
        sig = x[n0:]
        w = (wref + kc * (Aq @ dq - Au @ u) - kE @ sig).reshape(m, nw)
        moved = float(np.linalg.norm(u[:3] - u_hold[:3])) if u_hold is not None else 0.0
        return w, dict(zip(sliding, sig, strict=True)), x[nq + nu : nq + nu + 2], u, moved, x

    def status(t: float):
        """(event, (cup, mode)) at load t: 'cone' (a sticking mode beyond its cone), 'slip', 'let_go' or None."""
        try:
            w, sig, lam, _, moved, x = solve(t)
        except np.linalg.LinAlgError:
            return "gross_slip", None, None
        if moved >= lost:
            return "lost", None, w
        for f in range(2):
            if f not in slack and lam[f] < -1e-9:
                return "cone", (f, "slack"), w
        r = reaction(x, w)
        j = int(np.argmin(r))
        if locked[j] and r[j] < -1e-9:
            return "cone", (j, "release"), w
        qj = st.q + x[:nq]
        j = int(np.argmin(np.where(locked, np.inf, qj)))
        if not locked[j] and qj[j] < -1e-12:
            return "cone", (j, "lock"), w
        C = w[:, 2] + PS
        if np.any(C < 0):
            return "let_go", (int(np.argmin(C)), "normal"), w
        for key, s_ in sig.items():
            if key[1] == "friction" and s_ * float(np.linalg.norm(dirs[key][:2])) >= slip:
                return "slip", key, w
        worst, over = None, 1e-12
        for kind, (comps, scale, coef_n) in modes.items():
            g = np.linalg.norm(w[:, comps] * scale, axis=1) - coef_n * C
            for c in np.flatnonzero(g > over):
                if (int(c), kind) not in dirs:
                    worst, over = (int(c), kind), float(g[c])
        if worst is not None:
            return "cone", worst, w
        return None, None, w

    u_hold = None  # solve() reads it: none yet while the hold itself is solved
    u_hold = solve(0.0)[3].copy()
    t, first, stages = 0.0, math.nan, 0
    ev, key, w = status(0.0)
    if ev is not None:  # the hold state itself is outside a cone: no load is resisted
        return SlipResult(0.0, ev, 0.0, (), 0)
    while t < cap:
        t_next = min(t + step * max(t, 1.0), cap)
        ev, key, w = status(t_next)
        if ev is None:
            t = t_next
            continue
        lo, hi = t, t_next
        while hi - lo > 1e-6 * max(lo, 1.0):
            mid = 0.5 * (lo + hi)
            if status(mid)[0] is None:
                lo = mid
            else:
                hi = mid
        ev, key, w = status(hi)
        if ev != "cone":
            return SlipResult(lo, ev, first if math.isfinite(first) else lo, _cups(sliding), stages)
        if not math.isfinite(first) and key[1] in modes:
            first = lo
        if key[1] == "slack":
            slack.add(key[0])
            stages += 1
            t = lo
            continue
        if key[1] in ("release", "lock"):
            locked[key[0]] = key[1] == "lock"
            stages += 1
            t = lo
            continue
        comps, scale, _ = modes[key[1]]
        f = status(lo)[2][key[0], comps] * scale
        dirs[key] = f / max(float(np.linalg.norm(f)), 1e-15)
        sliding.append(key)
        stages += 1
        t = lo
    return SlipResult(cap, "cap", first if math.isfinite(first) else cap, _cups(sliding), stages)


def _cups(sliding: list[tuple[int, str]]) -> tuple[int, ...]:
    return tuple(sorted({c for c, kind in sliding if kind == "friction"}))


def plan_slip_forces(problem: Any, plan: Any, *, slip: float = 1e-3) -> dict[str, SlipResult]:
    """:func:`force_at_slip` along each direction of an STU ``plan`` of ``problem`` (name -> result).

    The statics are rebuilt at the plan's state: the wrap, the nonlinear hold at the plan's stroke
    (:func:`graspopt.mechanics.stu_hold.nonlinear_hold`) and the maps linearised there, as the planner does.
    """
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu_hold import nonlinear_hold
    from graspopt.mechanics.stu_statics import statics_at_wrap, statics_maps

    g, obj, task = problem.gripper, problem.object, problem.task
    det, val, si = plan.details, plan.values, plan.si
    model = stu_model(g)
    wrap, st = statics_at_wrap(g, obj.radius, val["mode"], model)
    gravity = np.array([0.0, 0.0, obj.mass * G0 if task.gravity else 0.0])
    ring = val.get("cup_model") == "ring"
    mb = bool(val.get("moment_balance", True))
    dirs = np.array([d["direction"] for d in det["directions"]], dtype=float)
    hold = nonlinear_hold(model, st, wrap.center, si["tendon_stroke"], gravity, moment_balance=mb, ring=ring)
    maps = statics_maps(hold.statics, dirs, gravity, moment_balance=mb, ring=ring)
    out = {}
    for k, d in enumerate(det["directions"]):
        cap = 5.0 * max(float(d["planned_force_n"]), 1.0)
        out[d["name"]] = force_at_slip(
            maps, si["tendon_stroke"], si["vacuum_pa"], obj.friction, det["cup_area_m2"], k, slip=slip, cap=cap
        )
    return out
