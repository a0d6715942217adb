"""Bad input at every public entry point: a clear ValueError naming the value, never a
crash, a silent NaN/inf, or a wrong answer presented as right.  The loaders' bad files:
test_bad_input_files.py; the check that every public name is swept or listed, the stub
types and the experiments' command line: test_bad_input_coverage.py.

BAD below lists what was tried (one row per probe); each must raise ValueError.  GOOD
lists odd but valid inputs with the independent truth they must match.  Fixed when the
units and scales were made relative (they passed silently before): non-rigid poses in
Arm5.ik ("unreachable"), exp(1e300 e12) (NaN), up / point of |x| > 1.3e154 (inf), PanTilt.ik
of an overflowing squared distance (a wrong "tangent"), a BGR frame after grey ones.  Fixed
by the second pass: Scene sizes, colours, axes and normals; StereoRenderer sigmas;
detect_corners' NaN min_distance; IbvsController.feature_jacobian at a NaN or negative depth;
scaled, sheared or reflected poses in grasp_measure / GraspLoopCore; join of a mixed-grade
multivector, image_velocity of a non-point, motor_product with a zero motor; allclose with a
NaN tolerance; counts of 2.5 or "3"; string or complex bounds of capability_map.  Fixed for
new users of the control layer: StereoHead(baseline=0) (accepted, nothing triangulable) and
visual_jacobian of a point behind the camera (a finite Jacobian without a word)."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg
import cgakin.workspace  # noqa: F401  (cg.workspace)

nan, inf = np.nan, np.inf
K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])


_G = np.zeros((48, 64), np.uint8)


def _tracker_bgr_after_grey():
    t = cg.vision.CentroidTracker()
    t.update(np.zeros((8, 8), np.uint8))
    t.update(np.zeros((8, 8, 3), np.uint8))


def _tracker_grey_after_bgr():
    t = cg.vision.CentroidTracker()
    t.update(np.zeros((8, 8, 3), np.uint8))
    t.update(np.zeros((8, 8), np.uint8))


def _FA():
    return cg.ik.FittedArm5(cg.Arm5().chain())


_P2 = np.array([[0.1, 0.3, 0.1], [0.15, 0.25, 0.05]])

BAD = {
    # algebra
    "Multivector 31 coefficients": lambda: cg.Multivector(np.zeros(31)),
    "Multivector NaN": lambda: cg.Multivector(np.full(32, nan)),
    "up wrong shape": lambda: cg.up([1.0, 2.0]),
    "up empty": lambda: cg.up([]),
    "up string dtype": lambda: cg.up(np.array(["a", "b", "c"])),
    "up NaN": lambda: cg.up([nan, 0, 0]),
    "up inf": lambda: cg.up([inf, 0, 0]),
    "up |x|^2 overflows": lambda: cg.up([1e200, 0, 0]),
    "exp of a vector": lambda: cg.exp(cg.e1),
    "exp of a boost beyond cosh's range": lambda: cg.exp(1e4 * (cg.e1 ^ cg.em)),
    # geometry
    "point |x|^2 overflows": lambda: cg.point([1e200, 0, 0]),
    "sphere negative radius": lambda: cg.sphere([0, 0, 0], -1.0),
    "sphere NaN centre": lambda: cg.sphere([nan, 0, 0], 1.0),
    "sphere r^2 overflows": lambda: cg.sphere([0, 0, 0], 1e200),
    "line zero direction": lambda: cg.line([0, 0, 0], [0, 0, 0]),
    "plane zero normal": lambda: cg.plane([0, 0, 0], 1.0),
    "line_through equal points": lambda: cg.line_through([1, 2, 3], [1, 2, 3]),
    "decompose bad form": lambda: cg.decompose(cg.e1, "bogus"),
    "meet with a grade-5 blade": lambda: cg.meet(cg.I, cg.e1),
    "matrix_to_motor scaled matrix": lambda: cg.matrix_to_motor(2 * np.eye(4)),
    "dilator zero": lambda: cg.dilator(0.0),
    "dilator negative": lambda: cg.dilator(-1.0),
    "translator NaN": lambda: cg.translator([nan, 0, 0]),
    "rotor NaN angle": lambda: cg.rotor([0, 0, 1], nan),
    # kinematics
    "Chain.fk wrong shape": lambda: cg.Arm5().chain().fk(np.zeros(3)),
    "Chain.ik scaled pose": lambda: cg.Arm5().chain().ik(2 * np.eye(4)),
    "Chain.ik negative tolerance": lambda: cg.Arm5().chain().ik(np.eye(4), tol_position=-1.0),
    # ik
    "Arm5 negative length": lambda: cg.Arm5(d1=-1.0),
    "Arm5 NaN length": lambda: cg.Arm5(d2=nan),
    "Arm5.fk NaN": lambda: cg.Arm5().fk([nan] * 5),
    "Arm5.fk wrong shape": lambda: cg.Arm5().fk(np.zeros(4)),
    "Arm5.ik 2 eye(4) (not rigid)": lambda: cg.Arm5().ik(2 * np.eye(4)),
    "Arm5.ik sheared pose": lambda: cg.Arm5().ik(np.array([[1, 0.1, 0, 0.1], [0, 1, 0, 0.2], [0, 0, 1, 0.1], [0, 0, 0, 1.0]])),
    "Arm5.ik reflected pose (det -1)": lambda: cg.Arm5().ik(np.diag([1.0, 1, -1, 1])),
    "Arm5.ik last row not (0,0,0,1)": lambda: cg.Arm5().ik(np.vstack([np.eye(4)[:3], [0, 0, 0.5, 1]])),
    "Arm5.ik_batch non-rigid pose": lambda: cg.Arm5().ik_batch(np.stack([np.eye(4), 2 * np.eye(4)])),
    "Arm5.ik NaN position": lambda: cg.Arm5().ik(np.array([nan, 0, 0])),
    "Arm5.ik zero plane normal": lambda: cg.Arm5().ik(np.array([0.1, 0.2, 0.1]), plane=[0, 0, 0]),
    "Arm5.ik wrong shape": lambda: cg.Arm5().ik(np.zeros(5)),
    "FittedArm5.ik_batch planes (N,2)": lambda: _FA().ik_batch(_P2, plane=np.ones((2, 2))),
    "FittedArm5.ik_batch planes (N,5)": lambda: _FA().ik_batch(_P2, plane=np.ones((2, 5))),
    "FittedArm5.ik_batch planes of another N": lambda: _FA().ik_batch(_P2, plane=np.ones((3, 3))),
    "FittedArm5.ik_batch plane (3,) for (N,3) positions": lambda: _FA().ik_batch(_P2, plane=np.ones(3)),
    "FittedArm5.ik_batch NaN plane": lambda: _FA().ik_batch(_P2, plane=np.array([[1.0, 0, 0], [nan, 0, 0]])),
    "FittedArm5.ik_batch zero plane normal": lambda: _FA().ik_batch(_P2, plane=np.array([[1.0, 0, 0], [0.0, 0, 0]])),
    "FittedArm5.ik_batch complex planes": lambda: _FA().ik_batch(_P2, plane=np.ones((2, 3)) + 1j),
    "FittedArm5.ik_batch poses with planes": lambda: _FA().ik_batch(np.stack([np.eye(4)] * 2), plane=np.ones((2, 3))),
    "FittedArm5.ik_batch (N,4) positions": lambda: _FA().ik_batch(np.ones((2, 4))),
    "PanTilt.ik NaN": lambda: cg.PanTilt().ik([nan, 0, 0]),
    "PanTilt.ik squared distance overflows": lambda: cg.PanTilt().ik([1e300, 0, 1e300]),
    # vision
    "Camera negative image size": lambda: cg.vision.Camera(K, image_size=(-640, 480)),
    "Camera zero focal length": lambda: cg.vision.Camera(np.diag([0.0, 500, 1])),
    "Camera.project NaN point": lambda: cg.vision.Camera(K).project(np.array([[nan, 0, 1.0]])),
    "CentroidTracker n = 0": lambda: cg.vision.CentroidTracker(n=0),
    "CentroidTracker float frame": lambda: cg.vision.CentroidTracker().update(np.zeros((4, 4))),
    "CentroidTracker 4 channels": lambda: cg.vision.CentroidTracker().update(np.zeros((4, 4, 4), np.uint8)),
    "CentroidTracker empty frame": lambda: cg.vision.CentroidTracker().update(np.zeros((0, 4), np.uint8)),
    "CentroidTracker non-contiguous frame": lambda: cg.vision.CentroidTracker().update(
        np.zeros((8, 16), np.uint8)[:, ::2]),
    "CentroidTracker BGR after grey": _tracker_bgr_after_grey,
    "CentroidTracker grey after BGR": _tracker_grey_after_bgr,
    # the second pass: constructors, calibration, options
    "StereoRig.calibrate no images": lambda: cg.vision.StereoRig.calibrate([], []),
    "StereoRig.calibrate 1 left, 2 right": lambda: cg.vision.StereoRig.calibrate([_G], [_G, _G]),
    "StereoRig.calibrate board never found": lambda: cg.vision.StereoRig.calibrate([_G] * 3, [_G] * 3),
    "StereoRig.calibrate square NaN": lambda: cg.vision.StereoRig.calibrate([_G] * 3, [_G] * 3, square=nan),
    "StereoRig.calibrate board 0x6": lambda: cg.vision.StereoRig.calibrate([_G] * 3, [_G] * 3, board=(0, 6)),
    "StereoRig.calibrate float images": lambda: cg.vision.StereoRig.calibrate([_G * 1.0] * 3, [_G * 1.0] * 3),
    "GraspController unknown gain": lambda: cg.manipulation.GraspController(cg.Arm5(), bogus=1.0),
    "GraspController gain above 1": lambda: cg.manipulation.GraspController(cg.Arm5(), translation_gain=1.5),
    "CentroidTracker weighting unknown": lambda: cg.vision.CentroidTracker(weighting="bogus"),
    "CentroidTracker background unknown": lambda: cg.vision.CentroidTracker(background="bogus"),
    "IbvsController.feature_jacobian camera 2": lambda: cg.control.IbvsController(cg.control.StereoHead())
    .feature_jacobian(np.zeros(2), 2, [320.0, 240.0], 1.0),
    "circle_frame unknown form": lambda: cg.manipulation.circle_frame(cg.circle([0, 0, 1], [0, 0, 1], 0.1), "bogus"),
    "capability_map unknown robot": lambda: cg.workspace.capability_map("arm", [(0, 0, 0), (1, 1, 1)], 0.5),
    "capability_map bounds reversed": lambda: cg.workspace.capability_map(cg.Arm5(), [(1, 1, 1), (0, 0, 0)], 0.5),
    "capability_map larger than max_bytes": lambda: cg.workspace.capability_map(
        cg.Arm5(), [(0, 0, 0), (1, 1, 1)], 1e-3, max_bytes=1000, progress=False),
    "arm5_base_pose of a head chain": lambda: cg.ik.arm5_base_pose(cg.PanTilt().chain()),
    "pan_tilt_base_pose of an arm chain": lambda: cg.ik.pan_tilt_base_pose(cg.Arm5().chain()),
    "FittedArm5 base_pose unknown string": lambda: cg.ik.FittedArm5(cg.Arm5().chain(), base_pose="automatic"),
    "FittedPanTilt base_pose unknown string": lambda: cg.ik.FittedPanTilt(cg.PanTilt().chain(), base_pose="bogus"),
    # the control layer's former silent answers (statuses: test_control.py)
    **{f"StereoHead baseline {b}": (lambda b=b: cg.control.StereoHead(baseline=b)) for b in (0.0, -0.1)},
    "StereoHead.visual_jacobian point behind": lambda: cg.control.StereoHead().visual_jacobian([0, 0], [0, .35, -1]),
    "visual_jacobian lines, point behind": lambda: cg.control.visual_jacobian(
        cg.vision.Camera(K), lines=cg.Arm5().chain().lines(np.zeros(5)), point=[0.0, 0.0, -1.0], case="eye_to_hand"),
    "visual_jacobian chain, point behind": lambda: cg.control.visual_jacobian(
        cg.vision.Camera(K), cg.Arm5().chain(), np.zeros(5), [0.0, 0.0, -1.0], case="eye_in_hand"),
    **{f"PanTiltController turn_angle {a}": (lambda a=a: cg.control.PanTiltController(
        cg.control.StereoHead(), turn_angle=a)) for a in (0.0, 3.5, nan)},
}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_input_raises_value_error(name):
    with pytest.raises(ValueError):
        BAD[name]()


def test_exp_of_a_huge_rotation_is_well_defined():
    """exp(1e300 e12) is the rotor cos(1e300) + sin(1e300) e12 (up to the sign convention),
    finite and of unit norm (it was NaN): the angle's double value defines it."""
    R = cg.exp(1e300 * (cg.e1 ^ cg.e2)).to_array()
    assert np.isfinite(R).all()
    assert abs(R[0] - np.cos(1e300)) < 1e-12 and abs(abs(R[3]) - abs(np.sin(1e300))) < 1e-12
    assert abs(R[0] ** 2 + R[3] ** 2 - 1.0) < 1e-12


def test_odd_but_valid_inputs():
    """Non-contiguous, integer and empty inputs give the answers of their plain forms."""
    x = np.arange(9.0)[::3]  # [0, 3, 6], non-contiguous
    np.testing.assert_array_equal(cg.up(x).to_array(), cg.up(np.array([0.0, 3.0, 6.0])).to_array())
    np.testing.assert_array_equal(cg.point(np.array([1, 2, 3])).to_array(), cg.point([1.0, 2.0, 3.0]).to_array())
    arm = cg.Arm5()
    Q = np.zeros((4, 10))[:, ::2]  # (4,5) non-contiguous
    np.testing.assert_allclose(arm.fk(Q), np.stack([arm.fk(np.zeros(5))] * 4))
    assert cg.vision.Camera(K).project(np.zeros((0, 3))).shape == (0, 2)
    # a far but finite target: unreachable (true: beyond d0 + d1 + d2 + d3)
    assert arm.ik(np.array([1e300, 0, 0])).reach == "unreachable"
    # after reset() the tracker takes the other format
    t = cg.vision.CentroidTracker()
    t.update(np.zeros((8, 8), np.uint8))
    t.reset()
    t.update(np.zeros((8, 8, 3), np.uint8))


# ---------------------------------------------------------------- the systematic sweep
# Every public entry point below is called once with valid arguments (which must succeed,
# so the sweep cannot pass by rejecting everything), then once per probe: each argument
# marked with a role is replaced by every bad value of that role.  What was tried:
#   vec / dir / q / pts / pose (arrays): NaN entry, inf entry, one entry too few, one too
#     many, a 0-d scalar, an empty array, complex dtype, string dtype;
#   dir: also the zero vector;  pose (4,4): also 2 eye(4) scaling, a shear, a reflection;
#   pts (N,k) batches: also (N, k+1) columns;
#   scalar: NaN, inf;  image: float dtype, 4 channels, 0 rows.
# Each probe must raise ValueError whose message names the argument or the value, or (rows
# in STATUS) return its documented status; never crash, never return NaN silently.
ARM, PT, CAM = cg.Arm5(), cg.PanTilt(), cg.vision.Camera(K)
CHAIN = ARM.chain()
RIG = cg.vision.StereoRig(CAM, cg.vision.Camera(K, R=np.eye(3), t=np.array([-0.1, 0, 0])))
Q5 = np.array([0.1, -0.2, 0.3, 0.2, 0.1])
POSE = ARM.fk(Q5)
V3, U3 = np.array([0.1, 0.2, 0.3]), np.array([0.0, 0.6, 0.8])
UV = np.array([[320.0, 240.0], [300.0, 200.0]])


FA, FPT = cg.ik.FittedArm5(CHAIN), cg.ik.FittedPanTilt(PT.chain())
IBVS = cg.control.IbvsController(cg.control.StereoHead())
PTC = cg.control.PanTiltController(cg.control.StereoHead())
GRASP = cg.manipulation.GraspController(ARM)
Z_H = GRASP.gripper_circle_at(Q5, 0.03)[0]
Z_T = GRASP.gripper_circle_at(Q5 + 0.1, 0.03)[0]
SMALL_K = np.array([[60.0, 0, 31.5], [0, 60, 23.5], [0, 0, 1]])
SMALL_RIG = cg.vision.StereoRig(cg.vision.Camera(SMALL_K, image_size=(64, 48)),
                                cg.vision.Camera(SMALL_K, t=np.array([-0.1, 0, 0]), image_size=(64, 48)))
SCENE = cg.vision.Scene()
SCENE.add_ball([0.0, 0.0, 1.0], 0.1)
MARKERS = np.array([[0.035, 0.0, -0.05], [-0.035, 0.0, -0.05], [0.0, 0.04, -0.05]])
BOX_CORNERS = np.array([[0.0, 0, 1.0], [0.05, 0, 1.0], [0, 0.05, 1.0], [0, 0, 1.05]])
CAPMAP_BOUNDS = np.array([[0.0, 0, 0], [0.2, 0.2, 0.2]])
_mcore = cg._core.manipulation


def _loop_core():
    box = np.eye(4)
    box[:3, 3] = [0.3, 0.0, 0.1]
    return _mcore.GraspLoopCore(GRASP._core, np.eye(4), 0.03, box, MARKERS)


def _sphere_path():
    from cgakin.manipulation import sphere_path
    return sphere_path


SWEEP = {
    # name: (callable, valid args, {argument index: role})
    "up": (cg.up, [V3], {0: "vec"}),
    "point": (cg.point, [V3], {0: "vec"}),
    "sphere": (cg.sphere, [V3, 0.5], {0: "vec", 1: "scalar"}),
    "sphere_r2": (cg.sphere_r2, [V3, 0.25], {0: "vec", 1: "scalar"}),
    "plane": (cg.plane, [U3, 0.5], {0: "dir", 1: "scalar"}),
    "plane_at": (cg.plane_at, [V3, U3], {0: "vec", 1: "dir"}),
    "line": (cg.line, [V3, U3], {0: "vec", 1: "dir"}),
    "circle": (cg.circle, [V3, U3, 0.5], {0: "vec", 1: "dir", 2: "scalar"}),
    "circle_r2": (cg.circle_r2, [V3, U3, 0.25], {0: "vec", 1: "dir", 2: "scalar"}),
    "point_pair": (cg.point_pair, [V3, U3], {0: "vec", 1: "vec"}),
    "sphere_through": (cg.sphere_through, [V3, U3, np.array([1.0, 0, 0]), np.array([0, 0, -1.0])],
                       {0: "vec", 3: "vec"}),
    "plane_through": (cg.plane_through, [V3, U3, np.array([1.0, 0, 0])], {0: "vec", 2: "vec"}),
    "circle_through": (cg.circle_through, [V3, U3, np.array([1.0, 0, 0])], {1: "vec"}),
    "line_through": (cg.line_through, [V3, U3], {0: "vec", 1: "vec"}),
    "point_pair_through": (cg.point_pair_through, [V3, U3], {0: "vec"}),
    "point_distance": (cg.point_distance, [V3, U3], {0: "vec", 1: "vec"}),
    "point_plane_distance": (cg.point_plane_distance, [V3, cg.plane(U3, 0.5)], {0: "vec"}),
    "point_line_distance": (cg.point_line_distance, [V3, cg.line(U3, V3)], {0: "vec"}),
    "point_sphere_distance": (cg.point_sphere_distance, [V3, cg.sphere(U3, 0.5)], {0: "vec"}),
    "directed_distance": (cg.directed_distance, [cg.plane(U3, 0.5), V3], {1: "vec"}),
    "translator": (cg.translator, [V3], {0: "vec"}),
    "rotor": (cg.rotor, [U3, 0.3], {0: "dir", 1: "scalar"}),
    "screw": (cg.screw, [cg.line(V3, U3), 0.3, 0.1], {1: "scalar", 2: "scalar"}),
    "dilator": (cg.dilator, [2.0], {0: "scalar"}),
    "matrix_to_motor": (cg.matrix_to_motor, [POSE], {0: "pose"}),
    "motor_to_matrix": (cg.motor_to_matrix, [cg.matrix_to_motor(POSE)], {}),
    "rt_to_motor": (cg.rt_to_motor, [POSE[:3, :3], V3], {0: "rot", 1: "vec"}),
    "Multivector": (cg.Multivector, [np.arange(32.0)], {0: "vec"}),
    # kinematics
    "Chain.fk": (CHAIN.fk, [Q5], {0: "q"}),
    "Chain.fk batch": (CHAIN.fk, [np.stack([Q5, Q5])], {0: "pts"}),
    "Chain.jacobian": (CHAIN.jacobian, [Q5], {0: "q"}),
    "Chain.point_jacobian": (CHAIN.point_jacobian, [Q5, V3], {0: "q", 1: "vec"}),
    "Chain.ik": (CHAIN.ik, [POSE, Q5], {0: "pose", 1: "q"}),
    "Chain.from_dh": (cg.Chain.from_dh, [np.array([[0.3, 0.0, 0.2, 0.0], [0.4, 0.0, 0.0, 0.0]])], {0: "pts"}),
    # ik
    "Arm5.fk": (ARM.fk, [Q5], {0: "q"}),
    "Arm5.joint_points": (ARM.joint_points, [Q5], {0: "q"}),
    "Arm5.reachability": (ARM.reachability, [V3], {0: "vec"}),
    "Arm5.ik pose": (ARM.ik, [POSE], {0: "pose"}),
    "Arm5.ik position": (ARM.ik, [POSE[:3, 3]], {0: "vec"}),
    "Arm5.ik plane": (lambda p, n: ARM.ik(p, plane=n), [POSE[:3, 3], POSE[:3, 0]], {0: "vec", 1: "dir"}),
    "Arm5.ik direction": (lambda p, d: ARM.ik(p, direction=d), [POSE[:3, 3], POSE[:3, 2]], {0: "vec", 1: "dir"}),
    "Arm5.ik_batch": (ARM.ik_batch, [np.stack([POSE, POSE])], {}),
    "PanTilt.fk": (PT.fk, [np.array([0.1, 0.2])], {0: "q"}),
    "PanTilt.ik": (PT.ik, [np.array([0.3, 0.4, 1.0])], {0: "vec"}),
    "PanTilt.ik_batch": (PT.ik_batch, [np.array([[0.3, 0.4, 1.0], [0.1, 0.2, 1.0]])], {0: "pts"}),
    # vision
    "Camera": (cg.vision.Camera, [K], {0: "pose3"}),
    "Camera.project": (CAM.project, [np.array([[0.1, 0.2, 1.0]])], {0: "pts"}),
    "Camera.normalize": (CAM.normalize, [UV], {0: "pts"}),
    "Camera.undistort": (CAM.undistort, [UV], {0: "pts"}),
    "Camera.ray": (CAM.ray, [320.0, 240.0], {0: "scalar", 1: "scalar"}),
    "Camera.projection_jacobian": (CAM.projection_jacobian, [np.array([0.1, 0.2, 1.0])], {0: "vec"}),
    "StereoRig.triangulate": (RIG.triangulate, [UV, UV - [20.0, 0.0]], {0: "pts", 1: "pts"}),
    "CentroidTracker.update": (lambda f: cg.vision.CentroidTracker().update(f), [np.zeros((8, 8), np.uint8)],
                               {0: "image"}),
    # control
    "point_interaction_matrix": (cg.control.point_interaction_matrix, [0.1, 0.2, 1.0], {0: "scalar", 2: "scalar"}),
    "wedge_solve3": (cg.control.wedge_solve3, [np.eye(3), V3], {1: "vec"}),
    "wedge_pinv2_apply": (cg.control.wedge_pinv2_apply, [np.eye(3)[:, :2], V3], {1: "vec"}),
    "damped_solve": (cg.control.damped_solve, [np.eye(3), V3, 1e-3, 1e-6], {1: "vec", 2: "scalar"}),
    # manipulation
    "oriented_circle": (cg.manipulation.oriented_circle, [V3, U3, 0.05], {0: "vec", 1: "dir", 2: "scalar"}),
    "touch_point": (lambda p, q: cg.manipulation.touch_point(ARM, p, q), [POSE[:3, 3], Q5], {0: "vec", 1: "q"}),
    "grasping_circle": (cg.manipulation.grasping_circle, [np.array([[0.3, 0, 0], [0.4, 0, 0], [0.3, 0.1, 0],
                                                                    [0.3, 0, 0.1]])], {0: "pts"}),
    "gripper_circle": (cg.manipulation.gripper_circle, [V3, U3, np.array([1.0, 0, 0]), 0.05],
                       {0: "vec", 1: "vec", 3: "scalar"}),
    "weld_path": (lambda a, b, s, e, q: cg.manipulation.weld_path(ARM, a, b, 0.02, s, e, q, steps=4),
                  [np.array([[0.2, 0, 0], [0.3, 0, 0], [0.2, 0, 0.1]]), np.array([[0.2, 0, 0], [0.3, 0, 0],
                                                                                 [0.2, 0.1, 0]]),
                   np.array([0.2, 0, 0.0]), np.array([0.3, 0, 0.0]), Q5], {0: "pts", 2: "vec", 4: "q"}),
    "sphere_path": (lambda p, g, a, q: _sphere_path()(ARM, p, g, a, q),
                    [np.array([[0.3, 0.1, 0], [0.2, 0.2, 0], [0.2, 0.1, 0.1], [0.2, 0.0, 0]]), 0.02,
                     np.array([[0.0, 0.2], [0.1, 0.3]]), Q5], {0: "pts", 1: "scalar", 2: "pts", 3: "q"}),
    "triangulate_targets": (lambda a, b, T: cg.manipulation.triangulate_targets(RIG, a, b, T),
                            [UV, UV - [20.0, 0.0], np.eye(4)], {0: "pts", 1: "pts", 2: "pose"}),
    "StereoHead.fixation_point": (cg.control.StereoHead().fixation_point, [np.array([0.1, 0.2, 1.0])], {0: "q"}),
    "PanTiltController.step": (cg.control.PanTiltController(cg.control.StereoHead()).step,
                               [np.array([0.0, 0.0, 1.0]), np.array([0.1, 0.4, 1.0]), 0.01],
                               {0: "q", 1: "vec", 2: "scalar"}),
    "fibonacci_directions": (cg.workspace.fibonacci_directions, [10], {0: "count"}),
    # --- the second pass: the entry points the first sweep left out
    # algebra / geometry entities (Multivector arguments: the zero and a wrong kind)
    "allclose": (cg.allclose, [cg.up(V3), cg.up(V3), 1e-9, 1e-12], {2: "tol", 3: "tol"}),
    "down": (cg.down, [cg.up(V3)], {0: "entity"}),
    "log_motor": (cg.log_motor, [cg.rotor(U3, 0.3)], {0: "entity"}),
    "motor_to_rt": (cg.motor_to_rt, [cg.rotor(U3, 0.3)], {0: "entity"}),
    "motor_screw": (cg.motor_screw, [cg.rotor(U3, 0.3) * cg.translator(V3)], {0: "entity"}),
    "sphere_of": (cg.sphere_of, [cg.circle(V3, U3, 0.5)], {0: "entity"}),
    "support_point": (cg.support_point, [cg.line(V3, U3)], {0: "entity"}),
    "closest_points": (cg.closest_points, [cg.line(V3, U3), cg.line(U3, V3)], {0: "entity", 1: "entity"}),
    "join": (cg.join, [cg.up(V3), cg.up(U3)], {0: "entity"}),
    "meet": (cg.meet, [cg.sphere(V3, 0.5), cg.plane(U3, 0.3)], {0: "entity"}),
    "decompose": (cg.decompose, [cg.sphere(V3, 0.5)], {0: "entity"}),
    "classify": (cg.classify, [cg.sphere(V3, 0.5)], {0: "entity"}),
    "apply": (cg.apply, [cg.rotor(U3, 0.3), cg.up(V3)], {0: "entity"}),
    # kinematics: the q argument of every Chain method
    "Chain.fk_batch": (CHAIN.fk_batch, [np.stack([Q5, Q5])], {0: "pts"}),
    "Chain.jacobian_batch": (CHAIN.jacobian_batch, [np.stack([Q5, Q5])], {0: "pts"}),
    "Chain.tip_motor": (CHAIN.tip_motor, [Q5], {0: "q"}),
    "Chain.lines": (CHAIN.lines, [Q5], {0: "q"}),
    "Chain.joint_poses": (CHAIN.joint_poses, [Q5], {0: "q"}),
    "Chain.transform": (CHAIN.transform, [Q5, cg.up(V3)], {0: "q"}),
    # ik: the fitted models of a real arm
    "FittedArm5": (cg.ik.FittedArm5, [CHAIN, 0.05, 0.05], {1: "tol", 2: "tol"}),
    "FittedPanTilt": (cg.ik.FittedPanTilt, [PT.chain(), 0.05, 0.05], {1: "tol", 2: "tol"}),
    "FittedArm5.fk": (FA.fk, [Q5], {0: "q"}),
    "FittedArm5.ik pose": (FA.ik, [POSE], {0: "pose"}),
    "FittedArm5.ik direction": (lambda p, d: FA.ik(p, direction=d), [POSE[:3, 3], POSE[:3, 2]], {0: "vec", 1: "dir"}),
    "FittedArm5.ik_batch": (FA.ik_batch, [np.stack([POSE, POSE])], {0: "poses"}),
    "FittedArm5.ik_batch positions": (FA.ik_batch, [np.stack([POSE[:3, 3]] * 2)], {0: "pts"}),
    "FittedArm5.ik_batch plane": (lambda p: FA.ik_batch(p, plane=np.stack([POSE[:3, 0]] * 2)), [np.stack([POSE[:3, 3]] * 2)],
                                  {0: "pts"}),
    "FittedPanTilt.fk": (FPT.fk, [np.array([0.1, 0.2])], {0: "q"}),
    "FittedPanTilt.ik": (FPT.ik, [np.array([0.3, 0.4, 1.0])], {0: "vec"}),
    "Arm5.ik_batch poses": (ARM.ik_batch, [np.stack([POSE, POSE])], {0: "poses"}),
    # vision
    "Camera.from_projection": (cg.vision.Camera.from_projection, [CAM.P], {0: "pts"}),
    "StereoRig.from_opencv": (cg.vision.StereoRig.from_opencv, [K, np.zeros(5), K, np.zeros(5), np.eye(3),
                                                                np.array([-0.1, 0, 0])], {0: "pose3", 4: "rot", 5: "vec"}),
    "StereoRig.with_pose": (RIG.with_pose, [np.eye(3), V3], {0: "rot", 1: "vec"}),
    "CentroidTracker": (lambda t, m, lv: cg.vision.CentroidTracker(10, t, m, "mask", "mean", lv), [20.0, 2000.0, 0.0],
                        {0: "scalar", 1: "scalar", 2: "scalar"}),
    "StereoCentroidTracker": (lambda t, m: cg.vision.StereoCentroidTracker(RIG, 10, t, m), [20.0, 2000.0],
                              {0: "scalar", 1: "scalar"}),
    "StereoCentroidTracker.update": (lambda a, b: cg.vision.StereoCentroidTracker(RIG).update(a, b),
                                     [np.zeros((8, 8), np.uint8), np.zeros((8, 8), np.uint8)], {0: "image", 1: "image"}),
    "Scene.add_ball": (lambda c, r, col: cg.vision.Scene().add_ball(c, r, col), [V3 + [0, 0, 1], 0.05, np.array([60.0, 200, 60])],
                       {0: "vec", 1: "size", 2: "color"}),
    "Scene.add_box": (lambda c, h, R: cg.vision.Scene().add_box(c, h, R), [V3 + [0, 0, 1], np.array([0.1, 0.1, 0.1]),
                                                                           np.eye(3)], {0: "vec", 1: "sizes", 2: "rot"}),
    "Scene.add_disc": (lambda c, n, r: cg.vision.Scene().add_disc(c, n, r), [V3 + [0, 0, 1], U3, 0.1],
                       {0: "vec", 1: "dir", 2: "size"}),
    "Scene.add_marker": (lambda p, r: cg.vision.Scene().add_marker(p, r), [V3 + [0, 0, 1], 4.0], {0: "vec", 1: "size"}),
    "Scene.set_background": (lambda o, u, v, c, b: cg.vision.Scene().set_background(True, o, u, v, c, b),
                             [np.array([-1.5, -1.2, 3.0]), np.array([3.0, 0, 0]), np.array([0, 2.4, 0]), 50.0, 110.0],
                             {0: "vec", 1: "dir", 2: "dir", 3: "level", 4: "level"}),
    "StereoRenderer.render": (lambda b, n: cg.vision.StereoRenderer(SMALL_RIG).render(SCENE, False, b, n), [0.5, 2.0],
                              {0: "sigma", 1: "sigma"}),
    # control
    "IbvsController.step": (lambda q, a, b, da, db, z, dt: IBVS.step(q, a, b, da, db, z, dt),
                            [np.zeros(2), UV[0], UV[1], UV[1], UV[0], 1.0, 0.01],
                            {0: "q", 1: "vec", 2: "vec", 3: "vec", 4: "vec", 5: "size", 6: "size"}),
    "IbvsController.feature_jacobian": (IBVS.feature_jacobian, [np.zeros(2), 0, UV[0], 1.0], {0: "q", 2: "vec", 3: "size"}),
    # the camera on the tip (eye in hand), the point 1 m in front of it (a point behind has no image: BAD)
    "visual_jacobian": (lambda q, p: cg.control.visual_jacobian(CAM, CHAIN, q, p),
                        [Q5, (POSE @ np.array([0.1, 0.2, 1.0, 1.0]))[:3]], {0: "q", 1: "vec"}),
    "wedge_pinv2": (cg.control.wedge_pinv2, [np.eye(3)[:, :2]], {0: "pts"}),
    # manipulation
    "GraspController": (lambda g: cg.manipulation.GraspController(ARM, rotation_gain=g), [0.5], {0: "size"}),
    "GraspController.step": (GRASP.step, [Z_H, Z_T, Q5], {0: "circle", 1: "circle", 2: "q"}),
    "GraspController.run": (GRASP.run, [Z_T, Q5, 0.03, 3], {0: "circle", 1: "q", 2: "size", 3: "count"}),
    "GraspController.gripper_circle_at": (GRASP.gripper_circle_at, [Q5, 0.03], {0: "q", 1: "size"}),
    "circle_frame": (cg.manipulation.circle_frame, [Z_H], {0: "circle"}),
    "error_motor": (cg.manipulation.error_motor, [Z_H, Z_T], {0: "circle", 1: "circle"}),
    "error_motor_construction": (cg.manipulation.error_motor_construction, [Z_H, Z_T], {0: "circle", 1: "circle"}),
    "GraspLoopCore.step": (lambda a, b, q: _loop_core().step(SMALL_RIG, a, b, q),
                           [np.zeros((48, 64), np.uint8), np.zeros((48, 64), np.uint8), Q5],
                           {0: "image", 1: "image", 2: "q"}),
    "grasp_measure": (lambda a, b, T, c, m: _mcore.grasp_measure(a, b, SMALL_RIG, T, c, m, MARKERS),
                      [np.zeros((48, 64), np.uint8), np.zeros((48, 64), np.uint8), np.eye(4), BOX_CORNERS,
                       MARKERS + [0, 0, 1.0]], {0: "image", 1: "image", 2: "pose", 3: "pts", 4: "pts"}),
    "FixationLoop.iterate": (lambda a, b, q, dt: cg.control.FixationLoop(PTC).iterate(a, b, q, dt),
                             [np.zeros((48, 64), np.uint8), np.zeros((48, 64), np.uint8), np.array([0.0, 0, 1]), 0.01],
                             {0: "image", 1: "image", 2: "q", 3: "size"}),
    "image_velocity": (lambda X: cg.control.image_velocity(CAM, X, cg.e1), [cg.up(V3 + [0, 0, 1])], {0: "entity"}),
    "camera_lines": (cg.control.camera_lines, [CAM], {}),
    "motor": (lambda p, d, a: cg.motor(p, d, a), [V3, U3, 0.3], {0: "vec", 1: "dir", 2: "scalar"}),
    "motor line": (lambda L, a: cg.motor(L, a), [cg.line(V3, U3), 0.3], {0: "entity", 1: "scalar"}),
    "motor_product": (lambda a: cg.motor_product([cg.rotor(U3, 0.3), a]), [cg.translator(V3)], {0: "entity"}),
    "reflection": (cg.reflection, [cg.plane(U3, 0.3)], {0: "entity"}),
    "blade_name": (cg.blade_name, [3], {0: "index"}),
    "blade_index": (cg.blade_index, ["e12"], {0: "name"}),
    "detect_corners": (lambda im, ql, d: cg.vision.detect_corners(im, 100, ql, d), [np.zeros((48, 64), np.uint8), 0.01, 10.0],
                       {0: "image", 1: "size", 2: "tol"}),
    "find_chessboard": (cg.vision.find_chessboard, [np.zeros((48, 64), np.uint8)], {0: "image"}),
    # workspace
    "capability_map": (lambda b, v, r: cg.workspace.capability_map(ARM, b, v, 2, rolls=r, progress=False),
                       [np.array([[0.0, 0, 0], [0.2, 0.2, 0.2]]), 0.1, 1], {0: "pts", 1: "size", 2: "count"}),
    "capability_map directions": (lambda d: cg.workspace.capability_map(ARM, CAPMAP_BOUNDS, 0.1, d, progress=False),
                                  [np.array([[0.0, 0, 1], [0, 1, 0]])], {0: "pts"}),
    "estimate_bytes": (cg.workspace.estimate_bytes, [1000, 2], {0: "count", 1: "count"}),
}


def _array_probes(a, role):
    a = np.asarray(a, float)
    out = {}
    bad = a.copy()
    bad.flat[0] = nan
    out["NaN"] = bad
    bad = a.copy()
    bad.flat[-1] = inf
    out["inf"] = bad
    out["too few"] = a[..., :-1]
    out["too many"] = np.concatenate([a, a[..., :1]], axis=-1)
    out["0-d"] = np.float64(1.0)
    out["empty"] = np.zeros((0,))
    out["complex"] = a.astype(complex) + 1j
    out["string"] = a.astype(str)
    if role == "dir":
        out["zero"] = np.zeros_like(a)
    if role in ("pose", "rot"):
        out["scaled 2x"] = 2.0 * a
        sh = a.copy()
        sh[0, 1] += 0.1
        out["sheared"] = sh
        rf = a.copy()
        rf[:3, 2] *= -1.0
        out["reflected"] = rf
    if role == "pose3":
        out["zero focal"] = np.diag([0.0, 500, 1])
    return out


_ZERO_MV = cg.Multivector(np.zeros(32))


def _pose_batch_probes(a):
    a = np.asarray(a, float)
    out = {"NaN": a.copy(), "inf": a.copy(), "0-d": np.float64(1.0), "empty": np.zeros((0,)),
           "(N,4,3)": a[..., :3], "(N,4,5)": np.concatenate([a, a[..., :1]], axis=-1), "(4,4) alone": a[0],
           "complex": a.astype(complex) + 1j, "string": a.astype(str), "scaled 2x": a.copy(), "sheared": a.copy(),
           "reflected": a.copy()}
    out["NaN"][1, 0, 0] = nan
    out["inf"][1, 2, 3] = inf
    out["scaled 2x"][1] *= 2.0
    out["sheared"][1, 0, 1] += 0.1
    out["reflected"][1, :3, 2] *= -1.0
    return out


def _probes(role, value):
    if role == "scalar":
        return {"NaN": nan, "inf": inf}
    if role == "size":  # a length, depth, gain: finite and > 0
        return {"NaN": nan, "inf": inf, "negative": -1.0, "zero": 0.0}
    if role == "tol":  # a tolerance or distance: finite and >= 0
        return {"NaN": nan, "inf": inf, "negative": -1.0}
    if role == "sigma":  # an image blur or noise sigma in px: finite, >= 0 and bounded
        return {"NaN": nan, "inf": inf, "negative": -1.0, "huge (1e9 px)": 1e9}
    if role == "index":  # a pybind11 int: a float there is a TypeError (the type), not probed
        return {"negative": -1, "32": 32}
    if role == "name":
        return {"empty": "", "unknown": "e9", "descending": "e21"}
    if role == "level":  # a grey level 0..255
        return {"NaN": nan, "inf": inf, "negative": -1.0, "above 255": 256.0}
    if role == "count":
        return {"NaN": nan, "inf": inf, "non-integer 2.5": 2.5, "negative": -1, "string": "3"}
    if role == "entity":
        return {"zero": _ZERO_MV, "mixed grades": cg.up([0.3, 0.1, 0.2]) + cg.rotor([0.0, 0, 1], 0.3)}
    if role == "circle":
        return {"zero": _ZERO_MV, "a sphere": cg.sphere([0.3, 0.1, 0.2], 0.5), "a point": cg.up([0.3, 0.1, 0.2])}
    if role == "poses":
        return _pose_batch_probes(value)
    if role == "color":
        out = _array_probes(value, "vec")
        out["above 255"] = np.array([300.0, 0, 0])
        out["negative"] = np.array([-1.0, 0, 0])
        return out
    if role == "sizes":
        out = _array_probes(value, "vec")
        out["negative entry"] = value * [1, -1, 1]
        out["zero entry"] = value * [1, 0, 1]
        return out
    if role == "image":
        return {"float dtype": np.zeros((8, 8)), "4 channels": np.zeros((8, 8, 4), np.uint8),
                "0 rows": np.zeros((0, 8), np.uint8)}
    return _array_probes(value, role)


# Probes that return a documented status instead of raising: (entry, argument, probe) ->
# a check of the result.
def _is_scalar_one(X):
    assert np.array_equal(X.to_array(), np.eye(32)[0])  # Multivector(1.0) is the scalar 1


def _same_as_plane_with_offset(r):
    # a (4,) plane [n, d] is documented (Arm5.ik): the normal's direction is what is used
    truth = ARM.ik(POSE[:3, 3], plane=POSE[:3, 0])
    assert r.reach == truth.reach and len(r.solutions) == len(truth.solutions)


def _pan_tilt_step_without_depth(r):
    # q (2,) = (pan, tilt) is documented (PanTiltController.step): a finite step
    assert r.status in cg.control.STATUSES and np.isfinite(r.rates).all()


def _kind_is(kind):
    def check(r):
        got = r if isinstance(r, str) else r.kind
        assert got == kind, got
    return check


def _grey_ball(r):
    assert r is None  # a scalar colour is a documented grey level


def _one_direction_map(m):
    # directions = 1.0 is the documented count 1: one direction per voxel
    assert m.directions.shape == (1, 3)


STATUS = {
    ("Multivector", 0, "0-d"): _is_scalar_one,
    # classify / decompose are total: the zero and a non-blade have the documented kinds
    ("classify", 0, "zero"): _kind_is("zero"),
    ("classify", 0, "mixed grades"): _kind_is("unknown"),
    ("decompose", 0, "zero"): _kind_is("zero"),
    ("decompose", 0, "mixed grades"): _kind_is("unknown"),
    ("Scene.add_ball", 2, "0-d"): _grey_ball,
    ("capability_map directions", 0, "0-d"): _one_direction_map,
    ("PanTiltController.step", 0, "too few"): _pan_tilt_step_without_depth,
    ("Arm5.ik plane", 1, "too many"): _same_as_plane_with_offset,
}

CASES = [(name, i, probe) for name, (_, args, roles) in SWEEP.items() for i, role in roles.items()
         for probe in _probes(role, args[i])]


@pytest.mark.parametrize("name", list(SWEEP))
def test_sweep_valid_call_succeeds(name):
    fn, args, _ = SWEEP[name]
    fn(*args)


def _finite_everywhere(x, depth=0):
    """True unless a float, array or Multivector in x (recursing into tuples, lists,
    dicts and dataclass-like objects) holds NaN or inf."""
    if depth > 3 or x is None or isinstance(x, (str, bytes, bool)):
        return True
    if isinstance(x, cg.Multivector):
        return bool(np.isfinite(x.to_array()).all())
    if isinstance(x, (float, int, np.number)):
        return bool(np.isfinite(x))
    if isinstance(x, np.ndarray):
        return x.dtype.kind not in "fc" or bool(np.isfinite(x).all())
    if isinstance(x, (list, tuple)):
        return all(_finite_everywhere(v, depth + 1) for v in x)
    if isinstance(x, dict):
        return all(_finite_everywhere(v, depth + 1) for v in x.values())
    if hasattr(x, "__dict__"):
        return all(_finite_everywhere(v, depth + 1) for v in vars(x).values())
    return True


@pytest.mark.parametrize("name,arg,probe", CASES, ids=[f"{n}[{i}]-{p}" for n, i, p in CASES])
def test_sweep_bad_input(name, arg, probe):
    fn, args, roles = SWEEP[name]
    args = list(args)
    args[arg] = _probes(roles[arg], args[arg])[probe]
    if (name, arg, probe) in STATUS:
        STATUS[(name, arg, probe)](fn(*args))
        return
    with pytest.raises(ValueError) as err:
        result = fn(*args)
        assert _finite_everywhere(result), f"silent NaN/inf from {name} with {probe}: {result!r}"
        print("returned", result)
    assert len(str(err.value)) >= 15, f"message too short to name the value: {err.value!r}"


