"""The tasks of section 8 on rendered stereo images.

Each task starts from points rendered by the StereoRenderer, found in both images and
triangulated (cgakin.sim.TaskScene), and is scored against the scene's ground truth:
the true points, the true intersection line of the two true planes (cross product and a
linear solve, numpy), the true sphere.  Two tolerances are stated apart:

* against the task's own construction (what the arm was asked to do): every reachable
  waypoint's Arm5.fk hits it to 1e-9 (metres; scaled with the lengths in millimetres);
* against the truth (what the images allowed): the triangulation error of the points,
  <= 1 mm at 0.9 m with f = 600 px and 0.12 m baseline (a 0.05 px centroid error is
  0.5 mm in depth), and the path's distance from the true geometry within 2 mm.

Metres and millimetres: the arm, the head and the scene scaled by 1000.
"""
import numpy as np
import pytest

from cgakin import Arm5, manipulation as mp, vision
from cgakin.control import StereoHead
from cgakin.ik import PanTilt
from cgakin.sim import TaskScene
from cgakin.sim.grasp_sim import yaw_pose

SCALES = [1.0, 1000.0]
Q_HEAD = [-0.19, 0.37]  # the head looking at the arm's workspace
Q0 = np.array([0.0, 0.3, 1.0, 0.0, 0.8])
E2 = np.array([0.0, 1.0, 0.0])


def scene(s):
    K = np.array([[600.0, 0, 319.5], [0, 600.0, 239.5], [0, 0, 1]])
    head = StereoHead(PanTilt(0.30 * s, 0.05 * s), 0.12 * s, vision.Camera(K, image_size=(640, 480)))
    T = yaw_pose(np.array([-0.40, 0.0, 0.90]) * s)
    return TaskScene(head, Q_HEAD, T, ball_radius=0.004 * s)


def arm_at(s):
    return Arm5(0.125 * s, 0.10 * s, 0.20 * s, 0.15 * s, 0.08 * s)


def fk_hits(arm, path, s):
    """Largest distance between fk's tool point and the waypoint, over reachable waypoints."""
    T = arm.fk(path.q[path.reachable])
    return np.abs(T[:, :3, 3] - path.p_t[path.reachable]).max()


@pytest.mark.parametrize("s", SCALES)
def test_touch_a_rendered_point(s):
    ts, arm = scene(s), arm_at(s)
    p = np.array([0.25, 0.1, 0.05]) * s
    obs = ts.observe(p)
    assert obs.found.all() and obs.missing == []
    assert np.linalg.norm(obs.points[0] - p) <= 1e-3 * s  # triangulation vs the true point
    t = mp.touch_point(arm, obs.points[0], Q0)
    assert t.reach != "unreachable" and t.chosen >= 0
    assert t.path.reachable.all()
    np.testing.assert_allclose(t.path.q[0], Q0, atol=1e-12)
    assert np.abs(arm.fk(t.path.q[-1])[:3, 3] - obs.points[0]).max() <= 1e-9 * s
    assert np.linalg.norm(arm.fk(t.path.q[-1])[:3, 3] - p) <= 1e-3 * s


@pytest.mark.parametrize("s", SCALES)
def test_weld_path_on_the_true_intersection_line(s):
    ts, arm = scene(s), arm_at(s)
    A = np.array([[0.2, 0, -0.05], [0.3, 0, -0.05], [0.25, 0, 0.05]]) * s  # the floor y = 0
    B = np.array([[0.25, 0.02, 0.0], [0.25, 0.08, -0.03], [0.25, 0.04, 0.06]]) * s  # the wall x = 0.25
    obs = ts.observe(np.vstack([A, B]))
    assert obs.found.all()
    assert np.linalg.norm(obs.points - np.vstack([A, B]), axis=1).max() <= 1e-3 * s
    gamma = 0.03 * s
    w = mp.weld_path(arm, obs.points[:3], obs.points[3:], gamma=gamma, start=np.array([.25, 0, -.1]) * s,
                     end=np.array([.25, 0, .1]) * s, q_current=Q0, steps=10)
    assert w.status == "ok" and w.path.reachable.all()
    # the true line: the normals' cross product, a point by a linear solve of both plane equations
    na, nb = np.cross(A[1] - A[0], A[2] - A[0]), np.cross(B[1] - B[0], B[2] - B[0])
    u = np.cross(na, nb)
    u /= np.linalg.norm(u)
    x0 = np.linalg.solve(np.array([na, nb, u]), [na @ A[0], nb @ B[0], 0.0])
    foot = w.path.p_t - gamma * E2  # the tool runs gamma above the line (l')
    off = foot - x0 - np.outer((foot - x0) @ u, u)
    assert np.linalg.norm(off, axis=1).max() <= 2e-3 * s  # the path on the TRUE line, vision-limited
    along = (foot - x0) @ u
    assert abs(abs(along[-1] - along[0]) - 0.2 * s) <= 2e-3 * s  # the whole stretch start -> end
    # against its own (triangulated) line: exact
    own = foot - w.point - np.outer((foot - w.point) @ w.direction, w.direction)
    assert np.linalg.norm(own, axis=1).max() <= 1e-9 * s
    assert fk_hits(arm, w.path, s) <= 1e-9 * s


@pytest.mark.parametrize("s", SCALES)
def test_sphere_path_keeps_the_set_distance_from_the_true_sphere(s):
    ts, arm = scene(s), arm_at(s)
    c, r, gamma = np.array([0.22, 0.05, 0.0]) * s, 0.05 * s, 0.02 * s
    dirs = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.577, 0.577, -0.577]])
    X4 = c + r * dirs / np.linalg.norm(dirs, axis=1)[:, None]
    obs = ts.observe(X4)
    assert obs.found.all()
    angles = [[az, 0.6] for az in np.linspace(0, 2 * np.pi, 13)]
    sp = mp.sphere_path(arm, obs.points, gamma=gamma, angles=angles, q_current=Q0)
    assert sp.status == "ok" and sp.path.reachable.all()
    dist_true = np.linalg.norm(sp.path.p_t - c, axis=1) - (r + gamma)
    assert np.abs(dist_true).max() <= 2e-3 * s
    dist_own = np.linalg.norm(sp.path.p_t - sp.center, axis=1) - (sp.radius + gamma)
    assert np.abs(dist_own).max() <= 1e-9 * s
    assert fk_hits(arm, sp.path, s) <= 1e-9 * s
    # the tool points at the centre: the tool axis through p_t and p_2 passes through it
    d = sp.path.p_t - sp.path.p_2
    d /= np.linalg.norm(d, axis=1)[:, None]
    miss = np.linalg.norm(np.cross(sp.center - sp.path.p_t, d), axis=1)
    assert miss.max() <= 1e-9 * s


def test_a_point_not_found_in_one_image_is_reported():
    ts = scene(1.0)
    p = np.array([0.25, 0.1, 0.05])
    left, right = ts.render_point(p)
    obs = ts.observe(np.vstack([p, p]), images=[(left, right), (left, np.zeros_like(right))])
    assert obs.found.tolist() == [True, False]
    assert obs.missing == [(1, "right")]
    assert np.all(np.isnan(obs.points[1])) and np.all(np.isfinite(obs.points[0]))


@pytest.mark.parametrize("name", ["touch", "weld", "sphere"])
def test_task_experiments_write_figures_and_numbers(tmp_path, name):
    import json

    from cgakin.experiments.__main__ import main

    out = tmp_path / name
    assert main([name, "--out", str(out)]) == 0
    assert (out / f"{name}.png").stat().st_size > 10_000
    r = json.loads((out / "results.json").read_text())
    assert r["experiment"] == name and r["path"]["reachable"] == r["path"]["waypoints"]
    assert r["path"]["fk_error_max_m"] <= 1e-9
    bound = {"touch": "final_tool_error_vs_truth_m", "weld": "path_distance_from_true_line_max_m",
             "sphere": "path_distance_error_vs_true_sphere_max_m"}[name]
    assert r[bound] <= 2e-3
    # the task points are rendered by our renderer only: a clear refusal, not a crash
    assert main([name, "--out", str(out), "--sim", "mujoco"]) == 2
