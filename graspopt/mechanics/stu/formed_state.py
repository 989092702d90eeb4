"""The STU grasp's reference state from the open hand: where the closing leaves the finger when the cups seal (issue 23).

The finger statics of :mod:`graspopt.mechanics.stu.hold` need a reference configuration at which every cup touches
with zero force (its lip's springs relaxed) and from which the spool winds to the planned stroke. The geometric wrap
(:mod:`graspopt.kinematics.wrap`) is one such shape, but not the one a closing hand reaches: one tendon closes every
joint in proportion to its compliance, and the free tip beyond the tip cups curls on. Here the reference is the
**formed configuration**: :func:`graspopt.mechanics.stu.formation.formation` closes the finger from the open hand
(the board's springs, a locked stroke, frictionless skin on the object, the object held where the wrap puts it)
to the **reference stroke** ``s_ref``, the wrap's own wire length ``Dᵀ q_w``; the cups whose lips came within
``lip_reach`` of the object on the way are sealed (the contact set), the others are left out.

- The sealed cups' lips relax on the object there: their springs are at rest at ``q_f`` (the statics' material
  points are the cups' positions at ``q_f``), as the wrap's are at ``q_w``;
- the skin already presses on the object at ``q_f`` (the closing's contacts): the body's contact law
  (:mod:`graspopt.mechanics.stu.body`) takes the closing's overlaps as they are (no rest overlap), so the body's
  forces at ``q_f`` are the closing's;
- from there the vacuum is on and the spool goes on to the plan's stroke (:func:`~graspopt.mechanics.stu.hold.
  winding_path`): the hold is the state this process reaches.

Simplifications, named: the cups sealed before ``s_ref`` slide with the frictionless skin until ``s_ref`` (they
are attached at ``q_f``, not where each sealed); the closing's chain is :data:`~graspopt.mechanics.stu.formation.
FORMATION_SEGMENTS_MAX` segments (the shipped hands' 50; a finer hand gets each coarse joint's turn spread evenly
over its joints).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

__all__ = [
    "FormedReference",
    "formed_reference",
    "lip_preload",
    "plan_reach",
    "plan_skin_mu",
    "reference_statics",
    "sheared_lips",
]


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class FormedReference:
    """``st`` the :class:`~graspopt.mechanics.stu.statics.FingerStatics` at the formed configuration (sealed cups,
    the body's contacts), ``wrap`` the wrap with ``q`` and ``frames`` replaced by the formed ones, ``formation`` the
    closing (:class:`~graspopt.mechanics.stu.formation.Formation`), ``stroke`` [m] the reference stroke,
    ``unsealed`` (URDF names of the given cups that did not seal)."""

    st: Any
    wrap: Any
    formation: Any
    stroke: float
    unsealed: tuple[str, ...]


#: the default of :func:`formed_reference`'s ``sheared`` (the planner passes the task's ``lip_shear``): ``True`` the
#: lips stuck where they sealed and sheared since; ``False`` at rest at the reference stroke
SHEARED_LIPS = False
#: with ``sheared``: the closing itself with the sealed lips stuck (:func:`~graspopt.mechanics.stu.formation_stick.
#: stuck_closing`; ``False``: the frictionless closing's seals and configuration, the lips stuck only from there)
STUCK_CLOSING = True


def formed_reference(
    spec: Any,
    model: Any,
    wrap: Any,
    st: Any,
    kind: str,
    lip_reach: float,
    sheared: bool | None = None,
    ring: bool = True,
    skin_mu: float = 0.0,
) -> FormedReference:
    """The formed reference of the wrap ``wrap`` with statics ``st`` (:func:`~graspopt.mechanics.stu.statics.
    statics_at_wrap`, its cups the candidates) around an object of ``kind`` (``"sphere"``/``"cylinder"``), the
    lips closing ``lip_reach`` [m] (module docstring). ``sheared`` (the default): each sealed lip stuck where it
    sealed and sheared by the winding since (:func:`sheared_lips`); ``False``: the lips at rest at the reference
    (the named simplification of the plans before); ``None``: :data:`SHEARED_LIPS`. ``ring``: ring cups, whose
    stuck rims' bending springs hold the cups' turns in the closing (``False``: point cups, no rim). ``skin_mu``: the
    skin's friction on the object (0: frictionless), its points anchored at the reference
    (:func:`~graspopt.mechanics.stu.body.with_friction`)."""
    from graspopt.kinematics.urdf import STUGeometry
    from graspopt.mechanics.stu.body import body_model, with_friction
    from graspopt.mechanics.stu.formation import fine_owner, formation
    from graspopt.mechanics.stu.statics import finger_statics

    geom = STUGeometry.from_spec(spec)
    s_ref = float(np.max(st.D.T @ st.q))
    sphere = kind == "sphere"
    sheared = SHEARED_LIPS if sheared is None else bool(sheared)
    f = formation(spec, wrap.radius, float(wrap.center[2]), s_ref, sphere=sphere, lip_reach=lip_reach,
                  refine_seals=sheared, stick=sheared and STUCK_CLOSING, ring=ring)  # fmt: skip
    names = [fr.name for fr in wrap.frames]
    sealed = {n for v in f.sealed(tuple(names)).values() for n in v}
    unsealed = tuple(n for n in names if n not in sealed)
    q = np.asarray(st.q, dtype=float).copy()

    def expand(qc: np.ndarray) -> np.ndarray:
        """Both fingers' joints (the model's ``q``) of the closing's right finger ``qc`` (coarse or fine)."""
        qc = np.asarray(qc, dtype=float)
        n_fine = geom.segments
        # the closing's coarser chain: each coarse joint's turn spread over the fine ones it spans
        if qc.size != n_fine:
            owner = fine_owner(n_fine, qc.size)
            qc = qc[owner] / np.bincount(owner, minlength=qc.size)[owner]
        # (within the joints' limits as it is: the closing's limits are hard, the coarse chain's those of its share)
        out = q.copy()
        for side in ("right", "left"):
            for j in range(n_fine):
                out[model.joint_index(f"{side}_j{j}")] = qc[j]
        return out

    q = expand(f.q)
    keep = [fr.name for fr in wrap.frames if fr.name in sealed]
    frames = tuple(model.contact_frames(q, keep)) if keep else ()
    wrap_f = replace(wrap, q=q, frames=frames, angles=np.asarray(wrap.angles)[[names.index(n) for n in keep]])
    if not keep:
        return FormedReference(st=None, wrap=wrap_f, formation=f, stroke=s_ref, unsealed=unsealed)
    st_f = finger_statics(model, wrap_f, st.params, st.cup_radius, geom.segment_length, geom.root_joints)
    bm = body_model(spec, model, q, wrap.center, wrap.radius, sphere=sphere)
    bm = replace(bm, g0=np.zeros_like(bm.g0))  # the closing's overlaps, as they are
    st_f = replace(st_f, body_model=with_friction(bm, q, skin_mu) if skin_mu > 0.0 else bm)
    if sheared:
        st_f = sheared_lips(st_f, model, f, q, keep, wrap.center, wrap.radius, sphere, expand)
    return FormedReference(st=st_f, wrap=wrap_f, formation=f, stroke=s_ref, unsealed=unsealed)


def lip_preload(st: Any, p: np.ndarray, R: np.ndarray, anchors: np.ndarray, anchor_rot: np.ndarray) -> np.ndarray:
    """(m, 6) the lips' wrenches on the object in the contact frames ``st.frames`` with the cups at ``p`` (m, 3)
    turned by ``R`` (m, 3, 3), their lips stuck at ``anchors`` (m, 3) with the cups' rotations ``anchor_rot``
    there: ``K_c R_cᵀ (p - a)`` and (ring) ``K_rot R_cᵀ log(R R_aᵀ)``, the springs of
    :mod:`graspopt.mechanics.stu.hold` (the lip's ``k_t = k_n / 3``, ``k_n``, the rim's ``k_n r²/2``, ``k_t r²``)."""
    from graspopt.mechanics.stu.hold_eval import _log
    from graspopt.mechanics.stu.statics import _contact_stiffness

    kc = _contact_stiffness(st, 6)
    F = np.asarray(st.frames, dtype=float)
    d = np.einsum("mji,mj->mi", F, np.asarray(p, dtype=float) - anchors)
    th = np.einsum("mji,mj->mi", F, _log(np.asarray(R) @ np.asarray(anchor_rot).transpose(0, 2, 1)))
    return np.concatenate([d, th], axis=1) * kc


def sheared_lips(
    st: Any, model: Any, f: Any, q: np.ndarray, keep: list[str], center: Any, radius: float, sphere: bool, expand: Any
) -> Any:
    """The reference statics ``st`` (cups ``keep`` at the formed ``q``) with each sealed lip stuck where it sealed.

    In the closing a cup's lip seals at the stroke where it comes within its reach (``f.cup_sealed_at``); from
    then on its contact point sticks on the object (the vacuum presses the rim, the silicone's friction holds it),
    so the further winding to the reference stroke shears the lip: the statics' material point of cup c is the
    object's surface point nearest the cup's lip where it sealed (``anchors``), its rim's bending and torsion
    springs at rest at the cup's rotation there (``anchor_rot``), and the lips' wrenches at ``q`` are a preload
    (``w_ref``, :func:`lip_preload`) that enters the hold statics and the friction and rim bounds. The object
    stays where the wrap puts it (as in the closing). Simplifications, named: the cups' seal strokes are the
    frictionless closing's (:mod:`graspopt.mechanics.stu.formation`: a lip sealed earlier does not hold the
    finger back before the reference stroke; the finger's response to the preloads is the nonlinear hold's at
    the reference stroke), and the seal stroke is the first of the closing's steps at which the gap is within the
    reach."""
    from graspopt.mechanics.stu.body import surface_point

    c = np.asarray(center, dtype=float)
    ids = [model.frame_id(n) for n in keep]
    p_f, R_f, _ = model.frame_kinematics(q, ids)
    anchors, arot = np.empty((len(keep), 3)), np.empty((len(keep), 3, 3))
    tags = list(f.cup_names)
    for i, name in enumerate(keep):
        qs = f.cup_sealed_q[tags.index(name.split("_cup_", 1)[1])] if f.cup_sealed_q is not None else None
        if qs is None or not np.all(np.isfinite(qs)):
            p, R = p_f[i : i + 1], R_f[i : i + 1]
        else:
            p, R, _ = model.frame_kinematics(expand(qs), [ids[i]])
        anchors[i] = surface_point(p, c, radius, sphere)[0]
        arot[i] = R[0]
    w = lip_preload(st, p_f, R_f, anchors, arot)
    return replace(st, anchors=anchors, anchor_rot=arot, r=anchors - c, w_ref=w)


def reference_statics(
    spec: Any,
    radius: float,
    kind: str,
    mode: str,
    model: Any = None,
    sheared: bool | None = None,
    reach: float | None = None,
    ring: bool = True,
    skin_mu: float = 0.0,
) -> tuple[Any, FormedReference]:
    """The STU planner's reference (:func:`formed_reference` of the geometric wrap, the body in contact) for an
    ``STUHandSpec`` around an object of ``radius`` [m] and ``kind`` in ``mode``: ``(geometric wrap, reference)``.
    What :func:`graspopt.planning.planners.stu.plan_stu` certifies from, for callers that rebuild a plan's statics
    (``sheared``: the task's ``lip_shear``, a plan's ``details.formation.lip_shear``; ``reach`` [m] the lips' reach
    in the closing, a plan's :func:`plan_reach`; ``None``: the lips' reach at the pump's limit,
    :mod:`graspopt.mechanics.stu.lip`; ``ring``: the plan's cups are ring cups, its ``cup_model``; ``skin_mu``: the
    skin's friction, a plan's :func:`plan_skin_mu`)."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.lip import lip_reach
    from graspopt.mechanics.stu.statics import statics_at_wrap

    model = model or stu_model(spec)
    wrap, st = statics_at_wrap(spec, radius, mode, model)
    reach = lip_reach(spec, spec.vacuum_max) if reach is None else float(reach)
    return wrap, formed_reference(spec, model, wrap, st, kind, reach, sheared=sheared, ring=ring, skin_mu=skin_mu)


def plan_skin_mu(plan: Any) -> float:
    """The skin's friction an STU plan's statics had (``details.formation.skin_friction``; 0: frictionless)."""
    return float(plan.details.get("formation", {}).get("skin_friction", 0.0) or 0.0)


def plan_reach(plan: Any) -> float:
    """The lips' reach [m] an STU plan's closing sealed its cups with (``details.formation.lip_reach_mm``)."""
    return float(plan.details["formation"]["lip_reach_mm"]) * 1e-3
