"""Issue 23 point 3 on the shipped files of the paper's load tests (``problems/stu_paper_*.toml``): MuJoCo's first
slip from the open hand against the plan's certificate: the SOHE 8 mm object along F1 (the pull out of the hand),
where the certificate is the nonlinear statics' (the linear state puts a joint past its limit) or the linear one
(tinfoil), and the R_min cylinder along F2. The expected value is MuJoCo's (an independent engine with its own
closing), never the planner's. The objects are weightless (the paper's F1 includes the weight); the engine gives
them 300 g of inertia. Under a minute per SOHE file, about 10 for the cylinder: slow."""

from __future__ import annotations

from pathlib import Path

import pytest

import graspopt
from tests._stu import complete_model

ROOT = Path(__file__).resolve().parents[1]


def _f1(material: str, method: str = "nonlinear", complete: bool = False):
    from graspopt.validation import validate

    prob = graspopt.load_problem(ROOT / "problems" / f"stu_paper_sohe8_{material}.toml")
    if complete:  # the lips stuck, the skin's friction
        prob = complete_model(prob)
    plan = graspopt.plan(prob)
    (d,) = [d for d in plan.details["directions"] if d["name"] == "F1"]
    assert d["certificate_method"].startswith(method)  # the case this file checks
    return validate(prob, plan, directions=["F1"]).directions[0]


@pytest.mark.slow
def test_sohe8_polyethylene_f1_first_slip_is_not_below_its_certificate():
    """Polyethylene (mu 0.5): measured (the weightless object with 300 g of inertia in the engine) lost at 12.27 N
    without an earlier 0.1 mm slip, against the certificate 10.08 N (1.217 x). With 1 g of inertia 9.92 N
    (0.984 x); with small load steps instead of the bisection the certificate was 12.26 N and MuJoCo (1 g) first
    slipped at 11.61 N (0.947 x): near the loss the first slip depends on the ramp."""
    d = _f1("polyethylene")
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
def test_sohe8_silica_gel_f1_first_slip_is_not_below_its_certificate():
    """Silica gel (mu 0.9): measured (300 g of inertia) lost at 12.32 N, the first slip there, against the
    certificate 8.82 N (1.396 x); with 1 g 9.30 N (1.054 x), and with the skin frictionless in MuJoCo too
    (``body_friction = 0``, the planner's skin) 8.51 N (0.965 x). The linear slip analysis' 1 mm slide (16.22 N,
    past 5.4 mm of elastic motion) was above the loss (0.76 x); the plan now claims no load past a certificate
    beyond which its nonlinear statics have no state, so both of ``graspopt validate``'s checks hold."""
    d = _f1("silica_gel")
    assert d.first_slip_ratio >= 0.98, d
    assert d.ratio >= 0.9, d


@pytest.mark.slow
def test_sohe8_tinfoil_f1_first_slip_is_not_below_its_certificate():
    """Tinfoil (mu 0.3), a linear certificate: measured (300 g of inertia) 9.34 N against 8.74 N (1.068 x), the
    1 mm slide at 1.155 x the plan; with 1 g of inertia it first slipped at 0.929 x."""
    d = _f1("tinfoil", "linear")
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured (issue 23 point 3): with the complete model (the lips stuck, the skin's friction) SOHE 8 mm "
    "tinfoil's F1 certificate is 9.523 N (the search ends where a joint reaches its upper limit) and MuJoCo first "
    "slips at 9.329 N (0.9796 x; the 1 mm figure 1.067 x). The skin's friction lifts the planner's F1 cones above "
    "MuJoCo's at low friction: 10.03 N without the upper-limit end. The other three SOHE 8 mm files: 1.179-1.285 x",
)
def test_sohe8_tinfoil_f1_with_the_skins_friction_is_not_below_its_certificate():
    d = _f1("tinfoil", complete=True)
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
def test_rmin_a4_paper_f2_first_slip_is_not_below_its_certificate():
    """The R_min cylinder (74.5 mm), A4 paper (mu 0.4), from the open hand, all 16 cups sealed: measured (the
    weightless object with 300 g of inertia) F2 first slips at 1.466 x its certificate 8.93 N (F1 1.115 x; 1 mm
    slide 1.369 / 1.174 x the plan). With 1 g of inertia it was 0.83-0.86 x (F1 0.845 x), no cup within 60 % of
    its cone: the engine's creep (11 um/s unloaded) passed the 0.1 mm test, in settled states that hung on
    ``impratio`` (``graspopt.validation.mujoco.stu_scene.WEIGHTLESS_MASS_KG``). About 10 minutes."""
    from graspopt.validation import validate

    prob = graspopt.load_problem(ROOT / "problems" / "stu_paper_rmin_a4_paper.toml")
    d = validate(prob, graspopt.plan(prob), directions=["F2"]).directions[0]
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
def test_rmin_silica_gel_f1_first_slip_is_not_below_its_certificate():
    """The R_min cylinder, silica gel (mu 0.8), F1 (the pull, 0.3 N/s to 66 N), from the open hand: measured at the
    scene's ``impratio`` 10⁴ first slip 66.51 N against the nonlinear certificate 45.31 N (1.468 x), the 1 mm slide
    72.61 N (1.60 x the plan, the certificate: ``slip_end = no_state``). At ``impratio`` 100 the same ramp's creep
    alone came to 0.096 mm of the 0.1 mm test by a "first slip" at 43.05 N (0.950 x), the 1 mm slide 72.55 N:
    ``graspopt.validation.mujoco.stu_scene.IMPRATIO``. About 9 minutes."""
    from graspopt.validation import validate

    prob = graspopt.load_problem(ROOT / "problems" / "stu_paper_rmin_silica_gel.toml")
    d = validate(prob, graspopt.plan(prob), directions=["F1"]).directions[0]
    assert d.first_slip_ratio >= 0.98, d
    assert d.ratio >= 0.9, d
