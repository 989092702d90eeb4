"""Pinocchio models of graspopt's grippers: loading, frames, contacts, Jacobians."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from graspopt.errors import InvalidInput, ModelNotFound
from graspopt.kinematics.urdf import STUGeometry, stu_hand_urdf

if TYPE_CHECKING:
    from graspopt.kinematics.urdf_fluid import FluidGripperGeometry

__all__ = [
    "RobotModel",
    "ContactFrame",
    "load_model",
    "stu_model",
    "fluid_gripper_model",
    "MODELS",
    "models_dir",
    "link_inertias",
]

log = logging.getLogger(__name__)

#: Built-in model names and their URDF files in ``models/``.
MODELS: dict[str, str] = {"fluid-gripper": "fluid_gripper.urdf", "stu-hand": "stu_hand.urdf"}


def _fluid_gripper_urdf(geom: FluidGripperGeometry | None = None) -> str:
    from graspopt.kinematics.urdf_fluid import fluid_gripper_urdf  # its own module: an STU plan does not need it

    return fluid_gripper_urdf(geom)


_GENERATORS = {"fluid-gripper": _fluid_gripper_urdf, "stu-hand": lambda: stu_hand_urdf()}

_REFERENCE = {
    "world": pin.ReferenceFrame.WORLD,
    "local": pin.ReferenceFrame.LOCAL,
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
}


def models_dir() -> Path:
    """The repository's ``models/`` folder."""
    return Path(__file__).resolve().parents[2] / "models"


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class ContactFrame:
    """A contact site at a configuration, in the base frame.

    - ``position`` [m] (3,): the contact point on the finger surface.
    - ``normal`` (3,): unit normal *out of the finger surface*, i.e. pointing from the finger
      into the object it touches (for a cup: the direction the cup faces; the object's own
      outward normal at the contact is ``-normal``).
    - ``rotation`` (3, 3): the frame's orientation; its third column is ``normal``.
    """

    name: str
    position: np.ndarray
    normal: np.ndarray
    rotation: np.ndarray


class RobotModel:
    """A Pinocchio model with its data and graspopt's frame conventions (see :mod:`.urdf`).

    All methods take a configuration ``q`` of shape ``(nq,)`` and are not thread-safe (they
    share one ``pinocchio.Data``); use :meth:`copy` per thread.
    """

    def __init__(self, model: pin.Model, name: str, source: str, urdf: str) -> None:
        self.model = model
        self._data: pin.Data | None = None
        self._split: list[_Chain] | None = None
        self._groups: dict[tuple[int, ...], list[tuple[_Chain, list[int], list[int]]]] = {}
        self.name = name
        self.source = source
        self.urdf = urdf
        self._frame_ids = {f.name: i for i, f in enumerate(model.frames)}
        self._joint_q: dict[str, int] = {}  # joint name -> index in q (asked for at every wrap and Newton iterate)
        self._joint_qs: dict[tuple[str, ...], np.ndarray] = {}

    @classmethod
    def from_urdf_string(cls, urdf: str, name: str | None = None, source: str = "<string>") -> RobotModel:
        try:
            model = pin.buildModelFromXML(urdf)
        except Exception as e:  # pinocchio raises plain RuntimeError/ValueError
            raise InvalidInput(f"{source}: not a valid URDF ({e})", file=source) from None
        return cls(model, name or model.name, source, urdf)

    def copy(self) -> RobotModel:
        return RobotModel(self.model, self.name, self.source, self.urdf)

    @property
    def data(self) -> pin.Data:
        """The whole model's ``pinocchio.Data`` (created on first use: Pinocchio sizes some of its
        second-order tensors nv³, 47 ms for the 100-joint STU hand; the frame queries below work on
        per-chain data instead)."""
        if self._data is None:
            self._data = self.model.createData()
        return self._data

    def _chains(self) -> list[_Chain]:
        if self._split is None:
            self._split = _split_chains(self.model)
        return self._split

    def _by_chain(self, ids: list[int]) -> list[tuple[_Chain, slice | list[int], list[int]]]:
        """``[(chain, positions in ids (a slice where contiguous), the chain's frame ids), ...]`` for whole-model
        frame ids (cached per id list: the same cups are asked for at every Newton iterate)."""
        key = tuple(ids)
        groups = self._groups.get(key)
        if groups is None:
            chains = self._chains()
            by: dict[int, tuple[list[int], list[int]]] = {}
            for k, fid in enumerate(ids):
                c = chains[0].owner[fid]
                ks, subs = by.setdefault(c, ([], []))
                ks.append(k)
                subs.append(chains[c].frame_ids[fid])
            groups = self._groups[key] = [(chains[c], _as_slice(ks), subs) for c, (ks, subs) in by.items()]
        return groups

    def _placements(self, q: np.ndarray, ids: list[int], *, jacobians: Any = None):
        """Positions (k, 3) and rotations (k, 3, 3) of frames ``ids`` at ``q`` (checked), one forward pass
        per chain that holds one of them; with ``jacobians`` (a reference frame) also their (k, 6, nv)
        Jacobians, zero in the joints of the other chains."""
        pos, rot = np.empty((len(ids), 3)), np.empty((len(ids), 3, 3))
        jac = None if jacobians is None else np.zeros((len(ids), 6, self.nv))
        for ch, ks, subs in self._by_chain(ids):
            model, data = ch.model, ch.data
            qc = q[ch.qs]
            if jacobians is None:
                pin.forwardKinematics(model, data, qc)
            else:
                pin.computeJointJacobians(model, data, qc)  # also the joint placements
            # one 4 x 4 array per frame (its position and rotation), one stacking per chain
            H = np.array([pin.updateFramePlacement(model, data, f).homogeneous for f in subs])
            pos[ks] = H[:, :3, 3]
            rot[ks] = H[:, :3, :3]
            if jac is not None:
                Jc = np.array([pin.getFrameJacobian(model, data, f, jacobians) for f in subs])
                Jc = Jc.reshape(len(subs), 6, -1)  # (a one-dof chain's Jacobians come as vectors)
                if isinstance(ch.vs, slice) and isinstance(ks, slice):
                    jac[ks, :, ch.vs] = Jc
                else:
                    jac[np.ix_(np.arange(len(ids))[ks], range(6), ch.vs)] = Jc
        return pos, rot, jac

    # --- structure -----------------------------------------------------------------------
    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def joint_names(self) -> list[str]:
        return [n for n in self.model.names[1:]]

    @property
    def frame_names(self) -> list[str]:
        """Frames that are links (bodies) of the URDF, in model order."""
        return [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]

    @property
    def contact_frame_names(self) -> list[str]:
        return [n for n in self.frame_names if n.endswith("_contact") or "_cup_" in n]

    def frame_id(self, frame: str) -> int:
        fid = self._frame_ids.get(frame)
        if fid is None:
            raise InvalidInput(
                f"model {self.name!r} has no frame {frame!r}; frames: {', '.join(self.frame_names)}",
                key="frame",
                value=frame,
            )
        return fid

    def joint_index(self, joint: str) -> int:
        """Index of a one-dof joint in ``q``."""
        iq = self._joint_q.get(joint)
        if iq is not None:
            return iq
        if not self.model.existJointName(joint):
            raise InvalidInput(
                f"model {self.name!r} has no joint {joint!r}; joints: {', '.join(self.joint_names)}",
                key="joint",
                value=joint,
            )
        iq = self._joint_q[joint] = int(self.model.joints[self.model.getJointId(joint)].idx_q)
        return iq

    def joint_indices(self, joints: tuple[str, ...]) -> np.ndarray:
        """Indices in ``q`` of one-dof ``joints`` (cached per tuple: a wrap asks for the same ones at every iterate)."""
        idx = self._joint_qs.get(joints)
        if idx is None:
            idx = self._joint_qs[joints] = np.array([self.joint_index(j) for j in joints], dtype=np.intp)
        return idx

    def neutral(self) -> np.ndarray:
        return pin.neutral(self.model)

    def lower_limits(self) -> np.ndarray:
        return np.array(self.model.lowerPositionLimit)

    def upper_limits(self) -> np.ndarray:
        return np.array(self.model.upperPositionLimit)

    def configuration(self, values: dict[str, float] | None = None) -> np.ndarray:
        """``q`` from ``{joint name: value}`` (others at neutral)."""
        q = self.neutral()
        for k, v in (values or {}).items():
            q[self.joint_index(k)] = v
        return q

    def _check_q(self, q: Any) -> np.ndarray:
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.shape != (self.nq,):
            raise InvalidInput(f"q has shape {q.shape}; model {self.name!r} expects ({self.nq},)", key="q")
        if not np.all(np.isfinite(q)):
            raise InvalidInput(f"q = {q!r}: expected finite joint values", key="q")
        return q

    # --- kinematics ----------------------------------------------------------------------
    def forward(self, q: Any) -> None:
        """Update all joint and frame placements for ``q``."""
        q = self._check_q(q)
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)

    def frame_placement(self, q: Any, frame: str) -> pin.SE3:
        """Placement of ``frame`` in the base frame at ``q`` (a copy)."""
        pos, rot, _ = self._placements(self._check_q(q), [self.frame_id(frame)])
        return pin.SE3(rot[0], pos[0])

    def frame_position(self, q: Any, frame: str) -> np.ndarray:
        return np.array(self.frame_placement(q, frame).translation)

    def frame_positions(self, q: Any, frames: list[str]) -> np.ndarray:
        """Positions of several frames, shape ``(len(frames), 3)``, one FK pass."""
        ids = [self.frame_id(f) for f in frames]
        return self._placements(self._check_q(q), ids)[0]

    def frame_jacobian(self, q: Any, frame: str, reference: str = "local_world_aligned") -> np.ndarray:
        """The ``(6, nv)`` frame Jacobian ``[v; ω]`` (Pinocchio's analytic one).

        ``reference``: ``"local_world_aligned"`` (origin velocity in base axes, default),
        ``"world"`` or ``"local"``.
        """
        fid = self.frame_id(frame)
        q = self._check_q(q)
        try:
            ref = _REFERENCE[reference]
        except KeyError:
            raise InvalidInput(f"reference = {reference!r}: expected one of {', '.join(_REFERENCE)}") from None
        return self._placements(q, [fid], jacobians=ref)[2][0]

    def frame_kinematics(
        self, q: Any, frames: list[str] | tuple[str, ...] | list[int], reference: str = "local_world_aligned"
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions ``(k, 3)``, rotations ``(k, 3, 3)`` and Jacobians ``(k, 6, nv)`` of several frames (names,
        or ids from :meth:`frame_id`) at ``q``, from one kinematics pass per finger (``computeJointJacobians``,
        then ``getFrameJacobian`` per frame: the same numbers as :meth:`frame_jacobian` and
        :meth:`frame_placement` frame by frame)."""
        ids = [f if isinstance(f, int) else self.frame_id(f) for f in frames]
        q = self._check_q(q)
        try:
            ref = _REFERENCE[reference]
        except KeyError:
            raise InvalidInput(f"reference = {reference!r}: expected one of {', '.join(_REFERENCE)}") from None
        return self._placements(q, ids, jacobians=ref)

    def contact_frames(self, q: Any, names: list[str] | None = None) -> list[ContactFrame]:
        """Contact sites (position, outward normal) at ``q``; all contact frames by default."""
        names = self.contact_frame_names if names is None else names
        ids = [self.frame_id(n) for n in names]
        pos, rot, _ = self._placements(self._check_q(q), ids)
        return [ContactFrame(n, pos[k].copy(), rot[k][:, 2].copy(), rot[k].copy()) for k, n in enumerate(names)]

    def describe(self) -> dict[str, Any]:
        """Joints with type and limits, frames and contact frames (for ``graspopt models show``)."""
        joints = []
        for jid in range(1, self.model.njoints):
            j = self.model.joints[jid]
            iq = j.idx_q
            joints.append(
                {
                    "name": self.model.names[jid],
                    "type": _joint_type(j.shortname()),
                    "parent": self.model.names[self.model.parents[jid]],
                    "q_index": iq,
                    "lower": float(self.model.lowerPositionLimit[iq]),
                    "upper": float(self.model.upperPositionLimit[iq]),
                    "velocity_limit": float(self.model.velocityLimit[j.idx_v]),
                    "effort_limit": float(self.model.effortLimit[j.idx_v]),
                }
            )
        for j in joints:
            j["unit"] = "m" if j["type"] == "prismatic" else "rad"
        return {
            "name": self.name,
            "source": self.source,
            "nq": self.nq,
            "joints": joints,
            "links": link_inertias(self.urdf),
            "total_mass_kg": float(sum(i.mass for i in self.model.inertias)),
            "frames": self.frame_names,
            "contact_frames": self.contact_frame_names,
        }


@dataclass(eq=False)  # identity equality: array fields have no truth value, no hash
class _Chain:
    """One independent subtree of a model (a finger), as its own reduced Pinocchio model: ``qi``/``vi`` its
    configuration and velocity indices in the whole model's, ``frame_ids`` whole-model frame id -> its own,
    ``owner`` (the same list in every chain) the chain of each whole-model frame."""

    model: pin.Model
    data: pin.Data
    qi: np.ndarray
    vi: np.ndarray
    frame_ids: dict[int, int]
    owner: list[int]
    #: ``vi`` as a slice where it is one contiguous range (the usual case: cheaper to scatter into)
    vs: slice | np.ndarray = field(init=False)

    #: ``qi`` likewise
    qs: slice | np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.vs, self.qs = _as_slice(self.vi), _as_slice(self.qi)


def _as_slice(idx: Any) -> Any:
    """``idx`` (int indices) as the slice it spans when it is one contiguous increasing range, else as given."""
    n = len(idx)
    if n and all(int(idx[k]) == int(idx[0]) + k for k in range(n)):
        return slice(int(idx[0]), int(idx[0]) + n)
    return idx


def _split_chains(model: pin.Model) -> list[_Chain]:
    """The model's subtrees hanging from the base, each a reduced model with the others' joints locked (at
    neutral: their frames are never read from it). Kinematics of a frame depend only on its own subtree,
    so this gives the whole model's placements and Jacobians, bit for bit, while each chain's
    ``pinocchio.Data`` is sized by its own nv (Pinocchio allocates some nv³ tensors). A model with one
    subtree is its own single chain."""
    top = [0] * model.njoints
    for j in range(1, model.njoints):
        top[j] = j if model.parents[j] == 0 else top[model.parents[j]]
    roots = sorted({top[j] for j in range(1, model.njoints)})
    frames = list(model.frames)
    owner = [roots.index(top[f.parentJoint]) if f.parentJoint and len(roots) > 1 else 0 for f in frames]
    if len(roots) < 2:
        ident = {i: i for i in range(len(frames))}
        return [_Chain(model, model.createData(), np.arange(model.nq), np.arange(model.nv), ident, owner)]
    q0 = pin.neutral(model)
    chains: list[_Chain] = []
    shapes: list[tuple] = []
    for c, r in enumerate(roots):
        lock = [j for j in range(1, model.njoints) if top[j] != r]
        sub = pin.buildReducedModel(model, lock, q0)
        qi, vi = [], []
        for j in range(1, sub.njoints):
            full = model.joints[model.getJointId(sub.names[j])]
            qi.extend(range(full.idx_q, full.idx_q + full.nq))
            vi.extend(range(full.idx_v, full.idx_v + full.nv))
        ids = {i: sub.getFrameId(f.name, f.type) for i, f in enumerate(frames) if owner[i] == c}
        shape = _structure(sub)
        # chains of one structure (the STU hand's two fingers) share one Data: every query fills what it reads
        # for its own chain (_placements reads it out before the next chain's pass), and a Data is the
        # plan's largest allocation (Pinocchio sizes some tensors nv³: 2 x 7 MB of fresh pages, 4 ms each)
        data = next((ch.data for ch, sh in zip(chains, shapes, strict=True) if sh == shape), None)
        shapes.append(shape)
        chains.append(
            _Chain(
                sub,
                sub.createData() if data is None else data,
                np.array(qi, dtype=int),
                np.array(vi, dtype=int),
                ids,
                owner,
            )
        )
    return chains


def _structure(model: pin.Model) -> tuple:
    """What a ``pinocchio.Data`` depends on: the joints' types and tree, the sizes and the number of frames (not
    placements, inertias or limits, which the algorithms read from the model)."""
    return (
        model.nq,
        model.nv,
        len(model.frames),
        tuple(j.shortname() for j in model.joints),
        tuple(model.parents),
        tuple(model.idx_qs),
        tuple(model.idx_vs),
    )


def link_inertias(urdf: str) -> list[dict[str, Any]]:
    """Per URDF link: ``mass_kg``, ``com_m`` (3,) and ``inertia_kg_m2`` (ixx, iyy, izz, ixy, ixz, iyz about
    the centre of mass); massless frames have ``mass_kg = 0`` and no tensor."""
    import xml.etree.ElementTree as ET

    out = []
    for link in ET.fromstring(urdf).iter("link"):
        row: dict[str, Any] = {"name": link.get("name"), "mass_kg": 0.0, "com_m": None, "inertia_kg_m2": None}
        inertial = link.find("inertial")
        if inertial is not None:
            mass = inertial.find("mass")
            org = inertial.find("origin")
            ten = inertial.find("inertia")
            row["mass_kg"] = float(mass.get("value")) if mass is not None else 0.0
            row["com_m"] = [float(v) for v in (org.get("xyz", "0 0 0") if org is not None else "0 0 0").split()]
            if ten is not None:
                row["inertia_kg_m2"] = {k: float(ten.get(k, 0.0)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
        out.append(row)
    return out


def _joint_type(shortname: str) -> str:
    kind = shortname.replace("JointModel", "")
    if kind.startswith("P"):
        return "prismatic"
    if kind.startswith("R"):
        return "revolute"
    return kind.lower()


def load_model(name_or_path: str | Path) -> RobotModel:
    """Load a built-in model by name (``"fluid-gripper"``, ``"stu-hand"``) or a URDF by path.

    Built-in names read ``models/<name>.urdf``; if the repository's ``models/`` is not there
    (an installed wheel), the default URDF is generated in memory.
    """
    key = str(name_or_path)
    if key in MODELS:
        path = models_dir() / MODELS[key]
        if path.is_file():
            return RobotModel.from_urdf_string(path.read_text(), key, str(path))
        log.info("models/%s not found; generating the default %s", MODELS[key], key)
        return RobotModel.from_urdf_string(_GENERATORS[key](), key, f"<generated {key}>")
    path = Path(key)
    if path.suffix == ".urdf" or path.exists():
        if not path.is_file():
            raise ModelNotFound(f"{path}: no such URDF file", file=str(path))
        return RobotModel.from_urdf_string(path.read_text(), path.stem, str(path))
    raise ModelNotFound(
        f"unknown model {key!r}: expected one of {', '.join(MODELS)} or a path to a .urdf file", value=key
    )


def stu_model(geom: STUGeometry | Any | None = None) -> RobotModel:
    """The STU hand generated for ``geom`` (an :class:`STUGeometry` or an ``STUHandSpec``)."""
    if geom is None:
        geom = STUGeometry()
    elif not isinstance(geom, STUGeometry):
        geom = STUGeometry.from_spec(geom)
    return RobotModel.from_urdf_string(stu_hand_urdf(geom), "stu-hand", "<generated stu-hand>")


def fluid_gripper_model(geom: FluidGripperGeometry | None = None) -> RobotModel:
    """The fluid-fingertip gripper generated for ``geom``."""
    return RobotModel.from_urdf_string(_fluid_gripper_urdf(geom), "fluid-gripper", "<generated fluid-gripper>")
