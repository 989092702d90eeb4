"""Load beyond the first slip: incremental elastic-frictional analysis of an STU grasp state.

The plan's certificate (:mod:`graspopt.planning.stu.socp`) ends where the first cup's friction cone binds
(sticking contacts). A grasp does not fail there: the saturated cup slides on its cone while the others
take the extra load. This module follows that redistribution at the plan's state (stroke, vacuum) for one
load direction, on the statics linearised at the hold state (:mod:`graspopt.mechanics.stu.statics`,
``maps.statics``), up to a stated slip.

Model (per cup c, components of its wrench ``w_c`` in the contact frame)::

    sticking   w_c = w_ref,c + K_c (A_c δq - U_c u)
    sliding    w_c = w_ref,c + K_c (A_c δq - U_c u - σ_c ê_c),   e_c · (scale ∘ w_c[cone]) = μ (f_n + P S)

``σ_c >= 0`` is the cup's accumulated slide along the fixed direction ``e_c`` (the unit direction of its
scaled cone wrench when it saturated: ``(f_t1, f_t2, τ_n/r, (2μ/r) τ_t1, (2μ/r) τ_t2)`` in the ring's pooled cone,
:mod:`graspopt.mechanics.stu.cone`; ``ê_c = scale ∘ e_c`` as a displacement, the associated flow: the
translations ``e_t1, e_t2``, the twist ``e_τ / r`` and the rim's tilt), so each stage is a square linear system and the
state is affine in the load between events. Events: a sticking cup reaches its cone (it starts sliding);
a wire's tension reaches 0 (it goes slack: λ = 0 from there on, the spool stays locked);
a joint resting on its lower limit (``statics.locked``: the finger cannot bend outward) would need the limit
to pull (it is released), or a free joint reaches ``q = 0`` (it is locked there); with ``body_release`` a skin
point's push reaches 0 (it leaves the system) or a released one's gap closes (it comes back), and at each of these
body and limit events every point and limit at its bound is settled together (:mod:`graspopt.planning.stu.settle`);
a cup's translational slide ``σ_c ‖(e_t1, e_t2)‖`` reaches ``slip`` (the end: this is the resistible force
at that slip); the object's centre has moved ``lost`` from the hold (the engine's
definition of a lost object, 10 mm; lateral loads on large objects end here, the fingers being compliant);
a cup's net compression ``f_n + P S`` falls below 0 (the cup lets go: the end); the stage's matrix is singular
(every cup slides: gross slip, the end). Assumptions: fixed slide directions within a stage sequence,
sliding cups do not stick again, the wire's tension limit is the motor's and not a limit here (a locked
spool holds any tension), small displacements about the hold state.

Simultaneous cones: the cups of a mirror-symmetric grasp (loads in its symmetry planes) reach their cones
in mirror pairs or fours at one load (equal to round-off, <= 3.5e-12 relative on the shipped problems;
distinct ones >= 1.4e-2 apart: cones within ``TIE_REL`` = 1e-9 of the load are tied). Taken one at a time
the first would slide alone and the rest follow a tie-break by cup index. Instead, which of the tied
friction and rim modes start sliding is decided by the rate (complementarity) conditions at that load: a
subset S slides iff, with S sliding (each along its friction wrench's direction there) and the others
sticking, every slide of S is non-decreasing and every other tied cone function non-increasing in the
load. That small LCP is solved by enumerating the subsets (:mod:`graspopt.planning.stu.ties`). A member whose slide rate is zero (to round-off) is dropped (it rests on its cone: the same
state). A subset whose slide system is singular to round-off (condition > ``COND_MAX``: a mechanism, its
slide rates set by round-off, e.g. the pen's roll about its axis with all four cups sliding) is not a
solution, whatever its rates (it is recognised before they are tested, so that whether it is reported does not
hang on round-off). One solution: it is followed. Several (the pen's F1: one finger's pair or the other's, the other
pair staying exactly on its cones): every one is followed to the end and the least force is the result
(whichever the grasp's imperfections pick, it carries that much; its ``sliding`` is the union over the
branches of that force, a symmetric set), reported in ``notes``; the pen's F1 is such a bifurcation: one
cup's stiffness off by 1e-6 lands within 2e-9 of that force, by 1e-4 on the all-four branch near the
mechanism, 0.7 % higher. None: all tied modes slide, reported in
``notes`` and logged. Other simultaneous events (a wire going slack; a joint released or locked without
``body_release``) stay one at a time: none of them ties on the shipped problems (checked at every stage of the
nine directions, with and without limit releases); only the end events of mirror twins do (1 mm of slide reached
together), which ends the analysis either way.
"""

from __future__ import annotations

import logging
import math
import weakref
from dataclasses import replace
from typing import Any

import numpy as np

from graspopt.mechanics.stu.cone import DEFAULT_RING_CONE, cone_modes
from graspopt.mechanics.stu.statics import StaticsMaps, tangent_system
from graspopt.planning.stu.crossings import cone_exit_row, cup_events, rise, rise_min
from graspopt.planning.stu.settle import SETTLE_CANDIDATES_MAX, Complementarity
from graspopt.planning.stu.slip_state import SlipPath, SlipResult, SlipStage
from graspopt.planning.stu.ties import COND_MAX, RATE_REL, mechanism_note, names, tie_sets  # noqa: F401 (the constants: documented above)

__all__ = ["SlipResult", "force_at_slip"]  # (a plan's analysis: graspopt.planning.stu.slip_plan)

log = logging.getLogger(__name__)

#: cone events of sticking cups within this fraction of the load of each other are simultaneous (resolved
#: together by their rates, module docstring): mirror twins of a symmetric grasp reach their cones at loads
#: equal to round-off (<= 3.5e-12 relative, measured at every stage of the shipped problems' nine directions),
#: distinct cones >= 1.4e-2 apart; 1e-9 sits more than two decades from either
TIE_REL = 1e-9
#: ambiguous ties nested deeper than this follow only their first (a largest) set, said in the notes
MAX_BRANCHES = 8
#: a joint released and locked again (or locked and released) at the same load, within ``TIE_REL``, this many
#: times: its limit's complementarity has no one-at-a-time solution there (the sliding stage pushes it past the
#: stop when free and pulls on the stop when locked); the analysis ends at that load (``"limit_cycle"``)
LIMIT_FLIPS_MAX = 2
#: a bound on the stages of one analysis (each stage changes one cup, wire or joint; the shipped problems need
#: at most about 2 per joint and cup): beyond it the analysis ends at the load reached (``"stage_cap"``)
STAGES_MAX = 2000


def force_at_slip(
    maps: StaticsMaps,
    stroke: float,
    vacuum: float,
    mu: float,
    cup_area: float,
    k: int,
    *,
    slip: float = 1e-3,
    lost: float = 10e-3,
    cap: float = 100.0,
    limits: bool = True,
    body_release: bool = False,
    ring_cone: str = DEFAULT_RING_CONE,
    _choices: tuple[int, ...] = (),
    _bases: dict | None = None,
    _memo: dict | None = None,
) -> SlipResult:
    """The load along direction ``k`` of ``maps`` at which some cup has slid ``slip`` [m] (module docstring).

    ``stroke`` [m], ``vacuum`` [Pa] the plan's state; ``cap`` [N] ends the search. Event-driven: one linear
    solve per stage (its state is affine in the load), and the stage's first event in closed form (the
    affine conditions' crossings, the cones' from a quadratic), so events are located exactly and none
    inside a stage is missed. ``limits=False`` keeps the joints that rest on their lower limits in the hold
    (``statics.locked``) there and the others free, as the statics SOCP's certificate does (no release or lock
    events). ``body_release``: a body point in contact (:mod:`graspopt.mechanics.stu.body`) whose push the load takes to
    0 leaves the system (and comes back where its gap closes again); else the linearised body contacts are kept. Cones reached together are resolved by their rates (module docstring); ``_choices`` (which
    solution each ambiguous tie follows), ``_bases`` (the sticking systems' inverses) and ``_memo`` (the ties'
    solutions) are the branches' own.
    """
    st = maps.statics
    nq, m, nw = st.nq, st.m, maps.nw
    nu = 6 if maps.moment_balance else 3
    # the unlocked rows: which joints rest on their lower limit changes between stages (base_solution); the
    # system and the sticking systems' inverses are shared by the load directions of the same maps
    (M0, Aq, Au, kc), inverses = _shared_system(maps)
    n0 = M0.shape[0]
    r = st.cup_radius
    PS = vacuum * cup_area
    # slide modes: (components of w, their scale in the cone, the cone's coefficient on f_n + P S)
    # (the ring's pooled cone holds the rim's bending too; "separate": a rim mode apart, graspopt.mechanics.stu.cone)
    modes = {k: (list(c), sc, coef) for k, (c, sc, coef) in cone_modes(nw, r, mu, ring_cone).items()}
    # the cone events' order (mode, then cup) and their spec for the compiled crossings
    cone_keys = [(c, kind) for kind in modes for c in range(m)]
    mode_spec = tuple((tuple(comps), tuple(scale.tolist()), coef_n) for comps, scale, coef_n in modes.values())
    wref = np.zeros(m * nw) if st.w_ref is None else np.asarray(st.w_ref)[:, :nw].reshape(m * nw)
    d = maps.directions[k]
    rhs0 = np.zeros(n0)
    rhs0[:nq] = -st.k * st.q - Aq.T @ wref
    rhs0[nq : nq + 3] = -maps.gravity
    rhs0[nq : nq + nu] -= Au.T @ wref
    body = st.body if st.body is not None and st.body.nb else None
    if body is not None:  # the body's contacts at the hold (graspopt.mechanics.stu.body)
        rhs0[:nq] -= body.a_T(body.w_ref)
        rhs0[nq : nq + nu] -= body.U[:, :nu].T @ body.w_ref
    rhs0[nq + nu :] = stroke - st.D.T @ st.q
    rhs1 = np.zeros(n0)
    rhs1[nq : nq + 3] = -d
    kAq, kAu = kc[:, None] * Aq, kc[:, None] * Au

    sliding: list[tuple[int, str]] = []
    dirs: dict[tuple[int, str], np.ndarray] = {}
    slide_len: dict[tuple[int, str], float] = {}
    slack: set[int] = set()  # fingers whose wire went slack (a wire cannot push)
    # joints resting on their lower limit (the finger cannot bend outward): those of the hold state; one is
    # released where the limit would have to pull it, a free one locked where it reaches q = 0
    # the finger body's points in contact (graspopt.mechanics.stu.body) that the load lifts off the object (their force
    # stays 0 until their gap closes again): both in one state with their conditions (graspopt.planning.stu.settle)
    cs = Complementarity(st, body, Aq, nu, limits)
    locked, released, joints = cs.locked, cs.released, cs.joints  # (the same objects, changed in place by cs.flip)

    # the sticking systems' inverses by slack wires and locked joints (shared with the runs of a tie's branches)
    bases: dict[tuple, tuple[np.ndarray, np.ndarray]] = {} if _bases is None else _bases
    last: list = []  # (unit rows, inverse) of the last base built: a neighbour for a rank-one update

    def base_solution() -> tuple[np.ndarray, np.ndarray]:
        """The inverse of the sticking system's matrix (slack wires: λ = 0 rows; locked joints: q_j + δq_j = 0
        rows) and its solution (n0, 2) for the two right-hand sides; one per set of slack wires and locked joints.
        A set that differs from the last one built by one row (a joint released or locked, a wire gone slack)
        updates that inverse by Sherman-Morrison instead of inverting again (the releases of a straight root
        come one joint at a time); the inverses taken directly are shared with the other load directions of
        ``maps`` (:func:`_shared_system`: the same matrices, so the same numbers)."""
        key = (tuple(sorted(slack)), tuple(joints[0].tolist()), tuple(sorted(released)))
        if key not in bases:
            unit = {nq + nu + f for f in key[0]} | set(key[1])  # the rows that are e_r
            b = np.stack([rhs0, rhs1], axis=1)
            if key[2]:  # body points off the object: their rows' stiffness and hold force leave the system
                off = body.subset(key[2])
                b[:nq, 0] += off.a.T @ off.w_ref
                b[nq : nq + nu, 0] += off.U[:, :nu].T @ off.w_ref
            b[[nq + nu + f for f in key[0]]] = 0.0  # both columns
            j = np.asarray(key[1], dtype=int)
            if j.size:
                b[j, 0], b[j, 1] = -st.q[j], 0.0
            Minv = None
            if last and last[2] == key[2]:  # (the same body points in contact: the matrices differ in unit rows)
                unit_prev, inv_prev, _ = last
                rows = unit ^ unit_prev
                if len(rows) == 1:  # M = M_prev + e_r vᵀ: row r turns from M0's row into e_r or back
                    (r,) = rows
                    v = -M0[r]
                    if key[2]:  # the row without the released body points' terms (the matrix's own row, not M0's)
                        v += body.subset(key[2]).matrix(n0, nq, nu)[r]
                    v[r] += 1.0
                    if r not in unit:
                        v = -v
                    vA = v @ inv_prev
                    den = 1.0 + vA[r]
                    if abs(den) > 1e-8:
                        Minv = np.outer(inv_prev[:, r], vA)
                        Minv /= den
                        np.subtract(inv_prev, Minv, out=Minv)  # inv_prev - outer / den, in one buffer
            if Minv is None and key in inverses:  # inverted along another load direction: the same matrix
                Minv = inverses[key]
            if Minv is None:
                M = M0.copy()
                if key[2]:
                    M -= body.subset(key[2]).matrix(n0, nq, nu)
                idx = sorted(unit)
                M[idx, :] = 0.0
                M[idx, idx] = 1.0
                Minv = inverses[key] = np.linalg.inv(M)
            last[:] = [unit, Minv, key[2]]
            bases[key] = (Minv, Minv @ b)
        return bases[key]

    slides: dict[str, Any] = {}  # the sliding modes' blocks of the last stage (rebuilt when one is added)
    trial: list = []  # the blocks of a tie's trials with every tied mode sliding (resolve_tie)

    def stage_solution() -> tuple[np.ndarray, np.ndarray]:
        """(n, 2): the state at load t is X[:, 0] + t X[:, 1] (the stage's system is affine in the load; its
        matrix depends only on which cups slide and which wires are slack, so one solve serves the stage);
        and the cup wrenches (2, m nw) the same way: w = W[0] + t W[1]. The sliding modes' rows and columns
        are eliminated against the sticking system's inverse (:func:`base_solution`), so a stage costs a
        system of its sliding modes only.

        Each sliding mode j adds its slide σ_j (column ``E[:, j]``: the displacement along the slide, twist
        e_τ / r) and its cone row ``C[j] · w = a P S`` (``C[j]``: ``e`` on the scaled friction components,
        ``-a`` on f_n)."""
        nS = len(sliding)
        slide_blocks()
        kE = slides["kE"]
        Minv, Z = base_solution()
        if nS == 0:
            X = Z
        else:  # block elimination: [M0 B; C D] [x; σ] = [b; b_S], with M0's inverse shared by every stage
            Cf = slides["Cf"]
            kept = slides.get("Y")  # (inverse, Y, Schur matrix) of the tie's trials, where they were this stage's
            if kept is not None and kept[0] is Minv:
                Y, DS = kept[1], kept[2]
            else:
                Y = Minv @ slide_columns()
                DS = slides["D"] - Cf @ Y
            sig = np.linalg.solve(DS, slides["bS"] - Cf @ Z)  # the Schur complement's system
            X = np.vstack([Z - Y @ sig, sig])
        W = (kAq @ X[:nq] - kAu @ X[nq : nq + nu] - kE @ X[n0:]).T
        W[0] += wref
        return X, W

    def slide_columns() -> np.ndarray:
        """The slides' columns B (n0, nS) of the stage's system (locked joints' rows free of them)."""
        Bm = np.zeros((n0, slides["n"]))
        Bm[:nq] = slides["Bq"]
        Bm[:nq][locked] = 0.0  # a locked joint's row is q_j + δq_j = 0, free of the slides
        Bm[nq : nq + nu] = slides["Bu"]
        return Bm

    def slide_blocks() -> None:
        """The sliding modes' blocks of the stage (:func:`stage_solution`), in ``slides``."""
        nS = len(sliding)
        if slides.get("n") != nS:  # the slides' blocks change only where a cup starts sliding (they only grow)
            slides.pop("Y", None)
            E = np.zeros((m * nw, nS))
            Cm = np.zeros((nS, m * nw))
            for j, key in enumerate(sliding):
                c, kind = key
                comps, scale, coef_n = modes[kind]
                sel = [c * nw + comp for comp in comps]
                E[sel, j] = Cm[j, sel] = dirs[key] * scale
                Cm[j, c * nw + 2] = -coef_n
            kE = kc[:, None] * E
            Cf = np.zeros((nS, n0))
            Cf[:, :nq] = Cm @ kAq
            Cf[:, nq : nq + nu] = -(Cm @ kAu)
            bS = np.zeros((nS, 2))
            bS[:, 0] = np.array([modes[kind][2] for _, kind in sliding]) * PS - Cm @ wref
            skip = bytes(key in sliding for key in cone_keys)  # the sliding modes' cones are no events
            slides.update(n=nS, kE=kE, Bq=-(Aq.T @ kE), Bu=-(Au.T @ kE), Cf=Cf, D=-(Cm @ kE), bS=bS, skip=skip)

    def next_event(t0: float, X: np.ndarray, W: np.ndarray) -> tuple[float, str, Any, list]:
        """The first event at a load >= ``t0`` of the stage ``(X, W)`` (module docstring), in closed form:
        every quantity is affine in the load, each cone's condition convex in it. Returns ``(load, event,
        key, cones)``; ties go in the order lost, slack, let_go, slip, cone (``cones``: every sticking mode's
        cone load, by ``cone_keys``, inf for the sliding ones: read for simultaneous ones). The per-cup
        crossings are one compiled call (:mod:`graspopt.planning.stu.crossings`)."""
        # candidates (load, priority, event, key), each kind's first least; the least (load, priority) wins,
        # the first of equals: priority 1 slack, release, lock; 2 let_go; 3 slip; 4 the sticking cups' cones
        # the object is lost: its centre has moved `lost` from the hold
        xu = X[nq : nq + 3]
        t_lost = cone_exit_row((xu[:, 0] - u_hold3).tolist(), xu[:, 1].tolist(), lost, 0.0, t0)
        found: list[tuple[float, int, str, Any]] = [(t_lost, 0, "lost", None)]
        # a wire goes slack: its tension falls below 0
        for f in range(2):
            if f not in slack:
                found.append((rise(-X[nq + nu + f, 0], -X[nq + nu + f, 1], 1e-9, t0), 1, "cone", (f, "slack")))
        # a joint leaves its lower limit (the limit would have to pull: its reaction, the finger row's
        # residual K (q + δq) - D λ + A_qᵀ w, falls below 0) or a free joint reaches it (q + δq < 0)
        if limits:
            lk, fr = joints[0], joints[1]
            qt = st.q + X[:nq, 0]  # the joints at t = 0 of the stage's affine state
            R0, R1 = cs.reactions(X, W)  # every joint's finger-row residual, read at the locked ones
            for idx, (t_j, i), kind in (
                (lk, rise_min(R0, R1, 1e-9, t0, True, lk), "release"),
                (fr, rise_min(qt, X[:nq, 1], 1e-12, t0, True, fr), "lock"),
            ):
                if i >= 0:
                    found.append((t_j, 1, "cone", (int(idx[i]), kind)))
        # a cup lets go (its net compression f_n + P S falls below 0); a sticking cup reaches its cone:
        # ||scaled components|| > coef (f_n + P S) + 1e-12
        if body is not None and body_release:  # a body point leaves the object (its push falls to 0), or comes back
            off = cs.off()
            WB = cs.body_forces(X)  # the force of a point in contact; k times the linear gap of one off the object
            W0, W1 = np.ascontiguousarray(WB[:, 0]), np.ascontiguousarray(WB[:, 1])
            nrm = cs.normal  # (the events of the normal rows: a point's tangential rows go with its normal one)
            for idx, neg, kind in ((np.flatnonzero(~off & nrm), False, "body_off"),
                                   (np.flatnonzero(off & nrm), True, "body_on")):  # fmt: skip
                t_b, i_b = rise_min(W0, W1, 1e-9, t0, neg, idx)
                if i_b >= 0:
                    found.append((t_b, 1, "cone", (int(idx[i_b]), kind)))
        t_let, c_let, t_cone, i_cone, cones = cup_events(W, PS, nw, t0, mode_spec, slides["skip"])
        if c_let >= 0:
            found.append((t_let, 2, "let_go", (c_let, "normal")))
        # a sliding cup has slid `slip`
        xs = X[n0:].tolist()
        for j, key in enumerate(sliding):
            if key[1] == "friction":
                e = slide_len[key]
                found.append((rise(xs[j][0] * e, xs[j][1] * e, slip, t0), 3, "slip", key))
        if i_cone >= 0:
            found.append((t_cone, 4, "cone", cone_keys[i_cone]))
        t, _, ev, key = min(found, key=lambda f: (f[0], f[1]))
        return t, ev, key, cones

    def resolve_tie(t: float, tied: list, wt: np.ndarray) -> tuple[list[tuple], str]:
        """The ways the cones ``tied``, reached at the same load ``t`` (``wt`` (m, nw) the wrenches there), can
        start sliding: the subsets S whose stage has every slide of S non-decreasing and every other tied cone's
        function non-increasing in the load (the rate complementarity problem at ``t``, a small LCP, solved by
        enumerating the subsets, largest first). A subset whose stage is singular to round-off (a mechanism:
        the statics leave its slide rates undetermined) is not a solution; a member whose slide rate is zero
        (to round-off) is dropped (it stays on its cone without sliding: the same state). Returns the distinct
        solutions and a note describing the ones discarded (empty if none)."""
        base, nb = list(sliding), len(sliding)
        sliding[:] = base + list(tied)  # the blocks of every tied mode sliding: each subset's are a part of them
        slides.clear()
        slide_blocks()
        Minv, Z = base_solution()
        Y = Minv @ slide_columns()
        Cf, kE = slides["Cf"], slides["kE"]
        DS, CZ = slides["D"] - Cf @ Y, slides["bS"][:, 1] - Cf @ Z[:, 1]  # the rates' system (load column)
        # the stage's own blocks if every tied mode slides (in this order): kept for stage_solution
        trial[:] = [tuple(sliding), dict(slides), (Minv, Y, DS)]
        # each tied cone's wrench rows (its scaled components, then f_n): their rate is h0 - H[:, idx] σ̇
        per = []
        for c, kind in tied:
            comps, scale, coef_n = modes[kind]
            rr = [c * nw + comp for comp in comps] + [c * nw + 2]
            per.append((rr, np.append(scale, 1.0), wt[c, comps] * scale, coef_n))
        R = [i for rr, *_ in per for i in rr]
        h0 = kAq[R] @ Z[:nq, 1] - kAu[R] @ Z[nq : nq + nu, 1]
        H = kAq[R] @ Y[:nq] - kAu[R] @ Y[nq : nq + nu] + kE[R]
        good, mech = tie_sets(tied, nb, DS, CZ, h0, H, per)
        sliding[:] = base
        slides.clear()
        return good, mechanism_note(t, tied, mech)

    notes: list[str] = []
    # joint (or ("body", point)) -> (load of its last flip, flips at that load)
    flips: dict[Any, tuple[float, int]] = {}
    branch = 0  # the ambiguous ties met (their choices: _choices)
    first, stages, t = math.nan, 0, 0.0
    try:
        X, W = stage_solution()
    except np.linalg.LinAlgError:  # pragma: no cover - a singular sticking system: broken geometry
        return SlipResult(0.0, "gross_slip", 0.0, (), 0)
    u_hold3 = X[nq : nq + 3, 0].copy()
    pieces = [SlipStage.from_stage(0.0, X, W, nq, nu, m, nw, cs)]  # the sticking path (slip_state), to the first slip

    def path(t_end: float) -> SlipPath:
        return SlipPath(tuple(pieces), float(t_end if not math.isfinite(first) else min(first, t_end)))

    body_max = [-math.inf]  # the largest force of a body point in contact up to the first slip (> 0: it pulls)
    while True:
        t_ev, ev, key, cones = next_event(t, X, W)
        if body is not None and not math.isfinite(first):  # the stage's body forces, affine in the load: its ends
            on = ~cs.off() & cs.normal
            if np.any(on):
                WB = cs.body_forces(X)[on]
                te = min(t_ev, cap)
                body_max[0] = max(body_max[0], float(np.max(WB[:, 0] + t * WB[:, 1])),
                                  float(np.max(WB[:, 0] + te * WB[:, 1])))  # fmt: skip
        if stages == 0 and t_ev <= 0.0:  # the hold state itself is outside a cone: no load is resisted
            return SlipResult(0.0, ev, 0.0, (), 0)
        if t_ev >= cap:
            return SlipResult(
                cap,
                "cap",
                first if math.isfinite(first) else cap,
                _cups(sliding),
                stages,
                tuple(notes),
                body_force_max=body_max[0],
                path=path(min(t_ev, cap)),
            )
        if ev != "cone":
            return SlipResult(
                t_ev,
                ev,
                first if math.isfinite(first) else t_ev,
                _cups(sliding),
                stages,
                tuple(notes),
                body_force_max=body_max[0],
                path=path(min(t_ev, cap)),
            )
        if not math.isfinite(first) and key[1] in modes:
            first = t_ev
        t = t_ev
        stages += 1
        if stages > STAGES_MAX:
            notes.append(f"more than {STAGES_MAX} stages by {t:.6g} N")
            log.warning("slip analysis: %s: the analysis ends there", notes[-1])
            return SlipResult(t, "stage_cap", first if math.isfinite(first) else t, _cups(sliding), stages,
                              tuple(notes), body_force_max=body_max[0], path=path(t))  # fmt: skip
        log.debug("slip analysis: stage %d at %.12g N: %s", stages, t, key)
        if key[1] in ("body_off", "body_on", "release", "lock") and body is not None and body_release:
            # the body points' and the joint limits' complementarity at this load, solved together (module docstring:
            # one at a time a skin point and its joint's limit chatter)
            t_prev, n_prev = flips.get("settle", (-math.inf, 0))
            n_flip = n_prev + 1 if t - t_prev <= TIE_REL * max(t, 1e-6) else 1
            flips["settle"] = (t, n_flip)
            done = cs.settle(t, key, X, W, stage_solution, TIE_REL) if n_flip <= LIMIT_FLIPS_MAX else None
            if done is None:  # no set of flips is consistent past this load (or it is met again): the analysis ends
                why = (f"has no solution among {SETTLE_CANDIDATES_MAX} candidates" if n_flip <= LIMIT_FLIPS_MAX
                       else f"recurs {n_flip} times at this load")  # fmt: skip
                notes.append(f"at {t:.6g} N the body points' and joint limits' complementarity {why}")
                log.warning("slip analysis: %s: the analysis ends there", notes[-1])
                return SlipResult(t, "limit_cycle", first if math.isfinite(first) else t, _cups(sliding), stages,
                                  tuple(notes), body_force_max=body_max[0], path=path(t))  # fmt: skip
            X, W = done
            if not math.isfinite(first):
                pieces.append(SlipStage.from_stage(t, X, W, nq, nu, m, nw, cs))
            continue
        if key[1] == "slack":
            slack.add(key[0])
        elif key[1] in ("body_off", "body_on"):
            t_prev, n_prev = flips.get(("body", key[0]), (-math.inf, 0))
            n_flip = n_prev + 1 if t - t_prev <= TIE_REL * max(t, 1e-6) else 1
            flips[("body", key[0])] = (t, n_flip)
            if n_flip > LIMIT_FLIPS_MAX:  # off and on again at this load: no one-at-a-time answer
                notes.append(f"at {t:.6g} N body point {key[0]} chatters (off the object and on again)")
                log.warning("slip analysis: %s: the analysis ends there", notes[-1])
                return SlipResult(t, "limit_cycle", first if math.isfinite(first) else t, _cups(sliding), stages,
                                  tuple(notes), body_force_max=body_max[0], path=path(t))  # fmt: skip
            cs.flip(key)  # (the point's rows: its normal and tangential ones)
        elif key[1] in ("release", "lock"):
            t_prev, n_prev = flips.get(key[0], (-math.inf, 0))
            n_flip = n_prev + 1 if t - t_prev <= TIE_REL * max(t, 1e-6) else 1
            flips[key[0]] = (t, n_flip)
            if n_flip > LIMIT_FLIPS_MAX:  # released and locked again at this load: no one-at-a-time answer
                notes.append(f"at {t:.6g} N joint {key[0]}'s lower limit chatters (released and locked again)")
                log.warning("slip analysis: %s: the analysis ends there", notes[-1])
                return SlipResult(t, "limit_cycle", first if math.isfinite(first) else t, _cups(sliding), stages,
                                  tuple(notes), body_force_max=body_max[0], path=path(t))  # fmt: skip
            locked[key[0]] = key[1] == "lock"
            joints[:] = [np.flatnonzero(locked), np.flatnonzero(~locked)]
        else:
            wt = (W[0] + t * W[1]).reshape(m, nw)
            tied = [cone_keys[i] for i, tc in enumerate(cones) if tc <= t + TIE_REL * max(t, 1e-6)]
            for kk in tied if len(tied) > 1 else [key]:  # the tied cones' slide directions at this load
                comps, scale, _ = modes[kk[1]]
                f = wt[kk[0], comps] * scale
                dirs[kk] = f / max(float(np.linalg.norm(f)), 1e-15)
                slide_len[kk] = float(np.linalg.norm(dirs[kk][:2]))  # translation per unit slide
            if len(tied) == 1:
                sliding.append(key)
            else:  # simultaneous cones: which of them slide is decided by the rates at this load
                memo = {} if _memo is None else _memo  # the branches meet this tie again: resolved once
                mkey = (_choices[:branch], stages)
                if mkey not in memo:
                    memo[mkey] = resolve_tie(t, tied, wt)
                alts, note = memo[mkey]
                if note:
                    notes.append(note)
                if not alts:  # no consistent set: all of them slide (symmetric; reported)
                    notes.append(f"at {t:.6g} N the tied cones {names(tied)} have no consistent sliding set: all slide")
                    log.warning("slip analysis: %s", notes[-1])
                    alts = [tuple(tied)]
                if len(alts) > 1:  # several consistent sets: each is followed, the least force is the result
                    if branch < len(_choices):
                        alts = [alts[_choices[branch]]]
                    else:
                        return _least(
                            [
                                force_at_slip(
                                    maps,
                                    stroke,
                                    vacuum,
                                    mu,
                                    cup_area,
                                    k,
                                    slip=slip,
                                    lost=lost,
                                    cap=cap,
                                    limits=limits,
                                    body_release=body_release,
                                    ring_cone=ring_cone,
                                    _choices=_choices[:branch] + (j,),
                                    _bases=bases,
                                    _memo=memo,
                                )
                                for j in range(len(alts) if len(_choices) < MAX_BRANCHES else 1)
                            ],
                            f"at {t:.6g} N the tied cones {names(tied)} have {len(alts)} consistent sliding sets "
                            f"({', '.join(names(S) for S in alts)})"
                            + ("" if len(_choices) < MAX_BRANCHES else " (branch depth cap: the first only)"),
                        )
                    branch += 1
                for kk in tied:
                    if kk not in alts[0]:
                        del dirs[kk], slide_len[kk]
                sliding.extend(alts[0])
                slides.clear()  # the trials' blocks, unless every tied mode slides (in their order): then they are
                if trial and trial[0] == tuple(sliding):  # this stage's (the same arrays, the same numbers)
                    slides.update(trial[1], Y=trial[2])
                trial.clear()
        try:
            X, W = stage_solution()
        except np.linalg.LinAlgError:  # the stage's matrix is singular (every cup slides): gross slip
            return SlipResult(t, "gross_slip", first, _cups(sliding), stages, tuple(notes), body_force_max=body_max[0],
                              path=path(t))  # fmt: skip
        if not math.isfinite(first):
            pieces.append(SlipStage.from_stage(t, X, W, nq, nu, m, nw, cs))


#: the last maps' tangent system and sticking systems' inverses (by slack wires and locked joints): the planner
#: calls force_at_slip per load direction on the same maps, and neither depends on the direction. One tuple
#: (weak reference to the maps, the tangent_system function, its output, the inverses), replaced whole
_SHARED: list[tuple] = []


def _shared_system(maps: StaticsMaps) -> tuple[tuple[np.ndarray, ...], dict]:
    """``tangent_system`` of ``maps``' statics without locked rows, and the inverses built on it so far (a dict
    the caller fills), kept for the last ``maps`` (by identity) and ``tangent_system`` function."""
    entry = _SHARED[0] if _SHARED else None
    if entry is not None and entry[0]() is maps and entry[1] is tangent_system:
        return entry[2], entry[3]
    st = maps.statics
    system = tangent_system(replace(st, locked=None), moment_balance=maps.moment_balance, ring=maps.nw == 6)
    entry = (weakref.ref(maps), tangent_system, system, {})
    _SHARED[:] = [entry]
    return entry[2], entry[3]


def _least(results: list[SlipResult], note: str) -> SlipResult:
    """The branch with the least force (module docstring); ``sliding``: every cup sliding at the end of a branch
    within ``TIE_REL`` of that force (mirror-image branches: their union, a symmetric set)."""
    best = min(results, key=lambda r: r.force)
    near = [r for r in results if r.force <= best.force * (1 + TIE_REL) + 1e-12]
    forces = ", ".join(f"{r.force:.6g}" for r in results)
    note = f"{note}: followed each, slip forces {forces} N; the least is the result"
    log.info("slip analysis: %s", note)
    sliding = tuple(sorted({c for r in near for c in r.sliding}))
    notes = tuple(dict.fromkeys([n for r in results for n in r.notes] + [note]))
    return replace(best, sliding=sliding, notes=notes, stages=max(r.stages for r in results))


def _cups(sliding: list[tuple[int, str]]) -> tuple[int, ...]:
    return tuple(sorted({c for c, kind in sliding if kind == "friction"}))
