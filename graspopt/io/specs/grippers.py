"""Gripper sections of problem files: ``stu-hand``; ``fluid-gripper`` is in :mod:`graspopt.io.specs.fluid_gripper`
(importable from here too: loaded on first use, so an STU problem does not create its class)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec, integer, quantity, spec, text

#: the one default of ``root_bend_length_mm`` (l_x2 of paper 3 eq. 4, which the paper does not give):
#: a round 7 mm, for which eq. (5) gives R^SOHE = 3.99 mm (the paper states "4 mm")
ROOT_BEND_LENGTH_MM = 7.0
#: the default board thickness over that root bend [mm] (chosen: the paper grades the board's thickness
#: "so that the finger-root moves prior to the fingertip" but gives no value; see
#: graspopt.mechanics.stu.statics for what this choice was checked against)
ROOT_BOARD_THICKNESS_MM = 0.7
#: the silicone skin on the finger's inner face [mm] (chosen: the paper covers the finger with "silica gel skin"
#: and gives no thickness); the cups are set into it, their lips on its surface
SKIN_THICKNESS_MM = 1.5


@spec("gripper", "stu-hand")
@dataclass(frozen=True)
class STUHandSpec(Spec):
    """Sucked-type underactuated hand (STU paper, Tables 1–2). Defaults are Table 2 and Sec. 2.1.

    ``root_bend_length`` is the length of finger root that bends into an arc in SOHE (l_x2 of eq. (4)).
    """

    s: float = quantity("s_mm", "mm", lo=0, lo_open=True, hi=500, default=35.0, doc="distance between finger roots")
    theta: float = quantity(
        "theta_rad",
        "rad",
        lo=0,
        lo_open=True,
        hi=3.14159,
        hi_open=True,
        default=2.093,
        doc="initial angle between the fingers",
    )
    length: float = quantity("length_mm", "mm", lo=0, lo_open=True, hi=1000, default=100.0, doc="finger length l")
    l_end: float = quantity(
        "l_end_mm",
        "mm",
        lo=0,
        lo_open=True,
        hi=1000,
        default=18.0,
        doc="fingertip to nearest suction-cup centre",
    )
    segments: int = integer(
        "segments",
        lo=2,
        hi=100,
        default=50,
        doc="revolute segments per finger (N); the soccer ball's planned vacuum moves 0.3 % from 25 to 200 "
        "segments (converged); 200 needed 0.6 GB and 400 4.2 GB, and 400 did not settle",
    )
    cup_sets: int = integer("cup_sets", lo=1, hi=50, default=4, doc="suction-cup sets per finger (n), 2 cups each")
    cup_pitch: float = quantity(
        "cup_pitch_mm",
        "mm",
        lo=0,
        lo_open=True,
        hi=500,
        default=16.0,
        doc="distance between neighbouring cup sets along the finger",
    )
    cup_radius: float = quantity("cup_radius_mm", "mm", lo=0, lo_open=True, hi=100, default=5.0)
    root_bend_length: float = quantity(
        "root_bend_length_mm",
        "mm",
        lo=0,
        lo_open=True,
        hi=1000,
        default=ROOT_BEND_LENGTH_MM,
        doc="l_x2: root length that bends in SOHE (eq. 4); not in the paper, one default everywhere",
    )
    vacuum_max: float = quantity(
        "vacuum_max_kpa",
        "kpa",
        lo=0,
        lo_open=True,
        hi=101.325,
        default=80.0,
        doc="pump limit on vacuum magnitude (paper: -80 kPa)",
    )
    tendon_force_max: float = quantity(
        "normal_force_max_n",
        "n",
        lo=0,
        hi=1000,
        default=5.0,
        doc="largest normal force per cup set the tendon can give",
    )
    # finger statics (graspopt.mechanics.stu.statics; sources and what is chosen there)
    board_modulus: float = quantity(
        "board_modulus_gpa", "gpa", lo=0, lo_open=True, hi=500, default=3.0, doc="PVC board Young's modulus"
    )
    board_thickness: float = quantity(
        "board_thickness_mm", "mm", lo=0, lo_open=True, hi=20, default=1.0, doc="PVC board thickness (chosen)"
    )
    root_board_thickness: float = quantity(
        "root_board_thickness_mm",
        "mm",
        lo=0,
        lo_open=True,
        hi=20,
        default=ROOT_BOARD_THICKNESS_MM,
        doc="PVC board thickness over the root bend (root_bend_length_mm): thinner, so the root bends first",
    )
    skin_thickness: float = quantity(
        "skin_thickness_mm",
        "mm",
        lo=0,
        hi=10,
        default=SKIN_THICKNESS_MM,
        doc="silicone skin on the finger's inner face; the cup lips lie on its surface (chosen)",
    )
    lip_reach: float | None = quantity(
        "lip_reach_mm",
        "mm",
        lo=0,
        hi=10,
        default=None,
        doc="gap a free cup lip closes before it seals while the hand closes; omit for the lip's own, vacuum x cup "
        "area / contact_stiffness at the plan's vacuum (a fixed value is a named simplification)",
    )
    board_width: float = quantity(
        "board_width_mm", "mm", lo=0, lo_open=True, hi=200, default=20.0, doc="PVC board (finger) width"
    )
    tendon_moment_arm: float = quantity(
        "tendon_moment_arm_mm", "mm", lo=0, lo_open=True, hi=50, default=4.0, doc="wire to board neutral axis"
    )
    tendon_tension_max: float = quantity(
        "tendon_tension_max_n", "n", lo=0, lo_open=True, hi=2000, default=40.0, doc="spool motor's wire tension limit"
    )
    contact_stiffness: float = quantity(
        "contact_stiffness_n_per_mm",
        "n_per_mm",
        lo=0,
        lo_open=True,
        hi=1e5,
        default=10.0,
        doc="normal stiffness of a cup lip on silicone skin (tangential: one third)",
    )
    model: str = text("model", default="stu-hand", doc="model name or URDF path")

    def validate(self) -> None:
        reach = self.l_end + (self.cup_sets - 1) * self.cup_pitch
        if reach >= self.length:
            raise InvalidInput(
                f"l_end_mm + (cup_sets - 1) * cup_pitch_mm = {reach * 1e3:g} mm: expected < length_mm = "
                f"{self.length * 1e3:g} mm (every cup on the finger)",
                key="cup_sets",
                value=self.cup_sets,
            )


def __getattr__(name: str) -> Any:
    if name == "FluidGripperSpec":
        from graspopt.io.specs.fluid_gripper import FluidGripperSpec

        return FluidGripperSpec
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
