"""A sheet pinched between two fingertips: grasp equilibrium and resistible force (bent-sheet paper).

Set-up (paper Sec. II-A, III-A): two opposing fingertips of the same kind press the two ends of a
sheet of length ``l0`` along the grasp axis. ``stroke`` δ_dsp [m] is the total approach of the
fingertips measured from first contact (the paper's "displacement of the fingertip", with the zero
"when the grasping force f_gr is zero"). It splits into

    δ_dsp = δ + 2 d(N) + N / k_ax                                           (paper: δ = δ_dsp − δ_dfm)

where δ is the sheet's end-shortening by bending, ``d(N)`` the indentation of *one* fingertip
under the grasp force N (both deform: δ_dfm = 2 d), and ``N / k_ax`` the sheet's axial
compression (k_ax = E w t / l0, which makes the rigid fingertip well-posed before buckling).

Fingertips (:mod:`graspopt.mechanics.sheet.tips`, re-exported here): rigid (ABS, d ≡ 0), elastic (silicone,
d = N / k), fluid (the oil bag with the membrane-wrap edge contact), each with its envelopment γ of the edge
(FE-measured): how far the edge's sliding limit V/N lies beyond μ.

Sheet laws (:func:`grasp_state`, ``law=``): ``"exact"`` — the pinned–pinned elastica (f_dis = 0,
conservative); ``"eq9"`` — the paper's eq. (9) with A(δ) from eq. (6) and the dissipative force
``f_dis``. Before buckling (N < f_cr) the sheet stays straight; on the loading path the state jumps
to the post-buckling branch when N reaches f_cr (with f_dis > 0 that is a snap: the force drops).

Resistible force (paper Sec. III): the largest load Q at the sheet's centre before an end contact
leaves its friction cone, with V = Q/2 the tangential and N the normal (grasp-axis) end force, the cone taken
about the contact normal tilted against the load by the tip's envelopment γ, β = −γ (FE-measured,
:mod:`graspopt.mechanics.sheet.tips`; :func:`~graspopt.mechanics.contact.edge_cone_margin`:
N sin β + V cos β ≤ μ (N cos β − V sin β), i.e. V/N ≤ tan(atan μ + γ); a rigid tip has γ = 0 and the grasp-axis
cone V ≤ μ N). The loaded sheet is the planar elastica, solved as a boundary-value problem on the half strip
(symmetry) with ``scipy.integrate.solve_bvp``::

    dθ/ds = −(N y + Q x / 2) / EI,   dx/ds = cos θ,   dy/ds = sin θ,         s ∈ [0, l0/2]
    x(0) = y(0) = 0,   θ(l0/2) = 0,   2 x(l0/2) = l0 − δ_dsp + 2 d(N) + N / k_ax

(the ends are pinned on the fingertips — the paper observes free rotation there — and held
tangentially by friction; the fingertip acts as a nonlinear spring along the grasp axis).

Interpretations (documented choices where the paper is silent):

- The load acts at the centre *in the direction of the bulge* (gravity on a sheet bent convex-down
  for placing, paper Fig. 1/16): the paper's Fig. 14 shows the grasp force *dropping* as the load
  grows "because the deflection of the sheet was increased by the external force, and the endpoints
  were displaced toward the centre" — which is this direction.
- The tip's normal spring acts along the grasp axis; the envelopment only tilts the friction cone (the edge's
  shift in its dent, a fraction of a millimetre in the FE, does not change the sheet's mechanics).
- Valid regime (:class:`Regime`): strokes 5–25 % of l0 (the paper's 5–25 mm), end rotation ≤ 60° at the limit,
  bending strain ≤ ε_allow.
- Before buckling the loaded straight sheet is a beam-column (the same BVP, smooth across f_cr).
- μ (nitrile rubber on PET) is not given in the paper; the default is 0.5.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import integrate, optimize

from graspopt.errors import InvalidInput, SolverFailed
from graspopt.mechanics.contact import edge_cone_margin
from graspopt.mechanics.sheet.strip import (
    SHORTENING_MAX,
    SheetProperties,
    deflection_eq6,
    elastica_from_m,
    elastica_from_shortening,
    force_ratio_eq9,
)
from graspopt.mechanics.sheet.tips import (
    DEFAULT_ELASTIC_STIFFNESS,
    ElasticFingertip,
    Fingertip,
    FluidSheetFingertip,
    RigidFingertip,
    VariableStiffnessFingertip,
    fingertip_named,
    paper_fingertips,
)

__all__ = [
    "Fingertip",
    "RigidFingertip",
    "ElasticFingertip",
    "FluidSheetFingertip",
    "VariableStiffnessFingertip",
    "paper_fingertips",
    "fingertip_named",
    "GraspState",
    "grasp_state",
    "grasp_curve",
    "buckling_stroke",
    "LoadedState",
    "loaded_state",
    "load_path",
    "ResistibleForce",
    "resistible_force",
    "Regime",
    "stroke_bounds",
    "STROKE_RATIO_MIN",
    "STROKE_RATIO_MAX",
    "END_ANGLE_MAX",
    "DEFAULT_FRICTION",
    "DEFAULT_ELASTIC_STIFFNESS",
]

DEFAULT_FRICTION = 0.5

SheetLaw = Literal["exact", "eq9"]


# --------------------------------------------------------------------------------------------
# unloaded grasp equilibrium
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class GraspState:
    """Equilibrium of the pinched sheet at a stroke, no external load [SI].

    ``force`` f_gr [N]; ``delta`` end-shortening by bending [m]; ``deflection`` midspan A [m];
    ``indentation`` per fingertip [m]; ``buckled``; ``m`` elastica parameter (0 if straight or
    eq. (9)); ``curvature`` the largest curvature [1/m].
    """

    stroke: float
    force: float
    delta: float
    deflection: float
    indentation: float
    buckled: bool
    m: float
    curvature: float


def _check_stroke(stroke: float, sheet: SheetProperties) -> float:
    s = float(stroke)
    if not (math.isfinite(s) and 0.0 <= s < SHORTENING_MAX * sheet.length):
        raise InvalidInput(
            f"stroke = {stroke!r} m: expected in [0, {SHORTENING_MAX * sheet.length:g}) m", key="stroke", value=stroke
        )
    return s


def _post_force(sheet: SheetProperties, delta: float, law: SheetLaw, f_dis: float) -> tuple[float, float, float, float]:
    """(force, deflection, m, curvature) on the post-buckling branch at end-shortening ``delta``."""
    l0 = sheet.length
    if law == "exact":
        el = elastica_from_shortening(delta / l0)
        return sheet.f_cr * el.load_ratio, el.deflection_ratio * l0, el.m, el.curvature_l0 / l0
    A = deflection_eq6(delta, l0)
    ratio = force_ratio_eq9(delta, l0)
    l = l0 - delta
    return (sheet.f_cr - f_dis) * ratio, A, 0.0, A * (math.pi / l) ** 2


def buckling_stroke(sheet: SheetProperties, tip: Fingertip) -> float:
    """Stroke δ_dsp [m] at which the grasp force reaches f_cr: 2 d(f_cr) + f_cr / k_ax."""
    f = sheet.f_cr
    return 2.0 * tip.indentation(f) + f / sheet.axial_stiffness


def grasp_state(
    sheet: SheetProperties, tip: Fingertip, stroke: float, *, law: SheetLaw = "exact", f_dis: float = 0.0
) -> GraspState:
    """Equilibrium on the loading path at stroke δ_dsp [m] (pre-buckling, or post-buckling past f_cr).

    Pre-buckling: δ_dsp = 2 d(N) + N / k_ax with N < f_cr. Post-buckling: δ_dsp = δ + 2 d(P(δ)) + P(δ)/k_ax
    with P the ``law`` (exact elastica, or eq. (9) with ``f_dis``), solved for δ by Brent's method.
    """
    s = _check_stroke(stroke, sheet)
    if law not in ("exact", "eq9"):
        raise InvalidInput(f"law = {law!r}: expected 'exact' or 'eq9'", key="law", value=law)
    if law == "exact":
        f_dis = 0.0
    elif not (0.0 <= f_dis < sheet.f_cr):
        raise InvalidInput(f"f_dis = {f_dis!r} N: expected in [0, f_cr = {sheet.f_cr:.6g}) N", key="f_dis")
    kax = sheet.axial_stiffness
    s_cr = buckling_stroke(sheet, tip)
    if s < s_cr:
        if tip.rigid:
            N = kax * s
        else:
            N = optimize.brentq(
                lambda f: 2.0 * tip.indentation(f) + f / kax - s, 0.0, sheet.f_cr, xtol=1e-15, rtol=1e-13
            )
        return GraspState(s, N, 0.0, 0.0, tip.indentation(N), False, 0.0, 0.0)

    def resid(delta: float) -> float:
        P = _post_force(sheet, delta, law, f_dis)[0]
        return delta + 2.0 * tip.indentation(P) + P / kax - s

    lo = 0.0
    if resid(lo) >= 0.0:  # exactly at the buckling stroke
        delta = 0.0
    else:
        delta = optimize.brentq(resid, lo, s, xtol=1e-15, rtol=1e-13)
    P, A, m, kappa = _post_force(sheet, delta, law, f_dis)
    return GraspState(s, P, delta, A, tip.indentation(P), True, m, kappa)


def grasp_curve(
    sheet: SheetProperties, tip: Fingertip, strokes: np.ndarray, *, law: SheetLaw = "exact", f_dis: float = 0.0
) -> dict[str, np.ndarray]:
    """f_gr(δ_dsp), δ(δ_dsp) and A(δ_dsp) over ``strokes`` [m] (paper Figs. 6, 8, 12).

    Returns arrays [SI] keyed ``stroke``, ``force``, ``delta``, ``deflection``, ``indentation``, ``buckled``.
    """
    states = [grasp_state(sheet, tip, float(s), law=law, f_dis=f_dis) for s in np.asarray(strokes, float)]
    return {
        "stroke": np.array([g.stroke for g in states]),
        "force": np.array([g.force for g in states]),
        "delta": np.array([g.delta for g in states]),
        "deflection": np.array([g.deflection for g in states]),
        "indentation": np.array([g.indentation for g in states]),
        "buckled": np.array([g.buckled for g in states]),
    }


# --------------------------------------------------------------------------------------------
# loaded sheet: the elastica boundary-value problem
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LoadedState:
    """Equilibrium of the pinched sheet under a central load ``load`` Q [N] at stroke δ_dsp [m].

    ``normal_force`` N [N] (grasp force at each end), ``tangential_force`` Q/2 [N];
    ``cone_margin`` the tilted-cone margin μ (N cos β − V sin β) − (N sin β + V cos β) [N] (μ N − Q/2 for a
    rigid tip); ``tilt`` β [rad] the contact normal's tilt towards the load (−γ, the tip's envelopment); ``end_angle`` θ(0) [rad]; ``deflection`` midspan y [m]; ``curvature`` the largest
    curvature |κ| (midspan) [1/m]; ``shape`` (s, x, y, θ) of the half strip, each (n,).
    """

    stroke: float
    load: float
    normal_force: float
    indentation: float
    deflection: float
    curvature: float
    cone_margin: float
    end_angle: float
    shape: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    bvp_max_residual: float
    tilt: float = 0.0

    @property
    def tangential_force(self) -> float:
        return 0.5 * self.load


class _BVP:
    """The half-strip elastica BVP, nondimensional: s̃ = s / l0 ∈ [0, ½], x̃ = x / l0, ỹ = y / l0,
    n = N / f_cr, q = Q / f_cr; dθ/ds̃ = −π² (n ỹ + q x̃ / 2).

    Unknown parameter: ``z`` = n for a rigid fingertip, else the indentation d / l0 (n = F(d) / f_cr).
    With ``critical=True`` the load is tied to the cone limit, q = 2 μ n.
    """

    def __init__(self, sheet: SheetProperties, tip: Fingertip, stroke: float, mu: float) -> None:
        self.sheet, self.tip, self.stroke, self.mu = sheet, tip, stroke, mu
        self.l0 = sheet.length
        self.fcr = sheet.f_cr
        self.kax = sheet.axial_stiffness

    def n_and_d(self, z: float) -> tuple[float, float]:
        if self.tip.rigid:
            return z, 0.0
        d = z * self.l0
        return self.tip.force(d) / self.fcr, d

    def z_from_n(self, n: float) -> float:
        return n if self.tip.rigid else self.tip.indentation(n * self.fcr) / self.l0

    def tilt(self, q: float, d: float) -> float:
        """The contact normal's tilt β [rad] towards the end load V = q f_cr / 2 at sliding (−γ, envelopment)."""
        return self.tip.tilt(0.5 * q * self.fcr, d)

    def cone(self, n: float, q: float, d: float) -> float:
        """Tilted-cone margin / f_cr (:func:`~graspopt.mechanics.contact.edge_cone_margin`), ≥ 0 inside."""
        return edge_cone_margin(n, 0.5 * q, self.tilt(q, d), self.mu)

    def solve(self, q: float | None, guess: tuple[np.ndarray, np.ndarray, float], tol: float = 1e-7):
        """Solve for load q (``None``: the cone-limit load, where the tilted cone's margin is 0, an extra
        unknown with its own boundary condition). ``guess``: (s̃ mesh, y (3, n), z)."""
        pi2 = math.pi**2
        critical = q is None

        def load(p) -> float:
            return float(p[1]) if critical else float(q)

        def fun(s, y, p):
            n = self.n_and_d(p[0])[0]
            th, x, yy = y
            return np.vstack([-pi2 * (n * yy + 0.5 * load(p) * x), np.cos(th), np.sin(th)])

        def bc(ya, yb, p):
            n, d = self.n_and_d(p[0])
            half = 0.5 * (1.0 - (self.stroke - 2.0 * d - n * self.fcr / self.kax) / self.l0)
            out = [ya[1], ya[2], yb[0], yb[1] - half]
            if critical:
                out.append(self.cone(n, load(p), d))
            return np.array(out)

        s0, y0, z0 = guess
        p0 = [z0]
        if critical:
            n0, d0 = self.n_and_d(z0)
            beta = self.tilt(2.0 * self.mu * n0, d0)
            p0.append(2.0 * n0 * math.tan(max(math.atan(self.mu) - beta, 0.05)))
        sol = integrate.solve_bvp(fun, bc, s0, y0, p=p0, tol=tol, max_nodes=20000)
        return sol, load

    def state(self, sol, load) -> LoadedState:
        n, d = self.n_and_d(float(sol.p[0]))
        q = load(sol.p)
        Q = q * self.fcr
        N = n * self.fcr
        s = sol.x * self.l0
        th, x, y = sol.y[0], sol.y[1] * self.l0, sol.y[2] * self.l0
        EI = self.sheet.bending_stiffness
        kappa = np.abs(N * y + 0.5 * Q * x) / EI
        res = float(np.max(sol.rms_residuals)) if sol.rms_residuals is not None else math.nan
        return LoadedState(
            stroke=self.stroke,
            load=Q,
            normal_force=N,
            indentation=d,
            deflection=float(y[-1]),
            curvature=float(np.max(kappa)),
            cone_margin=self.cone(n, q, d) * self.fcr,
            end_angle=float(th[0]),
            shape=(s, x, y, th),
            bvp_max_residual=res,
            tilt=self.tilt(q, d),
        )


def _initial_guess(bvp: _BVP, n_nodes: int = 41) -> tuple[np.ndarray, np.ndarray, float]:
    """The unloaded equilibrium as a BVP guess: the exact elastica if buckled, else a small bump."""
    g = grasp_state(bvp.sheet, bvp.tip, bvp.stroke)
    s = np.linspace(0.0, 0.5, n_nodes)
    if g.buckled and g.m > 1e-10:
        el = elastica_from_m(g.m)
        ss, x, y, th = el.shape(1.0, 2 * n_nodes - 1)
        y0 = np.vstack([th[:n_nodes], x[:n_nodes], y[:n_nodes]])
    else:
        amp = 1e-3
        y0 = np.vstack([amp * np.cos(2 * np.pi * s) * math.pi, s, amp * np.sin(2 * np.pi * s) / 2])
    n0 = g.force / bvp.fcr
    return s, y0, bvp.z_from_n(n0)


def loaded_state(
    sheet: SheetProperties,
    tip: Fingertip,
    stroke: float,
    load: float,
    *,
    mu: float = DEFAULT_FRICTION,
    guess: LoadedState | None = None,
) -> LoadedState:
    """Equilibrium under a central load ``load`` Q [N] at stroke δ_dsp [m] (elastica BVP, tol 1e-7)."""
    s = _check_stroke(stroke, sheet)
    if not (math.isfinite(load) and load >= 0):
        raise InvalidInput(f"load = {load!r} N: expected a finite load >= 0 N", key="load", value=load)
    bvp = _BVP(sheet, tip, s, mu)
    return _solve_with_continuation(bvp, load / sheet.f_cr, guess)


def _guess_from_state(bvp: _BVP, st: LoadedState) -> tuple[np.ndarray, np.ndarray, float]:
    s, x, y, th = st.shape
    l0 = bvp.l0
    return s / l0, np.vstack([th, x / l0, y / l0]), bvp.z_from_n(st.normal_force / bvp.fcr)


def _solve_with_continuation(bvp: _BVP, q: float | None, guess: LoadedState | None) -> LoadedState:
    """Solve the BVP at load ``q`` (``None``: the cone limit), first directly from ``guess`` (or the unloaded
    equilibrium), then, if that fails, by 8 load steps from the unloaded state towards ``q`` (for the cone
    limit towards 2 μ N0, an upper bound since N falls with the load), each warm-started, and a final solve."""
    start = _guess_from_state(bvp, guess) if guess is not None else _initial_guess(bvp)
    sol, load = bvp.solve(q, start)
    if sol.success and _physical(bvp, sol, load):
        return bvp.state(sol, load)
    cur = _initial_guess(bvp)
    q_end = q if q is not None else 2 * bvp.mu * grasp_state(bvp.sheet, bvp.tip, bvp.stroke).force / bvp.fcr
    for frac in np.linspace(0.0, 1.0, 9)[1:]:
        step, step_load = bvp.solve(frac * q_end, cur)
        if not (step.success and _physical(bvp, step, step_load)):
            break
        cur = _guess_from_state(bvp, bvp.state(step, step_load))
    sol, load = bvp.solve(q, cur)
    if sol.success and _physical(bvp, sol, load):
        return bvp.state(sol, load)
    raise SolverFailed(
        f"elastica BVP did not converge at stroke {bvp.stroke * 1e3:.4g} mm, load "
        f"{'cone limit' if q is None else f'{q * bvp.fcr:.4g} N'} ({sol.message}; or no compressive equilibrium)",
        status=str(sol.status),
    )


def _physical(bvp: _BVP, sol, load) -> bool:
    """First mode, bulging in +y, compressive grasp force, fingertip still in contact."""
    n, d = bvp.n_and_d(float(sol.p[0]))
    return bool(n > 0 and np.all(sol.y[2] >= -1e-9) and (bvp.tip.rigid or d > 0))


def load_path(
    sheet: SheetProperties, tip: Fingertip, stroke: float, loads: np.ndarray, *, mu: float = DEFAULT_FRICTION
) -> list[LoadedState]:
    """Equilibria along increasing central loads [N] (continuation, each solve warm-started).

    The path stops (the list is shorter than ``loads``) at the first load with no compressive
    equilibrium (N ≤ 0: the fingertips would have to pull).
    """
    out: list[LoadedState] = []
    prev: LoadedState | None = None
    for Q in np.asarray(loads, float):
        try:
            prev = loaded_state(sheet, tip, stroke, float(Q), mu=mu, guess=prev)
        except SolverFailed:
            break
        out.append(prev)
    return out


#: The valid regime of the edge-contact model, as fractions of l0 for the stroke (the paper tested δ_dsp = 5–25 mm
#: on its 100 mm sheet, Sec. III-A: Fig. 15's data) and as the sheet's end rotation at the cone limit.
STROKE_RATIO_MIN = 0.05
STROKE_RATIO_MAX = 0.25
#: 60°: just above the largest end rotation in the paper's tested range (rigid tip, 25 mm: 57.8° at the limit).
#: The edge-contact model (the edge loads the tip along the grasp axis, free rotation, paper Fig. 5) is
#: supported there; towards 75–90° the sheet's end lies along the tip face and the face, not the edge, bears.
END_ANGLE_MAX = math.radians(60.0)
DEFAULT_STRAIN_ALLOW = 0.01


@dataclass(frozen=True)
class Regime:
    """Which bounds of the valid regime a state meets: stroke in [5 %, 25 %] of l0, end rotation ≤ 60° at the
    limit, bending strain t κ_max / 2 ≤ ``strain_allow``. ``valid`` is all three."""

    stroke_ok: bool
    end_angle_ok: bool
    strain_ok: bool

    @property
    def valid(self) -> bool:
        return self.stroke_ok and self.end_angle_ok and self.strain_ok

    def violated(self) -> tuple[str, ...]:
        names = (("stroke", self.stroke_ok), ("end_angle", self.end_angle_ok), ("bending_strain", self.strain_ok))
        return tuple(n for n, ok in names if not ok)


def stroke_bounds(sheet: SheetProperties) -> tuple[float, float]:
    """[δ_min, δ_max] [m] of the valid regime (5–25 mm for the paper's 100 mm sheet)."""
    return STROKE_RATIO_MIN * sheet.length, STROKE_RATIO_MAX * sheet.length


@dataclass(frozen=True)
class ResistibleForce:
    """Resistible force at a stroke (paper Sec. III, Fig. 15) [SI].

    ``force`` f_rst [N]: the central load at which the end contact leaves its (tilted) friction cone;
    ``initial_grasp_force`` f_g0 [N]; ``critical_grasp_force`` N at the limit [N]; ``state``: the loaded
    equilibrium at the limit (its ``tilt`` β and ``end_angle``); ``strain`` t κ_max / 2 at the limit.
    """

    stroke: float
    force: float
    initial_grasp_force: float
    critical_grasp_force: float
    mu: float
    state: LoadedState
    strain: float = math.nan
    length: float = math.nan

    @property
    def end_angle(self) -> float:
        """|θ(0)| [rad], the sheet end's rotation at the limit."""
        return abs(self.state.end_angle)

    def regime(self, strain_allow: float = DEFAULT_STRAIN_ALLOW) -> Regime:
        lo, hi = STROKE_RATIO_MIN * self.length, STROKE_RATIO_MAX * self.length
        eps = 1e-12
        return Regime(
            stroke_ok=lo - eps <= self.stroke <= hi + eps,
            end_angle_ok=self.end_angle <= END_ANGLE_MAX + 1e-9,
            strain_ok=self.strain <= strain_allow * (1 + 1e-9),
        )


def resistible_force(
    sheet: SheetProperties, tip: Fingertip, stroke: float, *, mu: float = DEFAULT_FRICTION
) -> ResistibleForce:
    """The largest central load Q [N] before the end contacts leave their friction cones.

    The cone is about the contact normal tilted against the load by the tip's envelopment, β = −γ (module
    :mod:`graspopt.mechanics.sheet.tips`): N sin β + V cos β ≤ μ (N cos β − V sin β), V = Q/2. Solved directly as
    the BVP with Q an extra unknown and the cone's margin = 0 its extra condition, from the unloaded equilibrium,
    with load continuation as a fallback. The margin decreases along the load path (N falls as the load bends
    the sheet further), so this is the first exit from the cone.
    """
    s = _check_stroke(stroke, sheet)
    if not (math.isfinite(mu) and mu > 0):
        raise InvalidInput(f"mu = {mu!r}: expected a friction coefficient > 0", key="mu", value=mu)
    g0 = grasp_state(sheet, tip, s)
    if g0.force <= 0.0:
        raise InvalidInput(
            f"stroke = {s * 1e3:g} mm: no grasp force (the fingertips do not press the sheet)", key="stroke"
        )
    bvp = _BVP(sheet, tip, s, mu)
    st = _solve_with_continuation(bvp, None, None)
    strain = sheet.thickness * st.curvature / 2
    return ResistibleForce(s, st.load, g0.force, st.normal_force, mu, st, strain, sheet.length)
