"""Contact models and the grasp matrix. No solver here: the SOCP lives in :mod:`graspopt.planning.socp.problem`.

A contact is a point on the object with a frame ``(t1, t2, n)``: ``n`` is the unit normal along which
the finger pushes the object (into the object), ``t1, t2`` span the tangent plane. The contact's
force on the object, in that frame, is ``(f_t1, f_t2, F_N)``:

- ``F_N`` [N] the finger's push, bounded ``fn_min <= F_N <= fn_max`` (what the tendon/actuator gives);
- ``P S`` [N] a suction cup's pull (vacuum magnitude ``P`` [Pa] times cup area ``S`` [m²]) on the object and on
  the cup alike: the lip is compressed by ``F_N + P S``, the net normal force on the object is the push ``F_N``
  (suction counted once: it raises friction, it does not pull the object on top of that);
- friction ``f_t`` [N] in the exact cone ``‖f_t‖ <= μ (F_N + P S)`` (paper 3, eq. (10): suction raises
  the friction limit; no pyramid linearisation);
- a soft patch also carries a torsion ``τ`` [N m] about ``n``: ``‖(f_t, τ/ρ)‖ <= μ (F_N + P S)``
  (elliptic soft-finger model), with ``ρ = 2a/3`` for a disc of radius ``a`` under uniform pressure
  (the torsional limit of such a disc is ``(2/3) μ N a``);
- a suction *ring* (Dex-Net 3.0 style, :class:`RingSuctionContact`) also resists bending moments
  ``b = (τ_t1, τ_t2)`` [N m] about the tangent axes, ``‖b‖ <= M`` with ``M = π r κ`` from the ring's
  elastic limit κ [N/m · m = N], and twists with ``ρ = r`` (the seal pressure sits on the rim).

Models are small classes (:class:`ContactModel`): they give ``mu``, the suction area and the
torsion radius; :class:`ContactSet` stacks contacts into arrays for the solvers.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from graspopt.errors import InvalidInput

__all__ = [
    "ContactModel",
    "PointContact",
    "SoftPatchContact",
    "SuctionCupContact",
    "RingSuctionContact",
    "Contact",
    "ContactSet",
    "contact_frame",
    "grasp_matrix",
    "friction_capacity",
    "edge_cone_margin",
    "ring_limit_curve",
]


def _check_mu(mu: float) -> None:
    if not (isinstance(mu, int | float) and math.isfinite(mu) and mu >= 0):
        raise InvalidInput(f"friction coefficient mu = {mu!r}: expected a finite number >= 0", key="mu", value=mu)


class ContactModel(ABC):
    """What a contact can transmit. Subclasses set ``mu`` and override the two properties."""

    mu: float

    @property
    def suction_area(self) -> float:
        """Area S [m²] the vacuum pulls on (0: no suction)."""
        return 0.0

    @property
    @abstractmethod
    def torsion_radius(self) -> float:
        """Effective radius ρ [m] of torsional friction (0: none)."""

    @property
    def bending_limit(self) -> float:
        """Largest bending moment ‖(τ_t1, τ_t2)‖ [N m] the contact resists (0: none)."""
        return 0.0

    def capacity(self, fn: float, vacuum: float = 0.0) -> float:
        """Friction limit ``μ (F_N + P S)`` [N] for push ``fn`` [N] and vacuum magnitude ``vacuum`` [Pa]."""
        return self.mu * (fn + vacuum * self.suction_area)


@dataclass(frozen=True)
class PointContact(ContactModel):
    """Point contact with Coulomb friction: the exact cone ``‖f_t‖ <= μ F_N``."""

    mu: float

    def __post_init__(self) -> None:
        _check_mu(self.mu)

    @property
    def torsion_radius(self) -> float:
        return 0.0


@dataclass(frozen=True)
class SoftPatchContact(ContactModel):
    """Soft patch of radius ``patch_radius`` [m]: friction plus torsion, ``ρ = 2a/3``."""

    mu: float
    patch_radius: float

    def __post_init__(self) -> None:
        _check_mu(self.mu)
        if not (math.isfinite(self.patch_radius) and self.patch_radius >= 0):
            raise InvalidInput(
                f"patch_radius = {self.patch_radius!r} m: expected >= 0", key="patch_radius", value=self.patch_radius
            )

    @property
    def torsion_radius(self) -> float:
        return 2.0 * self.patch_radius / 3.0


@dataclass(frozen=True)
class SuctionCupContact(ContactModel):
    """Suction cup: its lip is compressed by ``F_N + P S``, which raises the friction limit to ``μ(F_N + P S)``.

    ``area`` [m²] is the area the vacuum acts on (``π a²`` for one cup of radius a; the paper's cup
    *set* of two cups has ``2 S``). ``torsion`` adds the soft-patch torsion of a disc of radius
    ``sqrt(area/π)``.
    """

    mu: float
    area: float
    torsion: bool = False

    def __post_init__(self) -> None:
        _check_mu(self.mu)
        if not (math.isfinite(self.area) and self.area >= 0):
            raise InvalidInput(f"cup area = {self.area!r} m²: expected >= 0", key="cup_area", value=self.area)

    @classmethod
    def from_radius(cls, mu: float, radius: float, *, cups: int = 1, torsion: bool = False) -> SuctionCupContact:
        """``cups`` cups of radius ``radius`` [m] acting together (area ``cups · π r²``)."""
        return cls(mu=mu, area=cups * math.pi * radius * radius, torsion=torsion)

    @property
    def suction_area(self) -> float:
        return self.area

    @property
    def torsion_radius(self) -> float:
        return 2.0 * math.sqrt(self.area / math.pi) / 3.0 if self.torsion else 0.0


@dataclass(frozen=True)
class RingSuctionContact(ContactModel):
    """Suction ring (Dex-Net 3.0 style): a cup of ``radius`` r [m] whose sealed rim resists bending.

    Pull ``P π r²``; friction and torsion ``‖(f_t, τ/r)‖ <= μ (F_N + P S)`` (pressure on the rim, ρ = r);
    bending ``‖(τ_t1, τ_t2)‖ <= π r κ`` with κ = ``elastic_limit`` [N] of the ring material.
    Dex-Net 3.0 (Mahler et al., 2018) bounds each axis by ``π r κ / √2`` (a square inside this disc)
    and linearises the friction; here both stay exact cones.
    """

    mu: float
    radius: float
    elastic_limit: float

    def __post_init__(self) -> None:
        _check_mu(self.mu)
        for k in ("radius", "elastic_limit"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v >= 0):
                raise InvalidInput(f"{k} = {v!r}: expected a finite value >= 0 (SI)", key=k, value=v)

    @property
    def suction_area(self) -> float:
        return math.pi * self.radius**2

    @property
    def torsion_radius(self) -> float:
        return self.radius

    @property
    def bending_limit(self) -> float:
        return math.pi * self.radius * self.elastic_limit


def ring_limit_curve(n: int = 2000, samples: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """The exact friction/torsion limit of a uniformly pressed ring (rim points with local Coulomb friction),
    as ``(f / μN, τ / (μ r N))`` over instantaneous rotation centres from the ring's centre to infinity: the
    independent curve the ring model's f/τ ellipse ``‖(f_t, τ/r)‖ <= μ N`` is compared with: the two meet at
    pure sliding and pure twist; between, the exact curve lies inside the ellipse, closest to the origin at
    ``(2/π, 2/π)``, 0.900 of the ellipse's radius (the ellipse overstates a combined f/τ load by up to 11 %)."""
    phi = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    px, py = np.cos(phi), np.sin(phi)
    f, tau = [], []
    for c in np.concatenate([np.linspace(0.0, 1.0, samples), np.linspace(1.0, 50.0, samples), [1e6]]):
        vx, vy = -(py - c), px  # the rim points' velocity for a rotation about (0, c)
        s = np.hypot(vx, vy)
        s[s == 0] = 1.0
        qx, qy = -vx / s, -vy / s
        f.append(math.hypot(float(qx.mean()), float(qy.mean())))
        tau.append(abs(float((px * qy - py * qx).mean())))
    return np.array(f), np.array(tau)


def contact_frame(normal: Sequence[float], tangent: Sequence[float] | None = None) -> np.ndarray:
    """Rotation (3, 3) with columns ``(t1, t2, n)``: ``n`` the unit normal, ``t1`` from ``tangent``
    (projected onto the tangent plane) or a fixed axis, ``t2 = n × t1``."""
    n = np.asarray(normal, dtype=float)
    nn = float(np.linalg.norm(n))
    if not math.isfinite(nn) or nn < 1e-12:
        raise InvalidInput(f"contact normal = {list(n)}: expected a non-zero finite vector", key="normal")
    n = n / nn
    if tangent is None:
        ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    else:
        ref = np.asarray(tangent, dtype=float)
    t1 = ref - (ref @ n) * n
    if np.linalg.norm(t1) < 1e-9:
        raise InvalidInput(f"contact tangent {list(ref)} is parallel to the normal {list(n)}", key="tangent")
    t1 /= np.linalg.norm(t1)
    # t2 = n x t1, written out (np.cross's own formula; its general-shape handling is 50 µs per 3-vector)
    t2 = [n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]]
    return np.column_stack([t1, t2, n])


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class Contact:
    """One contact: ``position`` [m] (3,) in the object frame, ``normal`` (3,) into the object,
    the contact ``model``, and the finger's push bounds ``fn_min <= F_N <= fn_max`` [N]."""

    name: str
    position: np.ndarray
    normal: np.ndarray
    model: ContactModel
    fn_min: float = 0.0
    fn_max: float = 10.0
    tangent: np.ndarray | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fn_min) and math.isfinite(self.fn_max) and 0 <= self.fn_min <= self.fn_max):
            raise InvalidInput(
                f"contact {self.name}: normal force bounds [{self.fn_min!r}, {self.fn_max!r}] N: "
                "expected finite 0 <= fn_min <= fn_max",
                key="fn_max",
                value=(self.fn_min, self.fn_max),
            )

    @property
    def frame(self) -> np.ndarray:
        """(3, 3) rotation, columns ``(t1, t2, n)``."""
        return contact_frame(self.normal, self.tangent)


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class ContactSet:
    """m contacts as arrays (what the solvers read). Shapes: ``positions`` (m, 3) [m],
    ``frames`` (m, 3, 3) (columns t1, t2, n), ``mu`` (m,), ``suction_area`` (m,) [m²],
    ``torsion_radius`` (m,) [m], ``fn_min``/``fn_max`` (m,) [N], ``bending_limit`` (m,) [N m]
    (default zeros)."""

    names: tuple[str, ...]
    positions: np.ndarray
    frames: np.ndarray
    mu: np.ndarray
    suction_area: np.ndarray
    torsion_radius: np.ndarray
    fn_min: np.ndarray
    fn_max: np.ndarray
    bending_limit: np.ndarray | None = None
    models: tuple[ContactModel, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        m = len(self.names)
        if self.bending_limit is None:
            object.__setattr__(self, "bending_limit", np.zeros(m))
        shapes = {
            "positions": (m, 3),
            "frames": (m, 3, 3),
            "mu": (m,),
            "suction_area": (m,),
            "torsion_radius": (m,),
            "fn_min": (m,),
            "fn_max": (m,),
            "bending_limit": (m,),
        }
        for k, shp in shapes.items():
            v = getattr(self, k)
            if np.shape(v) != shp:
                raise InvalidInput(f"ContactSet.{k}: shape {np.shape(v)}, expected {shp}", key=k)
            if not np.all(np.isfinite(v)):
                raise InvalidInput(f"ContactSet.{k}: expected finite values", key=k)
        if np.any(self.fn_min < 0) or np.any(self.fn_max < self.fn_min):
            raise InvalidInput("ContactSet: expected 0 <= fn_min <= fn_max for every contact", key="fn_min")
        if (
            np.any(self.mu < 0)
            or np.any(self.suction_area < 0)
            or np.any(self.torsion_radius < 0)
            or np.any(self.bending_limit < 0)
        ):
            raise InvalidInput("ContactSet: expected mu, suction_area, torsion_radius, bending_limit >= 0", key="mu")

    @property
    def m(self) -> int:
        """Number of contacts."""
        return len(self.names)

    @property
    def normals(self) -> np.ndarray:
        """(m, 3) unit normals into the object."""
        return self.frames[:, :, 2]

    @classmethod
    def from_contacts(cls, contacts: Sequence[Contact]) -> ContactSet:
        if not contacts:
            raise InvalidInput("a contact set needs at least one contact", key="contacts")
        return cls(
            names=tuple(c.name for c in contacts),
            positions=np.array([np.asarray(c.position, dtype=float) for c in contacts]),
            frames=np.array([c.frame for c in contacts]),
            mu=np.array([c.model.mu for c in contacts], dtype=float),
            suction_area=np.array([c.model.suction_area for c in contacts], dtype=float),
            torsion_radius=np.array([c.model.torsion_radius for c in contacts], dtype=float),
            fn_min=np.array([c.fn_min for c in contacts], dtype=float),
            fn_max=np.array([c.fn_max for c in contacts], dtype=float),
            bending_limit=np.array([c.model.bending_limit for c in contacts], dtype=float),
            models=tuple(c.model for c in contacts),
        )

    def replace(self, **kw) -> ContactSet:
        """A copy with some arrays replaced (e.g. ``mu=...``, ``fn_max=...``); scalars broadcast."""
        data = {k: getattr(self, k) for k in self.__dataclass_fields__}
        for k, v in kw.items():
            if k not in data:
                raise InvalidInput(f"ContactSet has no field {k!r}", key=k)
            if k in ("mu", "suction_area", "torsion_radius", "fn_min", "fn_max", "bending_limit"):
                v = np.broadcast_to(np.asarray(v, dtype=float), (self.m,)).copy()
            data[k] = v
        return ContactSet(**data)


def grasp_matrix(contacts: ContactSet, *, torque: bool = True) -> np.ndarray:
    """Grasp matrix G, shape (6, 4m) (or (3, 4m) with ``torque=False``) [N, N m per unit].

    Contact c contributes columns ``4c .. 4c+3`` for its local generalised force
    ``(f_t1, f_t2, τ/ρ, f_n)``: the wrench on the object about the origin of the object frame is
    ``G @ x``, where ``f_n = F_N`` is the net normal force (the push). Rows: force (x, y, z), then torque.
    """
    m = contacts.m
    G = np.zeros((6, 4 * m))
    R = contacts.frames
    p = contacts.positions
    for j, col in ((0, 0), (1, 1), (3, 2)):
        d = R[:, :, col]  # (m, 3)
        G[0:3, j::4] = d.T
        G[3:6, j::4] = np.cross(p, d).T
    G[3:6, 2::4] = (contacts.torsion_radius[:, None] * R[:, :, 2]).T
    return G if torque else G[0:3]


def friction_capacity(contacts: ContactSet, fn: np.ndarray, vacuum: float) -> np.ndarray:
    """``μ (F_N + P S)`` [N], shape (m,), for pushes ``fn`` (m,) [N] and vacuum magnitude [Pa]."""
    return contacts.mu * (np.asarray(fn, dtype=float) + vacuum * contacts.suction_area)


def edge_cone_margin(normal: float, tangential: float, tilt: float, mu: float) -> float:
    """Friction margin [N] of a sheet's edge on a fingertip whose contact normal has tilted by ``tilt`` β [rad]
    towards the tangential load (negative: against it, a soft tip's envelopment, :mod:`graspopt.mechanics.sheet.tips`):

    ``μ (N cos β − V sin β) − (N sin β + V cos β)`` for the push ``normal`` N [N] along the grasp axis and the
    load ``tangential`` V [N] across it; ≥ 0 inside the cone. β = 0 gives the grasp-axis cone ``μ N − V``.
    Works on floats and on CasADi symbols.
    """
    if type(tilt).__module__.startswith("casadi"):  # a CasADi symbol: its own cos/sin (no import otherwise)
        c, s = tilt.cos(), tilt.sin()
    else:
        c, s = math.cos(tilt), math.sin(tilt)
    return mu * (normal * c - tangential * s) - (normal * s + tangential * c)
