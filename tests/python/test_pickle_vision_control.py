"""Pickling, deepcopy and sharing between threads.

Camera, StereoRig and CentroidTracker pickle and deepcopy (the tracker with its
state: a restored tracker gives bit-identical results on the following frames,
the truth being the original tracker fed the same frames); they go through a
``concurrent.futures.ProcessPoolExecutor``.  The controllers pickle through
their constructor arguments (their own state is none).  Shared read-only
objects (Camera, StereoRig) give, from 8 Python threads at once, results
identical to the serial calls.
"""
import copy
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

from cgakin.vision import Camera, CentroidTracker, StereoRig


def _camera(scale=1.0):
    K = np.array([[600.0, 0, 319.5], [0, 610.0, 241.0], [0, 0, 1]])
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]]) @ np.array(
        [[1, 0, 0], [0, np.cos(0.1), -np.sin(0.1)], [0, np.sin(0.1), np.cos(0.1)]])
    return Camera(K, [-0.2, 0.05, 0.001, -0.002, 0.01], R, np.array([0.1, -0.2, 0.3]) * scale, (640, 480))


def _rig(scale=1.0):
    left = _camera(scale)
    right = Camera(left.K, left.dist, left.R, left.t + np.array([-0.12, 0, 0]) * scale, left.image_size)
    return StereoRig(left, right)


def _points(rng, n, scale=1.0):
    return (rng.uniform(-0.5, 0.5, (n, 3)) + [0, 0, 2.0]) * scale


def _same_camera(a, b):
    for name in ("K", "dist", "R", "t", "P", "center"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.image_size == b.image_size


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_camera_and_rig_round_trip(rng, scale):
    cam, rig = _camera(scale), _rig(scale)
    X = _points(rng, 50, scale)
    for clone in (pickle.loads(pickle.dumps(cam)), copy.deepcopy(cam), copy.copy(cam)):
        _same_camera(clone, cam)
        np.testing.assert_array_equal(clone.project(X), cam.project(X))
    uvl, uvr = rig.left.project(X), rig.right.project(X)
    for clone in (pickle.loads(pickle.dumps(rig)), copy.deepcopy(rig)):
        _same_camera(clone.left, rig.left)
        _same_camera(clone.right, rig.right)
        np.testing.assert_array_equal(clone.R, rig.R)
        np.testing.assert_array_equal(clone.triangulate(uvl, uvr).points, rig.triangulate(uvl, uvr).points)
    # the independent truth: the triangulated points are the points projected
    np.testing.assert_allclose(rig.triangulate(uvl, uvr).points, X, atol=1e-6 * scale)


def _frames(rng, k, shape=(48, 64)):
    """A noisy still background with a bright square that moves."""
    bg = rng.integers(40, 90, size=shape).astype(np.uint8)
    out = []
    for i in range(k):
        f = bg.copy() + rng.integers(0, 3, size=shape).astype(np.uint8)
        r, c = 10 + i % 20, 5 + 2 * i % 40
        f[r:r + 8, c:c + 8] = 230
        out.append(f)
    return out


def _centroids(tracker, frames):
    """(found, u, v, mass, pixels) per frame as an array (NaN u, v compare equal)."""
    return np.array([(c.found, c.u, c.v, c.mass, c.pixels) for c in (tracker.update(f) for f in frames)]).reshape(-1, 5)


@pytest.mark.parametrize("kwargs", [dict(n=5), dict(n=3, weighting="difference"), dict(background="level", level=100)])
def test_tracker_restored_continues_identically(rng, kwargs):
    frames = _frames(rng, 16)
    for split in (0, 1, 3, 5, 9):  # empty, one frame, filling, just full, wrapped ring
        t = CentroidTracker(min_mass=100.0, **kwargs)
        _centroids(t, frames[:split])
        clones = [pickle.loads(pickle.dumps(t)), copy.deepcopy(t)]
        for c in clones:
            assert c.frames_in_background == t.frames_in_background
            assert (c.n, c.threshold, c.min_mass, c.weighting, c.background_model, c.level) == (
                t.n, t.threshold, t.min_mass, t.weighting, t.background_model, t.level)
        truth = _centroids(t, frames[split:])
        assert truth[:, 0].sum() >= 5  # the square is found: a comparison that can fail
        for c in clones:
            np.testing.assert_array_equal(_centroids(c, frames[split:]), truth)


def test_tracker_restore_rejects_a_corrupt_state(rng):
    t = CentroidTracker(n=3, min_mass=100.0)
    _centroids(t, _frames(rng, 4))
    state = t.__getstate__()
    bad = list(state)
    bad[11] = bytes(len(bad[11]))  # the sum no longer matches the ring
    with pytest.raises(ValueError, match="sum is not the sum"):
        CentroidTracker.__new__(CentroidTracker).__setstate__(tuple(bad))
    bad = list(state)
    bad[8] = 7  # count > n
    with pytest.raises(ValueError, match="out of range"):
        CentroidTracker.__new__(CentroidTracker).__setstate__(tuple(bad))


def test_tracker_pickles_the_channel_count_of_its_background(rng):
    """A tracker whose running mean was built from BGR frames keeps rejecting grey ones
    after pickling (the channel count is part of the state), and continues identically
    on BGR frames; a corrupt channel count is rejected."""
    frames = [np.repeat(f[:, :, None], 3, axis=2) for f in _frames(rng, 10)]
    t = CentroidTracker(n=3, min_mass=100.0)
    _centroids(t, frames[:4])
    state = t.__getstate__()
    assert state[12] == 3
    for c in (pickle.loads(pickle.dumps(t)), copy.deepcopy(t)):
        with pytest.raises(ValueError, match="channel"):
            c.update(frames[4][:, :, 0].copy())
    c = pickle.loads(pickle.dumps(t))
    truth = _centroids(t, frames[4:])
    assert truth[:, 0].sum() >= 3
    np.testing.assert_array_equal(_centroids(c, frames[4:]), truth)
    for channels in (0, 2, 4):
        bad = list(state)
        bad[12] = channels
        with pytest.raises(ValueError, match="channel"):
            CentroidTracker.__new__(CentroidTracker).__setstate__(tuple(bad))


def _track_in_worker(args):
    tracker, frames = args
    return _centroids(tracker, frames)


def _project_in_worker(args):
    cam, X = args
    return cam.project(X)


def test_objects_cross_a_process_pool(rng):
    cam = _camera()
    X = _points(rng, 20)
    frames = _frames(rng, 10)
    t = CentroidTracker(n=4, min_mass=100.0)
    _centroids(t, frames[:6])
    with ProcessPoolExecutor(max_workers=2) as ex:
        uv = ex.submit(_project_in_worker, (cam, X)).result()
        remote = ex.submit(_track_in_worker, (t, frames[6:])).result()
    np.testing.assert_array_equal(uv, cam.project(X))
    np.testing.assert_array_equal(remote, _centroids(t, frames[6:]))


def _picklable(obj):
    try:
        pickle.dumps(obj)
        return True
    except TypeError:
        return False


def test_controllers_round_trip():
    from cgakin.control import IbvsController, PanTiltController, StereoHead
    from cgakin.ik import PanTilt

    head = StereoHead(PanTilt(h=0.4, d2=0.06), baseline=0.1, camera=_camera())
    q, target = np.array([0.1, -0.2, 1.5]), np.array([0.3, 0.2, 2.0])
    for ctl in (PanTiltController(head, gain=3.0, max_rate=2.0), IbvsController(head, gain=0.5)):
        for clone in (pickle.loads(pickle.dumps(ctl)), copy.deepcopy(ctl)):
            assert clone.options == ctl.options
            if isinstance(ctl, PanTiltController):
                a, b = clone.step(q, target, 0.01), ctl.step(q, target, 0.01)
                np.testing.assert_array_equal(a.rates, b.rates)
                assert a.status == b.status
            else:
                uvl, uvr = head.rig(q[:2]).left.project(target), head.rig(q[:2]).right.project(target)
                a = clone.step(q[:2], uvl, uvr, depth=2.0, dt=0.01)
                b = ctl.step(q[:2], uvl, uvr, depth=2.0, dt=0.01)
                np.testing.assert_array_equal(a.rates, b.rates)


def test_grasp_controller_round_trip():
    from cgakin.ik import Arm5
    from cgakin.manipulation import GraspController

    if not _picklable(Arm5()):
        pytest.fail("Arm5 does not pickle")
    g = GraspController(Arm5(), rotation_gain=0.3, max_halvings=4)
    for clone in (pickle.loads(pickle.dumps(g)), copy.deepcopy(g)):
        assert clone.gains == g.gains and clone.gains["rotation_gain"] == 0.3
        z, _ = g.gripper_circle_at(np.array([0.1, 0.2, -0.3, 0.4, 0.5]), 0.02)
        z2, _ = clone.gripper_circle_at(np.array([0.1, 0.2, -0.3, 0.4, 0.5]), 0.02)
        np.testing.assert_array_equal(z.to_array(), z2.to_array())


def test_shared_camera_and_rig_from_8_threads(rng):
    """Camera and StereoRig are immutable: 8 threads calling them at once (batch
    projection, undistortion, triangulation; the GIL released in the batch calls)
    get exactly the serial results."""
    rig = _rig()
    cam = rig.left
    jobs = [_points(rng, 2000) for _ in range(32)]

    def work(X):
        uvl, uvr = rig.left.project(X), rig.right.project(X)
        tri = rig.triangulate(uvl, uvr)
        return cam.project(X), cam.undistort(uvl), tri.points, tri.gap, tri.status

    serial = [work(X) for X in jobs]
    with ThreadPoolExecutor(max_workers=8) as ex:
        for _ in range(3):
            threaded = list(ex.map(work, jobs))
            for s, t in zip(serial, threaded):
                for a, b in zip(s, t):
                    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(serial[0][2], jobs[0], atol=1e-6)  # and they are right
