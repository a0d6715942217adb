"""The head's stereo cameras in MuJoCo against cgakin's camera model.

Truths: images RENDERED by MuJoCo (its OpenGL pipeline through EGL) against
cgakin's pinhole projection (Camera.project, equal to cv::projectPoints) of the
camera posed by cgakin's own PanTilt.fk and baseline; cgakin's stereo calibration
(OpenCV's) of chessboards rendered by MuJoCo against the intrinsics and baseline
the model was built from.  MuJoCo is required: this file fails without it.
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin import PanTilt  # noqa: E402
from cgakin.vision import Camera, StereoRig  # noqa: E402
from cgakin.sim_mujoco import CV_FROM_MJ, SceneConfig, camera_from_data, compile_scene, intrinsics_from_model  # noqa: E402
from cgakin.sim_mujoco.cameras import mjcf_camera_attributes  # noqa: E402
from cgakin.sim_mujoco.frames import pose, quat_from_matrix, yaw_pose  # noqa: E402

# fx != fy and a principal point well off the image centre, so that a swapped axis,
# a flipped sign or a half-pixel shift shows
K_ODD = np.array([[262.0, 0.0, 150.3], [0.0, 255.5, 131.8], [0.0, 0.0, 1.0]])


def _cameras_from_fk(head, world_from_head, q, K, baseline, size):
    """The two cameras posed by cgakin alone: PanTilt.fk and -/+ baseline/2 along its x."""
    T = world_from_head @ head.fk(q)
    cams = []
    for s in (-1.0, 1.0):
        c = T[:3, 3] + s * baseline / 2 * T[:3, 0]
        R = T[:3, :3].T
        cams.append(Camera(K, R=R, t=-R @ c, image_size=size))
    return cams


def test_cv_from_mj_maps_mujoco_view_axes_to_opencv():
    # MuJoCo looks down -z with y up; OpenCV looks down +z with y down, x right in both
    np.testing.assert_array_equal(CV_FROM_MJ @ [0, 0, -1], [0, 0, 1])
    np.testing.assert_array_equal(CV_FROM_MJ @ [0, 1, 0], [0, -1, 0])
    np.testing.assert_array_equal(CV_FROM_MJ @ [1, 0, 0], [1, 0, 0])
    np.testing.assert_array_equal(CV_FROM_MJ @ CV_FROM_MJ, np.eye(3))


def test_renderable_cameras_only():
    K = K_ODD.copy()
    with pytest.raises(ValueError, match="distortion"):
        mjcf_camera_attributes(Camera(K, dist=np.array([0.1, 0, 0, 0, 0]), image_size=(320, 240)))
    K[0, 1] = 0.5
    with pytest.raises(ValueError, match="skew"):
        mjcf_camera_attributes(Camera(K, image_size=(320, 240)))


def test_intrinsics_read_back_from_the_compiled_model():
    cam = Camera(K_ODD, image_size=(320, 240))
    model, info = compile_scene(SceneConfig(camera=cam, arm=None, walls=False))
    for name in info.cameras:
        K = intrinsics_from_model(model, model.camera(name).id)
        np.testing.assert_allclose(K, K_ODD, atol=1e-4)  # MuJoCo keeps intrinsics as float32


def _coverage(img, bg):
    """Fraction of each pixel covered by a uniformly white object over the background bg."""
    img, bg = img.astype(float).mean(axis=2), bg.astype(float).mean(axis=2)
    return np.clip((img - bg) / np.maximum(255.0 - bg, 1.0), 0.0, 1.0)


def _ellipse_centre(K, X, r):
    """Pixel of the centre of a sphere's image (centre X in camera coordinates, radius r).

    The outline is the conic (x.X)^2 = (|X|^2 - r^2)|x|^2 in normalized coordinates;
    its centre (the centroid of the filled ellipse) is not the projection of X.
    """
    A = np.outer(X, X) - (X @ X - r * r) * np.eye(3)
    x0 = np.linalg.solve(A[:2, :2], -A[:2, 2])
    return K[:2, :2] @ x0 + K[:2, 2]


@pytest.mark.parametrize("scale,antialias", [(1.0, 0), (1.0, 4), (1000.0, 0)])
def test_sphere_centroid_matches_projection(scale, antialias):
    size = (320, 240)
    head = PanTilt(h=0.30 * scale, d2=0.05 * scale)
    world_from_head = yaw_pose(0.3, (0.05 * scale, 0.02 * scale, -0.1 * scale))
    cfg = SceneConfig(head=head, camera=Camera(K_ODD, image_size=size), baseline=0.1 * scale,
                      world_from_head=world_from_head, arm=None, walls=True, ball_radius=0.012 * scale,
                      ball_start=(0.0, 0.35 * scale, 1.0 * scale), scale=scale, antialias=antialias)
    model, info = compile_scene(cfg)
    model.mat_emission[model.material("target").id] = 1.0  # uniformly white: coverage = (I - bg)/(255 - bg)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, size[1], size[0])
    ball = model.body("target").mocapid[0]
    rng = np.random.default_rng(5)
    r = cfg.ball_radius
    errors, bias = [], []
    for trial in range(40):
        q = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.6)])
        for name, v in zip(info.head.joints, q):
            data.qpos[model.joint(name).qposadr[0]] = v
        left, right = _cameras_from_fk(head, world_from_head, q, K_ODD, cfg.baseline, size)
        # a random point seen by both cameras (a random pixel of the left one at a random
        # depth), clear of the floor y = 0 and of the wall z = 2.2 m
        for _ in range(1000):
            u, v, z = rng.uniform(25, size[0] - 25), rng.uniform(25, size[1] - 25), rng.uniform(0.45, 1.6) * scale
            o, d = left.ray(u, v)
            X = o + d / (left.R @ d)[2] * z
            uv_r = right.project(X[None])[0]
            if np.all((uv_r > 25) & (uv_r < np.array(size) - 25)) and X[1] > 2 * r and X[2] < 2.1 * scale:
                break
        else:
            raise AssertionError("no ball position in view")
        images = {}
        for where in ("ball", "away"):
            data.mocap_pos[ball] = X if where == "ball" else [0.0, -10.0 * scale, 0.0]
            mujoco.mj_forward(model, data)
            images[where] = []
            for name in info.cameras:
                renderer.update_scene(data, name)
                images[where].append(renderer.render().copy())
        for cam, img, bg in zip((left, right), images["ball"], images["away"]):
            w = _coverage(img, bg)
            vv, uu = np.mgrid[0:size[1], 0:size[0]]
            c = np.array([(w * uu).sum(), (w * vv).sum()]) / w.sum()
            p = cam.project(X[None])[0]
            errors.append(np.hypot(*(c - p)))
            bias.append(np.hypot(*(c - _ellipse_centre(K_ODD, cam.R @ X + cam.t, r))))
    errors, bias = np.array(errors), np.array(bias)
    print(f"\nscale {scale}, MSAA {antialias}: {len(errors)} centroids: |centroid - Camera.project| worst {errors.max():.3f} px, "
          f"mean {errors.mean():.3f} px; |centroid - exact ellipse centre| worst {bias.max():.3f} px, "
          f"mean {bias.mean():.3f} px")
    assert errors.max() < 0.5
    assert errors.mean() < (0.08 if antialias else 0.15)


def test_rig_from_mujoco_cameras_equals_fk_rig():
    head = PanTilt()
    T = yaw_pose(-0.7, (0.2, 0.1, 0.3))
    cfg = SceneConfig(head=head, camera=Camera(K_ODD, image_size=(320, 240)), world_from_head=T, arm=None)
    model, info = compile_scene(cfg)
    data = mujoco.MjData(model)
    q = np.array([0.4, -0.3])
    for name, v in zip(info.head.joints, q):
        data.qpos[model.joint(name).qposadr[0]] = v
    mujoco.mj_forward(model, data)
    fk_cams = _cameras_from_fk(head, T, q, K_ODD, cfg.baseline, (320, 240))
    for name, ref in zip(info.cameras, fk_cams):
        cam = camera_from_data(model, data, model.camera(name).id, K=K_ODD)
        np.testing.assert_allclose(cam.R, ref.R, atol=1e-14)
        np.testing.assert_allclose(cam.t, ref.t, atol=1e-14)


def _board_poses(rng, n, scale=1.0):
    """Board poses in the head's camera frame (z forward): centre 0.45-0.65 m ahead, turned <= 35 deg."""
    poses = []
    for _ in range(n):
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        ang = rng.uniform(0.15, 0.6)
        Kx = np.array([[0, -ax[2], ax[1]], [ax[2], 0, -ax[0]], [-ax[1], ax[0], 0]])
        R_tilt = np.eye(3) + np.sin(ang) * Kx + (1 - np.cos(ang)) * Kx @ Kx
        R_face = np.diag([1.0, -1.0, -1.0])  # board normal +z faces the camera
        p = np.array([rng.uniform(-0.06, 0.06), rng.uniform(-0.05, 0.05), rng.uniform(0.45, 0.65)]) * scale
        poses.append(pose(R_tilt @ R_face, p))
    return poses


def test_stereo_calibration_on_rendered_chessboards_recovers_the_model():
    K = np.array([[505.0, 0.0, 322.3], [0.0, 498.0, 236.9], [0.0, 0.0, 1.0]])
    cam = Camera(K, image_size=(640, 480))
    head = PanTilt()
    baseline = 0.10
    cfg = SceneConfig(head=head, camera=cam, baseline=baseline, arm=None, walls=False,
                      chessboard=((9, 6), 0.025))
    model, info = compile_scene(cfg)
    data = mujoco.MjData(model)
    q = np.array([0.1, 0.2])
    for name, v in zip(info.head.joints, q):
        data.qpos[model.joint(name).qposadr[0]] = v
    T_cam = cfg.world_from_head @ head.fk(q)
    renderer = mujoco.Renderer(model, 480, 640)
    board = model.body("board").mocapid[0]
    lefts, rights = [], []
    for P in _board_poses(np.random.default_rng(11), 14):
        W = T_cam @ P
        data.mocap_pos[board] = W[:3, 3]
        data.mocap_quat[board] = quat_from_matrix(W[:3, :3])
        mujoco.mj_forward(model, data)
        for name, out in zip(info.cameras, (lefts, rights)):
            renderer.update_scene(data, name)
            rgb = renderer.render()
            out.append(np.round(rgb.astype(float).mean(axis=2)).astype(np.uint8))
    calib = StereoRig.calibrate(lefts, rights, board=(9, 6), square=0.025)
    assert len(calib.used) >= 10, f"only {len(calib.used)} views used"
    rig = calib.rig
    dK = [np.abs(c.K - K).max() for c in (rig.left, rig.right)]
    print(f"\n{len(calib.used)} pairs, stereo RMS {calib.rms:.3f} px; |K - K_model| left {dK[0]:.3f} px, "
          f"right {dK[1]:.3f} px; baseline {rig.baseline * 1000:.3f} mm (model {baseline * 1000:.1f}); "
          f"|R - I| {np.abs(rig.R - np.eye(3)).max():.1e}; dist {np.abs(rig.left.dist).max():.1e}")
    assert calib.rms < 0.2
    for c in (rig.left, rig.right):
        np.testing.assert_allclose(c.K, K, atol=1.5)  # px
    assert abs(rig.baseline - baseline) < 0.0005  # 0.5 mm of 100 mm
    np.testing.assert_allclose(rig.R, np.eye(3), atol=2e-3)
    np.testing.assert_allclose(rig.T / np.linalg.norm(rig.T), [-1.0, 0.0, 0.0], atol=5e-3)
