// Background-subtracted centroid tracker (paper section 9.5, eqs 149-152).
//
// The background I_b is the mean of the last N frames (eq 150, kept exactly
// as a ring buffer of the N frames and their running per-pixel sum, so that
// no drift accumulates and each frame costs one add and one subtract per
// pixel).  Each new frame I_a is differenced against the background of the
// frames before it, and the target is the intensity-weighted centroid of the
// difference.  Departures from the printed equations (docs/paper-errata.md):
//   * (150) prints the recursion I_b(t) = (I_b(t-1) N + I_a) / (N + 1), a running
//     average whose weights never forget; the text defines I_b as the average of
//     the last N images, which is what is kept;
//   * (149) prints I_k = I_a - I_b x N; the intent, and what is computed, is
//     I_k = |I_a - I_b|, the difference to the running mean;
//   * (151)-(152) print x_o with the y moment and y_o with the x moment; here
//     u_o = sum(I_k u) / sum(I_k) and v_o = sum(I_k v) / sum(I_k), with u the
//     column and v the row (pixel centres at integer coordinates, as OpenCV).
// A pixel counts only if |I_a - I_b| > threshold (sensor noise and the faint
// trail that a moving target leaves in the mean stay out), and the frame
// reports "no target" unless the mass sum(I_k) reaches min_mass.
//
// One fused pass per frame reads the pixel, differences, thresholds,
// accumulates the moments, and updates the sum and the ring buffer; all
// buffers are allocated when the first frame (or the first after reset())
// arrives, none per frame.  Grey (CV_8UC1) or BGR (CV_8UC3, converted per
// pixel with OpenCV's fixed-point BGR2GRAY weights) frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

/// Result of one frame.
struct Centroid {
  bool found = false;  ///< false: no target (no background yet, or mass < min_mass)
  double u = std::numeric_limits<double>::quiet_NaN();  ///< column of the centroid (px), NaN if not found
  double v = std::numeric_limits<double>::quiet_NaN();  ///< row of the centroid (px), NaN if not found
  double mass = 0;     ///< sum of |I_a - I_b| over the pixels above threshold (grey levels x pixels)
  long pixels = 0;     ///< number of pixels above threshold
};

class CentroidTracker {
 public:
  /// n: frames in the running mean (1..255); threshold: grey levels (>= 0);
  /// min_mass: the mass below which there is no target (>= 0).
  /// Throws std::invalid_argument otherwise.
  explicit CentroidTracker(int n = 10, double threshold = 20.0, double min_mass = 2000.0);

  /// Process one frame: rows x cols pixels of `channels` (1 grey or 3 BGR) bytes,
  /// rows `row_step` bytes apart.  Throws std::invalid_argument for another
  /// channel count, a non-positive size, or a size that differs from the
  /// frames before (call reset() first).
  Centroid update(const std::uint8_t* data, int rows, int cols, int channels, std::ptrdiff_t row_step);
  /// Same on a cv::Mat of type CV_8UC1 or CV_8UC3.
  Centroid update(const cv::Mat& frame);
  /// Forget the background (the camera moved, section 9.5: "reset N to 0").
  void reset() noexcept;

  [[nodiscard]] int n() const noexcept { return n_; }
  [[nodiscard]] double threshold() const noexcept { return threshold_; }
  [[nodiscard]] double min_mass() const noexcept { return min_mass_; }
  /// Frames in the current background mean (0..n).
  [[nodiscard]] int frames_in_background() const noexcept { return count_; }
  /// The current background I_b as CV_64F (allocates; for inspection).
  [[nodiscard]] cv::Mat background() const;

 private:
  template <int Channels, bool Full>
  void pass(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out);
  int n_;
  double threshold_, min_mass_;
  int rows_ = 0, cols_ = 0;
  int count_ = 0, head_ = 0;
  std::vector<std::uint8_t> ring_;   // n frames of grey, rows*cols each
  std::vector<std::uint16_t> sum_;   // per-pixel sum of the frames in the ring (<= 255 * 255)
};

}  // namespace cgakin
