// Background-subtracted centroid tracker (paper section 9.5, eqs 149-152).
//
// The background I_b is the mean of the last N frames (eq 150, kept exactly
// as a ring buffer of the N frames and their running per-pixel sum, so that
// no drift accumulates and each frame costs one add and one subtract per
// pixel).  Each new frame I_a is differenced against the background of the
// frames before it.  Departures from the printed equations (docs/paper-errata.md):
//   * (150) prints the recursion I_b(t) = (I_b(t-1) N + I_a) / (N + 1), a running
//     average whose weights never forget; the text defines I_b as the average of
//     the last N images, which is what is kept;
//   * (149) prints I_k = I_a - I_b x N; the intent, and what is computed, is
//     I_k = |I_a - I_b|, the difference to the running mean;
//   * (151)-(152) print x_o with the y moment and y_o with the x moment; here
//     u_o = sum(w u) / sum(w) and v_o = sum(w v) / sum(w), with u the
//     column and v the row (pixel centres at integer coordinates, as OpenCV).
// A pixel counts only if |I_a - I_b| > threshold (sensor noise and the faint
// trail that a moving target leaves in the mean stay out), and the frame
// reports "no target" unless the mass sum(I_k) over those pixels reaches min_mass.
//
// The weight w of a counted pixel in the centroid (CentroidWeighting):
//   * difference: w = I_k = |I_a - I_b|, (151)-(152) as printed.  Over a
//     textured background the weight inside the target varies with the
//     texture behind it, which pulls the centroid toward the texture;
//   * mask (the default): w = 1, the centroid of the counted pixels.  On
//     rendered balls in front of textured walls it is the closer of the two
//     to the projected centre (tests/cpp/test_vision_tracker.cpp,
//     tests/python/test_sim_tracker.py measure both; docs/control.md).
// The mass, and so the min_mass test, is sum(I_k) in both.
//
// The background model (CentroidBackground):
//   * running_mean: eqs (149)-(150).  It only sees what moves against a still
//     camera: when the camera moves, the whole textured background moves and
//     the paper resets N to 0 (reset()); the first frame after a reset is
//     background only;
//   * level: I_b is a constant grey level for every pixel and only pixels
//     BRIGHTER than it by more than threshold count (I_k = I_a - level): the
//     bright target segmented by intensity, with no memory.  It does not care
//     whether the camera moves, so it is what a moving head tracks with
//     (python/cgakin/sim/loop.py); n is unused and reset() is a no-op.
//
// One fused pass per frame reads the pixel, differences, thresholds,
// accumulates the moments, and updates the sum and the ring buffer; all
// buffers are allocated when the first frame (or the first after reset())
// arrives, none per frame.  Grey (CV_8UC1) or BGR (CV_8UC3, converted per
// pixel with OpenCV's fixed-point BGR2GRAY weights) frames; with a memory
// (running_mean) every frame must have the channel count of the first one
// (a grey frame after BGR ones, or the reverse, is rejected until reset()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

/// Weight of a counted pixel in the centroid (see the header comment).
enum class CentroidWeighting : std::uint8_t { mask = 0, difference = 1 };
/// What a frame is differenced against (see the header comment).
enum class CentroidBackground : std::uint8_t { running_mean = 0, level = 1 };

/// Result of one frame.
struct Centroid {
  bool found = false;  ///< false: no target (no background yet, or mass < min_mass)
  double u = std::numeric_limits<double>::quiet_NaN();  ///< column of the centroid (px), NaN if not found
  double v = std::numeric_limits<double>::quiet_NaN();  ///< row of the centroid (px), NaN if not found
  double mass = 0;     ///< sum of I_k = |I_a - I_b| over the pixels above threshold (grey levels x pixels)
  long pixels = 0;     ///< number of pixels above threshold
};

class CentroidTracker {  ///< background-subtracted centroid of one camera (section 9.5, eqs 149-152)
 public:
  /// n: frames in the running mean (1..255); threshold: grey levels (>= 0);
  /// min_mass: the mass below which there is no target (>= 0); weighting of
  /// the centroid; background model; level: the grey level of the `level`
  /// background (0..255).  Throws std::invalid_argument otherwise.
  explicit CentroidTracker(int n = 10, double threshold = 20.0, double min_mass = 2000.0,
                           CentroidWeighting weighting = CentroidWeighting::mask,
                           CentroidBackground background = CentroidBackground::running_mean, double level = 0.0);

  /// Process one frame: rows x cols pixels of `channels` (1 grey or 3 BGR) bytes,
  /// rows `row_step` bytes apart.  Throws std::invalid_argument for another
  /// channel count, a non-positive size, or a size or channel count that differs
  /// from the frames of the running-mean background (call reset() first).
  Centroid update(const std::uint8_t* data, int rows, int cols, int channels, std::ptrdiff_t row_step);
  /// Same on a cv::Mat of type CV_8UC1 or CV_8UC3.
  Centroid update(const cv::Mat& frame);
  /// Forget the background (the camera moved, section 9.5: "reset N to 0").
  /// No-op for the `level` background.
  void reset() noexcept;

  [[nodiscard]] int n() const noexcept { return n_; }  ///< the constructor's settings, in its order
  [[nodiscard]] double threshold() const noexcept { return threshold_; }
  [[nodiscard]] double min_mass() const noexcept { return min_mass_; }
  [[nodiscard]] CentroidWeighting weighting() const noexcept { return weighting_; }
  [[nodiscard]] CentroidBackground background_model() const noexcept { return background_; }
  [[nodiscard]] double level() const noexcept { return level_; }
  /// Frames in the current background mean (0..n).
  [[nodiscard]] int frames_in_background() const noexcept { return count_; }
  /// The current background I_b as CV_64F (allocates; for inspection); the
  /// constant level for the `level` background once a frame has set the size.
  [[nodiscard]] cv::Mat background() const;

  /// The whole mutable state (for pickling and copies): frame size, frames in
  /// the mean, the ring buffer's head, the ring of frames and their per-pixel sum,
  /// and the channel count (1 or 3) of the frames the running mean was built from.
  struct State {
    int rows = 0, cols = 0, count = 0, head = 0;
    std::vector<std::uint8_t> ring;
    std::vector<std::uint16_t> sum;
    int channels = 0;
  };
  [[nodiscard]] State state() const { return {rows_, cols_, count_, head_, ring_, sum_, channels_}; }
  /// Continue from a state() of a tracker with the same parameters: the next
  /// update() gives what that tracker's would.  Throws std::invalid_argument
  /// unless the sizes agree with n(), the sum is the sum of the frames in use and
  /// the channel count is 1 or 3 (0 when no running mean is held).
  void restore(const State& s);

 private:
  template <int Channels, bool Full, bool Mask>
  void pass(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out);
  template <int Channels, bool Mask>
  void pass_level(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out) const;
  int n_;
  double threshold_, min_mass_;
  CentroidWeighting weighting_;
  CentroidBackground background_;
  double level_;
  int rows_ = 0, cols_ = 0, channels_ = 0;
  int count_ = 0, head_ = 0;
  std::vector<std::uint8_t> ring_;   // n frames of grey, rows*cols each
  std::vector<std::uint16_t> sum_;   // per-pixel sum of the frames in the ring (<= 255 * 255)
};

}  // namespace cgakin
