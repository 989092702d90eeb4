"""Planning speed of a fragile object of a size never planned before (issue 22, point 9: <= 2 s).

Rows:

- ``plan.fragile.new_size``: median seconds of :func:`graspopt.planning.planners.fragile.plan_fragile` for an
  object of a fresh size each round (the in-process memo never hits), on the planner's contact law
  (``PLAN_LAW``, the FE-built block law: :mod:`graspopt.planning.fragile.block_eval`): 64 draws of the class x
  the p0 grid x 2 noise levels, the law solved at every sample, the vectorised ``slope`` test. The row is the
  slowest of the five shipped foods (``extra`` has each food's median); a refusal costs the same evaluation.
  Target <= 2 s.
- Baseline, same run: the same evaluation the straightforward way, the public simulator
  (:func:`simulate_compression`, per-sample bisection of the block plant) and the controller's streaming
  detector sample by sample, timed on 4 members of that food and scaled to the plan's member count (``extra``
  says so). Ratio = baseline / plan.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from graspopt.bench import BenchRow

NAME = "plan"


FOODS = ("gelatin", "soft_tofu", "sushi", "origami", "potato_chip")


def _problem(name: str):
    import graspopt

    return graspopt.load_problem(Path(__file__).resolve().parents[2] / "problems" / f"{name}.toml")


def _streaming_seconds(problem, n_members: int) -> float:
    from graspopt.detection import CP, make_detector
    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.fragile.block import plant_model
    from graspopt.mechanics.fragile.classes import sample_draws
    from graspopt.mechanics.fragile.objects import simulate_compression
    from graspopt.planning.fragile import robust as fr
    from graspopt.planning.planners.fragile import system_detector

    det = system_detector(problem)
    ft = FluidFingertip(radius=problem.gripper.fingertip_radius)
    members = sample_draws(fr.template_of(problem), n_members, seed=0, class_name=problem.object.object_class)
    gap = 1.5 * det.baseline * fr.SPEED + 1e-3
    t0 = time.perf_counter()
    for i, o in enumerate(members):
        for j, p0 in enumerate(fr.p0_grid(problem.gripper)):
            m = plant_model(o, ft.with_pressure(p0), law=fr.PLAN_LAW)
            x_f, x_cp = m.fracture_distance(), m.physical_cp()
            for q, noise in enumerate(fr.NOISE_LEVELS):
                c = simulate_compression(
                    m,
                    speed=fr.SPEED,
                    start_gap=gap,
                    duration=(gap + min(x_f, fr.X_MAX) + 2e-3) / fr.SPEED,
                    sample_rate=fr.PLAN_RATE,
                    noise=noise,
                    quantum=1.0,
                    seed=1000 * i + j + 100000 * q,
                    fracture_x=x_f,
                    cp_x=x_cp,
                )
                d = make_detector(det)
                for t, p in zip(c.t.tolist(), c.pressure.tolist(), strict=True):
                    if d.update(t, p) == CP:
                        break
    return time.perf_counter() - t0


def _new_size_seconds(pr, rounds: int) -> float:
    from graspopt.planning.planners.fragile import plan_fragile

    times = []
    for k in range(rounds):
        size = dataclasses.replace(pr.object, length=pr.object.length * (1.0 + 0.013 * (k + 1)))
        prob = dataclasses.replace(pr, object=size)
        t0 = time.perf_counter()
        try:
            plan_fragile(prob)
        except Exception:  # a refusal costs the same evaluation
            pass
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def run(quick: bool) -> list[BenchRow]:
    from graspopt.planning.fragile import robust as fr
    from graspopt.planning.planners.fragile import plan_fragile

    try:
        plan_fragile(_problem("sushi"))  # imports and first-call costs out of the way
    except Exception:
        pass
    rounds = 3 if quick else 7
    per_food = {name: _new_size_seconds(_problem(name), rounds) for name in FOODS}
    slowest = max(per_food, key=per_food.get)
    t_plan = per_food[slowest]
    n_base = 2 if quick else 4
    t_base = _streaming_seconds(_problem(slowest), n_base) * fr.N_MEMBERS / n_base
    return [
        BenchRow(
            NAME,
            f"fragile plan, new object size (64 class draws, {fr.PLAN_LAW} law, vectorised slope test; slowest food"
            f" {slowest})",
            t_plan,
            "s",
            baseline_name=f"simulator + streaming detector per member ({n_base} members, scaled to {fr.N_MEMBERS})",
            baseline_value=t_base,
            ratio=t_base / t_plan,
            target="<= 2 s",
            extra={
                "rounds": rounds,
                "members": fr.N_MEMBERS,
                "baseline_members_timed": n_base,
                "law": fr.PLAN_LAW,
                "median_s_by_food": per_food,
            },
            key="plan.fragile.new_size",
        )
    ]
