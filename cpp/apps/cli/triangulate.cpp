// cgakin triangulate --calib stereo.yml LEFT RIGHT [--board 9x6 --square 0.025 | --points uv.csv]
//
// The chessboard corners (or given pixel pairs) in 3D by back-projected lines: each
// pixel's ray L* = up(c) ^ up(c + d) ^ einf (eqs 27, 153), the two rays met at the
// midpoint of their common perpendicular (section 8.1, eq 154).  Reports the gap of each
// ray pair and, for a board, its spacing error against the square size.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "cgakin/vision/features.hpp"
#include "cli.hpp"

namespace cli {
namespace {

// Pixel pairs "u_left,v_left,u_right,v_right" per line (a non-numeric first line is a header).
void read_points(const std::string& path, Triangulated& t) {
  require_file(path, "points file");
  std::ifstream in(path);
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    for (char& c : line) c = (c == ',' || c == ';' || c == '\t') ? ' ' : c;
    std::istringstream s(line);
    double v[4];
    int k = 0;
    while (k < 4 && s >> v[k]) ++k;
    std::string rest;
    if (k == 0 && line.find_first_not_of(' ') == std::string::npos) continue;
    if (k != 4 || (s >> rest)) {
      if (lineno == 1 && k == 0) continue;  // header
      throw BadInput(path + ":" + std::to_string(lineno) + ": expected 4 numbers u_left,v_left,u_right,v_right");
    }
    t.left.emplace_back(v[0], v[1]), t.right.emplace_back(v[2], v[3]);
  }
  if (t.left.empty()) throw BadInput(path + ": no point pairs in the file");
}

// Best-fit plane (SVD of the centred points): the unit normal; returns the RMS distance.
double fit_plane(const std::vector<Eigen::Vector3d>& X, Eigen::Vector3d& centre, Eigen::Vector3d& normal) {
  centre.setZero();
  for (const auto& x : X) centre += x / static_cast<double>(X.size());
  cv::Mat A(static_cast<int>(X.size()), 3, CV_64F), w, u, vt;
  for (int i = 0; i < A.rows; ++i)
    for (int k = 0; k < 3; ++k) A.at<double>(i, k) = X[i][k] - centre[k];
  cv::SVD::compute(A, w, u, vt);
  normal = Eigen::Vector3d(vt.at<double>(2, 0), vt.at<double>(2, 1), vt.at<double>(2, 2));
  return w.at<double>(2) / std::sqrt(static_cast<double>(X.size()));
}

// Spacing error of the board: |neighbour distance - square| over the grid (row-major).
void board_figures(Triangulated& t) {
  const int W = t.board_size.width, H = t.board_size.height;
  double sum = 0;
  int count = 0;
  auto add = [&](int i, int j) {
    const double e = std::abs((t.xyz[j] - t.xyz[i]).norm() - t.square);
    sum += e, ++count, t.spacing_max = std::max(t.spacing_max, e);
  };
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      if (c + 1 < W) add(r * W + c, r * W + c + 1);
      if (r + 1 < H) add(r * W + c, (r + 1) * W + c);
    }
  t.spacing_mean = sum / count;
  Eigen::Vector3d centre;
  t.planarity = fit_plane(t.xyz, centre, t.normal);
  if (t.normal.dot(centre) < 0) t.normal = -t.normal;
}

void find_board(const Args& args, const cv::Mat& left, const cv::Mat& right, Triangulated& t) {
  t.board = true;
  t.board_size = parse_board(args.str("board", "9x6"));
  t.square = args.num("square", 0.025);
  if (!(t.square > 0)) throw BadInput("--square: expected a positive side in metres, got " + args.str("square"));
  const int window = args.integer("subpix", 11);
  const cgakin::ChessboardCorners a = cgakin::find_chessboard(left, t.board_size, window),
                                  b = cgakin::find_chessboard(right, t.board_size, window);
  const std::string bs = std::to_string(t.board_size.width) + "x" + std::to_string(t.board_size.height);
  if (!a.found) throw BadInput(args.pos[0] + ": no " + bs + " chessboard found in the left image");
  if (!b.found) throw BadInput(args.pos[1] + ": no " + bs + " chessboard found in the right image");
  t.left = a.corners, t.right = b.corners;
}

}  // namespace

Triangulated triangulate_pair(const Args& args, const cgakin::StereoRig& rig, cv::Mat& left, cv::Mat& right) {
  if (args.pos.size() != 2)
    throw BadInput("`cgakin " + args.command + "` needs exactly two images LEFT RIGHT, got " +
                   std::to_string(args.pos.size()));
  left = load_image(args.pos[0]), right = load_image(args.pos[1]);
  require_size(left, args.pos[0], rig.left(), "left");
  require_size(right, args.pos[1], rig.right(), "right");
  Triangulated t;
  if (args.has("points")) {
    read_points(args.str("points"), t);
  } else {
    find_board(args, left, right, t);
  }
  const long n = static_cast<long>(t.left.size());
  std::vector<double> xyz(3 * n);
  t.gap.resize(n), t.status.resize(n);
  cgakin::triangulate(rig, &t.left[0].x, &t.right[0].x, n, xyz.data(), t.gap.data(), t.status.data());
  for (long i = 0; i < n; ++i) t.xyz.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  if (t.board) board_figures(t);
  return t;
}

std::vector<std::string> annotate_pair(const std::string& dir, const Args& args, const cgakin::StereoRig& rig,
                                       const Triangulated& t, cv::Mat left, cv::Mat right, int highlight) {
  make_dir(dir);
  const long n = static_cast<long>(t.xyz.size());
  std::vector<std::string> written;
  for (int side = 0; side < 2; ++side) {
    cv::Mat& img = side ? right : left;
    const auto& uv = side ? t.right : t.left;
    std::vector<double> proj(2 * n);
    std::vector<double> flat(3 * n);
    for (long i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) flat[3 * i + k] = t.xyz[i][k];
    (side ? rig.right() : rig.left()).project(flat.data(), n, proj.data());
    for (long i = 0; i < n; ++i) {
      cv::circle(img, uv[i], 5, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);  // detected (green)
      cv::drawMarker(img, cv::Point2d(proj[2 * i], proj[2 * i + 1]), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 7, 1);
    }
    if (highlight >= 0 && highlight < n) {  // the touch target (yellow)
      cv::circle(img, uv[highlight], 12, cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
      cv::putText(img, "target", uv[highlight] + cv::Point2d(14, -14), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    }
    cv::rectangle(img, cv::Rect(0, 0, img.cols, 26), cv::Scalar(0, 0, 0), cv::FILLED);  // legible legend
    cv::putText(img, "green o: detected corner   red +: reprojected 3D point", cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    const std::string& path = args.pos[side];
    written.push_back(write_png(dir, args.command + "_" + stem(path) + ".png", img));
  }
  return written;
}

namespace {

void print_text(const Triangulated& t, double max_spacing, bool ok) {
  std::printf("%5s  %10s %10s %10s  %10s  %s\n", "point", "X (m)", "Y (m)", "Z (m)", "gap (mm)", "status");
  for (size_t i = 0; i < t.xyz.size(); ++i)
    std::printf("%5zu  %10.5f %10.5f %10.5f  %10.4f  %s\n", i, t.xyz[i][0], t.xyz[i][1], t.xyz[i][2], 1e3 * t.gap[i],
                t.status[i] == cgakin::TriangulationStatus::ok ? "ok" : "behind a camera or parallel rays");
  if (t.board)
    std::printf("board %dx%d, square %.2f mm: spacing error mean %.4f mm, max %.4f mm (limit %.3f mm); planarity %.4f mm RMS\n",
                t.board_size.width, t.board_size.height, 1e3 * t.square, 1e3 * t.spacing_mean, 1e3 * t.spacing_max,
                1e3 * max_spacing, 1e3 * t.planarity);
  std::printf("%s\n", ok ? "check passed" : "CHECK FAILED: a point is not in front of both cameras or the spacing error is over the limit");
}

void print_json(const Triangulated& t, double max_spacing, bool ok, const std::vector<std::string>& written) {
  Json j;
  j.begin_object().key("command").value("triangulate").key("ok").value(ok).key("points").begin_array();
  for (size_t i = 0; i < t.xyz.size(); ++i) {
    j.begin_object().key("index").value(static_cast<long>(i)).key("uv_left").begin_array().value(t.left[i].x);
    j.value(t.left[i].y).end_array().key("uv_right").begin_array().value(t.right[i].x).value(t.right[i].y).end_array();
    j.key("xyz").array(t.xyz[i].data(), 3).key("gap").value(t.gap[i]);
    j.key("status").value(t.status[i] == cgakin::TriangulationStatus::ok ? "ok" : "failed").end_object();
  }
  j.end_array();
  if (t.board) {
    j.key("board").begin_object().key("columns").value(t.board_size.width).key("rows").value(t.board_size.height);
    j.key("square").value(t.square).key("spacing_error_mean").value(t.spacing_mean);
    j.key("spacing_error_max").value(t.spacing_max).key("spacing_error_limit").value(max_spacing);
    j.key("planarity_rms").value(t.planarity).key("normal").array(t.normal.data(), 3).end_object();
  }
  j.key("annotated").begin_array();
  for (const auto& w : written) j.value(w);
  j.end_array().end_object();
  std::printf("%s\n", j.str().c_str());
}

}  // namespace

int cmd_triangulate(int argc, char** argv, int first) {
  const Args args = parse_args("triangulate", argc, argv, first,
                               {{"calib", 1}, {"calib-right", 1}, {"board", 1}, {"square", 1}, {"points", 1},
                                {"subpix", 1}, {"max-spacing-error", 1}, {"json", 0}, {"annotate", 1}});
  const cgakin::StereoRig rig = load_rig(args);
  cv::Mat left, right;
  const Triangulated t = triangulate_pair(args, rig, left, right);
  // Own check: every point in front of both cameras; a board's spacing within the limit
  // (default 1% of the square).
  const double max_spacing = args.num("max-spacing-error", 0.01 * t.square);
  bool ok = true;
  for (const auto s : t.status) ok = ok && s == cgakin::TriangulationStatus::ok;
  if (t.board) ok = ok && t.spacing_mean <= max_spacing;
  std::vector<std::string> written;
  if (args.has("annotate")) written = annotate_pair(args.str("annotate"), args, rig, t, left, right);
  if (args.has("json")) {
    print_json(t, max_spacing, ok, written);
  } else {
    print_text(t, max_spacing, ok);
    for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  }
  return ok ? kOk : kFailed;
}

}  // namespace cli
