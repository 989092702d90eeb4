"""The STU study's stroke choice against a stroke scan of the same statics (issue 26, point 3).

The study (:class:`~graspopt.design.stu.statics.StaticsHolding`) and the planner choose the spool stroke as the fixed
point of the successive linearisation (:func:`graspopt.mechanics.stu.hold.successive_linearisation`): the best stroke
on statics linearised at the hold state that stroke produces. The design NLP
(:mod:`graspopt.design.stu.optimize_statics`) instead takes the best stroke at its own hold state. The second method
here re-solves the nonlinear hold at each stroke of a scan from the formed reference's stroke (where the closing from
the open hand has sealed the cups; :meth:`~graspopt.design.stu.hold_grad.CaseHold.value`) and reads the statics
SOCP's force there: nothing is shared with the fixed point's iteration but the model.
"""

from __future__ import annotations

import numpy as np
import pytest

from graspopt.design.study import parse_study

SETTINGS = parse_study(
    {
        "kind": "stu-geometry",
        "settings": {"vacuum_kpa": 40},
        "objects": [{"name": "tinfoil", "mu": 0.35}, {"name": "polyethylene", "mu": 0.5}],
    }
).settings
#: the design the full-statics NLP's first round reaches (tests/test_design_stu_statics_opt.py)
X = {
    "s": 0.0337,
    "theta": 2.0,
    "length": 0.1013,
    "l_end": 0.01887,
    "root_bend_length": 0.007,
    "cup_radius": 0.005,
    "cup_pitch": 0.0153,
}


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 26 point 3): the force is a sharp peak in the stroke at R_max (about 0.5 N/mm on both "
    "sides, the active contacts change there); the fixed point lands 8 um past it: 0.1833 N at 0.4793 mm against "
    "0.1877 N on the scan (2.3 %), the gap the NLP's re-score meets",
)
def test_the_study_stroke_holds_within_half_a_percent_of_the_best_stroke_past_the_formed_one():
    from graspopt.design.stu.hold_grad import CaseHold
    from graspopt.design.stu.optimize_statics import start_stroke

    ch = CaseHold(SETTINGS, 0.35, "bohe_rmax", 4)
    s_ref = ch.setup(X).stroke0
    s_fix = start_stroke(ch, X)
    at_fix = ch.value(X, s_fix)
    assert s_ref is not None and s_fix > s_ref  # the fixed point lies past the formed stroke here
    scan = [ch.value(X, s) for s in np.linspace(s_ref, s_ref + 1e-4, 41)]  # 2.5 um steps over 0.1 mm
    best = max(scan)
    assert best >= at_fix * (1 - 1e-9)  # the scan brackets the fixed point's own force
    assert at_fix >= 0.995 * best, (at_fix, best)
