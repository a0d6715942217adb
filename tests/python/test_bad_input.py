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
