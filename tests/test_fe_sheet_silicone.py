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


@pytest.mark.parametrize("kw", [{"damping": -1.0}, {"drag_spring": math.nan}, {"edge_blend": -0.01}])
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
