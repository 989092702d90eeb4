"""Study files (TOML) → :class:`Study`: which evaluator, the design space, the object set, the settings.

File layout (``problems/studies/*.toml``)::

    name = "STU geometry"          # optional, defaults to the file stem
    description = "..."            # optional
    kind = "stu-geometry"          # the evaluator: stu-geometry | fluid-fingertip | sheet-stiffness

    [parameters]                   # the design space; every key is a key of the kind's design spec
    s_mm = 35                      # a number: fixed
    cup_sets = [2, 3, 4]           # a list: these values
    theta_rad = { lo = 1.6, hi = 2.8, n = 13 }      # n values evenly spaced, both ends included
    l_end_mm = { lo = 8, hi = 30, step = 2 }        # lo, lo + step, ... up to hi (inclusive)

    [settings]                     # evaluation settings of the kind (a validated spec; defaults apply)
    vacuum_kpa = 40

    [[objects]]                    # the object set (each a validated spec of the kind)
    name = "polyethylene"
    mu = 0.5

    [objectives]                   # optional: which output picks ``best`` (default: the kind's)
    best = "size_ratio"
    sense = "max"

    [constraints]                  # optional: bounds on outputs a ``best`` / front design must meet
    holding_force_n = { min = 4.0 }

    [run]                          # optional: how points are drawn and batched
    sampling = "grid"              # "grid" (the full product) or "random" (``samples`` uniform draws)
    samples = 1000
    seed = 0
    chunk_size = 0                 # points per task; 0 lets the evaluator choose

Design-space keys left out of ``[parameters]`` take the design spec's default. ``[objectives]`` and
``[constraints]`` only select among computed points (they are not part of the fingerprint, so changing
them re-summarises a finished study without recomputing it). Every value (numbers,
list elements, ``lo``/``hi``) is checked against the key's range and unit from the spec; a bad key or
value raises :class:`~graspopt.errors.InvalidInput` whose message names the file, the key, the value and
what was expected (the CLI exits 2).
"""

from __future__ import annotations

import hashlib
import importlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, cast

from graspopt.design.evaluator import STUDY_KINDS, evaluator_class
from graspopt.errors import InvalidInput
from graspopt.io.problem import read_toml
from graspopt.io.schema import Spec, _check_file_value, _meta, integer, parse_spec, spec, spec_class, text

__all__ = [
    "Study",
    "ParameterAxis",
    "RunSpec",
    "STUDY_KINDS",
    "load_study",
    "parse_study",
    "design_fields",
    "study_settings",
]

#: spec sections a study kind registers (``@spec(section, kind)``).
DESIGN = "study-design"
SETTINGS = "study-settings"
OBJECT = "study-object"

_TOP_KEYS = {"name", "description", "kind", "parameters", "settings", "objects", "run", "objectives", "constraints"}


@spec("study-run", "run")
@dataclass(frozen=True)
class RunSpec(Spec):
    """How a study draws its points and batches them into tasks."""

    sampling: str = text("sampling", choices=["grid", "random"], default="grid", doc="full product or random draws")
    samples: int = integer("samples", lo=1, hi=100_000_000, default=1000, doc="number of random draws")
    seed: int = integer("seed", lo=0, hi=2**32 - 1, default=0, doc="seed of the random draws")
    chunk_size: int = integer("chunk_size", lo=0, hi=10_000_000, default=0, doc="points per task (0: evaluator's)")


@dataclass(frozen=True)
class ParameterAxis:
    """One design parameter: its file key, unit, and the values to visit (in the file unit).

    ``values`` is a tuple of file-unit numbers (the grid). For random sampling ``lo``/``hi`` bound a
    uniform draw when the axis is a range; a list axis draws from its values.
    ``scale`` converts file unit to SI (``si = value * scale``).
    """

    key: str
    unit: str | None
    scale: float
    values: tuple[float, ...]
    is_range: bool = False
    lo: float | None = None
    hi: float | None = None
    integer: bool = False

    @property
    def fixed(self) -> bool:
        return len(self.values) == 1


@dataclass(frozen=True)
class Study:
    """A validated study. ``axes`` are in file-key order of the design spec; all values file units.

    ``settings`` and ``objects`` are specs (SI inside). ``source`` is the file it came from.
    """

    name: str
    kind: str
    axes: tuple[ParameterAxis, ...]
    settings: Spec
    objects: tuple[Spec, ...]
    run: RunSpec
    description: str = ""
    source: Path | None = None
    objective: tuple[str, str] | None = None
    constraints: tuple[tuple[str, float, float], ...] = ()
    raw: Mapping[str, Any] = field(default_factory=dict, compare=False, repr=False)

    def constraint_mask(self, table: Any) -> Any:
        """Rows of ``table`` that meet every ``[constraints]`` bound (NaN fails)."""
        import numpy as np

        m = np.ones(len(table), dtype=bool)
        for key, lo, hi in self.constraints:
            v = table[key]
            with np.errstate(invalid="ignore"):
                m &= (v >= lo) & (v <= hi)
        return m

    @property
    def keys(self) -> tuple[str, ...]:
        """Design-parameter file keys, in the design spec's order."""
        return tuple(a.key for a in self.axes)

    def fingerprint(self) -> str:
        """SHA-256 of what determines the results (kind, graspopt version, axes, settings, objects, sampling;
        not the name, objectives, constraints or chunking). A results directory written for another
        fingerprint is not resumed."""
        payload = {
            "kind": self.kind,
            "version": _version(),
            "axes": [[a.key, list(a.values), a.is_range, a.lo, a.hi] for a in self.axes],
            "settings": self.settings.to_file_dict(),
            "objects": [o.to_file_dict() for o in self.objects],
            "sampling": [self.run.sampling, self.run.samples if self.run.sampling == "random" else 0, self.run.seed],
        }
        return hashlib.sha256(json.dumps(payload, sort_keys=True, default=repr).encode()).hexdigest()

    def evaluator(self):
        """Build this study's evaluator (see :mod:`graspopt.design.evaluator`)."""
        return evaluator_class(self.kind)(self.settings, self.objects)


def _version() -> str:
    from graspopt import __version__

    return __version__


def _import_kind(kind: str, file: str | None) -> None:
    head = f"{file}: " if file else ""
    if kind not in STUDY_KINDS:
        raise InvalidInput(
            f"{head}kind = {kind!r}: expected one of {', '.join(repr(k) for k in sorted(STUDY_KINDS))}",
            file=file,
            key="kind",
            value=kind,
            expected=", ".join(sorted(STUDY_KINDS)),
        )
    importlib.import_module(STUDY_KINDS[kind])


def _check_renamed(kind: str, table: Any, file: str | None) -> None:
    """Refuse a ``[settings]`` value the kind has renamed (:attr:`Evaluator.renamed_settings`), naming the new one."""
    if not isinstance(table, Mapping):
        return
    for key, names in evaluator_class(kind).renamed_settings.items():
        old = table.get(key)
        if isinstance(old, str) and old in names:
            head = f"{file}: " if file else ""
            raise InvalidInput(
                f"{head}[settings] {key} = {old!r}: renamed; expected {names[old]!r} for the same model",
                file=file,
                key=key,
                value=old,
                expected=repr(names[old]),
            )


def study_settings(kind: str, table: Mapping[str, Any] | None = None) -> Any:
    """The ``[settings]`` spec of study ``kind`` from ``table`` (defaults where keys are missing), with the
    kind's module imported first: what scripts and benches use instead of ``parse_spec`` on a kind that
    may not be registered yet."""
    _import_kind(kind, None)
    return parse_spec(SETTINGS, dict(table or {}), kind=kind)


def design_fields(kind: str) -> dict[str, Any]:
    """File key → dataclass field of the kind's design spec."""
    _import_kind(kind, None)
    cls = spec_class(DESIGN, kind)
    return {_meta(f).key: f for f in fields(cls) if "graspopt" in f.metadata}  # type: ignore[arg-type]


def _axis(key: str, f: Any, raw: Any, file: str | None) -> ParameterAxis:
    """Validate one ``[parameters]`` entry against its spec field."""
    m = _meta(f)
    head = f"{file}: " if file else ""
    where = f"[parameters] {key}"
    if m.kind not in ("quantity", "integer"):
        raise InvalidInput(
            f"{head}{where}: a {m.kind} cannot be swept; expected a number key", file=file, key=key, value=raw
        )
    is_int = m.kind == "integer"

    def check(v: Any, what: str = "") -> float:
        try:
            si = _check_file_value(m, v, f"{where}{what}", file)
        except InvalidInput as e:
            raise InvalidInput(f"{head}{e}", file=file, key=key, value=v, expected=e.expected) from None
        return float(si) if is_int else float(v)

    if isinstance(raw, Mapping):
        allowed = {"lo", "hi", "n", "step"}
        unknown = [k for k in raw if k not in allowed]
        if unknown:
            raise InvalidInput(
                f"{head}{where}.{unknown[0]}: unknown key; expected lo, hi and one of n, step",
                file=file,
                key=f"{key}.{unknown[0]}",
                value=raw[unknown[0]],
                expected="lo, hi, n or step",
            )
        for k in ("lo", "hi"):
            if k not in raw:
                raise InvalidInput(
                    f"{head}{where}.{k}: missing key; expected {m.expected()}",
                    file=file,
                    key=f"{key}.{k}",
                    expected=m.expected(),
                )
        lo = check(raw["lo"], ".lo")
        hi = check(raw["hi"], ".hi")
        if not lo <= hi:
            raise InvalidInput(
                f"{head}{where}: lo = {raw['lo']} > hi = {raw['hi']}; expected lo <= hi",
                file=file,
                key=key,
                value=dict(raw),
                expected="lo <= hi",
            )
        if ("n" in raw) == ("step" in raw):
            raise InvalidInput(
                f"{head}{where}: expected exactly one of n (number of values) or step",
                file=file,
                key=key,
                value=dict(raw),
                expected="one of n, step",
            )
        if "n" in raw:
            n = raw["n"]
            if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 10_000_000:
                raise InvalidInput(
                    f"{head}{where}.n = {n!r}: expected an integer in [1, 1e7]",
                    file=file,
                    key=f"{key}.n",
                    value=n,
                    expected="an integer in [1, 1e7]",
                )
            if n == 1:
                vals = [lo]
            else:
                vals = [lo + (hi - lo) * i / (n - 1) for i in range(n)]
                vals[-1] = hi
        else:
            step = raw["step"]
            if isinstance(step, bool) or not isinstance(step, int | float) or not (math.isfinite(step) and step > 0):
                raise InvalidInput(
                    f"{head}{where}.step = {step!r}: expected a number > 0",
                    file=file,
                    key=f"{key}.step",
                    value=step,
                    expected="a number > 0",
                )
            count = int(math.floor((hi - lo) / step * (1 + 1e-12))) + 1
            if count > 10_000_000:
                raise InvalidInput(
                    f"{head}{where}.step = {step}: {count} values; expected at most 1e7",
                    file=file,
                    key=f"{key}.step",
                    value=step,
                )
            vals = [lo + i * step for i in range(count)]
        if is_int:
            vals = sorted({int(round(v)) for v in vals})
        return ParameterAxis(key, m.unit, m.scale, tuple(float(v) for v in vals), True, lo, hi, is_int)
    if isinstance(raw, list):
        if not raw:
            raise InvalidInput(
                f"{head}{where} = []: expected at least one value ({m.expected()})",
                file=file,
                key=key,
                value=raw,
                expected=m.expected(),
            )
        vals = [check(v, f"[{i}]") for i, v in enumerate(raw)]
        if len(set(vals)) != len(vals):
            raise InvalidInput(f"{head}{where} = {raw}: expected distinct values", file=file, key=key, value=raw)
        return ParameterAxis(key, m.unit, m.scale, tuple(vals), False, min(vals), max(vals), is_int)
    v = check(raw)
    return ParameterAxis(key, m.unit, m.scale, (v,), False, v, v, is_int)


def parse_study(data: Mapping[str, Any], *, file: str | None = None, name: str | None = None) -> Study:
    """Validate a study given as a dict (the parsed TOML)."""
    head = f"{file}: " if file else ""
    unknown = [k for k in data if k not in _TOP_KEYS]
    if unknown:
        raise InvalidInput(
            f"{head}{unknown[0]}: unknown top-level key; expected one of {', '.join(sorted(_TOP_KEYS))}",
            file=file,
            key=unknown[0],
            value=data[unknown[0]],
            expected=", ".join(sorted(_TOP_KEYS)),
        )
    for k in ("name", "description"):
        if k in data and not isinstance(data[k], str):
            raise InvalidInput(f"{head}{k} = {data[k]!r}: expected a string", file=file, key=k, value=data[k])
    if "kind" not in data:
        raise InvalidInput(
            f"{head}kind: missing key; expected one of {', '.join(sorted(STUDY_KINDS))}", file=file, key="kind"
        )
    kind = data["kind"]
    if not isinstance(kind, str):
        raise InvalidInput(f"{head}kind = {kind!r}: expected a string", file=file, key="kind", value=kind)
    _import_kind(kind, file)

    # design space
    params = data.get("parameters", {})
    if not isinstance(params, Mapping):
        raise InvalidInput(f"{head}[parameters]: expected a table", file=file, key="parameters", value=params)
    by_key = design_fields(kind)
    bad = [k for k in params if k not in by_key]
    if bad:
        raise InvalidInput(
            f"{head}[parameters] {bad[0]}: unknown design parameter for kind {kind!r}; expected one of "
            f"{', '.join(by_key)}",
            file=file,
            key=bad[0],
            value=params[bad[0]],
            expected=", ".join(by_key),
        )
    axes = []
    for key, f in by_key.items():
        if key in params:
            axes.append(_axis(key, f, params[key], file))
        else:
            m = _meta(f)
            d = f.default
            if m.kind == "quantity":
                d = d / m.scale
            axes.append(
                ParameterAxis(key, m.unit, m.scale, (float(d),), False, float(d), float(d), m.kind == "integer")
            )

    settings_raw = data.get("settings", {})
    _check_renamed(kind, settings_raw, file)
    settings = parse_spec(SETTINGS, settings_raw, file=file, kind=kind, prefix="[settings]")
    objs_raw = data.get("objects", [])
    if not isinstance(objs_raw, list):
        raise InvalidInput(
            f"{head}objects: expected an array of tables [[objects]]", file=file, key="objects", value=objs_raw
        )
    objects = tuple(
        parse_spec(OBJECT, o, file=file, kind=kind, prefix=f"[[objects]] #{i + 1}") for i, o in enumerate(objs_raw)
    )
    run = cast(RunSpec, parse_spec("study-run", data.get("run", {}), file=file, kind="run", prefix="[run]"))
    objective, constraints = _objectives(kind, data, file)
    study = Study(
        name=data.get("name", name or "study"),
        kind=kind,
        axes=tuple(axes),
        settings=settings,
        objects=objects,
        run=run,
        description=data.get("description", ""),
        source=Path(file) if file else None,
        objective=objective,
        constraints=constraints,
        raw=dict(data),
    )
    evaluator_class(kind).check_study(study)
    return study


def _objectives(
    kind: str, data: Mapping[str, Any], file: str | None
) -> tuple[tuple[str, str] | None, tuple[tuple[str, float, float], ...]]:
    """Validate ``[objectives]`` (``best = "<output>"``, ``sense = "max"|"min"``) and ``[constraints]``
    (``<output> = { min = .., max = .. }``) against the kind's outputs."""
    head = f"{file}: " if file else ""
    outs = {o.key: o for o in evaluator_class(kind).outputs}
    names = ", ".join(outs)
    obj = data.get("objectives", {})
    if not isinstance(obj, Mapping):
        raise InvalidInput(f"{head}[objectives]: expected a table", file=file, key="objectives", value=obj)
    bad = [k for k in obj if k not in ("best", "sense")]
    if bad:
        raise InvalidInput(
            f"{head}[objectives] {bad[0]}: unknown key; expected best, sense", file=file, key=bad[0], value=obj[bad[0]]
        )
    objective = None
    if "best" in obj:
        b = obj["best"]
        if b not in outs:
            raise InvalidInput(
                f"{head}[objectives] best = {b!r}: expected one of {names}",
                file=file,
                key="best",
                value=b,
                expected=names,
            )
        sense = obj.get("sense", outs[b].sense or "max")
        if sense not in ("max", "min"):
            raise InvalidInput(
                f"{head}[objectives] sense = {sense!r}: expected 'max' or 'min'", file=file, key="sense", value=sense
            )
        objective = (b, sense)
    elif "sense" in obj:
        raise InvalidInput(f"{head}[objectives] sense: needs best = <output>", file=file, key="sense")
    cons = data.get("constraints", {})
    if not isinstance(cons, Mapping):
        raise InvalidInput(f"{head}[constraints]: expected a table", file=file, key="constraints", value=cons)
    out = []
    for k, v in cons.items():
        if k not in outs:
            raise InvalidInput(
                f"{head}[constraints] {k}: unknown output for kind {kind!r}; expected one of {names}",
                file=file,
                key=k,
                value=v,
                expected=names,
            )
        if not isinstance(v, Mapping) or not v or any(x not in ("min", "max") for x in v):
            raise InvalidInput(
                f"{head}[constraints] {k} = {v!r}: expected a table with min and/or max", file=file, key=k, value=v
            )
        lo, hi = v.get("min", -math.inf), v.get("max", math.inf)
        for name, x in (("min", lo), ("max", hi)):
            if isinstance(x, bool) or not isinstance(x, int | float) or math.isnan(x):
                raise InvalidInput(
                    f"{head}[constraints] {k}.{name} = {x!r}: expected a number", file=file, key=f"{k}.{name}", value=x
                )
        if lo > hi:
            raise InvalidInput(
                f"{head}[constraints] {k}: min = {lo} > max = {hi}; expected min <= max", file=file, key=k, value=v
            )
        out.append((k, float(lo), float(hi)))
    return objective, tuple(out)


def load_study(path: str | Path) -> Study:
    """Read and validate a study file. Raises :class:`InvalidInput` naming the file and key."""
    p = Path(path)
    return parse_study(read_toml(p, "study file"), file=str(p), name=p.stem)
