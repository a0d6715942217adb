"""Small heads and scenes for the fast simulation tests."""
import numpy as np

from cgakin import vision
from cgakin.control import StereoHead


def small_head(scale=0.25, baseline=0.12):
    """The default head (f = 600 px, 640 x 480) with its camera scaled: 160 x 120, f = 150 px."""
    w, h = int(round(640 * scale)), int(round(480 * scale))
    f = 600.0 * scale
    K = np.array([[f, 0.0, (w - 1) / 2], [0.0, f, (h - 1) / 2], [0.0, 0.0, 1.0]])
    return StereoHead(baseline=baseline, camera=vision.Camera(K, image_size=(w, h)))


#: the cameras' centre p2 of the default PanTilt (h = 0.30, d2 = 0.05) at home
P2 = np.array([0.0, 0.35, 0.0])
