"""cgakin.vision through its own bindings: rendered scenes (ground truth), the
real OpenCV sample pairs (25 mm squares), the conformal camera planes, bad input."""
import os
from pathlib import Path

import numpy as np
import pytest

import cgakin
from cgakin import vision as cv

SAMPLES = Path(__file__).resolve().parents[2] / "data" / "opencv-samples"


def require_samples():
    if (SAMPLES / "left01.jpg").exists():
        return
    if os.environ.get("CGAKIN_ALLOW_MISSING_DATA") == "1":
        pytest.skip(f"OpenCV sample data missing in {SAMPLES} (run data/fetch_opencv_samples.sh)")
    pytest.fail(f"OpenCV sample data missing in {SAMPLES}: run data/fetch_opencv_samples.sh "
                "(or set CGAKIN_ALLOW_MISSING_DATA=1 to skip)")


def rodrigues(w):
    w = np.asarray(w, float)
    th = np.linalg.norm(w)
    k = w / th
    Kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * Kx + (1 - np.cos(th)) * Kx @ Kx


def sample_rig(distortion=True):
    K1 = np.array([[535.9, 0, 342.3], [0, 535.9, 235.6], [0, 0, 1]])
    K2 = np.array([[534.2, 0, 334.1], [0, 534.2, 241.0], [0, 0, 1]])
    D1 = [-0.266, -0.0386, 0.00178, -0.00028, 0.238] if distortion else None
    D2 = [-0.275, 0.0127, -0.00047, 0.00018, 0.021] if distortion else None
    return cv.StereoRig.from_opencv(K1, D1, K2, D2, rodrigues([0.005, -0.012, 0.003]), [-0.0836, 0.0004, 0.0012])


def test_planes_project_like_the_pinhole_model(rng):
    # Independent truth: the pinhole formula K (R x + t) written out in numpy.
    R = rodrigues([0.3, -0.2, 0.5])
    t = np.array([0.1, -0.2, 1.5])
    K = np.array([[600.0, 0, 320], [0, 610, 240], [0, 0, 1]])
    cam = cv.Camera(K, None, R, t)
    pts = rng.uniform(-0.5, 0.5, (20, 3))
    xc = pts @ R.T + t
    truth = (xc @ K.T)[:, :2] / xc[:, 2:3]
    np.testing.assert_allclose(cam.project(pts), truth, rtol=1e-12)
    planes = cam.planes()
    for p, s in zip(pts, truth):
        X = cgakin.up(p)
        m = [(pi | X).scalar() for pi in planes]  # eq (103)
        np.testing.assert_allclose([m[0] / m[2], m[1] / m[2]], s, rtol=1e-10)  # eq (104)
        np.testing.assert_allclose(cam.project_conformal(X), s, rtol=1e-10)


def test_ray_line_contains_the_point(rng):
    rig = sample_rig()
    x = np.array([0.1, -0.05, 1.2])
    uv = rig.left.project(x)
    L = rig.left.ray_line(*uv)
    X = cgakin.up(x)
    assert np.max(np.abs((X ^ L).to_array())) < 1e-8 * np.max(np.abs(L.to_array())) * 3


def test_triangulate_rendered_markers_against_truth():
    rig = sample_rig()
    scene = cv.Scene()
    scene.set_background(enabled=False, base=20)
    rng = np.random.default_rng(3)
    for _ in range(20):
        z = rng.uniform(0.6, 2.0)
        scene.add_marker([rng.uniform(-0.3, 0.3) * z, rng.uniform(-0.25, 0.25) * z, z], 3.0, 250)
    left, right, truth = cv.StereoRenderer(rig).render(scene, blur_sigma=0.8, noise_sigma=2.0, seed=4)
    assert left.dtype == np.uint8 and left.shape == (480, 640)
    # Ground-truth pixels plus detection-sized noise; the midpoint must land near the truth.
    vis = truth["visible_left"] & truth["visible_right"]
    res = rig.triangulate(truth["uv_left"][vis], truth["uv_right"][vis])
    np.testing.assert_allclose(res.points, truth["points"][vis], atol=1e-8)
    assert np.all(res.status == cv.OK) and np.all(res.gap < 1e-9)
    noisy = rig.triangulate(truth["uv_left"][vis] + rng.normal(0, 0.2, (vis.sum(), 2)), truth["uv_right"][vis])
    rel = np.linalg.norm(noisy.points - truth["points"][vis], axis=1) / np.linalg.norm(truth["points"][vis], axis=1)
    assert rel.max() < 0.02 and np.all(noisy.gap > 0)


def test_triangulate_parallel_and_shapes():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    rig = cv.StereoRig.from_opencv(K, None, K, None, np.eye(3), [-0.1, 0, 0])
    res = rig.triangulate([400.0, 200.0], [400.0, 200.0])
    assert res.points.shape == (3,) and int(res.status) == cv.PARALLEL and np.isnan(res.points).all()
    d = np.array([0.16, -0.08, 1.0])
    assert float(res.gap) == pytest.approx(np.linalg.norm(np.cross([0.1, 0, 0], d)) / np.linalg.norm(d))
    with pytest.raises(ValueError, match=r"\(N,2\)"):
        rig.triangulate(np.zeros((4, 3)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="same shape"):
        rig.triangulate(np.zeros((4, 2)), np.zeros((5, 2)))
    with pytest.raises(ValueError, match="NaN"):
        rig.triangulate([np.nan, 1.0], [1.0, 1.0])


def test_tracker_follows_a_rendered_marker():
    rig = sample_rig()
    renderer = cv.StereoRenderer(rig)
    tracker = cv.CentroidTracker(n=10, threshold=25, min_mass=500)
    stereo = cv.StereoCentroidTracker(rig, n=10, threshold=25, min_mass=500)
    scene = cv.Scene()
    for k in range(-11, 25):
        scene.clear_markers()
        p = np.array([0.25 * np.cos(0.35 * k), 0.15 * np.sin(0.35 * k), 1.5])
        if k >= 0:
            scene.add_marker(p, 7.0, 255)
        left, right, truth = renderer.render(scene, noise_sigma=2.0, blur_sigma=0.7, seed=50 + 2 * k)
        c = tracker.update(left)
        s = stereo.update(left, right)
        if k < 0:
            assert not c, f"static scene, frame {k}: {c}"
            continue
        assert c and np.hypot(c.u - truth["uv_left"][0, 0], c.v - truth["uv_left"][0, 1]) < 1.0
        assert s.found and np.linalg.norm(s.point - p) < 0.02 * np.linalg.norm(p)
    tracker.reset()
    assert tracker.frames_in_background == 0 and not tracker.update(left)


def test_tracker_bad_input():
    t = cv.CentroidTracker()
    with pytest.raises(ValueError, match="uint8"):
        t.update(np.zeros((48, 64), np.float32))
    with pytest.raises(ValueError, match=r"\(H,W\) or \(H,W,3\)"):
        t.update(np.zeros((48, 64, 4), np.uint8))
    with pytest.raises(ValueError, match="C-contiguous"):
        t.update(np.zeros((48, 64), np.uint8)[:, ::2])
    t.update(np.zeros((48, 64), np.uint8))
    with pytest.raises(ValueError, match="reset"):
        t.update(np.zeros((40, 64), np.uint8))
    with pytest.raises(ValueError):
        cv.CentroidTracker(n=0)
    # Grey and BGR of the same scene agree (BGR converted with OpenCV's weights).
    a, b = cv.CentroidTracker(4, 20, 10), cv.CentroidTracker(4, 20, 10)
    bg = np.full((30, 40, 3), 10, np.uint8)
    for _ in range(4):
        a.update(bg), b.update(bg[:, :, 0].copy())
    f = bg.copy()
    f[7:10, 20:25] = 110
    ca, cb = a.update(f), b.update(np.ascontiguousarray(f[:, :, 0]))
    assert ca and (ca.u, ca.v, ca.mass) == (22.0, 8.0, 1500.0) == (cb.u, cb.v, cb.mass)


def test_calibration_files_and_missing_keys(tmp_path):
    rig = sample_rig()
    for ext in ("yml", "xml"):
        p = str(tmp_path / f"rig.{ext}")
        rig.save(p)
        back = cv.StereoRig.load(p)
        np.testing.assert_array_equal(back.left.K, rig.left.K)
        np.testing.assert_array_equal(back.right.dist, rig.right.dist)
        np.testing.assert_allclose(back.T, rig.T, atol=1e-16)
        assert back.baseline == pytest.approx(rig.baseline)
    bad = tmp_path / "partial.yml"
    bad.write_text("%YAML:1.0\n---\nM1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [1,0,0,0,1,0,0,0,1]\n")
    with pytest.raises(ValueError, match="'M2'"):
        cv.StereoRig.load(str(bad))
    ros = Path(__file__).resolve().parents[1] / "data" / "vision" / "ros_camera_info.yaml"
    cam = cv.load_camera(str(ros))
    assert cam.K[0, 0] == 535.91573396163199 and cam.image_size == (640, 480)
    cv.save_camera(cam, str(tmp_path / "ci.yaml"), ros=True)
    np.testing.assert_array_equal(cv.load_camera(str(tmp_path / "ci.yaml")).dist, cam.dist)


def test_ros_stereo_pair_round_trip(tmp_path):
    rig = sample_rig()
    left, right = str(tmp_path / "left.yaml"), str(tmp_path / "right.yaml")
    rig.save_ros(left, right)
    text = (tmp_path / "right.yaml").read_text()
    assert text.startswith("image_width: 640") and "rectification_matrix:" in text and "camera_name: right" in text
    back = cv.StereoRig.load_ros(left, right)
    np.testing.assert_array_equal(back.left.K, rig.left.K)
    np.testing.assert_array_equal(back.right.K, rig.right.K)
    np.testing.assert_array_equal(back.left.dist, rig.left.dist)
    np.testing.assert_array_equal(back.right.dist, rig.right.dist)
    np.testing.assert_allclose(back.R, rig.R, atol=1e-9)
    np.testing.assert_allclose(back.T, rig.T, atol=1e-9)
    rig.save_ros(left, right, alpha=-1.0)
    np.testing.assert_allclose(cv.StereoRig.load_ros(left, right).T, rig.T, atol=1e-9)
    (tmp_path / "bad.yaml").write_text(text.replace("projection_matrix:", "P:"))
    with pytest.raises(ValueError, match="'projection_matrix'"):
        cv.StereoRig.load_ros(left, str(tmp_path / "bad.yaml"))
    with pytest.raises(ValueError, match="no baseline"):
        cv.StereoRig.load_ros(left, left)
    (tmp_path / "bad.yaml").write_text(text.replace("image_height: 480", "image_height: 481"))
    with pytest.raises(ValueError, match="image sizes differ"):
        cv.StereoRig.load_ros(left, str(tmp_path / "bad.yaml"))


@pytest.fixture(scope="module")
def sample_calibration():
    require_samples()
    ids = ["01", "02", "03", "04", "05", "06", "07", "08", "09"]
    left = [cv.read_image(str(SAMPLES / f"left{i}.jpg")) for i in ids]
    right = [cv.read_image(str(SAMPLES / f"right{i}.jpg")) for i in ids]
    return cv.StereoRig.calibrate(left, right, board=(9, 6), square=0.025)


def test_real_pairs_calibrate_and_measure_25mm(sample_calibration):
    calib = sample_calibration
    assert calib.used == list(range(9)) and calib.rejected == []
    assert calib.rms <= 0.4965  # OpenCV's figure on this split: 0.496 px (docs/design.md section 5)
    assert calib.rig.baseline == pytest.approx(0.0836, abs=5e-4)
    assert calib.per_view_errors.shape == (9, 2)
    errors = []
    for i in ["11", "12", "13", "14"]:
        cl = cv.find_chessboard(cv.read_image(str(SAMPLES / f"left{i}.jpg")), (9, 6))
        cr = cv.find_chessboard(cv.read_image(str(SAMPLES / f"right{i}.jpg")), (9, 6))
        assert cl is not None and cl.shape == (54, 2)
        X = calib.rig.triangulate(cl, cr).points.reshape(6, 9, 3)
        d = np.concatenate([np.linalg.norm(np.diff(X, axis=1), axis=2).ravel(),
                            np.linalg.norm(np.diff(X, axis=0), axis=2).ravel()])
        errors.append(np.mean(np.abs(d - 0.025)))
        # Planarity: the board's smallest singular value, as an RMS distance from its plane.
        Y = X.reshape(-1, 3) - X.reshape(-1, 3).mean(axis=0)
        assert np.linalg.svd(Y, compute_uv=False)[2] / np.sqrt(54) < 0.5e-3
    assert np.mean(errors) <= 0.124e-3  # OpenCV's DLT on the same split: 0.124 mm


def test_chessboard_not_found_is_none():
    assert cv.find_chessboard(np.full((480, 640), 128, np.uint8), (9, 6)) is None
    with pytest.raises(ValueError, match="uint8"):
        cv.find_chessboard(np.zeros((480, 640)), (9, 6))
    with pytest.raises(ValueError, match="cannot read"):
        cv.read_image("/nonexistent/left01.jpg")


def test_vtest_avi_people_walk():
    require_samples()
    frames = cv.read_video(str(SAMPLES / "vtest.avi"), grey=True, max_frames=120)
    assert frames[0].shape == (576, 768)
    t = cv.CentroidTracker(10, 20, 2000)
    found = [bool(t.update(f)) for f in frames]
    assert not found[0] and sum(found[1:]) >= len(frames) - 5
    t.reset()
    assert not any(t.update(frames[0]) for _ in range(12))  # a static scene: no target
