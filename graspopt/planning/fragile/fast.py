"""Cheap, exact-to-tolerance forms of what the robust evaluation needs per class member (issue 22, point 9).

- :func:`wrap_curve`: the intact plant on a grid of wrap depths ``h``. :meth:`FragilePlantModel.along_wrap`
  is explicit in ``h`` (``x(h) = h + F(h)/k_b``), so one vectorised call gives pressure, stress, force,
  area and strain against the push ``x``; the controller's samples are read off it by linear interpolation
  (the grid spacing is 1/10 of a 200 Hz sample at 2 mm/s). No per-sample bisection
  (:meth:`FragilePlantModel.intact_state`).
- :func:`first_crossing`: the push at which a non-decreasing quantity of the curve reaches a limit (the
  fracture criteria of :meth:`FragilePlantModel.fracture_criteria` on the same grid).
- :func:`slope_cp_index`: the CP of the online ``slope`` test of :class:`graspopt.detection.online.
  OnlineCPDetector` (the detector the controller runs), evaluated over a whole sampled curve at once: the
  same baseline, start point, windows, evaluation instants and persistence, the slopes by the same
  formula evaluated from prefix sums (equal to the streaming detector's CP on every tested curve).

tests/test_fragile_fast.py checks each against the streaming detector and the plant model's own methods.
"""

from __future__ import annotations

import math

import numpy as np

from graspopt.detection import DetectorConfig
from graspopt.mechanics.fragile.objects import FragilePlantModel

__all__ = ["wrap_curve", "first_crossing", "slope_cp_index", "sp_index", "sp_indices", "online_cp_indices"]


def wrap_curve(model: FragilePlantModel, x_end: float, n: int = 6001) -> dict[str, np.ndarray]:
    """The intact plant on ``n`` wrap depths from 0 to ``x_end`` [m] (``h <= x``, so the push reaches at
    least ``x_end``; the saturation depth and the end of the bag's rigid regime are grid points): arrays ``x``, ``pressure``, ``stress``, ``force``, ``area``, ``strain`` (SI)."""
    h = np.linspace(0.0, x_end, n)
    hs = model.saturation_depth  # the area saturates there: a kink of p(x), kept as a grid point
    if 0.0 < hs < x_end:
        h = np.insert(h, int(np.searchsorted(h, hs)), hs)
    cur = model.along_wrap(h)
    # the bag leaves its rigid regime (p = p0) where the deformable solution first exceeds p0: a second kink,
    # located on two refinements of 65 points (1/4096 of the spacing) and inserted
    p0 = model.fingertip.p0
    k = int(np.argmax(cur["pressure"] > p0))
    if k > 0 and cur["pressure"][k - 1] <= p0:
        lo, hi = float(h[k - 1]), float(h[k])
        for _ in range(2):
            hh = np.linspace(lo, hi, 65)
            j = int(np.argmax(model.contact(hh)["pressure"] > p0))
            lo, hi = float(hh[max(j - 1, 0)]), float(hh[j])
        one = model.along_wrap(np.array([hi]))
        cur = {key: np.insert(v, k, one[key]) for key, v in cur.items()}
    return cur


def first_crossing(curve: dict[str, np.ndarray], key: str, limit: float) -> float:
    """First push ``x`` [m] where ``curve[key]`` reaches ``limit`` (linear interpolation; inf if never)."""
    y, x = curve[key], curve["x"]
    if not math.isfinite(limit) or y[-1] < limit:
        return math.inf
    k = int(np.argmax(y >= limit))
    if k == 0:
        return 0.0
    y0, y1 = y[k - 1], y[k]
    f = (limit - y0) / (y1 - y0) if y1 != y0 else 0.0
    return float(x[k - 1] + f * (x[k] - x[k - 1]))


def sp_index(t: np.ndarray, p: np.ndarray, cfg: DetectorConfig) -> tuple[int | None, int, float]:
    """``(SP index or None, baseline samples, baseline std)``: eq. (3) as the streaming detectors apply it."""
    sp, nb, sd = sp_indices(t, np.asarray(p, dtype=float)[None, :], cfg)
    return (None if sp[0] < 0 else int(sp[0])), nb, float(sd[0])


def sp_indices(
    t: np.ndarray, p: np.ndarray, cfg: DetectorConfig, n_valid: np.ndarray | None = None
) -> tuple[np.ndarray, int, np.ndarray]:
    """:func:`sp_index` of every row of ``p`` (``(rows, n)``, one time base ``t``; row ``r`` holds
    ``n_valid[r]`` samples, default all): ``(SP index per row, -1 for none; baseline samples; baseline std per
    row)``."""
    rows, n = p.shape
    nv = np.full(rows, n) if n_valid is None else np.asarray(n_valid)
    nb = int(np.searchsorted(t, t[0] + cfg.baseline, side="left"))
    base = p[:, :nb]
    mean = np.mean(base, axis=1) if nb else np.zeros(rows)
    sd = np.std(base, axis=1, ddof=1) if nb > 1 else np.full(rows, math.nan)
    thr = mean + cfg.beta * np.where(np.isnan(sd), 0.0, sd) if nb >= 2 else (mean if nb else np.full(rows, -np.inf))
    after = (p[:, nb:] > thr[:, None]) & (np.arange(nb, n)[None, :] < nv[:, None])
    hit = after.any(axis=1)
    return np.where(hit, nb + np.argmax(after, axis=1), -1), nb, sd


def slope_cp_index(t: np.ndarray, p: np.ndarray, cfg: DetectorConfig) -> int | None:
    """The sample index at which the streaming ``slope`` (or ``cusum``: ``cfg.method``) detector reports its CP
    on ``(t, p)`` (None: none)."""
    k = online_cp_indices(t, np.asarray(p, dtype=float)[None, :], cfg)[0]
    return None if k < 0 else int(k)


def online_cp_indices(
    t: np.ndarray, p: np.ndarray, cfg: DetectorConfig, n_valid: np.ndarray | None = None
) -> np.ndarray:
    """The CP sample index of the streaming ``slope`` or ``cusum`` test (``cfg.method``) of
    :class:`graspopt.detection.online.OnlineCPDetector` on every row of ``p`` (``(rows, n)`` on the time base
    ``t``, row ``r`` holding ``n_valid[r]`` samples), all rows at once; -1 where none. The same baseline, SP,
    windows, evaluation instants, noise gate and decision (the slope test's convex guard and persistence; the
    CUSUM's recursion ``S = max(0, S + slope_tol + drift - min(z, 1))`` in its closed form ``S_n = C_n -
    min(0, min_k C_k)``), the slopes by the same formula from prefix sums."""
    if cfg.method not in ("slope", "cusum"):
        raise ValueError(f"online_cp_indices: method {cfg.method!r} (slope or cusum)")
    rows, n = p.shape
    nv = np.full(rows, n) if n_valid is None else np.asarray(n_valid)
    out = np.full(rows, -1)
    sp, nb, sd = sp_indices(t, p, cfg, nv)
    w = max(5, int(round(cfg.window / max(cfg.baseline / max(nb, 1), 1e-9))))
    sigma = np.where((sd == sd) & (sd > 0), sd, 0.5)
    live = sp >= 0
    if not live.any():
        return out
    r_idx = np.flatnonzero(live)
    spl = sp[live]
    # evaluation at sample count m (m = 1 at the SP) when m >= 2w and m % every == 0: windows sp + m - 2w ..
    # sp + m - w - 1 and sp + m - w .. sp + m - 1
    m_max = int(np.max(nv[live] - spl))
    ms = np.arange(2 * w, m_max + 1)
    ms = ms[ms % cfg.every == 0]
    if ms.size == 0:
        return out
    # window sums from prefix sums: the times' shared by every row (relative to the first sample), the pressures'
    # per row relative to the row's SP sample; slope = (S_tp - S_t S_p / w) / (S_tt - S_t^2 / w)
    tt = t - t[0]
    zero = np.zeros(1)
    c_t, c_tt = np.concatenate((zero, np.cumsum(tt))), np.concatenate((zero, np.cumsum(tt * tt)))
    pp = p[r_idx] - p[r_idx, spl][:, None]
    c_p = np.zeros((r_idx.size, n + 1))
    c_tp = np.zeros((r_idx.size, n + 1))
    np.cumsum(pp, axis=1, out=c_p[:, 1:])
    pp *= tt[None, :]
    np.cumsum(pp, axis=1, out=c_tp[:, 1:])
    del pp
    start1 = spl[:, None] + ms[None, :] - 2 * w  # first window's first sample
    valid = spl[:, None] + ms[None, :] - 1 < nv[r_idx][:, None]
    start1 = np.where(valid, start1, 0)

    def slopes(a):
        b = a + w
        st, stt = c_t[b] - c_t[a], c_tt[b] - c_tt[a]
        sp_, stp = (np.take_along_axis(c, b, 1) - np.take_along_axis(c, a, 1) for c in (c_p, c_tp))
        den = stt - st * st / w  # sum of (t - mean)^2
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(den > 0, (stp - st * sp_ / w) / den, np.nan), den

    k1, _ = slopes(start1)
    k2, den2 = slopes(start1 + w)
    se = sigma[r_idx][:, None] / np.sqrt(den2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(k2 > cfg.slope_sigmas * se, (k2 - k1) / k2, np.inf)
    z = np.where(z < -cfg.slope_tol, np.inf, z)
    if cfg.method == "cusum":
        inc = cfg.slope_tol + cfg.cusum_drift - np.minimum(z, 1.0)
        cs = np.cumsum(np.where(valid, inc, 0.0), axis=1)
        s_stat = cs - np.minimum(np.minimum.accumulate(cs, axis=1), 0.0)
        hit = (s_stat > cfg.cusum_h) & valid
    else:
        convex = np.maximum.accumulate((z >= cfg.slope_tol) & np.isfinite(z), axis=1)  # the drift guard
        lin = (z < cfg.slope_tol) & convex & valid
        hit = (_run_lengths_2d(lin) >= cfg.persist) & valid
    any_hit = hit.any(axis=1)
    first = np.argmax(hit, axis=1)
    out[r_idx[any_hit]] = spl[any_hit] + ms[first[any_hit]] - 1
    return out


def _run_lengths_2d(b: np.ndarray) -> np.ndarray:
    """Length of the run of True ending at each index of each row (0 where False)."""
    n = np.arange(1, b.shape[1] + 1)[None, :]
    last_false = np.maximum.accumulate(np.where(~b, n, 0), axis=1)
    return np.where(b, n - last_false, 0)
