"""``graspopt reproduce``: the registry's rows, their agreement arithmetic, the paper quotes, the command's outputs.

The paper values are checked against the papers' own OCR text (each row's ``quote`` must stand in the file it
names, and hold the number); the agreement arithmetic against hand-computed cases; the outputs by parsing them.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from graspopt.reproduce.registry import PAPERS, Context, Row, compute, registered, reproduction, summary
from tests._cli import run_cli

PAPER_DIR = Path("/work/shared/papers")
KEYS = {"paper", "id", "quantity", "unit", "paper_value", "model_value", "engine_value", "agreement", "note"}


@pytest.fixture(scope="module")
def rows():
    return compute()


@pytest.fixture
def computed_once(rows, monkeypatch):
    """The CLI tests read the module's rows instead of computing them again (the CLI is what they test)."""
    from graspopt.reproduce import registry

    def once(paper=None, *, engines=False, ctx=None):
        assert not engines and ctx is None
        return [r for r in rows if paper is None or r.paper == paper]

    monkeypatch.setattr(registry, "compute", once)


def test_agreement_arithmetic_by_hand():
    r = Row(paper_value=100.0, model_value=103.0, source="s", tolerance=0.05)
    a = r.agreement()
    assert a["rel_diff"] == pytest.approx(0.03, abs=1e-15) and a["pass"] is True
    assert Row(paper_value=100.0, model_value=94.0, source="s", tolerance=0.05).agreement()["pass"] is False
    assert Row(paper_value=-2.0, model_value=-1.0, source="s").agreement()["rel_diff"] == pytest.approx(0.5)
    assert Row(paper_value=8.0, model_value=8.5, source="s", compare="at_least", tolerance=0).agreement()["pass"]
    assert (
        Row(paper_value=8.0, model_value=7.9, source="s", compare="at_least", tolerance=0).agreement()["pass"] is False
    )
    assert Row(paper_value=8.0, model_value=None, source="s").agreement()["pass"] is None
    assert Row(paper_value=8.0, model_value=math.nan, source="s").to_dict()["model_value"] is None
    e = Row(paper_value=10.0, model_value=5.0, engine_value=9.0, source="s", tolerance=0.2).agreement()
    assert e["engine_rel_diff"] == pytest.approx(-0.1) and e["engine_pass"] is True and e["pass"] is False


def test_registration_rejects_an_unknown_paper_and_duplicate_keys():
    with pytest.raises(ValueError):
        reproduction("nope", "Fig. 1", "x", "m")
    registered()  # load every module first

    def f(ctx: Context) -> Row:
        return Row(paper_value=1.0, model_value=1.0, source="")

    with pytest.raises(ValueError):
        reproduction("stu", "Table 2, eq. (2)", "x", "mm", key="stu.r_max_bohe")(f)


def test_every_row_has_the_fields(rows):
    assert rows
    for r in rows:
        d = r.to_dict()
        assert KEYS <= set(d), r.key
        assert d["paper"] in PAPERS and d["id"] and d["quantity"]
        if r.agreement()["pass"] is False:
            assert r.note, f"{r.key}: a row that differs says why"
    assert len({r.key for r in rows}) == len(rows)


@pytest.mark.parametrize("paper", list(PAPERS))
def test_at_least_five_rows_per_paper(rows, paper):
    assert sum(r.paper == paper for r in rows) >= 5


@pytest.mark.parametrize("paper", list(PAPERS))
def test_quotes_stand_in_the_paper(rows, paper):
    """Each row's quote is an exact excerpt of the paper's OCR text, and holds the paper value's digits where the
    row says the value is printed (not derived, such as 4PS, √μ or an order read as 1)."""
    f = PAPER_DIR / PAPERS[paper]["file"]
    if not f.exists():
        pytest.skip(f"{f} not on this machine")
    text = f.read_text()
    for r in (r for r in rows if r.paper == paper):
        assert r.quote, f"{r.key}: no quote"
        assert r.quote in text, f"{r.key}: {r.quote!r} not in {f.name}"
        if r.printed:
            digits = re.findall(r"\d+(?:\.\d+)?", r.quote)
            assert any(math.isclose(float(d), r.paper_value, rel_tol=1e-9) for d in digits), (
                f"{r.key}: {r.paper_value} not in the quote {r.quote!r}"
            )


def test_stu_geometry_rows_against_table2_closed_forms(rows):
    """Eqs. (2), (3) evaluated here by hand from Table 2 (an independent evaluation of the printed formulas)."""
    s, th, ln, le = 35.0, 2.093, 100.0, 18.0
    rmax = (s / (2 * math.sin(th / 2)) + ln - le) * math.tan(th / 2)
    rmin = (s + 2 * ln * math.sin(th / 2)) / (2 * math.cos(th / 2) + th * math.sin(th / 2))
    by = {r.key: r for r in rows}
    assert by["stu.r_max_bohe"].model_value == pytest.approx(rmax, rel=1e-12)
    assert by["stu.r_min_bohe"].model_value == pytest.approx(rmin, rel=1e-12)
    assert by["stu.r_max_bohe"].agreement()["pass"] and by["stu.r_min_bohe"].agreement()["pass"]


def test_summary_counts(rows):
    s = summary(rows)
    for p, c in s.items():
        assert c["rows"] == c["pass"] + c["fail"] + c["not_compared"] == sum(r.paper == p for r in rows)


def test_cli_json_text_and_markdown(computed_once):
    code, out, err = run_cli(["reproduce", "stu", "--json"])
    assert code == 0, err
    data = json.loads(out)
    assert {r["paper"] for r in data["rows"]} == {"stu"} and data["summary"]["stu"]["rows"] == len(data["rows"])
    code, out, _ = run_cli(["reproduce", "stu"])
    assert code == 0 and "R_max^BOHE" in out and "rows agree" in out
    code, out, _ = run_cli(["reproduce", "stu", "--markdown"])
    assert code == 0 and out.count("\n| ") >= 5 and "Source:" in out


def test_cli_bad_paper_is_exit_2():
    code, _, err = run_cli(["reproduce", "nope"])
    assert code == 2 and "invalid choice" in err


def test_cli_out_writes_page_plots_and_json(tmp_path, computed_once):
    code, _, err = run_cli(["reproduce", "stu", "--out", str(tmp_path / "rep")])
    assert code == 0, err
    d = tmp_path / "rep"
    page = (d / "index.html").read_text()
    assert "Reproduction report" in page and "reproduce_stu.png" in page
    assert (d / "reproduce_stu.png").stat().st_size > 1000
    assert json.loads((d / "reproduce.json").read_text())["rows"]
    assert (d / "report.md").read_text().startswith("# Reproduction report")


@pytest.mark.parametrize("name", ["stu_soccer_ball", "pet_sheet", "sushi_rice"])
def test_plain_plan_is_a_short_summary_of_the_json(name):
    """Plain ``plan`` prints at most 30 lines whose numbers are the --json plan's (to their 3 printed digits)."""
    f = str(Path(__file__).resolve().parents[1] / "problems" / f"{name}.toml")
    code, out, _ = run_cli(["plan", f])
    assert code == 0 and 3 <= len(out.strip().splitlines()) <= 30
    assert "n/a" not in out and " - " not in out
    code, js, _ = run_cli(["plan", f, "--json"])
    d = json.loads(js)
    key = {"stu_soccer_ball": "vacuum_kpa", "pet_sheet": "f_cr_n", "sushi_rice": "expected_stop_max_mm"}[name]
    assert f"{d[key]:.3g}" in out
