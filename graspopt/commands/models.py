"""``graspopt models list|show|generate``: the Pinocchio models of the grippers."""

from __future__ import annotations

from pathlib import Path

from graspopt.commands._common import add_json, as_problem_keys, emit, flag_keys, number, write_text

_GENERATE_DEFAULTS = {
    "s_mm": 35.0,
    "theta_rad": 2.093,
    "length_mm": 100.0,
    "l_end_mm": 18.0,
    "segments": 50,
    "cup_sets": 4,
    "cup_pitch_mm": 16.0,
    "cup_radius_mm": 5.0,
    "fingertip_radius_mm": 11.0,
    "initial_gap_mm": 100.0,
    "stroke_max_mm": 40.0,
}
_STU_KEYS = ("s_mm", "theta_rad", "length_mm", "l_end_mm", "segments", "cup_sets", "cup_pitch_mm", "cup_radius_mm")
_STU_ONLY = (
    "--s-mm",
    "--theta-rad",
    "--length-mm",
    "--l-end-mm",
    "--segments",
    "--cup-sets",
    "--cup-pitch-mm",
    "--cup-radius-mm",
)
_FLUID_ONLY = ("--fingertip-radius-mm", "--initial-gap-mm", "--stroke-max-mm")


def register(sub) -> None:
    p = sub.add_parser("models", help="list, show or generate gripper models (URDF)")
    msub = p.add_subparsers(dest="models_command", metavar="ACTION", required=True)
    pl = msub.add_parser("list", help="built-in model names")
    add_json(pl)
    pl.set_defaults(func=run_list)
    ps = msub.add_parser("show", help="joints with limits, frames and contact frames of a model")
    ps.add_argument("name", help="built-in name or path to a .urdf")
    add_json(ps)
    ps.set_defaults(func=run_show)
    pg = msub.add_parser("generate", help="write a URDF generated from parameters")
    pg.add_argument("name", choices=["stu-hand", "fluid-gripper"])
    pg.add_argument("-o", "--output", required=True, help="URDF file to write")
    pg.add_argument("--s-mm", type=float, default=None, help="STU: distance between finger roots (35.0)")
    pg.add_argument("--theta-rad", type=float, default=None, help="STU: initial angle between the fingers (2.093)")
    pg.add_argument("--length-mm", type=float, default=None, help="STU: finger length (100.0)")
    pg.add_argument("--l-end-mm", type=float, default=None, help="STU: tip to nearest cup centre (18.0)")
    pg.add_argument("--segments", type=int, default=None, help="STU: revolute segments per finger (50)")
    pg.add_argument("--cup-sets", type=int, default=None, help="STU: cup sets per finger (2 cups each) (4)")
    pg.add_argument("--cup-pitch-mm", type=float, default=None, help="STU: distance between cup sets (16.0)")
    pg.add_argument("--cup-radius-mm", type=float, default=None, help="STU: suction-cup radius (5.0)")
    pg.add_argument("--fingertip-radius-mm", type=float, default=None, help="fluid: fingertip radius (11.0)")
    pg.add_argument(
        "--initial-gap-mm",
        type=number(0, 2000, lo_open=True, unit="mm"),
        default=None,
        help="fluid: fingertip gap at zero stroke (100)",
    )
    pg.add_argument("--stroke-max-mm", type=float, default=None, help="fluid: per-finger stroke limit (40.0)")
    add_json(pg)
    pg.set_defaults(func=run_generate)


def run_list(args) -> int:
    from graspopt.kinematics import MODELS, models_dir

    rows = [{"name": n, "urdf": str(models_dir() / f)} for n, f in MODELS.items()]
    emit(args, {"models": rows}, "\n".join(f"{r['name']:<16} {r['urdf']}" for r in rows))
    return 0


def run_show(args) -> int:
    from graspopt.errors import InvalidInput
    from graspopt.kinematics import MODELS, load_model

    if args.name not in MODELS:
        path = Path(args.name)
        if path.is_file():  # read it here: a binary or huge file is bad input naming the file
            from graspopt.io.model_key import MAX_URDF_BYTES

            if path.stat().st_size > MAX_URDF_BYTES:
                raise InvalidInput(f"{path}: {path.stat().st_size} bytes: expected a URDF file", file=str(path))
            try:
                path.read_bytes().decode("utf-8")
            except UnicodeDecodeError:
                raise InvalidInput(f"{path}: not a URDF (not UTF-8 text)", file=str(path)) from None
        elif path.exists():
            raise InvalidInput(f"{path}: not a file; expected a built-in name or a .urdf file", file=str(path))
    d = load_model(args.name).describe()
    if args.json:
        emit(args, d)
        return 0
    lines = [f"model {d['name']}  ({d['source']}), nq = {d['nq']}, mass {d['total_mass_kg'] * 1e3:.4g} g", "joints:"]
    for j in d["joints"]:
        u = j["unit"]
        lines.append(
            f"  {j['name']:<16} {j['type']:<10} [{j['lower']:.4g}, {j['upper']:.4g}] {u}  parent {j['parent']}"
        )
    lines.append("links (mass g; inertia about the centre of mass, kg m^2: ixx iyy izz):")
    for lk in d["links"]:
        if lk["inertia_kg_m2"] is None:
            lines.append(f"  {lk['name']:<16} massless frame")
            continue
        i = lk["inertia_kg_m2"]
        lines.append(
            f"  {lk['name']:<16} {lk['mass_kg'] * 1e3:9.4g} g   {i['ixx']:.4g} {i['iyy']:.4g} {i['izz']:.4g} kg m^2"
        )
    lines.append(f"frames ({len(d['frames'])}): " + ", ".join(d["frames"]))
    lines.append(f"contact frames ({len(d['contact_frames'])}): " + ", ".join(d["contact_frames"]))
    print("\n".join(lines))
    return 0


def run_generate(args) -> int:
    from graspopt.errors import InvalidInput

    other = _FLUID_ONLY if args.name == "stu-hand" else _STU_ONLY
    given = [f for f in other if getattr(args, f[2:].replace("-", "_")) is not None]
    if given:  # an option of the other gripper would be silently ignored
        raise InvalidInput(
            f"{given[0]}: does not apply to the {args.name} model (options of the other gripper)", key=given[0]
        )
    for key, value in _GENERATE_DEFAULTS.items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    from graspopt.kinematics.urdf import STUGeometry, stu_hand_urdf
    from graspopt.kinematics.urdf_fluid import FluidGripperGeometry, fluid_gripper_urdf

    if args.name == "stu-hand":
        as_problem_keys(  # the ranges of [gripper] kind = "stu-hand" in problem files
            "gripper", "stu-hand", flag_keys(args, _STU_KEYS)
        )
        geom = STUGeometry(
            s=args.s_mm * 1e-3,
            theta=args.theta_rad,
            length=args.length_mm * 1e-3,
            l_end=args.l_end_mm * 1e-3,
            segments=args.segments,
            cup_sets=args.cup_sets,
            cup_pitch=args.cup_pitch_mm * 1e-3,
            cup_radius=args.cup_radius_mm * 1e-3,
        )
        text = stu_hand_urdf(geom)
    else:
        as_problem_keys("gripper", "fluid-gripper", flag_keys(args, ("fingertip_radius_mm", "stroke_max_mm")))
        text = fluid_gripper_urdf(
            FluidGripperGeometry(
                fingertip_radius=args.fingertip_radius_mm * 1e-3,
                initial_gap=args.initial_gap_mm * 1e-3,
                stroke_max=args.stroke_max_mm * 1e-3,
            )
        )
    out = write_text(args.output, text, "--output")
    emit(args, {"name": args.name, "output": str(out), "bytes": len(text)}, f"wrote {out}")
    return 0
