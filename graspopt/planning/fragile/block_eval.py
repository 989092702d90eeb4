"""The robust evaluation on the FE-built block law, all class members and p0 at once (issue 22, points 1, 9).

What :func:`graspopt.planning.fragile.robust.member_table` computes member by member on the wrap law, here for
every (member, p0) curve of one geometry in a few array operations:

1. **Curves.** :func:`~graspopt.mechanics.fragile.contact.block_contact_along` solves the block law for every
   curve on one grid of pushes (:func:`push_grid`: 0.5 mm apart to 22 mm, then 1 mm to 63 mm, and the
   physical CP's strokes of the geometry), marching along the grid with a bracketed regula falsi (a few evaluations per grid point instead of 34
   halvings per push). Between grid points the law is solved again, exactly, at every pushed sample
   (:func:`exact_at`, bracketed by the grid's flattening): a cubic spline on this grid was off by up to 5.3 kPa
   at the law's kinks (the switches of its min, max and clip). tests/test_fragile_fast.py bounds both against
   :meth:`BlockPlantModel.intact_state` (measured 2e-4 Pa, 2e-9 relative).
2. **Ground truth.** The physical CP is :meth:`BlockPlantModel.physical_cp` on the same strokes (the soft knee,
   :func:`soft_knee_rows`, with the normal equations shared by every curve, and the most nearly linear point); the fracture point the first crossing of
   each criterion, on the grid and then on the exact law at 65 points of the crossing interval.
3. **The system's detector** on every planning press at once: the sensor samples (the planner's seeded noise,
   1 Pa quantum, the post-fracture drop) as one array, and the ``slope`` or ``cusum`` test vectorised over all
   rows (:func:`~graspopt.planning.fragile.fast.online_cp_indices`, tested equal to the streaming detector);
   other tests stream row by row.

Nothing is written to disk; :func:`~graspopt.planning.fragile.robust.member_table` memoises the table per
geometry in the process.
"""

from __future__ import annotations

import math

import numpy as np

from graspopt.detection import DetectorConfig
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.block import (
    _KNEE_GRID,
    CP_WINDOW,
    SOFT_KNEE_TAU,
    BlockPlantModel,
    cp_of,
    knee_scan,
    most_linear_of,
)
from graspopt.mechanics.fragile.contact import block_contact_along, block_contact_between
from graspopt.mechanics.fragile.objects import FragileObject
from graspopt.planning.fragile.fast import online_cp_indices

__all__ = ["push_grid", "knee_rows", "soft_knee_rows", "block_curves", "exact_at", "block_evaluate"]


def push_grid(x_end: float, extra=()) -> np.ndarray:
    """Pushes [m] of the curves: 0, 0.1-0.4 mm, :data:`CP_WINDOW` (0.5 mm steps to 22 mm), the pushes
    ``extra`` (the physical CP's strokes), then 1 mm steps to at least ``x_end``."""
    tail = np.arange(23, int(math.ceil(x_end * 1e3)) + 1) * 1e-3
    base = np.r_[0.0, np.arange(1, 5) * 1e-4, np.asarray(CP_WINDOW), tail]
    ex = np.asarray(extra, dtype=float).ravel()
    if ex.size:  # the extra pushes exactly, no near-duplicate of them (the march needs distinct pushes)
        base = base[np.min(np.abs(base[:, None] - ex[None, :]), axis=1) > 1e-9]
    return np.unique(np.r_[base, ex])


def knee_rows(s: np.ndarray, p: np.ndarray) -> np.ndarray:
    """:func:`graspopt.mechanics.fragile.block.knee_of` (the FE's hard knee) of every row of ``p`` (``(rows,
    len(s))``, one stroke base ``s``): the same candidate knees and the same first-strict-improvement scan
    (:func:`~graspopt.mechanics.fragile.block.knee_scan`); NaN where fewer than three strokes lie beyond."""
    s = np.asarray(s, dtype=float)
    ks, sse = knee_scan(s, p, _KNEE_GRID)
    rows = sse.shape[0]
    best, j = sse[:, 0].copy(), np.zeros(rows, dtype=int)
    for i in range(1, _KNEE_GRID):
        better = sse[:, i] < best - 1e-15 * np.maximum(1.0, best)
        best = np.where(better, sse[:, i], best)
        j = np.where(better, i, j)
    k = ks[j]
    beyond = np.sum(s[None, :] > k[:, None], axis=1)
    return np.where(beyond >= 3, k, np.nan)


def soft_knee_rows(s: np.ndarray, p: np.ndarray, tau: float = SOFT_KNEE_TAU) -> np.ndarray:
    """:func:`graspopt.mechanics.fragile.block.soft_knee_of` (the physical CP's definition) of every row of
    ``p`` (``(rows, len(s))``, one stroke base ``s``, finite)."""
    ks, sse = knee_scan(np.asarray(s, dtype=float), p, _KNEE_GRID)
    lo = sse.min(axis=1, keepdims=True)
    w = np.exp(-(sse - lo) / (tau * lo + 1e-300))
    return (w @ ks) / w.sum(axis=1)


def block_curves(template: FragileObject, ft: FluidFingertip, members, p0s, x_end: float) -> dict:
    """Every (member, p0) curve of ``template``'s geometry (rows ``i * len(p0s) + j``) on :func:`push_grid`:
    ``x``, the law's arrays ``curves`` (with ``strain``), ``cp`` and ``fracture`` [m], and what
    :func:`exact_at` needs to solve the law between grid points."""
    npz = len(p0s)
    e = np.repeat([o.youngs_modulus for o in members], npz)
    nu = np.repeat([o.poisson_ratio for o in members], npz)
    p0 = np.tile(np.asarray(p0s, dtype=float), len(members))
    ref = BlockPlantModel(template, ft)
    hl = 0.5 * template.length
    geo = dict(face_diameter=ref.face_diameter, half_length=hl, radius=ft.radius, volume_stiffness=ft.volume_stiffness)
    s = ref.cp_strokes()
    x = push_grid(x_end, s)
    cur = block_contact_along(x, youngs_modulus=e, poisson_ratio=nu, p0=p0, **geo)
    cur["strain"] = cur["invasion"] / hl
    bc = {"x": x, "curves": cur, "e": e, "nu": nu, "p0": p0, "geo": geo}
    # the physical CP: BlockPlantModel.physical_cp on its strokes (grid points)
    idx = np.searchsorted(x, s - 1e-12)
    assert np.allclose(x[idx], s, rtol=0, atol=1e-12), "CP strokes not on the push grid"
    ps = cur["pressure"][:, idx]
    cp = cp_of(soft_knee_rows(s, ps), *most_linear_of(s, ps))
    # fracture: the first crossing of each criterion (the quantities grow with the push), on the grid, then on
    # the exact law at 65 points of the crossing interval (16 um at the 1 mm steps), linear between them
    limits = {
        "stress": np.repeat([o.fracture_stress for o in members], npz),
        "strain": np.repeat([o.fracture_strain for o in members], npz),
        "force": np.repeat([o.fracture_force for o in members], npz),
    }
    xf = np.full(e.size, math.inf)
    for key, lim in limits.items():
        y = cur[key]
        above = y >= lim[:, None]
        hit = above.any(axis=1)
        k = np.argmax(above, axis=1)
        xf = np.where(hit & (k == 0), 0.0, xf)
        rr = np.flatnonzero(hit & (k > 0))
        if rr.size:
            sub = x[k[rr] - 1][:, None] + (x[k[rr]] - x[k[rr] - 1])[:, None] * np.linspace(0.0, 1.0, 65)[None, :]
            ys = exact_at(bc, sub, rr)[key]
            ys[:, -1] = y[rr, k[rr]]  # the grid point itself is above the limit
            j = np.maximum(np.argmax(ys >= lim[rr][:, None], axis=1), 1)
            n = np.arange(rr.size)
            y0, y1, x0, x1 = ys[n, j - 1], ys[n, j], sub[n, j - 1], sub[n, j]
            with np.errstate(divide="ignore", invalid="ignore"):
                fr = np.where(y1 != y0, (lim[rr] - y0) / (y1 - y0), 0.0)
            xf[rr] = np.minimum(xf[rr], x0 + np.clip(fr, 0.0, 1.0) * (x1 - x0))
    bc["cp"], bc["fracture"] = cp, xf
    return bc


def exact_at(bc: dict, xq: np.ndarray, rows=None, where=None) -> dict[str, np.ndarray]:
    """The law of the curves ``rows`` (default all) of :func:`block_curves` ``bc`` at pushes ``xq`` (``(len(rows),
    k)``, or 1-D shared by every row), solved exactly between grid points (:func:`~graspopt.mechanics.fragile.
    contact.block_contact_between`; only where the mask ``where`` holds, if given), with ``strain``."""
    rr = np.arange(bc["e"].size) if rows is None else np.asarray(rows)
    out = block_contact_between(
        xq,
        bc["x"],
        bc["curves"]["flattening"][rr],
        youngs_modulus=bc["e"][rr],
        poisson_ratio=bc["nu"][rr],
        p0=bc["p0"][rr],
        where=where,
        **bc["geo"],
    )
    out["strain"] = out["invasion"] / bc["geo"]["half_length"]
    return out


def block_evaluate(
    template: FragileObject,
    ft: FluidFingertip,
    members,
    p0s,
    det: DetectorConfig,
    *,
    noise_levels,
    seed_of,
    rate: float,
    speed: float,
    x_max: float,
) -> dict[str, np.ndarray]:
    """Per (member, p0, noise level): the detected stop [m] (NaN: none) and the contact stress (0 once
    fractured), area and pressure there; per (member, p0): the physical CP and the fracture point [m]. The
    planning press of :func:`graspopt.planning.fragile.robust.simulate_member`: from ``1.5 baseline speed + 1
    mm`` before contact at ``speed``, sampled at ``rate``, to 2 mm past ``min(x_f, x_max)``; row noise seeded
    ``seed_of(i, j, q)``, 1 Pa quantum."""
    nm, npz, nq = len(members), len(p0s), len(noise_levels)
    bc = block_curves(template, ft, members, p0s, x_max + 3e-3)
    xf, p0 = bc["fracture"], bc["p0"]
    gap = 1.5 * det.baseline * speed + 1e-3
    end = np.minimum(np.where(np.isfinite(xf), xf, x_max), x_max) + 2e-3
    n_row = np.floor((gap + end) / speed * rate).astype(int) + 1
    n = int(n_row.max())
    t = np.arange(n) / rate
    xs = t * speed - gap
    pos = xs > 0
    # the intact pressure at every sample of every curve, then the post-fracture branch (the plant's)
    p_true = np.empty((xf.size, n))
    p_true[:, ~pos] = p0[:, None]
    live = np.arange(n)[None, pos] < n_row[:, None]  # samples each row records
    p_true[:, pos] = exact_at(bc, xs[pos], where=live)["pressure"]
    fin = np.isfinite(xf)
    if fin.any():
        drop = np.repeat([o.post_fracture_drop for o in members], npz)
        pf = exact_at(bc, np.where(fin, xf, 0.0)[:, None])["pressure"][:, 0]
        frac = np.clip((xs[None, :] - xf[:, None]) / 1e-3, 0.0, 1.0)
        post = np.maximum(pf[:, None] * (1.0 - drop[:, None] * frac), p0[:, None])
        after = fin[:, None] & (xs[None, :] >= xf[:, None])
        p_true = np.where(after, np.minimum(p_true, post), p_true)
    # the sensor: every (curve, noise level) row with its seed
    rows = np.empty((nq * xf.size, n))
    for q, noise in enumerate(noise_levels):
        for r in range(xf.size):
            i, j = divmod(r, npz)
            rng = np.random.default_rng(seed_of(i, j, q))
            rows[q * xf.size + r, : n_row[r]] = rng.normal(0.0, noise, n_row[r])
    rows += np.tile(p_true, (nq, 1))
    np.round(rows, out=rows)
    n_valid = np.tile(n_row, nq)
    for r in range(rows.shape[0]):
        rows[r, n_valid[r] :] = np.nan
    if det.method in ("slope", "cusum"):
        k = online_cp_indices(t, rows, det, n_valid)
    else:
        k = np.array([_stream(t[: n_valid[r]], rows[r, : n_valid[r]], det) for r in range(rows.shape[0])])
    stop = np.where(k >= 0, xs[np.maximum(k, 0)], np.nan)  # (q * curves + r)
    stop = stop.reshape(nq, nm, npz).transpose(1, 2, 0)
    got = np.isfinite(stop)
    xq = np.where(got, stop, 0.0).reshape(nm * npz, nq)

    at_stop = exact_at(bc, xq)

    def at(key):
        return np.where(got, at_stop[key].reshape(nm, npz, nq), np.nan)

    intact = stop < xf.reshape(nm, npz)[:, :, None]
    return {
        "cp": bc["cp"].reshape(nm, npz),
        "fracture": xf.reshape(nm, npz),
        "stop": stop,
        "stress": np.where(got, np.where(intact, at("stress"), 0.0), np.nan),
        "area": at("area"),
        "pressure": at("pressure"),
    }


def _stream(t: np.ndarray, p: np.ndarray, det: DetectorConfig) -> int:
    """The streaming detector's CP index on one log (-1: none); ``drmse`` through the blocked detector."""
    from graspopt.detection import CP, detect, make_detector

    if det.method == "drmse":
        d = detect(t, p, det, method="blocked")
        return -1 if d.cp_index is None else int(d.cp_index)
    dd = make_detector(det)
    for i in range(t.size):
        if dd.update(float(t[i]), float(p[i])) == CP:
            return i
    return -1
