"""The sliding state of the sheet-edge contact (``simulate_contact(..., drag_mode="slide")``, issue 24 point 1).

A stick drag of the edge across a soft tip measures the contact's limit as the largest V'/N' on the way to gross
sliding; on the silicone disc that path stalls (the surface ahead of the sticking edge is crushed,
docs/models/sheet.md). Here the contact is held *fully sliding* instead: the slip at every contact point is
dominated by a bias of the obstacle's motion across the axis, so the friction traction is μ t_n along the
obstacle's motion wherever the edge bears (its sign smoothed where the surface turns across the axis). The tip's
state at a position is then an elastic equilibrium that does not depend on the path, solved by continuation:
from the push (μ ramped 0 → μ; ``slide_from``: the rest of the push already sliding) or from a stick drag at
``slide_after`` (the bias ramped up there), then the edge moved in steps. Each solve is a pseudo-transient
continuation (damped solves, c (u − u_prev), repeated to the fixed point, then undamped). The record's V'/N' is
the sliding limit at each position (``ContactCurve.slide_start`` the first such record).
"""

from __future__ import annotations

import logging
import math

from graspopt.errors import SolverFailed

__all__ = ["slide_drag"]

log = logging.getLogger("graspopt.validation.fe.sheet_contact")


def slide_drag(
    out,
    case,
    par,
    mu,
    gf,
    gu,
    gux,
    prev,
    step,
    set_eps,
    forces,
    contact_stats,
    jmin,
    stretch_min,
    counter,
    drag,
    sign_width,
    c_damp,
    c_unit,
    space,
    push_rest,
    uy0=0.0,
    eps_stick=None,
):
    """``drag_mode="slide"``: the gross-sliding state at each position of the edge across the axis. With the whole
    contact sliding the friction traction is μ t_n along the obstacle's motion at every point, so the tip's state
    at a position is an elastic equilibrium that does not depend on the path (no stick history, no crushed
    surface dragged along): μ ramped from 0 at the push's position, then the edge moved in steps, each one
    solved from the last. The record's V'/N' is the sliding limit at each position; ``sliding`` true."""

    saved = gu.vec.CreateVector()

    def solve(update: dict) -> bool:
        """pseudo-transient continuation: a solve that fails is retried with a body force c (u − u_prev) (c from
        1 E/R² up, ×8 per failure, to 1e7: at the contact's scale the penalty k_n h needs c h² ≫ it); each damped
        solve that goes through halves c (u_prev the new state), until an undamped solve goes through"""
        c = 0.0
        for _k in range(80):
            c_damp.Set(c * c_unit)
            if not step(update):
                if c >= 1e7:
                    break
                c = 1.0 if c == 0.0 else 8 * c
                continue
            prev.vec.data = gu.vec
            if c == 0.0:
                return True
            c = 0.0 if c < 1e-2 else c / 2
        c_damp.Set(0.0)
        return False

    mu_end = case.mu
    par["Ux_prev"].Set(float(gux.vec[0]))
    prev.vec.data = gu.vec
    if eps_stick is not None:
        # from a stick drag: the slip bias b ramped up at the current position (more and more of the contact
        # saturating into sliding), ε held, then ε widened to the sign width × b
        upd = {"Uy": uy0, "Uy_prev": uy0}
        b = 0.3 * eps_stick
        while b < 1e3:
            b_try = min(1e3, 3 * b)
            saved.data = gu.vec
            par["bias"].Set(b_try)
            par["eps"].Set(eps_stick if b_try < 1e3 else 1e3 * sign_width)
            if not solve(upd):
                gu.vec.data = saved
                prev.vec.data = saved
                par["bias"].Set(b)
                raise SolverFailed(
                    f"FE sheet contact: the switch to sliding stalled at bias {b_try:.3g}", status="newton"
                )
            b = b_try
            log.info("slide switch: bias %.3g solved", b)
        return _slide_positions(
            out, case, par, gu, prev, solve, forces, contact_stats, jmin, stretch_min, counter, drag, uy0
        )
    # the slip direction's sign smoothed over |τ_y| < sign_width (where the edge's surface turns across the axis
    # and its motion is along the normal): ε = sign_width × the bias
    par["bias"].Set(1e3)
    par["eps"].Set(1e3 * sign_width)
    mu.Set(0.0)
    if not solve({"Uy": 0.0, "Uy_prev": 0.0}):
        raise SolverFailed("FE sheet contact: the frictionless state stalled", status="newton")
    m, dm = 0.0, 0.25 * mu_end
    saved = gu.vec.CreateVector()
    while m < mu_end - 1e-12:
        m_try = min(mu_end, m + dm)
        saved.data = gu.vec
        mu.Set(m_try)
        if not solve({"Uy": 0.0, "Uy_prev": 0.0}):
            gu.vec.data = saved
            prev.vec.data = saved
            dm /= 2
            if dm < mu_end / 256:
                raise SolverFailed(f"FE sheet contact: the sliding state stalled past mu {m:.4g}", status="newton")
            continue
        m = m_try
        log.info("slide: mu %.4g solved", m)
    # the rest of the push with the edge sliding (the sliding state continued in depth)
    pushed, dh = 0.0, min(0.05, push_rest)
    while pushed < push_rest - 1e-9:
        hk = min(dh, push_rest - pushed)
        saved.data = gu.vec
        x_old = par["Uxt"].Get()
        par["Ux_prev"].Set(x_old - hk)
        if not solve({"Uxt": x_old - hk, "Uy": 0.0, "Uy_prev": 0.0}):
            gu.vec.data = saved
            prev.vec.data = saved
            par["Uxt"].Set(x_old)
            dh /= 2
            if dh < 1e-4:
                raise SolverFailed(f"FE sheet contact: the sliding push stalled at +{pushed:.4g} mm", status="newton")
            continue
        pushed += hk
        dh = min(0.1, 1.5 * dh)
        n_f, _ = forces()
        out.normal_depth.append(out.normal_depth[-1] + hk * 1e-3)
        out.normal_force.append(n_f)
        log.info("slide push +%.4g mm: N' %.4g N/m", pushed, n_f)
    return _slide_positions(
        out, case, par, gu, prev, solve, forces, contact_stats, jmin, stretch_min, counter, drag, 0.0
    )


def _slide_positions(out, case, par, gu, prev, solve, forces, contact_stats, jmin, stretch_min, counter, drag, uy0):
    """The sliding state at positions uy0, uy0 + h, ... up to ``drag`` [mm] (each solved from the last)."""
    uy, h = uy0, min(0.05, drag / 10)
    out.slide_start = len(out.drag)
    while True:
        n_f, v_f = forces()
        _, tilt, yc = contact_stats()
        out.drag.append(uy * 1e-3)
        out.tangential.append(v_f)
        out.normal.append(n_f)
        out.slip.append(0.0)
        out.tilt.append(tilt)
        out.centroid.append(yc * 1e-3)
        out.jmin.append(jmin())
        out.stretch_min.append(stretch_min())
        out.penetration.append(math.nan)
        out.face_share.append(math.nan)
        out.slip_share.append(1.0)
        out.damping_force.append(0.0)
        if out.jmin[-1] <= 0 and out.inverted_at is None:
            out.inverted_at = uy * 1e-3
        log.info("slide %.4g mm: V'/N' %.4f, tilt %.3g deg, jmin %.3g", uy, v_f / n_f, math.degrees(tilt), out.jmin[-1])
        if uy >= drag - 1e-12:
            break
        hh, ok = min(h, drag - uy), False
        for _ in range(4):
            if solve({"Uy": uy + hh, "Uy_prev": uy + hh}):
                ok = True
                break
            hh /= 2
        if not ok:
            out.stall = {"drag_mm": uy, "step_mm": hh, "jmin_x_y_mm": jmin(True)}
            break
        uy += hh
    out.sliding = True
    out.newton = counter["it"]
    return out
