"""float64 arrays that are C-contiguous but not 8-byte aligned, at the Python boundary.

Such arrays are legal numpy (np.frombuffer at an odd offset; Dask and pickle protocol 5
hand workers arrays that live inside a received byte buffer).  Reading them through a
double* is undefined behaviour: `make sanitize` (UBSan) stopped a Dask worker of
cgakin.workspace on one ("load of misaligned address ... for type 'const double'" in
py_util::check_finite).  The bindings now have numpy copy such an input into an aligned
array (py_util::darray), and reject a misaligned out= (it cannot be written through
double*).  The truth: every call answers for the misaligned input exactly what it answers
for an aligned copy of the same numbers, and the truths of the two-link arm's closed form.
Under `make sanitize` these tests fail without the fix (UBSan halts the process).
"""
import numpy as np
import pytest

from cgakin.ik import Arm5
from cgakin.kinematics import Chain
from cgakin.vision import Camera


def misaligned(a):
    """A C-contiguous float64 copy of `a` at an address that is 1 mod 8."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    buf = np.zeros(a.nbytes + 8, np.uint8)
    off = (1 - buf.ctypes.data) % 8
    m = np.frombuffer(buf.data, dtype=np.float64, count=a.size, offset=off).reshape(a.shape)
    m.flags.writeable = True
    m[...] = a
    assert not m.flags.aligned and m.flags.c_contiguous  # the case under test, or the test proves nothing
    return m


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_two_link_fk_on_misaligned_joints(rng, scale):
    l1, l2 = 0.4 * scale, 0.25 * scale
    chain = Chain.from_dh([[l1, 0, 0, 0], [l2, 0, 0, 0]], convention="standard")
    Q = rng.uniform(-np.pi, np.pi, (64, 2))
    T = chain.fk_batch(misaligned(Q))
    np.testing.assert_array_equal(T, chain.fk_batch(Q))
    # closed form of the planar two-link arm
    x = l1 * np.cos(Q[:, 0]) + l2 * np.cos(Q[:, 0] + Q[:, 1])
    y = l1 * np.sin(Q[:, 0]) + l2 * np.sin(Q[:, 0] + Q[:, 1])
    np.testing.assert_allclose(T[:, 0, 3], x, atol=1e-12 * scale)
    np.testing.assert_allclose(T[:, 1, 3], y, atol=1e-12 * scale)
    np.testing.assert_array_equal(chain.fk(misaligned(Q[0])), chain.fk(Q[0]))  # the single-call fast path
    np.testing.assert_array_equal(chain.jacobian_batch(misaligned(Q)), chain.jacobian_batch(Q))


def test_misaligned_out_is_rejected(rng):
    chain = Chain.from_dh([[0.4, 0, 0, 0], [0.25, 0, 0, 0]], convention="standard")
    Q = rng.uniform(-np.pi, np.pi, (8, 2))
    with pytest.raises(ValueError, match="misaligned"):
        chain.fk_batch(Q, out=misaligned(np.zeros((8, 4, 4))))
    out = np.zeros((8, 4, 4))
    assert chain.fk_batch(Q, out=out) is out  # an aligned out= is still written in place
    np.testing.assert_array_equal(out, chain.fk_batch(Q))


def test_arm5_batches_on_misaligned_positions(rng):
    # the kernels of cgakin.workspace (the Dask workers of the original finding)
    arm = Arm5()
    P = rng.uniform(-0.5, 0.5, (200, 3))
    F = np.array([np.eye(3), [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]], dtype=float)
    got, want = arm._core.capability(misaligned(P), misaligned(F)), arm._core.capability(P, F)
    for g, w in zip(got, want):
        np.testing.assert_array_equal(g, w)
    assert want[0].sum() > 0  # some positions are reached: a comparison that can fail
    got, want = arm._core.reachability_batch(misaligned(P)), arm._core.reachability_batch(P)
    for g, w in zip(got, want):
        np.testing.assert_array_equal(g, w)


def test_camera_projects_misaligned_points(rng):
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    cam = Camera(K, np.zeros(5), np.eye(3), np.zeros(3), (640, 480))
    X = np.c_[rng.uniform(-1, 1, (50, 2)), rng.uniform(2, 4, 50)]
    uv = cam.project(misaligned(X))
    np.testing.assert_array_equal(uv, cam.project(X))
    np.testing.assert_allclose(uv, 500 * X[:, :2] / X[:, 2:] + [320, 240], atol=1e-9)  # pinhole, no distortion
