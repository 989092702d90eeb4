"""What the STU plan reports about forming its grasp from the open hand and about its limits (issue 23, points 1, 2, 5).

- **Formation** (:func:`formation_details`): the closing from the open hand to the plan's stroke
  (:func:`graspopt.mechanics.stu.formation.formation`): the winding at first touch, which of the planned cups
  seal (their lip comes within its reach, :mod:`graspopt.mechanics.stu.lip`, of the object on the way) and the cups' smallest gaps. The planner
  certifies only sealed cups: a planned cup that does not seal is left out of the contact set and the state is
  chosen again (:func:`unsealed_cups`).
- **The body** (:func:`hold_clearance`): the skin's smallest clearance from the object in the certified hold state
  (``min_body_clearance_mm``; negative: the finger's body lies inside the object, which the statics, whose only
  contacts are the cups, do not prevent).
- **Limits** (:func:`limit_check`): in the hold and in every certified load state, each joint within its URDF
  limits ``[0, q_max]`` (small-displacement states from the linearisation point) and each wire's tension
  non-negative (a wire cannot push): ``joint_limits_ok``, ``wire_slack_ok``, with the worst excursions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "formation_details",
    "unsealed_cups",
    "hold_clearance",
    "limit_check",
    "certified_limit_check",
    "nonlinear_first_slip",
    "limit_aware_certificate",
    "NO_STATE_METHOD",
]

#: the certificate method of a direction whose nonlinear statics have no state past its certificate: a plan claims no
#: load beyond it (``planned_force_n`` there is the certificate; ``graspopt validate``'s model at the same slip too)
NO_STATE_METHOD = "nonlinear:no_state"

#: a joint beyond its limit by less than this [rad] counts as at it (the hold solver's own tolerance is 1e-9)
LIMIT_TOL_RAD = 1e-6


def formation_details(
    grip: Any, obj: Any, center: np.ndarray, stroke: float, planned: list[str], f: Any = None, st: Any = None
) -> dict[str, Any]:
    """The formation's report for a plan at ``stroke`` [m] with the object centre ``center`` (3,) [m] and the planned
    cups' URDF names ``planned`` (module docstring). Keys: ``cups_planned``, ``cups_sealed`` ({side: names}),
    ``cups_unsealed``, ``first_touch_stroke_mm`` (``None``: nothing touches), ``lip_reach_mm``,
    ``cup_gap_min_mm`` ({cup: its smallest gap on the way}), ``cup_gap_final_mm`` (at the stroke, the frictionless
    closing's, without the vacuum's hold), ``formed_body_clearance_mm``, ``converged``; with the reference statics
    ``st`` (:mod:`graspopt.mechanics.stu.formed_state`) ``skin_friction`` (the skin's friction coefficient in the
    statics, 0: frictionless), ``lip_shear`` (the lips stuck where they sealed) and, if so,
    ``lip_preload_n`` ({cup: the lip's spring force on the object at the reference stroke, (t1, t2, n) in its
    contact frame [N]})."""
    from graspopt.mechanics.stu.formation import formation
    from graspopt.mechanics.stu.lip import lip_reach

    sphere = obj.kind == "sphere"
    given = f is not None
    if f is None:  # (the lips' reach at the pump's limit: the most the closing can seal)
        reach = lip_reach(grip, grip.vacuum_max)
        f = formation(grip, obj.radius, float(center[2]), stroke, sphere=sphere, lip_reach=reach)
    sealed = f.sealed(tuple(planned))
    gap = {
        f"{side}_cup_{n}": float(g) * 1e3
        for side in ("right", "left")
        for n, g in zip(f.cup_names, f.cup_gap, strict=True)
    }
    fin = {
        f"{side}_cup_{n}": float(g) * 1e3
        for side in ("right", "left")
        for n, g in zip(f.cup_names, f.cup_gap_final, strict=True)
    }
    flat = {n for v in sealed.values() for n in v}
    return {
        "cups_planned": len(planned),
        "cups_sealed": sealed,
        "cups_sealed_count": len(flat),
        "cups_unsealed": [n for n in planned if n not in flat],
        "first_touch_stroke_mm": None if f.first_touch_stroke is None else f.first_touch_stroke * 1e3,
        "lip_reach_mm": f.lip_reach * 1e3,
        "cup_gap_min_mm": {n: gap[n] for n in planned},
        "cup_gap_final_mm": {n: fin[n] for n in planned},
        "formed_body_clearance_mm": f.body_clearance * 1e3,
        "converged": f.converged,
        # the closing's stroke at which the contact set is taken (the formed reference, graspopt.mechanics.stu.
        # formed_state): only its sealed cups are certified
        "reference_stroke_mm": f.stroke * 1e3,
        "sealed_only": given,
        **_lip_details(st),
    }


def _lip_details(st: Any) -> dict[str, Any]:
    """``lip_shear`` and ``lip_preload_n`` of :func:`formation_details` (none without the statics ``st``)."""
    if st is None:
        return {}
    bm = st.body_model
    skin = {"skin_friction": float(bm.mu) if bm is not None else 0.0}  # the skin's friction in the statics (0: none)
    if st.anchors is None:
        return {"lip_shear": False, **skin}
    pre = {n: [float(v) for v in w[:3]] for n, w in zip(st.names, np.asarray(st.w_ref), strict=True)}
    return {"lip_shear": True, "lip_preload_n": pre, **skin}


def unsealed_cups(details: dict[str, Any]) -> frozenset[str]:
    """The planned cups the formation does not seal (``details`` of :func:`formation_details`)."""
    return frozenset(details["cups_unsealed"])


def hold_clearance(grip: Any, obj: Any, model: Any, q: np.ndarray, center: np.ndarray) -> float:
    """The skin's smallest clearance [mm] from the object at the configuration ``q`` (nq,) with the object centre
    ``center`` (3,) [m] (:func:`graspopt.mechanics.stu.formation.body_clearance`)."""
    from graspopt.mechanics.stu.formation import body_clearance

    return body_clearance(grip, model, np.asarray(q, dtype=float), np.asarray(center, dtype=float), obj.radius,
                          sphere=obj.kind == "sphere") * 1e3  # fmt: skip


def limit_check(maps: Any, stroke: float, loads: dict[int, float], upper: np.ndarray) -> dict[str, Any]:
    """Joint limits and wire tensions in the hold and each certified load state (``loads``: direction index ->
    force [N]) of the linear ``maps`` at ``stroke`` [m]; ``upper`` (nq,) the joints' upper limits [rad].

    Returns ``joint_limits_ok``, ``joint_limit_excess_rad`` (the largest excursion past a limit, 0 where none),
    ``joint_limit_state`` (where it is: ``"hold"`` or the direction index), ``wire_slack_ok``,
    ``wire_tension_min_n``."""
    q0 = maps.statics.q
    worst, where, lam_min = 0.0, None, np.inf
    body_max, body_hold = -np.inf, 0.0  # the body points' largest force (> 0: a linearised contact pulling)
    for k in [None, *loads]:
        x = maps.state(stroke, 0.0 if k is None else loads[k], k)
        q = q0 + x["dq"]
        exc = float(max(np.max(-q), np.max(q - upper), 0.0))
        if exc > worst:
            worst, where = exc, "hold" if k is None else k
        lam_min = min(lam_min, float(np.min(x["lam"])))
        if "wb" in x and x["wb"].size:
            wn = x["wb"][maps.statics.body.normal]  # (the normal rows: the skin's push)
            body_max = max(body_max, float(np.max(wn)))
            if k is None:
                body_hold = float(-np.sum(wn))
    return _limit_report(worst, where, lam_min, body_hold, body_max)


def nonlinear_limit_check(hold: Any, states: dict[int, Any], upper: np.ndarray) -> dict[str, Any]:
    """:func:`limit_check` on the **nonlinear** hold states: the plan's ``hold`` and each direction's state at its
    certificate (``states``: direction index -> :class:`~graspopt.mechanics.stu.hold.HoldState`), where the joints'
    lower limits and the wires are the statics' own active sets and the skin's contacts unilateral (so its pull is 0
    by construction); ``upper`` (nq,) the joints' upper limits [rad]."""
    worst, where, lam_min = 0.0, None, np.inf
    for k, h in [(None, hold), *states.items()]:
        exc = float(max(np.max(-h.q), np.max(h.q - upper), 0.0))
        if exc > worst:
            worst, where = exc, "hold" if k is None else k
        lam_min = min(lam_min, float(np.min(h.lam)))
    body = hold.statics.body
    wn = body.w_ref[body.normal] if body is not None and body.nb else np.zeros(0)
    body_max = max([float(np.max(wn))] if wn.size else [-np.inf])
    return _limit_report(worst, where, lam_min, float(-np.sum(wn)), body_max)


def _limit_report(worst: float, where: Any, lam_min: float, body_hold: float, body_max: float) -> dict[str, Any]:
    """The limit report of :func:`limit_check` and :func:`certified_limit_check` from the extremes over the states."""
    return {
        "joint_limits_ok": worst <= LIMIT_TOL_RAD,
        "joint_limit_excess_rad": worst,
        "joint_limit_state": where,
        "wire_slack_ok": lam_min >= -1e-9,
        "wire_tension_min_n": lam_min,
        # the finger body's contacts (graspopt.mechanics.stu.body): the object's push on the skin in the hold [N], and
        # whether every body contact stays compressive in the hold and the certified load states
        "body_force_hold_n": body_hold,
        "body_contact_ok": bool(body_max <= 1e-6),
        "body_force_max_n": None if not np.isfinite(body_max) else body_max,
    }


def certified_limit_check(
    q0: np.ndarray, upper: np.ndarray, paths: dict[Any, tuple[Any, float]], normal: np.ndarray | None = None
) -> dict[str, Any]:
    """:func:`limit_check`'s report on the states the certificate follows: each direction's slip analysis' own path
    (``paths``: direction index -> (:class:`~graspopt.planning.stu.slip_state.SlipPath`, certified load [N])) at
    every load from 0 (the hold) to its certified load, its joints about ``q0`` (nq,), the statics' linearisation
    point, against ``[0, upper]`` [rad]. The path is piecewise affine in the load, so its pieces' ends are where
    each quantity has its extremes (:meth:`~graspopt.planning.stu.slip_state.SlipPath.points`).
    ``joint_limit_state`` is ``"hold"`` (load 0) or the direction index; ``body_force_max_n`` the largest force of a
    skin point in contact (> 0: a linearised contact pulling; ``None`` without skin contacts); ``normal`` (nb,) bool
    the skin rows that are normal forces (``BodyStatics.normal``; ``None``: all of them)."""
    worst, where, lam_min = 0.0, None, np.inf
    body_max, body_hold = -np.inf, 0.0
    for k, (path, t) in paths.items():
        for x, s in path.points(t):
            q = q0 + s["dq"]
            exc = float(max(np.max(-q), np.max(q - upper), 0.0))
            if exc > worst:
                worst, where = exc, "hold" if x == 0.0 else k
            lam_min = min(lam_min, float(np.min(s["lam"])))
            if s.get("wb") is not None and s["wb"].size:
                nrm = np.ones(s["wb"].size, dtype=bool) if normal is None else normal
                on = nrm.copy()
                on[list(s["released"])] = False
                if np.any(on):
                    body_max = max(body_max, float(np.max(s["wb"][on])))
                if x == 0.0:
                    body_hold = float(-np.sum(s["wb"][nrm]))
    # what these are read from (issue 23, point 5): the slip analysis' settled states, not the bilateral maps
    return {**_limit_report(worst, where, lam_min, body_hold, body_max), "limit_states": "slip_path"}


#: bisection steps of :func:`nonlinear_first_slip` (the bracket halves per step)
BISECT_STEPS = 10


def nonlinear_first_slip(
    model: Any,
    st0: Any,
    center: np.ndarray,
    stroke: float,
    gravity: np.ndarray,
    direction: np.ndarray,
    t_hi: float,
    *,
    mu: float,
    vacuum: float,
    cup_area: float,
    tension_max: float,
    start: Any = None,
    check: Any = None,
    ring_cone: str = "pooled",
    **kw: Any,
) -> tuple[float, str]:
    """The largest load [N] along ``direction`` (3,) up to ``t_hi`` that the **nonlinear** statics hold at ``stroke``
    with every cup sticking inside its cone, each wire within ``[0, tension_max]`` and each joint within its limits
    (:func:`graspopt.mechanics.stu.hold.nonlinear_hold`: the joints' lower limits and the one-sided wires as its
    active sets), by bisection from the hold ``start`` (``check(where)`` before each hold: the plan's time bound,
    :class:`graspopt.planning.stu.budget.TimeBudget`); and what ends it (``"friction_cone"``, ``"tendon_max"``,
    ``"no_state"`` where the statics have no solution, ``"cap"`` at ``t_hi``).

    For a direction whose linear certificate puts a joint past its limit: the linear maps keep the hold's free joints
    free, so the state they certify is not the hand's (issue 23, point 5)."""
    from graspopt.errors import Infeasible
    from graspopt.mechanics.stu.hold import cone_margin, nonlinear_hold

    d = np.asarray(direction, dtype=float)
    state = {"h": start}

    def holds(t: float) -> str | None:
        if check is not None:
            check(f"the nonlinear statics at {t:.4g} N")
        try:
            h = nonlinear_hold(model, st0, center, stroke, gravity, load=t * d, start=state["h"], **kw)
        except Infeasible:
            return "no_state"
        if np.min(cone_margin(h, mu, vacuum, cup_area, ring_cone)) < 0:
            return "friction_cone"
        if np.max(h.lam) > tension_max:
            return "tendon_max"
        state["h"] = h
        return None

    why = holds(t_hi)
    if why is None:
        return t_hi, "cap"
    lo, hi = 0.0, t_hi
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (lo + hi)
        w = holds(mid)
        if w is None:
            lo = mid
        else:
            hi, why = mid, w
    return lo, why


def margin_first_slip(model: Any, st0: Any, center: np.ndarray, stroke: float, gravity: np.ndarray,
                      direction: np.ndarray, t_guess: float, *, mu: float, vacuum: float, cup_area: float,
                      tension_max: float, start: Any, check: Any = None, ring_cone: str = "pooled",
                      upper: np.ndarray | None = None, seen: list | None = None,
                      **kw: Any) -> tuple[float, str, Any]:  # fmt: skip
    """:func:`nonlinear_first_slip` by the cups' least cone margin (and the wires' to ``tension_max``) as a function
    of the load: from :data:`MARGIN_FIRST` x ``t_guess`` [N] by secants through the margins (the hold's at 0) to a
    bracket of its sign change, then the Illinois variant of regula falsi (halving where the statics have no state or
    a joint passes its upper limit ``upper`` (nq,) [rad]), to :data:`MARGIN_TOL_REL` of the load. The margins are
    nearly affine in the load, so a few holds settle it where bisection from a loose bracket needs a dozen. Returns
    ``(load, what ends it, the hold state at that load)`` (``start`` where no load holds).

    ``seen``: the holds of earlier searches along this direction from the same ``start`` (a list of ``(load, state or
    None where it has none)``, appended to here). The holds do not depend on the vacuum, only the margins do: the
    search at another vacuum starts from the bracket its margins give on them."""
    from graspopt.errors import Infeasible
    from graspopt.mechanics.stu.hold import cone_margin, nonlinear_hold

    d = np.asarray(direction, dtype=float)
    state = {"h": start}
    seen = [] if seen is None else seen

    def value(h: Any) -> tuple[float | None, str]:
        """The least margin of hold ``h`` (``None`` past a joint's upper limit) and what it is."""
        if upper is not None and float(np.max(h.q - upper)) > LIMIT_TOL_RAD:
            return None, "joint_limit"
        mc = float(np.min(cone_margin(h, mu, vacuum, cup_area, ring_cone)))
        mt = float(tension_max - np.max(h.lam))
        return (mc, "friction_cone") if mc <= mt else (mt, "tendon_max")

    def margin(t: float) -> tuple[float | None, str]:
        if check is not None:
            check(f"the nonlinear statics at {t:.4g} N")
        try:
            h = nonlinear_hold(model, st0, center, stroke, gravity, load=t * d, start=state["h"], fallback=False,
                               max_iter=MARGIN_HOLD_ITER, **kw)  # fmt: skip
        except Infeasible:
            seen.append((t, None))
            return None, "no_state"
        seen.append((t, h))
        m, w = value(h)
        if m is not None and m >= 0.0:
            state["h"] = h
        return m, w

    lo, hi, m_hi, why = 0.0, None, None, "cap"
    m_lo = float(np.min(cone_margin(start, mu, vacuum, cup_area, ring_cone))) if start is not None else None
    if m_lo is not None:
        m_lo = min(m_lo, float(tension_max - np.max(start.lam)))
    t = max(MARGIN_FIRST * float(t_guess), 1e-3)
    for t_s, h_s in sorted(seen, key=lambda x: x[0]):  # the bracket the earlier holds give (up to the first failure)
        m, w = (None, "no_state") if h_s is None else value(h_s)
        if m is None or m < 0.0:
            hi, m_hi, why = t_s, m, w
            break
        lo, m_lo, state["h"] = t_s, m, h_s
    if hi is not None:
        if hi - lo <= MARGIN_TOL_REL * max(hi, 0.1):
            return lo, why, state["h"]
        t = 0.5 * (lo + hi) if m_hi is None or m_lo is None else lo + (hi - lo) * m_lo / (m_lo - m_hi)
        t = min(max(t, lo + 0.01 * (hi - lo)), hi - 0.01 * (hi - lo))
    elif lo > 0.0:
        t = max(t, MARGIN_REACH * lo)
    side = 0
    for _ in range(MARGIN_EVALS):
        m, w = margin(t)
        if m is not None and m >= 0.0:
            if m_lo is not None and hi is None and m < m_lo:  # no bracket yet: the secant through the last two
                t_next = t + (t - lo) * m / (m_lo - m)
                lo, m_lo = t, m
                t = min(t_next * (1.0 + MARGIN_TOL_REL), MARGIN_REACH * t)
                continue
            lo, m_lo = t, m
            side = 1 if side >= 0 else 0
        else:
            hi, m_hi, why = t, m, w
            side = -1 if side <= 0 else 0
        if hi is None:
            t = MARGIN_REACH * t
            continue
        if hi - lo <= MARGIN_TOL_REL * max(hi, 0.1):
            break
        if m_hi is None or m_lo is None:
            t = 0.5 * (lo + hi)
        else:  # regula falsi, the end that stayed twice halved (Illinois)
            a_lo, a_hi = m_lo, m_hi
            if side >= 2:
                a_hi *= 0.5
            elif side <= -2:
                a_lo *= 0.5
            t = lo + (hi - lo) * a_lo / (a_lo - a_hi)
            t = min(max(t, lo + 0.01 * (hi - lo)), hi - 0.01 * (hi - lo))
        side += 1 if side > 0 else (-1 if side < 0 else 0)
    return lo, why, state["h"]


#: :func:`margin_first_slip`: holds at most, the bracket's width at which it ends (relative to the load), the first
#: load as a fraction of the guess, the most a secant step or an unbracketed step may multiply the load by, and the
#: iterations a probing hold may take (one that fails costs them all)
MARGIN_EVALS = 16
MARGIN_TOL_REL = 2e-3
MARGIN_FIRST = 0.25
MARGIN_REACH = 4.0
MARGIN_HOLD_ITER = 80


def skin_least_vacuum(model: Any, st: Any, wrap: Any, nl: Any, stroke: float, gravity: np.ndarray, dirs: np.ndarray,
                      load: float, cup_area: float, mu: float, ring_cone: str, kw: dict, check: Any = None) -> float:  # fmt: skip
    """The least vacuum [Pa] at which the nonlinear statics at ``stroke`` (the skin re-anchored at its hold, as
    :func:`limit_aware_certificate` takes it) keep every cup inside its cone in the hold and at ``load`` / 2 and
    ``load`` [N] along each direction of ``dirs`` (the holds do not depend on the vacuum; the cones' radii do:
    :func:`~graspopt.mechanics.stu.cone.vacuum_to_hold`). ``inf`` where a hold has no state."""
    from dataclasses import replace

    from graspopt.errors import Infeasible
    from graspopt.mechanics.stu.cone import cone_modes, vacuum_to_hold
    from graspopt.mechanics.stu.hold import nonlinear_hold

    h0 = nonlinear_hold(model, st, wrap.center, stroke, gravity, start=nl, **kw)
    st_c = replace(st, body_model=st.body_model.reanchored(h0.q, wrap.center + h0.u[:3], h0.u[3:]))
    modes = cone_modes(h0.w.shape[1], st.cup_radius, mu, ring_cone)
    need = vacuum_to_hold(h0.w, cup_area, modes)
    for d in np.asarray(dirs, dtype=float):
        h = h0
        for f in (0.5, 1.0):
            if check is not None:
                check(f"the nonlinear statics at {f * load:.4g} N")
            try:
                h = nonlinear_hold(model, st_c, wrap.center, stroke, gravity, load=f * load * d, start=h, **kw)
            except Infeasible:
                return np.inf
            need = max(need, vacuum_to_hold(h.w, cup_area, modes))
    return float(need)


def limit_aware_certificate(model, st, wrap, maps, nl, stroke, gravity, dirs, per_dir, vacuum, mu, cup_area, t_max, kw,
                            check=None, ring_cone="pooled", skin=False, paths=None):  # fmt: skip
    """Per direction the certificate with the joints' limits kept: the linear one where its state keeps every joint
    within ``[0, q_max]``, else :func:`graspopt.planning.stu.formed.nonlinear_first_slip` (up to the linear value
    x 3; ``check`` the plan's time bound, before each nonlinear hold). ``skin``: the skin's friction is in the
    statics (:mod:`graspopt.mechanics.stu.body`): every direction by the nonlinear statics, from the hold at
    ``stroke`` with the skin re-anchored there (:meth:`~graspopt.mechanics.stu.body.BodyModel.reanchored`: the load
    meets the skin as incremental friction does), by :func:`margin_first_slip` from the linear value. Returns
    ``(per_dir, method per direction, states)``: ``states`` (``skin`` only, else empty) direction index -> the
    nonlinear hold state at its certificate (a mirror twin's solved once more at its twin's load), and ``"hold"`` ->
    the hold at ``stroke`` they start from. ``paths``: a dict the calls of one plan share (the same maps, stroke and
    ``nl``; the vacuum may differ): the hold at ``stroke`` and each direction's holds, which do not depend on the
    vacuum (:func:`margin_first_slip`'s ``seen``)."""
    from dataclasses import replace

    from graspopt.mechanics.stu.hold import nonlinear_hold

    upper = model.upper_limits()
    out, how, states = list(per_dir), [], {}
    done: dict[tuple, tuple[float, str]] = {}  # mirror twins (y -> -y: the hand is symmetric) solved once
    start, st_c = nl, st
    paths = {} if paths is None else paths
    if skin:
        if "start" not in paths:
            h0 = nonlinear_hold(model, st, wrap.center, stroke, gravity, start=nl, **kw)
            paths["start"] = (h0, replace(st, body_model=st.body_model.reanchored(h0.q, wrap.center + h0.u[:3],
                                                                                  h0.u[3:])))  # fmt: skip
        start, st_c = paths["start"]
        states["hold"] = start
    for k, t in enumerate(per_dir):
        if not skin and limit_check(maps, stroke, {k: t}, upper)["joint_limits_ok"]:
            how.append("linear")
            continue
        key = (round(float(dirs[k][0]), 12), round(abs(float(dirs[k][1])), 12), round(float(dirs[k][2]), 12))
        if key in done:
            out[k], why = done[key]
            how.append(f"nonlinear:{why}")
            if skin:  # the twin's own state (its cups the mirror's), from the hold at the same load
                twin = paths.setdefault(("twin", k), {})
                if out[k] not in twin:
                    if check is not None:
                        check(f"the nonlinear statics at {out[k]:.4g} N")
                    twin[out[k]] = nonlinear_hold(model, st_c, wrap.center, stroke, gravity, load=out[k] * dirs[k],
                                                  start=start, **kw)  # fmt: skip
                states[k] = twin[out[k]]
            continue
        if skin:
            t_nl, why, states[k] = margin_first_slip(model, st_c, wrap.center, stroke, gravity, dirs[k], t, mu=mu,
                                                     vacuum=vacuum, cup_area=cup_area, tension_max=t_max, start=start,
                                                     check=check, ring_cone=ring_cone, upper=upper,
                                                     seen=paths.setdefault(("direction", key), []), **kw)  # fmt: skip
        else:
            t_nl, why = nonlinear_first_slip(model, st, wrap.center, stroke, gravity, dirs[k], 3.0 * max(t, 0.1),
                                             mu=mu, vacuum=vacuum, cup_area=cup_area, tension_max=t_max, start=nl,
                                             check=check, ring_cone=ring_cone, **kw)  # fmt: skip
        out[k] = t_nl
        done[key] = (t_nl, why)
        how.append(f"nonlinear:{why}")
    return out, how, states
