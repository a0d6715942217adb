// URDF to Chain with tinyxml2 (kinematics/urdf.hpp).
#include "cgakin/kinematics/urdf.hpp"

#include <tinyxml2.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "cgakin/kinematics/frames.hpp"

namespace cgakin {

namespace {

struct UrdfJoint {
  std::string name, type, parent, child;
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0}, axis[3] = {1, 0, 0};
  double lower = -INFINITY, upper = INFINITY;
  std::string mimic;  // master joint name, "" = independent
  double multiplier = 1.0, offset = 0.0;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("URDF " + where + ": " + what);
}

/// Parse exactly three finite numbers from "x y z".
void parse3(const char* text, double out[3], const std::string& where, const char* attr) {
  const char* p = text;
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(v))
      fail(where, std::string("attribute ") + attr + "=\"" + text + "\" is not three finite numbers");
    out[i] = v;
    p = end;
  }
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
  if (*p) fail(where, std::string("attribute ") + attr + "=\"" + text + "\" has more than three numbers");
}

double parse1(const char* text, const std::string& where, const char* attr) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == text || (end && *end) || std::isnan(v))
    fail(where, std::string("attribute ") + attr + "=\"" + text + "\" is not a number");
  return v;
}

std::string required_attr(const tinyxml2::XMLElement* e, const char* attr, const std::string& where) {
  const char* v = e->Attribute(attr);
  if (!v || !*v) fail(where, std::string("missing attribute '") + attr + "' on <" + e->Name() + ">");
  return v;
}

UrdfJoint parse_joint(const tinyxml2::XMLElement* e) {
  UrdfJoint j;
  j.name = required_attr(e, "name", "<joint>");
  const std::string where = "joint '" + j.name + "'";
  j.type = required_attr(e, "type", where);
  static const char* known[] = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
  bool ok = false;
  for (const char* k : known) ok = ok || j.type == k;
  if (!ok)
    fail(where, "unknown joint type '" + j.type +
                    "' (expected revolute, continuous, prismatic, fixed, floating or planar)");
  const auto* parent = e->FirstChildElement("parent");
  const auto* child = e->FirstChildElement("child");
  if (!parent || !child) fail(where, "needs <parent link=...> and <child link=...>");
  j.parent = required_attr(parent, "link", where);
  j.child = required_attr(child, "link", where);
  if (const auto* o = e->FirstChildElement("origin")) {
    if (const char* v = o->Attribute("xyz")) parse3(v, j.xyz, where, "xyz");
    if (const char* v = o->Attribute("rpy")) parse3(v, j.rpy, where, "rpy");
  }
  if (const auto* a = e->FirstChildElement("axis")) {
    if (const char* v = a->Attribute("xyz")) parse3(v, j.axis, where, "axis xyz");
  }
  if (const auto* l = e->FirstChildElement("limit")) {
    if (j.type == "revolute" || j.type == "prismatic") {
      j.lower = l->Attribute("lower") ? parse1(l->Attribute("lower"), where, "lower") : 0.0;
      j.upper = l->Attribute("upper") ? parse1(l->Attribute("upper"), where, "upper") : 0.0;
      if (j.lower > j.upper)
        fail(where, "limit lower = " + std::to_string(j.lower) + " exceeds upper = " + std::to_string(j.upper));
    }
  }
  if (const auto* m = e->FirstChildElement("mimic")) {
    j.mimic = required_attr(m, "joint", where + " <mimic>");
    if (const char* v = m->Attribute("multiplier")) j.multiplier = parse1(v, where, "mimic multiplier");
    if (const char* v = m->Attribute("offset")) j.offset = parse1(v, where, "mimic offset");
    if (!std::isfinite(j.multiplier) || !std::isfinite(j.offset))
      fail(where, "mimic multiplier and offset must be finite");
  }
  return j;
}

Chain build(const tinyxml2::XMLDocument& doc, const std::string& source, const std::string& tip_in,
            const std::string& base_in) {
  const auto* robot = doc.FirstChildElement("robot");
  if (!robot) fail(source, "no <robot> root element");
  std::vector<std::string> links;
  std::map<std::string, std::size_t> link_index;
  for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const std::string name = required_attr(e, "name", "<link>");
    if (link_index.count(name)) fail(source, "link '" + name + "' is declared twice");
    link_index[name] = links.size();
    links.push_back(name);
  }
  if (links.empty()) fail(source, "has no <link>");
  std::vector<UrdfJoint> joints;
  std::map<std::string, std::size_t> parent_joint;  // child link -> joint index
  std::map<std::string, int> joint_names;
  for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    UrdfJoint j = parse_joint(e);
    if (joint_names[j.name]++) fail(source, "joint '" + j.name + "' is declared twice");
    for (const std::string* l : {&j.parent, &j.child})
      if (!link_index.count(*l)) fail("joint '" + j.name + "'", "refers to undeclared link '" + *l + "'");
    if (j.parent == j.child) fail("joint '" + j.name + "'", "connects link '" + j.child + "' to itself (a loop)");
    auto it = parent_joint.find(j.child);
    if (it != parent_joint.end())
      fail(source, "link '" + j.child + "' has two parent joints ('" + joints[it->second].name + "' and '" + j.name +
                       "'): the URDF has a loop, only trees are supported");
    parent_joint[j.child] = joints.size();
    joints.push_back(std::move(j));
  }
  // Depth of every link from its root; a cycle (a component without a root)
  // shows up as a walk longer than the number of links.
  auto depth_of = [&](const std::string& link) {
    std::size_t d = 0;
    std::string cur = link;
    for (auto it = parent_joint.find(cur); it != parent_joint.end(); it = parent_joint.find(cur)) {
      cur = joints[it->second].parent;
      if (++d > links.size()) fail(source, "the joints form a loop through link '" + link + "'");
    }
    return d;
  };
  std::vector<std::string> roots;
  for (const auto& l : links) {
    depth_of(l);
    if (!parent_joint.count(l)) roots.push_back(l);
  }
  std::string base = base_in;
  if (base.empty()) {
    if (roots.size() != 1)
      fail(source, "expected one root link, found " + std::to_string(roots.size()) + "; pass base= explicitly");
    base = roots[0];
  } else if (!link_index.count(base)) {
    fail(source, "base link '" + base + "' does not exist");
  }
  std::string tip = tip_in;
  if (tip.empty()) {
    std::size_t best = 0;
    tip = base;
    for (const auto& l : links) {
      // only links below base count
      std::size_t d = 0;
      bool below = false;
      std::string cur = l;
      while (true) {
        if (cur == base) { below = true; break; }
        auto it = parent_joint.find(cur);
        if (it == parent_joint.end()) break;
        cur = joints[it->second].parent;
        ++d;
      }
      if (below && d > best) best = d, tip = l;
    }
  } else if (!link_index.count(tip)) {
    fail(source, "tip link '" + tip + "' does not exist");
  }
  // Walk from tip up to base.
  std::vector<const UrdfJoint*> path;
  for (std::string cur = tip; cur != base;) {
    auto it = parent_joint.find(cur);
    if (it == parent_joint.end())
      fail(source, "no path from base link '" + base + "' to tip link '" + tip + "' (tip is not below base)");
    path.push_back(&joints[it->second]);
    cur = joints[it->second].parent;
  }
  std::vector<JointSegment> segs;
  Motor pending;  // fixed transforms since the last moving joint
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const UrdfJoint& j = **it;
    const std::string where = "joint '" + j.name + "'";
    if (j.type == "floating" || j.type == "planar")
      fail(where, "type '" + j.type + "' is not supported (serial chains of revolute, continuous, prismatic and fixed joints)");
    pending = pending * kin::motor_from_rpy_xyz(Eigen::Vector3d(j.rpy[0], j.rpy[1], j.rpy[2]),
                                                  Eigen::Vector3d(j.xyz[0], j.xyz[1], j.xyz[2]));
    if (j.type == "fixed") continue;
    if (!j.mimic.empty()) {
      bool found = false;
      for (const UrdfJoint& m : joints) found = found || m.name == j.mimic;
      if (!found) fail(where, "mimics joint '" + j.mimic + "', which the URDF does not declare");
    }
    JointSegment s;
    s.name = j.name;
    s.type = j.type == "prismatic" ? JointType::prismatic : JointType::revolute;
    s.origin = pending;
    pending = Motor{};
    const Eigen::Vector3d axis(j.axis[0], j.axis[1], j.axis[2]);
    const double an = axis.norm();
    if (an < 1e-12) fail(where, "axis is zero");
    s.axis = axis / an;
    s.lower = j.lower;
    s.upper = j.upper;
    s.mimic = j.mimic;
    s.multiplier = j.multiplier;
    s.offset = j.offset;
    segs.push_back(std::move(s));
  }
  return chain_from_segments(segs, pending, base, tip);
}

}  // namespace

Chain chain_from_urdf_file(const std::string& path, const std::string& tip, const std::string& base) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND || err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED)
    throw std::invalid_argument("URDF file not found or not readable: '" + path + "'");
  if (err != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument("URDF file '" + path + "' is not well-formed XML: " +
                                (doc.ErrorStr() ? std::string(doc.ErrorStr()) : std::string("unknown error")));
  return build(doc, "'" + path + "'", tip, base);
}

Chain chain_from_urdf_string(const std::string& xml, const std::string& tip, const std::string& base) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument(std::string("URDF string is not well-formed XML: ") +
                                (doc.ErrorStr() ? doc.ErrorStr() : "unknown error"));
  return build(doc, "string", tip, base);
}

}  // namespace cgakin
