"""The robot model, robot files and numeric FK, checked against the reference sheet's vectors."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from support import ROBOT_NAMES, ROOT, random_q

import dhlab
from dhlab import transforms as tf

PI = math.pi


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_robot_file_loads_and_cites_a_source(name):
    r = dhlab.load_robot(name)
    assert 1 <= r.n <= 6
    assert len(r.joint_types) == r.n and set(r.joint_types) <= {"R", "P"}
    assert r.source.strip(), f"{name} must cite its source"
    assert r.limits.shape == (r.n, 2) and np.all(r.limits[:, 0] < r.limits[:, 1])


def test_required_robot_set_is_present():
    need = {
        "planar_2r",
        "planar_3r",
        "cartesian_ppp",
        "cylindrical_rpp",
        "spherical_rrp",
        "scara",
        "elbow_3r",
        "stanford_arm",
        "puma560",
        "irb140",
        "ur5",
    }
    assert need <= set(ROBOT_NAMES)
    assert {"kr5", "kr6_r700"} & set(ROBOT_NAMES)
    assert any(dhlab.load_robot(n).convention == "modified" for n in ROBOT_NAMES)


# ---------------------------------------------------------------- reference vectors (TV1-TV6)
def test_puma560_fk_at_qn_matches_tv1():
    puma = dhlab.load_robot("puma560")
    T = puma.fk(puma.configurations["qn"])
    expected = np.array([[0, 0, 1, 0.5963031486], [0, 1, 0, -0.15005], [-1, 0, 0, 0.6574757323], [0, 0, 0, 1]])
    assert np.allclose(T, expected, atol=1e-9)


@pytest.mark.parametrize(
    "pose,xyz",
    [("qz", [0.4521, -0.15005, 1.10363]), ("qr", [0.0203, -0.15005, 1.53543]), ("qs", [0.8636, -0.15005, 0.65153])],
)
def test_puma560_named_poses(pose, xyz):
    puma = dhlab.load_robot("puma560")
    T = puma.fk(puma.configurations[pose])
    assert np.allclose(T[:3, 3], xyz, atol=1e-9)
    if pose in ("qz", "qr"):
        assert np.allclose(T[:3, :3], np.eye(3), atol=1e-12)
    else:
        assert np.allclose(T[:3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-12)


def test_puma560_without_pedestal_matches_rtb_matlab():
    puma = dhlab.load_robot("puma560")
    spec = puma.to_spec()
    spec["joints"][0]["d"] = 0
    T = dhlab.Robot(spec).fk(puma.configurations["qn"])
    assert T[2, 3] == pytest.approx(-0.0143542677, abs=1e-9)


def test_ur10_zero_and_home_match_published_dritsas_values():
    ur10 = dhlab.load_robot("ur10")
    T0 = ur10.fk(np.zeros(6))
    assert np.allclose(T0[:3, 3] * 1000, [-1184.300, -256.141, 11.600], atol=1e-6)
    assert np.allclose(T0[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
    Th = ur10.fk(ur10.configurations["home"])
    assert np.allclose(Th[:3, 3] * 1000, [0.0, -256.141, 1427.300], atol=1e-6)
    assert np.allclose(Th[:3, :3], [[-1, 0, 0], [0, 0, -1], [0, -1, 0]], atol=1e-12)


def test_ur5_zero_home_and_closed_form_origin():
    ur5 = dhlab.load_robot("ur5")
    a2, a3, d1, d4, d5, d6 = -0.425, -0.39225, 0.089159, 0.10915, 0.09465, 0.0823
    assert np.allclose(ur5.fk(np.zeros(6))[:3, 3], [a2 + a3, -(d4 + d6), d1 - d5], atol=1e-12)
    assert np.allclose(ur5.fk(ur5.configurations["home"])[:3, 3], [0, -(d4 + d6), d1 - a2 - a3 + d5], atol=1e-12)
    assert np.allclose(ur5.fk(np.zeros(6))[:3, 3], [-0.81725, -0.19145, -0.005491], atol=1e-9)


def test_ur5_generic_pose_tv3():
    ur5 = dhlab.load_robot("ur5")
    T = ur5.fk([1.0, -1.5, 1.5, -1.0, -1.0, 0.5])
    expected = [
        [-0.2650028066, 0.6628411411, 0.7002964616, -0.1217283995],
        [0.9540364428, 0.2856528761, 0.0906471189, -0.4738972853],
        [-0.1399570587, 0.6921300861, -0.7080734183, 0.4036803137],
    ]
    assert np.allclose(T[:3], expected, atol=1e-9)


def test_planar_3r_tv5():
    r = dhlab.load_robot("planar_3r")
    T = r.fk([PI / 6, PI / 4, -PI / 3])
    assert np.allclose(T[:2, 3], [2.0907702752, 1.7247448714], atol=1e-9)
    assert math.atan2(T[1, 0], T[0, 0]) == pytest.approx(PI / 12, abs=1e-12)


def test_stanford_cobra_irb140_kr5_tv6():
    st = dhlab.load_robot("stanford_arm")
    T = st.fk([0.2, 0.4, 0.5, 0.1, 0.6, -0.3])
    assert np.allclose(T[:3, 3], [0.2858144174, 0.0643052995, 1.0666857384], atol=1e-9)
    assert np.allclose(
        T[:3, :3],
        [
            [-0.2385267063, 0.8456371765, 0.4774963624],
            [-0.8789452669, 0.0211126749, -0.4764551110],
            [-0.4129893803, -0.5333404360, 0.7382328570],
        ],
        atol=1e-9,
    )
    cobra = dhlab.load_robot("scara")
    T = cobra.fk([0.3, -0.5, 0.1, 0.2])
    assert np.allclose(T[:3, 3], [0.5800026679, 0.0414100012, 0.287], atol=1e-9)
    assert np.allclose(T[:3, 0], [0.9210609940, -0.3894183423, 0], atol=1e-9)
    irb = dhlab.load_robot("irb140")
    T = irb.fk(np.zeros(6))
    assert np.allclose(T[:3, 3], [0.43, 0, -0.093], atol=1e-9)
    assert np.allclose(T[:3, :3], np.diag([1, -1, -1]), atol=1e-12)
    assert np.allclose(irb.fk(irb.configurations["qr"])[:3, 3], [0.005, 0, 0.332], atol=1e-9)
    q = [0.1, -0.5, 0.4, 0.3, 0.8, -0.2]
    assert np.allclose(irb.fk(q)[:3, 3], [0.3807700605, 0.0520531845, 0.0969847797], atol=1e-9)
    kr5 = dhlab.load_robot("kr5")
    assert np.allclose(kr5.fk(q)[:3, 3], [0.8157779989, 0.0573491916, -0.0048562588], atol=1e-9)


def test_cartesian_and_cylindrical_fk_closed_forms(rng):
    ppp = dhlab.load_robot("cartesian_ppp")
    q = random_q(ppp, rng)
    T = ppp.fk(q)
    assert np.allclose(T[:3, 3], [q[2], q[1], q[0]], atol=1e-15)
    assert np.allclose(T[:3, :3], [[0, 0, 1], [0, -1, 0], [1, 0, 0]], atol=1e-15)
    cyl = dhlab.load_robot("cylindrical_rpp")
    q = random_q(cyl, rng)
    assert np.allclose(cyl.fk(q)[:3, 3], [-q[2] * math.sin(q[0]), q[2] * math.cos(q[0]), 0.4 + q[1]], atol=1e-15)


def test_modified_puma_matches_its_standard_equivalent(rng):
    mdh = dhlab.load_robot("puma560_mdh")
    std = mdh.to_standard()
    assert std.convention == "standard"
    Q = random_q(mdh, rng, 200)
    assert np.max(np.abs(mdh.fk(Q) - std.fk(Q))) < 1e-14
    for q in Q[:20]:
        assert np.allclose(mdh.fk(q), std.fk(q), atol=1e-14)


def test_modified_link_against_craig_product(rng):
    a, alpha, d, theta = rng.normal(size=4)
    expected = np.eye(4)
    expected[:3, :3] = tf.rotx(alpha)
    expected = (
        expected
        @ tf.transl(a, 0, 0)
        @ np.block([[tf.rotz(theta), np.zeros((3, 1))], [np.zeros((1, 3)), 1]])
        @ tf.transl(0, 0, d)
    )
    assert np.allclose(dhlab.dh.modified_link(a, alpha, d, theta), expected, atol=1e-15)
    Rz = np.eye(4)
    Rz[:3, :3] = tf.rotz(theta)
    Rx = np.eye(4)
    Rx[:3, :3] = tf.rotx(alpha)
    assert np.allclose(
        dhlab.dh.standard_link(a, alpha, d, theta), Rz @ tf.transl(0, 0, d) @ tf.transl(a, 0, 0) @ Rx, atol=1e-15
    )


def test_frames_chain_to_fk_with_base_and_tool(rng):
    base = tf.pose([0.1, 0.2, 0.3], rpy=[0.1, 0.2, 0.3])
    tool = tf.pose([0, 0, 0.1], rpy=[0.3, 0, 0])
    puma = dhlab.load_robot("puma560")
    r = dhlab.Robot.from_dh(puma.a, puma.alpha, puma.d, puma.theta, limits=puma.limits, base=base, tool=tool)
    q = random_q(r, rng)
    F = r.frames(q)
    assert F.shape == (7, 4, 4)
    assert np.allclose(F[0], base)
    assert np.allclose(F[-1] @ tool, r.fk(q), atol=1e-15)
    assert r.frames(q, tool=True).shape == (8, 4, 4)
    # frame i = frame i-1 times A_i
    for i in range(6):
        A = dhlab.dh.standard_link(r.a[i], r.alpha[i], r.d[i], r.theta[i] + q[i])
        assert np.allclose(F[i] @ A, F[i + 1], atol=1e-14)


def test_batch_fk_has_no_python_loop_and_agrees(rng):
    for name in ("puma560", "stanford_arm", "puma560_mdh", "scara"):
        r = dhlab.load_robot(name)
        Q = random_q(r, rng, 300)
        TB = r.fk(Q)
        assert TB.shape == (300, 4, 4)
        assert max(np.abs(TB[k] - r.fk(Q[k])).max() for k in range(300)) < 1e-13


def test_prismatic_offset_and_revolute_offset_are_added():
    r = dhlab.Robot.from_dh([0, 0], [0, 0], [0.5, 0.2], [0.3, 0.0], types="RP", limits=[[-3, 3], [0, 1]])
    T = r.fk([0.1, 0.25])
    assert T[2, 3] == pytest.approx(0.5 + 0.2 + 0.25)
    assert math.atan2(T[1, 0], T[0, 0]) == pytest.approx(0.4)


# ---------------------------------------------------------------- q validation
@pytest.mark.parametrize(
    "q,match",
    [
        ([0, 0, 0, 0, 0], "must have 6 values"),
        ([0, 0, 0, 0, 0, np.nan], "NaN"),
        ([0, 0, 0, 0, 0, np.inf], "NaN or inf"),
        (["a"] * 6, "real numbers"),
        (np.zeros((2, 5)), "must have 6 values"),
        ([1j] * 6, "real numbers"),
    ],
)
def test_bad_q_raises_clear_value_error(q, match):
    puma = dhlab.load_robot("puma560")
    with pytest.raises(ValueError, match=match):
        puma.fk(q)


# ---------------------------------------------------------------- files: save, round trip
@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_save_and_load_round_trip_is_exact(name, tmp_path):
    r = dhlab.load_robot(name)
    path = r.save(tmp_path / f"{name}.yaml")
    r2 = dhlab.load_robot(path)
    for attr in ("a", "alpha", "d", "theta", "limits", "base", "tool"):
        assert np.array_equal(getattr(r, attr), getattr(r2, attr)), attr
    assert r2.joint_types == r.joint_types and r2.convention == r.convention and r2.name == r.name
    assert r2.configurations.keys() == r.configurations.keys()
    assert r2.to_spec() == r.to_spec()


def test_from_dh_save_round_trip(tmp_path, rng):
    r = dhlab.Robot.from_dh(
        rng.normal(size=3),
        rng.normal(size=3),
        rng.normal(size=3),
        rng.normal(size=3),
        types="RPR",
        limits=[[-1, 1], [0.1, 0.9], [-2, 2]],
        base=tf.pose([1, 2, 3], rpy=[0.1, 0.2, 0.3]),
        name="random RPR",
    )
    r2 = dhlab.load_robot(r.save(tmp_path / "r.yaml"))
    Q = rng.uniform(-0.5, 0.5, (10, 3)) + [0, 0.5, 0]
    assert np.array_equal(r.fk(Q), r2.fk(Q))


def test_dh_dataframe_is_labelled_with_its_convention():
    df = dhlab.load_robot("puma560_mdh").dh
    assert df.attrs["convention"] == "modified"
    assert "alpha_{i-1} (deg)" in df.columns
    df = dhlab.load_robot("puma560").dh
    assert df.columns.name == "standard DH" and df["alpha_i (deg)"].tolist()[:3] == [90, 0, -90]


def test_load_by_unknown_name_lists_known_robots():
    with pytest.raises(FileNotFoundError, match="puma560"):
        dhlab.load_robot("no_such_robot")


# ---------------------------------------------------------------- malformed files
GOOD = """\
name: test
convention: standard
source: a test
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-90, 90]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0, 1]}
"""

MALFORMED = [
    (GOOD.replace("convention: standard", "convention: craig"), "convention 'craig' is unknown"),
    (GOOD.replace("type: revolute", "type: spherical"), "joint 1: type 'spherical' is unknown"),
    (GOOD.replace("a: 1, ", ""), r"joint 1 \(revolute\): field 'a' is missing"),
    (GOOD.replace("a: 1,", "a: one,"), r"joint 1 \(revolute\): field 'a' must be a number"),
    (GOOD.replace("a: 1,", "a: .nan,"), r"field 'a' is nan"),
    (GOOD.replace("a: 1,", "a: .inf,"), r"field 'a' is inf"),
    (GOOD.replace("limits: [0, 1]", "limits: [1, 0]"), r"joint 2 \(prismatic\): limits \[1, 0\] are reversed"),
    (GOOD.replace("limits: [0, 1]", "limits: [0, 1, 2]"), "limits must be a list of 2 numbers"),
    (GOOD.replace(", limits: [0, 1]", ""), r"joint 2 \(prismatic\): field 'limits' is missing"),
    (GOOD.replace("angle: deg", "angle: grad"), "units.angle 'grad' is unknown"),
    (GOOD.replace("length: m", "length: ft"), "units.length 'ft' is unknown"),
    (GOOD.split("joints:")[0] + "joints: []\n", "needs 1 to 6 joints, got 0"),
    (
        GOOD + "".join("  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0}\n" for _ in range(5)),
        "needs 1 to 6 joints, got 7",
    ),
    ("name: x\n  bad: [indent\n", "not valid YAML"),
    ("- just\n- a list\n", "must be a YAML mapping"),
    (GOOD.replace("name: test\n", ""), "field 'name' is missing"),
    (GOOD + "tool: {xyz: [0, 0], rpy: [0, 0, 0]}\n", r"tool.xyz must be a list of 3 numbers"),
    (GOOD + "base: {matrix: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}\n", "not a rigid transform"),
    (GOOD + "configurations: {home: [0]}\n", "configurations.home must be a list of 2 numbers"),
    (GOOD + "colour: red\n", "unknown top-level field"),
    (GOOD + "!!python/object/apply:os.system ['echo hacked']\n", "not valid YAML"),
]


@pytest.mark.parametrize("text,match", MALFORMED)
def test_malformed_robot_file_raises_robot_file_error(text, match, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(dhlab.RobotFileError, match=match) as exc:
        dhlab.load_robot(path)
    assert isinstance(exc.value, ValueError)
    assert str(path) in str(exc.value), "the message names the file"


def test_good_file_loads(tmp_path):
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    r = dhlab.load_robot(path)
    assert r.joint_types == "RP" and r.limits[0, 1] == pytest.approx(PI / 2)


def test_revolute_limits_default_to_half_turn(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(GOOD.replace(", limits: [-90, 90]", ""))
    assert np.allclose(dhlab.load_robot(path).limits[0], [-PI, PI])


def test_mm_units_are_converted(tmp_path):
    path = tmp_path / "mm.yaml"
    path.write_text(GOOD.replace("length: m", "length: mm").replace("limits: [0, 1]", "limits: [0, 1000]"))
    r = dhlab.load_robot(path)
    assert r.a[0] == pytest.approx(1e-3) and r.limits[1, 1] == pytest.approx(1.0)


# ---------------------------------------------------------------- light import
def test_import_dhlab_is_light():
    code = textwrap.dedent("""
        import sys, dhlab
        r = dhlab.load_robot("puma560"); r.fk([0] * 6); r.ik(r.fk([0.1] * 6)); r.geometry
        heavy = [m for m in ("pybullet", "meshcat", "matplotlib", "sympy", "pandas") if m in sys.modules]
        print(",".join(heavy))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "", f"import dhlab pulled in: {out.stdout.strip()}"
