"""The drape over a narrow face's edge: the rigid-punch FE study and the block law's drape option (issue 22,
points 1-2; brief fragile-drape).

Expected values come from the NGSolve FE reference: the bag alone on rigid flat punches
(``validation/fe/data/punch.json``, :mod:`graspopt.validation.fe.punch`) and the FE block table
(``validation/fe/data/cases.json``), never from the block law's output.

Measured:

- **FE, rigid punches** (2 GPa cylinders 8-30 mm across, p0 3 kPa, the stroke = the bag's flattening): up to
  3.5 mm every punch 11 mm or wider gives the 30 mm punch's pressure (ratio 1.00), the 13.8 mm punch 0.83 of it
  at 4.5 mm, the 8 mm punch 0.50; the load on the face's edge: ``F / (p pi b^2)`` 1.53 at 4.5 mm on the 13.8 mm
  punch, 1.21 on the 16.9 mm one (Pascal alone: 1).
- **The block law without the drape** (displaced volume capped at ``pi b^2 delta``) falls 49-82 % below that
  ratio at 4.5 mm on the 8-16.9 mm punches; **with the drape** (``FE_FIT_DRAPE``, fitted on the punches alone)
  within 26 % (worst: the 8 mm punch at 3.5 mm).
- **Held out on the 25 FE block cases**: the drape option brings the chip face to -2.0 / -1.1 / +4.1 % (2, 5, 8
  mm; default law -2.1 / -14.8 / -24.9 %) and origami to -8.3 % at 11 mm (default -12.3 %), the chip's curvature
  valley to depth 0.23 (FE 0.16, default law 0.54); 18 of 25 cases within 10 % (default 16), 14 of the 20
  original cases as the default (the wide faces are unchanged: the drape is zero until the patch reaches the
  face's edge).
- **Why it is not the default**: its onset puts a second curvature peak into 10-16 mm faces, and the physical
  CP of block.py (soft knee, most nearly linear point after the first curvature peak) then jumps by 4.3 mm
  (gelatin, 13 -> 14 mm face), 6.2 mm (soft tofu, 10 -> 11 mm), 5.2 mm (sushi, 13 -> 14 mm) per mm of face
  (default law: at most 0.68 mm per 0.5 mm); the 100 kPa chip face overshoots (+22.8 % at 8 mm) and origami keeps
  a valley (depth 0.53, FE 0.21). A smooth-onset variant (drape = ``a_w^2 - a^2``, refitted on the punches)
  keeps the CP within 1.8 mm per mm but moves E300_30x30 and E15_20x20 past 10 % (12 of 20 original cases).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from graspopt.mechanics.fragile.block import most_linear_of
from graspopt.mechanics.fragile.contact import FE_FIT, FE_FIT_DRAPE
from graspopt.validation.fe.cases import case_named, table_curves
from graspopt.validation.fe.compare import fe_validation
from graspopt.validation.fe.punch import PUNCH_WIDTHS_MM, fit_drape, law_on_punch, load_punch
from graspopt.validation.fe.report import lumped_model

NARROW_PUNCHES = (8.0, 11.0, 13.82, 16.93, 20.0)


def _ratio_error(constants, w, smax=5e-3):
    st = load_punch()
    ref = st[30.0]
    k = ref["strokes"] <= smax + 1e-12
    s = ref["strokes"][k]
    fe = st[w]["pressure"][k] / ref["pressure"][k]
    law = law_on_punch(w, s, constants)["pressure"] / law_on_punch(30.0, s, constants)["pressure"]
    return s, fe, law / fe - 1.0


def test_punch_study_is_stored_for_every_width():
    st = load_punch()
    assert set(st) == set(PUNCH_WIDTHS_MM)
    for d in st.values():
        assert np.all(np.isfinite(d["pressure"][:12]))  # 0.5-6 mm, the fit's strokes


def test_fe_narrow_punch_keeps_the_wide_pressure_past_coverage():
    """FE: past coverage (the patch of a 30 mm punch is 7.65 mm at 3.5 mm) the 13.8 mm punch keeps the wide
    punch's pressure (ratio >= 0.99 at 3.5 mm, measured 1.00; 0.83 at 4.5 mm) and its edge carries load:
    F / (p pi b^2) >= 1.4 at 4.5 mm (measured 1.53)."""
    s, fe, _ = _ratio_error(FE_FIT, 13.82)
    i35, i45 = int(np.argmin(abs(s - 3.5e-3))), int(np.argmin(abs(s - 4.5e-3)))
    assert fe[i35] >= 0.99 and fe[i45] == pytest.approx(0.83, abs=0.02)
    d = load_punch()[13.82]
    j = int(np.argmin(abs(d["strokes"] - 4.5e-3)))
    b = 0.5 * 13.82e-3
    assert d["force"][j] / (d["pressure"][j] * math.pi * b * b) >= 1.4


@pytest.mark.parametrize("w", (8.0, 11.0, 13.82, 16.93))
def test_law_without_drape_misses_the_punch_pressure(w):
    """The missing physics, on the FE punches: the law's displaced volume capped at the face gives a ratio to the
    wide punch > 45 % below the FE's at 4.5 mm (measured 49-82 %)."""
    s, _, err = _ratio_error(FE_FIT, w)
    assert err[int(np.argmin(abs(s - 4.5e-3)))] < -0.45


@pytest.mark.parametrize("w", NARROW_PUNCHES)
def test_drape_option_follows_the_fe_punches(w):
    """With the drape (fitted on these punches): the ratio to the wide punch within 30 % of the FE's at 0.5-5 mm
    (measured worst -26 %, the 8 mm punch at 3.5 mm)."""
    _, _, err = _ratio_error(FE_FIT_DRAPE, w)
    assert np.all(np.abs(err) <= 0.30)


def test_drape_constants_are_the_punch_fit():
    """FE_FIT_DRAPE is what fit_drape returns on the stored punch study (not a number tuned on the block cases)."""
    vec, rms = fit_drape()
    assert vec[0] == pytest.approx(FE_FIT_DRAPE.drape_vol, rel=1e-3)
    assert vec[2] == pytest.approx(FE_FIT_DRAPE.drape_pow, rel=1e-3)
    assert FE_FIT_DRAPE.drape_force == 0.0 and rms < 0.2


def _rel(name, law, strokes_mm=(2.0, 5.0, 8.0, 11.0, 14.0)):
    case, curve = table_curves()[name]
    q = np.array([v for v in strokes_mm if v * 1e-3 <= curve.strokes[curve.valid][-1] + 1e-12]) * 1e-3
    return lumped_model(case, law).intact_state(q).pressure / curve.pressure_at(q) - 1.0


@pytest.mark.parametrize("name", ("E40_14x10", "E20_17x15", "E30_18x22", "E5_17x15"))
def test_drape_option_within_ten_percent_on_narrow_faces(name):
    """Held out (FE block table): chip -2.0..+4.1 %, origami -8.3..+1.7 %, sushi -4.8..+3.3 %, 5 kPa origami
    -4.7..-1.9 % at 2-14 mm."""
    assert np.all(np.abs(_rel(name, "fe-block-drape")) <= 0.10)


def test_drape_option_keeps_the_fe_case_count():
    """Held out on the 25 FE block cases: 18 within 10 % (the default law: 16), 14 of the 20 original ones (as the
    default law)."""
    d, n = fe_validation(law="fe-block-drape"), fe_validation()
    assert d["cases_ok"] >= n["cases_ok"] + 2
    orig = [b["ok"] for b in d["by_case"][:20]]
    assert sum(orig) >= sum(b["ok"] for b in n["by_case"][:20]) >= 12


def _window(name):
    end = min(22e-3, 0.75 * case_named(name).height)
    return end * np.arange(1, 45)[1:] / 44


def test_drape_option_has_no_cp_on_the_chip_face():
    """The chip face: the law's curvature valley no deeper than the FE's + 0.15 (measured 0.23 against 0.16)."""
    case, curve = table_curves()["E40_14x10"]
    s = _window("E40_14x10")
    _, d_fe = most_linear_of(s, curve.pressure_at(s))
    _, d_law = most_linear_of(s, lumped_model(case, "fe-block-drape").intact_state(s).pressure)
    assert d_law <= d_fe + 0.15


@pytest.mark.xfail(strict=True, reason="measured: the drape option keeps an origami valley (depth 0.53, FE 0.21)")
def test_drape_option_has_no_cp_on_the_origami_face():
    case, curve = table_curves()["E20_17x15"]
    s = _window("E20_17x15")
    _, d_fe = most_linear_of(s, curve.pressure_at(s))
    _, d_law = most_linear_of(s, lumped_model(case, "fe-block-drape").intact_state(s).pressure)
    assert d_law <= d_fe + 0.15


@pytest.mark.xfail(strict=True, reason="measured: the drape option overshoots the 100 kPa chip face, +22.8 % at 8 mm")
def test_drape_option_on_the_stiff_chip_face():
    assert np.all(np.abs(_rel("E100_14x10", "fe-block-drape")) <= 0.10)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured: with the drape the physical CP jumps by 4.3 mm (gelatin, 13 -> 14 mm face), 6.2 mm (soft "
    "tofu, 10 -> 11 mm), 5.2 mm (sushi, 13 -> 14 mm): the drape's onset adds a second curvature peak",
)
def test_drape_option_cp_is_continuous_in_face_width():
    """As tests/test_fragile_cp.py's continuity check (at most 1.5 mm per 1 mm of face), on the drape option."""
    from dataclasses import replace

    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.fragile.block import DrapeBlockPlantModel
    from graspopt.mechanics.fragile.classes import PAPER_OBJECTS
    from graspopt.mechanics.fragile.ranges import FOOD_CLASSES

    ft = FluidFingertip()
    for food in ("gelatin", "soft_tofu", "sushi"):
        lo, hi = FOOD_CLASSES[food]["youngs_modulus_kpa"]
        o = replace(PAPER_OBJECTS[food], youngs_modulus=math.sqrt(lo * hi) * 1e3)
        ws = np.arange(10.0, 21.0, 1.0)
        cw = [
            DrapeBlockPlantModel(replace(o, width=w * 1e-3, height=w * 1e-3 * o.height / o.width), ft).physical_cp()
            for w in ws
        ]
        assert np.max(np.abs(np.diff(cw))) <= 1.5e-3, food
