// Shared helpers of the `cgakin` subcommands: argument parsing, JSON, files and images.
#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "cgakin/vision/calibration_io.hpp"
#include "cli.hpp"

namespace cli {

std::string Args::str(const std::string& name, const std::string& fallback) const {
  const auto it = opt.find(name);
  return it == opt.end() || it->second.empty() ? fallback : it->second[0];
}

double Args::num(const std::string& name, double fallback) const {
  return has(name) ? to_number(str(name), "--" + name) : fallback;
}

int Args::integer(const std::string& name, int fallback) const {
  if (!has(name)) return fallback;
  const double v = to_number(str(name), "--" + name);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw BadInput("--" + name + ": expected an integer, got " + str(name));
  return static_cast<int>(v);
}

std::vector<double> Args::nums(const std::string& name) const {
  std::vector<double> out;
  const auto it = opt.find(name);
  if (it != opt.end())
    for (const auto& s : it->second) out.push_back(to_number(s, "--" + name));
  return out;
}

double to_number(const std::string& text, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw BadInput(what + ": expected a number, got '" + text + "'");
  return v;
}

static bool is_option(const std::string& a) {
  if (a.size() < 2 || a[0] != '-') return false;
  if (a[1] == '-') return a.size() > 2;
  return !(std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.');  // -0.5 is a number
}

Args parse_args(const std::string& command, int argc, char** argv, int first, const std::map<std::string, int>& arity) {
  Args a;
  a.command = command;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (!is_option(s)) {
      a.pos.push_back(s);
      continue;
    }
    std::string name = s == "-o" ? "output" : s.substr(s[1] == '-' ? 2 : 1);
    const auto it = arity.find(name);
    if (it == arity.end())
      throw BadInput("unknown option " + s + " for `cgakin " + command + "` (see `cgakin " + command + " --help`)");
    auto& values = a.opt[name];
    for (int k = 0; k < it->second; ++k) {
      if (i + 1 >= argc) throw BadInput(s + ": expected " + std::to_string(it->second) + " value(s)");
      values.push_back(argv[++i]);
    }
  }
  return a;
}

// ---------------------------------------------------------------- JSON
void Json::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}
Json& Json::begin_object() { separate(), out_ += '{', first_.push_back(true); return *this; }
Json& Json::end_object() { out_ += '}', first_.pop_back(); return *this; }
Json& Json::begin_array() { separate(), out_ += '[', first_.push_back(true); return *this; }
Json& Json::end_array() { out_ += ']', first_.pop_back(); return *this; }
Json& Json::key(const std::string& k) {
  value(k);
  out_ += ':';
  after_key_ = true;
  return *this;
}
Json& Json::value(double v) {
  separate();
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    char buf[32];
    for (int digits = 15; digits <= 17; ++digits) {  // the shortest form that reads back exactly
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    out_ += buf;
  }
  return *this;
}
Json& Json::value(long v) { separate(), out_ += std::to_string(v); return *this; }
Json& Json::value(bool v) { separate(), out_ += v ? "true" : "false"; return *this; }
Json& Json::value(const std::string& v) {
  separate();
  out_ += '"';
  for (const char c : v) {
    if (c == '"' || c == '\\') {
      out_ += '\\', out_ += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out_ += buf;
    } else {
      out_ += c;
    }
  }
  out_ += '"';
  return *this;
}
Json& Json::array(const double* v, int n) {
  begin_array();
  for (int i = 0; i < n; ++i) value(v[i]);
  return end_array();
}

// ---------------------------------------------------------------- files
cv::Size parse_board(const std::string& text) {
  int c = 0, r = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &c, &x, &r, &extra) != 3 || (x != 'x' && x != 'X') || c < 2 || r < 2)
    throw BadInput("--board: expected inner corners as COLUMNSxROWS (e.g. 9x6), got '" + text + "'");
  return cv::Size(c, r);
}

void require_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) throw BadInput(path + ": no such " + what);
  if (S_ISDIR(st.st_mode)) throw BadInput(path + ": is a directory, expected a " + what);
  if (!std::ifstream(path)) throw BadInput(path + ": cannot be read (permissions?)");
}

cv::FileStorage open_storage(const std::string& path, const std::string& what) {
  require_file(path, what);
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw BadInput(path + ": not a readable OpenCV YAML/XML file (" + e.msg + ")");
  }
  if (!fs.isOpened()) throw BadInput(path + ": not a readable OpenCV YAML/XML file");
  return fs;
}

cv::Mat load_image(const std::string& path) {
  require_file(path, "image file");
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw BadInput(path + ": not a readable image (OpenCV cannot decode it)");
  return m;
}

std::vector<std::string> expand_glob(const std::string& pattern, const std::string& option) {
  glob_t g{};
  std::vector<std::string> out;
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (out.empty()) throw BadInput(option + " '" + pattern + "': no file matches");
  std::sort(out.begin(), out.end());
  return out;
}

cgakin::StereoRig load_rig(const Args& args) {
  if (!args.has("calib")) throw BadInput("`cgakin " + args.command + "` needs --calib FILE (a stereo calibration)");
  const std::string path = args.str("calib");
  require_file(path, "calibration file");
  try {
    if (args.has("calib-right")) {
      require_file(args.str("calib-right"), "calibration file");
      return cgakin::load_ros_stereo(path, args.str("calib-right"));
    }
    return cgakin::load_stereo_rig(path);
  } catch (const std::invalid_argument& e) {  // names the file and the missing or malformed key
    throw BadInput(std::string("calibration: ") + e.what());
  } catch (const cv::Exception& e) {
    throw BadInput(path + ": not a readable OpenCV YAML/XML file (" + e.msg + ")");
  }
}

void require_size(const cv::Mat& image, const std::string& path, const cgakin::Camera& camera, const char* side) {
  const cv::Size s = camera.image_size();
  if (image.size() != s)
    throw BadInput(path + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                   " but the calibration's " + side + " camera is " + std::to_string(s.width) + "x" +
                   std::to_string(s.height));
}

void make_dir(const std::string& dir) {
  std::string partial;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty()) ::mkdir(partial.c_str(), 0755);
    }
    if (i < dir.size()) partial += dir[i];
  }
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw BadInput("--annotate " + dir + ": cannot create the directory");
}

std::string write_png(const std::string& dir, const std::string& name, const cv::Mat& image) {
  const std::string path = dir + "/" + name;
  if (!cv::imwrite(path, image)) throw BadInput(path + ": cannot write the PNG");
  return path;
}

std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

}  // namespace cli
