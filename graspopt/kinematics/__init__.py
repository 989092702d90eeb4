"""Kinematics: Pinocchio models of the grippers (URDF, by name or path), frames, contact
frames with outward normals, frame Jacobians, and a CasADi bridge with analytic derivatives."""

from typing import Any

from graspopt.kinematics.model import (
    MODELS,
    ContactFrame,
    RobotModel,
    fluid_gripper_model,
    load_model,
    models_dir,
    stu_model,
)
from graspopt.kinematics.urdf import STUGeometry, stu_hand_urdf

__all__ = [
    "MODELS",
    "ContactFrame",
    "RobotModel",
    "load_model",
    "models_dir",
    "stu_model",
    "fluid_gripper_model",
    "fk_function",
    "FramePositions",
    "FluidGripperGeometry",
    "STUGeometry",
    "fluid_gripper_urdf",
    "stu_hand_urdf",
]


def __getattr__(name: str) -> Any:
    """The CasADi bridge on first use only: planning with Pinocchio alone need not import CasADi; likewise the
    fluid gripper's URDF generator (:mod:`graspopt.kinematics.urdf_fluid`), which an STU plan does not need."""
    if name in ("fk_function", "FramePositions"):
        from graspopt.kinematics import casadi_bridge

        return getattr(casadi_bridge, name)
    if name in ("FluidGripperGeometry", "fluid_gripper_urdf"):
        from graspopt.kinematics import urdf_fluid

        return getattr(urdf_fluid, name)
    raise AttributeError(f"module 'graspopt.kinematics' has no attribute {name!r}")
