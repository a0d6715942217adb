// OpenCV FileStorage and ROS camera_info calibration files.
#include "cgakin/vision/calibration_io.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace cgakin {
namespace {

cv::FileStorage open_write(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("cannot write calibration file '" + path + "': " + e.what());
  }
  if (!fs.isOpened()) throw std::invalid_argument("cannot write calibration file '" + path + "'");
  return fs;
}

cv::FileStorage open_read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot open calibration file '" + path + "'");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // OpenCV's YAML reader wants its "%YAML:1.0" directive; plain YAML (ROS
  // camera_info) gets one prepended.  XML and JSON are detected by their first character.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool markup = first != std::string::npos && (text[first] == '<' || text[first] == '{');
  if (!markup && text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n---\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("cannot parse calibration file '" + path + "': " + e.what());
  }
  if (!fs.isOpened()) throw std::invalid_argument("cannot parse calibration file '" + path + "'");
  return fs;
}

// A matrix stored either as an OpenCV matrix (!!opencv-matrix, rows/cols/dt/data)
// or as ROS's {rows, cols, data} map.
cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw std::invalid_argument("calibration file '" + path + "': missing key '" + key + "'");
  cv::Mat m;
  try {
    if (node.isMap() && node["dt"].empty() && !node["data"].empty()) {
      std::vector<double> data;
      node["data"] >> data;
      const int rows = node["rows"].empty() ? 1 : static_cast<int>(node["rows"]);
      const int cols = node["cols"].empty() ? static_cast<int>(data.size()) : static_cast<int>(node["cols"]);
      if (static_cast<std::size_t>(rows) * cols != data.size())
        throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' has rows*cols = " +
                                    std::to_string(rows * cols) + " but " + std::to_string(data.size()) + " data");
      m = cv::Mat(data, true).reshape(1, rows);
    } else {
      node >> m;
    }
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' is not a matrix: " + e.what());
  }
  if (m.empty()) throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' is not a matrix");
  m.convertTo(m, CV_64F);
  return m;
}

cv::Matx33d read_3x3(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::Mat m = read_matrix(fs, key, path);
  if (m.total() != 9)
    throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' must be 3x3, got " +
                                std::to_string(m.rows) + "x" + std::to_string(m.cols));
  return cv::Matx33d(m.reshape(1, 3));
}

std::vector<double> read_vector(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::Mat m = read_matrix(fs, key, path);
  std::vector<double> v(m.begin<double>(), m.end<double>());
  return v;
}

cv::Vec3d read_translation(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::Mat m = read_matrix(fs, key, path);
  if (m.total() != 3)
    throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' must have 3 entries, got " +
                                std::to_string(m.total()));
  return {m.at<double>(0), m.at<double>(1), m.at<double>(2)};
}

cv::Matx33d read_rotation(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::Mat m = read_matrix(fs, key, path);
  if (m.total() == 3) {  // a Rodrigues vector
    cv::Mat R;
    cv::Rodrigues(m.reshape(1, 3), R);
    return cv::Matx33d(R);
  }
  return read_3x3(fs, key, path);
}

cv::Size read_size(const cv::FileStorage& fs) {
  int w = 640, h = 480;
  if (!fs["image_width"].empty()) w = static_cast<int>(fs["image_width"]);
  if (!fs["image_height"].empty()) h = static_cast<int>(fs["image_height"]);
  return {w, h};
}

template <class F>
auto wrap(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("calibration file '" + path + "': " + e.what());
  }
}

void write_vector(cv::FileStorage& fs, const std::string& key, const std::vector<double>& v) {
  fs << key << cv::Mat(v, true).reshape(1, 1);
}

}  // namespace

StereoRig load_stereo_rig(const std::string& path, const std::string& extrinsics_path) {
  const cv::FileStorage fs = open_read(path);
  const cv::Matx33d M1 = read_3x3(fs, "M1", path), M2 = read_3x3(fs, "M2", path);
  const std::vector<double> D1 = read_vector(fs, "D1", path), D2 = read_vector(fs, "D2", path);
  const cv::Size size = read_size(fs);
  cv::Matx33d R;
  cv::Vec3d T;
  if (extrinsics_path.empty()) {
    R = read_rotation(fs, "R", path);
    T = read_translation(fs, "T", path);
  } else {
    const cv::FileStorage fe = open_read(extrinsics_path);
    R = read_rotation(fe, "R", extrinsics_path);
    T = read_translation(fe, "T", extrinsics_path);
  }
  return wrap(path, [&] { return StereoRig::from_opencv(M1, D1, M2, D2, R, T, size); });
}

void save_stereo_rig(const StereoRig& rig, const std::string& path) {
  cv::FileStorage fs = open_write(path);
  fs << "image_width" << rig.left().image_size().width << "image_height" << rig.left().image_size().height;
  fs << "M1" << cv::Mat(rig.left().K());
  write_vector(fs, "D1", rig.left().distortion());
  fs << "M2" << cv::Mat(rig.right().K());
  write_vector(fs, "D2", rig.right().distortion());
  fs << "R" << cv::Mat(rig.relative_rotation()) << "T" << cv::Mat(rig.relative_translation());
  fs << "baseline" << rig.baseline();
}

Camera load_camera(const std::string& path) {
  const cv::FileStorage fs = open_read(path);
  const cv::Matx33d K = read_3x3(fs, "camera_matrix", path);
  const std::vector<double> D = read_vector(fs, "distortion_coefficients", path);
  const cv::Size size = read_size(fs);
  return wrap(path, [&] { return Camera(K, D, cv::Matx33d::eye(), cv::Vec3d(0, 0, 0), size); });
}

void save_camera(const Camera& camera, const std::string& path) {
  cv::FileStorage fs = open_write(path);
  fs << "image_width" << camera.image_size().width << "image_height" << camera.image_size().height;
  fs << "camera_matrix" << cv::Mat(camera.K());
  fs << "distortion_coefficients" << cv::Mat(camera.distortion(), true).reshape(1, 1);
}

void save_camera_ros(const Camera& camera, const std::string& path, const std::string& camera_name) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("cannot write calibration file '" + path + "'");
  out << std::setprecision(17);
  auto seq = [&](const double* v, std::size_t n) {
    out << "[";
    for (std::size_t i = 0; i < n; ++i) out << (i ? ", " : "") << v[i];
    out << "]\n";
  };
  std::vector<double> D = camera.distortion();
  if (D.empty()) D.assign(5, 0.0);
  if (D.size() == 4) D.push_back(0.0);
  const cv::Matx33d K = camera.K();
  const cv::Matx33d I = cv::Matx33d::eye();
  cv::Matx34d P;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) P(i, j) = j < 3 ? K(i, j) : 0.0;
  out << "image_width: " << camera.image_size().width << "\n";
  out << "image_height: " << camera.image_size().height << "\n";
  out << "camera_name: " << camera_name << "\n";
  out << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  seq(K.val, 9);
  out << "distortion_model: " << (D.size() == 8 ? "rational_polynomial" : "plumb_bob") << "\n";
  out << "distortion_coefficients:\n  rows: 1\n  cols: " << D.size() << "\n  data: ";
  seq(D.data(), D.size());
  out << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  seq(I.val, 9);
  out << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: ";
  seq(P.val, 12);
  if (!out) throw std::invalid_argument("error writing calibration file '" + path + "'");
}

}  // namespace cgakin
