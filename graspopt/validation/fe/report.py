"""The report side of the FE reference: the lumped model's answers for the same cases, beside the FE's.

This is the only module of :mod:`graspopt.validation.fe` that calls the lumped model
(:class:`~graspopt.mechanics.objects.FragilePlantModel`), and only through its public API, to compare: the FE
model (:mod:`.fingertip`) never does.

Mapping of a case onto the lumped model: the FE block is a cylinder of diameter ``width`` on a frictionless
floor, i.e. half of an object of length ``2 height`` squeezed by two fingertips, so the lumped object has
``length = 2 height`` and a square face of the cylinder's area (side ``width sqrt(pi) / 2``), the same ``E``,
``nu``; the fingertip is the lumped default (11 mm) at the case's ``p0``; fracture is switched off
(stress and force criteria infinite, strain 1) so the intact curve is compared.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["lumped_curve", "comparison_rows", "markdown_table"]


def _lumped_classes():
    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.fragile.block import BlockPlantModel
    from graspopt.mechanics.fragile.objects import FragileObject

    return FragileObject, BlockPlantModel, FluidFingertip


def lumped_model(case: Any, law: str = "fe-block"):
    """The lumped plant (the FE-built block law, :class:`~graspopt.mechanics.fragile.block.BlockPlantModel`) of an :class:`~graspopt.validation.fe.cases.FECase`."""
    FragileObject, FragilePlantModel, FluidFingertip = _lumped_classes()
    side = case.width * math.sqrt(math.pi) / 2.0
    obj = FragileObject(
        case.name,
        length=2.0 * case.height,
        width=side,
        height=side,
        youngs_modulus=case.E,
        fracture_stress=math.inf,
        fracture_strain=1.0,
        shear_strength=0.0,
        poisson_ratio=case.nu,
    )
    from graspopt.mechanics.fragile.block import LAWS

    return LAWS[law](obj, FluidFingertip(p0=case.p0))


def lumped_curve(
    case: Any, strokes_m: Any, cp_strokes_m: Any = None, law: str = "fe-block"
) -> tuple[np.ndarray, float]:
    """(pressure [Pa] at ``strokes_m``, CP [m]) of the lumped model for ``case``. The CP is the knee of the lumped
    curve over ``cp_strokes_m`` (the FE curve's own strokes, so both knees see the same window; the most
    nearly linear point where there is no knee), or the model's physical CP when ``cp_strokes_m`` is None."""
    from graspopt.mechanics.fragile.block import flattest_of, knee_of

    m = lumped_model(case, law)
    st = m.intact_state(np.asarray(strokes_m, dtype=float))
    if cp_strokes_m is None:
        return np.asarray(st.pressure, dtype=float), float(m.physical_cp())
    s = np.asarray(cp_strokes_m, dtype=float)
    pc = m.intact_state(s).pressure
    cp = knee_of(s, pc)
    if not math.isfinite(cp):
        cp = flattest_of(s, pc)
    return np.asarray(st.pressure, dtype=float), float(cp)


def comparison_rows(
    table: dict | None = None, strokes_mm: tuple[float, ...] = (2.0, 5.0, 8.0, 11.0, 14.0)
) -> list[dict]:
    """Per case: FE and lumped pressure [kPa] at ``strokes_mm``, FE CPs (knee, slope90) and the lumped CP [mm] (its
    knee over the FE curve's strokes)."""
    from graspopt.validation.fe.cases import table_curves

    rows = []
    for name, (case, curve) in table_curves(table).items():
        q = np.asarray(strokes_mm) * 1e-3
        p_fe = curve.pressure_at(q) * 1e-3
        p_lm, cp_lm = lumped_curve(case, q, curve.strokes[curve.valid])
        rows.append(
            {
                "name": name,
                "E_kpa": case.E * 1e-3,
                "width_mm": case.width * 1e3,
                "height_mm": case.height * 1e3,
                "p_fe_kpa": p_fe.tolist(),
                "p_lumped_kpa": (p_lm * 1e-3).tolist(),
                "cp_fe_knee_mm": curve.change_point("knee") * 1e3,
                "cp_fe_slope90_mm": curve.change_point("slope90") * 1e3,
                "cp_lumped_mm": cp_lm * 1e3,
                "strokes_mm": list(strokes_mm),
            }
        )
    return rows


def markdown_table(rows: list[dict]) -> str:
    """A Markdown table of :func:`comparison_rows`."""
    s = rows[0]["strokes_mm"] if rows else []
    head = (
        "| case | E kPa | w x h mm | "
        + " | ".join(f"p FE / lumped @{v:g} mm kPa" for v in s)
        + " | CP FE knee mm | CP FE 90 % mm | CP lumped mm |"
    )
    sep = "|" + "---|" * (6 + len(s))
    lines = [head, sep]
    for r in rows:
        cells = [
            f"{pf:.2f} / {pl:.2f}" if math.isfinite(pf) else f"- / {pl:.2f}"
            for pf, pl in zip(r["p_fe_kpa"], r["p_lumped_kpa"], strict=True)
        ]
        lines.append(
            f"| {r['name']} | {r['E_kpa']:g} | {r['width_mm']:g} x {r['height_mm']:g} | "
            + " | ".join(cells)
            + f" | {r['cp_fe_knee_mm']:.2f} | {r['cp_fe_slope90_mm']:.2f} | {r['cp_lumped_mm']:.2f} |"
        )
    return "\n".join(lines)


def _interp_at(curve: Any, x: float, arr: np.ndarray) -> float:
    ok = curve.valid
    if not math.isfinite(x) or not np.any(ok):
        return math.nan
    return float(np.interp(x, curve.strokes[ok], arr[ok], left=math.nan, right=math.nan))


def case_rows(table: dict | None = None) -> list[dict]:
    """Per case: the FE CPs, the state at the knee and the cost."""
    from graspopt.validation.fe.cases import table_curves

    rows = []
    for name, (case, c) in table_curves(table).items():
        k = c.change_point("knee")
        ok = c.valid
        rows.append(
            {
                "name": name,
                "food": case.food,
                "E_kpa": case.E * 1e-3,
                "width_mm": case.width * 1e3,
                "height_mm": case.height * 1e3,
                "cp_knee_mm": k * 1e3,
                "cp_slope90_mm": c.change_point("slope90") * 1e3,
                "cp_flattest_mm": c.change_point("flattest") * 1e3,
                "p_at_cp_kpa": _interp_at(c, k, c.pressure) * 1e-3,
                "contact_radius_at_cp_mm": _interp_at(c, k, c.contact_radius) * 1e3,
                "pole_depth_at_cp_mm": _interp_at(c, k, c.pole_depth) * 1e3,
                "edge_drop_at_cp_mm": _interp_at(c, k, c.edge_drop) * 1e3,
                "valid_to_mm": float(c.strokes[ok][-1]) * 1e3 if np.any(ok) else math.nan,
                "holder_reached": bool(np.any(c.holder_reached)),
                "cost_s": c.meta.get("cost_s"),
                "cpu_s": c.meta.get("cpu_s"),
                "ndof": c.meta.get("ndof"),
                "newton_iterations": c.meta.get("newton_iterations_total"),
                "steps": c.meta.get("steps"),
            }
        )
    return rows


def knee_vs_window(curve: Any, windows_mm: tuple[float, ...] = (10.0, 12.5, 15.0, 20.0)) -> dict[float, float]:
    """The knee CP [mm] of ``curve`` fitted over strokes up to each window end [mm] (within its valid part)."""
    from graspopt.validation.fe.cp import change_point

    ok = curve.valid
    s, p = curve.strokes[ok] * 1e3, curve.pressure[ok]
    out = {}
    for w in windows_mm:
        sel = s <= w + 1e-9
        out[w] = change_point(s[sel], p[sel], "knee") if s.size and s[sel][-1] >= w - 1e-9 else math.nan
    return out


def _cost(r: dict) -> str:
    cpu = r.get("cpu_s")
    return f"{r['cost_s']:.0f}" + (f" ({cpu:.0f})" if cpu is not None else "")


def build_report(table: dict | None = None, sensitivity: dict | None = None) -> str:
    """The measurements of the shipped tables as Markdown (cost, CPs, sensitivity, FE vs lumped)."""
    from graspopt.validation.fe.cases import SENSITIVITY_FILE, load_table

    table = table or load_table()
    if sensitivity is None and SENSITIVITY_FILE.is_file():
        import json

        sensitivity = json.loads(SENSITIVITY_FILE.read_text())
    out = ["# FE fluid fingertip: measurements", ""]
    out += [
        f"model `{table['model']}`; fingertip {table['fingertip']}; mesh {table['mesh']}; contact {table['contact']}",
        "",
    ]
    rows = case_rows(table)
    out += [
        "## Cases: CP and cost",
        "",
        "| case | food | E kPa | w x h mm | CP knee mm | CP 90 % mm | flattest mm | p at CP kPa | patch radius at CP mm | pole depth at CP mm"
        " | edge drop at CP mm | valid to mm | wall s (CPU s) | dofs | Newton its / steps |",
        "|" + "---|" * 15,
    ]
    for r in rows:
        out.append(
            f"| {r['name']} | {r['food']} | {r['E_kpa']:g} | {r['width_mm']:g} x {r['height_mm']:g} | "
            f"{r['cp_knee_mm']:.2f} | {r['cp_slope90_mm']:.2f} | {r['cp_flattest_mm']:.2f} | {r['p_at_cp_kpa']:.2f} | "
            f"{r['contact_radius_at_cp_mm']:.2f} | {r['pole_depth_at_cp_mm']:.2f} | {r['edge_drop_at_cp_mm']:.2f} | "
            f"{r['valid_to_mm']:.1f}{' (holder)' if r['holder_reached'] else ''} | {_cost(r)} | {r['ndof']} | "
            f"{r['newton_iterations']} / {r['steps']} |"
        )
    from graspopt.validation.fe.cases import table_curves

    wins = (10.0, 12.5, 15.0, 20.0)
    out += ["", "## The knee against the fitting window (strokes up to the window's end)", ""]
    out += ["| case | " + " | ".join(f"knee to {w:g} mm" for w in wins) + " |", "|" + "---|" * (1 + len(wins))]
    for name, (_, c) in table_curves(table).items():
        kw = knee_vs_window(c, wins)
        out.append(
            f"| {name} | " + " | ".join("-" if not math.isfinite(kw[w]) else f"{kw[w]:.2f}" for w in wins) + " |"
        )
    out += [
        "",
        "## FE vs lumped (the FE-built block law, mechanics/fragile/contact.py) at the same strokes",
        "",
        markdown_table(comparison_rows(table)),
        "",
    ]
    if sensitivity:
        out += [
            "## Sensitivity (against the same case's default curve, strokes 0.5-15 mm)",
            "",
            "| variant | max abs dp/p | CP knee default / variant mm | CP 90 % default / variant mm | cost default / variant s"
            " | dofs default / variant |",
            "|---|---|---|---|---|---|",
        ]
        for name, v in sensitivity["variants"].items():

            def mm(x):
                return f"{x * 1e3:.2f}" if x is not None else "-"

            mx = v["max_abs_rel_change"]
            out.append(
                f"| {name} | {mx * 100:.2f} % | {mm(v['cp_knee_default_m'])} / {mm(v['cp_knee_variant_m'])} | "
                f"{mm(v['cp_slope90_default_m'])} / {mm(v['cp_slope90_variant_m'])} | "
                f"{v['cost_default_s']:.0f} / {v['cost_variant_s']:.0f} | {v['ndof_default']} / {v['ndof_variant']} |"
                if mx is not None
                else f"| {name} | - | | | | |"
            )
    return "\n".join(out) + "\n"


if __name__ == "__main__":  # write the report: python -m graspopt.validation.fe.report OUT.md
    import sys
    from pathlib import Path

    Path(sys.argv[1] if len(sys.argv) > 1 else "fe-report.md").write_text(build_report())
