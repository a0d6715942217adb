// Python bindings of the algebra layer: cgakin.Multivector, basis blades, exp/log, up/down.
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "bind.hpp"
#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using cgakin::Multivector;
using namespace cgakin::py_util;

namespace {

double checked_scalar(double s) {
  if (!std::isfinite(s)) throw std::invalid_argument("scalar operand is not finite: " + std::to_string(s));
  return s;
}

Multivector from_any(const py::handle& obj) {
  if (py::isinstance<py::dict>(obj)) {
    Multivector X;
    for (auto item : py::reinterpret_borrow<py::dict>(obj)) {
      const int k = cgakin::blade_index(py::cast<std::string>(item.first));
      X[k] += checked_scalar(py::cast<double>(item.second));
    }
    return X;
  }
  if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj)) return Multivector(checked_scalar(py::cast<double>(obj)));
  darray a = to_darray(obj, "Multivector");
  if (a.ndim() != 1 || a.shape(0) != 32)
    throw std::invalid_argument("Multivector: expected 32 coefficients of shape (32,), got " + shape_str(a));
  return Multivector::from_array(a.data());
}

std::string repr(const Multivector& X) {
  std::string s = "Multivector({";
  bool first = true;
  char buf[40];
  for (int k = 0; k < 32; ++k) {
    if (X[k] == 0.0) continue;
    std::snprintf(buf, sizeof buf, "%.17g", X[k]);
    s += (first ? "'" : ", '") + cgakin::blade_name(k) + "': " + buf;
    first = false;
  }
  return s + "})";
}

py::array_t<double> coeffs_array(const Multivector& X) {
  py::array_t<double> a(32);
  std::copy(X.data(), X.data() + 32, a.mutable_data());
  return a;
}

}  // namespace

void wrap_algebra(py::module_& m) {
  py::class_<Multivector> mv(m, "Multivector", R"doc(
A multivector of the conformal geometric algebra G(4,1) (paper section 2).

Coefficients are stored in bitmask order over the null basis
(e1, e2, e3, e0, einf): coefficient k belongs to the outer product of the
vectors whose bits are set in k, factors ascending (index 3 = e12, 8 = e0,
16 = einf, 17 = e1 ^ einf, 24 = e0 ^ einf = -E).  Blade names: factors 1, 2, 3,
o (e0), i (einf): '1', 'e1', 'e2', 'e3', 'eo', 'ei', 'e12', 'e1o', 'e1i', ...,
'e123oi' ('e0' and 'einf' are accepted too).  Every coefficient is homogeneous
in length, so entities far from the origin keep full relative precision.
to_orthonormal() / from_orthonormal() give the coefficients over
(e1, e2, e3, e+, e-) for oracles written in that basis.

Operators
    a * b    geometric product
    a ^ b    outer product
    a | b    left contraction (the paper's inner product ".")
    a & b    regressive product (meet of outer-product-form blades)
    ~a       reverse
    V >> X   versor action: V X V^-1 (even V) or V X^ V^-1 (odd V)
    + - /    with multivectors and scalars (a / b = a * b.inv())
    ==       exact equality; use a.isclose(b) or cgakin.allclose for tolerance

Python binds ^ | & looser than + - and ==: write parentheses, (a ^ b) + c.

Multivector() is zero, Multivector(2.5) a scalar, Multivector({'e12': 3}) from
blade names, Multivector(array of 32) from coefficients.
)doc");
  mv.def(py::init<>())
      .def(py::init([](const py::object& o) { return from_any(o); }), py::arg("value"))
      .def_static("from_array", [](const py::object& o) { return from_any(o); }, py::arg("coefficients"),
                  "From 32 coefficients in bitmask order over the null basis (docs/design.md section 2).")
      .def_static("from_orthonormal", [](const py::object& o) {
            darray a = to_darray(o, "Multivector.from_orthonormal");
            if (a.ndim() != 1 || a.shape(0) != 32)
              throw std::invalid_argument("Multivector.from_orthonormal: expected 32 coefficients of shape (32,), got " +
                                          shape_str(a));
            return cgakin::from_orthonormal(a.data()); }, py::arg("coefficients"),
          "From 32 coefficients in bitmask order over the orthonormal basis (e1, e2, e3, e+, e-), "
          "e.g. from kingdon's Algebra(4, 1).")
      .def("to_orthonormal", [](const Multivector& X) {
            py::array_t<double> a(32);
            cgakin::to_orthonormal(X, a.mutable_data());
            return a; },
          "The 32 coefficients in bitmask order over the orthonormal basis (e1, e2, e3, e+, e-), a new (32,) array.")
      .def_static("blade", [](const std::string& name) { return Multivector::basis_blade(cgakin::blade_index(name)); },
                  py::arg("name"), "The unit blade of the given name, e.g. Multivector.blade('e12').")
      .def("to_array", &coeffs_array, "The 32 coefficients in bitmask order (null basis), a new (32,) array.")
      .def("grade", &Multivector::grade, py::arg("k"), "Grade projection <X>_k.")
      .def("grades", [](const Multivector& X, double tol) {
            std::vector<int> g;
            const unsigned mask = X.grades(tol);
            for (int k = 0; k <= 5; ++k) if (mask >> k & 1) g.push_back(k);
            return g; }, py::arg("tol") = 0.0, "Sorted list of the grades present (coefficients above tol).")
      .def("scalar", &Multivector::scalar, "<X>_0")
      .def("reverse", &Multivector::reverse, "Reverse ~X: a blade of grade g is multiplied by (-1)^(g(g-1)/2). Same as ~X.")
      .def("__invert__", &Multivector::reverse)
      .def("involute", &Multivector::involute, "Grade involution.")
      .def("conjugate", &Multivector::conjugate, "Clifford conjugate.")
      .def("dual", &Multivector::dual, "X* = X I^-1 (eq 18-19).")
      .def("undual", &Multivector::undual, "X I, the inverse of dual().")
      .def("norm", &Multivector::norm, "Magnitude sqrt(|<X ~X>_0|), a float (zero for a null vector).")
      .def("norm2", &Multivector::norm2, "<X ~X>_0 (signed)")
      .def("inv", &Multivector::inverse, "Inverse; ValueError if X is not invertible (e.g. a null vector).")
      .def("exp", [](const Multivector& B) { return cgakin::exp(B); }, "exp of a bivector, in closed form.")
      .def("log", [](const Multivector& M) { return cgakin::log_motor(M); }, "log of a unit rigid motor.")
      .def("lc", [](const Multivector& a, const Multivector& b) { return a | b; }, "Left contraction.")
      .def("rc", &cgakin::right_contraction, "Right contraction.")
      .def("sp", &cgakin::scalar_product, "Scalar product <a b>_0.")
      .def("regressive", &cgakin::regressive, "Regressive product undual(dual(a) ^ dual(b)).")
      .def("isclose", [](const Multivector& a, const Multivector& b, double rtol, double atol) {
            return cgakin::isclose(a, b, rtol, atol); }, py::arg("other"), py::arg("rtol") = 1e-9, py::arg("atol") = 1e-12,
          "True if |a_k - b_k| <= atol + rtol * max(max|a_k|, max|b_k|) for all 32 coefficients.")
      .def("__getitem__", [](const Multivector& X, const py::object& key) {
            if (py::isinstance<py::str>(key)) return X[cgakin::blade_index(py::cast<std::string>(key))];
            const long k = py::cast<long>(key);
            if (k < 0 || k >= 32) throw py::index_error("blade index must be in [0, 32), got " + std::to_string(k));
            return X[static_cast<int>(k)]; })
      .def("__len__", [](const Multivector&) { return 32; })
      .def("__str__", [](const Multivector& X) { return X.str(); })
      .def("__repr__", &repr)
      // products: the Multivector overload first (fastest dispatch), then scalars
      .def("__mul__", [](const Multivector& a, const Multivector& b) { return a * b; }, py::is_operator())
      .def("__mul__", [](const Multivector& a, double s) { return a * checked_scalar(s); }, py::is_operator())
      .def("__rmul__", [](const Multivector& a, double s) { return checked_scalar(s) * a; }, py::is_operator())
      .def("__xor__", [](const Multivector& a, const Multivector& b) { return a ^ b; }, py::is_operator())
      .def("__xor__", [](const Multivector& a, double s) { return a * checked_scalar(s); }, py::is_operator())
      .def("__rxor__", [](const Multivector& a, double s) { return checked_scalar(s) * a; }, py::is_operator())
      .def("__or__", [](const Multivector& a, const Multivector& b) { return a | b; }, py::is_operator())
      .def("__or__", [](const Multivector& a, double s) { return a | Multivector(checked_scalar(s)); }, py::is_operator())
      .def("__ror__", [](const Multivector& a, double s) { return Multivector(checked_scalar(s)) | a; }, py::is_operator())
      .def("__and__", [](const Multivector& a, const Multivector& b) { return cgakin::regressive(a, b); }, py::is_operator())
      .def("__rshift__", [](const Multivector& V, const Multivector& X) { return cgakin::apply(V, X); }, py::is_operator())
      .def("__add__", [](const Multivector& a, const Multivector& b) { return a + b; }, py::is_operator())
      .def("__add__", [](const Multivector& a, double s) { return a + checked_scalar(s); }, py::is_operator())
      .def("__radd__", [](const Multivector& a, double s) { return checked_scalar(s) + a; }, py::is_operator())
      .def("__sub__", [](const Multivector& a, const Multivector& b) { return a - b; }, py::is_operator())
      .def("__sub__", [](const Multivector& a, double s) { return a - checked_scalar(s); }, py::is_operator())
      .def("__rsub__", [](const Multivector& a, double s) { return checked_scalar(s) - a; }, py::is_operator())
      .def("__neg__", [](const Multivector& a) { return -a; })
      .def("__pos__", [](const Multivector& a) { return a; })
      .def("__truediv__", [](const Multivector& a, const Multivector& b) { return a / b; }, py::is_operator())
      .def("__truediv__", [](const Multivector& a, double s) { return a / s; }, py::is_operator())
      .def("__rtruediv__", [](const Multivector& a, double s) { return checked_scalar(s) * a.inverse(); }, py::is_operator())
      .def("__eq__", [](const Multivector& a, const Multivector& b) { return a == b; }, py::is_operator())
      .def("__eq__", [](const Multivector& a, double s) { return a == Multivector(s); }, py::is_operator())
      .def("__ne__", [](const Multivector& a, const Multivector& b) { return a != b; }, py::is_operator())
      .def("__ne__", [](const Multivector& a, double s) { return a != Multivector(s); }, py::is_operator())
      .def("__copy__", [](const Multivector& a) { return a; })
      .def("__deepcopy__", [](const Multivector& a, const py::object&) { return a; }, py::arg("memo"))
      // State (coefficients, "null"); a 1-tuple is a pickle of the former orthonormal storage.
      .def(py::pickle([](const Multivector& X) { return py::make_tuple(coeffs_array(X), "null"); },
                      [](const py::tuple& t) {
                        if (t.size() == 2 && py::cast<std::string>(t[1]) == "null") return from_any(t[0]);
                        if (t.size() != 1) throw std::invalid_argument("Multivector: bad pickle state");
                        darray a = to_darray(t[0], "Multivector pickle");
                        if (a.ndim() != 1 || a.shape(0) != 32)
                          throw std::invalid_argument("Multivector: bad pickle state of shape " + shape_str(a));
                        return cgakin::from_orthonormal(a.data());
                      }));
  mv.attr("__hash__") = py::none();
  // numpy scalars and arrays defer to Multivector's reflected operators
  // (np.float64(2) * X is a Multivector, not an object array).
  mv.attr("__array_ufunc__") = py::none();

  m.attr("scalar") = Multivector(1.0);
  m.attr("e1") = cgakin::basis::e1;
  m.attr("e2") = cgakin::basis::e2;
  m.attr("e3") = cgakin::basis::e3;
  m.attr("ep") = cgakin::basis::ep;
  m.attr("em") = cgakin::basis::em;
  m.attr("e0") = cgakin::basis::e0;
  m.attr("einf") = cgakin::basis::einf;
  m.attr("E") = cgakin::basis::E;
  m.attr("I") = cgakin::basis::I;

  m.def("blade_name", &cgakin::blade_name, py::arg("index"),
        "Name of the blade with bitmask index 0..31: '1', 'e1', 'e12', 'eo', 'e1i', 'e123oi', ... (o = e0, i = einf). "
        "ValueError outside [0, 32).");
  m.def("blade_index", &cgakin::blade_index, py::arg("name"),
        "Bitmask index (0..31) of a blade name, the inverse of blade_name. ValueError for an unknown name.");
  m.def("exp", [](const Multivector& B) { return cgakin::exp(B); }, py::arg("B"),
        "exp(B) of a bivector in closed form (rotations, translations, dilations and mixes).");
  m.def("log_motor", &cgakin::log_motor, py::arg("M"), "log of a unit rigid motor: exp(log_motor(M)) == M.");
  m.def("apply", [](const Multivector& V, const Multivector& X) { return cgakin::apply(V, X); }, py::arg("V"), py::arg("X"), "Versor action V >> X.");
  m.def("allclose", [](const Multivector& a, const Multivector& b, double rtol, double atol) {
          // a NaN or negative tolerance answered False for equal arguments (a wrong answer, silently)
          if (!(std::isfinite(rtol) && rtol >= 0.0 && std::isfinite(atol) && atol >= 0.0))
            throw std::invalid_argument("allclose: expected finite tolerances >= 0, got rtol = " + std::to_string(rtol) +
                                        ", atol = " + std::to_string(atol));
          return cgakin::isclose(a, b, rtol, atol); }, py::arg("a"), py::arg("b"), py::arg("rtol") = 1e-9, py::arg("atol") = 1e-12,
        "True if |a_k - b_k| <= atol + rtol * max(max|a_k|, max|b_k|) for all 32 coefficients (a.isclose(b)).");

  m.def("up", [](const py::object& obj) -> py::object {
          darray x = to_darray(obj, "up");
          const py::ssize_t n = item_or_batch(x, 3, "up: points");
          check_finite(x, "up: points");
          const double* p = x.data();
          if (n < 0) return py::cast(cgakin::up(p[0], p[1], p[2]));
          py::array_t<double> out({n, py::ssize_t(32)});
          double* o = out.mutable_data();
          {
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < n; ++i) {
              const Multivector X = cgakin::up(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
              std::copy(X.data(), X.data() + 32, o + 32 * i);
            }
          }
          return std::move(out);
        }, py::arg("x"),
        "Conformal point x + 1/2 x^2 einf + e0 (eq 9).  x of shape (3,) gives a Multivector;\n"
        "(N,3) gives the (N,32) array of their coefficients.");
  m.def("down", [](const py::object& obj) -> py::array_t<double> {
          if (py::isinstance<Multivector>(obj)) {
            py::array_t<double> out(3);
            cgakin::down(py::cast<const Multivector&>(obj), out.mutable_data());
            return out;
          }
          darray X = to_darray(obj, "down");
          const py::ssize_t n = item_or_batch(X, 32, "down: conformal points");
          check_finite(X, "down: conformal points");
          const py::ssize_t rows = n < 0 ? 1 : n;
          py::array_t<double> out = n < 0 ? py::array_t<double>(3) : py::array_t<double>({n, py::ssize_t(3)});
          double* o = out.mutable_data();
          const double* p = X.data();
          for (py::ssize_t i = 0; i < rows; ++i) {
            Multivector Xi(Multivector::Coeffs{});
            std::copy(p + 32 * i, p + 32 * i + 32, Xi.data());
            cgakin::down(Xi, o + 3 * i);
          }
          return out;
        }, py::arg("X"),
        "Euclidean point of a conformal point (weight-normalized).  A Multivector or (32,) gives (3,);\n"
        "(N,32) gives (N,3).");
}
