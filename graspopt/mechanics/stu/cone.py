"""A sealed cup's contact cone: which wrenches a cup transmits before it slides, tilts or lets go (issue 23 point 3).

A cup's wrench in its contact frame is ``(f_t1, f_t2, f_n)`` (the paper's point cup) or
``(f_t1, f_t2, f_n, τ_t1, τ_t2, τ_n)`` (the ring cup of rim radius r), ``f_n`` the net normal force on the object:
the rim is pressed with ``f_n + P S`` (vacuum P on the cup area S). Each *mode* of a cone is a second-order cone
``‖scale ∘ w[comps]‖ <= coef (f_n + P S)``; a cup holds while every mode of its cone does.

- **point**: friction only, ``‖(f_t1, f_t2)‖ <= μ (f_n + P S)``.
- **ring, pooled** (the default, ``ring_cone = "pooled"``): one elliptic cone over friction, torsion and rim bending,
  ``(f_t/μ)² + (τ_n/(μ r))² + (τ_t/(r/2))² <= (f_n + P S)²``, which is MuJoCo's elliptic cone of a ``condim = 6``
  contact with friction ``(μ, μ r, r/2)``: the validation scene's (:mod:`graspopt.validation.mujoco.stu_scene`), so
  the certificate and the engine's first slip are one model. Written as the planner's mode:
  ``‖(f_t1, f_t2, τ_n/r, (2μ/r) τ_t1, (2μ/r) τ_t2)‖ <= μ (f_n + P S)``.
- **ring, separate** (``ring_cone = "separate"``, an option): friction with torsion
  ``‖(f_t1, f_t2, τ_n/r)‖ <= μ (f_n + P S)`` and, apart, the seal's bending limit ``‖τ_t‖ <= (r/2)(f_n + P S)``
  (a bending moment tilts the rim pressure without changing its sum: Dex-Net 3.0's suction ring, Mahler et al.,
  2018). It contains the pooled cone (by up to √2 where friction and bending are both near their bounds), and it is
  *not* what the engine computes: on a held-out 120.4 mm ball its certificate sat 6 % above MuJoCo's first slip.
"""

from __future__ import annotations

import numpy as np

from graspopt.io.specs.stu import RING_CONES

__all__ = ["RING_CONES", "DEFAULT_RING_CONE", "cone_modes", "cone_margins", "vacuum_to_hold"]

#: the ring cup's cone forms (module docstring, the task key ``ring_cone``); the first is the default
DEFAULT_RING_CONE = RING_CONES[0]


def cone_modes(nw: int, cup_radius: float, mu: float, ring_cone: str = DEFAULT_RING_CONE) -> dict[str, tuple]:
    """The cone's modes ``{name: (components, scales, coef_n)}`` (module docstring) for cups of ``nw`` wrench
    components (3: point, 6: ring) and rim radius ``cup_radius`` [m] at friction ``mu``."""
    if nw == 3:
        return {"friction": ((0, 1), np.array([1.0, 1.0]), mu)}
    if ring_cone not in RING_CONES:
        raise ValueError(f"ring_cone = {ring_cone!r}: expected one of {RING_CONES}")
    r = float(cup_radius)
    if ring_cone == "pooled":
        k = 2.0 * mu / r
        return {"friction": ((0, 1, 5, 3, 4), np.array([1.0, 1.0, 1.0 / r, k, k]), mu)}
    return {"friction": ((0, 1, 5), np.array([1.0, 1.0, 1.0 / r]), mu), "rim": ((3, 4), np.array([1.0, 1.0]), 0.5 * r)}


def cone_margins(w: np.ndarray, suction: float, modes: dict[str, tuple]) -> np.ndarray:
    """Per cup, the least over the modes of ``coef (f_n + P S) - ‖scale ∘ w[comps]‖`` [N, or N m for the rim]:
    negative where the cup slides, tilts or lets go. ``w`` (m, nw) cup wrenches, ``suction`` = P S [N]."""
    w = np.atleast_2d(np.asarray(w, dtype=float))
    press = w[:, 2] + suction
    out = np.full(w.shape[0], np.inf)
    for comps, scale, coef in modes.values():
        out = np.minimum(out, coef * press - np.linalg.norm(w[:, list(comps)] * scale, axis=1))
    return out


def vacuum_to_hold(w: np.ndarray, cup_area: float, modes: dict[str, tuple]) -> float:
    """The least vacuum [Pa] at which every cup of ``w`` (m, nw) lies inside every mode of its cone (may be < 0)."""
    w = np.atleast_2d(np.asarray(w, dtype=float))
    need = -np.inf
    for comps, scale, coef in modes.values():
        need = max(need, float(np.max((np.linalg.norm(w[:, list(comps)] * scale, axis=1) / coef - w[:, 2]) / cup_area)))
    return need
