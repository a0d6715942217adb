"""Hand-eye calibration by motors (cgakin.vision.hand_eye) against a known synthetic X and
against OpenCV's cv::calibrateHandEye on the same poses (through the extension's private
``_opencv_hand_eye``, linked with the same OpenCV: the oracle cannot be missing)."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.vision as vis
from cgakin._core.vision import _opencv_hand_eye

OPENCV_METHODS = ("tsai", "park", "horaud", "andreff", "daniilidis")


def _rot(w):
    """Rodrigues: the rotation by the rotation vector w."""
    a = np.linalg.norm(w)
    if a == 0:
        return np.eye(3)
    k = np.asarray(w) / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


def _pose(R, t):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _inv(T):
    return _pose(T[:3, :3].T, -T[:3, :3].T @ T[:3, 3])


def _random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def make_data(rng, n=10, setup="eye_in_hand", scale=1.0, sigma_r=0.0, sigma_t=0.0, facing=False):
    """Truth X, Y and n (noisy) robot / camera poses: each view sees the board ~0.5 m ahead,
    turned up to 0.6 rad; robot poses from the chain (eye in hand P = Y C^-1 X^-1, eye to
    hand P = X C Y^-1); noise sigma_r rad, sigma_t length per axis on every pose."""
    X = _pose(_random_rotation(rng), scale * np.array([0.05, -0.04, 0.1]) * rng.uniform(0.5, 1.5, 3))
    Y = _pose(_random_rotation(rng), scale * np.array([0.6, 0.1, 0.3]) * rng.uniform(0.5, 1.5, 3))
    R0 = np.eye(3) if facing else _random_rotation(rng)
    robot, camera = [], []
    for _ in range(n):
        w = rng.normal(size=3)
        C = _pose(_rot(0.6 * rng.uniform() * w / np.linalg.norm(w)) @ R0,
                  scale * np.array([0.1 * rng.uniform(-1, 1), 0.1 * rng.uniform(-1, 1), 0.5 + 0.1 * rng.uniform(-1, 1)]))
        P = Y @ _inv(C) @ _inv(X) if setup == "eye_in_hand" else X @ C @ _inv(Y)
        if sigma_r or sigma_t:
            P = P @ _pose(_rot(rng.normal(0, sigma_r, 3)), rng.normal(0, sigma_t, 3))
            C = C @ _pose(_rot(rng.normal(0, sigma_r, 3)), rng.normal(0, sigma_t, 3))
        robot.append(P)
        camera.append(C)
    return X, Y, np.array(robot), np.array(camera)


def rot_err(A, B):
    """The angle between two rotations: |R_A - R_B|_F = 2 sqrt(2) sin(angle / 2), exact near 0."""
    return float(2 * np.arcsin(min(1.0, np.linalg.norm(A[:3, :3] - B[:3, :3]) / (2 * np.sqrt(2)))))


def trans_err(A, B):
    return float(np.linalg.norm(A[:3, 3] - B[:3, 3]))


@pytest.mark.parametrize("setup", ["eye_in_hand", "eye_to_hand"])
@pytest.mark.parametrize("scale", [1e-3, 1.0])
def test_noise_free_x_to_ten_digits(setup, scale):
    rng = np.random.default_rng(7)
    for _ in range(3):
        X, Y, robot, camera = make_data(rng, 8, setup, scale)
        r = vis.hand_eye(robot, camera, setup)
        assert r.ok and r.status == "ok", r.message
        assert rot_err(r.X, X) < 1e-10 and trans_err(r.X, X) < 1e-10 * scale
        assert rot_err(r.X_linear, X) < 1e-10 and trans_err(r.X_linear, X) < 1e-10 * scale
        assert rot_err(r.Y, Y) < 1e-10 and trans_err(r.Y, Y) < 1e-10 * scale
        assert r.rotation_rms < 1e-10 and r.translation_rms < 1e-10 * scale
        assert r.reprojection_rms is None and r.motions == 28 and r.condition > 1


@pytest.mark.parametrize("level", [1e-4, 3e-4, 1e-3, 3e-3, 1e-2])
def test_refined_x_at_least_as_good_as_the_best_opencv_method(level):
    """Mean error over a fixed seed set at each noise level: cgakin <= min over OpenCV's five."""
    rng = np.random.default_rng(int(level * 1e6))
    trials = 20
    ours = np.zeros(2)
    cv = {m: np.zeros(2) for m in OPENCV_METHODS}
    for _ in range(trials):
        X, _, robot, camera = make_data(rng, 12, "eye_in_hand", 1.0, level, 0.1 * level)
        r = vis.hand_eye(robot, camera)
        assert r.ok, r.message
        ours += [rot_err(r.X, X), trans_err(r.X, X)]
        for m in OPENCV_METHODS:
            Xc = _opencv_hand_eye(robot, camera, m)
            cv[m] += [rot_err(Xc, X), trans_err(Xc, X)]
    best = np.min(np.array(list(cv.values())), axis=0)
    assert ours[0] <= best[0], (ours / trials, {m: v / trials for m, v in cv.items()})
    assert ours[1] <= best[1], (ours / trials, {m: v / trials for m, v in cv.items()})


def test_the_opencv_oracle_agrees_without_noise():
    """The oracle itself: every OpenCV method finds the synthetic X on exact poses."""
    X, _, robot, camera = make_data(np.random.default_rng(3), 8)
    for m in OPENCV_METHODS:
        Xc = _opencv_hand_eye(robot, camera, m)
        assert rot_err(Xc, X) < 1e-6 and trans_err(Xc, X) < 1e-6, m


def test_robot_world_gives_both_unknowns():
    X, Y, robot, camera = make_data(np.random.default_rng(4), 6, sigma_r=1e-3, sigma_t=1e-4)
    r = vis.robot_world_hand_eye(robot, camera)
    assert r.ok
    assert rot_err(r.X, X) < 5e-3 and rot_err(r.Y, Y) < 5e-3
    assert trans_err(r.X, X) < 5e-3 and trans_err(r.Y, Y) < 5e-3


def _chain(rotations, rng):
    X = _pose(_random_rotation(rng), [0.02, -0.03, 0.1])
    Y = _pose(_random_rotation(rng), [0.7, 0.1, 0.2])
    robot = [_pose(R, [0.4 + 0.1 * rng.uniform(), 0.1 * rng.uniform(), 0.4]) for R in rotations]
    return np.array(robot), np.array([_inv(X) @ _inv(P) @ Y for P in robot])


@pytest.mark.parametrize("case,status,words", [
    ("two poses", "too_few_poses", "at least 2 motions"),
    ("translations", "no_rotation", "rotate the tool"),
    ("tiny turns", "no_rotation", "less than min_angle"),
    ("about z", "parallel_axes", "(0.000, 0.000, 1.000)"),
])
def test_degenerate_motions_give_a_verdict_not_an_x(case, status, words):
    rng = np.random.default_rng(5)
    R = _random_rotation(rng)
    rotations = {
        "two poses": [np.eye(3), _rot([0.3, 0.2, 0.1])],
        "translations": [R] * 5,
        "tiny turns": [_rot(0.01 * np.array([i % 2, i % 3 == 0, 1.0]) / np.linalg.norm([i % 2, i % 3 == 0, 1.0]))
                       for i in range(6)],
        "about z": [_rot([0, 0, 0.3 * i - 0.7]) for i in range(6)],
    }[case]
    robot, camera = _chain(rotations, rng)
    r = vis.hand_eye(robot, camera)
    assert not r.ok and r.status == status
    assert words in r.message and status in r.message
    assert np.array_equal(r.X, np.eye(4))


def _board():
    return np.array([[0.03 * (c - 3), 0.03 * (r - 2), 0.0] for r in range(5) for c in range(7)])


def _corners(camera, C, rng, px):
    pts = _board()
    return [camera.project(pts @ T[:3, :3].T + T[:3, 3]) + rng.normal(0, px, (len(pts), 2)) for T in C]


def test_corners_and_intrinsics_refine_by_reprojection():
    rng = np.random.default_rng(6)
    cam = vis.Camera(np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]]), [-0.1, 0.02, 0, 0, 0])
    X, _, robot, camera = make_data(rng, 10, facing=True)
    exact = _corners(cam, camera, rng, 0.0)
    r = vis.hand_eye(robot, None, corners=exact, board_points=_board(), camera=cam)
    assert r.ok and r.reprojection_rms < 1e-6
    assert rot_err(r.X, X) < 1e-10 and trans_err(r.X, X) < 1e-10
    poses = vis.board_poses(exact, _board(), cam)
    assert poses.shape == (10, 4, 4) and max(rot_err(a, b) for a, b in zip(poses, camera)) < 1e-8
    noisy = _corners(cam, camera, rng, 0.3)
    r = vis.hand_eye(robot, vis.board_poses(noisy, _board(), cam), corners=noisy, board_points=_board(), camera=cam)
    assert r.ok and abs(r.reprojection_rms - 0.3 * np.sqrt(2)) < 0.05
    assert rot_err(r.X, X) < 2e-3 and trans_err(r.X, X) < 2e-3


def test_the_experiment_writes_its_figure_and_numbers(tmp_path):
    """python -m cgakin.experiments hand_eye (one trial per level): the PNG of
    docs/figures/hand_eye_noise.png and results.json with every method at every level."""
    import json

    from cgakin.experiments.__main__ import main
    assert main(["hand_eye", "--trials", "1", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "hand_eye_noise.png").stat().st_size > 10_000
    res = json.loads((tmp_path / "results.json").read_text())
    assert set(res["errors"]) == {"cgakin", "cgakin linear", *OPENCV_METHODS}
    assert all(len(e["rotation"]) == len(res["levels_rad"]) for e in res["errors"].values())
