"""Points of a task seen by the head (section 8): rendered, found, triangulated.

The tasks of :mod:`cgakin.manipulation` start from points seen in both images.  A
:class:`TaskScene` renders each point as a small bright ball, one at a time (as a laser
spot shown on each point in turn, so the points' labels are known without matching),
finds the ball's centroid in each image (the pixels brighter than ``level``), and
triangulates; the points come back in the arm's frame, through the arm's placement
``world_from_arm`` in the head frame.  A point not found in one image is reported
(``found`` False, NaN) with the image, not hidden.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import manipulation as mp
from .. import vision

__all__ = ["TaskScene", "Observation", "blob_centroid"]


def blob_centroid(image, level):
    """Intensity-weighted centroid (u, v) of the pixels brighter than level, or None."""
    w = np.asarray(image, float) - level
    w[w < 0] = 0.0
    s = w.sum()
    if s <= 0:
        return None
    vv, uu = np.indices(w.shape)
    return np.array([(w * uu).sum() / s, (w * vv).sum() / s])


@dataclass
class Observation:
    """Points (N,3) in the arm's frame (NaN where not found), ``found`` (N,), ``missing``
    [(index, image)], the pixels ``uv_left``, ``uv_right`` (N,2) and the ray ``gap`` (N,)."""

    points: np.ndarray
    found: np.ndarray
    missing: list
    uv_left: np.ndarray
    uv_right: np.ndarray
    gap: np.ndarray


class TaskScene:
    """The head (a :class:`cgakin.control.StereoHead` at joints q_head) watching points of a
    task; world_from_arm (4,4) the arm's base in the head frame; ball_radius (m), level
    (grey) of the segmentation, blur_sigma (px) and noise_sigma (grey) of the renderer."""

    def __init__(self, head, q_head, world_from_arm, *, ball_radius=0.004, level=120.0, blur_sigma=0.5,
                 noise_sigma=1.0, seed=0):
        self.head, self.q_head = head, np.asarray(q_head, float)
        self.world_from_arm = np.asarray(world_from_arm, float)
        if self.world_from_arm.shape != (4, 4):
            raise ValueError(f"world_from_arm: expected (4,4), got {self.world_from_arm.shape}")
        self.rig = head.rig(self.q_head)
        self.ball_radius, self.level = float(ball_radius), float(level)
        self.blur_sigma, self.noise_sigma, self.seed = float(blur_sigma), float(noise_sigma), int(seed)
        self._renderer = vision.StereoRenderer(self.rig)

    def to_head(self, points_arm) -> np.ndarray:
        """Points (N,3) of the arm's frame in the head's (world) frame."""
        P = np.asarray(points_arm, float).reshape(-1, 3)
        T = self.world_from_arm
        return P @ T[:3, :3].T + T[:3, 3]

    def render_point(self, p_arm, frame=0):
        """The stereo pair (left, right) with one ball at p_arm (3,) (arm frame)."""
        s = vision.Scene()
        s.set_background(False)
        s.add_ball(center=self.to_head(p_arm)[0], radius=self.ball_radius, color=(250, 250, 250))
        left, right, _ = self._renderer.render(s, blur_sigma=self.blur_sigma, noise_sigma=self.noise_sigma,
                                               seed=self.seed + 2 * frame)
        return left, right

    def observe(self, points_arm, images=None) -> Observation:
        """Render each point alone (or take `images`, a list of (left, right) pairs), find it in
        both images and triangulate.  Returns an :class:`Observation` in the arm's frame."""
        P = np.asarray(points_arm, float).reshape(-1, 3)
        n = len(P)
        uvl, uvr = np.full((n, 2), np.nan), np.full((n, 2), np.nan)
        missing = []
        for i in range(n):
            left, right = images[i] if images is not None else self.render_point(P[i], i)
            for name, img, out in (("left", left, uvl), ("right", right, uvr)):
                c = blob_centroid(img, self.level)
                if c is None:
                    missing.append((i, name))
                else:
                    out[i] = c
        found = np.all(np.isfinite(uvl), 1) & np.all(np.isfinite(uvr), 1)
        X, gap = np.full((n, 3), np.nan), np.full(n, np.nan)
        if found.any():
            Xf, gf, st = mp.triangulate_targets(self.rig, uvl[found], uvr[found], np.linalg.inv(self.world_from_arm))
            idx = np.flatnonzero(found)
            for k, i in enumerate(idx):
                if st[k] == 0:
                    X[i], gap[i] = Xf[k], gf[k]
                else:
                    found[i] = False
                    missing.append((int(i), "triangulation"))
        return Observation(X, found, missing, uvl, uvr, gap)
