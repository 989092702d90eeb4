"""``graspopt validate FILE``: check a problem's plan in a physics engine (MuJoCo) along its required directions."""

from __future__ import annotations

from graspopt.commands._common import add_json, emit, stderr


def register(sub) -> None:
    p = sub.add_parser(
        "validate",
        help="check a plan in MuJoCo: the force at which the object slips, per required direction",
        description=(
            "Plan the problem, load the hand's URDF into the engine (by default open: the spool winds to the planned "
            "stroke and cups seal where they reach the object; --start hold: at the planned wrap), ramp a force at "
            "the object's centre of mass along each direction and record where it slips (> --slip-mm against the cups) or is lost. Exit 0 when every direction "
            "holds at 0.9 x its planned force (1 mm of slide) and first slips at >= 0.98 x the plan's certificate "
            "(resistible_force_n), 1 otherwise, 2 for bad input. A run is bounded: a rate whose worst case needs "
            "more than 1200 s of simulated time, and a slip threshold at or below the 0.1 mm first slip, are "
            "refused before the simulation."
        ),
    )
    p.add_argument("file", help="problem file (TOML) with an stu-hand gripper")
    p.add_argument(
        "--engine",
        default="mujoco",
        help="physics engine: mujoco (STU hand), fe (NGSolve: sheet edges on the tips; the fluid fingertip on fragile blocks)",
    )
    p.add_argument(
        "--rate-n-per-s",
        type=float,
        default=0.3,
        help="load ramp rate near slip [N/s] (default 0.3; <= 0.3 keeps results within 3 %%)",
    )
    p.add_argument(
        "--slip-mm",
        type=float,
        default=1.0,
        help="cup-to-object motion that counts as slip [mm] (default 1)",
    )
    p.add_argument("--direction", action="append", help="check only this direction of the set (repeatable)")
    p.add_argument(
        "--start",
        default="open",
        help="open (default): the hand starts open, the spool winds to the planned stroke, cups seal where their "
        "lips reach the object, board and skin collide; hold: start in the plan's wrap with every planned cup touching",
    )
    p.add_argument(
        "--skin",
        default="friction",
        help="friction (default): the board and skin touch the object with its friction; frictionless: as in the "
        "planner's statics (a like-for-like check of the certificate; the default checks it against the hand)",
    )
    add_json(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import graspopt
    from graspopt.errors import InvalidInput
    from graspopt.validation import validate

    if not (0 < args.rate_n_per_s <= 100):
        raise InvalidInput(f"--rate-n-per-s {args.rate_n_per_s:g}: expected in (0, 100] N/s", key="rate_n_per_s")
    if not (0 < args.slip_mm <= 50):
        raise InvalidInput(f"--slip-mm {args.slip_mm:g}: expected in (0, 50] mm", key="slip_mm")
    problem = graspopt.load_problem(args.file)
    if args.engine == "fe":
        from graspopt.commands._validate_fe import run_fe

        return run_fe(args, problem)
    res = validate(
        problem,
        engine=args.engine,
        directions=args.direction,
        start=args.start,
        skin=args.skin,
        rate=args.rate_n_per_s,
        slip_mm=args.slip_mm,
    )
    data = res.to_dict()
    lines = [
        f"engine: {res.engine}",
        f"problem: {res.problem}",
        f"ok: {res.ok}  (every direction: 1 mm slide >= 0.9 x plan, first slip >= 0.98 x certificate)",
        f"start: {res.start}; skin: {res.skin}; cups sealed {data['formation']['cups_sealed']} of {data['formation']['cups_planned']} planned",
    ]
    for d in data["directions"]:
        sim = "-" if d["sim_slip_force_n"] is None else f"{d['sim_slip_force_n']:.4g} N"
        ratio = "-" if d["ratio"] is None else f"{d['ratio']:.3f}"
        mod = "" if d.get("model_slip_force_n") is None else f"; model at the same slip {d['model_slip_force_n']:.4g} N"
        lines.append(
            f"  {d['name']:>4}: planned {d['planned_force_n']:.4g} N, MuJoCo {sim} ({d['status']}), ratio {ratio}{mod}"
        )
        if d.get("resistible_force_n") is not None:
            fs = "-" if d["sim_first_slip_n"] is None else f"{d['sim_first_slip_n']:.4g} N"
            fr = "-" if d["first_slip_ratio"] is None else f"{d['first_slip_ratio']:.3f}"
            crept = d.get("first_slip_creep_mm")
            cr = "" if crept is None else f"; the unloaded grasp's creep alone {crept:.3g} mm by then"
            lines.append(
                f"        first slip: certificate {d['resistible_force_n']:.4g} N, MuJoCo {fs}, ratio {fr}{cr}"
            )
    t = data["settled"]
    lines.append(
        f"settled: wire tension {', '.join(f'{x:.4g}' for x in t.get('tension_n', []))} N "
        f"(plan {t.get('planned_tendon_tension_n') or float('nan'):.4g} N), cups touching {t.get('cups_touching')}/"
        f"{t.get('cups')}, unloaded cup creep {1e3 * (t.get('cup_creep_mm_per_s') or 0.0):.3g} µm/s"
    )
    gaps = t.get("hold_q_cup_distance_mm")
    if gaps:
        lines.append(
            f"plan's hold state in MuJoCo: fingers within {t.get('q_minus_plan_hold_q_max_rad') or 0:.3g} rad of it; "
            f"cup-to-object distance there {min(gaps):.3g} .. {max(gaps):.3g} mm (negative: pressed in)"
        )
    emit(args, data, "\n".join(lines))
    if not res.ok:
        weak = []
        for d in data["directions"]:
            if d["ratio"] is None:
                weak.append(f"{d['name']} {d['status']}")
            elif d["ratio"] < res.hold_factor:
                weak.append(f"{d['name']} at {d['ratio']:.3f} x plan")
            elif d.get("first_slip_ratio") is not None and d["first_slip_ratio"] < res.first_slip_factor:
                crept = d.get("first_slip_creep_mm")
                cr = "" if crept is None else f" (the unloaded grasp's creep alone {crept:.3g} mm by then)"
                weak.append(f"{d['name']} first slip at {d['first_slip_ratio']:.3f} x certificate{cr}")
        stderr(f"graspopt validate: {res.problem}: not ok: {', '.join(weak) or 'see the directions'}")
    return 0 if res.ok else 1
