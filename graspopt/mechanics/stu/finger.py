"""STU finger parameters and the finger statics at one wrapped configuration (what
:mod:`graspopt.mechanics.stu.statics` linearises): PVC-board joint stiffness, tendon moment arms, cup Jacobians
and contact frames.

Which numbers are measured, which chosen (gripper keys of ``[gripper]``, SI here):

- ``board_modulus`` 3.0 GPa: rigid (unplasticised) PVC, tensile modulus 2.4-4.1 GPa in handbook data
  (e.g. the Polymer Handbook / MatWeb's uPVC class); taken mid-range.
- ``board_thickness`` 1.0 mm, ``board_width`` 20 mm: chosen (the paper gives neither; it varies the
  thickness to tune the joints). ``root_board_thickness`` 0.7 mm over the root bend's joints (the first
  ``ceil(l_x2 / L)``): chosen, the paper grades the board "so that the finger-root moves prior to the
  fingertip" without values. The range in which all three shipped STU files plan is about 0.6-0.8 mm (the
  pen's SOHE needs <= 0.8 mm, the melon's ±y limit >= 0.6 mm); 0.7 mm is its middle, not a fit to a number,
  and MuJoCo (not used to choose it) holds all three at 0.9 x plan, as it does the pen at 0.4 mm. ``tendon_arm`` 4 mm: chosen (guides a few mm above the board).
- ``contact_stiffness`` (k_n) 10 N/mm: estimated, silicone E ≈ 1 MPa on a cup lip of about 30 mm²
  and 3 mm height (E A / h ≈ 10 N/mm); nothing here was tuned to a result.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._validate import positive
from graspopt.errors import InvalidInput

__all__ = ["SIDES", "FingerParameters", "FingerStatics", "finger_statics", "statics_at_wrap"]

SIDES = ("right", "left")


@dataclass(frozen=True)
class FingerParameters:
    """Material and actuation of the STU finger (SI). See the module docstring for sources."""

    board_modulus: float = 3.0e9
    board_thickness: float = 1.0e-3
    board_width: float = 0.020
    tendon_arm: float = 4.0e-3
    tension_max: float = 40.0
    contact_stiffness: float = 1.0e4
    #: board thickness over the root bend (the first ``root_joints`` joints of each finger); ``None``:
    #: a uniform board of ``board_thickness``
    root_board_thickness: float | None = None

    def __post_init__(self) -> None:
        units = {
            "board_modulus": "GPa",
            "board_thickness": "mm",
            "board_width": "mm",
            "tendon_arm": "mm",
            "tension_max": "N",
            "contact_stiffness": "N_per_mm",
        }
        if self.root_board_thickness is not None:
            units["root_board_thickness"] = "mm"
        for k, unit in units.items():
            positive(getattr(self, k), k, unit, owner="FingerParameters")

    @classmethod
    def from_spec(cls, spec: Any) -> FingerParameters:
        """From an ``STUHandSpec`` (its ``board_*``, ``tendon_*`` and ``contact_stiffness`` fields)."""
        return cls(
            board_modulus=spec.board_modulus,
            board_thickness=spec.board_thickness,
            board_width=spec.board_width,
            tendon_arm=spec.tendon_moment_arm,
            tension_max=spec.tendon_tension_max,
            contact_stiffness=spec.contact_stiffness,
            root_board_thickness=getattr(spec, "root_board_thickness", None),
        )

    @property
    def bending_stiffness(self) -> float:
        """``E I`` [N m²] of the board, ``I = b h³ / 12``."""
        return self.board_modulus * self.board_width * self.board_thickness**3 / 12.0

    def joint_stiffness(self, segment_length: float, thickness: float | None = None) -> float:
        """``k = E b h³ / (12 L)`` [N m/rad] of one joint between segments of length ``L`` [m], for a board
        of ``thickness`` h [m] (default ``board_thickness``)."""
        h = self.board_thickness if thickness is None else thickness
        return self.board_modulus * self.board_width * h**3 / 12.0 / segment_length

    def finger_stiffness(self, segments: int, segment_length: float, root_joints: int) -> np.ndarray:
        """Joint stiffness [N m/rad] of one finger's joints ``j0 .. j{segments-1}``: the first ``root_joints``
        of ``root_board_thickness`` (if set), the rest of ``board_thickness``."""
        k = np.full(segments, self.joint_stiffness(segment_length))
        if self.root_board_thickness is not None:
            k[: min(root_joints, segments)] = self.joint_stiffness(segment_length, self.root_board_thickness)
        return k


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class FingerStatics:
    """The finger-statics data at one wrapped configuration (what :func:`statics_maps` reads). SI.

    ``q`` (nq,) the wrap, ``k`` (nq,) joint stiffness [N m/rad], ``D`` (nq, 2) moment arms [m]
    (column 0 right finger, 1 left), ``J`` (m, 6, nq) cup Jacobians (rows v, ω; base axes),
    ``frames`` (m, 3, 3) contact frames (t1, t2, n) in base axes, ``r`` (m, 3) cup positions
    relative to the object centre [m], ``cup_radius`` [m], ``joint_names`` in ``q`` order.
    """

    q: np.ndarray
    k: np.ndarray
    D: np.ndarray
    J: np.ndarray
    frames: np.ndarray
    r: np.ndarray
    names: tuple[str, ...]
    joint_names: tuple[str, ...]
    cup_radius: float
    params: FingerParameters
    #: (m, nw) cup wrenches already acting at ``q`` (a loaded linearisation point,
    #: :mod:`graspopt.mechanics.stu.hold`); ``None`` = the geometric wrap, where they are zero
    w_ref: np.ndarray | None = None
    #: (nq,) joints held at their lower limit ``q = 0`` (the finger cannot bend outward): the limit's
    #: reaction replaces the joint's equilibrium row, ``δq_j = 0``; ``None``: none
    locked: np.ndarray | None = None
    #: the body's contact points (:class:`~graspopt.mechanics.stu.body.BodyModel`): the nonlinear statics' skin
    #: contacts; ``None``: only the cups touch the object
    body_model: Any = None
    #: the active body points at ``q`` (:class:`~graspopt.mechanics.stu.body.BodyStatics`), one-component contacts of
    #: the cups' form in the linearised statics; ``None``: none
    body: Any = None
    #: (m, 3) the object's material points the cups' lips stuck to, base frame [m] (where each lip sealed in the
    #: closing, :mod:`graspopt.mechanics.stu.formed_state`); ``None``: the cups' positions at ``q`` (lips at rest)
    anchors: np.ndarray | None = None
    #: (m, 3, 3) each cup frame's rotation where its lip sealed (the ring's bending and torsion springs at rest
    #: there); ``None``: at ``q``
    anchor_rot: np.ndarray | None = None

    @property
    def m(self) -> int:
        return len(self.names)

    @property
    def nq(self) -> int:
        return self.q.size


def finger_statics(
    model: Any, wrap: Any, params: FingerParameters, cup_radius: float, segment_length: float, root_joints: int = 0
) -> FingerStatics:
    """Collect ``FingerStatics`` for a :class:`graspopt.kinematics.wrap.Wrap` on the Pinocchio ``model``.

    Joint ``{side}_j{i}`` gets :meth:`FingerParameters.finger_stiffness`'s ``i``-th stiffness (the first
    ``root_joints`` joints of each finger are the root bend's).

    The contact frames are the wrap's cup frames (normal into the object, projected on the finger
    plane as in :func:`graspopt.mechanics.stu.geometry.wrap_contact_set`); Jacobians are Pinocchio's.
    """
    from graspopt.mechanics.contact import contact_frame

    nq = model.nq
    names = model.joint_names
    iq = {jn: model.joint_index(jn) for jn in names}
    D = np.zeros((nq, 2))
    for i, side in enumerate(SIDES):
        for jn in names:
            if jn.startswith(f"{side}_j"):
                D[iq[jn], i] = params.tendon_arm
    k = np.zeros(nq)
    n_seg = {side: sum(1 for other in names if other.startswith(f"{side}_j")) for side in SIDES}
    k_side = {side: params.finger_stiffness(n, segment_length, root_joints) for side, n in n_seg.items() if n}
    for jn in names:
        side, _, idx = jn.partition("_j")
        if side in SIDES and idx.isdigit():
            k[iq[jn]] = k_side[side][int(idx)]
    if np.any(k <= 0):
        raise InvalidInput("finger statics: the model has joints outside the two fingers' chains", key="model")
    # the cups' Jacobians from one kinematics pass per finger (the same numbers as frame_jacobian cup by cup)
    J = model.frame_kinematics(wrap.q, [f.name for f in wrap.frames], "local_world_aligned")[2]
    R, r = [], []
    for f in wrap.frames:
        n = np.array([0.0, f.normal[1], f.normal[2]])
        n /= np.linalg.norm(n)
        R.append(contact_frame(n, [1.0, 0.0, 0.0]))
        r.append(np.asarray(f.position) - np.asarray(wrap.center))
    return FingerStatics(
        q=np.asarray(wrap.q, dtype=float).copy(),
        k=k,
        D=D,
        J=J,
        frames=np.array(R),
        r=np.array(r),
        names=tuple(f.name for f in wrap.frames),
        joint_names=tuple(names),
        cup_radius=float(cup_radius),
        params=params,
    )


def statics_at_wrap(
    spec: Any,
    radius: float,
    mode: str,
    model: Any = None,
    sohe_shape: str = "tendon",
    exclude: Any = (),
) -> tuple[Any, FingerStatics]:
    """The geometric wrap of an ``STUHandSpec`` around ``radius`` [m] in ``mode`` and its finger statics
    (the gripper's own :class:`FingerParameters`); ``model`` defaults to the hand generated for ``spec``;
    ``sohe_shape`` as in :func:`graspopt.kinematics.wrap.wrap_sohe`; ``exclude`` cup names left out of the
    contact set (cups that do not seal). Only the cups touch here; the planner's reference with the finger's body in
    contact is :func:`graspopt.mechanics.stu.formed_state.reference_statics`."""
    from dataclasses import replace

    from graspopt.kinematics.model import stu_model
    from graspopt.kinematics.wrap import wrap_object

    model = model or stu_model(spec)
    wrap = wrap_object(spec, radius, mode, model, sohe_shape=sohe_shape)
    if exclude:
        keep = [k for k, f in enumerate(wrap.frames) if f.name not in set(exclude)]
        if not keep:
            raise InvalidInput("finger statics: no cup left in the contact set", key="cups")
        wrap = replace(wrap, frames=tuple(wrap.frames[k] for k in keep), angles=wrap.angles[keep])
    from graspopt.kinematics.urdf import STUGeometry

    geom = STUGeometry.from_spec(spec)
    st = finger_statics(
        model, wrap, FingerParameters.from_spec(spec), geom.cup_radius, geom.segment_length, geom.root_joints
    )
    return wrap, st
