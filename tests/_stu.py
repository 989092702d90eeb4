"""Shared by the STU tests: the planner's named simplifications of the hand's model."""

from __future__ import annotations

import dataclasses
from typing import Any


def lips_at_rest(prob: Any) -> Any:
    """``prob`` with the lips at rest at the formed reference and the skin frictionless (``lip_shear = false``,
    ``skin_friction = false``): the model of the planner's linear slip analysis, which those options keep."""
    return dataclasses.replace(prob, task=dataclasses.replace(prob.task, lip_shear=False, skin_friction=False))


def complete_model(prob: Any) -> Any:
    """``prob`` with the lips stuck where they sealed and the skin's friction (``lip_shear = true``,
    ``skin_friction = true``): the hand's complete model, not the default (docs/models/stu.md, Known limits)."""
    return dataclasses.replace(prob, task=dataclasses.replace(prob.task, lip_shear=True, skin_friction=True))
