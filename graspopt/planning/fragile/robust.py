"""Robust approach for fragile objects: evaluate each p0 over sampled members of the object's class.

The planner knows only what a user knows (fingertip, the object's size, mass, friction and class). It draws
:data:`N_MEMBERS` seeded members of the class **over its whole published range** (:func:`graspopt.mechanics.
fragile.classes.sample_draws`, no membership filter: a member that fractures before its CP counts) with that
geometry, and for each candidate fluid pressure runs the **system's** detector (the gripper's, the same the
controller runs; never a threshold chosen per object) on the noise-free curve behind a sensor of each of
:data:`NOISE_LEVELS` (seeded noise, 1 Pa quantum) at :data:`PLAN_RATE`. Per (member, p0) it keeps the
detected stops, the member's physical CP and fracture point, and the contact stress and area at the stop.

The contact law is :data:`PLAN_LAW` (``"fe-block"``: the FE-built block law of :mod:`graspopt.mechanics.
fragile.block`, the one ``graspopt validate --engine fe`` checks); ``law="wrap"`` keeps the older wrap law as
an explicit option. The plan records its law (``details["contact_law"]``) and the simulated runs of a plan use
it.

Cost (issue 22, point 9): on the block law every (member, p0) curve of a geometry is solved at once
(:mod:`graspopt.planning.fragile.block_eval`: the law on a grid, then exactly at every sample) and the
``slope`` or ``cusum`` test runs vectorised over all presses (:func:`~graspopt.planning.fragile.fast.
online_cp_indices`, tested equal to the streaming detector); a new size plans in 0.5-1 s (``graspopt bench``,
``plan.fragile.new_size``). On the wrap law a member's curve is one vectorised call (:func:`~graspopt.planning.
fragile.fast.wrap_curve`). Tables are kept in memory per process, nothing is written to disk.

Margin of a member: ``min(x_f - x_stop, x_stop - 0.8 x_cp)`` [m] (the stop must come before fracture and
not before 0.8 x the physical CP).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, replace

import numpy as np

from graspopt.detection import DetectorConfig, detect
from graspopt.errors import InvalidInput
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.fragile.classes import physics_of, sample_draws
from graspopt.mechanics.fragile.objects import FragileObject, FragilePlantModel
from graspopt.planning.fragile.fast import first_crossing, slope_cp_index, wrap_curve

__all__ = [
    "PLAN_RATE",
    "PLAN_LAW",
    "N_MEMBERS",
    "NOISE_LEVELS",
    "EARLY_FRACTION",
    "Table",
    "member_table",
    "simulate_member",
]

PLAN_RATE = 200.0  # [Hz] planning simulations
N_MEMBERS = 64  # sampled class members per geometry: 0 failures of 64 bound the class's risk by 4.6 % (95 %)
NOISE_LEVELS = (1.0, 5.0)  # [Pa] sensor noise std the plan must tolerate (seeded draws, 1 Pa quantum)
EARLY_FRACTION = 0.8  # a stop before 0.8 x the physical CP counts as premature
SPEED = 2e-3  # [m/s] the simulated press (detection in distance does not depend on the speed)
X_MAX = 0.06  # [m] the simulated press ends 2 mm past min(fracture, 60 mm)
SEED = 0
PLAN_LAW = "fe-block"  # the contact law plans are evaluated on (mechanics.fragile.block.LAWS; "wrap": the older one)
_MEMO: dict[str, Table] = {}


@dataclass(frozen=True)
class Table:
    """Per-member results, arrays indexed ``[member, p0(, noise level)]`` (SI; NaN: no detection)."""

    p0: tuple[float, ...]
    members: list[dict[str, float]]  # physics in file units, per member
    shear: np.ndarray  # [member] tau_s [Pa]
    cp: np.ndarray  # [member, p0]
    fracture: np.ndarray  # [member, p0]
    stop: np.ndarray  # [member, p0, noise]
    stress: np.ndarray
    area: np.ndarray
    pressure: np.ndarray


def template_of(problem) -> FragileObject:
    """The object as the planner sees it: size, mass, friction; placeholder physics (never read)."""
    o = problem.object
    return FragileObject(
        o.material, o.length, o.width, o.height, 20e3, 50e3, 0.6, 3e3, friction=o.friction, mass=o.mass
    )


def p0_grid(g) -> list[float]:
    """The initial pressures the planner tries, inside the gripper's range [Pa]."""
    grid = [v for v in (1e3, 2e3, 3e3, 4e3, 6e3) if g.p0_min <= v <= g.p0_max]
    return grid or [g.p0_min]


def simulate_member(model: FragilePlantModel, det: DetectorConfig, noise: float, seed: int, x_f: float, cur=None):
    """One planning press of ``model`` with the system detector ``det``: ``(t, x, p, CP index or None,
    curve)``, sampled at :data:`PLAN_RATE` (start gap: the baseline window plus 1 mm) to 2 mm past
    ``min(x_f, 60 mm)``; ``cur`` a :func:`wrap_curve` reaching that far (computed when omitted)."""
    gap = 1.5 * det.baseline * SPEED + 1e-3
    end = min(x_f if math.isfinite(x_f) else X_MAX, X_MAX) + 2e-3
    if cur is None:
        cur = wrap_curve(model, end + 1e-3)
    n = int(math.floor((gap + end) / SPEED * PLAN_RATE)) + 1
    t = np.arange(n) / PLAN_RATE
    x = t * SPEED - gap
    p_true = np.where(x > 0, _pressure(model, cur, x, x_f), model.fingertip.p0)
    rng = np.random.default_rng(seed)
    p = np.round((p_true + rng.normal(0.0, noise, n)) / 1.0) * 1.0
    if det.method == "slope":
        k = slope_cp_index(t, p, det)
    elif det.method == "drmse":
        d = detect(t, p, det, method="blocked")
        k = d.cp_index
    else:  # the other online tests: the streaming detector itself
        from graspopt.detection import CP, make_detector

        dd, k = make_detector(det), None
        for i in range(n):
            if dd.update(float(t[i]), float(p[i])) == CP:
                k = i
                break
    return t, x, p, k, cur


def _pressure(model: FragilePlantModel, cur, x, x_f):
    """The plant's pressure (:meth:`FragilePlantModel.state`'s post-fracture drop) read off the curve."""
    p = np.interp(x, cur["x"], cur["pressure"])
    if not math.isfinite(x_f):
        return p
    pf = float(np.interp(x_f, cur["x"], cur["pressure"]))
    frac = np.clip((x - x_f) / 1e-3, 0.0, 1.0)
    p_post = np.maximum(pf * (1.0 - model.obj.post_fracture_drop * frac), model.fingertip.p0)
    return np.where(x >= x_f, np.minimum(p, p_post), p)


def _seed(i: int, j: int, q: int) -> int:
    """The noise seed of member ``i``, p0 ``j``, noise level ``q``."""
    return 1000 * i + j + 100000 * q


def _evaluate(
    template: FragileObject, ft: FluidFingertip, p0s, det: DetectorConfig, class_name: str, law: str = "fe-block"
) -> Table:
    members = sample_draws(template, N_MEMBERS, seed=SEED, class_name=class_name)
    if law == "fe-block":
        from graspopt.planning.fragile.block_eval import block_evaluate

        r = block_evaluate(
            template,
            ft,
            members,
            p0s,
            det,
            noise_levels=NOISE_LEVELS,
            seed_of=_seed,
            rate=PLAN_RATE,
            speed=SPEED,
            x_max=X_MAX,
        )
        return Table(
            tuple(p0s),
            [physics_of(o) for o in members],
            np.array([o.shear_strength for o in members]),
            r["cp"],
            r["fracture"],
            r["stop"],
            r["stress"],
            r["area"],
            r["pressure"],
        )
    if law != "wrap":
        raise InvalidInput(f"fragile contact law {law!r}: expected 'fe-block' or 'wrap'", key="contact_law")
    nm, npz, nq = len(members), len(p0s), len(NOISE_LEVELS)
    cp = np.full((nm, npz), np.nan)
    xf = np.full((nm, npz), np.nan)
    stop = np.full((nm, npz, nq), np.nan)
    stress, area, pres = np.full_like(stop, np.nan), np.full_like(stop, np.nan), np.full_like(stop, np.nan)
    for i, o in enumerate(members):
        for j, p0 in enumerate(p0s):
            m = FragilePlantModel(o, ft.with_pressure(p0))
            probe = wrap_curve(m, X_MAX + 3e-3)
            x_f = min(
                first_crossing(probe, "stress", o.fracture_stress),
                first_crossing(probe, "strain", o.fracture_strain),
                first_crossing(probe, "force", o.fracture_force),
            )
            cp[i, j], xf[i, j] = m.physical_cp(), x_f
            for q, noise in enumerate(NOISE_LEVELS):
                _, x, _, k, cur = simulate_member(m, det, noise, _seed(i, j, q), x_f, probe)
                if k is None:
                    continue
                xs = float(x[k])
                stop[i, j, q] = xs
                intact = xs < x_f
                scale = 1.0 if intact else 0.0  # a fractured member holds nothing
                stress[i, j, q] = scale * float(np.interp(xs, cur["x"], cur["stress"]))
                area[i, j, q] = float(np.interp(xs, cur["x"], cur["area"]))
                pres[i, j, q] = float(np.interp(xs, cur["x"], cur["pressure"]))
    return Table(
        tuple(p0s),
        [physics_of(o) for o in members],
        np.array([o.shear_strength for o in members]),
        cp,
        xf,
        stop,
        stress,
        area,
        pres,
    )


def member_table(
    template: FragileObject,
    ft: FluidFingertip,
    p0s,
    det: DetectorConfig,
    class_name: str,
    *,
    cache: bool = True,
    law: str = "fe-block",
) -> Table:
    """The evaluation table for ``template``'s geometry (its physics is ignored) on the contact ``law``
    (``"fe-block"``, the FE-built block law, vectorised over the class: :mod:`.block_eval`; ``"wrap"``, the
    older wrap law, member by member), memoised per process."""
    key = _key(template, ft, p0s, det, class_name, law)
    if cache and key in _MEMO:
        return _MEMO[key]
    t = _evaluate(replace(template), ft, p0s, det, class_name, law)
    if cache:
        _MEMO[key] = t
    return t


def _key(template: FragileObject, ft: FluidFingertip, p0s, det: DetectorConfig, class_name: str, law: str) -> str:
    src = json.dumps(
        {
            "class": class_name,
            "law": law,
            "size": [template.length, template.width, template.height],
            "ft": [ft.radius, ft.bulk_modulus, ft.bag_volume],
            "p0": list(p0s),
            "det": repr(det),
            "n": N_MEMBERS,
            "seed": SEED,
        },
        sort_keys=True,
    )
    return hashlib.sha256(src.encode()).hexdigest()[:24]
