"""Problem-file kinds for the STU hand (paper 3): round objects and the ``half-enveloping`` task.

Objects are simplified to a cylinder (paper 3, Sec. 2.2.1: "we simplify the target object into a
cylinder"); a sphere uses the same planar contact geometry in the finger plane.
"""

from __future__ import annotations

from dataclasses import dataclass

from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec, flag, quantity, spec, text

__all__ = ["CylinderSpec", "SphereSpec", "HalfEnvelopingSpec", "LOAD_SETS", "CUP_MODELS", "RING_CONES"]

#: required external force sets of the ``half-enveloping`` task (directions in the hand frame:
#: z = approach axis palm → object, y across the fingers, x out of the finger plane)
LOAD_SETS = ("paper", "pull-lateral", "all")
#: suction-cup contact models of the statics SOCP (:mod:`graspopt.planning.stu.socp`)
CUP_MODELS = ("ring", "point")
#: the ring cup's cone forms (graspopt.mechanics.stu.cone), the default first
RING_CONES = ("pooled", "separate")


class _RoundObject(Spec):
    def validate(self) -> None:
        if not self.mass >= 0:
            raise InvalidInput(f"mass_g = {self.mass * 1e3:g}: expected >= 0 g", key="mass_g", value=self.mass * 1e3)


@spec("object", "cylinder")
@dataclass(frozen=True)
class CylinderSpec(_RoundObject):
    """A cylinder grasped across its axis (axis along the hand's x, out of the finger plane)."""

    radius: float = quantity("radius_mm", "mm", lo=0, lo_open=True, hi=1000, doc="cylinder radius R")
    mass: float = quantity("mass_g", "g", lo=0, hi=100000, doc="mass (gravity load; 0 for a weightless test load)")
    friction: float = quantity("friction", None, lo=0, hi=5, doc="friction coefficient mu with the finger skin")
    length: float = quantity("length_mm", "mm", lo=0, lo_open=True, hi=5000, default=100.0, doc="cylinder length")


@spec("object", "sphere")
@dataclass(frozen=True)
class SphereSpec(_RoundObject):
    """A sphere (e.g. a ball); contacts are placed on its great circle in the finger plane."""

    radius: float = quantity("radius_mm", "mm", lo=0, lo_open=True, hi=1000, doc="sphere radius R")
    mass: float = quantity("mass_g", "g", lo=0, hi=100000, doc="mass (gravity load; 0 for a weightless test load)")
    friction: float = quantity("friction", None, lo=0, hi=5, doc="friction coefficient mu with the finger skin")


@spec("task", "half-enveloping")
@dataclass(frozen=True)
class HalfEnvelopingSpec(Spec):
    """Hold a round object in the STU hand's half-enveloping mode (BOHE or SOHE, chosen by size).

    The plan finds the least vacuum that resists every force of the required set times the safety
    factor (or uses ``vacuum_kpa`` if given), then reports the worst-direction resistible force at
    that vacuum, and the paper's closed-form F1, F2 (eqs. 11/13 or 16/18) at ``normal_force_n``.

    ``load_set``: ``"paper"`` = the paper's F1 (the direction the finger push ejects the object:
    +z in BOHE, -z in SOHE) and F2 (+x); ``"pull-lateral"`` = +z, ±x, ±y; ``"all"`` = ±x, ±y, ±z.
    """

    required_force: float = quantity(
        "required_force_n",
        "n",
        lo=0,
        lo_open=True,
        hi=1000,
        default=2.0,
        doc="magnitude of each external force of the required set",
    )
    load_set: str = text("load_set", choices=LOAD_SETS, default="paper", doc="directions of the required set")
    safety_factor: float = quantity(
        "safety_factor", None, lo=1, hi=10, default=1.5, doc="multiplies the required force"
    )
    vacuum: float | None = quantity(
        "vacuum_kpa",
        "kpa",
        lo=0,
        hi=101.325,
        default=None,
        doc="fixed vacuum magnitude; omit to choose the least sufficient vacuum",
    )
    normal_force: float = quantity(
        "normal_force_n", "n", lo=0, hi=1000, default=1.0, doc="per-set finger push F_N used by the closed forms"
    )
    gravity: bool = flag("gravity", default=True, doc="object weight along +z (hand above the object)")
    moment_balance: bool = flag(
        "moment_balance",
        default=True,
        doc="balance torques about the centre of mass too (false: forces only, the paper's closed forms)",
    )
    cup_model: str = text(
        "cup_model",
        choices=CUP_MODELS,
        default="ring",
        doc="ring: a cup's rim resists torsion and bending (Dex-Net 3.0 style); point: the paper's point cup",
    )
    ring_cone: str = text(
        "ring_cone",
        choices=RING_CONES,
        default=RING_CONES[0],
        doc="the ring cup's cone: pooled, friction, torsion and rim bending in one elliptic cone (MuJoCo's "
        "condim-6 contact, the validation scene's); separate, rim bending bounded apart (up to 1.41x more load)",
    )
    plan_time_limit: float = quantity(
        "plan_time_limit_s",
        "s",
        lo=0.1,
        hi=8.0,
        default=8.0,
        doc="wall time after which the planner refuses at its next step (exit 1); the plan ends within about 2 s "
        "more, so every plan within 10 s (a caller may shorten the limit, not lengthen it)",
    )
    lip_shear: bool = flag(
        "lip_shear",
        default=False,
        doc="each cup's lip sticks where it sealed in the closing and the further winding shears it (a preload in "
        "the hold statics and the cups' bounds); false: the lips at rest at the formed reference, a simplification",
    )
    skin_friction: bool = flag(
        "skin_friction",
        default=False,
        doc="the finger's skin sticks on the object with the object's friction (tangential springs on the Coulomb "
        "cone, anchored at the formed reference); false: the skin frictionless, a simplification",
    )
