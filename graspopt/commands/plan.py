"""``graspopt plan FILE``: dispatch to the planner registered for the problem's gripper and task.

Plain output is a short summary for a person (at most 30 lines, every number with its meaning and unit); ``--json``
prints everything the plan holds (``Plan.to_dict()``).
"""

from __future__ import annotations

from typing import Any

from graspopt.commands._common import add_json, emit

MAX_LINES = 30


def register(sub) -> None:
    p = sub.add_parser("plan", help="plan a grasp for a problem file (a summary; --json for everything)")
    p.add_argument("file", help="problem file (TOML), see problems/README.md")
    add_json(p)
    p.set_defaults(func=run)


def _g(v: Any, unit: str = "", digits: int = 3) -> str:
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}g}{(' ' + unit) if unit else ''}"
    return f"{v}{(' ' + unit) if unit else ''}"


def _stu(d: dict[str, Any]) -> list[str]:
    mode = {
        "bohe": "BOHE (big-object half-enveloping: the fingers wrap the object, suction keeps it in)",
        "sohe": "SOHE (small-object half-enveloping: the fingertips pinch it at their last cups)",
    }
    lines = [
        f"mode: {mode.get(d.get('mode'), d.get('mode'))}; object radius {_g(d.get('radius_mm'), 'mm')}",
        f"vacuum: {_g(d.get('vacuum_kpa'), 'kPa')} below ambient (the least that resists every required force)",
        f"spool: wire shortened by {_g(d.get('tendon_stroke_mm'), 'mm')}, wire tension in the hold "
        f"{_g(d.get('tendon_tension_n'), 'N')}",
        f"required: {_g(d.get('required_force_n'), 'N')} in every direction x safety factor "
        f"{_g(d.get('safety_factor'))}",
    ]
    first = d.get("resistible_force_by_direction_n") or {}
    slide = d.get("slip_force_by_direction_n") or {}
    names = {"F1": "pull along the ejection direction", "F2": "lateral, out of the finger plane"}
    lines.append("force the grasp resists per direction (first cup slip / 1 mm of slide):")
    for k in first:
        lines.append(f"  {k} ({names.get(k, 'direction ' + k)}): {_g(first[k], 'N')} / {_g(slide.get(k), 'N')}")
    lines.append(f"worst direction: {', '.join(d.get('worst_direction') or [])}")
    f1, f2 = d.get("f1_max_n"), d.get("f2_max_n")
    lines.append(
        f"paper's closed forms (forces only, F_N {_g(d.get('normal_force_n'), 'N')} per cup set): F1 {_g(f1, 'N')}, "
        f"F2 {'has no real value here (friction cannot carry the net push)' if f2 is None else _g(f2, 'N')}"
    )
    return lines


def _sheet(d: dict[str, Any]) -> list[str]:
    lines = [
        f"buckling load f_cr (eq. 1): {_g(d.get('f_cr_n'), 'N')}; stroke (both fingers) {_g(d.get('stroke_mm'), 'mm')}",
        f"grasp force {_g(d.get('grasp_force_n'), 'N')}, sheet centre deflection {_g(d.get('deflection_mm'), 'mm')}, "
        f"{'buckled' if d.get('buckled') else 'not buckled'}",
        f"resistible force f_rst (largest central load before an end contact slips): "
        f"{_g(d.get('resistible_force_n'), 'N')}",
        "stiffness schedule (fluid pressure per phase, tip, resistible force):",
    ]
    for ph in d.get("phases") or []:
        lines.append(
            f"  {ph['name']}: {_g(ph.get('fluid_pressure_kpa'), 'kPa')}, {ph.get('tip', '')}, f_rst "
            f"{_g(ph.get('resistible_force_n'), 'N')}"
        )
    return lines


#: what the plan's ``detector`` stops on, for the plain summary
_CP_TESTS = {
    "slope": "the slope test (the windowed slope of the pressure stops changing: a linear section after a convex one)",
    "cusum": "the CUSUM test (accumulated evidence that the windowed slope of the pressure stopped changing)",
    "pelt": "windowed online PELT (ruptures)",
    "bocpd": "Bayesian online change-point detection",
}


def _fragile(d: dict[str, Any]) -> list[str]:
    det = d.get("detector") or "drmse"
    drmse = f"ΔRMSE (quadratic minus cubic fit error) above {_g(d.get('threshold_kpa'), 'kPa')}"
    margin = d.get("worst_margin_mm")
    return [
        f"approach: {_g(d.get('approach_speed_mm_per_s'), 'mm/s')} from {_g(d.get('start_gap_mm'), 'mm')} away, "
        f"fluid pressure {_g(d.get('fluid_pressure_kpa'), 'kPa')}",
        f"stop at the change point (CP): {_CP_TESTS.get(det, drmse)}",
        f"expected stop over the object class: {_g(d.get('expected_stop_min_mm'), 'mm')} to "
        f"{_g(d.get('expected_stop_max_mm'), 'mm')} past contact",
        f"safety limits: stroke {_g(d.get('stroke_limit_mm'), 'mm')}, pressure {_g(d.get('pressure_limit_kpa'), 'kPa')}",
        (
            f"worst class member stops {_g(margin, 'mm')} before it would fracture"
            if margin is None or margin > 0
            else f"class members at risk: {_g(d.get('at_risk_fraction'))} (95 % bound "
            f"{_g(d.get('at_risk_fraction_upper95'))}), accepted by risk_max; worst margin {_g(margin, 'mm')}"
        ),
        f"hold: weight {_g(d.get('weight_n'), 'N')} x {_g(d.get('hold_safety_factor'))} = "
        f"{_g(d.get('hold_required_n'), 'N')} required, at least {_g(d.get('resistible_force_min_n'), 'N')} resisted",
    ]


def summary(d: dict[str, Any]) -> str:
    """A plan's ``to_dict()`` as at most :data:`MAX_LINES` lines for a person."""
    lines = [f"{d.get('problem')}: {d.get('status')} (planner {d.get('planner')})"]
    body = {"stu": _stu, "sheet": _sheet, "fragile": _fragile}.get(d.get("planner"))
    if body is not None:
        lines += body(d)
    else:
        lines += [f"{k}: {_g(v)}" for k, v in d.items() if isinstance(v, int | float | str | bool)][3:]
    if d.get("binding"):
        lines.append(f"limited by: {', '.join(d['binding'])}")
    lines.append("(everything: --json)")
    if len(lines) > MAX_LINES:
        lines = lines[: MAX_LINES - 1] + ["(more: --json)"]
    return "\n".join(lines)


def run(args) -> int:
    import graspopt

    problem = graspopt.load_problem(args.file)
    plan = graspopt.plan(problem)
    data = plan.to_dict()
    emit(args, data, summary(data))
    if not plan.ok:
        from graspopt.commands._common import stderr

        stderr(f"graspopt plan: {problem.name}: {plan.status}")
        return 1
    return 0
