"""Paper 3 (STU hand, ``stu-hand-half-enveloping.txt``): Table 2 geometry, eqs. (2)-(5), (14)-(18), Figs. 8-10.

Every ``source`` names the place in the OCR text the paper number comes from. Inputs the paper does not give are
chosen, and each row says so in ``inputs``: the cup radius (5 mm), the friction of the test cylinders (0.5; the paper
names the materials, not their friction), the root bend length l_x2 of eq. (4) (7 mm), and the per-set push F_N of the
closed forms (1 N). The vacuum is the pump's maximum, 80 kPa (Sec. 2.1: "maximal -80 kPa").
"""

from __future__ import annotations

import math
from typing import Any

from graspopt.reproduce.registry import Context, Row, reproduction

P_PUMP = 80e3  # Pa, Sec. 2.1: "Mini vacuum pump which can produce maximal -80 kPa pressure"
CUP_RADIUS = 5e-3  # m, chosen (the paper gives no cup size)
MU = 0.5  # chosen: the friction of the paper's test cylinders is not given
TABLE2 = "Table 2 (s 35 mm, θ 2.093 rad, l 100 mm, l_end 18 mm)"


def _hand():
    from graspopt.mechanics.stu.geometry import HandGeometry

    return HandGeometry()  # Table 2; l_x2 = 7 mm (chosen)


@reproduction("stu", "Table 2, eq. (2)", "largest BOHE object radius R_max^BOHE", "mm")
def r_max_bohe(ctx: Context) -> Row:
    from graspopt.mechanics.stu.geometry import r_max_bohe as f

    return Row(
        paper_value=177.0,
        model_value=f(_hand()) * 1e3,
        tolerance=0.005,  # the paper rounds to whole mm: 0.5 mm in 177
        source="Sec. 4, text below Table 2: 'we have R_max^BOHE = 177 mm'",
        quote="R_{\\rm max}^{BOHE}=177$  mm",
        inputs=TABLE2,
    )


@reproduction("stu", "Table 2, eq. (3)", "smallest BOHE object radius R_min^BOHE", "mm")
def r_min_bohe(ctx: Context) -> Row:
    from graspopt.mechanics.stu.geometry import r_min_bohe as f

    return Row(
        paper_value=74.0,
        model_value=f(_hand()) * 1e3,
        tolerance=0.007,  # whole mm: 0.5 mm in 74
        source="Sec. 4, text below Table 2: 'R_min^BOHE = 74 mm'",
        quote="R_{\\rm min}^{BOHE}=74$  mm",
        inputs=TABLE2,
    )


@reproduction("stu", "Table 2, eqs. (4)-(5)", "smallest SOHE object radius R^SOHE", "mm")
def r_sohe(ctx: Context) -> Row:
    from graspopt.mechanics.stu.geometry import r_sohe as f

    return Row(
        paper_value=4.0,
        model_value=f(_hand()) * 1e3,
        tolerance=0.125,  # whole mm: 0.5 mm in 4
        source="Sec. 4, text below Table 2: 'R_min^SHOE = 4 mm' (sic)",
        quote="R_{\\rm min}^{SHOE}=4$  mm",
        inputs=TABLE2 + "; l_x2 = 7 mm (chosen: the paper gives no l_x2)",
        note="depends on the chosen root bend length l_x2, which the paper does not give",
    )


@reproduction("stu", "Abstract; Sec. 5 (2)", "ratio of largest to smallest graspable radius", "-")
def size_ratio(ctx: Context) -> Row:
    from graspopt.mechanics.stu.geometry import r_max_bohe, r_sohe

    g = _hand()
    return Row(
        paper_value=40.0,
        model_value=r_max_bohe(g) / r_sohe(g),
        compare="at_least",
        tolerance=0.0,
        source="Abstract: 'the ratio of grasping size between the biggest object and the smallest is beyond 40'",
        quote="the biggest object and the smallest is beyond 40",
        inputs=TABLE2 + "; l_x2 = 7 mm (chosen)",
    )


@reproduction("stu", "Sec. 4.2, eq. (14)", "SOHE fingertip angle α at R^SOHE", "rad")
def sohe_alpha(ctx: Context) -> Row:
    from graspopt.mechanics.stu.geometry import sohe_alpha as f

    return Row(
        paper_value=0.134,
        model_value=f(_hand()),
        tolerance=0.05,
        source="Sec. 4.2: 'the α in Eq. (14) can be determined as 0.134 rad'",
        quote="can be determined as 0.134 rad",
        inputs=TABLE2 + "; l_x2 = 7 mm (chosen)",
        note="α follows from r = 2 l_x2/(θ + β) of eq. (4); the paper gives no l_x2, so the agreement rests on the "
        "chosen 7 mm",
    )


def _sohe_forms(mu: float) -> tuple[float, float, float]:
    from graspopt.mechanics.stu.geometry import f1_max_sohe, f2_max_sohe

    area = math.pi * CUP_RADIUS**2
    ref = 4.0 * P_PUMP * area
    g = _hand()
    return f1_max_sohe(g, mu, 0.0, P_PUMP, area) / ref, f2_max_sohe(g, mu, 0.0, P_PUMP, area) / ref, ref


@reproduction("stu", "Sec. 4.2, eq. (16)", "SOHE pull F1 at F_N = 0, in units of 4PS", "4PS")
def sohe_f1_4ps(ctx: Context) -> Row:
    f1, _, ref = _sohe_forms(MU)
    return Row(
        printed=False,
        paper_value=1.0,
        model_value=f1,
        tolerance=0.05,
        source="Sec. 4.2: 'Eqs. (16) and (18) can be simplified as F1 ≈ 4PS'",
        quote="can be simplified as  $F_1 \\approx 4PS$",
        inputs=f"F_N = 0 (fingertips touch), μ = {MU} (chosen), P = 80 kPa, S = π (5 mm)² (4PS = {ref:.3g} N)",
        note="eq. (16) at F_N = 0 is 4PS (μ cos(α/2) + sin(α/2)): 4PS only for μ near 0.93; the paper's "
        "simplification drops μ",
    )


@reproduction("stu", "Sec. 4.2, eq. (18)", "SOHE lateral F2 at F_N = 0, in units of 4PS", "4PS")
def sohe_f2_4ps(ctx: Context) -> Row:
    _, f2, ref = _sohe_forms(MU)
    return Row(
        printed=False,
        paper_value=math.sqrt(MU),
        model_value=f2,
        tolerance=0.05,
        source="Sec. 4.2: '... and F1 ≈ 4PS√μ' (the second is F2, eq. (18))",
        quote="$F_1 \\approx 4PS\\sqrt{\\mu}$",
        inputs=f"F_N = 0, μ = {MU} (chosen), P = 80 kPa, S = π (5 mm)² (4PS = {ref:.3g} N)",
        note="eq. (18) at F_N = 0 is 4PS √(μ² cos²(α/2) − sin²(α/2)) ≈ 4PS μ, not 4PS √μ: the paper's "
        "simplification does not follow from its eq. (18)",
    )


#: the paper's load tests as shipped problem files (repository ``problems/``): ``stu_paper_{test}_{material}.toml``
PAPER_TESTS = ("rmax", "rmin", "sohe8")
MATERIALS = ("polyethylene", "a4_paper", "silica_gel", "tinfoil")


def _problem(test: str, material: str = "polyethylene") -> Any:
    from pathlib import Path

    import graspopt

    path = Path(__file__).resolve().parents[2] / "problems" / f"stu_paper_{test}_{material}.toml"
    return graspopt.load_problem(path)


def _plan(ctx: Context, test: str, material: str = "polyethylene"):
    import graspopt

    def make():
        prob = _problem(test, material)
        return prob, graspopt.plan(prob)

    return ctx.cached(f"stu.plan.{test}.{material}", make)


def _mujoco(ctx: Context, test: str, material: str = "polyethylene") -> dict[str, float] | None:
    if not ctx.engines:
        return None

    def make():
        from graspopt.validation import validate

        prob, _ = _plan(ctx, test, material)
        res = validate(prob, engine="mujoco").to_dict()
        return {d["name"]: d["sim_slip_force_n"] for d in res["directions"]}

    return ctx.cached(f"stu.mujoco.{test}.{material}", make)


def _force_row(ctx: Context, test: str, direction: str, paper: float, source: str, **kw: Any) -> Row:
    from graspopt.errors import GraspOptError

    material = kw.get("material", "polyethylene")
    fname = f"problems/stu_paper_{test}_{material}.toml"
    common = dict(
        paper_value=paper,
        tolerance=kw.get("tolerance", 0.35),
        compare=kw.get("compare", "relative"),
        source=source,
        quote=kw.get("quote", ""),
        printed=kw.get("printed", True),
    )
    try:
        prob, plan = _plan(ctx, test, material)
    except GraspOptError as e:  # a finding: the planner gives no state for the paper's test
        return Row(model_value=None, inputs=fname, note=f"the planner gives no grasp state here: {e}", **common)
    v, d = plan.values, plan.details
    inputs = (
        f"{fname}: cylinder R {prob.object.radius * 1e3:g} mm, weightless, {material} μ {prob.object.friction:g} "
        f"(chosen, the file says why), cups r 5 mm (chosen), 80 kPa, cup model {prob.task.cup_model}, the load at the "
        "cylinder's centre (the file's documented load point)"
    )
    eng = _mujoco(ctx, test, material)
    closed = v.get("f1_max_consistent_n" if direction == "F1" else "f2_max_consistent_n")
    note = (
        f"model: the load along {direction} at 1 mm of cup slide (the dynamometer's peak); first slip "
        f"{v['resistible_force_by_direction_n'][direction]:.3g} N; cups sealed from the open hand "
        f"{d['formation']['cups_sealed_count']} of {d['cups_planned']}; the closed form "
        f"(eq. {'11' if direction == 'F1' else '13'}, suction once) at F_N = 1 N gives "
        + ("no real value" if closed is None else f"{closed:.3g} N")
    )
    if not ctx.engines:
        note += "; MuJoCo: run with --engines"
    return Row(
        model_value=v["slip_force_by_direction_n"][direction],
        engine_value=None if eng is None else eng.get(direction),
        engine="MuJoCo" if ctx.engines else None,
        inputs=inputs,
        note=note + ". " + kw.get("why", "Tolerance 35 % (issue 23)."),
        **common,
    )


@reproduction("stu", "Fig. 8", "BOHE pull F1 at R_max (polyethylene, the largest)", "N")
def fig8_f1(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "rmax",
        "F1",
        16.24,
        "Sec. 4.1: 'tension and lateral disturbing force reach maximal value at 16.24 N and 21.94 N' (Fig. 8)",
        quote="16.24 N and 21.94 N",
        why=R_MAX_WHY,
    )


@reproduction("stu", "Fig. 8", "BOHE lateral F2 at R_max (polyethylene, the largest)", "N")
def fig8_f2(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "rmax",
        "F2",
        21.94,
        "Sec. 4.1: '... 16.24 N and 21.94 N, respectively' (Fig. 8)",
        quote="16.24 N and 21.94 N",
        why=R_MAX_WHY,
    )


#: why no physical model of this hand reaches Fig. 8 (docs/models/stu.md has the measurements)
R_MAX_WHY = (
    "At R_max only the tip cup set touches (eq. 2): the object is held by two cup sets on compliant fingers, and the "
    "load is limited by the hand's compliance and the two sets' friction, not by eq. (11)-(13)'s rigid cups; "
    "docs/models/stu.md"
)


@reproduction("stu", "Fig. 9", "BOHE pull F1 at R_min (polyethylene, the largest)", "N")
def fig9_f1(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "rmin",
        "F1",
        34.0,
        "Sec. 4.1: 'They are 34.0 N and 33.0 N, respectively' (Fig. 9)",
        quote="They are 34.0 N and 33.0 N",
    )


@reproduction("stu", "Fig. 9", "BOHE lateral F2 at R_min (polyethylene, the largest)", "N")
def fig9_f2(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "rmin",
        "F2",
        33.0,
        "Sec. 4.1: 'They are 34.0 N and 33.0 N, respectively' (Fig. 9)",
        quote="They are 34.0 N and 33.0 N",
        why=R_MIN_F2_WHY,
    )


#: why the model's R_min F2 stays below Fig. 9's (docs/models/stu.md has the measurements)
R_MIN_F2_WHY = (
    "Tolerance 35 % (issue 23). F2 rises with friction but F1 faster: F2/F1 is 0.44-0.70 with full moment balance for "
    "μ 0.3-1.3 and 1.9 with the balance of forces only, the paper's 0.97 lies between; both rows fall within 35 % only "
    "for μ 0.76-0.86, a friction fitted to the figure, so the file keeps its 0.5; docs/models/stu.md"
)


@reproduction("stu", "Fig. 10; Sec. 5 (3)", "SOHE pull F1, 8 mm object (all materials over)", "N")
def fig10_f1(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "sohe8",
        "F1",
        8.0,
        "Sec. 5 (3): 'even when the STU hand grasps the small object "
        "(8 mm diameter), the minimal tension and lateral disturbing force are over 8 N'",
        compare="at_least",
        tolerance=0.0,
        quote="disturbing force are over 8 N",
        why="The paper: over 8 N for every material.",
    )


@reproduction("stu", "Fig. 10; Sec. 5 (3)", "SOHE lateral F2, 8 mm object (all materials over)", "N")
def fig10_f2(ctx: Context) -> Row:
    return _force_row(
        ctx,
        "sohe8",
        "F2",
        8.0,
        "Sec. 5 (3): '... the minimal tension and lateral disturbing force are over 8 N'",
        compare="at_least",
        tolerance=0.0,
        quote="disturbing force are over 8 N",
        why="The paper: over 8 N for every material.",
    )


def _material_row(test: str, material: str, direction: str):
    """A row for another material's load test: at most polyethylene's measured force at R_max/R_min (Sec. 4.1: the
    forces 'reach the maximal value while the material is polyethylene'), over 8 N at the SOHE object (Sec. 5 (3))."""
    fig = {"rmax": "Fig. 8", "rmin": "Fig. 9", "sohe8": "Fig. 10; Sec. 5 (3)"}[test]
    pe = {("rmax", "F1"): 16.24, ("rmax", "F2"): 21.94, ("rmin", "F1"): 34.0, ("rmin", "F2"): 33.0}
    label = material.replace("_", " ")
    if test == "sohe8":
        paper, compare, quote = 8.0, "at_least", "disturbing force are over 8 N"
        src = "Sec. 5 (3): the 8 mm object, every material over 8 N"
        what = f"SOHE {direction}, 8 mm object, {label} (all materials over 8 N)"
    else:
        paper, compare = pe[(test, direction)], "at_most"
        quote = "16.24 N and 21.94 N" if test == "rmax" else "They are 34.0 N and 33.0 N"
        src = f"Sec. 4.1: polyethylene gives the largest forces of the four materials ({fig}); {label} at most that"
        what = f"BOHE {direction} at {'R_max' if test == 'rmax' else 'R_min'}, {label} (at most polyethylene's)"

    def fn(ctx: Context) -> Row:
        return _force_row(ctx, test, direction, paper, src, compare=compare, tolerance=0.0, quote=quote,
                          material=material, why="The paper's figures give this material's value only as a bar "
                          "(not in the text): the row checks the order the text states.")  # fmt: skip

    fn.__name__ = f"{test}_{material}_{direction.lower()}"
    fn.__qualname__ = fn.__name__
    reproduction("stu", fig, what, "N")(fn)


for _test in PAPER_TESTS:
    for _mat in MATERIALS[1:]:
        for _dir in ("F1", "F2"):
            _material_row(_test, _mat, _dir)
