"""Solver back-ends for a conic program of fixed structure, re-solved with new numbers.

The form is Clarabel's: ``minimise q'x  s.t.  A x + s = b,  s in K``, ``K`` a product of cones given as
``(kind, dim)`` with kind ``"zero"``, ``"nonneg"`` or ``"soc"``; ``A`` a CSC pattern (``indptr``,
``indices``, row indices in any order within a column) whose values change between solves. Every
back-end returns a :class:`ConicResult` with Clarabel's status names and sign conventions, so the
formulation code (:class:`graspopt.planning.socp.fast.FastSOCP`, and any other formulation that writes
this form) does not depend on which one runs:

- ``"ipm"`` (default): the compiled interior-point method of :mod:`graspopt._socp_c` (no SciPy,
  no allocation per solve). If it stops without an answer (``MaxIterations``/``NumericalError``) the
  same data are solved again by Clarabel, automatically (``ConicResult.fallback``).
- ``"clarabel"``: ``clarabel.DefaultSolver`` with in-place data updates (the reference).
- ``"qoco"``: QOCO (PyPI ``qoco``, optional extra ``graspopt[qoco]``), for comparison in the bench.

Use::

    be = make_backend("ipm", n, indptr, indices, cones)
    be.load(data, b, q)          # first call sets up; later calls only replace numbers
    be.set_b(idx, values)        # a few entries of b
    res = be.solve()             # ConicResult(status, x, z, iterations, solver, fallback)
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt._socp_c import STATUS as _STATUS
from graspopt.errors import InvalidInput

__all__ = ["ConicResult", "SOLVERS", "make_backend", "default_solver"]

log = logging.getLogger(__name__)

SOLVERS = ("ipm", "clarabel", "qoco")
#: Clarabel's statuses that are an answer (a solution or a certificate of infeasibility)
_ANSWERS = ("Solved", "AlmostSolved", "PrimalInfeasible", "DualInfeasible", "AlmostPrimalInfeasible",
            "AlmostDualInfeasible")  # fmt: skip
Cones = Sequence[tuple[str, int]]


@dataclass(eq=False)  # identity equality: array fields have no truth value, no hash
class ConicResult:
    """``status``: ``"Solved"``, ``"AlmostSolved"``, ``"PrimalInfeasible"``, ``"DualInfeasible"``, ...;
    ``x`` (n,), ``z`` (rows,) with ``A'z + q = 0``; ``solver`` names who answered."""

    status: str
    x: np.ndarray
    z: np.ndarray
    iterations: int
    solver: str
    solve_s: float = 0.0
    fallback: bool = False


def default_solver() -> str:
    """``"ipm"`` when the compiled solver is built, else ``"clarabel"``."""
    from graspopt import _socp_c

    return "ipm" if _socp_c.available() else "clarabel"


class _Backend:
    name = ""

    def __init__(self, n: int, indptr: np.ndarray, indices: np.ndarray, cones: Cones, settings: dict[str, Any]):
        self.n = int(n)
        self.indptr = np.asarray(indptr, dtype=np.int64)
        self.indices = np.asarray(indices, dtype=np.int64)
        self.cones = [(str(k), int(d)) for k, d in cones]
        self.rows = sum(d for _, d in self.cones)
        self.settings = dict(settings)
        self.data: np.ndarray | None = None
        self.b: np.ndarray | None = None
        self.q: np.ndarray | None = None

    def load(self, data: np.ndarray, b: np.ndarray, q: np.ndarray, *, copy: bool = True) -> None:
        """New numbers; ``copy=False`` when the caller hands over a fresh float64 ``b`` (``set_b`` writes into it)."""
        self.data, self.b, self.q = data, (np.array(b, dtype=float) if copy else b), q

    def set_b(self, idx: np.ndarray, values: np.ndarray) -> None:
        assert self.b is not None
        self.b[idx] = values

    def solve(self) -> ConicResult:  # pragma: no cover - abstract
        raise NotImplementedError

    def solve_raw(self) -> tuple[np.ndarray, np.ndarray, int, str, float] | ConicResult:
        """``(x, z, iterations, solver, seconds)`` if the problem was solved, else the
        :class:`ConicResult` of :meth:`solve`: the re-solve path, without building a result object."""
        r = self.solve()
        if r.status in ("Solved", "AlmostSolved"):
            return r.x, r.z, r.iterations, r.solver, r.solve_s
        return r


class ClarabelBackend(_Backend):
    """Clarabel's own Python API; data updated in place after the first set-up."""

    name = "clarabel-direct"

    def __init__(self, *a: Any, **kw: Any) -> None:
        super().__init__(*a, **kw)
        self._solver: Any = None
        self._dirty_A = self._dirty_b = False
        self.build_s = 0.0

    def load(self, data: np.ndarray, b: np.ndarray, q: np.ndarray, *, copy: bool = True) -> None:
        super().load(data, b, q, copy=copy)
        self._dirty_A = self._dirty_b = True

    def set_b(self, idx: np.ndarray, values: np.ndarray) -> None:
        super().set_b(idx, values)
        if self._solver is not None and not self._dirty_b:
            self._solver.update(b=(np.asarray(idx), np.asarray(values, dtype=float)))

    def _sync(self) -> None:
        import clarabel

        if self._solver is None:
            from scipy import sparse

            t0 = time.perf_counter()
            A = sparse.csc_matrix((self.data, self.indices, self.indptr), shape=(self.rows, self.n))
            P = sparse.csc_matrix((self.n, self.n))
            make = {"zero": clarabel.ZeroConeT, "nonneg": clarabel.NonnegativeConeT, "soc": clarabel.SecondOrderConeT}
            cones = [make[k](d) for k, d in self.cones]
            st = clarabel.DefaultSettings()
            st.verbose = False
            st.presolve_enable = False
            st.input_sparse_dropzeros = False
            st.chordal_decomposition_enable = False
            st.iterative_refinement_enable = False  # measured: same accuracy here, ~30 % faster
            for key, v in self.settings.items():
                setattr(st, key, v)
            self._solver = clarabel.DefaultSolver(P, self.q, A, self.b, cones, st)
            self.build_s = time.perf_counter() - t0
        elif self._dirty_A or self._dirty_b:
            self._solver.update(A=self.data, b=self.b)
        self._dirty_A = self._dirty_b = False

    def raw_solve(self) -> Any:
        """Clarabel's own solve (after syncing the data): for the bench's solver-only timing."""
        self._sync()
        return self._solver.solve()

    def solve(self) -> ConicResult:
        self._sync()
        t0 = time.perf_counter()
        sol = self._solver.solve()
        status = str(sol.status)
        if status not in _ANSWERS and not self.settings.get("iterative_refinement_enable", False):
            # no answer from the in-place update (its equilibration is the first data's) without refinement: the
            # same data once more, set up afresh with iterative refinement (measured: the STU statics bench's
            # re-solves stopped with InsufficientProgress, each solved so)
            log.debug("clarabel stopped with %s: set up again with iterative refinement", status)
            self.settings["iterative_refinement_enable"] = True
            self._solver = None
            self._sync()
            sol = self._solver.solve()
            status = str(sol.status)
        dt = time.perf_counter() - t0
        return ConicResult(status, np.asarray(sol.x), np.asarray(sol.z), int(sol.iterations), self.name, dt)


#: where the compiled method stops without an answer at its tolerance, with and without refinement, it is run once more
#: to a tolerance this many times looser before Clarabel (chosen: an answer within 1e-7 of the data's scale; the STU
#: peak stroke's SOCP with the skin's friction rows ends in NumericalError at its 8th iterate at 1e-8 and is solved in
#: 7 at 1e-7, to Clarabel's answer within 1e-8)
LOOSE_FACTOR = 10.0


class IPMBackend(_Backend):
    """The compiled interior-point method. If it stops without an answer, the same method with iterative
    refinement of every KKT solve tries again (slower, robust to badly scaled data), then the method to a looser
    tolerance (:data:`LOOSE_FACTOR`), then Clarabel."""

    name = "ipm"

    def __init__(self, *a: Any, **kw: Any) -> None:
        super().__init__(*a, **kw)
        from graspopt._socp_c import ConicIPM

        s = self.settings
        self.ipm = ConicIPM(
            self.n,
            self.indptr,
            self.indices,
            self.cones,
            tol=float(s.get("tol", 1e-8)),
            max_iter=int(s.get("max_iter", 60)),
        )
        self._fallback: ClarabelBackend | None = None
        self._refined: Any = None
        self._loose: Any = None
        self.n_fallbacks = 0
        self.n_refined = 0
        self.n_loose = 0

    def raw_solve(self) -> Any:
        return self.ipm.solve(self.data, self.b, self.q)

    def solve_raw(self) -> tuple[np.ndarray, np.ndarray, int, str, float] | ConicResult:
        t0 = time.perf_counter()
        code, x, z, it = self.ipm.solve_xz(self.data, self.b, self.q)
        if code == 0:
            return x, z, it, self.name, time.perf_counter() - t0
        return self._finish(code, x, z, it, t0)

    def solve(self) -> ConicResult:
        t0 = time.perf_counter()
        code, x, z, it = self.ipm.solve_xz(self.data, self.b, self.q)
        return self._finish(code, x, z, it, t0)

    def _finish(self, code: int, x: np.ndarray, z: np.ndarray, it: int, t0: float) -> ConicResult:
        """The result of the compiled solve, or of the refined retry / Clarabel when it has no answer."""
        dt = time.perf_counter() - t0
        if code <= 2:  # Solved, PrimalInfeasible, DualInfeasible
            return ConicResult(_STATUS[code], x, z, it, self.name, dt)
        if self._refined is None:
            self._refined = refined_ipm(self.ipm, self.indptr, self.indices, self.cones)
        r2 = self._refined.solve(self.data, self.b, self.q)
        if r2.status in ("Solved", "PrimalInfeasible", "DualInfeasible"):
            self.n_refined += 1
            dt = time.perf_counter() - t0
            return ConicResult(r2.status, r2.x, r2.z, it + r2.iterations, self.name + "-refined", dt)
        if self._loose is None:  # the same method to a tolerance LOOSE_FACTOR x looser (module constant's note)
            from graspopt._socp_c import ConicIPM

            tol = float(self.settings.get("tol", 1e-8)) * LOOSE_FACTOR
            self._loose = ConicIPM(self.n, self.indptr, self.indices, self.cones, tol=tol,
                                   max_iter=int(self.settings.get("max_iter", 60)))  # fmt: skip
        r3 = self._loose.solve(self.data, self.b, self.q)
        if r3.status in ("Solved", "PrimalInfeasible", "DualInfeasible"):
            self.n_loose += 1
            dt = time.perf_counter() - t0
            return ConicResult(r3.status, r3.x, r3.z, it + r3.iterations, self.name + "-loose", dt)
        self.n_fallbacks += 1
        log.debug("ipm stopped with %s after %d iterations: re-solving with Clarabel", _STATUS[code], it)
        if self._fallback is None:
            # with iterative refinement (off in the direct back-end for speed): the fallback is for data the IPM
            # could not solve, where Clarabel without it can stall too (InsufficientProgress)
            self._fallback = ClarabelBackend(
                self.n, self.indptr, self.indices, self.cones, {"iterative_refinement_enable": True}
            )
        self._fallback.load(self.data, self.b, self.q)
        res = self._fallback.solve()
        res.fallback = True
        return res


def refined_ipm(ipm: Any, indptr: np.ndarray, indices: np.ndarray, cones: Cones) -> Any:
    """A twin of the ConicIPM ``ipm`` that refines every KKT solve (up to 3 steps against the exact matrix)."""
    from graspopt._socp_c import ConicIPM

    return ConicIPM(ipm.n, indptr, indices, cones, tol=ipm.tol, max_iter=ipm.max_iter, refine=3)


class QOCOBackend(_Backend):
    """QOCO (optional dependency). Its form separates equalities ``A x = b`` from cone rows
    ``G x <= h`` (``l`` non-negative rows, then the second-order cones); rows are re-ordered here."""

    name = "qoco"

    def __init__(self, *a: Any, **kw: Any) -> None:
        super().__init__(*a, **kw)
        try:
            import qoco  # noqa: F401
        except ImportError as e:
            raise InvalidInput("solver = 'qoco': install the extra: pip install 'graspopt[qoco]'", key="solver") from e
        groups: dict[str, list[np.ndarray]] = {"zero": [], "nonneg": [], "soc": []}
        self._soc: list[int] = []
        r = 0
        for k, d in self.cones:
            groups[k].append(np.arange(r, r + d))
            if k == "soc":
                self._soc.append(d)
            r += d
        cat = [np.concatenate(g) if g else np.zeros(0, np.int64) for g in groups.values()]
        self._eq, self._nn, self._sc = cat
        self._solver: Any = None

    def solve(self) -> ConicResult:
        import qoco

        cone_rows = np.concatenate([self._nn, self._sc])
        t0 = time.perf_counter()
        if self._solver is None:
            from scipy import sparse

            # the row split once, as index maps into the CSC values (explicit zeros kept: values are 1-based)
            tag = sparse.csc_matrix(
                (np.arange(1.0, self.indices.size + 1), self.indices, self.indptr), (self.rows, self.n)
            )
            Aeq, G = tag[self._eq].tocsc(), tag[cone_rows].tocsc()
            Aeq.sort_indices()
            G.sort_indices()
            self._maps = (Aeq.data.astype(np.int64) - 1, G.data.astype(np.int64) - 1)
            Aeq.data, G.data = self.data[self._maps[0]], self.data[self._maps[1]]
            self._solver = qoco.QOCO()
            self._solver.setup(
                self.n,
                G.shape[0],
                Aeq.shape[0],
                None,
                self.q,
                Aeq,
                self.b[self._eq],
                G,
                self.b[cone_rows],
                self._nn.size,
                len(self._soc),
                np.array(self._soc, dtype=np.int32),
                verbose=False,
                abstol=1e-8,
                reltol=1e-8,
            )
        else:
            self._solver.update_matrix_data(A=self.data[self._maps[0]], G=self.data[self._maps[1]])
            self._solver.update_vector_data(b=self.b[self._eq], h=self.b[cone_rows])
        sol = self._solver.solve()
        dt = time.perf_counter() - t0
        z = np.zeros(self.rows)
        z[self._eq] = sol.y
        z[cone_rows] = sol.z
        status = {"QOCO_SOLVED": "Solved", "QOCO_SOLVED_INACCURATE": "AlmostSolved"}.get(
            str(sol.status), str(sol.status)
        )
        return ConicResult(status, np.asarray(sol.x), z, int(sol.iters), self.name, dt)

    raw_solve = solve


def make_backend(
    solver: str, n: int, indptr: np.ndarray, indices: np.ndarray, cones: Cones, settings: dict[str, Any] | None = None
) -> _Backend:
    """A back-end for one structure (see the module docstring)."""
    kinds = {"ipm": IPMBackend, "clarabel": ClarabelBackend, "qoco": QOCOBackend}
    if solver not in kinds:
        raise InvalidInput(f"solver = {solver!r}: expected one of {', '.join(SOLVERS)}", key="solver", value=solver)
    if solver == "ipm":
        from graspopt import _socp_c

        if not _socp_c.available():
            log.warning("the compiled SOCP solver is not built; using Clarabel (run `pip install -e .`)")
            return ClarabelBackend(n, indptr, indices, cones, settings or {})
    return kinds[solver](n, indptr, indices, cones, settings or {})
