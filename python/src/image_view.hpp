// A numpy uint8 image as a cv::Mat header (the vision and control bindings).
#pragma once

#include <pybind11/numpy.h>
#include <opencv2/core.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "numpy_util.hpp"

namespace cgakin::py_util {

// A numpy uint8 image (H,W) grey or (H,W,3) BGR, C-contiguous, as a cv::Mat
// header over the same memory (no copy).  The caller keeps `a` alive.
inline cv::Mat image_view(const py::array& a, const char* what) {
  if (!a.dtype().equal(py::dtype::of<std::uint8_t>()))  // equal, not is: an unpickled array has its own dtype object
    throw std::invalid_argument(std::string(what) + ": expected a uint8 image, got dtype " +
                                py::str(a.dtype()).cast<std::string>());
  const bool grey = a.ndim() == 2, bgr = a.ndim() == 3 && a.shape(2) == 3;
  if (!grey && !bgr)
    throw std::invalid_argument(std::string(what) + ": expected an image of shape (H,W) or (H,W,3), got " + shape_str(a));
  if (!(a.flags() & py::array::c_style))
    throw std::invalid_argument(std::string(what) + ": expected a C-contiguous image (use numpy.ascontiguousarray)");
  if (a.shape(0) == 0 || a.shape(1) == 0) throw std::invalid_argument(std::string(what) + ": empty image");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), grey ? CV_8UC1 : CV_8UC3,
                 const_cast<void*>(a.data()));
}

}  // namespace cgakin::py_util
