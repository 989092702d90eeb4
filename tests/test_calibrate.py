"""``graspopt calibrate``: bag law and object physics recovered from simulated logs with known truth.

Logs carry sensor noise, a gauge offset, a transport delay and quantisation; the stated 95 % intervals
must hold the truth in at least 90 % of seeds (the issue's figure; a correct Gauss-Newton interval holds it
in ~95 %).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from graspopt.calibration import fit_bag_law, fit_object, fragment
from graspopt.cli import main
from graspopt.io.logs import RunLog, write_log
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.classes import PAPER_OBJECTS
from graspopt.mechanics.fragile.objects import FragilePlantModel, simulate_compression

K_TRUE, P0_TRUE, SC_TRUE, D_TRUE, OFFSET = 11.5e3, 4.2e3, 6e-3, 5e-3, 35.0
SPEED = 2e-3  # [m/s] the rigid press's constant approach speed
R_BAG = 0.011  # [m] the default fingertip radius (paper 1: 22 mm bag)


def rigid_log(seed: int, *, noise=2.0, quantum=1.0, rate=200.0, speed=SPEED):
    """A press on a rigid flat target: the bag law of paper 1 eq. (1), p = p0 + K/V0 dV, written here from
    first principles (not graspopt's cap_volume / bag_volume): the displaced volume is the sphere cap
    pi d^2 (3r - d) / 3 of height d = s - s_c (d <= 8 mm < r, so no cylinder part), V0 the hemisphere
    (2/3) pi r^3; the sensor chain (delay, offset, noise, quantisation) is built here too."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, (SC_TRUE + 8e-3) / speed, 1.0 / rate)
    s = speed * t
    v0 = 2.0 / 3.0 * np.pi * R_BAG**3
    d = np.clip(np.interp(t - D_TRUE, t, s) - SC_TRUE, 0.0, None)
    assert d.max() < R_BAG
    p = P0_TRUE + K_TRUE / v0 * np.pi * d**2 * (3.0 * R_BAG - d) / 3.0
    p = np.round((p + OFFSET + rng.normal(0, noise, t.size)) / quantum) * quantum
    return t, p, s


def test_bag_law_recovered_within_intervals():
    hits = {"p0": 0, "bulk_modulus": 0, "contact_stroke": 0}
    n = 20
    for seed in range(n):
        f = fit_bag_law(*rigid_log(seed))
        hits["p0"] += f.estimates["p0"].contains(P0_TRUE + OFFSET)  # the gauge reads p0 + its offset
        hits["bulk_modulus"] += f.estimates["bulk_modulus"].contains(K_TRUE)
        # at constant speed the delay shows as a later contact: s_c + d v
        hits["contact_stroke"] += f.estimates["contact_stroke"].contains(SC_TRUE + D_TRUE * SPEED)
    assert all(h >= 0.9 * n for h in hits.values()), hits
    # and the interval is informative: K to a few per cent
    e = f.estimates["bulk_modulus"]
    assert (e.hi - e.lo) / e.value < 0.1


def object_log(seed: int, obj, p0=3e3, gap=10e-3, speed=2e-3):
    m = FragilePlantModel(obj, FluidFingertip(p0=p0))
    c = simulate_compression(
        m,
        speed=speed,
        start_gap=gap,
        sample_rate=200.0,
        noise=2.0,
        offset=OFFSET,
        quantum=1.0,
        delay=D_TRUE,
        seed=seed,
        duration=(gap + m.fracture_distance() + 3e-3) / speed,
    )
    return c, m


def _object_coverage(n: int) -> tuple[int, int]:
    obj = PAPER_OBJECTS["gelatin"]
    hit_e = hit_eps = 0
    for seed in range(n):
        c, m = object_log(seed, obj)
        f = fit_object(
            c.t,
            c.pressure,
            c.x + 10e-3,
            size=(obj.length, obj.width, obj.height),
            poisson_ratio=obj.poisson_ratio,
            stiffness_error=0.0,
        )
        hit_e += f.estimates["youngs_modulus"].contains(obj.youngs_modulus)
        assert m.fracture_mode() == "strain"
        hit_eps += f.estimates["fracture_strain"].contains(obj.fracture_strain)
    return hit_e, hit_eps


def test_object_modulus_and_fracture_strain_recovered():
    assert _object_coverage(4) == (4, 4)


@pytest.mark.slow
def test_object_coverage_twenty_seeds():
    n = 20
    hit_e, hit_eps = _object_coverage(n)
    assert hit_e >= 0.9 * n and hit_eps >= 0.9 * n, (hit_e, hit_eps)


def _off_fingertip_coverage(seeds) -> tuple[int, int, list]:
    """Logs of gelatin pressed by a fingertip 20 % stiffer or softer than the fit assumes (the default 13 kPa
    bag), with a Poisson ratio the fit does not know (drawn per seed in the gelatin class's 0.45-0.499, the
    fit given that range): how often the stated interval holds the true E."""
    import dataclasses

    obj0 = PAPER_OBJECTS["gelatin"]
    hits = n = 0
    widths = []
    for seed in seeds:
        for k in (0.8, 1.2):
            nu = 0.45 + 0.049 * np.random.default_rng(500 + seed).uniform()
            obj = dataclasses.replace(obj0, poisson_ratio=nu)
            tip = FluidFingertip(p0=3e3)
            m = FragilePlantModel(obj, dataclasses.replace(tip, bulk_modulus=k * tip.bulk_modulus))
            c = simulate_compression(
                m,
                speed=2e-3,
                start_gap=10e-3,
                sample_rate=200.0,
                noise=2.0,
                offset=OFFSET,
                quantum=1.0,
                delay=D_TRUE,
                seed=seed,
                duration=(10e-3 + m.fracture_distance() + 3e-3) / 2e-3,
            )
            f = fit_object(
                c.t, c.pressure, c.x + 10e-3, size=(obj.length, obj.width, obj.height), poisson_ratio=(0.45, 0.499)
            )
            e = f.estimates["youngs_modulus"]
            hits += e.contains(obj.youngs_modulus)
            n += 1
            widths.append((e.hi - e.lo) / e.value)
    return hits, n, widths


def test_object_intervals_hold_the_modulus_when_the_fingertip_is_20_percent_off():
    """Issue 22, point 8: with the fingertip's bulk modulus 20 % off either way and the Poisson ratio unknown,
    the interval holds the true E (it did not: the old interval was ~0.01 % wide, the fit 16 % low / 14 %
    high); the interval stays informative (narrower than +-35 %)."""
    hits, n, widths = _off_fingertip_coverage(range(2))
    assert hits == n, (hits, n)
    assert max(widths) < 0.7, widths


@pytest.mark.slow
def test_object_coverage_fingertip_20_percent_off_over_seeds():
    hits, n, _ = _off_fingertip_coverage(range(10))
    assert hits >= 0.9 * n, (hits, n)


def test_calibrate_cli_writes_fragment(tmp_path, capsys):
    t, p, s = rigid_log(3)
    path = tmp_path / "press.csv"
    write_log(path, RunLog(t=t, pressure=p, position=s))
    out = tmp_path / "frag.toml"
    assert main(["calibrate", str(path), "--json", "--write", str(out)]) == 0
    rep = json.loads(capsys.readouterr().out)
    k = rep["fits"][0]["estimates"]["bulk_modulus_kpa"]
    assert k["lo"] <= K_TRUE / 1e3 <= k["hi"]
    text = out.read_text()
    assert "bulk_modulus_kpa" in text and "95 % interval" in text
    import tomllib

    assert tomllib.loads(text)["gripper"]["bulk_modulus_kpa"] == pytest.approx(k["value"], rel=1e-5)


def test_calibrate_cli_bad_log(tmp_path, capsys):
    path = tmp_path / "nopos.csv"
    write_log(path, RunLog(t=np.arange(50) * 0.01, pressure=np.full(50, 3e3)))
    assert main(["calibrate", str(path)]) == 2
    assert "position_mm" in capsys.readouterr().err


def test_fragment_for_object():
    obj = PAPER_OBJECTS["gelatin"]
    c, _ = object_log(1, obj)
    f = fit_object(
        c.t, c.pressure, c.x + 10e-3, size=(obj.length, obj.width, obj.height), poisson_ratio=obj.poisson_ratio
    )
    import tomllib

    phys = tomllib.loads(fragment(f))["object"]["physics"]
    assert phys["youngs_modulus_kpa"] == pytest.approx(obj.youngs_modulus / 1e3, rel=0.05)


def test_calibrate_a_run_log_recovers_the_modulus(tmp_path, capsys):
    """A closed-loop `graspopt run` log of the simulated gripper (accelerating actuator, 5 ms delay, 2 Pa
    noise): the fit of the constant-speed push holds the simulated rice piece's E = 30 kPa in its interval; the
    problem's [object.physics] (the simulator's) is never read by calibrate: a copy without it, or with a
    Poisson ratio far off, gives the same fit."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    log = tmp_path / "chip.csv"
    prob = root / "problems" / "sushi_rice.toml"
    assert main(["run", str(prob), "--log", str(log)]) == 0
    capsys.readouterr()
    assert main(["calibrate", str(log), "--object", str(prob), "--json"]) == 0
    fit = json.loads(capsys.readouterr().out)["fits"][0]["estimates"]
    e = fit["youngs_modulus_kpa"]
    assert e["lo"] <= PAPER_OBJECTS["sushi"].youngs_modulus / 1e3 <= e["hi"]  # sushi_rice.toml's physics
    text = prob.read_text().replace("poisson_ratio = 0.35", "poisson_ratio = 0.01")
    assert "poisson_ratio = 0.01" in text
    other = tmp_path / "chip_other.toml"
    other.write_text(text)
    assert main(["calibrate", str(log), "--object", str(other), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["fits"][0]["estimates"] == fit
