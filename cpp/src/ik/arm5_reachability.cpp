// The section 8.1 reachability verdict of the 5-DOF arm (Figs. 14-15), the default
// wrist point of a position target, joint limits, and the theta_1-free family on the
// base axis.  See cgakin/ik/arm5.hpp.
#include "arm5_detail.hpp"
#include "cgakin/geometry/typed_meets.hpp"

namespace cgakin {

using namespace ik_detail;

namespace ik_detail {

PositionVerdict position_verdict(const Arm5& arm, const double pt[3]) noexcept {
  // In the meridian plane of p_t: P = (rho, y), its mirror P' = (-rho, y); the
  // wrist p2 of the front shoulder sweeps the annulus A around c = (r0, h) with
  // radii [|d1-d2|, d1+d2] (the shell between the inner sphere and S_e); the
  // back shoulder sweeps its mirror.  Turning the base makes the set of reachable
  // distances |p_t - p2| the interval [m, M] below, so S_t meets the workspace iff
  // m <= d3 <= M (Fig. 14-15; joint limits ignored).
  const double r0 = arm.r0(), h = arm.h(), d1 = arm.d1(), d2 = arm.d2(), d3 = arm.d3();
  const double rho = norm2d(pt[0], pt[2]), dy = pt[1] - h;
  const double ri = std::abs(d1 - d2), ro = d1 + d2;
  const double delta = norm2d(rho - r0, dy), delta_b = norm2d(rho + r0, dy);
  auto dist_outer = [&](double d) { return d - ro; };
  auto dist_inner = [&](double d) { return ri - d; };
  const double m_outer = std::min(dist_outer(delta), dist_outer(delta_b));
  const double dist_f = std::max({0.0, dist_outer(delta), dist_inner(delta)});
  const double dist_b = std::max({0.0, dist_outer(delta_b), dist_inner(delta_b)});
  const double m = std::min(dist_f, dist_b);
  const double M = std::max(delta, delta_b) + ro;
  const double scale = arm.size();
  const double tol = ik_tol::verdict_rel * scale;
  const bool on_axis = rho <= Arm5::base_axis_tol * scale;
  if (d3 < m - tol) {
    // which bound is violated: the nearer shoulder's outer sphere, or its hole
    const bool outer = m_outer >= m - tol;
    return {Reach::unreachable, outer ? ReachReason::beyond_outer_sphere : ReachReason::inside_inner_hole, on_axis};
  }
  if (d3 > M + tol) return {Reach::unreachable, ReachReason::encloses_workspace, on_axis};
  if (std::abs(d3 - m) <= tol && m > 0.0) {
    const bool outer = std::abs(m_outer - m) <= tol;
    return {Reach::tangent, outer ? ReachReason::touches_outer_sphere : ReachReason::touches_inner_sphere, on_axis};
  }
  if (std::abs(d3 - M) <= tol) return {Reach::tangent, ReachReason::touches_outer_sphere, on_axis};
  if (delta + d3 <= ro && delta - d3 >= ri) return {Reach::sphere, ReachReason::inside_shell, on_axis};
  return {Reach::circle, ReachReason::meets_outer_sphere, on_axis};
}

}  // namespace ik_detail

Reach Arm5::reachability(const Eigen::Vector3d& pt, ReachReason* reason) const {
  require_finite(pt.data(), 3, "target position");
  PositionVerdict v = position_verdict(*this, pt.data());
  if (v.reach != Reach::unreachable && v.on_axis) v = {Reach::singular_base_axis, ReachReason::theta1_free, true};
  if (reason) *reason = v.reason;
  return v.reach;
}

bool Arm5::default_wrist_point(const Eigen::Vector3d& ptv, Eigen::Vector3d& p2) const {
  require_finite(ptv.data(), 3, "target position");
  const double* pt = ptv.data();
  const double scale = size();
  const double tol = ik_tol::verdict_rel * scale;
  double rho = norm2d(pt[0], pt[2]), ux = 1.0, uz = 0.0;
  if (rho > ik_tol::on_axis_rel * scale) {
    ux = pt[0] / rho;
    uz = pt[2] / rho;
  } else {
    rho = 0.0;
  }
  const double ri = std::abs(d1_ - d2_), ro = d1_ + d2_;
  const double centres[2] = {r0_, -r0_};
  auto in_workspace = [&](double s, double y) {
    for (double c : centres) {
      const double d = norm2d(s - c, y - h_);
      if (d >= ri - tol && d <= ro + tol) return true;
    }
    return false;
  };
  // "the paper picks the upper point": p2 straight above p_t if it is a wrist point,
  // else the highest point of S_t's meridian circle on the boundary of the workspace
  // (the point pairs of S_t with the bounding spheres, in the meridian plane: 85's meet).
  double best_s = rho, best_y = pt[1] + d3_;
  bool found = in_workspace(best_s, best_y);
  if (!found) {
    best_y = -INFINITY;
    const double radii[2] = {ro, ri};
    for (double c : centres)
      for (int k = 0; k < (ri > 0 ? 2 : 1); ++k) {
        const PlanarPointPair P =
            point_pair_of_spheres_in_plane(rho, pt[1], d3_, c, h_, radii[k], ik_tol::tangent_rel * d3_ * radii[k]);
        const double xy[4] = {P.as(), P.ay(), P.bs(), P.by()};
        for (int j = 0; j < P.count; ++j)
          if (xy[2 * j + 1] > best_y && in_workspace(xy[2 * j], xy[2 * j + 1])) {
            best_s = xy[2 * j];
            best_y = xy[2 * j + 1];
            found = true;
          }
      }
  }
  if (!found) return false;
  p2 = {best_s * ux, best_y, best_s * uz};
  return true;
}

void Arm5::finish_limits(Arm5Result& out) const noexcept {
  for (int i = 0; i < out.count; ++i) {
    bool ok = true;
    for (int j = 0; j < 5; ++j) {
      double& a = out.q[i][j];
      if (a >= lower_[j] && a <= upper_[j]) continue;
      if (a - two_pi >= lower_[j] && a - two_pi <= upper_[j]) {
        a -= two_pi;
      } else if (a + two_pi >= lower_[j] && a + two_pi <= upper_[j]) {
        a += two_pi;
      } else {
        ok = false;
      }
    }
    out.within_limits[i] = ok;
  }
}

bool Arm5::theta1_free(const Eigen::Vector3d& pt) const noexcept {
  return norm2d(pt[0], pt[2]) <= base_axis_tol * size();
}

bool Arm5::theta1_free(const Eigen::Vector3d& pt, const Eigen::Vector3d& dir) const noexcept {
  if (!theta1_free(pt)) return false;
  const double n = dir.norm();
  return n > 0.0 && norm2d(dir[0], dir[2]) <= base_axis_tol * n;
}

void Arm5::finish_theta1_family(const double pt[3], ReachReason none_reason, Arm5Result& out) const noexcept {
  // Rotating about l_y maps solutions to solutions: move every branch to theta_1 = 0.
  for (int i = 0; i < out.count; ++i) out.q[i][0] = 0.0;
  remove_duplicates(out, 0);
  finish_limits(out);
  if (out.count == 0) {
    set_none_verdict(position_verdict(*this, pt), none_reason, false, out);
  } else {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::theta1_free;
  }
}

}  // namespace cgakin
