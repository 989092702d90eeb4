"""The STU geometry study (kind ``stu-geometry``): its file sections and its evaluator.

``[design]`` (:class:`STUDesignSpec`), ``[settings]`` (:class:`STUSettingsSpec`) and ``[[objects]]``
(:class:`STUObjectSpec`) of a study file, and :class:`STUGeometryEvaluator`, which evaluates batches of
designs and writes the Pareto front and the optimised design (:mod:`graspopt.design.stu.optimize`).

The holding force (``[settings] method``):

- ``"statics"`` (the default): the planner's model, :mod:`graspopt.design.stu.statics`: the hand generated per
  design, finger statics, forces *and* moments, one grasp state for F1 and F2, ring cups, the formation check;
- ``"paper"``: a *screening model*, the paper's forces-only closed forms (11)-(18), vectorised
  (:mod:`graspopt.design.stu.geometry`): fast, optimistic (no moment balance, suction counted on every set);
- ``"socp"``: the same forces-only planar contacts with exact friction cones (:mod:`graspopt.design.stu.socp`),
  also a screening model.

The sizes and the size ratio are geometry (eqs. 2-5) in every method.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from graspopt.design.evaluator import Batch, Evaluator, Output, register_evaluator
from graspopt.design.stu.geometry import TABLE2, Array, Designs, closed_forms, pareto_front
from graspopt.design.stu.params import file_params, si_params
from graspopt.errors import InvalidInput
from graspopt.io.schema import Spec, flag, integer, quantity, spec, text
from graspopt.io.specs.grippers import ROOT_BEND_LENGTH_MM

__all__ = ["STUDesignSpec", "STUSettingsSpec", "STUObjectSpec", "STUGeometryEvaluator"]

log = logging.getLogger(__name__)

#: the holding-force methods of ``[settings] method`` and what each is (reported in the study's summary)
METHODS = {
    "statics": "the planner's model: finger statics, forces and moments, one grasp state, ring cups, the winding "
    "inside the friction cones and the grasp formed from the open hand; with the planner's simplifications "
    "lip_shear = false (the lips at rest at the formed reference) and skin_friction = false (a frictionless skin)",
    "paper": "screening model: the paper's forces-only closed forms (eqs. 11-18)",
    "socp": "screening model: forces-only planar contacts, exact friction cones (SOCP)",
}
#: old names of a method: the study file is refused with the new name
RENAMED = {"closed-form": "paper"}


@spec("study-design", "stu-geometry")
@dataclass(frozen=True)
class STUDesignSpec(Spec):
    """STU hand design parameters (paper 3, Tables 1–2). Defaults are Table 2; ranges are what the model
    accepts (a study's own bounds go in its ``[parameters]``)."""

    s: float = quantity("s_mm", "mm", lo=1, hi=300, default=35.0, doc="distance between finger roots")
    theta: float = quantity("theta_rad", "rad", lo=0.1, hi=3.1, default=2.093, doc="initial angle between fingers")
    length: float = quantity("length_mm", "mm", lo=10, hi=500, default=100.0, doc="finger length l")
    l_end: float = quantity("l_end_mm", "mm", lo=0.5, hi=200, default=18.0, doc="fingertip to nearest cup centre")
    root_bend_length: float = quantity(
        "root_bend_length_mm",
        "mm",
        lo=0.1,
        hi=200,
        default=ROOT_BEND_LENGTH_MM,
        doc="l_x2, root length that bends in SOHE (eq. 4); not in the paper, the one default (7 mm)",
    )
    cup_sets: int = integer("cup_sets", lo=1, hi=20, default=4, doc="cup sets per finger n (2 cups each)")
    cup_radius: float = quantity("cup_radius_mm", "mm", lo=0.5, hi=30, default=5.0, doc="suction cup radius")
    cup_pitch: float = quantity("cup_pitch_mm", "mm", lo=1, hi=200, default=16.0, doc="distance between cup sets")


@spec("study-settings", "stu-geometry")
@dataclass(frozen=True)
class STUSettingsSpec(Spec):
    """How STU designs are scored: vacuum, pushes, feasibility margins, the holding-force method."""

    vacuum: float = quantity(
        "vacuum_kpa", "kpa", lo=0, lo_open=True, hi=101.325, default=40.0, doc="vacuum magnitude P"
    )
    fn_max: float = quantity(
        "normal_force_max_n", "n", lo=0, hi=1000, default=5.0, doc="largest BOHE push per cup set (tendon)"
    )
    fn_max_sohe: float = quantity(
        "sohe_normal_force_max_n",
        "n",
        lo=0,
        hi=1000,
        default=0.0,
        doc="largest SOHE push per set (paper Sec. 4.2: ~0, tips touch)",
    )
    k_end: float = quantity(
        "l_end_min_cup_radii", None, lo=0, hi=10, default=1.0, doc="feasible if l_end >= this x cup radius"
    )
    k_pitch: float = quantity(
        "pitch_min_cup_radii", None, lo=0, hi=10, default=2.0, doc="feasible if cup pitch >= this x cup radius"
    )
    k_seal: float = quantity(
        "sohe_seal_min_cup_radii",
        None,
        lo=0,
        hi=10,
        default=0.79,
        doc="feasible if R^SOHE >= this x cup radius (Table 2 at the default l_x2: 3.99 mm / 5 mm, rounded down to 0.79)",
    )
    method: str = text(
        "method",
        choices=list(METHODS),
        default="statics",
        doc="holding force: 'statics' the planner's model (finger statics, full equilibrium); 'paper' the paper's "
        "closed forms and 'socp' planar contacts, both forces-only screening models",
    )
    formation: str = text(
        "formation",
        choices=["open-hand", "winding"],
        default="open-hand",
        doc="method = 'statics': 'open-hand' forms the grasp as the planner (closing from the open hand, cups that "
        "do not seal left out); 'winding' checks only the winding from the wrap (a simplification, faster)",
    )
    stop_at_zero_case: bool = flag(
        "stop_at_zero_case",
        default=False,
        doc="method = 'statics': a design's later sizes are not computed once one holds 0 N (its holding force is "
        "0 N either way; the skipped sizes' outputs are NaN)",
    )
    optimise: bool = flag("optimise", default=True, doc="run the CasADi + IPOPT design optimisation")
    front_max: int = integer("front_max", lo=1, hi=100000, default=40, doc="front points listed in the summary")
    validate_best: str = text(
        "validate_best",
        choices=["none", "binding", "all"],
        default="none",
        doc="plan the best design on every object and check it in MuJoCo (graspopt validate): at the size that binds its holding force, or all three",
    )


@spec("study-object", "stu-geometry")
@dataclass(frozen=True)
class STUObjectSpec(Spec):
    """An object surface of the set: its friction coefficient against the finger skin."""

    mu: float = quantity("mu", None, lo=0, lo_open=True, hi=5, doc="friction coefficient")
    name: str = text("name", default="object")


# ------------------------------------------------------------------ the evaluator


_OUTPUTS = (
    Output("size_ratio", "R_max^BOHE / R^SOHE (eqs. 2, 5)", "max"),
    Output("holding_force_n", "least max-min(F1, F2) over sizes and objects [N]", "max"),
    Output("r_max_bohe_mm", "eq. (2) [mm]"),
    Output(
        "r_max_bohe_hand_mm",
        "the hand's own R_max^BOHE, eq. (2) for the board's mid-plane less the skin (where method = 'statics' holds) [mm]",
    ),
    Output("r_min_bohe_mm", "eq. (3) [mm]"),
    Output("r_sohe_mm", "eq. (5) [mm]"),
    Output("hold_bohe_max_n", "holding at R_max^BOHE, least over objects [N]"),
    Output("hold_bohe_min_n", "holding at R_min^BOHE, least over objects [N]"),
    Output("hold_sohe_n", "holding at R^SOHE, least over objects [N]"),
    Output("feasible", "1 if the design meets the feasibility checks, else 0"),
    Output("why_0n_bohe_max", "method = 'statics': why R_max^BOHE holds 0 N (code of ZERO_REASONS; 0: it holds)"),
    Output("why_0n_bohe_min", "method = 'statics': why R_min^BOHE holds 0 N (code; 0: it holds)"),
    Output("why_0n_sohe", "method = 'statics': why R^SOHE holds 0 N (code; 0: it holds)"),
)
#: the per-size outputs and their label in the summary's ``zero_reasons``
_WHY = {"why_0n_bohe_max": "BOHE at R_max", "why_0n_bohe_min": "BOHE at R_min", "why_0n_sohe": "SOHE at R^SOHE"}


@register_evaluator
class STUGeometryEvaluator(Evaluator):
    """Size ratio and holding force of STU hand designs; the summary has the Pareto front, the best
    design beating Table 2 at no less holding force, and the CasADi + IPOPT optimised design."""

    kind = "stu-geometry"
    outputs = _OUTPUTS
    default_chunk = 200_000
    renamed_settings = {"method": RENAMED}

    def __init__(self, settings: Spec, objects: Sequence[Spec]) -> None:
        super().__init__(settings, objects)
        self.mus = [float(o.mu) for o in self.objects]  # type: ignore[attr-defined]
        self._socp: Any = None
        self.method = getattr(settings, "method", "statics")
        if self.method == "socp":
            from graspopt.design.stu.socp import SOCPHolding

            self._socp = SOCPHolding(settings, self.mus)
            self.default_chunk = 200
        elif self.method == "statics":
            from graspopt.design.stu.statics import StaticsHolding

            self._socp = StaticsHolding(settings, self.mus)
            self.default_chunk = 20

    @classmethod
    def check_study(cls, study: Any) -> None:
        if not study.objects:
            f = str(study.source) if study.source else None
            raise InvalidInput(
                f"{f + ': ' if f else ''}[[objects]]: missing; expected at least one object with mu",
                file=f,
                key="objects",
                expected="at least one [[objects]] table",
            )

    def closed(self, p: Mapping[str, Any], *, per_object: bool = False) -> Designs:
        """The closed forms of designs ``p`` with this study's settings (``per_object``: keep each object's cases)."""
        st: Any = self.settings
        return closed_forms(
            p,
            self.mus,
            vacuum=st.vacuum,
            fn_max=st.fn_max,
            fn_max_sohe=st.fn_max_sohe,
            k_end=st.k_end,
            k_pitch=st.k_pitch,
            k_seal=st.k_seal,
            per_object=per_object,
        )

    def evaluate(self, params: Mapping[str, NDArray[np.float64]]) -> Batch:
        d = self.closed(params)
        hold_cases = d.hold_cases
        holding = d.holding
        if self._socp is not None:
            if self.method == "statics":
                hold_cases = self._socp.cases(params, d, stop_at_zero=self.settings.stop_at_zero_case)  # type: ignore[attr-defined]
            else:
                hold_cases = self._socp.cases(params, d)
            flat = hold_cases.reshape(-1, len(holding))
            done = np.isfinite(flat).any(axis=0)  # (a case skipped after a 0 N one is NaN: the least is 0 N)
            holding = np.full(len(holding), np.nan)
            holding[done] = np.nanmin(flat[:, done], axis=0)
        feas = d.feasible
        nan = np.nan

        def f(x: Array) -> Array:
            return np.where(feas, x, nan)

        values = {
            "size_ratio": f(d.size_ratio),
            "holding_force_n": f(holding),
            "r_max_bohe_mm": d.r_max_bohe * 1e3,
            "r_max_bohe_hand_mm": (d.r_max_bohe - _skin_offset()) * 1e3,
            "r_min_bohe_mm": d.r_min_bohe * 1e3,
            "r_sohe_mm": d.r_sohe * 1e3,
            "hold_bohe_max_n": f(hold_cases[0].min(axis=0)),
            "hold_bohe_min_n": f(hold_cases[1].min(axis=0)),
            "hold_sohe_n": f(hold_cases[2].min(axis=0)),
            "feasible": feas.astype(float),
        }
        why = getattr(self._socp, "reasons", None) if self.method == "statics" else None
        for k, key in enumerate(_WHY):
            values[key] = np.full(len(feas), np.nan) if why is None else f(why[k])
        errors = [
            "" if ok else "InvalidInput: SOHE: the fingertips cannot meet (eq. 4 has no root for beta in (0, pi))"
            for ok in d.solvable
        ]
        return Batch(values, errors)

    def reference(self) -> dict[str, float]:
        """Table 2's hand scored like every design (file units)."""
        b = self.evaluate({k: np.array([v]) for k, v in TABLE2.items()})
        return {k: float(v[0]) for k, v in b.values.items()}

    def summarize(self, table: Any, study: Any) -> dict[str, Any]:
        st: Any = self.settings
        ref = self.reference()
        feasible = table.ok & (table["feasible"] == 1.0)
        ok = feasible & study.constraint_mask(table)
        ratio, hold = table["size_ratio"], table["holding_force_n"]
        ratio_m = np.where(ok, ratio, np.nan)
        hold_m = np.where(ok & (hold > 0), hold, np.nan)  # a design that holds nothing is on no front
        front = pareto_front(ratio_m, hold_m)
        tol = 1e-9
        hold_min = ref["holding_force_n"]
        for key, lo, _ in study.constraints:
            if key == "holding_force_n":
                hold_min = max(hold_min, lo)
        beats = ok & (hold >= hold_min - tol)
        i_best = table.best_index(*self.objective(study), mask=beats)
        out: dict[str, Any] = {
            "method": st.method,
            "model": METHODS[st.method]
            + (
                " (formation = 'winding': the closing from the open hand left out, a simplification)"
                if st.method == "statics" and st.formation != "open-hand"
                else ""
            ),
            "reference": {"design": "Table 2", "params": file_params(TABLE2), "outputs": ref},
            "n_feasible": int(feasible.sum()),
            "n_meeting_constraints": int(ok.sum()),
            "hold_min_n": hold_min,
            "n_infeasible": int((table.ok & (table["feasible"] == 0.0)).sum()),
            "front_size": int(front.size),
            "front": [
                {
                    "point": int(table.point[i]),
                    "size_ratio": float(ratio[i]),
                    "holding_force_n": float(hold[i]),
                    "params": table.row(int(i))["params"],
                }
                for i in _spread(front, st.front_max)
            ],
            "bounds": {a.key: [a.lo, a.hi] for a in study.axes},
        }
        if st.method == "statics":  # why sizes hold 0 N, over the feasible designs
            from graspopt.design.stu.statics import ZERO_REASONS

            out["zero_reasons"] = {
                label: {
                    ZERO_REASONS[int(c)]: int(np.sum(feasible & (table[key] == c)))
                    for c in sorted(ZERO_REASONS)
                    if c and np.any(feasible & (table[key] == c))
                }
                for key, label in _WHY.items()
            }
        if st.method != "paper":  # what the screening model says of the same designs
            out["paper_check"] = self._paper_check(ref, None if i_best is None else table.row(i_best))
        if i_best is None:
            out["best"] = None
            out["beats_table2"] = False
            i_h = table.best_index("holding_force_n", "max", mask=ok)
            out["verdict"] = (
                f"no design in the bounds holds at least {hold_min:.4g} N (Table 2: {ref['holding_force_n']:.4g} N)"
                + ("" if i_h is None else f"; the strongest holds {float(hold[i_h]):.4g} N")
            )
            return out
        best = table.row(i_best)
        out["best"] = best
        beat = float(ratio[i_best]) > ref["size_ratio"] * (1 + 1e-12)
        out["beats_table2"] = bool(beat)
        out["verdict"] = (
            f"best grid design: size ratio {float(ratio[i_best]):.4g} (Table 2: {ref['size_ratio']:.4g}) at "
            f"{float(hold[i_best]):.4g} N holding (Table 2: {ref['holding_force_n']:.4g} N)"
        )
        if st.optimise:
            from graspopt.design.stu.optimize import optimise_design

            try:
                opt = optimise_design(self, study, table, i_best, hold_min)
                out["optimised"] = opt
            except Exception as e:  # an optimiser failure must not lose the grid results
                log.warning("STU design optimisation failed: %s", e)
                out["optimised"] = {"status": "failed", "error": f"{type(e).__name__}: {e}"}
        if st.method == "paper":
            try:
                out["socp_check"] = self._socp_check(out)
            except Exception as e:  # the cross-check must not lose the grid results
                log.warning("STU SOCP cross-check failed: %s", e)
        if st.validate_best != "none":
            from graspopt.design.stu.validate_best import summary_validation

            out["best_validation"] = summary_validation(self, out, study, table)
        return out

    def _paper_check(self, ref: Mapping[str, float], best: Mapping[str, Any] | None) -> list[dict[str, Any]]:
        """Table 2 and the best grid design: this method's holding force next to the paper's forms' (a screening
        model: forces only, suction on every set)."""
        rows = []
        cands = [("Table 2", file_params(TABLE2), ref)]
        if best:
            cands.append(("best grid", best["params"], best["outputs"]))
        for label, fp, outs in cands:
            si = {k: np.array([v]) for k, v in si_params(fp).items()}
            d = self.closed(si)
            rows.append(
                {
                    "design": label,
                    "holding_force_n": float(outs["holding_force_n"]),
                    "paper_holding_n": float(d.holding[0]),
                    "paper_bohe_max_n": float(d.hold_cases[0].min()),
                    "paper_bohe_min_n": float(d.hold_cases[1].min()),
                    "paper_sohe_n": float(d.hold_cases[2].min()),
                }
            )
        return rows

    def _socp_check(self, summary: Mapping[str, Any]) -> list[dict[str, Any]]:
        """Table 2, the best grid design and the optimised design re-scored with the general model
        (the resistible-force SOCP with exact per-contact cones, :mod:`graspopt.design.stu.socp`)."""
        from graspopt.design.stu.socp import SOCPHolding

        h = SOCPHolding(self.settings, self.mus)
        rows = []
        cands = [("Table 2", summary["reference"]["params"]), ("best grid", (summary.get("best") or {}).get("params"))]
        opt = summary.get("optimised") or {}
        if opt.get("status") == "ok":
            cands.append(("optimised", opt["params"]))
        for label, fp in cands:
            if not fp:
                continue
            si = {k: np.array([v]) for k, v in si_params(fp).items()}
            d = self.closed(si)
            d.feasible[:] = True
            cases = h.cases(si, d)[:, 0, 0]
            rows.append(
                {
                    "design": label,
                    "size_ratio": float(d.size_ratio[0]),
                    "closed_form_holding_n": float(d.holding[0]),
                    "socp_holding_n": float(cases.min()),
                    "socp_bohe_max_n": float(cases[0]),
                    "socp_bohe_min_n": float(cases[1]),
                    "socp_sohe_n": float(cases[2]),
                }
            )
        return rows

    plot_files = ("pareto.png",)

    def plots(self, table: Any, summary: Mapping[str, Any], study: Any, out_dir: Path) -> list[Path]:
        from graspopt.design.plots import pareto_plot, save

        fig, _ = pareto_plot(table, summary)
        return [save(fig, Path(out_dir) / "pareto.png")]


def _skin_offset() -> float:
    """The skin surface's distance from the distal board's mid-plane [m] of the study's hands, half the board and the
    skin (:attr:`graspopt.kinematics.urdf.STUGeometry.skin_offset`, whose module would import Pinocchio) with the
    gripper's defaults: a design study varies the geometry, not the board or the skin."""
    from graspopt.io.specs.grippers import STUHandSpec

    spec = STUHandSpec()
    return spec.board_thickness / 2.0 + spec.skin_thickness


def _spread(idx: NDArray[np.int64], k: int) -> NDArray[np.int64]:
    """At most ``k`` of ``idx``, evenly spread, keeping both ends."""
    if idx.size <= k:
        return idx
    pick = np.unique(np.round(np.linspace(0, idx.size - 1, k)).astype(int))
    return idx[pick]
