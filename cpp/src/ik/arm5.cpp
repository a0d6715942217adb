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
      return "p2 lies on the base axis l_y, so pi_1 = l_y ^ p2 (81) is undefined; theta_1 is taken so that pi_1 contains l_t (theta_1 = 0 if l_t is vertical)";
    case ReachReason::behind_or_inside_sphere:
      return "the target lies within d2 of the tilt centre p1: no line through p_t is tangent to S_1, the cameras cannot fixate it";
    case ReachReason::fixates_target:
      return "S_1 ^ S_2 is the circle of camera centres that see p_t at right angles to l_2; pi_1 cuts it in the two points P_p2 (116)";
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
  const bool on_axis = rho <= 1e-12 * scale;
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
  if (v.reach != Reach::unreachable && v.on_axis) v = {Reach::singular_base_axis, ReachReason::target_on_base_axis, true};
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
  double rho = norm2d(p2[0], p2[2]), ux, uz;
  if (rho > 1e-12 * scale) {
    ux = p2[0] / rho;
    uz = p2[2] / rho;
  } else {  // p2 on l_y: pi_1 undefined; take the plane that contains l_t
    singular = true;
    rho = 0.0;
    const double th = norm2d(t[0], t[2]);
    if (th > 1e-12) {
      ux = t[0] / th;
      uz = t[2] / th;
    } else {
      ux = 1.0;
      uz = 0.0;
    }
  }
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
  const double p2[3] = {pt[0] - d3_ * z[0], pt[1] - d3_ * z[1], pt[2] - d3_ * z[2]};
  solve_from_wrist(p2, pt, 0u, match_plane ? x : nullptr, std::sin(plane_tol), out, singular, rejected);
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

void Arm5::ik_position_plane(const double pt[3], const double normal[3], Arm5Result& out, double plane_tol) const {
  require_finite(pt, 3, "target position");
  require_finite(normal, 3, "plane normal");
  const double nn = std::sqrt(dot3(normal, normal));
  if (!(nn > 1e-12)) throw std::invalid_argument("plane normal must be a non-zero vector, got norm " + std::to_string(nn));
  const double n[3] = {normal[0] / nn, normal[1] / nn, normal[2] / nn};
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
