// sin and cos of half angles; see half_angle.hpp.
#include "cgakin/algebra/half_angle.hpp"

#include <cmath>
#include <cstdint>

namespace cgakin {

void half_angle_sincos(const double* q, std::size_t n, double* s, double* c) noexcept {
  for (std::size_t j = 0; j < n; ++j) {
    const detail::HalfAngleReduced<double> h = detail::half_angle_reduce(q[j]);
    const std::int64_t quadrant = static_cast<std::int64_t>(h.k) & 3;
    const double sv = (quadrant & 1) ? h.cos_r : h.sin_r, cv = (quadrant & 1) ? h.sin_r : h.cos_r;
    s[j] = (quadrant & 2) ? -sv : sv;
    c[j] = ((quadrant + 1) & 2) ? -cv : cv;
  }
  for (std::size_t j = 0; j < n; ++j)
    if (!(std::fabs(q[j]) <= half_angle_exact_limit)) s[j] = std::sin(0.5 * q[j]), c[j] = std::cos(0.5 * q[j]);
}

}  // namespace cgakin
