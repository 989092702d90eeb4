"""The bag alone on rigid flat punches: the FE study behind the block law's drape (issue 22, points 1-2).

The FE fingertip of :mod:`graspopt.validation.fe.fingertip` (neo-Hookean membrane, incompressible oil, p0 3 kPa,
Coulomb friction 0.8) pressed on a 2 GPa cylinder (a rigid flat: the pole sinks < 20 um, ``tests/test_fe_fingertip.py``)
of diameter :data:`PUNCH_WIDTHS_MM`, 8 mm tall: the stroke is the bag's flattening ``delta``. Stored in
``data/punch.json`` (``python -m graspopt.validation.fe.punch`` regenerates it: 11-20 s of wall clock per punch).

Measured: up to coverage (the patch reaching the face's edge) every punch gives the wide punch's pressure; past
it the pressure keeps rising almost as on a wide face (13.8 mm punch at 4.5 mm: 42.0 kPa against 50.5 kPa on
30 mm; 8 mm punch 25.5 kPa) while a bag whose displaced volume stops at ``pi b^2 delta`` (the block law before
the drape) falls to 0.21-0.44 of it: the membrane draped over the edge keeps pushing oil. The load on the
face's edge: ``F / (p pi b^2)`` reaches 1.5 at 4.5 mm on the 13.8 mm punch and 2.5 at 11.5 mm (Pascal alone is 1).

:func:`fit_drape` fits the block law's drape (``drape_vol``, ``drape_pow``; ``contact.DRAPE_FIT``) on this
study alone: the law's ``p(delta; W) / p(delta; 30 mm)`` against the FE's, punches 8-20 mm, ``delta <= 6 mm``
(the block cases' flattening stays below 5.4 mm).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PUNCH_WIDTHS_MM", "PUNCH_FILE", "run_punch", "generate_punch_table", "load_punch", "fit_drape"]

PUNCH_WIDTHS_MM = (8.0, 11.0, 13.82, 16.93, 20.0, 30.0)
PUNCH_FILE = Path(__file__).resolve().parent / "data" / "punch.json"
PUNCH_STROKES_M = tuple(round(0.5e-3 * k, 7) for k in range(1, 25))  # 0.5 .. 12 mm
RIGID_E_PA, PUNCH_HEIGHT_M, PUNCH_P0_PA = 2e9, 0.008, 3e3


def run_punch(width_mm: float, *, cache: Any = True, compute: bool = True):
    """The FE curve of the fingertip on a rigid punch ``width_mm`` across (module docstring)."""
    from graspopt.validation.fe.fingertip import FEMesh, fe_fingertip_curve

    return fe_fingertip_curve(
        RIGID_E_PA,
        0.3,
        width_mm * 1e-3,
        PUNCH_HEIGHT_M,
        PUNCH_P0_PA,
        PUNCH_STROKES_M,
        mesh=FEMesh(h_block=2e-3),
        cache=cache,
        compute=compute,
    )


def generate_punch_table(path: Path | str | None = PUNCH_FILE, **kw: Any) -> dict[str, Any]:
    table = {f"{w:g}": run_punch(w, **kw).to_dict() for w in PUNCH_WIDTHS_MM}
    if path is not None:
        Path(path).write_text(json.dumps(table))
    return table


def load_punch(path: Path | str = PUNCH_FILE) -> dict[float, dict[str, np.ndarray]]:
    """``{width_mm: {strokes, pressure, force, contact_radius}}`` (SI arrays) of the stored study."""
    raw = json.loads(Path(path).read_text())
    keys = ("strokes", "pressure", "force", "contact_radius")
    return {float(w): {k: np.asarray(d[k], dtype=float) for k in keys} for w, d in raw.items()}


def law_on_punch(width_mm: float, strokes_m: Any, constants: Any = None) -> dict[str, np.ndarray]:
    """The block law on the same rigid punch (the FE's modulus, height and p0)."""
    from graspopt.mechanics.fragile.contact import FE_FIT, block_contact

    return block_contact(
        strokes_m,
        youngs_modulus=RIGID_E_PA,
        poisson_ratio=0.3,
        face_diameter=width_mm * 1e-3,
        half_length=PUNCH_HEIGHT_M,
        radius=0.011,
        p0=PUNCH_P0_PA,
        constants=constants or FE_FIT,
    )


def fit_drape(max_stroke_m: float = 6e-3, ref_mm: float = 30.0) -> tuple[np.ndarray, float]:
    """Least squares of ``log(p_law(W) / p_law(ref)) - log(p_FE(W) / p_FE(ref))`` over the narrower punches and
    strokes up to ``max_stroke_m``, in (``drape_vol``, ``drape_pow``); returns ((drape_vol, 0, drape_pow), rms)."""
    from scipy.optimize import least_squares

    from graspopt.mechanics.fragile.contact import FE_FIT

    study = load_punch()
    ref = study.pop(ref_mm)
    k = ref["strokes"] <= max_stroke_m + 1e-12
    s = ref["strokes"][k]

    def res(th):
        c = dataclasses.replace(FE_FIT, drape_vol=th[0], drape_force=0.0, drape_pow=th[1])
        pr = law_on_punch(ref_mm, s, c)["pressure"]
        out = [
            np.log(law_on_punch(w, s, c)["pressure"] / pr) - np.log(d["pressure"][k] / ref["pressure"][k])
            for w, d in study.items()
        ]
        return np.concatenate(out)

    sol = least_squares(res, [0.7, 0.5], bounds=([0.0, 0.0], [3.0, 12.0]))
    return np.array([sol.x[0], 0.0, sol.x[1]]), float(np.sqrt(np.mean(sol.fun**2)))


if __name__ == "__main__":
    generate_punch_table()
    vec, rms = fit_drape()
    print("DRAPE_FIT", [float(f"{v:.5g}") for v in vec], "rms", rms)
