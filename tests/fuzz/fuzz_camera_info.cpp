// Fuzz target: the ROS camera_info loaders (load_camera on a camera_info YAML
// and load_ros_stereo with the same file as both sides).  Documented failure:
// std::invalid_argument.
#include <string>

#include "cgakin/vision/calibration_io.hpp"
#include "fuzz_target.hpp"

CGAKIN_FUZZ_TARGET(camera_info) {
  cgakin::fuzz::TempFile f(data, size, ".yaml");
  try {
    (void)cgakin::load_camera(f.path());
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)cgakin::load_ros_stereo(f.path(), f.path());
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
