// Damped least squares IK (kinematics/numerical_ik.hpp).
#include "cgakin/kinematics/numerical_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/jacobian.hpp"

namespace cgakin {

namespace {

/// splitmix64: a tiny deterministic generator (seeding std::mt19937 costs more
/// than a whole IK solve).
struct SplitMix {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

/// Pose error e = [p_T - p; rotation vector of R_T R^T] (world frame).
void pose_error(const Motor& target, const Motor& M, bool position_only, double e[6]) {
  const Eigen::Vector3d d = motor_translation(target) - motor_translation(M);
  for (int i = 0; i < 3; ++i) e[i] = d[i];
  if (position_only) return;
  // Rotor parts as quaternions (w, x, y, z) = (c0, -c3, c2, -c1); q_e = q_T conj(q).
  const double aw = target.c[0], ax = -target.c[3], ay = target.c[2], az = -target.c[1];
  const double bw = M.c[0], bx = M.c[3], by = -M.c[2], bz = M.c[1];  // conjugate
  double w = aw * bw - ax * bx - ay * by - az * bz;
  double x = aw * bx + ax * bw + ay * bz - az * by;
  double y = aw * by - ax * bz + ay * bw + az * bx;
  double z = aw * bz + ax * by - ay * bx + az * bw;
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double s = std::sqrt(x * x + y * y + z * z);
  const double k = s < 1e-12 ? 2.0 / std::fmax(w, 1e-300) : 2.0 * std::atan2(s, w) / s;
  e[3] = k * x, e[4] = k * y, e[5] = k * z;
}

/// Length scale L of a chain: the largest distance of an axis line from the origin,
/// of the home tip, and finite prismatic limit (1 if all vanish).  The position rows of
/// the error and the Jacobian are divided by L, so the damping and the step acceptance are
/// the same in metres and millimetres.
double chain_length_scale(const Chain& chain) {
  double L = motor_translation(chain.home_tip()).norm();
  for (std::size_t j = 0; j < chain.n_axes(); ++j) {
    if (chain.is_prismatic(j)) continue;
    const LineBivector& a = chain.axes()[j];
    const double u = std::sqrt(a.c[0] * a.c[0] + a.c[1] * a.c[1] + a.c[2] * a.c[2]);
    if (u > 0) L = std::fmax(L, std::sqrt(a.c[3] * a.c[3] + a.c[4] * a.c[4] + a.c[5] * a.c[5]) / u);
  }
  for (const Joint& jt : chain.variables()) {
    if (jt.type != JointType::prismatic) continue;
    if (std::isfinite(jt.lower)) L = std::fmax(L, std::fabs(jt.lower));
    if (std::isfinite(jt.upper)) L = std::fmax(L, std::fabs(jt.upper));
  }
  return L > 0 && std::isfinite(L) ? L : 1.0;
}

struct Workspace {
  ChainData data;
  std::vector<double> J, q, q_try, dq;
};

void check_ik_input(const Motor& target, const IkOptions& opt) {
  for (double v : target.c)
    if (!std::isfinite(v)) throw std::invalid_argument("IK target contains NaN or infinity");
  const Motor p = target * target.reverse();
  double err = std::fabs(p.c[0] - 1.0);
  for (int i = 1; i < 8; ++i) err = std::fmax(err, std::fabs(p.c[i]));
  if (err > 1e-6) throw std::invalid_argument("IK target is not a unit rigid motor (|M ~M - 1| = " + std::to_string(err) + ")");
  if (opt.max_iterations < 1 || opt.max_attempts < 1)
    throw std::invalid_argument("IK options: max_iterations and max_attempts must be >= 1");
  if (!(opt.tol_position > 0) || !(opt.tol_orientation > 0) || !(opt.damping > 0))
    throw std::invalid_argument("IK options: tolerances and damping must be > 0");
}

void clamp_to_limits(const Chain& chain, std::vector<double>& q) {
  const auto& joints = chain.variables();  // limits of the independent variables (mimic joints follow)
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = std::fmin(std::fmax(q[j], joints[j].lower), joints[j].upper);
}

/// Start of attempt `attempt`: q0 (or the middle of the limits) first, then
/// uniform random configurations within the limits.
void start_configuration(const Chain& chain, int attempt, const double* q0, SplitMix& rng, std::vector<double>& q) {
  const auto& joints = chain.variables();  // limits of the independent variables (mimic joints follow)
  for (std::size_t j = 0; j < q.size(); ++j) {
    const double lo = joints[j].lower, hi = joints[j].upper;
    const bool bounded = std::isfinite(lo) && std::isfinite(hi);
    if (attempt == 0)
      q[j] = q0 ? q0[j] : (bounded ? 0.5 * (lo + hi) : 0.0);
    else
      q[j] = bounded ? lo + (hi - lo) * rng.uniform() : -pi + 2 * pi * rng.uniform();
  }
  clamp_to_limits(chain, q);
}

/// The damped least-squares step ws.dq = J^T (J J^T + lambda 1)^-1 e on the first
/// `rows` rows of the frame Jacobian ws.J (fixed-size solve, no allocation).
/// Joints pinned at a limit with the step pushing outward leave the problem
/// (their columns are zeroed and the step re-solved), so the free joints take
/// up the motion instead of a clipped, useless step.
void damped_step(const Chain& chain, Workspace& ws, const double e[6], int rows, double lambda) {
  const std::size_t n = chain.dof();
  const auto& joints = chain.variables();  // limits of the independent variables (mimic joints follow)
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix<double, 6, 6> A;
    Eigen::Matrix<double, 6, 1> y;
    A.setZero();
    for (int a = 0; a < rows; ++a)
      for (int b = 0; b <= a; ++b) {
        double s = 0;
        const double* Ja = &ws.J[a * n];
        const double* Jb = &ws.J[b * n];
        for (std::size_t j = 0; j < n; ++j) s += Ja[j] * Jb[j];
        A(a, b) = A(b, a) = s;
      }
    for (int a = 0; a < rows; ++a) A(a, a) += lambda, y(a) = e[a];
    if (rows == 3) {
      Eigen::Matrix3d A3 = A.topLeftCorner<3, 3>();
      y.head<3>() = A3.llt().solve(y.head<3>()).eval();
    } else {
      y = A.llt().solve(y).eval();
    }
    bool pinned = false;
    for (std::size_t j = 0; j < n; ++j) {
      double s = 0;
      for (int a = 0; a < rows; ++a) s += ws.J[a * n + j] * y(a);
      ws.dq[j] = s;
      if (pass == 0 && ((ws.q[j] <= joints[j].lower && s < 0) || (ws.q[j] >= joints[j].upper && s > 0))) {
        for (int a = 0; a < 6; ++a) ws.J[a * n + j] = 0.0;
        pinned = true;
      }
    }
    if (!pinned) break;
  }
}

}  // namespace

IkResult solve_ik(const Chain& chain, const Motor& target, const double* q0, std::size_t nq, const IkOptions& opt) {
  check_ik_input(target, opt);
  const std::size_t n = chain.dof();
  if (q0) chain.check_q(q0, nq);

  thread_local Workspace ws;
  ws.data.resize(chain);
  ws.J.resize(6 * n), ws.q.resize(n), ws.q_try.resize(n), ws.dq.resize(n);
  const int rows = opt.position_only ? 3 : 6;
  auto error_norm2 = [&](const double e[6]) {
    double s = 0;
    for (int i = 0; i < rows; ++i) s += e[i] * e[i];
    return s;
  };
  // Dimensionless problem: positions in units of L (see chain_length_scale).
  const double L = chain_length_scale(chain), iL = 1.0 / L, tol_p = opt.tol_position * iL;
  auto error = [&](const Motor& M, double e[6]) {
    pose_error(target, M, opt.position_only, e);
    for (int i = 0; i < 3; ++i) e[i] *= iL;
  };
  auto done = [&](const double e[6]) {
    const double ep = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    const double er = opt.position_only ? 0.0 : e[3] * e[3] + e[4] * e[4] + e[5] * e[5];
    return ep <= tol_p * tol_p && er <= opt.tol_orientation * opt.tol_orientation;
  };

  SplitMix rng{opt.seed * 0x2545F4914F6CDD1Dull + 1};
  IkResult res;
  double best_e[6] = {0, 0, 0, 0, 0, 0};
  double best = INFINITY;
  std::vector<double> best_q(n);
  for (int attempt = 0; attempt < opt.max_attempts; ++attempt) {
    start_configuration(chain, attempt, q0, rng, ws.q);
    ++res.attempts;
    forward_unchecked(chain, ws.data, ws.q.data());
    double e[6];
    error(ws.data.tip, e);
    double E = error_norm2(e);
    double lambda = opt.damping;
    for (int it = 0; it < opt.max_iterations && !done(e) && lambda < 1e8; ++it) {
      ++res.iterations;
      frame_jacobian(chain, ws.data, ws.J.data());
      // Dimensionless: position rows (row-major 6 x n) over L, prismatic variables in units of L.
      for (std::size_t k = 0; k < 3 * n; ++k) ws.J[k] *= iL;
      for (std::size_t j = 0; j < n; ++j)
        if (chain.variables()[j].type == JointType::prismatic)
          for (int a = 0; a < 6; ++a) ws.J[a * n + j] *= L;
      damped_step(chain, ws, e, rows, lambda);
      for (std::size_t j = 0; j < n; ++j)
        if (chain.variables()[j].type == JointType::prismatic) ws.dq[j] *= L;
      for (std::size_t j = 0; j < n; ++j) ws.q_try[j] = ws.q[j] + ws.dq[j];
      clamp_to_limits(chain, ws.q_try);
      Motor M = tip_motor_unchecked(chain, ws.q_try.data());
      double e_try[6];
      error(M, e_try);
      const double E_try = error_norm2(e_try);
      if (E_try < E) {  // accept and relax the damping, else damp harder
        ws.q.swap(ws.q_try);
        forward_unchecked(chain, ws.data, ws.q.data());
        for (int i = 0; i < 6; ++i) e[i] = e_try[i];
        E = E_try;
        lambda = std::fmax(lambda * 0.2, 1e-9);
      } else {
        lambda *= 10.0;
      }
    }
    if (E < best) {
      best = E, best_q = ws.q;
      for (int i = 0; i < 6; ++i) best_e[i] = e[i];
    }
    if (done(e)) {
      res.converged = true;
      break;
    }
  }
  res.q = best_q;
  res.position_error = L * std::sqrt(best_e[0] * best_e[0] + best_e[1] * best_e[1] + best_e[2] * best_e[2]);
  res.orientation_error = opt.position_only ? 0.0 : std::sqrt(best_e[3] * best_e[3] + best_e[4] * best_e[4] + best_e[5] * best_e[5]);
  return res;
}

}  // namespace cgakin
