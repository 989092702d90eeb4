"""The STU study's best design, planned and checked in MuJoCo (``best_validation`` of the summary).

A study's answer is a design; this module asks whether the planner, on that hand, certifies a grasp of each
study object and whether an independent engine holds it there. Per study object (a surface with its ``mu``)
and per size of the study's cases (BOHE at R_max^BOHE, BOHE at R_min^BOHE, SOHE at R^SOHE, the radii of
:mod:`graspopt.design.stu.geometry` with the offsets :class:`~graspopt.design.stu.statics.StaticsHolding`
uses), a problem is built (:func:`design_problem`):

- ``[gripper]``: the ``stu-hand`` of the design's parameters, the pump limit ``max(80 kPa, the study's vacuum)``,
  the study's ``normal_force_max_n``;
- ``[object]``: a cylinder of that radius, 100 mm long, ``friction = mu``, weightless as the paper's load-test files
  (:data:`TEST_MASS_G` = 0 and ``gravity = false``: the study's holding force has none; the MuJoCo scene gives a
  weightless object its inertia, :data:`graspopt.validation.mujoco.stu_scene.WEIGHTLESS_MASS_KG`);
- ``[task]``: ``half-enveloping``, the ``paper`` load set (F1 and F2), the study's vacuum fixed, a token
  required force (:data:`TOKEN_REQUIRED_N` at safety factor 1, as the paper's load-test problems' 0.5 N but
  below the 0.13-0.27 N the planner certifies at R_max for the shipped studies' best designs: the check measures
  the limit, it does not demand one; the certificate is reported next to the study's ``hold_min_n``),
  the ring cup model where the object is at least as wide as a cup and the point model where it is not (as the
  study's statics).

R_max^BOHE of eq. (2) is for the finger lines; the skin puts the cup lips ``skin_offset`` (2 mm) inside them,
so the largest BOHE object the tip cup reaches is :func:`graspopt.kinematics.wrap.bohe_skin_r_max` (174.76 mm
for Table 2 against eq. (2)'s 176.76 mm): the R_max check is planned there (times ``1 - 1e-6``).

Each problem is planned (:func:`graspopt.plan`) and validated by :func:`graspopt.validation.validate`, the
check ``graspopt validate`` runs, from the open hand (the default ``start``) at its default ramp rate and slip
distance. ``validate_best = "binding"`` (the shipped ``stu_geometry.toml``'s; the key's default is ``"none"``: a
check costs about a minute of CPU time per object) checks per object the size whose holding force is the least of
the design's three (the one that binds the study's requirement); ``"all"`` checks all three.

The checks run in :data:`WORKERS` processes (the machine's 2 cores; each check is one MuJoCo simulation of
about a minute of CPU time at the default 0.3 N/s ramp, ``graspopt validate``'s). A study summarised before
all its points are computed (``--limit``) is not validated (``best_validation`` says so): its best is not the
study's answer yet.

The report (:func:`validate_best`): ``engine``, ``ok`` (every check planned and passed ``graspopt validate``'s
two tests), ``meets_hold_min`` (every plan's certificate at least the study's ``hold_min_n``: the study's claim on
the planner's model), ``design`` (which
design: the optimised one where its solve was verified, else the best grid point), ``params``, ``seconds``
and per object and size the plan's certificate and the two ratios of ``graspopt validate`` (MuJoCo's first
slip over the certificate, the 1 mm slide over the plan's force), or the reason a check could not run (the
plan refused, the engine is not installed).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping
from typing import Any

from graspopt.errors import GraspOptError

__all__ = ["design_problem", "validate_best", "summary_validation", "CASES", "TEST_MASS_G"]

log = logging.getLogger(__name__)

#: the study's three cases: name, mode, the radius key of the study's outputs [mm], its holding output, radius factor
CASES = (
    ("bohe_rmax", "bohe", "r_max_bohe_mm", "hold_bohe_max_n", 1 - 1e-6),
    ("bohe_rmin", "bohe", "r_min_bohe_mm", "hold_bohe_min_n", 1 + 1e-6),
    ("sohe", "sohe", "r_sohe_mm", "hold_sohe_n", 1 + 1e-4),
)
#: [g] the object's mass: weightless, as the paper's load-test files (the engine's scene sets its inertia)
TEST_MASS_G = 0.0
#: processes the checks run in (at most one per check)
WORKERS = 2
#: [N] the plans' required force (a token: the validation compares MuJoCo with the plan's own certificate)
TOKEN_REQUIRED_N = 0.05
#: [mm] the test cylinder's length (the paper's load tests' 100 mm)
TEST_LENGTH_MM = 100.0
_GRIPPER_KEYS = (
    "s_mm",
    "theta_rad",
    "length_mm",
    "l_end_mm",
    "root_bend_length_mm",
    "cup_sets",
    "cup_radius_mm",
    "cup_pitch_mm",
)


def design_problem(
    params: Mapping[str, float], settings: Any, obj: Any, radius_mm: float, required_n: float, name: str
) -> Any:
    """The :class:`~graspopt.io.problem.Problem` of design ``params`` (file units) holding a cylinder of
    ``radius_mm`` with the study object ``obj``'s friction (module docstring)."""
    from graspopt.io.problem import parse_problem

    vac_kpa = settings.vacuum / 1e3
    gripper = {"kind": "stu-hand", **{k: float(params[k]) for k in _GRIPPER_KEYS}}
    gripper["cup_sets"] = int(params["cup_sets"])
    gripper["vacuum_max_kpa"] = max(80.0, vac_kpa)
    gripper["normal_force_max_n"] = settings.fn_max
    ring = radius_mm >= float(params["cup_radius_mm"])
    data = {
        "name": name,
        "description": "a study's best design on one of its objects (graspopt.design.stu.validate_best)",
        "gripper": gripper,
        "object": {
            "kind": "cylinder",
            "radius_mm": float(radius_mm),
            "mass_g": TEST_MASS_G,
            "friction": float(obj.mu),
            "length_mm": TEST_LENGTH_MM,
        },
        "task": {
            "kind": "half-enveloping",
            "required_force_n": float(required_n),
            "load_set": "paper",
            "safety_factor": 1.0,
            "vacuum_kpa": vac_kpa,
            "gravity": False,
            "cup_model": "ring" if ring else "point",
        },
    }
    return parse_problem(data, name=name)


def _pick(summary: Mapping[str, Any]) -> tuple[str, dict[str, float], dict[str, float]] | None:
    opt = summary.get("optimised") or {}
    if opt.get("status") == "ok" and opt.get("params"):
        return "optimised", dict(opt["params"]), dict(opt["outputs"])
    best = summary.get("best")
    if best:
        return "best grid", dict(best["params"]), dict(best["outputs"])
    return None


def _check(problem: Any, validate_kw: Mapping[str, Any]) -> dict[str, Any]:
    """Plan and validate one problem; a refused plan or an engine error is a result, not an exception."""
    import graspopt
    from graspopt.validation import validate

    t0 = time.perf_counter()
    try:
        plan = graspopt.plan(problem)
    except GraspOptError as e:
        return {"planned": False, "ok": False, "reason": f"plan: {type(e).__name__}: {e}", "seconds": 0.0}
    row: dict[str, Any] = {
        "planned": True,
        "mode": plan.values.get("mode"),
        "certificate_n": plan.values.get("resistible_force_n"),
    }
    try:
        res = validate(problem, plan, **validate_kw)
    except GraspOptError as e:
        row.update(ok=False, reason=f"validate: {type(e).__name__}: {e}", seconds=time.perf_counter() - t0)
        return row
    d = res.to_dict()
    row["ok"] = bool(res.ok)
    row["directions"] = {
        x["name"]: {
            "first_slip_over_certificate": x["first_slip_ratio"],
            "slide_1mm_over_plan": x["ratio"],
            "status": x["status"],
        }
        for x in d["directions"]
    }
    fs = [x["first_slip_ratio"] for x in d["directions"]]
    sl = [x["ratio"] for x in d["directions"]]
    row["first_slip_over_certificate"] = None if any(v is None for v in fs) else min(fs)
    row["slide_1mm_over_plan"] = None if any(v is None for v in sl) else min(sl)
    row["cups_sealed"] = d["formation"]["cups_sealed"]
    row["cups_planned"] = d["formation"]["cups_planned"]
    row["seconds"] = time.perf_counter() - t0
    return row


def _radius(params: Mapping[str, float], outputs: Mapping[str, float], case: str, rkey: str, factor: float) -> float:
    """[mm] the check's cylinder radius: the study's size, R_max where the skin brings the tip cup onto it."""
    if case != "bohe_rmax":
        return float(outputs[rkey]) * factor
    from graspopt.design.stu.params import si_params
    from graspopt.io.specs.grippers import STUHandSpec
    from graspopt.kinematics.wrap import bohe_skin_r_max

    si = si_params(params)
    spec = STUHandSpec(**{k: (int(v) if k == "cup_sets" else float(v)) for k, v in si.items()})
    return bohe_skin_r_max(spec) * 1e3 * factor


def _run_checks(probs: list[Any], validate_kw: Mapping[str, Any], workers: int) -> list[dict[str, Any]]:
    """:func:`_check` of each problem, in ``workers`` processes where there is more than one check."""
    n = min(int(workers), len(probs))
    if n <= 1:
        return [_check(p, validate_kw) for p in probs]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(n, mp_context=mp.get_context("spawn")) as ex:
        return list(ex.map(_check, probs, [dict(validate_kw)] * len(probs)))


def summary_validation(ev: Any, summary: Mapping[str, Any], study: Any, table: Any) -> dict[str, Any] | None:
    """The STU evaluator's hook: ``best_validation`` of a summary (``validate_best`` of the settings), or why none."""
    from graspopt.design.grid import n_points

    st: Any = ev.settings
    total = int(n_points(study))
    if len(table) < total:
        return {"ok": None, "reason": f"the study is incomplete ({len(table)} of {total} points): not validated"}
    try:
        return validate_best(st, ev.objects, summary, sizes=st.validate_best)
    except Exception as e:  # the validation must not lose the study's results
        log.warning("best validation failed: %s", e)
        return {"ok": False, "reason": f"{type(e).__name__}: {e}"}


def validate_best(
    settings: Any,
    objects: Any,
    summary: Mapping[str, Any],
    *,
    sizes: str = "binding",
    workers: int = WORKERS,
    **validate_kw: Any,
) -> dict[str, Any] | None:
    """``best_validation`` of a study summary (module docstring); None where the study has no best design."""
    picked = _pick(summary)
    if picked is None:
        return None
    which, params, outputs = picked
    hold_min = summary.get("hold_min_n")
    if sizes == "all":
        cases = list(CASES)
    else:  # the size that binds the design's holding force
        holds = [outputs.get(c[3], math.nan) for c in CASES]
        k = min(range(len(CASES)), key=lambda i: holds[i] if math.isfinite(holds[i]) else math.inf)
        cases = [CASES[k]]
    t0 = time.perf_counter()
    engine = validate_kw.get("engine", "mujoco")
    per_object, probs = [], []
    for obj in objects:
        for case, _mode, rkey, hkey, factor in cases:
            radius = _radius(params, outputs, case, rkey, factor)
            name = f"best design ({which}) {case} {obj.name}"
            probs.append(design_problem(params, settings, obj, radius, TOKEN_REQUIRED_N, name))
            row = {"object": obj.name, "mu": float(obj.mu), "case": case, "radius_mm": radius}
            row["study_holding_n"] = outputs.get(hkey)
            per_object.append(row)
    for row, res in zip(per_object, _run_checks(probs, validate_kw, workers), strict=True):
        row.update(res)
        cert = row.get("certificate_n")
        row["certificate_over_hold_min"] = cert / hold_min if cert is not None and hold_min else None
        row["meets_hold_min"] = cert is not None and hold_min is not None and cert >= hold_min
        log.info("best validation %s %s: ok %s", row["object"], row["case"], row["ok"])
    return {
        "engine": engine,
        "ok": bool(per_object) and all(r["ok"] for r in per_object),
        # the study's claim on the planner's own model: every certificate at least the holding requirement
        "meets_hold_min": bool(per_object) and all(r["meets_hold_min"] for r in per_object),
        "design": which,
        "params": params,
        "hold_min_n": hold_min,
        "sizes": sizes,
        "start": validate_kw.get("start", "open"),
        "seconds": time.perf_counter() - t0,
        "per_object": per_object,
    }
