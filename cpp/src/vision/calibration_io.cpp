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
  // FileStorage reads the text up to its first NUL byte: a file with one would be read
  // silently truncated (fuzz finding).
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw std::invalid_argument("cannot parse calibration file '" + path + "': NUL byte at offset " +
                                std::to_string(nul) + " (not a text file)");
  // OpenCV's YAML reader wants its "%YAML:1.0" directive; plain YAML (ROS
  // camera_info) gets one prepended.  XML and JSON are detected by their first character.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool markup = first != std::string::npos && (text[first] == '<' || text[first] == '{');
  // OpenCV 4.6's XML parser dereferences a null pointer when the text ends inside a tag
  // after an attribute's '=' (`<?xml version=`, any prefix of a valid file cut there; fuzz
  // finding, tests/fuzz/regressions/calibration).  A well-formed XML file ends with '>'.
  if (markup && text[first] == '<' && text[text.find_last_not_of(" \t\r\n")] != '>')
    throw std::invalid_argument("cannot parse calibration file '" + path +
                                "': XML that does not end with a closing tag '>' (truncated?)");
  if (!markup && text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n---\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("cannot parse calibration file '" + path + "': " + e.what());
  } catch (const std::length_error& e) {
    // OpenCV's parser on some malformed YAML (fuzz finding)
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
      // (long long: rows * cols of a malformed file may overflow an int; fuzz finding)
      const long long n = static_cast<long long>(rows) * cols;
      if (rows <= 0 || cols <= 0 || n != static_cast<long long>(data.size()))
        throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' has rows = " +
                                    std::to_string(rows) + ", cols = " + std::to_string(cols) + " but " +
                                    std::to_string(data.size()) + " data");
      m = cv::Mat(data, true).reshape(1, rows);
    } else {
      // An !!opencv-matrix: check its size against its data before OpenCV allocates
      // rows x cols (a malformed file asked for 48 GB; fuzz finding).
      if (node.isMap() && !node["rows"].empty() && !node["cols"].empty()) {
        const long long n = static_cast<long long>(static_cast<int>(node["rows"])) * static_cast<int>(node["cols"]);
        const cv::FileNode data = node["data"];
        if (n <= 0 || !data.isSeq() || n > static_cast<long long>(data.size()))
          throw std::invalid_argument("calibration file '" + path + "': key '" + key +
                                      "' has rows x cols that do not match its data");
      }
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

// The image size, 640 x 480 when absent; a present size must be an integer (640.5 or "abc"
// were silently cast to 640 and 0).
cv::Size read_size(const cv::FileStorage& fs, const std::string& path) {
  int wh[2] = {640, 480};
  const char* keys[2] = {"image_width", "image_height"};
  for (int i = 0; i < 2; ++i) {
    const cv::FileNode node = fs[keys[i]];
    if (node.empty()) continue;
    if (!node.isInt())
      throw std::invalid_argument("calibration file '" + path + "': key '" + keys[i] + "' is not an integer");
    wh[i] = static_cast<int>(node);
  }
  return {wh[0], wh[1]};
}

/// OpenCV's own errors while reading a parsed file (a root that is not a map,
/// a node of the wrong kind: cv::Exception from FileNode's operator[]) as the
/// documented std::invalid_argument (fuzz finding).
template <class F>
auto cv_guard(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("calibration file '" + path + "' is malformed: " + e.what());
  } catch (const std::length_error& e) {
    throw std::invalid_argument("calibration file '" + path + "' is malformed: " + e.what());
  }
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

// ROS camera_info (camera_calibration_parsers' YAML), written as plain YAML.
void write_ros_camera_info(const Camera& camera, const std::string& path, const std::string& camera_name,
                           const cv::Matx33d& R_rect, const cv::Matx34d& P) {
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
  out << "image_width: " << camera.image_size().width << "\n";
  out << "image_height: " << camera.image_size().height << "\n";
  out << "camera_name: " << camera_name << "\n";
  out << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  seq(K.val, 9);
  out << "distortion_model: " << (D.size() == 8 ? "rational_polynomial" : "plumb_bob") << "\n";
  out << "distortion_coefficients:\n  rows: 1\n  cols: " << D.size() << "\n  data: ";
  seq(D.data(), D.size());
  out << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  seq(R_rect.val, 9);
  out << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: ";
  seq(P.val, 12);
  if (!out) throw std::invalid_argument("error writing calibration file '" + path + "'");
}

struct RosCameraInfo {
  cv::Size size;
  cv::Matx33d K, R_rect;
  std::vector<double> D;
  cv::Matx34d P;
};

int read_int(const cv::FileStorage& fs, const std::string& key, const std::string& path) {
  const cv::FileNode node = fs[key];
  if (node.empty()) throw std::invalid_argument("calibration file '" + path + "': missing key '" + key + "'");
  if (!node.isInt()) throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' is not an integer");
  return static_cast<int>(node);
}

void require_finite(const double* v, std::size_t n, const std::string& key, const std::string& path) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument("calibration file '" + path + "': key '" + key + "' has a non-finite value");
}

// One camera of a ROS stereo pair: all of camera_info's calibration keys are
// required (camera_name is not read).
RosCameraInfo read_ros_camera_info(const std::string& path) {
  const cv::FileStorage fs = open_read(path);
  RosCameraInfo c;
  c.size = {read_int(fs, "image_width", path), read_int(fs, "image_height", path)};
  if (c.size.width <= 0 || c.size.height <= 0)
    throw std::invalid_argument("calibration file '" + path + "': image_width and image_height must be positive");
  c.K = read_3x3(fs, "camera_matrix", path);
  require_finite(c.K.val, 9, "camera_matrix", path);
  const cv::FileNode model = fs["distortion_model"];
  if (model.empty()) throw std::invalid_argument("calibration file '" + path + "': missing key 'distortion_model'");
  const std::string m = model.isString() ? static_cast<std::string>(model) : std::string();
  c.D = read_vector(fs, "distortion_coefficients", path);
  require_finite(c.D.data(), c.D.size(), "distortion_coefficients", path);
  const bool ok = (m == "plumb_bob" && (c.D.size() == 5 || c.D.size() == 4 || c.D.empty())) ||
                  (m == "rational_polynomial" && c.D.size() == 8);
  if (!ok)
    throw std::invalid_argument("calibration file '" + path + "': distortion_model '" + m + "' with " +
                                std::to_string(c.D.size()) +
                                " distortion_coefficients (expected plumb_bob with 5 or rational_polynomial with 8)");
  c.R_rect = read_3x3(fs, "rectification_matrix", path);
  require_finite(c.R_rect.val, 9, "rectification_matrix", path);
  const cv::Matx33d E = c.R_rect.t() * c.R_rect - cv::Matx33d::eye();
  if (cv::norm(E, cv::NORM_INF) > 1e-6 || cv::determinant(c.R_rect) < 0)
    throw std::invalid_argument("calibration file '" + path + "': key 'rectification_matrix' is not a rotation");
  const cv::Mat P = read_matrix(fs, "projection_matrix", path);
  if (P.total() != 12)
    throw std::invalid_argument("calibration file '" + path + "': key 'projection_matrix' must be 3x4, got " +
                                std::to_string(P.rows) + "x" + std::to_string(P.cols));
  c.P = cv::Matx34d(P.reshape(1, 3));
  require_finite(c.P.val, 12, "projection_matrix", path);
  return c;
}

// K'^-1 P(:,3): minus the camera's optical centre in the left rectified frame.
cv::Vec3d projection_offset(const RosCameraInfo& c, const std::string& path) {
  const cv::Matx33d Kp = c.P.get_minor<3, 3>(0, 0);
  if (!(std::abs(cv::determinant(Kp)) > 0.0))
    throw std::invalid_argument("calibration file '" + path + "': key 'projection_matrix' has a singular left 3x3");
  return Kp.inv() * cv::Vec3d(c.P(0, 3), c.P(1, 3), c.P(2, 3));
}

}  // namespace

// The loaders proper (internal); the public functions run them under cv_guard.
StereoRig load_stereo_rig_files(const std::string& path, const std::string& extrinsics_path);
Camera load_camera_file(const std::string& path);
StereoRig load_ros_stereo_files(const std::string& left_yaml, const std::string& right_yaml);

StereoRig load_stereo_rig(const std::string& path, const std::string& extrinsics_path) {
  return cv_guard(path, [&] { return load_stereo_rig_files(path, extrinsics_path); });
}

Camera load_camera(const std::string& path) {
  return cv_guard(path, [&] { return load_camera_file(path); });
}

StereoRig load_ros_stereo(const std::string& left_yaml, const std::string& right_yaml) {
  return cv_guard(left_yaml, [&] { return load_ros_stereo_files(left_yaml, right_yaml); });
}

StereoRig load_stereo_rig_files(const std::string& path, const std::string& extrinsics_path) {
  const cv::FileStorage fs = open_read(path);
  const cv::Matx33d M1 = read_3x3(fs, "M1", path), M2 = read_3x3(fs, "M2", path);
  const std::vector<double> D1 = read_vector(fs, "D1", path), D2 = read_vector(fs, "D2", path);
  const cv::Size size = read_size(fs, path);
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
  return wrap(path, [&] { return StereoRig::from_opencv(M1, D1, M2, D2, R, to_eigen(T), size); });
}

void save_stereo_rig(const StereoRig& rig, const std::string& path) {
  cv::FileStorage fs = open_write(path);
  fs << "image_width" << rig.left().image_size().width << "image_height" << rig.left().image_size().height;
  fs << "M1" << cv::Mat(rig.left().K());
  write_vector(fs, "D1", rig.left().distortion());
  fs << "M2" << cv::Mat(rig.right().K());
  write_vector(fs, "D2", rig.right().distortion());
  fs << "R" << cv::Mat(rig.relative_rotation()) << "T" << cv::Mat(to_cv(rig.relative_translation()));
  fs << "baseline" << rig.baseline();
}

Camera load_camera_file(const std::string& path) {
  const cv::FileStorage fs = open_read(path);
  const cv::Matx33d K = read_3x3(fs, "camera_matrix", path);
  const std::vector<double> D = read_vector(fs, "distortion_coefficients", path);
  const cv::Size size = read_size(fs, path);
  return wrap(path, [&] { return Camera(K, D, cv::Matx33d::eye(), Eigen::Vector3d::Zero(), size); });
}

void save_camera(const Camera& camera, const std::string& path) {
  cv::FileStorage fs = open_write(path);
  fs << "image_width" << camera.image_size().width << "image_height" << camera.image_size().height;
  fs << "camera_matrix" << cv::Mat(camera.K());
  // A camera without distortion writes OpenCV's five zeros (an empty matrix cannot be reshaped
  // to a row, and every reader of the format expects the key).
  const std::vector<double> d = camera.distortion().empty() ? std::vector<double>(5, 0.0) : camera.distortion();
  fs << "distortion_coefficients" << cv::Mat(d, true).reshape(1, 1);
}

void save_camera_ros(const Camera& camera, const std::string& path, const std::string& camera_name) {
  cv::Matx34d P;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) P(i, j) = j < 3 ? camera.K()(i, j) : 0.0;
  write_ros_camera_info(camera, path, camera_name, cv::Matx33d::eye(), P);
}

// ROS stereo: x_rect = R_rect x_cam in each camera; the two rectified frames
// share their orientation; P = K'[I | t'] maps a point in the LEFT rectified
// frame to a pixel of that camera's rectified image, so the camera's optical
// centre in the left rectified frame is -t' = -K'^-1 P(:,3) (for the ROS right
// camera, P(:,3) = (Tx, 0, 0), Tx = -fx' B: centre (-Tx/fx', 0, 0) = (B, 0, 0)).
// With d = K2'^-1 P2(:,3) - K1'^-1 P1(:,3) (= (Tx/fx', 0, 0) for ROS files):
//   x_rect_r = x_rect_l + d,  R2 x_r = R1 x_l + d,
//   x_r = R2^T R1 x_l + R2^T d  =>  R = R2^T R1,  T = R2^T d.
StereoRig load_ros_stereo_files(const std::string& left_yaml, const std::string& right_yaml) {
  const RosCameraInfo l = read_ros_camera_info(left_yaml), r = read_ros_camera_info(right_yaml);
  if (l.size != r.size)
    throw std::invalid_argument("ROS stereo: image sizes differ: '" + left_yaml + "' is " +
                                std::to_string(l.size.width) + "x" + std::to_string(l.size.height) + ", '" +
                                right_yaml + "' is " + std::to_string(r.size.width) + "x" +
                                std::to_string(r.size.height));
  const cv::Vec3d d = projection_offset(r, right_yaml) - projection_offset(l, left_yaml);
  if (r.P(0, 3) == 0.0 || !(cv::norm(d) > 0.0))
    throw std::invalid_argument("calibration file '" + right_yaml +
                                "': key 'projection_matrix' has Tx = P[0][3] = 0 (no baseline); "
                                "is this the right camera of a rectified stereo pair?");
  const cv::Matx33d R = r.R_rect.t() * l.R_rect;
  const cv::Vec3d T = r.R_rect.t() * d;
  return wrap(left_yaml, [&] { return StereoRig::from_opencv(l.K, l.D, r.K, r.D, R, to_eigen(T), l.size); });
}

void save_ros_stereo(const StereoRig& rig, const std::string& left_yaml, const std::string& right_yaml, double alpha,
                     const std::string& left_name, const std::string& right_name) {
  const Camera &cl = rig.left(), &cr = rig.right();
  if (cl.image_size() != cr.image_size())
    throw std::invalid_argument("save_ros_stereo: the two cameras have different image sizes");
  if (!(rig.baseline() > 0.0) || !std::isfinite(rig.baseline()))
    throw std::invalid_argument("save_ros_stereo: the rig has no baseline (the optical centres coincide)");
  const cv::Matx33d R = rig.relative_rotation();
  const cv::Vec3d T = to_cv(rig.relative_translation());
  cv::Mat R1, R2, P1, P2, Q;
  try {
    cv::stereoRectify(cv::Mat(cl.K()), cv::Mat(cl.distortion(), true), cv::Mat(cr.K()), cv::Mat(cr.distortion(), true),
                      cl.image_size(), cv::Mat(R), cv::Mat(T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, alpha);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(std::string("save_ros_stereo: cv::stereoRectify failed: ") + e.what());
  }
  if (!cv::checkRange(R1) || !cv::checkRange(R2) || !cv::checkRange(P1) || !cv::checkRange(P2))
    throw std::invalid_argument("save_ros_stereo: cv::stereoRectify gave non-finite values");
  if (P2.at<double>(0, 3) == 0.0)
    throw std::invalid_argument("save_ros_stereo: the baseline is vertical (cv::stereoRectify put it in P2's Ty); "
                                "ROS's stereo convention needs a horizontal baseline (Tx != 0)");
  write_ros_camera_info(cl, left_yaml, left_name, cv::Matx33d(R1), cv::Matx34d(P1));
  write_ros_camera_info(cr, right_yaml, right_name, cv::Matx33d(R2), cv::Matx34d(P2));
}

}  // namespace cgakin
