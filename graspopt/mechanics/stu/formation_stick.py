"""The STU closing with the sealed lips stuck on the object (:mod:`graspopt.mechanics.stu.formation`, ``lip_shear``).

In :func:`graspopt.mechanics.stu.formation.formation` the skin and the cups slide freely on the object while the
spool winds. A sealed cup does not: the vacuum presses its rim and the silicone's friction holds its contact point
where it sealed, so from then on its lip is a spring between the cup and that point (``k_n`` normal, ``k_t = k_n / 3``
tangential, the hold statics' lip), and it holds the finger back as the spool winds on. :func:`stuck_closing`
follows that closing: the same energy as the frictionless one (the board's springs, the skin's and limits'
penalties) plus each sealed lip's springs, in steps of the spool's stroke from the open hand. The wire cannot push:
where the lips pull the finger closed beyond the spool, it goes slack
(:func:`~graspopt.mechanics.stu.closing_energy.slack_equilibrium`).

A cup whose gap comes within the lip's reach is first drawn onto the object: its lip's normal spring alone pulls
the finger, in equilibrium at the same spool stroke (a lip not yet on the object holds neither shear nor its rim's
turn). It then sticks where that leaves it: its anchor the object's surface point nearest its lip (in the finger
plane: the chain is planar), its spring's axes the object's normal there and the in-plane tangent, and (ring cups)
its rim's bending spring ``k_n r²/2`` (the hold statics' and the MuJoCo scene's hinge) at rest at its cup's turn
then. A draw-in that brings more cups within the reach seals them in turn.

Named simplifications: the lips' springs in the finger plane only (the out-of-plane shear of a sphere's cups is
left to the hold statics, :mod:`graspopt.mechanics.stu.formed_state`), no slip of a stuck lip during the closing
(a lip sheared past its friction cone stays stuck), the seal stroke resolved to one step (:data:`STICK_STEPS`), the
skin frictionless.
"""

from __future__ import annotations

import numpy as np

#: halvings of each cup's seal stroke between the closing's recorded strokes (:func:`formation`): 2^-8 of a step
SEAL_BISECTIONS = 8

__all__ = ["STICK_STEPS", "refine_seals", "stuck_closing"]

#: steps of the stroke from the open hand in :func:`stuck_closing` (a seal is resolved to one of them)
STICK_STEPS = 40


def stuck_closing(
    chain, c, radius, sphere, reach, stroke, shape, cup_gap, sealed_at, sealed_q, kn, rim_k=0.0
) -> np.ndarray:
    """The closing from the open hand to ``stroke`` with each sealed lip stuck where it sealed (module docstring);
    ``cup_gap``, ``sealed_at`` and ``sealed_q`` (:class:`~graspopt.mechanics.stu.formation.Formation`'s) are
    recomputed in place (``sealed_q``: the configuration once the lip has been drawn onto the object, where it
    sticks); ``rim_k`` [N m/rad] a ring cup's rim bending stiffness in the finger plane (0: point cups, no rim).
    Returns the formed right finger's joints (N,)."""
    from graspopt.mechanics.stu.closing_energy import _gaps, slack_equilibrium

    cup_gap[:] = np.inf
    sealed_at[:] = np.nan
    sealed_q[:] = np.nan
    x2 = chain.cup_x**2 if sphere else np.zeros(chain.cup_x.size)
    r_eff = np.sqrt(np.maximum(radius**2 - x2, 0.0))  # the object's section in the plane of each cup
    idx: list[int] = []
    anchors: list[np.ndarray] = []
    stiff: list[np.ndarray] = []
    turns: list[float] = []

    def springs(drawn: list[int] | None = None, near: list[np.ndarray] | None = None) -> tuple:
        """The stuck lips' springs (``_equilibrium``'s), and the lips ``drawn`` onto the object: a normal spring
        ``k_n`` to their nearest surface points ``near`` only (a lip not yet on the object holds nothing else)."""
        i, a, k = list(idx), list(anchors), list(stiff)
        for j, pt in zip(drawn or [], near or [], strict=True):
            n = (pt - c) / np.linalg.norm(pt - c)
            i.append(j)
            a.append(pt)
            k.append(kn * np.outer(n, n))
        out = (np.array(i, dtype=int), np.array(a).reshape(-1, 2), np.array(k).reshape(-1, 2, 2))
        if rim_k > 0.0:  # the stuck rims' bending springs hold their cups' turns (a drawn lip's rim is free)
            out = out + (np.concatenate([turns, np.zeros(len(i) - len(idx))]),
                         np.concatenate([np.full(len(idx), float(rim_k)), np.zeros(len(i) - len(idx))]))  # fmt: skip
        return out

    def seal(q: np.ndarray, s: float) -> np.ndarray:
        """Seal the cups within the lip's reach at spool stroke ``s`` (module docstring): the draw-in, then the
        lips stuck where it leaves them; repeated while the draw-in brings more cups within the reach. Returns the
        configuration."""
        for _ in range(chain.cup_seg.size):
            gc = _gaps(chain, q, c, radius, sphere, True, jac=False)[0]
            np.minimum(cup_gap, gc, out=cup_gap)
            new = [int(j) for j in np.flatnonzero(np.isnan(sealed_at) & (gc <= reach))]
            if not new:
                return q
            p, _ = chain.points(q, chain.cup_seg, chain.cup_xi, jac=False)
            near = [c + r_eff[j] * (p[j] - c) / np.linalg.norm(p[j] - c) for j in new]
            q, _ = slack_equilibrium(chain, q, float(s), c, radius, sphere, springs(new, near))
            p, _ = chain.points(q, chain.cup_seg, chain.cup_xi, jac=False)
            for j in new:
                n = (p[j] - c) / np.linalg.norm(p[j] - c)
                t = np.array([-n[1], n[0]])
                idx.append(j)
                anchors.append(c + r_eff[j] * n)
                stiff.append(kn * np.outer(n, n) + kn / 3.0 * np.outer(t, t))
                turns.append(float(np.sum(q[: int(chain.cup_seg[j]) + 1])))
                sealed_at[j], sealed_q[j] = s, q
        return q

    q = seal(np.zeros(chain.n), 0.0)
    s_prev = 0.0
    for s in np.linspace(0.0, stroke, STICK_STEPS + 1)[1:]:
        q, _ = slack_equilibrium(chain, q + (float(s) - s_prev) * shape, float(s), c, radius, sphere, springs())
        s_prev = float(s)
        q = seal(q, s_prev)
    return q


def refine_seals(chain, c, radius, sphere, reach, shape, touch, strokes, states, sealed_at, sealed_q, steps) -> None:
    """Each sealed cup's seal stroke in the frictionless closing, bisected (``SEAL_BISECTIONS`` halvings of
    :mod:`graspopt.mechanics.stu.formation`) between the closing's recorded stroke before it (free closing: its grid; in contact: the step before) and the one at which it was recorded, to
    where its gap reaches the lip's reach; ``sealed_at`` and ``sealed_q`` updated in place (where the lip sticks,
    :mod:`graspopt.mechanics.stu.formed_state`)."""
    from graspopt.mechanics.stu.closing_energy import _equilibrium, _gaps

    s_free = strokes[0]

    def q_at(s: float) -> np.ndarray:
        if touch is None or s <= touch:
            return np.minimum(s * shape, chain.upper)
        i = min(max(int(np.searchsorted(strokes, s)), 1), len(strokes) - 1)
        a = (s - strokes[i - 1]) / (strokes[i] - strokes[i - 1])
        return _equilibrium(chain, (1.0 - a) * states[i - 1] + a * states[i], s, c, radius, sphere)[0]

    def gap(s: float, j: int) -> tuple[float, np.ndarray]:
        qs = q_at(s)
        return float(_gaps(chain, qs, c, radius, sphere, True, jac=False)[0][j]), qs

    for j in np.flatnonzero(np.isfinite(sealed_at) & (sealed_at > 0)):
        hi = float(sealed_at[j])
        if touch is None or hi <= s_free:
            lo = max(0.0, hi - s_free / (max(2, steps) - 1))
        else:
            lo = max(float(touch), hi - (strokes[-1] - float(touch)) / steps)
        if gap(lo, j)[0] <= reach:
            continue
        q_hi = None
        for _ in range(SEAL_BISECTIONS):
            mid = 0.5 * (lo + hi)
            g, qm = gap(mid, j)
            if g <= reach:
                hi, q_hi = mid, qm
            else:
                lo = mid
        if q_hi is not None:
            sealed_at[j], sealed_q[j] = hi, q_hi
