"""The touch task (section 8.1) and the capability maps with the 6R and 7R closed-form
solvers: every touch answer is checked by forward kinematics (the tool point and its z
axis), the closed-form capability map of a UR5 against the numerical one of its chain (every
pose the damped least squares reaches within the limits, the closed form reaches too), and
the SRS map's exact arm-angle test against a sampled one."""
from pathlib import Path

import numpy as np
import pytest

import cgakin.manipulation as mp
from cgakin.ik import SrsArm, UrArm, for_chain
from cgakin.kinematics import Chain
from cgakin.workspace import capability_map

ROBOTS = Path(__file__).resolve().parents[2] / "data" / "robots"
PI6 = (np.full(6, -np.pi), np.full(6, np.pi))


def _arms(scale):
    ur = UrArm(*(scale * np.array(list(UrArm.preset("ur5").parameters.values()))))
    srs = SrsArm(*(scale * np.array(list(SrsArm.preset("iiwa14").parameters.values()))))
    kr6 = for_chain(Chain.from_urdf(str(ROBOTS / "kuka_kr6_r700.urdf"), tip="tool0"))
    return {"ur5": (ur, np.array([0, -1.5, 1.5, -1.5, -1.5, 0.0])),
            "iiwa14": (srs, np.array([0, 0.5, 0, -1.2, 0, 0.8, 0.0])),
            "kr6 urdf": (kr6, np.array([0, -1.2, 1.4, 0, 0.6, 0.0]))}


@pytest.mark.parametrize("name, scale", [("ur5", 1.0), ("ur5", 1000.0), ("iiwa14", 1.0), ("iiwa14", 1000.0),
                                         ("kr6 urdf", 1.0)])
def test_touch_point_reaches_the_point_along_the_approach(name, scale):
    """12 random points (m and mm): the chosen answer and every returned branch put the tool
    on the point with its z axis down (fk, 1e-10 of the arm's size); the path runs from
    q_current to the goal; a far point is unreachable with no goal."""
    arm, q0 = _arms(scale)[name]
    rng = np.random.default_rng(4)
    done = 0
    for _ in range(12):
        p = scale * rng.uniform([-0.5, -0.5, 0.0], [0.5, 0.5, 0.5])
        t = mp.touch_point(arm, p, q0, steps=10, approach=(0.0, 0.0, -1.0))
        if t.chosen < 0:
            assert t.reach == "unreachable" or not t.within_limits.any()
            continue
        done += 1
        T = arm.fk(t.q_goal)
        np.testing.assert_allclose(T[:3, 3], p, atol=1e-10 * scale)
        np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-10)
        np.testing.assert_allclose(t.path.q[0], q0)
        np.testing.assert_allclose(t.path.q[-1], t.q_goal)
        np.testing.assert_allclose(arm.fk(t.path.q[-1])[:3, 3], p, atol=1e-10 * scale)
        for s in t.solutions:
            np.testing.assert_allclose(arm.fk(s)[:3, 3], p, atol=1e-10 * scale)
    assert done >= 4
    far = mp.touch_point(arm, [5.0 * scale, 0, 0], q0)
    assert far.chosen == -1 and far.reach == "unreachable" and np.all(np.isnan(far.q_goal))
    with pytest.raises(ValueError):
        mp.touch_point(arm, [0.3, 0.1, 0.2], q0, approach=(0, 0, 0))
    with pytest.raises(ValueError):
        mp.touch_point(arm, [0.3, 0.1, 0.2], q0[:3])


def test_ur5_capability_map_contains_every_pose_the_numerical_ik_reaches():
    arm = UrArm.preset("ur5", limits=PI6)
    bounds, voxel = [(-0.9, -0.9, -0.3), (0.9, 0.9, 0.9)], 0.45
    closed = capability_map(arm, bounds, voxel, directions=8, progress=False)
    numeric = capability_map(arm.chain(), bounds, voxel, directions=8, progress=False,
                             ik_options=dict(max_attempts=4, max_iterations=60))
    assert closed.method == "closed-form" and numeric.method == "numerical"
    assert np.all(closed.reached >= numeric.reached)
    assert closed.reached.sum() > 0 and closed.reached.sum() >= numeric.reached.sum()
    assert sum(closed.ik_counts.values()) == closed.reached.size * 8


def test_srs_capability_map_uses_the_exact_arm_angle_intervals():
    arm = SrsArm.preset("iiwa14")
    bounds, voxel = [(-0.8, -0.8, 0.0), (0.8, 0.8, 1.2)], 0.4
    exact = capability_map(arm, bounds, voxel, directions=6, progress=False)
    c = exact.centres().reshape(-1, 3)
    from cgakin.workspace import _directions, _frames

    frames = _frames(_directions(6), 1)
    sampled = np.zeros(len(c), int)
    for i, x in enumerate(c):
        P = np.zeros((len(frames), 4, 4))
        P[:, :3, :3], P[:, :3, 3], P[:, 3, 3] = frames, x, 1
        ok = np.zeros(len(frames), bool)
        for psi in np.linspace(-np.pi, np.pi, 24, endpoint=False):
            b = arm.ik_batch(P, psi)
            ok |= (b.valid & b.within_limits).any(axis=1)
        sampled[i] = ok.sum()
    assert np.all(exact.reached.reshape(-1) >= sampled) and exact.reached.sum() > 0
