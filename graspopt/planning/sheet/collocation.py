"""The sheet grasp's collocated mechanics in CasADi: the two half-strip elastica states, the fluid fingertips
on the sheet edges and the grasp's limits, as one SX function of the mechanics' variables (no kinematics).

:class:`~graspopt.planning.sheet.nlp.SheetGraspNLP` (the stroke from the gripper's kinematics, IPOPT) and
:class:`~graspopt.planning.sheet.warm.SheetWarmSolver` solve it; the formulation is written out in
:mod:`graspopt.planning.sheet.nlp`'s docstring. Also the CasADi building blocks both use: the fingertip's
edge-contact law written in ``casadi`` operations (:func:`edge_force`, :func:`edge_pressure`) and
:class:`BufferedFunction`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from graspopt.mechanics.contact import edge_cone_margin
from graspopt.mechanics.fluid_fingertip import DEFAULT_EDGE_WRAP, FluidFingertip
from graspopt.mechanics.sheet.strip import SheetProperties
from graspopt.mechanics.sheet.tips import ENVELOPMENT_C, envelopment_angle

__all__ = ["BufferedFunction", "SheetCollocation", "collocate", "edge_force", "edge_pressure", "Q_IMPERFECTION"]

Q_IMPERFECTION = 1e-4  # q_imp = Q_imp / f_cr of the unloaded state U


class BufferedFunction:
    """A CasADi Function called through its buffer interface (no argument conversion): ``f(*arrays)`` returns its
    outputs as numpy arrays, reused between calls (copy what you keep)."""

    def __init__(self, fn: ca.Function) -> None:
        self.fn = fn
        self._buf, self._eval = fn.buffer()
        self._args = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        self._res = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        for i, a in enumerate(self._args):
            self._buf.set_arg(i, memoryview(a))
        for i, r in enumerate(self._res):
            self._buf.set_res(i, memoryview(r))

    def __call__(self, *args: Any) -> list[np.ndarray]:
        for a, v in zip(self._args, args, strict=True):
            a[:] = v
        self._eval()
        return self._res


def _edge_terms(d: Any, tip: FluidFingertip, thickness: float, wrap: float) -> tuple[Any, Any]:
    """``(h, V)`` of a sheet edge sunk in by ``d`` [m]: the contact half-width h = √(2 r d − d²) [m] and the bag's
    displaced volume V = t S + 2 b (r S − 2h³/3) [m³], S = r² acos((r − d)/r) − (r − d) h, b = ``wrap``."""
    r = tip.radius
    h = ca.sqrt(2 * r * d - d**2)
    seg = r**2 * ca.acos((r - d) / r) - (r - d) * h
    return h, thickness * seg + 2 * wrap * (r * seg - 2.0 / 3.0 * h**3)


def edge_pressure(d: Any, p0: Any, tip: FluidFingertip, thickness: float, wrap: float = DEFAULT_EDGE_WRAP) -> Any:
    """Bag pressure p = p0 + K V(d) / V0 [Pa] with a sheet edge sunk in by ``d`` [m] (floats or CasADi symbols)."""
    _, vol = _edge_terms(d, tip, thickness, wrap)
    return p0 + tip.volume_stiffness * vol


def edge_force(d: Any, p0: Any, tip: FluidFingertip, thickness: float, wrap: float = DEFAULT_EDGE_WRAP) -> Any:
    """F [N] of a fluid fingertip with a sheet edge pressed in by ``d`` [m] at initial pressure ``p0`` [Pa].

    The same law as ``tip.force(d, SheetEdgeContact(thickness, wrap))`` (mechanics.fluid_fingertip, the
    membrane-wrap contact), written with ``casadi`` operations so it works on floats and on CasADi symbols
    (0 < d < r): F = (p0 + K V(d) / V0) A(d), A = 2h (t + 2 b d), V and h as in :func:`_edge_terms`.
    """
    h, vol = _edge_terms(d, tip, thickness, wrap)
    return (p0 + tip.volume_stiffness * vol) * 2 * h * (thickness + 2 * wrap * d)


@dataclass(frozen=True, eq=False)
class SheetCollocation:
    """The collocated mechanics (:func:`collocate`): ``core(z, stroke, par) -> g`` the constraints, ``outs(z, stroke)
    -> (κ_max [1/m], n_L, d_L [m], n_U, ỹ_L(½), θ_L(0), β)``; ``z`` = [q, p0 [kPa], state L, state U] with its
    bounds ``lbx``/``ubx``, ``lbg``/``ubg`` and one name per constraint row; ``slices[tag]`` where state ``tag``'s
    ``X``, ``Xm``, ``n``, ``d`` sit in the full NLP's x = [u (2); z]; ``stroke`` δ_dsp [m] and ``par`` (μ,
    ε_allow, grasp_force_max) the symbols; ``q`` the load Q / f_cr (the objective)."""

    core: ca.Function
    outs: ca.Function
    z: Any
    stroke: Any
    par: Any
    q: Any
    g: Any
    lbx: list[float]
    ubx: list[float]
    lbg: list[float]
    ubg: list[float]
    names: list[str]
    slices: dict[str, dict[str, slice]]


def collocate(
    sheet: SheetProperties, tip: FluidFingertip, *, p0_min: float, p0_max: float, intervals: int, end_angle_max: float
) -> SheetCollocation:
    """The two half-strip states (L loaded by q, U by q_imp) collocated by Hermite–Simpson on ``intervals``
    intervals, with the fingertips on the edges, the tilted friction cone, the end-angle, bending-strain and
    grasp-force limits (:mod:`graspopt.planning.sheet.nlp`'s formulation, all but the kinematics)."""
    l0, fcr, kax = sheet.length, sheet.f_cr, sheet.axial_stiffness
    t = sheet.thickness
    r = tip.radius
    M, h = int(intervals), 0.5 / int(intervals)
    pi2 = math.pi**2
    w = ca.SX.sym
    stroke = w("stroke")  # δ_dsp [m], fed by the caller (the gripper's kinematics, or a parameter)
    par = w("par", 3)  # mu, strain_allow, grasp_force_max
    mu_p, eps_p, fmax_p = par[0], par[1], par[2]
    p0k = w("p0k")  # p0 in kPa
    qv = w("q")  # load Q / f_cr (the objective)
    xs: list[ca.SX] = [qv, p0k]  # x = [u (2); z], z = [q, p0, state L, state U]
    lbx: list[float] = [0.0, p0_min / 1e3]
    ubx: list[float] = [50.0, p0_max / 1e3]
    g: list[ca.SX] = []
    lbg: list[float] = []
    ubg: list[float] = []
    names: list[str] = []

    def add(expr: ca.SX, lo: float, hi: float, name: str) -> None:
        n = expr.numel()
        g.append(ca.reshape(expr, n, 1))
        lbg.extend([lo] * n)
        ubg.extend([hi] * n)
        names.extend([name] * n)

    slices: dict[str, dict[str, slice]] = {}
    offset = 4

    def state(tag: str, q_load: ca.SX | float) -> dict[str, ca.SX]:
        nonlocal offset
        X = w(f"X{tag}", 3, M + 1)
        Xm = w(f"Xm{tag}", 3, M)
        n = w(f"n{tag}")
        dk = w(f"d{tag}")  # indentation / r
        sl = {}
        for var, lo, hi, key in (
            (X, [-1.0, -0.1, 0.0], [2.0, 0.6, 0.6], "X"),
            (Xm, [-1.0, -0.1, 0.0], [2.0, 0.6, 0.6], "Xm"),
        ):
            k = var.numel()
            sl[key] = slice(offset, offset + k)
            offset += k
            xs.append(ca.vec(var))
            cols = var.shape[1]
            lbx.extend(lo * cols)
            ubx.extend(hi * cols)
        sl["n"] = slice(offset, offset + 1)
        sl["d"] = slice(offset + 1, offset + 2)
        offset += 2
        xs.extend([n, dk])
        lbx.extend([1e-6, 1e-6])
        ubx.extend([50.0, 0.999])
        slices[tag] = sl

        def f(Z: ca.SX) -> ca.SX:
            return ca.vertcat(-pi2 * (n * Z[2, :] + 0.5 * q_load * Z[1, :]), ca.cos(Z[0, :]), ca.sin(Z[0, :]))

        F0, F1, Fm = f(X[:, :-1]), f(X[:, 1:]), f(Xm)
        add(Xm - 0.5 * (X[:, :-1] + X[:, 1:]) - h / 8 * (F0 - F1), 0.0, 0.0, f"collocation_{tag}")
        add(X[:, 1:] - X[:, :-1] - h / 6 * (F0 + 4 * Fm + F1), 0.0, 0.0, f"collocation_{tag}")
        d = dk * r
        add(X[1, 0], 0.0, 0.0, f"end_{tag}")
        add(X[2, 0], 0.0, 0.0, f"end_{tag}")
        add(X[0, M], 0.0, 0.0, f"symmetry_{tag}")
        add(2 * X[1, M] - (1 - (stroke - 2 * d - n * fcr / kax) / l0), 0.0, 0.0, f"closure_{tag}")
        add(edge_force(d, p0k * 1e3, tip, t) / fcr - n, 0.0, 0.0, f"fingertip_{tag}")
        return {"X": X, "n": n, "d": d}

    L = state("L", qv)
    U = state("U", Q_IMPERFECTION)
    kappa = pi2 * (L["n"] * L["X"][2, M] + 0.5 * qv * L["X"][1, M]) / l0  # [1/m]
    # the friction cone about the normal tilted against the load by the fluid tip's envelopment γ (FE-measured,
    # mechanics.sheet.tips): V/N ≤ tan(atan μ + γ), γ = c √(d / r)
    tilt = -envelopment_angle(ENVELOPMENT_C["fluid"], L["d"], r)
    add(-edge_cone_margin(L["n"], 0.5 * qv, tilt, mu_p), -ca.inf, 0.0, "friction_cone")
    add(L["X"][0, 0] / end_angle_max, -1.0, 1.0, "end_angle")
    add((t * kappa / 2) / eps_p - 1.0, -ca.inf, 0.0, "bending_strain")
    add(U["n"] * fcr / fmax_p - 1.0, -ca.inf, 0.0, "grasp_force_max")
    z = ca.vertcat(*xs)
    g_core = ca.vertcat(*g)
    core = ca.Function("sheet_core", [z, stroke, par], [g_core])
    outs = ca.Function("sheet_outs", [z, stroke], [kappa, L["n"], L["d"], U["n"], L["X"][2, M], L["X"][0, 0], tilt])
    return SheetCollocation(core, outs, z, stroke, par, qv, g_core, lbx, ubx, lbg, ubg, names, slices)
