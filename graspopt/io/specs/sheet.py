"""Problem-file sections for bent-sheet grasping (bent-sheet paper): ``[object] kind = "sheet"`` and
``[task] kind = "sheet-grasp"``.

``length_mm`` is l0, the sheet's dimension *along the grasp axis* (between the two fingertips,
the length in Euler's formula (1)); ``width_mm`` is across it (it enters I = w t³ / 12).
"""

from __future__ import annotations

from dataclasses import dataclass

from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec, integer, quantity, spec, text

__all__ = ["SheetSpec", "SheetGraspTaskSpec"]


@spec("object", "sheet")
@dataclass(frozen=True)
class SheetSpec(Spec):
    """A thin elastic sheet pinched at its ends (bent-sheet paper, Sec. II; PET 100 × 70 × 0.41 mm, 3 GPa)."""

    length: float = quantity("length_mm", "mm", lo=1, hi=2000, doc="l0: dimension along the grasp axis")
    width: float = quantity("width_mm", "mm", lo=0.1, hi=2000, doc="dimension across the grasp axis")
    thickness: float = quantity("thickness_mm", "mm", lo=0.001, hi=20, doc="sheet thickness t")
    youngs: float = quantity("youngs_gpa", "gpa", lo=0, lo_open=True, hi=1000, doc="Young's modulus E")
    f_dis: float = quantity(
        "f_dis_n",
        "n",
        lo=0,
        hi=1000,
        default=0.0,
        doc="dissipative force of eq. (9) (paper: from experiment); used by the eq. (9) law",
    )

    def validate(self) -> None:
        if self.thickness * 10 > min(self.length, self.width):
            raise InvalidInput(
                f"thickness_mm = {self.thickness * 1e3:g}: expected a thin sheet, at most a tenth of length_mm = "
                f"{self.length * 1e3:g} and width_mm = {self.width * 1e3:g}",
                key="thickness_mm",
                value=self.thickness * 1e3,
            )


@spec("task", "sheet-grasp")
@dataclass(frozen=True)
class SheetGraspTaskSpec(Spec):
    """Pinch a sheet with the fluid gripper, maximising the resistible central load (bent-sheet paper Sec. III–IV).

    ``friction`` μ of the fingertip skin (nitrile rubber) on the sheet (not given in the paper; assumed);
    ``strain_allow`` the largest bending strain t κ_max / 2 without a crease (PET yields near 2 %;
    1 % leaves a factor 2); ``p0_soft_kpa`` the soft pressure of the contact/soften phases (paper: 3 kPa);
    ``fingertip_bulk_modulus_kpa`` K of the fluid fingertip (calibrated 13 kPa, see
    :mod:`graspopt.mechanics.fluid_fingertip`); ``collocation_intervals`` of the elastica in the NLP;
    ``transfer_tip`` ``"rigid-core"`` locks a rigid core inside the fluid for the stiff phases, where the bag
    alone cannot get stiff enough (paper Sec. IV).
    """

    friction: float = quantity("friction", None, lo=0, lo_open=True, hi=5, doc="fingertip skin on the sheet")
    strain_allow: float = quantity("strain_allow", None, lo=0, lo_open=True, hi=0.5, default=0.01)
    p0_soft: float = quantity("p0_soft_kpa", "kpa", lo=0, hi=200, default=3.0)
    bulk_modulus: float = quantity("fingertip_bulk_modulus_kpa", "kpa", lo=0, lo_open=True, hi=1e7, default=13.0)
    intervals: int = integer("collocation_intervals", lo=4, hi=400, default=24)
    transfer_tip: str = text(
        "transfer_tip",
        choices=("fluid", "rigid-core"),
        default="fluid",
        doc="stiff phases (transfer, place): the fluid tip at the planned p0, or a rigid core locked inside the "
        "fluid (bent-sheet paper Sec. IV, variable-stiffness tip)",
    )
