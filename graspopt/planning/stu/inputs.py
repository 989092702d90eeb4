"""The STU planner's inputs: the required load directions of a task's ``load_set`` and the checks of a problem the
planner needs beyond its schema (:mod:`graspopt.planning.planners.stu`)."""

from __future__ import annotations

import numpy as np

from graspopt.errors import InvalidInput
from graspopt.io.problem import Problem

__all__ = ["load_directions", "check_problem"]


def load_directions(load_set: str, mode: str) -> tuple[np.ndarray, tuple[str, ...]]:
    """Unit directions (K, 3) of a required force set in the hand frame, and their names.

    ``"paper"``: F1 along the push's ejection direction (+z BOHE, -z SOHE) and F2 along +x.
    """
    if load_set == "paper":
        f1 = [0.0, 0.0, 1.0] if mode == "bohe" else [0.0, 0.0, -1.0]
        return np.array([f1, [1.0, 0.0, 0.0]]), ("F1", "F2")
    if load_set == "pull-lateral":
        d = [[0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]]
        return np.array(d, dtype=float), ("+z", "+x", "-x", "+y", "-y")
    if load_set == "all":
        d = [[0, 0, 1], [0, 0, -1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]]
        return np.array(d, dtype=float), ("+z", "-z", "+x", "-x", "+y", "-y")
    raise InvalidInput(f"load_set = {load_set!r}: expected paper, pull-lateral or all", key="load_set")


def check_problem(problem: Problem) -> None:
    """The inputs the STU planner needs beyond the schema (one clear line naming the key, :class:`InvalidInput`):
    a round object, a fixed vacuum within the pump's, a closed-form push within the motor's."""
    grip, obj, task = problem.gripper, problem.object, problem.task
    src = problem.source or problem.name
    for attr in ("radius", "friction", "mass"):
        if not hasattr(obj, attr):
            raise InvalidInput(
                f"{src}: [object] kind = {obj.kind!r}: the STU planner needs a round object (kind 'cylinder' or "
                "'sphere') with radius_mm, friction and mass_g",
                key="object.kind",
                value=obj.kind,
            )
    if task.vacuum is not None and task.vacuum > grip.vacuum_max:
        raise InvalidInput(
            f"{src}: [task] vacuum_kpa = {task.vacuum / 1e3:g}: expected <= the gripper's vacuum_max_kpa = "
            f"{grip.vacuum_max / 1e3:g}",
            key="vacuum_kpa",
            value=task.vacuum / 1e3,
        )
    if task.normal_force > grip.tendon_force_max:
        raise InvalidInput(
            f"{src}: [task] normal_force_n = {task.normal_force:g}: expected <= the gripper's normal_force_max_n = "
            f"{grip.tendon_force_max:g}",
            key="normal_force_n",
            value=task.normal_force,
        )
