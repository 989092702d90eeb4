"""The extension point of studies: an :class:`Evaluator` turns a batch of designs into outputs.

A study kind is one module (see :data:`STUDY_KINDS`) that registers three specs,
``@spec("study-design", kind)`` (the design parameters with their units and admissible ranges),
``@spec("study-settings", kind)`` and ``@spec("study-object", kind)``, and one evaluator class
decorated with :func:`register_evaluator`.

An evaluator is built once per process from ``(settings, objects)`` (so a worker can build an
optimisation problem once and re-solve it for every point) and is called with batches:
``evaluate(params)`` takes SI arrays keyed by the design spec's *field names*, all of shape ``(n,)``,
and returns a :class:`Batch`: output arrays of shape ``(n,)`` in the units named by their keys, and a
per-point error message (``""`` for a good point). An exception from ``evaluate`` makes the runner
re-evaluate the batch point by point, so one bad design never loses its neighbours.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec

if TYPE_CHECKING:
    from graspopt.design.store import Table
    from graspopt.design.study import Study


#: study kind → module that registers its specs and evaluator (imported on demand).
STUDY_KINDS: dict[str, str] = {
    "stu-geometry": "graspopt.design.stu.study",
    "fluid-fingertip": "graspopt.design.fluid",
    "sheet-stiffness": "graspopt.design.sheet",
}

__all__ = ["Output", "Batch", "Evaluator", "register_evaluator", "evaluator_class"]

_EVALUATORS: dict[str, type[Evaluator]] = {}


@dataclass(frozen=True)
class Output:
    """An output column: ``key`` carries its unit (``holding_force_n``); ``sense`` is ``"max"``,
    ``"min"`` or ``None`` (reported, not an objective)."""

    key: str
    doc: str = ""
    sense: str | None = None


@dataclass
class Batch:
    """Outputs of one batch: ``values[key]`` of shape ``(n,)``; ``errors[i]`` is ``""`` or why point ``i`` failed."""

    values: dict[str, NDArray[np.float64]]
    errors: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        n = {len(v) for v in self.values.values()}
        if len(n) > 1:
            raise ValueError(f"Batch: output arrays of different lengths {sorted(n)}")
        if not self.errors:
            self.errors = [""] * (n.pop() if n else 0)


class Evaluator(ABC):
    """Evaluate designs of one study kind. Subclasses set ``kind``, ``outputs`` and ``default_chunk``."""

    kind: ClassVar[str] = ""
    outputs: ClassVar[tuple[Output, ...]] = ()
    #: points per task when the study does not say (vectorised closed forms: large; SOCPs: small)
    default_chunk: ClassVar[int] = 1000
    #: ``[settings]`` values renamed: ``{key: {old: new}}`` (a study file with an old value is refused naming the new)
    renamed_settings: ClassVar[dict[str, dict[str, str]]] = {}

    def __init__(self, settings: Spec, objects: Sequence[Spec]) -> None:
        self.settings = settings
        self.objects = tuple(objects)

    @classmethod
    def check_study(cls, study: Study) -> None:
        """Cross-section checks of a parsed study; raise :class:`InvalidInput` naming file and key."""
        return None

    @abstractmethod
    def evaluate(self, params: Mapping[str, NDArray[np.float64]]) -> Batch:
        """Outputs of ``n`` designs. ``params``: SI arrays of shape ``(n,)`` keyed by design field name."""

    def summarize(self, table: Table, study: Study) -> dict[str, Any]:
        """Study-level results from the table of all points: at least ``best`` (parameters and outputs of
        the best point, or ``None``). The default optimises :meth:`objective` over the points that meet
        the study's ``[constraints]``."""
        key, sense = self.objective(study)
        i = table.best_index(key, sense, mask=study.constraint_mask(table))
        return {"best": None if i is None else table.row(i)}

    def objective(self, study: Study) -> tuple[str, str]:
        """``(output key, "max"|"min")`` that picks ``best``: the study's ``[objectives]``, else the first
        output with a ``sense``."""
        if study.objective is not None:
            return study.objective
        o = next((o for o in self.outputs if o.sense), self.outputs[0])
        return o.key, o.sense or "max"

    #: the names of the files :meth:`plots` writes (a study folder holding any other is refused)
    plot_files: tuple[str, ...] = ()

    def plots(self, table: Table, summary: Mapping[str, Any], study: Study, out_dir: Path) -> list[Path]:
        """Write the study's plots into ``out_dir``; return their paths. Default: none."""
        return []


def register_evaluator(cls: type[Evaluator]) -> type[Evaluator]:
    """Class decorator: register ``cls`` as the evaluator of study kind ``cls.kind``."""
    if not cls.kind:
        raise TypeError(f"{cls.__name__}: set kind before registering")
    _EVALUATORS[cls.kind] = cls
    return cls


def evaluator_class(kind: str) -> type[Evaluator]:
    """The evaluator class of study ``kind`` (imports its module)."""
    if kind not in _EVALUATORS and kind in STUDY_KINDS:
        importlib.import_module(STUDY_KINDS[kind])
    try:
        return _EVALUATORS[kind]
    except KeyError:
        raise InvalidInput(
            f"study kind {kind!r}: expected one of {', '.join(sorted(STUDY_KINDS))}", key="kind", value=kind
        ) from None
