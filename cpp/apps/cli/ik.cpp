// cgakin ik --arm5 x y z [--direction dx dy dz] [--plane nx ny nz] [--arm params.yml]
//
// The paper's 5-DOF arm (section 6.1, eqs 74-101) on the command line: position only
// (ik_position), with a tool direction (ik_direction), with a gripper plane
// (ik_position_plane), or both (ik_direction_plane).  World frame y up, metres.
// Own check: reachable, and every branch reaches p_t by FK (58) within 1e-9 m (and the
// tool direction within 1e-9 rad).
#include <cstdio>

#include "cli.hpp"

namespace cli {

int cmd_ik(int argc, char** argv, int first) {
  const Args args = parse_args("ik", argc, argv, first,
                               {{"arm5", 3}, {"direction", 3}, {"plane", 3}, {"arm", 1}, {"json", 0}});
  if (!args.has("arm5")) throw BadInput("`cgakin ik` needs --arm5 X Y Z (the target, metres, y up)");
  if (!args.pos.empty()) throw BadInput("`cgakin ik`: unexpected argument '" + args.pos[0] + "'");
  const cgakin::Arm5 arm = load_arm(args);
  const std::vector<double> p = args.nums("arm5"), d = args.nums("direction"), n = args.nums("plane");
  const Eigen::Vector3d pt(p[0], p[1], p[2]);
  Eigen::Vector3d lt = Eigen::Vector3d::Zero(), nn = Eigen::Vector3d::Zero();
  if (!d.empty()) lt = Eigen::Vector3d(d[0], d[1], d[2]);
  if (!n.empty()) nn = Eigen::Vector3d(n[0], n[1], n[2]);
  if (!d.empty() && lt.norm() == 0) throw BadInput("--direction: a zero vector has no direction");
  if (!n.empty() && nn.norm() == 0) throw BadInput("--plane: a zero normal");
  cgakin::Arm5Result r;
  try {
    if (!d.empty() && !n.empty()) {
      arm.ik_direction_plane(pt, lt, nn, r);
    } else if (!d.empty()) {
      arm.ik_direction(pt, lt, r, /*both_points=*/false);
    } else if (!n.empty()) {
      arm.ik_position_plane(pt, nn, r);
    } else {
      arm.ik_position(pt, r);
    }
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("cgakin ik: ") + e.what());
  }
  const BranchCheck c = check_branches(arm, r, pt, d.empty() ? nullptr : &lt);
  const bool ok = r.reach != cgakin::Reach::unreachable && r.count > 0 && c.position <= 1e-9 && c.angle <= 1e-9;
  if (args.has("json")) {
    Json j;
    j.begin_object().key("command").value("ik").key("ok").value(ok).key("target").array(pt.data(), 3);
    json_arm(j, arm);
    json_branches(j, arm, r, pt);
    j.key("fk_error_max").value(c.position).key("tool_angle_max").value(c.angle).end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("target p_t = (%.4f, %.4f, %.4f) m\n", pt[0], pt[1], pt[2]);
    print_branches(arm, r, pt);
    std::printf("%s\n", ok ? "check passed" : "CHECK FAILED: unreachable, or a branch misses the target");
  }
  return ok ? kOk : kFailed;
}

}  // namespace cli
