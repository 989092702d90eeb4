"""Fit the lumped block law's constants (:data:`graspopt.mechanics.fragile.contact.FE_FIT`) on FE cases.

``python -m graspopt.validation.fe.fit`` refits on :data:`~graspopt.mechanics.fragile.contact.TRAINING_CASES` of the
shipped table, starting from the shipped constants, and prints the vector in the fit's units (mm, kPa). Residuals
per training case, over its valid strokes: log pressure (weight 1), log patch radius and log pole depth (0.3 each:
the FE's own fields, so the law's parts stay physical), log slope ``dp/ds`` between strokes (1) and the log of a
smooth knee (8: the soft-min over the knee scan of :func:`graspopt.validation.fe.cp.knee_fit`, weights ``exp(-(sse -
min) / (0.05 min))``, so the CP enters the least squares continuously). ``scipy.optimize.least_squares`` (TRF,
bounds below). Measured: about 2 CPU-minutes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["fit_constants", "LOWER", "UPPER", "soft_knee"]

#: bounds of the fit vector (k_v kPa/mm^3, p_h kPa, k_r, c_wrap, c_flat, phi, delta_m mm, alpha, lam, beta, n, a_max mm)
LOWER = (1e-3, 0.5, 0.0, 0.1, 0.1, 0.3, 1e-3, 0.3, 0.0, 0.0, 0.0, 8.0)
UPPER = (0.2, 500.0, 30.0, 2.0, 2.0, 1.2, 3.0, 3.0, 3.0, 5.0, 3.0, 40.0)
_FIT_SCALE = np.array([1e12, 1e3, 1, 1, 1, 1, 1e-3, 1, 1, 1, 1, 1e-3])  # fit units -> SI


def soft_knee(s: np.ndarray, p: np.ndarray, n_grid: int = 200, tau: float = 0.05) -> float:
    """A smooth knee: the knee scan's strokes weighted by ``exp(-(sse - min) / (tau min))``."""
    ks = np.linspace(s[1], s[-1], n_grid)
    q = np.where(s[None, :] <= ks[:, None], s[None, :] ** 2, 2 * ks[:, None] * s[None, :] - ks[:, None] ** 2)
    a = np.stack([np.ones_like(q), np.broadcast_to(s, q.shape), q], axis=2)
    c = np.linalg.solve(np.einsum("kni,knj->kij", a, a), np.einsum("kni,n->ki", a, p)[..., None])[..., 0]
    sse = np.sum((np.einsum("kni,ki->kn", a, c) - p) ** 2, axis=1)
    w = np.exp(-(sse - sse.min()) / (tau * sse.min() + 1e-300))
    return float(np.sum(w * ks) / np.sum(w))


def fit_constants(table: dict[str, Any] | None = None, cases: tuple[str, ...] | None = None, start: Any = None):
    """Least-squares constants (module docstring); returns ``(ContactConstants, vector in fit units, cost)``."""
    from dataclasses import astuple

    from scipy.optimize import least_squares

    from graspopt.mechanics.fragile.contact import FE_FIT, TRAINING_CASES, ContactConstants, block_contact
    from graspopt.validation.fe.cases import table_curves

    curves = table_curves(table)
    names = cases or TRAINING_CASES
    x0 = np.asarray(start if start is not None else np.asarray(astuple(FE_FIT)) / _FIT_SCALE, dtype=float)
    data = []
    for n in names:
        case, c = curves[n]
        ok = c.valid
        s = c.strokes[ok]
        knee = c.change_point("knee")
        data.append((case, s, c.pressure[ok], c.contact_radius[ok], c.pole_depth[ok], np.isfinite(knee)))

    def res(th):
        k = ContactConstants.from_fit_units(th)
        out = []
        for case, s, p, a, d, has_knee in data:
            side = case.width * np.sqrt(np.pi) / 2.0
            m = block_contact(
                s,
                youngs_modulus=case.E,
                poisson_ratio=case.nu,
                face_diameter=2.0 * np.sqrt(side * side / np.pi),
                half_length=case.height,
                radius=0.011,
                p0=case.p0,
                constants=k,
            )
            pm = m["pressure"]
            out += [np.log(pm / p), 0.3 * np.log(m["radius"] / a), 0.3 * np.log(np.maximum(m["invasion"], 1e-9) / d)]
            out.append(np.log(np.maximum(np.diff(pm), 1e-9) / np.maximum(np.diff(p), 1e-9)))
            if has_knee:
                out.append(np.array([8.0 * np.log(soft_knee(s, pm) / soft_knee(s, p))]))
        return np.concatenate(out)

    sol = least_squares(res, np.clip(x0, LOWER, UPPER), bounds=(LOWER, UPPER), x_scale="jac")
    return ContactConstants.from_fit_units(sol.x), sol.x, float(sol.cost)


if __name__ == "__main__":
    _, vec, cost = fit_constants()
    print("FE_FIT (fit units):", [float(f"{v:.5g}") for v in vec], "cost", cost)
