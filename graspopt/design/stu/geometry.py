"""STU geometry study: size ratio R_max^BOHE / R^SOHE against holding force, and its Pareto front.

The physics and its reading of the OCR'd paper are :mod:`graspopt.mechanics.stu.geometry` (paper 3, eqs. (1)–(18));
this module evaluates the *same* equations on arrays of designs at once (numpy, no Python loop per
design), which the tests check against that module's scalar functions to 1e-12.

**Model: the paper's forces-only simplification, a screening model** (``method = "paper"``; ``moment_balance =
false`` in planner terms). The holding force here is the closed forms' (or, ``method = "socp"``, the planar
contacts' SOCP with the push free per direction): one contact per cup set in the finger plane, forces balanced,
moments not. It ranks geometries the way the paper does and is labelled so in the outputs; it is not the planner's
certificate, and it is optimistic. With moments balanced that planar model holds no lateral F2 at all (every
contact lies below the centre on one side, so the friction along x cannot cancel its own moment): full equilibrium
needs the 3-D hand with finger statics (:mod:`graspopt.mechanics.stu.statics`): ``method = "statics"``
(:mod:`graspopt.design.stu.statics`), the study's default (``problems/studies/stu_geometry.toml``; the paper's
forms on the same grid are ``stu_geometry_paper.toml``).
The size ratio is geometry only and the same in every model.

Per design (all arrays of shape ``(n,)``, SI):

- ``R_max^BOHE`` (eq. 2), ``R_min^BOHE`` (eq. 3);
- ``beta`` from eq. (4) (``r = 2 l_x2/(theta + beta)``, residual
  ``s/2 - r cos(theta/2) + r cos(beta/2) - (l - l_x2) sin(beta/2)``), solved by a safeguarded Newton
  iteration on a bracket; ``R^SOHE = l_end tan(beta/2)`` (eq. 5); ``alpha = 2 arctan(r/(l - l_x2))`` (14);
- the holding force. For each object (friction ``mu``) and each of the three sizes the paper tests
  (Sec. 4: BOHE at ``R_max^BOHE`` and at ``R_min^BOHE``, SOHE at ``R^SOHE``), with the cup sets at
  angles ``phi_i`` (eqs. 8–9; BOHE wrap ``l_x = l_end`` at R_max, ``l_x = R theta/2`` at R_min; SOHE one
  set per tip at ``alpha/2``), let ``u = mu Σcos phi_i``, ``v = Σ sin phi_i``, ``q = 2 P S`` (pull of one
  set, ``S = pi r_cup²``) and ``a = u (F_N + q)``, ``b = v (F_N - q)``. Then eq. (11)/(16) is
  ``F1 = 2 (a - b)`` and eq. (13)/(18) is ``F2 = 2 sqrt((a - b)(a + b))``. The grasp has one push
  ``F_N`` per set (the tendon), chosen in ``[0, F_N,max]``; the *holding force* of a case is
  ``max_{F_N} min(F1, F2)``, and of a design the least over cases and objects. ``min(F1, F2)`` is
  ``F1`` where ``F_N >= q`` and ``F2`` where ``F_N <= q``, and is concave in ``F_N`` (F2 is twice the
  geometric mean of two affine functions), so the maximiser is closed-form: ``F_N = F_N,max`` if
  ``u > v`` (friction outgrows the ejecting push) else ``min(F_N,max, q)``. Where ``a + b < 0`` the
  lateral force has no real value (friction cannot carry the push) and the case holds 0 N.

  SOHE: the tips touch each other, so the paper puts the push on the object at ~0 (Sec. 4.2); the
  default ``sohe_normal_force_max_n = 0`` follows it.

Feasibility (a design that violates these is recorded with ``feasible = 0`` and no objectives):
the tip cup fits on the finger, ``l_end >= k_end r_cup``; neighbouring sets do not overlap,
``pitch >= k_pitch r_cup``; every set is on the finger, ``l_end + (n - 1) pitch < l``; the root bend
leaves a finger, ``l_end + l_x2 < l``; the BOHE wrap at R_min fits, ``R_min theta/2 <= l``; the tip cup
can seal on the smallest SOHE object, ``R^SOHE >= k_seal r_cup`` (the paper holds R = 4 mm with our
5 mm cups; Table 2 at the default l_x2 has 3.99 mm, so ``k_seal = 0.79`` keeps designs no bolder than
the paper's own; without it the ratio grows
without bound as ``l_end -> 0`` while the holding force does not change). A design
for which eq. (4) has no root (the tips cannot meet) *fails* with that error.

The study's file sections (``[design]``, ``[settings]``, ``[[objects]]``) and its evaluator are in
:mod:`graspopt.design.stu.study`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from graspopt.io.specs.grippers import ROOT_BEND_LENGTH_MM

__all__ = [
    "Designs",
    "closed_forms",
    "feasibility_rows",
    "infeasibility",
    "sohe_beta",
    "arc_sums",
    "case_holding",
    "pareto_front",
    "TABLE2",
    "ROOT_BEND_LENGTH_MM",
]

log = logging.getLogger(__name__)
Array = NDArray[np.float64]


#: Table 2 (s, theta, l, l_end) with the default l_x2 (7 mm) and the cups of Sec. 2.1 / STUHandSpec [SI].
TABLE2 = {
    "s": 0.035,
    "theta": 2.093,
    "length": 0.100,
    "l_end": 0.018,
    "root_bend_length": ROOT_BEND_LENGTH_MM * 1e-3,
    "cup_sets": 4.0,
    "cup_radius": 0.005,
    "cup_pitch": 0.016,
}


# ------------------------------------------------------------------ vectorised closed forms


def _a(x: Any) -> Array:
    return np.asarray(x, dtype=float)


def sohe_beta(
    s: Array, theta: Array, length: Array, lx2: Array, *, tol: float = 1e-14, max_iter: int = 60
) -> tuple[Array, NDArray[np.bool_]]:
    """Tip angle ``beta`` [rad] of eq. (4) for every design; returns ``(beta, ok)``, shapes ``(n,)``.

        Residual ``g(b) = s/2 - r cos(theta/2) + r cos(b/2) - (l - l_x2) sin(b/2)``, ``r = 2 l_x2/(theta + b)``,
        bracketed on ``(0, pi)`` like :func:`graspopt.mechanics.stu.geometry.sohe_tip_angle`; ``ok`` is False where
        ``g`` has the same sign at both ends (the tips cannot meet). Newton steps that leave the bracket
        are replaced by bisection; iterations stop when every step is below ``tol`` rad (Newton converges
    quadratically, so the last step leaves an error far below ``tol``).
    """
    s, theta, length, lx2 = np.broadcast_arrays(_a(s), _a(theta), _a(length), _a(lx2))
    half_s = 0.5 * s
    ch = np.cos(0.5 * theta)
    L = length - lx2

    def g_dg(b: Array) -> tuple[Array, Array]:
        inv = 1.0 / (theta + b)
        r = 2.0 * lx2 * inv
        c, sn = np.cos(0.5 * b), np.sin(0.5 * b)
        g = half_s - r * ch + r * c - L * sn
        dg = -r * inv * (c - ch) - 0.5 * r * sn - 0.5 * L * c
        return g, dg

    lo = np.full(s.shape, 1e-12)
    hi = np.full(s.shape, math.pi - 1e-12)
    # g(0+) = s/2 + r(0) (1 - cos(theta/2)) > 0 for every design: only the upper end needs evaluating
    ghi, _ = g_dg(hi)
    ok = (ghi <= 0) & np.isfinite(ghi)
    # start: the tips meet when the straight fingers reach the axis, sin(b/2) ~ (s/2)/(l - l_x2)
    b = np.clip(2.0 * np.arcsin(np.clip(half_s / np.maximum(L, 1e-12), 0.0, 1.0)), 1e-6, math.pi - 1e-6)
    for _ in range(max_iter):
        g, dg = g_dg(b)
        left = g > 0  # g decreases through the root: the root is above b
        lo = np.where(left, b, lo)
        hi = np.where(left, hi, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            nb = b - g / dg
        bad = ~np.isfinite(nb) | (nb < lo) | (nb > hi)
        nb = np.where(bad, 0.5 * (lo + hi), nb)
        step = np.abs(nb - b)
        b = nb
        if not np.any((step > tol) & ok):
            break
    return np.where(ok, b, np.nan), ok


def arc_sums(a0: Array, dphi: Array, n: Array) -> tuple[Array, Array]:
    """``(Σ cos(a0 - i dphi), Σ sin(a0 - i dphi))`` for ``i = 0..n-1`` (n per design), closed form.

    ``Σ cos(a0 - iΔ) = [sin(nΔ/2)/sin(Δ/2)] cos(a0 - (n-1)Δ/2)`` (and sin alike); ``Δ -> 0`` gives n.
    """
    a0, dphi, n = np.broadcast_arrays(_a(a0), _a(dphi), _a(n))
    half = 0.5 * dphi
    small = np.abs(half) < 1e-8
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(small, n, np.sin(n * half) / np.where(small, 1.0, np.sin(half)))
    mid = a0 - (n - 1.0) * half
    return k * np.cos(mid), k * np.sin(mid)


def case_holding(u: Array, v: Array, q: Array, fn_max: Array) -> tuple[Array, Array]:
    """``max over 0 <= F_N <= fn_max of min(F1, F2)`` for sums ``u = mu Σcos``, ``v = Σsin``, pull ``q``.

    Returns ``(hold, fn)`` [N]: the holding force and the push that attains it (see the module
    docstring). With ``a = u (F_N + q)``, ``b = v (F_N - q)``: ``min(F1, F2) = F1 = 2(a - b)`` where
    ``b >= 0`` and ``F2 = 2 sqrt((a - b)(a + b))`` where ``b < 0``; a negative value or a lateral force
    with no real value (``(a - b)(a + b) < 0``) holds 0 N.
    """
    fn = np.where(u > v, fn_max, np.minimum(fn_max, q))
    a = u * (fn + q)
    b = v * (fn - q)
    amb = a - b
    hold = np.where(b >= 0, 2.0 * np.maximum(amb, 0.0), 2.0 * np.sqrt(np.maximum(amb * (a + b), 0.0)))
    return hold, fn


@dataclass
class Designs:
    """Closed-form results for ``n`` designs [SI; shapes ``(n,)``; ``*_cases`` ``(3, m, n)`` for m objects].

    Case order: 0 BOHE at R_max, 1 BOHE at R_min, 2 SOHE at R^SOHE. ``fn_cases`` is the chosen push.
    """

    r_max_bohe: Array
    r_min_bohe: Array
    r_sohe: Array
    beta: Array
    alpha: Array
    size_ratio: Array
    hold_cases: Array
    fn_cases: Array
    holding: Array
    feasible: NDArray[np.bool_]
    solvable: NDArray[np.bool_]


#: designs per block: numpy temporaries of this size stay in cache (10x faster than one huge array)
BLOCK = 8192

_KEYS = ("s", "theta", "length", "l_end", "root_bend_length", "cup_sets", "cup_radius", "cup_pitch")


def closed_forms(
    p: Mapping[str, Any],
    mus: Sequence[float],
    *,
    vacuum: float,
    fn_max: float,
    fn_max_sohe: float,
    k_end: float = 1.0,
    k_pitch: float = 2.0,
    k_seal: float = 0.0,
    per_object: bool = False,
) -> Designs:
    """Vectorised STU closed forms for designs ``p`` (SI arrays keyed like :class:`~graspopt.design.stu.study.STUDesignSpec` fields)
    against objects of friction ``mus`` at vacuum magnitude ``vacuum`` [Pa]. Works in blocks of
    :data:`BLOCK` designs; every design's result is independent of the others.

    The holding force of a case is non-decreasing in ``mu`` (``a`` grows with ``mu``, and with it F1
    and F2 at every push), so the least over the objects is the value at the smallest ``mu``: only that
    one is computed unless ``per_object`` (then ``*_cases`` have one column per object)."""
    mus = list(mus) if per_object else [min(mus)]
    arrs = np.broadcast_arrays(*(np.atleast_1d(_a(p[k])) for k in _KEYS))
    n_all = arrs[0].shape[0]
    parts = [
        _closed_block(
            *(a[i : i + BLOCK] for a in arrs),
            np.asarray(mus, dtype=float).ravel(),
            vacuum,
            fn_max,
            fn_max_sohe,
            k_end,
            k_pitch,
            k_seal,
        )
        for i in range(0, n_all, BLOCK)
    ]
    if len(parts) == 1:
        return parts[0]
    return Designs(*(np.concatenate([getattr(d, f) for d in parts], axis=-1) for f in Designs.__dataclass_fields__))


def infeasibility(
    p: Mapping[str, Any], *, k_end: float = 1.0, k_pitch: float = 2.0, k_seal: float = 0.0, r_sohe: float = math.inf
) -> str:
    """Why one design (SI scalars) fails the feasibility checks (``""`` if it does not)."""
    s, theta, length, l_end, lx2, n, rc, pitch = (float(np.ravel(p[k])[0]) for k in _KEYS)
    r_min = (s + 2.0 * length * math.sin(theta / 2)) / (2.0 * math.cos(theta / 2) + theta * math.sin(theta / 2))
    checks = (
        (l_end < k_end * rc, f"l_end < {k_end:g} cup radii"),
        (pitch < k_pitch * rc, f"cup pitch < {k_pitch:g} cup radii"),
        (l_end + (n - 1.0) * pitch >= length, "cups beyond the finger root"),
        (l_end + lx2 >= length, "l_end + root bend >= finger length"),
        (r_min * theta / 2 > length, "BOHE wrap at R_min longer than the finger"),
        (r_sohe < k_seal * rc, f"R^SOHE < {k_seal:g} cup radii (the tip cup cannot seal)"),
    )
    return "; ".join(msg for bad, msg in checks if bad)


def _closed_block(
    s: Array,
    theta: Array,
    length: Array,
    l_end: Array,
    lx2: Array,
    n: Array,
    rc: Array,
    pitch: Array,
    mus: Array,
    vacuum: float,
    fn_max: float,
    fn_max_sohe: float,
    k_end: float,
    k_pitch: float,
    k_seal: float,
) -> Designs:
    h = 0.5 * theta
    sh, ch = np.sin(h), np.cos(h)
    th = sh / ch
    ls = s / (2.0 * sh)
    r_max = (ls + length - l_end) * th  # eq. (2)
    r_min = (s + 2.0 * length * sh) / (2.0 * ch + theta * sh)  # eq. (3)
    beta, solvable = sohe_beta(s, theta, length, lx2)
    r_sohe = l_end * np.tan(0.5 * beta)  # eq. (5)
    rr = 2.0 * lx2 / (theta + beta)
    alpha = 2.0 * np.arctan(rr / (length - lx2))  # eq. (14)
    q = 2.0 * vacuum * math.pi * rc * rc  # one set: two cups
    # BOHE angles phi_i = theta/2 - i l_x / ((n-1) R) (eqs. 8-9)
    nm1 = np.maximum(n - 1.0, 1.0)
    lx_min = r_min * h
    d_max = np.where(n > 1, l_end / (nm1 * r_max), 0.0)
    d_min = np.where(n > 1, lx_min / (nm1 * r_min), 0.0)
    c0, s0 = arc_sums(h, d_max, n)
    c1, s1 = arc_sums(h, d_min, n)
    c2, s2 = np.cos(0.5 * alpha), np.sin(0.5 * alpha)
    C = np.stack([c0, c1, c2])[:, None, :]  # (3, 1, n): cases first, designs last (contiguous)
    S = np.stack([s0, s1, s2])[:, None, :]
    fmax = np.array([fn_max, fn_max, fn_max_sohe])[:, None, None]
    hold, fn = case_holding(mus[None, :, None] * C, S, q[None, None, :], fmax)
    holding = hold.reshape(-1, len(s)).min(axis=0) if mus.size else np.full(len(s), np.nan)
    feas = (
        solvable
        & (l_end >= k_end * rc)
        & (pitch >= k_pitch * rc)
        & (l_end + (n - 1.0) * pitch < length)
        & (l_end + lx2 < length)
        & (lx_min <= length)
        & (r_sohe >= k_seal * rc)
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = r_max / r_sohe
    return Designs(r_max, r_min, r_sohe, beta, alpha, ratio, hold, fn, holding, feas, solvable)


# ------------------------------------------------------------------ Pareto front


def pareto_front(x: Array, y: Array) -> NDArray[np.int64]:
    """Indices of the points not dominated when maximising both ``x`` and ``y`` (finite values only),
    sorted by increasing ``x``. A point is dominated if another is >= in both and > in one."""
    x, y = _a(x), _a(y)
    idx = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    if idx.size == 0:
        return idx
    order = idx[np.lexsort((-y[idx], -x[idx]))]  # x descending, then y descending
    ys = y[order]
    prev = np.concatenate(([-np.inf], np.maximum.accumulate(ys)[:-1]))
    return order[ys > prev][::-1].astype(np.int64)


#: [mm] margin of :func:`feasibility_rows`, so that a solution on a constraint passes the strict closed-form checks
FEASIBILITY_EPS_MM = 1e-6


def feasibility_rows(settings: Any, rc, l_end, pitch, length, n, lx2, r_min, h, r_sohe) -> list:  # noqa: ANN001
    """The design's feasibility as NLP rows ``>= 0`` [mm] (CasADi expressions or numbers; the rules of
    :func:`closed_forms`): the end and pitch margins in cup radii, the cups on the
    finger, the SOHE root, the BOHE wrap on the finger, the SOHE seal."""
    eps = FEASIBILITY_EPS_MM
    return [
        (l_end - settings.k_end * rc) * 1e3 - eps,
        (pitch - settings.k_pitch * rc) * 1e3 - eps,
        (length - l_end - (n - 1) * pitch) * 1e3 - eps,
        (length - l_end - lx2) * 1e3 - eps,
        (length - r_min * h) * 1e3 - eps,
        (r_sohe - settings.k_seal * rc) * 1e3 - eps,
    ]
