"""Change-point detection speed (issue 3): the streaming detector against a naive refit, batch throughput,
and ruptures' offline segmentation of the same logs as the peer.

Rows:

- ``streaming update N=...``: µs per sample of :meth:`SPCPDetector.update` in the CP phase with ``N``
  samples already in the fit (O(1): independent of ``N``), against the naive per-sample refit
  ``np.polyfit`` of degree 2 and 3 over the ``N`` samples plus both RMSEs (what Appendix A's method costs
  per new sample). Ratio = naive / streaming. Targets: <= 5 µs (3 µs stretch), >= 100x at N = 5000.
- ``batch detect``: samples per second of :func:`detect` over a 1e5-sample log (the streaming kernel in a
  loop, and ``method="blocked"``: numpy prefix fits), and of :func:`detect_many` over 64 logs at once.
- ``ruptures Dynp``: offline piecewise-quadratic segmentation (``model="linear"`` on the design
  ``[1, tau, tau^2]``, 2 breakpoints) of 100 Hz compression logs of the five objects; ``extra`` has the
  breakpoint times against ours and the truth (contact, CP) and the wall time against our streaming pass.
"""

from __future__ import annotations

import time

import numpy as np

from graspopt.bench import BenchRow, median_time
from graspopt.detection import DetectorConfig, SPCPDetector, detect, detect_many
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS as OBJECTS
from graspopt.mechanics.fragile.objects import FragilePlantModel, simulate_compression

NAME = "detection"


def _signal(n: int, rate: float = 1000.0, t0: float = 1.0e4, seed: int = 0) -> tuple[list[float], list[float]]:
    rng = np.random.default_rng(seed)
    s = np.arange(n) / rate
    p = 3000.0 + 400.0 * s + 120.0 * s**2 + rng.normal(0.0, 3.0, n)
    return (t0 + s).tolist(), p.tolist()


def _streaming_us(n_before: int, m: int) -> float:
    """µs per update after ``n_before`` samples are in the fit, median of 7 rounds of ``m`` updates."""
    t, p = _signal(n_before + 8 * m)
    det = SPCPDetector(DetectorConfig(baseline=0.5, threshold=1e12))
    # two baseline samples far below the signal, so the SP is the first fit sample
    det.update(t[0] - 1.0, -1e9)
    det.update(t[0] - 0.9, -1e9 + 1.0)
    for k in range(n_before):
        det.update(t[k], p[k])
    pos = [n_before]

    def chunk() -> None:
        i = pos[0]
        up = det.update
        for k in range(i, i + m):
            up(t[k], p[k])
        pos[0] = i + m

    return median_time(chunk, repeat=7, number=1, warmup=0) / m * 1e6


def _naive_us(n: int) -> float:
    t, p = _signal(n)
    ta, pa = np.asarray(t) - t[0], np.asarray(p)

    def refit() -> float:
        c2 = np.polyfit(ta, pa, 2)
        c3 = np.polyfit(ta, pa, 3)
        r2 = pa - np.polyval(c2, ta)
        r3 = pa - np.polyval(c3, ta)
        return float(np.sqrt(np.mean(r2**2)) - np.sqrt(np.mean(r3**2)))

    return median_time(refit, repeat=7, number=3) * 1e6


def _ruptures_rows(quick: bool) -> list[BenchRow]:
    if quick:  # importing ruptures and its Dynp take 5-20 s: more than the --quick budget
        return [
            BenchRow(NAME, "ruptures Dynp (skipped in --quick)", float("nan"), "s", key="detection.ruptures.gelatin")
        ]
    try:
        import ruptures as rpt
    except ImportError:  # the bench extra is not installed
        return [
            BenchRow(
                NAME,
                "ruptures Dynp (skipped: pip install 'graspopt[bench]')",
                float("nan"),
                "s",
                key="detection.ruptures",
            )
        ]
    rows = []
    names = ["gelatin"] if quick else list(OBJECTS)
    for name in names:
        model = FragilePlantModel(OBJECTS[name])
        xf = model.fracture_distance()
        c = simulate_compression(model, sample_rate=100.0, t0=1.0e4, seed=1, duration=(10e-3 + xf) / 2e-3)
        t_ours = time.perf_counter()
        ours = detect(c.t, c.pressure)
        t_ours = time.perf_counter() - t_ours
        tau = (c.t - c.t[0]) / (c.t[-1] - c.t[0])
        sig = np.column_stack([c.pressure / 1e3, np.ones_like(tau), tau, tau**2])
        t_r = time.perf_counter()
        bk = rpt.Dynp(model="linear", min_size=10, jump=5).fit(sig).predict(n_bkps=2)
        t_r = time.perf_counter() - t_r
        b_sp, b_cp = (c.t[bk[0]] - c.contact_time), (c.t[bk[1]] - c.contact_time)
        rows.append(
            BenchRow(
                NAME,
                f"ruptures Dynp piecewise-quadratic, {name} ({c.t.size} samples): bkps {b_sp:.2f}/{b_cp:.2f} s"
                f" vs ours SP {ours.sp_time - c.contact_time:.2f}/CP {ours.cp_time - c.contact_time:.2f} s"
                f" (true CP {c.cp_time - c.contact_time:.2f} s, since contact)",
                t_r,
                "s",
                baseline_name="ours (streaming pass)",
                baseline_value=t_ours,
                ratio=t_r / t_ours if t_ours > 0 else None,
                extra={
                    "times_since_contact_s": {
                        "ruptures_bkp1": b_sp,
                        "ruptures_bkp2": b_cp,
                        "ours_sp": ours.sp_time - c.contact_time if ours.sp_time else None,
                        "ours_cp": ours.cp_time - c.contact_time if ours.cp_time else None,
                        "true_cp": c.cp_time - c.contact_time,
                        "fracture": c.fracture_time - c.contact_time,
                    },
                    "note": "ruptures is offline (sees the whole log incl. post-CP data); ours is online",
                },
                key=f"detection.ruptures.{name}",
            )
        )
    return rows


def run(quick: bool) -> list[BenchRow]:
    rows: list[BenchRow] = []
    m = 2000 if quick else 20000
    for n in (200, 1000, 5000):
        s_us = _streaming_us(n, m)
        n_us = _naive_us(n)
        rows.append(
            BenchRow(
                NAME,
                f"streaming update N={n}",
                s_us,
                "us/sample",
                baseline_name="np.polyfit refit (2+3)",
                baseline_value=n_us,
                ratio=n_us / s_us,
                target="<= 5 us/sample (3 stretch); >= 100x at N=5000" if n == 5000 else "<= 5 us/sample",
                key=f"detection.stream.n{n}",
            )
        )
    # batch: one long log, and 64 logs vectorised
    n = 20_000 if quick else 100_000
    t, p = _signal(n)
    ta, pa = np.asarray(t), np.asarray(p)
    ta = np.concatenate([ta[0] - 1.0 + np.arange(100) * 1e-3, ta])
    pa = np.concatenate([np.full(100, 3000.0) + np.random.default_rng(1).normal(0, 3.0, 100), pa])
    cfg = DetectorConfig(baseline=0.05, threshold=1e12)
    dt = median_time(lambda: detect(ta, pa, cfg), repeat=3 if quick else 5)
    rows.append(
        BenchRow(
            NAME,
            f"batch detect (stream kernel), one log of {ta.size} samples",
            ta.size / dt,
            "samples/s",
            key="detection.batch.stream",
        )
    )
    db = median_time(lambda: detect(ta, pa, cfg, method="blocked"), repeat=3 if quick else 5)
    rows.append(
        BenchRow(
            NAME,
            f"batch detect (blocked numpy), one log of {ta.size} samples",
            ta.size / db,
            "samples/s",
            baseline_name="stream kernel",
            baseline_value=ta.size / dt,
            ratio=dt / db,
            key="detection.batch.blocked",
        )
    )
    S, nn = 64, (2_000 if quick else 10_000)
    T = np.tile(ta[: nn + 100], (S, 1)) + np.arange(S)[:, None] * 10.0
    P = np.tile(pa[: nn + 100], (S, 1))
    dt = median_time(lambda: detect_many(T, P, cfg), repeat=3)
    rows.append(
        BenchRow(
            NAME,
            f"batch detect_many, {S} logs x {nn + 100} samples",
            S * (nn + 100) / dt,
            "samples/s",
            key="detection.batch.many",
        )
    )
    rows.extend(_ruptures_rows(quick))
    rows.extend(_compare_rows(quick))
    rows.extend(_block_compare_rows(quick))
    return rows


def _compare_rows(quick: bool) -> list[BenchRow]:
    """The CP tests side by side (issue 22, point 4) on the shipped FE reference curves (FE default membrane,
    CP = the FE branch's knee): the median stop / CP, with p95, p5, misses and the time per sample in ``extra``;
    the paper's dRMSE (7 Pa) is the baseline. ``--quick``: one seed and the two bounded-work tests."""
    import math

    from graspopt.detection.compare import GOAL_MEDIAN, GOAL_P95, compare, fe_curves

    curves = {k: v for k, v in fe_curves("knee").items() if not k.startswith("K-matched") and math.isfinite(v[2])}
    methods = ("drmse", "slope", "cusum") if quick else ("drmse", "slope", "cusum", "pelt", "bocpd")
    seeds = (0,) if quick else (0, 1, 2)
    rows, base = [], None
    for m in methods:
        t0 = time.perf_counter()
        r = compare(curves, (m,), seeds=seeds)[m]
        dt = time.perf_counter() - t0
        n_samples = sum(sensor_samples(v) for v in curves.values()) * len(seeds)
        if m == "drmse":
            base = r["median"]
        rows.append(
            BenchRow(
                NAME,
                f"CP test {m} on {len(curves)} FE curves x {len(seeds)} seeds: stop / FE knee",
                r["median"],
                "x CP",
                baseline_name="drmse (paper, 7 Pa)" if m != "drmse" else None,
                baseline_value=base if m != "drmse" else None,
                target=f"median <= {GOAL_MEDIAN}, p95 <= {GOAL_P95}",
                extra={
                    "p95": r["p95"],
                    "p5": r["p5"],
                    "missed": r["missed"],
                    "meets_goal": r["meets_goal"],
                    "per_curve": r["per_curve"],
                    "us_per_sample": dt / max(n_samples, 1) * 1e6,
                },
                key=f"detection.cp_compare.{m}",
            )
        )
    return rows


def sensor_samples(curve) -> int:
    """Samples of :func:`graspopt.detection.compare.sensor_log`'s default log along ``curve``."""
    return int((0.5 + (2e-3 + float(curve[0][-1])) / 2e-3) * 200.0)


def block_curves() -> dict[str, tuple]:
    """``{case: (strokes [m], pressure [Pa], physical CP [m])}``: the FE-built block law
    (:class:`~graspopt.mechanics.fragile.block.BlockPlantModel`) on every FE case's geometry, over the strokes of
    its physical CP's fit, with that CP."""
    from graspopt.validation.fe.cases import CASES
    from graspopt.validation.fe.report import lumped_model

    out = {}
    for c in CASES:
        m = lumped_model(c)
        s = m.cp_strokes()
        out[c.name] = (s, m.intact_state(s).pressure, m.physical_cp())
    return out


def _block_compare_rows(quick: bool) -> list[BenchRow]:
    """The CP tests side by side on the block law's curves (the FE cases' geometries, CP = the plant's physical
    CP): rows ``detection.cp_compare.block.<test>``, median stop / CP with p95, p5 and misses in ``extra``."""
    from graspopt.detection.compare import GOAL_MEDIAN, GOAL_P95, compare

    curves = block_curves()
    methods = ("drmse", "slope", "cusum") if quick else ("drmse", "slope", "cusum", "pelt", "bocpd")
    seeds = (0,) if quick else (0, 1, 2)
    rows, base = [], None
    for m in methods:
        r = compare(curves, (m,), seeds=seeds)[m]
        if m == "drmse":
            base = r["median"]
        rows.append(
            BenchRow(
                NAME,
                f"CP test {m} on {len(curves)} block-law curves x {len(seeds)} seeds: stop / physical CP",
                r["median"],
                "x CP",
                baseline_name="drmse (paper, 7 Pa)" if m != "drmse" else None,
                baseline_value=base if m != "drmse" else None,
                target=f"median <= {GOAL_MEDIAN}, p95 <= {GOAL_P95}",
                extra={"p95": r["p95"], "p5": r["p5"], "missed": r["missed"], "meets_goal": r["meets_goal"]},
                key=f"detection.cp_compare.block.{m}",
            )
        )
    return rows
