// Python bindings of the geometry layer (entities, decomposition, meets, distances, versors).
// The Python-level API (result classes, docstrings) is python/cgakin/geometry.py.
#include <cmath>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bind.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/incidence.hpp"
#include "cgakin/geometry/versors.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using cgakin::Multivector;
using Eigen::Vector3d;
using namespace cgakin::py_util;

namespace {

Vector3d vec3(const py::handle& obj, const std::string& what) {
  darray a = to_darray(obj, what.c_str());
  if (a.ndim() != 1 || a.shape(0) != 3) throw std::invalid_argument(what + ": expected shape (3,), got " + shape_str(a));
  check_finite(a, what.c_str());
  return {a.data()[0], a.data()[1], a.data()[2]};
}

py::array_t<double> arr(const Vector3d& v) {
  py::array_t<double> a(3);
  std::copy(v.data(), v.data() + 3, a.mutable_data());
  return a;
}

cgakin::Form form_of(const std::string& f) {
  if (f == "ipns") return cgakin::Form::ipns;
  if (f == "opns") return cgakin::Form::opns;
  throw std::invalid_argument("form must be 'ipns' (plain symbols) or 'opns' (starred symbols), got '" + f + "'");
}

py::dict decomposition_dict(const cgakin::Decomposition& d) {
  py::dict r;
  r["kind"] = cgakin::kind_name(d.kind);
  r["family"] = cgakin::family_name(d.family);
  r["center"] = arr(d.center);
  r["radius"] = d.radius;
  r["radius2"] = d.radius2;
  r["normal"] = arr(d.normal);
  r["distance"] = d.distance;
  r["direction"] = arr(d.direction);
  r["moment"] = arr(d.moment);
  r["location"] = arr(d.location);
  py::array_t<double> pts({2, 3});
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) pts.mutable_at(i, k) = d.points[i][k];
  r["points"] = pts;
  r["weight"] = d.weight;
  return r;
}

py::tuple meet_tuple(const cgakin::Meet& m) {
  return py::make_tuple(m.blade, cgakin::verdict_name(m.verdict), cgakin::kind_name(m.kind), m.distance);
}

cgakin::Motor to_motor(const Multivector& M) { return cgakin::Motor::from_multivector(M); }

py::array_t<double> mat4(const Eigen::Matrix4d& T, double* out = nullptr) {
  py::array_t<double> a({4, 4});
  double* o = out ? out : a.mutable_data();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) o[4 * i + j] = T(i, j);
  return a;
}

}  // namespace

void wrap_geometry(py::module_& m) {
  // ---------------------------------------------------------------- constructors
  m.def("point", [](const py::object& x) { return cgakin::point(vec3(x, "point: x")); }, py::arg("x"),
        "Conformal point x + 1/2 x^2 einf + e0 (eq 9).");
  m.def("sphere", [](const py::object& c, double r) { return cgakin::sphere(vec3(c, "sphere: center"), r); },
        py::arg("center"), py::arg("radius"), "IPNS sphere s = c - 1/2 r^2 einf (eq 15).");
  m.def("sphere_r2", [](const py::object& c, double r2) { return cgakin::sphere_r2(vec3(c, "sphere_r2: center"), r2); },
        py::arg("center"), py::arg("radius2"), "IPNS sphere of signed squared radius (r2 < 0: imaginary).");
  m.def("plane", [](const py::object& n, double d) { return cgakin::plane(vec3(n, "plane: normal"), d); },
        py::arg("normal"), py::arg("distance"), "IPNS plane n + d einf: the points with n . x = d (n normalized).");
  m.def("plane_at", [](const py::object& p, const py::object& n) { return cgakin::plane_at(vec3(p, "plane_at: p"), vec3(n, "plane_at: normal")); },
        py::arg("p"), py::arg("normal"), "IPNS plane through p with the given normal.");
  m.def("line", [](const py::object& p, const py::object& u) { return cgakin::line(vec3(p, "line: p"), vec3(u, "line: direction")); },
        py::arg("p"), py::arg("direction"), "IPNS line through p along direction (Table I); exp(-theta/2 L) turns right-handed.");
  m.def("circle", [](const py::object& c, const py::object& n, double r) {
          return cgakin::circle(vec3(c, "circle: center"), vec3(n, "circle: normal"), r); },
        py::arg("center"), py::arg("normal"), py::arg("radius"), "IPNS circle z = s ^ pi (eqs 24, 75).");
  m.def("circle_r2", [](const py::object& c, const py::object& n, double r2) {
          return cgakin::circle_r2(vec3(c, "circle_r2: center"), vec3(n, "circle_r2: normal"), r2); },
        py::arg("center"), py::arg("normal"), py::arg("radius2"), "IPNS circle of signed squared radius.");
  m.def("point_pair", [](const py::object& a, const py::object& b) { return cgakin::point_pair(vec3(a, "point_pair: a"), vec3(b, "point_pair: b")); },
        py::arg("a"), py::arg("b"), "IPNS point pair (a trivector, Table I).");
  m.def("sphere_through", [](const py::object& a, const py::object& b, const py::object& c, const py::object& d) {
          return cgakin::sphere_through(vec3(a, "sphere_through: a"), vec3(b, "sphere_through: b"), vec3(c, "sphere_through: c"), vec3(d, "sphere_through: d")); },
        py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), "s* = a ^ b ^ c ^ d (eq 21); ValueError if coplanar.");
  m.def("plane_through", [](const py::object& a, const py::object& b, const py::object& c) {
          return cgakin::plane_through(vec3(a, "plane_through: a"), vec3(b, "plane_through: b"), vec3(c, "plane_through: c")); },
        py::arg("a"), py::arg("b"), py::arg("c"), "pi* = a ^ b ^ c ^ einf (eq 22); ValueError if collinear.");
  m.def("circle_through", [](const py::object& a, const py::object& b, const py::object& c) {
          return cgakin::circle_through(vec3(a, "circle_through: a"), vec3(b, "circle_through: b"), vec3(c, "circle_through: c")); },
        py::arg("a"), py::arg("b"), py::arg("c"), "z* = a ^ b ^ c (eq 26); ValueError if collinear.");
  m.def("line_through", [](const py::object& a, const py::object& b) {
          return cgakin::line_through(vec3(a, "line_through: a"), vec3(b, "line_through: b")); },
        py::arg("a"), py::arg("b"), "L* = a ^ b ^ einf (eq 27); ValueError if a == b.");
  m.def("point_pair_through", [](const py::object& a, const py::object& b) {
          return cgakin::point_pair_through(vec3(a, "point_pair_through: a"), vec3(b, "point_pair_through: b")); },
        py::arg("a"), py::arg("b"), "PP* = a ^ b (Table I); ValueError if a == b.");
  m.def("to_opns", &cgakin::to_opns, py::arg("X"), "Starred form X* = X I^-1 (dual).");
  m.def("to_ipns", &cgakin::to_ipns, py::arg("Xs"), "Plain form X = X* I (undual).");

  // ---------------------------------------------------------------- decomposition, incidence
  m.def("_decompose", [](const Multivector& X, const std::string& form) {
          return decomposition_dict(cgakin::decompose(X, form_of(form))); }, py::arg("X"), py::arg("form") = "ipns");
  m.def("_entity_length_scale", &cgakin::entity_length_scale, py::arg("X"),
        "Length scale of a blade (decompose.hpp): 0 if it has none.");
  m.def("_scale_lengths", [](const Multivector& X, double s) {
          if (!(s > 0.0) || !std::isfinite(s)) throw std::invalid_argument("scale_lengths: s must be positive and finite, got " + std::to_string(s));
          return cgakin::scale_lengths(X, s); }, py::arg("X"), py::arg("s"), "The dilation x -> s x of a blade (outermorphism).");
  m.def("_meet", [](const Multivector& A, const Multivector& B) { return meet_tuple(cgakin::meet(A, B)); });
  m.def("_meet3", [](const Multivector& A, const Multivector& B, const Multivector& C) { return meet_tuple(cgakin::meet(A, B, C)); });
  m.def("join", [](const Multivector& A, const Multivector& B) {
          // entities are blades of one grade; a mixed-grade argument was joined silently
          for (const Multivector* X : {&A, &B}) {
            const unsigned g = X->grades();
            if (g == 0 || (g & (g - 1)) != 0)
              throw std::invalid_argument(std::string("join: ") + (X == &A ? "A" : "B") +
                                          " is not an entity of one grade (grades mask " + std::to_string(g) + ")");
          }
          return cgakin::join(A, B); }, py::arg("A"), py::arg("B"), "Join of OPNS entities: A ^ B (ValueError if zero).");
  m.def("sphere_of", [](const Multivector& X, const std::string& form) { return cgakin::sphere_of(X, form_of(form)); },
        py::arg("X"), py::arg("form") = "ipns", "Sphere of a circle / point pair: s = z pi^-1 (32), z*/(z* ^ einf) (162).");
  m.def("point_distance", [](const py::object& a, const py::object& b) {
          if (py::isinstance<Multivector>(a) && py::isinstance<Multivector>(b))
            return cgakin::point_distance(py::cast<const Multivector&>(a), py::cast<const Multivector&>(b));
          return (vec3(a, "point_distance: a") - vec3(b, "point_distance: b")).norm(); },
        py::arg("a"), py::arg("b"), "|a - b| of two points (conformal points or (3,) arrays).");
  m.def("point_plane_distance", [](const py::object& x, const Multivector& pi) {
          return cgakin::point_plane_distance(vec3(x, "point_plane_distance: x"), pi); }, py::arg("x"), py::arg("plane"),
        "Signed distance n . x - d of x from the IPNS plane.");
  m.def("point_line_distance", [](const py::object& x, const Multivector& L) {
          return cgakin::point_line_distance(vec3(x, "point_line_distance: x"), L); }, py::arg("x"), py::arg("line"),
        "Distance (>= 0) of the point x (3,) from the IPNS line; ValueError if line is not a line.");
  m.def("point_sphere_distance", [](const py::object& x, const Multivector& s) {
          return cgakin::point_sphere_distance(vec3(x, "point_sphere_distance: x"), s); }, py::arg("x"), py::arg("sphere"),
        "Signed distance |x - c| - r from the surface of a real IPNS sphere.");
  m.def("support_point", [](const Multivector& F) { return arr(cgakin::support_point(F)); }, py::arg("flat"),
        "Point of an IPNS line or plane nearest the origin (eqs 45-46).");
  m.def("directed_distance", [](const Multivector& F, const py::object& x) {
          return arr(cgakin::directed_distance(F, vec3(x, "directed_distance: x"))); }, py::arg("flat"), py::arg("x"),
        "Vector from the IPNS flat to x, perpendicular to it (eq 47).");
  m.def("_closest_points", [](const Multivector& L1, const Multivector& L2) {
          const cgakin::LineClosestPoints c = cgakin::closest_points(L1, L2);
          return py::make_tuple(arr(c.p1), arr(c.p2), c.distance, c.parallel); });

  // ---------------------------------------------------------------- versors
  m.def("reflection", &cgakin::reflection, py::arg("plane"), "Reflection versor of an IPNS plane (eqs 50-51); use V >> X.");
  m.def("translator", [](const py::object& t) { return cgakin::translator(vec3(t, "translator: t")).to_multivector(); },
        py::arg("t"), "T = exp(-1/2 t einf) = 1 - 1/2 t einf, translating by +t (eq 53, sign corrected).");
  m.def("rotor", [](const py::object& axis, double angle) { return cgakin::rotor(vec3(axis, "rotor: axis"), angle).to_multivector(); },
        py::arg("axis"), py::arg("angle"), "R = exp(-angle/2 u I_E), right-handed about the axis through the origin (eq 55).");
  m.def("motor", [](const Multivector& L, double angle) { return cgakin::motor(L, angle).to_multivector(); },
        py::arg("line"), py::arg("angle"), "M = exp(-angle/2 L) about an IPNS line (eqs 56-57).");
  m.def("motor", [](const py::object& p, const py::object& u, double angle) {
          return cgakin::motor(vec3(p, "motor: p"), vec3(u, "motor: direction"), angle).to_multivector(); },
        py::arg("p"), py::arg("direction"), py::arg("angle"), "Motor about the line through p along direction.");
  m.def("screw", [](const Multivector& L, double angle, double translation) {
          return cgakin::screw(L, angle, translation).to_multivector(); }, py::arg("line"), py::arg("angle"), py::arg("translation"),
        "Screw motion: rotation about the line and translation along it.");
  m.def("dilator", [](double k) { return cgakin::dilator(k); }, py::arg("factor"),
        "D = exp(-1/2 ln(factor) E), scaling about the origin (eqs 119-120).");
  m.def("dilator", [](const py::object& c, double k) { return cgakin::dilator(vec3(c, "dilator: center"), k); },
        py::arg("center"), py::arg("factor"), "Dilator about a centre.");
  m.def("motor_product", [](const std::vector<Multivector>& Ms) {
          std::vector<cgakin::Motor> v;
          for (const auto& M : Ms) {
            if (!(M.max_abs() > 0)) throw std::invalid_argument("motor_product: a motor is zero (expected unit motors)");
            v.push_back(to_motor(M));
          }
          return cgakin::motor_product(v).to_multivector(); }, py::arg("motors"), "M1 M2 ... Mn (eq 58).");
  m.def("motor_to_matrix", [](const py::object& obj) -> py::array_t<double> {
          if (py::isinstance<Multivector>(obj)) return mat4(cgakin::motor_to_matrix(to_motor(py::cast<const Multivector&>(obj))));
          darray X = to_darray(obj, "motor_to_matrix");
          const py::ssize_t n = item_or_batch(X, 32, "motor_to_matrix: motors");
          check_finite(X, "motor_to_matrix: motors");
          const py::ssize_t rows = n < 0 ? 1 : n;
          py::array_t<double> out = n < 0 ? py::array_t<double>({4, 4}) : py::array_t<double>({n, py::ssize_t(4), py::ssize_t(4)});
          double* o = out.mutable_data();
          for (py::ssize_t i = 0; i < rows; ++i)
            mat4(cgakin::motor_to_matrix(to_motor(Multivector::from_array(X.data() + 32 * i))), o + 16 * i);
          return out; }, py::arg("M"),
        "4x4 homogeneous matrix [R t; 0 1] of a unit motor; a (N,32) array of motors gives (N,4,4).");
  m.def("matrix_to_motor", [](const py::object& obj) -> py::object {
          darray T = to_darray(obj, "matrix_to_motor");
          check_finite(T, "matrix_to_motor: T");
          const bool single = T.ndim() == 2 && T.shape(0) == 4 && T.shape(1) == 4;
          if (!single && !(T.ndim() == 3 && T.shape(1) == 4 && T.shape(2) == 4))
            throw std::invalid_argument("matrix_to_motor: expected shape (4,4) or (N,4,4), got " + shape_str(T));
          auto one = [](const double* p) {
            Eigen::Matrix4d M;
            for (int i = 0; i < 4; ++i)
              for (int j = 0; j < 4; ++j) M(i, j) = p[4 * i + j];
            return cgakin::matrix_to_motor(M).to_multivector();
          };
          if (single) return py::cast(one(T.data()));
          const py::ssize_t n = T.shape(0);
          py::array_t<double> out({n, py::ssize_t(32)});
          double* o = out.mutable_data();
          for (py::ssize_t i = 0; i < n; ++i) {
            const Multivector M = one(T.data() + 16 * i);
            std::copy(M.data(), M.data() + 32, o + 32 * i);
          }
          return std::move(out); }, py::arg("T"),
        "Motor of a homogeneous matrix (4,4) -> Multivector; (N,4,4) -> (N,32) coefficients.");
  m.def("motor_to_rt", [](const Multivector& M) {
          Eigen::Matrix3d R;
          Eigen::Vector3d t;
          cgakin::motor_to_rt(to_motor(M), R, t);
          py::array_t<double> Ra({3, 3});
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Ra.mutable_at(i, j) = R(i, j);
          return py::make_tuple(Ra, arr(t)); }, py::arg("M"),
        "(R (3,3), t (3,)) of a unit motor: x' = R x + t.");
  m.def("rt_to_motor", [](const py::object& Robj, const py::object& tobj) {
          darray Ra = to_darray(Robj, "rt_to_motor: R");
          if (Ra.ndim() != 2 || Ra.shape(0) != 3 || Ra.shape(1) != 3)
            throw std::invalid_argument("rt_to_motor: expected R of shape (3,3), got " + shape_str(Ra));
          check_finite(Ra, "rt_to_motor: R");
          Eigen::Matrix3d R;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) R(i, j) = Ra.at(i, j);
          return cgakin::rt_to_motor(R, vec3(tobj, "rt_to_motor: t")).to_multivector(); },
        py::arg("R"), py::arg("t"), "The unit motor of a rotation matrix R and a translation t.");
  m.def("_motor_screw", [](const Multivector& M) {
          const cgakin::Screw s = cgakin::motor_screw(to_motor(M));
          return py::make_tuple(s.axis, arr(s.point), arr(s.direction), s.angle, s.translation, s.pitch); });
}
