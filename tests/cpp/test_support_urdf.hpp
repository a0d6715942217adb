// URDF text of the nominal Arm5 / PanTilt, optionally perturbed, written from the
// geometry documented in cgakin/ik/arm5.hpp and pan_tilt.hpp (joint origins relative to
// the previous joint frame, all nominal frames unrotated), independently of the models'
// own chain() construction.  Shared by the fitted-model tests.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"

namespace cgakin::test {

struct UrdfJoint {
  std::string name, type;  // "revolute" or "fixed"
  std::array<double, 3> xyz, rpy, axis;
  double lower = -3.14159, upper = 3.14159;
};

/// Adds eps_ang * U(-1,1) to every rpy and axis entry and eps_off * U(-1,1) to every xyz
/// entry, drawn from g in joint order (the same draws for every scale).
inline void perturb(std::vector<UrdfJoint>& joints, double eps_ang, double eps_off, double scale, std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& j : joints) {
    for (int i = 0; i < 3; ++i) j.xyz[i] += eps_off * scale * U(g);
    for (int i = 0; i < 3; ++i) j.rpy[i] += eps_ang * U(g);
    for (int i = 0; i < 3; ++i) j.axis[i] += eps_ang * U(g);
  }
}

inline std::string urdf_text(const std::vector<UrdfJoint>& joints, const std::string& tip) {
  std::string s = "<robot name=\"fitted\">\n  <link name=\"l0\"/>\n";
  char b[512];
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const auto& j = joints[k];
    const std::string child = k + 1 == joints.size() ? tip : "l" + std::to_string(k + 1);
    s += "  <link name=\"" + child + "\"/>\n";
    std::snprintf(b, sizeof b,
                  "  <joint name=\"%s\" type=\"%s\"><parent link=\"l%zu\"/><child link=\"%s\"/>"
                  "<origin xyz=\"%.17g %.17g %.17g\" rpy=\"%.17g %.17g %.17g\"/>",
                  j.name.c_str(), j.type.c_str(), k, child.c_str(), j.xyz[0], j.xyz[1], j.xyz[2], j.rpy[0], j.rpy[1],
                  j.rpy[2]);
    s += b;
    if (j.type != "fixed") {
      std::snprintf(b, sizeof b, "<axis xyz=\"%.17g %.17g %.17g\"/><limit lower=\"%.17g\" upper=\"%.17g\" effort=\"1\" velocity=\"1\"/>",
                    j.axis[0], j.axis[1], j.axis[2], j.lower, j.upper);
      s += b;
    }
    s += "</joint>\n";
  }
  return s + "</robot>\n";
}

/// The Arm5 (header comment of arm5.hpp): base about +y at the origin; shoulder about -z
/// at p0 = (r0, h, 0); elbow about -z at p1 = p0 + d1 e2; roll about +y at p1; wrist about
/// -z at p2 = p1 + d2 e2; the gripper frame at p_t = p2 + d3 e2 with x = e1, y = -e3,
/// z = e2 (rpy = (-pi/2, 0, 0)).  Lengths times `scale`; limits as Arm5's defaults.
inline std::vector<UrdfJoint> arm5_joints(double d0, double h, double d1, double d2, double d3, double scale = 1.0) {
  const double r0 = std::sqrt(d0 * d0 - h * h), pi = 3.141592653589793;
  std::vector<UrdfJoint> j = {
      {"base", "revolute", {0, 0, 0}, {0, 0, 0}, {0, 1, 0}, -pi, pi},
      {"shoulder", "revolute", {r0 * scale, h * scale, 0}, {0, 0, 0}, {0, 0, -1}, -pi / 2, pi / 2},
      {"elbow", "revolute", {0, d1 * scale, 0}, {0, 0, 0}, {0, 0, -1}, -0.75 * pi, 0.75 * pi},
      {"roll", "revolute", {0, 0, 0}, {0, 0, 0}, {0, 1, 0}, -pi, pi},
      {"wrist", "revolute", {0, d2 * scale, 0}, {0, 0, 0}, {0, 0, -1}, -0.75 * pi, 0.75 * pi},
      {"tool", "fixed", {0, d3 * scale, 0}, {-pi / 2, 0, 0}, {1, 0, 0}}};
  return j;
}

/// The PanTilt (pan_tilt.hpp): pan about +y at the origin, tilt about +x at (0, h, 0),
/// the camera at (0, h + d2, 0) with x = -e1, y = -e2, z = e3 (rpy = (0, 0, pi)).
inline std::vector<UrdfJoint> pan_tilt_joints(double h, double d2, double scale = 1.0) {
  const double pi = 3.141592653589793;
  return {{"pan", "revolute", {0, 0, 0}, {0, 0, 0}, {0, 1, 0}, -pi, pi},
          {"tilt", "revolute", {0, h * scale, 0}, {0, 0, 0}, {1, 0, 0}, -pi / 2, pi / 2},
          {"camera", "fixed", {0, d2 * scale, 0}, {0, 0, pi}, {1, 0, 0}}};
}

/// URDF text of the default Arm5, scaled, every joint perturbed by eps (rad and scale * m)
/// with the generator seeded by seed.
inline std::string perturbed_arm5_urdf(double eps, unsigned seed, double scale) {
  auto j = arm5_joints(Arm5::default_d0, Arm5::default_h, Arm5::default_d1, Arm5::default_d2, Arm5::default_d3, scale);
  std::mt19937_64 g(seed);
  perturb(j, eps, eps, scale, g);
  return urdf_text(j, "gripper");
}

/// Whether the first n joint angles of a and b agree to tol (rad), modulo 2 pi.
inline bool same_q(const double* a, const double* b, int n, double tol) {
  for (int j = 0; j < n; ++j)
    if (std::abs(numeric::wrap_angle(a[j] - b[j])) > tol) return false;
  return true;
}

/// The wider sample of the fitted-IK tests: Arm5s perturbed by eps (seeds 11-50, metres; an
/// arm beyond the fit's bounds is skipped), 25 configurations q* each, uniform within the
/// nominal limits; visit(chain, fit, q*, seed) for each.  Returns the number of targets.
template <class Visit>
int for_each_wider_sample_target(double eps, Visit&& visit) {
  int targets = 0;
  for (unsigned seed = 11; seed <= 50; ++seed) {
    const Chain chain = chain_from_urdf_string(perturbed_arm5_urdf(eps, seed, 1.0));
    std::unique_ptr<FittedArm5> fit;
    try {
      fit = std::make_unique<FittedArm5>(chain);
    } catch (const std::invalid_argument&) {
      continue;  // beyond max_angle / max_offset_rel (only at 1e-2)
    }
    rng().seed(seed);
    for (int i = 0; i < 25; ++i, ++targets) {
      std::array<double, 5> qs;
      for (int j = 0; j < 5; ++j) qs[j] = uniform(fit->nominal().lower()[j], fit->nominal().upper()[j]);
      visit(chain, *fit, qs, seed);
    }
  }
  return targets;
}

}  // namespace cgakin::test
