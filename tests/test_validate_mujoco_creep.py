"""The MuJoCo scene's creep (:mod:`graspopt.validation.mujoco.stu`): the settled grasp's cups slide inside their
friction cones at a rate MuJoCo's soft friction sets, measured by every run (``facts["cup_creep_mm_per_s"]``,
``first_slip_creep_mm`` per direction), and the ``impratio`` scene option that stiffens the friction.

Expected values from MuJoCo's constraint model, not from this code: a sticking contact's slip velocity is its
friction force times the friction rows' regulariser, which is the normal's divided by ``impratio`` (MuJoCo
documentation, "Computation: soft constraints"; ``impratio``), so ten times the ``impratio`` gives a tenth of the
creep where the noslip pass does not remove it. Measured (hold start, 0.2 s unloaded): fountain pen 0.73 / 0.090
µm/s at 100 / 1000 (0.124), soccer ball 2.18 / 0.32 (0.148), the paper's R_min A4 cylinder with 1 g of inertia
11.3 / 1.66 (0.147).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import graspopt
from graspopt.errors import InvalidInput
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]


def _creep(impratio: float) -> float:
    from graspopt.validation.mujoco.stu import hand_state_from_plan, simulate_directions

    # the hold start (every cup at zero force): the plan of the model that start is, the lips at rest
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml"))
    st = hand_state_from_plan(prob, graspopt.plan(prob))
    st.extra["start"] = "hold"
    st.extra["impratio"] = impratio
    _, facts = simulate_directions(st, [])
    return facts["cup_creep_mm_per_s"]


def test_creep_falls_with_the_friction_impedance_ratio():
    """A tenth of the creep at ten times ``impratio`` (the soft-friction model's 0.1; between 0.05 and 0.25 allows
    the part of the slip the noslip pass does remove), and a creep that is there at all (> 0.1 µm/s at 100)."""
    pytest.importorskip("mujoco")
    c100, c1000 = _creep(100.0), _creep(1000.0)
    assert c100 > 1e-4
    assert 0.05 < c1000 / c100 < 0.25, (c100, c1000)


@pytest.mark.parametrize("bad", [0.5, -1.0, float("nan"), "high", True])
def test_a_bad_impratio_is_refused_with_its_key(bad):
    pytest.importorskip("mujoco")
    from graspopt.validation.mujoco.stu import hand_state_from_plan
    from graspopt.validation.mujoco.stu_scene import build_scene

    prob = graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")
    st = hand_state_from_plan(prob, graspopt.plan(prob))
    st.extra["impratio"] = bad
    with pytest.raises(InvalidInput) as e:
        build_scene(st)
    assert e.value.key == "impratio"
