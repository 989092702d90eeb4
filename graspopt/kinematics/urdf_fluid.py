"""URDF of the fluid-fingertip gripper (fluid-fingertip paper, Sec. 4, Fig. 8): two opposing prismatic fingers.

The conventions, the material densities and the link/joint helpers are those of :mod:`graspopt.kinematics.urdf`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from graspopt._validate import positive
from graspopt.errors import InvalidInput
from graspopt.kinematics.urdf import (
    _HALF_PI,
    RHO_ALUMINIUM,
    RHO_OIL,
    _f,
    _fixed,
    _link,
    _origin,
    box_inertia,
    sphere_inertia,
)

__all__ = ["FluidGripperGeometry", "fluid_gripper_urdf"]


@dataclass(frozen=True)
class FluidGripperGeometry:
    """Geometry of the fluid-fingertip gripper (fluid-fingertip paper, Sec. 4, Fig. 8) [SI].

    - ``fingertip_radius``: 11 mm fluid fingertips (paper).
    - ``initial_gap``: distance between the two fingertip surfaces with both strokes at 0.
    - ``stroke_max``: per-finger stroke limit of the linear actuator (joint upper limit).
    - ``speed_max``: actuator speed limit (joint velocity limit).
    - ``force_max``: actuator thrust limit (joint effort limit).
    """

    fingertip_radius: float = 0.011
    initial_gap: float = 0.100
    stroke_max: float = 0.040
    speed_max: float = 0.020
    force_max: float = 20.0

    def __post_init__(self) -> None:
        for k, unit in (
            ("fingertip_radius", "mm"),
            ("initial_gap", "mm"),
            ("stroke_max", "mm"),
            ("speed_max", "mm_per_s"),
            ("force_max", "N"),
        ):
            positive(getattr(self, k), k, unit, owner="FluidGripperGeometry")
        if 2 * self.stroke_max > self.initial_gap:
            raise InvalidInput(
                f"FluidGripperGeometry: 2 * stroke_max = {2 * self.stroke_max:g} m exceeds initial_gap = "
                f"{self.initial_gap:g} m: the fingertips would collide",
                key="stroke_max",
            )


def fluid_gripper_urdf(geom: FluidGripperGeometry | None = None) -> str:
    """URDF of the fluid-fingertip gripper: two opposing prismatic fingers along ``y``.

    Joints ``right_finger`` / ``left_finger`` (prismatic, limits ``[0, stroke_max]``) move the
    fingertip centres toward each other, so the fingertip gap is
    ``initial_gap - q_right - q_left``. Frames: ``{side}_fingertip`` (sphere centre),
    ``{side}_fingertip_contact`` (the surface point facing the other finger, ``z`` = outward
    normal), ``pressure_sensor`` (on the right fingertip, where the paper's sensor sits).
    """
    g = geom or FluidGripperGeometry()
    r = g.fingertip_radius
    y0 = g.initial_gap / 2 + r
    out = ['<?xml version="1.0"?>', '<robot name="fluid-gripper">']
    bx, by, bz = 0.04, 2 * y0 + 0.04, 0.02
    base = box_inertia(RHO_ALUMINIUM * bx * by * bz, bx, by, bz, (0.0, 0.0, -0.01))
    out.append(_link("base_link", base, f'<box size="{_f(bx)} {_f(by)} {_f(bz)}"/>', _origin((0, 0, -0.01))))
    for side, sign in (("right", 1.0), ("left", -1.0)):
        carriage = f"{side}_carriage"
        tip = f"{side}_fingertip"
        # the actuator's table: an aluminium block of the DRLM42's 42 mm frame size, 20 mm thick
        cb = (0.042, 0.020, 0.042)
        out.append(
            _link(
                carriage,
                box_inertia(RHO_ALUMINIUM * cb[0] * cb[1] * cb[2], *cb),
                f'<box size="{" ".join(_f(v) for v in cb)}"/>',
            )
        )
        out.append(
            f'  <joint name="{side}_finger" type="prismatic"><parent link="base_link"/><child link="{carriage}"/>'
            f"{_origin((0, sign * y0, 0))}"
            f'<axis xyz="0 {_f(-sign)} 0"/>'
            f'<limit lower="0" upper="{_f(g.stroke_max)}" velocity="{_f(g.speed_max)}" effort="{_f(g.force_max)}"/>'
            "</joint>"
        )
        m_tip = RHO_OIL * 4.0 / 3.0 * math.pi * r**3
        out.append(_link(tip, sphere_inertia(m_tip, r), f'<sphere radius="{_f(r)}"/>'))
        out.append(_fixed(f"{side}_fingertip_mount", carriage, tip, _origin()))
        contact = f"{side}_fingertip_contact"
        out.append(_link(contact))
        # z axis -> -sign*y: Rx(+90deg) maps z to -y, Rx(-90deg) maps z to +y.
        out.append(_fixed(f"{contact}_mount", tip, contact, _origin((0, -sign * r, 0), (sign * _HALF_PI, 0, 0))))
    out.append(_link("pressure_sensor"))
    out.append(_fixed("pressure_sensor_mount", "right_fingertip", "pressure_sensor", _origin((0, 0, r))))
    out.append("</robot>")
    return "\n".join(out) + "\n"
