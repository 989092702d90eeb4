"""A fracture recognised from the fluid pressure alone, O(1) per sample (issue 22, point 5).

:class:`FractureWatch` is what the fragile controller (:mod:`graspopt.execution.controllers.fragile`) runs on every
sample after the stop; :mod:`graspopt.execution.safety` re-exports it.
"""

from __future__ import annotations

import math

from graspopt.errors import InvalidInput

__all__ = ["FractureWatch"]


class FractureWatch:
    """A fracture recognised from the fluid pressure alone (issue 22, point 5), O(1) per sample.

    A crack lets the fingertip invade the object again: the pressure stops rising and falls from its peak
    (paper 1, Sec. 2.3: "part of the left fingertip invaded the object body ... a sign of a crack"). The watch
    keeps a moving average of the last ``window`` samples and its running peak since it was armed; it fires
    when the average falls below that peak by more than ``k_sigma`` standard deviations of the *sensor noise*
    (``sigma``, from the unloaded baseline, floored at ``sigma_floor`` for a quantised quiet sensor) for
    ``persist`` samples in a row. A lost linear section (the rise stops) followed by the post-peak drop is
    exactly that signature; a curve that only flattens without falling is not flagged (named in campaign
    notes when it happens). The threshold comes from the noise statistics: on a rising or held curve the
    averaged noise crosses ``k_sigma`` sigma (with ``k_sigma`` 4 and a 10-sample average, 12.6 standard
    deviations of the average) with a probability far below 1e-20 per sample.
    """

    __slots__ = (
        "window",
        "k_sigma",
        "persist",
        "sigma_floor",
        "_ring",
        "_i",
        "_n",
        "_sum",
        "_peak",
        "_over",
        "_thr",
        "fired",
        "peak",
        "drop",
    )

    def __init__(self, window: int = 10, k_sigma: float = 4.0, persist: int = 3, sigma_floor: float = 0.5) -> None:
        if not (isinstance(window, int) and window >= 2 and k_sigma > 0 and persist >= 1 and sigma_floor > 0):
            raise InvalidInput(
                f"FractureWatch(window={window!r}, k_sigma={k_sigma!r}, persist={persist!r}, sigma_floor="
                f"{sigma_floor!r}): expected window >= 2 samples, k_sigma > 0, persist >= 1, sigma_floor > 0 Pa"
            )
        self.window, self.k_sigma, self.persist, self.sigma_floor = window, k_sigma, persist, sigma_floor
        self._ring = [0.0] * window
        self.arm(math.nan)

    def arm(self, sigma: float) -> None:
        """Start watching with the baseline noise ``sigma`` [Pa] (NaN: the floor)."""
        self._i = self._n = self._over = 0
        self._sum = 0.0
        self._peak = -math.inf
        sig = sigma if sigma == sigma and sigma > self.sigma_floor else self.sigma_floor
        self._thr = self.k_sigma * sig
        self.fired = False
        self.peak = math.nan
        self.drop = 0.0

    @property
    def threshold(self) -> float:
        """The drop [Pa] of the averaged pressure below its peak that counts as a fracture."""
        return self._thr

    def update(self, p: float) -> bool:
        """Feed one pressure [Pa]; ``True`` on the sample where the fracture is recognised (then latched)."""
        if self.fired:
            return True
        w = self.window
        i = self._i
        if self._n < w:
            self._n += 1
        else:
            self._sum -= self._ring[i]
        self._ring[i] = p
        self._sum += p
        self._i = i + 1 if i + 1 < w else 0
        if self._n < w:
            return False
        m = self._sum / w
        if m > self._peak:
            self._peak = m
        d = self._peak - m
        if d > self._thr:
            self._over += 1
            if self._over >= self.persist:
                self.fired = True
                self.peak, self.drop = self._peak, d
                return True
        else:
            self._over = 0
        return False
