// One wrap_<layer>(m) per layer, each in its own bind_<layer>.cpp, called in layer order.
#pragma once
#include <pybind11/pybind11.h>

void wrap_algebra(pybind11::module_& m);
void wrap_geometry(pybind11::module_& m);
void wrap_kinematics(pybind11::module_& m);
void wrap_ik(pybind11::module_& m);
void wrap_vision(pybind11::module_& m);
/// Called by the module on cgakin._core.vision: hand_eye, robot_world_hand_eye, board_poses.
void wrap_hand_eye(pybind11::module_& m);
/// Called by the module on cgakin._core.vision: target_pose, target_pose_stereo, TargetPose.
void wrap_target_pose(pybind11::module_& m);
void wrap_control(pybind11::module_& m);
/// Called by wrap_control on its submodule: SpiralSearchCore, AcquisitionCore.
void wrap_acquisition(pybind11::module_& m);
/// Called by wrap_control on its submodule: VisualServo, VisualServoOptions, ServoResult.
void wrap_visual_servo(pybind11::module_& m);
/// Called by the module on cgakin._core.control: ConstantVelocityKalman.
void wrap_kalman(pybind11::module_& m);
void wrap_manipulation(pybind11::module_& m);
