"""The fragile-object plant on the FE-built contact law: :class:`BlockPlantModel` (issue 22, points 1-2).

:class:`~graspopt.mechanics.fragile.objects.FragilePlantModel` with its contact replaced by
:func:`graspopt.mechanics.fragile.contact.block_contact`, the lumped law that agrees with the NGSolve reference of
:mod:`graspopt.validation.fe` (a neo-Hookean membrane on incompressible oil pressing a neo-Hookean block with
Coulomb friction): the rubber carries load from first contact, the patch grows past the bag radius, ``F != p A``,
and the object's body deforms in series with the bag, so the CP moves with modulus, size and shape. The object
enters as a block: its face (``width x height``) as a circle of the same area, half its length ``L / 2`` between
the fingers. Fracture, the post-fracture drop, the resistible force and :func:`~graspopt.mechanics.fragile.
objects.simulate_compression` are the parent's, on the new curves; the fracture strain is ``d / (L / 2)`` with
``d`` the object's displacement under the pole.

**The change point** (paper 1, Sec. 2.3: the pressure "changed from nonlinear behavior to almost linear
behavior", where invasion almost stops and the body takes the load) is computed from the intact, noise-free
pressure curve over :data:`CP_POINTS` strokes spaced evenly up to ``X = min(22 mm, 3/4 L/2)``
(:meth:`BlockPlantModel.cp_strokes`: the FE table's window, beyond which the half body is crushed by more than
75 %), in three steps (:meth:`BlockPlantModel.physical_cp`):

1. the **soft knee** (:func:`soft_knee_of`): the knee scan of the FE reference's quadratic-then-linear fit
   (:mod:`graspopt.validation.fe.cp`, :func:`knee_of`) with every candidate weighted by ``exp(-(sse - min) /
   (tau min))``, ``tau`` = :data:`SOFT_KNEE_TAU` (the soft-min the law's constants were fitted with,
   :func:`graspopt.validation.fe.fit.soft_knee`);
2. the **most nearly linear point** (:func:`most_linear_of`): the smallest curvature after its first peak,
   between grid points, and the depth of that valley;
3. :func:`cp_of`: the soft knee moved to the most nearly linear point, when that is earlier, by ``min(1, 2
   depth)`` (all the way where the curvature falls to half its peak, the FE report's ``flattest`` rule).

On the FE curves it gives the FE's hard knee within 10 % on all 18 that have one and the FE's ``flattest``
point where the block is narrower than the bag; it is a continuous function of modulus and size (at most 0.68 mm
per 0.5 mm of face or length at each food class's centre). The earlier definition (the hard knee on a fixed
0.5 mm grid, else the flattest point if the curvature fell below half its peak, else the window's end) jumped
by 4-14.5 mm within 0.5 mm of size: on a face narrower than about 1.4 x the bag's reach the curve turns convex
again (the patch covers the face and the compressed body stiffens), the scan's two local minima (an early knee,
a knee near the window's end) trade places, and the fallbacks switched between 0.5 mm grid points and the
window's end (measured in tests/test_fragile_cp.py, docs/models/fluid-fingertip.md).

The planner (``planning/fragile/robust.py``, ``PLAN_LAW``), the simulated runs of its plans (the plan's
``details["contact_law"]``), the system campaigns (``execution/fragile_campaign.system_campaign``) and
``graspopt validate --engine fe`` use this law; ``FragileObjectPlant`` built without a law, the class
membership filter and ``law="wrap"`` keep the parent's wrap law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from graspopt.mechanics.fragile.contact import FE_FIT, FE_FIT_DRAPE, ContactConstants, block_contact
from graspopt.mechanics.fragile.objects import ContactState, FragilePlantModel

__all__ = [
    "BlockPlantModel",
    "DrapeBlockPlantModel",
    "CP_WINDOW",
    "CP_POINTS",
    "SOFT_KNEE_TAU",
    "knee_of",
    "soft_knee_of",
    "most_linear_of",
    "cp_of",
    "knee_scan",
    "flattest_of",
    "plant_model",
    "LAWS",
]

Array = NDArray[np.float64]
CP_WINDOW = tuple(round(0.5e-3 * k, 7) for k in range(1, 45))  # [m] the FE table's strokes (0.5-22 mm)
CP_STRAIN_LIMIT = 0.75  # the CP window ends where the push reaches this fraction of the half-length
CP_POINTS = len(CP_WINDOW)  # strokes of the physical CP's window, evenly spaced to its end
SOFT_KNEE_TAU = 0.05  # relative SSE scale of the soft knee's weights (validation.fe.fit.soft_knee's tau)
_KNEE_GRID = 400  # knee candidates of the scans


def knee_scan(s: np.ndarray, p: np.ndarray, n_grid: int = _KNEE_GRID) -> tuple[np.ndarray, np.ndarray]:
    """The candidate knees ``ks`` (``n_grid`` from ``s[1]`` to ``s[-1]``) and the residual sum of squares of the
    C1 quadratic-then-linear fit at each (``p`` 1-D, or rows ``(m, len(s))``: ``sse`` then ``(m, n_grid)``). The
    design matrices are shared by every row: each candidate's least-squares operator is formed once and the
    sums of squares follow as ``|p|^2 - c . A^T p`` (rows centred first: a constant lies in every fit's span)."""
    s = np.asarray(s, dtype=float)
    p2 = np.atleast_2d(np.asarray(p, dtype=float))
    rows, n = p2.shape
    ks = np.linspace(s[1], s[-1], n_grid)
    sk = s[None, :]
    q = np.where(sk <= ks[:, None], sk**2, 2.0 * ks[:, None] * sk - ks[:, None] ** 2)
    a = np.stack([np.ones_like(q), np.broadcast_to(sk, q.shape), q], axis=2)  # (k, n, 3)
    inv = np.linalg.inv(np.einsum("kni,knj->kij", a, a))  # (k, 3, 3)
    pc = p2 - p2.mean(axis=1, keepdims=True)
    rhs = (pc @ a.transpose(1, 0, 2).reshape(n, -1)).reshape(rows, -1, 3)
    c = np.einsum("kij,mkj->mki", inv, rhs)
    sse = np.maximum(np.sum(pc * pc, axis=1)[:, None] - np.sum(c * rhs, axis=2), 0.0)
    return ks, (sse[0] if np.ndim(p) == 1 else sse)


def soft_knee_of(s: ArrayLike, p: ArrayLike, tau: float = SOFT_KNEE_TAU, n_grid: int = _KNEE_GRID) -> float:
    """The soft knee [unit of ``s``] of ``p(s)`` (module docstring): the candidate knees of :func:`knee_scan`
    weighted by ``exp(-(sse - min) / (tau min))``. Continuous in ``p``; equal to :func:`knee_of` where one
    knee fits clearly best. NaN with fewer than six finite samples."""
    s = np.asarray(s, dtype=float).ravel()
    p = np.asarray(p, dtype=float).ravel()
    ok = np.isfinite(s) & np.isfinite(p)
    s, p = s[ok], p[ok]
    if s.size < 6:
        return math.nan
    ks, sse = knee_scan(s, p, n_grid)
    lo = float(sse.min())
    w = np.exp(-(sse - lo) / (tau * lo + 1e-300))
    return float(np.sum(w * ks) / np.sum(w))


def most_linear_of(s: ArrayLike, p: ArrayLike) -> tuple[np.ndarray, np.ndarray] | tuple[float, float]:
    """The most nearly linear stroke [unit of ``s``] of ``p(s)`` and the depth of its valley (``p`` 1-D, or rows
    ``(m, len(s))``). The curvature ``d2p/ds2`` (central differences of central differences, two points of
    each end left out) has a first peak (the invasion's: the first point where it starts to fall; a global maximum may sit at
    the window's end, where the body is crushed); the most nearly linear stroke is its smallest value after
    that peak, located between grid points by the vertex of the parabola through it and its neighbours (so it
    moves continuously with the curve), and the depth is ``1 - c_valley / c_peak`` (0: no valley, the curve
    stiffens throughout). The FE reference's ``flattest`` CP keeps it where the depth is at least 1/2."""
    s = np.asarray(s, dtype=float)
    p2 = np.atleast_2d(np.asarray(p, dtype=float))
    c = np.gradient(np.gradient(p2, s, axis=1), s, axis=1)[:, 2:-2]  # two points of each end use one-sided slopes
    x = s[2:-2]
    n, r = c.shape[1], np.arange(p2.shape[0])
    fall = np.c_[np.diff(c, axis=1) < 0, np.ones((c.shape[0], 1), dtype=bool)]  # fall[:, i]: c[i+1] < c[i]
    k = np.argmax(fall, axis=1)
    j = np.argmin(np.where(np.arange(n)[None, :] >= k[:, None], c, np.inf), axis=1)
    jj = np.clip(j, 1, n - 2)
    y0, y1, y2 = c[r, jj - 1], c[r, jj], c[r, jj + 1]
    den = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.where(den > 0, 0.5 * (y0 - y2) / den, 0.0), -1.0, 1.0)
    at = np.where((j >= 1) & (j <= n - 2), np.interp(jj + t, np.arange(n), x), x[j])
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.clip(np.where(c[r, k] > 0, 1.0 - c[r, j] / c[r, k], 0.0), 0.0, 1.0)
    return (float(at[0]), float(depth[0])) if np.ndim(p) == 1 else (at, depth)


def cp_of(knee, flat, depth):
    """The physical CP from the soft knee, the most nearly linear stroke and its valley's depth
    (:func:`most_linear_of`; scalars or arrays): the soft knee moved towards the most nearly linear stroke,
    when that comes earlier, by the weight ``min(1, 2 depth)`` (all the way where the curvature falls to half
    its peak, the FE's ``flattest`` rule; not at all where the curve stiffens throughout)."""
    w = np.clip(2.0 * np.asarray(depth, dtype=float), 0.0, 1.0)
    out = np.asarray(knee, dtype=float) - w * np.maximum(np.asarray(knee, dtype=float) - np.asarray(flat), 0.0)
    return float(out) if out.ndim == 0 else out


def knee_of(s: ArrayLike, p: ArrayLike, n_grid: int = 400) -> float:
    """Knee [unit of ``s``] of the best C1 quadratic-then-linear least-squares fit of ``p(s)`` (``p = c0 + c1 s
    + c2 s^2`` up to the knee ``k``, its tangent beyond; ``k`` scanned on ``n_grid`` points from ``s[1]`` to
    ``s[-1]``); NaN when fewer than three samples lie beyond it. The definition of the FE reference's
    ``validation.fe.cp.knee_fit``, vectorised over ``k`` (tests check they agree)."""
    s = np.asarray(s, dtype=float).ravel()
    p = np.asarray(p, dtype=float).ravel()
    ok = np.isfinite(s) & np.isfinite(p)
    s, p = s[ok], p[ok]
    if s.size < 6:
        return math.nan
    ks = np.linspace(s[1], s[-1], n_grid)
    sk = s[None, :]
    q = np.where(sk <= ks[:, None], sk**2, 2.0 * ks[:, None] * sk - ks[:, None] ** 2)
    a = np.stack([np.ones_like(q), np.broadcast_to(sk, q.shape), q], axis=2)  # (k, n, 3)
    c = np.linalg.solve(np.einsum("kni,knj->kij", a, a), np.einsum("kni,n->ki", a, p)[..., None])[..., 0]
    sse = np.sum((np.einsum("kni,ki->kn", a, c) - p) ** 2, axis=1)
    best, j = sse[0], 0
    for i in range(1, n_grid):  # the first strict improvement, as knee_fit's scan
        if sse[i] < best - 1e-15 * max(1.0, best):
            best, j = sse[i], i
    k = float(ks[j])
    return k if int(np.sum(s > k)) >= 3 else math.nan


def flattest_of(s: ArrayLike, p: ArrayLike) -> float:
    """The stroke where the curvature ``d2p/ds2`` is smallest after its peak, provided it falls below half the
    peak (the FE reference's ``flattest`` CP); NaN otherwise."""
    s = np.asarray(s, dtype=float).ravel()
    p = np.asarray(p, dtype=float).ravel()
    if s.size < 6:
        return math.nan
    curv = np.gradient(np.gradient(p, s), s)[1:-1]
    x = s[1:-1]
    k = int(np.argmax(curv))
    j = int(np.argmin(curv[k:]))
    if curv[k + j] > 0.5 * curv[k] or k + j >= curv.size - 1:
        return math.nan
    return float(x[k + j])


@dataclass(frozen=True)
class BlockPlantModel(FragilePlantModel):
    """A fingertip pressing one fragile block on the FE-built law (module docstring). Quasi-static, vectorised.

    The state is explicit in the push: :meth:`along_wrap` takes pushes ``h = x``; ``ContactState.invasion`` and
    ``indentation`` are the object's displacement under the pole ``d``, ``bulk`` is 0 (the body's compression is
    part of ``d``)."""

    #: the law's constants (:data:`~graspopt.mechanics.fragile.contact.FE_FIT`; the planner's block_eval uses them)
    constants: ClassVar[ContactConstants] = FE_FIT

    @property
    def face_diameter(self) -> float:
        """Diameter [m] of the circle of the face's area (the FE reference's block is a cylinder)."""
        return 2.0 * math.sqrt(self.obj.face_area / math.pi)

    @property
    def saturation_depth(self) -> float:  # no kink of the parent's wrap: nothing to insert in a grid
        return 0.0

    def contact(self, h: ArrayLike) -> dict[str, Array]:
        """Pressure, contact stress, force, area, invasion ``d``, flattening at pushes ``h`` [m]."""
        ft, o = self.fingertip, self.obj
        c = block_contact(
            h,
            youngs_modulus=o.youngs_modulus,
            poisson_ratio=o.poisson_ratio,
            face_diameter=self.face_diameter,
            half_length=0.5 * o.length,
            radius=ft.radius,
            p0=ft.p0,
            volume_stiffness=ft.volume_stiffness,
            constants=self.constants,
        )
        c["indentation"] = c["invasion"]
        return c

    def along_wrap(self, h: ArrayLike) -> dict[str, Array]:
        """The state at pushes ``h`` [m]: :meth:`contact` with ``x`` (= ``h``), ``bulk`` (0) and the strain
        ``d / (L / 2)``."""
        hh = np.clip(np.asarray(h, dtype=float), 0.0, None)
        c = self.contact(hh)
        c["x"] = hh
        c["bulk"] = np.zeros_like(hh)
        c["strain"] = c["invasion"] / (0.5 * self.obj.length)
        return c

    def intact_state(self, x: ArrayLike) -> ContactState:
        xa = np.clip(np.asarray(x, dtype=float), 0.0, None)
        c = self.along_wrap(xa)
        return ContactState(
            xa,
            c["pressure"],
            c["stress"],
            c["force"],
            c["area"],
            c["invasion"],
            c["invasion"],
            c["bulk"],
            c["strain"],
            np.ones_like(xa, dtype=bool),
        )

    def cp_strokes(self) -> np.ndarray:
        """The strokes [m] of the physical CP's fit: :data:`CP_POINTS` evenly spaced to ``X = min(22 mm, 3/4 of
        the half-length)`` (the window moves continuously with the object's length)."""
        end = min(CP_WINDOW[-1], CP_STRAIN_LIMIT * 0.5 * self.obj.length)
        return end * np.arange(1, CP_POINTS + 1) / CP_POINTS

    def physical_cp(self, n: int = 0) -> float:
        """The physical change point [m] (module docstring): :func:`cp_of` the soft knee and the most nearly
        linear point of the intact, noise-free pressure curve over :meth:`cp_strokes`. Ground truth; never an
        input."""
        s = self.cp_strokes()
        p = self.intact_state(s).pressure
        return cp_of(soft_knee_of(s, p), *most_linear_of(s, p))


@dataclass(frozen=True)
class DrapeBlockPlantModel(BlockPlantModel):
    """:class:`BlockPlantModel` with the drape over a narrow face's edge
    (:data:`~graspopt.mechanics.fragile.contact.FE_FIT_DRAPE`, fitted on the rigid-punch FE study): an option,
    not the planner's law (its physical CP jumps on 10-16 mm faces; tests/test_fragile_drape.py)."""

    constants: ClassVar[ContactConstants] = FE_FIT_DRAPE


#: the contact laws of the fragile plant, by name
LAWS = {"wrap": FragilePlantModel, "fe-block": BlockPlantModel, "fe-block-drape": DrapeBlockPlantModel}


def plant_model(obj, fingertip=None, law: str = "fe-block") -> FragilePlantModel:
    """The plant of ``obj`` on ``law`` (:data:`LAWS`; default the FE-built block law)."""
    from graspopt.errors import InvalidInput
    from graspopt.mechanics.fluid_fingertip import FluidFingertip

    try:
        cls = LAWS[law]
    except KeyError:
        raise InvalidInput(f"fragile contact law {law!r}: expected one of {', '.join(LAWS)}", key="law") from None
    return cls(obj, fingertip or FluidFingertip())
