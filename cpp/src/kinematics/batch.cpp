// SIMD-across-configurations batch kernels (see kinematics/batch.hpp).
#include "cgakin/kinematics/batch.hpp"

#include <cmath>
#include <cstdint>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"

// The vector helpers below are internal and always inlined: the ABI note GCC
// gives for wide vector arguments without AVX does not apply.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#if defined(__AVX512F__)
#define CGAKIN_BATCH_LANES 8
#else
#define CGAKIN_BATCH_LANES 4
#endif

namespace cgakin {

namespace {

constexpr std::size_t W = CGAKIN_BATCH_LANES;
typedef double vd __attribute__((vector_size(8 * CGAKIN_BATCH_LANES)));
typedef std::int64_t vi __attribute__((vector_size(8 * CGAKIN_BATCH_LANES)));

// Chains up to this many joints keep their moved axis lines in a stack buffer
// (6 vectors per joint); longer ones take the scalar path.
constexpr std::size_t kMaxSimdDof = 32;

#define CGAKIN_INLINE inline __attribute__((always_inline))

CGAKIN_INLINE vd splat(double x) noexcept { return vd{} + x; }

/// Lane-parallel half_angle_sincos (algebra/half_angle.hpp, the same
/// reduction and polynomial): s = sin(q/2), c = cos(q/2).
CGAKIN_INLINE void sincos_half(vd q, vd& s, vd& c) noexcept {
  const detail::HalfAngleReduced<vd> h = detail::half_angle_reduce(q);
  const vd k = h.k, sr = h.sin_r, cr = h.cos_r;
  const vi quadrant = __builtin_convertvector(k, vi) & 3;
  const vi odd = (quadrant & 1) != 0;
  const vd sv = odd ? cr : sr, cv = odd ? sr : cr;
  s = (quadrant & 2) != 0 ? -sv : sv;
  c = ((quadrant + 1) & 2) != 0 ? -cv : cv;
  // Beyond the exact range of the reduction: the library functions (rare).
  const vi big = ~((q <= half_angle_exact_limit) & (q >= -half_angle_exact_limit));
  bool any = false;
  for (std::size_t w = 0; w < W; ++w) any |= big[w] != 0;
  if (any)
    for (std::size_t w = 0; w < W; ++w)
      if (big[w]) s[w] = std::sin(0.5 * q[w]), c[w] = std::cos(0.5 * q[w]);
}

/// A <- A exp(-q/2 L) for joint j, lanes in parallel (eq 57-58).  The joint
/// motor is cv + sv L (revolute: cv = cos(q/2), sv = -sin(q/2); prismatic:
/// cv = 1, sv = -q/2 and L = d^einf), so A M = cv A + sv (A L) with the
/// constant bivector L: the motor product with b0 = b7 = 0.
CGAKIN_INLINE void mul_joint(vd A[8], const LineBivector& L, bool prismatic, vd q, bool first) noexcept {
  if (prismatic) {
    const vd h = -0.5 * q;
    const double b4 = L.c[3], b5 = L.c[4], b6 = L.c[5];
    if (first) {
      A[0] = splat(1.0), A[1] = A[2] = A[3] = A[7] = vd{};
      A[4] = h * b4, A[5] = h * b5, A[6] = h * b6;
      return;
    }
    const vd r4 = A[0] * b4 + A[1] * b5 + A[2] * b6;
    const vd r5 = A[0] * b5 - A[1] * b4 + A[3] * b6;
    const vd r6 = A[0] * b6 - A[2] * b4 - A[3] * b5;
    const vd r7 = A[1] * b6 - A[2] * b5 + A[3] * b4;
    A[4] += h * r4, A[5] += h * r5, A[6] += h * r6, A[7] += h * r7;
    return;
  }
  vd s, c;
  sincos_half(q, s, c);
  const vd sv = -s;
  const double b1 = L.c[0], b2 = L.c[1], b3 = L.c[2], b4 = L.c[3], b5 = L.c[4], b6 = L.c[5];
  if (first) {
    A[0] = c, A[1] = sv * b1, A[2] = sv * b2, A[3] = sv * b3, A[4] = sv * b4, A[5] = sv * b5, A[6] = sv * b6;
    A[7] = vd{};
    return;
  }
  const vd a0 = A[0], a1 = A[1], a2 = A[2], a3 = A[3], a4 = A[4], a5 = A[5], a6 = A[6], a7 = A[7];
  const vd r0 = -(a1 * b1 + a2 * b2 + a3 * b3);
  const vd r1 = a0 * b1 - a2 * b3 + a3 * b2;
  const vd r2 = a0 * b2 + a1 * b3 - a3 * b1;
  const vd r3 = a0 * b3 - a1 * b2 + a2 * b1;
  const vd r4 = a0 * b4 + a1 * b5 + a2 * b6 - a5 * b1 - a6 * b2 - a7 * b3;
  const vd r5 = a0 * b5 - a1 * b4 + a3 * b6 + a4 * b1 - a6 * b3 + a7 * b2;
  const vd r6 = a0 * b6 - a2 * b4 - a3 * b5 + a4 * b2 + a5 * b3 - a7 * b1;
  const vd r7 = a1 * b6 - a2 * b5 + a3 * b4 + a4 * b3 - a5 * b2 + a6 * b1;
  A[0] = c * a0 + sv * r0, A[1] = c * a1 + sv * r1, A[2] = c * a2 + sv * r2, A[3] = c * a3 + sv * r3;
  A[4] = c * a4 + sv * r4, A[5] = c * a5 + sv * r5, A[6] = c * a6 + sv * r6, A[7] = c * a7 + sv * r7;
}

/// r = a b with b a constant motor (generated::motor_mul).
CGAKIN_INLINE void mul_const(const vd a[8], const double* b, vd r[8]) noexcept {
  r[0] = a[0]*b[0] - a[1]*b[1] - a[2]*b[2] - a[3]*b[3];
  r[1] = a[0]*b[1] + a[1]*b[0] - a[2]*b[3] + a[3]*b[2];
  r[2] = a[0]*b[2] + a[1]*b[3] + a[2]*b[0] - a[3]*b[1];
  r[3] = a[0]*b[3] - a[1]*b[2] + a[2]*b[1] + a[3]*b[0];
  r[4] = a[0]*b[4] + a[1]*b[5] + a[2]*b[6] - a[3]*b[7] + a[4]*b[0] - a[5]*b[1] - a[6]*b[2] - a[7]*b[3];
  r[5] = a[0]*b[5] - a[1]*b[4] + a[2]*b[7] + a[3]*b[6] + a[4]*b[1] + a[5]*b[0] - a[6]*b[3] + a[7]*b[2];
  r[6] = a[0]*b[6] - a[1]*b[7] - a[2]*b[4] - a[3]*b[5] + a[4]*b[2] + a[5]*b[3] + a[6]*b[0] - a[7]*b[1];
  r[7] = a[0]*b[7] + a[1]*b[6] - a[2]*b[5] + a[3]*b[4] + a[4]*b[3] - a[5]*b[2] + a[6]*b[1] + a[7]*b[0];
}

/// Translation of a unit motor (motor_translation: the image of the origin).
CGAKIN_INLINE void translation(const vd m[8], vd t[3]) noexcept {
  t[0] = -2.0 * (m[0] * m[4] + m[1] * m[5] + m[2] * m[6] + m[3] * m[7]);
  t[1] = 2.0 * (m[1] * m[4] + m[2] * m[7] - m[3] * m[6] - m[0] * m[5]);
  t[2] = 2.0 * (m[2] * m[4] - m[1] * m[7] + m[3] * m[5] - m[0] * m[6]);
}

/// Rotation matrix of the rotor part (kin::motor_rotation).
CGAKIN_INLINE void rotation(const vd M[8], vd R[9]) noexcept {
  const vd w = M[0], x = -M[3], y = M[2], z = -M[1];
  const vd xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z, wx = w * x, wy = w * y,
           wz = w * z;
  R[0] = 1.0 - 2.0 * (yy + zz), R[1] = 2.0 * (xy - wz), R[2] = 2.0 * (xz + wy);
  R[3] = 2.0 * (xy + wz), R[4] = 1.0 - 2.0 * (xx + zz), R[5] = 2.0 * (yz - wx);
  R[6] = 2.0 * (xz - wy), R[7] = 2.0 * (yz + wx), R[8] = 1.0 - 2.0 * (xx + yy);
}

/// Lane w of joint j of the W rows starting at row i.
CGAKIN_INLINE vd load_q(const double* Q, std::size_t n, std::size_t i, std::size_t j) noexcept {
  vd q;
  const double* p = Q + i * n + j;
  for (std::size_t w = 0; w < W; ++w) q[w] = p[w * n];
  return q;
}

/// Scalar frame Jacobian of one configuration without a ChainData: the moved
/// lines go to J first (n' in rows 3-5, m' in rows 0-2), then rows 0-2
/// become n' x p + m'.  The same operations as forward_unchecked +
/// frame_jacobian.
void scalar_jacobian_axes(const Chain& chain, const double* qa, double* J) noexcept {
  const std::size_t n = chain.n_axes();
  const LineBivector* L = chain.axes();
  const Motor tip = walk_axes(chain, qa, [&](std::size_t j, const Motor& before, const Motor&) {
    const LineBivector Lj = j == 0 ? L[0] : kin::transform_line(before, L[j]);  // eq (71)
    J[j] = Lj.c[3], J[n + j] = Lj.c[4], J[2 * n + j] = Lj.c[5];
    J[3 * n + j] = Lj.c[2], J[4 * n + j] = -Lj.c[1], J[5 * n + j] = Lj.c[0];
  });
  const Eigen::Vector3d p = motor_translation(tip);
  for (std::size_t j = 0; j < n; ++j) {
    const LineBivector Lj{{J[5 * n + j], -J[4 * n + j], J[3 * n + j], J[j], J[n + j], J[2 * n + j]}};
    const Eigen::Vector3d v = point_velocity(Lj, p);
    J[j] = v[0], J[n + j] = v[1], J[2 * n + j] = v[2];
  }
}

void scalar_jacobian(const Chain& chain, const double* q, double* J) noexcept {
  if (chain.has_mimic()) {
    // The axes' columns, then each master's column sums its axes' (times the multiplier).
    const std::size_t n = chain.dof(), na = chain.n_axes();
    double qa[Chain::max_mimic_axes], Ja[6 * Chain::max_mimic_axes];
    chain.expand_q(q, qa);
    scalar_jacobian_axes(chain, qa, Ja);
    for (std::size_t i = 0; i < 6 * n; ++i) J[i] = 0.0;
    for (std::size_t j = 0; j < na; ++j)
      for (std::size_t r = 0; r < 6; ++r) J[r * n + chain.source(j)] += chain.multiplier(j) * Ja[r * na + j];
    return;
  }
  scalar_jacobian_axes(chain, q, J);
}

}  // namespace

std::size_t batch_lanes() noexcept { return W; }

void tip_poses_rows(const Chain& chain, const double* Q, std::size_t begin, std::size_t end, double* T) noexcept {
  const std::size_t n = chain.dof();
  const LineBivector* L = chain.axes();
  const double* H = chain.home_tip().c.data();
  std::size_t i = begin;
  if (n > 0 && !chain.has_mimic()) {  // mimic joints: the scalar path
    for (; i + W <= end; i += W) {
      vd A[8] = {splat(1.0)};  // set by the first joint
      for (std::size_t j = 0; j < n; ++j) mul_joint(A, L[j], chain.is_prismatic(j), load_q(Q, n, i, j), j == 0);
      vd M[8], R[9], t[3];
      mul_const(A, H, M);
      rotation(M, R);
      translation(M, t);
      for (std::size_t w = 0; w < W; ++w) {
        double* Tw = T + 16 * (i + w);
        Tw[0] = R[0][w], Tw[1] = R[1][w], Tw[2] = R[2][w], Tw[3] = t[0][w];
        Tw[4] = R[3][w], Tw[5] = R[4][w], Tw[6] = R[5][w], Tw[7] = t[1][w];
        Tw[8] = R[6][w], Tw[9] = R[7][w], Tw[10] = R[8][w], Tw[11] = t[2][w];
        Tw[12] = 0.0, Tw[13] = 0.0, Tw[14] = 0.0, Tw[15] = 1.0;
      }
    }
  }
  for (; i < end; ++i) kin::motor_to_matrix(tip_motor_unchecked(chain, Q + i * n), T + 16 * i);
}

void frame_jacobians_rows(const Chain& chain, const double* Q, std::size_t begin, std::size_t end,
                          double* J) noexcept {
  const std::size_t n = chain.dof();
  const LineBivector* L = chain.axes();
  const double* H = chain.home_tip().c.data();
  std::size_t i = begin;
  if (n > 0 && n <= kMaxSimdDof && !chain.has_mimic()) {  // mimic joints: the scalar path
    // cols[6 j + r]: row r of column j (n' then m' of the moved line, then the column).
    vd cols[6 * kMaxSimdDof];
    for (; i + W <= end; i += W) {
      vd A[8] = {splat(1.0)};  // set by the first joint
      for (std::size_t j = 0; j < n; ++j) {
        vd* col = cols + 6 * j;
        // L'_j = A_{j-1} L_j ~A_{j-1} (eq 71): n' = R n, m' = R m + t x n'.
        const double n0 = L[j].c[2], n1 = -L[j].c[1], n2 = L[j].c[0];
        const double m0 = L[j].c[3], m1 = L[j].c[4], m2 = L[j].c[5];
        if (j == 0) {
          col[0] = splat(m0), col[1] = splat(m1), col[2] = splat(m2);
          col[3] = splat(n0), col[4] = splat(n1), col[5] = splat(n2);
        } else {
          vd R[9], t[3];
          rotation(A, R);
          translation(A, t);
          const vd d0 = R[0] * n0 + R[1] * n1 + R[2] * n2;
          const vd d1 = R[3] * n0 + R[4] * n1 + R[5] * n2;
          const vd d2 = R[6] * n0 + R[7] * n1 + R[8] * n2;
          col[0] = R[0] * m0 + R[1] * m1 + R[2] * m2 + t[1] * d2 - t[2] * d1;
          col[1] = R[3] * m0 + R[4] * m1 + R[5] * m2 + t[2] * d0 - t[0] * d2;
          col[2] = R[6] * m0 + R[7] * m1 + R[8] * m2 + t[0] * d1 - t[1] * d0;
          col[3] = d0, col[4] = d1, col[5] = d2;
        }
        mul_joint(A, L[j], chain.is_prismatic(j), load_q(Q, n, i, j), j == 0);
      }
      vd M[8], p[3];
      mul_const(A, H, M);
      translation(M, p);
      // Column j: (n' x p + m'; n') (eq 72, point_velocity).
      for (std::size_t j = 0; j < n; ++j) {
        vd* col = cols + 6 * j;
        const vd d0 = col[3], d1 = col[4], d2 = col[5];
        col[0] = d1 * p[2] - d2 * p[1] + col[0];
        col[1] = d2 * p[0] - d0 * p[2] + col[1];
        col[2] = d0 * p[1] - d1 * p[0] + col[2];
      }
      for (std::size_t w = 0; w < W; ++w) {
        double* Jw = J + 6 * n * (i + w);
        for (std::size_t r = 0; r < 6; ++r)
          for (std::size_t j = 0; j < n; ++j) Jw[r * n + j] = cols[6 * j + r][w];
      }
    }
  }
  for (; i < end; ++i) scalar_jacobian(chain, Q + i * n, J + 6 * n * i);
}

}  // namespace cgakin
