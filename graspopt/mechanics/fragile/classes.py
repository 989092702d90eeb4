"""The fragile-object class: documented ranges of the physics keys, seeded members, and paper 1's five objects.

A problem file's ``[object.physics]`` table holds the keys of :data:`PHYSICS` (file units); the simulator
reads them, the planner never does. The planner's robustness claim is over the **class**: seeded draws from
the published ranges below, all kept (:func:`sample_draws`; the planner, the campaigns and the fluid study use
them). :func:`sample_members` and :func:`is_member` are a named selection, not the class: with the reference
fingertip (11 mm, 3 kPa, K = 13 kPa) on the wrap law, members whose ``x_f >= MEMBERSHIP_RATIO x physical CP``
(the paper's gelatin: CP 20 mm, first crack 28 mm, ratio 1.4); the campaigns instead count the draws whose
fracture comes >= 1.35 x after their CP (issue 22, point 7) without removing the others.

Ranges (``class_lo``/``class_hi`` in ``graspopt schema object fragile --json``) cover the five paper
objects with a spread around them; log-uniform sampling for moduli, strengths and forces, uniform for
ratios. Material sources are in the comments of :data:`PAPER_OBJECTS` and problems/*.toml.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from graspopt.errors import InvalidInput
from graspopt.mechanics.fragile.objects import FragileObject, FragilePlantModel
from graspopt.mechanics.fragile.ranges import CLASSES, PHYSICS, PhysicsKey

__all__ = [
    "PhysicsKey",
    "PHYSICS",
    "CLASSES",
    "MEMBERSHIP_RATIO",
    "PAPER_OBJECTS",
    "PAPER_SIZES_MM",
    "physics_of",
    "with_physics",
    "sample_members",
    "sample_draws",
    "is_member",
]

MEMBERSHIP_RATIO = 1.5  # class membership: x_f >= 1.5 x physical CP at the reference fingertip
_BY_KEY = {k.key: k for k in PHYSICS}


def physics_of(obj: FragileObject) -> dict[str, float]:
    """The physics keys of ``obj`` in file units."""
    return {k.key: getattr(obj, k.attr) / k.scale for k in PHYSICS}


def with_physics(obj: FragileObject, physics: dict[str, float]) -> FragileObject:
    """``obj`` with the physics keys ``physics`` (file units) replaced."""
    unknown = set(physics) - set(_BY_KEY)
    if unknown:
        raise InvalidInput(f"object physics: unknown keys {sorted(unknown)}: expected {sorted(_BY_KEY)}")
    return replace(obj, **{_BY_KEY[k].attr: v * _BY_KEY[k].scale for k, v in physics.items()})


def _class_ranges(name: str) -> dict[str, tuple[float, float]]:
    try:
        return CLASSES[name]
    except KeyError:
        raise InvalidInput(
            f"object class {name!r}: expected one of {', '.join(sorted(CLASSES))}", key="class", value=name
        ) from None


def is_member(obj: FragileObject, radius: float = 0.011) -> bool:
    """Class membership: ``x_f >= MEMBERSHIP_RATIO x`` physical CP with the reference fingertip (3 kPa)."""
    from graspopt.mechanics.fluid_fingertip import FluidFingertip

    m = FragilePlantModel(obj, FluidFingertip(radius=radius, p0=3e3))
    return m.fracture_distance() >= MEMBERSHIP_RATIO * m.physical_cp()


def sample_members(
    template: FragileObject, n: int, *, seed: int = 0, class_name: str = "fragile", radius: float = 0.011
) -> list[FragileObject]:
    """``n`` seeded class members with ``template``'s geometry, mass and friction (what the user knows) and
    physics drawn from the class ranges (log-uniform / uniform), kept when :func:`is_member`."""
    ranges = _class_ranges(class_name)
    rng = np.random.default_rng(seed)
    out: list[FragileObject] = []
    tries = 0
    while len(out) < n:
        tries += 1
        if tries > 50 * n + 100:
            raise InvalidInput(f"object class {class_name!r}: fewer than {n} members for this size in {tries} draws")
        phys = {}
        for k in PHYSICS:
            lo, hi = ranges[k.key]
            u = rng.uniform()
            v = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if k.log else lo + u * (hi - lo)
            phys[k.key] = min(max(v, lo), hi)
        o = with_physics(replace(template, name=f"{class_name}#{tries - 1}"), phys)
        if is_member(o, radius):
            out.append(o)
    return out


def sample_draws(template: FragileObject, n: int, *, seed: int = 0, class_name: str = "fragile") -> list[FragileObject]:
    """``n`` seeded draws from the class ranges with ``template``'s geometry, mass and friction, **all kept**
    (no membership filter: what a campaign over the published ranges needs; :func:`sample_members` keeps
    only the members whose fracture comes >= 1.5 x after the CP)."""
    ranges = _class_ranges(class_name)
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        phys = {}
        for k in PHYSICS:
            lo, hi = ranges[k.key]
            u = rng.uniform()
            v = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if k.log else lo + u * (hi - lo)
            phys[k.key] = min(max(v, lo), hi)  # exp(log(hi)) may round past hi, outside the file's range
        out.append(with_physics(replace(template, name=f"{class_name}#{i}"), phys))
    return out


# --- paper 1's five objects (Sec. 4) ----------------------------------------------------------------
# Sizes are assumptions (the paper shows the objects but gives no dimensions): length along the squeeze x
# width x height [mm]. Mirrored by problems/<name>.toml, whose comments give the same sources.
PAPER_SIZES_MM = {
    "gelatin": (40.0, 40.0, 40.0),
    "soft_tofu": (40.0, 50.0, 30.0),
    "sushi": (45.0, 18.0, 14.0),
    "origami": (30.0, 15.0, 15.0),
    "potato_chip": (20.0, 15.0, 10.0),
}


def _paper(name: str, mass_g: float, friction: float, **phys: float) -> FragileObject:
    size = PAPER_SIZES_MM[name.replace(" ", "_")]
    base = FragileObject(
        name,
        size[0] * 1e-3,
        size[1] * 1e-3,
        size[2] * 1e-3,
        20e3,
        50e3,
        0.6,
        3e3,
        friction=friction,
        mass=mass_g * 1e-3,
    )
    return with_physics(base, phys)


PAPER_OBJECTS: dict[str, FragileObject] = {
    o.name.replace(" ", "_"): o
    for o in (
        # gelatin: E 4.3-277 kPa from 20:1 to 2:1 water:gelatin (Bonavia 2025, arXiv:2512.20502, texture-analyser
        # compression); a food-gel ratio (~10:1) gives a few tens of kPa: 25 kPa. Brittle fracture after strain
        # hardening (Czerner et al., Food Hydrocolloids 2016): failure strain 0.65, failure stress 60 kPa
        # (order of magnitude; the corpus excerpt gives no number). Shear strength of a hydrogel interface
        # 3 kPa (hydrogel friction stresses 0.1-10 kPa, Gong, Soft Matter 2006; order of magnitude).
        _paper(
            "gelatin",
            60.0,
            0.8,
            youngs_modulus_kpa=25.0,
            poisson_ratio=0.49,
            fracture_stress_kpa=60.0,
            fracture_strain=0.65,
            fracture_force_n=100.0,
            shear_strength_kpa=3.0,
            post_fracture_drop=0.3,
        ),
        # kinugoshi tofu: E ~ 20 kPa and break stress ~ 20 kPa are the order of silken tofu in compression
        # (Kohyama & Nishinari 1992 measure breaking stress and strain and show the compression values are
        # size-independent; the excerpt gives no number: estimate). Wet surface: friction 0.6, 2 kPa shear.
        _paper(
            "soft tofu",
            60.0,
            0.6,
            youngs_modulus_kpa=20.0,
            poisson_ratio=0.45,
            fracture_stress_kpa=25.0,
            fracture_strain=0.6,
            fracture_force_n=100.0,
            shear_strength_kpa=2.0,
            post_fracture_drop=0.4,
        ),
        # nigiri rice: loosely packed grains, crumbles rather than cracks: no published modulus found (estimate
        # 30 kPa, strain 0.6 at which the packing gives way).
        _paper(
            "sushi",
            25.0,
            0.7,
            youngs_modulus_kpa=30.0,
            poisson_ratio=0.35,
            fracture_stress_kpa=40.0,
            fracture_strain=0.6,
            fracture_force_n=100.0,
            shear_strength_kpa=2.0,
            post_fracture_drop=0.3,
        ),
        # origami crane body: folded paper, a hollow shell; effective modulus of the folded body (estimate
        # 20 kPa), creases crush at a grip force of ~3 N (estimate).
        _paper(
            "origami",
            2.0,
            0.8,
            youngs_modulus_kpa=20.0,
            poisson_ratio=0.3,
            fracture_stress_kpa=200.0,
            fracture_strain=0.7,
            fracture_force_n=3.0,
            shear_strength_kpa=5.0,
            post_fracture_drop=0.2,
        ),
        # potato chip: breakage force 1.1-3.3 N, means 1.6 and 2.4 N for two brands (Shimadzu snack break test,
        # spherical probe on a ring): fracture_force 1.6 N. Material strength ~1.5 MPa (Weibull modulus ~4;
        # "Fracture properties of potato crisps", Int. J. Food Sci. Tech. 2008): fracture_stress 1500 kPa.
        # Effective modulus of the curved shell between the fingers: estimate 40 kPa.
        _paper(
            "potato chip",
            2.0,
            0.8,
            youngs_modulus_kpa=40.0,
            poisson_ratio=0.3,
            fracture_stress_kpa=1500.0,
            fracture_strain=0.8,
            fracture_force_n=1.6,
            shear_strength_kpa=5.0,
            post_fracture_drop=0.5,
        ),
    )
}


def object_named(name: str) -> FragileObject:
    """One of the paper's objects (gelatin, soft_tofu, sushi, origami, potato_chip)."""
    key = name.replace(" ", "_")
    try:
        return PAPER_OBJECTS[key]
    except KeyError:
        raise InvalidInput(
            f"object {name!r}: expected one of {', '.join(sorted(PAPER_OBJECTS))}", key="object", value=name
        ) from None
