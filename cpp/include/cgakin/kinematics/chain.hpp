// A serial kinematic chain as joint axis lines (paper section 4.4, eq 57-58),
// split Pinocchio-style into an immutable model (Chain) and a workspace
// (ChainData).
//
// Formulation: product of exponentials in the world frame.  Joint j has the
// axis line L_j at the home configuration q = 0, expressed in the base (world)
// frame: a line through space for a revolute joint, a line at infinity d^einf
// for a prismatic one (eq 127).  With M_j(q_j) = exp(-q_j/2 L_j) (eq 57) the
// tip motor is
//     M(q) = M_1(q_1) M_2(q_2) ... M_n(q_n) M_home,
// which is eq (58)'s product of motors with the fixed offsets of the chain
// gathered into the home tip motor M_home (all offsets are absorbed into the
// home-configuration lines L_j).  The axis of joint j at q is the line
// L'_j = (M_1 ... M_{j-1}) L_j (M_1 ... M_{j-1})~ (eq 71).
//
// Conventions: motors act as X' = M X ~M; a placement "oMj" maps joint-frame
// coordinates to world coordinates.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "cgakin/algebra/half_angle.hpp"
#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(3, kinematics);

namespace cgakin {

/// A rotation about the joint's axis line, or a translation along it.
enum class JointType { revolute, prismatic };

/// "revolute" or "prismatic".
[[nodiscard]] const char* to_string(JointType t) noexcept;

/// One moving joint of a chain, at the home configuration, in the world frame.
struct Joint {
  std::string name;
  JointType type = JointType::revolute;
  /// Axis line L_j (unit: |n| = 1 for revolute, |d| = 1 for prismatic).
  LineBivector axis;
  /// World placement of the joint frame at q = 0 (for joint_placements).
  Motor home_frame;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// Mimic joint (URDF <mimic>): "" for an independent joint; else the name of
  /// the master variable, and the joint follows q_j = multiplier * q_master + offset.
  std::string mimic;
  double multiplier = 1.0, offset = 0.0;
};

/// Immutable model of a serial chain.  Construct it from joints whose axes are
/// already in the world frame at q = 0 (or with from_urdf / from_dh).
class Chain {
 public:
  /// Validates and normalizes the joints: a revolute axis must be a line
  /// (|n| > 0, n . m = 0 within 1e-9 |n||m|), a prismatic axis a line at
  /// infinity (n = 0, |d| > 0); lower <= upper; home_tip a unit motor.
  /// Throws std::invalid_argument naming the joint otherwise.
  ///
  /// Mimic joints: a joint with a non-empty `mimic` is driven by the variable
  /// of that name, q_j = multiplier * q_master + offset.  The variables (the
  /// chain's q, of length dof()) are the independent joints and the masters of
  /// mimic joints that are not themselves on the chain (an off-chain master gets
  /// the type of its first mimic and the limits that keep that mimic in its own),
  /// in order of first appearance.  A master must be independent and of the same
  /// type as its mimics; multiplier and offset must be finite.  A chain with mimic
  /// joints has at most max_mimic_axes moving joints.
  Chain(std::vector<Joint> joints, const Motor& home_tip, std::string base_name = "base",
        std::string tip_name = "tip");

  /// Most moving axes a chain with mimic joints may have (the scalar batch path's buffer).
  static constexpr std::size_t max_mimic_axes = 64;

  /// Number of independent joint variables (the length of q).
  [[nodiscard]] std::size_t dof() const noexcept { return variables_.size(); }
  /// Number of moving joints (axis lines), mimic joints included.
  [[nodiscard]] std::size_t n_axes() const noexcept { return joints_.size(); }
  /// The moving joints, mimic joints included (n_axes() of them).
  [[nodiscard]] const std::vector<Joint>& joints() const noexcept { return joints_; }
  /// The independent variables (dof() of them): names, types and limits of q.
  [[nodiscard]] const std::vector<Joint>& variables() const noexcept { return variables_; }
  /// Variable j (j < dof()); equals joints()[j] when the chain has no mimic joint.
  [[nodiscard]] const Joint& joint(std::size_t j) const { return variables_.at(j); }
  [[nodiscard]] bool has_mimic() const noexcept { return has_mimic_; }
  /// Axis j is driven by variable source(j) with factor multiplier(j) and offset(j).
  [[nodiscard]] std::size_t source(std::size_t j) const noexcept { return source_[j]; }
  [[nodiscard]] double multiplier(std::size_t j) const noexcept { return multiplier_[j]; }
  [[nodiscard]] double offset(std::size_t j) const noexcept { return offset_[j]; }
  /// The n_axes() joint values of the axes from the dof() variables q.
  void expand_q(const double* q, double* q_axes) const noexcept {
    for (std::size_t j = 0; j < joints_.size(); ++j) q_axes[j] = multiplier_[j] * q[source_[j]] + offset_[j];
  }
  [[nodiscard]] const Motor& home_tip() const noexcept { return home_tip_; }
  [[nodiscard]] const std::string& base_name() const noexcept { return base_name_; }
  [[nodiscard]] const std::string& tip_name() const noexcept { return tip_name_; }

  // Hot-path views (structure of arrays).
  [[nodiscard]] const LineBivector* axes() const noexcept { return axes_.data(); }
  [[nodiscard]] bool is_prismatic(std::size_t j) const noexcept { return prismatic_[j] != 0; }

  /// Throws std::invalid_argument unless nq == dof() and every q_j is finite.
  void check_q(const double* q, std::size_t nq) const;

 private:
  void resolve_mimics();

  std::vector<Joint> joints_, variables_;
  std::vector<LineBivector> axes_;
  std::vector<unsigned char> prismatic_;
  std::vector<std::size_t> source_;
  std::vector<double> multiplier_, offset_;
  bool has_mimic_ = false;
  Motor home_tip_;
  std::string base_name_, tip_name_;
};

/// Workspace and results of forward(): sized for one chain, reusable.
struct ChainData {
  ChainData() = default;
  explicit ChainData(const Chain& chain) { resize(chain); }
  /// Allocates only if the chain has more joints than any chain seen before.
  void resize(const Chain& chain) {
    joint_motors.resize(chain.n_axes());
    lines.resize(chain.n_axes());
  }
  /// joint_motors[j] = M_1 ... M_{j+1} (the motion of the links after moving joint j;
  /// n_axes() entries, mimic joints included, as lines).
  std::vector<Motor> joint_motors;
  /// lines[j] = L'_{j+1}: axis of joint j+1 at q, in the world frame (eq 71).
  std::vector<LineBivector> lines;
  /// Tip motor M(q) (eq 58).
  Motor tip;
};

/// One moving joint given in its parent's frame, as URDF and DH describe it:
/// the fixed placement `origin` of the joint frame relative to the previous
/// joint's (moving) frame, then a rotation about / translation along the unit
/// `axis` expressed in the joint frame.
struct JointSegment {
  std::string name;
  JointType type = JointType::revolute;
  Motor origin;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// As Joint::mimic, multiplier, offset.
  std::string mimic;
  double multiplier = 1.0, offset = 0.0;
};

/// Convert a chain of segments (followed by the fixed offset tip_offset of
/// the tip frame from the last joint frame) to the home-configuration world
/// axis lines and home tip motor of the product of exponentials: with W_j =
/// origin_1 ... origin_j the world joint frame at q = 0, L_j is the line
/// through W_j's origin with direction R(W_j) axis_j (the line at infinity
/// of that direction for a prismatic joint), and M_home = W_n tip_offset.
[[nodiscard]] Chain chain_from_segments(const std::vector<JointSegment>& segments, const Motor& tip_offset,
                                        std::string base_name = "base", std::string tip_name = "tip");

/// A chain straight from its joint axis lines L_j at q = 0 in the world frame (the
/// product-of-exponentials form itself) and the home tip motor.  `types`, `names`,
/// `lower`, `upper` are empty (defaults: revolute, "joint<j+1>", -inf, +inf) or hold one
/// entry per line.  Each joint's home frame is the translation to the foot of the
/// perpendicular from the origin to its line (n x m / |n|^2; identity for a prismatic
/// joint).  Throws std::invalid_argument for a size mismatch, or as Chain's constructor.
[[nodiscard]] Chain chain_from_lines(const std::vector<LineBivector>& lines, const Motor& home_tip,
                                     const std::vector<JointType>& types = {},
                                     const std::vector<std::string>& names = {},
                                     const std::vector<double>& lower = {}, const std::vector<double>& upper = {},
                                     std::string base_name = "base", std::string tip_name = "tip");

// half_angle_sincos: cgakin/algebra/half_angle.hpp.

/// The joint motor from sin/cos of the half angle (see joint_motor).
[[nodiscard]] inline Motor joint_motor_sc(const LineBivector& L, bool prismatic, double q, double sin_half,
                                          double cos_half) noexcept {
  Motor M;
  if (prismatic) {
    const double h = -0.5 * q;
    M.c = {1.0, 0.0, 0.0, 0.0, h * L.c[3], h * L.c[4], h * L.c[5], 0.0};
  } else {
    const double s = -sin_half;
    M.c = {cos_half, s * L.c[0], s * L.c[1], s * L.c[2], s * L.c[3], s * L.c[4], s * L.c[5], 0.0};
  }
  return M;
}

/// The motor exp(-q/2 L) of a joint (eq 57) in closed form: for a unit line
/// (L^2 = -1) it is cos(q/2) - sin(q/2) L; for a line at infinity
/// (L^2 = 0) it is 1 - q/2 L.
[[nodiscard]] inline Motor joint_motor(const LineBivector& L, bool prismatic, double q) noexcept {
  Motor M;
  if (prismatic) {
    const double h = -0.5 * q;
    M.c = {1.0, 0.0, 0.0, 0.0, h * L.c[3], h * L.c[4], h * L.c[5], 0.0};
  } else {
    const double s = -std::sin(0.5 * q), c = std::cos(0.5 * q);
    M.c = {c, s * L.c[0], s * L.c[1], s * L.c[2], s * L.c[3], s * L.c[4], s * L.c[5], 0.0};
  }
  return M;
}

}  // namespace cgakin
