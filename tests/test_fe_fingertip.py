"""The FE reference of the fluid fingertip (graspopt.validation.fe): physics checks with independent expected
values, the CP definitions, the cache and the shipped case table.

Tests that run FE need NGSolve (``pip install 'graspopt[fe]'``) and are skipped without it; the table tests
read the shipped data and run no FE.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from graspopt.errors import GraspOptError, InvalidInput
from graspopt.validation.fe.cases import (
    CASES,
    DATA_FILE,
    SENSITIVITY_FILE,
    load_table,
    table_curves,
)
from graspopt.validation.fe.compare import fe_cases, fe_validation
from graspopt.validation.fe.cp import change_point, knee_fit
from graspopt.validation.fe.fingertip import (
    FEContact,
    FECurve,
    FEFingertip,
    FEMesh,
    FESolverFailed,
    _inputs,
    _key,
    fe_fingertip_curve,
)

ROOT = Path(__file__).resolve().parents[1]


def _ngsolve():
    return pytest.importorskip("ngsolve", reason="the FE reference needs NGSolve (pip install 'graspopt[fe]')")


# --------------------------------------------------------------------------------------------------
# the change point of a curve (pure NumPy)
# --------------------------------------------------------------------------------------------------
def _quad_lin(s, k, c0=3.0, c1=0.2, c2=0.5):
    return np.where(s <= k, c0 + c1 * s + c2 * s * s, c0 + c1 * k + c2 * k * k + (c1 + 2 * c2 * k) * (s - k))


@pytest.mark.parametrize("knee", [3.0, 6.5, 9.0])
def test_knee_recovers_the_joint_of_a_quadratic_and_its_tangent(knee):
    s = np.arange(0.5, 15.01, 0.5)
    fit = knee_fit(s, _quad_lin(s, knee))
    assert fit.knee == pytest.approx(knee, abs=0.05)
    assert fit.plateau_slope == pytest.approx(0.2 + 2 * 0.5 * knee, rel=1e-3)
    assert fit.rms < 1e-2


def test_slope90_is_where_the_slope_reaches_90_percent_of_the_plateau():
    s = np.arange(0.5, 15.01, 0.25)
    knee = 8.0
    # slope c1 + 2 c2 s reaches 0.9 (c1 + 2 c2 k) at s = (0.9 (c1 + 2 c2 k) - c1) / (2 c2)
    expected = (0.9 * (0.2 + 8.0) - 0.2) / 1.0
    assert change_point(s, _quad_lin(s, knee), "slope90") == pytest.approx(expected, abs=0.1)


def test_flattest_point_of_a_convex_concave_convex_slope():
    # slope rises fast, nearly stalls around s = 6, rises again: p'' = 1 - 0.9 exp(-(s - 6)^2 / 2)
    s = np.arange(0.25, 12.01, 0.25)
    curv = 1.0 - 0.9 * np.exp(-((s - 6.0) ** 2) / 2.0) + 2.0 * np.exp(-(s**2))
    slope = np.cumsum(curv) * 0.25
    p = 3.0 + np.cumsum(slope) * 0.25
    assert change_point(s, p, "flattest") == pytest.approx(6.0, abs=0.3)
    assert math.isnan(change_point(s, 3.0 + s**2, "flattest"))  # constant curvature: no flattest point


def test_no_linear_section_gives_nan_and_bad_method_is_invalid():
    s = np.arange(0.5, 10.01, 0.5)
    assert math.isnan(change_point(s, 3.0 + s**3))  # convex to the end: no knee with a linear part
    with pytest.raises(InvalidInput):
        change_point(s, s, "elbow")


# --------------------------------------------------------------------------------------------------
# inputs, cache (no FE)
# --------------------------------------------------------------------------------------------------
def test_bad_inputs_are_invalid_input():
    with pytest.raises(InvalidInput):
        fe_fingertip_curve(-1.0, 0.45, 0.03, 0.03, 3e3, [1e-3], cache=False)
    with pytest.raises(InvalidInput):
        fe_fingertip_curve(50e3, 0.5, 0.03, 0.03, 3e3, [1e-3], cache=False)
    with pytest.raises(InvalidInput):
        fe_fingertip_curve(50e3, 0.45, 0.03, 0.03, 3e3, [2e-3, 1e-3], cache=False)
    with pytest.raises(InvalidInput):
        FEContact(friction="glue")
    assert issubclass(FESolverFailed, GraspOptError)


def test_a_cached_curve_is_read_back_without_running_fe(tmp_path):
    strokes = np.array([1e-3, 2e-3])
    inputs = _inputs(50e3, 0.45, 0.03, 0.03, 3e3, strokes, FEFingertip(), FEMesh(), FEContact())
    fake = FECurve(
        strokes=strokes,
        pressure=np.array([3.5e3, 4.5e3]),
        force=np.array([0.1, 0.3]),
        contact_force=np.array([0.1, 0.3]),
        contact_radius=np.array([3e-3, 4e-3]),
        pole_depth=np.array([0.5e-3, 0.9e-3]),
        edge_drop=np.zeros(2),
        side_bulge=np.zeros(2),
        holder_reached=np.zeros(2, dtype=bool),
        newton_iterations=np.array([5, 6]),
        converged=np.ones(2, dtype=bool),
        meta={"inputs": json.loads(json.dumps(inputs))},
    )
    (tmp_path / f"curve-{_key(inputs)}.json").write_text(json.dumps(fake.to_dict()))
    got = fe_fingertip_curve(50e3, 0.45, 0.03, 0.03, 3e3, strokes, cache=tmp_path)
    np.testing.assert_array_equal(got.pressure, fake.pressure)
    assert got.pressure_at([1.5e-3])[0] == pytest.approx(4.0e3)
    # any other input is another key
    other = _inputs(51e3, 0.45, 0.03, 0.03, 3e3, strokes, FEFingertip(), FEMesh(), FEContact())
    assert _key(other) != _key(inputs)


def test_the_package_imports_without_ngsolve():
    code = (
        "import sys; import graspopt.validation.fe, graspopt.validation.fe.cases, graspopt.validation.fe.fingertip; "
        "print('ngsolve' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


# --------------------------------------------------------------------------------------------------
# the shipped table (no FE)
# --------------------------------------------------------------------------------------------------
def test_the_shipped_table_covers_the_case_set():
    table = load_table()
    assert DATA_FILE.is_file()
    assert len(table["cases"]) >= 12
    assert set(table["cases"]) == {c.name for c in CASES}
    es = [c.E for c in CASES]
    sizes = [v for c in CASES for v in (c.width, c.height)]
    assert min(es) <= 5e3 and max(es) >= 300e3
    assert min(sizes) == pytest.approx(10e-3) and max(sizes) == pytest.approx(60e-3)
    # faces narrower than the bag (2 x 11 mm): the 20 mm blocks and the chip, origami and sushi faces
    assert sum(c.width < 22e-3 for c in CASES) >= 5
    for name, (case, curve) in table_curves(table).items():
        assert curve.converged.sum() >= 10, name
        ok = curve.valid
        p = curve.pressure[ok]
        assert np.all(np.diff(p) > 0), name  # pressure rises with stroke
        assert p[0] >= case.p0, name
        # the floor's reaction and the summed contact tractions are the same force (equilibrium of the block)
        f, fc = curve.force[ok], curve.contact_force[ok]
        np.testing.assert_allclose(fc, f, rtol=0.02, atol=2e-3, err_msg=name)


def test_fe_cases_rows_have_model_and_engine_values():
    rows = fe_cases()
    assert len(rows) >= 12 * 5
    for r in rows:
        assert set(r) >= {"name", "model_value", "engine_value", "quantity"}
    cp_rows = [r for r in rows if r["quantity"] == "cp_mm"]
    # every case with a CP in its FE window (a knee, else a most nearly linear point) has a CP row
    with_cp = [
        n
        for n, (_, c) in table_curves().items()
        if np.isfinite(c.change_point("knee")) or np.isfinite(c.change_point("flattest"))
    ]
    assert len(cp_rows) == len(with_cp) >= 12


def test_fe_validation_report_shape():
    rep = fe_validation()
    assert rep["engine"] == "fe"
    assert isinstance(rep["ok"], bool)
    assert all("ok" in r for r in rep["cases"])


def _variants(change):
    sens = json.loads(SENSITIVITY_FILE.read_text())
    return {k: v for k, v in sens["variants"].items() if v["change"] == change}


def test_shipped_mesh_convergence_is_below_one_percent():
    """Measured once (regenerate with generate_sensitivity): halving every mesh size moves p by < 1 %."""
    runs = _variants("mesh/2")
    assert runs
    for name, v in runs.items():
        assert v["max_abs_rel_change"] < 0.01, name


def test_shipped_friction_changes_are_small():
    """Coulomb (mu 0.8, the default) against frictionless and full stick: the pressure moves by < 10 %, so either
    simpler law would do for p(s) (measured; the numbers are in the report)."""
    runs = {**_variants("friction=none"), **_variants("friction=stick")}
    assert runs
    for name, v in runs.items():
        assert v["max_abs_rel_change"] < 0.10, name


# --------------------------------------------------------------------------------------------------
# FE physics (NGSolve)
# --------------------------------------------------------------------------------------------------
def _thick_sphere_pressure(r_inner, inner, outer, mu):
    """Exact inflation of an incompressible neo-Hookean thick sphere (Ogden, Non-linear elastic deformations,
    Sec. 5.3): p = 2 mu [1/lb + 1/(4 lb^4) - 1/la - 1/(4 la^4)], la = r_a/A, lb = r_b/B, r_b^3 = r_a^3 + B^3 - A^3."""
    la = r_inner / inner
    rb = (r_inner**3 + outer**3 - inner**3) ** (1.0 / 3.0)
    lb = rb / outer
    return 2 * mu * (1 / lb + 1 / (4 * lb**4) - 1 / la - 1 / (4 * la**4))


@pytest.mark.parametrize("stretch", [1.05, 1.2, 1.5])
def test_held_volume_multiplier_is_the_thick_sphere_inflation_pressure(stretch):
    """The bag with a roller at the equator is a full sphere by symmetry: holding the enclosed volume of an
    inner stretch ``la`` (also past the pressure maximum at ~1.38), the multiplier must be the closed-form
    pressure. Tolerance: the FE rubber is compressible (nu 0.49), the closed form incompressible: 2 %."""
    _ngsolve()
    from graspopt.validation.fe.fingertip import fe_inflation

    tip = FEFingertip(clamp="roller", membrane_nu=0.49)
    a_in = tip.radius - tip.membrane_thickness
    vol = 2.0 / 3.0 * math.pi * (a_in * stretch) ** 3
    r = fe_inflation(volume_m3=vol, fingertip=tip)
    assert r["r_inner_pole"] / a_in == pytest.approx(stretch, rel=1e-4)  # the shape is the sphere's
    mu = tip.membrane_E / (2 * (1 + tip.membrane_nu))
    assert r["pressure"] == pytest.approx(_thick_sphere_pressure(r["r_inner_pole"], a_in, tip.radius, mu), rel=0.02)


def test_pressure_and_volume_control_agree():
    _ngsolve()
    from graspopt.validation.fe.fingertip import fe_inflation

    tip = FEFingertip()
    a = fe_inflation(pressure_pa=6e3, fingertip=tip)
    b = fe_inflation(volume_m3=a["volume"], fingertip=tip)
    assert b["pressure"] == pytest.approx(6e3, rel=1e-6)
    assert a["volume0"] == pytest.approx(2.0 / 3.0 * math.pi * (tip.radius - tip.membrane_thickness) ** 3, rel=1e-6)


def test_rigid_flat_pole_on_the_flat_and_pascal_at_large_contact():
    """A very stiff block is a rigid flat: the pole sits on it (penetration ~ p / penalty), the floor's reaction
    equals the summed contact tractions, and once the patch is wide the force is p x patch area (Pascal's law:
    the membrane leaves a flat contact tangentially, so its tension adds no axial force)."""
    _ngsolve()
    strokes = np.array([1e-3, 4e-3, 5e-3])
    c = fe_fingertip_curve(
        2e9, 0.3, 0.03, 0.01, 3e3, strokes, contact=FEContact(friction="none"), mesh=FEMesh(h_block=4e-3), cache=False
    )
    assert np.all(c.converged)
    np.testing.assert_allclose(c.pole_depth, 0.0, atol=2e-5)  # 20 um: penetration under 64 kPa is 6 um
    np.testing.assert_allclose(c.contact_force, c.force, rtol=1e-3)
    pascal = c.force / (c.pressure * math.pi * c.contact_radius**2)
    assert pascal[1:] == pytest.approx(1.0, abs=0.05)
    assert pascal[0] > 1.2  # at 1 mm the shell's own stiffness still carries part of the load
    assert np.all(np.abs(c.edge_drop) < 1e-6)


@pytest.mark.slow
def test_mesh_convergence_below_one_percent():
    """Halving every mesh size changes the pressure by < 1 % (E 50 kPa, 30 x 30 mm, to 6 mm)."""
    _ngsolve()
    strokes = np.arange(1e-3, 6.01e-3, 1e-3)
    base = fe_fingertip_curve(50e3, 0.45, 0.03, 0.03, 3e3, strokes, cache=False)
    fine = fe_fingertip_curve(50e3, 0.45, 0.03, 0.03, 3e3, strokes, mesh=FEMesh().refined(2.0), cache=False)
    np.testing.assert_allclose(base.pressure, fine.pressure, rtol=0.01)
