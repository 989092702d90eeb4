"""The bent-sheet grasp NLP (bent-sheet paper, Secs. II–IV): CasADi + IPOPT, built once, re-solved warm.

It chooses the finger strokes (hence the fingertip approach δ_dsp, through the gripper's Pinocchio kinematics)
and the initial fluid pressure p0 (the fingertip stiffness) that maximise the resistible force — the largest
central load the grasp carries before an end contact leaves its friction cone (paper Sec. III) — inside the
valid regime of the edge-contact model and without creasing the sheet. In the nondimensional variables of
:mod:`graspopt.mechanics.sheet.grasp` (s̃ = s/l0, n = N/f_cr, q = Q/f_cr)::

    max  q
    over u = q_joint / stroke_max (2), p0, and two collocated half-strip elastica states
         L (loaded: θ, x̃, ỹ at nodes and midpoints, n, d) and U (unloaded: the same with q = q_imp)
    s.t. Hermite–Simpson collocation of dθ/ds̃ = −π² (n ỹ + q x̃/2), dx̃/ds̃ = cos θ, dỹ/ds̃ = sin θ
         x̃(0) = ỹ(0) = 0, θ(½) = 0, 2 x̃(½) = 1 − (δ_dsp − 2 d − n f_cr / k_ax) / l0      (both states)
         n f_cr = F_tip(d, p0)   the fluid fingertip on the sheet edge (p = p0 + K ΔV/V0, F = p A)
         δ_dsp = l0 − gap(q_joint)           gap from Pinocchio FK of the two contact frames (CasADi bridge)
         n sin β + (q/2) cos β ≤ μ (n cos β − (q/2) sin β),  β = −c √(d / r)
                                              the cone about the normal tilted against the load by the fluid
                                              tip's envelopment (FE-measured, mechanics.sheet.tips)
         |θ_L(0)| ≤ 60°                       end rotation of the loaded sheet (valid regime)
         0.05 l0 ≤ δ_dsp ≤ 0.25 l0            the paper's tested strokes, 5–25 mm (valid regime)
         t κ_max / 2 ≤ ε_allow                κ_max = π² (n ỹ + q x̃/2)|_{s̃=½} / l0 (midspan, state L)
         n_U f_cr ≤ grasp_force_max           grasp force before the load (state U)
         q_right = q_left,  0 ≤ q_joint ≤ stroke_max,  p0_min ≤ p0 ≤ p0_max,  ỹ ≥ 0 (first mode)

Choices and interpretations:

- The unloaded state U carries a tiny imperfection load q_imp = 1e-4 (as the PyElastica check
  does), which makes it smooth through buckling; it only enters the grasp-force limit.
- The optimum is unique: a stiffer bag presses the edge harder at the same stroke (the normal law), so p0 has a
  positive multiplier wherever it reaches its bound, and no tie-break is needed (``binding`` names ``p0_max``
  then).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from graspopt.errors import InvalidInput, SolverFailed
from graspopt.io.problem import Problem
from graspopt.mechanics.fluid_fingertip import FluidFingertip
from graspopt.mechanics.sheet.grasp import (
    END_ANGLE_MAX,
    FluidSheetFingertip,
    grasp_state,
    resistible_force,
)
from graspopt.mechanics.sheet.grasp import stroke_bounds as regime_strokes
from graspopt.mechanics.sheet.strip import SheetProperties
from graspopt.planning.sheet.collocation import Q_IMPERFECTION, BufferedFunction, collocate

__all__ = ["SheetGraspNLP", "NLPSolution", "build_sheet_nlp", "grid_search"]

log = logging.getLogger(__name__)

_TOL = 1e-6  # activity tolerance (scaled constraint units) for naming binding constraints


@dataclass(frozen=True)
class NLPSolution:
    """One IPOPT solve: decisions, state, certificate.

    ``stroke`` δ_dsp [m], ``joint_strokes`` [m] (right, left), ``p0`` [Pa], ``load`` Q [N],
    ``normal_force`` N at the limit [N], ``curvature`` κ_max [1/m], ``strain`` t κ_max / 2,
    ``grasp_force_smoothed`` N of state U [N]; ``end_angle`` |θ(0)| of the loaded sheet [rad]; ``tilt`` β of the
    contact normal at the limit [rad]; ``binding`` active constraint names;
    ``residual`` max constraint violation (scaled); ``iterations``; ``solve_s``; ``raw`` x/λ for warm starts.
    """

    status: str
    success: bool
    stroke: float
    joint_strokes: tuple[float, float]
    p0: float
    load: float
    normal_force: float
    indentation: float
    curvature: float
    strain: float
    grasp_force_smoothed: float
    deflection_loaded: float
    binding: tuple[str, ...]
    residual: float
    iterations: int
    solve_s: float
    raw: dict[str, np.ndarray] = field(repr=False, default_factory=dict)
    end_angle: float = math.nan
    tilt: float = math.nan


class SheetGraspNLP:
    """The built sheet-grasp NLP (see the module docstring). Build once, solve many times.

    Parameters that change without rebuilding (``solve(..., mu=, strain_allow=, grasp_force_max=)``)
    are NLP parameters; the decision bounds (stroke, p0) can be fixed per solve for evaluation at a
    given (δ_dsp, p0) — that is how :func:`grid_search` and the phases use the same model.
    """

    def __init__(
        self,
        sheet: SheetProperties,
        tip: FluidFingertip,
        *,
        model: Any,
        stroke_max: float,
        p0_min: float,
        p0_max: float,
        mu: float,
        strain_allow: float,
        grasp_force_max: float,
        intervals: int = 24,
        stroke_bounds: tuple[float, float] | None = None,
        end_angle_max: float = END_ANGLE_MAX,
    ) -> None:
        t_build = time.perf_counter()
        self.sheet, self.tip, self.M = sheet, tip, int(intervals)
        self.mu, self.strain_allow, self.grasp_force_max = mu, strain_allow, grasp_force_max
        self.p0_min, self.p0_max = p0_min, p0_max
        self.valid_strokes = stroke_bounds if stroke_bounds is not None else regime_strokes(sheet)
        self.end_angle_max = float(end_angle_max)
        l0 = sheet.length

        from graspopt.kinematics import fk_function

        self.robot = model
        self._fk = fk_function(model, ["right_fingertip_contact", "left_fingertip_contact"], name="sheet_fk")
        nq = model.nq
        i_r, i_l = model.joint_index("right_finger"), model.joint_index("left_finger")
        lim = min(float(model.upper_limits()[i_r]), float(model.upper_limits()[i_l]), stroke_max)
        if not lim > 0:
            raise InvalidInput(f"stroke_max = {stroke_max!r} m: expected > 0", key="stroke_max_mm")
        self.stroke_limit = lim
        gap0 = self._gap(np.zeros(nq))
        if gap0 < l0 - 1e-12:
            raise InvalidInput(
                f"[object] length_mm = {l0 * 1e3:g}: longer than the open fingertip gap {gap0 * 1e3:g} mm of model "
                f"{model.name!r}; the sheet does not fit between the fingertips",
                key="length_mm",
                value=l0 * 1e3,
            )
        self.gap0 = gap0
        self.contact_stroke = gap0 - l0  # total joint stroke at first contact

        # the mechanics in SX (fast to evaluate and differentiate) as a Function of (z, δ_dsp, par); the
        # kinematics (a Pinocchio callback) stays at the MX level
        col = collocate(sheet, tip, p0_min=p0_min, p0_max=p0_max, intervals=self.M, end_angle_max=self.end_angle_max)
        self._slices = col.slices
        z, g_core, stroke, par, qv = col.z, col.g, col.stroke, col.par, col.q
        lbx, ubx, lbg, ubg, names = col.lbx, col.ubx, col.lbg, col.ubg, col.names
        self._core = col.core
        self._core_outs = col.outs
        # kinematics: δ_dsp = l0 − gap(q), gap between the two contact frames from Pinocchio FK
        u = ca.MX.sym("u", 2)  # joint strokes / stroke limit (right, left)
        zm = ca.MX.sym("z", z.numel())
        parm = ca.MX.sym("par", 3)
        qj = ca.MX.zeros(nq)
        qj[i_r] = u[0] * lim
        qj[i_l] = u[1] * lim
        pos = self._fk(qj)
        gap = pos[1] - pos[4]  # y of right contact − y of left contact
        stroke_m = l0 - gap
        s_lo, s_hi = self.valid_strokes
        g_all = [col.core(zm, stroke_m, parm), stroke_m / l0, stroke_m / l0, u[0] - u[1]]
        lbg += [s_lo / l0, -ca.inf, 0.0]
        ubg += [ca.inf, s_hi / l0, 0.0]
        names += ["stroke_min", "stroke_max_valid", "centred"]
        lbx = [0.0, 0.0] + lbx
        ubx = [1.0, 1.0] + ubx
        x = ca.vertcat(u, zm)
        qv_m = zm[0]

        self._x = x
        self.lbx, self.ubx = np.array(lbx, float), np.array(ubx, float)
        self.lbg, self.ubg = np.array(lbg, float), np.array(ubg, float)
        self.g_names = names
        nlp = {"x": x, "p": parm, "f": -qv_m, "g": ca.vertcat(*g_all)}
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-9,
            "ipopt.max_iter": 500,
        }
        self.solver = ca.nlpsol("sheet_grasp", "ipopt", nlp, opts)
        warm_opts = {
            **opts,
            "ipopt.warm_start_init_point": "yes",
            "ipopt.warm_start_bound_push": 1e-9,
            "ipopt.warm_start_bound_frac": 1e-9,
            "ipopt.warm_start_slack_bound_push": 1e-9,
            "ipopt.warm_start_slack_bound_frac": 1e-9,
            "ipopt.warm_start_mult_bound_push": 1e-9,
            "ipopt.mu_init": 1e-6,
        }
        self.warm_solver = ca.nlpsol("sheet_grasp_warm", "ipopt", nlp, warm_opts)
        self._outs = ca.Function("outs", [x], [stroke_m, *self._core_outs(zm, stroke_m)])
        self._last: dict[str, np.ndarray] | None = None
        # the same mechanics at a given (δ_dsp, p0): stroke a parameter, p0 pinned by its bounds
        # (used by grid_search and the plan phases; pure SX, no kinematics callback)
        n_core = g_core.numel()
        self._n_core = n_core
        eval_nlp = {"x": z, "p": ca.vertcat(stroke, par), "f": -qv, "g": g_core}
        self.eval_solver = ca.nlpsol("sheet_eval", "ipopt", eval_nlp, opts)
        self.eval_warm_solver = ca.nlpsol("sheet_eval_warm", "ipopt", eval_nlp, warm_opts)
        self._eval_last: dict[str, np.ndarray] | None = None
        self.build_s = time.perf_counter() - t_build

    # ---------------------------------------------------------------------------------------
    def _gap(self, q: np.ndarray) -> float:
        p = np.asarray(self._fk(ca.DM(q))).ravel()
        return float(p[1] - p[4])

    def stroke_from_u(self, u: float) -> float:
        """δ_dsp [m] for both joints at ``u`` × stroke limit (by FK)."""
        q = np.zeros(self.robot.nq)
        q[self.robot.joint_index("right_finger")] = u * self.stroke_limit
        q[self.robot.joint_index("left_finger")] = u * self.stroke_limit
        return self.sheet.length - self._gap(q)

    def u_from_stroke(self, stroke: float) -> float:
        """Joint stroke fraction u giving δ_dsp = ``stroke`` (FK is affine in q for the prismatic fingers)."""
        s0, s1 = self.stroke_from_u(0.0), self.stroke_from_u(1.0)
        return (stroke - s0) / (s1 - s0)

    def initial_guess(self, stroke: float, p0: float) -> np.ndarray:
        """A cold-start point from the scipy elastica model at (δ_dsp, p0): loaded state at the cone limit."""
        x0 = np.zeros(self._x.numel())
        u = min(max(self.u_from_stroke(stroke), 0.0), 1.0)
        x0[0:2] = u
        x0[3] = p0 / 1e3
        ftip = FluidSheetFingertip(self.tip.with_pressure(p0), self.sheet.thickness)
        rf = resistible_force(self.sheet, ftip, stroke, mu=self.mu)
        x0[2] = rf.force / self.sheet.f_cr
        self._fill_state(x0, "L", rf.state.shape, rf.state.normal_force, rf.state.indentation)
        g0 = grasp_state(self.sheet, ftip, stroke)
        from graspopt.mechanics.sheet.grasp import loaded_state

        st = loaded_state(self.sheet, ftip, stroke, Q_IMPERFECTION * self.sheet.f_cr, mu=self.mu)
        self._fill_state(x0, "U", st.shape, st.normal_force, max(g0.indentation, 1e-6))
        return x0

    def _fill_state(self, x0: np.ndarray, tag: str, shape, N: float, d: float) -> None:
        s, x, y, th = shape
        l0 = self.sheet.length
        M = self.M
        sn = np.linspace(0.0, 0.5, M + 1)
        sm = 0.5 * (sn[:-1] + sn[1:])
        ss = s / l0
        Xn = np.vstack([np.interp(sn, ss, th), np.interp(sn, ss, x / l0), np.interp(sn, ss, y / l0)])
        Xm = np.vstack([np.interp(sm, ss, th), np.interp(sm, ss, x / l0), np.interp(sm, ss, y / l0)])
        sl = self._slices[tag]
        x0[sl["X"]] = Xn.ravel(order="F")
        x0[sl["Xm"]] = Xm.ravel(order="F")
        x0[sl["n"]] = N / self.sheet.f_cr
        x0[sl["d"]] = d / self.tip.radius

    # ---------------------------------------------------------------------------------------
    def solve(
        self,
        *,
        x0: np.ndarray | None = None,
        warm: bool = True,
        fix_stroke: float | None = None,
        fix_p0: float | None = None,
        mu: float | None = None,
        strain_allow: float | None = None,
        grasp_force_max: float | None = None,
    ) -> NLPSolution:
        """Solve; warm-started from the previous solution (primal and dual) unless ``warm=False`` or ``x0``.

        ``fix_stroke`` [m] / ``fix_p0`` [Pa] pin δ_dsp / p0 (evaluation of the same model at a point).
        """
        lbx, ubx = self.lbx.copy(), self.ubx.copy()
        if fix_stroke is not None:
            uu = self.u_from_stroke(fix_stroke)
            if not (-1e-6 <= uu <= 1 + 1e-6):
                raise InvalidInput(f"stroke = {fix_stroke!r} m: outside the gripper's range", key="stroke")
            # pin the right finger only: the left one follows through the "centred" constraint (pinning
            # both would leave that constraint with a zero gradient, which IPOPT handles badly)
            lbx[0] = ubx[0] = min(max(uu, 0.0), 1.0)
        if fix_p0 is not None:
            lbx[3] = ubx[3] = fix_p0 / 1e3
        par = [
            self.mu if mu is None else mu,
            self.strain_allow if strain_allow is None else strain_allow,
            self.grasp_force_max if grasp_force_max is None else grasp_force_max,
        ]
        args: dict[str, Any] = {"lbx": lbx, "ubx": ubx, "lbg": self.lbg, "ubg": self.ubg, "p": par}
        opts_warm = warm and x0 is None and self._last is not None
        if x0 is not None:
            args["x0"] = x0
        elif opts_warm:
            assert self._last is not None
            args["x0"] = self._last["x"]
            args["lam_x0"] = self._last["lam_x"]
            args["lam_g0"] = self._last["lam_g"]
        else:
            mid = 0.5 * (self.valid_strokes[0] + self.valid_strokes[1])
            s_nom = min(self.stroke_from_u(1.0), mid) if fix_stroke is None else fix_stroke
            p_nom = self.p0_max if fix_p0 is None else fix_p0
            args["x0"] = self.initial_guess(max(s_nom, 1e-4), p_nom)
        xv, lam_x, lam_g, gv, success, st, dt = _run(self.warm_solver if opts_warm else self.solver, args)
        if success:
            self._last = {"x": xv, "lam_x": lam_x, "lam_g": lam_g}
        return self.solution_from(
            xv,
            lam_x,
            lam_g,
            gv,
            status=str(st.get("return_status")),
            success=success,
            iterations=int(st.get("iter_count", -1)),
            solve_s=dt,
            fixed=(fix_stroke is not None, fix_p0 is not None),
        )

    def solution_from(
        self,
        xv: np.ndarray,
        lam_x: np.ndarray,
        lam_g: np.ndarray,
        gv: np.ndarray,
        *,
        status: str,
        success: bool,
        iterations: int,
        solve_s: float,
        fixed: tuple[bool, bool] = (False, False),
        stroke: float | None = None,
        residual: float | None = None,
    ) -> NLPSolution:
        """An :class:`NLPSolution` from a primal-dual point of the full NLP (``stroke`` [m] if known, else by FK;
        ``residual`` the constraint violation if known, else from ``gv``)."""
        if residual is None:
            residual = float(np.max(np.concatenate([np.maximum(self.lbg - gv, 0), np.maximum(gv - self.ubg, 0), [0]])))
        viol = residual
        if stroke is None:
            stroke = float(self._outs(xv)[0])
        if "_core_outs_fast" not in self.__dict__:
            self._core_outs_fast = BufferedFunction(self._core_outs)
        kappa, nL, dL, nU, yM, th0, tilt = (float(v[0]) for v in self._core_outs_fast(xv[2:], stroke))
        fcr = self.sheet.f_cr
        binding = self._binding(xv, gv, lam_x, lam_g, fixed=fixed)
        return NLPSolution(
            status=status,
            success=success,
            stroke=stroke,
            joint_strokes=(float(xv[0] * self.stroke_limit), float(xv[1] * self.stroke_limit)),
            p0=float(xv[3] * 1e3),
            load=float(xv[2] * fcr),
            normal_force=nL * fcr,
            indentation=dL,
            curvature=kappa,
            strain=self.sheet.thickness * kappa / 2,
            grasp_force_smoothed=nU * fcr,
            deflection_loaded=yM * self.sheet.length,
            binding=binding,
            residual=viol,
            iterations=iterations,
            solve_s=solve_s,
            raw={"x": xv, "lam_x": lam_x, "lam_g": lam_g},
            end_angle=abs(th0),
            tilt=tilt,
        )

    def evaluate(self, stroke: float, p0: float, *, warm: bool = True) -> NLPSolution:
        """The resistible force of the same model at a given δ_dsp [m] and p0 [Pa] (max Q over the loaded
        state only; the kinematics is not involved). Warm-started from the previous evaluation."""
        lbx, ubx = self.lbx[2:].copy(), self.ubx[2:].copy()
        lbx[1] = ubx[1] = p0 / 1e3
        lbg, ubg = self.lbg[: self._n_core], self.ubg[: self._n_core]
        par = [stroke, self.mu, self.strain_allow, self.grasp_force_max]
        args: dict[str, Any] = {"lbx": lbx, "ubx": ubx, "lbg": lbg, "ubg": ubg, "p": par}
        use_warm = warm and self._eval_last is not None
        if use_warm:
            assert self._eval_last is not None
            args.update(x0=self._eval_last["x"], lam_x0=self._eval_last["lam_x"], lam_g0=self._eval_last["lam_g"])
        else:
            args["x0"] = self.initial_guess(max(stroke, 1e-4), p0)[2:]
        zv, lam_x, lam_g, gv, success, st, dt = _run(self.eval_warm_solver if use_warm else self.eval_solver, args)
        if success:
            self._eval_last = {"x": zv, "lam_x": lam_x, "lam_g": lam_g}
        viol = float(np.max(np.concatenate([np.maximum(lbg - gv, 0), np.maximum(gv - ubg, 0), [0.0]])))
        return self.solution_from(
            np.concatenate([[np.nan, np.nan], zv]),
            np.concatenate([[0.0, 0.0], lam_x]),
            np.concatenate([lam_g, [0.0] * 3]),
            np.concatenate([gv, [np.nan] * 3]),
            status=str(st.get("return_status")),
            success=success,
            iterations=int(st.get("iter_count", -1)),
            solve_s=dt,
            fixed=(True, True),
            stroke=stroke,
            residual=viol,
        )

    def _rows_named(self, name: str) -> list[int]:
        cache = self.__dict__.setdefault("_row_index", {})
        if name not in cache:
            cache[name] = [i for i, nm in enumerate(self.g_names) if nm == name]
        return cache[name]

    def _binding(self, xv, gv, lam_x, lam_g, fixed: tuple[bool, bool]) -> tuple[str, ...]:
        out: list[str] = []
        for name in (
            "friction_cone",
            "bending_strain",
            "end_angle",
            "grasp_force_max",
            "stroke_min",
            "stroke_max_valid",
        ):
            for i in self._rows_named(name):
                lo, hi = self.lbg[i], self.ubg[i]
                if (np.isfinite(hi) and gv[i] >= hi - _TOL) or (np.isfinite(lo) and gv[i] <= lo + _TOL):
                    if abs(lam_g[i]) > 1e-9:
                        out.append(name)
        if not fixed[0]:
            if xv[0] >= 1 - 1e-7 and abs(lam_x[0]) + abs(lam_x[1]) > 1e-9:
                out.append("stroke_max")
        if not fixed[1]:
            if xv[3] >= self.ubx[3] - 1e-7 and lam_x[3] > 1e-9:
                out.append("p0_max")
            if xv[3] <= self.lbx[3] + 1e-7 and lam_x[3] < -1e-9:
                out.append("p0_min")
        return tuple(dict.fromkeys(out))


def _run(solver: Any, args: dict[str, Any]) -> tuple:
    """One IPOPT call: x, λ_x, λ_g, g as flat arrays, success, stats, wall seconds."""
    t0 = time.perf_counter()
    sol = solver(**args)
    dt = time.perf_counter() - t0
    st = solver.stats()
    flat = [np.asarray(sol[k]).ravel() for k in ("x", "lam_x", "lam_g", "g")]
    return (*flat, bool(st.get("success", False)), st, dt)


def build_sheet_nlp(problem: Problem) -> SheetGraspNLP:
    """Build the NLP for a ``fluid-gripper`` / ``sheet-grasp`` problem (kinematics from ``gripper.model``)."""
    from graspopt.kinematics import load_model

    g, o, t = problem.gripper, problem.object, problem.task
    sheet = SheetProperties(o.length, o.width, o.thickness, o.youngs)
    tip = FluidFingertip(radius=g.fingertip_radius, p0=g.p0_max, bulk_modulus=t.bulk_modulus)
    model = load_model(g.model)
    return SheetGraspNLP(
        sheet,
        tip,
        model=model,
        stroke_max=g.stroke_max,
        p0_min=g.p0_min,
        p0_max=g.p0_max,
        mu=t.friction,
        strain_allow=t.strain_allow,
        grasp_force_max=g.grasp_force_max,
        intervals=t.intervals,
    )


def grid_search(nlp: SheetGraspNLP, strokes: np.ndarray, pressures: np.ndarray) -> dict[str, Any]:
    """Dense grid over (δ_dsp [m], p0 [Pa]) on the same model: at each point the NLP with both pinned.

    Returns ``{"load": (len(pressures), len(strokes)) array [N] (nan where infeasible), "best": (Q, δ, p0)}``.
    Each row is swept in stroke order, warm-started from its neighbour; a row stops at the first
    infeasible stroke after a feasible one (beyond it the unloaded sheet already exceeds ε_allow).
    """
    strokes = np.asarray(strokes, float)
    pressures = np.asarray(pressures, float)
    out = np.full((len(pressures), len(strokes)), np.nan)
    for i, p0 in enumerate(pressures):
        found = False
        for j, s in enumerate(strokes):
            try:
                sol = nlp.evaluate(float(s), float(p0), warm=found)
                if not sol.success and found:
                    sol = nlp.evaluate(float(s), float(p0), warm=False)
            except (SolverFailed, InvalidInput):
                continue
            if sol.success:
                out[i, j] = sol.load
                found = True
            elif found:
                # past the crease limit even without load: larger strokes bend the sheet more
                break
    k = np.nanargmax(out)
    i, j = np.unravel_index(k, out.shape)
    return {
        "load": out,
        "strokes": strokes,
        "pressures": pressures,
        "best": (float(out[i, j]), float(strokes[j]), float(pressures[i])),
    }
