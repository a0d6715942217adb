"""cgakin.sim: the Simulator interface, target paths and the RendererSim backend.

Truths: closed-form projections of the head's geometry (pan about +y through
the origin, the cameras at +-b/2 along the head's x axis), the centroid of
the bright pixels of the rendered images, finite differences of the paths,
and a second, independent backend (numpy-drawn discs) run through the same
closed loop to show that a backend drops in behind the interface.
"""
import math

import numpy as np
import pytest

from cgakin import sim as S
from cgakin.control import PanTiltController
from cgakin.sim.loop import ClosedLoop

from _sim_support import P2, small_head


# -- paths ---------------------------------------------------------------------

@pytest.mark.parametrize("scale", [1.0, 1e-3])  # the same shapes in metres and a thousand times smaller
def test_paths_geometry_and_velocity(scale):
    c = np.array([0.1, 0.35, 1.2]) * scale
    circ = S.Circle(c, 0.15 * scale, 4.0)
    eight = S.FigureEight(c, (0.2 * scale, 0.1 * scale), 6.0)
    for t in np.linspace(0, 8, 33):
        p = circ.position(t)
        assert abs(np.linalg.norm(p - c) - 0.15 * scale) < 1e-12 * scale
        assert abs(p[2] - c[2]) < 1e-15 * scale + 1e-15  # in the plane z = c_z (normal +z)
        for path in (circ, eight):
            h = 1e-6
            fd = (path.position(t + h) - path.position(t - h)) / (2 * h)
            assert np.allclose(path.velocity(t), fd, rtol=1e-6, atol=1e-9 * scale)
    # periodic, and the figure eight crosses its centre twice a period
    assert np.allclose(circ.position(1.3), circ.position(5.3), atol=1e-12)
    assert np.allclose(eight.position(0.0), c) and np.allclose(eight.position(3.0), c, atol=1e-12)
    assert np.allclose(eight.position(1.5), c + [0.2 * scale, 0, 0], atol=1e-12)  # a quarter: +a along x
    st = S.StaticPoint([1, 2, 3])
    assert np.array_equal(st.position(7.0), [1, 2, 3]) and np.array_equal(st.velocity(1.0), np.zeros(3))


def test_paths_bad_input():
    with pytest.raises(ValueError, match="radius"):
        S.Circle([0, 0, 1], -1.0, 4.0)
    with pytest.raises(ValueError, match="period"):
        S.FigureEight([0, 0, 1], (0.2, 0.1), 0.0)
    with pytest.raises(ValueError, match=r"\(3,\)"):
        S.StaticPoint([1, 2])
    with pytest.raises(ValueError, match="finite"):
        S.StaticPoint([np.nan, 0, 1])


# -- RendererSim ---------------------------------------------------------------

def bright_centroid(img, level=200):
    v, u = np.nonzero(img > level)
    return np.array([u.mean(), v.mean()]) if len(u) else None


@pytest.mark.parametrize("pan,tilt", [(0.0, 0.0), (0.4, 0.0), (-0.3, 0.25)])
def test_renderer_sim_projects_a_fixated_ball_where_the_geometry_says(pan, tilt):
    """A ball on the optical axis at depth d appears at (cx +- f b / (2 d), cy):
    the truth and the rendered pixels agree with that closed form at any (pan, tilt)."""
    head = small_head()
    f, cx, cy, b, d = 150.0, 79.5, 59.5, 0.12, 1.1
    # the optical axis at (pan, tilt): pan about +y, tilt about the pan-rotated x axis through p1, looking down
    p1 = np.array([0.0, 0.30, 0.0])
    axis = np.array([math.sin(pan) * math.cos(tilt), -math.sin(tilt), math.cos(pan) * math.cos(tilt)])
    centre = p1 + 0.05 * np.array([math.sin(pan) * math.sin(tilt), math.cos(tilt), math.cos(pan) * math.sin(tilt)])
    target = centre + d * axis
    sim = S.RendererSim(head, S.StaticPoint(target), wall="checker", noise_sigma=0.0, blur_sigma=0.0)
    sim.reset([pan, tilt])
    tr = sim.truth()
    assert np.allclose(tr["target"], target)
    # the head camera's x axis is "right" (-e1 at home): the left camera sits at -b/2 along it,
    # so the target is b/2 to its right: u = cx + f b / (2 d)
    assert np.allclose(tr["uv_left"], [cx + f * b / (2 * d), cy], atol=1e-9)
    assert np.allclose(tr["uv_right"], [cx - f * b / (2 * d), cy], atol=1e-9)
    assert tr["visible"].tolist() == [True, True] and np.allclose(tr["q_head"], [pan, tilt])
    left, right = sim.render()
    assert left.shape == (120, 160) and left.dtype == np.uint8 and right.shape == (120, 160)
    for img, uv in ((left, tr["uv_left"]), (right, tr["uv_right"])):
        c = bright_centroid(img)
        assert c is not None and np.linalg.norm(c - uv) < 0.3, (c, uv)


def test_renderer_sim_step_applies_rate_and_joint_limits_and_moves_the_target():
    head = small_head()
    path = S.Circle(P2 + [0, 0, 1.2], 0.1, 2.0)
    sim = S.RendererSim(head, path, rate_limit=(1.0, 0.5), joint_limits=([-0.6, -0.3], [0.6, 0.3]))
    sim.reset([0.1, -0.1], t=0.5)
    assert sim.t == 0.5 and np.allclose(sim.truth()["target"], path.position(0.5))
    sim.step([0.4, 0.2], 0.1)  # within the limits: Euler
    assert np.allclose(sim.q_head, [0.14, -0.08]) and math.isclose(sim.t, 0.6)
    assert np.allclose(sim.truth()["target"], path.position(0.6))
    sim.step([10.0, -10.0], 0.1)  # clipped to the rate limits
    assert np.allclose(sim.q_head, [0.24, -0.13])
    for _ in range(20):
        sim.step([10.0, 10.0], 0.1)  # clipped to the joint limits
    assert np.allclose(sim.q_head, [0.6, 0.3])
    assert np.allclose(sim.rig().left.center.ravel(), head.rig(sim.q_head).left.center.ravel())
    # the q_head property is a copy
    q = sim.q_head
    q[0] = 9
    assert sim.q_head[0] == 0.6
    sim.reset()
    assert np.array_equal(sim.q_head, [0, 0]) and sim.t == 0.0


def test_renderer_sim_reports_a_target_out_of_view():
    sim = S.RendererSim(small_head(), S.StaticPoint(P2 + [3.0, 0.0, 1.0]))  # 72 deg to the side
    tr = sim.truth()
    assert tr["visible"].tolist() == [False, False]
    sim = S.RendererSim(small_head(), S.StaticPoint(P2 + [0.0, 0.0, -1.0]))  # behind the head
    tr = sim.truth()
    assert tr["visible"].tolist() == [False, False] and np.all(np.isnan(tr["uv_left"]))


def test_renderer_sim_bad_input():
    sim = S.RendererSim(small_head())
    with pytest.raises(ValueError, match=r"\(2,\)"):
        sim.step([0.1, 0.2, 0.3], 0.1)
    with pytest.raises(ValueError, match="finite"):
        sim.step([np.nan, 0.0], 0.1)
    with pytest.raises(ValueError, match="dt"):
        sim.step([0.0, 0.0], 0.0)
    with pytest.raises(ValueError, match="q_head"):
        sim.reset([0.0])
    with pytest.raises(ValueError, match="wall"):
        S.RendererSim(small_head(), wall="bricks")
    with pytest.raises(ValueError, match="TargetPath"):
        S.RendererSim(small_head(), target=(0, 0, 1))
    with pytest.raises(TypeError):
        S.Simulator()  # abstract


# -- a second backend behind the same interface --------------------------------

class DiscSim(S.Simulator):
    """A minimal backend written only against the interface: a uniform grey
    image with the target drawn as a bright disc (numpy), no renderer."""

    def __init__(self, head, target, radius_px=4.0):
        self.head, self.target, self.radius_px = head, target, radius_px
        self.reset()

    def reset(self, q_head=None, t=0.0):
        self._q = np.zeros(2) if q_head is None else np.asarray(q_head, float).copy()
        self._t = float(t)

    @property
    def q_head(self):
        return self._q.copy()

    @property
    def t(self):
        return self._t

    def render(self):
        rig = self.rig()
        w, h = self.head.camera.image_size
        v, u = np.mgrid[0:h, 0:w]
        out = []
        for cam in (rig.left, rig.right):
            c = cam.project(self.target.position(self._t)[None])[0]
            out.append(np.where((u - c[0]) ** 2 + (v - c[1]) ** 2 <= self.radius_px ** 2, 240, 90).astype(np.uint8))
        return out[0], out[1]

    def step(self, head_rates, dt):
        self._q = self.integrate(self._q, head_rates, dt)
        self._t += dt

    def truth(self):
        p = self.target.position(self._t)
        rig = self.rig()
        return {"target": p, "uv_left": rig.left.project(p[None])[0], "uv_right": rig.right.project(p[None])[0],
                "visible": np.array([True, True]), "q_head": self.q_head, "t": self._t}


def test_a_backend_drops_in_behind_the_interface():
    head = small_head()
    target = S.StaticPoint(P2 + [0.12, 0.08, 1.0])
    h = ClosedLoop(DiscSim(head, target), PanTiltController(head, gain=8.0), dt=0.04, dof=3).run(30)
    e = h.pixel_error.max(axis=1)
    assert e[0] > 10 and e[-1] < 1.0, e[[0, -1]]
    assert h.found.all() and set(h.status) <= {"tracking", "saturated"}
