// The extension module cgakin._core: one wrap_<layer> call per layer, in layer order.
#include "bind.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "cgakin._core: the compiled core of cgakin (conformal geometric algebra G(4,1)).";
  wrap_algebra(m);
  wrap_geometry(m);
  wrap_kinematics(m);
  wrap_ik(m);
  wrap_vision(m);
  {
    pybind11::module_ vision = m.attr("vision").cast<pybind11::module_>();
    wrap_hand_eye(vision);
    wrap_target_pose(vision);
  }
  wrap_control(m);
  {
    pybind11::module_ control = m.attr("control").cast<pybind11::module_>();
    wrap_kalman(control);
  }
  wrap_manipulation(m);
}
