"""The sheet-edge contact's case, record and mesh (the model: :mod:`graspopt.validation.fe.sheet_contact`).

Units: mm, kPa inside the mesh; the case and the record are SI.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from graspopt.errors import InvalidInput

__all__ = ["ContactCase", "ContactCurve", "TIP_MATERIALS", "MEMBRANE", "FE_KERNEL_VERSION", "contact_mesh"]

#: bumped whenever the physics or the numerics change (part of the shipped table's provenance)
FE_KERNEL_VERSION = "sheet-edge-ps-2"
#: (E [kPa], ν) of the solid tips (ABS: a handbook value; silicone: Shore ~20-30 A, E only scales the forces)
TIP_MATERIALS = {"silicone": (1000.0, 0.45), "abs": (2.3e6, 0.35)}
#: nitrile membrane of the fluid tip: E [kPa], ν, thickness [mm] (the fluid-fingertip FE's FEFingertip defaults)
MEMBRANE = (2000.0, 0.45, 0.5)


@dataclass(frozen=True)
class ContactCase:
    """One local contact run (SI inputs). ``depth`` the indentation of the edge from first touch [m];
    ``angle`` the sheet end's rotation [rad] (the sheet rising towards +x, +y the load's side); ``pressure`` the
    fluid tip's gauge pressure [Pa] (fluid only); ``mu`` skin friction; ``drag`` the largest drag across the axis
    [m] (the run stops earlier once the contact slides)."""

    tip: str
    depth: float
    angle: float = 0.0
    pressure: float = 3e3
    mu: float = 0.5
    drag: float = 3e-3
    thickness: float = 0.41e-3
    radius: float = 11e-3
    steps: int = 60

    def __post_init__(self) -> None:
        if self.tip not in ("silicone", "abs", "fluid"):
            raise InvalidInput(f"tip = {self.tip!r}: expected silicone, abs or fluid", key="tip", value=self.tip)
        if not (0 < self.depth < 0.6 * self.radius):
            raise InvalidInput(
                f"depth = {self.depth * 1e3:g} mm: expected in (0, {0.6 * self.radius * 1e3:g}) mm",
                key="depth",
                value=self.depth,
            )
        if not (0 <= self.angle < math.radians(80)):
            raise InvalidInput(f"angle = {math.degrees(self.angle):g} deg: expected in [0, 80)", key="angle")
        if not (0 < self.mu < 3):
            raise InvalidInput(f"mu = {self.mu!r}: expected in (0, 3)", key="mu", value=self.mu)


@dataclass
class ContactCurve:
    """The run's record (SI; line forces per unit depth [N/m]): ``normal_depth``/``normal_force`` of the push;
    then per drag step ``drag`` U_y [m], ``tangential`` V' [N/m], ``normal`` N' [N/m], ``slip`` the accumulated
    contact slip [m], ``tilt`` the mean contact normal's angle from the grasp axis towards the load [rad],
    ``centroid`` the contact centroid's y in the tip's reference frame [m], ``jmin`` the smallest det F at the
    tip's integration points, ``damping_force`` the viscous stabilisation's y-resultant on the tip [N/m] (0 without
    ``damping``), ``penetration`` the edge's largest penetration into the tip [m] (the penalty's), ``face_share`` the share of N' on the sheet's flat face (the rest on its rounded end),
    ``stretch_min`` the smallest principal stretch in the tip, ``slip_share`` the share of N' where the contact slides (traction ≥ 0.95 μ t_n); ``centroid0``/``tilt0`` before the drag; ``stall`` what the failed drag step saw
    (its U_y, step, Newton trace (energy norm, residual, damping) of the last cut); ``newton`` iterations in all."""

    case: ContactCase
    normal_depth: list[float] = field(default_factory=list)
    normal_force: list[float] = field(default_factory=list)
    drag: list[float] = field(default_factory=list)
    tangential: list[float] = field(default_factory=list)
    normal: list[float] = field(default_factory=list)
    slip: list[float] = field(default_factory=list)
    tilt: list[float] = field(default_factory=list)
    centroid: list[float] = field(default_factory=list)
    centroid0: float = 0.0
    tilt0: float = 0.0
    jmin: list[float] = field(default_factory=list)
    damping_force: list[float] = field(default_factory=list)
    penetration: list[float] = field(default_factory=list)
    face_share: list[float] = field(default_factory=list)
    stretch_min: list[float] = field(default_factory=list)
    slip_share: list[float] = field(default_factory=list)
    stall: dict[str, Any] = field(default_factory=dict)
    #: U_y [m] of the first drag step with an inverted element (min det F ≤ 0; the record past it is not valid)
    inverted_at: float | None = None
    sliding: bool = False
    #: index of the first record of the sliding state (drag_mode "slide"; None: a plain stick drag)
    slide_start: int | None = None
    newton: int = 0
    dofs: int = 0

    def ratio(self) -> np.ndarray:
        return np.asarray(self.tangential) / np.asarray(self.normal)

    def limit_ratio(self) -> float:
        """The largest V'/N' of the drag: the contact's friction limit (gross sliding)."""
        return float(np.max(self.ratio()))

    def at_limit(self) -> dict[str, float]:
        """The record where V'/N' is largest: ratio, tilt [rad], migration (centroid shift since the push) [m],
        drag [m], slip [m]."""
        i = int(np.argmax(self.ratio()))
        return {
            "ratio": float(self.ratio()[i]),
            "tilt": float(self.tilt[i]),
            "migration": float(self.centroid[i] - self.centroid0),
            "drag": float(self.drag[i]),
            "slip": float(self.slip[i]),
            "normal_per_m": float(self.normal[i]),
        }

    def to_dict(self) -> dict[str, Any]:
        d = {k: v for k, v in asdict(self).items() if k != "case"}
        d["case"] = asdict(self.case)
        return d


def _arc(geo, r: float, a0: float, a1: float, bc: str, left: int, right: int, h: float, pts: dict) -> None:
    """Circle arc of radius r from angle a0 to a1 (< 90° each piece) as netgen spline3 segments."""
    n = max(1, math.ceil(abs(a1 - a0) / (math.pi / 2 - 1e-9)))
    angs = np.linspace(a0, a1, n + 1)

    def pt(x: float, y: float) -> int:
        key = (round(x, 9), round(y, 9))
        if key not in pts:
            pts[key] = geo.AppendPoint(x, y)
        return pts[key]

    for b0, b1 in zip(angs[:-1], angs[1:], strict=True):
        mid = 0.5 * (b0 + b1)
        rc = r / math.cos(0.5 * (b1 - b0))
        p0 = pt(r * math.cos(b0), r * math.sin(b0))
        pc = geo.AppendPoint(rc * math.cos(mid), rc * math.sin(mid))
        p1 = pt(r * math.cos(b1), r * math.sin(b1))
        geo.Append(["spline3", p0, pc, p1], bc=bc, leftdomain=left, rightdomain=right, maxh=h)


def contact_mesh(case: ContactCase, h_contact: float, fine_arc: float, contact_arc: float):
    import ngsolve as ng
    from netgen.geom2d import SplineGeometry

    R = case.radius * 1e3
    geo = SplineGeometry()
    fluid = case.tip == "fluid"
    t_m = MEMBRANE[2]
    pi = math.pi
    # the fine arc about the apex, where the edge's rounded end (radius t/2) bears: from -fine_arc to +1.6 fine_arc
    # [mm of arc] (more on the load's side, where the contact goes when dragged); then a medium band over the
    # contact's half-width (the sheet's face may bear there); coarser beyond
    a_lo, a_hi = -fine_arc / R, 1.6 * fine_arc / R
    m_lo, m_hi = min(-contact_arc / R, a_lo - 0.05), max(1.6 * contact_arc / R, a_hi + 0.05)
    m_lo, m_hi = max(m_lo, -pi / 2 + 0.1), min(m_hi, pi / 2 - 0.1)
    h_mid = min(0.15, 4 * h_contact)
    for r, (front, back), (left, right) in (
        (R, ("front", "back"), (1, 0)),
        *(((R - t_m, ("inner", "inner_back"), (0, 1)),) if fluid else ()),
    ):
        pts: dict = {}
        # counter-clockwise from the bottom of the front half, then the back half
        pieces = [
            (-pi / 2, m_lo, front, 0.4),
            (m_lo, a_lo, front, h_mid),
            (a_lo, a_hi, front, h_contact),
            (a_hi, m_hi, front, h_mid),
            (m_hi, pi / 2, front, 0.4),
            (pi / 2, 3 * pi / 2, back, 1.0 if not fluid else 0.5),
        ]
        for b0, b1, bc, h in pieces:
            _arc(geo, r, b0, b1, bc, left, right, h, pts)
    geo.SetMaterial(1, "tip")
    mesh = ng.Mesh(geo.GenerateMesh(maxh=1.5 if not fluid else 0.5, grading=0.25))
    mesh.Curve(3)
    return mesh
