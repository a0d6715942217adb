"""cgakin.sim: simulated scenes for the closed loop of section 9.5-9.6.

* :class:`Simulator` -- the interface: a scene and the head's state; renders
  the stereo pair, applies joint rates, reports the ground truth.
* :class:`RendererSim` -- the backend on the project's StereoRenderer: a
  bright ball in front of a textured, checkered wall.
* target paths :class:`StaticPoint`, :class:`Circle`, :class:`FigureEight`.
"""
from .base import Simulator
from .paths import Circle, FigureEight, StaticPoint, TargetPath
from .renderer_sim import RendererSim

__all__ = ["Simulator", "RendererSim", "TargetPath", "StaticPoint", "Circle", "FigureEight"]
