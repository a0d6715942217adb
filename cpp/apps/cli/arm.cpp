// The 5-DOF arm of the `cgakin` subcommands touch and ik: parameters from a file,
// branches printed and checked by forward kinematics (eq 58).
#include <cmath>
#include <cstdio>

#include <opencv2/core/persistence.hpp>

#include "cgakin/algebra/constants.hpp"
#include "cli.hpp"

namespace cli {

cgakin::Arm5 load_arm(const Args& args) {
  if (!args.has("arm")) return cgakin::Arm5();
  const std::string path = args.str("arm");
  const cv::FileStorage fs = open_storage(path, "arm parameter file");
  double v[5];
  const char* names[5] = {"d0", "h", "d1", "d2", "d3"};
  for (int i = 0; i < 5; ++i) {
    const cv::FileNode n = fs[names[i]];
    if (n.empty() || !n.isReal()) throw BadInput(path + ": missing or non-numeric key '" + names[i] + "' (metres)");
    v[i] = n.real();
  }
  auto limits = [&](const char* key, std::array<double, 5> fallback) {
    std::vector<double> l;
    if (fs[key].empty()) return fallback;
    fs[key] >> l;
    if (l.size() != 5) throw BadInput(path + ": key '" + key + "' must hold 5 angles (rad)");
    std::copy(l.begin(), l.end(), fallback.begin());
    return fallback;
  };
  try {
    return cgakin::Arm5(v[0], v[1], v[2], v[3], v[4], limits("lower", cgakin::Arm5::default_lower()),
                        limits("upper", cgakin::Arm5::default_upper()));
  } catch (const std::invalid_argument& e) {
    throw BadInput(path + ": " + e.what());
  }
}

BranchCheck check_branches(const cgakin::Arm5& arm, const cgakin::Arm5Result& r, const Eigen::Vector3d& pt,
                           const Eigen::Vector3d* lt) {
  BranchCheck c;
  for (int k = 0; k < r.count; ++k) {
    double pose[16];
    arm.fk(r.q[k].data(), pose);  // M = M1 ... M5, M_i = exp(-theta_i/2 L_i) (57-58)
    c.position = std::max(c.position, (Eigen::Vector3d(pose[3], pose[7], pose[11]) - pt).norm());
    if (lt) {  // the gripper's z axis is the tool direction
      const Eigen::Vector3d z(pose[2], pose[6], pose[10]), l = lt->normalized();
      c.angle = std::max(c.angle, std::atan2(z.cross(l).norm(), z.dot(l)));
    }
  }
  return c;
}

static double fk_error(const cgakin::Arm5& arm, const std::array<double, 5>& q, const Eigen::Vector3d& pt) {
  double pose[16];
  arm.fk(q.data(), pose);
  return (Eigen::Vector3d(pose[3], pose[7], pose[11]) - pt).norm();
}

void print_branches(const cgakin::Arm5& arm, const cgakin::Arm5Result& r, const Eigen::Vector3d& pt) {
  std::printf("reachability: %s%s%s; %d branches (angles in degrees)\n", cgakin::reach_name(r.reach),
              *cgakin::reach_reason_text(r.reason) ? ": " : "", cgakin::reach_reason_text(r.reason), r.count);
  if (r.count == 0) return;
  std::printf("  %-17s %8s %8s %8s %8s %8s  %-7s %s\n", "branch", "theta1", "theta2", "theta3", "theta4", "theta5",
              "limits", "|FK - p_t| m");
  for (int k = 0; k < r.count; ++k) {
    std::printf("  %-17s", cgakin::arm5_label(r.branch[k]).c_str());
    for (const double q : r.q[k]) std::printf(" %8.2f", q * 180 / cgakin::pi);
    std::printf("  %-7s %.1e\n", r.within_limits[k] ? "inside" : "outside", fk_error(arm, r.q[k], pt));
  }
}

void json_branches(Json& j, const cgakin::Arm5& arm, const cgakin::Arm5Result& r, const Eigen::Vector3d& pt) {
  j.key("reach").value(cgakin::reach_name(r.reach)).key("reason").value(cgakin::reach_reason_text(r.reason));
  j.key("branches").begin_array();
  for (int k = 0; k < r.count; ++k)
    j.begin_object().key("label").value(cgakin::arm5_label(r.branch[k])).key("q").array(r.q[k].data(), 5)
        .key("within_limits").value(static_cast<bool>(r.within_limits[k]))
        .key("fk_error").value(fk_error(arm, r.q[k], pt)).end_object();
  j.end_array();
}

void json_arm(Json& j, const cgakin::Arm5& arm) {
  j.key("arm").begin_object().key("d0").value(arm.d0()).key("h").value(arm.h()).key("d1").value(arm.d1());
  j.key("d2").value(arm.d2()).key("d3").value(arm.d3()).key("lower").array(arm.lower().data(), 5);
  j.key("upper").array(arm.upper().data(), 5).end_object();
}

}  // namespace cli
