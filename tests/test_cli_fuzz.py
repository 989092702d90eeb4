"""Fuzz every ``graspopt`` sub-command with bad input: no traceback, exit 1 or 2, one line on stderr.

Sub-commands are discovered from the CLI's own parser (:func:`graspopt.cli.build_parser`), so a command added
later is fuzzed too, with generic bad input built from its argparse actions: unknown flags, missing values,
values no numeric flag accepts, bad choices, and bad paths for its positionals. Today's commands also get
specific tables: a valid base command line mutated one flag at a time with values outside the flag's range,
malformed problem/study TOML (every numeric key replaced by values of the wrong type, non-finite or too large
numbers, deep nesting, broken syntax) and malformed CSV logs. Every command gets at least
:data:`MIN_CASES` inputs. All runs are in-process through ``main(argv)`` (``tests/_cli.py``); a few
subprocess runs prove that nothing reaches the real stderr as a traceback.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from graspopt.cli import build_parser
from tests._cli import run_cli

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
STUDIES = PROBLEMS / "studies"
MIN_CASES = 300

#: values no numeric flag accepts (not a number, not finite, or not representable)
BAD_NUMBERS = [
    "nan",
    "NaN",
    "inf",
    "-inf",
    "Infinity",
    "1e309",
    "-1e309",
    "abc",
    "",
    " ",
    "1,5",
    "0x1g",
    "1e",
    "--",
    "\u22121",
    "1_0_",
    "9" * 5000,
    "1e99999",
    "\x00",
    "0.0.1",
    "½",
    "+-1",
    "1e3e3",
]
#: strings no path/URL/name flag accepts
BAD_STRINGS = ["/proc/nonexistent/dir/x.csv", "/dev/null/sub/x", "\x00bad"]


# --- discovery -----------------------------------------------------------------------------------------
def _leaves(
    parser: argparse.ArgumentParser, path: tuple[str, ...] = ()
) -> list[tuple[tuple[str, ...], argparse.ArgumentParser]]:
    out = []
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if path:
        out.append((path, parser))
    for sp in subs:
        seen = set()
        for name, child in sp.choices.items():
            if id(child) in seen:  # aliases
                continue
            seen.add(id(child))
            out += _leaves(child, (*path, name))
    return out


COMMANDS = _leaves(build_parser())
COMMAND_IDS = [" ".join(p) for p, _ in COMMANDS]


def _is_numeric(action: argparse.Action) -> bool:
    t = action.type
    return t in (int, float) or getattr(t, "__name__", "") in ("number", "integer")


def _value_options(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    return [
        a
        for a in parser._actions
        if a.option_strings and a.nargs != 0 and not isinstance(a, argparse._HelpAction | argparse._VersionAction)
    ]


def _positionals(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    return [a for a in parser._actions if not a.option_strings and not isinstance(a, argparse._SubParsersAction)]


# --- fixtures: files the cases point at -------------------------------------------------------------
@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("fuzz")
    f = {
        "missing": d / "missing.toml",
        "dir": d,
        "empty": d / "empty.toml",
        "binary": d / "binary.toml",
        "nul": d / "nul.toml",
        "garbage": d / "garbage.toml",
        "long": d / "long.toml",
        "deep": d / "deep.toml",
        "csv_as_toml": d / "log.toml",
    }
    f["empty"].write_text("")
    f["binary"].write_bytes(bytes(range(256)) * 8)
    f["nul"].write_bytes(b'name = "x\0y"\n[gripper]\nkind = "fluid-gripper"\n')
    f["garbage"].write_text("this is = = not [toml\n")
    f["long"].write_text("x = " + "9" * 5000 + "\n")
    f["deep"].write_text("x = " + "[" * 3000 + "]" * 3000 + "\n")
    f["csv_as_toml"].write_text("t_s,pressure_kpa\n0,1\n")
    return f


def _generic_cases(path: tuple[str, ...], parser: argparse.ArgumentParser, files: dict[str, Path]) -> list[list[str]]:
    """Bad input for any command, from its argparse actions alone."""
    pos = _positionals(parser)
    bad_pos = [str(files["missing"])]
    filler = [bad_pos[0]] * len([a for a in pos if a.nargs not in ("?", "*")])
    cases: list[list[str]] = []
    for i in range(120):  # unknown flags, in several spellings
        cases.append([*path, *filler, f"--no-such-flag-{i}"])
    cases += [[*path, *filler, x] for x in ("-Z", "--=", "---", "--no-such=1", "-Zq", "--jsonn", "--json=1")]
    cases.append([*path, *filler, "surplus", "arguments", "here"])
    for a in _value_options(parser):
        opt = a.option_strings[-1]
        if a.nargs in (None, 1):
            cases.append([*path, *filler, opt])  # the value is missing
        if a.choices:
            cases += [[*path, *filler, opt, v] for v in ("not-a-choice", "", "\x00")]
        elif _is_numeric(a):
            cases += [[*path, *filler, opt, v] for v in BAD_NUMBERS]
        else:
            cases += [[*path, *filler, opt, v] for v in BAD_STRINGS]
    for k, a in enumerate(pos):
        if a.choices:
            cases += [[*path, *filler[:k], v] for v in ("not-a-choice", "", "\x00")]
            continue
        for name in ("missing", "dir", "empty", "binary", "nul", "garbage", "long", "deep"):
            args = list(filler)
            if k < len(args):
                args[k] = str(files[name])
            else:
                args.append(str(files[name]))
            cases.append([*path, *args])
        cases.append([*path, *filler[:k], "a\x00b"])
    i = 0
    while len(cases) < MIN_CASES + 20:  # unknown flags with values, then surplus arguments, until enough
        v = BAD_NUMBERS[i % len(BAD_NUMBERS)]
        cases.append([*path, *filler, f"--unknown-{i}={v}"] if i % 2 else [*path, *filler, f"surplus-{i}", v])
        i += 1
    return cases


# --- specific tables: today's commands -----------------------------------------------------------------
NUMERIC_KEY = re.compile(r"^(\s*[A-Za-z_][A-Za-z0-9_]*\s*=\s*)(-?[0-9][0-9_.eE+-]*)(\s*(#.*)?)$", re.M)
BAD_TOML_VALUES = [
    '"text"',
    "true",
    "nan",
    "inf",
    "-inf",
    "[1, 2]",
    "{ a = 1 }",
    "9" * 400,
    "-" + "9" * 400,
    "1e999",
    "[[[[1]]]]",
    "''",
    "1979-05-27",
]


def _toml_mutations(src: Path, out: Path, values=BAD_TOML_VALUES) -> list[Path]:
    """``src`` with one numeric value replaced by each bad value, plus structural breakage."""
    text = src.read_text()
    paths = []
    for i, m in enumerate(NUMERIC_KEY.finditer(text)):
        for j, v in enumerate(values):
            p = out / f"{src.stem}-{i}-{j}.toml"
            p.write_text(text[: m.start(2)] + v + text[m.end(2) :])
            paths.append(p)
    broken = {
        "unclosed": text.replace("[object]", "[object", 1),
        "dupkey": text.replace("[object]", '[object]\nkind = "x"', 1),
        "duptable": text + '\n[object]\nkind = "fragile"\n',
        "unknown_top": "bogus_key = 1\n" + text,
        "unknown_section_key": text.replace("[task]", "[task]\nno_such_key_mm = 1", 1),
        "no_task": text.split("[task]")[0],
        "wrong_kind": re.sub(r'(\[object\]\s*\nkind\s*=\s*)"[^"]*"', r'\1"teapot"', text, count=1),
        "nul": text.replace("[task]", "[task]\x00", 1),
        "deep": text + "\nzz = " + "[" * 2000 + "]" * 2000 + "\n",
        "bom_binary": "\ufeff" + text + "\n\udcff" if False else text + "\n\x01\x02 = 3\n",
        "inline_table_kind": text.replace("[object]", "object = { kind = 1 }\n[objectx]", 1),
        "model_missing": text.replace("[gripper]", '[gripper]\nmodel = "/nonexistent/model.urdf"', 1),
        "model_binary": text.replace("[gripper]", f'[gripper]\nmodel = "{sys.executable}"', 1),
        "model_wrong_gripper": text.replace("[gripper]", '[gripper]\nmodel = "stu-hand"', 1)
        if "fluid-gripper" in text
        else text.replace("[gripper]", '[gripper]\nmodel = "fluid-gripper"', 1),
    }
    for name, t in broken.items():
        if t == text:
            continue
        p = out / f"{src.stem}-{name}.toml"
        p.write_text(t, errors="surrogateescape")
        paths.append(p)
    return paths


def _good_csv(path: Path) -> Path:
    rows = ["t_s,pressure_kpa,position_mm"]
    for i in range(3000):
        t = i * 1e-3
        p = 3.0 + (0.002 * ((i * 7919) % 13 - 6)) + (2.0 * max(0.0, t - 1.0)) + (3.0 * max(0.0, t - 2.0))
        rows.append(f"{t!r},{p!r},{t * 2!r}")
    path.write_text("\n".join(rows) + "\n")
    return path


def _csv_mutations(good: Path, out: Path) -> list[Path]:
    lines = good.read_text().splitlines()
    head, body = lines[0], lines[1:]
    n = len(body)
    variants: dict[str, str] = {
        "empty": "",
        "header_only": head + "\n",
        "wrong_header": "time,p\n" + "\n".join(body),
        "no_pressure": "t_s,position_mm\n" + "\n".join(r.split(",")[0] + ",0" for r in body),
        "binary": "\x00\x01\x02\xff",
        "one_row": head + "\n" + body[0] + "\n",
        "reversed_time": head + "\n" + "\n".join(reversed(body)),
        "repeated_time": head + "\n" + "\n".join(body[:5] + [body[4]] + body[5:]),
        "huge_field": head + "\n" + "\n".join(body[:100]) + "\n" + "1" * 200_000 + "\n",
        "semicolons": "\n".join(r.replace(",", ";") for r in [head, *body]),
    }
    for k in range(0, n, max(1, n // 12)):
        for j, v in enumerate(["nan", "inf", "-inf", "abc", "", "1e308", "-1e308", "1e999", "9" * 400, "0x10"]):
            rows = list(body)
            t, p, x = rows[k].split(",")
            rows[k] = f"{t},{v},{x}"
            variants[f"p{k}-{j}"] = head + "\n" + "\n".join(rows)
        rows = list(body)
        rows[k] = rows[k].split(",")[0]
        variants[f"short{k}"] = head + "\n" + "\n".join(rows)
        rows = list(body)
        rows[k] = "nan," + ",".join(rows[k].split(",")[1:])
        variants[f"tnan{k}"] = head + "\n" + "\n".join(rows)
    paths = []
    for name, text in variants.items():
        p = out / f"log-{name}.csv"
        p.write_text(text, errors="surrogateescape")
        paths.append(p)
    # a good CSV with a broken sidecar
    for name, side in {"badjson": "{not json", "list": "[1, 2]", "types": '{"detector": {"beta": "x"}}'}.items():
        p = out / f"side-{name}.csv"
        p.write_text(good.read_text())
        p.with_suffix(".json").write_text(side)
        paths.append(p)
    return paths


def _mutate_flags(base: list[str], table: dict[str, list[str]]) -> list[list[str]]:
    """``base`` with one flag set to each of its bad values (the flag added if ``base`` lacks it)."""
    out = []
    for flag, values in table.items():
        for v in values:
            argv = list(base)
            if flag in argv:
                argv[argv.index(flag) + 1] = v
            else:
                argv += [flag, v]
            out.append(argv)
    return out


NEG = ["-1", "-0.5", "-1e300"]
HUGE = ["1e300", "1e12"]


def _specific_cases(path: tuple[str, ...], files: dict[str, Path], tmp: Path) -> list[list[str]]:
    gel = str(PROBLEMS / "gelatin.toml")
    cmd = " ".join(path)
    if cmd == "plan":
        return [
            ["plan", str(p)]
            for src in ("gelatin", "pet_sheet", "stu_soccer_ball")
            for p in _toml_mutations(PROBLEMS / f"{src}.toml", tmp)
        ]
    if cmd == "run":
        cases = [["run", str(p)] for p in _toml_mutations(PROBLEMS / "gelatin.toml", tmp)]
        cases += _mutate_flags(
            ["run", gel],
            {
                "--seed": NEG + ["1.5", "1e30", str(2**64)],
                "--fault": ["bogus", "leak", "", "LEAK"],  # leak: a vacuum fault on the fluid gripper
                "--fault-onset-s": ["3"],  # without --fault
                "--log": ["/proc/x/run.csv", str(tmp / "run.txt"), str(tmp)],
                "--driver": [
                    "tcp://127.0.0.1:1",
                    "modbus://127.0.0.1:notaport",
                    "modbus://127.0.0.1:99999",
                    "modbus://127.0.0.1:0",
                    "modbus://:502",
                    "modbus://h:1?period=-1",
                    "modbus://h:1?x=1",
                    "modbus://h:1?timeout=nan",
                    "serial:///dev/null",
                    "sim://",
                    "SIM",
                    "",
                    "modbus://h:-5",
                ],
            },
        )
        cases += _mutate_flags(["run", gel, "--fault", "spike"], {"--fault-onset-s": NEG + HUGE + ["nan", "inf"]})
        stu = str(PROBLEMS / "stu_soccer_ball.toml")
        cases += _mutate_flags(
            ["run", stu],
            {
                "--driver": [
                    "modbus://[::1",
                    "serial://",
                    "serial:///dev/null?time_scale=-1",
                    "serial:///x?time_scale=nan",
                    "serial:///x?bogus=1",
                    "serial:///nonexistent/tty",
                    "modbus://h:1?io_rate=0",
                ],
                "--fault": ["nope"],
            },
        )
        return cases
    if cmd == "detect":
        good = _good_csv(tmp / "good.csv")
        cases = [["detect", str(p)] for p in _csv_mutations(good, tmp)]
        cases += _mutate_flags(
            ["detect", str(good)],
            {
                "--threshold-kpa": NEG + ["0", "nan", "inf"],
                "--beta": NEG + ["nan", "inf"],
                "--baseline-s": NEG + ["0", "nan", "1e9"],
                "--min-samples": NEG + ["0", "1.5", str(10**9)],
                "--plot": [str(tmp / "x.txt"), str(tmp / "noext"), "/proc/x/y.png", str(tmp)],
            },
        )
        return cases
    if cmd == "study":
        cases = []
        for src in ("fluid_fingertip", "stu_geometry", "sheet_stiffness"):
            values = [v for v in BAD_TOML_VALUES if v != "[1, 2]"] + ["-5", "1e12"]  # a list is a parameter axis
            cases += [
                ["study", str(p), "--out", str(tmp / "o"), "--workers", "0", "--limit", "1", "--no-plots"]
                for p in _toml_mutations(STUDIES / f"{src}.toml", tmp, values)
            ]
        base = ["study", str(STUDIES / "fluid_fingertip.toml"), "--out", str(tmp / "o2")]
        cases += _mutate_flags(
            base,
            {
                "--workers": NEG + ["1000", "1.5", "nan"],
                "--limit": NEG + ["0", "1.5"],
                "--connect-timeout": NEG + ["0", "nan", "inf", "1e9"],
                "--scheduler": [
                    "bogus",
                    "tcp://127.0.0.1:notaport",
                    "tcp://127.0.0.1:99999",
                    "http://x:1",
                    "",
                    "tcp://:1",
                ],
                "--out": ["/proc/x/y", str(files["binary"])],
            },
        )
        return cases
    if cmd == "sheet":
        base = [
            "sheet",
            "--length-mm",
            "100",
            "--width-mm",
            "70",
            "--thickness-mm",
            "0.41",
            "--youngs-gpa",
            "3",
            "--delta-mm",
            "5",
        ]
        return _mutate_flags(
            base,
            {
                "--length-mm": NEG + ["0", "1e9", "nan", "inf", "0.5"],
                "--width-mm": NEG + ["0", "1e9", "nan", "inf", "0.01"],
                "--thickness-mm": NEG + ["0", "50", "15", "nan", "inf", "100"],
                "--youngs-gpa": NEG + ["0", "1e9", "nan", "inf"],
                "--delta-mm": NEG + ["100", "1e9", "nan", "inf"],
            },
        )
    if cmd == "sheet resistible":
        return _mutate_flags(
            ["sheet", "resistible", "--tip", "fluid", "--stroke-mm", "10"],
            {
                "--stroke-mm": NEG + ["0", "1e9", "nan", "inf"],
                "--p0-kpa": NEG + ["1e9", "nan", "inf"],
                "--friction": NEG + ["0", "100", "nan"],
                "--strain-allow": NEG + ["0", "5", "nan"],
                "--thickness-mm": NEG + ["0", "50", "15", "nan"],
                "--tip": ["soft", ""],
            },
        ) + [["sheet", "resistible", "--tip", "rigid", "--stroke-mm", "10", "--p0-kpa", "5"]]  # p0: fluid only
    if cmd == "stu forces":
        base = [
            "stu",
            "forces",
            "--mode",
            "bohe",
            "--mu",
            "0.5",
            "--fn-n",
            "1",
            "--vacuum-kpa",
            "50",
            "--cup-area-mm2",
            "80",
            "--sets",
            "2",
            "--lx-mm",
            "20",
        ]
        cases = _mutate_flags(
            base,
            {
                "--mu": NEG + ["100", "5.5", "nan", "inf"],
                "--fn-n": NEG + ["1e9", "nan", "inf"],
                "--vacuum-kpa": NEG + ["200", "nan", "inf"],
                "--cup-area-mm2": NEG + ["0", "1e12", "nan", "inf"],
                "--sets": NEG + ["0", "100", "1.5"],
                "--lx-mm": NEG + ["0", "1e9", "nan", "inf"],
                "--mode": ["BOHE", "x", "sohe"],  # sohe with --sets/--lx-mm: options that cannot apply
                "--s-mm": NEG + ["0", "1e9", "nan"],
                "--theta-rad": NEG + ["0", "3.2", "nan"],
                "--length-mm": NEG + ["0", "1e9", "nan"],
                "--l-end-mm": NEG + ["0", "200", "nan"],
            },
        )
        cases.append([a for a in base if a not in ("--sets", "2")])  # bohe without --sets
        return cases
    if cmd == "stu range":
        return _mutate_flags(
            ["stu", "range"],
            {
                "--s-mm": NEG + ["0", "1e9", "nan", "inf"],
                "--theta-rad": NEG + ["0", "3.2", "7", "nan", "inf"],
                "--length-mm": NEG + ["0", "1e9", "nan", "5"],
                "--l-end-mm": NEG + ["0", "100", "1e9", "nan"],
                "--root-bend-length-mm": NEG + ["0", "100", "nan"],
            },
        ) + [
            [
                "stu",
                "range",
                "--s-mm",
                "5",
                "--theta-rad",
                "0.3",
                "--length-mm",
                "20",
                "--l-end-mm",
                "2",
                "--root-bend-length-mm",
                "7",
            ]
        ]  # an empty BOHE range: exit 1 with a note
    if cmd == "models show":
        return [
            ["models", "show", v]
            for v in (
                "teapot",
                str(files["binary"]),
                str(files["dir"]),
                str(files["garbage"]),
                str(files["empty"]),
                "/nonexistent.urdf",
                str(files["long"]),
            )
        ]
    if cmd == "models generate":
        out = str(tmp / "m.urdf")
        cases = _mutate_flags(
            ["models", "generate", "stu-hand", "-o", out],
            {
                "--s-mm": NEG + ["0", "1e9", "nan"],
                "--theta-rad": NEG + ["0", "7", "nan"],
                "--length-mm": NEG + ["0", "1e9", "nan"],
                "--segments": NEG + ["0", "1", "100000"],
                "--cup-sets": NEG + ["0", "1000"],
                "--cup-radius-mm": NEG + ["0", "1e9"],
                "--cup-pitch-mm": NEG + ["0", "1e9"],
                "-o": ["/proc/x/m.urdf", str(tmp)],
                "--stroke-max-mm": ["30"],  # a fluid-gripper option on the STU hand
            },
        )
        cases += _mutate_flags(
            ["models", "generate", "fluid-gripper", "-o", out],
            {
                "--fingertip-radius-mm": NEG + ["0", "1e9", "nan"],
                "--initial-gap-mm": NEG + ["0", "nan"],
                "--stroke-max-mm": NEG + ["0", "1e9", "nan"],
            },
        )
        return cases
    if cmd == "schema":
        ro = tmp / "readonly.md"
        ro.write_text("no markers here\n")
        return [["schema", "--write", v] for v in ("/proc/x/README.md", str(ro), str(files["binary"]), str(tmp))] + [
            ["schema", "object", "teapot"],
            ["schema", "bogus"],
        ]
    if cmd in ("bench", "demo"):
        return [[cmd, "--only", v] for v in ("typo", "", "EXECUTION", "\x00")] + (
            [["demo", "--out", "/proc/x/y"], ["demo", "--out", str(files["binary"])]] if cmd == "demo" else []
        )
    return []


# --- the test ------------------------------------------------------------------------------------------
def _check(argv: list[str], code: int, out: str, err: str) -> str | None:
    if "Traceback" in err or "Traceback" in out:
        return "traceback"
    if code not in (1, 2):
        return f"exit {code}"
    lines = [ln for ln in err.splitlines() if ln.strip()]
    if len(lines) != 1:
        return f"{len(lines)} lines on stderr: {err[-300:]!r}"
    return None


@pytest.mark.parametrize(("path", "parser"), COMMANDS, ids=COMMAND_IDS)
def test_bad_input_never_crashes(path, parser, files, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing a case writes may land outside the test's folder
    monkeypatch.delenv("GRASPOPT_DEBUG", raising=False)
    if path[0] == "reproduce":  # the rows are the same for every case: computed once (what is fuzzed is the CLI)
        import functools

        from graspopt.reproduce import registry

        compute = registry.compute
        memo = functools.lru_cache(maxsize=None)(lambda paper, engines: compute(paper, engines=engines))
        monkeypatch.setattr(registry, "compute", lambda paper=None, *, engines=False: list(memo(paper, engines)))
    cases = _specific_cases(path, files, tmp_path) + _generic_cases(path, parser, files)
    assert len(cases) >= MIN_CASES
    failures = []
    for argv in cases:
        code, out, err = run_cli(argv)
        why = _check(argv, code, out, err)
        if why:
            shown = " ".join(a if len(a) < 80 else a[:30] + "..." + a[-40:] for a in argv)
            failures.append(f"{why}: graspopt {shown[:400]!r}")
    assert not failures, f"{len(failures)} of {len(cases)} bad inputs failed:\n" + "\n".join(failures[:40])


def test_every_command_is_covered():
    """Discovery sees every command module (today's, and any added later)."""
    names = {p[0] for p, _ in COMMANDS}
    mods = {p.stem for p in (ROOT / "graspopt" / "commands").glob("*.py") if not p.stem.startswith("_")}
    assert len(names) >= len(mods)
    assert {"plan", "run", "detect", "study", "sheet", "stu", "models", "schema", "bench", "demo"} <= names


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "/nonexistent/problem.toml"],
        ["run", str(PROBLEMS / "gelatin.toml"), "--driver", "modbus://127.0.0.1:notaport"],
        ["stu", "forces", "--mode", "bohe", "--mu", "nan", "--fn-n", "1", "--vacuum-kpa", "50", "--cup-area-mm2", "80"],
        ["sheet", "--length-mm", "100"],
    ],
)
def test_real_stderr_has_one_line_and_no_traceback(argv, tmp_path):
    env = {**os.environ, "GRASPOPT_RUN_DIR": str(tmp_path)}
    env.pop("GRASPOPT_DEBUG", None)
    r = subprocess.run(
        [sys.executable, "-m", "graspopt.cli", *argv],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_debug_env_shows_the_traceback(tmp_path, monkeypatch):
    monkeypatch.setenv("GRASPOPT_DEBUG", "1")
    code, _, err = run_cli(["run", str(PROBLEMS / "gelatin.toml"), "--driver", "modbus://127.0.0.1:notaport"])
    assert code == 2 and "Traceback" in err and err.strip().splitlines()[-1].startswith("graspopt: error: --driver")
