"""The MuJoCo scene's object body (:mod:`graspopt.validation.mujoco.stu_scene`): an object with weight keeps its own
mass and feels gravity, however light; only a weightless one (the task without gravity, or no mass: the paper's
load tests) gets the scene's inertia with its weight cancelled.

Expected values from the problem files, not from this code: the fountain pen's ``mass_g = 9.0`` with the task's
gravity on, the paper's R_max A4 cylinder's ``mass_g = 0.0`` with ``gravity = false``, and a 50 g cylinder
without gravity (the design study's best-design check) whose weight must not act either.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

import graspopt

ROOT = Path(__file__).resolve().parents[1]


def _object_body(name: str, **task: object):
    from graspopt.validation.mujoco.stu import hand_state_from_plan
    from graspopt.validation.mujoco.stu_scene import build_scene

    prob = graspopt.load_problem(ROOT / "problems" / name)
    st = hand_state_from_plan(prob, graspopt.plan(prob))
    if task:
        st = replace(st, **task)
    st.extra["start"] = "hold"
    sc = build_scene(st)
    b = sc.object_body
    return st, float(sc.model.body_mass[b]), float(sc.model.body_gravcomp[b]), float(sc.model.opt.gravity[2])


def test_a_light_object_with_weight_keeps_its_mass_and_its_weight():
    pytest.importorskip("mujoco")
    st, mass, gravcomp, g = _object_body("stu_fountain_pen.toml")
    assert mass == pytest.approx(9.0e-3, rel=1e-6)  # the file's 9 g
    assert gravcomp == 0.0
    assert abs(g) == pytest.approx(9.80665, rel=1e-6)


def test_a_weightless_object_gets_inertia_and_no_weight():
    pytest.importorskip("mujoco")
    from graspopt.validation.mujoco.stu_scene import WEIGHTLESS_MASS_KG

    _, mass, gravcomp, g = _object_body("stu_paper_rmax_a4_paper.toml")
    assert g == 0.0 and gravcomp == 1.0
    assert mass == pytest.approx(WEIGHTLESS_MASS_KG, rel=1e-6)


def test_an_object_without_gravity_keeps_its_own_inertia_above_the_floor():
    """gravity off with a real mass (the study's 50 g test cylinders; a 2 kg one): weight cancelled, inertia at
    least the scene's floor and the object's own above it."""
    pytest.importorskip("mujoco")
    from graspopt.validation.mujoco.stu_scene import WEIGHTLESS_MASS_KG

    for m_kg in (0.05, 2.0):
        _, mass, gravcomp, _ = _object_body("stu_paper_rmax_a4_paper.toml", mass=m_kg)
        assert gravcomp == 1.0
        assert mass == pytest.approx(max(m_kg, WEIGHTLESS_MASS_KG), rel=1e-6)
