"""Finite-element model of a sheet's edge on a fingertip (NGSolve, plane strain; imported lazily).

The local contact of bent-sheet grasping, as built (bent-sheet paper Sec. II-A, Fig. 3): the side view through the
fingertip's apex, per unit depth along the edge. Nothing here imports the planner's contact model.

- **Sheet end**: the PET strip of thickness ``t`` (0.41 mm) with a rounded end of radius t/2, straight over the
  contact (the pinned end of the bent sheet carries no moment, so its curvature is zero there), at the sheet's end
  rotation ``angle``. It is an **analytic rigid obstacle** (a capsule: the signed distance to a segment minus
  t/2), not a meshed body: PET (E ≈ 3-4 GPa) is 10³-10⁴× stiffer than silicone or the bag, so its local
  deformation is nil, and an analytic gap cannot cut through a discrete surface. Its position ``(U_x, U_y)`` is
  the model's control: ``U_x`` pushed (displacement control) then held where the push left it during the drag
  (``drag_control="displacement"``, as the grasp's fixed stroke; ``"force"`` holds the push's normal force
  instead, ``U_x`` then a global unknown), ``U_y`` the drag across the grasp axis (the sheet's end load). The sheet's global
  bending is *not* here: it is the elastica of the coupling (:mod:`graspopt.validation.fe.sheet`).
- **Tips** (radius 11 mm, the paper's tips being of one shape): ``"silicone"`` a solid compressible neo-Hookean
  disc (E 1 MPa, ν 0.45; forces per unit depth scale with E, the ratio V'/N' at a given depth does not),
  ``"abs"`` the same disc in ABS (E 2.3 GPa), ``"fluid"`` a neo-Hookean ring (nitrile, t 0.5 mm, E 2 MPa,
  ν 0.45: the membrane of the fluid-fingertip FE, ``FEFingertip`` of the fragile issue's model) loaded on its
  inside by the oil's uniform pressure ``pressure`` (a follower load, the work conjugate of the enclosed area:
  Pascal's law, the oil unmeshed and held at the bag's pressure). In every tip the back half of the outer
  surface (and the ring's inner surface there) sits in the rigid holder (clamped).
- **Contact**: penalty on the analytic gap (``k_n`` scaled with the tip's modulus: ≈ 1 µm of penetration at
  the contact's pressures) and regularised incremental Coulomb friction, μ the skin's (nitrile on PET, every
  tip covered alike), traction ``−μ t_n s / √(s² + ε²)`` on the slip increment ``s`` of the step relative to the
  obstacle (ε 0.1 µm; on silicone 0.1 of the load step, at least 1 µm: see the code).
- **Mesh**: P2 on curved geometry; elements of ``h_contact`` (default 0.04 mm, 5 per edge radius) on the front
  arc within ``fine_arc`` of the apex, graded to 0.5 mm elsewhere on the front and coarser behind.
- **Loading and record**: push to ``depth`` from first touch (after inflation), then drag in steps with the push
  held (displacement control). Each load step starts from a secant predictor (the last step's increment,
  scaled), Newton is damped by backtracking on the residual and a stagnating one cuts the step (halved up to 5
  times); a step that goes through at once doubles the next. Per drag step: V', N' (the obstacle's reaction,
  per unit depth), the contact's slip (traction-weighted mean slip increment, summed), the traction-weighted
  mean contact normal's tilt from the grasp axis (positive towards the load; negative: the tip envelops the
  edge), and the contact centroid's position across the axis. The run stops once the stick has failed
  (V'/N' more than 1 % below its peak for 3 steps, or slip per step ≥ 95 % of the drag step for
  ``slide_steps`` steps), at ``drag``, or when a step stalls at every cut (``sliding`` false: the record's
  largest V'/N' is then only a lower bound on the limit). Each drag step also records the tip's min det F and
  smallest principal stretch, the edge's penetration and the shares of N' on the sheet's face and sliding; a
  stall records its Newton trace and where det F and the stretch are smallest (why a silicone drag stalls: the
  surface ahead of the sticking edge is crushed, docs/models/sheet.md). ``drag_mode="slide"`` records the fully
  sliding state at each position instead (:mod:`graspopt.validation.fe.sheet_slide`), a second method for the limit.

Units: mm, kPa inside; a force per unit depth is kPa·mm = N/m. Results are SI.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from graspopt.errors import InvalidInput, SolverFailed
from graspopt.validation.fe.sheet_edge_case import (
    FE_KERNEL_VERSION,
    MEMBRANE,
    TIP_MATERIALS,
    ContactCase,
    ContactCurve,
    contact_mesh,
)
from graspopt.validation.fe.sheet_slide import slide_drag as _slide_drag

__all__ = ["ContactCase", "ContactCurve", "simulate_contact", "TIP_MATERIALS", "MEMBRANE", "FE_KERNEL_VERSION"]

log = logging.getLogger(__name__)


def simulate_contact(
    case: ContactCase,
    *,
    h_contact: float = 0.04,
    fine_arc: float = 2.5,
    order: int = 2,
    slide_steps: int = 6,
    drag_control: str = "displacement",
    drag_spring: float = 0.0,
    damping: float = 0.0,
    peak_drop: float = 0.01,
    peak_steps: int = 3,
    friction_eps: float | None = None,
    friction_rate: float | None = None,
    penalty_smoothing: float | None = None,
    penalty_scale: float = 1.0,
    max_cuts: int = 5,
    eps_continuation: tuple[float, ...] = (),
    edge_blend: float = 0.0,
    drag_mode: str = "stick",
    slide_sign_width: float = 0.05,
    slide_from: float | None = None,
    slide_after: float | None = None,
) -> ContactCurve:
    """Run the push and the drag of ``case`` (module docstring); ``h_contact`` [mm] the element size on the
    ``fine_arc`` [mm] about the apex. The drag stops at gross sliding or once the limit is passed: V'/N' has
    stayed more than ``peak_drop`` (relative) below its largest value for ``peak_steps`` steps (the stick has
    failed; driving far into sliding adds nothing to the limit and costs most of the run). ``friction_eps`` [mm]
    the friction's regularisation (``friction_rate``: as a fraction of the load step), ``penalty_smoothing`` [mm] the normal penalty's (defaults per tip, see the
    code); ``penalty_scale`` multiplies the silicone penalty (100 E). ``max_cuts`` the halvings of a drag step
    before it counts as stalled; ``eps_continuation`` (factors > 1, decreasing, e.g. (30, 10, 3)) retries a failed
    step through a sequence of smoother friction laws (ε × each factor, then ε). ``drag_spring`` [Pa = N/m per m]
    (force control only): the push behind a spring, N' = N'_push + k (U_x − U_x,push) (the sheet's own normal
    compliance in place of a held force). ``damping`` (≥ 0, a fraction of E / R²): the drag's viscous
    stabilisation, a body force c (u − u_prev) on the tip (recorded in ``damping_force``). ``edge_blend`` [mm]
    smooths the gap's kink where the edge's round end meets its flat face (the segment's end clamp replaced by
    (λ + √(λ² + δ²)) / 2: the surface moves by ≤ δ² / (8 · t/2), 0.24 µm at δ 0.02 mm). Defaults: the shipped table's
    numerics. ``drag_mode="slide"``: the contact held fully sliding instead of dragged through its stick phase
    (:mod:`graspopt.validation.fe.sheet_slide`; ``slide_sign_width`` the slip sign's smoothing in |τ_y|,
    ``slide_from`` [mm] push in stick only that deep and the rest already sliding, ``slide_after`` [mm] switch to
    sliding after that much stick drag). Raises :class:`SolverFailed` if Newton stalls in the push even at 1/32 of a step; a stalled drag ends
    the record there."""
    if drag_mode not in ("stick", "slide"):
        raise InvalidInput(f"drag_mode = {drag_mode!r}: expected stick or slide", key="drag_mode", value=drag_mode)
    if drag_control not in ("displacement", "force"):
        raise InvalidInput(f"drag_control = {drag_control!r}: expected displacement or force", key="drag_control")
    if not (math.isfinite(damping) and damping >= 0):
        raise InvalidInput(f"damping = {damping!r}: expected >= 0 (a fraction of E / R^2)", key="damping")
    if not (math.isfinite(edge_blend) and edge_blend >= 0):
        raise InvalidInput(f"edge_blend = {edge_blend!r} mm: expected >= 0", key="edge_blend")
    if not (math.isfinite(drag_spring) and drag_spring >= 0):
        raise InvalidInput(f"drag_spring = {drag_spring!r} Pa: expected >= 0", key="drag_spring")
    try:
        import ngsolve as ng
    except ImportError:  # pragma: no cover - the extra is missing
        raise InvalidInput("the FE check needs NGSolve: pip install 'graspopt[fe]'", key="engine") from None
    ng.SetNumThreads(1)
    fluid = case.tip == "fluid"
    contact_arc = 1.2 * math.sqrt(2 * case.radius * 1e3 * case.depth * 1e3)  # ≈ the contact's half-width [mm]
    mesh = contact_mesh(case, h_contact, fine_arc, contact_arc)
    R = case.radius * 1e3
    t = case.thickness * 1e3
    if fluid:
        E, nu, _ = MEMBRANE
    else:
        E, nu = TIP_MATERIALS[case.tip]
    mu_l, lam_l = E / (2 * (1 + nu)), E * nu / ((1 + nu) * (1 - 2 * nu))
    clamp = "back|inner_back" if fluid else "back"
    V = ng.VectorH1(mesh, order=order, dirichlet=clamp)
    X = ng.FESpace([V, ng.NumberSpace(mesh)])
    (u, ux), (v, vx) = X.TnT()
    gf = ng.GridFunction(X)
    gu, gux = gf.components
    prev = ng.GridFunction(V)
    par = {k: ng.Parameter(0.0) for k in ("Uy", "Uy_prev", "Ux_prev", "Uxt", "N", "mode", "p", "Ux0", "bias")}
    k_spring = ng.Parameter(drag_spring * 1e-3)  # [kPa]: N' per unit depth [kPa mm] per mm of the edge's x
    area = ng.Integrate(ng.CF(1.0), mesh)

    Id = ng.Id(2)
    F = Id + ng.Grad(u)
    C = F.trans * F
    J = ng.Det(F)
    Cinv = ng.Inv(C)
    S = mu_l * (Id - Cinv) + lam_l * ng.log(J) * Cinv  # compressible neo-Hookean, 2nd Piola-Kirchhoff
    a = ng.BilinearForm(X, symmetric=False)
    a += ng.InnerProduct(F * S, ng.Grad(v)) * ng.dx
    if fluid:
        # the oil's uniform pressure on the ring's inner face (a follower load p cof(F) N): NGSolve's normal on
        # the counter-clockwise inner circle points away from the oil, the direction the oil pushes the membrane
        Nref = ng.specialcf.normal(2)
        Fb = Id + ng.Grad(u).Trace()  # the deformation gradient on the boundary (its trace operator)
        cof = ng.CF((Fb[1, 1], -Fb[1, 0], -Fb[0, 1], Fb[0, 0]), dims=(2, 2))
        a += -par["p"] * ng.InnerProduct(cof * Nref, v) * ng.ds("inner")
    th = case.angle
    e = ng.CF((math.cos(th), math.sin(th)))
    Lseg = 40.0
    # penalty: ~1 µm penetration at a contact pressure of the order of the tip's modulus / 50 (fluid: 10 p); on
    # silicone, whose edge pressure reaches ~E, 100 E: at 20 E the edge sank ~50 µm into the disc (5 % of N' at
    # 0.64 mm) and Newton stalled in the drag (V/N 0.38) and the push (1.4 mm)
    if fluid:
        kn = 2.0e4
    elif case.tip == "silicone":
        kn = 100.0 * E * penalty_scale
    else:
        kn = max(2.0e4, 20.0 * E)
    # the friction's regularisation [mm of slip per step]: 0.1 µm on ABS and the ring (their stick phases end
    # at slip increments ≫ ε). On silicone, whose edge bears on its dent's wall (tilts past 20°), a fixed ε makes
    # the sticking traction depend on the step (μ t_n s/ε with s ≤ the step): a halved step could not carry the
    # load and Newton stalled at V/N 0.33 for any cut (ε 2 and 10 µm). There ε is a fraction ``friction_rate``
    # (0.1) of the current load step, at least 1 µm (smaller stalled the first drag steps): a slip-rate
    # regularisation, independent of step cuts; at sliding (slip ≥ 0.95 of the step) the traction is within
    # 0.6 % of μ t_n
    rate = friction_rate if friction_rate is not None else (0.1 if case.tip == "silicone" else 0.0)
    eps0 = friction_eps if friction_eps is not None else (1e-3 if case.tip == "silicone" else 1e-4)
    par["eps"] = ng.Parameter(eps0)

    def set_eps(step_len: float) -> None:
        par["eps"].Set(max(eps0, rate * abs(step_len)) if rate > 0 else eps0)

    mu = ng.Parameter(case.mu)  # ramped from 0 into the sliding state (drag_mode "slide")
    # the penalty's optional smoothing [mm] (none by default; it leaves kn w² / (4 g) at an open gap g)
    w_pen = penalty_smoothing if penalty_smoothing is not None else 0.0

    def contact(uu, uxx):
        """traction on the tip (from the obstacle), t_n, slip increment, normal, for trial or evaluated fields"""
        P = ng.CF((R + t / 2 + uxx, par["Uy"]))
        xd = ng.CF((ng.x, ng.y)) + uu
        lam = ng.InnerProduct(xd - P, e)
        if edge_blend > 0:  # the end's clamp smoothed: (λ + √(λ² + δ²)) / 2, C∞ where the round end meets the face
            lam_c = ng.IfPos(lam - Lseg, Lseg, 0.5 * (lam + ng.sqrt(lam * lam + edge_blend * edge_blend)))
        else:
            lam_c = ng.IfPos(lam, ng.IfPos(lam - Lseg, Lseg, lam), 0.0)
        dvec = xd - (P + lam_c * e)
        dist = ng.sqrt(ng.InnerProduct(dvec, dvec) + 1e-14)
        nvec = dvec / dist  # from the obstacle to the tip's point
        gap = dist - t / 2
        if w_pen > 0:  # a C∞ penalty: kn (−g + √(g² + w²)) / 2 (Newton cycles on the kink of max(−g, 0))
            tn = 0.5 * kn * (ng.sqrt(gap * gap + w_pen * w_pen) - gap)
        else:
            tn = kn * ng.IfPos(-gap, -gap, 0.0)
        tau = ng.CF((-nvec[1], nvec[0]))
        dU = ng.CF((uxx - par["Ux_prev"], par["Uy"] - par["Uy_prev"]))
        s_inc = ng.InnerProduct(uu - prev - dU, tau)
        # gross sliding (drag_mode "slide"): the obstacle's rigid motion across the axis dominates every point's
        # slip (a bias of B mm of obstacle travel per step), so the traction is μ t_n along τ, its y-part with the
        # obstacle's motion, wherever the edge bears
        s_inc = s_inc - par["bias"] * tau[1]
        tt = -mu * tn * s_inc / ng.sqrt(s_inc * s_inc + par["eps"] * par["eps"])
        contact.on_face = ng.IfPos(lam, 1.0, 0.0)  # the point bears on the sheet's flat face, not its rounded end
        return tn * nvec + tt * tau, tn, s_inc, nvec

    dsf = ng.ds("front", bonus_intorder=8)
    trac, _, _, _ = contact(u, ux)
    a += -ng.InnerProduct(trac, v) * dsf  # the obstacle's traction on the tip: an external load
    # the obstacle's x: pinned to Uxt (mode 1) or in equilibrium with the sheet's push N (mode 0)
    a += (1 - par["mode"]) * trac[0] * vx * dsf
    push = par["N"] + k_spring * (ux - par["Ux0"])  # force control: the push held (k 0) or behind a spring
    a += ((1 - par["mode"]) * push + par["mode"] * 1e4 * (ux - par["Uxt"])) / area * vx * ng.dx
    # viscous stabilisation of the drag (pseudo-time damping, as Abaqus' *STABILIZE): a body force c (u - u_prev)
    # against each step's motion of the tip, c = damping E / R^2 [kPa/mm]; it resists only change, so a state that
    # stays put (stick, or the tip's steady field under a sliding edge) carries none; it lets the drag pass a fold
    # of the quasi-static path (a snap) as a resolved transient; its resultant is recorded against V'
    c_damp = ng.Parameter(0.0)
    a += c_damp * ng.InnerProduct(u - prev, v) * ng.dx
    trac_g, tn_g, s_g, n_g = contact(gu, gux)
    face_g = contact.on_face
    y_def = ng.y + gu[1]

    def forces() -> tuple[float, float]:
        fx = ng.Integrate(trac_g[0] * dsf, mesh)
        fy = ng.Integrate(trac_g[1] * dsf, mesh)
        return -fx, fy  # N' (the tip pushes the obstacle in +x), V' (the tip holds the obstacle against +y)

    def contact_stats() -> tuple[float, float, float]:
        """(weighted slip increment [mm], mean normal tilt towards +y [rad], centroid y [mm])"""
        w = ng.Integrate(tn_g * dsf, mesh)
        if w <= 0:
            return 0.0, 0.0, 0.0
        s = abs(ng.Integrate(tn_g * s_g * dsf, mesh)) / w
        nx = ng.Integrate(tn_g * n_g[0] * dsf, mesh)
        ny = ng.Integrate(tn_g * n_g[1] * dsf, mesh)
        # n points from the obstacle into the tip (-x at the apex); the tip's push on the sheet is along -n;
        # tilt towards the load (+y): the push on the sheet has a +y component, i.e. n_y < 0
        tilt = math.atan2(-ny, -nx)
        yc = ng.Integrate(tn_g * y_def * dsf, mesh) / w
        return s, tilt, yc

    ir = ng.IntegrationRule(ng.TRIG, 2 * order + 2)
    pts_all = mesh.MapToAllElements(ir, ng.VOL)
    J_g = ng.Det(Id + ng.Grad(gu))
    C_g = (Id + ng.Grad(gu)).trans * (Id + ng.Grad(gu))

    def stretch_min(where: bool = False):
        """the smallest principal stretch at the tip's integration points (and where, in the reference [mm])"""
        c = np.asarray(C_g(pts_all)).reshape(-1, 4)
        tr, det = c[:, 0] + c[:, 3], c[:, 0] * c[:, 3] - c[:, 1] * c[:, 2]
        lam2 = 0.5 * tr - np.sqrt(np.maximum(0.25 * tr * tr - det, 0.0))
        k = int(np.argmin(lam2))
        lam = float(np.sqrt(max(lam2[k], 0.0)))
        return (lam, float(xy_all[k, 0]), float(xy_all[k, 1])) if where else lam

    xy_all = np.hstack([np.asarray(ng.x(pts_all)), np.asarray(ng.y(pts_all))])

    ir_b = ng.IntegrationRule(ng.SEGM, 2 * order + 8)
    pts_b = mesh.MapToAllElements(ir_b, mesh.Boundaries("front"))

    def penetration() -> float:
        return float(np.max(np.asarray(tn_g(pts_b)))) / kn if w_pen == 0 else math.nan

    def jmin(where: bool = False):
        j = np.asarray(J_g(pts_all)).ravel()
        k = int(np.argmin(j))
        return (float(j[k]), float(xy_all[k, 0]), float(xy_all[k, 1])) if where else float(j[k])

    counter = {"it": 0}
    last_trace: list = []

    def newton(maxit: int = 25) -> bool:
        res = gf.vec.CreateVector()
        du = gf.vec.CreateVector()
        trial = gf.vec.CreateVector()
        proj = ng.Projector(X.FreeDofs(), True)
        tmp = gf.vec.CreateVector()

        def norm(r) -> float:
            tmp.data = proj * r
            return math.sqrt(ng.InnerProduct(tmp, tmp))

        a.Apply(gf.vec, res)
        r0 = norm(res)
        r_start = r0
        trace: list[tuple[float, float, float]] = []
        for _it in range(maxit):
            counter["it"] += 1
            a.AssembleLinearization(gf.vec)
            try:
                inv = a.mat.Inverse(X.FreeDofs(), inverse="umfpack")
            except Exception:  # noqa: BLE001 - a singular tangent: this step fails, the caller cuts it
                return False
            du.data = inv * res
            err = math.sqrt(abs(ng.InnerProduct(du, res)))
            if not math.isfinite(err):
                return False
            trial.data = gf.vec
            alpha = 1.0
            r1 = math.inf
            for _ls in range(8):  # backtracking on the residual norm
                gf.vec.data = trial - alpha * du
                a.Apply(gf.vec, res)
                r1 = norm(res)
                if (math.isfinite(r1) and r1 < max(r0, 1e-12) * (1 - 1e-4 * alpha)) or r1 < 1e-9:
                    break
                alpha /= 2
            r0 = r1
            trace.append((err, r1, alpha))
            if err < 1e-8 or r1 < 1e-9:
                log.debug("newton ok %s", [(f"{e:.2e}", f"{r:.2e}", a) for e, r, a in trace])
                return True
            if len(trace) >= 8 and r1 > 0.1 * trace[0][1]:  # stagnating (damped steps): cut the load step
                break
        log.debug(
            "Newton failed (r0 %.3g): (err, residual, alpha) %s",
            r_start,
            [(f"{e:.2e}", f"{r:.2e}", a) for e, r, a in trace],
        )
        last_trace[:] = [*trace, ("jmin of the failed iterate", jmin())]
        return False

    def step(update: dict[str, float]) -> bool:
        save = gf.vec.CreateVector()
        save.data = gf.vec
        for k, val in update.items():
            par[k].Set(val)
        ok = newton()
        if not ok and eps_continuation:
            # a continuation in the friction's regularisation: the step solved with a smoother friction law
            # (eps × each factor, decreasing), each solution the next one's start, ending at the step's own eps
            eps_t = par["eps"].Get()
            gf.vec.data = save
            ok = True
            for fac in (*eps_continuation, 1.0):
                par["eps"].Set(eps_t * fac)
                if not newton(40):
                    ok = False
                    break
            par["eps"].Set(eps_t)
        if not ok:
            gf.vec.data = save
        return ok

    out = ContactCurve(case)
    out.dofs = int(X.ndof)
    # inflate (fluid) with the obstacle clear of the tip
    par["mode"].Set(1.0)
    par["Uxt"].Set(2.0)
    gux.Set(2.0)
    if fluid:
        p_kpa = case.pressure / 1e3
        for frac in np.linspace(0.25, 1.0, 4):
            if not step({"p": frac * p_kpa}):
                raise SolverFailed("FE sheet contact: the bag did not inflate", status="newton")
    # where the apex is now: first touch
    apex = R + float(gu(mesh(R - 1e-3, 0.0))[0])
    start = apex - R - 1e-3
    depth_full = case.depth * 1e3
    # drag_mode "slide" with slide_from: push in stick to slide_from only, the rest of the push already sliding
    depth = min(depth_full, slide_from) if (drag_mode == "slide" and slide_from) else depth_full
    prev.vec.data = gu.vec
    par["Ux_prev"].Set(start)
    older = gu.vec.CreateVector()
    older.data = gu.vec
    pushed, h_push, target, h_last = 0.0, 0.01, start, 1.0
    while pushed < depth - 1e-9:
        h_k = min(h_push, depth - pushed)
        ok = False
        for _ in range(6):
            gu.vec.data = prev.vec + (h_k / max(h_last, 1e-9)) * (prev.vec - older) if pushed > 0 else prev.vec
            gux.Set(target - h_k)
            set_eps(h_k)
            if step({"Uxt": target - h_k}):
                ok = True
                break
            gu.vec.data = prev.vec
            gux.Set(target)
            h_k /= 2
        if not ok:
            raise SolverFailed(f"FE sheet contact: push stalled at {pushed:.3g} mm", status="newton")
        target -= h_k
        pushed += h_k
        h_last = h_k
        n_f, _ = forces()
        out.normal_depth.append(pushed * 1e-3)
        out.normal_force.append(n_f)
        log.debug("push %.4g mm: N' %.5g N/m (%d Newton its)", pushed, n_f, counter["it"])
        older.data = prev.vec
        prev.vec.data = gu.vec
        par["Ux_prev"].Set(target)
        h_push = min(0.16, 1.5 * h_k)
    n_hold, _ = forces()
    _, out.tilt0, yc0 = contact_stats()
    out.centroid0 = yc0 * 1e-3
    # drag: the obstacle's x held where the push left it (displacement control, as the grasp's fixed stroke;
    # N' falls or rises with the drag and is recorded), or at the push's normal force (force control)
    par["N"].Set(n_hold)
    par["Ux0"].Set(float(gux.vec[0]))
    par["mode"].Set(1.0 if drag_control == "displacement" else 0.0)
    c_damp.Set(damping * E / R**2)
    drag = case.drag * 1e3
    if drag_mode == "slide" and slide_after is None:
        return _slide_drag(
            out,
            case,
            par,
            mu,
            gf,
            gu,
            gux,
            prev,
            step,
            set_eps,
            forces,
            contact_stats,
            jmin,
            stretch_min,
            counter,
            drag,
            slide_sign_width,
            c_damp,
            E / R**2,
            V,
            depth_full - depth,
        )
    uy = 0.0
    h_max = drag / case.steps
    h = min(0.002, h_max)  # the first steps small: a stiff tip's stick phase is microns long
    acc = 0.0
    sliding_run = 0
    h_last_drag = 0.0
    while uy < drag - 1e-12:
        par["Uy_prev"].Set(uy)
        par["Ux_prev"].Set(float(gux.vec[0]))
        ok = False
        hh = h
        first_try = True
        for _ in range(max_cuts + 1):
            # warm start: the previous drag step's increment, scaled to this step (a secant predictor)
            if h_last_drag > 0:
                gu.vec.data = prev.vec + (hh / h_last_drag) * (prev.vec - older)
            set_eps(hh)
            if step({"Uy": uy + hh}):
                ok = True
                break
            gu.vec.data = prev.vec
            first_try = False
            hh /= 2
        if not ok:
            log.info("FE sheet contact: drag stalled at U_y %.3g mm", uy)
            out.stall = {
                "drag_mm": uy,
                "step_mm": hh,
                "jmin_x_y_mm": jmin(True),
                "stretch_min_x_y_mm": stretch_min(True),
                "newton": [list(t) for t in last_trace],
            }
            # past the peak and in gross slip when it stalled: the limit is passed (the record holds it)
            rat = np.asarray(out.tangential) / np.asarray(out.normal) if out.tangential else np.zeros(1)
            out.sliding = bool(sliding_run >= 1 and rat[-1] < (1 - 0.5 * peak_drop) * rat.max())
            break
        uy += hh
        s_inc, tilt, yc = contact_stats()
        acc += s_inc
        n_f, v_f = forces()
        out.drag.append(uy * 1e-3)
        out.tangential.append(v_f)
        out.normal.append(n_f)
        out.slip.append(acc * 1e-3)
        out.tilt.append(tilt)
        out.centroid.append(yc * 1e-3)
        out.jmin.append(jmin())
        if out.jmin[-1] <= 0 and out.inverted_at is None:
            out.inverted_at = uy * 1e-3
            log.warning("FE sheet contact: an element inverted at U_y %.4g mm (min det F %.3g)", uy, out.jmin[-1])
        out.stretch_min.append(stretch_min())
        out.penetration.append(penetration() * 1e-3)
        w_n = ng.Integrate(tn_g * dsf, mesh)
        sl = ng.IfPos(s_g * s_g - 9 * par["eps"] * par["eps"], 1.0, 0.0)  # |s| > 3 ε: traction ≥ 0.95 μ t_n
        out.face_share.append(float(ng.Integrate(tn_g * face_g * dsf, mesh) / w_n) if w_n > 0 else 0.0)
        out.slip_share.append(float(ng.Integrate(tn_g * sl * dsf, mesh) / w_n) if w_n > 0 else 0.0)
        out.damping_force.append(float(c_damp.Get() * ng.Integrate((gu[1] - prev[1]) * ng.dx, mesh)))
        log.debug(
            "drag %.4g mm: V'/N' %.4f, slip inc %.3g mm, tilt %.3g deg, jmin %.3g, stretch %.3g, pen %.3g um, damping %.3g N/m, face %.3f, sliding %.3f",
            uy,
            v_f / n_f,
            s_inc,
            math.degrees(tilt),
            out.jmin[-1],
            out.stretch_min[-1],
            out.penetration[-1] * 1e6,
            out.damping_force[-1],
            out.face_share[-1],
            out.slip_share[-1],
        )
        older.data = prev.vec
        prev.vec.data = gu.vec
        h_last_drag = hh
        sliding_run = sliding_run + 1 if s_inc >= 0.95 * hh else 0
        h = min(h_max, 2.0 * hh) if first_try else hh  # grow only after a step that went through at once
        rat = np.asarray(out.tangential) / np.asarray(out.normal)
        below = 0
        for r_k in rat[::-1]:
            if r_k < (1 - peak_drop) * rat.max():
                below += 1
            else:
                break
        if sliding_run >= slide_steps or (below >= peak_steps and rat.max() > 0):
            out.sliding = True
            break
        if drag_mode == "slide" and slide_after is not None and uy >= slide_after - 1e-12:
            # from here the contact held fully sliding (the sliding state at each further position)
            return _slide_drag(
                out,
                case,
                par,
                mu,
                gf,
                gu,
                gux,
                prev,
                step,
                set_eps,
                forces,
                contact_stats,
                jmin,
                stretch_min,
                counter,
                drag,
                slide_sign_width,
                c_damp,
                E / R**2,
                V,
                0.0,
                uy0=uy,
                eps_stick=par["eps"].Get(),
            )
    out.newton = counter["it"]
    return out
