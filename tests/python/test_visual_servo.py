"""cgakin.control.VisualServo against independent truths: Pinocchio's frame Jacobians of
example-robot-data's UR5 (the camera's twist per joint rate), the closed-form SE(3)
exponential, finite differences of the projected features, and closed loops that reach the
pose the desired view was taken from.  ViSP itself is the oracle of tests/visp/."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

from cgakin.control import VisualServo, VisualServoOptions, motor_twist, point_feature_rates, twist_pose
from cgakin.kinematics import Chain
from test_kinematics import _erd_path

UR5 = "ur_description/urdf/ur5_robot.urdf"


def _rot(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _pose(r, t):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = _rot(*r), t
    return T


def _project(C, X):
    """Normalized image points and depths of world points X (n, 3) seen by the world -> camera pose C."""
    Xc = X @ C[:3, :3].T + C[:3, 3]
    return Xc[:, :2] / Xc[:, 2:], Xc[:, 2]


def _ur5(scale=1.0):
    """cgakin's chain and Pinocchio's model of the UR5 URDF, its lengths times scale (1000: mm)."""
    import re

    import pinocchio as pin

    text = open(_erd_path(UR5)).read()
    if scale != 1.0:
        text = re.sub(r'xyz="([^"]+)"', lambda m: 'xyz="%s"' % " ".join(repr(scale * float(v)) for v in m.group(1).split()),
                      text)
    return Chain.from_urdf_string(text, tip="tool0"), pin.buildModelFromXML(text)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_twist_jacobian_is_pinocchios_local_jacobian_of_the_camera_frame(scale):
    """W (the camera twist per joint rate, in the camera frame) equals Pinocchio's LOCAL Jacobian of a
    frame added at the camera, for 20 random q, in m and mm (the chain scaled by its lengths)."""
    import pinocchio as pin

    chain, model = _ur5(scale)
    cam_in_tip = _pose((0.1, -0.2, 0.3), scale * np.array([0.02, -0.01, 0.06]))   # x_cam = R x_tip + t
    tool0 = model.frames[model.getFrameId("tool0")]
    tip_cam = pin.SE3(np.linalg.inv(cam_in_tip))                                  # the camera in tip coordinates
    fid = model.addFrame(pin.Frame("camera", tool0.parentJoint, tool0.placement * tip_cam, pin.FrameType.OP_FRAME))
    data = model.createData()
    servo = VisualServo.eye_in_hand(chain, cam_in_tip)
    P = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (20, 6)):
        pin.framesForwardKinematics(model, data, q)
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
        r = servo.ibvs(q, P, np.ones(4), P, np.ones(4), dt=0.01)
        W = np.linalg.lstsq(r.interaction, r.jacobian, rcond=None)[0]  # J = L W, L of full column rank
        np.testing.assert_allclose(W, J, atol=1e-9 * scale, rtol=1e-9)
        # the camera pose is Pinocchio's frame placement, inverted
        np.testing.assert_allclose(servo.camera_pose(q), np.linalg.inv(data.oMf[fid].homogeneous), atol=1e-9 * scale)


def test_twist_pose_is_the_closed_form_exponential_and_motor_twist_its_inverse():
    rng = np.random.default_rng(11)
    for xi in rng.normal(size=(40, 6)):
        v, w = xi[:3], xi[3:]
        th = np.linalg.norm(w)
        K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        R = np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th**2 * K @ K
        V = np.eye(3) + (1 - np.cos(th)) / th**2 * K + (th - np.sin(th)) / th**3 * K @ K
        T = twist_pose(xi)
        np.testing.assert_allclose(T[:3, :3], R, atol=1e-12)
        np.testing.assert_allclose(T[:3, 3], V @ v, atol=1e-12)
        if th < np.pi:
            np.testing.assert_allclose(motor_twist(T), xi, atol=1e-10)


@pytest.mark.parametrize("interaction", ["current", "desired", "mean"])
def test_eye_in_hand_ur5_reaches_the_view_of_the_desired_pose(interaction):
    """IBVS of four points from three starts: the features to 1e-9 and the camera to the pose the
    desired view was taken from (1e-7 m) in 600 steps of 0.05 s at gain 1."""
    chain, _ = _ur5()
    cam_in_tip = _pose((0, 0, 0), [0, 0, 0.05])
    servo = VisualServo.eye_in_hand(chain, cam_in_tip, VisualServoOptions(gain=1.0, interaction=interaction))
    qd = np.array([0.2, -1.3, 1.6, -1.9, -1.5, 0.3])
    Cd = servo.camera_pose(qd)
    X = np.linalg.inv(Cd)[:3] @ np.array([[-0.05, -0.05, 0.4, 1], [0.05, -0.05, 0.4, 1], [0.05, 0.05, 0.42, 1],
                                          [-0.05, 0.05, 0.38, 1]]).T
    X = X.T
    sd, Zd = _project(Cd, X)
    for dq in ([0.1, 0.1, -0.1, 0.1, 0.1, 0.2], [-0.15, 0.05, 0.1, -0.1, 0.15, -0.3], [0.05, -0.1, 0.1, 0.2, -0.1, 0.5]):
        q = qd + np.array(dq)
        for _ in range(600):
            s, Z = _project(servo.camera_pose(q), X)
            r = servo.ibvs(q, s, Z, sd, Zd, dt=0.05)
            q = q + 0.05 * r.rates
        assert r.error_norm < 1e-9, (interaction, dq, r.error_norm)
        np.testing.assert_allclose(np.linalg.inv(servo.camera_pose(q))[:3, 3], np.linalg.inv(Cd)[:3, 3], atol=1e-7)


def test_eye_to_hand_points_on_the_tool_are_brought_to_their_desired_pixels():
    chain, _ = _ur5()
    cam = np.linalg.inv(_pose((np.pi, 0, 0), [0.3, 0.2, 1.4]))  # above the arm, looking down
    servo = VisualServo.eye_to_hand(chain, cam, VisualServoOptions(gain=1.0))
    C = servo.camera_pose(np.zeros(6))
    Xtip = np.array([[-0.04, -0.04, 0.0], [0.04, -0.04, 0.0], [0.04, 0.04, 0.0], [-0.04, 0.04, 0.01]])
    fk = chain.fk

    def world(q):
        T = fk(q)
        return Xtip @ T[:3, :3].T + T[:3, 3]

    qd = np.array([0.3, -1.2, 1.3, -1.7, -1.6, 0.2])
    sd, Zd = _project(C, world(qd))
    assert np.all(Zd > 0)
    q = qd + np.array([0.08, -0.06, 0.05, 0.1, -0.05, 0.1])
    for _ in range(600):
        s, Z = _project(C, world(q))
        r = servo.ibvs(q, s, Z, sd, Zd, dt=0.05)
        q = q + 0.05 * r.rates
    assert r.error_norm < 1e-9
    np.testing.assert_allclose(fk(q), fk(qd), atol=1e-7)


def test_pickle_round_trip_gives_the_same_step():
    chain, _ = _ur5()
    servo = VisualServo.eye_in_hand(chain, _pose((0.1, 0, 0), [0, 0, 0.05]),
                                    VisualServoOptions(gain=0.7, interaction="mean", max_rate=np.full(6, 0.5)))
    again = pickle.loads(pickle.dumps(servo))
    q = np.array([0.2, -1.3, 1.6, -1.9, -1.5, 0.3])
    P = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
    a = servo.ibvs(q, P * 1.2, np.ones(4), P, np.ones(4), dt=0.05)
    b = again.ibvs(q, P * 1.2, np.ones(4), P, np.ones(4), dt=0.05)
    np.testing.assert_array_equal(a.rates, b.rates)
    assert again.options.to_dict() == servo.options.to_dict() and again.mount == "eye_in_hand"


def test_point_feature_rates_are_the_motion_of_the_projections_of_moving_points():
    """Central differences of the projections of points moving with u (camera frame), at two scales."""
    rng = np.random.default_rng(2)
    for scale in (1.0, 1000.0):
        X = scale * np.column_stack([rng.uniform(-0.2, 0.2, (5, 2)), rng.uniform(0.5, 1.5, 5)])
        U = scale * rng.normal(size=(5, 3))
        h = 1e-6
        fd = ((X + h * U)[:, :2] / (X + h * U)[:, 2:] - (X - h * U)[:, :2] / (X - h * U)[:, 2:]) / (2 * h)
        rates = point_feature_rates(X[:, :2] / X[:, 2:], X[:, 2], U)
        np.testing.assert_allclose(rates, fd.ravel(), rtol=1e-7, atol=1e-9)


def test_feed_forward_of_a_target_at_constant_velocity_leaves_no_lag():
    """A free camera following four points that translate at 0.1 m/s: with the feed-forward of their
    (known) velocity the error goes to 0 (< 1e-9); without it the proportional law lags (e ~ |L^+ sdot| / gain)."""
    X0 = np.array([[-0.1, -0.1, 1.0], [0.1, -0.1, 1.0], [0.1, 0.1, 1.0], [-0.1, 0.1, 1.0]])
    u = np.array([0.1, -0.05, 0.02])              # world velocity of the target (world = first camera frame)
    sd, Zd = X0[:, :2] / X0[:, 2:], X0[:, 2]
    servo = VisualServo.free_camera(VisualServoOptions(gain=2.0))
    ends = {}
    for ff in (False, True):
        C, dt = np.eye(4), 0.01
        for k in range(800):
            X = X0 + k * dt * u
            Xc = X @ C[:3, :3].T + C[:3, 3]
            s, Z = Xc[:, :2] / Xc[:, 2:], Xc[:, 2]
            rate = point_feature_rates(s, Z, np.tile(C[:3, :3] @ u, (4, 1))) if ff else None
            r = servo.ibvs(None, s, Z, sd, Zd, dt=dt, error_rate=rate)
            C = twist_pose(-dt * r.rates) @ C
        ends[ff] = r.error_norm
    assert ends[True] < 1e-6 * ends[False] and ends[False] > 1e-3, ends
