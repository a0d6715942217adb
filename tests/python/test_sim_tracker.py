"""The tracker the closed loop runs (cgakin.vision.CentroidTracker options),
on frames of the simulator: a bright ball in front of a textured, checkered
wall, against the true projection of the ball's centre; and against a numpy
re-implementation of the same definitions."""
import numpy as np
import pytest

from cgakin import sim as S
from cgakin import vision as cv
from cgakin.control import StereoHead

P2 = np.array([0.0, 0.35, 0.0])


def numpy_centroid(img, background, threshold, weighting, signed):
    d = img.astype(float) - background
    if not signed:
        d = np.abs(d)
    m = d > threshold
    w = m.astype(float) if weighting == "mask" else np.where(m, d, 0.0)
    v, u = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    return (w * u).sum() / w.sum(), (w * v).sum() / w.sum(), np.where(m, d, 0.0).sum(), int(m.sum())


@pytest.mark.parametrize("weighting", ["mask", "difference"])
def test_options_match_a_numpy_reimplementation(weighting):
    sim = S.RendererSim(StereoHead(), S.StaticPoint(P2 + [0.1, 0.05, 1.0]))
    img, _ = sim.render()
    # level background: I - 170 where above 25
    t = cv.CentroidTracker(threshold=25, min_mass=0, weighting=weighting, background="level", level=170)
    c = t.update(img)
    u, v, mass, n = numpy_centroid(img, 170.0, 25, weighting, signed=True)
    assert c and abs(c.u - u) < 1e-9 and abs(c.v - v) < 1e-9 and abs(c.mass - mass) < 1e-6 and c.pixels == n
    assert t.weighting == weighting and t.background_model == "level" and t.level == 170 and t.frames_in_background == 0
    # running mean of 3 frames of the wall alone, then the ball
    sim.target = S.StaticPoint(P2 + [0, 0, -1.0])  # behind the head: not drawn
    bg = [sim.render()[0] for _ in range(3)]
    t = cv.CentroidTracker(n=3, threshold=25, min_mass=0, weighting=weighting)
    for b in bg:
        t.update(b)
    c = t.update(img)
    u, v, mass, n = numpy_centroid(img, np.mean(bg, axis=0), 25, weighting, signed=False)
    assert c and abs(c.u - u) < 1e-9 and abs(c.v - v) < 1e-9 and abs(c.mass - mass) < 1e-6 and c.pixels == n
    assert t.background_model == "mean"


def test_default_weighting_is_the_closer_one_on_the_checkered_wall():
    """Chosen by this measurement: against a clean background (the wall alone),
    the |I - mean| weights pull the centroid toward the texture behind the ball;
    the mask's do not."""
    head = StereoHead()
    sim = S.RendererSim(head, S.StaticPoint(P2 + [0, 0, -1.0]))
    bg = [sim.render()[0] for _ in range(10)]
    rng = np.random.default_rng(4)
    err = {"mask": [], "difference": [], "level": []}
    for _ in range(12):
        sim.target = S.StaticPoint(P2 + [rng.uniform(-0.25, 0.25), rng.uniform(-0.2, 0.2), rng.uniform(0.8, 1.2)])
        img, _ = sim.render()
        uv = sim.truth()["uv_left"]
        for name in err:
            if name == "level":
                t = cv.CentroidTracker(threshold=25, min_mass=300, background="level", level=170)
            else:
                t = cv.CentroidTracker(n=10, threshold=25, min_mass=300, weighting=name)
                for b in bg:
                    t.update(b)
            c = t.update(img)
            assert c, name
            err[name].append(np.hypot(c.u - uv[0], c.v - uv[1]))
    mean = {k: float(np.mean(v)) for k, v in err.items()}
    assert cv.CentroidTracker().weighting == "mask"
    assert mean["mask"] < 0.2 and max(err["mask"]) < 0.4, mean
    assert mean["difference"] > 2 * mean["mask"], mean
    assert mean["level"] < 0.2 and max(err["level"]) < 0.4, mean


def test_level_background_follows_the_ball_while_the_head_moves():
    """The loop's tracker: no memory, so the head's motion does not matter."""
    head = StereoHead()
    p = P2 + [0.05, -0.03, 1.0]
    sim = S.RendererSim(head, S.StaticPoint(p))
    t = cv.CentroidTracker(threshold=25, min_mass=300, background="level", level=170)
    mean = cv.CentroidTracker(n=10, threshold=25, min_mass=300)
    worst = 0.0
    for k in range(10):
        img, _ = sim.render()
        c = t.update(img)
        assert c, k
        worst = max(worst, float(np.hypot(*(np.array([c.u, c.v]) - sim.truth()["uv_left"]))))
        mean.reset()  # section 9.5: the head moved
        assert not mean.update(img)
        sim.step([0.5, -0.3], 0.04)
    assert worst < 0.3


def test_tracker_option_errors():
    with pytest.raises(ValueError, match="weighting"):
        cv.CentroidTracker(weighting="gauss")
    with pytest.raises(ValueError, match="background"):
        cv.CentroidTracker(background="median")
    with pytest.raises(ValueError, match="level"):
        cv.CentroidTracker(background="level", level=300)
    with pytest.raises(ValueError, match="weighting"):
        cv.StereoCentroidTracker(StereoHead().rig(np.zeros(2)), weighting="x")
