"""The grasp loop of section 10 on images rendered by MuJoCo.

The same loop as on our renderer (cgakin.sim.GraspLoop), here on MuJoCo's images of the
paper's set-up (the checkered box, the gripper's markers, MuJoCo's lighting and its
velocity servos).  Truth: MuJoCo's own body poses -- the box's corners from its free
body, the gripper frame from its tool body -- never what the loop measured.

Bounds (the grasp issue's): from 5 random starts (fixed seeds) the loop converges (the
measured circles within 1.5 mm and 0.02 rad, twice) within 30 steps of 0.1 s; the TRUE
errors then are <= 4 mm and <= 0.04 rad, and never diverge (the true distance never rises
more than 5 mm above its start and ends below 5 % of it).  MuJoCo is required: this file
fails without it.
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402,F401  (a missing MuJoCo is a failure, not a skip)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from cgakin.control import StereoHead  # noqa: E402
from cgakin.sim.grasp_sim import box_corners  # noqa: E402
from cgakin.sim_mujoco.grasp import grasp_loop, grasp_sim  # noqa: E402

Q_HEAD = [-0.19, 0.37]
Q_START = np.array([0.3, 0.6, 1.2, 0.0, 0.8])
MAX_STEPS = 30


@pytest.fixture(scope="module")
def sim():
    s = grasp_sim(StereoHead())  # 640 x 480, f = 600 px
    yield s
    s.close()


def circle_of_box(C, idx):
    """The true grasping circle by numpy: circumcentre of x1..x3, lifted halfway to x4."""
    x1, x2, x3, x4 = C[idx]
    a, b = x2 - x1, x3 - x1
    n = np.cross(a, b)
    n /= np.linalg.norm(n)
    cc = x1 + np.linalg.solve(np.array([a, b, n]), [a @ a / 2, b @ b / 2, 0.0])
    h = (x4 - x1) @ n
    return cc + 0.5 * h * n, -np.sign(h) * n


def clear_of_gripper(loop, q, rig):
    """The loop's rule for a clean frame, by numpy: no predicted marker (Arm5.fk at q) within
    clear_px of a prior corner's projection in either image."""
    X = box_corners(loop.box_prior, loop.box_half)[loop._corner_idx]
    G = loop.world_from_arm @ loop.arm.fk(q)
    M = loop.markers_in_tool @ G[:3, :3].T + G[:3, 3]
    return all(np.linalg.norm(c.project(X)[:, None] - c.project(M)[None], axis=2).min() >= loop.clear_px
               for c in (rig.left, rig.right))


@pytest.mark.parametrize("seed", range(5))
def test_grasp_loop_converges_on_mujoco_images(sim, seed):
    rng = np.random.default_rng(seed)
    sim.reset(q_head=Q_HEAD, q_arm=Q_START + rng.uniform(-0.25, 0.25, 5))
    for _ in range(5):  # let the box settle on the floor under gravity
        sim.step([0.0, 0.0], arm_rates=np.zeros(5))
    loop = grasp_loop(sim)
    steps = loop.run(MAX_STEPS)
    assert steps[-1].status == "converged", [(s.status, s.measurement.missing) for s in steps]
    assert all(s.status in ("moving", "converged") for s in steps)
    # the corners' checks reject no good frame: every frame clear of the gripper has them found
    rig = sim.rig()
    clear = [clear_of_gripper(loop, s.q, rig) for s in steps]
    assert sum(clear) >= 3
    assert all(s.measurement.corners == "found" for s, c in zip(steps, clear) if c), \
        [s.measurement.reason for s, c in zip(steps, clear) if c]
    tr = sim.truth()
    T = np.linalg.inv(loop.world_from_arm)
    C = tr["box_corners"] @ T[:3, :3].T + T[:3, 3]
    c, n = circle_of_box(C, loop._corner_idx)
    G = T @ tr["gripper"]  # MuJoCo's gripper body
    assert np.linalg.norm(G[:3, 3] - c) <= 4e-3
    assert np.arccos(np.clip(G[:3, 2] @ n, -1, 1)) <= 0.04
    d = np.array([s.true_distance for s in steps])
    assert d.max() <= d[0] + 5e-3 and d[-1] <= 0.05 * d[0]
