"""``graspopt detect``: JSON fields, replay of a ``graspopt run`` log, bad logs exit 2 naming the row."""

from __future__ import annotations

import json

import numpy as np
import pytest

from graspopt.cli import main
from graspopt.detection import detect
from graspopt.io.logs import RunLog, read_log, write_log
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS as OBJECTS
from graspopt.mechanics.fragile.objects import FragilePlantModel, simulate_compression

from .test_objects import ROOT


@pytest.fixture()
def tofu_log(tmp_path):
    c = simulate_compression(FragilePlantModel(OBJECTS["soft_tofu"]), sample_rate=500.0, t0=1e4, seed=4)
    path = tmp_path / "tofu.csv"
    write_log(path, RunLog(t=c.t, pressure=c.pressure, position=(c.x + 10e-3)))
    return path, c


def test_detect_json_fields(tofu_log, capsys):
    path, c = tofu_log
    assert main(["detect", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"sp_index", "sp_time_s", "cp_index", "cp_time_s", "cp_pressure_kpa", "delta_rmse_kpa"}
    ref = detect(c.t, c.pressure)
    assert out["sp_index"] == ref.sp_index and out["cp_index"] == ref.cp_index
    assert out["cp_time_s"] == pytest.approx(c.t[ref.cp_index], rel=1e-15)
    assert out["cp_pressure_kpa"] == pytest.approx(c.pressure[ref.cp_index] / 1e3, rel=1e-12)
    assert out["delta_rmse_kpa"] > 0.007
    # the detection (default 7 Pa threshold) comes after the start point and before the simulated fracture
    assert out["sp_time_s"] < out["cp_time_s"] < c.fracture_time


def test_detect_options_and_no_cp(tofu_log, capsys):
    path, _ = tofu_log
    assert main(["detect", str(path), "--json", "--threshold-kpa", "1000"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["cp_index"] is None and out["sp_index"] is not None
    assert main(["detect", str(path), "--beta", "3", "--baseline-s", "1.0", "--min-samples", "20"]) == 0
    assert "change point: row" in capsys.readouterr().out


def test_plot(tofu_log, tmp_path, capsys):
    path, _ = tofu_log
    png = tmp_path / "fig.png"
    assert main(["detect", str(path), "--plot", str(png), "--json"]) == 0
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


def test_replay_of_run_log_finds_the_same_sp_and_cp(tmp_path, capsys):
    log = tmp_path / "run.csv"
    assert (
        main(
            [
                "run",
                str(ROOT / "problems" / "sushi_rice.toml"),
                "--driver",
                "sim",
                "--seed",
                "7",
                "--log",
                str(log),
                "--json",
            ]
        )
        == 0
    )
    run = json.loads(capsys.readouterr().out)
    assert main(["detect", str(log), "--json"]) == 0
    det = json.loads(capsys.readouterr().out)
    assert (det["sp_index"], det["cp_index"]) == (run["sp_index"], run["cp_index"])
    assert det["cp_time_s"] == run["cp_time_s"]
    assert det["delta_rmse_kpa"] == run["delta_rmse_kpa"]
    side = json.loads(log.with_suffix(".json").read_text())
    assert [e["name"] for e in side["events"]][:2] == ["sp", "cp"]
    assert side["events"][1]["index"] == run["cp_index"]
    lg = read_log(log)
    assert lg.position is not None and len(lg) == run["samples"]


def _write(tmp_path, text: str):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    return p


GOOD = "".join(f"{1000 + 0.01 * i!r},{3.0 + (0.001 if i % 2 else 0.0)!r},0.0\n" for i in range(300))


@pytest.mark.parametrize(
    "text, needle",
    [
        ("time,pressure_kpa\n1,2\n", "missing column 't_s'"),
        ("t_s,position_mm\n1,2\n", "missing column 'pressure_kpa'"),
        ("t_s,pressure_kpa,position_mm\n" + GOOD + "1003.0,abc,0\n", "row 300 (line 302) pressure_kpa = 'abc'"),
        ("t_s,pressure_kpa,position_mm\n" + GOOD + "1003.0,nan,0\n", "row 300 (line 302) pressure_kpa = 'nan'"),
        ("t_s,pressure_kpa,position_mm\n" + GOOD + "1003.0,inf,0\n", "expected a finite number"),
        ("t_s,pressure_kpa,position_mm\n" + GOOD + "1002.0,3.0,0\n", "row 300 (line 302) t_s = 1002.0"),
        ("t_s,pressure_kpa\n1000.0,3.0\n1000.1,3.0\n", "baseline window"),
        ("t_s,pressure_kpa\n", "no data rows"),
    ],
)
def test_bad_logs_exit_2_naming_the_row(tmp_path, capsys, text, needle):
    p = _write(tmp_path, text)
    assert main(["detect", str(p)]) == 2
    err = capsys.readouterr().err
    assert needle in err and str(p) in err


def test_bad_flag_exit_2(tofu_log, capsys):
    path, _ = tofu_log
    assert main(["detect", str(path), "--threshold-kpa", "-1"]) == 2
    assert "--threshold-kpa" in capsys.readouterr().err


def test_log_roundtrip_is_exact(tmp_path):
    t = 1e4 + np.arange(50) * 1e-3
    p = 3000.0 + np.arange(50) * 1.0
    path, side = write_log(tmp_path / "x.csv", RunLog(t=t, pressure=p, position=np.zeros(50), meta={"a": 1}))
    lg = read_log(path)
    np.testing.assert_array_equal(lg.t, t)
    np.testing.assert_array_equal(lg.pressure, (p / 1e3) * 1e3)
    assert lg.meta["a"] == 1 and lg.meta["format"] == "graspopt-log/1"


def test_a_log_saved_with_a_byte_order_mark_reads_the_same(tofu_log, tmp_path, capsys):
    """Spreadsheets save UTF-8 CSV with a byte-order mark: the same log, BOM first, gives the same detection
    (and the same MCAP export) as the plain file."""
    path, _ = tofu_log
    bom = tmp_path / "tofu_bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    a, b = read_log(path), read_log(bom)
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.pressure, b.pressure)
    assert main(["detect", str(path), "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(["detect", str(bom), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    assert main(["log", "export", str(bom), "-o", str(tmp_path / "bom.mcap")]) == 0
