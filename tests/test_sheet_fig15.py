"""Fig. 15 of the bent-sheet paper from the grasp's mechanics (mechanics.sheet), strokes 5–25 mm.

Bars come from the paper's statements (Sec. III-B, V):

- "For the rigid material fingertip, the resistible force was greatly increased as the initial grasping force was
  increased": faster than in proportion. The paper contrasts this with convex grasp metrics, under which twice the
  grasp force gives twice the resistible force "irrespective of stiffness"; so the bar is the elasticity
  d ln f_rst / d ln f_g0 > 1 (proportional scaling is 1).
- "For the fluid fingertip, the resistible force was small even when the initial grasping force was increased":
  over the tested strokes (before and after buckling, as the paper notes) it grows slower than in proportion
  (elasticity < 1), and per newton of grasp force it gains less than a quarter of what the rigid tip gains.
- "Stiffer fingertips cannot provide a small grasping force but can resist large external forces. Softer
  fingertips can provide a small grasping force but cannot resist large external forces": at the same stroke
  rigid > elastic > fluid, and over the tested strokes the rigid tip's smallest grasp force is the buckling load
  (Fig. 10: f_cr, whatever the tip), the fluid tip's a small fraction of it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from graspopt.mechanics.sheet.grasp import (
    END_ANGLE_MAX,
    buckling_stroke,
    paper_fingertips,
    resistible_force,
)
from graspopt.mechanics.sheet.strip import SheetProperties

PET = SheetProperties(length=0.100, width=0.070, thickness=0.41e-3, youngs=3e9)  # paper Sec. II-A, E = 3 GPa
TIPS = paper_fingertips(PET.thickness)
STROKES = [5e-3, 10e-3, 15e-3, 20e-3, 25e-3]  # paper Sec. III-A


@pytest.fixture(scope="module")
def fig15():
    out = {}
    for k in ("rigid", "elastic", "fluid 6 kPa", "fluid 3 kPa"):
        rs = [resistible_force(PET, TIPS[k], s) for s in STROKES]
        out[k] = (np.array([r.initial_grasp_force for r in rs]), np.array([r.force for r in rs]), rs)
    return out


def _elasticity(g0, f):
    return np.polyfit(np.log(g0), np.log(f), 1)[0]


def test_rigid_resistible_force_rises_steeply_with_grasp_force(fig15):
    g0, f, _ = fig15["rigid"]
    assert np.all(np.diff(g0) > 0) and np.all(np.diff(f) > 0)
    assert _elasticity(g0, f) > 1.0
    assert np.all(np.diff(f / g0) > 0)  # more than proportional at every step


def test_fluid_resistible_force_stays_small_as_grasp_force_rises(fig15):
    g0, f, _ = fig15["fluid 3 kPa"]
    assert np.all(np.diff(g0) > 0)
    assert _elasticity(g0, f) < 1.0
    # and per newton of grasp force it gains far less than the rigid tip (linear fits over the same strokes).
    # Source of the bar: only the paper's qualitative contrast (Sec. III-B: the fluid tip's f_rst "was small even
    # when the initial grasping force was increased", the rigid tip's "greatly increased"); the paper gives no
    # number, so 0.25 is this test's reading of "small" vs "greatly" (a chosen bar; the model gives ~0.12).
    slope_fluid = np.polyfit(g0, f, 1)[0]
    slope_rigid = np.polyfit(fig15["rigid"][0], fig15["rigid"][1], 1)[0]
    assert slope_fluid < 0.25 * slope_rigid


def test_order_rigid_elastic_fluid_at_every_stroke(fig15):
    """The paper's Fig. 15 tips (rigid, elastic, fluid 3 kPa) at the same stroke."""
    r, e, f3 = (fig15[k][1] for k in ("rigid", "elastic", "fluid 3 kPa"))
    assert np.all(r > e) and np.all(e > f3)


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 24 point 1): at 25 mm the fluid 6 kPa tip (0.875 N) resists more than the elastic one "
    "(0.855 N): the bag's FE-measured envelopment (gamma = c sqrt(d/r)) lifts its cone, the silicone's is unmeasured "
    "(its FE stalls before sliding) and kept at 0",
)
def test_order_elastic_over_the_stiffer_bag_at_every_stroke(fig15):
    """Stiffer above softer (Sec. III-B), for the 6 kPa bag the paper does not plot in Fig. 15."""
    e, f6, f3 = (fig15[k][1] for k in ("elastic", "fluid 6 kPa", "fluid 3 kPa"))
    assert np.all(e > f6) and np.all(f6 > f3)


def test_grasp_force_range(fig15):
    """Rigid: no grasp force below f_cr in the tested strokes (it buckles the sheet at once; paper Fig. 10);
    fluid 3 kPa: a small fraction of f_cr at 5 mm, the bar derived from the paper's buckling stroke.

    Derivation: the paper (Sec. III-B, Fig. 6) has the 3 kPa fluid tip buckle the sheet at 15 mm; its tested
    strokes are 5 mm apart, so read s_b in [12.5, 17.5] mm. Before buckling the grasp force rises from 0 to f_cr
    along a convex curve (bag pressure and contact area both grow with the stroke), so the chord bounds it:
    F(5 mm) <= (5 mm / s_b) f_cr <= 0.4 f_cr."""
    assert fig15["rigid"][0].min() >= PET.f_cr
    s_b = buckling_stroke(PET, TIPS["fluid 3 kPa"])
    assert 12.5e-3 <= s_b <= 17.5e-3  # the paper's 15 mm, to its 5 mm stroke spacing
    assert fig15["fluid 3 kPa"][0].min() < 0.4 * PET.f_cr


def test_tested_strokes_lie_in_the_valid_regime(fig15):
    for _k, (_g0, _f, rs) in fig15.items():
        for r in rs:
            assert r.regime(0.01).valid, (r.stroke, r.regime(0.01).violated())
            assert r.end_angle <= END_ANGLE_MAX


def test_envelopment_tilts_the_bags_normal_against_the_load(fig15):
    """The contact normal's tilt at the limit (the FE's sign, issue 24): 0 for rigid; against the load (< 0) for
    the bags, more for the softer one (its edge sits deeper at the same stroke), and by less than 15° (the FE's
    γ on the ring is 3.5-5.5° over the tested strokes)."""
    assert all(r.state.tilt == 0.0 for r in fig15["rigid"][2])
    t6 = np.array([r.state.tilt for r in fig15["fluid 6 kPa"][2]])
    t3 = np.array([r.state.tilt for r in fig15["fluid 3 kPa"][2]])
    assert np.all(t3 < t6) and np.all(t6 < 0)
    assert np.all(t3 > -math.radians(15))
