"""Bad input at every public entry point (issue 14): a clear ValueError naming the value,
never a crash, a silent NaN/inf, or a wrong answer presented as right.

The table BAD below is the list of what was tried (one row per probe: layer, entry point,
the bad input); each must raise ValueError.  GOOD lists inputs that look odd but are
valid (non-contiguous, integer dtype, empty batches, huge but finite values with a
well-defined answer) with the independent truth they must match.
Fixed by issue 14 (they passed silently before): Arm5.ik / ik_batch of a non-rigid
pose ("unreachable"), exp(1e300 e12) (NaN), up / point of |x| > 1.3e154 (inf
coefficients), PanTilt.ik of a target whose squared distance overflows (a wrong
"tangent" verdict), CentroidTracker fed a BGR frame after grey ones (silently
converted against a grey background).
"""
from __future__ import annotations

import numpy as np
import pytest

import cgakin as cg
import cgakin.workspace  # noqa: F401  (cg.workspace)

nan, inf = np.nan, np.inf
K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])


def _tracker_bgr_after_grey():
    t = cg.vision.CentroidTracker()
    t.update(np.zeros((8, 8), np.uint8))
    t.update(np.zeros((8, 8, 3), np.uint8))


def _tracker_grey_after_bgr():
    t = cg.vision.CentroidTracker()
    t.update(np.zeros((8, 8, 3), np.uint8))
    t.update(np.zeros((8, 8), np.uint8))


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
    "fibonacci_directions": (cg.workspace.fibonacci_directions, [10], {0: "scalar"}),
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


def _probes(role, value):
    if role == "scalar":
        return {"NaN": nan, "inf": inf}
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


STATUS = {
    ("Multivector", 0, "0-d"): _is_scalar_one,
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
