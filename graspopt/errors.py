"""The exception hierarchy of graspopt: one root, :class:`GraspOptError`.

The CLI maps them to exit codes: :class:`InvalidInput` exits 2 (bad input: the
message names the file, the key or row, the value and what was expected); every
other :class:`GraspOptError` exits 1 (the task could not be done).
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "GraspOptError",
    "InvalidInput",
    "Infeasible",
    "SolverFailed",
    "NoPlanner",
    "SafetyStop",
    "DriverError",
    "ModelNotFound",
    "OutputError",
    "Unreachable",
]


class GraspOptError(Exception):
    """Root of every error graspopt raises on purpose."""

    exit_code: int = 1


class InvalidInput(GraspOptError, ValueError):
    """Bad input: a file, key, row or argument that does not fit its schema.

    Attributes name where the problem is, so that a caller can show it or fix it.
    ``str(err)`` is a one-line message of the form
    ``"<file>: [section] key = value: expected <range> <unit>"``.
    """

    exit_code = 2

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        key: str | None = None,
        value: Any = None,
        expected: str | None = None,
    ) -> None:
        super().__init__(message)
        self.file = file
        self.key = key
        self.value = value
        self.expected = expected


class ModelNotFound(InvalidInput):
    """A model name or path that does not exist; the message lists the known names."""


class Infeasible(GraspOptError):
    """An optimisation problem has no solution.

    ``group`` names the constraint group that cannot be met (e.g. ``"equilibrium"``,
    ``"vacuum_bound"``); ``cause`` a finer code where callers tell causes apart (e.g. the STU hold's
    ``"no_hold_state"``, ``"unsettled"``, ``"slack_wrap"``, ``"no_grasp_state"``), so that nobody parses the message;
    ``problem`` keeps the built problem for inspection.
    """

    def __init__(
        self, message: str, *, group: str | None = None, cause: str | None = None, problem: Any = None
    ) -> None:
        super().__init__(message)
        self.group = group
        self.cause = cause
        self.problem = problem


class SolverFailed(GraspOptError):
    """A solver stopped without a usable answer (iteration limit, numerical trouble)."""

    def __init__(self, message: str, *, status: str | None = None, problem: Any = None) -> None:
        super().__init__(message)
        self.status = status
        self.problem = problem


class NoPlanner(GraspOptError):
    """No planner is registered for this gripper kind and task kind."""


class SafetyStop(GraspOptError):
    """The safety layer stopped the motion; ``reason`` is a reason code such as ``"pressure_limit"``."""

    def __init__(self, message: str, *, reason: str) -> None:
        super().__init__(message)
        self.reason = reason


class DriverError(GraspOptError):
    """A driver could not talk to its device (connection, protocol, timeout)."""


class OutputError(GraspOptError):
    """An output file or folder cannot be written (the environment, not the input: exit 1)."""


class Unreachable(GraspOptError):
    """A service (a Dask scheduler) does not answer: the environment, not the input (exit 1, as a driver)."""
