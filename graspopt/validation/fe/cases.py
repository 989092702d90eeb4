"""The FE case set: fragile-food blocks (modulus, size) pressed by the reference fingertip, and its shipped table.

Ranges (Young's modulus of soft foods in compression, sizes of paper 1's objects, 20-60 mm):

- gelatin 4.3-277 kPa from 20:1 to 2:1 water:gelatin (the source cited in
  :mod:`graspopt.mechanics.fragile.classes`); food gels a few tens of kPa;
- silken (kinugoshi) to firm tofu ~5-50 kPa (the project's soft tofu: 20 kPa);
- sushi rice ~30 kPa, a potato chip's effective shell ~40 kPa (project estimates); the project's fragile
  class spans 15-60 kPa (:mod:`graspopt.mechanics.fragile.ranges`).

So the set spans 5-300 kPa at 30 x 30 mm (the modulus sweep) and 20-60 mm in width and height at 15 and 50 kPa
(the size sweep), plus a stiff thin gel and a large soft tofu: 14 cases; four more (a 25 mm stiff gel cube, a tofu block, a silken
tofu slab, a stiff gelatin slab) and the 50 kPa block at p0 1 and 6 kPa were added to check the lumped law on
cases it was not fitted on: 20 cases. Geometry of the FE block
(:mod:`graspopt.validation.fe.fingertip`): an axisymmetric cylinder of diameter ``width`` and height ``height`` on
a frictionless floor, i.e. half of an object of length ``2 height`` squeezed by two fingertips. ``p0`` 3 kPa,
strokes 0.5-15 mm in 0.5 mm steps (to 22 mm for E <= 15 kPa, which reach the CP later; those curves stop where
the block reaches the holder's plane, 20-21.5 mm), Poisson ratio 0.45, Coulomb friction mu 0.8.

The table under ``data/cases.json`` holds every case's curve and its CP by the three definitions of
:mod:`graspopt.validation.fe.cp`, so the default test suite need not run FE; ``data/sensitivity.json`` holds the
:data:`SENSITIVITY` variants (friction law, Poisson ratio, mesh, membrane). :func:`generate_table` and
:func:`generate_sensitivity` regenerate them (``python -m graspopt.validation.fe.cases``): measured 8-150 s of
CPU per default curve (2-6 k dofs, 30-45 load steps, 280-570 Newton iterations; the refined mesh ~5x), about
25 CPU-minutes for both tables.
"""

from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from graspopt.errors import InvalidInput
from graspopt.validation.fe.cp import change_point, knee_fit
from graspopt.validation.fe.fingertip import MODEL_VERSION, FEContact, FECurve, FEFingertip, FEMesh

__all__ = [
    "FECase",
    "CASES",
    "DATA_FILE",
    "DEFAULT_STROKES_M",
    "generate_table",
    "load_table",
    "table_curves",
    "case_named",
    "generate_sensitivity",
    "SENSITIVITY",
    "SENSITIVITY_FILE",
    "K_MATCHED_FINGERTIP",
    "TOLERANCE",
]

#: relative agreement of the lumped model with the FE asked by :func:`fe_validation` (pressure and CP)
TOLERANCE = 0.10

log = logging.getLogger(__name__)

DATA_FILE = Path(__file__).resolve().parent / "data" / "cases.json"
SENSITIVITY_FILE = DATA_FILE.with_name("sensitivity.json")
DEFAULT_STROKES_M = tuple(round(0.5e-3 * k, 7) for k in range(1, 31))  # 0.5 .. 15 mm
CONVERGENCE_STROKES_M = tuple(round(1e-3 * k, 7) for k in range(1, 9))  # 1 .. 8 mm (mesh convergence runs)
SOFT_STROKES_M = tuple(round(0.5e-3 * k, 7) for k in range(1, 45))  # 0.5 .. 22 mm: soft blocks reach the CP later


def _narrow_strokes(end_mm: float) -> tuple[float, ...]:
    """0.25 mm steps to ``end_mm``: a short block's CP window (3/4 of its half-length) holds 30-60 of them."""
    return tuple(round(0.25e-3 * k, 7) for k in range(1, int(round(end_mm / 0.25)) + 1))


@dataclass(frozen=True)
class FECase:
    """One case (SI): a block of modulus ``E`` [Pa], ``nu``, ``width`` x ``height`` [m] under ``p0`` [Pa]."""

    name: str
    food: str
    E: float
    width: float
    height: float
    nu: float = 0.45
    p0: float = 3.0e3
    strokes: tuple[float, ...] = DEFAULT_STROKES_M

    def curve(
        self,
        *,
        fingertip: FEFingertip | None = None,
        mesh: FEMesh | None = None,
        contact: FEContact | None = None,
        cache: Any = True,
        compute: bool = True,
    ) -> FECurve:
        """Run (or read from the cache; ``compute=False``: only read) this case's FE curve."""
        from graspopt.validation.fe.fingertip import fe_fingertip_curve

        return fe_fingertip_curve(
            self.E,
            self.nu,
            self.width,
            self.height,
            self.p0,
            self.strokes,
            fingertip=fingertip,
            mesh=mesh,
            contact=contact,
            cache=cache,
            compute=compute,
        )


def _c(name: str, food: str, e_kpa: float, w_mm: float, h_mm: float) -> FECase:
    strokes = SOFT_STROKES_M if e_kpa <= 15 else DEFAULT_STROKES_M
    return FECase(name, food, e_kpa * 1e3, w_mm * 1e-3, h_mm * 1e-3, strokes=strokes)


CASES: tuple[FECase, ...] = (
    # modulus sweep at 30 x 30 mm
    _c("E5_30x30", "silken tofu / 20:1 gelatin", 5, 30, 30),
    _c("E15_30x30", "soft tofu / soft gel", 15, 30, 30),
    _c("E50_30x30", "firm tofu / food gel", 50, 30, 30),
    _c("E150_30x30", "stiff gelatin", 150, 30, 30),
    _c("E300_30x30", "2:1 gelatin", 300, 30, 30),
    # size sweep at 50 kPa
    _c("E50_20x20", "small gel cube / sushi", 50, 20, 20),
    _c("E50_40x40", "gelatin block", 50, 40, 40),
    _c("E50_60x30", "wide slab", 50, 60, 30),
    _c("E50_30x60", "tall (long) block", 50, 30, 60),
    _c("E50_60x60", "large block", 50, 60, 60),
    # size sweep at 15 kPa
    _c("E15_20x20", "small soft tofu", 15, 20, 20),
    _c("E15_60x60", "large soft tofu", 15, 60, 60),
    # corners
    _c("E300_40x20", "stiff thin gel", 300, 40, 20),
    _c("E5_60x40", "large silken tofu", 5, 60, 40),
    # held out from the lumped law's fit (mechanics.fragile.contact.HELD_OUT_CASES lists all held-out ones)
    _c("E100_25x25", "stiff gel cube", 100, 25, 25),
    _c("E30_50x35", "tofu block", 30, 50, 35),
    _c("E8_40x30", "silken tofu slab", 8, 40, 30),
    _c("E200_50x30", "stiff gelatin slab", 200, 50, 30),
    # the initial pressure the planner chooses (1-6 kPa): the law was fitted at 3 kPa only
    FECase("E50_30x30_p1", "food gel, p0 1 kPa", 50e3, 0.03, 0.03, p0=1e3),
    FECase("E50_30x30_p6", "food gel, p0 6 kPa", 50e3, 0.03, 0.03, p0=6e3),
    # faces narrower than the bag (22 mm across): paper 1's chip, origami and sushi at their class sizes
    # (PAPER_SIZES_MM; the face as the circle of its area, the half-length as the height), modulus and Poisson
    # ratio of PAPER_OBJECTS; held out from the fit (brief fragile-small)
    FECase("E40_14x10", "potato chip 15 x 10 mm face", 40e3, 13.82e-3, 10e-3, nu=0.3, strokes=_narrow_strokes(9.5)),
    FECase("E20_17x15", "origami 15 x 15 mm face", 20e3, 16.93e-3, 15e-3, nu=0.3, strokes=_narrow_strokes(14.0)),
    FECase("E30_18x22", "sushi 18 x 14 mm face", 30e3, 17.91e-3, 22.5e-3, nu=0.35, strokes=_narrow_strokes(20.0)),
    # the chip and origami faces at an end of their classes' moduli (FOOD_CLASSES: chip 20-100, origami 5-60 kPa)
    FECase("E100_14x10", "stiff potato chip face", 100e3, 13.82e-3, 10e-3, nu=0.3, strokes=_narrow_strokes(8.0)),
    FECase("E5_17x15", "soft origami face", 5e3, 16.93e-3, 15e-3, nu=0.3, strokes=_narrow_strokes(14.0)),
)


def case_named(name: str) -> FECase:
    for c in CASES:
        if c.name == name:
            return c
    raise InvalidInput(f"FE case {name!r}: expected one of {', '.join(c.name for c in CASES)}", key="case", value=name)


def _entry(case: FECase, curve: FECurve) -> dict[str, Any]:
    ok = curve.valid
    fit = knee_fit(curve.strokes[ok], curve.pressure[ok])
    return {
        "case": asdict(case),
        "curve": curve.to_dict(),
        "cp_knee_m": _f(change_point(curve.strokes[ok], curve.pressure[ok], "knee")),
        "cp_slope90_m": _f(change_point(curve.strokes[ok], curve.pressure[ok], "slope90")),
        "cp_flattest_m": _f(change_point(curve.strokes[ok], curve.pressure[ok], "flattest")),
        "plateau_slope_pa_per_m": _f(fit.plateau_slope),
        "knee_fit_rms_pa": _f(fit.rms),
    }


def _f(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def generate_table(
    cases: tuple[FECase, ...] = CASES,
    path: Path | str | None = DATA_FILE,
    *,
    mesh: FEMesh | None = None,
    contact: FEContact | None = None,
    cache: Any = True,
    compute: bool = True,
) -> dict[str, Any]:
    """Run every case (cached) and write the table to ``path`` (None: do not write). Returns the table.
    ``compute=False`` takes only the cases already in the cache (the others are listed as ``missing``)."""
    from graspopt.validation.fe.fingertip import FENotCached

    table: dict[str, Any] = {
        "model": MODEL_VERSION,
        "fingertip": asdict(FEFingertip()),
        "mesh": asdict(mesh or FEMesh()),
        "contact": asdict(contact or FEContact()),
        "cases": {},
        "missing": [],
    }
    t0 = time.perf_counter()
    for c in cases:
        try:
            curve = c.curve(mesh=mesh, contact=contact, cache=cache, compute=compute)
        except FENotCached:
            table["missing"].append(c.name)
            continue
        table["cases"][c.name] = _entry(c, curve)
        log.info("FE case %s done (%.0f s so far)", c.name, time.perf_counter() - t0)
    if path is not None:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(table, indent=1))
    return table


#: the membrane whose free-bag volume stiffness dp/dV at 3 kPa equals the lumped model's K / V0 (13 kPa /
#: 2.79 ml = 4.66 kPa/ml): 0.2 mm of a 0.82 MPa rubber (bisection with :func:`fe_inflation`, 1.00 +- 0.01)
K_MATCHED_FINGERTIP = FEFingertip(membrane_thickness=0.2e-3, membrane_E=0.82e6)
K_MATCHED_MESH = FEMesh(h_membrane=0.4e-3)

#: sensitivity variants: (name, case, what changes); each is compared with the same case's default curve
#: over the default strokes (0.5-15 mm; the mesh convergence runs over 1-8 mm)
SENSITIVITY: tuple[tuple[str, str, str], ...] = (
    *((f"{c}:friction=none", c, "friction=none") for c in ("E5_30x30", "E50_30x30", "E300_30x30")),
    *((f"{c}:friction=stick", c, "friction=stick") for c in ("E5_30x30", "E50_30x30", "E300_30x30")),
    *((f"{c}:nu=0.49", c, "nu=0.49") for c in ("E15_30x30", "E50_30x30")),
    *((f"{c}:mesh/2", c, "mesh/2") for c in ("E5_30x30", "E50_30x30")),
    *(
        (f"{c}:membrane=K-matched", c, "membrane=K-matched")
        for c in ("E5_30x30", "E50_30x30", "E300_30x30", "E50_20x20")
    ),
)


def _variant(case: FECase, what: str, cache: Any, compute: bool = True) -> tuple[FECurve, FECurve]:
    """(default curve, variant curve) of ``case`` over the default strokes."""
    from dataclasses import replace

    kw = {"cache": cache, "compute": compute}
    base_case = replace(case, strokes=DEFAULT_STROKES_M)
    if what == "mesh/2":  # a shorter run: the refined mesh costs ~4x
        conv_case = replace(case, strokes=CONVERGENCE_STROKES_M)
        return conv_case.curve(**kw), conv_case.curve(mesh=FEMesh().refined(2.0), **kw)
    base = base_case.curve(**kw)
    if what.startswith("friction="):
        return base, base_case.curve(contact=FEContact(friction=what.split("=")[1]), **kw)
    if what == "nu=0.49":
        return base, replace(base_case, nu=0.49).curve(**kw)
    if what == "membrane=K-matched":
        return base, base_case.curve(fingertip=K_MATCHED_FINGERTIP, mesh=K_MATCHED_MESH, **kw)
    raise InvalidInput(f"sensitivity variant {what!r}: unknown")


def generate_sensitivity(
    path: Path | str | None = SENSITIVITY_FILE, cache: Any = True, compute: bool = True
) -> dict[str, Any]:
    """Run the :data:`SENSITIVITY` variants (cached) and write them (with their default curves) to ``path``.
    ``compute=False`` takes only the variants already in the cache (the others are listed as ``missing``)."""
    from graspopt.validation.fe.fingertip import FENotCached

    out: dict[str, Any] = {"model": MODEL_VERSION, "variants": {}, "missing": []}
    for name, case_name, what in SENSITIVITY:
        case = case_named(case_name)
        try:
            base, var = _variant(case, what, cache, compute)
        except FENotCached:
            out["missing"].append(name)
            continue
        q = base.strokes
        pb, pv = base.pressure_at(q), var.pressure_at(q)
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = (pv - pb) / pb
        out["variants"][name] = {
            "case": case_name,
            "change": what,
            "strokes_m": [float(v) for v in q],
            "pressure_default_pa": pb.tolist(),
            "pressure_variant_pa": pv.tolist(),
            "max_abs_rel_change": _f(float(np.nanmax(np.abs(rel)))) if np.any(np.isfinite(rel)) else None,
            "cp_knee_default_m": _f(base.change_point("knee")),
            "cp_knee_variant_m": _f(var.change_point("knee")),
            "cp_slope90_default_m": _f(base.change_point("slope90")),
            "cp_slope90_variant_m": _f(var.change_point("slope90")),
            "cost_default_s": base.meta.get("cost_s"),
            "cost_variant_s": var.meta.get("cost_s"),
            "ndof_default": base.meta.get("ndof"),
            "ndof_variant": var.meta.get("ndof"),
            "variant_curve": var.to_dict(),
        }
    if path is not None:
        Path(path).write_text(json.dumps(out, indent=1))
    return out


def load_table(path: Path | str = DATA_FILE) -> dict[str, Any]:
    """The shipped table (``cases`` by name, each with ``case``, ``curve`` (:meth:`FECurve.from_dict`), CPs)."""
    p = Path(path)
    if not p.is_file():
        raise InvalidInput(f"{p}: no FE case table (regenerate with python -m graspopt.validation.fe.cases)")
    return json.loads(p.read_text())


def table_curves(table: dict[str, Any] | None = None) -> dict[str, tuple[FECase, FECurve]]:
    """``{name: (case, curve)}`` from a table (default: the shipped one)."""
    t = table or load_table()
    out = {}
    for name, e in t["cases"].items():
        d = dict(e["case"])
        d["strokes"] = tuple(d["strokes"])
        out[name] = (FECase(**d), FECurve.from_dict(e["curve"]))
    return out


if __name__ == "__main__":  # regenerate the shipped tables
    logging.basicConfig(level=logging.INFO)
    generate_table()
    generate_sensitivity()
