"""The **wrap law** (:class:`~graspopt.mechanics.fragile.objects.FragilePlantModel`) against the FE reference's curves.

:func:`fe_comparison_rows` maps each FE curve of the detection data (:func:`graspopt.detection.compare.fe_curves`)
onto the wrap law (:func:`lumped_of_fe_case`) with the bag matched to the FE membrane's free-bag stiffness
(:data:`FE_BAG_STIFFNESS`) and compares the pressure at given strokes and the CP (10 of 89 rows within 10 %: the
finding that led to the FE-built block law). ``graspopt validate --engine fe`` reports the block law
(:func:`graspopt.validation.fe.compare.fe_validation`), not these rows.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.objects import FragileObject, FragilePlantModel

__all__ = ["lumped_of_fe_case", "fe_comparison_rows", "FE_BAG_STIFFNESS"]


def lumped_of_fe_case(entry: dict[str, Any], fingertip: FluidFingertip | None = None) -> FragilePlantModel:
    """The lumped model of an FE case (a cylinder of diameter ``width`` and height ``height`` on a frictionless
    floor = half of a two-finger squeeze of length ``2 height``; a square face of the same area), fracture off."""
    side = entry["width_m"] * math.sqrt(math.pi) / 2.0
    obj = FragileObject(
        "fe-case",
        length=2.0 * entry["height_m"],
        width=side,
        height=side,
        youngs_modulus=entry["E_pa"],
        fracture_stress=math.inf,
        fracture_strain=1.0,
        shear_strength=0.0,
        poisson_ratio=entry["nu"],
    )
    return FragilePlantModel(obj, fingertip or FluidFingertip(p0=entry["p0_pa"]))


#: free-bag secant volume stiffness dp/dV [Pa/m^3] of each FE membrane at p0 = 3 kPa, from the FE's own
#: inflation (graspopt.validation.fe: 2 MPa x 0.5 mm: the bag grows from 2.4245 to 2.4905 ml at 3 kPa, 45 kPa/ml;
#: the K-matched 0.82 MPa x 0.2 mm bag was bisected to 4.66 kPa/ml = the lumped K / V0)
FE_BAG_STIFFNESS = {"default": 3.0e3 / (2.4905e-6 - 2.4245e-6), "K-matched": 13.0e3 / (2.0 / 3.0 * math.pi * 0.011**3)}


def fe_comparison_rows(strokes_mm: tuple[float, ...] = (2.0, 5.0, 8.0, 11.0, 14.0), tolerance: float = 0.10):
    """The lumped model against every shipped FE curve, its bag matched to the FE membrane's free-bag stiffness
    (:data:`FE_BAG_STIFFNESS`): rows ``name``, ``quantity``, ``model_value``, ``engine_value``, ``rel_diff``,
    ``ok`` (within ``tolerance``) for the pressure [kPa] at ``strokes_mm`` and the CP [mm] (the lumped physical
    CP against the FE's knee)."""
    from graspopt.detection.compare import fe_curves

    rows = []
    for name, (s, p, cp, e) in fe_curves("knee").items():
        kv = FE_BAG_STIFFNESS["K-matched" if name.startswith("K-matched") else "default"]
        ft = FluidFingertip(p0=e["p0_pa"])
        ft = FluidFingertip(p0=e["p0_pa"], bulk_modulus=kv * ft.bag_volume)
        m = lumped_of_fe_case(e, ft)
        q = np.asarray([v for v in strokes_mm if v * 1e-3 <= s[-1]]) * 1e-3
        pm, pe = m.intact_state(q).pressure, np.interp(q, s, p)
        vals = [
            (f"{name}:p@{v * 1e3:g}mm", "pressure_kpa", a * 1e-3, b * 1e-3) for v, a, b in zip(q, pm, pe, strict=True)
        ]
        vals.append((f"{name}:cp", "cp_mm", m.physical_cp() * 1e3, cp * 1e3))
        for n, qty, mv, ev in vals:
            rel = (mv - ev) / ev if math.isfinite(ev) and ev != 0 else math.nan
            rows.append(
                {
                    "name": n,
                    "quantity": qty,
                    "model_value": mv,
                    "engine_value": ev if math.isfinite(ev) else None,
                    "rel_diff": rel if math.isfinite(rel) else None,
                    "ok": bool(math.isfinite(rel) and abs(rel) <= tolerance),
                }
            )
    return rows
