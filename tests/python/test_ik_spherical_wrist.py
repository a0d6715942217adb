"""cgakin.ik.SphericalWristArm against EAIK (subproblem decomposition, from the same axes) on
random 6R arms with a spherical wrist, axes at random angles: the solution sets agree; every
answer reproduces the chain's pose; for_chain picks this solver for such an arm (and the OPW
one for the PUMA 560).  The oracle is required: a missing one fails, never skips."""
import pickle

import numpy as np
import pytest
from eaik.IK_HP import HPRobot  # the oracle: a missing one is a failure

from cgakin.ik import SphericalWristArm, for_chain
from cgakin.kinematics import Chain
from test_ik_ur import _gap, _same_set


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _arm(rng, point, s=1.0):
    """A random chain: axes 1, 2 meeting (point) or axes 2, 3 parallel; a random wrist."""
    p1, n1 = rng.uniform(-0.5, 0.5, 3) * s, _unit(rng)
    p2, n2 = (p1 + 0.3 * s * n1 if point else rng.uniform(-0.5, 0.5, 3) * s), _unit(rng)
    p3, n3 = rng.uniform(-0.5, 0.5, 3) * s, (_unit(rng) if point else n2)
    W = (rng.uniform(-0.5, 0.5, 3) + [0, 0, 0.5]) * s
    pts = [p1, p2, p3, W, W, W]
    dirs = [n1, n2, n3, _unit(rng), _unit(rng), _unit(rng)]
    tip = np.eye(4)
    tip[:3, 3] = W + rng.uniform(-0.15, 0.15, 3) * s
    return Chain.from_lines([np.r_[p, n] for p, n in zip(pts, dirs)], tip=tip), pts, dirs, tip


@pytest.mark.parametrize("point", [True, False])
def test_solution_sets_agree_with_eaik_on_random_arms(point):
    rng = np.random.default_rng(8 if point else 9)
    n_pose = 0
    for a in range(4):
        chain, pts, dirs, tip = _arm(rng, point)
        arm = SphericalWristArm(chain)
        assert arm.shoulder == ("point" if point else "planar_elbow")
        # EAIK's product-of-exponentials form: axes H, offsets P between points on them; the tip
        # frame's rotation at home is the identity here.
        P = np.array([pts[0]] + [pts[i] - pts[i - 1] for i in range(1, 6)] + [tip[:3, 3] - pts[5]])
        eaik = HPRobot(np.array(dirs), P)
        for q in rng.uniform(-np.pi, np.pi, (150, 6)):
            T = chain.fk(q)
            r = arm.ik(T)
            if r.reach != "finite":
                continue
            n_pose += 1
            for s in r.solutions:
                np.testing.assert_allclose(chain.fk(s), T, atol=1e-10)
            e = eaik.IK(np.ascontiguousarray(T))
            Qe = np.asarray(e.Q, float).reshape(-1, 6)[~np.asarray(e.is_LS, bool).reshape(-1)]
            assert min(_gap(q, s) for s in r.solutions) < 1e-8
            assert _same_set(r.solutions, Qe, tol=1e-7), (q, r.solutions, Qe)
    assert n_pose > 500


def test_for_chain_picks_it_the_batch_is_the_single_call_and_it_pickles():
    rng = np.random.default_rng(2)
    chain = _arm(rng, True)[0]
    fit = for_chain(chain)
    assert fit.family == "spherical" and fit.mismatch == 0.0 and not fit.polished
    arm = fit.solver
    Q = rng.uniform(-np.pi, np.pi, (50, 6))
    T = chain.fk_batch(Q)
    b = arm.ik_batch(T)
    for i in range(50):
        r = arm.ik(T[i])
        for lab, s in zip(r.labels, r.solutions):
            np.testing.assert_array_equal(b.solutions[i, b.labels.index(lab)], s)
    again = pickle.loads(pickle.dumps(arm))
    np.testing.assert_array_equal(again.ik(T[0]).solutions, arm.ik(T[0]).solutions)
    puma = Chain.from_dh([[0, 0, 0, 0], [0, -np.pi / 2, 0, 0], [0.4318, 0, 0.15005, 0], [0.0203, -np.pi / 2, 0.4318, 0],
                          [0, np.pi / 2, 0, 0], [0, -np.pi / 2, 0, 0]], convention="modified")
    assert for_chain(puma).family == "opw" and SphericalWristArm(puma).shoulder == "point"
    with pytest.raises(ValueError, match="axes 4 and 5 do not meet"):
        SphericalWristArm(Chain.from_dh([[0.3, 0, 0, 0]] * 6))
