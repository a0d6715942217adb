// CentroidTracker: fused difference + threshold + moments + ring update (eqs 149-152).
#include "cgakin/vision/centroid_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cgakin {
namespace {

// OpenCV's fixed-point BGR -> grey (cv::cvtColor COLOR_BGR2GRAY on CV_8U):
// Y = (1868 B + 9617 G + 4899 R + 2^13) >> 14.
inline int bgr_to_grey(const std::uint8_t* p) noexcept {
  return (1868 * p[0] + 9617 * p[1] + 4899 * p[2] + (1 << 13)) >> 14;
}

}  // namespace

CentroidTracker::CentroidTracker(int n, double threshold, double min_mass)
    : n_(n), threshold_(threshold), min_mass_(min_mass) {
  if (n < 1 || n > 255) throw std::invalid_argument("CentroidTracker: n must be in 1..255, got " + std::to_string(n));
  if (!(threshold >= 0) || !std::isfinite(threshold))
    throw std::invalid_argument("CentroidTracker: threshold must be a finite value >= 0, got " + std::to_string(threshold));
  if (!(min_mass >= 0) || !std::isfinite(min_mass))
    throw std::invalid_argument("CentroidTracker: min_mass must be a finite value >= 0, got " + std::to_string(min_mass));
}

void CentroidTracker::reset() noexcept {
  count_ = 0;
  head_ = 0;
}

template <int Channels, bool Full>
void CentroidTracker::pass(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out) {
  const std::size_t area = static_cast<std::size_t>(rows_) * cols_;
  // Slot written by this frame: the oldest frame when the ring is full, else the next free one.
  const int slot = Full ? head_ : count_;
  std::uint8_t* ring = ring_.data() + static_cast<std::size_t>(slot) * area;
  std::uint16_t* sum = sum_.data();
  const int count = count_;
  // |I - sum/count| > threshold  <=>  |count I - sum| > count threshold; D is an integer.
  const int T = static_cast<int>(std::floor(count * threshold_));
  std::int64_t m00 = 0, m10 = 0, m01 = 0, npix = 0;
  for (int r = 0; r < rows_; ++r) {
    const std::uint8_t* src = data + r * row_step;
    std::uint16_t* s = sum + static_cast<std::size_t>(r) * cols_;
    std::uint8_t* old = ring + static_cast<std::size_t>(r) * cols_;
    std::int64_t row_w = 0, row_wx = 0, row_n = 0;
    // Blocks of 64 columns keep every accumulator in int32 (w <= 255 * 255,
    // w * j < 2^22, 64 of them < 2^28), which lets the compiler vectorize the
    // inner loop; the block's offset x0 is added back in int64.
    for (int x0 = 0; x0 < cols_; x0 += 64) {
      const int len = std::min(64, cols_ - x0);
      const std::uint8_t* in = src + (Channels == 1 ? x0 : 3 * x0);
      std::uint16_t* sb = s + x0;
      std::uint8_t* ob = old + x0;
      std::int32_t bw = 0, bwx = 0, bn = 0;
      for (int j = 0; j < len; ++j) {
        const int I = Channels == 1 ? in[j] : bgr_to_grey(in + 3 * j);
        const int D = std::abs(count * I - static_cast<int>(sb[j]));
        const int above = D > T;
        const int w = above ? D : 0;
        bw += w;
        bn += above;
        bwx += w * j;
        // eq (150) as an exact N-frame mean: add the new frame, drop the oldest.
        sb[j] = static_cast<std::uint16_t>(sb[j] + I - (Full ? ob[j] : 0));
        ob[j] = static_cast<std::uint8_t>(I);
      }
      row_w += bw;
      row_n += bn;
      row_wx += bwx + static_cast<std::int64_t>(x0) * bw;
    }
    m00 += row_w;
    m10 += row_wx;
    m01 += static_cast<std::int64_t>(row_w) * r;
    npix += row_n;
  }
  if (Full)
    head_ = (head_ + 1) % n_;
  else
    ++count_;
  out.pixels = static_cast<long>(npix);
  out.mass = static_cast<double>(m00) / count;
  if (m00 > 0 && out.mass >= min_mass_) {
    out.found = true;
    out.u = static_cast<double>(m10) / static_cast<double>(m00);  // (151), x and y as intended
    out.v = static_cast<double>(m01) / static_cast<double>(m00);  // (152)
  }
}

Centroid CentroidTracker::update(const std::uint8_t* data, int rows, int cols, int channels, std::ptrdiff_t row_step) {
  if (channels != 1 && channels != 3)
    throw std::invalid_argument("CentroidTracker: expected 1 (grey) or 3 (BGR) channels, got " + std::to_string(channels));
  if (rows <= 0 || cols <= 0)
    throw std::invalid_argument("CentroidTracker: expected a non-empty image, got " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  if (row_step < static_cast<std::ptrdiff_t>(cols) * channels)
    throw std::invalid_argument("CentroidTracker: row step shorter than a row");
  Centroid out;
  if (count_ == 0) {
    // First frame after construction or reset(): it becomes the background.
    const std::size_t area = static_cast<std::size_t>(rows) * cols;
    if (ring_.size() != area * n_) {
      ring_.assign(area * n_, 0);
      sum_.assign(area, 0);
    }
    rows_ = rows;
    cols_ = cols;
    head_ = 0;
    for (int r = 0; r < rows; ++r) {
      const std::uint8_t* src = data + r * row_step;
      std::uint8_t* dst = ring_.data() + static_cast<std::size_t>(r) * cols;
      std::uint16_t* s = sum_.data() + static_cast<std::size_t>(r) * cols;
      for (int x = 0; x < cols; ++x) {
        const int I = channels == 1 ? src[x] : bgr_to_grey(src + 3 * x);
        dst[x] = static_cast<std::uint8_t>(I);
        s[x] = static_cast<std::uint16_t>(I);
      }
    }
    count_ = 1;
    if (n_ == 1) head_ = 0;
    return out;
  }
  if (rows != rows_ || cols != cols_)
    throw std::invalid_argument("CentroidTracker: frame is " + std::to_string(cols) + "x" + std::to_string(rows) +
                                " but the background is " + std::to_string(cols_) + "x" + std::to_string(rows_) +
                                "; call reset() before changing the image size");
  const bool full = count_ == n_;
  if (channels == 1) {
    if (full) pass<1, true>(data, row_step, out); else pass<1, false>(data, row_step, out);
  } else {
    if (full) pass<3, true>(data, row_step, out); else pass<3, false>(data, row_step, out);
  }
  return out;
}

Centroid CentroidTracker::update(const cv::Mat& frame) {
  if (frame.depth() != CV_8U || frame.dims != 2 || (frame.channels() != 1 && frame.channels() != 3))
    throw std::invalid_argument("CentroidTracker: expected a CV_8UC1 or CV_8UC3 image, got OpenCV type " +
                                cv::typeToString(frame.type()));
  return update(frame.data, frame.rows, frame.cols, frame.channels(), static_cast<std::ptrdiff_t>(frame.step[0]));
}

cv::Mat CentroidTracker::background() const {
  if (count_ == 0) return cv::Mat();
  cv::Mat b(rows_, cols_, CV_64F);
  for (int r = 0; r < rows_; ++r)
    for (int x = 0; x < cols_; ++x) b.at<double>(r, x) = static_cast<double>(sum_[static_cast<std::size_t>(r) * cols_ + x]) / count_;
  return b;
}

}  // namespace cgakin
