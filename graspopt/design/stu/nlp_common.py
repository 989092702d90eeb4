"""What the two full-statics design NLPs share (:mod:`graspopt.design.stu.optimize_statics`, the epigraph form;
:mod:`graspopt.design.stu.optimize_peak`, the peak form): the size-ratio objective of eqs. (2), (5) with eq. (4) and
the feasibility rows on the scaled design variables, and IPOPT's base options."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from graspopt.design.stu.geometry import feasibility_rows
from graspopt.design.stu.hold_grad import DESIGN_ORDER

__all__ = ["SCALE", "SizeRatioNLP", "size_ratio_nlp", "ipopt_options", "jacobian_callback"]

#: the decision variables' units per SI unit of DESIGN_ORDER: millimetres and radians
SCALE = np.array([1e-3, 1.0, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3])


@dataclass
class SizeRatioNLP:
    """``X`` (7, scaled), ``beta``, ``xs`` (the design in SI, CasADi), the objective ``f`` (minus the log size
    ratio) and the rows ``g`` with their bounds ``lbg``/``ubg`` (eq. 4 and the feasibility rows; the cases' rows
    are appended by the caller)."""

    X: Any
    beta: Any
    xs: Any
    f: Any
    g: list
    lbg: list
    ubg: list


def size_ratio_nlp(settings: Any, n: int) -> SizeRatioNLP:
    """The size-ratio objective and the geometric rows for ``n`` cup sets (:class:`SizeRatioNLP`)."""
    import casadi as ca

    X = ca.MX.sym("x", 7)
    beta = ca.MX.sym("beta")
    v = {k: X[i] * SCALE[i] for i, k in enumerate(DESIGN_ORDER)}
    s_, theta, length, l_end = v["s"], v["theta"], v["length"], v["l_end"]
    lx2, rc, pitch = v["root_bend_length"], v["cup_radius"], v["cup_pitch"]
    h = theta / 2
    r_max = (s_ / (2 * ca.sin(h)) + length - l_end) * ca.tan(h)
    r_min = (s_ + 2 * length * ca.sin(h)) / (2 * ca.cos(h) + theta * ca.sin(h))
    rr = 2 * lx2 / (theta + beta)
    g4 = s_ / 2 - rr * ca.cos(h) + rr * ca.cos(beta / 2) - (length - lx2) * ca.sin(beta / 2)
    r_sohe = l_end * ca.tan(beta / 2)
    feas = feasibility_rows(settings, rc, l_end, pitch, length, n, lx2, r_min, h, r_sohe)
    xs = ca.vertcat(*[X[i] * SCALE[i] for i in range(7)])
    return SizeRatioNLP(
        X=X,
        beta=beta,
        xs=xs,
        f=-(ca.log(r_max) - ca.log(r_sohe)),
        g=[g4 * 1e3, *feas],
        lbg=[0.0] * (1 + len(feas)),
        ubg=[0.0] + [ca.inf] * len(feas),
    )


def ipopt_options(max_iter: int, extra: dict[str, Any]) -> dict[str, Any]:
    """CasADi's ``nlpsol`` options: quiet IPOPT, limited-memory Hessian, ``max_iter``, tolerances 1e-6 (the NLP) and
    1e-8 (the rows), no bound relaxation (the parameters stay inside the study's bounds), then ``extra``."""
    opts = {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.hessian_approximation": "limited-memory",
        "ipopt.max_iter": int(max_iter),
        "ipopt.tol": 1e-6,
        "ipopt.constr_viol_tol": 1e-8,
        "ipopt.bound_relax_factor": 0.0,
    }
    opts.update({f"ipopt.{k}": v for k, v in extra.items()})
    return opts


def jacobian_callback(name: str, n_in: int, n_out: int, evaluate: Any) -> Any:
    """A :class:`casadi.Callback` of one dense input (``n_in``) and one dense output (``n_out``) whose Jacobian is a
    second callback: ``evaluate(v (n_in,), jac: bool) -> (value (n_out,), J (n_out, n_in) or None)`` (the caller
    caches per point: the Jacobian follows a value at the same point)."""
    import casadi as ca

    class Jac(ca.Callback):
        def __init__(self, jname: str) -> None:
            ca.Callback.__init__(self)
            self.construct(jname, {})

        def get_n_in(self) -> int:
            return 2

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense(n_in, 1) if i == 0 else ca.Sparsity.dense(n_out, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return ca.Sparsity.dense(n_out, n_in)

        def eval(self, arg: Any) -> list[Any]:
            return [np.asarray(evaluate(np.array(arg[0]).ravel(), True)[1]).reshape(n_out, n_in)]

    class Value(ca.Callback):
        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.construct(name, {"enable_fd": False})

        def get_n_in(self) -> int:
            return 1

        def get_n_out(self) -> int:
            return 1

        def get_sparsity_in(self, i: int) -> Any:
            return ca.Sparsity.dense(n_in, 1)

        def get_sparsity_out(self, i: int) -> Any:
            return ca.Sparsity.dense(n_out, 1)

        def eval(self, arg: Any) -> list[Any]:
            return [np.atleast_1d(evaluate(np.array(arg[0]).ravel(), False)[0])]

        def has_jacobian(self) -> bool:
            return True

        def get_jacobian(self, jname: str, inames: Any, onames: Any, opts: Any) -> Any:
            self.jac = Jac(jname)  # kept alive with its parent
            return self.jac

    return Value()
