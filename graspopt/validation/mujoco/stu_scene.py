"""The STU hand's MuJoCo scene: the hand from its URDF, the plan's actuation state, the object (issue 10, 23).

The scene (:func:`build_scene`), all from the hand's URDF (:func:`graspopt.kinematics.urdf.stu_hand_urdf`
for the problem's geometry, loaded by MuJoCo's own URDF parser with ``fusestatic="false"`` so every
cup frame stays a body) plus the plan's actuation state:

- **Fingers**: the URDF's revolute joints with the PVC board's stiffness as joint springs (rest
  straight, ``q = 0``) and hard limits (``solreflimit`` 2 ms, as the contacts), started at the plan's wrapped configuration. Massless as in the planner's
  statics (``gravcomp = 1``); joint armature and damping only slow the dynamics (statics unchanged).
- **Tendon**: one fixed tendon per finger, ``L = Σ d_j q_j`` (moment arm d_j at every joint). The
  spool is wound to the plan's stroke ``s`` over ``wind_s`` and then *locked*: a one-sided tendon
  limit ``L >= s`` (the wire can go slack, not longer), whose constraint force is the wire tension.
- **Cups**: a small sphere under every contacting cup frame, on a lip body with three slide joints
  (out of plane, in plane, normal) whose springs are the silicone lip's ``k_t, k_t, k_n``. Each
  cup has an adhesion actuator pulling ``P S`` (vacuum times one cup's area): MuJoCo adds it to the
  contact's normal force, so friction is bounded by ``μ (f_n + P S)`` as in the plan. Cups start
  10 µm into the surface (each sphere is shifted along its normal by at most the wrap's gap), or no
  contact exists at t = 0 and suction (which acts through contacts) never starts.
- **Ring cups** (``cup_model = "ring"``): the lip also carries three hinges with the rim's bending and
  torsion springs (``k_n r²/2``, ``k_n r²/2``, ``k_t r²``), and contacts get ``condim = 6`` with torsional
  friction ``μ r`` and rolling friction ``r/2``: MuJoCo's elliptic cone
  ``(f_t/μ)² + (τ_n/(μ r))² + (τ_t/(r/2))² <= (f_n + P S)²``, the planner's default ring cone
  (``ring_cone = "pooled"``, :mod:`graspopt.mechanics.stu.cone`): one cone form in both. The planner's
  ``ring_cone = "separate"`` bounds the rim's bending apart (up to √2 more load where friction and bending are
  both near their bounds); against this scene it certified a held-out 120.4 mm ball's F2 at 1/0.943 of the
  engine's first slip, which is why it is not the default. A rim of contact points (``extra["rim_points"]`` n > 0: n condim-3
  spheres on the rim circle, each on its own normal spring ``k_n / n`` (n of them bend the rim by the plan's
  ``k_n r² / 2``) with its share ``P S / n`` of the suction) is the ring's literal geometry, kept as an option
  that is measured, not used: on the soccer ball's F2 from the plan's wrap it first slips at 0.60x the
  certificate and slides 1 mm at 0.61x, 84 of its 96 rim points touching after settling (a rigid rim, all
  points on the lip body, gave 0.54x and 0.63x with 76 touching): a finding left open.
- **Object**: a free body (sphere, or a cylinder along x) with its own mass; gravity along +z of the
  hand frame (the approach axis, as the planner's weight) when the task has gravity.

Start (``extra["start"]``, ``graspopt validate --start``):

- ``"open"`` (the default of :func:`graspopt.validation.validate`): where the hardware starts. The hand is
  open (``q = 0``, straight boards), the object rests on a support (a weld) at the plan's centre, and the
  cups' lips sit on the skin surface (the cup frames are on it, :mod:`graspopt.kinematics.urdf`). Vacuum is on from the start; a cup seals when its lip comes within the lip's reach of the
  object (:func:`lip_reach`: ``P S / k_n``, MuJoCo's adhesion acting on contacts within the geom margin: the
  margin is on a frictionless twin of each cup sphere, :data:`REACH_MODE`, so the sphere pushes only where it
  touches). The board (the URDF's box) and the skin (a box on the board's inner side)
  collide with the object, with the object's friction. The spool winds from the open length to the plan's
  stroke over ``OPEN_WIND_S``, stalling where the wire reaches the motor's limit (``tendon_tension_max_n``;
  the spool then holds: a locked length, as the hardware's worm gear), the support is removed, the grasp
  holds, then the shortfall windings. Reported: ``formation`` (``cups_planned``, ``cups_sealed``, the sealed
  cups' names), ``motor_stalled`` per finger, the body's contacts and its least distance (negative:
  penetration). Only the sealed cups' contact points enter the slip measures.
- ``"hold"``: the plan's wrap, every planned cup 10 µm into the object, only cups colliding (below). The object
  rests on the same support while the spool goes to the stroke and holds, then it is removed: without it a plan
  whose stroke is a few µm short of the reference's wire length (the soccer ball's with the pooled ring cone, 6 µm)
  dropped its ball before MuJoCo's soft wire limit had built the planned tension.

Settling (``"hold"``): vacuum on at the wrap ``q_w``; the spool winds from ``Σ d q_w`` to the plan's stroke in
``wind_s``, holds, and is wound on twice by the wire's shortfall under the soft limit (tens of µm), so the
wire sits at the planned stroke. Facts reported against the plan (independent of it): the settled wire
tension (the plan's ``tendon_tension_n``), the largest joint difference from the plan's elastic hold
state ``hold_q``, and the cups' distance to the object at ``hold_q`` by MuJoCo's own kinematics (about
minus the lip compression when the small-displacement statics hold; positive means the planned hold
state has lifted the cups off).

The settling, the slip search and the plan interface are in :mod:`graspopt.validation.mujoco.stu`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from graspopt._units import G0
from graspopt.errors import InvalidInput
from graspopt.kinematics.urdf import SKIN_THICKNESS as SKIN
from graspopt.validation.mujoco.sim import GEOM_DEFAULT, OPTION

__all__ = [
    "HandState",
    "Scene",
    "build_scene",
    "closing_vacuum",
    "cup_points",
    "lip_reach",
    "SIDES",
    "RIM_POINTS",
    "OPEN_WIND_S",
]

SIDES = ("right", "left")
_CUP_SPHERE = 0.002  # m: radius of the contact sphere under a cup frame (only its surface point matters)
_PENETRATION = 1e-5  # m: initial overlap of every cup (measured-facts: pads must start touching)
#: contact points on a ring cup's rim (module docstring): the bending bound of 8 points is (r/2) N about the
#: axes through two of them and (r/2) N / cos 22.5° between, never below the planner's (r/2)(f_n + P S)
RIM_POINTS = 8
#: [kg] the engine's mass of an object below it (a weightless one: the paper's load tests, whose F1 includes the
#: weight): inertia only, its weight cancelled (gravcomp). Chosen, the mass of a light object of the paper's sizes,
#: by what MuJoCo does with it on the paper's R_min A4 cylinder from the plan's wrap: at 1 g (the former value) the
#: settled state hung on the friction's stiffness (cups at 2-9 % of their cones at ``impratio`` 10⁴, on them at
#: 10⁵; F2's first slip 0.93 / 1.73 / 1.29 / 0.81x its certificate at 10² / 10⁴ / 10⁵ / 10⁶, creep 11 µm/s at 10²);
#: at 50 g still (cups at 13-18 % at 10², up to 97 % at 10⁵); at 300 g it is one state at 10², 10⁴ and 10⁵ (cups at
#: 16-20 %), and F2 first slips at 1.56x (1.60x at 50 g). From the open hand the closing still differs with it
#: (cups at 19-61 % of their cones at 10², 3-58 % at 10⁵)
WEIGHTLESS_MASS_KG = 0.3
#: MuJoCo's ``impratio`` in the hand's scene (the friction rows' stiffness against the normal's), over the shared
#: settings' 100 (:data:`graspopt.validation.mujoco.sim.OPTION`, the seven-pad ball's, where 100 noslip iterations
#: stop the soft friction's creep). On the hand's 50-link fingers noslip removes about a fifth of it, and at 100 the
#: sealed cups of a settled grasp creep 2-5 µm/s inside their cones: over a long ramp that alone reaches the 0.1 mm
#: first-slip test (the paper's R_min silica-gel cylinder, F1 at 0.3 N/s: 0.096 mm of creep by a "first slip" at
#: 0.950 x its certificate). The creep falls as 1/impratio; at 10⁴ (0.19 µm/s) the same F1 first slips at 1.468 x
#: and its 1 mm slide is the same (72.55 N at 100, 72.61 N at 10⁴); the R_min A4 cylinder's F2 first slips at 1.47 x
#: at both; on the held-out balls 16 of 20 first slips agree within 1.2 % between 10⁴ and 10⁵, all within 5.9 %.
#: ``extra["impratio"]`` overrides it
IMPRATIO = 1.0e4
#: ``--start open``: the spool winds its whole stroke over at least this long [s] (then the object's support
#: is removed and the grasp holds as long again before the shortfall windings); chosen, the settled state is
#: static (massless fingers), so only the transient depends on it
OPEN_WIND_S = 1.0
#: ``--start open``: how the reach enters MuJoCo. ``"margin"``: the cup sphere's own ``margin = gap = reach``. MuJoCo
#: 4.2.0 ignores ``gap`` (``includemargin`` = margin; measured: a 10 mm sphere with margin = gap = 1 mm rests 0.63 mm
#: above a plane), so that sphere is repelled from ``reach`` away: the cup's face stands proud by up to the reach.
#: ``"ghost"``: the sphere has no margin (it pushes only when it touches) and a frictionless twin (``condim`` 1,
#: ``solimp`` 1e-4, ``margin = reach``, name + ``REACH_SUFFIX``) carries the detection within the reach, through
#: which the adhesion acts.
REACH_MODES = ("margin", "ghost")
REACH_MODE = "ghost"
REACH_SUFFIX = "_reach"
#: ``--start open``: the lip's reach, the gap across which a cup seals, its compliance closing it. MuJoCo's
#: adhesion acts on contacts within the geom margin, so each cup's reach twin gets ``margin = reach`` (detected
#: within the reach; the pushing sphere has no margin, :data:`REACH_MODE`). The reach is the lip's deflection under its own seal
#: force, ``P S / k_n`` at the closing's vacuum, the pump's (0.63 mm at 80 kPa on a 5 mm cup with the default
#: 10 N/mm lip): the planner's own lip (:mod:`graspopt.mechanics.stu.lip`, one model for both closings; a
#: gripper's fixed ``lip_reach_mm`` is passed on as ``extra["fixed_lip_reach"]``; ``extra["lip_reach"]`` [m]
#: overrides both)


@dataclass(frozen=True)
class HandState:
    """What the MuJoCo check needs from a plan (SI, hand base frame).

    ``urdf`` the hand; ``q`` joint angles by joint name; ``cups`` the contacting cup frame names;
    ``stiffness`` [N m/rad] and ``tendon_arm`` [m] per joint (by name); ``stroke`` [m] the locked
    spool length ``Σ d q`` per finger; ``vacuum`` [Pa]; ``cup_area`` [m²] one cup; ``lip`` the
    contact springs ``(k_t, k_n)`` [N/m]; object ``shape`` (``"sphere"``/``"cylinder"``),
    ``radius``, ``length`` [m], ``mass`` [kg], ``mu``, ``center`` (3,) [m]; ``gravity`` [m/s²] along +z.
    """

    urdf: str
    q: dict[str, float]
    cups: tuple[str, ...]
    stiffness: dict[str, float]
    tendon_arm: dict[str, float]
    stroke: float
    vacuum: float
    cup_area: float
    lip: tuple[float, float]
    shape: str
    radius: float
    mass: float
    mu: float
    center: np.ndarray
    gravity: float = G0
    length: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Scene:
    """A compiled scene and the indices the slip search reads."""

    model: Any
    data: Any
    state: HandState
    object_body: int
    cup_geoms: list[int]
    tendons: list[int]
    qpos_init: np.ndarray
    settled: dict[str, Any] = field(default_factory=dict)
    #: the cup (index in ``state.cups``) of each of ``cup_geoms`` (a ring cup has several rim points)
    cup_of_geom: list[int] = field(default_factory=list)
    #: ``reach_mode = "ghost"``: each reach twin geom id -> its cup sphere's geom id (empty otherwise)
    reach_geoms: dict[int, int] = field(default_factory=dict)


def _urdf_tree(urdf: str) -> ET.Element:
    import mujoco

    ext = '<mujoco><compiler discardvisual="true" fusestatic="false" angle="radian"/></mujoco>'
    head, sep, rest = urdf.partition(">")  # after <?xml ...?> comes <robot ...>
    i = urdf.find("<robot")
    j = urdf.find(">", i)
    if i < 0 or j < 0:
        raise InvalidInput("hand URDF: no <robot> element", key="urdf")
    u = urdf[: j + 1] + ext + urdf[j + 1 :]
    try:
        xml = mujoco.MjSpec.from_string(u).to_xml()
    except Exception as e:  # mujoco raises ValueError with the parser's message
        raise InvalidInput(f"hand URDF: MuJoCo cannot load it ({e})", key="urdf") from None
    return ET.fromstring(xml)


def _f(x: float) -> str:
    return repr(float(x))


def lip_reach(state: HandState) -> float:
    """The gap [m] a cup seals across from the open hand: the planner's lip (:class:`graspopt.mechanics.stu.lip.
    CupLip`, ``P S / k_n`` at the plan's closing vacuum ``extra["closing_vacuum"]`` [Pa], else the state's, or the
    plan's fixed reach) or ``extra["lip_reach"]``."""
    from graspopt.mechanics.stu.lip import CupLip

    if "lip_reach" in state.extra:
        return float(state.extra["lip_reach"])
    fixed = state.extra.get("fixed_lip_reach")
    return CupLip(k_n=state.lip[1], cup_area=state.cup_area, fixed_reach=fixed).reach(closing_vacuum(state))


def closing_vacuum(state: HandState) -> float:
    """The cups' vacuum [Pa] while the hand closes from the open hand: the plan's closing's (the pump's,
    ``extra["closing_vacuum"]``), never below the hold's; the hold's for ``start = "hold"``. The suction actuators'
    gain is this vacuum; the settling turns them down to the hold's (``ctrl = vacuum / closing_vacuum``) when the
    object's support goes."""
    if state.extra.get("start", "hold") != "open":
        return float(state.vacuum)
    return max(float(state.extra.get("closing_vacuum", state.vacuum)), float(state.vacuum))


def cup_points(name: str, rim_radius: float, rim_points: int = 0) -> list[tuple[str, tuple[float, float]]]:
    """The contact points of cup ``name`` in its lip frame: ``(geom name, (x, y))``; one at the centre for a point
    cup (``rim_radius`` 0), :data:`RIM_POINTS` on the rim circle for a ring cup."""
    if rim_radius <= 0.0 or rim_points <= 0:
        return [(f"{name}_sphere", (0.0, 0.0))]
    out = []
    for k in range(rim_points):
        a = 2.0 * math.pi * k / rim_points
        out.append((f"{name}_rim{k}", (rim_radius * math.cos(a), rim_radius * math.sin(a))))
    return out


def _compose(state: HandState, offsets: dict[str, float]) -> str:
    rim_points = int(state.extra.get("rim_points", 0))
    root = _urdf_tree(state.urdf)
    for el in root.findall("option") + root.findall("default"):
        root.remove(el)
    root.insert(1, ET.fromstring(f"<option {' '.join(f'{k}={v!r}' for k, v in OPTION.items())}/>"))
    root.find("option").set("gravity", f"0 0 {_f(state.gravity)}")
    # the friction's stiffness against the normal's (IMPRATIO; graspopt.validation.mujoco.stu: creep)
    ip = state.extra.get("impratio", IMPRATIO)
    if isinstance(ip, bool) or not isinstance(ip, (int, float)) or not (math.isfinite(ip) and ip >= 1.0):
        raise InvalidInput(f"impratio = {ip!r}: expected a number >= 1", key="impratio", value=ip)
    root.find("option").set("impratio", _f(float(ip)))
    wb = root.find("worldbody")
    kt, kn = state.lip
    lip_mass = 0.01  # kg of armature per slide: keeps sqrt(k/m) * dt < 1 at k_n = 10 N/mm
    mu = state.mu
    ring = state.extra.get("cup_model") == "ring"
    rr = float(state.extra.get("cup_radius", 0.0))
    if ring and not rim_points:  # torsion μ r (f_n + P S) and rim bending (r/2)(f_n + P S): MuJoCo's pooled cone
        contact = dict(condim="6", friction=f"{_f(mu)} {_f(mu * rr)} {_f(rr / 2)}", **GEOM_DEFAULT)
    else:  # a point with Coulomb friction (condim 3): a ring cup is then its rim, ``rim_points`` of them
        contact = dict(condim="3", friction=f"{_f(mu)} 0 0", **GEOM_DEFAULT)
    open_start = state.extra.get("start", "hold") == "open"
    reach = lip_reach(state)  # one lip from either start (graspopt.mechanics.stu.lip)
    reach_mode = str(state.extra.get("reach_mode", REACH_MODE))
    if reach_mode not in REACH_MODES:
        raise InvalidInput(f"reach_mode {reach_mode!r}: expected one of {', '.join(REACH_MODES)}", key="reach_mode")
    # the board and skin collide in both starts (the planner's statics have the skin in contact too,
    # graspopt.mechanics.stu.body)
    body_contact = bool(state.extra.get("body_contact", True))
    # the board and skin are Coulomb point contacts (condim 3) with the object's friction, or
    # ``extra["body_friction"]`` (0: frictionless, condim 1; an experiment, not the default): never the ring cup's
    # torsional and rolling friction (the object geom's, for the cups), which a skin does not have. ``priority``: a
    # contact takes the higher-priority geom's condim and friction (MuJoCo otherwise takes the larger of the two)
    mu_body = float(state.extra.get("body_friction", mu))
    body_kw = dict(condim="3" if mu_body > 0.0 else "1", friction=f"{_f(mu_body)} 0 0", priority="1", **GEOM_DEFAULT)
    for g in wb.iter("geom"):
        g.set("contype", "0")
        g.set("conaffinity", "0")
    for seg in list(wb.iter("body")):
        sname = seg.get("name", "")
        if not (sname.startswith(SIDES) and "_seg" in sname):
            continue
        box = next((g for g in seg.findall("geom") if g.get("type") == "box"), None)
        if box is None:
            continue
        hx, hy, hz = (float(v) for v in box.get("size").split())
        if body_contact:  # the board and, on its inner side (-y), the silicone skin collide with the object
            box.set("contype", "1")
            for k, v in body_kw.items():
                box.set(k, v)
            zc = box.get("pos", "0 0 0").split()[2]
            ET.SubElement(seg, "geom", name=f"{sname}_skin", type="box", size=f"{_f(hx)} {_f(SKIN / 2)} {_f(hz)}",
                          pos=f"0 {_f(-(hy + SKIN / 2))} {zc}", mass="0", contype="1", conaffinity="0",
                          **body_kw)  # fmt: skip
    cups = set(state.cups)
    found = set()
    for b in list(wb.iter("body")):
        name = b.get("name", "")
        if name.startswith(SIDES):
            b.set("gravcomp", "1")
        if name in cups:
            found.add(name)
            lip = ET.SubElement(b, "body", name=f"{name}_lip", gravcomp="1")
            rim_springs = ring and rim_points > 0  # the rim's points on their own normal springs k_n / n
            if rim_springs:  # the lip's own geoms are on the rim points' bodies: it needs a (tiny) mass
                ET.SubElement(lip, "inertial", pos="0 0 0", mass="1e-6", diaginertia="1e-12 1e-12 1e-12")
            slides = (("t1", "1 0 0", kt), ("t2", "0 1 0", kt)) + (() if rim_springs else (("n", "0 0 1", kn),))
            for ax, axis, k in slides:
                c = 2.0 * math.sqrt(k * lip_mass)  # critical damping of the lip spring
                ET.SubElement(
                    lip,
                    "joint",
                    name=f"{name}_{ax}",
                    type="slide",
                    axis=axis,
                    stiffness=_f(k),
                    damping=_f(c),
                    armature=_f(lip_mass),
                )
            if ring:  # the rim's bending and torsion springs (planner: k_n r²/2, k_n r²/2, k_t r²)
                hinges = (("b1", "1 0 0", kn * rr**2 / 2), ("b2", "0 1 0", kn * rr**2 / 2), ("tw", "0 0 1", kt * rr**2))
                for ax, axis, k in hinges[2:] if rim_springs else hinges:
                    inertia = 1e-6  # kg m² of armature (dynamics only)
                    ET.SubElement(lip, "joint", name=f"{name}_{ax}", type="hinge", axis=axis, stiffness=_f(k),
                                  damping=_f(2.0 * math.sqrt(k * inertia)), armature=_f(inertia))  # fmt: skip
            for gname, (x, y) in cup_points(name, rr if ring else 0.0, rim_points):
                # the lip's face on the cup frame, which is on the skin surface (graspopt.kinematics.urdf: the cup
                # frames lie on the skin's surface); at the hold start moved onto the object at the plan's wrap.
                # (Before, the open start added half the board and the skin, as if the frame were on the board's
                # mid-plane: the lips stood 1.85-2.0 mm proud of the skin, the tip-side cups 1.7 mm into the
                # soccer ball at the open hand.)
                z = -_CUP_SPHERE + (0.0 if open_start else offsets.get(gname, 0.0))
                ghost = reach > 0 and reach_mode == "ghost"
                reach_kw = {"margin": _f(reach), "gap": _f(reach)} if reach > 0 and not ghost else {}
                holder = lip
                if rim_springs:  # its normal spring (k_n / n): n of them bend the rim by k_n r² / 2, as the plan
                    holder = ET.SubElement(lip, "body", name=f"{gname}_b", pos=f"{_f(x)} {_f(y)} 0", gravcomp="1")
                    k = kn / rim_points
                    ET.SubElement(holder, "joint", name=f"{gname}_n", type="slide", axis="0 0 1", stiffness=_f(k),
                                  damping=_f(2.0 * math.sqrt(k * lip_mass)), armature=_f(lip_mass))  # fmt: skip
                    x = y = 0.0
                ET.SubElement(
                    holder,
                    "geom",
                    name=gname,
                    type="sphere",
                    size=_f(_CUP_SPHERE),
                    pos=f"{_f(x)} {_f(y)} {_f(z)}",
                    mass="1e-6",
                    contype="1",
                    conaffinity="0",
                    **contact,
                    **reach_kw,
                )
                if ghost:  # the reach on a frictionless twin that detects within it and barely pushes (REACH_MODES)
                    ET.SubElement(holder, "geom", name=f"{gname}{REACH_SUFFIX}", type="sphere", size=_f(_CUP_SPHERE),
                                  pos=f"{_f(x)} {_f(y)} {_f(z)}", mass="1e-6", contype="1", conaffinity="0",
                                  condim="1", priority="1", solimp="0.0001 0.0001 0.001", margin=_f(reach))  # fmt: skip
    missing = cups - found
    if missing:
        raise InvalidInput(f"plan names cups the hand URDF lacks: {', '.join(sorted(missing))}", key="contacts")
    for j in wb.iter("joint"):
        name = j.get("name", "")
        if name in state.stiffness:
            k = state.stiffness[name]
            arm = 1e-5  # kg m²: joint armature (dynamics only)
            j.set("stiffness", _f(k))
            j.set("springref", "0")
            j.set("armature", _f(arm))
            j.set("damping", _f(4.0 * math.sqrt(k * arm)))
            # a hard lower limit (the board cannot bend outward): MuJoCo's default limit (solref 20 ms on a 1e-5
            # kg m² armature) is a spring far softer than a thin root board, so a BOHE root pushed outward by the
            # object went 5 mrad past it; the contacts' stiff settings make it a stop, as the planner's statics
            j.set("solreflimit", "0.002 1")
            j.set("solimplimit", "0.99 0.999 0.001")
    c = state.center
    # a weightless object (no gravity in the task, or mass 0: the paper's load tests, whose F1 includes the weight)
    # still needs inertia in the engine: at least WEIGHTLESS_MASS_KG, its weight cancelled (gravcomp), so the loads
    # are the plan's. An object with weight keeps its own mass, however light (the 9 g pen)
    weightless = state.gravity == 0.0 or state.mass <= 0.0
    mass = max(state.mass, WEIGHTLESS_MASS_KG) if weightless else state.mass
    ob = ET.SubElement(wb, "body", name="object", pos=f"{_f(c[0])} {_f(c[1])} {_f(c[2])}",
                       **({"gravcomp": "1"} if weightless else {}))  # fmt: skip
    ET.SubElement(ob, "freejoint", name="object_free")
    if state.shape == "sphere":
        ET.SubElement(ob, "geom", name="object", type="sphere", size=_f(state.radius), mass=_f(mass),
                      contype="0", conaffinity="1", **contact)  # fmt: skip
    else:  # cylinder along x
        ET.SubElement(ob, "geom", name="object", type="cylinder", size=f"{_f(state.radius)} {_f(state.length / 2)}",
                      quat="0.7071067811865476 0 0.7071067811865476 0", mass=_f(mass),
                      contype="0", conaffinity="1", **contact)  # fmt: skip
    # the object rests where the plan puts it (a support) until the grasp has formed, from either start
    eq = ET.SubElement(root, "equality")
    ET.SubElement(eq, "weld", name="support", body1="object", solref=GEOM_DEFAULT["solref"])
    ten = ET.SubElement(root, "tendon")
    for side in SIDES:
        fx = ET.SubElement(
            ten,
            "fixed",
            name=f"{side}_wire",
            limited="true",
            range="-10 10",
            solreflimit=GEOM_DEFAULT["solref"],
            solimplimit=GEOM_DEFAULT["solimp"],
        )
        for jn, d in state.tendon_arm.items():
            if jn.startswith(f"{side}_"):
                ET.SubElement(fx, "joint", joint=jn, coef=_f(d))
    act = ET.SubElement(root, "actuator")
    for name in state.cups:
        if ring and rim_points > 0:  # each rim point seals its share
            for gname, _ in cup_points(name, rr, rim_points):
                ET.SubElement(act, "adhesion", name=f"{gname}_suction", body=f"{gname}_b", ctrlrange="0 1",
                              gain=_f(closing_vacuum(state) * state.cup_area / rim_points))  # fmt: skip
            continue
        ET.SubElement(act, "adhesion", name=f"{name}_suction", body=f"{name}_lip", ctrlrange="0 1",
                      gain=_f(closing_vacuum(state) * state.cup_area))  # fmt: skip
    return ET.tostring(root, encoding="unicode")


def build_scene(state: HandState) -> Scene:
    """Compile the scene (module docstring): at the planned configuration, cups 10 µm into the object
    (``start = "hold"``), or with the hand open (``q = 0``), the cups' lips on the skin surface and the object
    on its support (``start = "open"``)."""
    import mujoco

    open_start = state.extra.get("start", "hold") == "open"

    def compile_(offsets: dict[str, float]):
        xml = _compose(state, offsets)
        try:
            m = mujoco.MjModel.from_xml_string(xml)
        except ValueError as e:
            raise InvalidInput(f"MuJoCo scene does not compile ({e})", key="model") from None
        d = mujoco.MjData(m)
        for jn, v in ({} if open_start else state.q).items():
            d.qpos[m.jnt_qposadr[m.joint(jn).id]] = v
        mujoco.mj_forward(m, d)
        return m, d

    m, d = compile_({})
    obj_geom = m.geom("object").id
    rr = float(state.extra.get("cup_radius", 0.0)) if state.extra.get("cup_model") == "ring" else 0.0
    npts = int(state.extra.get("rim_points", 0))
    facts: dict[str, Any] = {}
    hold = state.extra.get("hold_q")
    if hold:  # MuJoCo's own FK at the plan's elastic hold state: do the cups still touch?
        d2 = mujoco.MjData(m)
        for jn, v in hold.items():
            d2.qpos[m.jnt_qposadr[m.joint(jn).id]] = v
        mujoco.mj_forward(m, d2)
        gaps = [
            min(mujoco.mj_geomDistance(m, d2, m.geom(g).id, obj_geom, 0.05, None) for g, _ in cup_points(n, rr, npts))
            for n in state.cups
        ]
        facts["hold_q_cup_distance_mm"] = [1e3 * g for g in gaps]
    # distance of each contact sphere to the object at q_w; shift it so that it overlaps by _PENETRATION
    offsets: dict[str, float] = {}
    for name in [] if open_start else state.cups:
        for gname, _ in cup_points(name, rr, npts):
            g = m.geom(gname).id
            dist = mujoco.mj_geomDistance(m, d, g, obj_geom, 0.05, None)
            offsets[gname] = dist + _PENETRATION
    gap = max(abs(v) for v in offsets.values()) if offsets else 0.0
    if not open_start:
        m, d = compile_(offsets)
    names = [(n, g) for n in state.cups for g, _ in cup_points(n, rr, npts)]
    return Scene(
        model=m,
        data=d,
        state=state,
        object_body=m.body("object").id,
        cup_geoms=[m.geom(g).id for _, g in names],
        cup_of_geom=[state.cups.index(n) for n, _ in names],
        tendons=[m.tendon(f"{s}_wire").id for s in SIDES],
        qpos_init=d.qpos.copy(),
        settled={"cup_shift_max_m": gap, **facts},
        reach_geoms={
            m.geom(g + REACH_SUFFIX).id: m.geom(g).id
            for _, g in names
            if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, g + REACH_SUFFIX) >= 0
        },
    )
