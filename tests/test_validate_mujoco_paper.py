"""Issue 23 point 3 on the shipped files of the paper's load tests (``problems/stu_paper_*.toml``): MuJoCo's first
slip from the open hand against the plan's certificate: the SOHE 8 mm object along F1 (the pull out of the hand),
where the certificate is the nonlinear statics' (the linear state puts a joint past its limit), and the R_min
cylinder along F2. The expected value is MuJoCo's
(an independent engine with its own closing), never the planner's. About 2 minutes per SOHE file: slow."""

from __future__ import annotations

from pathlib import Path

import pytest

import graspopt

ROOT = Path(__file__).resolve().parents[1]


def _f1(material: str):
    from graspopt.validation import validate

    prob = graspopt.load_problem(ROOT / "problems" / f"stu_paper_sohe8_{material}.toml")
    plan = graspopt.plan(prob)
    (d,) = [d for d in plan.details["directions"] if d["name"] == "F1"]
    assert d["certificate_method"].startswith("nonlinear")  # the case this file checks
    return validate(prob, plan, directions=["F1"]).directions[0]


@pytest.mark.slow
def test_sohe8_polyethylene_f1_first_slip_is_not_below_its_certificate():
    """Polyethylene (mu 0.5): measured 9.92 N against the certificate 10.08 N (0.984 x; lost at 12.18 N). With small
    load steps instead of the bisection the certificate was 12.26 N and MuJoCo, its ramp's fast phase then reaching
    9.8 N, first slipped at 11.61 N (0.947 x): near the loss the first slip depends on the ramp."""
    d = _f1("polyethylene")
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
def test_sohe8_silica_gel_f1_first_slip_is_not_below_its_certificate():
    """Silica gel (mu 0.9): measured 9.30 N against the certificate 8.82 N (1.054 x; lost at 12.47 N); with the
    skin frictionless in MuJoCo too (``body_friction = 0``, the planner's skin) 8.51 N (0.965 x)."""
    d = _f1("silica_gel")
    assert d.first_slip_ratio >= 0.98, d


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 23 point 3): the R_min cylinder (74.5 mm), A4 paper (mu 0.4), from the open hand, all 16 "
    "cups sealed: MuJoCo first slips at 7.39-7.69 N against the certificate 8.93 N along F2 (0.83-0.86 x) and at "
    "15.72 N against 18.60 N along F1 (0.845 x); its 1 mm slide is 1.41 and 1.17 x the plan. Diagnosed: no cup is "
    "within 60 % of its cone at that load; the engine's creep (cups sliding 11 um/s inside their cones, unloaded) "
    "passes the 0.1 mm test. With stiffer friction (impratio 1e4 / 1e5 / 1e6, hold start) F2 first slips at "
    "1.73 / 1.29 / 0.81 x: not converged; at >= 1e5 the settled cups sit on their cones (the lips sheared by the "
    "winding), at 1e6 the grasp is lost at 7.25 N. About 20 minutes",
)
def test_rmin_a4_paper_f2_first_slip_is_not_below_its_certificate():
    from graspopt.validation import validate

    prob = graspopt.load_problem(ROOT / "problems" / "stu_paper_rmin_a4_paper.toml")
    d = validate(prob, graspopt.plan(prob), directions=["F2"]).directions[0]
    assert d.first_slip_ratio >= 0.98, d
