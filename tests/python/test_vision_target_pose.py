"""cgakin.vision.target_pose / target_pose_stereo against the known pose of synthetic
projections (pinhole written out here), in metres and millimetres, with noise."""
from __future__ import annotations

import numpy as np
import pytest

import cgakin.vision as vis

K = np.array([[800.0, 0, 319.5], [0, 790, 239.5], [0, 0, 1]])


def _rotation(rng, angle):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    a = angle * rng.uniform(-1, 1)
    W = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * W + (1 - np.cos(a)) * W @ W  # Rodrigues' formula


def _pixels(R, t, pts):
    x = pts @ R.T + t
    return np.c_[K[0, 0] * x[:, 0] / x[:, 2] + K[0, 2], K[1, 1] * x[:, 1] / x[:, 2] + K[1, 2]]


SQUARE = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]])


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_target_pose_recovers_the_pose(scale):
    rng = np.random.default_rng(5)
    cam = vis.Camera(K)
    for _ in range(10):
        R, t = _rotation(rng, 0.7), np.array([0.05, -0.03, 0.8]) * scale
        obj = 0.1 * scale * SQUARE
        r = vis.target_pose(cam, obj, _pixels(R, t, obj))
        assert r.ok and r.status == "ok" and bool(r)
        assert r.pose.shape == (4, 4)
        np.testing.assert_allclose(r.pose[:3, :3], R, atol=1e-9)
        np.testing.assert_allclose(r.pose[:3, 3], t, atol=1e-9 * scale)
        np.testing.assert_array_equal(r.pose[3], [0, 0, 0, 1])
        assert r.rms_px < 1e-6 and np.isnan(r.max_gap)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_target_pose_stereo_recovers_the_pose(scale):
    rng = np.random.default_rng(6)
    Rrel, Trel = _rotation(rng, 0.05), np.array([-0.12, 0.0, 0.002]) * scale
    rig = vis.StereoRig.from_opencv(K, np.zeros(5), K, np.zeros(5), Rrel, Trel)
    for _ in range(10):
        R, t = _rotation(rng, 0.7), np.array([0.02, 0.03, 0.9]) * scale
        obj = 0.1 * scale * SQUARE
        left, right = _pixels(R, t, obj), _pixels(Rrel @ R, Rrel @ t + Trel, obj)
        r = vis.target_pose_stereo(rig, obj, left, right)
        assert r.ok
        np.testing.assert_allclose(r.pose[:3, :3], R, atol=1e-9)
        np.testing.assert_allclose(r.pose[:3, 3], t, atol=1e-9 * scale)
        assert r.max_gap < 1e-9 * scale


def test_noise_shows_in_the_residual_and_bounds_the_error():
    rng = np.random.default_rng(7)
    cam = vis.Camera(K)
    R, t = _rotation(rng, 0.5), np.array([0.0, 0.0, 0.8])
    obj = 0.1 * SQUARE
    uv = _pixels(R, t, obj) + rng.normal(0, 0.5, (4, 2))
    r = vis.target_pose(cam, obj, uv)
    assert 0.01 < r.rms_px < 1.0
    assert np.linalg.norm(r.pose[:3, 3] - t) < 0.02
