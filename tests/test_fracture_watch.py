"""The controller's fracture watch (issue 22, point 5): a threshold from the noise statistics, so it must stay
silent on noise alone and fire on a post-peak drop a few noise deviations deep."""

from __future__ import annotations

import numpy as np

from graspopt.execution.fracture_watch import FractureWatch


def test_silent_on_a_rising_then_held_noisy_curve():
    rng = np.random.default_rng(3)
    sigma = 2.0
    w = FractureWatch()
    w.arm(sigma)
    p = np.concatenate([3000 + np.linspace(0, 2000, 20000), np.full(20000, 5000.0)]) + rng.normal(0, sigma, 40000)
    assert not any(w.update(float(v)) for v in np.round(p))


def test_fires_on_a_drop_of_a_few_sigma_within_the_drop():
    sigma = 2.0
    w = FractureWatch()
    w.arm(sigma)
    # rise, then the post-fracture drop of 60 Pa spread over 500 samples (1 mm at 2 mm/s, 1 kHz)
    p = np.concatenate([3000 + np.linspace(0, 500, 2000), 3500 - np.linspace(0, 60, 500)])
    hits = [i for i, v in enumerate(p) if w.update(float(v))]
    assert hits, "the watch never fired"
    # the threshold is 4 sigma = 8 Pa of the 10-sample average: reached ~8/0.12 + 5 + persist samples after the peak
    assert 2000 < hits[0] < 2000 + 120
    assert w.threshold == 4 * sigma
