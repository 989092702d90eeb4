"""The demo page reads for a stranger: every term defined before its first use, no "n/a", no "-" for a value,
no negative distance past contact, no negative force, no bare nan/None.

The page is read as a browser shows it (text in document order, ``<style>`` and ``<title>`` left out); a term's
definition is its ``<dfn data-term=KEY>`` (graspopt/demo/_terms.py). The checker is first shown to catch each
defect on a page built from the old demo lines, so the tests on the real page can fail.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser

import pytest

from graspopt.cli import main
from graspopt.demo._terms import TERMS, binding_text
from graspopt.viz.report import StepReport, write_index

#: a value shown as nothing, a negative distance past contact, a negative force, a bare nan or None
DEFECTS = {
    "n/a": re.compile(r"n/a"),
    "dash for a value": re.compile(r"\s-\s+(mm|N|kPa|Pa|s)\b"),
    "negative distance past contact": re.compile(r"-\d+(\.\d+)?\s*mm past contact"),
    "range with a hyphen (reads as a minus)": re.compile(r"\d-\d+(\.\d+)?\s*(mm|N|kPa|Pa)\b"),
    "negative force": re.compile(r"(?<![\w^e])-\d+(\.\d+)?\s*N\b"),
    "bare nan/None": re.compile(r"(?<![\w-])(nan|None|inf)(?![\w.])"),  # not in a file name (pet_sheet-nan.csv)
}


class _Text(HTMLParser):
    """Visible text in order, and where each ``<dfn data-term>`` starts in it."""

    def __init__(self) -> None:
        super().__init__()
        self.parts: list[str] = []
        self.n = 0
        self.dfn: dict[str, int] = {}
        self._skip = 0

    def handle_starttag(self, tag, attrs):
        if tag in ("style", "title", "script"):
            self._skip += 1
        if tag == "dfn":
            key = dict(attrs).get("data-term")
            if key is not None:
                self.dfn.setdefault(key, self.n)
        if tag in ("li", "p", "dt", "dd", "h1", "h2", "figcaption", "div"):
            self._add(" \n ")

    def handle_endtag(self, tag):
        if tag in ("style", "title", "script"):
            self._skip -= 1

    def handle_data(self, data):
        if not self._skip:
            self._add(data)

    def _add(self, s: str) -> None:
        self.parts.append(s)
        self.n += len(s)


def read_page(html: str) -> tuple[str, dict[str, int]]:
    p = _Text()
    p.feed(html)
    return "".join(p.parts), p.dfn


def problems(html: str) -> list[str]:
    """Everything a stranger would trip on, as lines naming the defect and its context."""
    text, dfn = read_page(html)
    out = []
    for key, term in TERMS.items():
        m = re.search(term.pattern, text)
        if m is None:
            continue
        if key not in dfn:
            out.append(f"{key!r} used ({text[max(0, m.start() - 40) : m.end() + 20]!r}) but never defined")
        elif dfn[key] > m.start():
            out.append(
                f"{key!r} used at {m.start()} ({text[max(0, m.start() - 40) : m.end() + 20]!r}) before its definition"
            )
    for name, rx in DEFECTS.items():
        for m in rx.finditer(text):
            out.append(f"{name}: {text[max(0, m.start() - 50) : m.end() + 10]!r}")
    return out


OLD_LINES = [
    "stu soccer ball: BOHE, vacuum 51.2 kPa, wire 23.0 N, closed forms F1 52.81 N, F2 n/a N; worst direction 3.00 N",
    "nan    at  5.0 s: pet sheet        sheet    stopped  [invalid_sample] buckled at - mm, p0 3 -> 20 -> 3 kPa",
    "stall  at  3.0 s: gelatin          fragile  stopped  [stall] stop -4.00 mm past contact, p 3.00 kPa",
    "closed form (11) at 0 kPa: F1 -2.06 N; SOCP: None",
]


def test_checker_catches_the_old_defects(tmp_path):
    page = write_index(tmp_path, [StepReport("old", "the old lines", True, OLD_LINES)]).read_text()
    found = "\n".join(problems(page))
    for defect in ("'BOHE' used", "'F2' used", "n/a", "dash for a value", "negative distance past contact"):
        assert defect in found, found
    assert "negative force" in found and "bare nan/None" in found


def test_checker_passes_a_defined_term_and_fails_a_late_one(tmp_path):
    t = TERMS["BOHE"]
    good = write_index(
        tmp_path, [StepReport("a", "a step", True, ["BOHE grasp"], terms=[("BOHE", t.label, t.definition)])]
    )
    assert not [p for p in problems(good.read_text()) if "BOHE" in p]
    late = write_index(
        tmp_path,
        [
            StepReport("a", "a step", True, ["a BOHE grasp"]),
            StepReport("b", "b step", True, ["BOHE again"], terms=[("BOHE", t.label, t.definition)]),
        ],
    )
    assert any("'BOHE' used" in p and "before its definition" in p for p in problems(late.read_text()))


def test_binding_names_read_as_sentences():
    assert (
        binding_text(["tendon_max:+y", "tendon_max:-y"])
        == "the wire tension at the motor's maximum (when resisting +y, -y)"
    )
    assert binding_text(["friction_cone:F2"]) == "a contact at its friction limit (when resisting F2)"
    assert binding_text([]) == "nothing binds"


def _page(out, only):
    args = ["demo", "--out", str(out)]
    for name in only:
        args += ["--only", name]
    assert main(args) == 0
    return (out / "index.html").read_text()


def test_page_defines_every_term_and_shows_no_nonsense(tmp_path, capsys):
    """The steps with the known defects (STU plans, the sheet, the three executions and their faults) and the
    fragile grasps that define SP/CP/ΔRMSE; the design study and the reproduction summary: ``make slow``."""
    page = _page(tmp_path / "demo", ("models", "fragile", "stu", "sheet", "view", "execution"))
    assert problems(page) == []
    text, _ = read_page(page)
    # the named values that replaced the old defects
    assert "stopped before buckling" in text
    assert re.search(r"stopped \d+\.\d\d mm before reaching the object", text)
    assert re.search(r"required force 2 N in every direction x safety factor 1\.5 = 3\.00 N", text)
    # the least vacuum's certificate at the requirement (the skin's 1 % vacuum margin above it: at most 3.06 N)
    m = re.search(r"certificate per direction: F1 \d+\.\d\d N, F2 (\d\.\d\d) N", text)
    assert m and 3.00 <= float(m.group(1)) <= 3.06
    # regulated at 1.5 x the plan's least vacuum, at most the pump's 80 kPa (the soccer ball needs 60.7 kPa)
    m = re.search(r"(\d+\.\d) kPa = (\d\.\d\d) x the plan's least vacuum (\d+\.\d) kPa", text)
    assert m and float(m.group(1)) == pytest.approx(min(1.5 * float(m.group(3)), 80.0), abs=0.1)
    assert float(m.group(2)) == pytest.approx(float(m.group(1)) / float(m.group(3)), abs=0.01)
    assert re.search(
        r"where each model can hold the ball at all .*F1 closed form \(11\) as printed: from \d+\.\d kPa", text
    )
    assert "F2 (13) as printed has no real value here" in text
    terminal = capsys.readouterr().out
    assert "[BOHE: big-object half-enveloping" in terminal and "n/a" not in terminal


@pytest.mark.slow
def test_whole_page(tmp_path):
    page = _page(tmp_path / "demo", ())
    assert problems(page) == []
