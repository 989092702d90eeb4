"""Fluid-fingertip study: fingertip radius, initial pressure p0 and bulk modulus against the fragile-object set.

For every design and object the study runs the grasp as the controller would (paper 1, Sec. 3-4), on the
planner's own models: the fragile object of :func:`graspopt.mechanics.fragile.classes.object_named` in the
fragile-object plant on the FE-built block law (:class:`~graspopt.mechanics.fragile.block.BlockPlantModel`, its
ground-truth CP, where invasion gives way to the block's deformation, and its fracture point; ``contact_law =
"wrap"`` the older wrap law, :class:`~graspopt.mechanics.fragile.objects.FragilePlantModel`), a constant-speed approach simulated by
:func:`~graspopt.mechanics.fragile.objects.simulate_compression` (seeded sensor noise), the **system's**
detector on the sampled pressure (the fluid gripper's keys ``detector``, ``sp_beta``, ``cp_threshold_kpa`` with
the gripper's defaults, the task's ``baseline_s`` and ``min_samples``, run by :func:`graspopt.detection.detect`
exactly as :func:`graspopt.planning.planners.fragile.system_detector` configures it), and the stop at the
detected CP plus the overshoot the planner assumes (its sensor delay plus one sample period, at the approach
speed). It records, per object,

- the **margin** ``x_f - x_stop`` [mm] between the fracture point and the stop (negative: the stop came
  after the fracture; no CP detected: the stop never comes, margin ``-inf`` is recorded as NaN and the
  object counts as unsafe);
- the **early margin** ``x_stop - 0.8 x_cp`` [mm] (the planner's premature-stop rule,
  :data:`graspopt.planning.fragile.robust.EARLY_FRACTION`: paper 1 Fig. 16's unstable grasp);
- the **CP error** ``x_stop - x_cp`` [mm] of the detection;
- the **resistible force** at the stop ``2 mu F`` [N] (:meth:`FragilePlantModel.resistible_force`; 0 once
  fractured).

An object is grasped **safely** where both margins are positive (the planner's "at risk" rule, the other way
round). A design's outputs are the worst over the objects (least margins, least force, largest |CP error|)
and the number of objects grasped safely. The best design has the largest least resistible force among the
designs that grasp every object safely.

Noise: every (object, repeat) pair uses its own fixed seed, the same for every design (common random
numbers: designs are compared on the same noise).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from graspopt.design.evaluator import Batch, Evaluator, Output, register_evaluator
from graspopt.io.schema import Spec, _meta, integer, quantity, spec, text
from graspopt.io.specs.fluid_gripper import FluidGripperSpec
from graspopt.io.specs.fragile import FragileGraspSpec
from graspopt.planning.fragile.robust import EARLY_FRACTION  # a stop before 0.8 x the CP is premature

__all__ = ["FluidDesignSpec", "FluidSettingsSpec", "FluidObjectSpec", "FluidFingertipEvaluator", "grasp_outcome"]

_MATERIALS = ("gelatin", "soft_tofu", "sushi", "origami", "potato_chip")

# the system's detection settings are the fluid gripper's keys with its defaults, the window and samples the
# fragile-grasp task's: the study's detector is the one the planner and the controller run
_GRIPPER, _TASK = FluidGripperSpec(), FragileGraspSpec()
_LAWS = ("fe-block", "wrap")  # graspopt.mechanics.fragile.block.LAWS (imported lazily: the study loads light)
_DETECTORS = next(_meta(f).choices for f in FluidGripperSpec.__dataclass_fields__.values() if f.name == "detector")


@spec("study-design", "fluid-fingertip")
@dataclass(frozen=True)
class FluidDesignSpec(Spec):
    """Fluid fingertip design (paper 1, Sec. 2.1; :class:`graspopt.mechanics.fluid_fingertip.FluidFingertip`)."""

    radius: float = quantity("radius_mm", "mm", lo=2, hi=50, default=11.0, doc="bag radius (paper: 11 mm)")
    p0: float = quantity("p0_kpa", "kpa", lo=0, hi=100, default=3.0, doc="initial fluid pressure")
    bulk_modulus: float = quantity(
        "bulk_modulus_kpa", "kpa", lo=0.1, hi=2e6, default=13.0, doc="effective bulk modulus K (calibrated 13 kPa)"
    )


@spec("study-settings", "fluid-fingertip")
@dataclass(frozen=True)
class FluidSettingsSpec(Spec):
    """The approach and the detector (defaults: the ``fragile-grasp`` task's and the planner's 200 Hz)."""

    speed: float = quantity("approach_speed_mm_per_s", "mm_per_s", lo=0, lo_open=True, hi=100, default=2.0)
    start_gap: float = quantity("start_gap_mm", "mm", lo=0, hi=100, default=10.0)
    sample_rate: float = quantity("sample_rate_hz", "hz", lo=10, hi=100000, default=200.0)
    noise: float = quantity("noise_pa", "pa", lo=0, hi=1000, default=3.0, doc="sensor noise std")
    quantum: float = quantity("quantum_pa", "pa", lo=0, hi=1000, default=1.0, doc="sensor quantisation")
    repeats: int = integer("repeats", lo=1, hi=100, default=1, doc="noisy runs per object (worst counts)")
    seed: int = integer("seed", lo=0, hi=2**31 - 1, default=0)
    detector: str = text(
        "detector", choices=_DETECTORS, default=_GRIPPER.detector, doc="the system's CP test (the gripper's key)"
    )
    sp_beta: float = quantity(
        "sp_beta", None, lo=0, hi=100, default=_GRIPPER.sp_beta, doc="SP: p > mean + beta std (the gripper's key)"
    )
    cp_threshold: float = quantity(
        "cp_threshold_kpa",
        "kpa",
        lo=0,
        lo_open=True,
        hi=10,
        default=_GRIPPER.cp_threshold / 1e3,
        doc="the drmse test's threshold (the gripper's key; the other tests are scale-free)",
    )
    baseline: float = quantity("baseline_s", "s", lo=0, lo_open=True, hi=60, default=_TASK.baseline)
    min_samples: int = integer("min_samples", lo=5, hi=100000, default=_TASK.min_samples)
    contact_law: str = text(
        "contact_law",
        choices=_LAWS,
        default="fe-block",
        doc="the object's contact law: fe-block (the FE-built block law, the planner's object model) or wrap "
        "(the older wrap law, a named simplification)",
    )


@spec("study-object", "fluid-fingertip")
@dataclass(frozen=True)
class FluidObjectSpec(Spec):
    """A fragile object of the built-in set (:data:`graspopt.mechanics.fragile.classes.PAPER_OBJECTS`, mirrored by problems/*.toml)."""

    material: str = text("material", choices=_MATERIALS)
    name: str = text("name", default="")


def detector_config(st: Any) -> Any:
    """The system's :class:`~graspopt.detection.DetectorConfig` from the study's settings, built as
    :func:`graspopt.planning.planners.fragile.system_detector` builds it from a gripper and a task."""
    from graspopt.detection import DetectorConfig

    return DetectorConfig(
        beta=st.sp_beta, threshold=st.cp_threshold, baseline=st.baseline, min_samples=st.min_samples, method=st.detector
    )


def stop_overshoot(st: Any) -> float:
    """[m] the fingertip's travel between the detected CP and the stop: the planner's sensor delay plus one
    sample period at the approach speed (:func:`graspopt.planning.planners.fragile.plan_fragile`)."""
    from graspopt.planning.planners.fragile import SENSOR_DELAY

    return st.speed * (SENSOR_DELAY + 1.0 / st.sample_rate)


def grasp_outcome(radius: float, p0: float, bulk_modulus: float, obj: Any, st: Any, seed: int) -> dict[str, float]:
    """One simulated approach + detection + stop (SI in, SI out): ``stop``, ``cp``, ``fracture`` [m],
    ``force`` [N] (resistible at the stop), ``detected`` (1/0)."""
    from graspopt.detection import detect
    from graspopt.mechanics.fluid_fingertip import FluidFingertip
    from graspopt.mechanics.fragile.block import plant_model
    from graspopt.mechanics.fragile.objects import simulate_compression

    model = plant_model(obj, FluidFingertip(radius=radius, p0=p0, bulk_modulus=bulk_modulus), law=st.contact_law)
    comp = simulate_compression(
        model,
        speed=st.speed,
        start_gap=max(st.start_gap, st.baseline * st.speed * 1.5),  # a full baseline window before contact
        sample_rate=st.sample_rate,
        noise=st.noise,
        quantum=st.quantum,
        seed=seed,
    )
    det = detect(comp.t, comp.pressure, detector_config(st), method="blocked")
    out = {"cp": comp.cp_distance, "fracture": comp.fracture_distance, "stop": math.nan, "force": 0.0, "detected": 0.0}
    if det.cp_time is not None:
        x = float(np.interp(det.cp_time, comp.t, comp.x)) + stop_overshoot(st)
        out["stop"] = x
        out["detected"] = 1.0
        out["force"] = float(model.resistible_force(np.array([x]), comp.fracture_distance)[0])
    return out


_OUTPUTS = (
    Output("force_min_n", "least resistible force at the stop over objects [N]", "max"),
    Output("margin_min_mm", "least fracture - stop distance over objects [mm]", "max"),
    Output("early_margin_min_mm", "least stop - 0.8 x CP distance over objects [mm] (premature below 0)", "max"),
    Output("cp_error_max_mm", "largest |stop - true CP| over objects [mm]", "min"),
    Output("n_safe", "objects detected and stopped before fracture, not before 0.8 x CP"),
    Output("n_objects", "objects x repeats"),
)


@register_evaluator
class FluidFingertipEvaluator(Evaluator):
    """Fluid fingertip designs against the fragile-object set (one simulated grasp per object and repeat)."""

    kind = "fluid-fingertip"
    outputs = _OUTPUTS
    default_chunk = 4

    def __init__(self, settings: Spec, objects: Sequence[Spec]) -> None:
        from graspopt.mechanics.fragile.classes import object_named

        super().__init__(settings, objects)
        self.objs = [object_named(o.material) for o in self.objects]  # type: ignore[attr-defined]

    @classmethod
    def check_study(cls, study: Any) -> None:
        from graspopt.errors import InvalidInput

        if not study.objects:
            f = str(study.source) if study.source else None
            raise InvalidInput(
                f"{f + ': ' if f else ''}[[objects]]: missing; expected at least one object with material",
                file=f,
                key="objects",
            )

    def per_object(self, radius: float, p0: float, k: float) -> list[dict[str, float]]:
        """Outcomes (SI) per object and repeat for one design."""
        st: Any = self.settings
        out = []
        for j, obj in enumerate(self.objs):
            for r in range(st.repeats):
                o = grasp_outcome(radius, p0, k, obj, st, seed=st.seed + 1000 * j + r)
                o["object"] = self.objects[j].material  # type: ignore[attr-defined,assignment]
                out.append(o)
        return out

    def evaluate(self, params: Mapping[str, NDArray[np.float64]]) -> Batch:
        n = len(params["radius"])
        keys = [o.key for o in self.outputs]
        vals = {k: np.full(n, np.nan) for k in keys}
        errors = [""] * n
        for i in range(n):
            try:
                res = self.per_object(
                    float(params["radius"][i]), float(params["p0"][i]), float(params["bulk_modulus"][i])
                )
            except Exception as e:  # one bad design (e.g. a fingertip spec out of range) fails alone
                errors[i] = f"{type(e).__name__}: {e}"
                continue
            margin = [r["fracture"] - r["stop"] if r["detected"] else -math.inf for r in res]
            early = [r["stop"] - EARLY_FRACTION * r["cp"] if r["detected"] else -math.inf for r in res]
            safe = [m > 0 and e > 0 for m, e in zip(margin, early, strict=True)]
            vals["force_min_n"][i] = min(r["force"] for r in res)
            mm = min(margin)
            vals["margin_min_mm"][i] = mm * 1e3 if math.isfinite(mm) else np.nan
            me = min(early)
            vals["early_margin_min_mm"][i] = me * 1e3 if math.isfinite(me) else np.nan
            errs = [abs(r["stop"] - r["cp"]) for r in res if r["detected"]]
            vals["cp_error_max_mm"][i] = max(errs) * 1e3 if len(errs) == len(res) else np.nan
            vals["n_safe"][i] = float(sum(safe))
            vals["n_objects"][i] = float(len(res))
        return Batch(vals, errors)

    def summarize(self, table: Any, study: Any) -> dict[str, Any]:
        st: Any = self.settings
        all_safe = table.ok & (table["n_safe"] == table["n_objects"]) & study.constraint_mask(table)
        i = table.best_index(*self.objective(study), mask=all_safe)
        out: dict[str, Any] = {
            "n_all_safe": int(all_safe.sum()),
            "detector": st.detector,
            "contact_law": st.contact_law,
        }
        if i is None:
            out["best"] = None
            out["verdict"] = "no design grasps every object before its fracture"
            return out
        best = table.row(i)
        out["best"] = best
        p = best["params"]
        res = self.per_object(p["radius_mm"] * 1e-3, p["p0_kpa"] * 1e3, p["bulk_modulus_kpa"] * 1e3)
        out["best_per_object"] = [
            {
                "object": r["object"],
                "cp_mm": r["cp"] * 1e3,
                "stop_mm": r["stop"] * 1e3,
                "fracture_mm": r["fracture"] * 1e3,
                "margin_mm": (r["fracture"] - r["stop"]) * 1e3,
                "early_margin_mm": (r["stop"] - EARLY_FRACTION * r["cp"]) * 1e3,
                "force_n": r["force"],
            }
            for r in res
        ]
        out["verdict"] = (
            f"{int(all_safe.sum())}/{len(table)} designs grasp every object safely; best least resistible force "
            f"{best['outputs']['force_min_n']:.3g} N at margin {best['outputs']['margin_min_mm']:.3g} mm "
            f"(detector {st.detector})"
        )
        return out

    plot_files = ("fluid_force_map.png", "fluid_margin_map.png")

    def plots(self, table: Any, summary: Mapping[str, Any], study: Any, out_dir: Path) -> list[Path]:
        from graspopt.design.plots import map_plot, save

        ok = table.ok
        radii = np.unique(table["radius_mm"][ok])
        paths = []
        for key, label, name in (
            ("force_min_n", "least resistible force at the stop [N]", "fluid_force_map.png"),
            ("margin_min_mm", "least margin fracture - stop [mm]", "fluid_margin_map.png"),
        ):
            panels = [(f"radius {r:g} mm", ok & (table["radius_mm"] == r)) for r in radii]
            fig, _ = map_plot(
                table["p0_kpa"],
                table["bulk_modulus_kpa"],
                table[key],
                xlabel="p0 [kPa]",
                ylabel="bulk modulus K [MPa]",
                zlabel=label,
                panels=panels,
            )
            paths.append(save(fig, Path(out_dir) / name))
        return paths
