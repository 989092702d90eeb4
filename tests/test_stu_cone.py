"""The ring cup's cone (graspopt.mechanics.stu.cone) against MuJoCo's elliptic cone written out here.

MuJoCo's elliptic cone of a condim-6 contact with friction ``(mu, mu_t, mu_r)`` bounds the contact's force and
moments by ``sum (f_i / mu_i)^2 <= f_n^2`` (MuJoCo documentation, "Computation: contact"), the validation scene's
cups having ``mu_t = mu r`` (torsion) and ``mu_r = r / 2`` (rolling); the suction ``P S`` adds to the rim's normal
force. Expected values: that formula, and the separate bound ``|tau_t| <= (r/2)(f_n + P S)`` beside friction with
torsion, evaluated here by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from graspopt.mechanics.stu.cone import cone_margins, cone_modes, vacuum_to_hold

MU, R, PS = 0.6, 0.005, 4.0  # friction, rim radius [m], suction P S [N]


def _mujoco_elliptic(w: np.ndarray) -> np.ndarray:
    """``(f_n + P S) - sqrt(sum (f_i / mu_i)^2)`` per cup [N], friction (mu, mu, mu r, r/2, r/2)."""
    f1, f2, fn, t1, t2, tn = w.T
    return (fn + PS) - np.sqrt(
        (f1 / MU) ** 2 + (f2 / MU) ** 2 + (tn / (MU * R)) ** 2 + (t1 / (R / 2)) ** 2 + (t2 / (R / 2)) ** 2
    )


def test_pooled_cone_is_mujocos_elliptic_cone():
    rng = np.random.default_rng(7)
    w = rng.normal(size=(200, 6)) * np.array([2.0, 2.0, 1.0, 0.01, 0.01, 0.01])
    got = cone_margins(w, PS, cone_modes(6, R, MU, "pooled"))
    # the planner's form is the elliptic one times mu (same sign, same zero set)
    np.testing.assert_allclose(got, MU * _mujoco_elliptic(w), rtol=1e-12, atol=1e-12)


def test_a_wrench_on_the_ellipse_is_on_the_pooled_cone_and_inside_the_separate_one():
    """Friction at 1/sqrt(2) of its bound and rim bending at 1/sqrt(2) of its: on MuJoCo's cone, and inside each of
    the separate bounds by 1 - 1/sqrt(2) of them (the up-to-sqrt(2) difference of the two forms)."""
    c = 3.0 + PS  # rim compression f_n + P S
    a = 1.0 / math.sqrt(2.0)
    w = np.array([[a * MU * c, 0.0, 3.0, a * (R / 2) * c, 0.0, 0.0]])
    assert cone_margins(w, PS, cone_modes(6, R, MU, "pooled"))[0] == pytest.approx(0.0, abs=1e-12)
    sep = cone_margins(w, PS, cone_modes(6, R, MU, "separate"))[
        0
    ]  # the least of the friction [N] and rim [N m] margins
    assert sep == pytest.approx(min((1 - a) * MU * c, (1 - a) * (R / 2) * c), rel=1e-12)


def test_point_cup_cone_is_coulomb_with_suction():
    w = np.array([[3.0, 4.0, -1.0]])  # |f_t| = 5 N, net pull 1 N
    assert cone_margins(w, PS, cone_modes(3, R, MU))[0] == pytest.approx(MU * (PS - 1.0) - 5.0)


def test_vacuum_to_hold_puts_the_worst_cup_on_its_cone():
    rng = np.random.default_rng(3)
    w = rng.normal(size=(12, 6)) * np.array([1.0, 1.0, 0.5, 0.005, 0.005, 0.005])
    S = math.pi * R**2
    modes = cone_modes(6, R, MU, "pooled")
    P = vacuum_to_hold(w, S, modes)
    m = cone_margins(w, P * S, modes)
    assert m.min() == pytest.approx(0.0, abs=1e-9) and (m >= -1e-9).all()


def test_unknown_form_is_refused():
    with pytest.raises(ValueError, match="ring_cone"):
        cone_modes(6, R, MU, "round")


def test_the_pooled_certificate_is_never_above_the_separate_one():
    """On the soccer ball's statics at its planned state, each direction's certificate: the pooled cone is contained
    in the separate one, so its load is no larger (and the plan reports which cone it used)."""
    import graspopt
    from graspopt.planning.stu.slip_plan import plan_statics
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP

    prob = graspopt.load_problem("problems/stu_soccer_ball.toml")
    plan = graspopt.plan(prob)
    assert plan.values["ring_cone"] == "pooled"
    maps = plan_statics(prob, plan)["maps"]
    kw = dict(mu=prob.object.friction, cup_area=plan.details["cup_area_m2"], vacuum_max=80e3)
    kw |= dict(vacuum=plan.si["vacuum_pa"], stroke=plan.si["tendon_stroke"])
    for k in range(maps.directions.shape[0]):
        t = {c: StaticsSOCP.for_problem(StaticsProblem(maps, states=(k,), ring_cone=c, **kw)).solve().t
             for c in ("pooled", "separate")}  # fmt: skip
        assert 0.0 < t["pooled"] <= t["separate"] * (1 + 1e-7), (k, t)
