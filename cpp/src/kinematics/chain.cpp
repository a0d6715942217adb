// Chain construction and validation (kinematics/chain.hpp).
#include "cgakin/kinematics/chain.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "cgakin/kinematics/frames.hpp"

namespace cgakin {

const char* to_string(JointType t) noexcept { return t == JointType::revolute ? "revolute" : "prismatic"; }

namespace {

std::string joint_label(std::size_t j, const Joint& jt) {
  return "joint " + std::to_string(j) + (jt.name.empty() ? "" : " ('" + jt.name + "')");
}

}  // namespace

Chain::Chain(std::vector<Joint> joints, const Motor& home_tip, std::string base_name, std::string tip_name)
    : joints_(std::move(joints)), home_tip_(home_tip), base_name_(std::move(base_name)), tip_name_(std::move(tip_name)) {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& jt = joints_[j];
    for (double v : jt.axis.c)
      if (!std::isfinite(v)) throw std::invalid_argument(joint_label(j, jt) + ": axis line contains NaN or infinity");
    const double n[3] = {jt.axis.c[2], -jt.axis.c[1], jt.axis.c[0]};
    const double* m = &jt.axis.c[3];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double mm = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (jt.type == JointType::revolute) {
      if (nn < 1e-12)
        throw std::invalid_argument(joint_label(j, jt) +
                                    ": a revolute joint needs a line with a direction (|n| > 0); got a line at infinity");
      const double nm = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
      // n . m != 0 is a screw with pitch, not a line: exp(-q/2 L) would not
      // be cos - sin L (eq 57) and the joint would not be revolute.
      if (std::fabs(nm) > 1e-9 * nn * std::fmax(mm, 1.0))
        throw std::invalid_argument(joint_label(j, jt) + ": axis is not a line (n . m = " + std::to_string(nm) +
                                    ", expected 0)");
      for (double& v : jt.axis.c) v /= nn;
    } else {
      if (nn > 1e-12 * std::fmax(mm, 1.0))
        throw std::invalid_argument(joint_label(j, jt) +
                                    ": a prismatic joint needs a line at infinity d^einf (eq 127), got a direction part");
      if (mm < 1e-12) throw std::invalid_argument(joint_label(j, jt) + ": prismatic direction is zero");
      jt.axis.c[0] = jt.axis.c[1] = jt.axis.c[2] = 0.0;
      for (int i = 3; i < 6; ++i) jt.axis.c[i] /= mm;
    }
    if (std::isnan(jt.lower) || std::isnan(jt.upper) || jt.lower > jt.upper)
      throw std::invalid_argument(joint_label(j, jt) + ": expected limits lower <= upper, got [" +
                                  std::to_string(jt.lower) + ", " + std::to_string(jt.upper) + "]");
    axes_.push_back(jt.axis);
    prismatic_.push_back(jt.type == JointType::prismatic ? 1 : 0);
  }
  double norm = 0.0;
  for (double v : home_tip_.c) {
    if (!std::isfinite(v)) throw std::invalid_argument("home tip motor contains NaN or infinity");
  }
  const Motor p = home_tip_ * home_tip_.reverse();
  norm = std::fabs(p.c[0] - 1.0);
  for (int i = 1; i < 8; ++i) norm = std::fmax(norm, std::fabs(p.c[i]));
  if (norm > 1e-9) throw std::invalid_argument("home tip motor is not a unit rigid motor (|M ~M - 1| = " + std::to_string(norm) + ")");
  resolve_mimics();
}

void Chain::resolve_mimics() {
  std::map<std::string, std::size_t> independent;  // name -> joint index
  std::map<std::string, int> uses;                 // name -> independent joints of that name
  for (std::size_t j = 0; j < joints_.size(); ++j)
    if (joints_[j].mimic.empty() && !joints_[j].name.empty()) {
      independent.emplace(joints_[j].name, j);
      ++uses[joints_[j].name];
    }
  std::map<std::string, std::size_t> var;  // variable name -> index in variables_
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& jt = joints_[j];
    double mult = 1.0, off = 0.0;
    if (!jt.mimic.empty()) {
      has_mimic_ = true;
      if (!std::isfinite(jt.multiplier) || !std::isfinite(jt.offset))
        throw std::invalid_argument(joint_label(j, jt) + ": mimic multiplier and offset must be finite");
      if (jt.mimic == jt.name) throw std::invalid_argument(joint_label(j, jt) + ": a joint cannot mimic itself");
      for (std::size_t k = 0; k < joints_.size(); ++k)
        if (joints_[k].name == jt.mimic && !joints_[k].mimic.empty())
          throw std::invalid_argument(joint_label(j, jt) + ": its master '" + jt.mimic +
                                      "' is itself a mimic joint (expected an independent master)");
      if (uses[jt.mimic] > 1)
        throw std::invalid_argument(joint_label(j, jt) + ": its master name '" + jt.mimic +
                                    "' is shared by several independent joints (ambiguous)");
      auto m = independent.find(jt.mimic);
      if (m != independent.end() && joints_[m->second].type != jt.type)
        throw std::invalid_argument(joint_label(j, jt) + ": mimic joint of type " + to_string(jt.type) +
                                    " has a master '" + jt.mimic + "' of another type");
      mult = jt.multiplier, off = jt.offset;
    }
    // Every independent joint is a variable of its own (even if its name repeats);
    // mimic joints share their master's.
    const std::string key = jt.mimic.empty() ? jt.name : jt.mimic;
    auto it = jt.mimic.empty() ? var.end() : var.find(key);
    std::size_t v;
    if (it != var.end()) {
      v = it->second;
    } else {
      v = variables_.size();
      if (!key.empty()) var.emplace(key, v);  // keeps the first of repeated names
      auto m = independent.find(key);
      if (jt.mimic.empty()) {
        variables_.push_back(jt);
      } else if (m != independent.end()) {
        variables_.push_back(joints_[m->second]);
      } else {
        // An off-chain master: its limits are those that keep this mimic inside its own.
        Joint master = jt;
        master.name = key;
        master.mimic.clear(), master.multiplier = 1.0, master.offset = 0.0;
        if (mult != 0.0) {
          const double a = (jt.lower - off) / mult, b = (jt.upper - off) / mult;
          master.lower = std::fmin(a, b), master.upper = std::fmax(a, b);
        } else {
          master.lower = -INFINITY, master.upper = INFINITY;
        }
        variables_.push_back(std::move(master));
      }
    }
    source_.push_back(v);
    multiplier_.push_back(mult);
    offset_.push_back(off);
  }
  if (has_mimic_ && joints_.size() > max_mimic_axes)
    throw std::invalid_argument("a chain with mimic joints has at most " + std::to_string(max_mimic_axes) +
                                " moving joints, got " + std::to_string(joints_.size()));
}

void Chain::check_q(const double* q, std::size_t nq) const {
  if (nq != variables_.size())
    throw std::invalid_argument("expected q of length dof = " + std::to_string(variables_.size()) + ", got " +
                                std::to_string(nq));
  for (std::size_t j = 0; j < nq; ++j)
    if (!std::isfinite(q[j]))
      throw std::invalid_argument("q contains NaN or infinity (entry " + std::to_string(j) + ")");
}

Chain chain_from_lines(const std::vector<LineBivector>& lines, const Motor& home_tip, const std::vector<JointType>& types,
                       const std::vector<std::string>& names, const std::vector<double>& lower,
                       const std::vector<double>& upper, std::string base_name, std::string tip_name) {
  const std::size_t n = lines.size();
  auto check_size = [n](std::size_t got, const char* what) {
    if (got != 0 && got != n)
      throw std::invalid_argument(std::string("chain_from_lines: expected ") + std::to_string(n) + " " + what + ", got " +
                                  std::to_string(got));
  };
  check_size(types.size(), "joint types");
  check_size(names.size(), "names");
  check_size(lower.size(), "lower limits");
  check_size(upper.size(), "upper limits");
  std::vector<Joint> joints(n);
  for (std::size_t j = 0; j < n; ++j) {
    Joint& jt = joints[j];
    jt.axis = lines[j];
    jt.type = types.empty() ? JointType::revolute : types[j];
    jt.name = names.empty() ? "joint" + std::to_string(j + 1) : names[j];
    if (!lower.empty()) jt.lower = lower[j];
    if (!upper.empty()) jt.upper = upper[j];
    if (jt.type == JointType::revolute) {
      // home frame: at the foot of the perpendicular from the origin, n x m / |n|^2
      const Eigen::Vector3d nv = kin::line_direction(jt.axis), m(jt.axis.c[3], jt.axis.c[4], jt.axis.c[5]);
      const double nn = nv.squaredNorm();
      if (nn > 0) jt.home_frame = cgakin::translator(Eigen::Vector3d(nv.cross(m) / nn));
    }
  }
  return Chain(std::move(joints), home_tip, std::move(base_name), std::move(tip_name));
}

Chain chain_from_segments(const std::vector<JointSegment>& segments, const Motor& tip_offset, std::string base_name,
                          std::string tip_name) {
  std::vector<Joint> joints;
  joints.reserve(segments.size());
  Motor W;
  for (const JointSegment& s : segments) {
    W = W * s.origin;
    double R[9];
    kin::motor_rotation(W, R);
    const Eigen::Vector3d p = motor_translation(W);
    const Eigen::Vector3d n(R[0] * s.axis[0] + R[1] * s.axis[1] + R[2] * s.axis[2],
                            R[3] * s.axis[0] + R[4] * s.axis[1] + R[5] * s.axis[2],
                            R[6] * s.axis[0] + R[7] * s.axis[1] + R[8] * s.axis[2]);
    Joint jt;
    jt.name = s.name;
    jt.type = s.type;
    jt.axis = s.type == JointType::revolute ? kin::line_bivector(p, n) : kin::line_at_infinity(n);
    jt.home_frame = W;
    jt.lower = s.lower;
    jt.upper = s.upper;
    jt.mimic = s.mimic;
    jt.multiplier = s.multiplier;
    jt.offset = s.offset;
    joints.push_back(std::move(jt));
  }
  return Chain(std::move(joints), W * tip_offset, std::move(base_name), std::move(tip_name));
}

}  // namespace cgakin
