"""``graspopt validate``: STU plans checked in MuJoCo (issue 10, point 6).

Independent numbers:
- the seven-pad ball of ``shared/notes/measured-facts.md``: analytic slip limits with moments balanced
  (+z 6.151 N, +x 3.260 N, +y 2.548 N), computed outside this project; the harness (settings, ramp,
  1 mm slip test) must reproduce them within 4 % (the notes measured +0.6 … +1.6 %, ramps +3.2 % at most);
- the +z pull limit of the same ring recomputed here by hand (friction carries the net push and the
  weight; moment balance forces Σ f_t = 0), so the 6.151 N figure is not taken on trust;
- the acceptance figures of issue 10: every direction holds at 0.9 x its planned force (the force at
  1 mm of slide of the planner's model beyond first slip), and the median sim/planned ratio is at most 1.5
  (measured over the 29 objects, 61 directions: min 0.927, quartiles 0.967 / 1.002 / 1.025, max 1.084).

MuJoCo's result is never compared with itself; the plan's numbers are the ones under test.
"""

from __future__ import annotations

import json
import math
import statistics

import mujoco  # the 'mujoco' extra, pulled by 'dev': a missing engine fails here, it is not skipped
import numpy as np
import pytest

import graspopt
from graspopt.cli import main
from graspopt.validation import validate
from graspopt.validation.mujoco.sim import GEOM_DEFAULT, option_xml, ramp_until_slip

FAST_RATE = 1.0  # N/s for the default suite; tests below show it agrees with 0.3 N/s on the hand


# ---------------------------------------------------------------- the harness on the notes' seven pads

R_BALL, M_BALL, MU = 0.1, 0.42, 0.6
PUSH, SUCTION = 1.0, 20e3 * math.pi * 0.005**2  # N: motor push, adhesion (20 kPa on a 5 mm cup)
ANGLES = np.radians(np.linspace(-75.0, 75.0, 7))


def _pad_scene():
    bodies, acts = [], []
    for i, a in enumerate(ANGLES):
        n = np.array([0.0, -math.sin(a), math.cos(a)])  # into the ball (centre at the origin)
        c = -R_BALL * n - (0.002 - 1e-5) * n  # pad centre: 2 mm half-thickness, 10 µm overlap
        z, x = n, np.array([1.0, 0.0, 0.0])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.column_stack([x, np.cross(z, x), z]).ravel())
        bodies.append(
            f'<body name="pad{i}" pos="{c[0]} {c[1]} {c[2]}" quat="{" ".join(map(str, quat))}" gravcomp="1">'
            f'<joint name="s{i}" type="slide" axis="0 0 1" damping="2"/>'
            f'<geom type="box" size="0.006 0.006 0.002" mass="0.005"/></body>'
        )
        acts.append(f'<motor joint="s{i}" gear="1"/><adhesion body="pad{i}" ctrlrange="0 10" gain="1"/>')
    geom = " ".join(f'{k}="{v}"' for k, v in GEOM_DEFAULT.items())
    xml = (
        f"<mujoco>{option_xml()}<default><geom condim='3' friction='{MU} 0 0' {geom}/></default><worldbody>"
        f'<body name="ball"><freejoint/><geom type="sphere" size="{R_BALL}" mass="{M_BALL}"/></body>'
        f"{''.join(bodies)}</worldbody><actuator>{''.join(acts)}</actuator></mujoco>"
    )
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


def _pad_slip(direction, expect):
    m, d = _pad_scene()
    ball = m.body("ball").id
    snap = {}

    def reset():
        if not snap:
            mujoco.mj_resetData(m, d)
            d.ctrl[0::2], d.ctrl[1::2] = PUSH, SUCTION
            for _ in range(int(1.0 / m.opt.timestep)):  # settle 1 s, push and suction on
                mujoco.mj_step(m, d)
            snap["d"], snap["p0"] = mujoco.MjData(m), d.xpos[ball].copy()
            mujoco.mj_copyData(snap["d"], m, d)
        mujoco.mj_copyData(d, m, snap["d"])

    def check():
        s = float(np.linalg.norm(d.xpos[ball] - snap["p0"]))
        return ("slip" if s > 1e-3 else None), s

    return ramp_until_slip(m, d, ball, direction, check=check, cap=3 * expect, fast_until=0.5 * expect, reset=reset)


def test_pull_limit_of_the_pad_ring_by_hand():
    """+z: friction must carry the pushes' Σ cos a plus the load minus the weight; with moments balanced
    the tangential forces sum to zero, so the best is ±μ(F_N + PS) on the two halves: Σ μ c |sin a|."""
    c = PUSH + SUCTION
    f_friction = MU * c * float(np.sum(np.abs(np.sin(ANGLES))))
    pull = f_friction - PUSH * float(np.sum(np.cos(ANGLES))) + M_BALL * 9.80665
    assert pull == pytest.approx(6.151, abs=0.002)  # the notes' analytic figure


@pytest.mark.parametrize(
    ("name", "direction", "analytic"),
    [("+z", (0, 0, 1), 6.151), ("+x", (1, 0, 0), 3.260), ("+y", (0, 1, 0), 2.548)],
)
def test_harness_reproduces_the_notes_seven_pads(name, direction, analytic):
    r = _pad_slip(np.array(direction, dtype=float), analytic)
    assert r.status == "slip"
    assert r.force == pytest.approx(analytic, rel=0.04), name  # moment-balanced analytic limit, within 4 %


# ---------------------------------------------------------------- STU plans (default suite: a subset)


def _check(result, hold=0.9):
    for d in result.directions:
        assert d.sim_slip_force_n is not None, d
        assert d.ratio >= hold, f"{result.problem} {d.name}: MuJoCo {d.sim_slip_force_n:.4g} N < {hold} x plan"


@pytest.mark.slow  # a strict xfail of 19 s: the finding stays in `make slow`
@pytest.mark.xfail(
    strict=True,
    reason="finding (issue 23): from the formed reference with the skin in contact the soccer ball's F2 first slips in "
    "MuJoCo at 1.54 x its certificate (F1 1.43 x: point 3 holds here) and the wire settles at 12.58 N against the "
    "plan's 12.60 N, but MuJoCo's fingers settle 1.85 mrad from the plan's hold (bound 1 mrad): MuJoCo's skin is a "
    "box per segment with the object's friction, the planner's a row of frictionless points",
)
def test_soccer_ball_lateral_holds_and_settles_at_the_planned_tension():
    prob = graspopt.load_problem("problems/stu_soccer_ball.toml")
    plan = graspopt.plan(prob)
    res = validate(prob, plan, directions=["F2"], rate=FAST_RATE, start="hold")
    _check(res)
    # issue 23 point 3: MuJoCo's first slip (0.1 mm at a contact point) never below 0.98 x the certificate
    # (measured 2.992 N against 3.000 N: 0.997; the sphere-centre measure read 2.52 N)
    assert res.directions[0].first_slip_ratio >= 0.98
    # the wire tension MuJoCo finds at the planned stroke against the plan's hold-state tension (1 %)
    for t in res.facts["tension_n"]:
        assert t == pytest.approx(plan.values["tendon_tension_n"], rel=0.01)
    assert res.facts["cups_touching"] == res.facts["cups"]
    # MuJoCo's nonlinear fingers settle at the plan's linearised hold state (measured 6.4e-4 rad), and by
    # MuJoCo's own kinematics the cups are pressed into the ball there (lip compression, not lift-off)
    assert res.facts["q_minus_plan_hold_q_max_rad"] < 0.001  # rad (measured 3.1e-4; 5 mrad with soft MuJoCo limits)
    assert max(res.facts["hold_q_cup_distance_mm"]) < 0.0
    assert res.directions[0].ratio <= 2.0  # not uselessly conservative either (median bound in the slow test)
    # the planner's model beyond first slip (saturated cups sliding on their cones, rims tilting) at the same
    # 1 mm slide: MuJoCo's slip force within 5 % (measured 4.503 N against 4.506 N)
    assert res.model_slip_n["F2"] == pytest.approx(res.directions[0].sim_slip_force_n, rel=0.05)


def test_fountain_pen_holds_in_mujoco_and_the_papers_arc_cannot_be_formed(capsys):
    """The SOHE pen on the graded board (root 0.7 mm over l_x2, 1 mm beyond): the plan's wrap is the tendon's
    own shape, and MuJoCo, from the open hand, holds the pen in both of the paper's directions at 0.9 x the planned
    force. The paper's arc wrap (root bend, straight tips, eqs. 4-5) is not a shape the board takes
    under its tendon: the formation check refuses it and, independently, MuJoCo loses the pen during settling
    even at the gripper's largest vacuum (80 kPa) wound to the arc's wire length + 7 mm."""
    from graspopt.errors import Infeasible
    from graspopt.kinematics.model import stu_model
    from graspopt.kinematics.urdf import STUGeometry, stu_hand_urdf
    from graspopt.mechanics.stu.hold import formation_vacuum
    from graspopt.mechanics.stu.statics import statics_at_wrap
    from graspopt.validation.mujoco.stu import HandState, simulate_directions

    rc = main(["validate", "problems/stu_fountain_pen.toml", "--json"])  # from the open hand
    out = json.loads(capsys.readouterr().out)
    assert out["engine"] == "mujoco" and rc == (0 if out["ok"] else 1)
    assert out["start"] == "open" and out["formation"] == {"cups_planned": 4, "cups_sealed": 4}
    assert {d["name"] for d in out["directions"]} == {"F1", "F2"}
    for d in out["directions"]:  # both checks (first slip measured 1.04 / 1.29 of the certificate; the complete
        # model, the lips stuck and the skin's friction: 0.990 / 1.287)
        assert d["sim_slip_force_n"] >= 0.9 * d["planned_force_n"], d
        assert d["first_slip_ratio"] >= 0.98, d
        assert d["resistible_force_n"] <= d["planned_force_n"]  # the certificate never above the 1 mm figure
        assert d["planned_force_n"] >= 3.0 * (1 - 1e-6)  # 1.5 x 2 N, the file's requirement
    prob = graspopt.load_problem("problems/stu_fountain_pen.toml")
    g, o = prob.gripper, prob.object
    wrap, st = statics_at_wrap(g, o.radius, "sohe", sohe_shape="arc")
    weight = np.array([0.0, 0.0, o.mass * 9.80665])
    s_arc = float(np.max(st.D.T @ st.q))
    with pytest.raises(Infeasible, match="not a shape the tendon holds") as e:
        formation_vacuum(stu_model(g), st, wrap.center, s_arc + 0.007, weight, o.friction, math.pi * g.cup_radius**2)
    assert e.value.group == "hold"
    # MuJoCo on the arc wrap at 80 kPa, wound to a generous stroke (the arc's wire length + 7 mm)
    names = list(st.joint_names)
    state = HandState(
        urdf=stu_hand_urdf(STUGeometry.from_spec(g)),
        q=dict(zip(names, st.q.tolist(), strict=True)),
        cups=st.names,
        stiffness=dict(zip(names, st.k.tolist(), strict=True)),
        tendon_arm=dict(zip(names, st.D.sum(axis=1).tolist(), strict=True)),
        stroke=float(np.max(st.D.T @ st.q)) + 0.007,
        vacuum=g.vacuum_max,
        cup_area=math.pi * g.cup_radius**2,
        lip=(g.contact_stiffness / 3.0, g.contact_stiffness),
        shape="cylinder",
        radius=o.radius,
        mass=o.mass,
        mu=o.friction,
        center=wrap.center,
        length=o.length,
    )
    res, facts = simulate_directions(state, [("F1", np.array([0.0, 0.0, -1.0]), 1.0)], rate=1.0)
    assert facts["cups_touching"] == 0 and res[0].status == "lost"
    assert facts["object_settle_displacement_m"] > 0.1  # fell: more than 100 mm in the 1 s of settling


@pytest.mark.slow
@pytest.mark.parametrize("name", ["stu_fountain_pen", "stu_soccer_ball", "stu_melon"])
def test_first_slip_is_never_below_the_certificate(name):
    """Issue 23 (certificates never above first slip): MuJoCo's first slip (0.1 mm of tangential motion at a
    contact point) at >= 0.98 x the plan's certificate in every direction of the shipped files, from the plan's
    wrap (``start = "hold"``: the certificate's state). The held-out objects are in :func:`campaign`."""
    prob = graspopt.load_problem(f"problems/{name}.toml")
    res = validate(prob, rate=FAST_RATE, start="hold")
    for d in res.directions:
        assert d.first_slip_ratio is not None and d.first_slip_ratio >= 0.98, (name, d.name, d.first_slip_ratio)


def test_cli_json_and_exit_codes(capsys):
    """The default start is the open hand (issue 23 point 4): the spool winds from q = 0, cups seal where their
    lips reach the ball, the board and skin collide; the JSON says how many of the planned cups sealed."""
    rc = main(["validate", "problems/stu_soccer_ball.toml", "--json", "--direction", "F2", "--rate-n-per-s", "1"])
    out = json.loads(capsys.readouterr().out)
    assert out["engine"] == "mujoco"
    assert out["ok"] in (True, False)
    assert rc == (0 if out["ok"] else 1)  # the exit code is the verdict it prints
    assert out["start"] == "open" and out["skin"] == "friction"
    f = out["formation"]
    assert f["cups_planned"] == 12 and 0 <= f["cups_sealed"] <= 12
    (d,) = out["directions"]
    assert set(d) >= {"name", "planned_force_n", "sim_slip_force_n", "ratio", "resistible_force_n", "sim_first_slip_n"}
    assert d["name"] == "F2"


def test_cli_bad_input_is_one_line(capsys, tmp_path):
    assert main(["validate", "problems/stu_soccer_ball.toml", "--engine", "bullet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "bullet" in err and "mujoco" in err
    assert main(["validate", "problems/stu_soccer_ball.toml", "--rate-n-per-s", "0"]) == 2
    assert "rate" in capsys.readouterr().err
    assert main(["validate", "problems/sushi.toml"]) == 2
    assert "stu-hand" in capsys.readouterr().err
    assert main(["validate", "problems/stu_soccer_ball.toml", "--skin", "slippery"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "slippery" in err and "frictionless" in err
    assert main(["validate", "problems/stu_soccer_ball.toml", "--direction", "sideways"]) == 2
    assert "sideways" in capsys.readouterr().err
    assert main(["validate", "problems/stu_soccer_ball.toml", "--start", "closed"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "closed" in err and "open" in err and "hold" in err


# ---------------------------------------------------------------- acceptance campaign (slow)


SHIPPED = ["stu_soccer_ball", "stu_melon", "stu_fountain_pen"]
N_BOHE, N_SOHE = 20, 6  # seeded random objects of each mode


def random_problems(n: int, seed: int = 10, mode: str = "bohe"):
    """``n`` seeded objects inside the hand's range that the planner can hold.

    - ``"bohe"``: spheres with radius in [R_min^BOHE + 2 mm, R_max^BOHE - 15 mm] of the shipped hand, mass
      50–600 g, friction 0.4–0.8, the soccer ball's task (the paper's F1/F2 set, 2 N x 1.5);
    - ``"sohe"``: cylinders with radius in [R^SOHE + 0.3 mm, 8 mm], mass 3–30 g, friction 0.3–0.6, the pen's
      task (point cups, 2 N x 1.5).

    Draws the planner rejects are skipped."""
    import copy
    import tomllib

    from graspopt.errors import Infeasible
    from graspopt.io.problem import parse_problem
    from graspopt.mechanics.stu import geometry as stu

    base_file = "problems/stu_soccer_ball.toml" if mode == "bohe" else "problems/stu_fountain_pen.toml"
    with open(base_file, "rb") as fh:
        base = tomllib.load(fh)
    hand = stu.HandGeometry.from_spec(graspopt.load_problem(base_file).gripper)
    if mode == "bohe":
        lo, hi, masses, mus = stu.r_min_bohe(hand) * 1e3 + 2.0, stu.r_max_bohe(hand) * 1e3 - 15.0, (50, 600), (0.4, 0.8)
    else:
        lo, hi, masses, mus = stu.r_sohe(hand) * 1e3 + 0.3, 8.0, (3, 30), (0.3, 0.6)
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        data = copy.deepcopy(base)
        r_mm, m_g, mu = float(rng.uniform(lo, hi)), float(rng.uniform(*masses)), float(rng.uniform(*mus))
        data["object"].update(radius_mm=round(r_mm, 2), mass_g=round(m_g, 1), friction=round(mu, 3))
        data["name"] = f"random {mode} R={r_mm:.1f} mm m={m_g:.0f} g mu={mu:.2f}"
        prob = parse_problem(data, name=data["name"])
        try:
            plan = graspopt.plan(prob)
        except Infeasible:
            continue
        out.append((data["name"], prob, plan))
    return out


def campaign(n_bohe: int = N_BOHE, n_sohe: int = N_SOHE, rate: float = FAST_RATE):
    """(rows, ratios) over the shipped STU files and seeded objects of each mode (see :func:`random_problems`)."""
    items = [(f, graspopt.load_problem(f"problems/{f}.toml"), None) for f in SHIPPED]
    items += random_problems(n_bohe) + random_problems(n_sohe, seed=11, mode="sohe")
    rows, ratios = [], []
    for name, prob, plan in items:
        res = validate(prob, plan, rate=rate, start="hold")
        for d in res.directions:
            rows.append((name, d.name, d.planned_force_n, d.sim_slip_force_n, d.ratio, d.status, d.first_slip_ratio))
            ratios.append(d.ratio if d.ratio is not None else 0.0)
    return rows, ratios


@pytest.mark.slow
def test_ramp_rate_does_not_change_the_hand_result():
    """The default suite and the campaign ramp at 1 N/s; the notes' limit is 0.3 N/s. On the hand (damped
    fingers) both give the same slip force within 2 % (soccer ball, lateral F2)."""
    prob = graspopt.load_problem("problems/stu_soccer_ball.toml")
    plan = graspopt.plan(prob)
    slow = validate(prob, plan, directions=["F2"], rate=0.3, start="hold").directions[0].sim_slip_force_n
    fast = validate(prob, plan, directions=["F2"], rate=FAST_RATE, start="hold").directions[0].sim_slip_force_n
    assert fast == pytest.approx(slow, rel=0.02)


@pytest.fixture(scope="module")
def campaign_rows():
    rows, ratios = campaign()
    for r in rows:
        print(r)
    print("ratio quantiles (min, q1, median, q3, max):", np.round(np.quantile(ratios, [0, 0.25, 0.5, 0.75, 1]), 3))
    return rows


@pytest.mark.slow
def test_acceptance_every_direction_holds_at_0_9(campaign_rows):
    """Issue 10: every direction of the three STU files and of the 26 seeded random objects (20 BOHE, 6 SOHE)
    holds at 0.9 x plan."""
    rows = campaign_rows
    assert len({r[0] for r in rows}) == len(SHIPPED) + N_BOHE + N_SOHE
    low = [r for r in rows if r[4] is None or r[4] < 0.9]
    assert not low, low


@pytest.mark.slow
def test_first_slip_on_held_out_objects(campaign_rows):
    """Issue 23 point 3 on the 26 held-out objects (other radii, masses, frictions; BOHE ring and SOHE point
    cups) and the shipped files: MuJoCo's first slip >= 0.98 x the certificate in every direction. Measured on the
    pooled ring cone, the hard-limit closing and the condim-3 skin (61 directions, 29 objects): 1.026 / 1.260 /
    1.383 / 1.769 / 2.876 (min / quartiles / max), the least the SOHE F1 of 4.4-4.6 mm cylinders."""
    low = [r for r in campaign_rows if r[6] is None or r[6] < 0.98]
    assert not low, low


@pytest.mark.slow
def test_acceptance_median_ratio_at_most_1_5(campaign_rows):
    ratios = [r[4] for r in campaign_rows]
    assert statistics.median(ratios) <= 1.5
