// The pan-tilt (binocular) head and its inverse kinematics by spheres
// (section 7.1, Fig. 12, eqs 114-118).
//
// Geometry (world frame y up).  The pan axis is l_y, the y-axis (125: L1 = -e31
// up to orientation).  The tilt centre p1 = (0, h, 0) lies on it.  The cameras'
// centre p2 is offset by d2 from p1, perpendicular to the optical axis, which
// therefore leaves p2 at right angles to l_2 = p1 -> p2 (so d3^2 = D^2 - d2^2, 115).
//
// Joints, signed (right-hand rule):
//   pan   about +y through the origin; 0 = the plane pi_1 (l_y and the optical
//         axis) is pi_2 = the yz-plane (117, 118), looking along +z;
//   tilt  about the line through p1 along the pan-rotated +x; 0 = l_2 parallel
//         to l_y (118, with l_2 for the printed l_1), positive looks down.
// Home (0, 0): p2 = p1 + d2 e2, optical axis +e3.
// Forward kinematics: M = M_pan M_tilt (eq 57-58) on the home camera frame.
// Camera frame (fk, 4x4 row-major): origin p2, z = optical axis, y = "down"
// (-l_2 direction), x = y x z ("right"); at home x = -e1, y = -e2, z = e3
// (the vision convention: x right, y down, z forward).
//
// Branches: front (pan = azimuth of p_t, the cameras upright) and back
// (pan + pi, tilt beyond +-pi/2: looking over the top).  They are the two
// points of P_p2 = S_1 ^ pi_1 ^ S_2 (116), the tangent points from p_t.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <memory>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Bit of a pan-tilt branch label: back (pan + pi), else front.
namespace pan_tilt_branch {
inline constexpr unsigned back = 1u;  ///< the back branch (pan + pi, looking over the top)
/// Number of fixed branch slots (slot = the back bit: 0 front, 1 back).
inline constexpr int slots = 2;
}

/// Solutions of one pan-tilt IK call (no allocation).
struct PanTiltResult {
  static constexpr int max_solutions = 2;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 2>, max_solutions> q{};  ///< (pan, tilt)
  std::array<unsigned, max_solutions> branch{};
  std::array<bool, max_solutions> within_limits{};
};

/// Intermediate entities of (114)-(117) for one branch.
struct PanTiltEntities {
  Multivector S_1;    ///< (114) p1 - d2^2/2 einf
  Multivector S_2;    ///< (115) p_t - d3^2/2 einf, d3^2 = D^2 - d2^2
  Multivector pi_1;   ///< IPNS plane of l_y and p_t (116, dualized)
  Multivector P_p2;   ///< (116) S_1 ^ pi_1 ^ S_2, IPNS point pair
  Multivector l_2s;   ///< (117) p1 ^ p2 ^ einf, OPNS
  Multivector pi_2s;  ///< (117) l_y* ^ e3, OPNS
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();  ///< the point of P_p2 used by the branch
};

/// The pan-tilt head: parameters, forward kinematics and closed-form IK.  q[2] and
/// pose[16] (row-major) are raw arrays in fk / fk_motor: the batch kernels, called per
/// row on numpy (N,2) / (N,4,4) buffers.
class PanTilt {
 public:
  static constexpr double default_h = 0.30;   ///< m, height of the tilt centre
  static constexpr double default_d2 = 0.05;  ///< m, tilt centre -> cameras
  /// Throws std::invalid_argument for non-finite values, d2 < 0, lower > upper.
  PanTilt(double h = default_h, double d2 = default_d2, std::array<double, 2> lower = default_lower(),
          std::array<double, 2> upper = default_upper());
  /// Default limits: pan in [-pi, pi], tilt in [-pi/2, pi/2].
  static std::array<double, 2> default_lower() noexcept;
  static std::array<double, 2> default_upper() noexcept;

  double h() const noexcept { return h_; }    ///< height of the tilt centre p1 on l_y
  double d2() const noexcept { return d2_; }  ///< offset from p1 to the cameras' centre p2
  /// Limits (pan, tilt) in rad.
  const std::array<double, 2>& lower() const noexcept { return lower_; }
  const std::array<double, 2>& upper() const noexcept { return upper_; }
  /// The pan and tilt axis lines at the home pose (IPNS line bivectors, unit).
  const std::array<LineBivector, 2>& joint_lines() const noexcept { return lines_; }
  /// The home camera frame as a motor (the pose fk returns at q = 0).
  const Motor& home_frame() const noexcept { return home_; }

  /// M_pan M_tilt (eq 58) by motor_exp of each joint line, without the home frame.
  [[nodiscard]] Motor fk_motor(const double q[2]) const noexcept;
  /// Camera pose, row-major 4x4 (see the header comment): fk_motor(q) * home_frame().
  void fk(const double q[2], double pose[16]) const noexcept;
  /// The same forward model as a kinematics-layer Chain (joints "pan", "tilt", this
  /// head's lines and limits, home tip = home_frame()): its fk equals fk, and it carries
  /// the line Jacobian of eqs (71)-(73) (used by the pan-tilt tracker, section 9).
  [[nodiscard]] const Chain& chain() const noexcept { return *chain_; }
  /// Both branches that fixate p_t (optical axis through p_t, p_t in front), front in
  /// slot 0 and back in slot 1.  Throws std::invalid_argument for a non-finite target.
  void ik(const Eigen::Vector3d& pt, PanTiltResult& out) const;
  /// The entities of (114)-(117) for the branch `bits`, built with the generic algebra of
  /// the geometry layer.  Throws std::domain_error where they are undefined.
  [[nodiscard]] PanTiltEntities entities(const Eigen::Vector3d& pt, unsigned bits) const;

 private:
  double h_, d2_;
  std::array<double, 2> lower_, upper_;
  std::array<LineBivector, 2> lines_;
  Motor home_;
  std::shared_ptr<const Chain> chain_;  // immutable: copies of the head share it
};

}  // namespace cgakin
