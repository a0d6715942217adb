"""cgakin.ik.SrsArm against independent truths: Pinocchio on an iiwa 14 URDF written from
its published DH table (data/robots/iiwa14_dh.urdf), and EAIK's exact solutions of the same
arm with joint 3 locked (a 6R problem it decomposes into subproblems).  The oracles are
required: a missing one fails, never skips."""
import pickle
from pathlib import Path

import numpy as np
import pytest
from eaik.IK_HP import HPRobot  # the oracle: a missing one is a failure

from cgakin.ik import REACH_VERDICTS, SrsArm
from test_ik_ur import _gap, _same_set

URDF = Path(__file__).resolve().parents[2] / "data" / "robots" / "iiwa14_dh.urdf"


def _hp(arm):
    """The product-of-exponentials form at q = 0: axes H (7,3), offsets P (8,3)."""
    p = arm.parameters
    ey, ez = np.eye(3)[1], np.eye(3)[2]
    S, E = np.array([0, 0, p["d_bs"]]), np.array([0, 0, p["d_bs"] + p["d_se"]])
    W = E + p["d_ew"] * ez
    pts = [np.zeros(3), S, S, E, E, W, W, W + p["d_wf"] * ez]
    return np.array([ez, ey, ez, -ey, ez, ey, ez]), np.array([pts[0]] + [pts[i] - pts[i - 1] for i in range(1, 8)])


def test_fk_is_pinocchio_on_the_dh_urdf_and_every_answer_reproduces_its_pose():
    """Pinocchio's fk of the URDF (Faria et al.'s DH table) is SrsArm.fk for 2000 random q
    (the model is the published table); at each q's arm angle the answers hold q and every
    answer's Pinocchio pose is the target to 1e-10."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    fid = model.getFrameId("iiwa_link_ee")
    arm = SrsArm.preset("iiwa14")
    lo, hi = arm.limits
    np.testing.assert_allclose(model.lowerPositionLimit, lo, atol=1e-12)
    np.testing.assert_allclose(model.upperPositionLimit, hi, atol=1e-12)

    def urdf_pose(q):
        pin.framesForwardKinematics(model, data, np.asarray(q, float))
        return data.oMf[fid].homogeneous.copy()

    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, (2000, 7)):
        T = urdf_pose(q)
        np.testing.assert_allclose(arm.fk(q), T, atol=1e-12)
        r = arm.ik(T, arm.arm_angle(q))
        assert r.reach in ("finite", "singular") and min(_gap(q, s) for s in r.solutions) < 1e-8
        for s in r.solutions:
            np.testing.assert_allclose(urdf_pose(s), T, atol=1e-10)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_branches_agree_with_eaik_with_joint_3_locked(scale):
    """300 poses (cgakin in m and in mm; EAIK always in m, its tolerances are absolute):
    for each of cgakin's branches at psi, EAIK with joint 3 locked at that branch's q3
    finds it among its exact solutions; every EAIK solution, read at its own arm angle,
    is among cgakin's answers there (the two sets agree where both are defined)."""
    arm = SrsArm(*(scale * np.array([0.360, 0.420, 0.400, 0.126])))
    H, P = _hp(SrsArm.preset("iiwa14"))
    rng = np.random.default_rng(3)
    checked = 0
    for q in rng.uniform(-np.pi, np.pi, (300, 7)):
        if min(abs(np.sin(q[1])), abs(np.sin(q[3])), abs(np.sin(q[5]))) < 1e-3:
            continue  # the oracle loses its subproblems next to a singularity
        T = arm.fk(q)
        r = arm.ik(T, arm.arm_angle(q))
        assert r.reach == "finite" and len(r) == 8
        Tm = T.copy()
        Tm[:3, 3] /= scale
        for s in r.solutions[:4]:
            e = HPRobot(H, P, fixed_axes=[(2, float(s[2]))]).IK(Tm)
            Qe = np.asarray(e.Q, float).reshape(-1, 7)[~np.asarray(e.is_LS, bool).reshape(-1)]
            assert len(Qe) > 0 and min(_gap(s, x) for x in Qe) < 1e-8, (q, s, Qe)
            for x in Qe:
                mine = arm.ik(T, arm.arm_angle(x)).solutions
                assert min(_gap(x, m) for m in mine) < 1e-7, (x, mine)
            checked += 1
    assert checked > 800


def test_batch_is_the_single_call_intervals_hold_and_the_arm_pickles():
    arm = SrsArm.preset("iiwa14")
    rng = np.random.default_rng(1)
    Q = rng.uniform(-1.5, 1.5, (100, 7))
    T = arm.fk(Q)
    psi = rng.uniform(-np.pi, np.pi, 100)
    b = arm.ik_batch(T, psi)
    assert b.solutions.shape == (100, 8, 7) and b.labels[0] == "q2+/q4+/q6+" and b.labels[7] == "q2-/q4-/q6-"
    for i in range(100):
        r = arm.ik(T[i], psi[i])
        for lab, s in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(b.solutions[i, b.labels.index(lab)], s)
        assert b.valid[i].sum() == len(r) and r.reach in REACH_VERDICTS
    np.testing.assert_allclose(arm.arm_angle(Q)[:5], [arm.arm_angle(q) for q in Q[:5]])
    # The intervals of the first pose against a scan of 2000 arm angles.
    iv = arm.arm_angle_intervals(T[0])
    for p in np.linspace(-np.pi, np.pi, 2000, endpoint=False) + 1e-4:
        r = arm.ik(T[0], p)
        for lab, ok in zip(r.labels, r.within_limits):
            inside = any(lo <= p <= hi for lo, hi in iv[lab])
            near = any(min(abs(p - lo), abs(p - hi)) < 1e-9 for lo, hi in iv[lab])
            assert ok == inside or near, (p, lab)
    c = arm.elbow_circle(T[0])
    assert c["real"] and abs(np.linalg.norm(c["normal"]) - 1) < 1e-12
    a2 = pickle.loads(pickle.dumps(arm))
    assert a2.parameters == arm.parameters and np.array_equal(a2.limits[0], arm.limits[0])
    with pytest.raises(ValueError):
        arm.ik(2.0 * T[0])
    with pytest.raises(ValueError):
        arm.ik(T[0], float("nan"))
    with pytest.raises(ValueError):
        arm.ik_batch(T, psi[:3])
    with pytest.raises(ValueError):
        SrsArm.preset("iiwa_unknown")
    with pytest.raises(ValueError):
        SrsArm(d_se=0.0)
    far = np.eye(4)
    far[2, 3] = 5.0
    assert arm.ik(far).reach == "unreachable"
    with pytest.raises(ValueError):
        arm.arm_angle_intervals(far)
