"""``graspopt validate FILE --engine fe``: the finite-element checks (its own module beside validate's MuJoCo part).

A ``sheet-grasp`` problem: the tip–edge contact of the bent sheet (:mod:`graspopt.validation.fe.sheet`), the
resistible force of the rigid, elastic and fluid 3 kPa tips at 5, 15 and 25 mm, model against FE within 10 %.

A ``fragile-grasp`` problem: the lumped fingertip/object law against the shipped FE table of the fluid fingertip
pressing neo-Hookean blocks (:func:`graspopt.validation.fe.compare.fe_validation`): the pressure at given strokes
and the CP per (modulus, size) case, ``ok`` when at least 12 cases agree within 10 % in every row. Runs no FE
(``make slow`` reruns the FE cases).
"""

from __future__ import annotations

from graspopt.commands._common import emit


def run_fe(args, problem) -> int:
    from graspopt.errors import InvalidInput

    if problem.task.kind == "fragile-grasp":
        return _run_fragile(args, problem)
    if problem.task.kind != "sheet-grasp":
        raise InvalidInput(
            f"{args.file}: --engine fe checks sheet-grasp and fragile-grasp problems (task.kind = "
            f"{problem.task.kind!r}); use --engine mujoco for the STU hand",
            key="engine",
            value="fe",
        )
    from graspopt.validation.fe.sheet import validate_sheet_fe

    data = validate_sheet_fe(problem)
    lines = [
        "engine: fe (plane-strain NGSolve edge contact + the elastica)",
        f"problem: {data['problem']}",
        f"ok: {data['ok']}  (every case: model within {data['tolerance'] * 100:g} % of the FE; {data['source']})",
    ]
    for c in data["cases"]:
        if c["engine_value"] is None:
            lines.append(f"  {c['name']:>18}: resistible force model {c['model_value']:.4g} N, FE - ({c['note']})")
            continue
        lines.append(
            f"  {c['name']:>18}: resistible force model {c['model_value']:.4g} N, FE {c['engine_value']:.4g} N "
            f"({c['rel_diff'] * 100:+.1f} %); FE contact V/N {c['fe_ratio']:.3f}, tilt {c['fe_tilt_deg']:+.2f} deg, "
            f"contact shift {c['fe_migration_mm']:+.3f} mm"
        )
    emit(args, data, "\n".join(lines))
    return 0 if data["ok"] else 1


def _run_fragile(args, problem) -> int:
    from graspopt.validation.fe.compare import fe_validation

    data = fe_validation()
    data = {"engine": data["engine"], "problem": getattr(problem, "name", str(args.file)), **data}
    lines = [
        "engine: fe (axisymmetric NGSolve fingertip: neo-Hookean membrane on incompressible oil, neo-Hookean block, "
        "Coulomb friction; shipped table)",
        f"problem: {data['problem']}",
        f"ok: {data['ok']}  ({data['cases_ok']} of {len(data['by_case'])} cases within {data['tolerance'] * 100:g} % "
        f"in every row, {data['required_cases']} required; {data['held_out_ok']} of them held out from the fit)",
    ]
    for b in data["by_case"]:
        w = b["worst_row"]
        rel = "-" if w["rel_diff"] is None else f"{w['rel_diff'] * 100:+.1f} %"
        lines.append(
            f"  {b['name']:>12} ({'fitted' if b['fitted'] else 'held out'}): {'ok' if b['ok'] else 'NOT ok'}, "
            f"worst {w['name']} {rel}"
        )
    emit(args, data, "\n".join(lines))
    return 0 if data["ok"] else 1
