"""``graspopt log export``: run logs through MCAP and back, sample by sample (read with the ``mcap`` reader).

The reference is the CSV itself, parsed here with :mod:`csv` and ``float`` (independent of the exporter's
numpy parsing); every value must come back bit for bit (tolerance 0) and every timestamp as
``round(t_s * 1e9)`` ns. Logs are real runs on the simulated gripper (``graspopt run``).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from graspopt.cli import main

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("runs")
    logs = {}
    for name, problem, extra in (
        ("tofu", "sushi_rice", []),
        ("melon", "stu_melon", []),
        ("spike", "sushi_rice", ["--fault", "spike"]),
    ):
        log = d / f"{name}.csv"
        main(["run", str(ROOT / "problems" / f"{problem}.toml"), "--log", str(log), "--json", *extra])
        assert log.is_file()
        logs[name] = log
    return logs


def _read_csv(path: Path) -> dict[str, list[float]]:
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    return {h: [float(r[j]) for r in rows[1:]] for j, h in enumerate(rows[0])}


def _read_mcap(path: Path) -> tuple[dict[str, list], dict[str, str], dict]:
    by_topic: dict[str, list] = {}
    schemas: dict[str, str] = {}
    with path.open("rb") as fh:
        reader = make_reader(fh)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            schemas[channel.topic] = schema.data.decode()
            by_topic.setdefault(channel.topic, []).append((message.log_time, json.loads(message.data)))
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    return by_topic, schemas, meta


@pytest.mark.parametrize("name", ["tofu", "melon", "spike"])
def test_export_round_trips_every_sample(runs, tmp_path, capsys, name):
    log = runs[name]
    out = tmp_path / f"{name}.mcap"
    assert main(["log", "export", str(log), "-o", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["samples"] == len(log.read_text().splitlines()) - 1
    ref = _read_csv(log)
    side = json.loads(log.with_suffix(".json").read_text())
    got, schemas, meta = _read_mcap(out)
    t = ref["t_s"]
    topics = {"pressure_kpa": "/pressure", "position_mm": "/position", "vacuum_kpa": "/vacuum"}
    present = [c for c in topics if c in ref]
    assert present and set(topics[c] for c in present) <= set(got)
    for col in present:
        msgs = got[topics[col]]
        assert len(msgs) == len(t)
        assert [m[1]["t_s"] for m in msgs] == t
        assert [m[1][col] for m in msgs] == ref[col]  # bit for bit
        assert [m[0] for m in msgs] == [round(x * 1e9) for x in t]
        assert col in json.loads(schemas[topics[col]])["properties"]
    events = side.get("events", [])
    ev = got.get("/events", [])
    assert [m[1]["name"] for m in ev] == [e["name"] for e in events]
    assert [m[1]["index"] for m in ev] == [e["index"] for e in events]
    assert [m[0] for m in ev] == [round(t[e["index"]] * 1e9) for e in events]
    stops = [e for e in events if e["name"] == "stop"]
    assert [m[1].get("reason") for m in got.get("/stop", [])] == [e.get("reason") for e in stops]
    phases = [m[1]["phase"] for m in got["/phase"]]
    named = [e["phase"] for e in events if e["name"] == "phase"]
    assert phases == (named or ["start", *[e["name"] for e in events]])
    assert json.loads(meta["graspopt.sidecar"]["json"])["events"] == events


def test_expected_content_of_each_run(runs, tmp_path):
    """What each kind of run logs: fluid pressure for the fragile grasp, vacuum and phases for the STU hand."""
    out = {}
    for name, log in runs.items():
        out[name] = tmp_path / f"{name}.mcap"
        assert main(["log", "export", str(log), "-o", str(out[name])]) == 0
    tofu, _, _ = _read_mcap(out["tofu"])
    melon, _, _ = _read_mcap(out["melon"])
    spike, _, _ = _read_mcap(out["spike"])
    assert "/pressure" in tofu and "/vacuum" not in tofu
    assert "/vacuum" in melon and "/pressure" not in melon
    assert [m[1]["phase"] for m in melon["/phase"]][:3] == ["close", "vacuum", "lift"]
    assert [m[1]["reason"] for m in spike["/stop"]] == ["invalid_sample"]


def test_detect_still_reads_the_csv(runs, capsys):
    log = runs["tofu"]
    side = json.loads(log.with_suffix(".json").read_text())
    cp = next(e for e in side["events"] if e["name"] == "cp")
    assert main(["detect", str(log), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cp_index"] == cp["index"]


def test_bad_log_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t_s,pressure_kpa\n0.0,1.0\n0.001,abc\n")
    assert main(["log", "export", str(bad), "-o", str(tmp_path / "x.mcap")]) == 2
    err = capsys.readouterr().err
    assert "row 1" in err and "pressure_kpa" in err and "Traceback" not in err
