// Forward kinematics (eq 58-59) and the transformed axis lines (eq 71).
#include "cgakin/kinematics/forward.hpp"

#include "cgakin/kinematics/frames.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace cgakin {

void half_angle_sincos(const double* q, std::size_t n, double* s, double* c) noexcept {
  // pi/2 split as P1 (33 significant bits, so k * P1 is exact for |k| < 2^20)
  // plus P1t (fdlibm's pio2_1 / pio2_1t).
  constexpr double two_over_pi = 0.63661977236758134308, P1 = 1.57079632673412561417e+00,
                   P1t = 6.07710050650619224932e-11, round_magic = 6755399441055744.0;  // 1.5 * 2^52
  for (std::size_t j = 0; j < n; ++j) {
    const double x = 0.5 * q[j];
    const double k = (x * two_over_pi + round_magic) - round_magic;  // nearest integer
    const double r = (x - k * P1) - k * P1t;
    const double r2 = r * r;
    // Taylor series of sin and cos on |r| <= pi/4 (next terms < 1e-19).
    const double sr = r * (1.0 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 +
                      r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000 +
                      r2 * (1.0 / 355687428096000)))))))));
    const double cr = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
                      r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 +
                      r2 * (1.0 / 20922789888000 + r2 * (-1.0 / 6402373705728000)))))))));
    const std::int64_t quadrant = static_cast<std::int64_t>(k) & 3;
    const double sv = (quadrant & 1) ? cr : sr, cv = (quadrant & 1) ? sr : cr;
    s[j] = (quadrant & 2) ? -sv : sv;
    c[j] = ((quadrant + 1) & 2) ? -cv : cv;
  }
  for (std::size_t j = 0; j < n; ++j)
    if (!(std::fabs(q[j]) <= 2e5)) s[j] = std::sin(0.5 * q[j]), c[j] = std::cos(0.5 * q[j]);
}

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
  for (std::size_t j = 0; j < chain.dof(); ++j) out[j] = data.joint_motors[j] * chain.joints()[j].home_frame;
}

Multivector transform_entity(const ChainData& data, const Multivector& X) {
  return apply(data.tip.to_multivector(), X);
}

}  // namespace cgakin
