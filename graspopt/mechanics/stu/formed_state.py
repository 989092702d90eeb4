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

__all__ = ["FormedReference", "formed_reference", "reference_statics"]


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


def formed_reference(spec: Any, model: Any, wrap: Any, st: Any, kind: str, lip_reach: float) -> FormedReference:
    """The formed reference of the wrap ``wrap`` with statics ``st`` (:func:`~graspopt.mechanics.stu.statics.
    statics_at_wrap`, its cups the candidates) around an object of ``kind`` (``"sphere"``/``"cylinder"``), the
    lips closing ``lip_reach`` [m] (module docstring)."""
    from graspopt.kinematics.urdf import STUGeometry
    from graspopt.mechanics.stu.body import body_model
    from graspopt.mechanics.stu.formation import formation
    from graspopt.mechanics.stu.statics import finger_statics

    geom = STUGeometry.from_spec(spec)
    s_ref = float(np.max(st.D.T @ st.q))
    sphere = kind == "sphere"
    f = formation(spec, wrap.radius, float(wrap.center[2]), s_ref, sphere=sphere, lip_reach=lip_reach)
    names = [fr.name for fr in wrap.frames]
    sealed = {n for v in f.sealed(tuple(names)).values() for n in v}
    unsealed = tuple(n for n in names if n not in sealed)
    q = np.asarray(st.q, dtype=float).copy()
    qf = np.asarray(f.q, dtype=float)
    n_fine = geom.segments
    if qf.size != n_fine:  # the closing's coarser chain: each coarse joint's turn spread over the fine joints it spans
        edges = np.linspace(0.0, n_fine, qf.size + 1)
        owner = np.minimum(np.searchsorted(edges, np.arange(n_fine) + 0.5) - 1, qf.size - 1)
        per = np.bincount(owner, minlength=qf.size)
        qf = qf[owner] / per[owner]
    # (the closing's limits are stiff penalties: a joint held by its lower limit sits a fraction of a mrad past it)
    qf = np.clip(qf, 0.0, np.asarray(geom.joint_upper_limits(), dtype=float))
    for side in ("right", "left"):
        for j in range(n_fine):
            q[model.joint_index(f"{side}_j{j}")] = qf[j]
    keep = [fr.name for fr in wrap.frames if fr.name in sealed]
    frames = tuple(model.contact_frames(q, keep)) if keep else ()
    wrap_f = replace(wrap, q=q, frames=frames, angles=np.asarray(wrap.angles)[[names.index(n) for n in keep]])
    if not keep:
        return FormedReference(st=None, wrap=wrap_f, formation=f, stroke=s_ref, unsealed=unsealed)
    st_f = finger_statics(model, wrap_f, st.params, st.cup_radius, geom.segment_length, geom.root_joints)
    bm = body_model(spec, model, q, wrap.center, wrap.radius, sphere=sphere)
    st_f = replace(st_f, body_model=replace(bm, g0=np.zeros_like(bm.g0)))  # the closing's overlaps, as they are
    return FormedReference(st=st_f, wrap=wrap_f, formation=f, stroke=s_ref, unsealed=unsealed)


def reference_statics(spec: Any, radius: float, kind: str, mode: str, model: Any = None) -> tuple[Any, FormedReference]:
    """The STU planner's reference (:func:`formed_reference` of the geometric wrap, the body in contact) for an
    ``STUHandSpec`` around an object of ``radius`` [m] and ``kind`` in ``mode``: ``(geometric wrap, reference)``.
    What :func:`graspopt.planning.planners.stu.plan_stu` certifies from, for callers that rebuild a plan's statics."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu.statics import statics_at_wrap

    model = model or stu_model(spec)
    wrap, st = statics_at_wrap(spec, radius, mode, model)
    return wrap, formed_reference(spec, model, wrap, st, kind, spec.lip_reach)
