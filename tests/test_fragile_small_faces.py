"""Faces narrower than the fingertip's bag: the FE reference against the block law (issue 22, points 1, 2, 4, 7).

The three FE cases ``E40_14x10`` (potato chip: a 15 x 10 mm face, 10 mm half-length), ``E20_17x15`` (origami: 15 x
15 mm, 15 mm) and ``E30_18x22`` (sushi: 18 x 14 mm, 22.5 mm) are paper 1's objects at the sizes of
``PAPER_SIZES_MM`` (the face as the circle of its area, 13.8 / 16.9 / 17.9 mm across against the bag's 22 mm),
with the modulus and Poisson ratio of ``PAPER_OBJECTS``, run on the NGSolve reference (0.25 mm strokes, 7.6 / 18 /
82 s of CPU) and stored in ``validation/fe/data/cases.json``. Expected values come from those FE curves and from
closed forms (the face radius), never from the block law's output.

Measured (brief fragile-small):

- **No pressure CP on the short narrow blocks.** The FE curves of the chip and origami faces have no knee and no
  curvature valley over their whole valid stroke (chip to 9.5 mm, 95 % of the half-length; origami to 11.75 mm):
  ``d2p/ds2`` stays at 0.55-0.78 kPa/mm^2 (chip) and rises from 0.18 to 0.30 kPa/mm^2 (origami) when the patch
  covers the face; the most nearly linear point's valley depth over the block law's CP window is 0.16 (chip) and
  0.24 (origami); on a mesh twice as fine the chip's pressure moves by at most 0.54 % and its depth is 0.12. The
  sushi face (longer body) has one: FE ``flattest`` 6.25 mm, depth 0.54.
- **Invasion stops where the patch covers the face** (paper 1's CP: "invasion almost stops and the body takes
  the load"): the FE indentation (pole depth minus the face edge's drop) peaks at 2.75 / 5.75 / 7.75 mm, where the
  contact radius reaches 95 % of the face radius (3.5 / 6.0 / 8.0 mm); the pressure keeps stiffening past it.
- **The block law misses the stiffening past coverage**: chip -14.8 % at 5 mm, -24.9 % at 8 mm (force -52 % at
  9.5 mm: the FE's F / (p A_face) rises to 1.41, the law's stays below 1.05); origami -12.3 % at 11 mm; sushi
  within 8.3 % (CP +8.0 %). Its curvature falls to a valley at coverage (depth 0.54 chip, 0.56 origami) that the
  FE does not have, so the law's physical CP (4.04 / 5.39 mm) is an artefact of the law on these faces.
- Refits of the law's form with the chip and origami cases in the training set (``validation.fe.fit``, power or
  neo-Hookean secant stiffening) bring the chip to 12.6-13.8 % and origami to 5.4-6.7 % but push E300_30x30 to
  12.8-13.8 %, E15_20x20 to 13.4-13.7 % and the p0 1 kPa case to 14.6-17.5 %: 14 or 11 cases within 10 % against
  15 now. The law is not changed; the missing physics (the membrane draped over the face edge carrying load, F >
  p A) is named in the strict xfails below.
- The drape (brief fragile-drape, tests/test_fragile_drape.py): a rigid-punch FE study shows the bag keeps the
  wide face's pressure past coverage; the law's drape option (``fe-block-drape``, fitted on the punches) passes
  the chip and origami pressures and the chip's valley, but is not the default (its physical CP jumps on 10-16 mm
  faces), so the xfails below, on the default law, stand.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from graspopt.mechanics.fragile.block import most_linear_of
from graspopt.validation.fe.cases import case_named, table_curves
from graspopt.validation.fe.report import lumped_model

NARROW = ("E40_14x10", "E20_17x15", "E30_18x22", "E100_14x10", "E5_17x15")
SHORT = ("E40_14x10", "E20_17x15")  # chip, origami: half-length below the face's diameter
NO_CP = ("E40_14x10", "E20_17x15", "E5_17x15")  # FE: no knee, no valley
MISSES = ("E40_14x10", "E20_17x15", "E100_14x10")  # the law > 10 % off the FE


def _fe(name):
    case, curve = table_curves()[name]
    ok = curve.valid
    return case, curve, ok


@pytest.mark.parametrize("name", NARROW)
def test_narrow_cases_are_narrower_than_the_bag(name):
    """Closed form: the face (circle of the box face's area) is narrower than the bag's 2 x 11 mm."""
    c = case_named(name)
    assert c.width < 2 * 0.011
    _, curve, ok = _fe(name)
    assert ok.sum() >= 30  # 0.25 mm strokes over at least 7.5 mm


@pytest.mark.parametrize("name", NO_CP)
def test_fe_short_narrow_blocks_have_no_pressure_cp(name):
    """FE: no knee and no curvature valley below half its peak over the whole valid stroke of the chip and
    origami faces (40 and 20 kPa, and origami at 5 kPa; the curve stiffens throughout)."""
    _, curve, ok = _fe(name)
    assert math.isnan(curve.change_point("knee"))
    assert math.isnan(curve.change_point("flattest"))
    p = curve.pressure[ok]
    assert np.all(np.diff(p, 2) > 0)  # convex at every stroke
    # over the block law's CP window (44 strokes to 3/4 of the half-length): no valley
    w = _window(name)
    pw = curve.pressure_at(w)
    assert np.all(np.isfinite(pw[1:]))
    # the FE's ``flattest`` rule: a valley counts where the curvature falls to half its peak (depth 0.5)
    assert most_linear_of(w[1:], pw[1:])[1] < 0.5  # measured 0.16 (chip), 0.24 (origami), 0.32 (5 kPa origami)


def _window(name):
    end = min(22e-3, 0.75 * case_named(name).height)
    return end * np.arange(1, 45) / 44


def test_fe_sushi_face_has_a_most_linear_point():
    """FE: the longer sushi body has a curvature valley: ``flattest`` at 6.25 mm (FE table)."""
    _, curve, _ = _fe("E30_18x22")
    assert curve.change_point("flattest") == pytest.approx(6.25e-3, abs=1e-9)


@pytest.mark.parametrize("name", NARROW[:3])
def test_fe_invasion_stops_where_the_patch_covers_the_face(name):
    """FE, paper 1's CP ("invasion almost stops", Sec. 2.3): on the paper objects' faces the indentation (pole
    depth minus the face edge's drop) peaks within 1 mm of the stroke where the contact radius reaches 95 % of
    the face radius (closed form: half the case's width). At the class ends it does not hold as stated: the
    100 kPa chip's peak is at 2.5 mm, coverage 3.25 mm, but its edge then sinks at 0.63 of the stroke's rate; the
    5 kPa origami's peak is at 6.25 mm, coverage at 9.75 mm (the soft face bulges: contact radius 9.6 mm against
    8.5 mm)."""
    case, curve, ok = _fe(name)
    s = curve.strokes[ok]
    ind = curve.pole_depth[ok] - curve.edge_drop[ok]
    s_stop = s[int(np.argmax(ind))]
    s_cover = s[int(np.argmax(curve.contact_radius[ok] >= 0.95 * case.width / 2))]
    assert abs(s_stop - s_cover) <= 1e-3
    assert s_stop < s[-1] - 1e-3  # a maximum inside the curve, not its end
    # past it the body takes the load: the face edge sinks at >= 0.7 of the stroke's rate (measured 0.73 chip,
    # 0.89 origami, 0.91 sushi), on average up to it at <= 0.55 (0.22, 0.41, 0.51)
    edge = curve.edge_drop[ok]
    j = int(np.argmax(ind))
    assert (edge[-1] - edge[j]) / (s[-1] - s[j]) >= 0.7
    assert edge[j] / s[j] <= 0.55


def _law_rel(name, strokes_mm=(2.0, 5.0, 8.0, 11.0, 14.0)):
    case, curve, ok = _fe(name)
    q = np.array([v for v in strokes_mm if v * 1e-3 <= curve.strokes[ok][-1] + 1e-12]) * 1e-3
    return lumped_model(case).intact_state(q).pressure / curve.pressure_at(q) - 1.0


def test_fe_stiff_chip_face_knee_moves_with_the_window():
    """FE, the chip face at its class's top modulus (100 kPa): a knee, but one that moves with the end of the fit
    (5.85 / 6.21 mm over 0.25-7.5 / 8.0 mm: the curvature falls steadily from 2.3 to 1.3 kPa/mm^2 past coverage,
    never to half its peak), so no ``flattest`` point. Past 8 mm the FE contact sums leave the floor's reaction
    (4.8 % at 8.5 mm, 32 % at 9 mm): the case stops at 8 mm."""
    _, curve, ok = _fe("E100_14x10")
    s, p = curve.strokes[ok], curve.pressure[ok]
    assert s[-1] == pytest.approx(8e-3)
    from graspopt.validation.fe.cp import knee_fit

    k75, k80 = knee_fit(s[s <= 7.5e-3 + 1e-9], p[s <= 7.5e-3 + 1e-9]).knee, knee_fit(s, p).knee
    assert k75 == pytest.approx(5.85e-3, abs=0.02e-3) and k80 == pytest.approx(6.21e-3, abs=0.02e-3)
    assert math.isnan(curve.change_point("flattest"))


@pytest.mark.parametrize("name", ("E5_17x15", "E30_18x22"))
def test_block_law_within_ten_percent_on_soft_and_long_narrow_faces(name):
    """The soft origami face (5 kPa: measured -6.2 % to -0.8 %) and the sushi face (-8.3 % to +3.1 %): the law
    within 10 % of the FE at 2-14 mm."""
    assert np.all(np.abs(_law_rel(name)) <= 0.10)


def test_block_law_on_the_sushi_face_within_ten_percent():
    """Sushi face: law within 10 % of the FE at 2-14 mm (measured -8.3 % to +3.1 %) and its most nearly linear
    point within 10 % of the FE's ``flattest`` 6.25 mm (measured 6.75 mm over the FE strokes, +8.0 %)."""
    assert np.all(np.abs(_law_rel("E30_18x22")) <= 0.10)
    case, curve, ok = _fe("E30_18x22")
    s = curve.strokes[ok]
    flat, depth = most_linear_of(s, lumped_model(case).intact_state(s).pressure)
    assert depth >= 0.5
    assert flat == pytest.approx(6.25e-3, rel=0.10)


@pytest.mark.xfail(
    strict=True,
    reason="measured: the block law misses the stiffening past face coverage on short narrow blocks: chip face "
    "-14.8 % at 5 mm, -24.9 % at 8 mm (force -52 % at 9.5 mm, FE F/(p A_face) 1.41); the 100 kPa chip -25.3 % at "
    "5 mm, -27.5 % at 8 mm; origami -12.3 % at 11 mm; refits of the law's form trade them against E300_30x30, "
    "E15_20x20 and p0 1 kPa (14 or 11 cases within 10 %)",
)
@pytest.mark.parametrize("name", MISSES)
def test_block_law_on_short_narrow_faces_within_ten_percent(name):
    assert np.all(np.abs(_law_rel(name)) <= 0.10)


@pytest.mark.xfail(
    strict=True,
    reason="measured: the block law's curvature falls to a valley where the patch covers the face (depth 0.54 "
    "chip, 0.56 origami, >= 0.5 puts the CP there: 4.04 / 5.39 mm) that the FE lacks (depth 0.16 / 0.24)",
)
@pytest.mark.parametrize("name", SHORT)
def test_block_law_has_no_cp_where_the_fe_has_none(name):
    """Over the law's CP window (3/4 of the half-length), the law's valley is no deeper than the FE's + 0.15."""
    case, curve, _ = _fe(name)
    s = _window(name)[1:]
    _, d_fe = most_linear_of(s, curve.pressure_at(s))
    _, d_law = most_linear_of(s, lumped_model(case).intact_state(s).pressure)
    assert d_law <= d_fe + 0.15


# --------------------------------------------------------------------------------------------------
# the detectors on the FE curves of the narrow faces (detection.compare: the same sensor log for each method)
# --------------------------------------------------------------------------------------------------
@functools.cache
def _detector_stops():
    """Per method (system defaults), per case: stop / FE invasion stop (paper 1's CP), seed 0 of
    detection.compare's sensor log (3 Pa noise, 1 Pa quantum, 200 Hz, 2 mm/s)."""
    from graspopt.detection.compare import compare
    from graspopt.detection.detector import METHODS

    curves = {}
    for name in NARROW:
        _, curve, ok = _fe(name)
        ind = curve.pole_depth[ok] - curve.edge_drop[ok]
        curves[name] = (curve.strokes[ok], curve.pressure[ok], float(curve.strokes[ok][int(np.argmax(ind))]))
    res = compare(curves, METHODS, seeds=(0,))
    return {m: r["per_curve"] for m, r in res.items()}


@pytest.mark.parametrize("method", ("slope", "cusum"))
def test_linearity_tests_never_stop_on_the_short_narrow_fe_curves(method):
    """The slope test and CUSUM look for a linear section; the FE curves of the chip and origami faces have none
    (above), so they never stop there (the campaigns' "every run fractures before a CP is found")."""
    stops = _detector_stops()[method]
    for name in SHORT:
        assert stops[name] == math.inf, (name, stops[name])


@pytest.mark.xfail(
    strict=True,
    reason="measured (seed 0): no system detector stops the five narrow FE faces in [0.8, 1.3] x the FE's "
    "invasion stop (chip 2.75, origami 5.75, sushi 7.75, 100 kPa chip 2.5, 5 kPa origami 6.25 mm); stop / "
    "invasion stop in that order: drmse 3.0, 1.4, 0.55, 2.1, 1.4; bocpd 2.2, 0.95, 0.54, 2.1, 0.31; pelt never, "
    "2.0, 0.91, never, never; slope and cusum never on any; the paper chip's 1.6 N comes at 4.6 mm (1.67 x) in "
    "the FE",
)
def test_one_system_detector_stops_narrow_fe_faces_at_the_invasion_stop():
    ok = [m for m, per in _detector_stops().items() if all(0.8 <= per[n] <= 1.3 for n in NARROW)]
    assert ok
