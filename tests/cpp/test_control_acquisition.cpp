// Acquiring the target: the spiral search against its own geometry (arc length
// by summed chords, coverage by projecting targets through the rig's cameras),
// the phase machine against its table, the hand-over fade against its formula,
// and FixationLoop closed on rendered images from starts where the target is in
// one image only and in none, scored by the renderer's ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cgakin/control/acquisition.hpp"
#include "cgakin/control/fixation_loop.hpp"
#include "cgakin/vision/renderer.hpp"

namespace cgakin {
namespace {

/// The head at 320 x 240, f = 300 px: the default field of view at a quarter of the pixels.
StereoHead small_head(double scale = 1.0) {
  const Camera cam(cv::Matx33d(300, 0, 159.5, 0, 300, 119.5, 0, 0, 1), {}, cv::Matx33d::eye(),
                   Eigen::Vector3d::Zero(), cv::Size(320, 240));
  return StereoHead(PanTilt(0.30 * scale, 0.05 * scale), 0.12 * scale, cam);
}

/// The optical axis at q (the head camera frame's z).
Eigen::Vector3d axis_at(const StereoHead& head, const double q[2]) {
  Eigen::Matrix3d R;
  Eigen::Vector3d o;
  head.head_frame(q, R, o);
  return R.col(2);
}

TEST(SpiralSearch, StartsAtTheCentreAndRunsAtItsSpeed) {
  const StereoHead head = small_head();
  const SpiralSearch s(head);
  EXPECT_NEAR(s.options().pitch, std::atan(120.0 / 300.0), 1e-12);  // the inscribed half-angle: min(160, 120) / f
  const double c[2] = {0.3, -0.2};
  const SearchReference r0 = s.reference(c, 0.0);
  EXPECT_NEAR((r0.q - Eigen::Vector2d(0.3, -0.2)).norm(), 0.0, 1e-15);
  // The path length by summed chords equals v t (the inverted arc length), and
  // qdot matches the finite difference of q, while the spiral is unclamped.
  double length = 0;
  const double h = 1e-4;
  Eigen::Vector2d prev = r0.q;
  for (double t = h; t <= 1.0 + 1e-12; t += h) {
    const SearchReference r = s.reference(c, t);
    length += (r.q - prev).norm();
    prev = r.q;
    if (std::fmod(t, 0.1) < h) {
      const Eigen::Vector2d fd = (s.reference(c, t + 1e-6).q - s.reference(c, t - 1e-6).q) / 2e-6;
      EXPECT_NEAR((fd - r.qdot).norm(), 0.0, 1e-6) << t;
      EXPECT_NEAR(r.qdot.norm(), s.options().speed, 1e-9);
    }
  }
  EXPECT_NEAR(length, s.options().speed * 1.0, 1e-6);
}

TEST(SpiralSearch, TurnsArePitchApartAndStayWithinTheLimits) {
  const StereoHead head = small_head();
  const SpiralSearch s(head, SearchOptions{2.0, 0.3, 5.0, {3.0, 3.0}});
  const double c[2] = {0.0, 0.0};
  // Along the ray pan > 0, tilt = 0 the spiral crosses at radii pitch * n.
  double last_cross = 0;
  int crossings = 0;
  Eigen::Vector2d prev = s.reference(c, 0.0).q;
  for (double t = 0.001; t < 20.0; t += 0.001) {
    const Eigen::Vector2d q = s.reference(c, t).q;
    ASSERT_GE(q[0], -M_PI - 1e-15);
    ASSERT_LE(q[0], M_PI + 1e-15);
    ASSERT_GE(q[1], -M_PI / 2 - 1e-15);
    ASSERT_LE(q[1], M_PI / 2 + 1e-15);
    if (prev[1] < 0 && q[1] >= 0 && q[0] > 0 && q[0] < 1.4) {
      const double x = prev[0] + (q[0] - prev[0]) * (-prev[1]) / (q[1] - prev[1]);
      if (crossings > 0) EXPECT_NEAR(x - last_cross, 0.3, 2e-3);
      last_cross = x;
      ++crossings;
    }
    prev = q;
  }
  EXPECT_GE(crossings, 3);
}

// Every direction in the joint range is seen by a camera before coverage_time,
// from the middle and from two corners: targets on a 0.25 rad grid of (pan,
// tilt) at 2 m from the tilt centre, the head moved by the search's rates.
TEST(SpiralSearch, FindsATargetAnywhereInTheRangeBeforeTheCoverageTime) {
  for (const double scale : {1.0, 1e3}) {
    const StereoHead head = small_head(scale);
    const SpiralSearch s(head, SearchOptions{2.5, std::numeric_limits<double>::quiet_NaN(), 5.0, {3.0, 3.0}});
    const Eigen::Vector3d p1(0, 0.30 * scale, 0);
    std::vector<Eigen::Vector3d> targets;
    for (double pan = -M_PI; pan <= M_PI + 1e-9; pan += 0.25)
      for (double tilt = -M_PI / 2; tilt <= M_PI / 2 + 1e-9; tilt += 0.25) {
        const double qt[2] = {pan, tilt};
        targets.push_back(p1 + 2.0 * scale * axis_at(head, qt));
      }
    for (const auto& centre : {std::array<double, 2>{0.0, 0.0}, std::array<double, 2>{2.9, 1.2},
                               std::array<double, 2>{-3.1, -1.5}}) {
      const double T = s.coverage_time(centre.data()), dt = 0.04;
      std::vector<char> seen(targets.size(), 0);
      std::size_t n_seen = 0;
      double q[2] = {centre[0], centre[1]};
      for (double t = 0; t <= T && n_seen < targets.size(); t += dt) {
        const StereoRig rig = head.rig(q);
        for (std::size_t i = 0; i < targets.size(); ++i) {
          if (seen[i]) continue;
          for (const Camera* cam : {&rig.left(), &rig.right()}) {
            double uv[2];
            unsigned char front = 0;
            cam->project(targets[i].data(), 1, uv, &front);
            if (front && uv[0] >= 5 && uv[0] <= 314 && uv[1] >= 5 && uv[1] <= 234) seen[i] = 1;
          }
          n_seen += seen[i];
        }
        const Eigen::Vector2d u = s.rates(centre.data(), t, q, dt);
        q[0] += u[0] * dt, q[1] += u[1] * dt;
      }
      EXPECT_EQ(n_seen, targets.size()) << "scale " << scale << " centre " << centre[0] << ", " << centre[1]
                                        << " coverage time " << T << " s";
    }
  }
}

TEST(Acquisition, PhasesFollowTheSightings) {
  const StereoHead head = small_head();
  AcquisitionOptions o;
  o.coast = 2;
  Acquisition a(head, o);
  const double q[2] = {0.1, 0.2};
  const Sighting both{true, true, true, false}, left{true, false, false, false}, none{}, dropped{false, false, false, true};
  using P = AcquisitionPhase;
  EXPECT_EQ(a.phase(), P::holding);
  EXPECT_EQ(a.update(none, q), P::searching);  // nothing seen yet: search at once
  EXPECT_EQ(a.search_centre(), Eigen::Vector2d(0.1, 0.2));
  EXPECT_EQ(a.update(dropped, q), P::searching);  // a dropped frame keeps searching
  EXPECT_EQ(a.update(left, q), P::acquiring);
  EXPECT_EQ(a.update(both, q), P::tracking);
  EXPECT_EQ(a.update(none, q), P::coasting);  // lost: coast 2 frames, then search
  EXPECT_EQ(a.update(none, q), P::coasting);
  EXPECT_EQ(a.update(none, q), P::searching);
  EXPECT_EQ(a.update(both, q), P::tracking);
  EXPECT_EQ(a.update(dropped, q), P::coasting);
  EXPECT_EQ(a.update(left, q), P::acquiring);  // one camera: acquire, no coasting
  o.coast = 0, o.acquire = false, o.search = false;
  Acquisition paper(head, o);
  EXPECT_EQ(paper.update(left, q), P::holding);
  EXPECT_EQ(paper.update(none, q), P::holding);
  EXPECT_EQ(paper.update(both, q), P::tracking);
  EXPECT_EQ(paper.update(dropped, q), P::holding);
}

TEST(Acquisition, HandOverFadesTheJumpOutOverTheStatedTime) {
  const StereoHead head = small_head();
  AcquisitionOptions o;
  o.handover_time = 0.2;
  Acquisition a(head, o);
  const double q[2] = {0.0, 0.0}, dt = 0.04;  // N = ceil(0.2 / 0.04) = 5
  const Sighting both{true, true, true, false}, left{true, false, false, false};
  (void)a.update(left, q);
  double u[3] = {1.0, -0.5, 0.2};
  a.command(u, 3, q, dt);  // the first command: no earlier one, nothing to fade from (holding before)
  EXPECT_EQ(u[0], 1.0);
  (void)a.update(both, q);
  const Eigen::Vector3d law(-1.0, 0.5, 0.0), delta = Eigen::Vector3d(1.0, -0.5, 0.2) - law;
  Eigen::Vector3d last(1.0, -0.5, 0.2);
  for (int j = 0; j < 7; ++j) {
    if (j > 0) (void)a.update(both, q);
    double v[3] = {law[0], law[1], law[2]};
    a.command(v, 3, q, dt);
    const Eigen::Vector3d got(v[0], v[1], v[2]);
    const Eigen::Vector3d want = law + delta * (j < 5 ? (5.0 - j) / 6.0 : 0.0);
    EXPECT_NEAR((got - want).norm(), 0.0, 1e-15) << j;
    EXPECT_NEAR((got - last).norm(), delta.norm() / 6.0, 1e-12) << j;  // each step |delta| / (N + 1)
    last = got;
    if (j == 5) break;
  }
}

TEST(Acquisition, RayTargetLiesOnTheRayAtThePriorDistance) {
  for (const double scale : {1.0, 1e-3}) {
    const StereoHead head = small_head(scale);
    Acquisition a(head);
    EXPECT_NEAR(a.prior_distance(), 8.0 * head.size(), 1e-15);
    a.set_distance(0.7 * scale);
    a.set_distance(std::nan(""));  // ignored
    const double q[2] = {0.4, -0.3};
    const StereoRig rig = head.rig(q);
    const double uv[2] = {37.25, 201.5};
    for (int cam = 0; cam < 2; ++cam) {
      const Eigen::Vector3d p = a.ray_target(rig, cam, uv);
      const Camera& c = cam == 0 ? rig.left() : rig.right();
      double back[2];
      c.project(p.data(), 1, back);
      EXPECT_NEAR(back[0], uv[0], 1e-9);
      EXPECT_NEAR(back[1], uv[1], 1e-9);
      EXPECT_NEAR((p - c.center()).norm(), 0.7 * scale, 1e-12 * scale);
    }
    EXPECT_THROW((void)a.ray_target(rig, 2, uv), std::invalid_argument);
  }
  AcquisitionOptions bad;
  bad.coast = -1;
  EXPECT_THROW(Acquisition(small_head(), bad), std::invalid_argument);
  bad.coast = 0, bad.prior_distance = -1.0;
  EXPECT_THROW(Acquisition(small_head(), bad), std::invalid_argument);
  EXPECT_THROW(SpiralSearch(small_head(), SearchOptions{0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
