"""The features of the visual-servoing loops: four dark dots on a white plate, found in images.

What a ViSP user does with ``vpDot2`` and ``vpFeatureBuilder``, on rendered images:

* :class:`DotTarget` -- the plate's geometry: four dot centres in the target frame (z = 0, the
  plate's normal +z pointing away from the camera that looks at it) and the dots' radii.  The
  radii differ (8, 10, 12, 14 mm by default), so that the first image can be put in the target's
  order by the dots' areas without clicking (ViSP users click them);
* :func:`find_dots` -- the dark blobs of a grey image: threshold, connected components (numpy,
  4-neighbour label propagation inside the mask's bounding box), the centroid of each component
  and its one-pixel rim weighted by the darkness below the local plate level (the ink coverage of
  an anti-aliased dot: within 0.25 px of the projected disc centre on rendered images); components
  touching the image border are dropped (their centroid would be biased);
* :class:`DotTracker` -- the dots in the target's order over a sequence: the first image by area
  rank, then each dot to the nearest blob of its position predicted by its last displacement
  (``vpDot2::track``); a dot with no blob within ``gate`` px is not visible;
* :func:`dot_pose` -- the target's pose in the camera (object -> camera 4x4) from the four dots by
  PnP (:func:`cgakin.vision.target_pose`), the depth source of the loops.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import vision

__all__ = ["DotTarget", "find_dots", "DotTracker", "dot_pose", "normalized", "pixels"]


def _square(side=0.08):
    h = side / 2
    # target frame: x right, y down as seen by a camera looking along +z (the OpenCV frame)
    return np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]])


@dataclass
class DotTarget:
    """Four dots on a plate: centres (4,3) m in the target frame (z = 0), radii (4,) m, the
    plate's half size (m).  The camera faces the plate from its -z side."""

    centres: np.ndarray = field(default_factory=_square)
    radii: np.ndarray = field(default_factory=lambda: np.array([0.008, 0.010, 0.012, 0.014]))
    plate_half: float = 0.09

    def __post_init__(self):
        self.centres = np.asarray(self.centres, float)
        self.radii = np.asarray(self.radii, float)
        if self.centres.ndim != 2 or self.centres.shape[1] != 3 or len(self.centres) < 4:
            raise ValueError(f"centres: expected (n >= 4, 3) dot centres, got shape {self.centres.shape}")
        if self.radii.shape != (len(self.centres),) or not np.all(self.radii > 0):
            raise ValueError(f"radii: expected {len(self.centres)} radii > 0, got {self.radii}")
        if len(set(np.round(self.radii, 9))) != len(self.radii):
            raise ValueError(f"radii: expected distinct radii (the first image is ordered by area), got {self.radii}")
        if not np.allclose(self.centres[:, 2], 0.0):
            raise ValueError("centres: expected the dots on the plate z = 0")

    def points_in(self, T) -> np.ndarray:
        """The dot centres in the frame of T (4x4, target -> that frame)."""
        T = np.asarray(T, float)
        return self.centres @ T[:3, :3].T + T[:3, 3]


def _labels(mask):
    """Connected components (4-neighbour) of a boolean mask: int labels, -1 outside.  Each mask
    pixel takes the smallest index of its component by repeated minimum with its neighbours."""
    big = np.iinfo(np.int64).max
    lab = np.where(mask, np.arange(mask.size, dtype=np.int64).reshape(mask.shape), big)
    while True:
        m = lab.copy()
        m[1:] = np.minimum(m[1:], lab[:-1])
        m[:-1] = np.minimum(m[:-1], lab[1:])
        m[:, 1:] = np.minimum(m[:, 1:], lab[:, :-1])
        m[:, :-1] = np.minimum(m[:, :-1], lab[:, 1:])
        m = np.where(mask, m, big)
        if np.array_equal(m, lab):
            return np.where(mask, lab, -1)
        lab = m


def _dilate(m):
    d = m.copy()
    d[1:] |= m[:-1]
    d[:-1] |= m[1:]
    d[:, 1:] |= m[:, :-1]
    d[:, :-1] |= m[:, 1:]
    return d


def _weighted_centroid(g, rr, cc):
    """The centroid of one blob weighted by its darkness below the local plate level: the blob
    dilated by a pixel (its rim), weights ``level - I`` (>= 0), the level the median grey of the
    window around it outside the blob dilated by two.  For an anti-aliased dark disc the weights
    are the pixels' ink coverage, whose centroid is the disc's centre."""
    r0, r1 = max(rr.min() - 3, 0), min(rr.max() + 4, g.shape[0])
    c0, c1 = max(cc.min() - 3, 0), min(cc.max() + 4, g.shape[1])
    win = g[r0:r1, c0:c1].astype(float)
    m = np.zeros(win.shape, bool)
    m[rr - r0, cc - c0] = True
    d1 = _dilate(m)
    d2 = _dilate(d1)
    level = float(np.median(win[~d2])) if (~d2).any() else float(win.max())
    w = np.where(d1, np.clip(level - win, 0.0, None), 0.0)
    y, x = np.mgrid[r0:r1, c0:c1]
    return [float((w * x).sum() / w.sum()), float((w * y).sum() / w.sum())]


def find_dots(grey, threshold=110.0, min_pixels=6):
    """The dark blobs of `grey` (H, W) uint8: (centroids (m, 2) px in OpenCV's convention, the
    centre of the top-left pixel at (0, 0); areas (m,) px), largest first.  A blob is a
    4-connected component of ``grey < threshold`` with at least `min_pixels` pixels that does
    not touch the image border; its centroid is weighted by its darkness (see the module doc)."""
    g = np.asarray(grey)
    if g.ndim != 2 or g.size == 0:
        raise ValueError(f"grey: expected a (H, W) image, got shape {g.shape}")
    if not (0 < float(threshold) <= 255 and int(min_pixels) >= 1):
        raise ValueError(f"threshold in (0, 255] and min_pixels >= 1 expected, got {threshold}, {min_pixels}")
    mask = g < threshold
    if not mask.any():
        return np.zeros((0, 2)), np.zeros(0)
    rows, cols = np.nonzero(mask)
    r0, r1, c0, c1 = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
    lab = _labels(mask[r0:r1, c0:c1])
    H, W = g.shape
    cents, areas = [], []
    for k in np.unique(lab[lab >= 0]):
        rr, cc = np.nonzero(lab == k)
        if len(rr) < min_pixels:
            continue
        rr, cc = rr + r0, cc + c0
        if rr.min() == 0 or cc.min() == 0 or rr.max() == H - 1 or cc.max() == W - 1:
            continue
        cents.append(_weighted_centroid(g, rr, cc))
        areas.append(float(len(rr)))
    if not cents:
        return np.zeros((0, 2)), np.zeros(0)
    order = np.argsort(areas)[::-1]
    return np.asarray(cents)[order], np.asarray(areas)[order]


class DotTracker:
    """The dots of a :class:`DotTarget` in its order over an image sequence (see the module doc).

    threshold, min_pixels: of :func:`find_dots`; gate (px): the largest jump of a dot between two
    images from its predicted position.  :meth:`update` returns (uv (n, 2) px, NaN where not
    visible; visible (n,) bool)."""

    def __init__(self, target: DotTarget, threshold=110.0, min_pixels=6, gate=25.0):
        self.target, self.threshold, self.min_pixels = target, float(threshold), int(min_pixels)
        if not float(gate) > 0:
            raise ValueError(f"gate: expected a distance > 0 px, got {gate}")
        self.gate = float(gate)
        self.reset()

    def reset(self):
        """Forget the dots: the next image is ordered by area again."""
        n = len(self.target.radii)
        self._uv, self._vel = np.full((n, 2), np.nan), np.zeros((n, 2))

    def _first(self, cents, areas):
        n = len(self.target.radii)
        if len(cents) < n:
            return np.full((n, 2), np.nan)
        # the n largest blobs, smallest area to the smallest radius
        keep = np.argsort(areas[:n])
        by_radius = np.argsort(self.target.radii)
        uv = np.full((n, 2), np.nan)
        uv[by_radius] = cents[:n][keep]
        return uv

    def update(self, grey):
        """(uv (n, 2), visible (n,)) of the dots in `grey`."""
        cents, areas = find_dots(grey, self.threshold, self.min_pixels)
        if not np.any(np.isfinite(self._uv[:, 0])):
            uv = self._first(cents, areas)
        else:
            uv = np.full_like(self._uv, np.nan)
            pred = self._uv + self._vel
            taken = set()
            for i in np.argsort(self.target.radii)[::-1]:   # the large dots first
                if not np.isfinite(pred[i, 0]) or len(cents) == 0:
                    continue
                d = np.linalg.norm(cents - pred[i], axis=1)
                d[list(taken)] = np.inf
                j = int(np.argmin(d))
                if d[j] <= self.gate:
                    uv[i] = cents[j]
                    taken.add(j)
        vis = np.isfinite(uv[:, 0])
        self._vel = np.where(vis[:, None] & np.isfinite(self._uv), uv - self._uv, 0.0)
        self._uv = np.where(vis[:, None], uv, self._uv)
        return uv, vis


def normalized(camera, uv) -> np.ndarray:
    """Normalized image coordinates ((u - cx) / fx, (v - cy) / fy) of pixels uv (n, 2) of an
    undistorted camera (NaN rows stay NaN)."""
    K = np.asarray(camera.K, float)
    uv = np.asarray(uv, float)
    return np.column_stack([(uv[:, 0] - K[0, 2]) / K[0, 0], (uv[:, 1] - K[1, 2]) / K[1, 1]])


def pixels(camera, x) -> np.ndarray:
    """Pixels of normalized image coordinates x (n, 2): the inverse of :func:`normalized`."""
    K = np.asarray(camera.K, float)
    x = np.asarray(x, float)
    return np.column_stack([K[0, 0] * x[:, 0] + K[0, 2], K[1, 1] * x[:, 1] + K[1, 2]])


def dot_pose(camera, target: DotTarget, uv, visible):
    """The target's pose in the camera (object -> camera, 4x4) by PnP on the dots
    (:func:`cgakin.vision.target_pose`: SQPnP, then Levenberg-Marquardt on the reprojection
    error), or None when a dot is not visible or the pose is not 'ok'."""
    visible = np.asarray(visible, bool)
    if not visible.all():
        return None
    r = vision.target_pose(camera, target.centres, np.asarray(uv, float))
    return np.asarray(r.pose, float) if r.ok else None
