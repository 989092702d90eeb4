"""The STU hand in MuJoCo: settling the scene of :mod:`graspopt.validation.mujoco.stu_scene` and its slip force
along each required direction.

From the plan's wrap (``start = "hold"``) only cups collide with the object (the planner's contact set); from
the open hand the board and skin collide too. Slip (:func:`simulate_directions`): after
settling, the load ramps at the object's centre of mass; the object *slips* when any cup moved by
more than ``slip_mm`` relative to the object (its sphere centre in the object frame), and is *lost*
when its centre moved more than ``lost_mm`` or no cup touches any more. The *first slip* is the load at
which a contact's material point has moved ``first_slip_mm`` (0.1 mm) tangentially against the object's
point it touched (each followed in its own body's frame from the settled state): a lip that tilts or a
contact sphere that rolls moves the sphere's centre without any slip at the contact, and the sphere-centre
measure once counted that as slip (the pen's cups "moved" 0.02 mm at 0.69 N of its 4.03 N certificate). With
the contact-point measure and MuJoCo's noslip friction a sticking contact does not move, so the figure
hardly depends on the threshold: the pen's F1 first slips at 3.989 / 4.023 / 4.118 N at 0.02 / 0.1 / 0.3 mm
(0.990 / 0.998 / 1.021 of its certificate).

**Creep.** MuJoCo's friction is a soft constraint: a contact inside its cone still slides, at a rate
proportional to its friction force over ``impratio``, and the noslip pass meant to remove that slip hardly
converges on the hand's 50-link fingers. Each run measures it: the sealed cups' contact-point slip with no
load over :data:`CREEP_S` after settling (``facts["cup_creep_mm_per_s"]``), and per direction the slip that creep
alone gives in the time the ramp took to its first slip (``first_slip_creep_mm``). Where that is near
``first_slip_mm`` the first slip is the engine's creep, not a cone: on the paper's R_min cylinder (A4 paper,
16 cups, 160 contacts), weightless and then given 1 g of inertia, the cups crept 11 µm/s at 3-7 % of their
cones and F2 first slipped at 0.93x (hold start) the certificate with no cup within 60 % of its cone
(:data:`~graspopt.validation.mujoco.stu_scene.WEIGHTLESS_MASS_KG` says why 300 g). The hand's scene runs at
``impratio`` 10⁴ (:data:`~graspopt.validation.mujoco.stu_scene.IMPRATIO`: at 100 a long ramp's creep alone reached the
0.1 mm test); it is a scene option (``extra["impratio"]``, :func:`graspopt.validation.validate`'s ``impratio=``)
for checking that a result does not hang on the friction's softness: the creep falls tenfold per decade of it.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._units import G0
from graspopt.errors import InvalidInput
from graspopt.validation.mujoco.sim import ramp_until_slip
from graspopt.validation.mujoco.stu_scene import (  # noqa: F401 - HandState, Scene, build_scene: this module's interface too
    _CUP_SPHERE,
    OPEN_WIND_S,
    HandState,
    Scene,
    build_scene,
    closing_vacuum,
    lip_reach,
)

__all__ = [
    "HandState",
    "Scene",
    "build_scene",
    "DirectionResult",
    "simulate_directions",
    "hand_state_from_plan",
    "plan_directions",
    "sealed_cups",
]

log = logging.getLogger(__name__)

#: [s] the unloaded hold after settling over which the cups' creep is measured (``facts["cup_creep_mm_per_s"]``)
CREEP_S = 0.2


def _settle(scene: Scene, wind_s: float, hold_s: float) -> dict[str, Any]:
    """Vacuum on, wind the spool from the wrap's tendon length to the stroke, lock, hold. Returns facts."""
    import mujoco

    m, d, st = scene.model, scene.data, scene.state
    mujoco.mj_resetData(m, d)
    d.qpos[:] = scene.qpos_init
    mujoco.mj_forward(m, d)
    d.ctrl[:] = 1.0  # every actuator is a cup's suction
    l0 = [float(d.ten_length[t]) for t in scene.tendons]
    open_start = st.extra.get("start", "hold") == "open"
    if open_start:  # from the open hand the spool winds its whole stroke: slower, then the support is removed
        wind_s = max(wind_s, OPEN_WIND_S)
    n_wind = max(1, int(round(wind_s / m.opt.timestep)))
    n_hold = int(round(hold_s / m.opt.timestep))
    t_max = float(st.extra.get("tension_max", math.inf))

    def wire_tension(t: int) -> float:
        mask = (d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON) & (d.efc_id[: d.nefc] == t)
        return float(d.efc_force[: d.nefc][mask].sum())

    stalled = [False] * len(scene.tendons)
    for i in range(n_wind + 2 * n_hold):
        a = min(1.0, (i + 1) / n_wind)
        for j, (t, l_start) in enumerate(zip(scene.tendons, l0, strict=True)):
            if open_start and wire_tension(t) >= t_max:  # the motor stalls at its limit; the spool holds
                stalled[j] = True
                continue
            target = l_start + a * (st.stroke - l_start)
            # from the open hand the spool only winds; from the plan's reference it winds or unwinds to the stroke
            m.tendon_range[t, 0] = max(m.tendon_range[t, 0], target) if open_start else target
        if i == n_wind + n_hold:
            d.eq_active[:] = 0  # the grasp has formed: the object's support goes
            if open_start:
                d.ctrl[:] = (
                    st.vacuum / closing_vacuum(st) if closing_vacuum(st) > 0 else 0.0
                )  # the hold's vacuum from here on
        mujoco.mj_step(m, d)
    # the soft limit lets the wire stop short of the stroke by a few 10 µm under tension: wind the spool
    # on by the shortfall (a position-controlled spool reaching its set point), twice, up to the motor's limit
    for _ in range(2):
        for j, t in enumerate(scene.tendons):
            if open_start and wire_tension(t) >= t_max:
                stalled[j] = True
                continue
            m.tendon_range[t, 0] += st.stroke - float(d.ten_length[t])
        for _ in range(int(round(0.2 / m.opt.timestep))):
            mujoco.mj_step(m, d)
    hold = st.extra.get("hold_q")
    q_diff = None
    if hold:
        q_diff = max(abs(float(d.qpos[m.jnt_qposadr[m.joint(jn).id]]) - v) for jn, v in hold.items())
    tension = []
    for t in scene.tendons:  # the limit's constraint force (one-sided: >= 0)
        f = 0.0
        for i in range(d.nefc):
            if d.efc_type[i] == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON and d.efc_id[i] == t:
                f = float(d.efc_force[i])
        tension.append(f)
    out = {
        "motor_stalled": stalled if open_start else None,
        "tension_n": tension,
        "wire_length_m": [float(d.ten_length[t]) for t in scene.tendons],
        "q_minus_plan_hold_q_max_rad": q_diff,
    }
    sealed = sealed_cups(scene)
    out["formation"] = {"cups_planned": len(st.cups), "cups_sealed": len(sealed), "sealed": sealed}
    obj = m.geom("object").id
    g1, g2, dist = d.contact.geom1, d.contact.geom2, d.contact.dist
    cupset = set(scene.cup_geoms) | set(scene.reach_geoms)
    body = [
        float(dist[i]) for i in range(d.ncon) if obj in (g1[i], g2[i]) and g1[i] not in cupset and g2[i] not in cupset
    ]
    out["body_contacts"] = len(body)
    out["body_min_distance_mm"] = 1e3 * min(body) if body else None
    return out


def sealed_cups(scene: Scene) -> list[str]:
    """The cups with a contact within the lip's reach of the object (MuJoCo applies their suction)."""
    m, d, st = scene.model, scene.data, scene.state
    obj = m.geom("object").id
    reach = lip_reach(st)  # the lip reaches as far from either start
    cup_of = dict(zip(scene.cup_geoms, scene.cup_of_geom, strict=True))
    cup_of.update({r: cup_of[g] for r, g in scene.reach_geoms.items()})  # a twin carries its cup's reach
    out = set()
    g1, g2, dist = d.contact.geom1, d.contact.geom2, d.contact.dist
    for i in range(d.ncon):
        if obj in (g1[i], g2[i]) and dist[i] < reach + 1e-9:
            g = int(g2[i] if g1[i] == obj else g1[i])
            if g in cup_of:
                out.add(cup_of[g])
    return [st.cups[i] for i in sorted(out)]


@dataclass(frozen=True)
class DirectionResult:
    """One direction of the required set: the plan's force and MuJoCo's (``None``: not held even
    unloaded). ``status``: ``"slip"``, ``"lost"`` or ``"held"`` (to ``cap``)."""

    name: str
    direction: tuple[float, float, float]
    planned_force_n: float
    sim_slip_force_n: float | None
    status: str
    sim_s: float
    #: the plan's certificate along this direction (first slip, every cup sticking) [N]
    resistible_force_n: float | None = None
    #: the load at which a cup first moved ``first_slip_mm`` against the object in MuJoCo [N] (None: not reached)
    sim_first_slip_n: float | None = None
    #: how far the unloaded grasp's cups creep in the time the ramp took to its first slip [mm]: MuJoCo's soft
    #: friction slides a contact inside its cone at a rate proportional to its friction force (module docstring);
    #: near ``first_slip_mm`` the first slip is the creep's, not a cone's (None: no first slip)
    first_slip_creep_mm: float | None = None

    @property
    def first_slip_ratio(self) -> float | None:
        if self.sim_first_slip_n is None or not self.resistible_force_n:
            return None
        return self.sim_first_slip_n / self.resistible_force_n

    @property
    def ratio(self) -> float | None:
        if self.sim_slip_force_n is None or self.planned_force_n <= 0:
            return None
        return self.sim_slip_force_n / self.planned_force_n


def simulate_directions(
    state: HandState,
    directions: list[tuple],
    *,
    rate: float = 0.3,
    slip_mm: float = 1.0,
    first_slip_mm: float = 0.1,
    lost_mm: float = 10.0,
    cap_factor: float = 2.5,
    fast_fraction: float = 0.8,
    wind_s: float = 0.3,
    hold_s: float = 0.7,
) -> tuple[list[DirectionResult], dict[str, Any]]:
    """Slip force along each ``(name, unit direction, planned force [N][, certificate [N]])``; also the settled
    state facts. Each ramp also records the first slip: the load at which a contact point first slid
    ``first_slip_mm`` against the object (module docstring: 0.1 mm, a tenth of the 1 mm slide; between 0.02
    and 0.3 mm the pen's F1 figure changes by 3 %). The fast phase stops at ``fast_fraction`` of the smaller
    of the two planned forces."""
    import mujoco

    t_wall = time.perf_counter()
    scene = build_scene(state)
    m, d = scene.model, scene.data
    facts = _settle(scene, wind_s, hold_s)
    snap = mujoco.MjData(m)
    mujoco.mj_copyData(snap, m, d)
    ob = scene.object_body
    lock = m.tendon_range[:, 0].copy()
    sealed = set(facts["formation"]["sealed"])
    # the sealed cups' contact points: the slip measures follow these only (a cup that never sealed moves
    # with its finger, which is no slip)
    active = [g for g, c in zip(scene.cup_geoms, scene.cup_of_geom, strict=True) if state.cups[c] in sealed]
    active_set = set(active) | {r for r, g in scene.reach_geoms.items() if g in active}
    reach = lip_reach(state)

    def rel_cups() -> np.ndarray:
        R = d.xmat[ob].reshape(3, 3)
        return (d.geom_xpos[active] - d.xpos[ob]) @ R

    def touching() -> int:  # the sealed cup geoms within the reach (a reach twin stands for its cup sphere)
        g1, g2, dist = d.contact.geom1, d.contact.geom2, d.contact.dist
        near = {int(g) for i in range(d.ncon) if dist[i] < reach for g in (g1[i], g2[i]) if g in active_set}
        return len({scene.reach_geoms.get(g, g) for g in near})

    mujoco.mj_copyData(d, m, snap)
    rel0, c0 = rel_cups(), d.xpos[ob].copy()
    facts["cups_touching"] = touching()
    facts["cups"] = len(state.cups)

    def reset() -> None:
        first[0] = None
        first_t[0] = None
        steps[0] = 0
        mujoco.mj_copyData(d, m, snap)
        m.tendon_range[:, 0] = lock

    first: list[float | None] = [None]  # the load at the first slip of the current ramp
    # the first slip is the tangential motion of each contact's material point against the object's: the point
    # of the cup's sphere that touched the object after settling, followed in the sphere's frame, against the
    # object's point it touched, followed in the object's frame (so a rotating lip or a rolling sphere, which
    # moves a sphere's centre without any slip, does not count; neither does the soft contact's normal
    # penetration changing with the load)
    R_o = d.xmat[ob].reshape(3, 3)
    nrm = d.geom_xpos[active] - d.xpos[ob]  # outward normals (world): a sphere's from its centre,
    if state.shape != "sphere":  # a cylinder's from its axis (the object's x)
        ax = R_o[:, 0]
        nrm = nrm - np.outer(nrm @ ax, ax)
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-12)
    p0 = d.geom_xpos[active] - _CUP_SPHERE * nrm  # the contact points
    Rg0 = d.geom_xmat[active].reshape(-1, 3, 3)
    lp_g = np.einsum("kji,kj->ki", Rg0, p0 - d.geom_xpos[active])  # in each sphere's frame
    lp_o = (p0 - d.xpos[ob]) @ R_o  # in the object's frame
    nrm_o = nrm @ R_o

    def contact_slip() -> float:
        if not active:
            return 0.0
        Rg = d.geom_xmat[active].reshape(-1, 3, 3)
        p = d.geom_xpos[active] + np.einsum("kij,kj->ki", Rg, lp_g)
        rel = (p - d.xpos[ob]) @ d.xmat[ob].reshape(3, 3) - lp_o
        tang = rel - np.sum(rel * nrm_o, axis=1, keepdims=True) * nrm_o
        return float(np.max(np.linalg.norm(tang, axis=1)))

    # the settled grasp's creep: the cups' contact-point slip with no load over CREEP_S, from the settled state
    for _ in range(int(round(CREEP_S / m.opt.timestep))):
        mujoco.mj_step(m, d)
    creep = contact_slip() / CREEP_S  # [m/s]
    facts["cup_creep_mm_per_s"] = creep * 1e3
    mujoco.mj_copyData(d, m, snap)
    steps = [0]  # the current ramp's steps (check() runs once per step)
    first_t: list[float | None] = [None]

    def check() -> tuple[str | None, float]:
        steps[0] += 1
        delta = rel_cups() - rel0
        slip = float(np.max(np.linalg.norm(delta, axis=1)))
        if first[0] is None and contact_slip() > first_slip_mm * 1e-3:
            first[0] = float(np.linalg.norm(d.xfrc_applied[ob, :3]))
            first_t[0] = steps[0] * float(m.opt.timestep)
        if np.linalg.norm(d.xpos[ob] - c0) > lost_mm * 1e-3 or touching() == 0:
            return "lost", slip
        return ("slip" if slip > slip_mm * 1e-3 else None), slip

    out = []
    held_unloaded = facts["cups_touching"] > 0 and check()[0] is None
    for name, u, planned, *cert in directions:
        u = np.asarray(u, dtype=float)
        resistible = float(cert[0]) if cert else None
        if not held_unloaded:
            out.append(DirectionResult(name, tuple(u), planned, None, "lost", 0.0, resistible))
            continue
        cap = max(cap_factor * planned, 1.0)
        lowest = planned if resistible is None else min(planned, resistible)
        r = ramp_until_slip(
            m, d, ob, u, check=check, cap=cap, rate=rate, fast_until=fast_fraction * lowest, reset=reset
        )
        fs = first[0] if first[0] is not None else (r.force if r.status != "held" else None)
        t_first = first_t[0] if first_t[0] is not None else (r.sim_s if fs is not None else None)
        crept = None if t_first is None else creep * t_first * 1e3
        out.append(
            DirectionResult(
                name, tuple(float(x) for x in u), planned, r.force, r.status, r.sim_s, resistible, fs, crept
            )
        )
        log.info(
            "%s: planned %.4g N, MuJoCo %s at %.4g N (%.1f s simulated)", name, planned, r.status, r.force, r.sim_s
        )
    facts["wall_s"] = time.perf_counter() - t_wall
    facts["object_settle_displacement_m"] = float(np.linalg.norm(c0 - state.center))
    facts.update(scene.settled)
    return out, facts


def hand_state_from_plan(problem: Any, plan: Any) -> HandState:
    """The :class:`HandState` of an STU plan (the interface in :mod:`graspopt.planning.stu.plan_report`)."""
    from graspopt.kinematics.urdf import STUGeometry, stu_hand_urdf

    try:
        det, si, val = plan.details, plan.si, plan.values
        fs = det["finger_statics"]
        names = list(fs["joint_names"])
        q = [float(v) for v in val["finger_q_rad"]]
        k = [float(v) for v in fs["joint_stiffness_nm_per_rad"]]
        arm = [float(v) for v in fs["tendon_moment_arm_m"]]
        ks = fs["contact_stiffness_n_per_m"]
        obj = det["object"]
        cups = tuple(c["name"] for c in det["contacts"])
        state = HandState(
            urdf=stu_hand_urdf(STUGeometry.from_spec(problem.gripper)),
            q=dict(zip(names, q, strict=True)),
            cups=cups,
            stiffness=dict(zip(names, k, strict=True)),
            tendon_arm=dict(zip(names, arm, strict=True)),
            stroke=float(si["tendon_stroke"]),
            vacuum=float(si["vacuum_pa"]),
            cup_area=float(det["cup_area_m2"]),
            lip=(float(ks["tangential"]), float(ks["normal"])),
            shape="cylinder" if obj["kind"] == "cylinder" else "sphere",
            radius=float(obj["radius_m"]),
            mass=float(obj["mass_kg"]),
            mu=float(obj["friction"]),
            center=np.asarray(obj["center_m"], dtype=float),
            gravity=G0 if getattr(problem.task, "gravity", True) else 0.0,
            length=float(getattr(problem.object, "length", 0.0) or 4.0 * float(obj["radius_m"])),
            extra={
                "cup_model": val.get("cup_model", "point"),
                "cup_radius": float(det["cup_radius_m"]),
                # the planner's lip (graspopt.mechanics.stu.lip): its closing's vacuum, and a fixed reach where the
                # gripper overrides the rule
                **(
                    {"closing_vacuum": float(det["formation"]["closing_vacuum_kpa"]) * 1e3}
                    if "closing_vacuum_kpa" in det.get("formation", {})
                    else {}
                ),
                **(
                    {}
                    if getattr(problem.gripper, "lip_reach", None) is None
                    else {"fixed_lip_reach": float(problem.gripper.lip_reach)}
                ),
                "hold_q": dict(zip(names, [float(v) for v in si.get("hold_q", q)], strict=True)),
                "tension_max": float(fs.get("tendon_tension_max_n", math.inf)),
            },
        )
    except (KeyError, TypeError, ValueError) as e:
        raise InvalidInput(
            f"{problem.source or problem.name}: the plan lacks the STU grasp state MuJoCo needs ({e!r}); "
            "expected the interface of graspopt.planning.stu.plan_report",
            key="plan",
        ) from None
    return state


def plan_directions(plan: Any) -> list[tuple[str, np.ndarray, float, float]]:
    """``(name, unit direction, planned force [N], certificate [N])`` of each direction in an STU plan: the
    force at 1 mm of slide and the first slip with every cup sticking (``first_slip_force_n``)."""
    return [
        (
            str(d["name"]),
            np.asarray(d["direction"], dtype=float),
            float(d["planned_force_n"]),
            float(d["first_slip_force_n"]),
        )
        for d in plan.details["directions"]
    ]
