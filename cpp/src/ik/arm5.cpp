// The 5-DOF arm: forward kinematics by motors and closed-form IK by spheres
// (section 6.1, eqs 74-101; section 8.1).  See cgakin/ik/arm5.hpp for the
// geometry, the joint conventions and the branch labels.
//
// The hot path (ik_direction / ik_pose / ik_position) follows the paper's steps
// with the meets evaluated in closed form inside the plane pi_1, where every
// entity reduces to 2-D: writing u for the unit horizontal direction of pi_1,
// a point of pi_1 has meridian coordinates (s, y) = (x.u, x.e2).
//   step 1  P_n2 = l_t ^ S_t (76) = {p_t - d3 l_t, p_t + d3 l_t};
//   step 2  pi_1* = l_y* ^ p2 (81); P_p0 = z_0 ^ pi_1 (82) = {r0 u + h e2, -r0 u + h e2};
//   step 3  P_n1 = S_1 ^ S_2 ^ pi_1 (85): the two circles |x - p0| = d1, |x - p2| = d2 in pi_1;
//   step 4  l_1, l_2, l_3, pi_3 (86-90): directions p1 - p0, p2 - p1, p_t - p2 and the
//           wrist axis w = normal of pi_3;
//   step 5  signed angles (91-95): every arccos(a.b) becomes atan2(|a x b| signed, a.b),
//           the sign taken about the joint's own axis, so that fk(ik(x)) = x.
// Arm5::entities builds the same steps with the generic algebra; the tests
// check that both agree.
#include "cgakin/ik/arm5.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/ik/spheres.hpp"

namespace cgakin {

using ik_entities::wrap_angle;

namespace {

/// sqrt(a^2 + b^2) without std::hypot's overflow guard (lengths here are O(1); hypot costs ~20 ns).
inline double norm2d(double a, double b) noexcept { return std::sqrt(a * a + b * b); }

constexpr double kPi = 3.14159265358979323846;

void require_finite(const double* v, int n, const char* what) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string(what) + " contains NaN or infinity (entry " + std::to_string(i) + ")");
}

void require_length(double v, const char* name, bool allow_zero) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
    throw std::invalid_argument(std::string("Arm5: ") + name + " must be a finite length " +
                                (allow_zero ? ">= 0" : "> 0") + ", got " + std::to_string(v));
}

inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/// Two circles |x - c1| = r1, |x - c2| = r2 in a plane (meridian coordinates),
/// the 2-D form of the point pair S1 ^ S2 ^ pi (85).  Returns the number of
/// points (0, 1 for a tangent within `hsq_tol`, 2).  out = {s_a, y_a, s_b, y_b},
/// point a to the left of c1 -> c2.
int circle_circle(double c1s, double c1y, double r1, double c2s, double c2y, double r2, double hsq_tol,
                  double out[4]) noexcept {
  const double ds = c2s - c1s, dy = c2y - c1y;
  const double D2 = ds * ds + dy * dy;
  if (D2 <= 0.0) return 0;  // concentric: no point pair (or a whole circle when r1 == r2)
  const double invD = 1.0 / std::sqrt(D2);
  const double a = 0.5 * (r1 * r1 - r2 * r2 + D2) * invD;
  double hsq = r1 * r1 - a * a;
  if (hsq < -hsq_tol) return 0;
  const double ex = ds * invD, ey = dy * invD;
  const double ms = c1s + a * ex, my = c1y + a * ey;
  if (hsq <= hsq_tol) {  // tangent: one point (clamped)
    out[0] = out[2] = ms;
    out[1] = out[3] = my;
    return 1;
  }
  const double hh = std::sqrt(hsq);
  out[0] = ms - hh * ey;
  out[1] = my + hh * ex;
  out[2] = ms + hh * ey;
  out[3] = my - hh * ex;
  return 2;
}

}  // namespace

// ---------------------------------------------------------------- labels / names
const char* reach_name(Reach r) noexcept {
  switch (r) {
    case Reach::unreachable: return "unreachable";
    case Reach::tangent: return "tangent";
    case Reach::circle: return "circle";
    case Reach::sphere: return "sphere";
    case Reach::singular_base_axis: return "singular_base_axis";
  }
  return "?";
}

const char* reach_reason_text(ReachReason r) noexcept {
  switch (r) {
    case ReachReason::none: return "";
    case ReachReason::beyond_outer_sphere:
      return "S_t = p_t - 1/2 d3^2 einf does not meet the workspace of p2: p_t is beyond the outer sphere S_e = p0 - 1/2 (d1+d2)^2 einf";
    case ReachReason::inside_inner_hole:
      return "S_t lies inside the inner sphere of radius |d1-d2| around p0: p_t is in the workspace's inner hole";
    case ReachReason::encloses_workspace:
      return "S_t encloses the whole workspace of p2 (p_t is closer to every wrist point than d3)";
    case ReachReason::direction_not_reachable:
      return "the position is reachable, but not with this tool direction: |p2 - p0| is outside [|d1-d2|, d1+d2] for both shoulders";
    case ReachReason::orientation_not_reachable:
      return "p_t is reachable along l_t, but no branch has the requested gripper plane (a 5-DOF arm needs l_2 to meet the normal j_z of pi_t)";
    case ReachReason::touches_outer_sphere: return "S_t is tangent to the outer sphere S_e: a single wrist point (Fig. 14b)";
    case ReachReason::touches_inner_sphere: return "S_t is tangent to the inner sphere |x - p0| = |d1-d2|: a single wrist point";
    case ReachReason::meets_outer_sphere:
      return "S_t cuts the boundary of the workspace of p2: the wrist points form a circle-bounded cap z_s = S_e ^ S_t (Fig. 14a)";
    case ReachReason::inside_shell:
      return "S_t lies inside S_e and outside the inner sphere: every point of S_t is a wrist point (Fig. 15a)";
    case ReachReason::target_on_base_axis:
      return "p_t lies on the base axis l_y, so pi_1 = l_y ^ p_t is undefined; the default uses theta_1 = 0 (pi_1 = xy-plane)";
    case ReachReason::wrist_on_base_axis:
      return "p2 lies on the base axis l_y, so pi_1 = l_y ^ p2 (81) is undefined; theta_1 is taken so that pi_1 contains l_t (theta_1 = 0 if l_t is vertical); with a gripper plane, "
             "theta_1 is solved per elbow so that the wrist axis lies in that plane (a tilted tool), or pi_1 contains its normal (a vertical tool)";
    case ReachReason::behind_or_inside_sphere:
      return "the target lies within d2 of the tilt centre p1: no line through p_t is tangent to S_1, the cameras cannot fixate it";
    case ReachReason::fixates_target:
      return "S_1 ^ S_2 is the circle of camera centres that see p_t at right angles to l_2; pi_1 cuts it in the two points P_p2 (116)";
    case ReachReason::theta1_free:
      return "theta_1 is free: p_t lies on the base axis l_y and the request is symmetric about l_y (position only, or the tool "
             "direction / gripper-plane normal parallel to l_y), so every rotation of a solution about l_y is a solution; "
             "returned: every branch of the representative theta_1 = 0 (pi_1 = xy-plane)";
  }
  return "?";
}

std::string arm5_label(unsigned bits) {
  std::string s = (bits & arm5_branch::back) ? "back" : "front";
  s += (bits & arm5_branch::elbow_down) ? "/down" : "/up";
  s += (bits & arm5_branch::wrist_far) ? "/far" : "/near";
  s += (bits & arm5_branch::wrist_neg) ? "/-" : "/+";
  if (bits >> 4) s += "#" + std::to_string(bits >> 4);
  return s;
}

// ---------------------------------------------------------------- construction / FK
std::array<double, 5> Arm5::default_lower() noexcept {
  return {-kPi, -kPi / 2, -0.75 * kPi, -kPi, -0.75 * kPi};
}
std::array<double, 5> Arm5::default_upper() noexcept { return {kPi, kPi / 2, 0.75 * kPi, kPi, 0.75 * kPi}; }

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
  const double o[3] = {0, 0, 0}, p0[3] = {r0_, h, 0}, p1[3] = {r0_, h + d1, 0}, p2[3] = {r0_, h + d1 + d2, 0};
  const double ey[3] = {0, 1, 0}, mz[3] = {0, 0, -1};
  lines_ = {ik_entities::joint_line(o, ey), ik_entities::joint_line(p0, mz), ik_entities::joint_line(p1, mz),
            ik_entities::joint_line(p1, ey), ik_entities::joint_line(p2, mz)};
  tool_home_ = {r0_, h + d1 + d2 + d3, 0};
}

Motor Arm5::fk_motor(const double q[5]) const noexcept {
  Motor M = motor_exp(lines_[0], q[0]);
  for (int i = 1; i < 5; ++i) M = M * motor_exp(lines_[i], q[i]);
  return M;
}

void Arm5::fk(const double q[5], double pose[16]) const noexcept {
  // Home gripper frame: x = e1 (gripper-plane normal), y = -e3 (wrist axis), z = e2 (l_t).
  static constexpr double ex[3] = {1, 0, 0}, ey[3] = {0, 0, -1}, ez[3] = {0, 1, 0};
  ik_entities::pose_of(fk_motor(q), tool_home_.data(), ex, ey, ez, pose);
}

void Arm5::joint_points(const double q[5], double p0[3], double p1[3], double p2[3], double pt[3]) const noexcept {
  const double hp0[3] = {r0_, h_, 0}, hp1[3] = {r0_, h_ + d1_, 0}, hp2[3] = {r0_, h_ + d1_ + d2_, 0};
  Motor M = motor_exp(lines_[0], q[0]);
  apply_point(M, hp0, p0);
  M = M * motor_exp(lines_[1], q[1]);
  apply_point(M, hp1, p1);
  M = M * motor_exp(lines_[2], q[2]) * motor_exp(lines_[3], q[3]);
  apply_point(M, hp2, p2);
  M = M * motor_exp(lines_[4], q[4]);
  apply_point(M, tool_home_.data(), pt);
}

// ---------------------------------------------------------------- reachability (8.1)
namespace {
struct Verdict {
  Reach reach;
  ReachReason reason;
  bool on_axis;
};
}  // namespace

static Verdict position_verdict(double r0, double h, double d0, double d1, double d2, double d3,
                                const double pt[3]) noexcept {
  // In the meridian plane of p_t: P = (rho, y), its mirror P' = (-rho, y); the
  // wrist p2 of the front shoulder sweeps the annulus A around c = (r0, h) with
  // radii [|d1-d2|, d1+d2] (the shell between the inner sphere and S_e); the
  // back shoulder sweeps its mirror.  Turning the base makes the set of reachable
  // distances |p_t - p2| the interval [m, M] below, so S_t meets the workspace iff
  // m <= d3 <= M (Fig. 14-15; joint limits ignored).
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
  const double scale = ro + d3 + d0;
  const double tol = 1e-13 * scale;
  const bool on_axis = rho <= Arm5::base_axis_tol * scale;  // scale = d0 + d1 + d2 + d3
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

Reach Arm5::reachability(const double pt[3], ReachReason* reason) const {
  require_finite(pt, 3, "target position");
  Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (v.reach != Reach::unreachable && v.on_axis) v = {Reach::singular_base_axis, ReachReason::theta1_free, true};
  if (reason) *reason = v.reason;
  return v.reach;
}

bool Arm5::default_wrist_point(const double pt[3], double p2[3]) const {
  require_finite(pt, 3, "target position");
  const double scale = d1_ + d2_ + d3_ + d0_;
  const double tol = 1e-13 * scale;
  double rho = norm2d(pt[0], pt[2]), ux = 1.0, uz = 0.0;
  if (rho > 1e-12 * scale) {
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
  // else the highest point of S_t's meridian circle on the boundary of the workspace.
  double best_s = rho, best_y = pt[1] + d3_;
  bool found = in_workspace(best_s, best_y);
  if (!found) {
    best_y = -INFINITY;
    double radii[2] = {ro, ri};
    for (double c : centres)
      for (int k = 0; k < (ri > 0 ? 2 : 1); ++k) {
        double xy[4];
        const int n = circle_circle(rho, pt[1], d3_, c, h_, radii[k], 1e-13 * d3_ * radii[k], xy);
        for (int j = 0; j < n; ++j)
          if (xy[2 * j + 1] > best_y && in_workspace(xy[2 * j], xy[2 * j + 1])) {
            best_s = xy[2 * j];
            best_y = xy[2 * j + 1];
            found = true;
          }
      }
  }
  if (!found) return false;
  p2[0] = best_s * ux;
  p2[1] = best_y;
  p2[2] = best_s * uz;
  return true;
}

// ---------------------------------------------------------------- IK core (steps 2-5)
void Arm5::solve_from_wrist(const double p2[3], const double pt[3], unsigned far_bit, const double* plane_normal,
                            double plane_sin_tol, Arm5Result& out, bool& singular, int& rejected) const noexcept {
  using ik_entities::atan2_batch;
  const double scale = d1_ + d2_ + d3_ + d0_;
  // Step 4's l_3 direction: the tool, from p2 to p_t (unit: |p_t - p2| = d3 from P_n2).
  const double inv_d3 = 1.0 / d3_;
  const double t[3] = {(pt[0] - p2[0]) * inv_d3, (pt[1] - p2[1]) * inv_d3, (pt[2] - p2[2]) * inv_d3};
  // Step 2: pi_1 = l_y ^ p2 (81); u is its horizontal unit direction towards p2.
  double rho = norm2d(p2[0], p2[2]), ux = 1.0, uz = 0.0;
  // Candidate arm-plane directions u (more than one only for p2 on l_y with a gripper plane).
  double cand_u[4][2];
  int ncand_u = 0;
  if (rho > 1e-12 * scale) {
    ux = p2[0] / rho;
    uz = p2[2] / rho;
  } else {  // p2 on l_y: pi_1 undefined; take the plane that contains l_t (or, with l_t on l_y too, the plane normal)
    singular = true;
    rho = 0.0;
    const double th = norm2d(t[0], t[2]);
    const double nh = plane_normal ? norm2d(plane_normal[0], plane_normal[2]) : 0.0;
    if (th > 1e-12) {
      ux = t[0] / th;
      uz = t[2] / th;
    } else if (nh > 1e-12) {
      // l_t along l_y too: l_2 lies in pi_1, so the wrist axis l_2 x l_t is the horizontal
      // normal of pi_1 (or undefined); it lies in pi_t iff pi_1 contains the (then
      // horizontal) gripper-plane normal: u = n_h / |n_h| (the shoulder loop adds -u).
      ux = plane_normal[0] / nh;
      uz = plane_normal[2] / nh;
    } else {
      ux = 1.0;
      uz = 0.0;
    }
    if (plane_normal && th > 1e-12) {
      // p2 on l_y, tool tilted, gripper plane given.  In the arm plane pi_1 (horizontal
      // direction u_b of the branch's shoulder) p2 = (0, y2) in meridian coordinates, so the
      // triangle p0 p1 p2 -- and with it l_2 = fs u_b + fy e2 -- does not depend on theta_1.
      // The wrist axis (normal of pi_3 = plane(l_2, l_t)) lies in the gripper plane pi_t iff
      // it is +-(l_t x n) =: +-w, i.e. iff l_2 . w = 0 (the normal n lies in pi_3):
      //   fs (u_b . w_h) + fy w_y = 0,  w_h = (w_x, w_z) = R (cos psi, sin psi),
      // so u_b . w_h / R = c0 = -fy w_y / (fs R) and u_b = c0 w_h/R +- sqrt(1 - c0^2) w_h_perp/R:
      // two arm planes per elbow (none if |c0| > 1).  If fs = 0 or R = 0 the condition does
      // not involve theta_1 (it holds for all or none): the plane through l_t is kept.
      double w[3];
      cross3(t, plane_normal, w);
      const double R = norm2d(w[0], w[2]);
      const double ds = -r0_, dy = p2[1] - h_, D2 = ds * ds + dy * dy;
      if (R > 1e-12 && D2 > 0.0) {
        const double D = std::sqrt(D2), invD = 1.0 / D;
        const double a = 0.5 * (d1_ * d1_ - d2_ * d2_ + D2) * invD, hsq = d1_ * d1_ - a * a;
        if (hsq >= -1e-13 * d1_ * d1_) {
          const double hh = hsq > 1e-13 * d1_ * d1_ ? std::sqrt(hsq) : 0.0;
          const double ex = ds * invD, ey = dy * invD, ms = r0_ + a * ex, my = h_ + a * ey;
          const double hx = w[0] / R, hz = w[2] / R;
          for (int side = 0; side < (hh > 0.0 ? 2 : 1); ++side) {
            const double sg = side ? -1.0 : 1.0;
            const double fs = -(ms - sg * hh * ey), fy = p2[1] - (my + sg * hh * ex);  // |.| = d2
            if (!(std::abs(fs) > 1e-12 * d2_)) continue;
            double c0 = -fy * w[1] / (fs * R);
            if (std::abs(c0) > 1.0 + 1e-12) continue;
            c0 = std::max(-1.0, std::min(1.0, c0));
            const double s0 = std::sqrt(std::max(0.0, 1.0 - c0 * c0));
            for (int pm = 0; pm < (s0 > 0.0 ? 2 : 1) && ncand_u < 4; ++pm) {
              const double sp = pm ? -s0 : s0;
              cand_u[ncand_u][0] = c0 * hx - sp * hz;
              cand_u[ncand_u][1] = c0 * hz + sp * hx;
              ++ncand_u;
            }
          }
        }
      }
    }
  }
  if (ncand_u == 0) {
    cand_u[0][0] = ux;
    cand_u[0][1] = uz;
    ncand_u = 1;
  }
  const int count0 = out.count;
  for (int ic = 0; ic < ncand_u; ++ic) {
  ux = cand_u[ic][0];
  uz = cand_u[ic][1];
  [&] {
  // The angles of step 5 are collected as (y, x) pairs and evaluated together by
  // atan2_batch: Y/X[0] theta_1; per shoulder alpha, beta, gamma; per branch theta_4, theta_5.
  double Y[16], X[16], A[16];
  int np = 0;
  Y[np] = -uz;  // u = R_y(theta1) e1 = (cos, 0, -sin)
  X[np++] = ux;
  struct Branch {
    int shoulder, elbow, i_angles, sign, i45;
  } br[4];
  int nb = 0;
  const double hsq_tol = 1e-13 * d1_ * d1_;  // rounding of r1^2 - a^2 is ~1e-16 d1^2
  const double inv_d2 = 1.0 / d2_;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    // The two points of P_p0 = z_0 ^ pi_1 (82): p0 = +-r0 u + h e2.  In the branch's
    // own meridian frame u_b = sigma u, p0 = (r0, h) and p2 = (sigma rho, y2).
    const double sigma = shoulder ? -1.0 : 1.0;
    const double ubx = sigma * ux, ubz = sigma * uz;
    const double s2 = sigma * rho, y2 = p2[1];
    // Step 3: P_n1 = S_1 ^ S_2 ^ pi_1 (85), S_1 around p0 (83 prints p1: typo), S_2 around p2 (84),
    // in pi_1: the circles |x - p0| = d1 and |x - p2| = d2 (chord midpoint m, half-chord hh).
    const double ds = s2 - r0_, dy = y2 - h_;
    const double D2 = ds * ds + dy * dy;
    if (D2 <= 0.0) continue;  // p2 = p0: a whole circle of elbows (d1 = d2) or none
    const double D = std::sqrt(D2), invD = 1.0 / D;
    const double a = 0.5 * (d1_ * d1_ - d2_ * d2_ + D2) * invD;
    const double hsq = d1_ * d1_ - a * a;
    if (hsq < -hsq_tol) continue;
    const double hh = hsq > hsq_tol ? std::sqrt(hsq) : 0.0;
    const double ex = ds * invD, ey = dy * invD;
    // Triangle p0 p1 p2: alpha = direction p0 -> p2 from +y towards +u_b, beta the angle
    // at p0, gamma the angle at p2.  Point a = m + hh (-ey, ex) has theta_2 = alpha - beta,
    // forearm angle alpha + gamma, theta_3 = beta + gamma; point b the mirror image.
    const int i_angles = np;
    Y[np] = ex, X[np++] = ey;
    Y[np] = hh, X[np++] = a;
    Y[np] = hh, X[np++] = D - a;
    const double ms = r0_ + a * ex, my = h_ + a * ey;
    const double pa[2] = {ms - hh * ey, my + hh * ex}, pb[2] = {ms + hh * ey, my - hh * ex};
    // elbow up = the higher point (ties: farther from the base axis, larger s)
    const bool a_up = !(pb[1] > pa[1] || (pb[1] == pa[1] && pb[0] > pa[0]));
    const int n = hh > 0.0 ? 2 : 1;
    // wrist axis at theta4 = 0: the shoulder axis, R_y(theta1)(-e3) = e2 x u_b
    const double w0[3] = {ubz, 0.0, -ubx};
    for (int k = 0; k < n; ++k) {  // k = 0: elbow up
      const bool use_a = (k == 0) == a_up;
      const double* p1 = use_a ? pa : pb;
      const double fs = (s2 - p1[0]) * inv_d2, fy = (y2 - p1[1]) * inv_d2;  // l_2 direction
      const double f[3] = {fs * ubx, fy, fs * ubz};
      // (94)-(95) signed: pi_3 = plane(l_2, l_3); its normal n = f x t is the wrist axis.
      double nrm[3], c[3];
      cross3(f, t, nrm);
      const double s5 = std::sqrt(dot3(nrm, nrm)), c5 = dot3(f, t);
      if (s5 > 1e-12) {
        if (plane_normal && std::abs(dot3(nrm, plane_normal)) > plane_sin_tol * s5) {
          ++rejected;
          continue;
        }
        cross3(w0, nrm, c);  // theta_4 from w0 to n about f: atan2 needs no normalization
        Y[np] = dot3(f, c), X[np++] = dot3(w0, nrm);
        Y[np] = s5, X[np++] = c5;
      } else {  // tool along the forearm: theta4 free; keep pi_3 = pi_1 or fit the gripper plane
        double w[3] = {w0[0], w0[1], w0[2]};
        if (plane_normal) {
          cross3(t, plane_normal, w);
          const double wn = 1.0 / std::sqrt(dot3(w, w));
          for (double& v : w) v *= wn;
        }
        cross3(w0, w, c);
        Y[np] = dot3(f, c), X[np++] = dot3(w0, w);
        Y[np] = 0.0, X[np++] = c5;  // theta_5 = 0 or pi
      }
      br[nb++] = {shoulder, k, i_angles, use_a ? 1 : -1, np - 2};
    }
  }
  atan2_batch(Y, X, A, np);
  const double theta1_front = A[0];
  for (int b = 0; b < nb; ++b) {
    const Branch& B = br[b];
    if (out.count + 2 > Arm5Result::max_solutions) return;
    const double alpha = A[B.i_angles], beta = A[B.i_angles + 1], gamma = A[B.i_angles + 2];
    const double theta1 = B.shoulder ? wrap_angle(theta1_front + kPi) : theta1_front;
    const double theta2 = wrap_angle(alpha - B.sign * beta);
    const double theta3 = wrap_angle(B.sign * (beta + gamma));
    const double theta4 = A[B.i45], theta5 = A[B.i45 + 1];
    const unsigned bits = far_bit | (B.shoulder ? arm5_branch::back : 0u) | (B.elbow ? arm5_branch::elbow_down : 0u);
    out.q[out.count] = {theta1, theta2, theta3, theta4, theta5};
    out.branch[out.count++] = bits;
    out.q[out.count] = {theta1, theta2, theta3, wrap_angle(theta4 + kPi), wrap_angle(-theta5)};
    out.branch[out.count++] = bits | arm5_branch::wrist_neg;
  }
  }();
  }
  if (ncand_u > 1) {  // arm planes of different elbows may give the same joint vector twice
    int k = count0;
    for (int i = count0; i < out.count; ++i) {
      bool dup = false;
      for (int j = count0; j < k && !dup; ++j) {
        double d = 0.0;
        for (int c = 0; c < 5; ++c) d = std::max(d, std::abs(wrap_angle(out.q[j][c] - out.q[i][c])));
        dup = d < 1e-9;
      }
      if (dup) continue;
      out.q[k] = out.q[i];
      out.branch[k++] = out.branch[i];
    }
    out.count = k;
  }
}

void Arm5::finish_limits(Arm5Result& out) const noexcept {
  constexpr double two_pi = 2.0 * kPi;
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

bool Arm5::theta1_free(const double pt[3], const double dir[3]) const noexcept {
  if (!(norm2d(pt[0], pt[2]) <= base_axis_tol * (d0_ + d1_ + d2_ + d3_))) return false;
  if (!dir) return true;
  const double n = std::sqrt(dot3(dir, dir));
  return n > 0.0 && norm2d(dir[0], dir[2]) <= base_axis_tol * n;
}

void Arm5::finish_theta1_family(const double pt[3], ReachReason none_reason, Arm5Result& out) const noexcept {
  // Rotating about l_y maps solutions to solutions: move every branch to theta_1 = 0.
  int k = 0;
  for (int i = 0; i < out.count; ++i) {
    auto q = out.q[i];
    q[0] = 0.0;
    bool dup = false;
    for (int j = 0; j < k && !dup; ++j) {
      double d = 0.0;
      for (int c = 1; c < 5; ++c) d = std::max(d, std::abs(wrap_angle(out.q[j][c] - q[c])));
      dup = d < 1e-9;
    }
    if (dup) continue;
    out.q[k] = q;
    out.branch[k++] = out.branch[i];
  }
  out.count = k;
  finish_limits(out);
  if (out.count == 0) {
    const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
    out.reach = Reach::unreachable;
    out.reason = v.reach == Reach::unreachable ? v.reason : none_reason;
  } else {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::theta1_free;
  }
}

// ---------------------------------------------------------------- IK entry points
void Arm5::ik_direction(const double pt[3], const double lt[3], Arm5Result& out, bool both_points) const {
  require_finite(pt, 3, "target position");
  require_finite(lt, 3, "tool direction");
  const double n = std::sqrt(dot3(lt, lt));
  if (!(n > 1e-12))
    throw std::invalid_argument("tool direction must be a non-zero vector, got norm " + std::to_string(n));
  const double t[3] = {lt[0] / n, lt[1] / n, lt[2] / n};
  out.count = 0;
  int rejected = 0;
  bool singular = false;
  if (theta1_free(pt, t)) {  // a family in theta_1: every branch of theta_1 = 0 (header comment)
    const double ps[3] = {0.0, pt[1], 0.0}, ts = t[1] > 0.0 ? 1.0 : -1.0;
    const double near[3] = {0.0, pt[1] - d3_ * ts, 0.0}, far[3] = {0.0, pt[1] + d3_ * ts, 0.0};
    solve_from_wrist(near, ps, 0u, nullptr, 0.0, out, singular, rejected);
    if (both_points) solve_from_wrist(far, ps, arm5_branch::wrist_far, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::direction_not_reachable, out);
    return;
  }
  // Step 1: P_n2 = l_t ^ S_t (76): the two points p_t -+ d3 l_t.
  const double near[3] = {pt[0] - d3_ * t[0], pt[1] - d3_ * t[1], pt[2] - d3_ * t[2]};
  solve_from_wrist(near, pt, 0u, nullptr, 0.0, out, singular, rejected);
  if (both_points) {
    const double far[3] = {pt[0] + d3_ * t[0], pt[1] + d3_ * t[1], pt[2] + d3_ * t[2]};
    solve_from_wrist(far, pt, arm5_branch::wrist_far, nullptr, 0.0, out, singular, rejected);
  }
  finish_limits(out);
  const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = v.reach == Reach::unreachable ? v.reason : ReachReason::direction_not_reachable;
  } else if (singular) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::wrist_on_base_axis;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;  // tolerance edge
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}


// ---------------------------------------------------------------- near-axis pose polishing
namespace {
// Residual of a full pose target at q: position (3), tool axis z (3) and the wrist axis
// (y column) against the gripper-plane normal x_T (1: y . x_T = 0 <=> x = +-x_T).
void pose_residual(const Arm5& arm, const double q[5], const double pt[3], const double z[3], const double x[3],
                   double r[7]) noexcept {
  double F[16];
  arm.fk(q, F);
  r[0] = F[3] - pt[0], r[1] = F[7] - pt[1], r[2] = F[11] - pt[2];
  r[3] = F[2] - z[0], r[4] = F[6] - z[1], r[5] = F[10] - z[2];
  r[6] = F[1] * x[0] + F[5] * x[1] + F[9] * x[2];
}
double max_abs7(const double r[7]) noexcept {
  double m = 0.0;
  for (int i = 0; i < 7; ++i) m = std::max(m, std::abs(r[i]));
  return m;
}
// Gauss-Newton on pose_residual (central differences of the FK, step 1e-7 rad: truncation
// ~1e-14); at most `steps` steps.  Returns the final max |residual|.
double polish_pose(const Arm5& arm, std::array<double, 5>& q, const double pt[3], const double z[3], const double x[3],
                   int steps) noexcept {
  double r[7];
  pose_residual(arm, q.data(), pt, z, x, r);
  double err = max_abs7(r);
  constexpr double hstep = 1e-7;
  for (int it = 0; it < steps && err > 1e-14; ++it) {
    double J[7][5];
    for (int j = 0; j < 5; ++j) {
      double qp[5], qm[5], rp[7], rm[7];
      for (int c = 0; c < 5; ++c) qp[c] = qm[c] = q[c];
      qp[j] += hstep, qm[j] -= hstep;
      pose_residual(arm, qp, pt, z, x, rp);
      pose_residual(arm, qm, pt, z, x, rm);
      for (int i = 0; i < 7; ++i) J[i][j] = (rp[i] - rm[i]) / (2.0 * hstep);
    }
    // normal equations (J^T J) dq = -J^T r, Gaussian elimination with partial pivoting
    double A[5][6];
    for (int a = 0; a < 5; ++a) {
      for (int b = 0; b < 5; ++b) {
        double sum = 0.0;
        for (int i = 0; i < 7; ++i) sum += J[i][a] * J[i][b];
        A[a][b] = sum;
      }
      double sum = 0.0;
      for (int i = 0; i < 7; ++i) sum += J[i][a] * r[i];
      A[a][5] = -sum;
    }
    bool ok = true;
    for (int c = 0; c < 5 && ok; ++c) {
      int piv = c;
      for (int a = c + 1; a < 5; ++a)
        if (std::abs(A[a][c]) > std::abs(A[piv][c])) piv = a;
      if (!(std::abs(A[piv][c]) > 1e-30)) {
        ok = false;
        break;
      }
      if (piv != c)
        for (int b = 0; b < 6; ++b) std::swap(A[c][b], A[piv][b]);
      for (int a = c + 1; a < 5; ++a) {
        const double f = A[a][c] / A[c][c];
        for (int b = c; b < 6; ++b) A[a][b] -= f * A[c][b];
      }
    }
    if (!ok) break;
    double dq[5];
    for (int c = 4; c >= 0; --c) {
      double sum = A[c][5];
      for (int b = c + 1; b < 5; ++b) sum -= A[c][b] * dq[b];
      dq[c] = sum / A[c][c];
    }
    std::array<double, 5> qn;
    for (int c = 0; c < 5; ++c) qn[c] = ik_entities::wrap_angle(q[c] + dq[c]);
    double rn[7];
    pose_residual(arm, qn.data(), pt, z, x, rn);
    const double en = max_abs7(rn);
    if (!(en < err)) break;
    q = qn;
    err = en;
    for (int i = 0; i < 7; ++i) r[i] = rn[i];
  }
  return err;
}
}  // namespace

void Arm5::ik_pose(const double pose[16], Arm5Result& out, bool match_plane, double plane_tol) const {
  require_finite(pose, 16, "target pose");
  const double pt[3] = {pose[3], pose[7], pose[11]};
  double z[3] = {pose[2], pose[6], pose[10]}, x[3] = {pose[0], pose[4], pose[8]};
  const double nz = std::sqrt(dot3(z, z));
  if (!(nz > 1e-12)) throw std::invalid_argument("target pose: the tool direction (z column) is zero");
  for (double& v : z) v /= nz;
  // gripper-plane normal: the x column, made orthogonal to l_t
  const double xz = dot3(x, z);
  for (int i = 0; i < 3; ++i) x[i] -= xz * z[i];
  const double nx = std::sqrt(dot3(x, x));
  if (match_plane && !(nx > 1e-9))
    throw std::invalid_argument("target pose: the gripper-plane normal (x column) is zero or parallel to the tool direction (z column)");
  if (match_plane)
    for (double& v : x) v /= nx;
  out.count = 0;
  int rejected = 0;
  bool singular = false;
  if (!match_plane && theta1_free(pt, z)) {  // a family in theta_1: every branch of theta_1 = 0
    const double ps[3] = {0.0, pt[1], 0.0}, near[3] = {0.0, pt[1] - d3_ * (z[1] > 0.0 ? 1.0 : -1.0), 0.0};
    solve_from_wrist(near, ps, 0u, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::direction_not_reachable, out);
    return;
  }
  const double p2[3] = {pt[0] - d3_ * z[0], pt[1] - d3_ * z[1], pt[2] - d3_ * z[2]};
  const double scale = d0_ + d1_ + d2_ + d3_, rho2 = norm2d(p2[0], p2[2]);
  if (match_plane && rho2 > 1e-12 * scale && rho2 <= near_axis_pose_rel * scale &&
      norm2d(z[0], z[2]) > 1e-12) {
    // Just off l_y with a tilted tool: theta_1 = atan2 of p2's tiny offset is badly
    // conditioned.  Seeds: the on-axis construction (p2 moved onto l_y, theta_1 from the
    // plane condition per elbow) and the normal path's branches; each polished by
    // Gauss-Newton on the exact pose residual, kept if it reaches the target to 1e-10.
    Arm5Result seeds;
    seeds.count = 0;
    bool sing_dummy = false;
    int rej_dummy = 0;
    const double p2s[3] = {0.0, p2[1], 0.0}, pts[3] = {d3_ * z[0], pt[1], d3_ * z[2]};
    solve_from_wrist(p2s, pts, 0u, x, 1e-6, seeds, sing_dummy, rej_dummy);
    solve_from_wrist(p2, pt, 0u, x, 1e-2, seeds, sing_dummy, rej_dummy);
    for (int i = 0; i < seeds.count && out.count < Arm5Result::max_solutions; ++i) {
      auto q = seeds.q[i];
      if (!(polish_pose(*this, q, pt, z, x, 4) <= 1e-10)) continue;
      bool dup = false;
      for (int j = 0; j < out.count && !dup; ++j) {
        double d = 0.0;
        for (int c = 0; c < 5; ++c) d = std::max(d, std::abs(wrap_angle(out.q[j][c] - q[c])));
        dup = d < 1e-7;
      }
      if (dup) continue;
      out.q[out.count] = q;
      out.branch[out.count++] = seeds.branch[i];
    }
    rejected += out.count == 0;
  } else {
    solve_from_wrist(p2, pt, 0u, match_plane ? x : nullptr, std::sin(plane_tol), out, singular, rejected);
  }
  finish_limits(out);
  const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = rejected ? ReachReason::orientation_not_reachable
                               : (v.reach == Reach::unreachable ? v.reason : ReachReason::direction_not_reachable);
  } else if (singular) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::wrist_on_base_axis;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}

void Arm5::ik_position(const double pt[3], Arm5Result& out) const {
  require_finite(pt, 3, "target position");
  out.count = 0;
  int rejected = 0;
  Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  out.reach = v.reach;
  out.reason = v.reason;
  if (v.reach == Reach::unreachable) return;
  double p2[3];
  if (theta1_free(pt)) {  // a family in theta_1: the default wrist point and every branch of theta_1 = 0
    const double ps[3] = {0.0, pt[1], 0.0};
    bool singular = false;
    if (default_wrist_point(ps, p2)) solve_from_wrist(p2, ps, 0u, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::beyond_outer_sphere, out);
    if (out.count == 0) out.reason = ReachReason::beyond_outer_sphere;
    return;
  }
  if (!default_wrist_point(pt, p2)) {  // only if r0 > d1 + d2 (no in-plane wrist point)
    out.reach = Reach::unreachable;
    out.reason = ReachReason::beyond_outer_sphere;
    return;
  }
  bool singular = false;
  solve_from_wrist(p2, pt, 0u, nullptr, 0.0, out, singular, rejected);
  finish_limits(out);
  if (v.on_axis) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::target_on_base_axis;
  } else if (singular) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::wrist_on_base_axis;
  }
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = ReachReason::beyond_outer_sphere;
  }
}

// ---------------------------------------------------------------- the 5-DOF case (96-101)
unsigned Arm5::plane_residuals(const double p2[3], const double pt[3], const double normal[3], double g[4]) const noexcept {
  const double scale = d1_ + d2_ + d3_ + d0_;
  const double inv_d3 = 1.0 / d3_;
  const double t[3] = {(pt[0] - p2[0]) * inv_d3, (pt[1] - p2[1]) * inv_d3, (pt[2] - p2[2]) * inv_d3};
  const double rho = norm2d(p2[0], p2[2]);
  if (!(rho > 1e-12 * scale)) return 0u;
  const double ux = p2[0] / rho, uz = p2[2] / rho;
  unsigned valid = 0;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double sigma = shoulder ? -1.0 : 1.0;
    const double s2 = sigma * rho, y2 = p2[1];
    const double ds = s2 - r0_, dy = y2 - h_, D2 = ds * ds + dy * dy;
    if (D2 <= 0.0) continue;
    const double invD = 1.0 / std::sqrt(D2);
    const double a = 0.5 * (d1_ * d1_ - d2_ * d2_ + D2) * invD, hsq = d1_ * d1_ - a * a;
    if (hsq < 0.0) continue;
    const double hh = std::sqrt(hsq), ex = ds * invD, ey = dy * invD;
    const double ms = r0_ + a * ex, my = h_ + a * ey;
    for (int side = 0; side < 2; ++side) {  // side 0: point a = m + hh (-ey, ex) (continuous in p2)
      const double sg = side ? -1.0 : 1.0;
      const double p1s = ms - sg * hh * ey, p1y = my + sg * hh * ex;
      const double fs = (s2 - p1s) / d2_, fy = (y2 - p1y) / d2_;
      const double f[3] = {fs * sigma * ux, fy, fs * sigma * uz};
      double nrm[3];
      cross3(f, t, nrm);
      const double s5 = std::sqrt(dot3(nrm, nrm));
      if (!(s5 > 0.0)) continue;
      g[2 * shoulder + side] = dot3(nrm, normal) / s5;
      valid |= 1u << (2 * shoulder + side);
    }
  }
  return valid;
}

void Arm5::ik_position_plane_scan(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const {
  // z_t = S_t ^ pi_t (97): centre p_t, radius d3, in the plane spanned by e_a, e_b.
  double ea[3], eb[3];
  {
    const double helper[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    cross3(n, helper, ea);
    const double na = 1.0 / std::sqrt(dot3(ea, ea));
    for (double& v : ea) v *= na;
    cross3(n, ea, eb);
  }
  auto wrist_point = [&](double phi, double p2[3]) {
    const double c = std::cos(phi), s = std::sin(phi);
    for (int i = 0; i < 3; ++i) p2[i] = pt[i] + d3_ * (c * ea[i] + s * eb[i]);
  };
  constexpr int K = 96;
  double g[K + 1][4];
  unsigned valid[K + 1];
  for (int k = 0; k <= K; ++k) {
    double p2[3];
    wrist_point(2.0 * kPi * k / K, p2);
    valid[k] = plane_residuals(p2, pt, n, g[k]);
  }
  out.count = 0;
  int roots = 0, rejected = 0;
  bool singular = false;
  const double sin_tol = std::sin(plane_tol);
  // Bisection for a sign change of combination c on [lo, hi] (g(lo) = glo), then steps 2-5.
  auto refine_and_solve = [&](int c, double lo, double glo, double hi) {
    for (int it = 0; it < 60 && std::abs(hi - lo) > 1e-16; ++it) {
      const double mid = 0.5 * (lo + hi);
      double p2[3], gm[4];
      wrist_point(mid, p2);
      const unsigned v = plane_residuals(p2, pt, n, gm);
      if (!((v >> c) & 1u)) {
        hi = mid;  // left the branch: the root is nearer lo
        continue;
      }
      if ((gm[c] < 0.0) == (glo < 0.0)) {
        lo = mid;
        glo = gm[c];
      } else {
        hi = mid;
      }
    }
    double p2[3];
    wrist_point(0.5 * (lo + hi), p2);
    Arm5Result one;
    one.count = 0;
    solve_from_wrist(p2, pt, 0u, n, sin_tol, one, singular, rejected);
    ++roots;
    for (int i = 0; i < one.count && out.count < Arm5Result::max_solutions; ++i) {
      bool dup = false;
      for (int j = 0; j < out.count && !dup; ++j) {
        double d = 0;
        for (int q = 0; q < 5; ++q) d = std::max(d, std::abs(wrap_angle(out.q[j][q] - one.q[i][q])));
        dup = d < 1e-9;
      }
      if (dup) continue;
      out.q[out.count] = one.q[i];
      out.branch[out.count++] = one.branch[i] | (static_cast<unsigned>(roots) << 4);
    }
  };
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < 4; ++c) {
      const bool v0 = (valid[k] >> c) & 1u, v1 = (valid[k + 1] >> c) & 1u;
      const double phi0 = 2.0 * kPi * k / K, phi1 = 2.0 * kPi * (k + 1) / K;
      if (v0 && v1) {
        if (g[k][c] == 0.0 || g[k][c] * g[k + 1][c] < 0.0) {
          refine_and_solve(c, phi0, g[k][c], phi1);
        } else if (std::min(std::abs(g[k][c]), std::abs(g[k + 1][c])) < 0.3) {
          // no sign change but |g| small: two close roots may hide here; look closer
          constexpr int S = 24;
          double gprev = g[k][c];
          for (int j = 1; j <= S; ++j) {
            const double pj = phi0 + (phi1 - phi0) * j / S;
            double p2[3], gj[4];
            wrist_point(pj, p2);
            if (!((plane_residuals(p2, pt, n, gj) >> c) & 1u)) break;
            if (gj[c] * gprev < 0.0) refine_and_solve(c, phi0 + (phi1 - phi0) * (j - 1) / S, gprev, pj);
            gprev = gj[c];
          }
        }
      } else if (v0 != v1) {
        // The elbow pair ends inside the interval (hh -> 0), where sides a and b meet with
        // a common residual: a root next to the end is a sign change up to that end.
        double in = v0 ? phi0 : phi1, outside = v0 ? phi1 : phi0;
        const double g_in = v0 ? g[k][c] : g[k + 1][c];
        for (int it = 0; it < 60 && std::abs(outside - in) > 1e-16; ++it) {
          const double mid = 0.5 * (in + outside);
          double p2[3], gm[4];
          wrist_point(mid, p2);
          if ((plane_residuals(p2, pt, n, gm) >> c) & 1u) in = mid; else outside = mid;
        }
        double p2[3], ge[4];
        wrist_point(in, p2);
        if (!((plane_residuals(p2, pt, n, ge) >> c) & 1u)) continue;
        if (ge[c] == 0.0 || (ge[c] < 0.0) != (g_in < 0.0)) refine_and_solve(c, v0 ? phi0 : phi1, g_in, in);
      }
    }
  finish_limits(out);
  const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = v.reach == Reach::unreachable ? v.reason : ReachReason::orientation_not_reachable;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}

// Near l_y with a near-vertical pi_t normal (see ik_position_plane): parametrize by theta_1.
// Every solution has p2 in its arm plane pi_1 = l_y ^ p2 (81) and on z_t = S_t ^ pi_t (97),
// so p2 is a point of the circle z_t met with the meridian plane pi_1(theta): with v the
// horizontal normal of pi_1, the line pi_t ^ pi_1 has direction d = n x v and foot
// m = p_t - a v + a (v.n) n, a = (p_t . v) / (1 - (v.n)^2), nearest p_t; p2 = m + sqrt(d3^2 -
// |p_t - m|^2) d.  p2(theta + pi) is the other point m - ... d, so theta in [0, 2 pi) covers
// both.  p_t is reached exactly by construction; what is left is the wrist-axis condition
// (l_2 meets j_z, 98) for each shoulder / elbow combination, the unsquared residual
// n_hat(l_2 x l_t) . n of plane_residuals, a smooth function of theta whose size is set by the
// offset and tilt themselves (no rho^4 factor: rho(p2) ~ d3 here).  Its roots are bracketed on
// a 128-point grid (local minima of |residual| are resampled 64 times finer for close pairs),
// bisected to rounding, and passed through steps 2-5 with the plane filter (minima of
// |residual| above 1e-13 are not solutions: the residual of a near-axis target is itself small,
// so plane_tol alone would accept whole arcs there).
void Arm5::ik_position_plane_near_axis(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const {
  auto wrist_point = [&](double th, double p2[3]) {
    const double v[3] = {std::sin(th), 0.0, std::cos(th)};  // normal of pi_1, whose u = (cos, 0, -sin)
    double d[3];
    cross3(n, v, d);
    const double dn = 1.0 / std::sqrt(dot3(d, d));  // |n x v| ~ 1: n is near vertical
    const double c = dot3(v, n), a = dot3(pt, v) / (1.0 - c * c);
    double m[3], dl2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      m[i] = pt[i] - a * v[i] + a * c * n[i];
      dl2 += (pt[i] - m[i]) * (pt[i] - m[i]);
    }
    const double hc = std::sqrt(std::max(0.0, d3_ * d3_ - dl2));
    for (int i = 0; i < 3; ++i) p2[i] = m[i] + hc * d[i] * dn;
  };
  constexpr int N = 128;
  constexpr double two_pi = 2.0 * kPi;
  double g[N + 1][4];
  unsigned valid[N + 1];
  for (int j = 0; j <= N; ++j) {
    double p2[3];
    wrist_point(two_pi * j / N, p2);
    valid[j] = plane_residuals(p2, pt, n, g[j]);
  }
  out.count = 0;
  int roots = 0, rejected = 0;
  bool singular = false;
  // Every combination's residual is small here (of the order of the offset and tilt), so the
  // plane filter of steps 2-5 gets a tolerance at the rounding level of a bisected root:
  // plane_tol alone would also pass the other, non-vanishing combinations at that p2.
  const double sin_tol = std::min(std::sin(plane_tol), 1e-13);  // raised to the bracket's |residual| below
  auto res = [&](double th, int c, double& gc) {
    double p2[3], gg[4];
    wrist_point(th, p2);
    const bool ok = (plane_residuals(p2, pt, n, gg) >> c) & 1u;
    gc = gg[c];
    return ok;
  };
  // Solutions at a root of combination c only: all four combinations share their roots to
  // leading order when the normal is vertical (the condition is then p_t in pi_1), so the
  // others' residuals at this p2 are at rounding level too, their own roots differing by
  // rounding (~1e-16 / offset in theta_1); each is taken at its own root.  Combination
  // c = 2 shoulder + side; side a of plane_residuals is theta_3 >= 0 in steps 2-5.
  auto solve_at = [&](double th, int c, double tol_at = 0.0) {
    double p2[3];
    wrist_point(th, p2);
    Arm5Result one;
    one.count = 0;
    solve_from_wrist(p2, pt, 0u, n, std::min(std::sin(plane_tol), std::max(sin_tol, tol_at)), one, singular, rejected);
    if (one.count == 0) return;
    ++roots;
    for (int i = 0; i < one.count && out.count < Arm5Result::max_solutions; ++i) {
      if (((one.branch[i] & arm5_branch::back) != 0u) != ((c >> 1) != 0)) continue;
      if ((c & 1) ? one.q[i][2] > 0.0 : one.q[i][2] < 0.0) continue;
      bool dup = false;
      for (int j = 0; j < out.count && !dup; ++j) {
        double dd = 0;
        for (int q = 0; q < 5; ++q) dd = std::max(dd, std::abs(wrap_angle(out.q[j][q] - one.q[i][q])));
        dup = dd < 1e-9;
      }
      if (dup) continue;
      out.q[out.count] = one.q[i];
      out.branch[out.count++] = one.branch[i] | (static_cast<unsigned>(roots) << 4);
    }
  };
  auto bisect = [&](int c, double a, double ga, double b) {
    double gb = 0.0;
    res(b, c, gb);
    for (int it = 0; it < 64 && b - a > 1e-16; ++it) {
      const double mid = 0.5 * (a + b);
      double gm;
      if (!res(mid, c, gm)) { b = mid; continue; }
      if (gm == 0.0) { a = b = mid; ga = gb = 0.0; break; }
      if ((gm < 0.0) == (ga < 0.0)) { a = mid; ga = gm; } else { b = mid; gb = gm; }
    }
    // the residual's rounding grows like 1 / sin(theta_5) (tool nearly along the forearm):
    // accept what the bracket ends, a rounding step apart, attain
    solve_at(0.5 * (a + b), c, 2.0 * std::max(std::abs(ga), std::abs(gb)));
  };
  for (int c = 0; c < 4; ++c)
    for (int j = 0; j < N; ++j) {
      const bool v0 = (valid[j] >> c) & 1u, v1 = (valid[j + 1] >> c) & 1u;
      if (!v0 || !v1) {
        if (v0 != v1) {  // the elbow pair ends in [j, j + 1]: a root at that end (sides a, b meet there)?
          double in = two_pi * (v0 ? j : j + 1) / N, outside = two_pi * (v0 ? j + 1 : j) / N, gi;
          for (int it = 0; it < 64 && std::abs(outside - in) > 1e-16; ++it) {
            const double mid = 0.5 * (in + outside);
            if (res(mid, c, gi)) in = mid; else outside = mid;
          }
          if (res(in, c, gi) && std::abs(gi) <= 1e-13) solve_at(in, c);
        }
        continue;
      }
      const double a = two_pi * j / N, b = two_pi * (j + 1) / N;
      if (g[j][c] == 0.0) { solve_at(a, c); continue; }
      if ((g[j][c] < 0.0) != (g[j + 1][c] < 0.0)) { bisect(c, a, g[j][c], b); continue; }
      // a local minimum of |g| without a sign change: two close roots (or a double one)?
      const int jm = j == 0 ? N - 1 : j - 1;
      if (!((valid[jm] >> c) & 1u) || std::abs(g[j][c]) > std::abs(g[jm][c]) || std::abs(g[j][c]) > std::abs(g[j + 1][c])) continue;
      constexpr int S = 64;
      const double lo = a - two_pi / N, hi = b;
      double gp, xp = lo;
      if (!res(lo, c, gp)) continue;
      double best = std::abs(gp), xbest = lo;
      for (int k = 1; k <= S; ++k) {
        const double x = lo + (hi - lo) * k / S;
        double gx;
        if (!res(x, c, gx)) break;
        if ((gx < 0.0) != (gp < 0.0)) bisect(c, xp, gp, x);
        if (std::abs(gx) < best) { best = std::abs(gx); xbest = x; }
        gp = gx;
        xp = x;
      }
      // a tangency (double root) only if the minimum is at the rounding level of the residual;
      // otherwise the plane filter's tolerance would accept whole arcs when the residual is small
      if (best <= 1e-13) solve_at(xbest, c);
    }
  finish_limits(out);
  const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = v.reach == Reach::unreachable ? v.reason : ReachReason::orientation_not_reachable;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}

namespace {
// The 5-DOF condition as a trigonometric polynomial (see ik_position_plane).
constexpr int kPlaneDeg = 10;       // its degree in phi (derived below, checked by the tests)
constexpr int kPlaneSamples = 32;   // > 2 kPlaneDeg: the DFT of the samples is exact
constexpr int kPlaneGrid = 128;     // the certified scan starts on this grid
struct PlaneTrig {
  double c[kPlaneGrid], s[kPlaneGrid];
  PlaneTrig() noexcept {
    for (int j = 0; j < kPlaneGrid; ++j) {
      c[j] = std::cos(2.0 * kPi * j / kPlaneGrid);
      s[j] = std::sin(2.0 * kPi * j / kPlaneGrid);
    }
  }
};
const PlaneTrig& plane_trig() noexcept {
  static const PlaneTrig t;
  return t;
}
}  // namespace

void Arm5::ik_position_plane(const double pt[3], const double normal[3], Arm5Result& out, double plane_tol) const {
  require_finite(pt, 3, "target position");
  require_finite(normal, 3, "plane normal");
  const double nn = std::sqrt(dot3(normal, normal));
  if (!(nn > 1e-12)) throw std::invalid_argument("plane normal must be a non-zero vector, got norm " + std::to_string(nn));
  const double n[3] = {normal[0] / nn, normal[1] / nn, normal[2] / nn};
  if (theta1_free(pt, n)) {
    // pi_t horizontal through p_t on l_y: the condition holds on all of z_t (F == 0), a family
    // in theta_1.  At theta_1 = 0 the wrist point lies on z_t and in pi_1 = xy-plane: p2 =
    // (+-d3, y, 0); l_2 and l_t lie in pi_1, so the wrist axis (normal of pi_1) is horizontal,
    // in pi_t.  p2 = (d3, y, 0) gives the front branches (theta_1 = 0) and the back ones at
    // theta_1 = pi, which rotated to theta_1 = 0 are the branches of p2 = (-d3, y, 0).
    const double ps[3] = {0.0, pt[1], 0.0}, p2[3] = {d3_, pt[1], 0.0}, nv[3] = {0.0, n[1] > 0.0 ? 1.0 : -1.0, 0.0};
    out.count = 0;
    int rejected = 0;
    bool singular = false;
    solve_from_wrist(p2, ps, 0u, nv, std::sin(plane_tol), out, singular, rejected);
    for (int i = 0; i < out.count; ++i) out.branch[i] |= 1u << 4;
    finish_theta1_family(ps, ReachReason::orientation_not_reachable, out);
    return;
  }
  if (norm2d(pt[0], pt[2]) <= near_axis_rel * (d0_ + d1_ + d2_ + d3_) && norm2d(n[0], n[2]) <= near_axis_tilt) {
    ik_position_plane_near_axis(pt, n, out, plane_tol);  // F ~ rho^4 is ill-conditioned there
    return;
  }
  // z_t = S_t ^ pi_t (97): p2(phi) = p_t + d3 (cos phi e_a + sin phi e_b), e_a, e_b an
  // orthonormal basis of pi_t; the tool direction is t = -(cos phi e_a + sin phi e_b).
  double ea[3], eb[3];
  {
    const double helper[3] = {std::abs(n[0]) < 0.9 ? 1.0 : 0.0, std::abs(n[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    cross3(n, helper, ea);
    const double na = 1.0 / std::sqrt(dot3(ea, ea));
    for (double& v : ea) v *= na;
    cross3(n, ea, eb);
  }
  auto wrist_point = [&](double phi, double p2[3]) {
    const double c = std::cos(phi), s = std::sin(phi);
    for (int i = 0; i < 3; ++i) p2[i] = pt[i] + d3_ * (c * ea[i] + s * eb[i]);
  };
  // The condition without square roots.  In the arm plane of shoulder sigma (meridian
  // coordinates, u_b = sigma u): D = p2 - p0 = (sigma rho - r0, y2 - h), |D|^2 (p2 - p1)
  // = P D - eps sqrt(Q) D_perp with P = (|D|^2 - d1^2 + d2^2)/2, Q = d2^2 |D|^2 - P^2 (85).
  // The wrist axis l_2 x l_t lies in pi_t iff l_2 . k = 0, k = s e_a - c e_b = n x t;
  // times rho: l_2 . g = 0 with g = (sigma A, k_y rho), A = p2_x k_x + p2_z k_z.
  // Squaring away eps: e_sigma = P^2 (D.g)^2 - Q (D_perp.g)^2 = 0.  e_{-sigma}(rho) =
  // e_sigma(-rho), so F = e_+ e_- is even in rho, a polynomial in (cos phi, sin phi):
  // by degree counting at most 20, in fact 10 (checked numerically when this was written:
  // a 128-point DFT of F over random poses has coefficients beyond 10 at rounding level).
  // Lengths are scaled by 1/L (dimensionless F).
  const double L = d0_ + d1_ + d2_ + d3_ + std::sqrt(dot3(pt, pt)), iL = 1.0 / L;
  const double r0 = r0_ * iL, hh0 = h_ * iL, d1 = d1_ * iL, d2 = d2_ * iL, d3 = d3_ * iL;
  const double P0[3] = {pt[0] * iL, pt[1] * iL, pt[2] * iL};
  auto condition = [&](double c, double s, double& mag) {
    double p2[3], k[3];
    for (int i = 0; i < 3; ++i) {
      p2[i] = P0[i] + d3 * (c * ea[i] + s * eb[i]);
      k[i] = s * ea[i] - c * eb[i];
    }
    const double rho = norm2d(p2[0], p2[2]);
    const double A = p2[0] * k[0] + p2[2] * k[2], Bg = k[1] * rho;
    double F = 1.0;
    mag = 1.0;
    for (int sh = 0; sh < 2; ++sh) {
      const double sg = sh ? -1.0 : 1.0;
      const double ds = sg * rho - r0, dy = p2[1] - hh0, D2 = ds * ds + dy * dy;
      const double P = 0.5 * (D2 - d1 * d1 + d2 * d2), Q = d2 * d2 * D2 - P * P;
      const double g0 = sg * A;
      const double Dg = ds * g0 + dy * Bg, Dpg = -dy * g0 + ds * Bg;
      const double t1 = P * P * Dg * Dg, t2 = Q * Dpg * Dpg;
      F *= t1 - t2;
      mag *= t1 + std::abs(t2) + 1e-300;
    }
    return F;
  };
  const PlaneTrig& T = plane_trig();
  // Fourier coefficients of F from 32 samples (exact for degree 10 up to rounding).
  double Fs[kPlaneSamples], mag_max = 0.0;
  constexpr int stride = kPlaneGrid / kPlaneSamples;
  for (int j = 0; j < kPlaneSamples; ++j) {
    double mag;
    Fs[j] = condition(T.c[stride * j], T.s[stride * j], mag);
    mag_max = std::max(mag_max, mag);
  }
  double ca[kPlaneDeg + 1], cb[kPlaneDeg + 1], S = 0.0;
  for (int k = 0; k <= kPlaneDeg; ++k) {
    double sa = 0.0, sb = 0.0;
    for (int j = 0; j < kPlaneSamples; ++j) {
      const int idx = (k * stride * j) & (kPlaneGrid - 1);
      sa += Fs[j] * T.c[idx];
      sb += Fs[j] * T.s[idx];
    }
    const double w = (k ? 2.0 : 1.0) / kPlaneSamples;
    ca[k] = sa * w;
    cb[k] = k ? sb * w : 0.0;
    const double ck = norm2d(ca[k], cb[k]);
    S += ck;
  }
  const double sin_tol = std::sin(plane_tol);
  if (!(S > 1e-11 * mag_max)) {
    // F vanishes identically (to rounding): the condition holds on whole arcs of z_t
    // (e.g. p_t on l_y with a symmetric plane).  No finite root set exists; fall back to
    // the sampled search of the individual branch residuals.
    ik_position_plane_scan(pt, n, out, plane_tol);
    return;
  }
  const double epsF = 4e-15 * (mag_max + S);  // rounding of F and of its coefficients
  auto eval = [&](double phi, double& f, double& df) {
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    double ck = 1.0, sk = 0.0;
    f = ca[0];
    df = 0.0;
    for (int k = 1; k <= kPlaneDeg; ++k) {
      const double c2 = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = c2;
      f += ca[k] * ck + cb[k] * sk;
      df += k * (cb[k] * ck - ca[k] * sk);
    }
  };
  // Certified scan.  On [m - r, m + r], Taylor's theorem with the remainder bound
  // |F^(4)| <= M4 = sum k^4 |c_k| gives |F - F(m)| <= |F'(m)| r + |F''(m)| r^2/2 +
  // |F^(3)(m)| r^3/6 + M4 r^4/24, and the like for F'.  An interval where the first
  // bound is below |F(m)| - epsF has no root; where the bound for F' is below |F'(m)|, F
  // is monotone and has a root iff its end values differ in sign (then refined by
  // safeguarded Newton).  Other intervals are halved.  Below w_min the point of least
  // |F| is a candidate (a double root, or two roots closer than w_min).  Where F is at
  // its rounding floor (epsF, including the rounding of the derivatives) or the budget
  // is spent, the interval becomes a "leaf" window decided on the well-scaled factors
  // below.  So every real root of F is bracketed, a candidate, or inside a leaf window.
  constexpr double two_pi = 2.0 * kPi, h = two_pi / kPlaneGrid, w_min = 1e-9;
  double M4 = 0.0;
  for (int k = 1; k <= kPlaneDeg; ++k) M4 += k * k * k * k * norm2d(ca[k], cb[k]);
  double cand[256], cand_half[256];
  bool cand_leaf[256];
  int ncand = 0;
  bool overflow = false;
  auto emit = [&](double phi, bool leaf = false, double half = 0.03, double r = 0.0) {
    if (leaf)  // a leaf already inside the window of an earlier leaf adds nothing
      for (int i = 0; i < ncand; ++i)
        if (cand_leaf[i] && std::abs(wrap_angle(cand[i] - phi)) + r <= 0.9 * cand_half[i]) return;
    for (int i = 0; i < ncand; ++i)
      if (cand_leaf[i] == leaf && std::abs(wrap_angle(cand[i] - phi)) < 1e-8) return;

    if (ncand < 256) {
      cand_leaf[ncand] = leaf;
      cand_half[ncand] = half;
      cand[ncand++] = phi;
    } else {
      overflow = true;
    }
  };
  auto eval2 = [&](double phi, double& f, double& d1f, double& d2f, double& d3f) {
    const double c1 = std::cos(phi), s1 = std::sin(phi);
    double ck = 1.0, sk = 0.0;
    f = ca[0];
    d1f = d2f = d3f = 0.0;
    for (int k = 1; k <= kPlaneDeg; ++k) {
      const double c2 = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = c2;
      const double v = ca[k] * ck + cb[k] * sk, w = cb[k] * ck - ca[k] * sk;
      f += v;
      d1f += k * w;
      d2f -= k * k * v;
      d3f -= k * k * k * w;
    }
  };
  auto refine = [&](double a, double fa, double b, double fb) {  // one simple root, F monotone
    double x = (std::abs(fa) < std::abs(fb)) ? a : b;
    for (int it = 0; it < 60 && b - a > 4e-16 * two_pi; ++it) {
      double fx, dx;
      eval(x, fx, dx);
      if (fx == 0.0) break;
      if ((fx < 0.0) == (fa < 0.0)) { a = x; fa = fx; } else { b = x; fb = fx; }
      double xn = x - fx / dx;
      if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
      if (std::abs(xn - x) < 1e-15) { x = xn; break; }
      x = xn;
    }
    double fx, dx;
    eval(x, fx, dx);
    // F changing by less than ~its rounding over 1e-3 rad: other roots may hide next to
    // this one below the rounding floor; examine G_sigma around it as well.
    emit(x, std::abs(dx) * 1e-3 < 16.0 * epsF, 0.03, 0.0);
  };
  struct Iv { double a, fa, b, fb; };
  Iv stack[256];
  int top = 0, nodes = 0;
  double gf[kPlaneGrid + 1];
  for (int j = 0; j < kPlaneGrid; j += 2) {
    double f = ca[0];
    for (int k = 1; k <= kPlaneDeg; ++k) {
      const int idx = (k * j) & (kPlaneGrid - 1);
      f += ca[k] * T.c[idx] + cb[k] * T.s[idx];
    }
    gf[j] = f;
  }
  gf[kPlaneGrid] = gf[0];
  for (int j = 0; j < kPlaneGrid && !overflow; j += 2) {
    if (gf[j] == 0.0) emit(h * j);
    stack[top++] = {h * j, gf[j], h * (j + 2), gf[j + 2]};
    while (top > 0) {
      const Iv I = stack[--top];
      const double w = I.b - I.a, r = 0.5 * w, m = I.a + r;
      double fm, f1, f2, f3;
      eval2(m, fm, f1, f2, f3);
      ++nodes;
      // (the rounding of F', F'' from the coefficients is ~k epsF, k^2 epsF, k <= 10)
      const double spread = std::abs(f1) * r + (std::abs(f2) * 0.5 + (std::abs(f3) / 6.0 + M4 * r / 24.0) * r) * r * r +
                            epsF * (10.0 * r + 50.0 * r * r + 170.0 * r * r * r);
      if (std::abs(fm) - epsF > spread) continue;
      if (std::abs(fm) + spread <= 2.0 * epsF) {  // F is at its rounding floor on all of [a, b]
        emit(m, true, std::max(0.03, r), r);
        continue;
      }
      if (std::abs(f1) - 10.0 * epsF > (std::abs(f2) + 100.0 * epsF + (0.5 * (std::abs(f3) + 1000.0 * epsF) + M4 * r / 6.0) * r) * r) {
        if (std::abs(I.fa) <= epsF || std::abs(I.fb) <= epsF) {
        emit(m, true, std::max(0.03, r), r);  // the end signs are rounding: decide on G_sigma
        } else if ((I.fa < 0.0) != (I.fb < 0.0)) {
          refine(I.a, I.fa, I.b, I.fb);
        }
        continue;
      }
      if (w < w_min) {  // a double root of F, or two roots closer than w_min
        const double fmin = std::min({std::abs(I.fa), std::abs(I.fb), std::abs(fm)});
        emit(fmin == std::abs(fm) ? m : (fmin == std::abs(I.fa) ? I.a : I.b));
        continue;
      }
      if (top + 2 > 256 || nodes > 4000) {  // budget spent (F squashed near l_y): decide on G_sigma
        emit(m, true, std::max(0.03, r), r);
        continue;
      }
      stack[top++] = {m, fm, I.b, I.fb};
      stack[top++] = {I.a, I.fa, m, fm};
    }
  }
  if (overflow) {  // not expected (more than 64 candidates or 4000 halvings); stay complete by sampling
    ik_position_plane_scan(pt, n, out, plane_tol);
    return;
  }
  // Each candidate: polish the branch residuals that vanish there with Newton steps on
  // the unsquared condition (plane_residuals), then steps 2-5 keep the branches whose
  // gripper plane is pi_t within plane_tol.
  out.count = 0;
  int roots = 0, rejected = 0;
  bool singular = false;
  auto solve_at = [&](double phi) {
    double p2[3];
    wrist_point(phi, p2);
    Arm5Result one;
    one.count = 0;
    solve_from_wrist(p2, pt, 0u, n, sin_tol, one, singular, rejected);
    if (one.count == 0) return;
    ++roots;
    for (int i = 0; i < one.count && out.count < Arm5Result::max_solutions; ++i) {
      bool dup = false;
      for (int j = 0; j < out.count && !dup; ++j) {
        double d = 0;
        for (int q = 0; q < 5; ++q) d = std::max(d, std::abs(wrap_angle(out.q[j][q] - one.q[i][q])));
        dup = d < 1e-9;
      }
      if (dup) continue;
      out.q[out.count] = one.q[i];
      out.branch[out.count++] = one.branch[i] | (static_cast<unsigned>(roots) << 4);
    }
  };
  // Leaf candidates lie where |F| is at its rounding floor.  F carries a factor ~rho^4
  // (g = rho (sigma u.k, k_y)), so near the base axis that floor hides roots, and so do
  // clusters of near-coincident roots (theta_4 ~ 0 / pi).  There each shoulder's factor
  // with rho^2 divided out, G_sigma = e_sigma / rho^2 (F / rho^4 = G_+ G_-, same signs),
  // is evaluated directly -- well scaled, and with half the roots of the product -- on a
  // window around the candidate; its sign changes and local minima of |G_sigma| join
  // the candidates.
  auto Gs = [&](double phi, int sh) {
    const double c = std::cos(phi), s = std::sin(phi);
    double p2[3], k[3];
    for (int i = 0; i < 3; ++i) {
      p2[i] = P0[i] + d3 * (c * ea[i] + s * eb[i]);
      k[i] = s * ea[i] - c * eb[i];
    }
    const double rho = norm2d(p2[0], p2[2]);
    const double al = rho > 0.0 ? (p2[0] * k[0] + p2[2] * k[2]) / rho : 0.0;
    const double sg = sh ? -1.0 : 1.0;
    const double ds = sg * rho - r0, dy = p2[1] - hh0, D2 = ds * ds + dy * dy;
    const double P = 0.5 * (D2 - d1 * d1 + d2 * d2), Q = d2 * d2 * D2 - P * P;
    const double g0 = sg * al, g1 = k[1];
    const double Dg = ds * g0 + dy * g1, Dpg = -dy * g0 + ds * g1;
    return P * P * Dg * Dg - Q * Dpg * Dpg;
  };
  // Multi-scale sampling of G_sigma on [a, b]: sign changes are bisected; a local minimum of |G|
  // without a sign change (roots closer than the samples, or a double root) is sampled
  // again 16 times finer, down to 4 levels, then its extremum is found by golden section.
  auto explore = [&](auto&& self, double lo0, double hi0, int depth, int sh) -> void {
    auto G = [&](double phi) { return Gs(phi, sh); };
    constexpr int W0 = 480, W1 = 16;
    const int W = depth ? W1 : W0;
    double xs[W0 + 1], gs[W0 + 1];
    for (int j = 0; j <= W; ++j) {
      xs[j] = lo0 + (hi0 - lo0) * j / W;
      gs[j] = G(xs[j]);
    }
    for (int j = 0; j < W; ++j) {
      if (gs[j] == 0.0) emit(xs[j]);
      if ((gs[j] < 0.0) != (gs[j + 1] < 0.0) && gs[j] != 0.0 && gs[j + 1] != 0.0) {
        if (depth < 4) {  // an odd number of roots: look finer before bisecting
          self(self, xs[j], xs[j + 1], depth + 1, sh);
          continue;
        }
        double a = xs[j], b = xs[j + 1], ga = gs[j];
        for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
          const double mid = 0.5 * (a + b), gm = G(mid);
          if ((gm < 0.0) == (ga < 0.0)) { a = mid; ga = gm; } else { b = mid; }
        }
        emit(0.5 * (a + b));
      } else if (j > 0 && std::abs(gs[j]) <= std::abs(gs[j - 1]) && std::abs(gs[j]) <= std::abs(gs[j + 1])) {
        if (depth < 4) {
          self(self, xs[j - 1], xs[j + 1], depth + 1, sh);
          continue;
        }
        if ((gs[j - 1] < 0.0) != (gs[j] < 0.0)) continue;
        const double sg = gs[j] < 0.0 ? -1.0 : 1.0;
        double lo = xs[j - 1], hi = xs[j + 1];
        constexpr double gr = 0.6180339887498949;
        double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), g1 = sg * G(x1), g2 = sg * G(x2);
        for (int it = 0; it < 60 && hi - lo > 1e-14; ++it) {
          if (g1 < g2) { hi = x2; x2 = x1; g2 = g1; x1 = hi - gr * (hi - lo); g1 = sg * G(x1); }
          else { lo = x1; x1 = x2; g1 = g2; x2 = lo + gr * (hi - lo); g2 = sg * G(x2); }
          if (g1 < 0.0 || g2 < 0.0) break;
        }
        const double xm = g1 < g2 ? x1 : x2, gm = std::min(g1, g2);
        if (gm < 0.0) {
          for (int side = 0; side < 2; ++side) {
            double a = side ? xm : xs[j - 1], b = side ? xs[j + 1] : xm;
            double ga = sg * G(a);
            for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
              const double mid = 0.5 * (a + b), gmid = sg * G(mid);
              if ((gmid < 0.0) == (ga < 0.0)) { a = mid; ga = gmid; } else { b = mid; }
            }
            emit(0.5 * (a + b));
          }
        } else {
          emit(xm);
        }
      }
    }
  };
  {
    const int n0 = ncand;
    double done_c[16], done_h[16];
    int ndone = 0;
    for (int i = 0; i < n0 && !overflow; ++i) {
      if (!cand_leaf[i]) continue;
      bool covered = false;  // leaves come in runs: one window serves a whole run
      for (int d = 0; d < ndone && !covered; ++d)
        covered = std::abs(wrap_angle(cand[i] - done_c[d])) < 0.5 * done_h[d];
      if (covered) continue;
      if (ndone < 16) {
        done_c[ndone] = cand[i];
        done_h[ndone++] = cand_half[i];
      }
      for (int sh = 0; sh < 2; ++sh) explore(explore, cand[i] - cand_half[i], cand[i] + cand_half[i], 0, sh);
    }
  }
  // Every candidate is then re-located on the factor G_sigma that vanishes there, whose
  // rounding is not scaled by rho^4: a sign-change bracket is grown around it and
  // refined by the Illinois method.
  for (int i = 0; i < ncand; ++i) {
    const double x0 = cand[i];
    const int sh = std::abs(Gs(x0, 0)) * std::abs(Gs(x0 + 1e-3, 1)) < std::abs(Gs(x0, 1)) * std::abs(Gs(x0 + 1e-3, 0)) ? 0 : 1;
    auto G = [&](double phi) { return Gs(phi, sh); };
    double a = x0, b = x0, ga = G(x0), gb = ga;
    if (ga == 0.0) continue;
    bool bracket = false;
    for (double dl = 1e-11; dl < 2e-2 && !bracket; dl *= 4.0) {
      a = x0 - dl;
      b = x0 + dl;
      ga = G(a);
      gb = G(b);
      const double g0 = G(x0);
      if ((ga < 0.0) != (g0 < 0.0)) { b = x0; gb = g0; bracket = true; }
      else if ((gb < 0.0) != (g0 < 0.0)) { a = x0; ga = g0; bracket = true; }
    }
    if (!bracket) continue;  // a double root of G (or none): keep the candidate as it is
    int side = 0;
    for (int it = 0; it < 80 && b - a > 1e-15; ++it) {
      double x = (a * gb - b * ga) / (gb - ga);
      if (!(x > a && x < b)) x = 0.5 * (a + b);
      const double gx = G(x);
      if (gx == 0.0) { a = b = x; break; }
      if ((gx < 0.0) == (ga < 0.0)) {
        a = x; ga = gx;
        if (side == -1) gb *= 0.5;
        side = -1;
      } else {
        b = x; gb = gx;
        if (side == 1) ga *= 0.5;
        side = 1;
      }
    }
    cand[i] = 0.5 * (a + b);
  }
  if (overflow) {
    ik_position_plane_scan(pt, n, out, plane_tol);
    return;
  }
  std::sort(cand, cand + ncand);
  ncand = static_cast<int>(std::unique(cand, cand + ncand, [](double x, double y) { return std::abs(x - y) < 1e-13; }) - cand);
  for (int i = 0; i < ncand; ++i) {
    const double phi0 = cand[i];
    double p2[3], g[4];
    wrist_point(phi0, p2);
    const unsigned valid = plane_residuals(p2, pt, n, g);
    bool solved_plain = false;
    for (int c = 0; c < 4; ++c) {
      if (!((valid >> c) & 1u) || !(std::abs(g[c]) < 1e-4)) continue;
      double phi = phi0, gc = g[c];
      for (int it = 0; it < 3 && std::abs(gc) > 1e-15; ++it) {
        constexpr double dl = 1e-7;
        double q2[3], gp[4], gm[4];
        wrist_point(phi + dl, q2);
        if (!((plane_residuals(q2, pt, n, gp) >> c) & 1u)) break;
        wrist_point(phi - dl, q2);
        if (!((plane_residuals(q2, pt, n, gm) >> c) & 1u)) break;
        const double d = (gp[c] - gm[c]) / (2.0 * dl);
        if (!(std::abs(d) > 0.0)) break;
        const double pn = phi - gc / d;
        double gn[4];
        wrist_point(pn, q2);
        if (!((plane_residuals(q2, pt, n, gn) >> c) & 1u) || !(std::abs(gn[c]) < std::abs(gc))) break;
        phi = pn;
        gc = gn[c];
      }
      if (phi == phi0) {
        if (!solved_plain) solve_at(phi0);
        solved_plain = true;
      } else {
        solve_at(phi);
      }
    }
    if (!solved_plain && valid != 0u) solve_at(phi0);  // tangent elbows: let steps 2-5 decide
  }
  finish_limits(out);
  const Verdict v = position_verdict(r0_, h_, d0_, d1_, d2_, d3_, pt);
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = v.reach == Reach::unreachable ? v.reason : ReachReason::orientation_not_reachable;
  } else {
    out.reach = v.reach == Reach::unreachable ? Reach::tangent : v.reach;
    out.reason = v.reach == Reach::unreachable ? ReachReason::touches_outer_sphere : v.reason;
  }
}

// ---------------------------------------------------------------- entities (generic algebra)
Arm5Entities Arm5::entities(const double pt[3], const double lt[3], unsigned bits) const {
  using namespace ik_entities;
  using basis::e0;
  using basis::e2;
  using basis::einf;
  require_finite(pt, 3, "target position");
  require_finite(lt, 3, "tool direction");
  const double n = std::sqrt(dot3(lt, lt));
  if (!(n > 1e-12)) throw std::invalid_argument("tool direction must be a non-zero vector");
  const double t[3] = {lt[0] / n, lt[1] / n, lt[2] / n};
  Arm5Entities E;
  const Multivector Pt = up(pt[0], pt[1], pt[2]);
  // Step 1 (74), (76)
  E.S_t = sphere(pt, d3_);
  E.l_t = line(pt, t);
  E.P_n2 = E.l_t ^ E.S_t;
  double a[3], b[3];
  if (point_pair_points(E.P_n2, a, b) != PairKind::real) throw std::domain_error("Arm5::entities: P_n2 is not a real point pair");
  // near: the point from which l_t points to p_t
  const bool a_near = (pt[0] - a[0]) * t[0] + (pt[1] - a[1]) * t[1] + (pt[2] - a[2]) * t[2] > 0;
  const bool want_near = !(bits & arm5_branch::wrist_far);
  for (int i = 0; i < 3; ++i) E.p2[i] = (a_near == want_near) ? a[i] : b[i];
  const double* p2 = E.p2.data();
  const Multivector P2 = up(p2[0], p2[1], p2[2]);
  // Step 2 (77)-(82)
  const Multivector ly_star = e2 * basis::E;  // (77)
  E.S_0 = e0 - (0.5 * d0_ * d0_) * einf;       // (78)
  E.pi_0 = e2 + h_ * einf;                     // (79)
  E.z_0 = E.S_0 ^ E.pi_0;                      // (80)
  const Multivector pi1_star = ly_star ^ P2;   // (81), OPNS
  if (pi1_star.max_abs() <= 1e-12 * (d0_ + d1_ + d2_)) throw std::domain_error("Arm5::entities: p2 on the base axis, pi_1 undefined");
  // (82) prints z_0 ^ pi_1 with the OPNS pi_1* of (81); the meet of IPNS entities
  // is the outer product, so pi_1 is first turned into its IPNS vector.
  E.pi_1 = pi1_star.undual();
  E.P_p0 = E.z_0 ^ E.pi_1;
  if (point_pair_points(E.P_p0, a, b) == PairKind::imaginary) throw std::domain_error("Arm5::entities: P_p0 imaginary");
  const bool a_front = a[0] * p2[0] + a[2] * p2[2] >= b[0] * p2[0] + b[2] * p2[2];
  const bool want_front = !(bits & arm5_branch::back);
  for (int i = 0; i < 3; ++i) E.p0[i] = (a_front == want_front) ? a[i] : b[i];
  const double* p0 = E.p0.data();
  // Step 3 (83)-(85); (83) prints p1 as the centre of S_1, which is p0.
  E.S_1 = sphere(p0, d1_);
  E.S_2 = sphere(p2, d2_);
  E.P_n1 = E.S_1 ^ E.S_2 ^ E.pi_1;
  const PairKind k1 = point_pair_points(E.P_n1, a, b, 1e-8);
  if (k1 == PairKind::imaginary) throw std::domain_error("Arm5::entities: P_n1 imaginary (this branch does not exist)");
  const double ra = norm2d(a[0], a[2]), rb = norm2d(b[0], b[2]);
  const bool a_up = a[1] > b[1] || (a[1] == b[1] && ra >= rb);
  const bool want_up = !(bits & arm5_branch::elbow_down);
  for (int i = 0; i < 3; ++i) E.p1[i] = (a_up == want_up) ? a[i] : b[i];
  const double* p1 = E.p1.data();
  // Step 4 (86)-(90)
  const Multivector P0 = up(p0[0], p0[1], p0[2]), P1 = up(p1[0], p1[1], p1[2]);
  E.pi_3s = P1 ^ P2 ^ Pt ^ einf;
  E.l_1s = P0 ^ P1 ^ einf;
  E.l_2s = P1 ^ P2 ^ einf;
  E.l_3s = P2 ^ Pt ^ einf;
  return E;
}

}  // namespace cgakin
