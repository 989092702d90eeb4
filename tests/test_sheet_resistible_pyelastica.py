"""Independent check of the resistible force (bent-sheet paper, Fig. 15) by a PyElastica Cosserat-rod simulation
with the fingertips as compliant end contacts (slow; ``make slow``).

The rod is the PET sheet's bending stiffness E I = E w t³/12 (100 x 70 x 0.41 mm, 3 GPa) on a circular section of
radius 3 mm (E' = 4 E I / (π r⁴)), 20 elements, mass-scaled (ρ' = 7600 kg/m³: only the equilibrium is used),
damped (``AnalyticalLinearDamper``, 40 /s) for 0.6 s of simulated time (PositionVerlet, dt = 5e-5 s). Its two end
nodes rest on the fingertips, rotation free, with the tip apexes δ_dsp/2 inside the sheet's ends:

- along the grasp axis each end node feels the tip's force–indentation law F(d) (mechanics.sheet_tips: the fluid
  bag's membrane-wrap law, the silicone spring; rigid: a penalty spring of 2e5 N/m, 7 µm at 1.4 N);
- across it a stiff penalty (the same 2e5 N/m): the edge held in its dent;
- the central load Q acts on the middle node in the bulge direction.

At the model's resistible force Q* (:func:`~graspopt.mechanics.sheet.grasp.resistible_force`, the scipy BVP) the
simulated end forces N and V give the friction utilisation about the normal tilted by the tip's envelopment
(β = −γ, :mod:`graspopt.mechanics.sheet.tips`; 0 for the rigid one)::

    u = (N sin β + V cos β) / (μ (N cos β − V sin β))

which is 1 exactly at the limit. u grows at least in proportion to Q (V = Q/2 while N falls), so
|u − 1| ≤ 5 % bounds the error of Q* by 5 %. The comparison model uses the rod's own section (the same E I and the
rod's axial stiffness E' π r² — the sheet's is 13 x larger, a 0.02 mm difference at these forces), with the
fluid tip's edge geometry of the real 0.41 mm sheet. Strokes cover the valid regime, 5–25 mm.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from graspopt.mechanics.sheet.grasp import fingertip_named, grasp_state, resistible_force
from graspopt.mechanics.sheet.strip import SheetProperties
from tests._elastica import sine_arc_rod

pytestmark = pytest.mark.slow

PET = SheetProperties(0.100, 0.070, 0.41e-3, 3e9)
R_ROD = 3e-3
E_ROD = 4 * PET.bending_stiffness / (math.pi * R_ROD**4)
#: the rod's section as a strip with the same E I and E A (t = r √3, w = π r / √3)
ROD = SheetProperties(PET.length, math.pi * R_ROD / math.sqrt(3), R_ROD * math.sqrt(3), E_ROD)
N_ELEM, RHO, DT, T_END, DAMPING, K_PENALTY, MU = 20, 7600.0, 5e-5, 0.6, 40.0, 2e5, 0.5


def _tip_forces(tip, stroke: float, x: np.ndarray) -> dict[str, tuple[float, float, float, float]]:
    """(N, V, d, z) at both ends for node positions ``x`` (3, n) [SI]; forces on the nodes in ``_Contacts``."""
    out = {}
    for side, idx, apex, sgn in (("L", 0, stroke / 2, 1.0), ("R", -1, PET.length - stroke / 2, -1.0)):
        d = sgn * (apex - x[0, idx])
        if d <= 0:
            n = 0.0
        elif tip.rigid:
            n = K_PENALTY * d
        else:
            n = tip.force(d)
        kt = K_PENALTY  # the edge held in its dent (the FE's envelopment shifts it a fraction of a mm)
        out[side] = (n, kt * x[1, idx], d, x[1, idx])
    return out


def _elastica():
    """PyElastica and the simulator classes. A plain import at test time (not importorskip): these tests are
    slow, `make slow` installs the validation extra, so a missing PyElastica fails them loudly; `make test`
    (dev extra only) deselects them and never imports it."""
    import elastica as ea

    class _Sim(ea.BaseSystemCollection, ea.Forcing, ea.Damping):
        pass

    class _Contacts(ea.NoForces):
        """The two fingertips (normal law and tangential stiffness) and the central load."""

        def __init__(self, tip, stroke: float, load: float) -> None:
            super().__init__()
            self.tip, self.stroke, self.load = tip, stroke, load

        def apply_forces(self, system, time: float = 0.0) -> None:
            x = system.position_collection
            f = _tip_forces(self.tip, self.stroke, x)
            for side, idx, sgn in (("L", 0, 1.0), ("R", -1, -1.0)):
                n, v, _d, _z = f[side]
                system.external_forces[0, idx] += sgn * n
                system.external_forces[1, idx] -= v
            system.external_forces[1, x.shape[1] // 2] += self.load

    return ea, _Sim, _Contacts


def simulate(tip, stroke: float, load: float) -> dict[str, float]:
    ea, _Sim, _Contacts = _elastica()
    g = grasp_state(ROD, tip, stroke)
    delta = max(g.delta, 0.002 * PET.length)  # start from the sine arc of eq. (6) at the unloaded shortening
    rod = sine_arc_rod(ea, n_elem=N_ELEM, length=PET.length, delta=delta, radius=R_ROD, density=RHO, youngs=E_ROD)
    sim = _Sim()
    sim.append(rod)
    sim.add_forcing_to(rod).using(_Contacts, tip, stroke, load)
    sim.dampen(rod).using(ea.AnalyticalLinearDamper, uniform_damping_constant=DAMPING, time_step=DT)
    sim.finalize()
    stepper = ea.PositionVerlet()
    t = 0.0
    for _ in range(int(round(T_END / DT))):
        t = stepper.step(sim, t, DT)
    n, v, d, z = _tip_forces(tip, stroke, rod.position_collection)["L"]
    beta = tip.tilt(v, max(d, 0.0))  # the model's envelopment tilt at sliding (−γ): the cone the rod is checked on
    c, s = math.cos(beta), math.sin(beta)
    v = abs(v)
    return {
        "normal": n,
        "tangential": v,
        "tilt": beta,
        "utilisation": (n * s + v * c) / (MU * (n * c - v * s)),
        "max_speed": float(np.abs(rod.velocity_collection).max()),
    }


CASES = [
    (tip, stroke) for tip in ("rigid", "elastic", "fluid 3 kPa", "fluid 20 kPa") for stroke in (5e-3, 15e-3, 25e-3)
]


def _tip(name: str):
    if name.startswith("fluid"):
        return fingertip_named("fluid", PET.thickness, p0=float(name.split()[1]) * 1e3)
    return fingertip_named(name, PET.thickness)


@pytest.mark.parametrize(("name", "stroke"), CASES)
def test_resistible_force_matches_pyelastica(name, stroke):
    tip = _tip(name)
    ref = resistible_force(ROD, tip, stroke, mu=MU)
    sim = simulate(tip, stroke, ref.force)
    print(
        f"{name} {stroke * 1e3:.0f} mm: Q* = {ref.force:.4f} N, u = {sim['utilisation']:.4f}, "
        f"N {sim['normal']:.4f} vs {ref.critical_grasp_force:.4f} N"
    )
    assert sim["max_speed"] < 1e-3  # settled (m/s)
    assert sim["tangential"] == pytest.approx(ref.force / 2, rel=1e-3)  # equilibrium: the ends carry Q/2 each
    assert sim["utilisation"] == pytest.approx(1.0, abs=0.05)
    assert sim["normal"] == pytest.approx(ref.critical_grasp_force, rel=0.05)
    if not tip.rigid:
        assert sim["tilt"] == pytest.approx(ref.state.tilt, rel=0.05)
