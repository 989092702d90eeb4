"""``graspopt bench``: speed, as medians against a baseline measured in the same run."""

from __future__ import annotations

import os
import sys
import traceback

from graspopt.commands._common import add_json, check_names, dumps


def register(sub) -> None:
    p = sub.add_parser("bench", help="run the benchmarks (medians and ratios against baselines)")
    p.add_argument("--only", action="append", default=None, help="run only the named suite(s)")
    p.add_argument("--quick", action="store_true", help="fewer repetitions (a smoke run)")
    add_json(p)
    p.set_defaults(func=run)


def _fmt(v: float | None) -> str:
    return "" if v is None else f"{v:.4g}"


def run(args) -> int:
    from graspopt.bench import suites

    rows = []
    failed = []
    check_names(args.only, list(dict.fromkeys(suite.NAME for suite in suites())), "--only", "benchmark suite")
    for suite in suites():
        if args.only and suite.NAME not in args.only:
            continue
        if not args.json:
            print(f"== {suite.NAME}", flush=True)
        try:
            got = suite.run(quick=args.quick)
        except Exception as e:
            failed.append({"suite": suite.NAME, "error": f"{type(e).__name__}: {e}"})
            if not args.json:
                print(f"   FAILED: {type(e).__name__}: {e}")
                if os.environ.get("GRASPOPT_DEBUG"):
                    traceback.print_exc()
            continue
        rows.extend(got)
        if not args.json:
            for r in got:
                base = f"  vs {r.baseline_name} {_fmt(r.baseline_value)} {r.unit}" if r.baseline_name else ""
                ratio = f"  ratio {r.ratio:.1f}x" if r.ratio is not None else ""
                target = f"  [target {r.target}]" if r.target else ""
                print(f"   {r.name:<48} {_fmt(r.value):>10} {r.unit}{base}{ratio}{target}", flush=True)
    if args.json:
        print(dumps({"rows": [r.to_dict() for r in rows], "failed": failed}))
    if not rows and not failed and not args.json:
        print("no benchmark suites yet")
    if failed:
        print(
            f"graspopt bench: {len(failed)} suite(s) failed: {', '.join(f['suite'] for f in failed)}", file=sys.stderr
        )
        return 1
    return 0
