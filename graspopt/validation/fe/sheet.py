"""FE check of the bent-sheet grasp's tip–edge contact (issue 24, point 1): the resistible force with the edge
contact resolved by finite elements, beside the planner's model.

**What is checked, and how the two parts couple.** The resistible force (bent-sheet paper Sec. III) is the central
load at which an end contact leaves its friction cone. Two parts decide it:

- the sheet's *global* bending: the loaded elastica of the half strip (N, V = Q/2, the end rotation θ and the
  edge's indentation d into the tip along the load path) — here the project's elastica
  (:func:`graspopt.mechanics.sheet.grasp.resistible_force`), which the PyElastica and the independent solve_bvp
  checks of issue 24 already confirm; the sheet's bending is therefore *coupled*, not in the FE;
- the *local* contact: how large a tangential end load V the edge can take per unit normal push N before it
  slides on the tip. The planner's model says ``V/N ≤ tan(atan μ + γ)`` with the tip's envelopment
  γ = c √(d / r) (:mod:`graspopt.mechanics.sheet.tips`, c from this table's 5 mm cases); the FE (:mod:`graspopt.validation.fe.sheet_contact`, plane strain,
  the tips as built: ABS disc, silicone disc, nitrile ring on pressurised oil; Coulomb friction μ) measures it:
  the edge pushed into the tip to the depth d and at the end angle θ of the elastica's limit state under the
  plain grasp-axis cone V/N = μ (independent of the contact model under test; the normal law that sets d is the
  planner's, calibrated on the paper's buckling strokes, Fig. 6), then dragged across the axis with the push
  held until it slides (the drag stops once V'/N' has passed its peak); the largest V'/N' is the contact's limit
  ratio r_FE, and the record gives the contact normal's tilt and the contact centroid's shift.

The engine's resistible force is the elastica's load at which V/N = r_FE (the same elastica and normal law, the
FE's contact limit in place of the planner's cone): the comparison isolates the contact model.

**Shipped table** (``data/sheet_edge.json``): the FE runs of :func:`run_cases` (``make slow`` recomputes one
soft case from scratch, ``tests/test_fe_sheet.py``); a run that stalls before sliding is kept with
``fe_sliding: false`` (its V/N a lower bound) and never counted as agreeing; :func:`shipped_cases` recomputes the model and engine values from it with today's
model, so the default suite compares without re-running the FE.
"""

from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from graspopt.errors import InvalidInput
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.sheet.grasp import resistible_force
from graspopt.mechanics.sheet.strip import SheetProperties
from graspopt.mechanics.sheet.tips import ElasticFingertip, Fingertip, FluidSheetFingertip, RigidFingertip

__all__ = [
    "CASE_TIPS",
    "CASE_STROKES",
    "TOLERANCE",
    "TABLE",
    "FIT_STROKE",
    "fit_envelopment",
    "FEContactLimit",
    "run_case",
    "run_cases",
    "shipped_cases",
    "validate_sheet_fe",
]

log = logging.getLogger(__name__)

#: the paper's tips of Fig. 15 (Sec. III-A): the planner's tip name -> the FE tip as built
CASE_TIPS = {"rigid": "abs", "elastic": "silicone", "fluid 3 kPa": "fluid"}
#: the strokes checked (the paper's δ_dsp 5-25 mm, Sec. III-A)
CASE_STROKES = (5e-3, 15e-3, 25e-3)
#: the issue's agreement: the engine's resistible force within 10 % of the model's
TOLERANCE = 0.10
TABLE = Path(__file__).with_name("data") / "sheet_edge.json"
#: the stroke whose FE cases give the planner's envelopment constants (the other strokes are held out)
FIT_STROKE = 5e-3
#: the sheet and friction the table was computed for (the paper's, problems/pet_sheet.toml)
TABLE_SHEET = SheetProperties(0.100, 0.070, 0.41e-3, 3e9)
TABLE_MU = 0.5


def _planner_tip(name: str, sheet: SheetProperties) -> Fingertip:
    if name == "rigid":
        return RigidFingertip()
    if name == "elastic":
        return ElasticFingertip()
    if name == "fluid 3 kPa":
        return FluidSheetFingertip(FluidFingertip(p0=3e3), sheet.thickness, "fluid 3 kPa")
    raise InvalidInput(f"tip = {name!r}: expected one of {', '.join(CASE_TIPS)}", key="tip", value=name)


@dataclass(frozen=True)
class FEContactLimit(Fingertip):
    """The planner's tip along the grasp axis (its normal law), with the FE's contact limit ``V/N ≤ ratio`` and no
    envelopment: the elastica's input for the engine value. ``resistible_force(..., mu=ratio)`` on this tip
    is the load at which V/N reaches the FE's limit ratio."""

    base: Fingertip
    ratio: float
    name: str = "fe"

    @property
    def rigid(self) -> bool:  # type: ignore[override]
        return self.base.rigid

    def force(self, indentation: float) -> float:
        return self.base.force(indentation)

    def indentation(self, force: float) -> float:
        return self.base.indentation(force)

    def stiffness(self, indentation: float, h: float = 1e-7) -> float:
        return self.base.stiffness(indentation, h)

    def envelopment(self, indentation: float) -> float:
        return 0.0


def _limit_state(sheet: SheetProperties, tip: Fingertip, stroke: float, mu: float) -> dict[str, float]:
    rf = resistible_force(sheet, tip, stroke, mu=mu)
    st = rf.state
    p = tip.pressure(st.indentation) if isinstance(tip, FluidSheetFingertip) else None
    return {
        "resistible_force_n": rf.force,
        "normal_force_n": st.normal_force,
        "ratio": 0.5 * rf.force / st.normal_force,
        "indentation_mm": st.indentation * 1e3,
        "end_angle_deg": math.degrees(abs(st.end_angle)),
        "tilt_deg": math.degrees(st.tilt),
        "pressure_kpa": None if p is None else p / 1e3,
    }


def run_case(
    tip_name: str,
    stroke: float,
    *,
    sheet: SheetProperties = TABLE_SHEET,
    mu: float = TABLE_MU,
    h_contact: float = 0.04,
    drag: float = 5e-3,
    **fe_kw: Any,
) -> dict[str, Any]:
    """One FE case: the planner's limit state at ``stroke`` [m] for ``tip_name``, then the FE contact at its
    indentation, end angle (and bag pressure) dragged to sliding; ``fe_kw`` go to
    :func:`~graspopt.validation.fe.sheet_contact.simulate_contact` (numerics studies; recorded in the row's
    ``fe_options``). Returns the table row (module docstring)."""
    from graspopt.validation.fe.sheet_contact import FE_KERNEL_VERSION, ContactCase, simulate_contact

    tip = _planner_tip(tip_name, sheet)
    # the FE's input state: the elastica at the plain grasp-axis cone's limit (V/N = μ), independent of the
    # planner's contact model under test (its normal law, calibrated on the paper's Fig. 6, sets d and θ)
    lim = _limit_state(sheet, FEContactLimit(tip, mu), stroke, mu)
    if isinstance(tip, FluidSheetFingertip):
        lim["pressure_kpa"] = tip.pressure(lim["indentation_mm"] * 1e-3) / 1e3
    fe_tip = CASE_TIPS[tip_name]
    # the rigid tip has no indentation: press the ABS disc by 10 µm (its limit ratio does not depend on it)
    depth = max(lim["indentation_mm"], 0.01) * 1e-3
    pressure = lim["pressure_kpa"] * 1e3 if lim["pressure_kpa"] is not None else 3e3
    case = ContactCase(
        fe_tip,
        depth,
        math.radians(lim["end_angle_deg"]),
        pressure=pressure,
        mu=mu,
        thickness=sheet.thickness,
        drag=drag,
        steps=50,
    )
    t0, c0 = time.perf_counter(), time.process_time()
    curve = simulate_contact(case, h_contact=h_contact, **fe_kw)
    at = curve.at_limit()
    return {
        "tip": tip_name,
        "fe_tip": fe_tip,
        "stroke_mm": stroke * 1e3,
        "depth_mm": depth * 1e3,
        "end_angle_deg": lim["end_angle_deg"],
        "pressure_kpa": pressure / 1e3 if fe_tip == "fluid" else None,
        "mu": mu,
        "fe_ratio": at["ratio"],
        "fe_tilt_deg": math.degrees(at["tilt"]),
        "fe_tilt0_deg": math.degrees(curve.tilt0),
        "fe_migration_mm": at["migration"] * 1e3,
        "fe_slip_mm": at["slip"],
        "fe_sliding": curve.sliding,
        "fe_normal_n_per_m": at["normal_per_m"],
        "fe_push_force_n_per_m": curve.normal_force[-1],
        "planner_at_limit": lim,
        "h_contact_mm": h_contact,
        "dofs": curve.dofs,
        "newton_iterations": curve.newton,
        "cpu_s": time.process_time() - c0,
        "wall_s": time.perf_counter() - t0,
        "kernel": FE_KERNEL_VERSION,
        "fe_options": {k: list(v) if isinstance(v, tuple) else v for k, v in fe_kw.items()},
        "curve": {
            "drag_mm": [x * 1e3 for x in curve.drag],
            "ratio": [float(r) for r in curve.ratio()],
            "tilt_deg": [math.degrees(x) for x in curve.tilt],
            "slip_mm": [x * 1e3 for x in curve.slip],
            "jmin": list(curve.jmin),
            "penetration_um": [x * 1e6 for x in curve.penetration],
            "damping_n_per_m": list(curve.damping_force),
            "face_share": list(curve.face_share),
            "stretch_min": list(curve.stretch_min),
            "slip_share": list(curve.slip_share),
        },
        "fe_stall": curve.stall or None,
        "fe_inverted_at_mm": None if curve.inverted_at is None else curve.inverted_at * 1e3,
    }


def run_cases(tips=tuple(CASE_TIPS), strokes=CASE_STROKES, **kw) -> list[dict[str, Any]]:
    """Every (tip, stroke) FE case (minutes each)."""
    return [run_case(t, s, **kw) for t in tips for s in strokes]


def write_table(rows: list[dict[str, Any]], path: Path = TABLE) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"sheet": "PET 100 x 70 x 0.41 mm, E 3 GPa", "mu": TABLE_MU, "cases": rows}, indent=1))


def fit_envelopment(rows: list[dict[str, Any]], stroke: float = FIT_STROKE) -> dict[str, float]:
    """The envelopment constant c [rad] of γ = c √(d / r) per planner tip kind (``elastic``, ``fluid``) from the
    FE rows at ``stroke``: γ = atan(V/N at sliding) − atan μ at the row's indentation d (the planner's tip radius r,
    the FE's). The planner's :data:`~graspopt.mechanics.sheet.tips.ENVELOPMENT_C` holds these numbers."""
    out = {}
    for row in rows:
        if not math.isclose(row["stroke_mm"], stroke * 1e3) or row["tip"] == "rigid" or not row["fe_sliding"]:
            continue  # (a run that stalled before sliding measures no limit)
        gamma = math.atan(row["fe_ratio"]) - math.atan(row["mu"])
        radius = _planner_tip(row["tip"], TABLE_SHEET).surface_radius
        out["fluid" if row["tip"].startswith("fluid") else row["tip"]] = gamma / math.sqrt(
            row["depth_mm"] * 1e-3 / radius
        )
    return out


def _engine(row: dict[str, Any], sheet: SheetProperties, mu: float) -> tuple[float, float]:
    """(model_value, engine_value) [N] for a table row with today's model."""
    tip = _planner_tip(row["tip"], sheet)
    stroke = row["stroke_mm"] * 1e-3
    model = resistible_force(sheet, tip, stroke, mu=mu).force
    engine = resistible_force(sheet, FEContactLimit(tip, row["fe_ratio"]), stroke, mu=row["fe_ratio"]).force
    return model, engine


def _model_tilt(row: dict[str, Any]) -> float:
    """The planner's contact tilt β [rad] at its own limit state for a table row (−γ, envelopment)."""
    tip = _planner_tip(row["tip"], TABLE_SHEET)
    return resistible_force(TABLE_SHEET, tip, row["stroke_mm"] * 1e-3, mu=row["mu"]).state.tilt


def shipped_cases(path: Path = TABLE) -> list[dict[str, Any]]:
    """The shipped FE cases with ``name``, ``model_value`` and ``engine_value`` [N] recomputed with today's model
    (the planner's resistible force; the elastica at the FE's contact limit) and ``rel_diff``."""
    data = json.loads(Path(path).read_text())
    out = []
    have = {(r["tip"], r["stroke_mm"]) for r in data["cases"]}
    for tip in CASE_TIPS:
        for s in CASE_STROKES:
            if (tip, s * 1e3) not in have:  # a case the table lacks: reported, never passed
                model = resistible_force(TABLE_SHEET, _planner_tip(tip, TABLE_SHEET), s, mu=data["mu"]).force
                out.append(
                    {
                        "name": f"{tip} {s * 1e3:g} mm",
                        "tip": tip,
                        "stroke_mm": s * 1e3,
                        "quantity": "resistible force",
                        "unit": "N",
                        "model_value": model,
                        "engine_value": None,
                        "rel_diff": None,
                        "ok": False,
                        "role": "fit" if math.isclose(s, FIT_STROKE) and tip != "rigid" else "held out",
                        "note": "no FE result in the shipped table (the run stalled before a record)",
                    }
                )
    for row in data["cases"]:
        role = (
            "check"
            if row["tip"] == "rigid"
            else ("fit" if math.isclose(row["stroke_mm"], FIT_STROKE * 1e3) else "held out")
        )
        if not row["fe_sliding"]:  # the run stalled in its stick phase: a lower bound on the limit, never passed
            model = resistible_force(
                TABLE_SHEET, _planner_tip(row["tip"], TABLE_SHEET), row["stroke_mm"] * 1e-3, mu=data["mu"]
            ).force
            out.append(
                {
                    "name": f"{row['tip']} {row['stroke_mm']:g} mm",
                    "tip": row["tip"],
                    "stroke_mm": row["stroke_mm"],
                    "quantity": "resistible force",
                    "unit": "N",
                    "model_value": model,
                    "engine_value": None,
                    "rel_diff": None,
                    "ok": False,
                    "role": role,
                    "fe_ratio": row["fe_ratio"],
                    "fe_tilt_deg": row["fe_tilt_deg"],
                    "fe_migration_mm": row["fe_migration_mm"],
                    # the elastica at the stalled run's V/N: the FE's resistible force is at least this
                    "engine_lower_bound": _engine(row, TABLE_SHEET, data["mu"])[1],
                    "note": f"the FE stalled in the stick phase at V/N {row['fe_ratio']:.3f} (contact normal "
                    f"{row['fe_tilt_deg']:+.1f} deg, still sticking): its sliding limit is above that, unmeasured",
                }
            )
            continue
        model, engine = _engine(row, TABLE_SHEET, data["mu"])
        out.append(
            {
                "name": f"{row['tip']} {row['stroke_mm']:g} mm",
                "tip": row["tip"],
                "stroke_mm": row["stroke_mm"],
                "quantity": "resistible force",
                "unit": "N",
                "model_value": model,
                "engine_value": engine,
                "rel_diff": (model - engine) / engine,
                "ok": abs(model - engine) <= TOLERANCE * engine,
                "role": role,
                "fe_ratio": row["fe_ratio"],
                "fe_tilt_deg": row["fe_tilt_deg"],
                "model_tilt_deg": math.degrees(_model_tilt(row)),
                "fe_migration_mm": row["fe_migration_mm"],
                "depth_mm": row["depth_mm"],
                "end_angle_deg": row["end_angle_deg"],
            }
        )
    order = {(t, s * 1e3): i for i, (t, s) in enumerate((t, s) for t in CASE_TIPS for s in CASE_STROKES)}
    return sorted(out, key=lambda c: order.get((c["tip"], c["stroke_mm"]), len(order)))


def validate_sheet_fe(problem: Any) -> dict[str, Any]:
    """``graspopt validate FILE --engine fe`` for a sheet-grasp problem: the shipped FE cases when the problem's
    sheet and friction are the table's (the paper's PET sheet), else every case run now (minutes each)."""
    o, t = problem.object, problem.task
    sheet = SheetProperties(o.length, o.width, o.thickness, o.youngs)
    same = sheet == TABLE_SHEET and math.isclose(t.friction, TABLE_MU)
    if same:
        cases = shipped_cases()
        source = f"shipped FE table ({TABLE.name})"
    else:
        log.warning("the problem's sheet or friction differ from the shipped FE table: running the FE cases")
        rows = run_cases(sheet=sheet, mu=t.friction)
        cases = []
        for r in rows:
            model, engine = _engine(r, sheet, t.friction)
            cases.append(
                {
                    "name": f"{r['tip']} {r['stroke_mm']:g} mm",
                    "model_value": model,
                    "engine_value": engine,
                    "rel_diff": (model - engine) / engine,
                    "ok": abs(model - engine) <= TOLERANCE * engine,
                    "fe_ratio": r["fe_ratio"],
                    "fe_tilt_deg": r["fe_tilt_deg"],
                    "fe_migration_mm": r["fe_migration_mm"],
                }
            )
        source = "FE run now"
    return {
        "engine": "fe",
        "problem": problem.name,
        "ok": all(c["ok"] for c in cases),
        "tolerance": TOLERANCE,
        "source": source,
        "cases": cases,
    }
