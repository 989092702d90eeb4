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
def test_the_study_stroke_holds_the_peak_force_past_the_formed_stroke():
    """The force is a sharp peak in the stroke at R_max (about 0.5 N/mm on both sides, where the skin's points in
    contact go from 6 to 4); the successive linearisation's fixed point alone lands 9 µm past it: 0.1833 N at
    0.4793 mm against 0.1877 N (2.3 %), the gap the NLP's re-score met. With the peak search
    (:mod:`graspopt.mechanics.stu.stroke_peak`) the study's stroke holds the scan's best to 0.1 % (measured: 0.18773
    against the scan's 0.18773)."""
    from graspopt.design.stu.hold_grad import CaseHold
    from graspopt.design.stu.optimize_statics import start_stroke

    ch = CaseHold(SETTINGS, 0.35, "bohe_rmax", 4)
    s_ref = ch.setup(X).stroke0
    s_study = start_stroke(ch, X)
    at_study = ch.value(X, s_study)
    assert s_ref is not None and s_study >= s_ref
    coarse = np.linspace(s_ref, s_ref + 1e-4, 41)  # 2.5 µm steps over 0.1 mm past the formed stroke
    values = [ch.value(X, s) for s in coarse]
    k = int(np.argmax(values))
    fine = np.linspace(coarse[max(k - 1, 0)], coarse[min(k + 1, 40)], 51)  # 0.1 µm about the best
    best = max([*values, *(ch.value(X, s) for s in fine)])
    assert at_study >= 0.999 * best, (at_study, best)
    assert at_study <= best * (1 + 1e-4), (at_study, best)  # the same function: no more than the scan finds
