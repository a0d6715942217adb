// Shared helpers of the 6R IK tests (test_ik_ur.cpp, test_ik_opw.cpp): angle and
// pose distances, and the check of one answer against the generating q.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <Eigen/Core>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"

namespace cgakin::test6r {

inline double angle_gap(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

/// Largest joint difference modulo 2 pi.
inline double q_gap(const double* a, const double* b) {
  double g = 0;
  for (int i = 0; i < 6; ++i) g = std::max(g, angle_gap(a[i], b[i]));
  return g;
}

/// max |T_a - T_b| with the translation divided by the arm's size.
inline double pose_gap(const double* A, const double* B, double size) {
  double g = 0;
  for (int i = 0; i < 16; ++i) g = std::max(g, std::abs(A[i] - B[i]) / ((i % 4 == 3 && i < 12) ? size : 1.0));
  return g;
}

/// The largest pose error of the answers of `r` (fk of each) and whether q is among
/// them (1e-6 rad: the answers are ill-conditioned next to a singularity).
template <class Arm, class Result>
void check_answers(const Arm& arm, const double q[6], const Result& r, double& worst, bool& found) {
  double T[16], Ti[16];
  arm.fk(q, T);
  found = false;
  for (int k = 0; k < r.count; ++k) {
    arm.fk(r.q[k].data(), Ti);
    worst = std::max(worst, pose_gap(T, Ti, arm.size()));
    found = found || q_gap(q, r.q[k].data()) < 1e-6;
  }
}

/// ik(fk(q)) over n random joint vectors: the tallies of the round trip.
struct RoundTrip {
  double worst = 0;     ///< largest pose error of an answer (translation / size)
  int missing = 0;      ///< poses whose generating q is not among the answers
  int shared_slot = 0;  ///< answers sharing a branch slot
  int generic = 0;      ///< poses of the verdict finite without a reason
  int eight = 0;        ///< poses with eight answers
};

template <class Arm, class Result>
RoundTrip round_trip(const Arm& arm, int n, std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  RoundTrip t;
  for (int k = 0; k < n; ++k) {
    double q[6], T[16];
    for (double& x : q) x = u(gen);
    arm.fk(q, T);
    Result r;
    arm.ik(T, r);
    bool found = false;
    check_answers(arm, q, r, t.worst, found);
    t.missing += !found;
    std::set<unsigned> slots(r.branch.begin(), r.branch.begin() + r.count);
    t.shared_slot += slots.size() != static_cast<std::size_t>(r.count);
    t.generic += r.reach == Reach::finite && r.reason == ReachReason::none;
    t.eight += r.count == 8;
  }
  return t;
}

/// An independent count of the branches of the pose T: damped least squares on the
/// arm's chain from `starts` random starts.  Returns the number of the closed form's
/// answers r that Newton found; `outside` counts converged solutions that are none of them.
template <class Result>
int newton_hits(const Chain& chain, const double T[16], const Result& r, int starts, std::mt19937_64& gen,
                int& outside) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  const Motor target = matrix_to_motor(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T));
  std::set<int> hit;
  outside = 0;
  for (int s = 0; s < starts; ++s) {
    double q0[6];
    for (double& x : q0) x = u(gen);
    IkOptions o;
    o.max_attempts = 1, o.max_iterations = 100, o.tol_position = 1e-10, o.tol_orientation = 1e-10;
    const IkResult nr = solve_ik(chain, target, q0, 6, o);
    if (!nr.converged) continue;
    int which = -1;
    for (int k = 0; k < r.count; ++k)
      if (q_gap(nr.q.data(), r.q[k].data()) < 1e-6) which = k;
    if (which < 0) ++outside;
    else hit.insert(which);
  }
  return static_cast<int>(hit.size());
}

}  // namespace cgakin::test6r
