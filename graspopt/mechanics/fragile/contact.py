"""The fluid fingertip pressing a soft block: a lumped contact law built on the FE reference (issue 22, points 1-2).

Per finger of a symmetric two-finger squeeze, quasi-static, as a function of the push ``x`` [m] since first contact.
The finite-element reference (:mod:`graspopt.validation.fe`: a neo-Hookean membrane bag around incompressible
oil pressing a neo-Hookean block with Coulomb friction) showed what the earlier "rigid bag wraps a half-space"
law missed: the rubber carries load from the first millimetre, the patch grows past the bag radius, the contact
stress is not the oil pressure (``F != p A``) and the block's body deforms in series with the bag. This law
keeps those mechanisms as four explicit relations; the push splits into the bag's flattening ``delta`` and the
object's displacement under the pole ``d``: ``x = delta + d``.

1. **Patch (invasion).** The patch radius grows with both: ``a_w^2 = c_w (R d - d^2/4) + 2 R c_f delta``
   (``R d - d^2/4`` is the cap of a sphere sunk ``d/2``, Hertz's ``a^2 = R d`` for small ``d``; ``2 R delta``
   the flattened cap of the bag), saturating at the membrane's reach ``a_max`` (``a^2 = a_max^2 (1 -
   exp(-a_w^2 / a_max^2))``) and limited by the face the object offers (a smooth minimum with its radius
   ``W/2``, ``W`` the diameter of a circle of the face's area).
2. **Bag.** The oil pushed in is the patch times the flattening, ``V = pi a^2 delta``; the membrane stiffens
   with pressure and saturates: ``dp / (1 + k_r dp / (dp + p_h)) = k_V V`` (closed form, a quadratic), ``p = p0
   + dp``. ``k_V`` scales with the fingertip's bag stiffness ``K / V0`` (the FE membrane belongs to the default
   fingertip).
3. **Contact stress.** Where the bag is barely flattened the membrane's tension carries the pressure:
   ``q = phi p delta / (delta + delta_m)``; the force is ``F = q pi a^2``.
4. **Object.** The pole sinks ``d = C F`` with the compliance of a half-space under a patch (``2 (1 - nu^2) /
   (pi a E)``, Johnson 1985 Sec. 3.2, times ``alpha (1 + beta (2a/W)^2)``) in series with the part of the body
   beyond one face diameter (``(H - lam W) / (E S)``, ``S = pi W^2 / 4``, ``H`` the half-length between the
   fingers; never below a fifth of the half-space term), divided by the neo-Hookean secant stiffening of the
   compressed body ``1 + (2a/W)^2 ((1 - d/H)^(-n) - 1)`` (it sets in as the patch covers the face).

**Drape** (an option, :data:`FE_FIT_DRAPE`; off in :data:`FE_FIT`). On a face narrower than the bag the patch
stops at the face's edge, and the law's displaced volume at ``pi W^2 / 4 delta``; the FE bag on rigid flat
punches (:mod:`graspopt.validation.fe.punch`) keeps nearly the wide face's pressure past coverage: the membrane
draped over the edge keeps pushing oil. The option adds the patch the face cannot offer, a smooth ramp of ``a_w^2
- (W/2)^2`` (width 0.1 ``(W/2)^2``) times ``(a / a_w)^drape_pow``, to the displaced volume with the share
``drape_vol`` (and to the loaded area with ``drape_force``). Fitted on the punches alone, it brings the chip and
origami faces within 10 % of the FE block cases and removes the chip's spurious curvature valley, but its onset
puts a second curvature peak into 10-16 mm faces, and the physical CP of block.py then jumps by 4-6 mm per mm of
face (tests/test_fragile_drape.py): it is not the default.

``delta`` solves ``x - delta = C F(delta)`` by bisection (34 halvings, vectorised: 6e-12 m at a 100 mm push).

**The constants** (:data:`FE_FIT`) are *fitted* to the FE reference's pressure curves, patch radii and pole
depths (:data:`TRAINING_CASES`; ``python -m graspopt.validation.fe.fit`` refits them) and checked on held-out
cases (:data:`HELD_OUT_CASES`, measured in ``validation/fe/data/REPORT.md`` and ``tests/test_fe_fragile.py``).
They describe the FE's membrane (0.5 mm nitrile at 2 MPa, *chosen*: neither paper gives it), fitted at ``p0 = 3
kPa``; another ``p0`` enters through ``p = p0 + dp`` and ``q``: held out, the 50 kPa block at 6 kPa agrees within 8 %,
at 1 kPa it is 13.5 % high at 2 mm (7 % at 5 mm, its CP within 1 %). Over the class ranges (E 4.3-300 kPa, p0
1-6 kPa) every output is monotone in the push; far outside (E 1 kPa at p0 20 kPa) the pressure dips by < 1 Pa.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from graspopt.errors import InvalidInput

__all__ = [
    "ContactConstants",
    "FE_FIT",
    "FE_FIT_DRAPE",
    "DRAPE_FIT",
    "TRAINING_CASES",
    "HELD_OUT_CASES",
    "block_contact",
    "block_contact_along",
    "block_contact_between",
    "REFERENCE_VOLUME_STIFFNESS",
]

Array = NDArray[np.float64]

#: K / V0 [Pa/m^3] of the fingertip the constants belong to (the default FluidFingertip: 13 kPa / 2.79 ml)
REFERENCE_VOLUME_STIFFNESS = 13.0e3 / (2.0 / 3.0 * math.pi * 0.011**3)


@dataclass(frozen=True)
class ContactConstants:
    """The law's constants (SI; module docstring): ``k_v`` [Pa/m^3] bag volume stiffness at low pressure,
    ``p_h`` [Pa] and ``k_r`` its stiffening, ``c_wrap``/``c_flat`` patch growth, ``phi``/``delta_m`` [m] the
    contact-stress share, ``alpha``/``beta``/``lam`` the object's compliance, ``n_stiff`` its secant
    stiffening, ``a_max`` [m] the membrane's reach."""

    k_v: float
    p_h: float
    k_r: float
    c_wrap: float
    c_flat: float
    phi: float
    delta_m: float
    alpha: float
    lam: float
    beta: float
    n_stiff: float
    a_max: float
    drape_vol: float = 0.0
    drape_force: float = 0.0
    drape_pow: float = 0.0

    @classmethod
    def from_fit_units(cls, th: ArrayLike) -> ContactConstants:
        """From the fit's vector in mm / kPa (``k_v`` kPa/mm^3, ``p_h`` kPa, ``delta_m`` and ``a_max`` mm)."""
        t = [float(v) for v in np.asarray(th, dtype=float).ravel()]
        k, ph, kr, cw, cf, phi, dm, al, lam, be, n, am = t[:12]
        return cls(k * 1e12, ph * 1e3, kr, cw, cf, phi, dm * 1e-3, al, lam, be, n, am * 1e-3, *t[12:15])


#: FE cases the constants were fitted on, and the cases held out to check them (validation/fe/cases.py names)
TRAINING_CASES = (
    "E5_30x30",
    "E50_30x30",
    "E300_30x30",
    "E50_30x60",
    "E50_60x30",
    "E15_20x20",
    "E15_60x60",
    "E8_40x30",
    "E200_50x30",
)
HELD_OUT_CASES = (
    "E15_30x30",
    "E150_30x30",
    "E50_20x20",
    "E50_40x40",
    "E50_60x60",
    "E300_40x20",
    "E5_60x40",
    "E100_25x25",
    "E30_50x35",
    "E50_30x30_p1",
    "E50_30x30_p6",
    "E40_14x10",
    "E20_17x15",
    "E30_18x22",
    "E100_14x10",
    "E5_17x15",
)

#: the drape (``drape_vol``, ``drape_force``, ``drape_pow``), fitted on the rigid-punch FE study only
#: (``validation/fe/data/punch.json``, :func:`graspopt.validation.fe.punch.fit_drape`): the law's p(delta; W) /
#: p(delta; 30 mm) against the FE's on punches 8-20 mm across, delta <= 6 mm (rms 0.17 in log); ``drape_force``
#: 0: the measured edge load is not in the law (adding it, fitted on the punches, moves the chip face to -20 %:
#: the extra force sinks the body, whose compliance was fitted on the block cases without it)
DRAPE_FIT = (1.1743, 0.0, 0.8979)

#: fitted on TRAINING_CASES: log-pressure, patch radius and pole depth (weight 0.3), log-slope of p(s), and a
#: smooth (soft-min) knee of p(s) (weight 8), in mm / kPa (:meth:`ContactConstants.from_fit_units`)
FE_FIT = ContactConstants.from_fit_units(
    [0.010037, 132.72, 13.457, 0.30711, 1.0687, 1.0567, 0.37148, 1.1617, 0.92975, 8.3185e-13, 0.49575, 14.997]
)
#: :data:`FE_FIT` with the drape of :data:`DRAPE_FIT` (the membrane over a narrow face's edge keeps pushing oil):
#: a named option, not the default (module docstring, "Drape")
FE_FIT_DRAPE = dataclasses.replace(FE_FIT, drape_vol=DRAPE_FIT[0], drape_force=DRAPE_FIT[1], drape_pow=DRAPE_FIT[2])


_DRAPE_SOFT = 0.1  # width of the smooth ramp of the drape's patch, a fraction of the face radius squared


def _bag_rise(y: Array, p_h: float, k_r: float) -> Array:
    """``dp`` solving ``dp / (1 + k_r dp / (dp + p_h)) = y`` (the positive root of a quadratic)."""
    b = p_h - y * (1.0 + k_r)
    return 0.5 * (-b + np.sqrt(b * b + 4.0 * y * p_h))


def _parts(
    *,
    youngs_modulus,
    poisson_ratio,
    face_diameter: float,
    half_length: float,
    radius: float,
    p0,
    volume_stiffness: float,
    constants: ContactConstants,
):
    """The law at a flattening ``dl`` and a push ``xs`` (arrays that broadcast with the parameters): ``parts(dl,
    xs) -> (residual d - C F, p, q, F, area, a, d)``, the residual decreasing in ``dl``."""
    c = constants
    e, nu, w, hl, r = youngs_modulus, poisson_ratio, face_diameter, half_length, radius
    a_face, s_face = 0.5 * w, math.pi * w * w / 4.0
    kv = c.k_v * volume_stiffness / REFERENCE_VOLUME_STIFFNESS
    hs = 2.0 * (1.0 - nu * nu) / math.pi

    def parts(dl: Array, xs: Array) -> tuple[Array, ...]:
        d = xs - dl
        dw = np.minimum(d, 4.0 * r)
        a2 = c.c_wrap * (r * dw - dw * dw / 4.0) + 2.0 * r * c.c_flat * dl
        a2 = c.a_max**2 * (1.0 - np.exp(-np.clip(a2, 0.0, None) / c.a_max**2))
        af = np.sqrt(np.maximum(a2, 1e-30))
        a = af / (1.0 + (af / a_face) ** 6) ** (1.0 / 6.0)
        area = math.pi * a * a
        z = (a2 - a_face * a_face) / (_DRAPE_SOFT * a_face * a_face)  # the patch beyond the face (smooth ramp)
        ring = math.pi * _DRAPE_SOFT * a_face * a_face * np.logaddexp(0.0, z) * (a / af) ** c.drape_pow
        p = p0 + _bag_rise(kv * (area + c.drape_vol * ring) * dl, c.p_h, c.k_r)
        q = c.phi * p * dl / (dl + c.delta_m)
        f = q * (area + c.drape_force * ring)
        local = c.alpha * hs / a * (1.0 + c.beta * (a / a_face) ** 2)
        comp = np.maximum(local + (hl - c.lam * w) / s_face, 0.2 * c.alpha * hs / a) / e
        lam_b = 1.0 - np.clip(d / hl, 0.0, 0.95)
        cover = np.clip(a / a_face, 0.0, 1.0) ** 2
        comp = comp / (1.0 + cover * (lam_b ** (-c.n_stiff) - 1.0))
        return d - comp * f, p, q, f, area, a, d

    return parts


def _out(xs, p0, dl, p, q, f, area, a, d) -> dict[str, Array]:
    none = xs <= 0
    return {
        "pressure": np.where(none, p0, p),
        "stress": np.where(none, 0.0, q),
        "force": np.where(none, 0.0, f),
        "area": np.where(none, 0.0, area),
        "radius": np.where(none, 0.0, a),
        "flattening": np.where(none, 0.0, dl),
        "invasion": np.where(none, 0.0, d),
    }


def block_contact(
    x: ArrayLike,
    *,
    youngs_modulus: float,
    poisson_ratio: float,
    face_diameter: float,
    half_length: float,
    radius: float,
    p0: float,
    volume_stiffness: float = REFERENCE_VOLUME_STIFFNESS,
    constants: ContactConstants = FE_FIT,
) -> dict[str, Array]:
    """The contact at pushes ``x`` [m] (module docstring): arrays ``pressure`` [Pa], ``stress`` (``q``),
    ``force`` [N], ``area`` [m^2], ``radius`` (``a``), ``flattening`` (``delta``), ``invasion`` (``d``) [m]."""
    xs = np.clip(np.asarray(x, dtype=float), 0.0, None)
    parts = _parts(
        youngs_modulus=youngs_modulus,
        poisson_ratio=poisson_ratio,
        face_diameter=face_diameter,
        half_length=half_length,
        radius=radius,
        p0=p0,
        volume_stiffness=volume_stiffness,
        constants=constants,
    )
    lo, hi = np.zeros_like(xs), xs.copy()
    for _ in range(34):
        mid = 0.5 * (lo + hi)
        pos = parts(mid, xs)[0] > 0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    dl = 0.5 * (lo + hi)
    return _out(xs, p0, dl, *parts(dl, xs)[1:])


def _flat_solve(e: Array, nu: Array, p0: Array, xs: Array, lo: Array, hi: Array, guess: Array, geo: dict, tol: float):
    """The flattening at pushes ``xs`` (1-D, with per-element ``e``, ``nu``, ``p0`` and the shared geometry
    ``geo`` of :func:`_parts`) from a bracket ``[lo, hi]`` (widened to ``[0, xs]`` where it does not hold):
    Illinois regula falsi from ``guess``, each element until its step or bracket is below ``tol`` [m] (only
    the unconverged elements are evaluated)."""

    def g(dl: Array, i) -> Array:
        return _parts(youngs_modulus=e[i], poisson_ratio=nu[i], p0=p0[i], **geo)(dl, xs[i])[0]

    every = slice(None)
    lo, hi = np.clip(lo, 0.0, xs), np.clip(hi, 0.0, xs)
    g_lo, g_hi = g(lo, every), g(hi, every)
    bad = np.flatnonzero(~((g_lo >= 0) & (g_hi <= 0)))
    if bad.size:
        lo[bad], hi[bad] = 0.0, xs[bad]
        g_lo[bad], g_hi[bad] = g(lo[bad], bad), g(hi[bad], bad)
    c = np.clip(guess, lo, hi)
    side = np.zeros_like(c)
    act = np.arange(c.size)
    for _ in range(60):
        ca = c[act]
        gc = g(ca, act)
        right = gc <= 0  # the root lies at or left of c
        la, ha, gl, gh, sd = lo[act], hi[act], g_lo[act], g_hi[act], side[act]
        la, ha = np.where(right, la, ca), np.where(right, ca, ha)
        gl = np.where(right, np.where(sd < 0, 0.5 * gl, gl), gc)
        gh = np.where(right, gc, np.where(sd > 0, 0.5 * gh, gh))
        sd = np.where(right, -1.0, 1.0)
        den = gl - gh
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = ha + gh * (ha - la) / den
        ok = (den > 0) & (sec >= la) & (sec <= ha)
        cn = np.where(ok, sec, 0.5 * (la + ha))
        c[act], lo[act], hi[act], g_lo[act], g_hi[act], side[act] = cn, la, ha, gl, gh, sd
        more = (np.abs(cn - ca) > tol) & (ha - la > tol)
        act = act[more]
        if act.size == 0:
            break
    return c


def block_contact_along(
    x_grid: ArrayLike,
    *,
    youngs_modulus: ArrayLike,
    poisson_ratio: ArrayLike,
    face_diameter: float,
    half_length: float,
    radius: float,
    p0: ArrayLike,
    volume_stiffness: float = REFERENCE_VOLUME_STIFFNESS,
    constants: ContactConstants = FE_FIT,
    tol: float = 1e-13,
) -> dict[str, Array]:
    """:func:`block_contact` of many objects at once (``youngs_modulus``, ``poisson_ratio``, ``p0`` 1-D of one
    length ``m``, or scalars) on one increasing grid of pushes ``x_grid`` (``n``): arrays ``(m, n)``, the same
    keys. Marches along the grid: the flattening and the pole's sink both grow with the push (a series of two
    stiffening springs), so at ``x_k`` the flattening lies in ``[delta_{k-1}, delta_{k-1} + x_k - x_{k-1}]``,
    solved by regula falsi (Illinois) from the secant's extrapolation to steps below ``tol`` [m] (a few
    evaluations on ``m`` values per grid point instead of 34 halvings on ``m x n``); where that bracket does not
    hold, on ``[0, x_k]``. Agrees with :func:`block_contact` to its bisection's resolution
    (tests/test_fragile_fast.py)."""
    xg = np.asarray(x_grid, dtype=float).ravel()
    if xg.size and (np.any(np.diff(xg) <= 0) or xg[0] < 0):
        raise InvalidInput("block_contact_along: x_grid must be increasing and >= 0", key="x_grid")
    e, nu, pp0 = _rows(youngs_modulus, poisson_ratio, p0)
    m = e.size
    geo = dict(
        face_diameter=face_diameter,
        half_length=half_length,
        radius=radius,
        volume_stiffness=volume_stiffness,
        constants=constants,
    )
    dls = np.zeros((m, xg.size))
    prev, prev2, x_prev, x_prev2 = np.zeros(m), np.zeros(m), 0.0, 0.0
    for k, x in enumerate(xg.tolist()):
        if x <= 0.0:
            continue
        dx = x - x_prev
        # start from the secant's extrapolation of the last two grid points
        guess = prev + (prev - prev2) * (dx / (x_prev - x_prev2) if x_prev > x_prev2 else 1.0)
        c = _flat_solve(e, nu, pp0, np.full(m, x), prev.copy(), prev + dx, guess, geo, tol)
        dls[:, k] = c
        prev2, prev, x_prev2, x_prev = prev, c, x_prev, x
    xs = np.broadcast_to(xg, (m, xg.size))
    col = _parts(youngs_modulus=e[:, None], poisson_ratio=nu[:, None], p0=pp0[:, None], **geo)
    return _out(xs, pp0[:, None], dls, *col(dls, xs)[1:])


def block_contact_between(
    x: ArrayLike,
    x_grid: ArrayLike,
    flattening: ArrayLike,
    *,
    youngs_modulus: ArrayLike,
    poisson_ratio: ArrayLike,
    face_diameter: float,
    half_length: float,
    radius: float,
    p0: ArrayLike,
    volume_stiffness: float = REFERENCE_VOLUME_STIFFNESS,
    constants: ContactConstants = FE_FIT,
    tol: float = 1e-13,
    where: ArrayLike | None = None,
) -> dict[str, Array]:
    """:func:`block_contact` of ``m`` objects (parameters as in :func:`block_contact_along`) at pushes ``x``
    (``(m, k)``: row ``r`` the pushes of object ``r``, inside ``x_grid``), solved exactly (to ``tol`` [m]) from
    the ``flattening`` ``(m, n)`` of :func:`block_contact_along` on ``x_grid``: the flattening grows with the
    push, so between grid points ``x_{i-1} < x <= x_i`` it lies in ``[delta_{i-1}, delta_i]`` (regula falsi
    from the linear interpolation; where the bracket does not hold, ``[0, x]``). Arrays ``(m, k)``, the same
    keys; with ``where`` (a mask like ``x``) solved only there, the linear interpolation of the flattening
    elsewhere. Unlike an interpolant it keeps the law's kinks (the switches of its min, max and clip), where a
    cubic spline on a 0.5-1 mm grid is off by up to kPa."""
    xg = np.asarray(x_grid, dtype=float).ravel()
    dl_g = np.asarray(flattening, dtype=float)
    e, nu, pp0 = _rows(youngs_modulus, poisson_ratio, p0)
    xs = np.clip(np.asarray(x, dtype=float), 0.0, xg[-1])
    if xs.ndim == 1:
        xs = np.broadcast_to(xs, (e.size, xs.size))
    i = np.clip(np.searchsorted(xg, xs, side="left"), 1, xg.size - 1)
    r = np.arange(e.size)[:, None]
    x0, x1 = xg[i - 1], xg[i]
    lo, hi = dl_g[r, i - 1], dl_g[r, i]
    guess = lo + (hi - lo) * (xs - x0) / (x1 - x0)
    geo = dict(
        face_diameter=face_diameter,
        half_length=half_length,
        radius=radius,
        volume_stiffness=volume_stiffness,
        constants=constants,
    )
    shape = xs.shape
    sel = np.flatnonzero(np.broadcast_to(True if where is None else np.asarray(where, dtype=bool), shape))
    full = [np.broadcast_to(v[:, None], shape).ravel()[sel] for v in (e, nu, pp0)]
    lo, hi = np.minimum(lo, hi).ravel()[sel], np.maximum(lo, hi).ravel()[sel]
    dl = guess.ravel()
    dl[sel] = _flat_solve(*full, xs.ravel()[sel], lo, hi, dl[sel], geo, tol)
    dl = dl.reshape(shape)
    parts = _parts(youngs_modulus=e[:, None], poisson_ratio=nu[:, None], p0=pp0[:, None], **geo)
    return _out(xs, pp0[:, None], dl, *parts(dl, xs)[1:])


def _rows(youngs_modulus, poisson_ratio, p0) -> tuple[Array, Array, Array]:
    """The per-object parameters as three 1-D arrays of one length."""
    e = np.atleast_1d(np.asarray(youngs_modulus, dtype=float))
    nu = np.atleast_1d(np.asarray(poisson_ratio, dtype=float))
    pp0 = np.atleast_1d(np.asarray(p0, dtype=float))
    m = np.broadcast(e, nu, pp0).shape[0]
    return tuple(np.broadcast_to(v, (m,)).copy() for v in (e, nu, pp0))
