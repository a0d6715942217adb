// The line Jacobian of eq (72)-(73) and the LOCAL_WORLD_ALIGNED frame Jacobian.
#include "cgakin/kinematics/jacobian.hpp"

#include <cmath>
#include <stdexcept>

#include "cgakin/kinematics/forward.hpp"

namespace cgakin {

void frame_jacobian(const Chain& chain, const ChainData& data, double* J) noexcept {
  const std::size_t n = chain.dof();
  const Eigen::Vector3d p = motor_translation(data.tip);
  if (chain.has_mimic()) {
    // dq_axis/dq_master = multiplier: a master's column sums its axes' columns.
    for (std::size_t i = 0; i < 6 * n; ++i) J[i] = 0.0;
    for (std::size_t j = 0; j < chain.n_axes(); ++j) {
      const LineBivector& L = data.lines[j];
      const Eigen::Vector3d v = point_velocity(L, p);
      const std::size_t k = chain.source(j);
      const double f = chain.multiplier(j);
      J[k] += f * v[0], J[n + k] += f * v[1], J[2 * n + k] += f * v[2];
      J[3 * n + k] += f * L.c[2], J[4 * n + k] -= f * L.c[1], J[5 * n + k] += f * L.c[0];
    }
    return;
  }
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
  if (chain.has_mimic()) {
    for (std::size_t i = 0; i < 3 * n; ++i) J[i] = 0.0;
    for (std::size_t j = 0; j < chain.n_axes(); ++j) {
      const Eigen::Vector3d v = chain.multiplier(j) * point_velocity(data.lines[j], x);
      const std::size_t k = chain.source(j);
      J[k] += v[0], J[n + k] += v[1], J[2 * n + k] += v[2];
    }
    return;
  }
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
