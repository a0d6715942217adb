// cgakin track VIDEO|GLOB [--n 10] [--threshold 20] [--min-mass 2000] [--max-frames N]
//
// The background-subtracted centroid tracker (section 9.5, eqs 149-152) on a video or on
// the images matching a shell pattern: the centroid of every frame, as CSV (default) or
// JSON.  Own check: some frame has a target.
#include <cstdio>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cgakin/vision/centroid_tracker.hpp"
#include "cli.hpp"

namespace cli {
namespace {

// Frames from a video file or from a glob of images.
class Frames {
 public:
  explicit Frames(const std::string& source) {
    if (source.find_first_of("*?[") != std::string::npos) {
      files_ = expand_glob(source, "track");
      return;
    }
    require_file(source, "video file");
    if (!video_.open(source)) throw BadInput(source + ": not a readable video (OpenCV cannot open it)");
  }
  bool next(cv::Mat& frame) {
    if (files_.empty()) return video_.read(frame) && !frame.empty();
    if (index_ >= files_.size()) return false;
    frame = load_image(files_[index_++]);
    return true;
  }

 private:
  cv::VideoCapture video_;
  std::vector<std::string> files_;
  size_t index_ = 0;
};

}  // namespace

int cmd_track(int argc, char** argv, int first) {
  const Args args = parse_args("track", argc, argv, first,
                               {{"n", 1}, {"threshold", 1}, {"min-mass", 1}, {"max-frames", 1}, {"json", 0},
                                {"annotate", 1}});
  if (args.pos.size() != 1) throw BadInput("`cgakin track` needs one VIDEO or a quoted GLOB of images");
  Frames frames(args.pos[0]);
  cgakin::CentroidTracker tracker;
  try {
    tracker = cgakin::CentroidTracker(args.integer("n", 10), args.num("threshold", 20), args.num("min-mass", 2000));
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  const int max_frames = args.integer("max-frames", 1 << 30);
  const bool json = args.has("json");
  const std::string dir = args.str("annotate");
  if (!dir.empty()) make_dir(dir);
  Json j;
  j.begin_object().key("command").value("track").key("frames").begin_array();
  if (!json) std::printf("frame,found,u,v,pixels,mass\n");
  cv::Mat frame;
  int count = 0, found = 0;
  while (count < max_frames && frames.next(frame)) {
    cgakin::Centroid c;
    try {
      c = tracker.update(frame);  // I_k = |I_a - I_b| against the mean of the frames before
    } catch (const std::invalid_argument& e) {
      throw BadInput(args.pos[0] + ": frame " + std::to_string(count + 1) + ": " + e.what());
    }
    ++count, found += c.found;
    if (json) {
      j.begin_object().key("frame").value(count).key("found").value(c.found).key("u").value(c.u).key("v").value(c.v);
      j.key("pixels").value(c.pixels).key("mass").value(c.mass).end_object();
    } else {
      std::printf("%d,%d,%.3f,%.3f,%ld,%.0f\n", count, c.found ? 1 : 0, c.u, c.v, c.pixels, c.mass);
    }
    if (!dir.empty()) {
      if (c.found) cv::drawMarker(frame, cv::Point2d(c.u, c.v), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 25, 2);
      const std::string caption = "frame " + std::to_string(count) +
                                  (c.found ? ": red +, centroid of the moving pixels (151-152)" : ": no target");
      cv::rectangle(frame, cv::Rect(0, 0, frame.cols, 28), cv::Scalar(0, 0, 0), cv::FILLED);  // legible caption
      cv::putText(frame, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
                  cv::LINE_AA);
      char name[32];
      std::snprintf(name, sizeof name, "track_%05d.png", count);
      write_png(dir, name, frame);
    }
  }
  if (count == 0) throw BadInput(args.pos[0] + ": no frames could be read");
  const bool ok = found > 0;
  if (json) {
    j.end_array().key("count").value(count).key("with_target").value(found).key("ok").value(ok).end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::fprintf(stderr, "%d frames, %d with a target%s\n", count, found, ok ? "" : ": CHECK FAILED (no target)");
  }
  return ok ? kOk : kFailed;
}

}  // namespace cli
