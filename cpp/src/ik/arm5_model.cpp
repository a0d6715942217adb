// The 5-DOF arm's model: parameters, joint lines, forward kinematics by motors
// (eqs 57-58), its kinematics-layer Chain, and the branch labels.  See
// cgakin/ik/arm5.hpp for the geometry and the joint conventions.
#include <cmath>
#include <stdexcept>
#include <string>

#include "arm5_detail.hpp"
#include "cgakin/kinematics/frames.hpp"

namespace cgakin {

using ik_detail::pi;

namespace {
void require_length(double v, const char* name, bool allow_zero) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
    throw std::invalid_argument(std::string("Arm5: ") + name + " must be a finite length " +
                                (allow_zero ? ">= 0" : "> 0") + ", got " + std::to_string(v));
}
}  // namespace

std::string arm5_label(unsigned bits) {
  std::string s = (bits & arm5_branch::back) ? "back" : "front";
  s += (bits & arm5_branch::elbow_down) ? "/down" : "/up";
  s += (bits & arm5_branch::wrist_far) ? "/far" : "/near";
  s += (bits & arm5_branch::wrist_neg) ? "/-" : "/+";
  if (bits >> 4) s += "#" + std::to_string(bits >> 4);
  return s;
}

std::array<double, 5> Arm5::default_lower() noexcept { return {-pi, -pi / 2, -0.75 * pi, -pi, -0.75 * pi}; }
std::array<double, 5> Arm5::default_upper() noexcept { return {pi, pi / 2, 0.75 * pi, pi, 0.75 * pi}; }

Arm5::Arm5(double d0, double h, double d1, double d2, double d3, std::array<double, 5> lower,
           std::array<double, 5> upper)
    : d0_(d0), h_(h), d1_(d1), d2_(d2), d3_(d3), lower_(lower), upper_(upper) {
  require_length(d0, "d0", true);
  if (!std::isfinite(h)) throw std::invalid_argument("Arm5: h must be finite, got " + std::to_string(h));
  require_length(d1, "d1", false);
  require_length(d2, "d2", false);
  require_length(d3, "d3", false);
  if (d0 < std::abs(h))
    throw std::invalid_argument("Arm5: the shoulder p0 lies on the sphere |p0| = d0 and the plane y = h (78-80), so d0 >= |h| is required; got d0 = " +
                                std::to_string(d0) + ", h = " + std::to_string(h));
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("Arm5: joint " + std::to_string(i + 1) + " limits must be finite with lower <= upper, got [" +
                                  std::to_string(lower[i]) + ", " + std::to_string(upper[i]) + "]");
  r0_ = std::sqrt(std::max(0.0, d0 * d0 - h * h));
  // Joint lines at home (kinematics' Table I lines, unit directions): L1 through the
  // origin along +y, L2 / L3 / L5 along -z through p0 / p1 / p2, L4 along +y through p1.
  const Eigen::Vector3d o(0, 0, 0), p0(r0_, h, 0), p1(r0_, h + d1, 0), p2(r0_, h + d1 + d2, 0);
  const Eigen::Vector3d ey(0, 1, 0), mz(0, 0, -1);
  lines_ = {kin::line_bivector(o, ey), kin::line_bivector(p0, mz), kin::line_bivector(p1, mz), kin::line_bivector(p1, ey),
            kin::line_bivector(p2, mz)};
  tool_home_ = {r0_, h + d1 + d2 + d3, 0};
  // Home gripper frame: x = e1 (gripper-plane normal), y = -e3 (wrist axis), z = e2 (l_t);
  // the rotation's columns are x, y, z (row-major below).
  const double R[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
  home_ = kin::motor_from_rotation_translation(R, Eigen::Vector3d(tool_home_[0], tool_home_[1], tool_home_[2]));
  chain_ = std::make_shared<const Chain>(chain_from_lines(
      {lines_.begin(), lines_.end()}, home_, std::vector<JointType>(5, JointType::revolute),
      {"base", "shoulder", "elbow", "roll", "wrist"}, {lower_.begin(), lower_.end()}, {upper_.begin(), upper_.end()},
      "base", "gripper"));
}

Motor Arm5::fk_motor(const double q[5]) const noexcept {
  Motor M = motor_exp(lines_[0], q[0]);
  for (int i = 1; i < 5; ++i) M = M * motor_exp(lines_[i], q[i]);
  return M;
}

void Arm5::fk(const double q[5], double pose[16]) const noexcept { kin::motor_to_matrix(fk_motor(q) * home_, pose); }

Arm5Points Arm5::joint_points(const double q[5]) const noexcept {
  const double hp0[3] = {r0_, h_, 0}, hp1[3] = {r0_, h_ + d1_, 0}, hp2[3] = {r0_, h_ + d1_ + d2_, 0};
  Arm5Points P;
  Motor M = motor_exp(lines_[0], q[0]);
  apply_point(M, hp0, P.p0.data());
  M = M * motor_exp(lines_[1], q[1]);
  apply_point(M, hp1, P.p1.data());
  M = M * motor_exp(lines_[2], q[2]) * motor_exp(lines_[3], q[3]);
  apply_point(M, hp2, P.p2.data());
  M = M * motor_exp(lines_[4], q[4]);
  apply_point(M, tool_home_.data(), P.pt.data());
  return P;
}


}  // namespace cgakin
