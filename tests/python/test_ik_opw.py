"""cgakin.ik.OpwArm against independent truths: the solution sets of EAIK (its H-P
robot, subproblem decomposition) and ik-geo (spherical wrist, two parallel axes) on
the same poses, built from the arm's axis lines; the kinematics layer's chain.  The
oracles are required: a missing one fails, never skips."""
import pickle

import ik_geo
import numpy as np
import pytest
from eaik.IK_HP import HPRobot  # the oracles: a missing one is a failure

from cgakin.ik import REACH_VERDICTS, OpwArm
from test_ik_ur import _gap, _same_set

ARMS = {"kuka_kr6_r700": OpwArm.preset("kuka_kr6_r700"), "abb_irb2400": OpwArm.preset("abb_irb2400"),
        "offset_b": OpwArm(0.05, 0.02, 0.07, 0.45, 0.40, 0.42, 0.09)}


def _hp(arm):
    """The product-of-exponentials form at q = 0: axes H (6,3), offsets P (7,3)."""
    p = arm.parameters
    ex, ey, ez = np.eye(3)
    w0 = np.array([p["a1"] + p["a2"], p["b"], p["c1"] + p["c2"] + p["c3"]])
    pts = [np.zeros(3), np.array([p["a1"], 0, p["c1"]]), np.array([p["a1"], 0, p["c1"] + p["c2"]]), w0, w0, w0,
           w0 + p["c4"] * ez]
    return np.array([ez, ey, ey, ez, ey, ez]), np.array([pts[0]] + [pts[i] - pts[i - 1] for i in range(1, 7)])


@pytest.mark.parametrize("name", sorted(ARMS))
def test_solution_sets_agree_with_eaik_and_ik_geo(name):
    """1000 poses of random joint vectors (|sin q5| >= 1e-4: the oracles lose the wrist
    near its singularity): cgakin's answers, EAIK's exact ones and ik-geo's exact ones
    are the same sets (mod 2 pi, 1e-8); every answer reproduces the pose."""
    arm = ARMS[name]
    H, P = _hp(arm)
    eaik = HPRobot(H, P)
    geo = ik_geo.Robot.spherical_two_parallel(H, P)
    rng = np.random.default_rng(3)
    counts, n = set(), 0
    while n < 1000:
        q = rng.uniform(-np.pi, np.pi, 6)
        if abs(np.sin(q[4])) < 1e-4:
            continue
        n += 1
        T = arm.fk(q)
        r = arm.ik(T)
        assert r.reach in REACH_VERDICTS and min(_gap(q, s) for s in r.solutions) < 1e-9
        for s in r.solutions:
            np.testing.assert_allclose(arm.fk(s), T, atol=1e-10)
        s = eaik.IK(np.ascontiguousarray(T))
        Qe = np.asarray(s.Q, float).reshape(-1, 6)[~np.asarray(s.is_LS, bool).reshape(-1)]
        sols = geo.get_ik(np.ascontiguousarray(T[:3, :3].T), T[:3, 3])  # ik-geo 1.0.3 reads the rotation transposed
        Qg = np.array([x[0] for x in sols if not x[1]]).reshape(-1, 6)
        assert _same_set(r.solutions, Qe), (q, r.solutions, Qe)
        assert _same_set(r.solutions, Qg), (q, r.solutions, Qg)
        counts.add(len(r))
    assert 8 in counts


def test_fk_is_the_chain_batch_is_the_single_call_and_the_arm_pickles():
    arm = ARMS["offset_b"]
    Q = np.random.default_rng(1).uniform(-np.pi, np.pi, (200, 6))
    T = arm.fk(Q)
    chain = arm.chain()
    for q, t in zip(Q[:50], T):
        np.testing.assert_allclose(chain.fk(q), t, atol=1e-13)
    b = arm.ik_batch(T)
    assert b.solutions.shape == (200, 8, 6) and b.labels[0] == "front/up/+" and b.labels[7] == "back/down/-"
    for i in range(200):
        r = arm.ik(T[i])
        for lab, s in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(b.solutions[i, b.labels.index(lab)], s)
        assert b.valid[i].sum() == len(r)
    a2 = pickle.loads(pickle.dumps(arm))
    assert a2.parameters == arm.parameters
    with pytest.raises(ValueError):
        arm.ik(2.0 * T[0])
    with pytest.raises(ValueError):
        OpwArm.preset("fanuc_unknown")
    with pytest.raises(ValueError):
        OpwArm(c2=0.0)
