"""``graspopt study FILE``: run a design-space study (problems/studies/*.toml), locally or on Dask.

By default the study runs on a :class:`distributed.LocalCluster` with one worker process per core;
``--scheduler tcp://HOST:PORT`` runs it on an existing cluster, ``--workers 0`` serially in this
process. Results go to ``--out DIR`` (``results/`` Parquet parts, or ``results.csv`` with ``--format csv``; plots)
as points complete; running the same command again resumes (skips the points already in ``DIR``). ``DIR`` must
be new, empty, or the folder of an earlier run of the same study: a folder holding files graspopt study did not
write is refused (exit 2) before anything is written, and a refused or failed first run leaves no folder. Exit 0 when the study completes with
at least one good point, 1 when no point succeeded, 2 for a bad study file or option.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from graspopt.commands._common import add_json, dumps, format_kv, number


def register(sub) -> None:
    p = sub.add_parser("study", help="run a design-space study (sweep + optimisation), locally or on Dask")
    p.add_argument("file", help="study file (TOML), see problems/studies/")
    p.add_argument("--scheduler", metavar="ADDR", help="address of a running Dask scheduler, tcp://HOST:PORT")
    from graspopt.design.guards import max_workers

    p.add_argument(
        "--workers",
        type=number(0, max_workers(), integer=True),
        default=None,
        metavar="N",
        help=f"LocalCluster worker processes (default: cores; 0: serial; at most {max_workers()})",
    )
    p.add_argument("--out", metavar="DIR", help="results directory (default: study-output/<file stem>)")
    p.add_argument(
        "--limit",
        type=number(1, integer=True),
        default=None,
        metavar="K",
        help="compute at most K new points, then stop",
    )
    p.add_argument("--yes", action="store_true", help="run a study above the size limits (see the estimate)")
    p.add_argument("--format", choices=("parquet", "csv"), default="parquet", help="results format (default: parquet)")
    p.add_argument("--retry-failed", action="store_true", help="recompute points recorded as failed")
    p.add_argument("--no-plots", action="store_true", help="do not write plots")
    p.add_argument(
        "--connect-timeout",
        type=number(0, 3600, lo_open=True, unit="s"),
        default=None,
        metavar="S",
        help="seconds to wait for --scheduler (10)",
    )
    add_json(p)
    p.set_defaults(func=run)


def _bar(args: Any):
    """A tqdm progress bar on stderr with rate and ETA (None without tqdm or a terminal: a plain counter with
    rate and ETA is printed instead)."""
    if args.json or not sys.stderr.isatty():
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # tqdm is in the cluster extra
        return None
    return tqdm(total=0, unit="pt", desc="study", file=sys.stderr, dynamic_ncols=True)


def _eta(seconds: float) -> str:
    if not seconds < 1e7:
        return "?"
    m, s = divmod(int(seconds + 0.5), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


def check_scheduler(addr: str) -> str:
    """``--scheduler``: ``tcp://HOST:PORT`` (or ``tls://``, or ``HOST:PORT``), port in 1..65535; else InvalidInput."""
    from urllib.parse import urlsplit

    from graspopt.errors import InvalidInput

    url = addr.strip()
    full = url if "://" in url else f"tcp://{url}"
    parts = urlsplit(full)
    try:
        port = parts.port
    except ValueError:
        port = -1
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None or not 0 < port < 65536:
        raise InvalidInput(
            f"--scheduler {addr!r}: expected the address of a Dask scheduler, tcp://HOST:PORT (port 1..65535)",
            key="--scheduler",
            value=addr,
            expected="tcp://HOST:PORT",
        )
    return full


def run(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from graspopt.design import guards
    from graspopt.design.runner import run_study
    from graspopt.design.study import load_study
    from graspopt.errors import InvalidInput

    scheduler = check_scheduler(args.scheduler) if args.scheduler is not None else None
    if args.connect_timeout is not None and not scheduler:
        raise InvalidInput(
            f"--connect-timeout {args.connect_timeout:g}: only with --scheduler (there is nothing to connect to)",
            key="--connect-timeout",
            value=args.connect_timeout,
        )
    if scheduler and args.workers is not None:
        raise InvalidInput(
            f"--workers {args.workers}: only for the local cluster; the workers of --scheduler are its own",
            key="--workers",
            value=args.workers,
        )
    from graspopt.design.evaluator import evaluator_class
    from graspopt.design.store import META, check_out_dir
    from graspopt.io.atomic import refuse_inputs

    study = load_study(args.file)
    out = Path(args.out) if args.out else Path("study-output") / Path(args.file).stem
    refuse_inputs({"--out": out, f"--out's {META}": out / META}, {"the study file": args.file})
    if Path(args.file).resolve().is_relative_to(out.resolve()):
        raise InvalidInput(
            f"--out {str(out)!r}: holds the study file {args.file!r}; expected a folder of results only",
            key="--out",
            value=str(out),
        )
    check_out_dir(out, evaluator_class(study.kind).plot_files)
    est = guards.estimate(study, args.limit)
    guards.check(est, args.yes, file=args.file)
    if not args.json:
        print(f"study {study.name!r}: {est.text()}", flush=True)
    serial = args.workers == 0 and not scheduler
    bar = _bar(args)
    last = [0]
    t_start = time.monotonic()

    def progress(done: int, todo: int) -> None:
        if bar is not None:
            bar.total = todo
            bar.update(done - last[0])
        elif not args.json:
            dt = time.monotonic() - t_start
            rate = done / dt if dt > 0 else 0.0
            eta = _eta((todo - done) / rate) if rate > 0 else "?"
            print(
                f"\rstudy: {done}/{todo} points, {rate:.3g} pt/s, ETA {eta}  ",
                end="",
                file=sys.stderr,
                flush=True,
            )
        last[0] = done

    try:
        res = run_study(
            study,
            out,
            executor="serial" if serial else "dask",
            scheduler=scheduler,
            workers=None if serial else args.workers,
            limit=args.limit,
            retry_failed=args.retry_failed,
            progress=progress,
            plots=not args.no_plots,
            connect_timeout=10.0 if args.connect_timeout is None else args.connect_timeout,
            format=args.format,
        )
    finally:
        if bar is not None:
            bar.close()
        elif not args.json and last[0]:
            print(file=sys.stderr)
    data = res.to_dict()
    data["estimate"] = est.to_dict()
    if args.json:
        print(dumps(data))
    else:
        print(text_report(data))
    n_ok = len(res.table) - res.n_failed
    if n_ok <= 0:
        print(f"graspopt study: {study.name}: no point succeeded ({res.n_failed} failed)", file=sys.stderr)
        return 1
    return 0


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _table(rows: list[dict[str, Any]], cols: list[str]) -> list[str]:
    cells = [[_fmt(r.get(c, "")) for c in cols] for r in rows]
    width = [max(len(c), *(len(x[i]) for x in cells)) if cells else len(c) for i, c in enumerate(cols)]
    out = ["  " + "  ".join(c.rjust(w) for c, w in zip(cols, width, strict=True))]
    out += ["  " + "  ".join(x.rjust(w) for x, w in zip(row, width, strict=True)) for row in cells]
    return out


def _best_validation_lines(bv: dict[str, Any]) -> list[str]:
    """``best_validation`` of an STU summary for people (graspopt.design.stu.validate_best)."""
    if "per_object" not in bv:
        return [f"best validation: {bv.get('reason', 'none')}"]
    lines = [
        f"best validation ({bv['engine']}, {bv['design']} design, from the {bv['start']} hand): ok {bv['ok']}, "
        f"certificates >= the required {bv.get('hold_min_n') or 0:.4g} N: {bv.get('meets_hold_min')}, {bv['seconds']:.3g} s"
    ]
    cols = ["object", "case", "radius_mm", "certificate_n", "first_slip_over_certificate", "slide_1mm_over_plan", "ok"]
    rows = [{c: r.get(c, "") if r.get(c) is not None else "-" for c in cols} for r in bv["per_object"]]
    lines += _table(rows, cols)
    lines += [f"  {r['object']} {r['case']}: {r['reason']}" for r in bv["per_object"] if r.get("reason")]
    return lines


def text_report(d: dict[str, Any]) -> str:
    """The summary table of a study run (the ``--json`` data, for people)."""
    lines = [
        f"study {d['study']!r} ({d['kind']}): {d['n_done']}/{d['n_points']} points "
        f"({d['n_computed']} computed now, {d['n_skipped']} resumed), {d['n_failed']} failed",
        f"executor: {d['executor']}, {d['seconds']:.2f} s; results in {d.get('results') or d['out']}",
    ]
    best = d.get("best")
    if best:
        lines.append(f"best (point {best['point']}):")
        lines += _table([{**best["params"], **best["outputs"]}], list(best["params"]) + list(best["outputs"]))
    else:
        lines.append("best: none")
    summ = dict(d.get("summary", {}))
    front = summ.pop("front", None)
    if front:
        keys = ["size_ratio", "holding_force_n"] if "size_ratio" in front[0] else [k for k in front[0] if k != "params"]
        pkeys = [k for k, v in front[0].get("params", {}).items()]
        lines.append(f"Pareto front ({summ.get('front_size', len(front))} designs, {len(front)} shown):")
        lines += _table([{**f.get("params", {}), **{k: f[k] for k in keys}} for f in front], keys + pkeys)
    opt = summ.pop("optimised", None)
    if opt:
        lines.append(f"optimised ({opt.get('status')}, {opt.get('method', '')}):")
        if "params" in opt:
            lines += _table([{**opt["params"], **opt["outputs"]}], list(opt["params"]) + list(opt["outputs"]))
            if opt.get("improvement"):
                lines.append(f"  size ratio x{opt['improvement']:.4g} over the best grid point")
            if opt.get("binding"):
                lines.append("  limited by: " + "; ".join(opt["binding"]))
        if opt.get("error"):
            lines.append(f"  error: {opt['error']}")
    bv = summ.pop("best_validation", None)
    if bv:
        lines += _best_validation_lines(bv)
    for k, v in list(summ.items()):
        if isinstance(v, list) and v and isinstance(v[0], dict) and all(not isinstance(x, list) for x in v[0].values()):
            lines.append(f"{k}:")
            lines += _table(v, list(v[0]))
            summ.pop(k)
    if summ:
        lines.append(format_kv({k: v for k, v in summ.items() if not isinstance(v, list)}))
    if d.get("failures"):
        lines.append(f"failures (first {len(d['failures'])}):")
        for f in d["failures"][:5]:
            lines.append(f"  point {f['point']}: {f['error']}")
    if d.get("plots"):
        lines.append("plots: " + ", ".join(d["plots"]))
    return "\n".join(lines)
