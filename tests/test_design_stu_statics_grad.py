"""The full-statics design model's gradient (implicit differentiation of the hold equations, the SOCP data along
it) against central finite differences that re-solve the nonlinear hold (issue 26, point 3).

The reference re-solves the nonlinear hold state at ``x ± h`` (the hold solver to 1e-10, ``h`` 1e-5 of the value:
at 1e-6 the SOHE wrap's own solve puts up to 0.2 of a column's scale into the difference (l_x2 of design B), at 1e-4
the curvature 2e-3 (same column), at 1e-5 at most 3e-5 (s of design B)): an independent path through the hold
equations. Tolerance: every column to 1e-4 of its largest entry. Designs are off Table 2's round numbers: there its cups sit exactly on the board's
segment joints (82 mm = 41 segments of 2 mm), where the holding force jumps (the cup changes segment).
"""

from __future__ import annotations

import numpy as np
import pytest

from graspopt.design.study import parse_study

SETTINGS = parse_study(
    {"kind": "stu-geometry", "settings": {"vacuum_kpa": 40}, "objects": [{"name": "tinfoil", "mu": 0.35}]}
).settings
A = {
    "s": 0.0337,
    "theta": 2.05,
    "length": 0.1013,
    "l_end": 0.0187,
    "root_bend_length": 0.007,
    "cup_radius": 0.005,
    "cup_pitch": 0.0153,
}
#: the stroke of the checks, a fraction of the study's (the successive linearisation's fixed point): off the kink
#: there, but close, since with the skin in contact the force falls to 0 within a few per cent of it (design B at
#: R_min: 0.75 N at 0.95, 0 N at 0.9); and past the formed reference's stroke (the constraints' last row: design A
#: at R_min forms at 3.875 mm, 0.993 of its fixed point), halfway from there where the fraction would fall below it
#: (where the fixed point itself lies below the formed stroke, the fraction as before)
STROKE_FRACTION = 0.98
B = {**A, "s": 0.0412, "theta": 2.31, "length": 0.0917, "l_end": 0.0143, "cup_radius": 0.0041, "cup_pitch": 0.0171}


def _check(case, x, n=4, tol=1e-4, step=1e-5):
    from graspopt.design.stu.hold_grad import DESIGN_ORDER, CaseHold
    from graspopt.design.stu.optimize_statics import start_stroke

    ch = CaseHold(SETTINGS, 0.35, case, n)
    s_fix, s_ref = start_stroke(ch, x), ch.setup(x).stroke0
    s = STROKE_FRACTION * s_fix  # off the stroke's optimum (a kink of the force in s)
    if s <= s_ref < s_fix:  # past the formed stroke (the last row), off both
        s = 0.5 * (s_ref + s_fix)
    t = 0.8 * ch.value(x, s)
    assert t > 0
    g, J = ch.jacobian(x, s, t)
    # the cones hold t; the last row (s >= the formed stroke) is negative where the study's own stroke lies below the
    # formed one (design B at R_max: 0.0075 mm against 0.2366 mm; past it the force is 0), and checked all the same
    assert np.all(g[:-1] > 0)
    for i, k in enumerate((*DESIGN_ORDER, "stroke", "t")):
        if k == "stroke":
            h = 1e-7
            fd = (ch.constraints(x, s + h, t) - ch.constraints(x, s - h, t)) / (2 * h)
        elif k == "t":
            h = 1e-4
            fd = (ch.constraints(x, s, t + h) - ch.constraints(x, s, t - h)) / (2 * h)
        else:
            h = step * x[k]
            fd = (ch.constraints({**x, k: x[k] + h}, s, t) - ch.constraints({**x, k: x[k] - h}, s, t)) / (2 * h)
        scale = max(float(np.abs(fd).max()), 1e-9)
        assert float(np.abs(J[:, i] - fd).max()) <= tol * scale, (case, k)
    return J


@pytest.mark.parametrize("x", [A, pytest.param(B, marks=pytest.mark.slow)], ids=["A", "B"])
def test_bohe_rmin_gradient_against_finite_differences(x):
    """(B in the slow set: each re-solved difference closes the hand from the open hand again, about 7 s a design.)"""
    J = _check("bohe_rmin", x)
    assert np.abs(J[:, 1]).max() > 1.0  # theta moves the constraints (the check is not of zeros)


@pytest.mark.slow
@pytest.mark.parametrize("case", ["sohe", "bohe_rmax"])
@pytest.mark.parametrize("x", [A, B], ids=["A", "B"])
def test_sohe_and_rmax_gradient_against_finite_differences(case, x):
    """SOHE: the tendon-shape wrap's own solve makes the re-solved constraints noisy by about 1e-8 N (design B's
    l_end column: 3.6e-4, 2.3e-8, 6.0e-4, 2.0e-6, 3.1e-5 of its scale at steps 1e-6, 3e-6, 1e-5, 3e-5, 1e-4 of
    the value), so the reference steps 3e-5 and the tolerance is 1e-3 there."""
    if case == "sohe":
        _check(case, x, tol=1e-3, step=3e-5)
    else:
        _check(case, x)


def _check_force(case, x, n=4):
    """The force's own gradient at a fixed stroke by the envelope theorem (the SOCP's dual times the data's
    derivative) against central differences of the re-solved force: to 1e-3 of each component plus 1e-2 N per m or
    rad (measured at most 2.4e-4 of a component). Off the stroke's optimum: there the F1 and F2 limits cross."""
    from graspopt.design.stu.hold_grad import DESIGN_ORDER, CaseHold
    from graspopt.design.stu.optimize_statics import start_stroke

    ch = CaseHold(SETTINGS, 0.35, case, n)
    s = STROKE_FRACTION * start_stroke(ch, x)
    H, gx, gs = ch.force_gradient(x, s)
    assert H == pytest.approx(ch.value(x, s), rel=1e-12)
    for i, k in enumerate(DESIGN_ORDER):
        h = 1e-4 * x[k]
        fd = (ch.value({**x, k: x[k] + h}, s) - ch.value({**x, k: x[k] - h}, s)) / (2 * h)
        assert abs(gx[i] - fd) <= 1e-3 * abs(fd) + 1e-2, (case, k, gx[i], fd)
    fd = (ch.value(x, s + 1e-7) - ch.value(x, s - 1e-7)) / 2e-7
    assert abs(gs - fd) <= 1e-3 * abs(fd), (case, "stroke", gs, fd)
    return gx


def test_force_gradient_by_the_envelope_theorem():
    gx = _check_force("bohe_rmin", A)
    assert abs(gx[5]) > 100.0  # the cup radius moves the force (2 N per mm here): not a check of zeros


@pytest.mark.slow
def test_force_gradient_by_the_envelope_theorem_sohe():
    _check_force("sohe", B)


def test_case_hold_is_the_study_model():
    """The NLP's model is the study's: at the stroke :class:`StaticsHolding` chooses, the case's force ``H(x, s)``
    equals the study's holding (the formed reference, the skin in contact) to 1e-6, on each of the three cases.
    Two paths: the study's successive linearisation (hold tolerance 1e-8, the SOCP on the maps of the previous
    iterate) against the case's hold at that stroke from the reference (tolerance 1e-10)."""
    from graspopt.design.stu.hold_grad import CaseHold, case_radius
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.model import stu_model

    spec = STUHandSpec(**A, cup_sets=4)
    model = stu_model(spec)
    for case, mode in (("bohe_rmax", "bohe"), ("bohe_rmin", "bohe"), ("sohe", "sohe")):
        sh = StaticsHolding(SETTINGS, [0.35])
        held = sh.hold(spec, case_radius(A, 4, case, SETTINGS), mode, model)
        assert held > 0.05, case  # a case that holds (not a comparison of zeros)
        assert CaseHold(SETTINGS, 0.35, case, 4).value(A, sh.stroke) == pytest.approx(held, rel=1e-6), case


@pytest.mark.slow
def test_peak_force_gradient_against_finite_differences(monkeypatch):
    """The study's own value, the force at the peak stroke ``H*(x)`` (the design NLP's constraint,
    graspopt.design.stu.optimize_peak): its gradient from the two branches' envelope gradients at the kink, against
    central differences of ``H*`` re-solved (closing, fixed point, peak search) at ``x ± h``. The peak search is run
    to 0.1 nm of stroke here (its 0.2 µm tolerance puts up to 1e-4 N of noise on a peak falling 0.5 N/mm either
    side). At R_max of the design the NLP test reaches (the peak where the skin's points in contact go from 6 to 4);
    to 2 % of each derivative plus 1e-3 N per rad or m (measured: θ -0.0646 against -0.0655 N/rad, l_end 4.387
    against 4.374 N/m)."""
    from graspopt.design.stu.hold_grad import DESIGN_ORDER, CaseHold
    from graspopt.mechanics.stu import stroke_peak

    monkeypatch.setattr(stroke_peak, "TOL_M", 1e-10)
    x = {**A, "theta": 2.063, "l_end": 0.02022}
    ch = CaseHold(SETTINGS, 0.35, "bohe_rmax", 4)
    free = ("theta", "l_end")
    H, g = ch.peak_gradient(x, free)
    assert H > 0
    for k in free:
        i = DESIGN_ORDER.index(k)
        h = 1e-4 * x[k]
        fd = (ch.peak({**x, k: x[k] + h})[1] - ch.peak({**x, k: x[k] - h})[1]) / (2 * h)
        assert abs(g[i] - fd) <= 0.02 * abs(fd) + 1e-3, (k, g[i], fd)
        assert abs(fd) > 1e-2  # the design moves the force (not a check of zeros)
