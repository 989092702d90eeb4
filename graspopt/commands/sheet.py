"""``graspopt sheet``: the bent-sheet formulas at one end-shortening (bent-sheet paper, eqs. (1), (6), (9)), and
``graspopt sheet resistible``: the resistible force of a pinched sheet with one kind of fingertip (Fig. 15).

Examples::

    graspopt sheet --length-mm 100 --width-mm 70 --thickness-mm 0.41 --youngs-gpa 3 --delta-mm 5 --json
    graspopt sheet resistible --tip fluid --p0-kpa 3 --stroke-mm 20 --json
"""

from __future__ import annotations

import math

from graspopt.commands._common import add_json, as_problem_keys, emit, flag_keys

_SHEET_FLAGS = (
    ("--length-mm", "l0: sheet length along the grasp axis [mm]", 100.0),
    ("--width-mm", "sheet width across the grasp axis [mm]", 70.0),
    ("--thickness-mm", "sheet thickness [mm]", 0.41),
    ("--youngs-gpa", "Young's modulus [GPa]", 3.0),
)


def register(sub) -> None:
    p = sub.add_parser(
        "sheet",
        help="buckling load, eq. (6) deflection, eq. (9) and exact-elastica force ratios of a pinched sheet; "
        "'sheet resistible': the resistible force with a rigid, elastic or fluid fingertip",
        description="Pinned-pinned sheet of length l0 (along the grasp axis), width w, thickness t, Young's "
        "modulus E, end-shortening delta: f_cr (eq. 1), A from eq. (6), f_gr/(f_cr - f_dis) from eq. (9), "
        "and P/P_cr and A of the exact elastica at the same delta. All five flags are required.",
    )
    for flag, text, _ in _SHEET_FLAGS:
        p.add_argument(flag, type=float, help=text)
    p.add_argument("--delta-mm", type=float, help="end-shortening delta = l0 - l [mm]")
    add_json(p)
    p.set_defaults(func=run)
    sp = p.add_subparsers(dest="sheet_command", metavar="{resistible}")
    r = sp.add_parser(
        "resistible",
        help="resistible force of the pinched sheet at a stroke (bent-sheet paper, Fig. 15)",
        description="Two fingertips of one kind pinch the sheet's edges with a total stroke delta_dsp from first "
        "contact; the resistible force is the largest central load before an end contact leaves its friction "
        "cone, tilted against the load by the tip's envelopment of the edge (graspopt.mechanics.sheet.tips). 'valid' says whether "
        "the state lies in the edge-contact model's regime: stroke 5-25 % of l0 (the paper's 5-25 mm), end "
        "rotation <= 60 deg, bending strain <= --strain-allow. Sheet flags default to the paper's PET sheet.",
    )
    r.add_argument("--tip", required=True, choices=["rigid", "elastic", "fluid"], help="fingertip kind")
    r.add_argument("--p0-kpa", type=float, default=None, help="initial fluid pressure of a fluid tip [kPa] (3)")
    r.add_argument("--stroke-mm", type=float, required=True, help="fingertip approach from first contact [mm]")
    r.add_argument("--friction", type=float, default=0.5, help="tip-sheet friction coefficient mu (0.5)")
    r.add_argument("--strain-allow", type=float, default=0.01, help="largest bending strain without a crease (0.01)")
    for flag, text, default in _SHEET_FLAGS:
        r.add_argument(flag, type=float, default=default, help=f"{text} ({default:g})")
    add_json(r)
    r.set_defaults(func=run_resistible)


def _sheet_from(args):
    from graspopt.errors import InvalidInput
    from graspopt.mechanics.sheet.strip import SheetProperties

    for flag, _text, _ in _SHEET_FLAGS:
        v = getattr(args, flag[2:].replace("-", "_"))
        if v is None:
            raise InvalidInput(f"{flag}: missing; expected a finite number > 0", key=flag)
    as_problem_keys(  # the ranges and the thin-sheet check of [object] kind = "sheet" in problem files
        "object", "sheet", flag_keys(args, ("length_mm", "width_mm", "thickness_mm", "youngs_gpa"))
    )
    return SheetProperties(args.length_mm * 1e-3, args.width_mm * 1e-3, args.thickness_mm * 1e-3, args.youngs_gpa * 1e9)


def run(args) -> int:
    from graspopt.errors import InvalidInput
    from graspopt.mechanics.sheet.strip import deflection_eq6, elastica_from_shortening, force_ratio_eq9

    sheet = _sheet_from(args)
    if args.delta_mm is None:
        raise InvalidInput("--delta-mm: missing; expected an end-shortening in mm (or use 'sheet resistible')")
    l0 = sheet.length
    d = args.delta_mm * 1e-3
    if not (math.isfinite(d) and 0 <= d < l0):
        raise InvalidInput(
            f"--delta-mm {args.delta_mm:g}: expected an end-shortening in [0, length) = [0, {args.length_mm:g}) mm",
            key="--delta-mm",
            value=args.delta_mm,
        )
    el = elastica_from_shortening(d / l0)
    data = {
        "f_cr_n": sheet.f_cr,
        "deflection_mm": deflection_eq6(d, l0) * 1e3,
        "force_ratio_eq9": force_ratio_eq9(d, l0),
        "force_ratio_exact": el.load_ratio,
        "deflection_exact_mm": el.deflection_ratio * l0 * 1e3,
        "elastica_m": el.m,
        "end_angle_deg": math.degrees(el.end_angle),
        "bending_strain_exact": sheet.thickness * el.curvature_l0 / l0 / 2,
    }
    emit(args, data)
    return 0


def run_resistible(args) -> int:
    from graspopt.errors import InvalidInput
    from graspopt.mechanics.sheet.grasp import fingertip_named, resistible_force
    from graspopt.mechanics.sheet.strip import SHORTENING_MAX

    sheet = _sheet_from(args)
    if args.p0_kpa is not None and args.tip != "fluid":
        raise InvalidInput(f"--p0-kpa {args.p0_kpa:g}: applies to --tip fluid only (got --tip {args.tip})")
    p0 = 3.0 if args.p0_kpa is None else args.p0_kpa
    if not (math.isfinite(p0) and 0 <= p0 <= 200):
        raise InvalidInput(f"--p0-kpa {p0:g}: expected an initial fluid pressure in [0, 200] kPa", key="--p0-kpa")
    hi = SHORTENING_MAX * args.length_mm
    if not (math.isfinite(args.stroke_mm) and 0 < args.stroke_mm < hi):
        raise InvalidInput(
            f"--stroke-mm {args.stroke_mm:g}: expected a stroke in (0, {hi:g}) mm (valid regime: "
            f"{0.05 * args.length_mm:g}-{0.25 * args.length_mm:g} mm)",
            key="--stroke-mm",
        )
    # the ranges of [task] kind = "sheet-grasp" in problem files
    as_problem_keys("task", "sheet-grasp", flag_keys(args, ("friction", "strain_allow")))
    tip = fingertip_named(args.tip, sheet.thickness, p0=p0 * 1e3)
    r = resistible_force(sheet, tip, args.stroke_mm * 1e-3, mu=args.friction)
    regime = r.regime(args.strain_allow)
    data = {
        "tip": args.tip,
        "p0_kpa": p0 if args.tip == "fluid" else None,
        "stroke_mm": args.stroke_mm,
        "initial_grasp_force_n": r.initial_grasp_force,
        "resistible_force_n": r.force,
        "critical_grasp_force_n": r.critical_grasp_force,
        "end_angle_deg": math.degrees(r.end_angle),
        "contact_tilt_deg": math.degrees(r.state.tilt),
        "bending_strain": r.strain,
        "valid": regime.valid,
        "outside": list(regime.violated()),
    }
    emit(args, data)
    return 0
