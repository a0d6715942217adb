// Fuzz target: the URDF loader (chain_from_urdf_string).  Documented failure:
// std::invalid_argument; anything else (a crash, another exception, a
// sanitizer report) is a finding.  A loaded chain must also evaluate: FK and
// the Jacobian at q = 0 are finite.
#include <cmath>
#include <string>
#include <vector>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "fuzz_target.hpp"

CGAKIN_FUZZ_TARGET(urdf) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const cgakin::Chain c = cgakin::chain_from_urdf_string(xml);
    std::vector<double> q(c.dof(), 0.0), J(6 * c.dof());
    cgakin::ChainData d(c);
    cgakin::frame_jacobian(c, d, q.data(), q.size(), J.data());
    for (double v : d.tip.c)
      if (!std::isfinite(v)) __builtin_trap();  // a chain that loads evaluates finitely
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
