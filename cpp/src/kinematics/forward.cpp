// Forward kinematics (eq 58-59) and the transformed axis lines (eq 71).
#include "cgakin/kinematics/forward.hpp"

#include "cgakin/kinematics/frames.hpp"

#include <cstring>

namespace cgakin {

Motor tip_motor_unchecked(const Chain& chain, const double* q) noexcept {
  return walk_joints(chain, q, [](std::size_t, const Motor&, const Motor&) {});
}

Motor tip_motor(const Chain& chain, const double* q, std::size_t nq) {
  chain.check_q(q, nq);
  return tip_motor_unchecked(chain, q);
}

void forward_unchecked(const Chain& chain, ChainData& data, const double* q) noexcept {
  const LineBivector* L = chain.axes();
  // L'_1 = L_1; L'_j = A_{j-1} L_j ~A_{j-1} with A_{j-1} = M_1 ... M_{j-1} (eq 71).
  data.tip = walk_joints(chain, q, [&](std::size_t j, const Motor& before, const Motor& after) {
    data.lines[j] = j == 0 ? L[0] : kin::transform_line(before, L[j]);
    data.joint_motors[j] = after;
  });
}

void forward(const Chain& chain, ChainData& data, const double* q, std::size_t nq) {
  chain.check_q(q, nq);
  data.resize(chain);
  forward_unchecked(chain, data, q);
}

void tip_pose(const Chain& chain, const double* q, std::size_t nq, double T[16]) {
  kin::motor_to_matrix(tip_motor(chain, q, nq), T);
}

void joint_placements(const Chain& chain, const ChainData& data, Motor* out) noexcept {
  for (std::size_t j = 0; j < chain.n_axes(); ++j) out[j] = data.joint_motors[j] * chain.joints()[j].home_frame;
}

Multivector transform_entity(const ChainData& data, const Multivector& X) {
  return apply(data.tip.to_multivector(), X);
}

}  // namespace cgakin
