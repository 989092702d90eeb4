"""The STU plan's certified states are the slip analysis' own (issue 23, point 5).

The plan's ``joint_limits_ok``, ``wire_slack_ok``, ``contacts[].normal_force_n`` and ``directions[].tendon_tension_n``
are read from the event-driven analysis at the certified load (its joints held on their limits and skin points
released where it settles them: graspopt.planning.stu.slip_state), not from the bilateral linear maps.

Independent number: the **nonlinear** statics (graspopt.mechanics.stu.hold.nonlinear_hold: full kinematics, the
joints' lower limits and one-sided wires as Newton active sets, the skin's contacts unilateral) at the same load, from
the plan's hold (where Newton from the hold does not converge at the load, R_min F1 at 45.3 N: followed in ten equal
load steps from the hold). Tolerances are those of the linearisation about the hold, measured on the four files
(soccer, melon, pen, R_min silica gel, 11 directions): joints within 0.0056 rad (stated 0.01), wire tensions within
2.0 % (stated 3 %), cup normal forces within 0.31 x the load (stated 0.35 x: the melon's +-y, 0.94 N at its root
cups, which the nonlinear statics nearly unload; 0.88 N = 0.25 x the load with the closing's joint limits as soft
penalties); where the bilateral linear state puts a joint past its limit (melon +-y: -0.049 rad, R_min F1:
-0.0069 rad) the analysis' joints are 15x and 6.6x closer to the nonlinear ones (stated: at least 3x). The plan's
reported normal forces are the analysis' re-run from the plan to 1e-8 N (the hold is re-solved to that tolerance,
:data:`~graspopt.mechanics.stu.hold.RELINEARISE_HOLD_TOL`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
from graspopt.planning.stu.slip_plan import plan_slip_forces, plan_statics

ROOT = Path(__file__).resolve().parents[1] / "problems"
FILES = ["stu_soccer_ball", "stu_melon", "stu_fountain_pen", "stu_paper_rmin_silica_gel"]


def _load(name: str, **task):
    """A shipped file's problem, its task keys ``task`` replaced."""
    import tomllib

    from graspopt.io.problem import parse_problem

    with open(ROOT / f"{name}.toml", "rb") as fh:
        data = tomllib.load(fh)
    data["task"].update(task)
    return parse_problem(data, name=name)


@pytest.fixture(scope="module", params=FILES)
def case(request):
    """The file with the linear slip analysis' model: the lips at rest and the skin frictionless (the planner's named
    simplifications; the default's states are the nonlinear statics', below)."""
    prob = _load(request.param, lip_shear=False, skin_friction=False)
    plan = graspopt.plan(prob)
    sp = plan_statics(prob, plan)
    return request.param, prob, plan, sp, plan_slip_forces(prob, plan)


def test_certified_states_within_limits(case):
    """Every state from the hold to each direction's certificate keeps the joints within [0, q_max] and the wires
    taut; the plan says so and its reported tensions and normal forces are the analysis' at the certified load."""
    name, prob, plan, sp, slip = case
    det = plan.details
    assert det["limit_states"] == "slip_path"
    assert det["joint_limits_ok"] and det["wire_slack_ok"], name
    upper = sp["model"].upper_limits()
    q0 = sp["hold"].statics.q
    for d in det["directions"]:
        path = slip[d["name"]].path
        for _, s in path.points(d["first_slip_force_n"]):
            q = q0 + s["dq"]
            assert np.min(q) >= -1e-6 and np.max(q - upper) <= 1e-6, (name, d["name"])
            assert np.min(s["lam"]) >= -1e-9, (name, d["name"])
        s = path.state_at(d["first_slip_force_n"])
        assert d["tendon_tension_n"] == pytest.approx(float(np.max(s["lam"])), rel=1e-9)
        fn = [c["normal_force_n"][d["name"]] for c in det["contacts"]]
        np.testing.assert_allclose(fn, s["w"][:, 2], rtol=1e-9, atol=RELINEARISE_HOLD_TOL)


def _nonlinear_at(sp, stroke, direction, t, steps=10):
    """The nonlinear statics at the load ``t`` along ``direction`` from the plan's hold; where Newton from the hold
    does not converge there, followed from the hold in ``steps`` equal load steps (each from the one before)."""
    from graspopt.errors import Infeasible

    def at(f, start):
        return nonlinear_hold(sp["model"], sp["st"], sp["wrap"].center, stroke, sp["gravity"], load=f * direction,
                              start=start, tol=RELINEARISE_HOLD_TOL, **sp["kw"])  # fmt: skip

    try:
        return at(t, sp["hold"])
    except Infeasible:
        state = sp["hold"]
        for f in np.linspace(t / steps, t, steps):
            state = at(f, state)
        return state


def test_certified_states_against_nonlinear_statics(case):
    """The analysis' state at each certified load against the nonlinear statics at that load (module docstring)."""
    name, prob, plan, sp, slip = case
    si, det = plan.si, plan.details
    hold, maps = sp["hold"], sp["maps"]
    q0 = hold.statics.q
    for k, d in enumerate(det["directions"]):
        t = d["first_slip_force_n"]
        s = slip[d["name"]].path.state_at(t)
        lin = maps.state(si["tendon_stroke"], t, k)  # the bilateral linear state (what the plan used to report)
        nl = _nonlinear_at(sp, si["tendon_stroke"], sp["directions"][k], t)
        err_q = float(np.max(np.abs(q0 + s["dq"] - nl.q)))
        err_q_lin = float(np.max(np.abs(q0 + lin["dq"] - nl.q)))
        assert err_q <= 0.01, (name, d["name"], err_q)
        np.testing.assert_allclose(s["lam"], nl.lam, rtol=0.03, err_msg=f"{name} {d['name']}")
        err_fn = float(np.max(np.abs(s["w"][:, 2] - nl.w[:, 2])))
        assert err_fn <= 0.35 * t, (name, d["name"], err_fn)
        if np.min(q0 + lin["dq"]) < -1e-6:  # the bilateral state past a joint's lower limit
            assert err_q * 3.0 <= err_q_lin, (name, d["name"], err_q, err_q_lin)


def test_limit_check_reads_every_piece_end():
    """Closed form: a two-piece path whose joint 0 falls at -0.01 rad/N in the first piece (from 0 to 1 N) and rises
    at +0.02 rad/N after it: the joint is lowest at the piece's end (q0 - 0.01 rad), which the check must find, though
    both the hold and the certified load (2 N: q0 + 0.01 rad) are within the limits; a wire goes to -0.5 N there."""
    from graspopt.planning.stu.formed import certified_limit_check
    from graspopt.planning.stu.slip_state import SlipPath, SlipStage

    q0 = np.array([0.005, 0.1])

    def piece(t0, dq0, rate, lam0, lam_rate):
        return SlipStage(t0=t0, dq=np.array([[dq0, 0.0], [rate, 0.0]]), u=np.zeros((2, 6)),
                         lam=np.array([[lam0, 5.0], [lam_rate, 0.0]]), w=np.zeros((2, 1, 3)), wb=None,
                         locked=np.zeros(2, dtype=bool), released=())  # fmt: skip

    path = SlipPath((piece(0.0, 0.0, -0.01, 1.0, -1.5), piece(1.0, -0.03, 0.02, -0.5, 0.0)), t_end=3.0)
    assert path.state_at(2.0)["dq"][0] == pytest.approx(0.01)
    out = certified_limit_check(q0, np.array([1.0, 1.0]), {0: (path, 2.0)})
    assert not out["joint_limits_ok"] and out["joint_limit_excess_rad"] == pytest.approx(0.005, abs=1e-15)
    assert out["joint_limit_state"] == 0
    assert not out["wire_slack_ok"] and out["wire_tension_min_n"] == pytest.approx(-0.5)
    ok = certified_limit_check(q0, np.array([1.0, 1.0]), {0: (path, 0.4)})  # (up to 0.4 N: q0 - 0.004, λ 0.4 N)
    assert ok["joint_limits_ok"] and ok["wire_slack_ok"] and ok["body_force_max_n"] is None


@pytest.fixture(scope="module", params=FILES)
def default_case(request):
    """The file with the complete model: the lips stuck and the skin's friction."""
    prob = _load(request.param, lip_shear=True, skin_friction=True)
    return request.param, prob, graspopt.plan(prob)


def test_default_certified_states_are_the_nonlinear_statics(default_case):
    """The complete model's plan (the lips stuck, the skin's friction): each direction's reported wire tension and cup normal
    forces are those of the nonlinear statics at its certified load, solved again here from the plan's hold at its
    stroke with the skin re-anchored there (to 1e-6 N, the holds' tolerance; a mirror twin's state its own); every
    such state and the hold keep the joints within [0, q_max] and the wires taut, as the plan says."""
    from dataclasses import replace

    name, prob, plan = default_case
    det = plan.details
    assert det["limit_states"] == "nonlinear", name
    assert det["joint_limits_ok"] and det["wire_slack_ok"], name
    sp = plan_statics(prob, plan)
    stroke = plan.si["tendon_stroke"]
    h0 = nonlinear_hold(sp["model"], sp["st"], sp["wrap"].center, stroke, sp["gravity"], start=sp["hold"], **sp["kw"])
    st_c = replace(sp["st"], body_model=sp["st"].body_model.reanchored(h0.q, sp["wrap"].center + h0.u[:3], h0.u[3:]))
    upper = sp["model"].upper_limits()
    for k, d in enumerate(det["directions"]):
        t = d["first_slip_force_n"]
        h = nonlinear_hold(sp["model"], st_c, sp["wrap"].center, stroke, sp["gravity"], load=t * sp["directions"][k],
                           start=h0, **sp["kw"])  # fmt: skip
        assert d["tendon_tension_n"] == pytest.approx(float(np.max(h.lam)), abs=1e-5), (name, d["name"])
        fn = [c["normal_force_n"][d["name"]] for c in det["contacts"]]
        np.testing.assert_allclose(fn, h.w[:, 2], atol=1e-5, err_msg=f"{name} {d['name']}")
        assert np.min(h.q) >= -1e-6 and np.max(h.q - upper) <= 1e-6, (name, d["name"])
        assert np.min(h.lam) >= -1e-9, (name, d["name"])
