// The fit of the nominal Arm5 / PanTilt to an exact chain and its report (see
// cgakin/ik/fitted_arm.hpp for the least-squares problem and the refusal rules).
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cgakin/numeric/angles.hpp"

namespace cgakin {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

struct AxisLine {
  Vec3 a, n;  // the foot of the perpendicular from the origin, the unit direction
};

AxisLine axis_line(const LineBivector& L) {
  const Vec3 n = kin::line_direction(L), m(L.c[3], L.c[4], L.c[5]);
  const double nn = n.squaredNorm();
  return {n.cross(m) / nn, n / std::sqrt(nn)};  // n x (p x n) = |n|^2 p_perp
}

double angle_between(const Vec3& u, const Vec3& v) { return std::atan2(u.cross(v).norm(), u.dot(v)); }

Mat3 rotation_of(const Motor& M) {
  double R[9];
  kin::motor_rotation(M, R);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The chain must have `n` independent revolute joints and no mimic joint.
void require_family_shape(const Chain& chain, std::size_t n, const char* family) {
  const std::string who = std::string(family) + " fit: ";
  if (chain.has_mimic())
    throw std::invalid_argument(who + "the chain has mimic joints; the " + family + " family has " + std::to_string(n) +
                                " independent revolute joints");
  if (chain.dof() != n)
    throw std::invalid_argument(who + "expected a chain of " + std::to_string(n) + " revolute joints, got " +
                                std::to_string(chain.dof()) + " joints: not of the " + family + " family");
  for (std::size_t j = 0; j < n; ++j)
    if (chain.is_prismatic(j))
      throw std::invalid_argument(who + "joint " + std::to_string(j + 1) + " ('" + chain.joint(j).name +
                                  "') is prismatic; the " + family + " family has only revolute joints");
}

// Angles of the axes against the nominal directions, refused above the bound.
void check_directions(const Chain& chain, const Vec3* nominal, std::size_t n, const FitTolerance& tol,
                      const char* family, FitReport& rep) {
  for (std::size_t j = 0; j < n; ++j) {
    const double ang = angle_between(axis_line(chain.axes()[j]).n, nominal[j]);
    rep.names.push_back(chain.joint(j).name);
    rep.angle.push_back(ang);
    if (!(ang <= tol.max_angle))
      throw std::invalid_argument(std::string(family) + " fit: joint " + std::to_string(j + 1) + " ('" +
                                  chain.joint(j).name + "') axis deviates " + fmt(ang) +
                                  " rad from the nominal direction (" + fmt(nominal[j][0]) + ", " + fmt(nominal[j][1]) +
                                  ", " + fmt(nominal[j][2]) + "); accepted bound max_angle = " + fmt(tol.max_angle) +
                                  " rad: not of the " + family + " family");
  }
}

// Offsets of the nominal points from the chain's lines and of the tool point, refused
// above the bound; also the tool frame's angle.
void finish_report(const Chain& chain, const Vec3* points, std::size_t n, const Motor& nominal_home,
                   const char* tool_name, const FitTolerance& tol, const char* family, FitReport& rep) {
  for (std::size_t j = 0; j < n; ++j) {
    const AxisLine l = axis_line(chain.axes()[j]);
    const Vec3 d = points[j] - l.a;
    rep.offset.push_back((d - l.n * l.n.dot(d)).norm());
  }
  const Mat3 Rc = rotation_of(chain.home_tip()), Rn = rotation_of(nominal_home);
  const Mat3 Rrel = Rn.transpose() * Rc;
  const Vec3 v(Rrel(2, 1) - Rrel(1, 2), Rrel(0, 2) - Rrel(2, 0), Rrel(1, 0) - Rrel(0, 1));
  rep.names.emplace_back(tool_name);
  rep.angle.push_back(std::atan2(0.5 * v.norm(), 0.5 * (Rrel.trace() - 1.0)));
  rep.offset.push_back((motor_translation(chain.home_tip()) - motor_translation(nominal_home)).norm());
  const double bound = tol.max_offset_rel * rep.size;
  for (std::size_t j = 0; j < rep.angle.size(); ++j) {
    rep.max_angle = std::max(rep.max_angle, rep.angle[j]);
    rep.max_offset = std::max(rep.max_offset, rep.offset[j]);
  }
  for (std::size_t j = 0; j < rep.angle.size(); ++j) {
    const std::string what = j < n ? "joint " + std::to_string(j + 1) + " ('" + rep.names[j] + "') axis line"
                                   : std::string("the home ") + tool_name + " frame";
    if (!(rep.angle[j] <= tol.max_angle))
      throw std::invalid_argument(std::string(family) + " fit: " + what + " deviates " + fmt(rep.angle[j]) +
                                  " rad from the nominal; accepted bound max_angle = " + fmt(tol.max_angle) +
                                  " rad: not of the " + family + " family");
    if (!(rep.offset[j] <= bound))
      throw std::invalid_argument(std::string(family) + " fit: " + what + " is offset " + fmt(rep.offset[j]) +
                                  " from the nominal; accepted bound max_offset_rel * size = " +
                                  fmt(tol.max_offset_rel) + " * " + fmt(rep.size) + " = " + fmt(bound) +
                                  ": not of the " + family + " family");
  }
}

void check_tolerance(const FitTolerance& tol, const char* family) {
  if (!(tol.max_angle >= 0) || !std::isfinite(tol.max_angle) || !(tol.max_offset_rel >= 0) ||
      !std::isfinite(tol.max_offset_rel))
    throw std::invalid_argument(std::string(family) + " fit: max_angle and max_offset_rel must be finite and >= 0, got " +
                                fmt(tol.max_angle) + ", " + fmt(tol.max_offset_rel));
}

template <std::size_t N>
void nominal_limits(const Chain& chain, std::array<double, N>& lo, std::array<double, N>& hi) {
  for (std::size_t j = 0; j < N; ++j) {
    lo[j] = std::isfinite(chain.joint(j).lower) ? chain.joint(j).lower : -numeric::pi;
    hi[j] = std::isfinite(chain.joint(j).upper) ? chain.joint(j).upper : numeric::pi;
  }
}

// A fitted length that must be >= 0: clamped to 0 within the offset bound, else refused.
double nonnegative(double v, double bound, const char* name, const char* family) {
  if (v >= 0) return v;
  if (-v <= bound) return 0.0;
  throw std::invalid_argument(std::string(family) + " fit: the fitted " + name + " = " + fmt(v) +
                              " is negative beyond the offset bound " + fmt(bound) + ": not of the " + family + " family");
}

// Least squares of the Arm5 parameters (r0, h, d1, d2, d3), see the header comment.
Arm5 fit_arm5(const Chain& chain, const FitTolerance& tol, FitReport& rep) {
  const char* F = "Arm5";
  check_tolerance(tol, F);
  require_family_shape(chain, 5, F);
  const Vec3 dirs[5] = {Vec3::UnitY(), -Vec3::UnitZ(), -Vec3::UnitZ(), Vec3::UnitY(), -Vec3::UnitZ()};
  check_directions(chain, dirs, 5, tol, F, rep);
  // Rows of x_j = A_j (r0, h, d1, d2, d3): the y coordinate sums the first k lengths.
  const int ylen[4] = {0, 1, 1, 2};  // L2: h; L3, L4: h + d1; L5: h + d1 + d2
  Eigen::Matrix<double, 15, 5> A = Eigen::Matrix<double, 15, 5>::Zero();
  Eigen::Matrix<double, 15, 1> b;
  for (int j = 0; j < 5; ++j) {
    Eigen::Matrix<double, 3, 5> Aj = Eigen::Matrix<double, 3, 5>::Zero();
    Aj(0, 0) = 1.0;
    for (int k = 0; k <= (j < 4 ? ylen[j] : 3); ++k) Aj(1, 1 + k) = 1.0;
    if (j < 4) {
      const AxisLine l = axis_line(chain.axes()[j + 1]);
      const Mat3 P = Mat3::Identity() - l.n * l.n.transpose();
      A.block<3, 5>(3 * j, 0) = P * Aj;
      b.segment<3>(3 * j) = P * l.a;
    } else {
      A.block<3, 5>(12, 0) = Aj;
      b.segment<3>(12) = motor_translation(chain.home_tip());
    }
  }
  const Eigen::Matrix<double, 5, 1> x = (A.transpose() * A).ldlt().solve(A.transpose() * b);  // 5x5 normal equations
  const double h = x[1], d1 = x[2], d2 = x[3], d3 = x[4];
  rep.size = std::sqrt(x[0] * x[0] + h * h) + d1 + d2 + d3;
  for (int k = 2; k < 5; ++k)
    if (!(x[k] > 0) || !(rep.size > 0))
      throw std::invalid_argument(std::string("Arm5 fit: the fitted d") + std::to_string(k - 1) + " = " + fmt(x[k]) +
                                  " is not a positive length: not of the Arm5 family");
  const double r0 = nonnegative(x[0], tol.max_offset_rel * rep.size, "r0", F);
  rep.size = std::sqrt(r0 * r0 + h * h) + d1 + d2 + d3;
  std::array<double, 5> lo, hi;
  nominal_limits(chain, lo, hi);
  Arm5 arm(std::sqrt(r0 * r0 + h * h), h, d1, d2, d3, lo, hi);
  const Vec3 points[5] = {Vec3::Zero(), Vec3(r0, h, 0), Vec3(r0, h + d1, 0), Vec3(r0, h + d1, 0),
                          Vec3(r0, h + d1 + d2, 0)};
  finish_report(chain, points, 5, arm.home_frame(), "tool", tol, F, rep);
  return arm;
}

// Least squares of the PanTilt parameters (h, d2).
PanTilt fit_pan_tilt(const Chain& chain, const FitTolerance& tol, FitReport& rep) {
  const char* F = "PanTilt";
  check_tolerance(tol, F);
  require_family_shape(chain, 2, F);
  const Vec3 dirs[2] = {Vec3::UnitY(), Vec3::UnitX()};
  check_directions(chain, dirs, 2, tol, F, rep);
  const AxisLine l = axis_line(chain.axes()[1]);
  const Mat3 P = Mat3::Identity() - l.n * l.n.transpose();
  Eigen::Matrix<double, 6, 2> A = Eigen::Matrix<double, 6, 2>::Zero();
  Eigen::Matrix<double, 6, 1> b;
  A.block<3, 1>(0, 0) = P.col(1);  // the tilt centre (0, h, 0)
  b.segment<3>(0) = P * l.a;
  A(4, 0) = A(4, 1) = 1.0;  // the camera centre (0, h + d2, 0)
  b.segment<3>(3) = motor_translation(chain.home_tip());
  const Eigen::Vector2d x = (A.transpose() * A).ldlt().solve(A.transpose() * b);
  rep.size = std::abs(x[0]) + std::abs(x[1]);
  if (!(rep.size > 0)) throw std::invalid_argument("PanTilt fit: the fitted head has |h| + d2 = 0: no scale to fit against");
  const double d2 = nonnegative(x[1], tol.max_offset_rel * rep.size, "d2", F);
  rep.size = std::abs(x[0]) + d2;
  std::array<double, 2> lo, hi;
  nominal_limits(chain, lo, hi);
  PanTilt head(x[0], d2, lo, hi);
  const Vec3 points[2] = {Vec3::Zero(), Vec3(0, x[0], 0)};
  finish_report(chain, points, 2, head.home_frame(), "camera", tol, F, rep);
  return head;
}

// The base pose of the "auto" placement (fitted_arm.hpp, arm5_base_pose): y along joint 1's
// axis, `second` (joint 2's axis direction up to `sign`) made orthogonal to y as the column
// `col` (0: x, 2: z), the origin at the foot on axis 1 of the common perpendicular of axes 1, 2.
void base_pose_from_axes(const Chain& chain, int col, double sign, const char* family, double base[16]) {
  const AxisLine l1 = axis_line(chain.axes()[0]), l2 = axis_line(chain.axes()[1]);
  const Vec3 y = l1.n;
  const Vec3 w = sign * (l2.n - y * y.dot(l2.n));
  const double s = w.norm();  // the sine of the angle between the axes
  if (!(s > 1e-9))
    throw std::invalid_argument(std::string(family) + " base_pose auto: joint 2 ('" + chain.joint(1).name +
                                "') axis is parallel to joint 1 ('" + chain.joint(0).name + "') axis (sine " + fmt(s) +
                                "): no azimuth of the nominal frame; not of the " + family + " family");
  const Vec3 c = w / s;
  const Vec3 x = col == 0 ? c : y.cross(c), z = col == 0 ? c.cross(y) : c;
  // Closest points of a1 + t n1 and a2 + u n2: t = (b e - d) / (1 - b^2), b = n1.n2,
  // d = n1.(a1 - a2), e = n2.(a1 - a2); 1 - b^2 = s^2 > 0.
  const Vec3 r = l1.a - l2.a;
  const double b = y.dot(l2.n), t = (b * l2.n.dot(r) - y.dot(r)) / (s * s);
  const Vec3 o = l1.a + t * y;
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> B(base);
  B.setZero();
  B.block<3, 1>(0, 0) = x, B.block<3, 1>(0, 1) = y, B.block<3, 1>(0, 2) = z, B.block<3, 1>(0, 3) = o;
  B(3, 3) = 1.0;
}

}  // namespace

const char* to_string(BranchStatus s) noexcept {
  switch (s) {
    case BranchStatus::converged: return "converged";
    case BranchStatus::lost: return "lost";
    case BranchStatus::duplicate: return "duplicate";
    case BranchStatus::other_plane: return "other_plane";
  }
  return "?";
}

Chain chain_in_nominal_frame(const Chain& chain, const double base[16]) {
  const Motor inv = kin::motor_from_matrix(base).reverse();  // validates: finite, rigid, last row 0 0 0 1
  std::vector<Joint> joints = chain.joints();
  for (Joint& j : joints) {
    j.axis = kin::transform_line(inv, j.axis);
    j.home_frame = inv * j.home_frame;
  }
  return Chain(std::move(joints), inv * chain.home_tip(), chain.base_name(), chain.tip_name());
}

void arm5_base_pose(const Chain& chain, double base[16]) {
  require_family_shape(chain, 5, "Arm5");
  base_pose_from_axes(chain, 2, -1.0, "Arm5", base);  // z = -n2: L2 = p0 - t e3 at home
}

void pan_tilt_base_pose(const Chain& chain, double base[16]) {
  require_family_shape(chain, 2, "PanTilt");
  base_pose_from_axes(chain, 0, 1.0, "PanTilt", base);  // x = n2: the tilt axis is +x at home
}

FittedArm5::FittedArm5(const Chain& chain, const FitTolerance& tol)
    : chain_(std::make_shared<const Chain>(chain)), report_(), tol_(tol), nominal_(fit_arm5(chain, tol, report_)),
      extended_(nominal_) {
  const Arm5& a = nominal_;
  const double rho = std::min(0.1, 3.0 * (report_.max_offset / std::min(a.d1(), a.d2()) + report_.max_angle));
  extended_ = Arm5(a.d0(), a.h(), a.d1() * (1 + rho), a.d2() * (1 + rho), a.d3(), a.lower(), a.upper());
}

FittedArm5 FittedArm5::from_urdf_string(const std::string& xml, const std::string& tip, const std::string& base,
                                        const FitTolerance& tol) {
  return FittedArm5(chain_from_urdf_string(xml, tip, base), tol);
}

FittedArm5 FittedArm5::from_urdf_file(const std::string& path, const std::string& tip, const std::string& base,
                                      const FitTolerance& tol) {
  return FittedArm5(chain_from_urdf_file(path, tip, base), tol);
}

FittedPanTilt::FittedPanTilt(const Chain& chain, const FitTolerance& tol)
    : chain_(std::make_shared<const Chain>(chain)), report_(), tol_(tol), nominal_(fit_pan_tilt(chain, tol, report_)) {}

FittedPanTilt FittedPanTilt::from_urdf_string(const std::string& xml, const std::string& tip, const std::string& base,
                                              const FitTolerance& tol) {
  return FittedPanTilt(chain_from_urdf_string(xml, tip, base), tol);
}

FittedPanTilt FittedPanTilt::from_urdf_file(const std::string& path, const std::string& tip, const std::string& base,
                                            const FitTolerance& tol) {
  return FittedPanTilt(chain_from_urdf_file(path, tip, base), tol);
}

}  // namespace cgakin
