"""Declarative, validated parameter sets ("specs") for problem and study files.

A spec is a frozen dataclass whose fields carry their file key, unit and range::

    @spec("object", "cylinder")
    @dataclass(frozen=True)
    class CylinderSpec(Spec):
        radius: float = quantity("radius_mm", "mm", lo=0, lo_open=True, hi=1000)
        mass: float = quantity("mass_g", "g", lo=0, default=0.0)

Inside, values are SI (``radius`` in m). In a file the key carries the unit
(``radius_mm = 110``) and is converted once, here. Validation runs both when a
file is parsed (the message then names the file and the key in file units) and in
``__post_init__`` for specs built in Python (the message names the field in SI).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any, ClassVar

from graspopt._units import UNITS
from graspopt.errors import InvalidInput

__all__ = [
    "Spec",
    "quantity",
    "integer",
    "text",
    "flag",
    "numbers",
    "spec",
    "kinds",
    "spec_class",
    "parse_spec",
    "describe",
    "subtable",
]

_REGISTRY: dict[str, dict[str, type[Spec]]] = {}


@dataclass(frozen=True)
class _Meta:
    key: str
    kind: str  # "quantity" | "integer" | "text" | "flag" | "numbers"
    unit: str | None = None
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple[str, ...] | None = None
    length: int | None = None
    doc: str = ""
    sub: tuple[str, str] | None = None  # kind "table": (section, kind) of the nested spec
    class_lo: float | None = None  # documented class range (file units), reported by describe()
    class_hi: float | None = None

    @property
    def scale(self) -> float:
        return 1.0 if self.unit is None else UNITS[self.unit]

    def expected(self) -> str:
        if self.kind == "text":
            return "one of " + ", ".join(repr(c) for c in self.choices) if self.choices else "a string"
        if self.kind == "flag":
            return "true or false"
        what = {"quantity": "a number", "integer": "an integer", "numbers": "a list of numbers"}[self.kind]
        if self.kind == "numbers" and self.length is not None:
            what = f"a list of {self.length} numbers"
        rng = _range_text(self)
        unit = f" in {self.unit}" if self.unit else ""
        return f"{what}{unit}{(' ' + rng) if rng else ''}"


def _range_text(m: _Meta) -> str:
    if m.lo is None and m.hi is None:
        return ""
    left = "(" if m.lo_open or m.lo is None else "["
    right = ")" if m.hi_open or m.hi is None else "]"
    lo = "-inf" if m.lo is None else f"{m.lo:g}"
    hi = "inf" if m.hi is None else f"{m.hi:g}"
    return f"in {left}{lo}, {hi}{right}"


def _field(meta: _Meta, default: Any) -> Any:
    kw: dict[str, Any] = {"metadata": {"graspopt": meta}}
    if default is not MISSING:
        if isinstance(default, list):
            default = tuple(default)
        kw["default"] = default
    return field(**kw)


def quantity(
    key: str,
    unit: str | None = None,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    default: float | Any = MISSING,
    doc: str = "",
    class_range: tuple[float, float] | None = None,
) -> Any:
    """A real number. ``lo``/``hi`` and ``default`` are in the file unit ``unit``; the field holds SI.
    ``class_range`` (file units) documents the range of an object class (``class_lo``/``class_hi``)."""
    if unit is not None and unit not in UNITS:
        raise KeyError(f"unknown unit {unit!r}")
    clo, chi = class_range if class_range is not None else (None, None)
    meta = _Meta(key, "quantity", unit, lo, hi, lo_open, hi_open, doc=doc, class_lo=clo, class_hi=chi)
    if default is not MISSING and default is not None:
        default = float(default) * meta.scale
    return _field(meta, default)


def integer(
    key: str, *, lo: int | None = None, hi: int | None = None, default: int | Any = MISSING, doc: str = ""
) -> Any:
    """An integer count (no unit)."""
    return _field(_Meta(key, "integer", None, lo, hi, doc=doc), default)


def text(key: str, *, choices: Sequence[str] | None = None, default: str | Any = MISSING, doc: str = "") -> Any:
    """A string, optionally one of ``choices``."""
    return _field(_Meta(key, "text", choices=tuple(choices) if choices else None, doc=doc), default)


def subtable(key: str, section: str, kind: str, *, default: Any = MISSING, doc: str = "") -> Any:
    """A nested table (e.g. ``[object.physics]``) parsed as the spec ``(section, kind)``."""
    return _field(_Meta(key, "table", doc=doc, sub=(section, kind)), default)


def flag(key: str, *, default: bool | Any = MISSING, doc: str = "") -> Any:
    """A boolean."""
    return _field(_Meta(key, "flag", doc=doc), default)


def numbers(
    key: str,
    unit: str | None = None,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    length: int | None = None,
    default: Sequence[float] | Any = MISSING,
    doc: str = "",
) -> Any:
    """A list of real numbers in ``unit`` (held as a tuple of SI floats)."""
    meta = _Meta(key, "numbers", unit, lo, hi, lo_open, hi_open, length=length, doc=doc)
    if default is not MISSING:
        default = tuple(float(v) * meta.scale for v in default)
    return _field(meta, default)


def _meta(f: dataclasses.Field) -> _Meta:
    return f.metadata["graspopt"]


def _in_range(m: _Meta, v: float) -> bool:
    if m.lo is not None and (v < m.lo or (m.lo_open and v == m.lo)):
        return False
    if m.hi is not None and (v > m.hi or (m.hi_open and v == m.hi)):
        return False
    return True


def _finite(v: int | float) -> bool:
    """Finite as a float (an integer too large for a float is not)."""
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


def _check_file_value(m: _Meta, value: Any, where: str, file: str | None) -> Any:
    """Check one raw file value against its field; return it converted to SI."""

    def bad(why: str = "") -> InvalidInput:
        shown = repr(value) if isinstance(value, str) else value
        if len(str(shown)) > 60:  # a 400-digit integer, a long list: keep the message one readable line
            shown = f"{str(shown)[:40]}... ({len(str(shown))} characters)"
        msg = f"{where} = {shown}: expected {m.expected()}{why}"
        return InvalidInput(msg, file=file, key=m.key, value=value, expected=m.expected())

    if m.kind == "flag":
        if not isinstance(value, bool):
            raise bad()
        return value
    if m.kind == "text":
        if not isinstance(value, str) or (m.choices and value not in m.choices):
            raise bad()
        return value
    if m.kind == "integer":
        if isinstance(value, bool) or not isinstance(value, int) or not _in_range(m, value):
            raise bad()
        return int(value)
    if m.kind == "quantity":
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise bad()
        if not _finite(value):
            raise bad(" (finite)")
        if not _in_range(m, float(value)):
            raise bad()
        return float(value) * m.scale
    # numbers
    if not isinstance(value, list) or (m.length is not None and len(value) != m.length):
        raise bad()
    out = []
    for i, v in enumerate(value):
        if isinstance(v, bool) or not isinstance(v, int | float) or not _finite(v) or not _in_range(m, v):
            raise bad(f" (element {i} = {v!r})")
        out.append(float(v) * m.scale)
    return tuple(out)


class Spec:
    """Base of every parameter set. Subclasses are frozen dataclasses built with :func:`quantity` & co.

    ``kind`` (set by :func:`spec`) names the variant inside its section.
    """

    section: ClassVar[str] = ""
    kind: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            if "graspopt" not in f.metadata:
                continue
            m = _meta(f)
            v = getattr(self, f.name)
            if v is None or m.kind == "table":
                continue
            if m.kind in ("quantity", "numbers"):
                vals = v if m.kind == "numbers" else (v,)
                if isinstance(vals, list):
                    object.__setattr__(self, f.name, tuple(vals))
                    vals = tuple(vals)
                for x in vals:
                    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                        raise InvalidInput(
                            f"{type(self).__name__}.{f.name} = {v!r}: expected finite SI values (file key {m.key})",
                            key=f.name,
                            value=v,
                            expected=m.expected(),
                        )
                    if not _in_range(m, x / m.scale):
                        raise InvalidInput(
                            f"{type(self).__name__}.{f.name} = {v!r} (SI): expected {m.expected()} "
                            f"(file key {m.key}, factor {m.scale:g} to SI)",
                            key=f.name,
                            value=v,
                            expected=m.expected(),
                        )
            elif m.kind == "integer" and (isinstance(v, bool) or not isinstance(v, int) or not _in_range(m, v)):
                raise InvalidInput(
                    f"{type(self).__name__}.{f.name} = {v!r}: expected {m.expected()}",
                    key=f.name,
                    value=v,
                    expected=m.expected(),
                )
            elif m.kind == "text" and (not isinstance(v, str) or (m.choices and v not in m.choices)):
                raise InvalidInput(
                    f"{type(self).__name__}.{f.name} = {v!r}: expected {m.expected()}",
                    key=f.name,
                    value=v,
                    expected=m.expected(),
                )
        self.validate()

    def validate(self) -> None:
        """Cross-field checks; override and raise :class:`InvalidInput`."""

    def to_file_dict(self) -> dict[str, Any]:
        """The spec as file keys and file units (the inverse of :func:`parse_spec`)."""
        out: dict[str, Any] = {"kind": self.kind} if self.kind else {}
        for f in fields(self):  # type: ignore[arg-type]
            if "graspopt" not in f.metadata:
                continue
            m = _meta(f)
            v = getattr(self, f.name)
            if m.kind == "quantity" and v is not None:
                v = v / m.scale
            elif m.kind == "numbers":
                v = [x / m.scale for x in v]
            elif m.kind == "table" and v is not None:
                v = {k: x for k, x in v.to_file_dict().items() if k != "kind"}
            out[m.key] = v
        return out


def spec(section: str, kind: str):
    """Class decorator: register a spec class as variant ``kind`` of file section ``section``."""

    def deco(cls: type[Spec]) -> type[Spec]:
        cls.section = section
        cls.kind = kind
        _REGISTRY.setdefault(section, {})[kind] = cls
        return cls

    return deco


def kinds(section: str) -> list[str]:
    """Registered kinds of a section (after loading the built-in spec modules)."""
    _load_builtin_specs()
    return sorted(_REGISTRY.get(section, {}))


def spec_class(section: str, kind: str) -> type[Spec]:
    if kind not in _REGISTRY.get(section, {}):
        _load_builtin_specs((section, kind))
    try:
        return _REGISTRY[section][kind]
    except KeyError:
        raise InvalidInput(
            f"[{section}] kind = {kind!r}: expected one of {', '.join(kinds(section)) or '(none)'}",
            key=f"{section}.kind",
            value=kind,
        ) from None


_loaded = False
#: a built-in spec module's declarations ``@spec("section", "kind")``, read from its source
_DECLARED = re.compile(r"""@spec\(\s*["']([^"']+)["']\s*,\s*["']([^"']+)["']\s*\)""")
#: the built-in spec modules, each with the (section, kind) pairs its source declares (read once per process;
#: ``None`` as the declarations where a module has no source next to it, e.g. a zipped install)
_INDEX: list[tuple[str, set[tuple[str, str]] | None]] | None = None


def _builtin_index() -> list[tuple[str, set[tuple[str, str]] | None]]:
    global _INDEX
    if _INDEX is None:
        import pkgutil

        import graspopt.io.specs as pkg

        index = []
        for mod in pkgutil.iter_modules(pkg.__path__):
            try:
                src = (Path(pkg.__path__[0]) / f"{mod.name}.py").read_text(encoding="utf-8")
            except OSError:
                index.append((mod.name, None))
            else:
                index.append((mod.name, set(_DECLARED.findall(src))))
        _INDEX = index
    return _INDEX


def _load_builtin_specs(key: tuple[str, str] | None = None) -> None:
    """Import the built-in spec modules (:mod:`graspopt.io.specs`). With ``key`` (section, kind), first only the
    modules whose source declares it, and every module only if none of them registers it (a problem file
    imports the specs of its own kinds, not, say, the fragile objects' class ranges: start-up)."""
    global _loaded
    if _loaded:
        return
    import importlib

    index = _builtin_index()
    if key is not None:
        for name, declared in index:
            if declared is None:  # no source next to the package (a zipped install): the whole discovery below
                break
            if key in declared:
                importlib.import_module(f"graspopt.io.specs.{name}")
        if key[1] in _REGISTRY.get(key[0], {}):
            return
    _loaded = True
    for name, _ in index:
        importlib.import_module(f"graspopt.io.specs.{name}")


def parse_spec(
    section: str, table: Any, *, file: str | None = None, kind: str | None = None, prefix: str | None = None
) -> Spec:
    """Validate one TOML table and build its spec.

    ``kind`` is read from the table's ``kind`` key unless given. ``prefix`` is how the
    table is named in messages (default ``[section]``).
    """
    where_t = prefix or f"[{section}]"
    head = f"{file}: " if file else ""
    if not isinstance(table, Mapping):
        raise InvalidInput(f"{head}{where_t}: expected a table", file=file, key=section, value=table)
    table = dict(table)
    if kind is None:
        if "kind" not in table:
            raise InvalidInput(
                f"{head}{where_t} kind: missing key; expected one of {', '.join(kinds(section))}",
                file=file,
                key=f"{section}.kind",
            )
        kind = table.pop("kind")
        if not isinstance(kind, str):
            raise InvalidInput(f"{head}{where_t} kind = {kind!r}: expected a string", file=file, key="kind")
    else:
        table.pop("kind", None)
    try:
        cls = spec_class(section, kind)
    except InvalidInput as e:
        raise InvalidInput(f"{head}{e}", file=file, key=e.key, value=kind) from None
    by_key = {_meta(f).key: f for f in fields(cls) if "graspopt" in f.metadata}  # type: ignore[arg-type]
    unknown = [k for k in table if k not in by_key]
    if unknown:
        k = unknown[0]
        raise InvalidInput(
            f"{head}{where_t} {k}: unknown key for kind {kind!r}; expected one of {', '.join(sorted(by_key))}",
            file=file,
            key=k,
            value=table[k],
        )
    kwargs: dict[str, Any] = {}
    for key, f in by_key.items():
        m = _meta(f)
        if key not in table:
            if f.default is MISSING:
                raise InvalidInput(
                    f"{head}{where_t} {key}: missing key; expected {m.expected()}",
                    file=file,
                    key=key,
                    expected=m.expected(),
                )
            continue
        if m.kind == "table":
            sub_prefix = f"{where_t[:-1]}.{key}]" if where_t.endswith("]") else f"{where_t}.{key}"
            kwargs[f.name] = parse_spec(m.sub[0], table[key], file=file, kind=m.sub[1], prefix=sub_prefix)  # type: ignore[index]
            continue
        try:
            kwargs[f.name] = _check_file_value(m, table[key], f"{where_t} {key}", file)
        except InvalidInput as e:
            raise InvalidInput(f"{head}{e}", file=file, key=key, value=table[key], expected=e.expected) from None
    try:
        return cls(**kwargs)
    except InvalidInput as e:
        raise InvalidInput(f"{head}{where_t}: {e}", file=file, key=e.key, value=e.value) from None


def describe(cls: type[Spec]) -> list[dict[str, Any]]:
    """Rows documenting a spec's keys: key, type, unit, range, default, doc."""
    rows = []
    for f in fields(cls):  # type: ignore[arg-type]
        if "graspopt" not in f.metadata:
            continue
        m = _meta(f)
        if m.kind == "table":
            for r in describe(spec_class(*m.sub)):  # type: ignore[misc]
                rows.append({**r, "key": f"{m.key}.{r['key']}"})
            continue
        d = None if f.default is MISSING else f.default
        if m.kind == "quantity" and d is not None:
            d = d / m.scale
        elif m.kind == "numbers" and d is not None:
            d = [x / m.scale for x in d]
        rows.append(
            {
                "key": m.key,
                "type": m.kind,
                "unit": m.unit,
                "range": _range_text(m),
                "default": d,
                "required": f.default is MISSING and f.default_factory is MISSING,
                "doc": m.doc,
                **({"class_lo": m.class_lo, "class_hi": m.class_hi} if m.class_lo is not None else {}),
            }
        )
    return rows
