"""Finger configurations that wrap a round object, and the contact set they give (STU hand).

The STU finger is a planar chain of N rigid segments (:func:`graspopt.kinematics.urdf.stu_hand_urdf`).
A continuous finger that wraps a circle has a *turn profile* ψ(a): the angle the finger has turned
toward the axis at root distance ``a`` [m].

- **BOHE** (paper 3, eq. 1): the root stays straight up to the tangent point P at ``a = l - l_x`` and
  the last ``l_x`` conforms to the object, ``ψ(a) = max(0, a - (l - l_x)) / R``.
- **SOHE** (eq. 4): only the root length ``l_x2`` bends, uniformly by the bend angle γ,
  ``ψ(a) = γ min(a, l_x2) / l_x2``; the straight rest carries the fingertip cups onto the object
  (``shape="arc"``). By default the SOHE wrap is the shape the tendon gives the (graded) board,
  joint angles in proportion to the joints' compliance (``shape="tendon"``, :func:`sohe_shape`).

A rigid segment cannot follow a curve everywhere, so each segment takes the curve's direction at one
*sample point*: the cup's root distance if the segment carries a cup, else its midpoint. The joint
angle is the difference of neighbouring segments' turns. Every cup normal is then exactly the
continuous wrap's normal (contact angle ``theta/2 - ψ(a_cup)``, eq. (9) in the planar case), and the
cups sit within ``O(L²/R)`` of the object surface (``Wrap.gap``, L the segment length). In SOHE the
bend γ is solved on the chain itself (Brent's method on the FK) so that the fingertip cups' normals pass
through the axis-centred object.

The skin: the cup frames (lips) lie on the silicone skin's surface, ``STUGeometry.skin_offset`` (half the board and the
skin) inside the board's mid-plane. The BOHE wrap bends the mid-plane around a circle that much larger (same
centre), so the skin and the cups lie on the object; SOHE solves the bend with the cup frames themselves.

Eq. (9) and the cups: the cups of a real hand sit ``l_end + k·pitch`` from the tip; the paper's
``Δx = l_x/(n-1)`` spreads them over the whole wrap. With the wrap starting at the root-most cup
(``l_x = l_end + (n-1)·pitch``, the paper's "tangent at the last suction cup"), the FK angles are
``theta/2 - i·pitch/R``, i = 0 at P: eq. (9) with Δx the cup pitch (tested to 1e-9 rad).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._roots import bracket_root
from graspopt.errors import InvalidInput
from graspopt.kinematics.model import ContactFrame, RobotModel, stu_model
from graspopt.kinematics.urdf import STUGeometry

__all__ = [
    "Wrap",
    "wrap_bohe",
    "bohe_skin_r_max",
    "wrap_sohe",
    "sohe_shape",
    "wrap_object",
    "turn_samples",
    "joint_angles",
]

SIDES = ("right", "left")


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class Wrap:
    """A finger configuration around a round object of ``radius`` [m] and its contacts.

    - ``q`` (nq,): joint angles [rad] (both fingers alike; positive closes).
    - ``center`` (3,): object centre in the hand base frame [m] (on the axis, ``x = y = 0``).
    - ``frames``: the contacting cup frames at ``q`` (position, normal into the object).
    - ``angles`` (len(frames),): in-plane contact angles ``phi = atan2(n_z, |n_y|)`` [rad].
    - ``wrap_length`` [m] (BOHE ``l_x``) or ``bend`` [rad] (SOHE γ).
    - ``gap`` [m]: largest distance, in the finger plane, between a cup and the surface point whose
      normal it has (0 for a perfectly conforming finger).

    Kinematics only: :func:`graspopt.mechanics.stu.geometry.wrap_contact_set` turns it into contacts.
    """

    mode: str
    radius: float
    q: np.ndarray
    center: np.ndarray
    frames: tuple[ContactFrame, ...]
    angles: np.ndarray
    wrap_length: float | None
    bend: float | None
    gap: float

    @property
    def cup_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.frames)


def _geometry(spec: Any) -> STUGeometry:
    return spec if isinstance(spec, STUGeometry) else STUGeometry.from_spec(spec)


def turn_samples(geom: STUGeometry) -> np.ndarray:
    """Sample root distance [m] per segment, shape (N,): the first cup it carries, else its midpoint."""
    L = geom.segment_length
    samples = (np.arange(geom.segments) + 0.5) * L
    for k in reversed(range(geom.cup_sets)):  # reversed: the lowest k (nearest the tip) wins a shared segment
        a = geom.cup_root_distance(k)
        j = min(max(int(math.floor(a / L + 1e-9)), 0), geom.segments - 1)
        samples[j] = a
    return samples


def joint_angles(psi: np.ndarray) -> np.ndarray:
    """Joint angles (N,) [rad] from per-segment turns ψ_j (N,): ``q_j = ψ_j - ψ_{j-1}``, ``ψ_{-1} = 0``."""
    return np.diff(np.concatenate([[0.0], psi]))


@functools.lru_cache(maxsize=64)
def _finger_joints(segments: int) -> tuple[str, ...]:
    """``right_j0 .. right_j{N-1}, left_j0 .. left_j{N-1}``."""
    return tuple(f"{side}_j{j}" for side in SIDES for j in range(segments))


def _q_full(model: RobotModel, geom: STUGeometry, qseg: np.ndarray) -> np.ndarray:
    hi = model.upper_limits()
    q = model.neutral()
    n = geom.segments
    qs = np.asarray(qseg, dtype=float)[:n]
    q[model.joint_indices(_finger_joints(n))] = np.concatenate([qs, qs])  # both fingers alike
    if np.any(q < -1e-12) or np.any(q > hi + 1e-12):
        raise InvalidInput(
            f"wrap needs joint angles in [{q.min():.4g}, {q.max():.4g}] rad, outside the limits [0, {hi.max():.4g}] "
            "rad: expected more segments or a larger object",
            key="segments",
        )
    return q


def _angles(frames: list[ContactFrame]) -> np.ndarray:
    return np.array([math.atan2(f.normal[2], abs(f.normal[1])) for f in frames])


def _gap(frames: list[ContactFrame], center: np.ndarray, radius: float) -> float:
    g = 0.0
    for f in frames:
        d = f.position + radius * f.normal - center
        g = max(g, math.hypot(d[1], d[2]))
    return g


def _flank(geom: STUGeometry) -> float:
    """``l_s = s / (2 sin(theta/2))`` [m] (paper 3, eq. 6): root to where the straight finger lines meet."""
    return geom.s / (2.0 * math.sin(geom.theta / 2.0))


def wrap_bohe(spec: Any, radius: float, model: RobotModel | None = None) -> Wrap:
    """BOHE wrap of an object of ``radius`` [m]: ``l_x = l_s + l - R / tan(theta/2)`` (eq. 1 inverted).

    ``spec`` is an ``STUHandSpec`` (or :class:`STUGeometry`); ``model`` the matching STU model
    (generated if omitted). Contacting cups: sets with ``l_end + k·pitch <= l_x``. Raises
    :class:`InvalidInput` if the tip cup does not reach (``l_x < l_end``, R > R_max^BOHE) or the wrap
    needs more than the finger (``l_x > l``); :func:`graspopt.mechanics.stu.geometry.select_mode` gives the
    paper's range (eqs. 2, 3).
    """
    geom = _geometry(spec)
    if not (math.isfinite(radius) and radius > 0):
        raise InvalidInput(f"wrap radius = {radius!r} m: expected > 0", key="radius_mm", value=radius)
    # the board's mid-plane wraps a circle one skin offset larger, so that the skin (and the cup lips on it) lies
    # on the object: eq. (1) for the mid-plane's lines
    r_mid = radius + geom.skin_offset
    l_x = _flank(geom) + geom.length - r_mid / math.tan(geom.theta / 2.0)
    if not (geom.l_end * (1 - 1e-9) <= l_x <= geom.length):
        raise InvalidInput(
            f"BOHE wrap: radius {radius * 1e3:.4g} mm needs a wrap length l_x = {l_x * 1e3:.4g} mm: expected in "
            f"[l_end, l] = [{geom.l_end * 1e3:.4g}, {geom.length * 1e3:.4g}] mm (eq. 1 for the board's mid-plane, "
            f"the skin {geom.skin_offset * 1e3:.3g} mm inside it: R_max {bohe_skin_r_max(geom) * 1e3:.4g} mm)",
            key="radius_mm",
            value=radius * 1e3,
        )
    model = model or stu_model(geom)
    start = geom.length - l_x
    psi = np.maximum(turn_samples(geom) - start, 0.0) / r_mid
    q = _q_full(model, geom, joint_angles(psi))
    h = geom.theta / 2
    center = np.array([0.0, 0.0, r_mid / math.sin(h) - _flank(geom) * math.cos(h)])
    names = [
        f"{side}_cup_{k}{tag}"
        for side in SIDES
        for k in range(geom.cup_sets)
        if geom.l_end + k * geom.cup_pitch <= l_x * (1 + 1e-12)
        for tag in ("a", "b")
    ]
    frames = model.contact_frames(q, names)
    return Wrap("bohe", radius, q, center, tuple(frames), _angles(frames), l_x, None, _gap(frames, center, radius))


def bohe_skin_r_max(spec: Any) -> float:
    """The largest BOHE radius [m] whose tip cup the skin brings onto the object: eq. (2) for the board's mid-plane
    (``l_x = l_end``) less the skin offset (:attr:`STUGeometry.skin_offset`)."""
    geom = _geometry(spec)
    return (_flank(geom) + geom.length - geom.l_end) * math.tan(geom.theta / 2.0) - geom.skin_offset


def sohe_shape(geom: STUGeometry) -> np.ndarray:
    """Joint-angle shape (N,) of a finger closed by its tendon alone, scaled so its root joints sum to 1.

    One tendon puts the same torque ``λ d`` on every joint, so a free finger closes with ``q_j = λ d / k_j``:
    in proportion to each joint's compliance, ``∝ 1 / h_j³`` for a board of one modulus and width
    (:meth:`STUGeometry.segment_thickness`). A uniform board curls evenly; a thin root bends first.
    """
    h = np.array([geom.segment_thickness(k) for k in range(geom.segments)])
    shape = (geom.board_thickness / h) ** 3
    return shape / shape[: geom.root_joints].sum()


def wrap_sohe(spec: Any, radius: float, model: RobotModel | None = None, shape: str = "tendon") -> Wrap:
    """SOHE wrap: the fingers close until the fingertip cups (set 0) touch an axis-centred object of
    ``radius`` [m].

    ``shape`` is how the finger closes, up to one scale γ that is solved on the chain:

    - ``"tendon"`` (default): the shape a tendon alone gives the board, :func:`sohe_shape` (with a
      graded board, ``root_board_thickness``, mostly the root ``l_x2`` bends). The wrap is then the finger's
      own unloaded equilibrium at first touch, so the grasp forms from it with zero cup force.
    - ``"arc"``: the paper's eq. (4) geometry, only the root ``l_x2`` (``spec.root_bend_length``) bends,
      uniformly by γ, the rest straight. The tendon holds this shape only with an infinitely stiff distal
      board; it is the reference of the closed forms (5), (14)-(18).

    γ (``Wrap.bend``: the root joints' total turn) is found scanning from an open finger toward closing:
    the first γ at which the cup normal line meets the axis one radius away (Brent's method on the FK).
    Raises :class:`InvalidInput` if no bend within the joint limits does (outside the SOHE range of
    :func:`graspopt.mechanics.stu.geometry.select_mode`, or a board that cannot curl that far, e.g. a uniform one).
    """
    geom = _geometry(spec)
    lx2 = float(getattr(spec, "root_bend_length", 0.0))
    if not (0 < lx2 < geom.length - geom.l_end):
        raise InvalidInput(
            f"SOHE wrap: root_bend_length = {lx2 * 1e3:g} mm: expected in (0, l - l_end)", key="root_bend_length_mm"
        )
    if not (math.isfinite(radius) and radius > 0):
        raise InvalidInput(f"wrap radius = {radius!r} m: expected > 0", key="radius_mm", value=radius)
    if shape not in ("tendon", "arc"):
        raise InvalidInput(f"SOHE wrap shape = {shape!r}: expected 'tendon' or 'arc'", key="shape", value=shape)
    model = model or stu_model(geom)
    names = [f"{side}_cup_0{tag}" for side in SIDES for tag in ("a", "b")]
    hi = model.upper_limits()[[model.joint_index(f"right_j{j}") for j in range(geom.segments)]]
    h = geom.theta / 2
    if shape == "arc":
        mids = (np.arange(geom.segments) + 0.5) * geom.segment_length
        per = joint_angles(np.minimum(mids, lx2) / lx2)
        lo = h
    else:
        per = sohe_shape(geom)
        lo = 0.0
    scale = float(np.min(hi[per > 0] / per[per > 0]))
    limit = min(h + math.pi / 2, scale) if shape == "arc" else scale

    def config(gamma: float) -> np.ndarray:
        return _q_full(model, geom, gamma * per)

    def miss(gamma: float) -> float:  # lateral offset of the point one radius along the cup normal
        f = model.contact_frames(config(gamma), ["right_cup_0a"])[0]
        return float(f.position[1] + radius * f.normal[1])

    grid = np.linspace(lo, limit * (1 - 1e-12), 64)
    vals = [miss(g) for g in grid]
    for g0, g1, v0, v1 in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
        if v0 == 0.0 or v0 * v1 < 0:
            gamma = g0 if v0 == 0.0 else float(bracket_root(miss, g0, g1, xtol=1e-14, rtol=1e-14))
            break
    else:
        raise InvalidInput(
            f"SOHE wrap ({shape}): no root bend in [{lo:.4g}, {limit:.4g}] rad within the joint limits brings the "
            f"fingertip cups onto an object of radius {radius * 1e3:.4g} mm (outside the SOHE range, or a board "
            "too uniform to curl that far: expected a thinner root_board_thickness_mm)",
            key="radius_mm",
            value=radius * 1e3,
        )
    q = config(gamma)
    frames = model.contact_frames(q, names)
    zs = [f.position[2] + radius * f.normal[2] for f in frames]
    center = np.array([0.0, 0.0, float(np.mean(zs))])
    return Wrap("sohe", radius, q, center, tuple(frames), _angles(frames), None, gamma, _gap(frames, center, radius))


def wrap_object(
    spec: Any, radius: float, mode: str, model: RobotModel | None = None, sohe_shape: str = "tendon"
) -> Wrap:
    """:func:`wrap_bohe` or :func:`wrap_sohe` (its ``shape`` = ``sohe_shape``) by ``mode`` (``"bohe"`` / ``"sohe"``)."""
    if mode == "bohe":
        return wrap_bohe(spec, radius, model)
    if mode == "sohe":
        return wrap_sohe(spec, radius, model, shape=sohe_shape)
    raise InvalidInput(f"wrap mode = {mode!r}: expected 'bohe' or 'sohe'", key="mode", value=mode)
