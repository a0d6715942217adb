// Denavit-Hartenberg tables to axis lines (kinematics/dh.hpp).
#include "cgakin/kinematics/dh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/kinematics/frames.hpp"

namespace cgakin {

namespace {

Motor rot_z(double a) { return kin::rotor_axis_angle(Eigen::Vector3d::UnitZ(), a); }
Motor rot_x(double a) { return kin::rotor_axis_angle(Eigen::Vector3d::UnitX(), a); }
Motor trans(double x, double y, double z) { return translator(Eigen::Vector3d(x, y, z)); }

}  // namespace

Chain chain_from_dh(const std::vector<DHRow>& rows, DHConvention convention) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DHRow& r = rows[i];
    if (!std::isfinite(r.a) || !std::isfinite(r.alpha) || !std::isfinite(r.d) || !std::isfinite(r.theta))
      throw std::invalid_argument("DH row " + std::to_string(i) + " contains NaN or infinity");
  }
  std::vector<JointSegment> segs(rows.size());
  // The fixed part of a row that follows its joint's motion (both commute
  // with the motion about / along z, so theta and d absorb q).
  Motor after;  // identity before the first row
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DHRow& r = rows[i];
    JointSegment& s = segs[i];
    s.name = "joint" + std::to_string(i + 1);
    s.type = r.type;
    s.lower = r.lower;
    s.upper = r.upper;
    if (convention == DHConvention::standard) {
      s.origin = after;
      after = rot_z(r.theta) * trans(0, 0, r.d) * trans(r.a, 0, 0) * rot_x(r.alpha);
    } else {
      s.origin = after * rot_x(r.alpha) * trans(r.a, 0, 0);
      after = rot_z(r.theta) * trans(0, 0, r.d);
    }
  }
  return chain_from_segments(segs, after, "frame0", "frame" + std::to_string(rows.size()));
}

}  // namespace cgakin
