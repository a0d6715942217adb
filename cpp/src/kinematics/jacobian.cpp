// The line Jacobian of eq (72)-(73) and the LOCAL_WORLD_ALIGNED frame Jacobian.
#include "cgakin/kinematics/jacobian.hpp"

#include <cmath>
#include <stdexcept>

#include "cgakin/kinematics/forward.hpp"

namespace cgakin {

void frame_jacobian(const Chain& chain, const ChainData& data, double* J) noexcept {
  const std::size_t n = chain.dof();
  const Eigen::Vector3d p = motor_translation(data.tip);
  for (std::size_t j = 0; j < n; ++j) {
    const LineBivector& L = data.lines[j];
    const Eigen::Vector3d v = point_velocity(L, p);
    J[j] = v[0], J[n + j] = v[1], J[2 * n + j] = v[2];
    J[3 * n + j] = L.c[2], J[4 * n + j] = -L.c[1], J[5 * n + j] = L.c[0];
  }
}

void frame_jacobian(const Chain& chain, ChainData& data, const double* q, std::size_t nq, double* J) {
  forward(chain, data, q, nq);
  frame_jacobian(chain, static_cast<const ChainData&>(data), J);
}

void point_jacobian(const Chain& chain, const ChainData& data, const Eigen::Vector3d& x_tip, double* J) noexcept {
  const std::size_t n = chain.dof();
  const Eigen::Vector3d x = apply_point(data.tip, x_tip);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d v = point_velocity(data.lines[j], x);
    J[j] = v[0], J[n + j] = v[1], J[2 * n + j] = v[2];
  }
}

void point_jacobian(const Chain& chain, ChainData& data, const double* q, std::size_t nq,
                    const Eigen::Vector3d& x_tip, double* J) {
  if (!x_tip.allFinite()) throw std::invalid_argument("x_tip contains NaN or infinity");
  forward(chain, data, q, nq);
  point_jacobian(chain, static_cast<const ChainData&>(data), x_tip, J);
}

}  // namespace cgakin
