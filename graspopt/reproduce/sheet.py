"""Paper 2 (bent sheet, ``bent-sheet-grasping.txt``): eq. (1), eqs. (6) and (9), Figs. 4-6, 10, 11, 15, 16.

The paper prints few numbers in its text (its figures are plots); where it prints none, the row's paper value is the
paper's own equation evaluated here, independently of the project's code (scipy quadrature and root finding, as the
paper's "integrated numerically"), at the paper's inputs: the PET sheet 70 mm x 100 mm x 0.41 mm (Sec. II-A), E = 3 GPa
(Sec. II-C), l0 = 100 mm along the grasp axis. The engine column is the exact elastica (complete elliptic integrals:
P/P_cr = (2K(m)/π)², δ/l0 = 2(1 − E(m)/K(m)), A/l0 = √m/K(m)), of which eqs. (6)+(9) are the small-deflection limit.
Qualitative statements of the paper (an order, "small", "greatly") become rows whose value is 1 when the model
shows them and 0 when it does not.
"""

from __future__ import annotations

import math

import numpy as np

from graspopt.reproduce.registry import Context, Curve, Row, reproduction

L0, WIDTH, THICK, YOUNGS = 0.100, 0.070, 0.41e-3, 3e9
SHEET_INPUTS = "PET 70 mm x 100 mm x 0.41 mm, l0 = 100 mm, E = 3 GPa (Sec. II-A, II-C)"
ORDER = ("rigid", "elastic", "fluid 6 kPa", "fluid 3 kPa")
STROKES = (5e-3, 10e-3, 15e-3, 20e-3, 25e-3)  # Sec. III-A: 'δ_dsp = 5, 10, 15, 20, and 25 mm'


def _sheet():
    from graspopt.mechanics.sheet.strip import SheetProperties

    return SheetProperties(length=L0, width=WIDTH, thickness=THICK, youngs=YOUNGS)


def _tips(ctx: Context):
    from graspopt.mechanics.sheet.tips import paper_fingertips

    return ctx.cached("sheet.tips", lambda: paper_fingertips(THICK))


def _eq6_by_quadrature(delta: float) -> float:
    """A [m] with ∫_0^l √(1 + (Aπ/l)² cos²(πx/l)) dx = l0, l = l0 − δ (eq. (6)), by quadrature and Brent's method."""
    from scipy import integrate, optimize

    span = L0 - delta

    def s_of(a: float) -> float:
        return integrate.quad(
            lambda x: math.sqrt(1 + (a * math.pi / span) ** 2 * math.cos(math.pi * x / span) ** 2),
            0,
            span,
            epsabs=1e-14,
            epsrel=1e-12,
        )[0]

    return optimize.brentq(lambda a: s_of(a) - L0, 0.0, L0, xtol=1e-15)


@reproduction("sheet", "eq. (1); Fig. 10", "critical buckling load f_cr of the PET sheet", "N")
def f_cr(ctx: Context) -> Row:
    i = WIDTH * THICK**3 / 12
    return Row(
        printed=False,
        paper_value=math.pi**2 * YOUNGS * i / L0**2,
        model_value=_sheet().f_cr,
        compare="equal",
        tolerance=1e-9,
        source="eq. (1) f_cr = π² EI / l0² at the paper's sheet and E (the paper plots Fig. 10 but prints no value)",
        quote="70 \\text{ mm} \\times 100 \\text{ mm} \\times 0.41 \\text{ mm}",
        inputs=SHEET_INPUTS + "; I = w t³/12",
        note="the paper value is eq. (1) evaluated here; Fig. 10 says the experiments were 'close' to it",
    )


@reproduction("sheet", "Fig. 10", "buckling load, largest over smallest of the four fingertips", "-")
def f_cr_same_for_every_tip(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.grasp import buckling_stroke, grasp_state

    sheet, tips = _sheet(), _tips(ctx)
    f = [grasp_state(sheet, tips[k], buckling_stroke(sheet, tips[k]) * (1 - 1e-9)).force for k in ORDER]
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=max(f) / min(f),
        tolerance=0.05,
        source="Sec. II-C, Fig. 10: 'No statistically significant difference is observed between the buckling loads "
        "for the type or stiffness of the fingertips'",
        quote="No statistically significant difference is observed between the buckling loads",
        inputs=SHEET_INPUTS + "; the four fingertips of Sec. II-A (rigid, elastic, fluid 6 and 3 kPa)",
    )


@reproduction(
    "sheet", "Sec. III-B; Fig. 6", "stroke at buckling, fluid fingertip 3 kPa (the bag law's calibration point)", "mm"
)
def buckling_stroke_fluid3(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.grasp import buckling_stroke

    return Row(
        paper_value=15.0,
        model_value=buckling_stroke(_sheet(), _tips(ctx)["fluid 3 kPa"]) * 1e3,
        tolerance=0.17,  # the paper's strokes are 5 mm apart: 15 mm stands for 12.5-17.5 mm
        source="Sec. III-B: 'buckling occurred when the pushing amount was 15 mm with a fluid fingertip (3 kPa)'",
        quote="buckling occurred when the pushing amount was 15 mm with a fluid fingertip (3 kPa)",
        inputs=SHEET_INPUTS + "; both fingertips pushed (δ_dsp is the closing of the pair)",
        note="the bag's bulk modulus K (13 kPa) is calibrated on this very number, so the agreement is by "
        "construction, not evidence; Figs. 4-5's 17 mm (the next row) is an independent paper number",
    )


@reproduction("sheet", "Figs. 4-5", "stroke at the force peak (buckling), fluid 3 kPa: 5.67 s at 3.0 mm/s", "mm")
def buckling_stroke_fig4(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.grasp import buckling_stroke

    return Row(
        printed=False,
        paper_value=5.67 * 3.0,
        model_value=buckling_stroke(_sheet(), _tips(ctx)["fluid 3 kPa"]) * 1e3,
        tolerance=0.1,
        source="Fig. 5 caption: 't = 0.00 s the fingertips contact the sheet; t = 5.67 s the fingertips deform'; Fig. 4: "
        "the peak; Sec. II-A: 'pushed against the sheet at a speed of 3.0 mm/s' (one fingertip moves)",
        quote="The fingertip surface deformed until the force reached its peak ($t = 5.67$ s)",
        inputs=SHEET_INPUTS + "; 5.67 s x 3.0 mm/s from contact = 17.0 mm",
        note="Sec. III-B's 15 mm and Figs. 4-5's 17 mm are both the paper's (different runs)",
    )


@reproduction(
    "sheet", "Figs. 6-7", "buckling order rigid < elastic < fluid 6 kPa < fluid 3 kPa (1 = as the paper)", "-"
)
def buckling_order(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.grasp import buckling_stroke

    s = [buckling_stroke(_sheet(), _tips(ctx)[k]) for k in ORDER]
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=float(all(a < b for a, b in zip(s, s[1:], strict=False))),
        compare="equal",
        tolerance=0.0,
        source="Fig. 6 caption: 'The ascending order for the required time to reach buckling was as follows: rigid "
        "material, elastic material, fluid (initial pressure: 6 kPa), and fluid (initial pressure: 3 kPa)'",
        quote="The ascending order for the required time to reach buckling was as follows",
        inputs=SHEET_INPUTS
        + "; strokes at buckling "
        + ", ".join(f"{k} {v * 1e3:.3g} mm" for k, v in zip(ORDER, s, strict=True)),
    )


@reproduction("sheet", "eq. (6); Fig. 11", "centre deflection A at δ = 10 mm", "mm")
def deflection_eq6(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.strip import deflection_eq6 as a_of
    from graspopt.mechanics.sheet.strip import elastica_from_shortening

    deltas = np.linspace(0.5e-3, 30e-3, 24)
    model = [a_of(d, L0) * 1e3 for d in deltas]
    exact = [elastica_from_shortening(d / L0).deflection_ratio * L0 * 1e3 for d in deltas]
    d0 = 10e-3
    return Row(
        printed=False,
        paper_value=_eq6_by_quadrature(d0) * 1e3,
        model_value=a_of(d0, L0) * 1e3,
        engine_value=elastica_from_shortening(d0 / L0).deflection_ratio * L0 * 1e3,
        engine="exact elastica",
        tolerance=1e-6,
        source="eq. (6), the arc-length condition, solved here by quadrature; Fig. 11: 'The theoretical value derived "
        "from (6) was very close to the experimental results'",
        quote="The theoretical value derived from (6) was very close to the experimental results",
        inputs="l0 = 100 mm, δ = 10 mm",
        note="the exact elastica (engine) differs from the sine shape of eq. (5) by a few per cent at this δ",
        curve=Curve(
            tuple(deltas * 1e3),
            tuple(model),
            "end displacement δ [mm]",
            "centre deflection A [mm]",
            engine=tuple(exact),
        ),
    )


def _eq6_row(d0: float) -> Row:
    from graspopt.mechanics.sheet.strip import deflection_eq6 as a_of
    from graspopt.mechanics.sheet.strip import elastica_from_shortening

    return Row(
        printed=False,
        paper_value=_eq6_by_quadrature(d0) * 1e3,
        model_value=a_of(d0, L0) * 1e3,
        engine_value=elastica_from_shortening(d0 / L0).deflection_ratio * L0 * 1e3,
        engine="exact elastica",
        tolerance=1e-6,
        source="eq. (6), the arc-length condition, solved here by quadrature; Fig. 11: 'The theoretical value derived "
        "from (6) was very close to the experimental results'",
        quote="The theoretical value derived from (6) was very close to the experimental results",
        inputs=f"l0 = 100 mm, δ = {d0 * 1e3:g} mm",
        note="engine: the exact elastica, of which the sine shape of eq. (5) is the small-deflection limit (it "
        "over-estimates A as δ grows)",
    )


@reproduction("sheet", "eq. (6); Fig. 11", "centre deflection A at δ = 5 mm", "mm")
def deflection_eq6_delta5(ctx: Context) -> Row:
    return _eq6_row(5e-3)


@reproduction("sheet", "eq. (6); Fig. 11", "centre deflection A at δ = 20 mm", "mm")
def deflection_eq6_delta20(ctx: Context) -> Row:
    return _eq6_row(20e-3)


@reproduction("sheet", "eq. (9); Fig. 12", "grasp force after buckling f_gr/(f_cr − f_dis) at δ = 10 mm", "-")
def force_ratio_eq9(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.strip import elastica_from_shortening
    from graspopt.mechanics.sheet.strip import force_ratio_eq9 as ratio

    d0 = 10e-3
    a = _eq6_by_quadrature(d0)
    deltas = np.linspace(0.5e-3, 30e-3, 24)
    return Row(
        printed=False,
        paper_value=1 + (math.pi * a / L0) ** 2 / 8,
        model_value=ratio(d0, L0),
        engine_value=elastica_from_shortening(d0 / L0).load_ratio,
        engine="exact elastica",
        tolerance=1e-6,
        source="eq. (9) with A from eq. (6) (quadrature here); Fig. 12: 'Even as δ increased, f_gr did not increase "
        "very much'",
        quote="Even as δ increased, f_{gr} did not increase very much",
        inputs="l0 = 100 mm, δ = 10 mm, f_dis = 0",
        curve=Curve(
            tuple(deltas * 1e3),
            tuple(ratio(d, L0) for d in deltas),
            "end displacement δ [mm]",
            "f_gr / (f_cr − f_dis)",
            engine=tuple(elastica_from_shortening(d / L0).load_ratio for d in deltas),
        ),
    )


def _fig15(ctx: Context):
    from graspopt.mechanics.sheet.grasp import resistible_force

    def make():
        out = {}
        for k in ("rigid", "fluid 3 kPa"):
            rs = [resistible_force(_sheet(), _tips(ctx)[k], s) for s in STROKES]
            out[k] = (np.array([r.initial_grasp_force for r in rs]), np.array([r.force for r in rs]))
        return out

    return ctx.cached("sheet.fig15", make)


def _elasticity(g0, f) -> float:
    return float(np.polyfit(np.log(g0), np.log(f), 1)[0])


@reproduction("sheet", "Fig. 15", "rigid tip: d ln f_rst / d ln f_g0 over the tested strokes (> 1: 'greatly')", "-")
def fig15_rigid(ctx: Context) -> Row:
    g0, f = _fig15(ctx)["rigid"]
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=_elasticity(g0, f),
        compare="at_least",
        tolerance=0.0,
        source="Sec. III-B: 'For the rigid material fingertip, the resistible force was greatly increased as the "
        "initial grasping force was increased'; a convex metric gives 1 (twice the grasp force, twice f_rst)",
        quote="For the rigid material fingertip, the resistible force was greatly increased",
        inputs=SHEET_INPUTS + "; μ 0.5 (chosen); strokes 5-25 mm (Sec. III-A)",
        curve=Curve(tuple(g0), tuple(f), "initial grasp force f_g0 [N]", "resistible force f_rst [N] (rigid)"),
    )


@reproduction("sheet", "Fig. 15", "fluid 3 kPa tip: d ln f_rst / d ln f_g0 over the tested strokes (< 1: 'small')", "-")
def fig15_fluid(ctx: Context) -> Row:
    g0, f = _fig15(ctx)["fluid 3 kPa"]
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=_elasticity(g0, f),
        compare="at_most",
        tolerance=0.0,
        source="Sec. III-B: 'For the fluid fingertip, the resistible force was small even when the initial grasping "
        "force was increased'",
        quote="For the fluid fingertip, the resistible force was small even when the initial grasping force was",
        inputs=SHEET_INPUTS + "; μ 0.5 (chosen); strokes 5-25 mm (Sec. III-A)",
        curve=Curve(tuple(g0), tuple(f), "initial grasp force f_g0 [N]", "resistible force f_rst [N] (fluid 3 kPa)"),
    )


@reproduction("sheet", "Fig. 16", "schedule: transfer (stiff) over contact (soft) resistible force", "-")
def fig16_schedule(ctx: Context) -> Row:
    import graspopt
    from graspopt.io.problem import parse_problem

    prob = parse_problem(
        {
            "gripper": {"kind": "fluid-gripper"},
            "object": {"kind": "sheet", "length_mm": 100.0, "width_mm": 70.0, "thickness_mm": 0.41, "youngs_gpa": 3.0},
            "task": {"kind": "sheet-grasp", "friction": 0.5, "p0_soft_kpa": 3.0},
        },
        name="reproduce-sheet",
    )
    plan = ctx.cached("sheet.plan", lambda: graspopt.plan(prob))
    ph = {p["name"]: p for p in plan.to_dict()["phases"]}
    phases = ", ".join(f"{k} {v['fluid_pressure_kpa']:.3g} kPa" for k, v in ph.items())
    soft_again = ph["soften"]["fluid_pressure_kpa"] == ph["contact"]["fluid_pressure_kpa"]
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=ph["transfer"]["resistible_force_n"] / ph["contact"]["resistible_force_n"],
        compare="at_least",
        tolerance=0.0,
        source="Sec. IV, Fig. 16: soft at contact, 'When picking up or transferring a sheet ... stiffer fingertips are "
        "preferable because they can resist large external forces', soft again after placing",
        quote="stiffer fingertips are preferable because they can resist large external forces",
        inputs=SHEET_INPUTS + "; the sheet-grasp planner's defaults, p0 soft 3 kPa",
        note=f"phases {phases}; soft again after placing: {'yes' if soft_again else 'no'}; transfer tip "
        f"{ph['transfer']['tip']} (the bag pumped up at the same finger position; the rigid core locked where the "
        "soft phase left the edges resists less than the soft phase: it loses the bag's envelopment of the edge, "
        "see docs/models/sheet.md)",
    )


@reproduction(
    "sheet",
    "Fig. 15",
    "order of the resistible force at δ_dsp = 25 mm, rigid > elastic > fluid 3 kPa (1 = as the paper)",
    "-",
)
def fig15_direction(ctx: Context) -> Row:
    from graspopt.mechanics.sheet.grasp import resistible_force

    tips = _tips(ctx)
    names = ("rigid", "elastic", "fluid 3 kPa")
    f = {k: resistible_force(_sheet(), tips[k], 25e-3).force for k in names}
    engine = None
    fe_note = "FE engine: no shipped FE table"
    try:
        from graspopt.validation.fe.sheet import shipped_cases

        fe = {
            c["tip"]: c["engine_value"]
            for c in shipped_cases()
            if c["stroke_mm"] == 25.0 and c["engine_value"] is not None
        }
        if set(names) - set(fe):
            fe_note = "FE engine: no FE value for " + ", ".join(sorted(set(names) - set(fe))) + " at 25 mm"
        else:
            engine = float(all(fe[a] > fe[b] for a, b in zip(names, names[1:], strict=False)))
            fe_note = "FE engine (shipped table, validation/fe/sheet.py): " + ", ".join(
                f"{k} {fe[k]:.3f} N" for k in names
            )
    except (ImportError, OSError, KeyError) as exc:  # the table is optional for this row
        fe_note = f"FE engine: not available ({type(exc).__name__})"
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=float(all(f[a] > f[b] for a, b in zip(names, names[1:], strict=False))),
        engine_value=engine,
        engine="FE edge contact + elastica" if engine is not None else None,
        compare="equal",
        tolerance=0.0,
        source="Sec. III-B, Fig. 15: 'stiffer fingertips have a higher resistible force (frictional force)'; 'The "
        "fluid fingertips required small grasping forces but could not resist large external forces'",
        quote="stiffer fingertips have a higher resistible force (frictional force)",
        inputs=SHEET_INPUTS + "; μ 0.5 (chosen); at the same stroke 25 mm (the paper's largest δ_dsp)",
        note="model: " + ", ".join(f"{k} {f[k]:.3f} N" for k in names) + "; " + fe_note,
    )
