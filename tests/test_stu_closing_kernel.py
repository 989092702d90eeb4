"""The STU closing's step, compiled (``graspopt._socp_c._closing``, closing_kernels.c) against its NumPy form and
against an independent QP solver (cvxpy with Clarabel) on the same problems.

The step is ``min ½ pᵀHp + gᵀp`` on ``Σ p = 0`` and ``lo <= p <= hi`` (:func:`graspopt.mechanics.stu.closing_energy.
_box_qp`). Problems: random positive definite ``H`` of the closing's sizes (5-50 joints), with some joints at a
bound as in the closing (``lo = 0``: a joint on its lower limit), seeded.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import graspopt
from graspopt.mechanics.stu import closing_energy as ce

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(ce._closing is None, reason="the compiled closing kernel is not built")


def _problem(rng: np.random.Generator, n: int):
    A = rng.normal(size=(n, n))
    H = A @ A.T + n * np.diag(rng.uniform(0.1, 2.0, n))
    g = rng.normal(size=n) * 10.0
    lo = -rng.uniform(0.0, 0.2, n)
    lo[rng.random(n) < 0.3] = 0.0  # joints on their lower limit
    hi = rng.uniform(0.01, 0.2, n)
    return H, g, lo, hi


@pytest.mark.parametrize("seed", range(12))
def test_compiled_step_is_the_numpy_step_and_the_qp_optimum(seed):
    """Compiled and NumPy steps within 1e-10 (relative to the step), both at Clarabel's optimum within 1e-6."""
    cp = pytest.importorskip("cvxpy")
    rng = np.random.default_rng(4100 + seed)
    n = int(rng.integers(5, 51))
    H, g, lo, hi = _problem(rng, n)
    p_c = ce._box_qp(H, g, lo, hi)
    p_n = ce._box_qp_numpy(H, g, lo, hi)
    scale = 1.0 + float(np.abs(p_n).max())
    assert np.abs(p_c - p_n).max() <= 1e-10 * scale
    x = cp.Variable(n)
    prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(x, cp.psd_wrap(H)) + g @ x), [cp.sum(x) == 0, x >= lo, x <= hi])
    prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
    assert prob.status == "optimal"
    assert np.abs(p_c - x.value).max() <= 1e-6 * scale
    assert abs(p_c.sum()) <= 1e-12 * scale and np.all(p_c >= lo - 1e-15) and np.all(p_c <= hi + 1e-15)


def test_not_positive_definite_raises_as_the_numpy_form():
    """A free block that is not positive definite is a LinAlgError (the closing's Newton step then stops)."""
    H = np.array([[1.0, 0.0], [0.0, -1.0]])
    with pytest.raises(np.linalg.LinAlgError):
        ce._box_qp(H, np.array([1.0, -1.0]), np.array([-1.0, -1.0]), np.array([1.0, 1.0]))


@pytest.mark.parametrize("name", ["stu_soccer_ball", "stu_paper_rmin_polyethylene", "stu_fountain_pen"])
def test_closing_with_the_kernel_is_the_numpy_closing(name, monkeypatch):
    """The closing from the open hand on shipped files: joints within 1e-9 rad and the same seals, with and without
    the kernel."""
    from graspopt.kinematics.model import stu_model
    from graspopt.mechanics.stu import geometry as stu
    from graspopt.mechanics.stu.formation import formation
    from graspopt.mechanics.stu.lip import lip_reach
    from graspopt.mechanics.stu.statics import statics_at_wrap

    prob = graspopt.load_problem(ROOT / "problems" / f"{name}.toml")
    g, obj = prob.gripper, prob.object
    mode = stu.select_mode(stu.HandGeometry.from_spec(g), obj.radius).mode
    wrap, st = statics_at_wrap(g, obj.radius, mode, stu_model(g))
    s_ref = float(np.max(st.D.T @ st.q))
    kw = dict(sphere=obj.kind == "sphere", lip_reach=lip_reach(g, g.vacuum_max))
    f_c = formation(g, wrap.radius, float(wrap.center[2]), s_ref, **kw)
    monkeypatch.setattr(ce, "_closing", None)
    f_n = formation(g, wrap.radius, float(wrap.center[2]), s_ref, **kw)
    assert np.abs(np.asarray(f_c.q) - np.asarray(f_n.q)).max() <= 1e-9
    assert np.array_equal(np.isfinite(f_c.cup_sealed_at), np.isfinite(f_n.cup_sealed_at))
