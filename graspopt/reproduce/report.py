"""The reproduction report: a text table (CLI), markdown (the docs page), and an HTML page with plots (``--out``).

Plots are made with matplotlib (imported lazily), one figure per paper: each row's model value (and engine value)
divided by the paper's, on a log axis, the row's tolerance as a band; and one figure per row that carries a
:class:`~graspopt.reproduce.registry.Curve` (model curve, the paper's points or marks).
"""

from __future__ import annotations

import html
import json
import math
from collections.abc import Sequence
from pathlib import Path

from graspopt._json import json_safe
from graspopt.reproduce.registry import PAPERS, Row, summary

__all__ = ["table", "markdown", "write_report", "plot_paper", "plot_curve", "fmt", "verdict"]

INDEX = "index.html"


def fmt(v: float | None) -> str:
    """A number for the table: 4 significant digits; an empty cell for no value."""
    if v is None or not math.isfinite(v):
        return ""
    return f"{v:.4g}"


def verdict(row: Row) -> str:
    """'pass', 'FAIL', or 'not computed' / 'no paper number' where nothing is compared."""
    a = row.agreement()
    if a["pass"] is True:
        return "pass"
    if a["pass"] is False:
        return "FAIL"
    return "not computed" if row.model_value is None else "no paper number"


def _criterion(row: Row) -> str:
    if row.compare == "at_least":
        return "≥ paper" + (f" − {row.tolerance * 100:.2g} %" if row.tolerance else "")
    if row.compare == "at_most":
        return "≤ paper" + (f" + {row.tolerance * 100:.2g} %" if row.tolerance else "")
    if row.compare == "equal":
        return "equal"
    return f"±{row.tolerance * 100:.2g} %"


def _diff(row: Row) -> str:
    r = row.agreement()["rel_diff"]
    return "" if r is None else f"{r:+.1%}"


def table(rows: Sequence[Row]) -> str:
    """Plain text: one line per row, then the per-paper counts."""
    lines = []
    for paper in PAPERS:
        mine = [r for r in rows if r.paper == paper]
        if not mine:
            continue
        lines.append(f"{paper}: {PAPERS[paper]['cite']}")
        w = max(len(f"{r.id}: {r.quantity}") for r in mine)
        lines.append(f"  {'row':<{w}}  {'unit':<4} {'paper':>9} {'model':>9} {'engine':>9} {'diff':>8}  verdict")
        for r in mine:
            lines.append(
                f"  {r.id + ': ' + r.quantity:<{w}}  {r.unit:<4} {fmt(r.paper_value):>9} {fmt(r.model_value):>9} "
                f"{fmt(r.engine_value):>9} {_diff(r):>8}  {verdict(r)} ({_criterion(r)})"
            )
        lines.append("")
    for p, s in summary(list(rows)).items():
        lines.append(
            f"{p}: {s['pass']} of {s['rows']} rows agree, {s['fail']} differ, {s['not_compared']} not compared"
        )
    lines.append("(notes, sources and inputs: --json, --markdown or --out DIR)")
    return "\n".join(lines)


def _md_cell(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def markdown(rows: Sequence[Row], *, heading_level: int = 2) -> str:
    """The report as markdown: per paper a table (row, quantity, unit, paper, model, engine, difference, verdict),
    then each row's source, inputs and note."""
    h = "#" * heading_level
    out = []
    for p, s in summary(list(rows)).items():
        info = PAPERS[p]
        mine = [r for r in rows if r.paper == p]
        out += [
            f"{h} {info['title']}",
            "",
            f"{info['cite']} (`{info['file']}`). "
            f"{s['pass']} of {s['rows']} rows agree within their tolerance, {s['fail']} differ, "
            f"{s['not_compared']} not compared.",
            "",
        ]
        out += [
            "| # | where | quantity | unit | paper | model | engine | model − paper | criterion | verdict |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        ]
        for i, r in enumerate(mine, 1):
            eng = fmt(r.engine_value) + (f" ({r.engine})" if r.engine and r.engine_value is not None else "")
            out.append(
                f"| {i} | {_md_cell(r.id)} | {_md_cell(r.quantity)} | {r.unit} | {fmt(r.paper_value)} | "
                f"{fmt(r.model_value)} | {eng} | {_diff(r)} | {_md_cell(_criterion(r))} | {verdict(r)} |"
            )
        out.append("")
        for i, r in enumerate(mine, 1):
            bits = [f"**{i}. {_md_cell(r.id)}, {_md_cell(r.quantity)}** (`{r.key}`)."]
            if r.source:
                bits.append(f"Source: {_md_cell(r.source)}.")
            if r.inputs:
                bits.append(f"Inputs: {_md_cell(r.inputs)}.")
            if r.note:
                bits.append(f"Note: {_md_cell(r.note)}.")
            out += [" ".join(bits), ""]
    return "\n".join(out)


# --- plots ---------------------------------------------------------------------------------------------------
def plot_paper(rows: Sequence[Row], paper: str):
    """``(fig, ax)``: model / paper (and engine / paper) per row, log axis, tolerance bands."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mine = [r for r in rows if r.paper == paper]
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(mine) + 1.6))
    for i, r in enumerate(mine):
        y = len(mine) - 1 - i
        if r.compare == "relative" and r.tolerance > 0:
            ax.fill_betweenx([y - 0.3, y + 0.3], 1 - r.tolerance, 1 + r.tolerance, color="0.85", lw=0)
        ok = r.paper_value not in (None, 0) and r.model_value is not None
        if ok:
            ratio = r.model_value / r.paper_value
            ax.plot(max(ratio, 1e-3), y, "o", color="C0" if r.agreement()["pass"] else "C3")
        if r.paper_value not in (None, 0) and r.engine_value is not None:
            ax.plot(max(r.engine_value / r.paper_value, 1e-3), y, "s", mfc="none", color="C2")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.set_yticks(range(len(mine)), [f"{r.id}: {r.quantity}"[:60] for r in reversed(mine)], fontsize=7)
    ax.set_xlabel("value / paper value")
    ax.set_title(f"{PAPERS[paper]['cite']}", fontsize=9)
    fig.tight_layout()
    return fig, ax


def plot_curve(row: Row):
    """``(fig, ax)`` of a row's curve: the model, the engine, the paper's points and marks."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = row.curve
    assert c is not None
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(c.x, c.model, "-", color="C0", label="model")
    if c.engine:
        ax.plot(c.x, c.engine, "--", color="C2", label=row.engine or "engine")
    if c.paper_x:
        ax.plot(c.paper_x, c.paper_y, "o", color="k", label="paper")
    for label, x in c.marks:
        ax.axvline(x, color="0.4", ls=":", lw=1)
        ax.annotate(label, (x, 0.95), xycoords=("data", "axes fraction"), fontsize=7, rotation=90, va="top")
    ax.set_xlabel(c.xlabel)
    ax.set_ylabel(c.ylabel)
    ax.set_title(f"{row.id}: {row.quantity}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig, ax


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    from graspopt.io.atomic import save_figure

    save_figure(fig, path, "--out", dpi=110)  # atomic: a link planted at the name is replaced
    plt.close(fig)


def write_report(rows: Sequence[Row], out_dir: Path) -> Path:
    """Write ``index.html`` (tables with every note, the plots), ``reproduce.json``, ``report.md`` and the PNGs to
    ``out_dir``; returns the page's path."""
    from graspopt.io.atomic import write_text

    out_dir = Path(out_dir)  # created by the caller (graspopt.commands._common.output_dir)
    rows = list(rows)
    data = {"summary": summary(rows), "rows": [r.to_dict() for r in rows]}
    write_text(out_dir / "reproduce.json", json.dumps(json_safe(data), indent=2), "--out")
    write_text(out_dir / "report.md", "# Reproduction report\n\n" + markdown(rows), "--out")
    e = html.escape
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>graspopt: reproduction report</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
        "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:top}"
        ".FAIL{color:#b00;font-weight:bold}.pass{color:#070}small{color:#555}</style></head><body>",
        "<h1>Reproduction report</h1>",
        "<p>Each row sets a number printed in one of the three papers beside today's model and, where there is one, "
        "an independent engine. <b>model − paper</b> is the relative difference (model − paper) / |paper|; a row "
        "<b>passes</b> when it lies within the row's stated tolerance (or, for a paper bound such as 'over 8 N', on "
        "the stated side). A failing row is a finding: its note says what differs. Made by "
        "<code>graspopt reproduce --out DIR</code>.</p>",
    ]
    for p, s in data["summary"].items():
        mine = [r for r in rows if r.paper == p]
        parts.append(f"<h2 id='{p}'>{e(PAPERS[p]['title'])}</h2>")
        parts.append(
            f"<p>{e(PAPERS[p]['cite'])}: {s['pass']} of {s['rows']} rows agree, {s['fail']} differ, "
            f"{s['not_compared']} not compared.</p>"
        )
        fig, _ = plot_paper(rows, p)
        png = f"reproduce_{p}.png"
        _save(fig, out_dir / png)
        parts.append(
            f"<p><img src='{png}' alt='model against paper, {p}' style='max-width:100%'><br><small>Each row's "
            "value over the paper's (log axis): circle the model (blue within tolerance, red outside), square the "
            "engine, grey band the tolerance; a row without a marker was not computed.</small></p>"
        )
        parts.append(
            "<table><tr><th>where</th><th>quantity</th><th>unit</th><th>paper</th><th>model</th><th>engine</th>"
            "<th>model − paper</th><th>criterion</th><th>verdict</th><th>source, inputs, note</th></tr>"
        )
        for r in mine:
            eng = fmt(r.engine_value) + (f" ({r.engine})" if r.engine and r.engine_value is not None else "")
            v = verdict(r)
            info = "<br>".join(
                f"<small><b>{k}:</b> {e(t)}</small>"
                for k, t in (("source", r.source), ("inputs", r.inputs), ("note", r.note))
                if t
            )
            parts.append(
                f"<tr><td>{e(r.id)}</td><td>{e(r.quantity)}</td><td>{e(r.unit)}</td><td>{fmt(r.paper_value)}</td>"
                f"<td>{fmt(r.model_value)}</td><td>{e(eng)}</td><td>{_diff(r)}</td><td>{e(_criterion(r))}</td>"
                f"<td class='{v}'>{v}</td><td>{info}</td></tr>"
            )
        parts.append("</table>")
        for r in mine:
            if r.curve is not None:
                fig, _ = plot_curve(r)
                name = f"reproduce_{r.key.replace('.', '_')}.png"
                _save(fig, out_dir / name)
                parts.append(f"<p><img src='{name}' alt='{e(r.quantity)}' style='max-width:100%'></p>")
    parts.append("</body></html>")
    return write_text(out_dir / INDEX, "\n".join(parts), "--out")
