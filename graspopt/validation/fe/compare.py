"""The lumped model beside the FE table: the rows of ``graspopt validate --engine fe`` for fragile problems.

Reads the shipped table (:mod:`graspopt.validation.fe.cases`) and runs no FE; the lumped curves come from
:mod:`graspopt.validation.fe.report`. Per (modulus, size) case: the pressure at given strokes and the CP, the
FE's knee (its most nearly linear point where the curve has no knee) against the lumped curve's knee over the
same strokes. A case agrees when every row of it is within the tolerance; the goal (issue 22, point 2) is
:data:`REQUIRED_CASES` agreeing cases.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from graspopt.validation.fe.cases import TOLERANCE, _f, table_curves
from graspopt.validation.fe.report import lumped_curve

__all__ = ["fe_cases", "fe_validation", "REQUIRED_CASES", "DEFAULT_STROKES_MM"]

#: (modulus, size) cases that must agree within the tolerance (issue 22, point 2)
REQUIRED_CASES = 12
DEFAULT_STROKES_MM = (2.0, 5.0, 8.0, 11.0, 14.0)


def _fe_cp(curve: Any) -> float:
    cp = curve.change_point("knee")
    return cp if math.isfinite(cp) else curve.change_point("flattest")


def fe_cases(
    table: dict[str, Any] | None = None, strokes_mm: tuple[float, ...] = DEFAULT_STROKES_MM, law: str = "fe-block"
) -> list[dict]:
    """Rows for ``graspopt validate --engine fe``: per case the pressure [kPa] at ``strokes_mm`` (those inside the
    FE curve's valid part) and the CP [mm], the lumped model's (``model_value``) beside the FE's
    (``engine_value``); each row carries its ``case``, whether the lumped constants were ``fitted`` on it, and
    ``rel_diff``. A case with no CP by either definition in its FE window has no CP row. Runs no FE."""
    from graspopt.mechanics.fragile.contact import TRAINING_CASES

    rows: list[dict] = []
    for name, (case, curve) in table_curves(table).items():
        ok = curve.valid
        s_fe = curve.strokes[ok]
        q = np.asarray([v for v in strokes_mm if v * 1e-3 <= s_fe[-1] + 1e-12]) * 1e-3
        p_fe = curve.pressure_at(q)
        p_lm, cp_lm = lumped_curve(case, q, s_fe, law)
        extra = {"case": name, "fitted": name in TRAINING_CASES}
        for s, pf, pl in zip(q, p_fe, p_lm, strict=True):
            rows.append(_row(f"{name}:p@{s * 1e3:g}mm", "pressure_kpa", pl * 1e-3, pf * 1e-3) | extra)
        cp = _fe_cp(curve)
        if math.isfinite(cp):
            rows.append(_row(f"{name}:cp", "cp_mm", cp_lm * 1e3, cp * 1e3) | extra)
    return rows


def fe_validation(
    table: dict[str, Any] | None = None, tolerance: float = TOLERANCE, law: str = "fe-block"
) -> dict[str, Any]:
    """The ``--engine fe`` report: ``engine``, ``ok`` (at least :data:`REQUIRED_CASES` cases with every row within
    ``tolerance`` of the FE), ``tolerance``, ``cases`` (:func:`fe_cases`, each row with ``ok``), and the per-case
    summary ``by_case`` (``name``, ``fitted``, ``ok``) with the counts ``cases_ok`` and ``held_out_ok``.
    Runs no FE."""
    rows = fe_cases(table, law=law)
    for r in rows:
        r["ok"] = r["rel_diff"] is not None and abs(r["rel_diff"]) <= tolerance
    by: dict[str, dict[str, Any]] = {}
    for r in rows:
        b = by.setdefault(r["case"], {"name": r["case"], "fitted": r["fitted"], "ok": True, "worst_row": None})
        if not r["ok"]:
            b["ok"] = False
        worst = b["worst_row"]
        if worst is None or _size(r["rel_diff"]) > _size(worst["rel_diff"]):
            b["worst_row"] = {"name": r["name"], "rel_diff": r["rel_diff"]}
    n_ok = sum(b["ok"] for b in by.values())
    return {
        "engine": "fe",
        "ok": n_ok >= REQUIRED_CASES,
        "tolerance": tolerance,
        "required_cases": REQUIRED_CASES,
        "cases_ok": n_ok,
        "held_out_ok": sum(b["ok"] and not b["fitted"] for b in by.values()),
        "by_case": list(by.values()),
        "cases": rows,
    }


def _size(rel: float | None) -> float:
    return math.inf if rel is None else abs(rel)


def _row(name: str, quantity: str, model: float, engine: float) -> dict[str, Any]:
    rel = (model - engine) / engine if math.isfinite(engine) and engine != 0 and math.isfinite(model) else None
    return {
        "name": name,
        "quantity": quantity,
        "model_value": _f(model),
        "engine_value": _f(engine),
        "rel_diff": _f(rel) if rel is not None else None,
    }
