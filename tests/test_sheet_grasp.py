"""Fingertip–sheet equilibrium and resistible force (bent-sheet paper, Figs. 6, 8, 12, 14, 15)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from graspopt.errors import InvalidInput
from graspopt.mechanics.fluid_fingertip import FluidFingertip, SheetEdgeContact
from graspopt.mechanics.sheet.grasp import (
    FluidSheetFingertip,
    buckling_stroke,
    grasp_curve,
    grasp_state,
    load_path,
    loaded_state,
    paper_fingertips,
    resistible_force,
)
from graspopt.mechanics.sheet.strip import SheetProperties, elastica_from_shortening, force_ratio_eq9
from graspopt.mechanics.sheet.tips import ENVELOPMENT_C

PET = SheetProperties(length=0.100, width=0.070, thickness=0.41e-3, youngs=3e9)
TIPS = paper_fingertips(PET.thickness)
ORDER = ["rigid", "elastic", "fluid 6 kPa", "fluid 3 kPa"]
STROKES_FIG15 = [5e-3, 10e-3, 15e-3, 20e-3, 25e-3]  # paper Sec. III-A


def test_fluid_tip_is_the_shared_model():
    """The sheet's fluid fingertip is mechanics.fluid_fingertip with the sheet-edge geometry (to 1e-12)."""
    tip = TIPS["fluid 3 kPa"]
    ref = FluidFingertip(p0=3e3)
    for d in (1e-4, 3e-3, 7e-3):
        assert tip.force(d) == pytest.approx(float(ref.force(d, SheetEdgeContact(PET.thickness))), rel=1e-12)
        assert tip.indentation(tip.force(d)) == pytest.approx(d, rel=1e-9)


def test_buckling_stroke_order_fig6():
    """Stroke at buckling: rigid < elastic < fluid 6 kPa < fluid 3 kPa (paper Figs. 6–7); fluid 3 kPa ≈ 15 mm."""
    s = [buckling_stroke(PET, TIPS[k]) for k in ORDER]
    assert all(a < b for a, b in zip(s, s[1:], strict=False)), s
    assert s[-1] == pytest.approx(15e-3, abs=1e-3)  # paper Sec. III-B: "buckling occurred ... 15 mm"
    # the initial pressure sets the stiffness (paper Sec. II-A): 6 kPa buckles after at most 0.85 x the 3 kPa stroke
    assert s[2] <= 0.85 * s[3]
    # ... at bag pressures inside the AP-12S's +-100 kPa (membrane-wrap contact: the dimple carries the load)
    for k in ("fluid 6 kPa", "fluid 3 kPa"):
        tip = TIPS[k]
        d = tip.indentation(PET.f_cr)
        assert float(tip.tip.pressure(d, SheetEdgeContact(PET.thickness))) <= 100e3
    # at the buckling stroke the grasp force is f_cr (1e-9) for every fingertip (paper Fig. 10)
    for k in ORDER:
        g = grasp_state(PET, TIPS[k], buckling_stroke(PET, TIPS[k]) * (1 - 1e-9))
        assert g.force == pytest.approx(PET.f_cr, rel=1e-6)


def test_grasp_force_flat_after_buckling():
    """Flatness (paper Figs. 6, 12): over the 10 mm of stroke after buckling the grasp force rises by at most
    6 % of f_cr, while before buckling it rises by 100 % of f_cr; it never decreases (exact elastica).
    For the fluid 3 kPa tip, whose pre-buckling stroke is 15 mm, the post/pre secant-slope ratio is < 0.1."""
    for k in ORDER:
        tip = TIPS[k]
        s_cr = buckling_stroke(PET, tip)
        strokes = np.linspace(s_cr * 1.0001, s_cr + 10e-3, 21)
        c = grasp_curve(PET, tip, strokes)
        assert np.all(c["buckled"])
        rise = (c["force"][-1] - PET.f_cr) / PET.f_cr
        assert 0 < rise <= 0.06, (k, rise)
        assert np.all(np.diff(c["force"]) >= 0)
    # the fluid 3 kPa fingertip: post-buckling secant slope below 10 % of the pre-buckling one (7.6 %)
    tip = TIPS["fluid 3 kPa"]
    s_cr = buckling_stroke(PET, tip)
    post = (grasp_state(PET, tip, s_cr + 10e-3).force - PET.f_cr) / 10e-3
    pre = PET.f_cr / s_cr
    assert post < 0.10 * pre


def test_softer_fingertips_bend_the_sheet_less_fig8():
    """δ = δ_dsp − δ_dfm at a given stroke: rigid > elastic > fluid 6 kPa > fluid 3 kPa (paper Fig. 8)."""
    d = [grasp_state(PET, TIPS[k], 25e-3).delta for k in ORDER]
    assert all(a > b for a, b in zip(d, d[1:], strict=False)), d
    for k in ORDER:
        g = grasp_state(PET, TIPS[k], 25e-3)
        # the split δ_dsp = δ + 2 d + N / k_ax holds to 1e-12 m
        assert g.delta + 2 * g.indentation + g.force / PET.axial_stiffness == pytest.approx(25e-3, abs=1e-12)


def test_force_vs_delta_independent_of_fingertip_fig12():
    """f_gr(δ) after buckling is one curve, the elastica's, whatever the fingertip (paper Fig. 12, 1e-9)."""
    for k in ORDER:
        for s in (18e-3, 25e-3):
            g = grasp_state(PET, TIPS[k], s)
            assert g.force == pytest.approx(
                PET.f_cr * elastica_from_shortening(g.delta / PET.length).load_ratio, rel=1e-9
            )


def test_eq9_law_with_dissipation_snaps():
    """With law='eq9' and f_dis > 0 the force drops at buckling to (f_cr − f_dis)(1 + (πA/l0)²/8) (eq. (9))."""
    tip = TIPS["fluid 3 kPa"]
    s_cr = buckling_stroke(PET, tip)
    f_dis = 0.1
    before = grasp_state(PET, tip, s_cr * 0.999, law="eq9", f_dis=f_dis)
    after = grasp_state(PET, tip, s_cr * 1.001, law="eq9", f_dis=f_dis)
    assert before.force > after.force  # the drop of Fig. 4
    assert after.force == pytest.approx((PET.f_cr - f_dis) * force_ratio_eq9(after.delta, PET.length), rel=1e-12)
    with pytest.raises(InvalidInput, match="law"):
        grasp_state(PET, tip, 0.01, law="euler")  # type: ignore[arg-type]


def _shoot(state, sheet: SheetProperties):
    """Independent check of a loaded BVP solution: integrate the IVP from the end (RK45, rtol 1e-11)."""
    N, Q, EI = state.normal_force, state.load, sheet.bending_stiffness

    def f(s, z):
        th, x, y = z
        return [-(N * y + 0.5 * Q * x) / EI, math.cos(th), math.sin(th)]

    sol = integrate.solve_ivp(f, (0, sheet.length / 2), [state.end_angle, 0.0, 0.0], rtol=1e-11, atol=1e-14)
    return sol.y[:, -1]


@pytest.mark.parametrize("name", ["rigid", "fluid 3 kPa"])
def test_resistible_force_state_is_an_equilibrium(name):
    """At the limit, shooting from the BVP's end angle reproduces θ(l0/2) = 0 and the end closure (1e-5),
    and the end force sits on the cone about the tilted normal: V/N = tan(atan μ − β), with
    β = −c √(d / r) for the bag (the FE's envelopment, d the limit's indentation) and β = 0 for the rigid tip
    (1e-7: the cone is a boundary condition of the BVP, solved to 1e-7)."""
    tip = TIPS[name]
    r = resistible_force(PET, tip, 20e-3)
    th, x, _y = _shoot(r.state, PET)
    assert abs(th) < 1e-5
    closure = 0.5 * (PET.length - 20e-3 + 2 * r.state.indentation + r.state.normal_force / PET.axial_stiffness)
    assert x == pytest.approx(closure, rel=1e-5)
    V, N = 0.5 * r.force, r.critical_grasp_force
    if tip.rigid:
        beta = 0.0
    else:
        beta = -ENVELOPMENT_C["fluid"] * math.sqrt(r.state.indentation / tip.tip.radius)
        assert beta < -math.radians(3)  # the bag envelops the edge: its normal tilts against the load
    assert V / N == pytest.approx(math.tan(math.atan(r.mu) - beta), rel=1e-7)  # the BVP's condition, to its tol


def test_load_path_grasp_force_drops_and_crosses_cone_once():
    """Fig. 14: the grasp force falls as the load grows; μN − Q/2 decreases and crosses 0 once, at f_rst (2 %)."""
    tip = TIPS["elastic"]
    r = resistible_force(PET, tip, 5e-3)
    loads = np.linspace(0.0, 1.5 * r.force, 16)
    path = load_path(PET, tip, 5e-3, loads)
    N = np.array([p.normal_force for p in path])
    margin = np.array([p.cone_margin for p in path])
    assert np.all(np.diff(N) < 0)
    assert np.all(np.diff(margin) < 0)
    crossing = np.flatnonzero(np.diff(np.sign(margin)))
    assert len(crossing) == 1
    i = crossing[0]
    q_lin = loads[i] - margin[i] * (loads[i + 1] - loads[i]) / (margin[i + 1] - margin[i])
    assert q_lin == pytest.approx(r.force, rel=0.02)
    # the direct load solve agrees with the path's state at the same load
    st = loaded_state(PET, tip, 5e-3, float(loads[5]))
    assert st.normal_force == pytest.approx(path[5].normal_force, rel=1e-5)


def test_invalid_inputs():
    tip = TIPS["rigid"]
    with pytest.raises(InvalidInput, match="stroke"):
        grasp_state(PET, tip, -1e-3)
    with pytest.raises(InvalidInput, match="mu"):
        resistible_force(PET, tip, 5e-3, mu=0.0)
    with pytest.raises(InvalidInput, match="no grasp force"):
        resistible_force(PET, TIPS["fluid 3 kPa"], 0.0)
    with pytest.raises(InvalidInput, match="load"):
        loaded_state(PET, tip, 5e-3, -1.0)
    assert isinstance(TIPS["fluid 3 kPa"], FluidSheetFingertip)
