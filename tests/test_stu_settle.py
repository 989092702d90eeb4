"""The skin's contacts and the joint limits settled together in the slip analysis (graspopt.planning.stu.settle).

Independent numbers: a second solver written here (:func:`_active_set`) that follows no load path: at one load it
solves the same linearised statics (``statics_maps`` on the hold's statics with a subset of the body points and a
set of locked joints, one dense solve each) by a primal-dual active-set iteration from the bilateral state (drop the
pulling points and the limits that pull, add the points inside the object and the joints past their limit, until
nothing changes). With every cup sticking the state at a load is that complementarity problem's solution whatever
the path, so the load where its first cone (friction with torsion, or the rim) binds must be the event-driven
analysis' first slip.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt._units import G0
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.formed_state import plan_reach, reference_statics
from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
from graspopt.mechanics.stu.statics import statics_maps, tangent_system
from graspopt.planning.stu.slip_plan import slip_with_body
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]


def _active_set(st, d, gravity, s, t, mb, ring, it_max=60):
    """The linear statics at stroke ``s`` and load ``t`` along ``d`` with unilateral skin points and joint limits:
    (state, points in contact, joints locked)."""
    body, nu = st.body, 6 if mb else 3
    _, Aq, _, _ = tangent_system(replace(st, locked=None, body=None), moment_balance=mb, ring=ring)
    contact = np.ones(body.nb, dtype=bool)
    locked = np.zeros(st.nq, dtype=bool) if st.locked is None else np.asarray(st.locked, dtype=bool).copy()
    seen = set()
    for _ in range(it_max):
        sub = replace(st, body=body.subset(np.flatnonzero(contact)) if contact.any() else None, locked=locked.copy())
        x = statics_maps(sub, d[None], gravity, moment_balance=mb, ring=ring).state(s, t, 0)
        # each point's force in contact, its stiffness times its gap off the object (< 0: inside)
        wb = body.k * (body.a @ x["dq"] - body.U[:, :nu] @ x["u"][:nu]) + body.w_ref
        # the finger rows' residual: at a locked joint the limit's reaction (< 0: it would pull)
        res = st.k * (st.q + x["dq"]) - st.D @ x["lam"] + Aq.T @ x["w"].reshape(-1) + body.a.T @ (contact * wb)
        new_c = np.where(contact, wb <= 1e-9, wb < -1e-9)
        new_l = np.where(locked, res >= -1e-9, st.q + x["dq"] < -1e-12)
        if np.array_equal(new_c, contact) and np.array_equal(new_l, locked):
            return x, contact, locked
        key = (new_c.tobytes(), new_l.tobytes())
        assert key not in seen, "the active-set iteration cycles"
        seen.add(key)
        contact, locked = new_c, new_l
    raise AssertionError("the active-set iteration did not converge")


def _margin(w, mu, PS, r):
    """The least of the cups' ring cones at wrenches ``w`` (m, 6) [N]: MuJoCo's elliptic cone of a condim-6 contact
    with friction (mu, mu r, r/2), (f_t/mu)^2 + (tau_n/(mu r))^2 + (tau_t/(r/2))^2 <= (f_n + P S)^2."""
    pn = w[:, 2] + PS
    ell = np.linalg.norm(
        np.c_[w[:, 0] / mu, w[:, 1] / mu, w[:, 5] / (mu * r), w[:, 3] / (r / 2), w[:, 4] / (r / 2)], axis=1
    )
    return float((pn - ell).min())


@pytest.mark.parametrize(
    ("stem", "name"),
    # the directions whose skin points pulled in a certified state before the settle step (4.30 N, 1.43 N); the
    # soccer ball's plan takes about 11 s under the 2-core host's load
    [
        ("stu_paper_rmin_a4_paper", "F1"),
        pytest.param(
            "stu_soccer_ball",
            "F1",
            marks=[
                pytest.mark.slow,
                pytest.mark.xfail(
                    strict=True,
                    reason="measured from the closing with hard joint limits: the event-driven first slip (11.304 N) "
                    "is bracketed by the active-set solver's and has no pulling skin point, but kept bilateral the "
                    "linear state's cones fail there too (margin -0.023 N): the settle step is not what lowers the "
                    "soccer ball's F1, whose certificate is the linear one with the hold's joints at their limits "
                    "(11.156 N)",
                ),
            ],
        ),
    ],
)
def test_first_slip_is_the_path_free_complementarity_solution(stem, name):
    """The event-driven first slip brackets the active-set solver's: all cones hold at 1 - 1e-4 of it, one fails
    at 1 + 1e-4. Neither state has a pulling skin point, skin points have left the object there, and with the
    linearised contacts kept bilateral the first slip would come later (the cones still hold at that load): the
    settle step is what lowers it. (The slip analysis' model: the lips at rest, the skin frictionless.)"""
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / f"{stem}.toml"))
    plan = graspopt.plan(prob)
    g, obj = prob.gripper, prob.object
    det, val, si = plan.details, plan.values, plan.si
    assert val["cup_model"] == "ring"
    model = stu_model(g)
    _, ref = reference_statics(g, obj.radius, obj.kind, val["mode"], model, reach=plan_reach(plan))
    gravity = np.array([0.0, 0.0, obj.mass * G0])
    mb = bool(val["moment_balance"])
    dirs = np.array([d["direction"] for d in det["directions"]])
    k = [d["name"] for d in det["directions"]].index(name)
    s, P, S, mu = si["tendon_stroke"], si["vacuum_pa"], det["cup_area_m2"], obj.friction
    hold = nonlinear_hold(model, ref.st, ref.wrap.center, s, gravity, moment_balance=mb, ring=True,
                          tol=RELINEARISE_HOLD_TOL)  # fmt: skip
    maps = statics_maps(hold.statics, dirs, gravity, moment_balance=mb, ring=True)
    res = slip_with_body(maps, s, P, mu, S, k, 5.0 * det["directions"][k]["planned_force_n"])
    first = min(res.first_slip, res.force)
    # the plan's event-driven first slip; its certificate is the smaller of that and the linear one with the hold's
    # joints at their limits kept (the soccer ball's F1: 11.156 N against 11.304 N, the root joints on q = 0)
    assert det["directions"][k]["first_slip_with_limit_release_n"] == pytest.approx(first, rel=1e-6)
    assert det["directions"][k]["first_slip_force_n"] <= first * (1 + 1e-9)
    assert res.body_force_max <= 1e-6
    below, c_lo, _ = _active_set(hold.statics, dirs[k], gravity, s, first * (1 - 1e-4), mb, True)
    above, _, _ = _active_set(hold.statics, dirs[k], gravity, s, first * (1 + 1e-4), mb, True)
    assert _margin(below["w"], mu, P * S, g.cup_radius) > 0.0
    assert _margin(above["w"], mu, P * S, g.cup_radius) < 0.0
    assert np.max(below["wb"], initial=-np.inf) <= 1e-9 and np.min(below["lam"]) >= 0.0
    assert np.count_nonzero(~c_lo) > 0  # skin points have left the object (measured 14 and 12)
    bilateral = maps.state(s, first, k)
    assert np.max(bilateral["wb"]) > 0.1  # N: kept bilateral, a skin point pulls at this load
    assert _margin(bilateral["w"], mu, P * S, g.cup_radius) > 1e-3  # and every cone still holds
