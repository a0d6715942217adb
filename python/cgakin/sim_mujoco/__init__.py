"""cgakin.sim_mujoco: the paper's robots and cameras in MuJoCo (a cgakin.sim backend).

Needs the ``mujoco`` package (``pip install cgakin[mujoco]``).  Rendering is
headless through EGL: importing this package sets ``MUJOCO_GL=egl`` unless the
variable is set already (it must be set before the first ``import mujoco``).

* :mod:`.frames` - the world frame (the paper's, y up, gravity -y), poses;
* :mod:`.cameras` - cgakin Camera <-> MuJoCo camera (frames and intrinsics);
* :mod:`.mjcf`, :mod:`.scene` - MJCF generated from ``Arm5`` / ``PanTilt``;
* :mod:`.backend` - :class:`MujocoSim`, the simulator of the pan-tilt loop;
* :mod:`.compare` - both backends on the same loops (``python -m cgakin.sim_mujoco.compare``);
* :mod:`.hand_eye` - hand-eye calibration on rendered views of a UR5 with a tool camera.
* :mod:`.touch_ur5` - section 8.1 on a UR5: a stereo rig and its eye-to-hand calibration on
  rendered boards, a ball triangulated and touched.
* :mod:`.servo_ur5` - visual servoing of the UR5 of example-robot-data's URDF with a camera on
  ``tool0`` looking at a plate of four dots (still or moving).
"""
import os as _os

_os.environ.setdefault("MUJOCO_GL", "egl")

try:
    import mujoco  # noqa: F401
except ImportError as exc:  # pragma: no cover - the message is the point
    raise ImportError("cgakin.sim_mujoco needs MuJoCo: pip install 'cgakin[mujoco]' (or mujoco>=3.1)") from exc

from .cameras import CV_FROM_MJ, camera_from_data, intrinsics_from_model, mjcf_camera_attributes  # noqa: F401
from .frames import GRAVITY, UP  # noqa: F401
from .scene import SceneConfig, SceneInfo, build_xml, chessboard_texture, compile_scene, default_camera  # noqa: F401
from .backend import MujocoSim  # noqa: F401,E402
