// Python bindings of the kinematics layer: cgakin.kinematics.Chain, IkResult.
//
// Shapes (docs/design.md section 2): q (dof,) or (N,dof); poses (4,4) / (N,4,4);
// Jacobians (6,dof) / (N,6,dof), rows [linear; angular] in world axes at the
// tip (Pinocchio's LOCAL_WORLD_ALIGNED).  Single calls use a thread_local
// ChainData and allocate only their result; batch calls release the GIL and
// split across two threads when N is large.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bind.hpp"
#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/kinematics/batch.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/dh.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {
inline bool accept_any(PyObject*) { return true; }

// A joint vector argument: any Python object, converted and checked by to_darray (which
// rejects complex, string and object dtypes instead of casting them as py::array_t<double>
// would), but shown to the stub generator as a float64 array-like rather than typing.Any.
class JointArray : public py::object {
 public:
  PYBIND11_OBJECT_DEFAULT(JointArray, py::object, accept_any)
};
}  // namespace

namespace pybind11::detail {
template <>
struct handle_type_name<JointArray> {
  static constexpr auto name = const_name("typing.Annotated[numpy.typing.ArrayLike, numpy.float64]");
};
}  // namespace pybind11::detail

namespace {

using ChainPtr = std::shared_ptr<Chain>;  // Chain has only const members: immutable anyway

ChainData& local_data(const Chain& c) {
  thread_local ChainData data;
  data.resize(c);  // no allocation once the largest chain has been seen
  return data;
}

/// Checked joint vector(s): returns N (-1 for a single q of shape (dof,)).
py::ssize_t joint_batch(const Chain& c, const darray& q, const char* what = "q") {
  const py::ssize_t n = static_cast<py::ssize_t>(c.dof());
  if (q.ndim() == 1 && q.shape(0) == n) {
  } else if (q.ndim() == 2 && q.shape(1) == n) {
  } else {
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(n) + ",) or (N," +
                                std::to_string(n) + ") for dof = " + std::to_string(n) + ", got " + shape_str(q));
  }
  check_finite(q, what);
  return q.ndim() == 1 ? -1 : q.shape(0);
}

/// Run f(begin, end) over the rows [0, N) without the GIL: on two threads
/// (halves) if N is large, else at once.
template <class F>
void parallel_ranges(py::ssize_t N, F f) {
  py::gil_scoped_release release;
  const std::size_t n = static_cast<std::size_t>(N);
  if (N < 2048 || std::thread::hardware_concurrency() < 2) {
    f(std::size_t(0), n);
    return;
  }
  std::thread t([&] { f(n / 2, n); });
  f(std::size_t(0), n / 2);
  t.join();
}

// The single-call fast path talks to numpy's C API through pybind11's npy_api
// (as pybind11 itself does): the per-call cost of array_t conversion and
// construction would otherwise exceed the kinematics itself (docs/benchmarks.md, Python benchmarks).
PyObject* double_descr() {
  static PyObject* d = py::detail::npy_api::get().PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  return d;
}

/// A new uninitialized C-contiguous float64 array.
py::object new_array(int nd, const Py_intptr_t* dims, double** data) {
  auto& api = py::detail::npy_api::get();
  PyObject* descr = double_descr();
  Py_INCREF(descr);  // PyArray_NewFromDescr steals it
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, nd, dims, nullptr, nullptr, 0, nullptr);
  if (!a) throw py::error_already_set();
  *data = reinterpret_cast<double*>(py::detail::array_proxy(a)->data);
  return py::reinterpret_steal<py::object>(a);
}

/// If obj is an aligned C-contiguous float64 ndarray of exactly `shape`, its data; else nullptr
/// (a misaligned q takes the converting path, a misaligned out= is rejected: see darray).
double* exact_array(const py::handle& obj, int nd, const Py_intptr_t* shape, bool writeable) {
  auto& api = py::detail::npy_api::get();
  if (!api.PyArray_Check_(obj.ptr())) return nullptr;
  const auto* p = py::detail::array_proxy(obj.ptr());
  if (p->nd != nd || !(p->flags & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_)) return nullptr;
  if (!(p->flags & py::detail::npy_api::NPY_ARRAY_ALIGNED_)) return nullptr;
  if (writeable && !(p->flags & py::detail::npy_api::NPY_ARRAY_WRITEABLE_)) return nullptr;
  if (p->descr != double_descr() && !py::reinterpret_borrow<py::array>(obj).dtype().is(py::dtype::of<double>())) {
    if (!py::reinterpret_borrow<py::array>(obj).dtype().equal(py::dtype::of<double>())) return nullptr;
  }
  for (int i = 0; i < nd; ++i)
    if (p->dimensions[i] != shape[i]) return nullptr;
  return reinterpret_cast<double*>(p->data);
}

/// Fast path: q already a C-contiguous float64 array of shape (dof,) with
/// finite entries; otherwise nullptr (the slow path converts or raises).
const double* direct_q(const Chain& c, const py::handle& obj) {
  const Py_intptr_t n = static_cast<Py_intptr_t>(c.dof());
  const double* p = exact_array(obj, 1, &n, false);
  if (!p) return nullptr;
  for (std::size_t j = 0; j < c.dof(); ++j)
    if (!std::isfinite(p[j])) return nullptr;
  return p;
}

/// Optional out= array: C-contiguous writeable float64 of exactly the given shape.
double* out_array(const py::object& out, std::initializer_list<Py_intptr_t> shape) {
  if (out.is_none()) return nullptr;
  if (double* p = exact_array(out, static_cast<int>(shape.size()), shape.begin(), true)) return p;
  std::string want = "(";
  for (auto it = shape.begin(); it != shape.end(); ++it) want += (it == shape.begin() ? "" : ",") + std::to_string(*it);
  std::string got = py::isinstance<py::array>(out) ? shape_str(py::reinterpret_borrow<py::array>(out)) + " " +
                                                               py::str(py::reinterpret_borrow<py::array>(out).dtype()).cast<std::string>()
                                                         : std::string(py::str(py::type::handle_of(out)));
  const bool misaligned = py::isinstance<py::array>(out) &&
                          !(py::detail::array_proxy(out.ptr())->flags & py::detail::npy_api::NPY_ARRAY_ALIGNED_);
  if (misaligned) got += " (misaligned)";
  throw std::invalid_argument("out: expected a writeable aligned C-contiguous float64 array of shape " + want + "), got " + got);
}

py::object fk_single(const Chain& c, const JointArray& q, const py::object& out);
py::object jac_single(const Chain& c, const JointArray& q, const py::object& out);

/// A batch result: the caller's preallocated `out` (checked: writeable,
/// C-contiguous float64 of exactly `shape`) or a new array.  Reusing `out`
/// saves the page faults of a fresh result (docs/benchmarks.md, Kinematics).
py::object batch_result(const py::object& out, std::initializer_list<Py_intptr_t> shape, double*& data) {
  if ((data = out_array(out, shape))) return out;
  std::vector<py::ssize_t> dims(shape.begin(), shape.end());
  py::array_t<double> a(dims);
  data = a.mutable_data();
  return std::move(a);
}

py::object fk_impl(const Chain& c, const darray& q, const py::object& out = py::none()) {
  const py::ssize_t N = joint_batch(c, q);
  if (N < 0) {
    py::array_t<double> T({4, 4});
    kin::motor_to_matrix(tip_motor_unchecked(c, q.data()), T.mutable_data());
    return std::move(T);
  }
  double* Tp;
  py::object T = batch_result(out, {N, 4, 4}, Tp);
  const double* qp = q.data();
  // The SIMD kernels of kinematics/batch.hpp take whole ranges of rows.
  parallel_ranges(N, [&](std::size_t a, std::size_t b) { tip_poses_rows(c, qp, a, b, Tp); });
  return T;
}

py::object jac_impl(const Chain& c, const darray& q, const py::object& out = py::none()) {
  const py::ssize_t N = joint_batch(c, q);
  const py::ssize_t n = static_cast<py::ssize_t>(c.dof());
  if (N < 0) {
    py::array_t<double> J({py::ssize_t(6), n});
    ChainData& data = local_data(c);
    forward_unchecked(c, data, q.data());
    frame_jacobian(c, data, J.mutable_data());
    return std::move(J);
  }
  double* Jp;
  py::object J = batch_result(out, {N, 6, n}, Jp);
  const double* qp = q.data();
  parallel_ranges(N, [&](std::size_t a, std::size_t b) { frame_jacobians_rows(c, qp, a, b, Jp); });
  return J;
}

py::object fk_single(const Chain& c, const JointArray& q, const py::object& out) {
  const double* qp = direct_q(c, q);
  if (!qp) {
    if (!out.is_none()) {
      darray a = to_darray(q, "q");
      if (joint_batch(c, a) >= 0) throw std::invalid_argument("q: with out=, expected shape (" + std::to_string(c.dof()) + ",), got " + shape_str(a));
      kin::motor_to_matrix(tip_motor_unchecked(c, a.data()), out_array(out, {4, 4}));
      return out;
    }
    return fk_impl(c, to_darray(q, "q"));
  }
  if (double* T = out_array(out, {4, 4})) {
    kin::motor_to_matrix(tip_motor_unchecked(c, qp), T);
    return out;
  }
  static constexpr Py_intptr_t dims[2] = {4, 4};
  double* T;
  py::object result = new_array(2, dims, &T);
  kin::motor_to_matrix(tip_motor_unchecked(c, qp), T);
  return result;
}

py::object jac_single(const Chain& c, const JointArray& q, const py::object& out) {
  const py::ssize_t n = static_cast<py::ssize_t>(c.dof());
  const double* qp = direct_q(c, q);
  darray keep;
  if (!qp) {
    keep = to_darray(q, "q");
    if (out.is_none()) return jac_impl(c, keep);
    if (joint_batch(c, keep) >= 0) throw std::invalid_argument("q: with out=, expected shape (" + std::to_string(n) + ",), got " + shape_str(keep));
    qp = keep.data();
  }
  double* J = out_array(out, {6, n});
  py::object result = out;
  if (!J) {
    const Py_intptr_t dims[2] = {6, n};
    result = new_array(2, dims, &J);
  }
  ChainData& data = local_data(c);
  forward_unchecked(c, data, qp);
  frame_jacobian(c, data, J);
  return result;
}

Motor motor_from_pose(const py::handle& obj, const char* what) {
  darray T = to_darray(obj, what);
  if (T.ndim() != 2 || T.shape(0) != 4 || T.shape(1) != 4)
    throw std::invalid_argument(std::string(what) + ": expected a pose of shape (4,4), got " + shape_str(T));
  check_finite(T, what);
  return kin::motor_from_matrix(T.data());
}

std::vector<double> limits_arg(const py::object& obj, std::size_t n, double fill, const char* what) {
  std::vector<double> v(n, fill);
  if (obj.is_none()) return v;
  darray a = to_darray(obj, what);
  if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(n))
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(n) + ",), got " + shape_str(a));
  for (std::size_t j = 0; j < n; ++j) {
    if (std::isnan(a.data()[j])) throw std::invalid_argument(std::string(what) + " contains NaN (entry " + std::to_string(j) + ")");
    v[j] = a.data()[j];
  }
  return v;
}

std::vector<JointType> types_arg(const py::object& obj, std::size_t n) {
  std::vector<JointType> t(n, JointType::revolute);
  if (obj.is_none()) return t;
  std::vector<std::string> names;
  if (py::isinstance<py::str>(obj)) {  // "RRP"
    for (char ch : py::cast<std::string>(obj)) names.emplace_back(1, ch);
  } else {
    names = py::cast<std::vector<std::string>>(obj);
  }
  if (names.size() != n)
    throw std::invalid_argument("joint_types: expected " + std::to_string(n) + " entries, got " + std::to_string(names.size()));
  for (std::size_t j = 0; j < n; ++j) {
    const std::string& s = names[j];
    if (s == "revolute" || s == "R" || s == "r") t[j] = JointType::revolute;
    else if (s == "prismatic" || s == "P" || s == "p") t[j] = JointType::prismatic;
    else throw std::invalid_argument("joint_types[" + std::to_string(j) + "]: expected 'revolute'/'R' or 'prismatic'/'P', got '" + s + "'");
  }
  return t;
}

py::array_t<double> motor_matrix(const Motor& M) {
  py::array_t<double> T({4, 4});
  kin::motor_to_matrix(M, T.mutable_data());
  return T;
}

Multivector line_mv(const LineBivector& L) { return L.to_bivector().to_multivector(); }

ChainPtr from_lines(const py::list& lines, const py::object& joint_types, const py::object& tip,
                    const py::object& names, const py::object& lower, const py::object& upper) {
  // Converts the Python arguments; the chain itself is kinematics' chain_from_lines.
  const std::size_t n = lines.size();
  const auto types = types_arg(joint_types, n);
  std::vector<LineBivector> axes(n);
  for (std::size_t j = 0; j < n; ++j) {
    const py::handle item = lines[j];
    if (py::isinstance<Multivector>(item)) {
      axes[j] = LineBivector::from_bivector(Bivector::from_multivector(py::cast<Multivector>(item)));
    } else {
      darray a = to_darray(item, "line");
      if (a.ndim() != 1 || a.shape(0) != 6)
        throw std::invalid_argument("lines[" + std::to_string(j) +
                                    "]: expected a Multivector line or (point, direction) of shape (6,), got " + shape_str(a));
      check_finite(a, "line");
      const Eigen::Vector3d p(a.data()[0], a.data()[1], a.data()[2]), d(a.data()[3], a.data()[4], a.data()[5]);
      axes[j] = types[j] == JointType::revolute ? kin::line_bivector(p, d) : kin::line_at_infinity(d);
    }
  }
  std::vector<std::string> nm;
  if (!names.is_none()) nm = py::cast<std::vector<std::string>>(names);
  const Motor home_tip = tip.is_none() ? Motor{} : motor_from_pose(tip, "tip");
  return std::make_shared<Chain>(chain_from_lines(axes, home_tip, types, nm, limits_arg(lower, n, -INFINITY, "lower"),
                                                  limits_arg(upper, n, INFINITY, "upper")));
}

ChainPtr from_dh(const py::object& table, const std::string& convention, const py::object& joint_types,
                 const py::object& lower, const py::object& upper) {
  darray a = to_darray(table, "DH table");
  if (a.ndim() != 2 || a.shape(1) != 4)
    throw std::invalid_argument("DH table: expected shape (n,4) with columns [a, alpha, d, theta], got " + shape_str(a));
  check_finite(a, "DH table");
  const std::size_t n = a.shape(0);
  DHConvention conv;
  if (convention == "standard") conv = DHConvention::standard;
  else if (convention == "modified") conv = DHConvention::modified;
  else throw std::invalid_argument("convention: expected 'standard' or 'modified', got '" + convention + "'");
  const auto types = types_arg(joint_types, n);
  const auto lo = limits_arg(lower, n, -INFINITY, "lower"), hi = limits_arg(upper, n, INFINITY, "upper");
  std::vector<DHRow> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = a.data() + 4 * i;
    rows[i] = DHRow{r[0], r[1], r[2], r[3], types[i], lo[i], hi[i]};
  }
  return std::make_shared<Chain>(chain_from_dh(rows, conv));
}

// Pickle state of a Chain (for multiprocessing / Dask workers): every joint as
// (name, type, axis line (6,), home frame motor (8,), lower, upper), the home tip motor
// (8,), base and tip names -- the arguments of Chain's constructor, which re-validates them.
py::tuple chain_state(const Chain& ch) {
  py::list joints;
  for (const auto& j : ch.joints()) {
    py::tuple axis(6), frame(8);
    for (int i = 0; i < 6; ++i) axis[i] = j.axis.c[i];
    for (int i = 0; i < 8; ++i) frame[i] = j.home_frame.c[i];
    joints.append(py::make_tuple(j.name, std::string(to_string(j.type)), axis, frame, j.lower, j.upper));
  }
  py::tuple tip(8);
  for (int i = 0; i < 8; ++i) tip[i] = ch.home_tip().c[i];
  return py::make_tuple(joints, tip, ch.base_name(), ch.tip_name());
}

ChainPtr chain_from_state(const py::tuple& t) {
  if (t.size() != 4) throw std::invalid_argument("Chain pickle state: expected 4 entries, got " + std::to_string(t.size()));
  std::vector<Joint> joints;
  for (const auto& item : py::cast<py::list>(t[0])) {
    const auto j = py::cast<py::tuple>(item);
    Joint jt;
    jt.name = py::cast<std::string>(j[0]);
    jt.type = py::cast<std::string>(j[1]) == "prismatic" ? JointType::prismatic : JointType::revolute;
    const auto axis = py::cast<std::vector<double>>(j[2]), frame = py::cast<std::vector<double>>(j[3]);
    if (axis.size() != 6 || frame.size() != 8) throw std::invalid_argument("Chain pickle state: bad joint entry");
    std::copy(axis.begin(), axis.end(), jt.axis.c.begin());
    std::copy(frame.begin(), frame.end(), jt.home_frame.c.begin());
    jt.lower = py::cast<double>(j[4]);
    jt.upper = py::cast<double>(j[5]);
    joints.push_back(std::move(jt));
  }
  const auto tip = py::cast<std::vector<double>>(t[1]);
  if (tip.size() != 8) throw std::invalid_argument("Chain pickle state: bad home tip motor");
  Motor M;
  std::copy(tip.begin(), tip.end(), M.c.begin());
  return std::make_shared<Chain>(std::move(joints), M, py::cast<std::string>(t[2]), py::cast<std::string>(t[3]));
}

}  // namespace

void wrap_kinematics(py::module_& m) {
  py::class_<IkResult>(m, "IkResult", "Result of Chain.ik: q, residual, converged, iterations, attempts.")
      .def_property_readonly("q", [](const IkResult& r) {
        py::array_t<double> q(static_cast<py::ssize_t>(r.q.size()));
        std::copy(r.q.begin(), r.q.end(), q.mutable_data());
        return q; }, "Joint vector (dof,) (the best found if not converged).")
      .def_readonly("converged", &IkResult::converged, "True if both errors are within the tolerances of Chain.ik.")
      .def_readonly("iterations", &IkResult::iterations, "Damped least-squares steps over all attempts.")
      .def_readonly("attempts", &IkResult::attempts, "1 + number of random restarts used.")
      .def_readonly("position_error", &IkResult::position_error, "|p_target - p(q)| in metres.")
      .def_readonly("orientation_error", &IkResult::orientation_error, "Rotation angle between target and reached orientation (rad).")
      .def_property_readonly("residual", [](const IkResult& r) { return std::hypot(r.position_error, r.orientation_error); },
                             "sqrt(position_error^2 + orientation_error^2).")
      .def("__repr__", [](const IkResult& r) {
        return "IkResult(converged=" + std::string(r.converged ? "True" : "False") + ", residual=" +
               std::to_string(std::hypot(r.position_error, r.orientation_error)) + ", iterations=" +
               std::to_string(r.iterations) + ", attempts=" + std::to_string(r.attempts) + ")"; });

  py::class_<Chain, ChainPtr> c(m, "Chain", R"doc(
A serial kinematic chain given by its joint axis lines (paper section 4.4-5).

Product of exponentials in the base frame: M(q) = exp(-q1/2 L1) ... exp(-qn/2 Ln) M_home
(eq 57-58), L_j the IPNS axis line of joint j at q = 0 (a line at infinity d^einf for a
prismatic joint, eq 127).  The Jacobian comes from the moved lines L'_j (eq 71): a point
x' carried by the tip moves with x' . L'_j (eq 72-73).

Shapes: q (dof,) or (N,dof); poses (4,4) / (N,4,4); Jacobians (6,dof) / (N,6,dof) with
rows [linear; angular] in world axes at the tip (Pinocchio's LOCAL_WORLD_ALIGNED).
Construct with Chain.from_urdf, Chain.from_dh or Chain.from_lines.
)doc");
  c.def_static("from_urdf", [](const std::string& path, const std::string& tip, const std::string& base) {
        return std::make_shared<Chain>(chain_from_urdf_file(path, tip, base)); },
        py::arg("path"), py::arg("tip") = "", py::arg("base") = "", R"doc(
Load the chain from base to tip of a URDF file (revolute, continuous, prismatic, fixed).
tip defaults to the last link of the longest chain, base to the root link.  A mimic joint
(<mimic joint multiplier offset>) follows its master, q = multiplier * q_master + offset:
dof counts only the independent variables (joint_names), n_axes every moving joint.
ValueError for a missing or malformed file, a loop, no path from base to tip, or an
unsupported joint (floating, planar) on the path.)doc")
      .def_static("from_urdf_string", [](const std::string& xml, const std::string& tip, const std::string& base) {
        return std::make_shared<Chain>(chain_from_urdf_string(xml, tip, base)); },
        py::arg("xml"), py::arg("tip") = "", py::arg("base") = "", "As from_urdf, from the XML text.")
      .def_static("from_dh", &from_dh, py::arg("table"), py::arg("convention") = "standard",
                  py::arg("joint_types") = py::none(), py::arg("lower") = py::none(), py::arg("upper") = py::none(), R"doc(
From a Denavit-Hartenberg table of shape (n,4), columns [a, alpha, d, theta].
convention="standard": A_i = Rz(theta_i+q_i) Tz(d_i) Tx(a_i) Rx(alpha_i);
convention="modified" (Craig): A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i+q_i) Tz(d_i), a row
holding (a_{i-1}, alpha_{i-1}, d_i, theta_i).  joint_types: e.g. "RRP" or
["revolute", ..., "prismatic"] (a prismatic joint adds q_i to d_i).)doc")
      .def_static("from_lines", &from_lines, py::arg("lines"), py::arg("joint_types") = py::none(),
                  py::arg("tip") = py::none(), py::arg("names") = py::none(), py::arg("lower") = py::none(),
                  py::arg("upper") = py::none(), R"doc(
From the joint axes at q = 0 in the base frame: each a Multivector line bivector
(span of e12, e13, e23, e_i^einf; Table I) or 6 numbers (point, direction) -- for a
prismatic joint only the direction counts.  tip: the (4,4) home pose of the tip frame.)doc")
      .def_property_readonly("dof", &Chain::dof, "Number of independent joint variables (the length of q).")
      .def_property_readonly("n_axes", &Chain::n_axes, "Number of moving joints, mimic joints included.")
      .def_property_readonly("joint_names", [](const Chain& ch) {
        std::vector<std::string> v;
        for (const auto& j : ch.variables()) v.push_back(j.name);
        return v; }, "Names of the dof variables of q.")
      .def_property_readonly("joint_types", [](const Chain& ch) {
        std::vector<std::string> v;
        for (const auto& j : ch.variables()) v.emplace_back(to_string(j.type));
        return v; }, "'revolute' or 'prismatic' for each dof variable of q.")
      .def_property_readonly("mimic", [](const Chain& ch) {
        py::list v;
        for (std::size_t j = 0; j < ch.n_axes(); ++j)
          v.append(py::make_tuple(ch.joints()[j].name, ch.source(j), ch.multiplier(j), ch.offset(j)));
        return v; }, "Per moving joint (name, variable index, multiplier, offset): q_axis = multiplier * q[index] + offset.")
      .def_property_readonly("lower", [](const Chain& ch) {
        py::array_t<double> a(static_cast<py::ssize_t>(ch.dof()));
        for (std::size_t j = 0; j < ch.dof(); ++j) a.mutable_data()[j] = ch.joint(j).lower;
        return a; }, "Lower joint limits (dof,) (-inf if unbounded).")
      .def_property_readonly("upper", [](const Chain& ch) {
        py::array_t<double> a(static_cast<py::ssize_t>(ch.dof()));
        for (std::size_t j = 0; j < ch.dof(); ++j) a.mutable_data()[j] = ch.joint(j).upper;
        return a; }, "Upper joint limits (dof,) (+inf if unbounded).")
      .def_property_readonly("base", &Chain::base_name, "Name of the base link (the URDF root, or 'base').")
      .def_property_readonly("tip", &Chain::tip_name, "Name of the tip link (the URDF tip, or 'tip').")
      .def_property_readonly("home_lines", [](const Chain& ch) {
        std::vector<Multivector> v;
        for (std::size_t j = 0; j < ch.n_axes(); ++j) v.push_back(line_mv(ch.axes()[j]));
        return v; }, "Axis lines L_j of the n_axes moving joints at q = 0 (Multivector bivectors).")
      .def_property_readonly("home_pose", [](const Chain& ch) { return motor_matrix(ch.home_tip()); },
                             "Tip pose (4,4) at q = 0 in the base frame (the home tip frame).")
      .def("fk", &fk_single, py::arg("q"), py::arg("out") = py::none(),
           "Tip pose (4,4) for q (dof,), or (N,4,4) for q (N,dof) (eq 58).  out: optional (4,4) float64 array filled in place.")
      .def("fk_batch", [](const Chain& ch, const JointArray& q_in, const py::object& out) {
        const darray q = to_darray(q_in, "q");
        if (q.ndim() != 2) throw std::invalid_argument("Q: expected shape (N," + std::to_string(ch.dof()) + "), got " + shape_str(q));
        return fk_impl(ch, q, out); }, py::arg("Q"), py::arg("out") = py::none(),
           "Tip poses (N,4,4) of Q (N,dof); releases the GIL.\nout: optional (N,4,4) float64 array filled in place.")
      .def("jacobian", &jac_single, py::arg("q"), py::arg("out") = py::none(),
           "Frame Jacobian (6,dof) [linear; angular] at the tip, world axes (eq 71-73); (N,6,dof) for a batch.\n"
           "out: optional (6,dof) float64 array filled in place.")
      .def("jacobian_batch", [](const Chain& ch, const JointArray& q_in, const py::object& out) {
        const darray q = to_darray(q_in, "q");
        if (q.ndim() != 2) throw std::invalid_argument("Q: expected shape (N," + std::to_string(ch.dof()) + "), got " + shape_str(q));
        return jac_impl(ch, q, out); }, py::arg("Q"), py::arg("out") = py::none(),
           "Frame Jacobians (N,6,dof) of Q (N,dof); releases the GIL.\nout: optional (N,6,dof) float64 array filled in place.")
      .def("point_jacobian", [](const Chain& ch, const JointArray& q_in, const py::object& x_tip) {
        const darray q = to_darray(q_in, "q");
        if (joint_batch(ch, q) >= 0) throw std::invalid_argument("q: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(q));
        darray x = to_darray(x_tip, "x_tip");
        if (x.ndim() != 1 || x.shape(0) != 3) throw std::invalid_argument("x_tip: expected shape (3,), got " + shape_str(x));
        check_finite(x, "x_tip");
        const py::ssize_t n = static_cast<py::ssize_t>(ch.dof());
        py::array_t<double> J({py::ssize_t(3), n});
        ChainData& data = local_data(ch);
        forward_unchecked(ch, data, q.data());
        point_jacobian(ch, data, Eigen::Vector3d(x.data()[0], x.data()[1], x.data()[2]), J.mutable_data());
        return J; }, py::arg("q"), py::arg("x_tip"),
           "Point Jacobian (3,dof) of the point x_tip (tip-frame coordinates): columns x' . L'_j (eq 72-73).")
      .def("tip_motor", [](const Chain& ch, const JointArray& q_in) {
        const darray q = to_darray(q_in, "q");
        if (joint_batch(ch, q) >= 0) throw std::invalid_argument("q: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(q));
        return tip_motor_unchecked(ch, q.data()).to_multivector(); }, py::arg("q"), "Tip motor M(q) as a Multivector (eq 58).")
      .def("lines", [](const Chain& ch, const JointArray& q_in) {
        const darray q = to_darray(q_in, "q");
        if (joint_batch(ch, q) >= 0) throw std::invalid_argument("q: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(q));
        ChainData& data = local_data(ch);
        forward_unchecked(ch, data, q.data());
        std::vector<Multivector> v;
        for (std::size_t j = 0; j < ch.n_axes(); ++j) v.push_back(line_mv(data.lines[j]));
        return v; }, py::arg("q"), "The moved axis lines L'_j (eq 71) at q, as Multivectors.")
      .def("joint_poses", [](const Chain& ch, const JointArray& q_in) {
        const darray q = to_darray(q_in, "q");
        if (joint_batch(ch, q) >= 0) throw std::invalid_argument("q: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(q));
        ChainData& data = local_data(ch);
        forward_unchecked(ch, data, q.data());
        std::vector<Motor> oMj(ch.n_axes());
        joint_placements(ch, data, oMj.data());
        py::array_t<double> T({static_cast<py::ssize_t>(ch.n_axes()), py::ssize_t(4), py::ssize_t(4)});
        for (std::size_t j = 0; j < ch.n_axes(); ++j) kin::motor_to_matrix(oMj[j], T.mutable_data() + 16 * j);
        return T; }, py::arg("q"), "World pose (dof,4,4) of every joint frame at q (joint motion included).")
      .def("transform", [](const Chain& ch, const JointArray& q_in, const Multivector& X) {
        const darray q = to_darray(q_in, "q");
        if (joint_batch(ch, q) >= 0) throw std::invalid_argument("q: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(q));
        return apply(tip_motor_unchecked(ch, q.data()).to_multivector(), X); }, py::arg("q"), py::arg("X"),
           "Image M(q) X ~M(q) of any entity (point, line, plane, sphere, circle) under the chain (eq 58).")
      .def("ik", [](const Chain& ch, const py::object& target, const py::object& q0, bool position_only,
                    int max_iterations, int max_attempts, double tol_position, double tol_orientation, double damping,
                    std::uint64_t seed) {
        Motor T;
        if (position_only) {
          darray a = to_darray(target, "target");
          if (a.ndim() == 1 && a.shape(0) == 3) {
            check_finite(a, "target");
            T = cgakin::translator(Eigen::Vector3d(a.data()[0], a.data()[1], a.data()[2]));
          } else {
            T = motor_from_pose(target, "target");
          }
        } else {
          T = motor_from_pose(target, "target");
        }
        std::vector<double> q0v;
        if (!q0.is_none()) {
          darray a = to_darray(q0, "q0");
          if (joint_batch(ch, a, "q0") >= 0) throw std::invalid_argument("q0: expected shape (" + std::to_string(ch.dof()) + ",), got " + shape_str(a));
          q0v.assign(a.data(), a.data() + ch.dof());
        }
        IkOptions opt;
        opt.position_only = position_only;
        opt.max_iterations = max_iterations;
        opt.max_attempts = max_attempts;
        opt.tol_position = tol_position;
        opt.tol_orientation = tol_orientation;
        opt.damping = damping;
        opt.seed = seed;
        py::gil_scoped_release release;
        return solve_ik(ch, T, q0v.empty() ? nullptr : q0v.data(), ch.dof(), opt); },
           py::arg("target"), py::arg("q0") = py::none(), py::arg("position_only") = false,
           py::arg("max_iterations") = 50, py::arg("max_attempts") = 30, py::arg("tol_position") = 1e-6,
           py::arg("tol_orientation") = 1e-6, py::arg("damping") = 1e-3, py::arg("seed") = 0, R"doc(
Numerical IK (damped least squares on the line Jacobian, joint limits, random restarts).
target: pose (4,4); with position_only=True also a point (3,).  Returns an IkResult with
q, residual, converged, iterations.)doc")
      .def(py::pickle(&chain_state, &chain_from_state))
      .def("__repr__", [](const Chain& ch) {
        return "Chain(dof=" + std::to_string(ch.dof()) + ", base='" + ch.base_name() + "', tip='" + ch.tip_name() + "')"; });
}
