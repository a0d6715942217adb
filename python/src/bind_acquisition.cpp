// Python bindings of acquisition and search (cgakin/control/acquisition.hpp,
// search.hpp): the compiled cores of cgakin.control.SpiralSearch and
// cgakin.control.Acquisition, in cgakin._core.control.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bind.hpp"
#include "cgakin/control/acquisition.hpp"
#include "cgakin/control/search.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

SearchOptions search_options(double speed, double pitch, double gain, const std::array<double, 2>& max_rate) {
  SearchOptions o;
  o.speed = speed, o.pitch = pitch, o.gain = gain, o.max_rate = max_rate;
  return o;
}

py::tuple search_state(const SearchOptions& o) { return py::make_tuple(o.speed, o.pitch, o.gain, o.max_rate); }

void wrap_search(py::module_& m) {
  py::class_<SpiralSearch>(m, "SpiralSearchCore", "Compiled core of cgakin.control.SpiralSearch.")
      .def(py::init([](const StereoHead& head, double speed, double pitch, double gain,
                       const std::array<double, 2>& max_rate) {
             return SpiralSearch(head, search_options(speed, pitch, gain, max_rate));
           }),
           py::arg("head"), py::arg("speed"), py::arg("pitch"), py::arg("gain"), py::arg("max_rate"))
      .def_property_readonly("options", [](const SpiralSearch& s) { return search_state(s.options()); },
                             "(speed, pitch, gain, max_rate) with the defaults resolved.")
      .def_property_readonly("lower", &SpiralSearch::lower, "Lower joint limits (pan, tilt).")
      .def_property_readonly("upper", &SpiralSearch::upper, "Upper joint limits (pan, tilt).")
      .def_static("inscribed_half_angle", &SpiralSearch::inscribed_half_angle, py::arg("camera"),
                  "Half-angle (rad) of the cone inscribed in the camera's image.")
      .def("reference", [](const SpiralSearch& s, const py::object& c, double t) {
            const SearchReference r = s.reference(vec(c, 2, "centre").data(), t);
            return py::make_tuple(Eigen::Vector2d(r.q), Eigen::Vector2d(r.qdot), r.radius);
          }, py::arg("centre"), py::arg("t"), "(q (2,), qdot (2,), radius) of the reference at t.")
      .def("coverage_time", [](const SpiralSearch& s, const py::object& c) {
            return s.coverage_time(vec(c, 2, "centre").data());
          }, py::arg("centre"), "Seconds until the path from centre has passed within pitch/2 of every joint pair.")
      .def("rates", [](const SpiralSearch& s, const py::object& c, double t, const py::object& q, double dt) {
            return Eigen::Vector2d(s.rates(vec(c, 2, "centre").data(), t, vec(q, 2, "q").data(), dt));
          }, py::arg("centre"), py::arg("t"), py::arg("q"), py::arg("dt"), "The rates (2,) at q for the reference at t.");
}

void wrap_acquisition_core(py::module_& m) {
  py::class_<Acquisition>(m, "AcquisitionCore", "Compiled core of cgakin.control.Acquisition.")
      .def(py::init([](const StereoHead& head, bool acquire, bool search, int coast, double handover_time,
                       double prior_distance, const SpiralSearch& pattern) {
             AcquisitionOptions o;
             o.acquire = acquire, o.search = search, o.coast = coast, o.handover_time = handover_time;
             o.prior_distance = prior_distance, o.search_options = pattern.options();
             return Acquisition(head, o);
           }),
           py::arg("head"), py::arg("acquire"), py::arg("search"), py::arg("coast"), py::arg("handover_time"),
           py::arg("prior_distance"), py::arg("pattern"))
      .def_property_readonly("options", [](const Acquisition& a) {
            const AcquisitionOptions& o = a.options();
            return py::make_tuple(o.acquire, o.search, o.coast, o.handover_time, o.prior_distance);
          }, "(acquire, search, coast, handover_time, prior_distance) with the defaults resolved.")
      .def_property_readonly("search", &Acquisition::search, "The SpiralSearchCore of the searching phase.")
      .def("update", [](Acquisition& a, bool left, bool right, bool triangulated, bool dropped, const py::object& q) {
            return std::string(to_string(a.update(Sighting{left, right, triangulated, dropped}, vec(q, 2, "q").data())));
          }, py::arg("left"), py::arg("right"), py::arg("triangulated"), py::arg("dropped"), py::arg("q"),
          "The phase of this frame (a string).")
      .def_property_readonly("phase", [](const Acquisition& a) { return std::string(to_string(a.phase())); },
                             "The current phase (a string; holding before the first update).")
      .def("search_rates", [](Acquisition& a, const py::object& q, double dt) {
            return Eigen::Vector2d(a.search_rates(vec(q, 2, "q").data(), dt));
          }, py::arg("q"), py::arg("dt"), "The search's rates (2,) at q; the search clock advances by dt.")
      .def("ray_target", [](const Acquisition& a, const StereoRig& rig, int camera, const py::object& uv) {
            return Eigen::Vector3d(a.ray_target(rig, camera, vec(uv, 2, "uv").data()));
          }, py::arg("rig"), py::arg("camera"), py::arg("uv"),
          "The point (3,) of the camera's ray through uv at the prior distance.")
      .def_property_readonly("prior_distance", &Acquisition::prior_distance,
                             "Distance along a ray while acquiring: the last set_distance, or the option.")
      .def("set_distance", &Acquisition::set_distance, py::arg("distance"),
           "Record a triangulated target's distance from the cameras' centre (ignored unless finite, > 0).")
      .def("command", [](Acquisition& a, const py::object& rates, const py::object& q, double dt) {
            darray r = to_darray(rates, "rates");
            if (r.ndim() != 1 || (r.shape(0) != 2 && r.shape(0) != 3))
              throw std::invalid_argument("rates: expected shape (2,) or (3,), got " + shape_str(r));
            check_finite(r, "rates");
            py::array_t<double> out(r.shape(0));
            std::copy(r.data(), r.data() + r.shape(0), out.mutable_data());
            a.command(out.mutable_data(), static_cast<int>(r.shape(0)), vec(q, 2, "q").data(), dt);
            return out;
          }, py::arg("rates"), py::arg("q"), py::arg("dt"), "The rates to command (a new array).")
      .def_property_readonly("search_time", &Acquisition::search_time, "Seconds since the search started.")
      .def_property_readonly("search_centre", [](const Acquisition& a) { return Eigen::Vector2d(a.search_centre()); },
                             "(pan, tilt) where the current search started.")
      .def("reset", &Acquisition::reset, "Back to the state before the first frame.");
}

}  // namespace

void wrap_acquisition(py::module_& m) {
  wrap_search(m);
  wrap_acquisition_core(m);
}
