"""The full-statics holding force of one STU design case at a given stroke, and its gradient by implicit
differentiation (the design optimisation's model, :mod:`graspopt.design.stu.optimize_statics`).

A case is one of the study's three (BOHE at R_max^BOHE, BOHE at R_min^BOHE, SOHE at R^SOHE; R_max where the skin
brings the tip cup onto the object, :func:`graspopt.design.stu.validate_best._radius`). For a design ``x`` (the
seven lengths and angles, SI) and a spool stroke ``s`` [m]::

    H(x, s) = T(maps(z*(x, s), x), s)

- ``z* = (q, u, λ)`` the nonlinear hold state at stroke ``s`` (:func:`graspopt.mechanics.stu.hold.nonlinear_hold`
  on the hand generated for ``x``, zero gravity as the study's statics) from the same reference as
  :class:`~graspopt.design.stu.statics.StaticsHolding`: the formed reference
  (:func:`graspopt.mechanics.stu.formed_state.formed_reference`: the closing from the open hand around the case's
  radius, its sealed cups the contact set, the skin in contact with the body's contact law), or the geometric wrap
  where ``formation = "winding"``. ``z*`` is the root of the equilibrium residual ``R(z; x, s) = 0``
  (:class:`graspopt.mechanics.stu.hold_eval.HoldEvaluator`: finger, object forces and moments with the skin's
  contact forces, tendon; joints at their lower limit and slack wires as the hold's active set found them);
- ``maps`` the statics linearised there (:func:`graspopt.mechanics.stu.statics.statics_maps`);
- ``T`` the largest force resisted along the paper's F1 and F2 in that state at the study's vacuum and stroke
  ``s``: the statics SOCP (:class:`graspopt.planning.stu.socp.StaticsSOCP`, ``max_load``), the value
  :class:`~graspopt.design.stu.statics.StaticsHolding` certifies at its chosen stroke.

The stroke is a decision variable of the optimisation (one per case) rather than the fixed point of the successive
linearisation: ``max_s H(x, s)`` is the best grasp state whose certificate is taken at its own hold state. ``H``
has a kink at that optimum (the SOCP's active cones change with ``s``), so the optimisation does not use ``H``
itself but the SOCP's cones as constraints: with the SOCP ``min cᵀy s.t. A y + σ = b, σ ∈ K`` (its standard
form, :meth:`StaticsSOCP.standard_form`, ``y = (t, P / P_max, s / STROKE_UNIT)``), :meth:`CaseHold.constraints` gives
``g(x, s, t) >= 0`` iff ``σ = b - A y ∈ K`` at the hold state of ``(x, s)``: smooth, and ``H(x, s) >= t`` exactly
where it holds. Its last row is ``s >= s_ref(x)``, the stroke at which the closing from the open hand formed the
grasp (the formed reference's): the study's hand winds from the open hand to its stroke, so a state below it would
be one whose cups have not sealed. Without that row the NLP found more force there (0.286 N at 0.098 mm on R_max,
the design of tests/test_design_stu_statics_opt.py, formed at about 0.45 mm: the fingers let back after sealing)
than any stroke the study reaches holds.

**Jacobian** (:meth:`CaseHold.jacobian`), for each design parameter ``x_i`` and the stroke:

1. the state's sensitivity by the implicit function theorem, ``dz/dθ = -R_z⁻¹ ∂R/∂θ``: ``R_z`` the exact
   Jacobian of the residual at ``z*`` (central differences of the residual, step :data:`STATE_STEP`, not the
   hold solver's tangent, which leaves the geometric stiffness out), ``∂R/∂s`` exact (the tendon rows),
   ``∂R/∂x_i`` the residual at the same ``z*`` on the hand, formed reference (its closing, cups and skin
   contacts) and statics generated for ``x ± h e_i`` (central, relative step :data:`DESIGN_STEP`): no hold is
   solved again;
2. the SOCP data along it: ``A`` and ``b`` are affine in the maps, whose change along ``(dz/dθ, e_i)`` is a
   central difference of the explicit maps (no solve); ``dσ/dθ = db/dθ - dA/dθ y - A dy/dθ``;
3. the formed stroke's row: ``ds_ref/dx_i`` a central difference of the ± hands' formed references (the same
   closings as step 1's).

The force's own sensitivity at a fixed stroke follows from the SOCP's dual ``ζ`` by the envelope theorem,
``dH/dθ = ζᵀ dσ/dθ`` at ``y*`` (:meth:`CaseHold.force_gradient`, for reports and checks): valid where the dual is
unique, not at the stroke that maximises ``H`` (the F1 and F2 limits cross there, the kink above), which is why the
cones are the optimisation's constraints.

Not smooth, and not differentiated: a step that changes the contact set (a cup set reaching the object) leaves
that parameter's column 0; a cup exactly on a joint of the board's segments belongs to the distal segment
(:mod:`graspopt.kinematics.urdf`), so the constraints jump where a cup crosses a joint (Table 2 itself: its cups
at 82, 66, ... mm from the root sit on joints of the 2 mm segments; a central difference there grows as 1/h).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt.errors import GraspOptError

__all__ = [
    "CaseHold",
    "CASES",
    "DESIGN_ORDER",
    "STATE_STEP",
    "DESIGN_STEP",
    "PEAK_BRANCH_STEP",
    "case_radius",
    "rescore",
    "start_stroke",
]

#: the study's three cases (BOHE at R_max^BOHE and R_min^BOHE, SOHE at R^SOHE) and their grasp modes
CASES = ("bohe_rmax", "bohe_rmin", "sohe")
_MODES = {"bohe_rmax": "bohe", "bohe_rmin": "bohe", "sohe": "sohe"}
#: the continuous design parameters (SI field names), the gradient's order
DESIGN_ORDER = ("s", "theta", "length", "l_end", "root_bend_length", "cup_radius", "cup_pitch")
#: central-difference steps: the state (q [rad], u [m, rad], λ [N]) and the design (relative to the value). The
#: skin's contact law is stiff in the state: at 1e-7 the residual's curvature puts 1.6e-4 of a column's scale into
#: the Jacobian (design B at R_min, cup pitch; 6e-3 at 1e-6), at 1e-8 2e-7. The residual at a fixed state is as
#: curved in the design (the hard-limit closing's reference moves the skin's contacts): design B at R_min, θ column,
#: the object's force row's central difference is 2.8e-3 of its value off at a relative step 1e-5, 6.5e-5 at 1e-6
#: and the stiff hold amplifies that to 1.7 % of the constraint's θ derivative (2e-3 of the column's scale, against
#: the finite-difference test's 1e-4); at 1e-7 the constraints' column is within 5e-6 of central differences that
#: re-solve the hold (2e-6 of 0.398 in that row)
STATE_STEP = 1e-8
DESIGN_STEP = 1e-7
_TOL = 1e-10  # the hold states are solved this tight (the residual's scaled norm)
#: [m] the branches' gradients of :meth:`CaseHold.peak_gradient` are taken this far either side of the peak stroke
#: (chosen: 10x the peak search's tolerance, 0.4 % of the R_max case's stroke)
PEAK_BRANCH_STEP = 2e-6


def case_radius(x: dict[str, float], n: int, case: str, settings: Any) -> float:
    """[m] the radius of ``case`` for design ``x`` (SI fields, ``n`` cup sets): the study's sizes (eqs. 2, 3, 5)
    with the offsets of :class:`~graspopt.design.stu.statics.StaticsHolding`; R_max where the skin reaches."""
    from graspopt.design.stu.geometry import closed_forms

    if case == "bohe_rmax":
        from graspopt.kinematics.wrap import bohe_skin_r_max

        return bohe_skin_r_max(_spec(x, n)) * (1 - 1e-6)
    d = closed_forms(
        {**{k: np.array([v]) for k, v in x.items()}, "cup_sets": np.array([float(n)])},
        [1.0],
        vacuum=settings.vacuum,
        fn_max=settings.fn_max,
        fn_max_sohe=settings.fn_max_sohe,
    )
    if case == "bohe_rmin":
        return float(d.r_min_bohe[0]) * (1 + 1e-6)
    return float(d.r_sohe[0]) * (1 + 1e-4)


def _spec(x: dict[str, float], n: int) -> Any:
    from graspopt.io.specs.grippers import STUHandSpec

    return STUHandSpec(**{k: float(x[k]) for k in DESIGN_ORDER}, cup_sets=int(n))


@dataclass
class _Setup:
    """A design's hand for one case: the evaluator of its residual and what the SOCP reads."""

    ev: Any
    st0: Any
    center: np.ndarray
    ring: bool
    area: float
    names: tuple[str, ...]
    stroke0: float | None = None  # [m] the formed reference's stroke (None: the geometric wrap)


class CaseHold:
    """``H(x, s)`` of one case and ``n`` cup sets (module docstring) at the study's vacuum and friction ``mu``."""

    def __init__(self, settings: Any, mu: float, case: str, n: int) -> None:
        from graspopt.planning.planners.stu import load_directions

        self.settings, self.mu, self.case, self.n = settings, float(mu), case, int(n)
        self.mode = "sohe" if case == "sohe" else "bohe"
        self.dirs = load_directions("paper", self.mode)[0]
        self.vmax = max(settings.vacuum, 80e3)
        self.g = np.zeros(3)
        self.n_holds = 0
        self._nrow = 0  # rows of g (set by the optimisation at its start)

    # -- the pieces -----------------------------------------------------------------------------
    def setup(self, x: dict[str, float]) -> _Setup:
        """The case's hand for design ``x``: as :class:`~graspopt.design.stu.statics.StaticsHolding`, the formed
        reference (:func:`~graspopt.mechanics.stu.formed_state.formed_reference`: the closing from the open hand,
        its sealed cups, the skin in contact) unless ``formation = "winding"`` (the geometric wrap)."""
        from graspopt.errors import Infeasible
        from graspopt.kinematics.model import stu_model
        from graspopt.mechanics.stu.formed_state import formed_reference
        from graspopt.mechanics.stu.hold_eval import HoldEvaluator
        from graspopt.mechanics.stu.lip import lip_reach
        from graspopt.mechanics.stu.statics import statics_at_wrap

        spec = _spec(x, self.n)
        radius = case_radius(x, self.n, self.case, self.settings)
        model = stu_model(spec)
        wrap, st0 = statics_at_wrap(spec, radius, self.mode, model)
        stroke0 = None
        if getattr(self.settings, "formation", "open-hand") == "open-hand":
            ref = formed_reference(spec, model, wrap, st0, "cylinder", lip_reach(spec, spec.vacuum_max))
            if ref.st is None:
                raise Infeasible("no cup seals from the open hand", group="hold")
            wrap, st0, stroke0 = ref.wrap, ref.st, float(ref.stroke)
        ring = radius >= spec.cup_radius
        ev = HoldEvaluator(model, st0, wrap.center, True, ring)
        area = math.pi * spec.cup_radius**2
        return _Setup(ev, st0, np.asarray(wrap.center), ring, area, tuple(st0.names), stroke0)

    def _solve_hold(self, su: _Setup, s: float) -> Any:
        """The hold state at stroke ``s``, always from the reference, as
        :func:`~graspopt.mechanics.stu.hold.successive_linearisation` starts: from the formed reference its hold at
        the reference stroke (where the body's contacts are known), then at ``s`` from there; from the geometric
        wrap the joints at their limit guessed by the wrap's linear statics. A start from another design's state
        can end in another active set of the joint limits (seen at R_max, stroke 0.04 mm: 0.38380 N warm against
        0.38373 N from the wrap), and the constraints must be one function of (x, s)."""
        from graspopt.mechanics.stu.hold import nonlinear_hold
        from graspopt.mechanics.stu.statics import statics_maps

        self.n_holds += 1
        if su.stroke0 is not None:
            h0 = nonlinear_hold(su.ev.model, su.st0, su.center, su.stroke0, self.g, ring=su.ring, tol=_TOL)
            return nonlinear_hold(su.ev.model, su.st0, su.center, s, self.g, ring=su.ring, start=h0, tol=_TOL)
        maps = statics_maps(su.st0, self.dirs, self.g, moment_balance=True, ring=su.ring)
        locked = su.st0.q + maps.state(s, 0.0, None)["dq"] < -1e-9
        return nonlinear_hold(su.ev.model, su.st0, su.center, s, self.g, ring=su.ring, locked=locked, tol=_TOL)

    def _maps_at(self, su: _Setup, q: np.ndarray, u: np.ndarray, lam: np.ndarray, s: float, locked: Any) -> Any:
        from graspopt.mechanics.stu.statics import statics_maps

        _, data, _ = su.ev(q, u, lam, s, self.g, locked)
        return statics_maps(su.ev.statics(data), self.dirs, self.g, moment_balance=True, ring=su.ring)

    def _problem(self, maps: Any, area: float, s: float) -> Any:
        from graspopt.planning.stu.socp import StaticsProblem

        st = self.settings
        return StaticsProblem(maps, self.mu, area, self.vmax, vacuum=st.vacuum, stroke=max(float(s), 0.0))

    def _residual(self, su: _Setup, z: np.ndarray, s: float, locked: np.ndarray, slack: np.ndarray) -> np.ndarray:
        """The hold's residual with its active set (locked joints: ``q_j``; slack wires: ``λ``), unscaled."""
        nq = su.st0.nq
        q, u, lam = z[:nq], z[nq : nq + 6], z[nq + 6 :]
        res, _, _ = su.ev(q, u, lam, s, self.g, locked)
        res = res.copy()
        il = np.flatnonzero(locked)
        res[il] = q[il]
        isl = np.flatnonzero(slack)
        res[nq + 6 + isl] = lam[isl]
        return res

    # -- the SOCP's constraints as smooth functions of the design, the stroke and the force -----------------
    def _state(self, x: dict[str, float], s: float) -> tuple[_Setup, Any, np.ndarray, Any]:
        su = self.setup(x)
        hold = self._solve_hold(su, s)
        locked = np.zeros(su.st0.nq, dtype=bool) if hold.statics.locked is None else hold.statics.locked.copy()
        maps = self._maps_at(su, hold.q, hold.u, hold.lam, s, locked)
        return su, hold, locked, maps

    def _data(self, maps: Any, area: float, s: float) -> tuple[np.ndarray, np.ndarray, Any]:
        """``(A dense, b, socp)`` of the fixed-stroke SOCP (:meth:`StaticsSOCP.standard_form`)."""
        from graspopt.planning.stu.socp import StaticsSOCP

        socp = StaticsSOCP.for_problem(self._problem(maps, area, s))
        _, _, A, b, _ = socp.standard_form()
        return A.toarray(), b, socp

    def value(self, x: dict[str, float], s: float) -> float:
        """``H(x, s)`` [N]: the SOCP's force at stroke ``s``; 0 where no hold state or no grasp state exists."""
        try:
            su, _, _, maps = self._state(x, s)
            _, _, socp = self._data(maps, su.area, s)
            return max(socp.solve().t, 0.0)
        except GraspOptError:
            return 0.0

    def constraints(self, x: dict[str, float], s: float, t: float) -> np.ndarray:
        """``g(x, s, t) >= 0`` iff the state at stroke ``s`` resists ``t`` along F1 and F2 (:func:`_cone_rows`) and
        is reached by winding from the open hand (the last row, :func:`_formed_row`)."""
        su, _, _, maps = self._state(x, s)
        A, b, socp = self._data(maps, su.area, s)
        return np.append(_cone_rows(socp, b - A @ self._y(t, s)), _formed_row(su, s))

    def _y(self, t: float, s: float) -> np.ndarray:
        from graspopt.planning.stu.socp import STROKE_UNIT

        return np.array([t, self.settings.vacuum / self.vmax, max(float(s), 0.0) / STROKE_UNIT])

    def _dsigma(
        self, x: dict[str, float], s: float, t: float, free: tuple[str, ...], state: Any = None,
        with_reference: bool = False,
    ) -> Any:  # fmt: skip
        """``dσ/d(x, s, t)`` (rows of the SOCP's standard form, columns ``DESIGN_ORDER + (s, t)``) at ``y = (t, p, s)``
        (``state``: :meth:`_state` at ``(x, s)`` if already solved); ``with_reference``: ``(dσ, d s_ref/dx)``, the
        formed reference's stroke's derivative (7,) from the same ± hands (0 where the contact set changes inside
        the step, as the columns)."""
        su, hold, locked, maps = state or self._state(x, s)
        A, b, _ = self._data(maps, su.area, s)
        sigma = b - A @ self._y(t, s)
        nq = su.st0.nq
        z = np.concatenate([hold.q, hold.u, hold.lam])
        slack = hold.slack.copy()
        n = z.size
        Rz = np.empty((n, n))
        for j in range(n):
            e = np.zeros(n)
            e[j] = STATE_STEP
            Rz[:, j] = (self._residual(su, z + e, s, locked, slack) - self._residual(su, z - e, s, locked, slack)) / (
                2 * STATE_STEP
            )
        lu = _lu(Rz)

        def dsigma(su_p: _Setup, su_m: _Setup, dz: np.ndarray, h: float, ds: float) -> np.ndarray:
            """dσ along the state direction ``dz`` (and stroke ``ds``) on the ± hands (y held, but its stroke)."""
            out = []
            for sg, sx in ((1.0, su_p), (-1.0, su_m)):
                zz, ss = z + sg * h * dz, s + sg * h * ds
                mp = self._maps_at(sx, zz[:nq], zz[nq : nq + 6], zz[nq + 6 :], ss, locked)
                A2, b2, _ = self._data(mp, sx.area, ss)
                out.append(b2 - A2 @ self._y(t, ss))
            return (out[0] - out[1]) / (2 * h)

        cols = np.zeros((sigma.size, len(DESIGN_ORDER) + 2))
        dref = np.zeros(len(DESIGN_ORDER))
        for i, k in enumerate(DESIGN_ORDER):
            if k not in free:
                continue
            h = DESIGN_STEP * max(abs(x[k]), 1e-3)
            try:
                sp_, sm_ = self.setup({**x, k: x[k] + h}), self.setup({**x, k: x[k] - h})
            except GraspOptError:
                continue  # a step leaves the designs the wrap accepts: no derivative (0)
            if sp_.names != su.names or sm_.names != su.names:
                continue  # the contact set changes inside the step (a kink)
            Rx = (self._residual(sp_, z, s, locked, slack) - self._residual(sm_, z, s, locked, slack)) / (2 * h)
            cols[:, i] = dsigma(sp_, sm_, -lu(Rx), h, 0.0)
            if su.stroke0 is not None and sp_.stroke0 is not None and sm_.stroke0 is not None:
                dref[i] = (sp_.stroke0 - sm_.stroke0) / (2 * h)
        Rs = np.zeros(n)
        Rs[nq + 6 :] = np.where(slack, 0.0, -1.0)  # ∂R/∂s: the tendon rows of taut wires
        cols[:, -2] = dsigma(su, su, -lu(Rs), 1e-7, 1.0)
        cols[:, -1] = -A[:, 0]
        return (cols, dref) if with_reference else cols

    def jacobian(
        self, x: dict[str, float], s: float, t: float, free: tuple[str, ...] = DESIGN_ORDER
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(g, dg/d(x, s, t))``: rows of :meth:`constraints`, columns ``DESIGN_ORDER + (s, t)`` (module docstring:
        the state by the implicit function theorem, the SOCP data along it by central differences); columns of
        parameters not in ``free`` are 0 (not computed)."""
        state = self._state(x, s)
        su, _, _, maps = state
        A, b, socp = self._data(maps, su.area, s)
        sigma = b - A @ self._y(t, s)
        dsig, dref = self._dsigma(x, s, t, free, state, with_reference=True)
        row = np.zeros((1, len(DESIGN_ORDER) + 2))
        row[0, : len(DESIGN_ORDER)] = -FORMED_ROW_SCALE * dref
        row[0, -2] = FORMED_ROW_SCALE
        g = np.append(_cone_rows(socp, sigma), _formed_row(su, s))
        return g, np.vstack([_cone_jac(socp, sigma, dsig), row])

    def force_gradient(
        self, x: dict[str, float], s: float, free: tuple[str, ...] = DESIGN_ORDER
    ) -> tuple[float, np.ndarray, float]:
        """``(H, dH/dx (7,), dH/ds)`` at a fixed stroke by the envelope theorem: ``dH/dθ = ζᵀ dσ/dθ`` with
        ``ζ`` the SOCP's dual at its optimum (Clarabel on the standard form) and ``dσ/dθ`` at ``t = H`` as in
        :meth:`jacobian`. Valid where the optimum's dual is unique: not at the stroke that maximises ``H`` (the
        F1 and F2 limits cross there, a kink), which is why the optimisation uses the cones instead. 0 where
        ``H = 0``."""
        import clarabel

        try:
            state = self._state(x, s)
            su, _, _, maps = state
            _, _, socp = self._data(maps, su.area, s)
            t = max(socp.solve().t, 0.0)
        except GraspOptError:
            t = 0.0
        if t <= 0.0:
            return 0.0, np.zeros(len(DESIGN_ORDER)), 0.0
        P, c, A, b, cones = socp.standard_form()
        opts = clarabel.DefaultSettings()
        opts.verbose = False
        zeta = np.asarray(clarabel.DefaultSolver(P, c, A, b, cones, opts).solve().z)
        d = zeta @ self._dsigma(x, s, t, free, state)  # dp* = -ζᵀdσ for p* = -H
        return t, d[: len(DESIGN_ORDER)], float(d[-2])

    # -- the study's own value: the force at the peak stroke ------------------------------------------------
    def peak(self, x: dict[str, float]) -> tuple[float, float]:
        """``(s*, H*(x))``: the study's stroke for ``x`` (the successive linearisation's fixed point, then the peak
        stroke near it: :mod:`graspopt.mechanics.stu.stroke_peak`) and the force there; ``(nan, 0)`` where no hold
        state or grasp state exists."""
        try:
            s = start_stroke(self, x, peak=True)
        except GraspOptError:
            return math.nan, 0.0
        return s, self.value(x, s)

    def peak_gradient(
        self,
        x: dict[str, float],
        free: tuple[str, ...] = DESIGN_ORDER,
        *,
        step: float = PEAK_BRANCH_STEP,
        at: tuple[float, float] | None = None,
    ) -> tuple[float, np.ndarray]:
        """``(H*, dH*/dx (7,))`` of :meth:`peak`. The peak is a kink between two branches of ``H(x, s)`` in the
        stroke, the left rising (``a = ∂H_L/∂s > 0``), the right falling (``b < 0``); the peak stroke moves with the
        design where they cross, so ``dH*/dx = (b ∂H_L/∂x - a ∂H_R/∂x) / (b - a)``, each branch's gradient by the
        envelope theorem (:meth:`force_gradient`) at ``s* ∓ step``. Where the two slopes do not bracket the peak (a
        smooth maximum), the mean of the two gradients. 0 where ``H* = 0``. ``at``: :meth:`peak` of ``x`` if already
        computed."""
        s, H = self.peak(x) if at is None else at
        if H <= 0.0 or not math.isfinite(s):
            return 0.0, np.zeros(len(DESIGN_ORDER))
        _, gl, a = self.force_gradient(x, s - step, free)
        _, gr, b = self.force_gradient(x, s + step, free)
        if a > 0.0 > b:
            return H, (b * gl - a * gr) / (b - a)
        return H, 0.5 * (gl + gr)


def start_stroke(ch: CaseHold, x: dict[str, float], *, peak: bool = True) -> float:
    """[m] the stroke the study's model chooses for ``x`` (the successive linearisation's fixed point, then the best
    stroke at its own hold state near it: :mod:`graspopt.mechanics.stu.stroke_peak`); ``peak = False``: the fixed
    point itself (the NLP's start: off the kink at the peak, where the constraints' derivative in the stroke
    jumps)."""
    from graspopt.mechanics.stu.hold import successive_linearisation
    from graspopt.mechanics.stu.stroke_peak import peak_stroke
    from graspopt.planning.stu.socp import StaticsProblem, StaticsSOCP

    su = ch.setup(x)
    st = ch.settings

    def choose(maps: Any) -> tuple[float, float]:
        prob = StaticsProblem(maps, ch.mu, su.area, ch.vmax, vacuum=st.vacuum, stroke=None)
        return st.vacuum, max(StaticsSOCP.for_problem(prob).solve().stroke, 0.0)

    def score(maps: Any, s: float) -> tuple[float, float]:
        prob = StaticsProblem(maps, ch.mu, su.area, ch.vmax, vacuum=st.vacuum, stroke=s)
        return max(StaticsSOCP.for_problem(prob).solve().t, 0.0), st.vacuum

    fixed = successive_linearisation(
        su.ev.model, su.st0, su.center, ch.dirs, ch.g, choose, ring=su.ring, start_stroke=su.stroke0
    )
    if peak:
        fixed = peak_stroke(su.ev.model, su.st0, su.center, ch.dirs, ch.g, fixed, score, ring=su.ring,
                            s_min=su.stroke0 or 0.0)  # fmt: skip
    return float(fixed.stroke)


def rescore(settings: Any, mus: list[float], x: dict[str, float], n: int) -> dict[str, float]:
    """The study's model on design ``x``: per case the holding force of :class:`StaticsHolding` [N], and the least."""
    from graspopt.design.stu.statics import StaticsHolding
    from graspopt.kinematics.model import stu_model

    h = StaticsHolding(settings, mus)
    spec = _spec(x, n)
    model = stu_model(spec)
    out = {c: h.hold(spec, case_radius(x, n, c, settings), _MODES[c], model) for c in CASES}
    out["holding_force_n"] = min(out.values())
    return out


def _blocks(socp: Any) -> tuple[int, list[tuple[int, int]]]:
    """The SOCP's nonnegative rows' start and its second-order blocks ``(start, size)`` (zero rows dropped)."""
    start = socp.n_zero
    row = start + socp.n_nn
    S = socp.K + 1
    sizes = [socp.nf] * (S * socp.m) + ([3] * (S * socp.m) if socp.rim else [])
    out = []
    for k in sizes:
        out.append((row, k))
        row += k
    return start, out


def _cone_rows(socp: Any, sigma: np.ndarray) -> np.ndarray:
    """``σ ∈ K`` as smooth inequalities ``>= 0`` [N]: the nonnegative rows; per second-order block
    ``σ_0 + ε - sqrt(‖σ_r‖² + ε²)`` (:data:`_CONE_EPS`: smooth where ``σ_r = 0``, exact to ``ε``; in newtons, so
    that the NLP's tolerance means the same on a 0.01 N cone as on a 10 N one, which ``σ_0² - ‖σ_r‖²`` does not).
    A cone row's slack ``ε`` lets ``t`` exceed the SOCP's force by ``ε / (dg/dt)``: 5e-5 N at ε = 1e-6 N on an
    R_max case whose binding row moves by 0.02 per newton, hence 1e-9 N.
    The zero rows (vacuum and stroke) hold by construction of ``y``."""
    i0, blocks = _blocks(socp)
    out = [sigma[i0 : i0 + socp.n_nn]]
    for r, k in blocks:
        rest = sigma[r + 1 : r + k]
        out.append(np.array([sigma[r] + _CONE_EPS - math.sqrt(float(rest @ rest) + _CONE_EPS**2)]))
    return np.concatenate(out)


def _cone_jac(socp: Any, sigma: np.ndarray, dsig: np.ndarray) -> np.ndarray:
    i0, blocks = _blocks(socp)
    out = [dsig[i0 : i0 + socp.n_nn]]
    for r, k in blocks:
        rest = sigma[r + 1 : r + k]
        nrm = math.sqrt(float(rest @ rest) + _CONE_EPS**2)
        out.append((dsig[r] - rest @ dsig[r + 1 : r + k] / nrm)[None, :])
    return np.vstack(out)


#: [N] the cone rows' smoothing (module docstring of :func:`_cone_rows`)
_CONE_EPS = 1e-9
#: the formed-stroke row's unit: row units per metre of stroke (millimetres; the cone rows are newtons of 0.01-10 N)
FORMED_ROW_SCALE = 1e3


def _formed_row(su: _Setup, s: float) -> float:
    """``s - s_ref >= 0`` [mm]: the stroke is reached by winding the spool from the open hand, at or past the stroke
    at which the closing formed the grasp (``s_ref``, the formed reference's: its cups seal on the way there); below
    it the hold would be that of cups which have not sealed yet (the study's own stroke, the successive
    linearisation's, comes from there). The geometric wrap (``formation = "winding"``): ``s >= 0``."""
    return FORMED_ROW_SCALE * (float(s) - (su.stroke0 or 0.0))


def _lu(M: np.ndarray) -> Any:
    from scipy.linalg import lu_factor, lu_solve

    f = lu_factor(M)
    return lambda r: lu_solve(f, r)
