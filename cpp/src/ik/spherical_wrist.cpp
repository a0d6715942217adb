// The spherical-wrist 6R chain and its closed-form IK; see cgakin/ik/spherical_wrist.hpp.
#include "cgakin/ik/spherical_wrist.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/versors.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"
#include "arm6_checks.hpp"
#include "subproblems.hpp"

namespace cgakin {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
namespace sp = subproblem;

constexpr double kSlack = 1e-12;  // relative rounding slack of a double root

// A joint angle with its cosine and sine (carried from the subproblems: no trig to rebuild rotations).
struct Turn {
  double t = 0, c = 1, s = 0;
};

struct Axes {
  std::array<Vec3, 6> n, p;
  double size = 0;
};

Axes axes_of(const Chain& chain) {
  Axes a;
  for (int i = 0; i < 6; ++i) {
    const LineBivector& L = chain.axes()[i];
    const Vec3 n = kin::line_direction(L), m(L.c[3], L.c[4], L.c[5]);
    a.n[i] = n.normalized();
    a.p[i] = n.cross(m) / n.squaredNorm();  // the point of the line nearest the origin
  }
  for (int i = 0; i + 1 < 6; ++i) a.size += (a.p[i + 1] - a.p[i]).norm();
  a.size = std::max(a.size, 1e-300);
  return a;
}

// Where two lines come closest (the geometry layer's closest_point_parameters): the midpoint
// and the distance (parallel, sin^2 below 1e-18: the distance only).
double closest(const Vec3& n1, const Vec3& p1, const Vec3& n2, const Vec3& p2, Vec3& mid, bool& parallel) {
  const LineParameters r = closest_point_parameters(p1, n1, p2, n2, 1e-18);
  parallel = r.parallel;
  if (parallel) {
    mid = p1;
    return sp::normal_part(p2 - p1, n1).norm();
  }
  const Vec3 a = p1 + r.s * n1, b = p2 + r.t * n2;
  mid = 0.5 * (a + b);
  return (a - b).norm();
}

}  // namespace

std::string sw_label(unsigned bits) {
  std::string s = (bits & sw_branch::shoulder) ? "s2" : "s1";
  s += (bits & sw_branch::elbow) ? "/e2" : "/e1";
  s += (bits & sw_branch::wrist) ? "/w2" : "/w1";
  return s;
}

std::string SphericalWristArm::why_not(const Chain& chain, double tol) {
  if (chain.dof() != 6 || chain.n_axes() != 6 || chain.has_mimic())
    return "expected 6 revolute joints without mimic joints, got " + std::to_string(chain.n_axes()) + " axes";
  for (std::size_t j = 0; j < 6; ++j)
    if (chain.is_prismatic(j)) return "joint " + std::to_string(j + 1) + " is prismatic";
  const Axes a = axes_of(chain);
  Vec3 W, O;
  bool par = false;
  const double d45 = closest(a.n[3], a.p[3], a.n[4], a.p[4], W, par);
  if (par || d45 > tol * a.size) return "axes 4 and 5 do not meet (distance " + std::to_string(d45) + ")";
  const double d6 = sp::normal_part(W - a.p[5], a.n[5]).norm();
  if (d6 > tol * a.size) return "axis 6 misses the point where axes 4 and 5 meet (by " + std::to_string(d6) + ")";
  if (a.n[4].cross(a.n[5]).norm() < 1e-9) return "axes 5 and 6 are parallel";
  const double d12 = closest(a.n[0], a.p[0], a.n[1], a.p[1], O, par);
  if (!par && d12 <= tol * a.size) return "";
  if (a.n[1].cross(a.n[2]).norm() <= tol && a.n[0].cross(a.n[1]).norm() > 1e-9) return "";
  return "neither do axes 1 and 2 meet (distance " + std::to_string(d12) + ") nor are axes 2 and 3 parallel";
}

SphericalWristArm::SphericalWristArm(Chain chain, double tol) : chain_(std::move(chain)) {
  const std::string why = why_not(chain_, tol);
  if (!why.empty()) throw std::invalid_argument("SphericalWristArm: the chain is not of this kind: " + why);
  const Axes a = axes_of(chain_);
  n_ = a.n, p_ = a.p, size_ = a.size;
  bool par = false;
  closest(n_[3], p_[3], n_[4], p_[4], w0_, par);
  const double d12 = closest(n_[0], p_[0], n_[1], p_[1], o_, par);
  shoulder_ = (!par && d12 <= tol * size_) ? Shoulder::point : Shoulder::planar_elbow;
  const Eigen::Matrix4d M = motor_to_matrix(chain_.home_tip());
  RM_ = M.topLeftCorner<3, 3>(), tM_ = M.topRightCorner<3, 1>();
  for (int i = 0; i < 6; ++i) lower_[i] = chain_.joint(i).lower, upper_[i] = chain_.joint(i).upper;
  ref6_ = sp::normal_part(std::abs(n_[5].x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY(), n_[5]).normalized();
}

void SphericalWristArm::fk(const double q[6], double pose[16]) const noexcept { tip_pose(chain_, q, 6, pose); }

// Step 3 for one placement (q1, q2, q3) of the wrist centre: both wrists.
void SphericalWristArm::wrist(const Mat3& R13, const Mat3& Rt, const double q123[3], unsigned bits, SwResult& out,
                              Flags& f) const noexcept {
  const Mat3 Rw = R13.transpose() * Rt * RM_.transpose();  // = Rot_4 Rot_5 Rot_6
  const sp::TwoAngles w = sp::two_circles(n_[3], n_[4], n_[5], Rw * n_[5], kSlack, 1e-12);
  f.tangent = f.tangent || w.tangent;
  f.free_wrist = f.free_wrist || w.free1;
  const Vec3& ref = ref6_;
  for (int k = 0; k < w.n && out.count < SwResult::max_solutions; ++k) {
    const double t4 = w.free1 ? 0.0 : w.t[k][0], t5 = w.t[k][1];
    const Mat3 R45 = sp::rotation_cs(n_[3], w.free1 ? 1.0 : w.c[k][0], w.free1 ? 0.0 : w.s[k][0]) *
                     sp::rotation_cs(n_[4], w.c[k][1], w.s[k][1]);
    bool deg = false;
    const double t6 = sp::angle_about(n_[5], ref, R45.transpose() * Rw * ref, deg, 1e-12);
    auto& q = out.q[out.count];
    q = {numeric::wrap_angle(q123[0]), numeric::wrap_angle(q123[1]), numeric::wrap_angle(q123[2]),
         numeric::wrap_angle(t4), numeric::wrap_angle(t5), numeric::wrap_angle(t6)};
    out.branch[out.count] = bits | (k ? sw_branch::wrist : 0u);
    out.within_limits[out.count] = ik_detail::within_limits6(q.data(), lower_, upper_);
    ++out.count;
  }
}

void SphericalWristArm::ik(const double pose[16], SwResult& out) const {
  ik_detail::require_rigid_pose6(pose, "SphericalWristArm.ik");
  out.count = 0;
  out.reach = Reach::unreachable;
  out.reason = ReachReason::none;
  Mat3 Rt;
  Rt << pose[0], pose[1], pose[2], pose[4], pose[5], pose[6], pose[8], pose[9], pose[10];
  const Vec3 pt(pose[3], pose[7], pose[11]);
  // Step 1: the wrist centre of the target.
  const Vec3 c = Rt * (RM_.transpose() * (w0_ - tM_)) + pt;
  Flags f;
  bool placed = false;
  const double slack = kSlack;
  auto place = [&](const Turn& a, const Turn& b, const Turn& e, unsigned bits) {
    placed = true;
    const double q123[3] = {a.t, b.t, e.t};
    const Mat3 R13 = sp::rotation_cs(n_[0], a.c, a.s) * sp::rotation_cs(n_[1], b.c, b.s) * sp::rotation_cs(n_[2], e.c, e.s);
    wrist(R13, Rt, q123, bits, out, f);
  };
  if (shoulder_ == Shoulder::point) {
    // Step 2, shoulder point O: q3 from the circle of W0 about axis 3 met with the sphere (O, |c - O|).
    const sp::Angles e = sp::circle_meets_sphere(n_[2], p_[2], w0_, o_, (c - o_).norm(), slack);
    f.tangent = f.tangent || e.tangent;
    for (int j = 0; j < e.n; ++j) {
      const Vec3 P = p_[2] + sp::turn_cs(n_[2], e.c[j], e.s[j], w0_ - p_[2]);
      const sp::TwoAngles s = sp::two_circles(n_[0], n_[1], P - o_, c - o_, slack, 1e-12 * size_);
      f.tangent = f.tangent || s.tangent;
      f.free_shoulder = f.free_shoulder || s.free1;
      for (int k = 0; k < s.n; ++k) {
        const Turn a = s.free1 ? Turn{} : Turn{s.t[k][0], s.c[k][0], s.s[k][0]};
        place(a, Turn{s.t[k][1], s.c[k][1], s.s[k][1]}, Turn{e.t[j], e.c[j], e.s[j]},
              (k ? sw_branch::shoulder : 0u) | (j ? sw_branch::elbow : 0u));
      }
    }
  } else {
    // Step 2, planar elbow: q1 from the component along axes 2 and 3, then q3 from the
    // circle of W0 about axis 3 met with the cylinder about axis 2 through c, then q2.
    const double h = n_[1].dot(w0_ - p_[1]);
    const sp::Angles s = sp::circle_meets_plane(n_[0], n_[1], c - p_[0], h - n_[1].dot(p_[0] - p_[1]), slack);
    f.tangent = f.tangent || s.tangent;
    f.free_shoulder = f.free_shoulder || sp::normal_part(c - p_[0], n_[0]).norm() <= 1e-12 * size_;
    for (int k = 0; k < s.n; ++k) {
      const Vec3 C1 = p_[0] + sp::turn_cs(n_[0], s.c[k], -s.s[k], c - p_[0]);  // c with joint 1 undone
      const Vec3 x = p_[1] + n_[1] * n_[1].dot(w0_ - p_[1]);
      const sp::Angles e = sp::circle_meets_sphere(n_[2], p_[2], w0_, x, sp::normal_part(C1 - p_[1], n_[1]).norm(), slack);
      f.tangent = f.tangent || e.tangent;
      for (int j = 0; j < e.n; ++j) {
        const Vec3 P = p_[2] + sp::turn_cs(n_[2], e.c[j], e.s[j], w0_ - p_[2]);
        bool deg = false;
        Turn b;
        b.t = sp::angle_about(n_[1], P - p_[1], C1 - p_[1], deg, 1e-12 * size_, &b.c, &b.s);
        place(Turn{s.t[k], s.c[k], s.s[k]}, b, Turn{e.t[j], e.c[j], e.s[j]},
              (k ? sw_branch::shoulder : 0u) | (j ? sw_branch::elbow : 0u));
      }
    }
  }
  if (out.count == 0) {
    out.reason = placed ? ReachReason::sw_orientation_unreachable : ReachReason::sw_position_unreachable;
    return;
  }
  out.reach = (f.free_shoulder || f.free_wrist) ? Reach::singular : f.tangent ? Reach::tangent : Reach::finite;
  out.reason = f.free_shoulder ? ReachReason::wrist_centre_on_base_axis
               : f.free_wrist  ? ReachReason::wrist_axes_coincide
               : f.tangent     ? ReachReason::sw_roots_coincide
                               : ReachReason::none;
}

}  // namespace cgakin
