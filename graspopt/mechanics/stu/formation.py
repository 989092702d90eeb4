"""How an STU grasp forms from the open hand: the spool winds, the board bends, the cups seal where they meet the object.

The planner's certificate starts at the geometric wrap (:mod:`graspopt.kinematics.wrap`), where every planned cup
touches the object with zero force. A real hand starts open (every joint at ``q = 0``, the board straight) and the
spool winds; this module follows that closing and says which cups it brings onto the object.

**Model** (per finger; both fingers alike, the object on the axis, so one finger is solved)::

    min_q  ½ Σ_j k_j q_j²                     (the PVC board's elastic energy, joint stiffness k_j)
    s.t.   d Σ_j q_j = s                      (the locked spool at stroke s: the wire shortened by s)
           gap_i(q) >= 0                      (every sample point of the skin surface stays outside the object)
           0 <= q_j <= q_max,j                (the URDF's joint limits)

- The finger is the URDF's planar chain (:func:`graspopt.kinematics.urdf.stu_hand_urdf`): segment k of length
  ``L = l / N`` turns by ``ψ_k = θ/2 - Σ_{j<=k} q_j`` from the approach axis; its **skin surface** lies
  ``h_k / 2 + SKIN_THICKNESS`` (half the board, 1.5 mm of silicone) from the board's mid-plane on the inner side.
  The cups are set into the skin (their lips on its surface) at ``l_end + k·pitch`` from the tip and
  ``x = ±cup_offset`` out of the finger plane; the body is sampled along the skin's centre line (``x = 0``) at
  every segment's ends and middle.
- The object is fixed where the geometric wrap puts it (the hand is brought to it; it rests on its support until
  the vacuum holds it), a cylinder along x or a sphere. A sphere's surface at a cup (``x = ±cup_offset``) lies
  ``R - sqrt(R² - x²)`` (0.21 mm at the 85 mm melon) below its finger-plane circle: that alone keeps the cups
  of a sphere off it where the skin's centre line touches.
- Contact is **frictionless** and the object does not move while the hand closes (a bound: the silicone skin's
  friction would hold a touching point where it first landed); the board is linear-elastic, massless, and the wire
  frictionless (the same torque ``λ d`` on every joint), as in :mod:`graspopt.mechanics.stu.statics`.
- **Sealing**: a cup's lip stands free and closes a gap up to its reach (``lip_reach``, the lip's compliance,
  chosen: :data:`LIP_REACH_M`); a cup seals at the first stroke at which its gap is at most that, and stays sealed
  (the vacuum holds it from then on). A cup hovering beyond its reach does not seal.

Solution: the free finger (no contact) closes in proportion to its joints' compliance, ``q_j = λ d / k_j``; the
first touch is where the smallest gap of that shape reaches zero (a bracketed root in s). From there the
stroke advances in steps (``steps``), each state the energy minimum above with the contact constraints as a stiff
penalty (:data:`PENALTY_N_PER_M`: 1 µm per newton) and the joint limits and the stroke as hard constraints, by
Gauss-Newton steps that each minimise the quadratic model within the limits on the stroke (an active set: a joint at
a limit stays there until its multiplier releases it) and a line search on the energy, started from the previous
state: a quasi-static continuation in the winding with the contact events (points landing on the surface) where the
penalties become active and the limit events where a joint comes onto its limit or leaves it. The contact rolls along the finger, so
each cup's smallest gap between two steps is found by golden-section search (:data:`GOLDEN_STEPS`).

:func:`formation` returns a :class:`Formation`: the first-touch stroke, per cup its smallest gap and the stroke at
which it sealed, the body's smallest clearance, and the formed configuration at the final stroke.
:func:`body_clearance` measures the skin's clearance for any configuration of both fingers (a plan's hold state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._roots import bracket_root
from graspopt.errors import InvalidInput
from graspopt.kinematics.urdf import SKIN_THICKNESS, STUGeometry
from graspopt.mechanics.stu.closing_energy import (  # noqa: F401 (_gaps: also the tests')
    NEWTON_MAX,
    NEWTON_TOL,
    PENALTY_N_PER_M,
    _equilibrium,
    _gaps,
)

__all__ = ["LIP_REACH_M", "FingerChain", "Formation", "formation", "body_clearance", "fine_owner", "finger_chain"]

#: the gap [m] a free cup lip closes before it seals (chosen: small flat silicone cups compress by a few tenths of a
#: millimetre to about 1 mm under vacuum; not measured here). With the harness's scene MuJoCo measured cups of
#: four-set grasps hovering 0.15-0.53 mm off the object (shared notes).
LIP_REACH_M = 0.5e-3
SIDES = ("right", "left")


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class FingerChain:
    """One finger as a planar chain in the finger plane (coordinates ``(y, z)``, the right finger; SI).

    ``root`` (2,), ``L`` segment length, ``theta`` the opening angle, ``offset`` (N,) skin surface from the
    board's mid-plane per segment, ``k`` (N,) joint stiffness [N m/rad], ``arm`` the tendon's moment arm,
    ``upper`` (N,) joint limits, ``cups`` (name, segment, distance along it, x) per cup, ``body`` (segment,
    distance along it) per body sample point."""

    root: np.ndarray
    L: float
    theta: float
    offset: np.ndarray
    k: np.ndarray
    arm: float
    upper: np.ndarray
    cup_names: tuple[str, ...]
    cup_seg: np.ndarray
    cup_xi: np.ndarray
    cup_x: np.ndarray
    body_seg: np.ndarray
    body_xi: np.ndarray

    @property
    def n(self) -> int:
        return self.k.size

    def points(self, q: np.ndarray, seg: np.ndarray, xi: np.ndarray, jac: bool = True) -> tuple[np.ndarray, Any]:
        """Skin-surface points (m, 2) at ``(seg, xi)`` for joint angles ``q`` (N,), and ``∂p/∂q`` (m, 2, N) (``None``
        without ``jac``)."""
        psi = self.theta / 2.0 - np.cumsum(q)
        t = np.stack([np.sin(psi), np.cos(psi)], axis=1)
        nrm = np.stack([-np.cos(psi), np.sin(psi)], axis=1)
        joints = self.root + np.concatenate([[np.zeros(2)], np.cumsum(self.L * t, axis=0)])[: self.n]
        p = joints[seg] + xi[:, None] * t[seg] + self.offset[seg, None] * nrm[seg]
        if not jac:
            return p, None
        # joint j turns everything distal to it: dψ/dq_j = -1, dp = (-r_z, r_y) per unit q_j, r = p - o_j
        r = p[:, None, :] - joints[None, :, :]  # (m, N, 2)
        dp = np.stack([-r[:, :, 1], r[:, :, 0]], axis=1)  # (m, 2, N)
        dp *= (np.arange(self.n)[None, :] <= seg[:, None])[:, None, :]
        return p, dp


def fine_owner(n_fine: int, n_coarse: int) -> np.ndarray:
    """(n_fine,) the coarse joint of a chain of ``n_coarse`` segments each fine joint of the same board's ``n_fine``
    belongs to (the fine joints in its length; the closing's coarse turn is spread evenly over them,
    :mod:`graspopt.mechanics.stu.formed_state`)."""
    edges = np.linspace(0.0, n_fine, n_coarse + 1)
    return np.minimum(np.searchsorted(edges, np.arange(n_fine) + 0.5) - 1, n_coarse - 1)


def finger_chain(spec: Any, params: Any = None, max_segments: int | None = None) -> FingerChain:
    """The right finger of an ``STUHandSpec`` (or :class:`STUGeometry`) as a :class:`FingerChain`; ``params`` a
    :class:`~graspopt.mechanics.stu.statics.FingerParameters` (default: the spec's); ``max_segments``: at most this
    many segments (a coarser chain of the same board, for the closing: :data:`FORMATION_SEGMENTS_MAX`; each coarse
    joint's limit the number of fine joints it spans times their least limit, :func:`fine_owner`)."""
    from dataclasses import replace

    from graspopt.mechanics.stu.statics import FingerParameters

    geom = spec if isinstance(spec, STUGeometry) else STUGeometry.from_spec(spec)
    upper = np.array(geom.joint_upper_limits())
    if max_segments is not None and geom.segments > max_segments:
        owner = fine_owner(geom.segments, int(max_segments))
        # a coarse joint's turn is spread evenly over the fine joints it spans: its limit keeps each within its own
        upper = np.bincount(owner) * np.array([upper[owner == j].min() for j in range(int(max_segments))])
        geom = replace(geom, segments=int(max_segments))
    if params is None:
        params = FingerParameters() if isinstance(spec, STUGeometry) else FingerParameters.from_spec(spec)
    N, L = geom.segments, geom.segment_length
    h = np.array([geom.segment_thickness(k) for k in range(N)])
    names, seg, xi, xs = [], [], [], []
    for c in range(geom.cup_sets):
        a = geom.cup_root_distance(c)
        j = min(max(int(math.floor(a / L + 1e-9)), 0), N - 1)
        for tag, x in (("a", geom.cup_offset), ("b", -geom.cup_offset)):
            names.append(f"{c}{tag}")
            seg.append(j)
            xi.append(max(a - j * L, 0.0))
            xs.append(x)
    # the body: each segment's start and middle, and the tip (the next segment's start is this one's end)
    bseg = np.concatenate([np.repeat(np.arange(N), 2), [N - 1]])
    bxi = np.concatenate([np.tile([0.0, 0.5 * L], N), [L]])
    return FingerChain(
        root=np.array([geom.s / 2.0, 0.0]),
        L=L,
        theta=geom.theta,
        offset=h / 2.0 + SKIN_THICKNESS,
        k=params.finger_stiffness(N, L, geom.root_joints),
        arm=params.tendon_arm,
        upper=upper,
        cup_names=tuple(names),
        cup_seg=np.array(seg),
        cup_xi=np.array(xi),
        cup_x=np.array(xs),
        body_seg=bseg,
        body_xi=bxi,
    )


@dataclass(frozen=True, eq=False)  # identity equality: array fields have no truth value, no hash
class Formation:
    """The closing from the open hand (module docstring), SI.

    ``first_touch_stroke`` [m] (``None``: nothing touches up to the final stroke), ``stroke`` the final stroke,
    ``q`` (N,) the formed right finger there, ``cup_names`` (right finger, ``"{set}{a|b}"``), ``cup_gap`` (m,) each
    cup's smallest gap on the way [m], ``cup_sealed_at`` (m,) the stroke at which it sealed (``nan``: never),
    ``cup_sealed_q`` (m, N) the finger's joints at that stroke (``nan`` rows: never; where the lip stuck on the
    object, :mod:`graspopt.mechanics.stu.formed_state`), ``body_clearance`` [m] the body's smallest clearance at the final stroke, ``lip_reach`` [m], ``strokes`` the
    continuation's strokes, ``converged`` (every step's solver succeeded)."""

    first_touch_stroke: float | None
    stroke: float
    q: np.ndarray
    cup_names: tuple[str, ...]
    cup_gap: np.ndarray
    cup_gap_final: np.ndarray
    cup_sealed_at: np.ndarray
    body_clearance: float
    lip_reach: float
    strokes: np.ndarray
    converged: bool
    cup_sealed_q: np.ndarray | None = None

    def sealed(self, planned: tuple[str, ...] | None = None) -> dict[str, list[str]]:
        """Per finger the sealed cups' URDF names (``{side}_cup_{set}{a|b}``; both fingers alike), optionally
        only among ``planned`` (URDF names)."""
        out = {}
        for side in SIDES:
            names = [
                f"{side}_cup_{n}" for n, at in zip(self.cup_names, self.cup_sealed_at, strict=True) if np.isfinite(at)
            ]
            out[side] = [n for n in names if planned is None or n in planned]
        return out


def _free_shape(chain: FingerChain) -> np.ndarray:
    """Joint angles per unit stroke of the free finger: ``q_j = λ d / k_j`` with ``d Σ q_j = s``."""
    c = 1.0 / chain.k
    return c / (chain.arm * c.sum())


def formation(
    spec: Any,
    radius: float,
    center_z: float,
    stroke: float,
    *,
    sphere: bool,
    lip_reach: float = LIP_REACH_M,
    steps: int = 12,
    params: Any = None,
    refine_seals: bool = False,
    stick: bool = False,
    ring: bool = True,
) -> Formation:
    """Close the hand from the open configuration to ``stroke`` [m] around an object of ``radius`` [m] centred on the
    axis at ``z = center_z`` [m] (module docstring). ``sphere``: the object's shape (else a cylinder along x).
    ``refine_seals``: each cup's seal stroke bisected to where its gap reaches the reach (:func:`_refine_seals`;
    else the first recorded stroke within it), for the lips that stick where they sealed. ``stick``: the sealed
    lips stick on the object from their seal on and hold the finger as it closes on
    (:func:`~graspopt.mechanics.stu.formation_stick.stuck_closing`; the final state and the seals are its own);
    with ``ring`` cups each stuck rim's bending spring (``k_n r²/2``, the hold statics' and MuJoCo's) holds its
    cup's turn too."""

    if not (math.isfinite(stroke) and stroke >= 0):
        raise InvalidInput(f"formation: stroke = {stroke!r} m: expected >= 0", key="stroke", value=stroke)
    chain = finger_chain(spec, params, FORMATION_SEGMENTS_MAX)
    if stick:
        from graspopt.mechanics.stu.statics import FingerParameters

        kn = (params or FingerParameters.from_spec(spec)).contact_stiffness
    c = np.array([0.0, float(center_z)])
    shape = _free_shape(chain)

    def min_gap(s: float) -> float:
        q = np.minimum(s * shape, chain.upper)
        gb = _gaps(chain, q, c, radius, sphere, False)[0]
        gc = _gaps(chain, q, c, radius, sphere, True)[0]
        return float(min(gb.min(), gc.min()))

    g0 = min_gap(0.0)
    if g0 < 0:
        raise InvalidInput(
            f"formation: the open hand already overlaps the object by {-g0 * 1e3:.3g} mm (radius {radius * 1e3:g} mm "
            f"at z = {center_z * 1e3:g} mm)",
            key="radius_mm",
            value=radius * 1e3,
        )
    touch = None
    if min_gap(stroke) <= 0:
        touch = float(bracket_root(min_gap, 0.0, stroke, xtol=1e-12, rtol=1e-12))
    m = len(chain.cup_names)
    cup_gap = np.full(m, np.inf)
    sealed_at = np.full(m, np.nan)
    sealed_q = np.full((m, chain.n), np.nan)

    def record(q: np.ndarray, s: float) -> np.ndarray:
        gc = _gaps(chain, q, c, radius, sphere, True)[0]
        np.minimum(cup_gap, gc, out=cup_gap)
        new = np.isnan(sealed_at) & (gc <= lip_reach)
        sealed_at[new] = s
        sealed_q[new] = q
        return gc

    # free closing up to the first touch: record the cups on the way (a cup may come within reach before touching)
    s_free = stroke if touch is None else touch
    for s in np.linspace(0.0, s_free, max(2, steps)):
        record(np.minimum(s * shape, chain.upper), float(s))
    q = np.minimum(s_free * shape, chain.upper)
    strokes, states, gaps = [s_free], [q], [record(q, s_free)]
    ok = True
    if touch is not None and stroke > touch:
        for s in np.linspace(touch, stroke, steps + 1)[1:]:
            s = float(s)
            q, conv = _equilibrium(chain, q + (s - strokes[-1]) * shape, s, c, radius, sphere)
            ok = ok and conv
            strokes.append(s)
            states.append(q)
            gaps.append(record(q, s))
        # the contact rolls along the finger as it winds and passes each cup in a short part of the winding: each cup's
        # smallest gap, bracketed by the steps, by golden-section search (each state solved from the step before), one
        # search per cup set (its two cups' gaps alike: the smaller of two cups' V-shaped gaps has two minima)
        G = np.array(gaps)
        groups: dict[tuple[int, float], list[int]] = {}
        for j in range(m):
            i = int(np.argmin(G[:, j]))
            groups.setdefault((i, round(float(G[i, j]), 12)), []).append(j)
        for (i, _), cols in sorted(groups.items()):
            if not 0 < i < len(strokes) - 1:
                continue

            def g_at(s: float, i=i, cols=cols) -> float:
                j = i - 1 if s <= strokes[i] else i  # the predictor: the states of the steps, interpolated
                a = (s - strokes[j]) / (strokes[j + 1] - strokes[j])
                qs, _ = _equilibrium(chain, (1.0 - a) * states[j] + a * states[j + 1], s, c, radius, sphere)
                return float(np.min(record(qs, s)[cols]))

            a, b = strokes[i - 1], strokes[i + 1]
            r = (math.sqrt(5.0) - 1.0) / 2.0
            x1, x2 = b - r * (b - a), a + r * (b - a)
            f1, f2 = g_at(x1), g_at(x2)
            for _ in range(GOLDEN_STEPS):
                if f1 < f2:
                    b, x2, f2 = x2, x1, f1
                    x1 = b - r * (b - a)
                    f1 = g_at(x1)
                else:
                    a, x1, f1 = x1, x2, f2
                    x2 = a + r * (b - a)
                    f2 = g_at(x2)
    if stick:  # the sealed lips stuck where they sealed hold the finger on the rest of the closing
        from graspopt.mechanics.stu.formation_stick import stuck_closing

        rim_k = 0.5 * kn * float(spec.cup_radius) ** 2 if ring else 0.0
        q = stuck_closing(chain, c, radius, sphere, lip_reach, stroke, shape, cup_gap, sealed_at, sealed_q, kn, rim_k)
    elif refine_seals:
        from graspopt.mechanics.stu.formation_stick import refine_seals as _refine

        _refine(chain, c, radius, sphere, lip_reach, shape, touch, strokes, states, sealed_at, sealed_q, steps)
    gb = _gaps(chain, q, c, radius, sphere, False)[0]
    gc = _gaps(chain, q, c, radius, sphere, True)[0]
    return Formation(
        first_touch_stroke=touch,
        stroke=float(stroke),
        q=q,
        cup_names=chain.cup_names,
        cup_gap=cup_gap,
        cup_gap_final=gc,
        cup_sealed_at=sealed_at,
        body_clearance=float(min(gb.min(), gc.min())),
        lip_reach=float(lip_reach),
        strokes=np.array(strokes),
        converged=ok,
        cup_sealed_q=sealed_q,
    )


#: the closing is followed on a chain of at most this many segments per finger (the same board; the shipped hands
#: have 50; the planned vacuum is converged to 0.3 % from 25 to 200 segments)
FORMATION_SEGMENTS_MAX = 50
#: golden-section steps on each cup's smallest gap between two winding steps (the bracket shrinks by 0.618 per step:
#: to 0.8 % of two steps; the melon's cups within 1 µm of a 200-step continuation's smallest gaps)
GOLDEN_STEPS = 10


def body_clearance(spec: Any, model: Any, q: np.ndarray, center: np.ndarray, radius: float, *, sphere: bool) -> float:
    """The skin's smallest clearance [m] from the object (negative: inside it) for the configuration ``q`` (nq,) of
    both fingers in ``model``'s joint order and the object centre ``center`` (3,) in the hand base frame.

    The skin's centre line (``x = 0``) and the cup lips (on the skin surface at ``x = ±cup_offset``) are sampled as
    in :func:`formation`; the left finger is the right one mirrored (``y -> -y``)."""
    chain = finger_chain(spec)
    geom = spec if isinstance(spec, STUGeometry) else STUGeometry.from_spec(spec)
    out = math.inf
    for side, sign in (("right", 1.0), ("left", -1.0)):
        qs = np.array([q[model.joint_index(f"{side}_j{j}")] for j in range(geom.segments)])
        c = np.array([sign * float(center[1]), float(center[2])])
        # (a sphere's offset out of the finger plane, center[0], shifts the surface at every x alike to first order)
        gb = _gaps(chain, qs, c, radius, sphere, False)[0]
        gc = _gaps(chain, qs, c, radius, sphere, True)[0]
        out = min(out, float(gb.min()), float(gc.min()))
    return out
