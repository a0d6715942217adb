// cgakin fk --urdf FILE [--tip LINK] [--base LINK] q1 q2 ...
//
// Forward kinematics of the URDF chain from base to tip: the tip motor M = M1 ... Mn
// (eq 58) as a 4x4 pose.  Own check: the motor is a unit motor (|M ~M - 1| <= 1e-12).
#include <cmath>
#include <cstdio>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cli.hpp"

namespace cli {

int cmd_fk(int argc, char** argv, int first) {
  const Args args = parse_args("fk", argc, argv, first, {{"urdf", 1}, {"tip", 1}, {"base", 1}, {"json", 0}});
  if (!args.has("urdf")) throw BadInput("`cgakin fk` needs --urdf FILE");
  require_file(args.str("urdf"), "URDF file");
  cgakin::Chain chain = [&] {
    try {
      return cgakin::chain_from_urdf_file(args.str("urdf"), args.str("tip"), args.str("base"));
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
  }();
  std::vector<double> q;
  for (const auto& s : args.pos) q.push_back(to_number(s, "joint value"));
  if (q.size() != chain.dof())
    throw BadInput(args.str("urdf") + ": the chain " + chain.base_name() + " -> " + chain.tip_name() + " has " +
                   std::to_string(chain.dof()) + " joints, got " + std::to_string(q.size()) + " values");
  cgakin::ChainData data(chain);
  cgakin::forward(chain, data, q.data(), q.size());
  double T[16];
  cgakin::kin::motor_to_matrix(data.tip, T);
  const cgakin::Motor& M = data.tip;
  double norm2 = 0;  // |M|^2 = M ~M for a motor's scalar part
  for (int i = 0; i < 4; ++i) norm2 += M.c[i] * M.c[i];
  const bool ok = std::abs(norm2 - 1) <= 1e-12;
  if (args.has("json")) {
    Json j;
    j.begin_object().key("command").value("fk").key("ok").value(ok).key("base").value(chain.base_name());
    j.key("tip").value(chain.tip_name()).key("q").array(q.data(), static_cast<int>(q.size()));
    j.key("pose").array(T, 16).key("position").begin_array().value(T[3]).value(T[7]).value(T[11]).end_array();
    j.key("joints").begin_array();
    for (const auto& jt : chain.joints()) j.value(jt.name);
    j.end_array().end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("chain %s -> %s, %zu joints\n", chain.base_name().c_str(), chain.tip_name().c_str(), chain.dof());
    std::printf("tip pose (row-major 4x4, metres):\n");
    for (int r = 0; r < 4; ++r) std::printf("  %10.6f %10.6f %10.6f %10.6f\n", T[4 * r], T[4 * r + 1], T[4 * r + 2], T[4 * r + 3]);
    std::printf("%s\n", ok ? "check passed" : "CHECK FAILED: the tip motor is not unit");
  }
  return ok ? kOk : kFailed;
}

}  // namespace cli
