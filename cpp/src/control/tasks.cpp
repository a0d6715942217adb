// Manipulation tasks of section 8; see tasks.hpp.
#include "cgakin/control/tasks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "arm5_calls.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/versors.hpp"

namespace cgakin {

const char* task_status_name(TaskStatus s) noexcept {
  switch (s) {
    case TaskStatus::ok: return "ok";
    case TaskStatus::partly_unreachable: return "partly_unreachable";
    case TaskStatus::unreachable: return "unreachable";
    case TaskStatus::parallel_planes: return "parallel_planes";
    case TaskStatus::coincident_planes: return "coincident_planes";
    case TaskStatus::vertical_line: return "vertical_line";
    case TaskStatus::collinear_points: return "collinear_points";
    case TaskStatus::coplanar_points: return "coplanar_points";
  }
  return "unknown";
}

namespace {

using detail::Q5;

void require_finite(const Eigen::Vector3d& v, const char* fn, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
}
void require_finite(const Q5& q, const char* fn) {
  for (double v : q)
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(fn) + ": q_current contains NaN or infinity");
}

// IPNS plane of pi* scaled to a unit normal.
Multivector unit_plane(const Multivector& pi_opns) {
  Multivector pi = to_ipns(pi_opns);
  return pi * (1.0 / Eigen::Vector3d(pi[1], pi[2], pi[4]).norm());
}

// The joints of each waypoint (tasks.hpp): among the branches within the limits, the
// sequence with the least total squared joint motion, from q_current through every
// reachable waypoint (dynamic programming over <= Arm5Result::max_solutions branches per
// waypoint; unreachable waypoints are skipped, the chain goes on from the last reachable
// one).  Greedy nearest-branch choices can walk into a joint limit and force an unwinding
// later; the whole-path choice avoids that where a smoother sequence exists.
TaskStatus follow_tool_lines(const Arm5& arm, TaskPath& path, const Q5& q_current) {
  const int n = path.size();
  path.q.assign(n, detail::nan_q());
  path.branch.assign(n, 0u);
  path.reach.assign(n, Reach::unreachable);
  path.reachable.assign(n, 0);
  path.joint_step.assign(n, 0.0);
  path.unreachable_stretches.clear();
  struct Node { Q5 q; unsigned branch; double cost; int from; };
  std::vector<std::vector<Node>> layers(n);
  const std::vector<Node> start{{q_current, 0u, 0.0, -1}};
  const std::vector<Node>* prev = &start;
  Arm5Result r;
  for (int k = 0; k < n; ++k) {
    detail::arm5_ik_tool_line(arm, path.p_t[k], path.p_t[k] - path.p_2[k], r);
    path.reach[k] = r.reach;
    for (int b = 0; b < r.count; ++b) {
      if (!r.within_limits[b]) continue;
      Node nd{{}, r.branch[b], std::numeric_limits<double>::infinity(), -1};
      for (int i = 0; i < 5; ++i) nd.q[i] = r.q[b][i];
      for (int j = 0; j < static_cast<int>(prev->size()); ++j) {
        const double c = (*prev)[j].cost + detail::joint_distance2((*prev)[j].q, nd.q);
        if (c < nd.cost) nd.cost = c, nd.from = j;
      }
      layers[k].push_back(nd);
    }
    if (!layers[k].empty()) {
      path.reachable[k] = 1;
      prev = &layers[k];
    } else if (k > 0 && !path.reachable[k - 1]) {
      path.unreachable_stretches.back().second = k;
    } else {
      path.unreachable_stretches.emplace_back(k, k);
    }
  }
  // Backtrack from the cheapest end node through the reachable layers.
  int reached = 0, j = -1;
  for (int k = n - 1; k >= 0; --k) {
    if (!path.reachable[k]) continue;
    const std::vector<Node>& L = layers[k];
    if (j < 0)
      for (int b = 0; b < static_cast<int>(L.size()); ++b)
        if (j < 0 || L[b].cost < L[j].cost) j = b;
    path.q[k] = L[j].q;
    path.branch[k] = L[j].branch;
    j = L[j].from;
    ++reached;
  }
  Q5 ref = q_current;
  for (int k = 0; k < n; ++k) {
    if (!path.reachable[k]) continue;
    for (int i = 0; i < 5; ++i) path.joint_step[k] = std::max(path.joint_step[k], std::abs(path.q[k][i] - ref[i]));
    ref = path.q[k];
  }
  if (reached == n) return TaskStatus::ok;
  return reached == 0 ? TaskStatus::unreachable : TaskStatus::partly_unreachable;
}

}  // namespace

TouchTask touch_point(const Arm5& arm, const Eigen::Vector3d& p_t, const Q5& q_current, int steps) {
  require_finite(p_t, "touch_point", "p_t");
  require_finite(q_current, "touch_point");
  if (steps < 1) throw std::invalid_argument("touch_point: steps must be >= 1, got " + std::to_string(steps));
  TouchTask t;
  t.reach = detail::arm5_reachability(arm, p_t, &t.reason);  // S_t against S_e (section 8.1)
  detail::arm5_ik_position(arm, p_t, t.branches);
  t.chosen = detail::nearest_branch(t.branches, q_current);
  t.S_t = sphere(p_t, arm.d3());
  t.q_goal = detail::nan_q();
  Q5 shoulder_q = q_current;
  if (t.chosen >= 0) {
    for (int i = 0; i < 5; ++i) t.q_goal[i] = t.branches.q[t.chosen][i];
    shoulder_q = t.q_goal;
  }
  t.S_e = sphere(detail::arm5_joint_points(arm, shoulder_q)[0], arm.d1() + arm.d2());
  if (t.chosen < 0) return t;
  TaskPath& P = t.path;
  for (int k = 0; k <= steps; ++k) {
    Q5 q;
    const double s = static_cast<double>(k) / steps;
    for (int i = 0; i < 5; ++i) q[i] = (1.0 - s) * q_current[i] + s * t.q_goal[i];
    const auto jp = detail::arm5_joint_points(arm, q);
    P.p_t.push_back(jp[3]);
    P.p_2.push_back(jp[2]);
    P.q.push_back(q);
    P.branch.push_back(t.branches.branch[t.chosen]);
    P.reach.push_back(t.reach);
    P.reachable.push_back(1);  // a straight joint path between configurations within the box limits
    double step = 0;
    for (int i = 0; i < 5; ++i) step = std::max(step, std::abs(t.q_goal[i] - q_current[i]) / steps);
    P.joint_step.push_back(k == 0 ? 0.0 : step);
  }
  return t;
}

WeldTask weld_path(const Arm5& arm, const std::array<Eigen::Vector3d, 3>& A, const std::array<Eigen::Vector3d, 3>& B,
                   const WeldOptions& o, const Q5& q_current) {
  for (const auto& x : A) require_finite(x, "weld_path", "a point of plane a");
  for (const auto& x : B) require_finite(x, "weld_path", "a point of plane b");
  require_finite(o.from, "weld_path", "from");
  require_finite(o.to, "weld_path", "to");
  require_finite(q_current, "weld_path");
  if (!(o.gamma >= 0) || !std::isfinite(o.gamma))
    throw std::invalid_argument("weld_path: gamma must be finite and >= 0, got " + std::to_string(o.gamma));
  if (o.steps < 1) throw std::invalid_argument("weld_path: steps must be >= 1, got " + std::to_string(o.steps));
  WeldTask w;
  try {
    w.pi_a_opns = plane_through(A[0], A[1], A[2]);  // pi* = x1 ^ x2 ^ x3 ^ einf
    w.pi_b_opns = plane_through(B[0], B[1], B[2]);
  } catch (const std::invalid_argument&) {
    w.status = TaskStatus::collinear_points;
    return w;
  }
  w.pi_a = unit_plane(w.pi_a_opns);
  w.pi_b = unit_plane(w.pi_b_opns);
  const Meet m = meet(w.pi_a, w.pi_b);  // l = pi' meet pi (the plain forms: their outer product)
  if (m.verdict == Verdict::parallel) { w.status = TaskStatus::parallel_planes; return w; }
  if (m.verdict == Verdict::coincident) { w.status = TaskStatus::coincident_planes; return w; }
  const Decomposition dl = decompose(m.blade);
  Eigen::Vector3d u = dl.direction;
  if (u.dot(o.to - o.from) < 0) u = -u;
  w.point = dl.location;
  w.direction = u;
  w.l = line(w.point, u);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  w.T1 = translator(o.gamma * up);   // (8.2) printed 1 + gamma e2 einf moves by -2 gamma e2
  w.T2 = translator(arm.d3() * up);  // (8.2) printed 1 + d3 e2 einf likewise
  w.l1 = apply(w.T1.to_multivector(), w.l);
  w.l2 = apply(w.T2.to_multivector(), w.l1);
  if (u.cross(up).norm() <= 1e-9) { w.status = TaskStatus::vertical_line; return w; }
  const double s0 = (o.from - w.point).dot(u), length = (o.to - o.from).dot(u);
  const double dL = length / o.steps;
  w.T_L = translator(dL * u);  // printed T_L = 1 - Delta_L l einf is no translator
  Eigen::Vector3d pt = apply_point(w.T1, w.point + s0 * u);  // on l'
  Eigen::Vector3d p2 = apply_point(w.T2, pt);                // on l''
  for (int k = 0; k <= o.steps; ++k) {
    w.path.p_t.push_back(pt);
    w.path.p_2.push_back(p2);
    pt = apply_point(w.T_L, pt);  // p_t = T_L p_t ~T_L, iterated
    p2 = apply_point(w.T_L, p2);
  }
  w.status = follow_tool_lines(arm, w.path, q_current);
  return w;
}

SphereTask sphere_path(const Arm5& arm, const std::array<Eigen::Vector3d, 4>& X, double gamma,
                       const std::vector<std::array<double, 2>>& angles, const Q5& q_current) {
  for (const auto& x : X) require_finite(x, "sphere_path", "a sphere point");
  require_finite(q_current, "sphere_path");
  if (!(gamma >= 0) || !std::isfinite(gamma))
    throw std::invalid_argument("sphere_path: gamma must be finite and >= 0, got " + std::to_string(gamma));
  for (const auto& a : angles)
    if (!std::isfinite(a[0]) || !std::isfinite(a[1])) throw std::invalid_argument("sphere_path: an angle is not finite");
  SphereTask t;
  try {
    t.S_opns = sphere_through(X[0], X[1], X[2], X[3]);  // (21)
  } catch (const std::invalid_argument&) {
    t.status = TaskStatus::coplanar_points;
    return t;
  }
  const Decomposition ds = decompose(t.S_opns, Form::opns);
  if (ds.kind != Kind::sphere) { t.status = TaskStatus::coplanar_points; return t; }
  t.center = ds.center;
  t.radius = ds.radius;
  t.S = sphere(t.center, t.radius);
  const double rho = t.radius, d3 = arm.d3();
  // (119)-(122) about the centre: printed, about the origin, the centre moves to factor * c.
  t.D_gamma = dilator(t.center, (rho + gamma) / rho);
  t.D_d = dilator(t.center, (rho + gamma + d3) / rho);
  auto unit_sphere = [](const Multivector& s) { return s * (-1.0 / (s | basis::einf).scalar()); };
  t.S_1 = unit_sphere(apply(t.D_gamma, t.S));
  t.S_2 = unit_sphere(apply(t.D_d, t.S));
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY(), p_s1 = t.center + (rho + gamma) * up,
                        p_s2 = t.center + (rho + gamma + d3) * up;
  for (const auto& a : angles) {
    // (123)-(124): M(azimuth) M(polar) p_s ~M(polar) ~M(azimuth), axes through the centre.
    const Motor M = motor(t.center, up, a[0]) * motor(t.center, Eigen::Vector3d::UnitZ(), a[1]);
    t.path.p_t.push_back(apply_point(M, p_s1));
    t.path.p_2.push_back(apply_point(M, p_s2));
  }
  t.status = follow_tool_lines(arm, t.path, q_current);
  return t;
}

}  // namespace cgakin
