"""The threaded batch forms of the 6R and 7R arms: the answers with 2 threads (and one per
core) are bit for bit those of one thread, a bad pose anywhere in the batch raises the error
of the first bad one, and a negative thread count is refused."""
import numpy as np
import pytest

from cgakin.ik import OpwArm, SphericalWristArm, SrsArm, UrArm


def _arms():
    opw = OpwArm.preset("kuka_kr6_r700")
    return {"ur5": (UrArm.preset("ur5"), 6), "kr6": (opw, 6), "iiwa14": (SrsArm.preset("iiwa14"), 7),
            "spherical": (SphericalWristArm(opw.chain()), 6)}


@pytest.mark.parametrize("name", ["ur5", "kr6", "iiwa14", "spherical"])
def test_threads_give_the_same_answers(name):
    arm, dof = _arms()[name]
    Q = np.random.default_rng(3).uniform(-np.pi, np.pi, (5000, dof))
    T = arm.fk(Q)
    one = arm.ik_batch(T, threads=1)
    for t in (2, 0):
        many = arm.ik_batch(T, threads=t)
        np.testing.assert_array_equal(many.solutions, one.solutions)
        np.testing.assert_array_equal(many.valid, one.valid)
        np.testing.assert_array_equal(many.reach_code, one.reach_code)
    bad = T.copy()
    bad[3000] *= 2.0  # a scaled pose in the second thread's half
    bad[4500] *= 3.0
    with pytest.raises(ValueError, match="not a pose"):
        arm.ik_batch(bad, threads=2)
    with pytest.raises(ValueError, match="threads"):
        arm.ik_batch(T, threads=-1)
