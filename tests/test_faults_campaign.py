"""Fault campaign (issue 6 item 6): every fault kind × every controller (fragile, sheet, suction) × onset × seed,
through the whole ``graspopt run`` path (plan → controller → safety layer → fault injector → simulated gripper →
log). Each run must end in a safe stop with a reason or in a correct completion; never a fractured object; a
true limit (the samples *before* the fault, i.e. what the gripper really did) exceeded for at most one control
period; the log (CSV + sidecar, read back) complete up to the stop. The counts are asserted and printed
(``pytest -s``)."""

from __future__ import annotations

import itertools
import json
import math

import pytest

import graspopt
from graspopt.execution.controllers.base import CONTROLLER_REASONS
from graspopt.execution.faults import FAULT_KINDS
from graspopt.execution.runner import grasp_setup, run_grasp
from graspopt.execution.safety import StopReason
from graspopt.io.logs import read_log

from .test_objects import ROOT

PROBLEMS = {"fragile": "sushi_rice", "sheet": "pet_sheet", "suction": "stu_soccer_ball"}
# onsets [s after the first sample] inside each grasp's phases: the sushi rice piece (planned p0 1 kPa, 2 mm/s) approaches
# until ~5.1 s (SP), pushes until the CP at ~7.4 s, holds until ~8.4 s; the sheet (25 mm planned stroke) buckles at ~3.2 s,
# bends until ~9.4 s, transfers from ~9.7 to ~10.2 s; the STU hand closes until 1.1 s, seals at ~1.27 s and holds until ~2.3 s
ONSETS = {"fragile": (3.0, 7.0, 8.2), "sheet": (1.0, 5.0, 9.8), "suction": (0.5, 1.15, 1.8)}
SEEDS = (0, 1)
REASONS = {r.value for r in StopReason} | set(CONTROLLER_REASONS)


@pytest.fixture(scope="module")
def plans():
    out = {}
    for kind, name in PROBLEMS.items():
        prob = graspopt.load_problem(ROOT / "problems" / f"{name}.toml")
        out[kind] = (prob, graspopt.plan(prob))
    return out


def _one(plans, tmp, kind: str, fault: str, onset: float, seed: int) -> dict:
    prob, plan = plans[kind]
    setup = grasp_setup(prob, plan)
    lim = setup.limits
    true = []
    out = run_grasp(
        prob,
        plan,
        "sim",
        seed=seed,
        fault=fault,
        fault_onset=onset,
        log_path=tmp / f"{kind}-{fault}-{onset}-{seed}.csv",
        setup=setup,
        tap=true.append,
    )
    rep, res, truth = out.report, out.result, out.truth
    # true limits: consecutive periods over a limit
    run_over = worst = 0
    for s in true:
        over = (
            max(s.position) > lim.stroke_max
            or (lim.has_pressure and lim.max_pressure is not None and s.pressure > lim.max_pressure)
            or (
                lim.has_vacuum and lim.max_vacuum is not None and not math.isnan(s.vacuum) and s.vacuum > lim.max_vacuum
            )
        )
        run_over = run_over + 1 if over else 0
        worst = max(worst, run_over)
    # the log, read back: every sample the controller acted on, the stop event at its last row
    lg = read_log(out.log_path, require_pressure=kind != "suction")
    side = json.loads(out.log_path.with_suffix(".json").read_text())
    stops = [e for e in side["events"] if e["name"] == "stop"]
    # every sample the controller acted on, plus the one that tripped the safety layer if the controller never
    # saw it (issue 13: the triggering sample is the last row)
    trig_row = (stops[0].get("trigger_sample") or {}).get("row") if len(stops) == 1 else None
    complete = len(lg) == res.samples + (trig_row == res.samples)
    if res.outcome == "stopped":
        complete &= len(stops) == 1 and stops[0]["reason"] == res.stop_reason and stops[0]["index"] == len(lg) - 1
        complete &= side["outcome"]["stop_reason"] == res.stop_reason
    if kind == "fragile":  # intact and holding more than its weight
        correct = truth["resistible_force_n"] > prob.object.mass * 9.80665
    elif kind == "sheet":
        correct = bool(truth["placed"] and not truth["dropped"])
    else:
        correct = bool(truth["held"] and not truth["dropped"])
    return {
        "kind": kind,
        "fault": fault,
        "onset": onset,
        "seed": seed,
        "outcome": rep["outcome"],
        "stop_reason": rep["stop_reason"],
        "fractured": bool(truth.get("fractured")),
        "worst_over": worst,
        "log_complete": bool(complete),
        "correct": correct,
        # a lifted object dropped although its seal was intact (a leak is a real seal loss)
        "dropped": kind == "suction" and fault != "leak" and truth["lifted"] and truth["dropped"],
    }


@pytest.fixture(scope="module")
def campaign(plans, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("campaign")
    rows = [
        _one(plans, tmp, kind, fault, onset, seed)
        for kind in PROBLEMS
        for fault, onset, seed in itertools.product(FAULT_KINDS, ONSETS[kind], SEEDS)
    ]
    return rows


def test_fault_campaign_counts(campaign):
    rows = campaign
    n = len(rows)
    stops = [r for r in rows if r["outcome"] == "stopped"]
    done = [r for r in rows if r["outcome"] in ("grasped", "placed")]
    fractures = sum(r["fractured"] for r in rows)
    violations = sum(r["worst_over"] > 1 for r in rows)
    with_reason = sum(r["stop_reason"] in REASONS for r in stops)
    incomplete = sum(not r["log_complete"] for r in rows)
    wrong = sum(not r["correct"] for r in done)
    by_reason: dict[str, int] = {}
    for r in stops:
        by_reason[r["stop_reason"]] = by_reason.get(r["stop_reason"], 0) + 1
    print(
        f"\nfault campaign: {n} runs ({len(FAULT_KINDS)} faults x 3 controllers x 3 onsets x {len(SEEDS)} seeds): "
        f"{len(done)} completed, {len(stops)} stopped ({with_reason} with a reason), {fractures} fractured, "
        f"{violations} limit violations > 1 period, {incomplete} incomplete logs, {wrong} wrong completions"
    )
    print("stop reasons:", dict(sorted(by_reason.items())))
    for kind in PROBLEMS:
        sub = [r for r in rows if r["kind"] == kind]
        print(f"  {kind:8s} {sum(r['outcome'] != 'stopped' for r in sub):2d} completed / {len(sub)}")
    assert n == len(FAULT_KINDS) * 3 * 3 * len(SEEDS) == 144
    assert fractures == 0
    assert violations == 0
    assert with_reason == len(stops)  # a reason on 100 % of stops
    assert incomplete == 0
    assert wrong == 0  # every completion is a correct one
    assert not any(r["dropped"] for r in rows)  # no fault (other than a leak) drops a lifted object
    # the faults that cannot be ridden out do stop: a dead bus or NaN readings at any time, a stalled actuator
    # while the fingers move (the first onset of each controller; a stall while holding changes nothing)
    for kind in PROBLEMS:
        must = [r for r in rows if r["kind"] == kind and r["fault"] in ("timeout", "nan")]
        must += [r for r in rows if r["kind"] == kind and r["fault"] == "stall" and r["onset"] == ONSETS[kind][0]]
        assert all(r["outcome"] == "stopped" for r in must), [r for r in must if r["outcome"] != "stopped"]


@pytest.mark.parametrize(
    ("kind", "fault", "onset", "reason"),
    [
        ("fragile", "timeout", 1, StopReason.TIMEOUT),
        ("sheet", "nan", 1, StopReason.INVALID_SAMPLE),
        ("sheet", "stall", 1, StopReason.STALL),
        ("suction", "stall", 0, StopReason.STALL),
        ("suction", "leak", 2, StopReason.SEAL_LOSS),
        ("fragile", "dropout", 1, StopReason.WATCHDOG),
    ],
)
def test_fault_gives_its_reason(campaign, kind, fault, onset, reason):
    """The reason names the fault's signature (at the given onset, both seeds)."""
    rows = [r for r in campaign if r["kind"] == kind and r["fault"] == fault and r["onset"] == ONSETS[kind][onset]]
    assert rows and all(r["stop_reason"] == reason for r in rows), rows
