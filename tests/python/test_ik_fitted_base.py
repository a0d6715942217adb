"""FittedArm5 / FittedPanTilt with base_pose="auto": the nominal frame found from the chain.

Truths: the URDF texts of test_ik_fitted.py (written from the geometry documented in
``cgakin/ik/arm5.hpp`` / ``pan_tilt.hpp``) mounted on a random rigid transform T (a fixed
joint from a new root link, origin xyz / rpy: x_urdf = T x_nominal, T built here from the
rpy by R = Rz Ry Rx); Pinocchio on the same moved URDF is the oracle of every ik answer
(this file fails, not skips, without it); the nominal Arm5 / PanTilt of the generating
parameters give the expected joint angles.  The convention (fitted_arm.hpp, arm5_base_pose)
leaves no rotational symmetry (y = joint 1's direction, the azimuth from joint 2's
direction) and fixes the origin along the base axis at the foot of the common perpendicular
of the first two axes, so the found base pose of the exact chain is T Trans(0, h, 0) (h the
generating arm's shoulder / tilt-centre height: the one gauge freedom, fixed) and the fitted
h is 0.  Metres and millimetres.
"""
import pickle

import numpy as np
import pytest

import cgakin
from cgakin.ik import Arm5, FittedArm5, FittedPanTilt, PanTilt
from test_ik_fitted import ARM, _arm_joints, _head_joints, _perturb, _Pin, _pose_error, _urdf, _wrapped_close

PI = np.pi
HEAD = dict(h=0.30, d2=0.05)


def _rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _random_mount(g, reach):
    """(rpy, xyz, T): a random rotation and a translation of length up to `reach`."""
    rpy = g.uniform([-PI, -PI / 2, -PI], [PI, PI / 2, PI])
    d = g.normal(size=3)
    xyz = d / np.linalg.norm(d) * g.uniform(0, reach)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = _rpy_matrix(*rpy), xyz
    return rpy, xyz, T


def _mounted(xml, rpy, xyz):
    f = lambda v: " ".join(repr(float(x)) for x in v)  # noqa: E731
    mount = ('<link name="mount_base"/><joint name="mount" type="fixed"><parent link="mount_base"/>'
             f'<child link="l0"/><origin xyz="{f(xyz)}" rpy="{f(rpy)}"/></joint>')
    return xml.replace('<robot name="fitted">', '<robot name="fitted">\n' + mount, 1)


def _trans_y(h):
    T = np.eye(4)
    T[1, 3] = h
    return T


def _check_pose(B, T, size, tol):
    np.testing.assert_allclose(B[:3, :3], T[:3, :3], rtol=0, atol=tol)
    np.testing.assert_allclose(B[:3, 3], T[:3, 3], rtol=0, atol=tol * size)
    np.testing.assert_array_equal(B[3], [0, 0, 0, 1])


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_exact_arm_under_random_base_transforms_fits_back_exactly(scale):
    g = np.random.default_rng(11)
    d0, h, d1, d2, d3 = (v * scale for v in ARM.values())
    r0 = np.sqrt(d0 * d0 - h * h)
    size = d0 + d1 + d2 + d3
    arm = Arm5(d0, h, d1, d2, d3)
    lo, hi = arm.limits
    for _ in range(20):
        rpy, xyz, T = _random_mount(g, 2 * size)
        xml = _mounted(_urdf(_arm_joints(scale), "gripper"), rpy, xyz)
        fit = FittedArm5.from_urdf_string(xml, base_pose="auto")
        rep = fit.report
        assert rep.max_angle <= 1e-12 and rep.max_offset <= 1e-12 * rep.size, rep
        nom = fit.nominal
        np.testing.assert_allclose([nom.d0, nom.h, nom.d1, nom.d2, nom.d3], [r0, 0, d1, d2, d3], rtol=0,
                                   atol=1e-12 * size)
        B = fit.base_pose
        _check_pose(B, T @ _trans_y(h), size, 1e-12)
        pin, Binv = _Pin(xml, "gripper"), np.linalg.inv(B)
        for _ in range(3):
            q = g.uniform(lo, hi)
            target = Binv @ pin.fk(q)  # the moved URDF's pose, in the found nominal frame
            r = fit.ik(target)
            assert any(_wrapped_close(s, q, 1e-8) for s in r.solutions), (q, r.solutions)
            ref = arm.ik(arm.fk(q))  # the generating arm in its own frame: the same angles
            assert r.labels == ref.labels
            np.testing.assert_allclose(r.solutions, ref.solutions, rtol=0, atol=1e-9)
            for s in r.solutions:
                dp, da = _pose_error(target, Binv @ pin.fk(s), True)
                assert dp <= 1e-10 * size and da <= 1e-10, (dp, da)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_perturbed_arm_under_random_base_transforms_gives_the_same_report(scale):
    g = np.random.default_rng(12)
    for seed in range(5):
        xml = _urdf(_perturb(_arm_joints(scale), 1e-3, scale, seed), "gripper")
        ref = FittedArm5.from_urdf_string(xml, base_pose="auto")
        plain = FittedArm5.from_urdf_string(xml)
        # the placement absorbs the base axis's tilt and shift, which the plain fit reports
        assert ref.report.angle[0] <= 1e-15 and ref.report.offset[0] <= 1e-15 * ref.report.size
        assert plain.report.angle[0] > 1e-5
        size = ref.report.size
        n0 = ref.nominal
        for _ in range(4):
            rpy, xyz, T = _random_mount(g, 2 * size)
            moved = _mounted(xml, rpy, xyz)
            fit = FittedArm5.from_urdf_string(moved, base_pose="auto")
            rep = fit.report
            assert rep.names == ref.report.names
            np.testing.assert_allclose(rep.angle, ref.report.angle, rtol=0, atol=1e-9)
            np.testing.assert_allclose(rep.offset, ref.report.offset, rtol=0, atol=1e-9 * size)
            assert abs(rep.size - size) <= 1e-9 * size
            n = fit.nominal
            np.testing.assert_allclose([n.d0, n.h, n.d1, n.d2, n.d3], [n0.d0, n0.h, n0.d1, n0.d2, n0.d3], rtol=0,
                                       atol=1e-9 * size)
            _check_pose(fit.base_pose, T @ ref.base_pose, size, 1e-9)  # the placement moves with the chain
            pin, Binv = _Pin(moved, "gripper"), np.linalg.inv(fit.base_pose)
            q = g.uniform(*n.limits) * 0.8
            target = Binv @ pin.fk(q)
            r = fit.ik(target)
            assert len(r.solutions) >= 1
            for s in r.solutions:
                dp, da = _pose_error(target, Binv @ pin.fk(s), True)
                assert dp <= 1e-10 * size and da <= 1e-10, (dp, da)


def _axis_miss(F, p):
    """(distance of p from the camera's optical axis z, the depth along it)."""
    v = p - F[:3, 3]
    z = F[:3, 2]
    return np.linalg.norm(v - z * z.dot(v)), z.dot(v)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_head_under_random_base_transforms(scale):
    g = np.random.default_rng(13)
    h, d2 = HEAD["h"] * scale, HEAD["d2"] * scale
    head = PanTilt(h, d2)
    for k in range(20):
        rpy, xyz, T = _random_mount(g, 2 * (h + d2))
        xml = _mounted(_urdf(_head_joints(scale), "camera"), rpy, xyz)
        chain = cgakin.Chain.from_urdf_string(xml)
        fit = FittedPanTilt(chain, base_pose="auto")  # the Chain constructor
        rep = fit.report
        assert rep.max_angle <= 1e-12 and rep.max_offset <= 1e-12 * (h + d2), rep
        assert abs(fit.nominal.h) <= 1e-12 * (h + d2) and abs(fit.nominal.d2 - d2) <= 1e-12 * (h + d2)
        _check_pose(fit.base_pose, T @ _trans_y(h), h + d2, 1e-12)
        pin, Binv = _Pin(xml, "camera"), np.linalg.inv(fit.base_pose)
        p = g.uniform(-1, 1, 3) * 2 * (h + d2) + [0, 0.5 * h, 0]  # found frame: tilt centre at the origin
        r = fit.ik(p)
        ref = head.ik(p + [0, h, 0])  # the same point in the generating head's frame
        assert r.labels == ref.labels
        np.testing.assert_allclose(r.solutions, ref.solutions, rtol=0, atol=1e-9)
        for s in r.solutions:
            miss, depth = _axis_miss(Binv @ pin.fk(s), p)
            assert miss <= 1e-10 * np.linalg.norm(p) and depth > 0, (miss, depth)
        # perturbed heads: the same report wherever they are mounted
        pxml = _urdf(_perturb(_head_joints(scale), 1e-3, scale, k), "camera")
        pref = FittedPanTilt.from_urdf_string(pxml, base_pose="auto")
        pfit = FittedPanTilt.from_urdf_string(_mounted(pxml, rpy, xyz), base_pose="auto")
        np.testing.assert_allclose(pfit.report.angle, pref.report.angle, rtol=0, atol=1e-9)
        np.testing.assert_allclose(pfit.report.offset, pref.report.offset, rtol=0, atol=1e-9 * pref.report.size)
        assert abs(pfit.nominal.h - pref.nominal.h) <= 1e-9 * scale
        _check_pose(pfit.base_pose, T @ pref.base_pose, h + d2, 1e-9)


def test_auto_base_pose_survives_pickling_and_matches_the_explicit_pose():
    g = np.random.default_rng(14)
    rpy, xyz, T = _random_mount(g, 1.0)
    xml = _mounted(_urdf(_perturb(_arm_joints(), 1e-3, 1.0, 3), "gripper"), rpy, xyz)
    fit = FittedArm5.from_urdf_string(xml, base_pose="auto")
    again = pickle.loads(pickle.dumps(fit))
    np.testing.assert_array_equal(again.base_pose, fit.base_pose)
    same = FittedArm5.from_urdf_string(xml, base_pose=fit.base_pose)
    np.testing.assert_array_equal(same.report.angle, fit.report.angle)
    np.testing.assert_array_equal(cgakin.ik.arm5_base_pose(cgakin.Chain.from_urdf_string(xml)), fit.base_pose)
    np.testing.assert_array_equal(FittedArm5.from_urdf_string(_urdf(_arm_joints(), "gripper")).base_pose, np.eye(4))


def test_bad_base_pose_and_chains_off_the_family_are_refused():
    arm_xml = _urdf(_arm_joints(), "gripper")
    for cls, xml in ((FittedArm5, arm_xml), (FittedPanTilt, _urdf(_head_joints(), "camera"))):
        for bad in ("bogus", "Auto", ""):
            with pytest.raises(ValueError, match=repr(bad)):
                cls.from_urdf_string(xml, base_pose=bad)
    with pytest.raises(ValueError, match="2 revolute joints"):
        FittedPanTilt.from_urdf_string(arm_xml, base_pose="auto")
    with pytest.raises(ValueError, match="5 revolute joints"):
        FittedArm5.from_urdf_string(_urdf(_head_joints(), "camera"), base_pose="auto")
    # the elbow about x while the shoulder turns about -z: no placement makes it an Arm5
    j = _arm_joints()
    j[2][4] = [1, 0, 0]
    with pytest.raises(ValueError, match="elbow.*deviates.*max_angle.*not of the Arm5 family"):
        FittedArm5.from_urdf_string(_urdf(j, "gripper"), base_pose="auto")
    # the shoulder parallel to the base axis: no azimuth
    j = _arm_joints()
    j[1][4] = [0, 1, 0]
    with pytest.raises(ValueError, match="parallel"):
        FittedArm5.from_urdf_string(_urdf(j, "gripper"), base_pose="auto")
    j = _head_joints()
    j[1][4] = [0, 1, 0]  # the tilt about the pan axis
    with pytest.raises(ValueError, match="tilt.*parallel.*pan"):
        cgakin.ik.pan_tilt_base_pose(cgakin.Chain.from_urdf_string(_urdf(j, "camera")))
    # the elbow 0.1 rad off parallel to the shoulder: refused as without the placement
    j = _arm_joints()
    j[2][4] = [0, np.sin(0.1), -np.cos(0.1)]
    for pose in (None, "auto"):
        with pytest.raises(ValueError, match="elbow.*deviates 0.1 rad.*max_angle = 0.05"):
            FittedArm5.from_urdf_string(_urdf(j, "gripper"), base_pose=pose)
