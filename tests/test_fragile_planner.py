"""The fragile planner: no prior knowledge (never reads [object.physics]), robust over the class, hold check.

The checks recompute outcomes independently through the public simulator (simulate_compression + the
online detector on a *fresh* set of held-out class members), never from the plan's own details. The plans
and the checks run on the FE-built block law (``BlockPlantModel``, the planner's default ``PLAN_LAW``).

On that law none of the five shipped foods plans at ``risk_max = 0`` (measured, 64 draws of each published
class, the system's slope test at 7 Pa): gelatin 6 of 64 at risk, soft tofu 22, sushi 1 (0.02 mm early),
origami and the potato chip 64 of 64 (no linear section before fracture: faces narrower than the bag). The
tests of what a plan carries (margin, hold, fixed settings, the run) therefore use :func:`_accepting`: the
shipped sushi with a user's ``risk_max = 0.05`` and a 5 g piece (the class's smallest shear strength holds
0.12 N at the stop, below the 25 g nigiri's 0.37 N).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import graspopt
from graspopt.cli import main
from graspopt.detection import DetectorConfig
from graspopt.errors import Infeasible
from graspopt.execution.fragile_campaign import with_object_physics
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.block import plant_model
from graspopt.mechanics.fragile.classes import CLASSES, PAPER_OBJECTS, physics_of, with_physics
from graspopt.mechanics.fragile.objects import simulate_compression
from graspopt.planning.fragile.robust import N_MEMBERS, NOISE_LEVELS, PLAN_LAW, PLAN_RATE
from graspopt.planning.planners.fragile import SENSOR_DELAY, plan_fragile, template_of

from .test_objects import NAMES, ROOT


def _load(name: str):
    return graspopt.load_problem(ROOT / "problems" / f"{name}.toml")


ACCEPTING_TOML = {"mass_g = 25.0": "mass_g = 5.0", 'kind = "fragile-grasp"': 'kind = "fragile-grasp"\nrisk_max = 0.05'}


def _accepting_text() -> str:
    """The shipped sushi as a user who accepts 5 % of the class at risk would write it, for a 5 g piece."""
    text = (ROOT / "problems" / "sushi.toml").read_text()
    for a, b in ACCEPTING_TOML.items():
        assert a in text
        text = text.replace(a, b)
    return text


def _accepting():
    pr = _load("sushi")
    return dataclasses.replace(
        pr,
        object=dataclasses.replace(pr.object, mass=5e-3),
        task=dataclasses.replace(pr.task, risk_max=0.05),
    )


def _binomial_upper95(k: int, n: int) -> float:
    """One-sided 95 % upper bound on a fraction (k of n) from the binomial sum P(K <= k; n, p) = 0.05 solved by
    bisection (a second method to the planner's beta quantile)."""
    import math

    if k >= n:
        return 1.0

    def cdf(p):
        return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k + 1))

    lo, hi = k / n, 1.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) > 0.05 else (lo, mid)
    return 0.5 * (lo + hi)


def test_plan_identical_whatever_the_physics_holds(tmp_path, monkeypatch):
    """With the file's physics (the shipped table), with every physics number changed far outside the
    class and computed from scratch (no cache), and with no [object.physics] at all: identical plans."""
    monkeypatch.setenv("GRASPOPT_CACHE", str(tmp_path))
    pr = _accepting()
    a = plan_fragile(pr)
    other = {k: v * 3.7 for k, v in physics_of(PAPER_OBJECTS["sushi"]).items()}
    other["poisson_ratio"] = 0.1
    other["fracture_strain"] = 0.2
    other["post_fracture_drop"] = 0.9
    b = plan_fragile(with_object_physics(pr, other), cache=False)
    c = plan_fragile(dataclasses.replace(pr, object=dataclasses.replace(pr.object, physics=None)), cache=True)
    assert a.values == b.values == c.values
    assert a.details["binding_member"] == b.details["binding_member"] == c.details["binding_member"]


PLANNED: list[str] = []  # the foods whose published class the system grasps safely (block law: none)
REFUSED = ["gelatin", "soft_tofu", "origami", "potato_chip"]  # those it cannot (issue 22, point 6); the 25 g sushi's
# class is safe (0 of 64 at risk) but its weakest surface does not hold 1.5 m g at the stop (insufficient_hold)


def _streaming_stop(model, cfg, gap, x_f, noise, seed):
    """The controller's own streaming detector (make_detector) on the public simulator's press; the
    push [m] at the CP sample, or None."""
    from graspopt.detection import CP, make_detector

    c = simulate_compression(
        model,
        speed=2e-3,
        start_gap=gap,
        duration=(gap + min(x_f, 0.06) + 2e-3) / 2e-3,
        sample_rate=PLAN_RATE,
        noise=noise,
        quantum=1.0,
        seed=seed,
    )
    d = make_detector(cfg)
    for t, p, x in zip(c.t, c.pressure, c.x, strict=True):
        if d.update(float(t), float(p)) == CP:
            return float(x)
    return None


def _model(pr, member, p0):
    return plant_model(member, FluidFingertip(radius=pr.gripper.fingertip_radius).with_pressure(p0), law=PLAN_LAW)


def test_plan_reports_margin_member_and_hold():
    """The reported worst margin is recomputed for the binding member through the public simulator and the
    controller's *streaming* detector (the planner evaluates the same test vectorised), with the margin
    written from its definition min(x_f - x_stop, x_stop - 0.8 x_cp), x_stop the detected push plus the
    overshoot v (5 ms + one sample period); the hold requirement from 1.5 m g. The user accepts 5 % at risk
    (:func:`_accepting`): the binding member is the one at risk, within that budget (measured 0 of 64 at risk:
    the binding member is then the one with the smallest positive margin)."""
    pr = _accepting()
    plan = plan_fragile(pr)
    v = plan.values
    bm = plan.details["binding_member"]
    phys = {k: x for k, x in bm.items() if k not in ("index", "side", "length_mm", "width_mm", "height_mm")}
    member = with_physics(template_of(pr), phys)
    grid = list(dict.fromkeys(c["fluid_pressure_kpa"] for c in plan.details["candidates"]))
    j = grid.index(v["fluid_pressure_kpa"])
    model = _model(pr, member, plan.si["fluid_p0"])
    x_f, x_cp = model.fracture_distance(), model.physical_cp()
    gap = 1.5 * pr.task.baseline * 2e-3 + 1e-3  # the planner's simulated press: 2 mm/s, baseline + 1 mm of gap
    cfg = DetectorConfig(method=v["detector"], beta=v["beta"], threshold=plan.si["threshold"])
    cfg = dataclasses.replace(cfg, baseline=pr.task.baseline, min_samples=pr.task.min_samples)
    over = plan.si["approach_speed"] * (SENSOR_DELAY + 1.0 / pr.task.sample_rate)
    stops = []
    for q, noise in enumerate(NOISE_LEVELS):  # the planner's seeded draws, 1 Pa quantum
        x = _streaming_stop(model, cfg, gap, x_f, noise, 1000 * bm["index"] + j + 100000 * q)
        assert x is not None
        stops.append(x + over)
    margin = min(x_f - max(stops), min(stops) - 0.8 * x_cp)
    # tolerance: one evaluation step of the slope test (5 samples of the 200 Hz, 2 mm/s press: 50 um)
    assert v["worst_margin_mm"] == pytest.approx(margin * 1e3, abs=0.051)
    k = plan.details["risk"]["at_risk"]
    assert (margin <= 0) == (k > 0)  # the binding member is at risk exactly when some member is
    assert 0 <= k <= pr.task.risk_max * N_MEMBERS and v["at_risk_fraction"] == k / N_MEMBERS
    assert v["at_risk_fraction_upper95"] == pytest.approx(_binomial_upper95(k, N_MEMBERS), rel=1e-6)
    # hold: safety factor 1.5 x m g with standard gravity 9.80665 m/s² (3rd CGPM), to rounding
    assert v["hold_required_n"] == pytest.approx(1.5 * pr.object.mass * 9.80665, rel=1e-12)
    assert v["resistible_force_min_n"] >= v["hold_required_n"]
    assert 1.0 <= v["fluid_pressure_kpa"] <= 20.0 and v["approach_speed_mm_per_s"] in (1.0, 2.0)


@pytest.mark.parametrize("name", REFUSED)
def test_a_class_that_cannot_be_grasped_safely_is_refused_with_its_binding_member(name, capsys):
    """Each food's class spans its published ranges; where members fracture before the system's stop the plan
    refuses (exit 1) with the fraction at risk and the binding member, and that member really is at risk:
    the public simulator with the controller's streaming detector stops it at or after its fracture (or not
    at all) at the plan's best p0, or before 0.8 x its CP."""
    pr = _load(name)
    with pytest.raises(Infeasible) as e:
        plan_fragile(pr)
    err = e.value
    assert err.group == "class_at_risk"
    d = err.problem
    assert 0 < d["at_risk"] <= d["members"] and d["at_risk_fraction"] == d["at_risk"] / d["members"]
    assert d["at_risk_fraction"] <= d["at_risk_fraction_upper95"] <= 1
    assert d["at_risk_fraction_upper95"] == pytest.approx(_binomial_upper95(d["at_risk"], d["members"]), abs=1e-6)
    bm = d["binding_member"]
    assert (bm["length_mm"], bm["width_mm"], bm["height_mm"]) == pytest.approx(
        (pr.object.length * 1e3, pr.object.width * 1e3, pr.object.height * 1e3)
    )
    # the binding member lies in the food's published class
    lo_hi = CLASSES[name]
    for k, (lo, hi) in lo_hi.items():
        assert lo - 1e-9 <= bm[k] <= hi + 1e-9, (k, bm[k])
    p0 = float(str(err).split("best p0 ")[1].split(" kPa")[0]) * 1e3
    phys = {k: bm[k] for k in lo_hi}
    model = _model(pr, with_physics(template_of(pr), phys), p0)
    x_f, x_cp = model.fracture_distance(), model.physical_cp()
    gap = 1.5 * pr.task.baseline * 2e-3 + 1e-3
    cfg = DetectorConfig(method=pr.gripper.detector, beta=pr.gripper.sp_beta, threshold=pr.gripper.cp_threshold)
    stops = [
        _streaming_stop(model, cfg, gap, x_f, noise, 1000 * bm["index"] + q * 100000 + 0)
        for q, noise in enumerate(NOISE_LEVELS)
    ]
    over = 2e-3 * (SENSOR_DELAY + 1.0 / pr.task.sample_rate)
    at_risk = any(s is None or s + over >= x_f or s + over < 0.8 * x_cp for s in stops)
    assert at_risk, (stops, x_f, x_cp)
    # the CLI: exit 1, one line naming the fraction and the binding member
    assert main(["plan", str(ROOT / "problems" / f"{name}.toml")]) == 1
    msg = capsys.readouterr().err
    assert "cannot be grasped safely" in msg and "binding member: E" in msg and "fracture stress" in msg


def test_one_threshold_for_the_system():
    """Issue 22, point 3: the detector and its threshold come from the gripper, the same in every plan,
    whatever the object's class or size; the controller runs the detector the planner evaluated."""
    from graspopt.execution.controllers.fragile import params_from_plan

    pr = _accepting()
    gel = _load("gelatin")
    plans = [plan_fragile(pr)]
    big = dataclasses.replace(pr.object, length=0.05)
    plans.append(plan_fragile(dataclasses.replace(pr, object=big)))
    light_gel = dataclasses.replace(gel.object, mass=2e-3)
    gel_task = dataclasses.replace(gel.task, risk_max=0.1)
    plans.append(plan_fragile(dataclasses.replace(gel, object=light_gel, task=gel_task)))
    g = pr.gripper
    for p in plans:
        assert p.values["threshold_kpa"] == pytest.approx(0.007)  # paper 1, Sec. 3: 7 Pa
        assert p.values["detector"] == "slope" == g.detector
        assert p.values["beta"] == 5.0
        assert params_from_plan(p).detector.method == "slope"
    # a per-object threshold in the task is refused with a clear message (it is the gripper's)
    text = (
        (ROOT / "problems" / "origami.toml")
        .read_text()
        .replace('kind = "fragile-grasp"', 'kind = "fragile-grasp"\nthreshold_kpa = 0.04')
    )
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "o.toml"
        f.write_text(text)
        assert main(["plan", str(f)]) == 2


def test_held_out_draws_stop_between_cp_and_fracture():
    """The robustness claim on draws of the published class the planner never saw (seed 7, all kept): the
    plan's p0 and speed, the system detector streaming on a 500 Hz press with 2 Pa noise; the stop in
    [0.8 x CP, fracture) for >= 18 of 20 (the plan: 0 of 64 at risk, 95 % bound 4.6 %; measured 20 of 20 with
    the earlier CP definition, where the plan had 1 of 64 at risk)."""
    from graspopt.detection import CP, make_detector
    from graspopt.mechanics.fragile.classes import sample_draws

    name = "sushi"
    pr = _accepting()
    plan = plan_fragile(pr)
    cfg = DetectorConfig(method=plan.values["detector"], beta=plan.values["beta"])
    ok = 0
    draws = sample_draws(template_of(pr), 20, seed=7, class_name=name)
    for i, o in enumerate(draws):
        model = _model(pr, o, plan.si["fluid_p0"])
        c = simulate_compression(
            model, speed=plan.si["approach_speed"], sample_rate=500.0, noise=2.0, quantum=1.0, seed=i
        )
        det = make_detector(cfg)
        for t, p, x in zip(c.t, c.pressure, c.x, strict=True):
            if det.update(float(t), float(p)) == CP:
                ok += 0.8 * c.cp_distance <= x < c.fracture_distance
                break
    assert ok >= 18, ok


def test_frictionless_or_heavy_object_is_infeasible_before_motion(tmp_path, capsys):
    pr = _accepting()
    with pytest.raises(Infeasible) as e:
        plan_fragile(dataclasses.replace(pr, object=dataclasses.replace(pr.object, friction=0.0)))
    assert e.value.group == "insufficient_hold"
    with pytest.raises(Infeasible) as e:
        plan_fragile(dataclasses.replace(pr, object=dataclasses.replace(pr.object, mass=10.0)))
    assert e.value.group == "insufficient_hold"
    # the CLI: exit 1 for plan and run, one line naming the reason
    text = _accepting_text().replace("mass_g = 5.0", "mass_g = 10000.0")
    f = tmp_path / "heavy.toml"
    f.write_text(text)
    assert main(["plan", str(f)]) == 1
    assert "insufficient_hold" in capsys.readouterr().err
    assert main(["run", str(f), "--json"]) == 1


def test_insufficient_hold_at_the_stop_ends_stopped(tmp_path):
    """A plan computed for a light object, run on the same object 30x heavier: the controller's hold check
    at the change point stops the run (stop_reason insufficient_hold) instead of reporting grasped."""
    from graspopt.execution.controllers.fragile import simulate_fragile_grasp

    pr = _accepting()
    plan = plan_fragile(pr)
    heavy_si = dict(plan.si, hold_required=30 * plan.si["hold_required"])
    heavy = dataclasses.replace(plan, si=heavy_si)
    res, truth, _ = simulate_fragile_grasp(pr, heavy, seed=1)
    assert res.outcome == "stopped" and res.stop_reason == "insufficient_hold"
    assert not truth["fractured"]


def test_fixed_task_settings_are_used():
    pr = _accepting()
    task = dataclasses.replace(pr.task, p0=2e3, approach_speed=1e-3, risk_max=1.0)
    plan = plan_fragile(dataclasses.replace(pr, task=task), cache=False)
    assert plan.values["fluid_pressure_kpa"] == 2.0
    assert plan.values["approach_speed_mm_per_s"] == 1.0
    assert plan.values["threshold_kpa"] == pytest.approx(0.007)


def test_class_ranges_in_schema(capsys):
    import json

    assert main(["schema", "object", "fragile", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["object"]["fragile"]["keys"]
    phys = {r["key"]: r for r in rows if r["key"].startswith("physics.")}
    assert set(phys) == {
        "physics.youngs_modulus_kpa",
        "physics.fracture_stress_kpa",
        "physics.fracture_strain",
        "physics.shear_strength_kpa",
        "physics.fracture_force_n",
        "physics.poisson_ratio",
        "physics.post_fracture_drop",
    }
    for r in phys.values():
        assert r["class_lo"] < r["class_hi"]
    # every paper object lies inside the documented class
    for name in NAMES:
        for k, v in physics_of(PAPER_OBJECTS[name]).items():
            r = phys[f"physics.{k}"]
            assert r["class_lo"] <= v <= r["class_hi"], (name, k, v)
    # a physics key in file units (kPa) lands in SI (Pa) on the object, other fields untouched
    changed = with_physics(PAPER_OBJECTS["gelatin"], {"youngs_modulus_kpa": 30.0})
    assert changed.youngs_modulus == pytest.approx(30.0e3, rel=1e-12)
    assert changed.fracture_strain == PAPER_OBJECTS["gelatin"].fracture_strain


def test_a_run_whose_plan_cannot_hold_is_stopped_insufficient_hold_before_moving(tmp_path, capsys):
    """Friction 0 (an independent fact: 2 mu F = 0 N < weight): `graspopt run --json` exits 1, reports
    `stopped` / `insufficient_hold`, and its log (no rows: nothing moved) says the same."""
    import json
    import re

    text = re.sub(r"(?m)^friction = .*$", "friction = 0.0", _accepting_text())
    f = tmp_path / "chip_mu0.toml"
    f.write_text(text)
    log = tmp_path / "run.csv"
    assert main(["run", str(f), "--json", "--log", str(log)]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["outcome"] == "stopped" and d["stop_reason"] == "insufficient_hold"
    side = json.loads(log.with_suffix(".json").read_text())
    assert side["outcome"]["stop_reason"] == "insufficient_hold"
    assert side["outcome"]["plan_group"] == "insufficient_hold"


def test_the_wrap_law_stays_an_explicit_option():
    """``law="wrap"`` evaluates the class on the older wrap law (member by member), a third name is refused; the
    wrap table's physical CPs are FragilePlantModel's (the second method), the block table's BlockPlantModel's."""
    from graspopt.errors import InvalidInput
    from graspopt.mechanics.fragile.classes import sample_draws
    from graspopt.mechanics.fragile.objects import FragilePlantModel
    from graspopt.planning.fragile import robust as fr

    pr = _load("potato_chip")
    ft = FluidFingertip(radius=pr.gripper.fingertip_radius)
    det = DetectorConfig(method="slope")
    tpl = template_of(pr)
    wrap = fr.member_table(tpl, ft, [2e3], det, "potato_chip", cache=False, law="wrap")
    block = fr.member_table(tpl, ft, [2e3], det, "potato_chip", cache=False, law="fe-block")
    o = sample_draws(tpl, fr.N_MEMBERS, seed=fr.SEED, class_name="potato_chip")[5]
    assert wrap.cp[5, 0] == pytest.approx(FragilePlantModel(o, ft.with_pressure(2e3)).physical_cp(), abs=1e-9)
    assert block.cp[5, 0] == pytest.approx(_model(pr, o, 2e3).physical_cp(), abs=1e-9)
    with pytest.raises(InvalidInput):
        fr.member_table(tpl, ft, [2e3], det, "potato_chip", cache=False, law="hertz")
