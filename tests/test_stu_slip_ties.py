"""Simultaneous cone events in the slip analysis (graspopt.planning.stu.slip): mirror twins of a symmetric
grasp reach their friction cones at the same load; which of them slide is decided by the rates there, not by
the cups' order.

Independent numbers: a second integrator written here (:func:`_stepped`) that knows no events: it steps the
load in small increments and at each step finds the consistent stick/slide set by a return mapping (the worst
violation corrected first, a newly sliding cup that would slide backwards returned to sticking), on the full
linear system assembled here from ``tangent_system`` (no block elimination, no closed-form crossings). And
perturbations: one cup's contact stiffness scaled by 1 +/- 1e-6 breaks the symmetry (no ties); both must
approach the tied result.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.kinematics.model import stu_model
from graspopt.mechanics.stu.formed_state import plan_reach, reference_statics
from graspopt.mechanics.stu.hold import RELINEARISE_HOLD_TOL, nonlinear_hold
from graspopt.mechanics.stu.statics import statics_maps, tangent_system
from graspopt.planning.stu import slip as stu_slip
from graspopt.planning.stu.slip import force_at_slip
from tests._stu import lips_at_rest

ROOT = Path(__file__).resolve().parents[1]


def _inputs(name: str):
    """The arguments of force_at_slip per direction of the shipped problem ``name``'s plan (rebuilt here as
    the planner does: the nonlinear hold at the plan's stroke, the maps linearised there), on the linear slip
    analysis' model: the lips at rest, the skin frictionless."""
    prob = lips_at_rest(graspopt.load_problem(ROOT / "problems" / f"stu_{name}.toml"))
    plan = graspopt.plan(prob)
    g, obj, task = prob.gripper, prob.object, prob.task
    model = stu_model(g)
    _, ref = reference_statics(g, obj.radius, obj.kind, plan.values["mode"], model, reach=plan_reach(plan))
    wrap, st = ref.wrap, ref.st  # the planner's formed reference
    gravity = np.array([0.0, 0.0, obj.mass * 9.80665 if task.gravity else 0.0])
    ring, mb = task.cup_model == "ring", task.moment_balance
    dirs = np.array([d["direction"] for d in plan.details["directions"]], dtype=float)
    stroke = plan.si["tendon_stroke"]
    hold = nonlinear_hold(
        model, st, wrap.center, stroke, gravity, moment_balance=mb, ring=ring, tol=RELINEARISE_HOLD_TOL
    )
    maps = statics_maps(hold.statics, dirs, gravity, moment_balance=mb, ring=ring)
    args = (maps, stroke, plan.si["vacuum_pa"], obj.friction, plan.details["cup_area_m2"])
    return {d["name"]: (args, k, d) for k, d in enumerate(plan.details["directions"])}


@pytest.fixture(scope="module")
def pen():
    return _inputs("fountain_pen")


@pytest.fixture(scope="module")
def soccer():
    return _inputs("soccer_ball")


@pytest.fixture(scope="module")
def melon():
    return _inputs("melon")


def _perturbed(cup: int, eps: float):
    """``tangent_system`` with cup ``cup``'s contact stiffness scaled by ``1 + eps`` (its maps and the stiffness
    matrix's contact terms alike; both callers ask for the system without locked rows)."""

    def ts(st, *, moment_balance=True, ring=False):
        M, Aq, Au, kc = tangent_system(st, moment_balance=moment_balance, ring=ring)
        assert st.locked is None
        nq, nu, nw = st.nq, Au.shape[1], 6 if ring else 3
        dk = np.zeros_like(kc)
        dk[cup * nw : (cup + 1) * nw] = eps * kc[cup * nw : (cup + 1) * nw]
        M = M.copy()
        M[:nq, :nq] += Aq.T @ (dk[:, None] * Aq)
        M[:nq, nq : nq + nu] -= Aq.T @ (dk[:, None] * Au)
        M[nq : nq + nu, :nq] += Au.T @ (dk[:, None] * Aq)
        M[nq : nq + nu, nq : nq + nu] -= Au.T @ (dk[:, None] * Au)
        return M, Aq, Au, kc + dk

    return ts


def _stepped(maps, stroke, vacuum, mu, cup_area, k, *, h, slip=1e-3, lost=10e-3, t_max=100.0, tangent=tangent_system,  # noqa: C901
             ring_cone="pooled"):  # fmt: skip
    """The load along direction ``k`` at which a cup has slid ``slip`` [m] (or the object moved ``lost``), by load
    steps of ``h`` [N] and a return mapping on the sliding set at each step (module docstring). The same model as
    force_at_slip: a cup starts sliding along its friction wrench's direction at the step it first leaves its
    cone (by more than 1e-9 of its bound), and sticks no more; slack wires stay slack; joints on their lower limit are released where the limit
    would pull and free ones locked where they reach it. Returns ``(force, reason, sliding cups)``."""
    st = maps.statics
    nq, m, nw = st.nq, st.m, maps.nw
    nu = 6 if maps.moment_balance else 3
    M0, Aq, Au, kc = tangent(replace(st, locked=None), moment_balance=maps.moment_balance, ring=nw == 6)
    r, PS = st.cup_radius, vacuum * cup_area
    if nw == 3:
        modes = {"friction": ([0, 1], np.ones(2), mu)}
    elif (
        ring_cone == "pooled"
    ):  # MuJoCo's elliptic cone, friction (mu, mu r, r/2): |(f_t/mu, tau_n/(mu r), tau_t/(r/2))|
        modes = {"friction": ([0, 1, 5, 3, 4], np.array([1.0, 1.0, 1.0 / r, 2 * mu / r, 2 * mu / r]), mu)}
    else:  # friction with torsion, and the rim's bending apart
        modes = {"friction": ([0, 1, 5], np.array([1.0, 1.0, 1.0 / r]), mu), "rim": ([3, 4], np.ones(2), 0.5 * r)}
    wref = np.zeros(m * nw) if st.w_ref is None else np.asarray(st.w_ref)[:, :nw].reshape(m * nw)
    n0 = nq + nu + 2
    G0 = np.zeros((m * nw, n0))  # w = wref + G x, x = (δq, u, λ, σ)
    G0[:, :nq] = kc[:, None] * Aq
    G0[:, nq : nq + nu] = -kc[:, None] * Au
    d = maps.directions[k]
    body = st.body if st.body is not None and st.body.nb else None
    if body is not None:  # w_b = w_b,ref + Gb0 x
        Gb0 = np.zeros((body.nb, n0))
        Gb0[:, :nq] = body.k[:, None] * body.a
        Gb0[:, nq : nq + nu] = -body.k[:, None] * body.U[:, :nu]
    locked = np.zeros(nq, bool) if st.locked is None else np.asarray(st.locked, bool).copy()
    slack: set[int] = set()
    sliding: dict[tuple[int, str], np.ndarray] = {}  # mode -> its slide's unit direction (scaled components)

    def solve(t):
        keys = list(sliding)
        n = n0 + len(keys)
        G = np.zeros((m * nw, n))
        G[:, :n0] = G0
        for j, (c, kind) in enumerate(keys):
            comps, scale, _ = modes[kind]
            G[[c * nw + i for i in comps], n0 + j] = -kc[[c * nw + i for i in comps]] * sliding[(c, kind)] * scale
        A, b = np.zeros((n, n)), np.zeros(n)
        # finger rows: k (q + δq) + A_qᵀ w - D λ = 0
        A[:nq] = Aq.T @ G
        A[np.arange(nq), np.arange(nq)] += st.k
        A[:nq, nq + nu : n0] -= st.D
        b[:nq] = -st.k * st.q - Aq.T @ wref
        # object rows: A_uᵀ w + gravity + t d = 0 (forces; moments if moment balance)
        A[nq : nq + nu] = Au.T @ G
        b[nq : nq + nu] = -Au.T @ wref
        b[nq : nq + 3] -= maps.gravity + t * d
        if body is not None:  # the finger body's contacts (one-component springs of the cups' form)
            Gb = np.zeros((body.nb, n))
            Gb[:, :n0] = Gb0
            A[:nq] += body.a.T @ Gb
            b[:nq] -= body.a.T @ body.w_ref
            A[nq : nq + nu] += body.U[:, :nu].T @ Gb
            b[nq : nq + nu] -= body.U[:, :nu].T @ body.w_ref
        # tendon rows: Dᵀ (q + δq) = stroke, or λ_f = 0 for a slack wire
        A[nq + nu : n0, :nq] = st.D.T
        b[nq + nu : n0] = stroke - st.D.T @ st.q
        for f in slack:
            A[nq + nu + f], b[nq + nu + f] = 0.0, 0.0
            A[nq + nu + f, nq + nu + f] = 1.0
        for j in np.flatnonzero(locked):  # a joint on its lower limit: q + δq = 0
            A[j], b[j] = 0.0, -st.q[j]
            A[j, j] = 1.0
        # cone rows of the sliding modes: e · (scaled components of w) - coef (f_n + P S) = 0
        for j, (c, kind) in enumerate(keys):
            comps, scale, coef = modes[kind]
            row = np.zeros(m * nw)
            row[[c * nw + i for i in comps]] = sliding[(c, kind)] * scale
            row[c * nw + 2] = -coef
            A[n0 + j], b[n0 + j] = row @ G, coef * PS - row @ wref
        x = np.linalg.solve(A, b)
        return x, (wref + G @ x).reshape(m, nw), keys

    def cone(w, c, kind):
        comps, scale, coef = modes[kind]
        a = w[c, comps] * scale
        return float(np.linalg.norm(a)) - coef * (w[c, 2] + PS), a, coef * (w[c, 2] + PS)

    def measures(x, keys):
        slid = max(
            (x[n0 + j] * np.linalg.norm(sliding[key][:2]) for j, key in enumerate(keys) if key[1] == "friction"),
            default=0.0,
        )
        return slid, float(np.linalg.norm(x[nq : nq + 3] - u_hold))

    x, w, keys = solve(0.0)
    u_hold = x[nq : nq + 3].copy()
    prev = (0.0, *measures(x, keys))
    t = 0.0
    while t < t_max:
        t += h
        new: set = set()
        for _ in range(200):  # the return mapping at this load
            try:
                x, w, keys = solve(t)
            except np.linalg.LinAlgError:
                return t, "gross_slip", sorted({c for c, kind in sliding if kind == "friction"})
            back = [(x[n0 + j], key) for j, key in enumerate(keys) if key in new and x[n0 + j] < 0]
            if back:  # a cup started this step slides backwards: it sticks
                del sliding[min(back)[1]]
                new.discard(min(back)[1])
                continue
            worst = None
            for c in range(m):
                for kind in modes:
                    if (c, kind) not in sliding:
                        g, a, bound = cone(w, c, kind)
                        rel = g / max(abs(bound), 1e-12)
                        if rel > 1e-9 and (worst is None or rel > worst[0]):
                            worst = (rel, (c, kind), a)
            if worst is not None:  # the worst cone violation returns onto its cone, sliding
                sliding[worst[1]] = worst[2] / np.linalg.norm(worst[2])
                new.add(worst[1])
                continue
            lam = x[nq + nu : n0]
            f = next((f for f in range(2) if f not in slack and lam[f] < -1e-9), None)
            if f is not None:
                slack.add(f)
                continue
            qt = st.q + x[:nq]
            reac = st.k * qt - st.D @ lam + Aq.T @ w.reshape(-1)
            if body is not None:
                reac += body.a.T @ (body.w_ref + Gb0 @ x[:n0])
            rel = [j for j in np.flatnonzero(locked) if reac[j] < -1e-9]
            lk = [j for j in np.flatnonzero(~locked) if qt[j] < -1e-12]
            if rel or lk:
                for j in rel:
                    locked[j] = False
                for j in lk:
                    locked[j] = True
                continue
            break
        else:
            raise AssertionError(f"no consistent set at {t} N")
        if np.any(w[:, 2] + PS < 0):
            return t, "let_go", sorted({c for c, kind in sliding if kind == "friction"})
        now = (t, *measures(x, keys))
        for i, (limit, reason) in enumerate(((slip, "slip"), (lost, "lost")), start=1):
            if now[i] >= limit:  # the end inside this step: linear between the steps
                frac = (limit - prev[i]) / (now[i] - prev[i]) if now[i] > prev[i] else 1.0
                return prev[0] + frac * h, reason, sorted({c for c, kind in sliding if kind == "friction"})
        prev = now
    return t_max, "cap", sorted({c for c, kind in sliding if kind == "friction"})


def _mirror(st, axis: int) -> dict[int, int]:
    """Cup c -> the cup at c's position mirrored across the plane ``x_axis = 0`` through the object's centre
    (the finger mirror: y; the width mirror of each a/b pair: x), from the cups' positions (to 1 µm)."""
    r = np.asarray(st.r)
    flip = r.copy()
    flip[:, axis] *= -1.0
    out = {}
    for c in range(r.shape[0]):
        dist = np.linalg.norm(r - flip[c], axis=1)
        j = int(np.argmin(dist))
        assert dist[j] < 1e-6, f"cup {c} has no mirror image"
        out[c] = j
    return out


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 23 points 1-2): from the formed reference with the body in contact the pen's F1 is no "
    "longer a bifurcation: all four cups reach their cones at one load and slide together in one stage (5.62825 N, "
    "no tie note); stiffness imperfections of 1e-4..1e-3 take 4 stages and land up to 8e-6 lower (5.62782-5.62824 N)",
)
def test_pen_f1_is_symmetric_and_decided_by_rates(pen):
    """The pen's F1 (along the fingers' symmetry plane): its four cups reach their cones at one load. The result
    takes no tie-break: the sliding set is its own mirror image in both of the grasp's mirror planes (found from
    the cups' positions), and the notes report the ambiguity (two mirror-image consistent sets; the four-cup set a
    mechanism)."""
    args, k, _ = pen["F1"]
    res = force_at_slip(*args, k, slip=1e-3, cap=20.0)
    assert res.reason == "slip"
    st = args[0].statics
    for axis in (0, 1):
        pair = _mirror(st, axis)
        assert {pair[c] for c in res.sliding} == set(res.sliding), axis
    assert any("consistent sliding sets" in n for n in res.notes)
    assert any("mechanism" in n for n in res.notes)
    assert res.first_slip < res.force


@pytest.mark.parametrize("eps", [1e-6, -1e-6])
@pytest.mark.parametrize("cup", [0, 3])
def test_pen_f1_perturbed_approaches_the_tied_result(pen, monkeypatch, cup, eps):
    """One cup's contact stiffness scaled by 1 + eps (|eps| = 1e-6) breaks the symmetry: the cones no longer tie
    by mirror image. Either sign must approach the tied result: the slip force within 1e-7 relative (measured
    <= 1.9e-9), the first slip within 1e-5 (it moves linearly, 3.3e-7 per 1e-6)."""
    args, k, _ = pen["F1"]
    tied = force_at_slip(*args, k, slip=1e-3, cap=20.0)
    monkeypatch.setattr(stu_slip, "tangent_system", _perturbed(cup, eps))
    res = force_at_slip(*args, k, slip=1e-3, cap=20.0)
    assert res.reason == tied.reason == "slip"
    assert res.force == pytest.approx(tied.force, rel=1e-7)
    assert res.first_slip == pytest.approx(tied.first_slip, rel=1e-5)


@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 23 points 1-2): from the formed reference with the body in contact the pen's F1 is no "
    "longer a bifurcation: all four cups reach their cones at one load and slide together in one stage (5.62825 N, "
    "no tie note); stiffness imperfections of 1e-4..1e-3 take 4 stages and land up to 8e-6 lower (5.62782-5.62824 N)",
)
@pytest.mark.parametrize("eps", [1e-4, -1e-4, 1e-3])
def test_pen_f1_tied_result_is_the_least_under_larger_imperfections(pen, monkeypatch, eps):
    """The pen's F1 sits at a bifurcation: with one finger's pair sliding, the other pair rests exactly on its
    cones. Larger imperfections (|eps| >= 1e-4) take the branch where all four slide, a near-mechanism (the
    pen's roll), which carries more (measured +0.68 % at 1e-4, +1.3 % at 1e-3). The tied result, the least of
    the consistent branches, must not exceed any of them."""
    args, k, _ = pen["F1"]
    tied = force_at_slip(*args, k, slip=1e-3, cap=20.0)
    monkeypatch.setattr(stu_slip, "tangent_system", _perturbed(0, eps))
    res = force_at_slip(*args, k, slip=1e-3, cap=20.0)
    assert res.force >= tied.force * (1 - 1e-9)


CASES = [
    ("pen", "F1", 1e-2),
    ("pen", "F2", 1e-2),
    ("soccer", "F1", 2e-2),
    ("soccer", "F2", 2e-2),
    ("melon", "+x", 2e-2),
]


@pytest.mark.parametrize(("prob", "name", "h"), CASES)
def test_event_driven_matches_the_stepped_return_mapping(request, prob, name, h):
    """force_at_slip against the stepped integrator (no events: load steps of h, return mapping per step). The
    model is the same; the stepper takes each new slide's direction at the step after its onset, and its end
    inside the step by linear interpolation, so the two agree to a fraction of the step: |difference| <= h
    (measured on all nine shipped directions: <= 0.23 h at h = 20 mN, <= 0.06 h at 5 mN). The pen's F1 is the
    tied case: the stepper's worst-violation-first return mapping picks a branch by round-off and must land on
    the tied result's force (the branches' forces are equal there)."""
    args, k, _ = request.getfixturevalue(prob)[name]
    res = force_at_slip(*args, k, slip=1e-3, cap=100.0)
    t, reason, cups = _stepped(*args, k, h=h)
    assert reason == res.reason
    assert abs(t - res.force) <= h, (t, res.force)


@pytest.mark.parametrize("prob", ["pen", "soccer", "melon"])
def test_sliding_sets_are_their_own_mirror_images(request, prob):
    """Every shipped direction lying in a mirror plane of the grasp (y = 0: the fingers' mirror; x = 0: each
    a/b pair's) ends with a sliding set that is its own image in that plane (pairs found from the positions)."""
    inputs = request.getfixturevalue(prob)
    checked = 0
    for _name, (args, k, d) in inputs.items():
        res = force_at_slip(*args, k, slip=1e-3, cap=100.0)
        for axis in (0, 1):
            if abs(d["direction"][axis]) < 1e-12:
                pair = _mirror(args[0].statics, axis)
                assert {pair[c] for c in res.sliding} == set(res.sliding), (_name, axis, res.sliding)
                checked += 1
    assert checked >= len(inputs)


def test_stepped_matches_on_an_asymmetric_grasp(soccer, monkeypatch):
    """An asymmetric grasp: the soccer ball with one cup's contact stiffness 2 % low (no mirror twins, no ties),
    F2 by both integrators (the stepper with the same perturbation), |difference| <= h (measured 0.02-0.03 h at
    h = 20, 10, 5 mN: 4.7e-4, 2.2e-4, 1.7e-4 N, closing as h shrinks)."""
    args, k, _ = soccer["F2"]
    ts = _perturbed(3, -2e-2)
    monkeypatch.setattr(stu_slip, "tangent_system", ts)
    res = force_at_slip(*args, k, slip=1e-3, cap=100.0)
    assert not res.notes
    h = 2e-2
    t, reason, cups = _stepped(*args, k, h=h, tangent=ts)
    assert reason == res.reason == "slip"
    assert abs(t - res.force) <= h, (t, res.force)
    assert set(cups) == set(res.sliding)


def test_plan_reports_the_tie_notes_per_direction():
    """Plumbing (the numbers are checked above): the plan's JSON carries each direction's tie notes, so a user
    sees that the pen's F1 slip force is the least of two mirror branches; the pen's F2 (no ambiguous tie) has
    none."""
    plan = graspopt.plan(lips_at_rest(graspopt.load_problem(ROOT / "problems" / "stu_fountain_pen.toml")))
    notes = {d["name"]: d["slip_notes"] for d in plan.to_dict()["details"]["directions"]}
    assert any("2 consistent sliding sets" in n and "the least is the result" in n for n in notes["F1"])
    assert notes["F2"] == []
