"""The STU planner's time bound (issue 23, point 8): every plan on a schema-valid file ends, with a plan or a refusal,
within :data:`PLAN_BOUND_S` of wall time.

The planner's work is a sequence of steps whose number depends on the problem (the formation's rounds, the
successive linearisation's choices, the vacuum raises, the nonlinear first slip's bisection, one slip analysis per
direction). :class:`TimeBudget` is checked between them; past :data:`REFUSE_AFTER_S` the plan is refused with
:class:`~graspopt.errors.Infeasible` (``group = "time"``, ``cause = "time_bound"``) and a message saying where it
stopped, never left to run on. The margin to the bound is the longest step between two checks: one nonlinear hold of
the 100-segment hand (the schema's largest), about 0.3 s of CPU measured on the R_min silica-gel cylinder, at most a few
times that in wall time on a loaded 2-core host. Wall time, not CPU time: the bound is what a caller waits.
"""

from __future__ import annotations

import logging
import time

from graspopt.errors import Infeasible

__all__ = ["PLAN_BOUND_S", "REFUSE_AFTER_S", "TimeBudget"]

log = logging.getLogger(__name__)

#: the wall time [s] within which an STU plan ends (a plan or a refusal)
PLAN_BOUND_S = 10.0
#: the wall time [s] after which the planner refuses at its next check (chosen: the bound less a margin of 2 s for
#: the longest step between checks and the report); the task's ``plan_time_limit_s`` defaults to it
REFUSE_AFTER_S = 8.0


class TimeBudget:
    """Wall time since the plan started (``name`` the problem's); :meth:`check` refuses past ``limit_s``."""

    def __init__(self, name: str, limit_s: float | None = None) -> None:
        self.name = name
        self.limit_s = REFUSE_AFTER_S if limit_s is None else float(limit_s)
        self.t0 = time.perf_counter()

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def check(self, where: str) -> None:
        """Raise :class:`Infeasible` (``"time"``, ``cause = "time_bound"``) if the plan has run past its limit;
        ``where`` names the step about to start."""
        dt = self.elapsed()
        if dt > self.limit_s:
            log.warning("STU plan %s: %.3g s spent, past %.3g s: refused before %s", self.name, dt, self.limit_s, where)
            raise Infeasible(
                f"{self.name}: the plan did not finish within its time bound: {dt:.3g} s spent (the planner stops "
                f"after {self.limit_s:g} s, to end within {PLAN_BOUND_S:g} s), before {where}",
                group="time",
                cause="time_bound",
            )
