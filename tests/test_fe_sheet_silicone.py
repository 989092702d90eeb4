"""The silicone tip's FE drag (issue 24 point 1): its numerics options and the stall, from the run's own record.

The goal (gross sliding of the edge on the silicone disc, V/N on the Coulomb cone about the mean contact normal)
is a strict xfail with what was measured; the diagnostics (min det F, smallest principal stretch, the Newton trace
at the stall) are in the run's record (:class:`~graspopt.validation.fe.sheet_edge_case.ContactCurve`).
"""

from __future__ import annotations

import math

import pytest

from graspopt.errors import InvalidInput

SILICONE_COLLAPSE = (
    "measured (issue 24 point 1, 5 mm, h 0.04/0.02 mm, P2/P3, damping 0.02 E/R^2, penalty smoothing 5 um, "
    "edge blend 20 um): every drag stalls at 1.27-1.33 mm of drag, V/N 0.726-0.749, the contact still sticking "
    "(5-10 % of its normal force sliding, V/N below the cone about its -16 deg normal, 0.93); the tip's material "
    "at the edge collapses: at P2 h 0.04 det F crosses 0 at 1.28 mm (the apex's surface point), at P3 the "
    "smallest principal stretch falls 0.50 -> 0.18 -> 0.09 and det F 0.55 -> 0.12 over the last steps; only P3 + edge blend + penalty 200 E reaches the onset of sliding (89 % of N' sliding at "
    "1.472 mm, V/N 0.7852, 2.6 % below its cone) before it too stalls"
)


@pytest.mark.parametrize(
    "kw", [{"damping": -1.0}, {"drag_spring": math.nan}, {"edge_blend": -0.01}, {"drag_mode": "glide"}]
)
def test_contact_numerics_options_are_checked(kw):
    """A negative or non-finite numerics option is refused before any FE is built."""
    from graspopt.validation.fe.sheet_contact import ContactCase, simulate_contact

    with pytest.raises(InvalidInput):
        simulate_contact(ContactCase("silicone", 1e-3), **kw)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=SILICONE_COLLAPSE)
def test_silicone_edge_reaches_gross_sliding_at_5_mm():
    """``make slow`` (~3 CPU-min): the silicone disc at the 5 mm limit state, the shipped numerics, dragged until
    the edge slides; at sliding V/N = tan(atan μ − β), β the mean contact normal's tilt (the Coulomb cone about
    the tilted normal, a closed form), within 1 %."""
    pytest.importorskip("ngsolve")
    from graspopt.validation.fe.sheet import run_case

    row = run_case("elastic", 5e-3)
    assert row["fe_sliding"], row["fe_stall"]
    cone = math.tan(math.atan(row["mu"]) - math.radians(row["fe_tilt_deg"]))
    assert row["fe_ratio"] == pytest.approx(cone, rel=0.01)


@pytest.mark.slow
def test_sliding_state_on_a_rigid_tip_is_the_coulomb_limit():
    """``make slow`` (~15 s): the sliding state (``drag_mode="slide"``, every contact point sliding) of the edge on
    the ABS disc at its push position: V/N = μ (Coulomb on a rigid body, a closed form), within 2 %."""
    pytest.importorskip("ngsolve")
    from graspopt.validation.fe.sheet_contact import ContactCase, simulate_contact

    c = ContactCase("abs", 1e-5, math.radians(19.0), mu=0.5, drag=0.1e-3)
    cur = simulate_contact(c, h_contact=0.08, drag_mode="slide")
    assert cur.slide_start == 0 and cur.sliding
    assert cur.ratio()[0] == pytest.approx(0.5, rel=0.02)


@pytest.mark.slow
def test_sliding_state_matches_the_stick_drag_on_shallow_silicone():
    """``make slow`` (~3 CPU-min): a second method for the soft tip's limit. At a shallow push (0.2 mm, where the
    stick drag of the silicone disc goes through to gross sliding) the sliding state at the drag's onset of
    sliding agrees with the stick drag's largest V'/N' within 2 % (measured: 0.5287 at 0.20 mm against 0.5246)."""
    pytest.importorskip("ngsolve")
    import numpy as np

    from graspopt.validation.fe.sheet_contact import ContactCase, simulate_contact

    c = ContactCase("silicone", 0.2e-3, math.radians(19.02), mu=0.5, drag=0.4e-3)
    stick = simulate_contact(c)
    assert stick.sliding
    i = int(np.argmax(stick.ratio()))
    onset = float(stick.drag[i])
    slide = simulate_contact(
        ContactCase("silicone", 0.2e-3, math.radians(19.02), mu=0.5, drag=onset), drag_mode="slide"
    )
    assert slide.ratio()[-1] == pytest.approx(stick.ratio()[i], rel=0.02)


SILICONE_SLIDING_STATE = (
    "measured (issue 24 point 1): the fully sliding state of the edge at the 5 mm limit state (1.067 mm deep, "
    "19.0 deg) is found only up to mu ~0.19: the damped continuation ramps mu in ever smaller steps and stalls past "
    "0.193 (h 0.08 mm, 18 CPU-min; h 0.04 mm past 0.184, 27 CPU-min); switched from a stick drag at 0.6 or "
    "1.0 mm the slip bias stalls at 0.03-0.1 mm. At 0.2 mm deep the same sliding state converges and matches the "
    "stick drag (V/N 0.529 against 0.525)"
)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=SILICONE_SLIDING_STATE)
def test_silicone_sliding_state_at_the_5_mm_limit_state():
    """``make slow`` (~18 CPU-min to its failure, h 0.08 mm): the sliding state at the 5 mm limit state converges
    and its V/N is the cone about its mean contact normal, tan(atan μ − β), within 1 % (a closed form of Coulomb about the tilted normal)."""
    pytest.importorskip("ngsolve")
    from graspopt.validation.fe.sheet_contact import ContactCase, simulate_contact

    c = ContactCase("silicone", 1.067e-3, math.radians(19.02), mu=0.5, drag=0.1e-3)
    cur = simulate_contact(c, h_contact=0.08, drag_mode="slide")
    cone = math.tan(math.atan(0.5) - cur.tilt[0])
    assert cur.ratio()[0] == pytest.approx(cone, rel=0.01)
