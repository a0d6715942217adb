// cgakin grasp (--corners X1 Y1 Z1 ... X4 Y4 Z4 | --circle CX CY CZ NX NY NZ R) [--q0 Q1..Q5]
//              [--rho 0.02] [--max-steps 60] [--arm params.yml]
//
// Grasping by circles (section 10): the grasping circle z_t of an object from its three
// base corners and its top corner (eqs 155-158, (157) corrected; cgakin/control/grasp.hpp)
// or given directly, then the control loop of eqs 162-172 (GraspController::run) on the
// paper's 5-DOF arm from q0: the error of every step and the final joints, each step's
// pose by FK.  World frame y up, metres, radians.  Own check: the loop converged.
#include <cstdio>

#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cli.hpp"

namespace cli {
namespace {

cgakin::Multivector target_circle(const Args& args, cgakin::CircleFrame& frame) {
  try {
    if (args.has("corners")) {
      const std::vector<double> v = args.nums("corners");
      const cgakin::GraspingCircle g = cgakin::grasping_circle(Eigen::Vector3d(v[0], v[1], v[2]),
          Eigen::Vector3d(v[3], v[4], v[5]), Eigen::Vector3d(v[6], v[7], v[8]), Eigen::Vector3d(v[9], v[10], v[11]));
      frame = g.target;
      return g.z_t;
    }
    if (!args.has("circle")) throw BadInput("`cgakin grasp` needs --corners (12 numbers) or --circle (7 numbers)");
    const std::vector<double> c = args.nums("circle");
    const cgakin::Multivector z = cgakin::oriented_circle(Eigen::Vector3d(c[0], c[1], c[2]),
                                                          Eigen::Vector3d(c[3], c[4], c[5]), c[6]);
    frame = cgakin::circle_frame(z);
    return z;
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("grasping circle: ") + e.what());
  }
}

}  // namespace

int cmd_grasp(int argc, char** argv, int first) {
  const Args args = parse_args("grasp", argc, argv, first,
                               {{"corners", 12}, {"circle", 7}, {"q0", 5}, {"rho", 1}, {"max-steps", 1},
                                {"arm", 1}, {"json", 0}});
  if (!args.pos.empty()) throw BadInput("`cgakin grasp`: unexpected argument '" + args.pos[0] + "'");
  const cgakin::Arm5 arm = load_arm(args);
  cgakin::CircleFrame target;
  const cgakin::Multivector z_t = target_circle(args, target);
  std::array<double, 5> q0{0.0, 0.2, 0.5, 0.0, 0.6};
  if (args.has("q0")) {
    const std::vector<double> q = args.nums("q0");
    std::copy(q.begin(), q.end(), q0.begin());
  }
  const double rho = args.num("rho", 0.02);
  if (!(rho > 0)) throw BadInput("--rho: expected a positive gripper radius in metres");
  const int max_steps = args.integer("max-steps", 60);
  const cgakin::GraspController controller(arm);
  const cgakin::GraspRun run = controller.run(z_t, q0, rho, max_steps);
  const bool ok = run.status == cgakin::GraspStatus::converged;
  if (args.has("json")) {
    Json j;
    j.begin_object().key("command").value("grasp").key("ok").value(ok);
    j.key("status").value(cgakin::grasp_status_name(run.status));
    j.key("target").begin_object().key("center").array(target.center.data(), 3);
    j.key("normal").array(target.normal.data(), 3).key("radius").value(target.radius).end_object();
    j.key("q0").array(q0.data(), 5).key("q").array(run.q.data(), 5).key("steps").begin_array();
    for (const auto& s : run.steps)
      j.begin_object().key("status").value(cgakin::grasp_status_name(s.status)).key("distance").value(s.error.distance)
          .key("angle").value(s.error.angle).key("q").array(s.q.data(), 5).end_object();
    j.end_array();
    json_arm(j, arm);
    j.end_object();
    std::printf("%s\n", j.str().c_str());
    return ok ? kOk : kFailed;
  }
  std::printf("grasping circle z_t: centre (%.4f, %.4f, %.4f) m, axis (%.3f, %.3f, %.3f), radius %.4f m\n",
              target.center[0], target.center[1], target.center[2], target.normal[0], target.normal[1],
              target.normal[2], target.radius);
  std::printf("%5s  %12s  %12s  %s\n", "step", "distance m", "angle rad", "status");
  for (size_t k = 0; k < run.steps.size(); ++k)
    std::printf("%5zu  %12.3e  %12.3e  %s\n", k + 1, run.steps[k].error.distance, run.steps[k].error.angle,
                cgakin::grasp_status_name(run.steps[k].status));
  std::printf("final q (rad): %.6f %.6f %.6f %.6f %.6f\n", run.q[0], run.q[1], run.q[2], run.q[3], run.q[4]);
  std::printf("%s\n", ok ? "check passed: converged" : "CHECK FAILED: the loop did not converge");
  return ok ? kOk : kFailed;
}

}  // namespace cli
