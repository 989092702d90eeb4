"""The STU hand's cup lip: one model for the planner's closing and for the MuJoCo scene (issue 23 points 1 and 3).

The hand (the STU paper, Sec. 2.1 and Fig. 1): suction cups embedded in a silicone-skinned PVC finger, connected
through a solenoid valve to a mini pump of at most 80 kPa; the cups "produce negative pressure to help grasp once
[the finger] contacts the object". A cup's lip is a silicone ring standing on the skin; it is a spring, ``k_n``
along the cup's axis and ``k_t = k_n / 3`` across it (rubber, G = E / 3, the same geometry), the numbers of
``contact_stiffness_n_per_mm``.

**Reach**: a cup hovering a gap ``g`` off the surface with the valve open draws its lip onto it when the vacuum's
pull on the cup's area exceeds the lip's spring force at that stretch: it seals across ``g <= P S / k_n`` (0.63 mm
at 80 kPa on a 5 mm cup, 10 N/mm). The vacuum ``P`` is the one the cups see while the hand closes: the paper's
vacuum circuit is the pump, an on/off solenoid valve and the cups (no regulator), so with the valve open during the
closing the cups are on the pump, up to its limit (``vacuum_max_kpa``, 80 kPa); a task's fixed ``vacuum_kpa`` is
taken as the closing's too. The hold's vacuum (the plan's, possibly lower) acts from the formed reference on. The
planner's closing and the MuJoCo scene's open start both take the reach from :meth:`CupLip.reach` at the plan's
``details.formation.closing_vacuum_kpa``. This replaces the fixed 0.5 mm chosen before (the gripper's
``lip_reach_mm``, now an override: a named simplification), which the MuJoCo scene did not use (it took
``P S / k_n`` at the hold's vacuum), so that the two closings sealed across different gaps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = ["K_T_RATIO", "CupLip", "lip_reach"]

#: the lip's tangential over its normal stiffness (rubber: G = E / 3 on the same geometry)
K_T_RATIO = 1.0 / 3.0


@dataclass(frozen=True)
class CupLip:
    """One cup's lip (SI): normal stiffness ``k_n`` [N/m], cup area ``cup_area`` [m²], ``fixed_reach`` [m] an
    override of the vacuum rule (``None``: :meth:`reach` is ``P S / k_n``)."""

    k_n: float
    cup_area: float
    fixed_reach: float | None = None

    @property
    def k_t(self) -> float:
        return self.k_n * K_T_RATIO

    def reach(self, vacuum: float) -> float:
        """The gap [m] the lip closes at vacuum ``vacuum`` [Pa] (module docstring)."""
        if self.fixed_reach is not None:
            return float(self.fixed_reach)
        return max(float(vacuum), 0.0) * self.cup_area / self.k_n if self.k_n > 0 else 0.0

    @classmethod
    def from_spec(cls, spec: Any) -> CupLip:
        """From an ``STUHandSpec`` (``contact_stiffness``, ``cup_radius``, ``lip_reach`` or ``None``)."""
        return cls(
            k_n=float(spec.contact_stiffness),
            cup_area=math.pi * float(spec.cup_radius) ** 2,
            fixed_reach=None if getattr(spec, "lip_reach", None) is None else float(spec.lip_reach),
        )


def lip_reach(spec: Any, vacuum: float) -> float:
    """The reach [m] of the gripper ``spec``'s lips at vacuum ``vacuum`` [Pa] (:meth:`CupLip.reach`)."""
    return CupLip.from_spec(spec).reach(vacuum)
