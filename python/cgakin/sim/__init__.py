"""cgakin.sim: simulated scenes for the closed loop of section 9.5-9.6.

* :class:`Simulator` -- the interface: a scene and the head's state; renders
  the stereo pair, applies joint rates, reports the ground truth.
* :class:`RendererSim` -- the backend on the project's StereoRenderer: a
  bright ball in front of a textured, checkered wall.
* target paths :class:`StaticPoint`, :class:`Circle`, :class:`FigureEight`.
* :class:`ClosedLoop` -- render, track, triangulate, control, move
  (:mod:`cgakin.sim.loop`), recording a :class:`History`;
* :class:`GraspSim` -- the arm, its gripper markers and a box seen by the head on
  the StereoRenderer; :class:`GraspLoop` -- the grasp loop of section 10 on images
  (:mod:`cgakin.sim.grasp_loop`);
  :mod:`cgakin.sim.scenarios` -- the scenarios and the numbers of a run;
* :mod:`cgakin.sim.servo_loop` -- :class:`cgakin.control.VisualServo` on rendered images of four
  dots (:mod:`cgakin.sim.servo_features` finds them): a free camera on the StereoRenderer, the
  loop, the feed-forward estimate (the UR5 in MuJoCo: :mod:`cgakin.sim_mujoco.servo_ur5`).
"""
from . import scenarios
from .base import Simulator
from .loop import TRACKER_LEVEL, TRACKER_PAPER, ClosedLoop, History, Measurement
from .paths import Circle, FigureEight, StaticPoint, TargetPath
from .renderer_sim import RendererSim
from .grasp_sim import GraspSim  # noqa: E402  (after RendererSim, its base)
from .grasp_loop import GraspLoop, GraspLoopStep  # noqa: E402
from .task_scene import Observation, TaskScene  # noqa: E402

__all__ = ["Simulator", "RendererSim", "TargetPath", "StaticPoint", "Circle", "FigureEight", "ClosedLoop", "History",
           "Measurement", "TRACKER_LEVEL", "TRACKER_PAPER", "scenarios", "GraspSim", "GraspLoop", "GraspLoopStep", "TaskScene", "Observation"]
