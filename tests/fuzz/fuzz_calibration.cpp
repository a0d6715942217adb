// Fuzz target: the OpenCV FileStorage calibration loaders (load_camera and
// load_stereo_rig), on the bytes as a YAML file or, when they start with '<',
// as an XML file.  Documented failure: std::invalid_argument.  OpenCV's own
// parser errors (cv::Exception) must come out as std::invalid_argument too,
// so any other exception is a finding.
#include <string>

#include "cgakin/vision/calibration_io.hpp"
#include "fuzz_target.hpp"

CGAKIN_FUZZ_TARGET(calibration) {
  const bool xml = size > 0 && data[0] == '<';
  cgakin::fuzz::TempFile f(data, size, xml ? ".xml" : ".yml");
  try {
    (void)cgakin::load_camera(f.path());
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)cgakin::load_stereo_rig(f.path());
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
