"""A held-out MuJoCo campaign for the STU planner's certificate from the open hand (issue 23 point 3).

Objects nothing in the planner or the harness was tuned to: balls of published sizes (the governing bodies'
circumference ranges, their middle; masses likewise; frictions chosen, stated per object) and seeded draws from
the schema's ranges with seeds no other test uses. Each object gets the soccer ball's task (BOHE, ring cups, the
paper's F1/F2 set, 2 N x 1.5) or, for the SOHE cylinders, the fountain pen's (point cups). Every plan is checked
by :func:`graspopt.validation.validate` from the open hand (the default start): the row is MuJoCo's first slip
over the plan's certificate (``resistible_force_n``) per direction. An object the planner refuses is a row too
(``status = "refused"``, its reason), never dropped.

Run ``python -m graspopt.validation.mujoco.stu_heldout`` (about 50 s of MuJoCo per object on one core).
"""

from __future__ import annotations

import copy
import logging
import tomllib
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["HELD_OUT", "HeldOutRow", "held_out_problems", "paper_test_problems", "run_campaign"]

log = logging.getLogger(__name__)

#: (name, radius [mm], mass [g], friction): circumference and mass ranges of the balls' rules, their middle;
#: frictions chosen (ball cover on the silicone skin), not measured
HELD_OUT: tuple[tuple[str, float, float, float], ...] = (
    ("volleyball (FIVB: 65-67 cm, 260-280 g)", 104.7, 270.0, 0.5),
    ("size-4 soccer ball (63.5-66 cm, 350-390 g)", 103.1, 370.0, 0.6),
    ("size-3 soccer ball (58.5-61 cm, 300-320 g)", 95.1, 310.0, 0.6),
    ("size-2 handball (54-56 cm, 290-330 g)", 87.5, 310.0, 0.7),
    ("size-5 basketball (69-71 cm, 470-500 g)", 111.4, 485.0, 0.7),
)
#: the BOHE objects' required force [N] (x the soccer ball's safety factor 1.5): below the shipped file's 2 N, so
#: that the plans with the lips sheared since their seal (which need more vacuum) still exist to be checked
BOHE_REQUIRED_N = 1.6
#: seeded draws from the schema's ranges (seeds no other campaign uses): BOHE spheres, SOHE cylinders
SEEDS = {"bohe": (2027, 3), "sohe": (2028, 2)}
#: the paper's load test on held-out cylinders (:func:`paper_test_problems`): a seed no other campaign uses, the draws
#: (one per stratum of equal width across the radius range, so that R_min's end is covered as well as R_max's)
CYLINDER_SEED = (2029, 6)
#: [mm] above R_min^BOHE and below the largest radius the tip cups reach (the paper's files sit 0.5 mm inside both)
CYLINDER_MARGIN_MM = 2.0
#: friction of the paper's four surfaces on the silica-gel skin as the shipped files choose them (0.3-0.9), widened
#: to the range silicone rubber spans on smooth polymers and papers (about 0.25 to 1: Persson, Tribol. Lett. 62:34,
#: 2016; the shipped files' sources)
CYLINDER_MU = (0.25, 1.0)
#: [N] the held-out cylinders' required force (a token, as the design study's best-design check's)
PAPER_TEST_REQUIRED_N = 0.05


@dataclass(frozen=True)
class HeldOutRow:
    """One direction of one object: ``ratio`` MuJoCo's first slip over the certificate (``None``: refused)."""

    problem: str
    direction: str
    resistible_force_n: float | None
    sim_first_slip_n: float | None
    ratio: float | None
    status: str


def held_out_problems(
    root: str = ".", lip_shear: bool | None = None, skin_friction: bool | None = None
) -> list[tuple[str, Any]]:
    """``(name, Problem)`` of the held-out objects (module docstring), parsed from the shipped soccer ball and
    fountain pen files under ``root`` with the object replaced; ``lip_shear`` and ``skin_friction`` set the tasks'
    keys of those names (``None``: the files' own)."""
    import graspopt
    from graspopt.io.problem import parse_problem
    from graspopt.mechanics.stu import geometry as stu

    def base(name: str) -> dict[str, Any]:
        with open(f"{root}/problems/{name}.toml", "rb") as fh:
            return tomllib.load(fh)

    out = []
    soccer, pen = base("stu_soccer_ball"), base("stu_fountain_pen")
    for key, value in (("lip_shear", lip_shear), ("skin_friction", skin_friction)):
        if value is not None:
            for b in (soccer, pen):
                b["task"][key] = bool(value)
    for name, r_mm, m_g, mu in HELD_OUT:
        data = copy.deepcopy(soccer)
        data["name"] = name
        data["object"].update(radius_mm=r_mm, mass_g=m_g, friction=mu)
        data["task"]["required_force_n"] = BOHE_REQUIRED_N
        out.append((name, parse_problem(data, name=name)))
    hand = stu.HandGeometry.from_spec(graspopt.load_problem(f"{root}/problems/stu_soccer_ball.toml").gripper)
    ranges = {
        "bohe": (stu.r_min_bohe(hand) * 1e3 + 2.0, stu.r_max_bohe(hand) * 1e3 - 15.0, (50, 600), (0.4, 0.8), soccer),
        "sohe": (stu.r_sohe(hand) * 1e3 + 0.3, 8.0, (3, 30), (0.3, 0.6), pen),
    }
    for mode, (seed, n) in SEEDS.items():
        lo, hi, masses, mus, b = ranges[mode]
        rng = np.random.default_rng(seed)
        for _ in range(n):
            r_mm, m_g, mu = float(rng.uniform(lo, hi)), float(rng.uniform(*masses)), float(rng.uniform(*mus))
            data = copy.deepcopy(b)
            data["object"].update(radius_mm=round(r_mm, 2), mass_g=round(m_g, 1), friction=round(mu, 3))
            if mode == "bohe":
                data["task"]["required_force_n"] = BOHE_REQUIRED_N
            data["name"] = f"held-out {mode} R={r_mm:.1f} mm m={m_g:.0f} g mu={mu:.2f}"
            out.append((data["name"], parse_problem(data, name=data["name"])))
    return out


def paper_test_problems(root: str = ".") -> list[tuple[str, Any]]:
    """``(name, Problem)``: the paper's load test (the shipped ``stu_paper_rmin_polyethylene.toml``: a weightless
    cylinder, BOHE, the paper's F1/F2 at its centre, 80 kPa) on :data:`CYLINDER_SEED` cylinders, one drawn
    uniformly in each of as many equal strata between R_min^BOHE and the largest radius the tip cups reach
    (:data:`CYLINDER_MARGIN_MM` inside each), with a friction uniform in :data:`CYLINDER_MU`: radii and frictions
    none of the shipped files has."""
    from graspopt.io.problem import parse_problem
    from graspopt.kinematics.wrap import bohe_skin_r_max
    from graspopt.mechanics.stu import geometry as stu

    with open(f"{root}/problems/stu_paper_rmin_polyethylene.toml", "rb") as fh:
        base = tomllib.load(fh)
    prob = parse_problem(copy.deepcopy(base), name="base")
    hand = stu.HandGeometry.from_spec(prob.gripper)
    lo = stu.r_min_bohe(hand) * 1e3 + CYLINDER_MARGIN_MM
    hi = bohe_skin_r_max(prob.gripper) * 1e3 - CYLINDER_MARGIN_MM
    rng = np.random.default_rng(CYLINDER_SEED[0])
    out = []
    n = CYLINDER_SEED[1]
    for i in range(n):
        r_mm = lo + (i + float(rng.uniform())) * (hi - lo) / n
        mu = float(rng.uniform(*CYLINDER_MU))
        data = copy.deepcopy(base)
        data["object"].update(radius_mm=round(r_mm, 2), friction=round(mu, 3))
        # a token requirement below the file's 0.5 N: the test measures the limit (F2 at R 153 mm, mu 0.28 is 0.49 N)
        data["task"]["required_force_n"] = PAPER_TEST_REQUIRED_N
        data["name"] = f"held-out paper test R={r_mm:.1f} mm mu={mu:.2f}"
        out.append((data["name"], parse_problem(data, name=data["name"])))
    return out


def run_campaign(problems: list[tuple[str, Any]], rate: float = 1.0, start: str = "open") -> list[HeldOutRow]:
    """Plan and validate each problem (module docstring); one row per direction, or one refused row."""
    import graspopt
    from graspopt.errors import Infeasible
    from graspopt.validation import validate

    rows = []
    for name, prob in problems:
        try:
            plan = graspopt.plan(prob)
        except Infeasible as e:
            rows.append(HeldOutRow(name, "-", None, None, None, f"refused: {e}"))
            continue
        res = validate(prob, plan, rate=rate, start=start)
        for d in res.directions:
            rows.append(
                HeldOutRow(name, d.name, d.resistible_force_n, d.sim_first_slip_n, d.first_slip_ratio, d.status)
            )
        log.info("held-out %s: %s", name, [(d.name, d.first_slip_ratio) for d in res.directions])
    return rows


if __name__ == "__main__":  # pragma: no cover - a measurement script
    import sys

    if sys.argv[1:] == ["paper"]:  # the paper's load test on held-out cylinders
        items = paper_test_problems()
    else:
        # arguments 1/0: every task's lip_shear on/off, then its skin_friction
        shear = None if len(sys.argv) < 2 else sys.argv[1] != "0"
        skin = None if len(sys.argv) < 3 else sys.argv[2] != "0"
        items = held_out_problems(lip_shear=shear, skin_friction=skin)
    for item in items:
        for row in run_campaign([item]):
            print(row, flush=True)
