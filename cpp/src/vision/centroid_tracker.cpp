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

CentroidTracker::CentroidTracker(int n, double threshold, double min_mass, CentroidWeighting weighting,
                                 CentroidBackground background, double level)
    : n_(n), threshold_(threshold), min_mass_(min_mass), weighting_(weighting), background_(background), level_(level) {
  if (n < 1 || n > 255) throw std::invalid_argument("CentroidTracker: n must be in 1..255, got " + std::to_string(n));
  if (!(threshold >= 0) || !std::isfinite(threshold))
    throw std::invalid_argument("CentroidTracker: threshold must be a finite value >= 0, got " + std::to_string(threshold));
  if (!(min_mass >= 0) || !std::isfinite(min_mass))
    throw std::invalid_argument("CentroidTracker: min_mass must be a finite value >= 0, got " + std::to_string(min_mass));
  if (weighting != CentroidWeighting::mask && weighting != CentroidWeighting::difference)
    throw std::invalid_argument("CentroidTracker: weighting must be mask or difference");
  if (background != CentroidBackground::running_mean && background != CentroidBackground::level)
    throw std::invalid_argument("CentroidTracker: background must be running_mean or level");
  if (!(level >= 0 && level <= 255))
    throw std::invalid_argument("CentroidTracker: level must be a grey level in 0..255, got " + std::to_string(level));
}

void CentroidTracker::reset() noexcept {
  // For the level background there is nothing to forget (count_ stays 0).
  count_ = 0;
  head_ = 0;
}

template <int Channels, bool Full, bool Mask>
void CentroidTracker::pass(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out) {
  const std::size_t area = static_cast<std::size_t>(rows_) * cols_;
  // Slot written by this frame: the oldest frame when the ring is full, else the next free one.
  const int slot = Full ? head_ : count_;
  std::uint8_t* ring = ring_.data() + static_cast<std::size_t>(slot) * area;
  std::uint16_t* sum = sum_.data();
  const int count = count_;
  // |I - sum/count| > threshold  <=>  |count I - sum| > count threshold; D is an integer.
  const int T = static_cast<int>(std::floor(count * threshold_));
  std::int64_t mass = 0, m00 = 0, m10 = 0, m01 = 0, npix = 0;
  for (int r = 0; r < rows_; ++r) {
    const std::uint8_t* src = data + r * row_step;
    std::uint16_t* s = sum + static_cast<std::size_t>(r) * cols_;
    std::uint8_t* old = ring + static_cast<std::size_t>(r) * cols_;
    std::int64_t row_d = 0, row_w = 0, row_wx = 0, row_n = 0;
    // Blocks of 64 columns keep every accumulator in int32 (w <= 255 * 255,
    // w * j < 2^22, 64 of them < 2^28), which lets the compiler vectorize the
    // inner loop; the block's offset x0 is added back in int64.
    for (int x0 = 0; x0 < cols_; x0 += 64) {
      const int len = std::min(64, cols_ - x0);
      const std::uint8_t* in = src + (Channels == 1 ? x0 : 3 * x0);
      std::uint16_t* sb = s + x0;
      std::uint8_t* ob = old + x0;
      std::int32_t bd = 0, bwx = 0, bn = 0;
      for (int j = 0; j < len; ++j) {
        const int I = Channels == 1 ? in[j] : bgr_to_grey(in + 3 * j);
        const int D = std::abs(count * I - static_cast<int>(sb[j]));
        const int above = D > T;
        const int d = above ? D : 0;
        bd += d;
        bn += above;
        bwx += (Mask ? above : d) * j;  // the centroid's weight: 1 (mask) or I_k (difference)
        // eq (150) as an exact N-frame mean: add the new frame, drop the oldest.
        sb[j] = static_cast<std::uint16_t>(sb[j] + I - (Full ? ob[j] : 0));
        ob[j] = static_cast<std::uint8_t>(I);
      }
      const std::int32_t bw = Mask ? bn : bd;
      row_d += bd;
      row_w += bw;
      row_n += bn;
      row_wx += bwx + static_cast<std::int64_t>(x0) * bw;
    }
    mass += row_d;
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
  out.mass = static_cast<double>(mass) / count;
  if (m00 > 0 && mass > 0 && out.mass >= min_mass_) {
    out.found = true;
    out.u = static_cast<double>(m10) / static_cast<double>(m00);  // (151), x and y as intended
    out.v = static_cast<double>(m01) / static_cast<double>(m00);  // (152)
  }
}

template <int Channels, bool Mask>
void CentroidTracker::pass_level(const std::uint8_t* data, std::ptrdiff_t row_step, Centroid& out) const {
  // I_k = I - level where I > level + threshold; integer moments of I, the
  // level taken out at the end: sum (I - l) j = sum I j - l sum j.
  const int T = static_cast<int>(std::floor(level_ + threshold_));  // I > level + threshold <=> I > T
  std::int64_t sI = 0, sIu = 0, sIv = 0, n = 0, su = 0, sv = 0;
  for (int r = 0; r < rows_; ++r) {
    const std::uint8_t* src = data + r * row_step;
    std::int64_t rI = 0, rIu = 0, rn = 0, ru = 0;
    for (int j = 0; j < cols_; ++j) {
      const int I = Channels == 1 ? src[j] : bgr_to_grey(src + 3 * j);
      const int above = I > T;
      const int w = above ? I : 0;
      rI += w;
      rIu += static_cast<std::int64_t>(w) * j;
      rn += above;
      ru += above * j;
    }
    sI += rI;
    sIu += rIu;
    sIv += rI * r;
    n += rn;
    su += ru;
    sv += rn * r;
  }
  const double l = level_;
  out.pixels = static_cast<long>(n);
  out.mass = static_cast<double>(sI) - l * static_cast<double>(n);
  if (n > 0 && out.mass > 0 && out.mass >= min_mass_) {
    out.found = true;
    if (Mask) {
      out.u = static_cast<double>(su) / static_cast<double>(n);
      out.v = static_cast<double>(sv) / static_cast<double>(n);
    } else {
      out.u = (static_cast<double>(sIu) - l * static_cast<double>(su)) / out.mass;
      out.v = (static_cast<double>(sIv) - l * static_cast<double>(sv)) / out.mass;
    }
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
  const bool mask = weighting_ == CentroidWeighting::mask;
  if (background_ == CentroidBackground::level) {
    // No memory: each frame on its own, any size.
    rows_ = rows;
    cols_ = cols;
    if (channels == 1) {
      if (mask) pass_level<1, true>(data, row_step, out); else pass_level<1, false>(data, row_step, out);
    } else {
      if (mask) pass_level<3, true>(data, row_step, out); else pass_level<3, false>(data, row_step, out);
    }
    return out;
  }
  if (count_ == 0) {
    // First frame after construction or reset(): it becomes the background.
    const std::size_t area = static_cast<std::size_t>(rows) * cols;
    if (ring_.size() != area * n_) {
      ring_.assign(area * n_, 0);
      sum_.assign(area, 0);
    }
    rows_ = rows;
    cols_ = cols;
    channels_ = channels;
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
  // A stream that switches between grey and BGR is almost certainly a mistake (another
  // camera or a forgotten conversion): rejected, not silently converted.
  if (channels != channels_)
    throw std::invalid_argument("CentroidTracker: frame has " + std::to_string(channels) +
                                " channel(s) but the background was built from " + std::to_string(channels_) +
                                "-channel frames; convert the frame or call reset() before changing the format");
  const bool full = count_ == n_;
  if (channels == 1) {
    if (mask) {
      if (full) pass<1, true, true>(data, row_step, out); else pass<1, false, true>(data, row_step, out);
    } else {
      if (full) pass<1, true, false>(data, row_step, out); else pass<1, false, false>(data, row_step, out);
    }
  } else {
    if (mask) {
      if (full) pass<3, true, true>(data, row_step, out); else pass<3, false, true>(data, row_step, out);
    } else {
      if (full) pass<3, true, false>(data, row_step, out); else pass<3, false, false>(data, row_step, out);
    }
  }
  return out;
}

Centroid CentroidTracker::update(const cv::Mat& frame) {
  if (frame.depth() != CV_8U || frame.dims != 2 || (frame.channels() != 1 && frame.channels() != 3))
    throw std::invalid_argument("CentroidTracker: expected a CV_8UC1 or CV_8UC3 image, got OpenCV type " +
                                cv::typeToString(frame.type()));
  return update(frame.data, frame.rows, frame.cols, frame.channels(), static_cast<std::ptrdiff_t>(frame.step[0]));
}

void CentroidTracker::restore(const State& s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CentroidTracker.restore: " + what); };
  if (s.rows < 0 || s.cols < 0 || s.count < 0 || s.count > n_ || s.head < 0 || s.head >= n_)
    bad("rows, cols, count (0..n) or head (0..n-1) out of range");
  if (s.rows > 0 && s.cols > 0 && static_cast<std::size_t>(s.rows) > (std::size_t(1) << 40) / static_cast<std::size_t>(s.cols))
    bad("frame size too large");
  const std::size_t area = static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols);
  if (background_ == CentroidBackground::level) {
    if (s.count != 0 || !s.ring.empty() || !s.sum.empty()) bad("the level background keeps no frames");
  } else if (s.count > 0 || !s.ring.empty()) {
    if (area == 0 || s.ring.size() != area * static_cast<std::size_t>(n_) || s.sum.size() != area)
      bad("expected a ring of n * rows * cols bytes and a sum of rows * cols entries");
    if (s.count > 0 && s.count < n_ && s.head != 0) bad("head must be 0 until the ring is full");
    if (s.count > 0)
      for (std::size_t p = 0; p < area; ++p) {
        unsigned total = 0;
        for (int k = 0; k < s.count; ++k) total += s.ring[static_cast<std::size_t>(k) * area + p];
        if (total != s.sum[p]) bad("the sum is not the sum of the frames in the ring");
      }
  } else if (!s.sum.empty()) {
    bad("a sum without a ring");
  }
  if (s.channels != 0 && s.channels != 1 && s.channels != 3) bad("channels must be 0, 1 or 3");
  if (background_ == CentroidBackground::running_mean && s.count > 0 && s.channels == 0)
    bad("a running mean needs the channel count (1 or 3) of its frames");
  rows_ = s.rows, cols_ = s.cols, count_ = s.count, head_ = s.head, channels_ = s.channels;
  ring_ = s.ring;
  sum_ = s.sum;
}

cv::Mat CentroidTracker::background() const {
  if (background_ == CentroidBackground::level)
    return rows_ > 0 ? cv::Mat(rows_, cols_, CV_64F, cv::Scalar(level_)) : cv::Mat();
  if (count_ == 0) return cv::Mat();
  cv::Mat b(rows_, cols_, CV_64F);
  for (int r = 0; r < rows_; ++r)
    for (int x = 0; x < cols_; ++x) b.at<double>(r, x) = static_cast<double>(sum_[static_cast<std::size_t>(r) * cols_ + x]) / count_;
  return b;
}

}  // namespace cgakin
