"""Fingertips on a sheet's edge: normal spring law and the edge-contact mechanism (bent-sheet paper, Fig. 15).

A fingertip pressing a sheet's edge is two things here:

1. **A spring along the grasp axis** (:meth:`Fingertip.force` / :meth:`Fingertip.indentation`): how far the
   edge sinks in, ``d(N)``. Rigid (ABS): ``d ≡ 0``; elastic (silicone): ``d = N / k``; fluid (oil bag): the
   shared :class:`~graspopt.mechanics.fluid_fingertip.FluidFingertip` with the membrane-wrap
   :class:`~graspopt.mechanics.fluid_fingertip.SheetEdgeContact` (``p = p0 + K ΔV/V0``, ``F = p A``). This sets
   the *grasp-force range* (paper Figs. 6 and 15): a stiff tip reaches the buckling load f_cr within a fraction of
   a millimetre of stroke, so it cannot hold the sheet with a small force; a soft tip needs ~15 mm.

2. **Envelopment** (:meth:`Fingertip.envelopment`), how the tip's body changes the edge's friction limit. A soft
   tip wraps the edge (the paper, Sec. II-A: the fluid tip "envelops" it); dragged across the grasp axis by the
   sheet's end load V, the edge bears on the wall of its own dent, so the tip's mean contact normal tilts
   *against* the load by γ and the edge slides only at

       V/N = tan(atan μ + γ)        (the friction cone about the normal tilted by β = −γ,
                                      :func:`graspopt.mechanics.contact.edge_cone_margin`)

   This is what the finite-element check of the tip–edge contact shows (issue 24;
   :mod:`graspopt.validation.fe.sheet_contact`, plane strain, the tips as built, Coulomb friction): the ABS tip
   slides at V/N = μ (γ ≈ 0), the nitrile ring on oil at larger ratios, its contact normal tilted against the
   load, the more the deeper the edge sits: γ = c √(d / r), c an FE measurement (:data:`ENVELOPMENT_C` says
   which case it comes from and which cases check it). The silicone disc tilts its normal against the load
   too (V/N ≥ 0.69–0.74 in stick), but its runs stall before sliding, so the elastic tip keeps c = 0. A term
   that tilts the normal *towards* the load (the contact migrating around the rounded tip) is contradicted by the
   same FE runs and is not in the model.

- :class:`VariableStiffnessFingertip`: the paper's suggestion (Sec. IV, [20]) of a rigid core inside the fluid.
  Soft, it is the fluid tip; locked (:meth:`VariableStiffnessFingertip.locked`), the oil is withdrawn and the
  membrane lies on the core, whose face is the bag's apex: a rigid tip at the same finger position.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

from scipy import optimize

from graspopt._validate import positive
from graspopt.errors import InvalidInput
from graspopt.mechanics.fluid_fingertip import DEFAULT_BULK_MODULUS, DEFAULT_RADIUS, FluidFingertip, SheetEdgeContact

__all__ = [
    "Fingertip",
    "RigidFingertip",
    "ElasticFingertip",
    "FluidSheetFingertip",
    "VariableStiffnessFingertip",
    "paper_fingertips",
    "fingertip_named",
    "DEFAULT_ELASTIC_STIFFNESS",
    "ENVELOPMENT_C",
    "envelopment_angle",
    "TIP_KINDS",
]

#: Silicone fingertip as a linear spring [N/m] (assumption: 0.4 N/mm puts its buckling stroke,
#: ≈ 6 mm for the PET sheet, between the rigid and the fluid fingertips as in the paper's Fig. 6).
DEFAULT_ELASTIC_STIFFNESS = 400.0
#: The envelopment law γ = c √(d / r) [rad] (d the edge's indentation, r the tip's radius: γ grows with the
#: wrap, as the contact's half-width √(2 r d) over r) and its c [rad] per tip, measured by the FE check of the
#: tip–edge contact (graspopt/validation/fe/data/sheet_edge.json): γ = atan(V/N at sliding) − atan μ, which the
#: FE's mean contact normal at sliding equals to 0.1°. c comes from the FE case at the 5 mm stroke only; the 15
#: and 25 mm cases are the check (graspopt validate problems/pet_sheet.toml --engine fe; the √ form was settled
#: after the 15 mm run's record, so 25 mm is the fully held-out one). Rigid: the ABS disc slides at V/N 0.495
#: (γ −0.3°, 0 within the FE's accuracy), and d = 0. Elastic: the silicone disc's drags stall before sliding (the
#: edge bearing on its dent's wall, V/N still rising: ≥ 0.74 at 5 mm, ≥ 0.69 at 15 mm, normal −16° to −18°; 25 mm
#: stalls at 0.43, at 0.54 with a friction-regularisation continuation; the 5 mm stall moves with the penalty), so
#: its limit is unmeasured and the tip keeps the grasp-axis cone, c = 0: a choice, below the FE's lower bounds.
ENVELOPMENT_C = {"rigid": 0.0, "elastic": 0.0, "fluid": 0.1406}


def envelopment_angle(c: float, indentation, radius: float):
    """γ = c √(d / r) [rad] for indentation ``indentation`` d [m] ≥ 0 (a float or a CasADi symbol)."""
    if isinstance(indentation, (int, float)):
        return c * math.sqrt(max(float(indentation), 0.0) / radius)
    return c * (indentation / radius) ** 0.5


#: The CLI's tip names.
TIP_KINDS = ("rigid", "elastic", "fluid")


class Fingertip(ABC):
    """A fingertip on a sheet's edge: a spring along the grasp axis (indentation ``d`` [m] ↔ normal force [N])
    and the envelopment γ that sets the edge's sliding limit (module docstring)."""

    name: str = "fingertip"
    rigid: bool = False

    @abstractmethod
    def force(self, indentation: float) -> float:
        """Normal force [N] at indentation [m] (0 for indentation ≤ 0)."""

    @abstractmethod
    def indentation(self, force: float) -> float:
        """Indentation [m] under normal force [N] (inverse of :meth:`force`)."""

    def stiffness(self, indentation: float, h: float = 1e-7) -> float:
        """dF/dd [N/m] by central differences (subclasses may override)."""
        d = max(float(indentation), h)
        return (self.force(d + h) - self.force(d - h)) / (2 * h)

    def envelopment(self, indentation: float) -> float:
        """γ [rad] ≥ 0: how far the tip's contact normal has tilted *against* the end load when the edge slides,
        with the edge sunk in by ``indentation`` [m] (module docstring; 0: the grasp-axis cone)."""
        return 0.0

    @property
    def surface_radius(self) -> float:
        """Radius r [m] of the rounded tip surface (the envelopment's scale)."""
        return DEFAULT_RADIUS

    def tilt(self, tangential: float, indentation: float) -> float:
        """β [rad], the contact normal's tilt towards the load ``tangential`` V [N] at sliding: −γ (module
        docstring). The friction cone about it, ``V/N ≤ tan(atan μ − β)``, is the edge's sliding limit."""
        return -self.envelopment(indentation) if tangential else 0.0


@dataclass(frozen=True)
class RigidFingertip(Fingertip):
    """A rigid fingertip (ABS in the paper): no indentation, no envelopment."""

    name: str = "rigid"
    rigid: bool = True

    def force(self, indentation: float) -> float:
        raise InvalidInput("a rigid fingertip has no force-indentation law", key="indentation")

    def indentation(self, force: float) -> float:
        return 0.0

    def stiffness(self, indentation: float, h: float = 1e-7) -> float:
        return math.inf


@dataclass(frozen=True)
class ElasticFingertip(Fingertip):
    """An elastic (silicone) fingertip: a linear spring of ``k`` [N/m], envelopment c = 0 (unmeasured: ENVELOPMENT_C),
    rounded with ``radius`` [m] (the fluid tip's 11 mm: the paper's tips are of one shape, Fig. 3)."""

    k: float = DEFAULT_ELASTIC_STIFFNESS
    name: str = "elastic"
    radius: float = DEFAULT_RADIUS

    def __post_init__(self) -> None:
        positive(self.k, "k", "N_per_mm", owner="ElasticFingertip")

    def force(self, indentation: float) -> float:
        return self.k * max(float(indentation), 0.0)

    def indentation(self, force: float) -> float:
        return max(float(force), 0.0) / self.k

    def stiffness(self, indentation: float, h: float = 1e-7) -> float:
        return self.k

    def envelopment(self, indentation: float) -> float:
        return envelopment_angle(ENVELOPMENT_C["elastic"], indentation, self.radius)

    @property
    def surface_radius(self) -> float:
        return self.radius


@dataclass(frozen=True)
class FluidSheetFingertip(Fingertip):
    """A fluid fingertip pressed by the sheet's edge (thickness ``thickness`` [m]).

    Uses the shared :class:`FluidFingertip` (``tip``: radius, p0, K, V0) with
    :class:`SheetEdgeContact` (membrane wrap): A = c(d) (t + 2 b d), ΔV = ∫ A dd, F = (p0 + K ΔV / V0) A.
    The membrane envelops the edge by the FE's γ (module docstring).
    """

    tip: FluidFingertip
    thickness: float
    name: str = "fluid"
    _geom: SheetEdgeContact = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_geom", SheetEdgeContact(self.thickness))

    @property
    def p0(self) -> float:
        """Initial fluid pressure [Pa]."""
        return self.tip.p0

    def with_pressure(self, p0: float) -> FluidSheetFingertip:
        return FluidSheetFingertip(self.tip.with_pressure(p0), self.thickness, self.name)

    def force(self, indentation: float) -> float:
        return float(self.tip.force(max(float(indentation), 0.0), self._geom))

    def pressure(self, indentation: float) -> float:
        """Bag pressure [Pa] with the edge sunk in by ``indentation`` [m]."""
        return float(self.tip.pressure(max(float(indentation), 0.0), self._geom))

    def indentation(self, force: float) -> float:
        f = float(force)
        if f <= 0.0:
            return 0.0
        hi = self.tip.radius
        while self.force(hi) < f:
            hi *= 2.0
        return float(optimize.brentq(lambda d: self.force(d) - f, 0.0, hi, xtol=1e-15, rtol=1e-13))

    def stiffness(self, indentation: float, h: float = 1e-7) -> float:
        d = max(float(indentation), 1e-12)
        return float(self.tip.stiffness(d, self._geom))

    def envelopment(self, indentation: float) -> float:
        return envelopment_angle(ENVELOPMENT_C["fluid"], indentation, self.tip.radius)

    @property
    def surface_radius(self) -> float:
        return self.tip.radius


@dataclass(frozen=True)
class VariableStiffnessFingertip:
    """A fluid fingertip with a rigid core inside (paper Sec. IV, ref. [20]): ``soft`` is the fluid tip;
    :meth:`locked` the tip with the membrane on the core (a rigid tip whose face is the bag's apex)."""

    soft: FluidSheetFingertip

    def locked(self) -> RigidFingertip:
        return RigidFingertip(name="rigid core")


def paper_fingertips(
    thickness: float,
    *,
    radius: float = DEFAULT_RADIUS,
    bulk_modulus: float = DEFAULT_BULK_MODULUS,
    k_elastic: float = DEFAULT_ELASTIC_STIFFNESS,
) -> dict[str, Fingertip]:
    """The paper's four fingertips (Sec. II-A): rigid, elastic, fluid 6 kPa and fluid 3 kPa."""
    base = FluidFingertip(radius=radius, p0=3e3, bulk_modulus=bulk_modulus)
    return {
        "rigid": RigidFingertip(),
        "elastic": ElasticFingertip(k_elastic, radius=radius),
        "fluid 6 kPa": FluidSheetFingertip(base.with_pressure(6e3), thickness, "fluid 6 kPa"),
        "fluid 3 kPa": FluidSheetFingertip(base, thickness, "fluid 3 kPa"),
    }


def fingertip_named(kind: str, thickness: float, *, p0: float = 3e3) -> Fingertip:
    """``rigid``, ``elastic`` or ``fluid`` (at initial pressure ``p0`` [Pa]) with the paper's defaults."""
    if kind == "rigid":
        return RigidFingertip()
    if kind == "elastic":
        return ElasticFingertip()
    if kind == "fluid":
        return FluidSheetFingertip(FluidFingertip(p0=p0), thickness, f"fluid {p0 / 1e3:g} kPa")
    raise InvalidInput(f"tip = {kind!r}: expected one of {', '.join(TIP_KINDS)}", key="tip", value=kind)
